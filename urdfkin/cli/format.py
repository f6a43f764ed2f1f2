"""Text and JSON views of chains and results for the ``urdfkin`` command (no computation here)."""

from __future__ import annotations

import numpy as np

from urdfkin.lie import screws
from urdfkin.wording import counted


SI_UNITS = {"length": "m", "angle": "rad"}
"""Every JSON document is in SI units whatever --deg says (--deg changes what is typed and the text)."""
PLANAR_ROWS_TEXT = ("vx", "vy", "ωz")  # the rows of the tutorial's J(q), Eq. 7.1


def joint_unit(kind: str, degrees: bool = False) -> str:
    """Unit of a joint value: "m" for a prismatic joint ("P"), else "rad" (or "deg" with ``degrees``)."""
    return "m" if kind == "P" else ("deg" if degrees else "rad")


def units(chain=None, **extra) -> dict:
    """The "units" entry of a JSON document: lengths m, angles rad, ``q``: the unit of each joint
    variable of ``chain`` ("rad" revolute, "m" prismatic), plus ``extra`` entries."""
    out = dict(SI_UNITS)
    if chain is not None:
        out["q"] = [joint_unit(k) for k in chain.joint_types]
    out.update(extra)
    return out


def number(x: float, decimals: int = 6) -> str:
    """Fixed-point text of x, rounded first so that round-off never prints as "-0.000000"."""
    return f"{round(float(x), decimals) + 0.0:.{decimals}f}"


def _finite_or_none(values) -> list:
    """JSON has no inf: unbounded limits are written as null."""
    return [float(v) if np.isfinite(v) else None for v in np.asarray(values, dtype=float)]


def chain_info(chain, family: str | None = None, analytic: str | None = None) -> dict:
    """The ``info --json`` document: keys robot, base, tip, joint_names, joint_types, family (the kinematic
    family, :func:`urdfkin.geometry.describe`), analytic_ik (whether method "analytic" solves it,
    :func:`urdfkin.ik.decompose.analytic_support`), screw_axes (rows (ω, v), base frame, q = 0), axis_points,
    pitches, home, lower, upper (null = unbounded)."""
    S = chain.screw_axes
    return {
        "robot": chain.name,
        "base": chain.base,
        "tip": chain.tip,
        "joint_names": list(chain.joint_names),
        "joint_types": chain.joint_types,
        "family": family,
        "analytic_ik": analytic,
        "screw_axes": S.tolist(),
        "axis_points": [None if np.any(np.isnan(p)) else p.tolist() for p in screws.axis_point(S)],
        "pitches": _finite_or_none(screws.pitch(S)),
        "home": chain.home.tolist(),
        "lower": _finite_or_none(chain.lower),
        "upper": _finite_or_none(chain.upper),
        "units": units(chain),
    }


def _fmt(x: float, width: int = 9, decimals: int = 4) -> str:
    if not np.isfinite(x):
        return f"{'-' if x < 0 else ''}inf".rjust(width)
    return f"{round(float(x), decimals) + 0.0:{width}.{decimals}f}"  # + 0.0 turns −0.0 into 0.0


def _matrix(M, decimals: int = 4) -> str:
    return "\n".join("  " + " ".join(_fmt(v, decimals + 5, decimals) for v in row) for row in np.asarray(M))


POSE_DECIMALS = 6
"""Poses print to 6 decimals: pasted back as ``urdfkin ik --pose`` their rotation passes the target check
(urdfkin.ik.targets.RIGID_TOLERANCE = 1e-5; at 4 decimals it often does not)."""


def info_text(chain, family: str | None = None, analytic: str | None = None) -> str:
    lines = [f"robot: {chain.name}", f"chain: {chain.base} -> {chain.tip}, {counted(chain.n, 'joint')}, {chain.joint_types or '(none)'}"]
    if family is not None:
        lines.append(f"family: {family}")
    if analytic is not None:
        lines.append(f"analytic IK: {analytic}")
    lines.append("")
    lines.append(f"{'joint':<24} {'type':<4} {'lower':>9} {'upper':>9}  unit")
    for name, kind, lo, hi in zip(chain.joint_names, chain.joint_types, chain.lower, chain.upper):
        lines.append(f"{name:<24} {kind:<4} {_fmt(lo)} {_fmt(hi)}  {joint_unit(kind)}")
    lines += ["", "screw axes in the base frame with every joint value zero (θ = 0), ξ = (ω, v); v, axis point in m:"]
    lines.append(f"{'factor':<24} {'ωx':>7} {'ωy':>7} {'ωz':>7} {'vx':>9} {'vy':>9} {'vz':>9}   axis point               pitch")
    points, pitches = screws.axis_point(chain.screw_axes), screws.pitch(chain.screw_axes)
    for name, s, p, h in zip(chain.factor_names, chain.screw_axes, points, pitches):
        point = "(prismatic)" if np.any(np.isnan(p)) else "(" + ", ".join(_fmt(c, 0) for c in p) + ")"
        pitch = "inf" if not np.isfinite(h) else f"{h:.4f}"
        lines.append(
            f"{name:<24} " + " ".join(_fmt(c, 7) for c in s[:3]) + " " + " ".join(_fmt(c) for c in s[3:])
            + f"   {point:<24} {pitch}"
        )
    lines += ["", f"home pose T_{chain.base}_{chain.tip} with every joint value zero (θ = 0), translation in m:", _matrix(chain.home, POSE_DECIMALS)]
    if np.any(chain.coupling.offset != 0):  # mimic offsets: q = 0 is not θ = 0
        lines += ["", "pose at q = 0 (mimic offsets applied):", _matrix(chain.fk(np.zeros(chain.n)), POSE_DECIMALS)]
    return "\n".join(lines)


