"""Errors raised by urdfkin.

Every error a user can provoke with bad input is a subclass of :class:`UrdfkinError`.  Errors about
values passed to the Python API (wrong shapes, NaN, a matrix that is not a rigid transform) also
derive from :class:`ValueError`, so ``except ValueError`` keeps working for callers that expect it.

Each error carries the data that explains it as attributes (``robot``, ``element``, ``valid`` ...)
and a one-line message that names the robot or file, the element and the problem.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class UrdfkinError(Exception):
    """Base class of every urdfkin error."""


class InvalidInputError(UrdfkinError, ValueError):
    """A value given to the API has the wrong shape, is not finite, or is out of its domain."""


class UnknownRobotError(UrdfkinError):
    """A robot name that is neither a tutorial arm, an example-robot-data robot, nor a file."""

    def __init__(self, name: str, valid: Iterable[str] = ()):
        self.robot = name
        self.valid = sorted(valid)
        hint = nearest_names(name, self.valid)
        msg = f"unknown robot {name!r}: not a file, not a tutorial arm and not an example-robot-data robot"
        if hint:
            msg += f" (did you mean {', '.join(hint)}?)"
        super().__init__(msg)


class UrdfReadError(UrdfkinError):
    """A URDF file that cannot be read or parsed at all (missing, unreadable, not XML)."""


class UrdfStructureError(UrdfkinError):
    """A URDF whose structure is invalid: names the file, the element and the problem."""

    def __init__(self, source: str, element: str, problem: str):
        self.source = source
        self.element = element
        self.problem = problem
        super().__init__(f"{source}: {element}: {problem}")


class UnknownFrameError(UrdfkinError, ValueError):
    """A tip or base frame that the robot does not have; lists the nearest valid names."""

    def __init__(self, robot: str, frame: str, valid: Iterable[str]):
        self.robot = robot
        self.frame = frame
        self.valid = sorted(valid)
        hint = nearest_names(frame, self.valid)
        msg = f"{robot}: no frame named {frame!r}"
        if hint:
            msg += f" (nearest: {', '.join(hint)})"
        super().__init__(msg)


class AmbiguousTipError(UrdfkinError):
    """A robot with several leaves and no tip given; lists the candidate tips."""

    def __init__(self, robot: str, candidates: Iterable[str]):
        self.robot = robot
        self.candidates = list(candidates)
        super().__init__(
            f"{robot}: the robot has {len(self.candidates)} leaves, choose one with --tip / tip=: "
            + ", ".join(self.candidates)
        )


class UnsupportedJointError(UrdfkinError):
    """A joint on the chain that a serial POE chain cannot represent (floating, planar, spherical...)."""

    def __init__(self, robot: str, joint: str, problem: str):
        self.robot = robot
        self.joint = joint
        self.problem = problem
        super().__init__(f"{robot}: joint {joint!r}: {problem}")


class ChainError(UrdfkinError):
    """A base/tip pair that does not form a chain (the base is not an ancestor of the tip...)."""


def nearest_names(name: str, valid: Iterable[str], n: int = 3) -> list[str]:
    """Up to ``n`` names of ``valid`` closest to ``name`` (for 'did you mean' hints)."""
    return difflib.get_close_matches(name, list(valid), n=n, cutoff=0.5)
