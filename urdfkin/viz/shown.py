"""Which configuration a page (or a report's page) shows, and whether it lies within the joint limits.

A page shows the ``q`` it was given; without one, the **default configuration**: q = 0 clipped into
the joint limits, i.e. every joint at 0 unless 0 lies outside its limits, in which case at the nearer
limit (the Panda's joint 4 is limited to [−3.0718, −0.0698] rad, so it is shown at −0.0698).  For
most arms that is q = 0 itself.  The page and the report say which configuration is shown and
whether it is within the limits (:func:`describe`); nothing is clipped silently.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

DEFAULT_HOW = "q = 0"
CLIPPED_HOW = "q = 0 clipped into the joint limits"
GIVEN_HOW = "the configuration given"


def default_configuration(chain) -> np.ndarray:
    """q = 0 clipped into the joint limits, (n,) radians/meters."""
    return np.clip(np.zeros(chain.n), chain.lower, chain.upper)


@dataclass(frozen=True)
class ShownConfiguration:
    """A configuration shown by a page.

    Attributes:
        q: (n,) radians/meters.
        how: how it was chosen (:data:`DEFAULT_HOW`, :data:`CLIPPED_HOW` or :data:`GIVEN_HOW`).
        within_limits: whether every joint lies within [lower, upper].
        outside: ``"name = value not in [lower, upper]"`` for each joint outside its limits.
        clipped: names of the joints moved from 0 to a limit (default configuration only).
        zero_within_limits: whether q = 0 lies within the limits.
    """

    q: np.ndarray
    how: str
    within_limits: bool
    outside: list[str] = field(default_factory=list)
    clipped: list[str] = field(default_factory=list)
    zero_within_limits: bool = True

    def sentence(self, chain, label: str = "Shown") -> str:
        """One line for a caption or a report: which q, how chosen, within the limits or not."""
        if self.how == DEFAULT_HOW:
            text = f"{label}: q = 0"
        else:
            text = f"{label}: q = {format_q(self.q, chain.joint_types)}"
            text += f" ({self.how}: {', '.join(self.clipped)} at a limit, 0 is outside its range)" if self.clipped \
                else f" ({self.how})"
        if self.within_limits:
            return text + "; within the joint limits."
        return text + "; OUTSIDE the joint limits: " + "; ".join(self.outside) + "."

    def to_dict(self) -> dict:
        return {"q": [float(x) for x in self.q], "how": self.how, "within_limits": bool(self.within_limits),
                "outside": list(self.outside), "clipped": list(self.clipped),
                "zero_within_limits": bool(self.zero_within_limits)}


def format_q(q, joint_types: str) -> str:
    """``(0, 0.5, -0.0698) rad``; with prismatic joints every value gets its unit."""
    if "P" not in joint_types:
        return "(" + ", ".join(f"{x:.4g}" for x in q) + ") rad"
    return "(" + ", ".join(f"{x:.4g} {'m' if kind == 'P' else 'rad'}" for x, kind in zip(q, joint_types)) + ")"


def outside_limits(chain, q) -> list[str]:
    """``"name = value not in [lower, upper]"`` for each joint of q (n,) outside its limits."""
    return [f"{name} = {value:.6g} not in [{lo:.6g}, {hi:.6g}]"
            for name, value, lo, hi in zip(chain.joint_names, q, chain.lower, chain.upper)
            if value < lo or value > hi]


def describe(chain, q=None) -> ShownConfiguration:
    """The configuration shown for ``q`` (n,), or the default one when ``q`` is None."""
    zero = np.zeros(chain.n)
    zero_ok = bool(chain.within_limits(zero))
    if q is None:
        q = default_configuration(chain)
        clipped = [name for name, x in zip(chain.joint_names, q) if x != 0]
        how = CLIPPED_HOW if clipped else DEFAULT_HOW
    else:
        q = np.array(chain.check_q(q), dtype=float).reshape(chain.n)
        clipped, how = [], GIVEN_HOW
    outside = outside_limits(chain, q)
    return ShownConfiguration(q, how, not outside, outside, clipped, zero_ok)
