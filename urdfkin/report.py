"""``urdfkin analyze``: a Markdown and a JSON report of one chain of one robot.

Contents: the chain (joints, types, limits, mimic coupling), the screw-axis table (ω, v, axis point,
pitch) in the base frame at θ = 0 (every joint value zero), the axis geometry and kinematic family
(:func:`urdfkin.geometry.describe`), the DH tables in both conventions (:func:`urdfkin.to_dh`, or why
there is none), the home pose M = T_base_tip at θ = 0
and, when a mimic joint has an offset (so q = 0 is not θ = 0), the pose FK(q = 0), the validation against Pinocchio and yourdfpy, the
manipulability and condition number at home and over sampled configurations, and the extent of the
sampled workspace (tip positions).

Manipulability is Yoshikawa's w = √det(J Jᵀ) of the world-aligned Jacobian J (6, n) (tip-origin
velocity and angular velocity; the body Jacobian has the same singular values).  For n < 6 the
6×6 J Jᵀ is always singular, so w is reported as the product of the min(6, n) largest singular
values of J (= √det(J Jᵀ) for n ≥ 6, √det(Jᵀ J) for n ≤ 6).  ``position_yoshikawa`` is the
same with the translational rows only (3, n), in m³ for n ≥ 3; it does not mix meters and radians.
Condition number: largest / smallest of those singular values (inf at a singularity).  The "home"
manipulability row is at q = 0 (every joint variable zero); when q = 0 lies outside the joint limits
(the Panda's joint 4), the report says so, and a "shown" row gives the configuration the page opens
at: q = 0 clipped into the limits (:mod:`urdfkin.viz.shown`).  The page ``report.html`` is interactive
(joint sliders, live tool pose, Jacobian and manipulability, :mod:`urdfkin.viz.interactive`) with the
report's key numbers beside the scene.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from urdfkin import defaults
from urdfkin import dh_extract, dh_table, geometry
from urdfkin.errors import InvalidInputError
from urdfkin.dexterity import SINGULAR_RTOL, manipulability  # noqa: F401 (SINGULAR_RTOL: public here too)
from urdfkin.lie import screws
from urdfkin.model.loading import load_robot
from urdfkin.model.validation import DEFAULT_SAMPLES as DEFAULT_VALIDATION_SAMPLES
from urdfkin.model.validation import DEFAULT_TOL, jsonable, validate
from urdfkin.text import markdown_text as _md
from urdfkin.wording import counted
from urdfkin.viz.shown import describe

DEFAULT_OUT_DIR = defaults.ANALYSIS_OUT_DIR
DEFAULT_ROBOT = defaults.ANALYSIS_ROBOT
DEFAULT_ANALYSIS_SAMPLES = defaults.ANALYSIS_SAMPLES
PROGRESS_EVERY = 250
"""Configurations between two progress messages while sampling."""
ROUND_OFF_ULPS = 64
"""report.md prints a screw-axis, pose or workspace entry as 0 when it is within this many units of
round-off (eps · the chain's largest screw-axis or home entry, at least 1) of 0: 2.22e-16 and 1.97e-31
are noise of the URDF's rpy → matrix products, not geometry. report.json keeps the values as computed."""

REPORT_MD, REPORT_JSON = "report.md", "report.json"
REPORT_HTML = "report.html"


def _dh_tables(chain) -> dict:
    """{"standard": table, "modified": table} (:meth:`DHTable.to_dict`, radians), or {"error": why not}."""
    try:
        return {c: dh_extract.to_dh(chain, c).to_dict() for c in ("standard", "modified")}
    except InvalidInputError as exc:
        return {"error": str(exc)}


def _stats(x: np.ndarray) -> dict:
    finite = x[np.isfinite(x)]
    return {
        "min": float(np.min(x)) if x.size else None,
        "mean": float(np.mean(finite)) if finite.size else None,
        "median": float(np.median(x)) if x.size else None,
        "max": float(np.max(x)) if x.size else None,
    }


def _dexterity(chain, qs: np.ndarray, progress) -> dict:
    """Manipulability, condition numbers and tip positions over configurations qs (N, n)."""
    w, c, wp, cp, tips = [], [], [], [], []
    for start in range(0, len(qs), PROGRESS_EVERY):
        block = qs[start:start + PROGRESS_EVERY]
        J = chain.jacobian(block, "world_aligned")
        a, b = manipulability(J)
        ap, bp = manipulability(J[..., 3:, :])
        w.append(a), c.append(b), wp.append(ap), cp.append(bp)
        tips.append(chain.fk(block)[..., :3, 3])
        if progress is not None:
            progress(f"sampled {min(start + PROGRESS_EVERY, len(qs))}/{len(qs)} configurations")
    cat = np.concatenate
    return {"w": cat(w), "cond": cat(c), "wp": cat(wp), "condp": cat(cp), "tips": cat(tips).reshape(-1, 3)}


def analyze(robot=DEFAULT_ROBOT, tip: str | None = None, *, base: str | None = None, locked=None,
            out_dir=DEFAULT_OUT_DIR, samples: int = DEFAULT_ANALYSIS_SAMPLES, seed: int = 0,
            validation_samples: int = DEFAULT_VALIDATION_SAMPLES, tol: float = DEFAULT_TOL,
            progress=None, html: bool = True, interactive: bool = True) -> dict:
    """Analyse the chain base → tip of ``robot`` and write ``report.md``, ``report.json`` and (with
    ``html``) the self-contained Meshcat page ``report.html`` to ``out_dir``.

    Args:
        robot, tip, base, locked: as for :func:`urdfkin.load`.
        samples: random configurations (within the limits) for manipulability and workspace.
        validation_samples, tol: passed to :func:`urdfkin.validate`.
        progress: called with one-line messages on the way (or None).
        html: also write the Meshcat page (meshes that cannot be used safely are left out, with a warning).
        interactive: the page has joint sliders and the report's key numbers (else a static picture).

    Returns:
        The report as a JSON-ready dict; ``files`` lists the paths written.
    """
    say = progress if progress is not None else (lambda message: None)
    say(f"loading {robot}")
    loaded = load_robot(robot, tip, base=base, locked=locked)
    chain = loaded.chain
    say(f"validating {chain.base} → {chain.tip} against Pinocchio and yourdfpy ({counted(validation_samples, 'configuration')})")
    check = validate(loaded, samples=validation_samples, seed=seed, tol=tol)
    say(f"sampling {counted(samples, 'configuration')}")
    qs = chain.sample(int(samples), np.random.default_rng(seed))
    home = _dexterity(chain, np.zeros((1, chain.n)), None)
    shown = describe(chain)  # what the page opens at: q = 0 clipped into the limits
    at_shown = _dexterity(chain, shown.q[None, :], None)
    sampled = _dexterity(chain, qs, progress)
    specs = {j.name: j for j in loaded.robot.document.joints}
    S = chain.screw_axes
    report = {
        "robot": chain.name,
        "urdf": str(loaded.robot.source.urdf_path),
        "kind": loaded.robot.source.kind,
        "base": chain.base,
        "tip": chain.tip,
        "n": chain.n,
        "units": {"length": "m", "angle": "rad", "q": ["m" if k == "P" else "rad" for k in chain.joint_types]},
        "locked": dict(chain.locked),
        "joints": [
            {"name": name, "urdf_type": specs[name].type, "type": kind, "lower": lo, "upper": hi,
             "factors": [f for f, i in zip(chain.factor_names, chain.coupling.variable_index) if i == k]}
            for k, (name, kind, lo, hi) in enumerate(zip(chain.joint_names, chain.joint_types, chain.lower, chain.upper))
        ],
        "screw_axes": [
            {"factor": f, "variable": chain.joint_names[i], "multiplier": mu, "offset": off,
             "omega": s[:3], "v": s[3:], "axis_point": None if np.any(np.isnan(p)) else p, "pitch": h}
            for f, i, mu, off, s, p, h in zip(chain.factor_names, chain.coupling.variable_index, chain.coupling.multiplier,
                                              chain.coupling.offset, S, screws.axis_point(S), screws.pitch(S))
        ],
        "geometry": geometry.describe(chain).to_dict(),
        "dh": _dh_tables(chain),
        "home": chain.home,
        # T_base_tip at q = 0: differs from the home pose when a mimic joint has an offset (θ = offset there)
        "fk_q0": chain.fk(np.zeros(chain.n)) if np.any(chain.coupling.offset != 0) else None,
        "validation": check.to_dict(),
        "shown": {**shown.to_dict(), "sentence": shown.sentence(chain)},
        "manipulability": {
            "jacobian": "world_aligned",
            "home": {"yoshikawa": home["w"][0], "condition": home["cond"][0],
                     "position_yoshikawa": home["wp"][0], "position_condition": home["condp"][0]},
            "shown": {"yoshikawa": at_shown["w"][0], "condition": at_shown["cond"][0],
                      "position_yoshikawa": at_shown["wp"][0], "position_condition": at_shown["condp"][0]},
            "sampled": {"samples": int(samples), "seed": int(seed), "yoshikawa": _stats(sampled["w"]),
                        "condition": _stats(sampled["cond"]), "position_yoshikawa": _stats(sampled["wp"]),
                        "position_condition": _stats(sampled["condp"])},
        },
        "workspace": {
            "samples": int(samples),
            "min": sampled["tips"].min(axis=0) if len(qs) else None,
            "max": sampled["tips"].max(axis=0) if len(qs) else None,
            "max_reach": float(np.max(np.linalg.norm(sampled["tips"], axis=1))) if len(qs) else None,
        },
    }
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    md, js, page = out / REPORT_MD, out / REPORT_JSON, out / REPORT_HTML
    if html:
        say(f"sampling the workspace cloud of the page ({defaults.ANALYSIS_MAP_SAMPLES} configurations)")
        cloud, report["page_workspace"] = _workspace_cloud(chain, seed)
        say(f"writing the Meshcat page {page}")
        from urdfkin.viz import export_html

        from urdfkin.viz.limits import ExportLimitError

        try:
            exported = export_html(chain, page, on_mesh_error="skip", title=f"{chain.name}: {chain.base} → {chain.tip}",
                                   interactive=interactive, summary=key_numbers(jsonable(report)) if interactive else None,
                                   overlay=cloud["commands"], frame_points=cloud["frame"])
            report["page"] = {"file": str(page), "bytes": exported.bytes, "warnings": list(exported.warnings),
                              "interactive": bool(interactive)}
        except ExportLimitError as exc:  # the page is optional: the report is still written
            say(f"no page: {exc}")
            report["page"] = {"file": None, "bytes": 0, "warnings": [], "error": str(exc)}
            html = False
    report["files"] = [str(md), str(js)] + ([str(page)] if html else [])
    report = jsonable(report)
    from urdfkin.viz.html_export import write_atomic

    write_atomic(js, [json.dumps(report, indent=2, allow_nan=False) + "\n"])
    write_atomic(md, [markdown(report)])
    say("wrote " + ", ".join(report["files"]))
    return report


def key_numbers(r: dict) -> list[tuple[str, str]]:
    """(label, value) pairs of a report dict (JSON-ready): what the interactive page shows beside the scene."""
    v, m, w = r["validation"], r["manipulability"], r["workspace"]
    errors = [v[k] for k in ("fk_position_max_error", "fk_rotation_max_error", "jacobian_space_max_error",
                             "jacobian_body_max_error", "jacobian_world_aligned_max_error")]
    worst = None if any(e is None for e in errors) else max(errors)
    types = "".join(j["type"] for j in r["joints"])
    rows = [("chain", f"{r['base']} → {r['tip']}, {r['n']} joints {types}"),
            ("validation", f"{'passed' if v['passed'] else 'FAILED'}: max error {_err(worst)} over {v['samples']} "
                           f"configurations (tol {v['tol']:g})"),
            ("q = 0", "within the joint limits" if r["shown"]["zero_within_limits"] else "OUTSIDE the joint limits"),
            ("w at q = 0", _num(m["home"]["yoshikawa"])),
            ("w at home", _num(m["shown"]["yoshikawa"])),
            (f"w median of {m['sampled']['samples']}", _num(m["sampled"]["yoshikawa"]["median"])),
            ("condition median", _num(m["sampled"]["condition"]["median"], 2))]
    if w["min"] is not None:
        rows += [("reach (max |p|)", f"{_num(w['max_reach'])} m"),
                 ("workspace x, y, z", ", ".join(f"[{_num(a, 3)}, {_num(b, 3)}]" for a, b in zip(w["min"], w["max"])) + " m")]
    return rows


def _workspace_cloud(chain, seed: int) -> tuple[dict, dict]:
    """The page's workspace point cloud (urdfkin.workspace, numpy reference: no compile wait) and its
    summary for the report."""
    from urdfkin.workspace import page as cloud_page
    from urdfkin.workspace.grid import voxel_across
    from urdfkin.workspace.run import workspace_map

    voxel = voxel_across(chain, defaults.ANALYSIS_MAP_VOXELS_ACROSS)
    result = workspace_map(chain, defaults.ANALYSIS_MAP_SAMPLES, voxel, seed=seed, compiled=False,
                           singularity_starts=0)
    vmap = result.map
    _, _, colour = cloud_page.cloud_values(vmap)
    summary = {"samples": defaults.ANALYSIS_MAP_SAMPLES, "voxel": voxel, "reached_voxels": int(np.count_nonzero(vmap.counts)),
               "coloured_by": colour}
    return {"commands": cloud_page.cloud_commands(vmap), "frame": cloud_page.frame_points(vmap)}, summary


def _num(x, digits: int = 4, unbounded: str = "∞", zero_below: float = 0.0, small: bool = True) -> str:
    """A number for the Markdown tables; ``None`` (JSON's stand-in for an infinite value) is ``unbounded``;
    ``|x| <= zero_below`` (round-off, see ROUND_OFF_ULPS) is 0; other values too small for ``digits``
    decimals in e-notation with ``small``, else rounded (never "-0.0000")."""
    if x is None:
        return unbounded
    x = float(x)
    x = 0.0 if abs(x) <= zero_below else x + 0.0  # + 0.0: no "-0.0000"
    if small and x != 0 and round(x, digits) == 0:
        return f"{x:.2e}"
    return f"{round(x, digits) + 0.0:.{digits}f}"


def _vec(v, zero_below: float = 0.0) -> str:
    return "—" if v is None else "(" + ", ".join(_num(c, zero_below=zero_below) for c in v) + ")"


def _matrix_lines(T, zero_below: float) -> list[str]:
    """Rows of a 4×4 pose, 6 decimals, round-off printed as 0 (never "-0.000000")."""
    return ["  ".join(_num(c, 6, zero_below=zero_below, small=False).rjust(10) for c in row) for row in T]


def round_off(r: dict) -> float:
    """The round-off level of a report's geometry [m or unitless]: ROUND_OFF_ULPS · eps · the largest
    |entry| of its screw axes and home pose (at least 1)."""
    entries = [abs(c) for s in r["screw_axes"] for c in s["omega"] + s["v"]] + [abs(c) for row in r["home"] for c in row]
    return ROUND_OFF_ULPS * float(np.finfo(float).eps) * max([1.0] + entries)


def _coupled(r: dict) -> bool:
    """Whether a factor is not simply its own joint variable (mimic joints): only then does report.md
    show the factor → variable map, instead of repeating each joint name."""
    return any(s["factor"] != s["variable"] or s["multiplier"] != 1 or s["offset"] != 0 for s in r["screw_axes"])


def _err(x) -> str:
    return "∞" if x is None else f"{x:.1e}"


def markdown(r: dict) -> str:
    """The Markdown page of a report dict made by :func:`analyze`."""
    v, m, w = r["validation"], r["manipulability"], r["workspace"]
    lines = [f"# {_md(r['robot'])}: {_md(r['base'])} → {_md(r['tip'])}", "", f"URDF: {_md(r['urdf'])} ({r['kind']}); "
             f"{counted(r['n'], 'joint variable')}; units m, rad."]
    if r["locked"]:
        lines.append("Locked: " + ", ".join(f"{_md(k)} = {val}" for k, val in r["locked"].items()) + ".")
    tiny, coupled = round_off(r), _coupled(r)
    lines += ["", "## Joints", ""]
    lines += (["| joint | URDF type | type | lower | upper | factors |", "| --- | --- | --- | ---: | ---: | --- |"] if coupled
              else ["| joint | URDF type | type | lower | upper |", "| --- | --- | --- | ---: | ---: |"])
    for j in r["joints"]:
        unit = "m" if j["type"] == "P" else "rad"
        lines.append(f"| {_md(j['name'])} | {j['urdf_type']} | {j['type']} | {_num(j['lower'], unbounded='−∞')} {unit} | "
                     f"{_num(j['upper'])} {unit} |" + (f" {', '.join(map(_md, j['factors']))} |" if coupled else ""))
    if not r["shown"]["zero_within_limits"]:
        lines += ["", f"q = 0 (every joint variable zero) is **outside the joint limits**; the page opens at q = 0 clipped "
                  f"into the limits ({', '.join(map(_md, r['shown']['clipped']))} at a limit)."]
    lines += ["", "## Screw axes (base frame, at θ = 0 (every joint value zero))", "",
              "ξ = (ω, v); revolute: v = p × ω for any point p on the axis; axis point: the one nearest the base origin.", ""]
    lines += (["| factor | variable | θ = a·q + b | ω | v | axis point | pitch |", "| --- | --- | --- | --- | --- | --- | ---: |"]
              if coupled else ["| joint | ω | v | axis point | pitch |", "| --- | --- | --- | --- | ---: |"])
    for s in r["screw_axes"]:
        pitch = "∞ (prismatic)" if s["pitch"] is None else _num(s["pitch"], zero_below=tiny)
        coupling = f" {_md(s['variable'])} | {_num(s['multiplier'], 3)}·q + {_num(s['offset'], 3)} |" if coupled else ""
        lines.append(f"| {_md(s['factor'])} |{coupling} {_vec(s['omega'], tiny)} | {_vec(s['v'], tiny)} | "
                     f"{_vec(s['axis_point'], tiny)} | {pitch} |")
    lines += ["", "## Axis geometry (base frame, at θ = 0)", "", geometry.markdown(r["geometry"])]
    lines += ["", "## Denavit–Hartenberg tables", ""]
    if "error" in r["dh"]:
        lines.append(f"No DH table: {_md(r['dh']['error'])}")
    else:
        lines += ["Extracted from the screw axes (`urdfkin.to_dh`; conventions in `urdfkin.dh_extract`): "
                  "`urdfkin.from_dh(params, convention, joint_types, base, tool)` has this chain's FK.", ""]
        lines += [dh_table.markdown(r["dh"]["standard"]), "", dh_table.markdown(r["dh"]["modified"])]
    lines += ["", "## Home pose M = T_base_tip at θ = 0 (every joint value zero)", "", "```"]
    lines += _matrix_lines(r["home"], tiny)
    lines += ["```"]
    if r.get("fk_q0") is not None:
        lines += ["", "## Pose at q = 0: FK(q = 0)", "",
                  "A mimic joint has an offset, so at q = 0 its angle is θ = offset, not 0: the pose there is", "", "```"]
        lines += _matrix_lines(r["fk_q0"], tiny)
        lines += ["```"]
    lines += ["", "## Validation", "",
              f"{counted(v['samples'], 'random configuration')} (seed {v['seed']}), tolerance {v['tol']:g} relative to the "
              f"chain's length scale L = {_err(v['length_scale'])} m (its reach at those configurations: "
              f"positions within {_err(v['position_tol'])} m, rotations within {v['tol']:g}); worst relative "
              f"error {_err(v['max_relative_error'])}: **{'passed' if v['passed'] else 'FAILED'}**.", "",
              "| quantity | max abs error |", "| --- | ---: |",
              f"| FK position (Pinocchio framesForwardKinematics) | {_err(v['fk_position_max_error'])} |",
              f"| FK rotation | {_err(v['fk_rotation_max_error'])} |",
              f"| space Jacobian (Pinocchio WORLD) | {_err(v['jacobian_space_max_error'])} |",
              f"| body Jacobian (LOCAL) | {_err(v['jacobian_body_max_error'])} |",
              f"| world-aligned Jacobian (LOCAL_WORLD_ALIGNED) | {_err(v['jacobian_world_aligned_max_error'])} |",
              f"| yourdfpy reading (screw axes, home, limits, coupling) | {_err(v['yourdfpy_max_error'])} |"]
    lines += [f"- yourdfpy: {p}" for p in v["yourdfpy_problems"]]
    if v.get("pinocchio_mimic") is False:
        lines.append(f"- Pinocchio could not be built with mimic support ({v['pinocchio_mimic_problem']}); "
                     "mimic joints were written into its q by their multiplier and offset.")
    h, s = m["home"], m["sampled"]
    lines += ["", "## Manipulability", "",
              "Yoshikawa's w (product of the min(6, n) largest singular values of the world-aligned Jacobian; "
              "= √det(J Jᵀ) for n ≥ 6) and the condition number σmax/σmin; \"position\": the 3 translational rows only.", "",
              "| | w | condition | position w | position condition |", "| --- | ---: | ---: | ---: | ---: |",
              f"| q = 0 (every joint variable zero) | {_num(h['yoshikawa'])} | {_num(h['condition'], 2)} | {_num(h['position_yoshikawa'])} | "
              f"{_num(h['position_condition'], 2)} |"]
    if r["shown"]["how"] != "q = 0":
        sh = m["shown"]
        lines.append(f"| shown: q = 0 clipped into the limits | {_num(sh['yoshikawa'])} | {_num(sh['condition'], 2)} | "
                     f"{_num(sh['position_yoshikawa'])} | {_num(sh['position_condition'], 2)} |")
    for stat in ("min", "median", "mean", "max"):
        lines.append(f"| {stat} over {counted(s['samples'], 'sample')} | {_num(s['yoshikawa'][stat])} | {_num(s['condition'][stat], 2)} | "
                     f"{_num(s['position_yoshikawa'][stat])} | {_num(s['position_condition'][stat], 2)} |")
    if w["min"] is not None:
        lines += ["", "## Sampled workspace", "",
                  f"Tip positions over {counted(w['samples'], 'configuration')} within the limits (base frame, m):", ""]
        lines += [f"- {axis} ∈ [{_num(lo, zero_below=tiny)}, {_num(hi, zero_below=tiny)}]"
                  for axis, lo, hi in zip("xyz", w["min"], w["max"])]
        lines.append(f"- largest distance from the base origin: {_num(w['max_reach'])}")
    if r.get("page", {}).get("error"):
        lines += ["", "## Picture", "", f"No page was written: {_md(r['page']['error'])}"]
    elif r.get("page"):
        if r["page"].get("interactive"):
            what = ("an interactive, self-contained Meshcat page (opens offline): joint sliders move the robot, its "
                    "screw axes and tool frame, with the tool pose, the space Jacobian and the manipulability computed "
                    "live in the page, and this report's key numbers beside the scene; `report.html#q=v1,v2,…` "
                    "(radians/metres) opens at a configuration.")
        else:
            what = "a self-contained Meshcat page (opens offline) with the robot, its base and tip frames and every screw axis."
        lines += ["", "## Picture", "", f"[report.html](report.html): {what}", "", _md(r["shown"]["sentence"])]
        cloud = r.get("page_workspace")
        if cloud:
            lines.append(f"The page also shows the workspace: the {cloud['reached_voxels']} voxels of {_num(cloud['voxel'])} m "
                         f"reached by {cloud['samples']} random configurations, coloured by the best {cloud['coloured_by']} "
                         "seen in each (viridis: dark low, yellow high; `urdfkin workspace` makes the full map).")
        lines += [f"- left out: {_md(warning)}" for warning in r["page"]["warnings"]]
    return "\n".join(lines) + "\n"
