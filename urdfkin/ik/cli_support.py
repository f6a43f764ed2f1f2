"""What `urdfkin ik ROBOT ...` runs: :func:`run_ik_command` (called by urdfkin/cli.py), built on
:func:`cli_solve` (numbers in, exit code and JSON-ready payload out) and :func:`format_text`.

Exit code 0 when a solution was found, 1 when not (the payload, still printed, says why); bad input
raises InvalidInputError (a ValueError), which the CLI maps to exit 2.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidInputError
from .closed_form import planar_arm
from .solve import solve


def _numbers(values, count: int, flag: str) -> np.ndarray:
    try:
        a = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InvalidInputError(f"{flag}: expected {count} numbers, got {values!r}") from None
    if a.size != count:
        raise InvalidInputError(f"{flag}: expected {count} numbers, got {a.size}")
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


def cli_solve(chain, *, pose=None, position=None, planar=None, q0=None, method: str | None = None,
              all_solutions: bool = False, degrees: bool = False, seed: int = 0,
              backend: str = CLI_BACKEND) -> tuple[int, dict]:
    """Solve one target given as CLI numbers; returns (exit code, JSON-ready payload).

    Exactly one of ``pose`` (16 numbers, row-major T_base_tip), ``position`` (x y z, meters) or ``planar``
    (x y θ). With ``degrees`` the planar θ, q0 and every output angle (q, solutions, rotation_error)
    are in degrees (prismatic joints stay in meters). ``method`` None means "closed_form" where one
    exists (planar 2R / 3R arms), else "lm". ``seed`` seeds the restarts; ``backend`` as in solve
    (default numpy: see CLI_BACKEND). Payload keys: success, q, solutions
    (every solution with ``all_solutions``, else None), position_error, rotation_error, iterations,
    method, plus kind, message, joint_names, angle_unit.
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
    def to_unit(q):  # radians → the user's unit
        return chain.to_degrees(q) if degrees else np.asarray(q)

    q0_rad = None if q0 is None else _numbers(q0, chain.n, "--q0")
    if q0_rad is not None and degrees:
        q0_rad = chain.from_degrees(q0_rad)
    if method is None:
        method = "closed_form" if _has_closed_form(chain, kind) else "lm"
    extra = {} if method == "closed_form" else {"seed": seed, "backend": backend}
    r = solve(chain, target, kind=kind, method=method, q0=q0_rad, **extra)
    payload = r.to_dict()
    payload["q"] = [float(v) for v in to_unit(r.q)]
    if all_solutions:
        sols = r.solutions if r.solutions is not None else (np.asarray(r.q)[None] if r.success else np.zeros((0, chain.n)))
        payload["solutions"] = [[float(v) for v in to_unit(s)] for s in sols]
    else:
        payload["solutions"] = None
    if degrees and payload["rotation_error"] is not None:
        payload["rotation_error"] = float(np.degrees(payload["rotation_error"]))
    payload["joint_names"] = list(chain.joint_names)
    payload["angle_unit"] = "deg" if degrees else "rad"
    return (0 if r.success else 1), payload


def format_text(payload: dict) -> str:
    """The payload of :func:`cli_solve` as a few human-readable lines."""
    unit = payload.get("angle_unit", "rad")
    lines = [f"{'success' if payload['success'] else 'no solution'} ({payload['method']}): {payload['message']}"]
    names = payload.get("joint_names") or [f"q{i + 1}" for i in range(len(payload["q"]))]
    lines.append("q = " + ", ".join(f"{n}={v:.9g}" for n, v in zip(names, payload["q"])) + f" [{unit}]")
    for i, s in enumerate(payload.get("solutions") or []):
        lines.append(f"solution {i + 1}: " + ", ".join(f"{v:.9g}" for v in s))
    pe, re = payload["position_error"], payload["rotation_error"]
    lines.append(
        ("position error n/a" if pe is None else f"position error {pe:.3g} m")
        + ("" if re is None else f", rotation error {re:.3g} {unit}")
        + f", {payload['iterations']} iterations"
    )
    return "\n".join(lines)


def run_ik_command(chain, args, *, numbers, joint_values, print_json) -> int:
    """`urdfkin ik`: solve the target in ``args`` (argparse namespace: pose | position | planar, q0,
    method, all, seed, deg, json) for ``chain``; print JSON (print_json) or text; return the exit code.

    ``numbers(values, what)`` and ``joint_values(chain, values, deg)`` are the CLI's parsers (they raise
    its usage error on text that is not a number; joint_values returns radians)."""
    pose = numbers(args.pose, "--pose") if args.pose is not None else None
    position = numbers(args.position, "--position") if args.position is not None else None
    planar = numbers(args.planar, "--planar") if args.planar is not None else None
    for flag, values in (("--pose", pose), ("--position", position), ("--planar", planar)):
        if values is not None and not np.all(np.isfinite(values)):
            raise InvalidInputError(f"{flag}: values must be finite")
    q0 = None
    if args.q0 is not None:
        q0 = numbers(args.q0, "--q0")
        if q0.size != chain.n:
            raise InvalidInputError(f"--q0: {chain.name} has {chain.n} joint variables "
                                    f"({', '.join(chain.joint_names)}), got {q0.size} value(s)")
        if not np.all(np.isfinite(q0)):
            raise InvalidInputError("--q0: joint values must be finite")
        q0 = joint_values(chain, args.q0, False)  # cli_solve converts degrees itself
    code, payload = cli_solve(chain, pose=pose, position=position, planar=planar, q0=q0, method=args.method,
                              all_solutions=args.all, degrees=args.deg, seed=args.seed)
    if args.json:
        print_json(payload)
    else:
        print(format_text(payload))
    return code
