"""``urdfkin ik ROBOT ...``: one target from the command line, solved by :func:`urdfkin.ik.solve`.

:func:`cli_solve` takes checked arrays and returns (exit code, JSON-ready payload); :func:`format_text`
prints the payload. Exit code 0 when a solution was found, 1 when not (the payload, still printed,
says why); bad input is a UsageError or InvalidInputError (exit 2).
"""

from __future__ import annotations

import numpy as np

from urdfkin.cli import format as fmt
from urdfkin.cli.args import (
    DEG_HELP,
    JSON_HELP,
    UsageError,
    add_robot,
    finite_numbers,
    joint_values,
    load_chain,
    print_json,
    seed,
)
from urdfkin.errors import InvalidInputError
from urdfkin.ik.closed_form import planar_arm
from urdfkin.ik.settings import METHODS
from urdfkin.ik.solve import solve
from urdfkin.wording import counted


def register(sub) -> None:
    p = sub.add_parser("ik", help="inverse kinematics")
    add_robot(p)
    target = p.add_mutually_exclusive_group(required=True)
    target.add_argument("--pose", nargs=16, metavar="T", help="target T_base_tip, 16 numbers of the 4×4 matrix row by row (m)")
    target.add_argument("--position", nargs=3, metavar=("X", "Y", "Z"), help="target tip position in the base frame (m)")
    target.add_argument("--planar", nargs=3, metavar=("X", "Y", "THETA"),
                        help="planar arms: tool x, y (m) and angle θ (rad; degrees with --deg)")
    p.add_argument("--q0", nargs="+", help="initial guess, one value per joint variable (rad or m; degrees with --deg)")
    p.add_argument("--method", default=None, choices=METHODS, metavar="METHOD",
                   help=f"solver: {', '.join(METHODS)} (default: analytic with --fixed, else closed_form where "
                        "one exists, else lm)")
    p.add_argument("--all", action="store_true", help="list every solution (closed_form, analytic)")
    p.add_argument("--fixed", action="append", metavar="NAME=VALUE", default=None,
                   help="analytic: hold a joint at a value (a 7R arm with one joint fixed), radians (degrees with "
                        "--deg); repeat the option for more joints")
    p.add_argument("--seed", type=seed, default=0, help="seed of the random restarts (default 0)")
    p.add_argument("--deg", action="store_true", help=DEG_HELP)
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(handler=cmd_ik)


def _numbers(values, count: int, flag: str) -> np.ndarray:
    try:
        a = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{flag}: expected {counted(count, 'number')}, got {values!r}") from None
    if a.size != count:
        raise InvalidInputError(f"{flag}: expected {counted(count, 'number')}, got {a.size}")
    return a


def _has_closed_form(chain, kind: str) -> bool:
    """Whether method "closed_form" takes this chain and target kind (planar 2R: position or planar; 3R: planar)."""
    try:
        arm = planar_arm(chain)
    except InvalidInputError:
        return False
    return kind in (("position", "planar") if arm.n == 2 else ("planar",))


# One target from the command line: numpy answers in ~10 ms (median, panda), while importing numba and
# loading the compiled kernel from its cache costs ~0.5–1 s per process.
CLI_BACKEND = "numpy"


def parse_fixed(items, degrees: bool = False) -> dict | None:
    """The items of ``--fixed NAME=VALUE`` (the option repeated) → {name: radians}; UsageError naming a
    malformed item or a joint given twice."""
    if not items:
        return None
    out = {}
    for item in items:
        name, sep, text = item.partition("=")
        if not sep or not name:
            raise UsageError(f"--fixed: expected NAME=VALUE, got {item!r}")
        if name in out:
            raise UsageError(f"--fixed: joint {name!r} given twice")
        value = finite_numbers([text], f"--fixed {name}", 1)[0]
        out[name] = float(np.radians(value)) if degrees else float(value)
    return out


