"""The example-robot-data sweep: every base → leaf chain of every robot, converted and validated.

For each robot of :func:`urdfkin.model.robots.example_robot_names` the URDF is read once (intake), the
Pinocchio models are built once (``pin.buildModelFromUrdf``: no meshes, no geometry) and every leaf
link becomes the tip of one chain from the default base (the root link, moved below floating/planar
joints that precede the first 1-dof joint: see :meth:`urdfkin.model.loading.RobotModel.default_base`).
Leaves that only fixed joints separate from that base are no chain (``fixed_leaves``).  Each chain
is compared with Pinocchio over a few random configurations and with yourdfpy
(:func:`urdfkin.model.validation.validate`), and its DH table (:func:`urdfkin.dh_extract.to_dh`, both
conventions) is turned back into a chain and compared with it (:func:`urdfkin.dh_extract.round_trip_error`;
mimic chains have no DH table and are counted apart).  Robots that cannot be read and chains that
cannot be converted are recorded with the reason.

    python -m urdfkin.model.sweep --markdown docs/robots.md      # regenerate the docs table
    python -m urdfkin.model.sweep --json                          # the figures as JSON
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict, dataclass, field


from urdfkin.dh_extract import ROUND_TRIP_SAMPLES, round_trip_error
from urdfkin.model import convert
from urdfkin.errors import InvalidInputError, UrdfkinError
from urdfkin.model.intake import ONE_DOF_TYPES
from urdfkin.model.loading import RobotModel, open_robot
from urdfkin.model.robots import example_robot_names, example_robot_unmapped
from urdfkin.model.validation import DEFAULT_TOL, first_line, jsonable, validate, worst_error
from urdfkin.model.yourdfpy_check import open_urdf

DEFAULT_SWEEP_SAMPLES = 3


@dataclass
class RobotSweep:
    """The sweep of one robot.

    ``chains``: chains converted and compared; ``passed``: of those, how many agreed within ``tol``;
    ``worst_error``: largest FK/Jacobian error against Pinocchio over all chains; ``worst_yourdfpy``:
    largest difference from yourdfpy; ``max_dof``: most joint variables in one chain;
    ``dh_chains``: chains whose DH tables were round-tripped; ``dh_mimic``: chains with mimic joints (no DH
    table); ``dh_worst_error``: largest FK difference of from_dh(to_dh(chain)) over both conventions;
    ``dh_failed``: tips whose round trip exceeded ``tol``; ``refused_chains``: tip → reason; ``failed_chains``: tip → worst error for chains over ``tol``
    (inf for a NaN); ``fixed_leaves``: leaves with no moving joint between them and the base (no chain);
    ``reason``: why the whole robot was refused (None if it was read); ``notes``: facts worth knowing.
    """

    robot: str
    leaves: int = 0
    chains: int = 0
    passed: int = 0
    max_dof: int = 0
    worst_error: float = 0.0
    worst_yourdfpy: float = 0.0
    dh_chains: int = 0
    dh_mimic: int = 0
    dh_worst_error: float = 0.0
    seconds: float = 0.0
    refused_chains: dict[str, str] = field(default_factory=dict)
    failed_chains: dict[str, float] = field(default_factory=dict)
    dh_failed: dict[str, float] = field(default_factory=dict)
    fixed_leaves: list[str] = field(default_factory=list)
    reason: str | None = None
    notes: list[str] = field(default_factory=list)


def sweep_robot(name: str, *, samples: int = DEFAULT_SWEEP_SAMPLES, seed: int = 0, tol: float = DEFAULT_TOL) -> RobotSweep:
    """Convert and validate every base → leaf chain of the example-robot-data robot ``name``."""
    start = time.perf_counter()
    result = RobotSweep(name)
    try:
        robot = open_robot(name)
        urdf = open_urdf(robot.source.urdf_path)
    except (UrdfkinError, ValueError, RuntimeError, OSError) as err:
        result.reason = f"{type(err).__name__}: {err}"
        result.seconds = time.perf_counter() - start
        return result
    if robot.document.ignored_mimics:
        result.notes.append(f"{len(robot.document.ignored_mimics)} `<mimic>` ignored (e.g. "
                            f"{robot.document.ignored_mimics[0][0]}: {robot.document.ignored_mimics[0][1]})")
    if robot.check_mimic_problem:
        result.notes.append(f"compared with Pinocchio without mimic support ({first_line(robot.check_mimic_problem)})")
    if robot.source.free_flyer:
        result.notes.append("free-flyer root")
    leaves = robot.leaves()
    result.leaves = len(leaves)
    for tip in leaves:
        if not _has_moving_joint(robot, tip):
            result.fixed_leaves.append(tip)
            continue
        try:
            loaded = robot.chain(tip)
        except UrdfkinError as err:
            result.refused_chains[tip] = f"{type(err).__name__}: {err}"
            continue
        report = validate(loaded, samples=samples, seed=seed, tol=tol, yourdfpy_urdf=urdf)
        result.chains += 1
        result.max_dof = max(result.max_dof, report.n)
        result.worst_error = worst_error(result.worst_error, report.pinocchio_max_error)  # NaN → inf
        result.worst_yourdfpy = worst_error(result.worst_yourdfpy, report.yourdfpy_max_error)
        if report.passed:
            result.passed += 1
        else:
            result.failed_chains[tip] = report.max_error
        _sweep_dh(result, tip, loaded.chain, seed, tol)
    if result.fixed_leaves:
        result.notes.append(f"{len(result.fixed_leaves)} leaves fixed to the base (no chain)")
    result.seconds = time.perf_counter() - start
    return result


def _sweep_dh(result: RobotSweep, tip: str, chain, seed: int, tol: float) -> None:
    """Round-trip the DH tables of one chain into ``result`` (a mimic chain is only counted)."""
    try:
        error = round_trip_error(chain, seed=seed)
    except InvalidInputError:
        if chain.m == chain.n and all(abs(mu) == 1 for mu in chain.coupling.multiplier):
            raise  # only mimic couplings (shared or scaled variables) may stop a DH table here
        result.dh_mimic += 1
        return
    result.dh_chains += 1
    result.dh_worst_error = worst_error(result.dh_worst_error, error)
    if not error < tol:
        result.dh_failed[tip] = error


def _has_moving_joint(robot: RobotModel, tip: str) -> bool:
    """Whether a 1-dof joint lies between the default base of ``tip`` and the leaf link ``tip``."""
    base = robot.default_base(tip)
    path = convert.path_between(robot.document, robot.name, base, tip)
    return any(j.type in ONE_DOF_TYPES for j in path)


def sweep(names=None, *, samples: int = DEFAULT_SWEEP_SAMPLES, seed: int = 0, tol: float = DEFAULT_TOL,
          progress=None) -> list[RobotSweep]:
    """:func:`sweep_robot` for each name; without names: every example-robot-data URDF robot, then
    one refused entry per example-robot-data name that has no URDF (SDF-only loaders)."""
    everything = names is None
    names = example_robot_names() if everything else list(names)
    results = []
    for k, name in enumerate(names):
        if progress is not None:
            progress(f"[{k + 1}/{len(names)}] {name}")
        results.append(sweep_robot(name, samples=samples, seed=seed, tol=tol))
    if everything:
        for name, reason in sorted(example_robot_unmapped().items()):
            results.append(RobotSweep(name, reason=reason))
    return results


def summary(results: list[RobotSweep]) -> dict:
    """Totals: robots read, chains, chains passed, worst errors, refused robots and chains, seconds."""
    read = [r for r in results if r.reason is None]
    return {
        "robots": len(results),
        "robots_read": len(read),
        "chains": sum(r.chains for r in read),
        "chains_passed": sum(r.passed for r in read),
        "chains_refused": sum(len(r.refused_chains) for r in read),
        "worst_error": worst_error(*(r.worst_error for r in read)),
        "worst_yourdfpy": worst_error(*(r.worst_yourdfpy for r in read)),
        "dh_chains": sum(r.dh_chains for r in read),
        "dh_passed": sum(r.dh_chains - len(r.dh_failed) for r in read),
        "dh_mimic": sum(r.dh_mimic for r in read),
        "dh_worst_error": worst_error(*(r.dh_worst_error for r in read)),
        "refused_robots": {r.robot: r.reason for r in results if r.reason is not None},
        "seconds": sum(r.seconds for r in results),
    }


def _seconds(x: float) -> str:
    """A duration for the summary line: three significant digits (0.0412 s, 12.3 s)."""
    return f"{x:.3g} s"


def _fmt(x: float) -> str:
    return "0" if x == 0 else f"{x:.1e}"


def _dh_cell(r: RobotSweep) -> str:
    """The DH column: worst round-trip error, and how many chains had no DH table (mimic)."""
    if not r.dh_chains:
        return f"{r.dh_mimic} mimic" if r.dh_mimic else "–"
    return _fmt(r.dh_worst_error) + (f" ({r.dh_mimic} mimic)" if r.dh_mimic else "")


def markdown_table(results: list[RobotSweep], *, samples: int, seed: int, tol: float) -> str:
    """The docs page: totals, one row per robot, refused robots and chains with their reasons."""
    s = summary(results)
    lines = [
        "# example-robot-data sweep",
        "",
        "Generated by `python -m urdfkin.model.sweep --markdown docs/robots.md`; do not edit by hand.",
        "",
        f"Every base → leaf chain (base: the URDF root link, or the link below a floating root joint; tip: "
        f"each leaf link with a moving joint between it and the base) of every example-robot-data "
        f"robot, converted by `urdfkin.load` and compared with Pinocchio (FK, space/body/world-aligned "
        f"Jacobians) at {samples} random configurations per chain (seed {seed}; every other joint, free flyer "
        f"included, random too) and with an independent yourdfpy reading. Tolerance {tol:g}.",
        "",
        f"DH round trip: each chain's DH table (`urdfkin.to_dh`, standard and modified conventions) turned "
        f"back into a chain (`urdfkin.from_dh`) and compared with it at q = 0 and {ROUND_TRIP_SAMPLES} random "
        f"configurations (largest FK difference); chains whose mimic joints share or scale a variable have no "
        f"DH table and are counted apart.",
        "",
        f"**{s['robots_read']} robots read, {s['chains']} chains, {s['chains_passed']} agree within {tol:g}; "
        f"worst error against Pinocchio {_fmt(s['worst_error'])}, against yourdfpy {_fmt(s['worst_yourdfpy'])}.** "
        f"{len(s['refused_robots'])} robot(s) and {s['chains_refused']} chain(s) refused (below). "
        f"**DH round trip: {s['dh_passed']} of {s['dh_chains']} chains within {tol:g}, worst "
        f"{_fmt(s['dh_worst_error'])}; {s['dh_mimic']} mimic chain(s) without a DH table.**",
        "",
        "| robot | chains | agree | max dof | worst error (Pinocchio) | worst error (yourdfpy) | DH round trip | notes |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |",
    ]
    for r in results:
        if r.reason is None:
            notes = "; ".join(r.notes).replace("|", "\\|")
            lines.append(f"| {r.robot} | {r.chains} | {r.passed} | {r.max_dof} | {_fmt(r.worst_error)} | "
                         f"{_fmt(r.worst_yourdfpy)} | {_dh_cell(r)} | {notes} |")
    lines += ["", "## Refused robots", ""]
    lines += [f"- **{name}**: {reason}" for name, reason in s["refused_robots"].items()] or ["None."]
    lines += ["", "## Refused or disagreeing chains", ""]
    rows = [f"- **{r.robot}** → `{tip}`: {why}" for r in results for tip, why in r.refused_chains.items()]
    rows += [f"- **{r.robot}** → `{tip}`: error {_fmt(err)} over tolerance" for r in results
             for tip, err in r.failed_chains.items()]
    rows += [f"- **{r.robot}** → `{tip}`: DH round trip error {_fmt(err)} over tolerance" for r in results
             for tip, err in r.dh_failed.items()]
    lines += rows or ["None."]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m urdfkin.model.sweep", description=__doc__.splitlines()[0])
    parser.add_argument("robots", nargs="*", help="example-robot-data names (default: all)")
    parser.add_argument("--samples", type=int, default=DEFAULT_SWEEP_SAMPLES)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--tol", type=float, default=DEFAULT_TOL)
    parser.add_argument("--markdown", metavar="PATH", help="write the Markdown table to PATH")
    parser.add_argument("--json", action="store_true", help="print the per-robot results as JSON")
    args = parser.parse_args(argv)
    results = sweep(args.robots or None, samples=args.samples, seed=args.seed, tol=args.tol,
                    progress=lambda m: print(m, file=sys.stderr, flush=True))
    if args.markdown:
        with open(args.markdown, "w", encoding="utf-8") as f:
            f.write(markdown_table(results, samples=args.samples, seed=args.seed, tol=args.tol))
    s = summary(results)
    if args.json:
        print(json.dumps(jsonable({"summary": s, "robots": [asdict(r) for r in results]}), indent=2))
    else:
        print(f"{s['robots_read']} robots, {s['chains']} chains, {s['chains_passed']} agree; worst error "
              f"{s['worst_error']:.2e} (Pinocchio), {s['worst_yourdfpy']:.2e} (yourdfpy); "
              f"{len(s['refused_robots'])} robots and {s['chains_refused']} chains refused; DH round trip "
              f"{s['dh_passed']}/{s['dh_chains']} within {args.tol:g} (worst {s['dh_worst_error']:.2e}, "
              f"{s['dh_mimic']} mimic); {_seconds(s['seconds'])}")
    return 0 if s["chains"] == s["chains_passed"] and s["dh_chains"] == s["dh_passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