def planar_pose(chain, q):
    """(x, y, θ) for planar chains, else None."""
    from urdfkin.planar import PlanarView, is_planar

    if chain.n == 0 or not is_planar(chain):
        return None
    return PlanarView(chain).pose(q)


def fk_text(T, planar, deg: bool) -> str:
    """The tip pose (translation in m) and, for planar chains, (x, y, θ) with θ's unit (rad, or deg with deg)."""
    text = "tip pose (translation in m):\n" + _matrix(T, POSE_DECIMALS)
    if planar is not None:
        theta = f"{number(np.degrees(planar[2]))} deg" if deg else f"{number(planar[2])} rad"
        text += f"\nplanar (x, y, θ): ({number(planar[0])} m, {number(planar[1])} m, θ = {theta})"
    return text


def jacobian_text(chain, J, frame: str) -> str:
    """A (6, n) Jacobian, rows (ω; v), or with frame "planar" the tutorial's (3, n) J(q), rows (vx, vy, ωz)."""
    columns = ", ".join(f"{name} [{joint_unit(kind)}]" for name, kind in zip(chain.joint_names, chain.joint_types))
    if frame == "planar":
        head = f"planar J(q) (Eq. 7.1), rows (vx vy ωz) = ∂(x, y, θ)/∂q, columns {columns}:"
    else:
        head = f"{frame} Jacobian, rows (ωx ωy ωz vx vy vz), columns {columns}:"
    return head + "\n" + _matrix(J)


def _g(x) -> str:
    """A number in 3 significant digits; None (JSON's stand-in for inf or NaN) as "inf"."""
    return "inf" if x is None else f"{x:.3g}"


def validate_text(data: dict) -> str:
    lines = [f"{data.get('robot')}: {data.get('base')} -> {data.get('tip')}, {counted(data.get('samples'), 'sample')}, "
             f"tolerance {_g(data.get('tol'))} relative to the length scale L = {_g(data.get('length_scale'))} m "
             f"(positions within {_g(data.get('position_tol'))} m)"]
    for key in ("fk_position_max_error", "fk_rotation_max_error", "jacobian_space_max_error",
                "jacobian_body_max_error", "jacobian_world_aligned_max_error", "yourdfpy_max_error",
                "max_relative_error"):
        value = data.get(key)
        lines.append(f"  {key:<36} " + (f"{value:.3e}" if isinstance(value, (int, float)) else str(value)))
    for problem in data.get("yourdfpy_problems") or []:
        lines.append(f"  yourdfpy: {problem}")
    if data.get("pinocchio_mimic") is False:
        lines.append(f"  note: compared with Pinocchio built without mimic support ({data.get('pinocchio_mimic_problem')})")
    lines.append("passed" if data["passed"] else "FAILED")
    return "\n".join(lines)


def _seconds(x) -> str:
    if x is None:
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if x >= scale:
            return f"{x / scale:.3g} {unit}"
    return f"{x / 1e-9:.3g} ns"


def _rate(x) -> str:
    return "-" if x is None else f"{x:.3g}"


def _workspace_pairs(rows: list) -> list[str]:
    """Per map kind of ``urdfkin bench workspace``: the pairs measured (single process, then cluster),
    in order, with the cluster's share of each (single-process seconds / cluster seconds)."""
    singles = {r.get("what"): r for r in rows if r.get("mode") == "single process" and r.get("runs_s")}
    lines = []
    for r in rows:
        single = singles.get(r.get("what"))
        if "shares" not in r or single is None:
            continue
        pairs = ", ".join(f"{_seconds(s)} / {_seconds(c)} ({100 * x:.0f} %)"
                          for s, c, x in zip(single["runs_s"], r["runs_s"], r["shares"]))
        lines.append(f"{r['what']}, pairs in order (single process / cluster, the cluster's share): {pairs}; "
                     f"median share {100 * r['share_median']:.0f} %")
    return lines


def bench_text(result: dict) -> str:
    """An aligned table of :func:`urdfkin.bench.run_bench` rows, with the machine underneath."""
    head = ("what", "mode", "N", "median", "per s", "Pinocchio per s", "ratio", "peak MB")
    rows = [head]
    for r in result.get("rows", []):
        rows.append((
            str(r.get("what", "")), str(r.get("mode", "")), str(r.get("N", "")), _seconds(r.get("median_s")),
            _rate(r.get("throughput_per_s")), _rate(r.get("pinocchio_throughput_per_s")),
            "-" if r.get("ratio") is None else f"{r['ratio']:.3g}×",
            "-" if r.get("peak_memory_mb") is None else f"{r['peak_memory_mb']:.3g}",
        ))
    widths = [max(len(row[i]) for row in rows) for i in range(len(head))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]
    lines.append("ratio = Pinocchio's time / urdfkin's time, measured in this run (above 1: urdfkin is faster)")
    for r in result.get("rows", []):
        if str(r.get("what", "")).startswith("ik analytic") and r.get("note"):
            lines.append(f"{r['what']} {r['mode']}: {r['note']}")
    lines += _workspace_pairs(result.get("rows", []))
    machine = result.get("machine", {})
    if machine:
        lines.append("machine: " + ", ".join(f"{k} {v}" for k, v in machine.items()))
    return "\n".join(lines)
