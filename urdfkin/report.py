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
manipulability row is at q = 0 (every joint variable zero).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from urdfkin import defaults
from urdfkin import dh_extract, dh_table, geometry
from urdfkin.errors import InvalidInputError
from urdfkin.lie import screws
from urdfkin.model.loading import load_robot
from urdfkin.model.validation import DEFAULT_SAMPLES as DEFAULT_VALIDATION_SAMPLES
from urdfkin.model.validation import DEFAULT_TOL, jsonable, validate
from urdfkin.text import markdown_text as _md

DEFAULT_OUT_DIR = defaults.ANALYSIS_OUT_DIR
DEFAULT_ROBOT = defaults.ANALYSIS_ROBOT
DEFAULT_ANALYSIS_SAMPLES = defaults.ANALYSIS_SAMPLES
PROGRESS_EVERY = 250
"""Configurations between two progress messages while sampling."""
SINGULAR_RTOL = 1e-12
"""A singular value below this fraction of the largest one counts as 0 (a singular configuration)."""

REPORT_MD, REPORT_JSON = "report.md", "report.json"
REPORT_HTML = "report.html"


def manipulability(J) -> tuple[np.ndarray, np.ndarray]:
    """Yoshikawa's measure and the condition number of Jacobians J (..., r, n): products and ratios of
    the min(r, n) largest singular values, shapes (...) each.  Singular values below SINGULAR_RTOL
    times the largest count as 0 (w = 0, condition inf); also for n = 0."""
    J = np.asarray(J, dtype=float)
    k = min(J.shape[-2], J.shape[-1])
    if k == 0:
        return np.zeros(J.shape[:-2]), np.full(J.shape[:-2], np.inf)
    s = np.linalg.svd(J, compute_uv=False)[..., :k]
    s = np.where(s > SINGULAR_RTOL * s[..., :1], s, 0.0)  # rounding noise at a singularity is 0
    cond = np.where(s[..., -1] > 0, s[..., 0] / np.where(s[..., -1] > 0, s[..., -1], 1.0), np.inf)
    return np.prod(s, axis=-1), cond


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
            progress=None, html: bool = True) -> dict:
    """Analyse the chain base → tip of ``robot`` and write ``report.md``, ``report.json`` and (with
    ``html``) the self-contained Meshcat page ``report.html`` to ``out_dir``.

    Args:
        robot, tip, base, locked: as for :func:`urdfkin.load`.
        samples: random configurations (within the limits) for manipulability and workspace.
        validation_samples, tol: passed to :func:`urdfkin.validate`.
        progress: called with one-line messages on the way (or None).
        html: also write the Meshcat page (meshes that cannot be used safely are left out, with a warning).

    Returns:
        The report as a JSON-ready dict; ``files`` lists the paths written.
    """
    say = progress if progress is not None else (lambda message: None)
    say(f"loading {robot}")
    loaded = load_robot(robot, tip, base=base, locked=locked)
    chain = loaded.chain
    say(f"validating {chain.base} → {chain.tip} against Pinocchio and yourdfpy ({validation_samples} configurations)")
    check = validate(loaded, samples=validation_samples, seed=seed, tol=tol)
    say(f"sampling {samples} configurations")
    qs = chain.sample(int(samples), np.random.default_rng(seed))
    home = _dexterity(chain, np.zeros((1, chain.n)), None)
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
        "manipulability": {
            "jacobian": "world_aligned",
            "home": {"yoshikawa": home["w"][0], "condition": home["cond"][0],
                     "position_yoshikawa": home["wp"][0], "position_condition": home["condp"][0]},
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
        say(f"writing the Meshcat page {page}")
        from urdfkin.viz import export_html

        from urdfkin.viz.limits import ExportLimitError

        try:
            exported = export_html(robot, page, tip=chain.tip, base=chain.base, locked=locked or None,
                                   on_mesh_error="skip", title=f"{chain.name}: {chain.base} → {chain.tip}")
            report["page"] = {"file": str(page), "bytes": exported.bytes, "warnings": list(exported.warnings)}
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


def _num(x, digits: int = 4, unbounded: str = "∞") -> str:
    """A number for the Markdown tables; ``None`` (JSON's stand-in for an infinite value) is ``unbounded``."""
    if x is None:
        return unbounded
    x = float(x) + 0.0  # no "-0.0000"
    return f"{x:.{digits}f}" if abs(x) >= 10 ** -digits or x == 0 else f"{x:.2e}"


def _vec(v) -> str:
    return "—" if v is None else "(" + ", ".join(_num(c) for c in v) + ")"


def _err(x) -> str:
    return "∞" if x is None else f"{x:.1e}"


def markdown(r: dict) -> str:
    """The Markdown page of a report dict made by :func:`analyze`."""
    v, m, w = r["validation"], r["manipulability"], r["workspace"]
    lines = [f"# {_md(r['robot'])}: {_md(r['base'])} → {_md(r['tip'])}", "", f"URDF: {_md(r['urdf'])} ({r['kind']}); "
             f"{r['n']} joint variables; units m, rad."]
    if r["locked"]:
        lines.append("Locked: " + ", ".join(f"{_md(k)} = {val}" for k, val in r["locked"].items()) + ".")
    lines += ["", "## Joints", "", "| joint | URDF type | type | lower | upper | factors |", "| --- | --- | --- | ---: | ---: | --- |"]
    for j in r["joints"]:
        lines.append(f"| {_md(j['name'])} | {j['urdf_type']} | {j['type']} | {_num(j['lower'], unbounded='−∞')} | {_num(j['upper'])} | "
                     f"{', '.join(map(_md, j['factors']))} |")
    lines += ["", "## Screw axes (base frame, at θ = 0 (every joint value zero))", "",
              "ξ = (ω, v); revolute: v = p × ω for any point p on the axis; axis point: the one nearest the base origin.", "",
              "| factor | variable | θ = a·q + b | ω | v | axis point | pitch |", "| --- | --- | --- | --- | --- | --- | ---: |"]
    for s in r["screw_axes"]:
        pitch = "∞ (prismatic)" if s["pitch"] is None else _num(s["pitch"])
        lines.append(f"| {_md(s['factor'])} | {_md(s['variable'])} | {_num(s['multiplier'], 3)}·q + {_num(s['offset'], 3)} | "
                     f"{_vec(s['omega'])} | {_vec(s['v'])} | {_vec(s['axis_point'])} | {pitch} |")
    lines += ["", "## Axis geometry (base frame, at θ = 0)", "", geometry.markdown(r["geometry"])]
    lines += ["", "## Denavit–Hartenberg tables", ""]
    if "error" in r["dh"]:
        lines.append(f"No DH table: {_md(r['dh']['error'])}")
    else:
        lines += ["Extracted from the screw axes (`urdfkin.to_dh`; conventions in `urdfkin.dh_extract`): "
                  "`urdfkin.from_dh(params, convention, joint_types, base, tool)` has this chain's FK.", ""]
        lines += [dh_table.markdown(r["dh"]["standard"]), "", dh_table.markdown(r["dh"]["modified"])]
    lines += ["", "## Home pose M = T_base_tip at θ = 0 (every joint value zero)", "", "```"]
    lines += ["  ".join(f"{c:10.6f}" for c in row) for row in r["home"]]
    lines += ["```"]
    if r.get("fk_q0") is not None:
        lines += ["", "## Pose at q = 0: FK(q = 0)", "",
                  "A mimic joint has an offset, so at q = 0 its angle is θ = offset, not 0: the pose there is", "", "```"]
        lines += ["  ".join(f"{c:10.6f}" for c in row) for row in r["fk_q0"]]
        lines += ["```"]
    lines += ["", "## Validation", "",
              f"{v['samples']} random configurations (seed {v['seed']}), tolerance {v['tol']:g}: "
              f"**{'passed' if v['passed'] else 'FAILED'}**.", "",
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
    for stat in ("min", "median", "mean", "max"):
        lines.append(f"| {stat} over {s['samples']} samples | {_num(s['yoshikawa'][stat])} | {_num(s['condition'][stat], 2)} | "
                     f"{_num(s['position_yoshikawa'][stat])} | {_num(s['position_condition'][stat], 2)} |")
    lines += ["", "## Sampled workspace", "", f"Tip positions over {w['samples']} configurations within the limits "
              "(base frame, m):", "", f"- x ∈ [{_num(w['min'][0])}, {_num(w['max'][0])}]",
              f"- y ∈ [{_num(w['min'][1])}, {_num(w['max'][1])}]", f"- z ∈ [{_num(w['min'][2])}, {_num(w['max'][2])}]",
              f"- largest distance from the base origin: {_num(w['max_reach'])}"] if w["min"] is not None else []
    if r.get("page", {}).get("error"):
        lines += ["", "## Picture", "", f"No page was written: {_md(r['page']['error'])}"]
    elif r.get("page"):
        lines += ["", "## Picture", "", "[report.html](report.html): a self-contained Meshcat page (opens offline) with the "
                  "robot at rest, its base and tip frames and every screw axis."]
        lines += [f"- left out: {_md(warning)}" for warning in r["page"]["warnings"]]
    return "\n".join(lines) + "\n"