def cli_solve(chain, *, pose=None, position=None, planar=None, q0=None, method: str | None = None,
              all_solutions: bool = False, degrees: bool = False, seed: int = 0,
              backend: str = CLI_BACKEND, fixed: dict | None = None) -> tuple[int, dict]:
    """Solve one target given as CLI numbers; returns (exit code, JSON-ready payload).

    Exactly one of ``pose`` (16 numbers, row-major T_base_tip), ``position`` (x y z, meters) or ``planar``
    (x y θ). With ``degrees`` the planar θ and the revolute entries of q0 are in degrees. The payload
    is in SI units whatever ``degrees`` says (q and solutions in rad / m per joint, errors in m and rad;
    :func:`format_text` shows degrees). ``method`` None means "analytic" with ``fixed``,
    else "closed_form" where one exists (planar 2R / 3R arms), else "lm". ``seed`` seeds the restarts; ``backend`` as in solve
    (default numpy: see CLI_BACKEND); ``fixed`` {name: radians} for method "analytic". Payload keys:
    success, q, solutions (every solution with ``all_solutions``, else None), n_solutions and
    solutions_within_limits (closed_form, analytic), position_error, rotation_error, iterations, method,
    plus kind, message, joint_names, joint_types, units.
    """
    given = [(k, v) for k, v in (("pose", pose), ("position", position), ("planar", planar)) if v is not None]
    if len(given) != 1:
        raise InvalidInputError("give exactly one target: --pose (16 numbers), --position X Y Z or --planar X Y THETA")
    kind, values = given[0]
    if kind == "pose":
        target = _numbers(values, 16, "--pose").reshape(4, 4)
    else:
        target = _numbers(values, 3, f"--{kind}")
        if kind == "planar" and degrees:
            target[2] = np.radians(target[2])
    q0_rad = None if q0 is None else _numbers(q0, chain.n, "--q0")
    if q0_rad is not None and degrees:
        q0_rad = chain.from_degrees(q0_rad)
    if method is None:  # --fixed holds joints for the analytic solver only: it implies that method
        method = "analytic" if fixed else ("closed_form" if _has_closed_form(chain, kind) else "lm")
    extra = {} if method == "closed_form" else {"seed": seed, "backend": backend}
    if fixed is not None:
        extra["fixed"] = fixed
    r = solve(chain, target, kind=kind, method=method, q0=q0_rad, **extra)
    payload = r.to_dict()
    payload["q"] = [float(v) for v in r.q]
    if all_solutions:
        sols = r.solutions if r.solutions is not None else (np.asarray(r.q)[None] if r.success else np.zeros((0, chain.n)))
        payload["solutions"] = [[float(v) for v in s] for s in sols]
    else:
        payload["solutions"] = payload["solutions_within_limits"] = None
    payload["joint_names"] = list(chain.joint_names)
    payload["joint_types"] = chain.joint_types
    payload["units"] = fmt.units(chain, position_error="m", rotation_error="rad")
    return (0 if r.success else 1), payload


def _joint_text(v: float, kind: str, degrees: bool) -> str:
    """One joint value with its unit; 9 decimals at most, so round-off never shows (no -0, no 1e-17)."""
    value = float(np.degrees(v)) if degrees and kind != "P" else float(v)
    return f"{round(value, 9) + 0.0:.9g} {fmt.joint_unit(kind, degrees)}"


def format_text(payload: dict, degrees: bool = False) -> str:
    """The payload of :func:`cli_solve` as a few human-readable lines (revolute values in degrees with
    ``degrees``; prismatic ones in m)."""
    lines = [f"{'success' if payload['success'] else 'no solution'} ({payload['method']}): {payload['message']}"]
    names = payload.get("joint_names") or [f"q{i + 1}" for i in range(len(payload["q"]))]
    kinds = payload.get("joint_types") or "R" * len(payload["q"])
    lines.append("q = " + ", ".join(f"{n}={_joint_text(v, k, degrees)}" for n, v, k in zip(names, payload["q"], kinds)))
    inside = payload.get("solutions_within_limits") or []
    for i, s in enumerate(payload.get("solutions") or []):
        note = "" if i >= len(inside) or inside[i] else "  (outside the joint limits)"
        lines.append(f"solution {i + 1}: " + ", ".join(_joint_text(v, k, degrees) for v, k in zip(s, kinds)) + note)
    pe, re = payload["position_error"], payload["rotation_error"]
    if re is not None and degrees:
        re_text = f"{np.degrees(re):.3g} deg"
    else:
        re_text = None if re is None else f"{re:.3g} rad"
    lines.append(
        ("position error n/a" if pe is None else f"position error {pe:.3g} m")
        + ("" if re is None else f", rotation error {re_text}")
        + f", {counted(payload['iterations'], 'iteration')}"
    )
    return "\n".join(lines)


def cmd_ik(args) -> int:
    """Solve the target given by --pose | --position | --planar (with --q0, --method, --all, --fixed, --seed, --deg)."""
    chain = load_chain(args)
    pose = finite_numbers(args.pose, "--pose") if args.pose is not None else None
    position = finite_numbers(args.position, "--position") if args.position is not None else None
    planar = finite_numbers(args.planar, "--planar") if args.planar is not None else None
    q0 = None
    if args.q0 is not None:
        joint_values(chain, args.q0, args.deg, what="--q0")  # checked, and its limits note, in rad / m
        q0 = finite_numbers(args.q0, "--q0")  # as given: cli_solve converts degrees itself
    fixed = parse_fixed(args.fixed, args.deg)
    code, payload = cli_solve(chain, pose=pose, position=position, planar=planar, q0=q0, method=args.method,
                              all_solutions=args.all, degrees=args.deg, seed=args.seed, fixed=fixed)
    print_json(payload) if args.json else print(format_text(payload, degrees=args.deg))
    return code
