"""The iterative solvers' names and constants, each a keyword of :func:`urdfkin.ik.solve`.

Methods (tutorial §8.3–§9), all of the form q ← project(q + δq) with δq = f(J, e):
    "newton"       δq = J⁻¹ e                       (Eq. 8.7; square J only)
    "pinv"         δq = J† e                        (Eq. 9.1; any shape, redundant arms)
    "dls"          δq = (JᵀJ + λ²I)⁻¹ Jᵀ e          (Eq. 8.9, fixed λ = ``damping``)
    "transpose"    δq = α Jᵀ e                      (Eq. 8.10, α = ``step_size`` or line-optimal)
    "lm"           Eq. 8.9 with λ adapted per step: a step that raises E = ½‖e‖² is rejected and λ is
                   multiplied by ``damping_up`` (retry from the same q); an accepted one multiplies λ by
                   ``damping_down`` (errata §8.4)
    "regularised"  δq = (JᵀJ + β²I)⁻¹ (Jᵀ e − β² (q − q_ref))   (§9; pulls toward q_ref)
``project`` clips to the joint limits and wraps continuous joints into [−π, π); joints at a limit whose
step points outward are taken out of J for that step (an active set), so limits shape the steps.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from urdfkin.constants import IK_CHUNK_SIZE
from urdfkin.errors import InvalidInputError

ITERATIVE_METHODS = ("lm", "dls", "pinv", "newton", "transpose", "regularised")
METHODS = ITERATIVE_METHODS + ("closed_form", "analytic")

POSITION_TOLERANCE = 1e-6  # m
ROTATION_TOLERANCE = 1e-6  # rad
# Random restarts after the first attempt (the budget; transpose's attempts are long, so it gets few).
MAX_RESTARTS = {"lm": 100, "dls": 20, "pinv": 20, "newton": 20, "transpose": 5, "regularised": 20}
MAX_ITERATIONS = {"lm": 100, "dls": 200, "pinv": 100, "newton": 100, "transpose": 5000, "regularised": 200}
DAMPING = {"lm": 0.3, "dls": 0.01}  # λ: lm's starting value, dls's fixed value
DAMPING_UP = 2.0  # lm: λ ← λ · DAMPING_UP after a rejected step
DAMPING_DOWN = 0.5  # lm: λ ← λ · DAMPING_DOWN after an accepted step
DAMPING_MIN = 1e-6  # lm: λ never drops below this
DAMPING_MAX = 1e3  # lm: λ above this means no step lowers E: the attempt stops (restart)
# regularised: the iteration's fixed point minimises E + ½β²‖q − q_ref‖², not E, so its error is about
# β²‖q − q_ref‖/σ_min(J)²: β must stay small for 1e-6 tolerances; in J's null space (redundant arms) the
# pull toward q_ref is complete whatever β.
BETA = 1e-4
# An attempt stops (and a restart follows) when E = ½‖e‖² fails to fall below STALL_RATIO times its
# value STALL_WINDOW iterations earlier (None: never for that method). The lm values (and its λ
# schedule above) were tuned for the fewest iterations per solved target on panda, ur5 and xarm7.
# transpose's 200 (it used to be None: an unreachable target idled 5000 iterations × 6 attempts): on
# 200 random nearby targets each of panda, ur5, kinova, xarm7 (pose and position, 1 restart) it solved
# exactly as many as never stalling did, with ~40% fewer pose iterations; a window of 100 lost ~1-2%.
STALL_WINDOW = {"lm": 4, "dls": 5, "pinv": 10, "newton": 10, "transpose": 200, "regularised": 20}
STALL_RATIO = 0.9
PINV_RCOND = 1e-10  # singular values below this (relative to the largest) count as zero in J†
LIMIT_EPS = 1e-12  # a joint within this of a limit counts as at the limit
CHUNK_SIZE = IK_CHUNK_SIZE  # targets solved together at once (bounds memory; see urdfkin.constants)
SEED_LIMIT = 2**64  # seeds are hashed as unsigned 64-bit integers


_VALIDATED: dict = {}  # (class, method, sorted (name, type, value) of the overrides) → validated Settings
_VALIDATED_MAX = 256


@dataclass(frozen=True)
class Settings:
    """All constants of one solve; see :func:`urdfkin.ik.solve` for each keyword's meaning."""

    method: str = "lm"
    position_tolerance: float = POSITION_TOLERANCE
    rotation_tolerance: float = ROTATION_TOLERANCE
    max_iterations: int = 100
    max_restarts: int = MAX_RESTARTS["lm"]
    seed: int = 0
    damping: float = 0.3
    damping_up: float = DAMPING_UP
    damping_down: float = DAMPING_DOWN
    damping_min: float = DAMPING_MIN
    damping_max: float = DAMPING_MAX
    beta: float = BETA
    step_size: float | None = None
    stall_window: int | None = 4
    stall_ratio: float = STALL_RATIO
    pinv_rcond: float = PINV_RCOND
    limit_eps: float = LIMIT_EPS

    @classmethod
    def for_method(cls, method: str, **overrides) -> Settings:
        """Settings for ``method`` with its own defaults; keywords given as None keep the default.

        Validated settings are memoised by their arguments (a solve per target calls this every time);
        arguments that cannot be hashed are validated afresh."""
        key = (cls, method, *sorted((k, type(v), v) for k, v in overrides.items()))
        try:
            hit = _VALIDATED.get(key)
        except TypeError:  # an unhashable argument (an array): validate() will name it
            return cls._build(method, overrides)
        if hit is None:
            hit = cls._build(method, overrides)
            if len(_VALIDATED) >= _VALIDATED_MAX:
                _VALIDATED.clear()
            _VALIDATED[key] = hit
        return hit

    @classmethod
    def _build(cls, method: str, overrides: dict) -> Settings:
        if method not in ITERATIVE_METHODS:
            raise InvalidInputError(f"method: must be one of {', '.join(METHODS)}, got {method!r}")
        base = {
            "max_iterations": MAX_ITERATIONS[method],
            "max_restarts": MAX_RESTARTS[method],
            "damping": DAMPING.get(method, DAMPING["lm"]),
            "stall_window": STALL_WINDOW[method],
        }
        given = {k: v for k, v in overrides.items() if v is not None}
        if "stall_window" in overrides and overrides["stall_window"] == 0:
            given["stall_window"] = None
        s = cls(method=method, **{**base, **given})
        s.validate()
        return s

    def validate(self) -> None:
        """InvalidInputError naming the first bad constant. Integers (max_iterations, max_restarts, seed,
        stall_window) must be whole numbers (2.0 is accepted, booleans are not); seed must fit 64 bits;
        every real constant must be finite (inf or NaN would let the iteration leave no finite answer)."""
        positive = {
            "position_tolerance": self.position_tolerance,
            "rotation_tolerance": self.rotation_tolerance,
            "damping": self.damping,
            "beta": self.beta,
            "damping_min": self.damping_min,
            "damping_max": self.damping_max,
        }
        for name, v in positive.items():
            _check_real(name, v)
            if not (v > 0 and v < float("inf")):
                raise InvalidInputError(f"{name}: must be a positive finite number, got {v!r}")
        _check_real("damping_up", self.damping_up)
        _check_real("damping_down", self.damping_down)
        if not (1.0 < self.damping_up < float("inf") and 0.0 < self.damping_down < 1.0):
            raise InvalidInputError("damping_up must be a finite number above 1 and damping_down must lie in (0, 1)")
        object.__setattr__(self, "max_iterations", _whole("max_iterations", self.max_iterations, 1))
        object.__setattr__(self, "max_restarts", _whole("max_restarts", self.max_restarts, 0))
        object.__setattr__(self, "seed", _whole("seed", self.seed, 0, SEED_LIMIT))
        if self.step_size is not None:
            _check_real("step_size", self.step_size)
            if not (0 < self.step_size < float("inf")):
                raise InvalidInputError(
                    f"step_size: must be a positive finite number (or None for the line-optimal step), got {self.step_size!r}"
                )
        if self.stall_window is not None:
            object.__setattr__(self, "stall_window", _whole("stall_window", self.stall_window, 1, none_hint=True))
        _check_real("stall_ratio", self.stall_ratio)
        if not 0.0 < self.stall_ratio <= 1.0:
            raise InvalidInputError(f"stall_ratio: must lie in (0, 1], got {self.stall_ratio!r}")


def _check_real(name: str, v) -> None:
    """InvalidInputError unless v is a real number (not a bool, a string or an array)."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, np.floating, np.integer)):
        raise InvalidInputError(f"{name}: must be a number, got {v!r}")


def _whole(name: str, v, low: int, high: int | None = None, none_hint: bool = False) -> int:
    """v as a Python int in [low, high), or InvalidInputError (bools, fractions, inf, NaN, strings)."""
    kind = "a positive integer" if low == 1 else "a non-negative integer"
    if high is not None:
        kind += f" below 2**{high.bit_length() - 1}"
    if none_hint:
        kind += " or None"
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, np.floating, np.integer)):
        raise InvalidInputError(f"{name}: must be {kind}, got {v!r}")
    if isinstance(v, (float, np.floating)) and not (math.isfinite(v) and float(v).is_integer()):
        raise InvalidInputError(f"{name}: must be {kind}, got {v!r}")
    i = int(v)
    if i != v or i < low or (high is not None and i >= high):
        raise InvalidInputError(f"{name}: must be {kind}, got {v!r}")
    return i
