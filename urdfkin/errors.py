"""Errors raised by urdfkin.

Every error a user can provoke with bad input is a subclass of :class:`UrdfkinError` and of
:class:`ValueError` (wrong shapes, NaN, a matrix that is not a rigid transform, a URDF that cannot be
read or is malformed, a tip that leaves the chain ambiguous ...), so ``except ValueError`` catches them
all. Every unknown name (robot, frame, joint, link) is also a :class:`LookupError`, as ``KeyError`` is.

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


class UnknownNameError(UrdfkinError, LookupError, ValueError):
    """A name (robot, frame, joint, link) that is not there: a LookupError, and bad input (ValueError)."""


class UnknownRobotError(UnknownNameError):
    """A robot name that is neither a tutorial arm, an example-robot-data robot, nor a file."""

    def __init__(self, name: str, valid: Iterable[str] = ()):
        self.robot = name
        self.valid = sorted(valid)
        hint = nearest_names(name, self.valid)
        msg = f"unknown robot {name!r}: not a file, not a tutorial arm and not an example-robot-data robot"
        if hint:
            msg += f" (did you mean {', '.join(hint)}?)"
        super().__init__(msg)


class UrdfReadError(UrdfkinError, ValueError):
    """A URDF file that cannot be read or parsed at all (missing, unreadable, not XML)."""


class UrdfStructureError(UrdfkinError, ValueError):
    """A URDF whose structure is invalid: names the file, the element and the problem."""

    def __init__(self, source: str, element: str, problem: str):
        self.source = source
        self.element = element
        self.problem = problem
        super().__init__(f"{source}: {element}: {problem}")


class UnknownFrameError(UnknownNameError):
    """A tip or base frame that the robot does not have; lists the nearest valid names."""

    def __init__(self, robot: str, frame: str, valid: Iterable[str]):
        self.robot = robot
        self.frame = frame
        self.valid = sorted(valid)
        hint = nearest_names(frame, self.valid) or nearest_names(frame, self.valid, cutoff=0.0)
        msg = f"{robot}: no frame named {frame!r}"
        if hint:
            msg += f" (nearest: {', '.join(hint)})"
        super().__init__(msg)


class AmbiguousTipError(UrdfkinError, ValueError):
    """A robot with several leaves and no tip given; lists the candidate tips."""

    def __init__(self, robot: str, candidates: Iterable[str]):
        self.robot = robot
        self.candidates = list(candidates)
        super().__init__(
            f"{robot}: the robot has {len(self.candidates)} leaves, choose one with --tip / tip=: "
            + ", ".join(self.candidates)
        )


class UnsupportedJointError(UrdfkinError, ValueError):
    """A joint on the chain that a serial POE chain cannot represent (floating, planar, spherical...)."""

    def __init__(self, robot: str, joint: str, problem: str):
        self.robot = robot
        self.joint = joint
        self.problem = problem
        super().__init__(f"{robot}: joint {joint!r}: {problem}")


class ChainError(UrdfkinError, ValueError):
    """A base/tip pair that does not form a chain (the base is not an ancestor of the tip...)."""


def nearest_names(name: str, valid: Iterable[str], n: int = 3, cutoff: float = 0.5) -> list[str]:
    """Up to ``n`` names of ``valid`` closest to ``name`` (difflib ratio at least ``cutoff``; 0 gives the
    ``n`` closest whatever they are), ignoring case, then names that start with it (for 'did you mean'
    hints)."""
    valid = list(valid)
    by_lower = {}
    for v in valid:
        by_lower.setdefault(v.lower(), v)
    close = difflib.get_close_matches(name.lower(), list(by_lower), n=n, cutoff=cutoff)
    prefixed = [v for v in valid if v.lower().startswith(name.lower()) and name]
    out = list(dict.fromkeys([by_lower[c] for c in close] + prefixed))
    return out[:n]


# intake errors
# Raised by urdfkin.model.intake, the safe reader in front of every URDF loader.  Read errors name the file
# and, once parsing has started, the line; structure errors name the file, the element (with its
# line) and the problem, through UrdfStructureError(source, element, problem).


class UrdfSourceError(UrdfReadError):
    """A read error located in a file: carries ``source`` (the file), ``line`` (or None) and ``problem``."""

    def __init__(self, source: str, problem: str, line: int | None = None):
        self.source = source
        self.problem = problem
        self.line = line
        where = source if line is None else f"{source}: line {line}"
        super().__init__(f"{where}: {problem}")


class UrdfFileError(UrdfSourceError):
    """The file is missing, is not a regular file, or cannot be read."""


class UrdfTooLargeError(UrdfSourceError):
    """The file is larger than the ``max_bytes`` limit of the reader."""


class UrdfXmlError(UrdfSourceError):
    """The file is empty or is not well-formed XML (``line`` is where the parser stopped)."""


class UrdfUnsafeXmlError(UrdfSourceError):
    """XML refused for safety: a DOCTYPE with an internal subset or external DTD, entity
    declarations (billion laughs, external entities), or element nesting/count beyond the limits."""


class RootElementError(UrdfStructureError):
    """The root element is not ``<robot>``, or the robot has no name."""


class MissingFieldError(UrdfStructureError):
    """A required element or attribute is missing (a link or joint name, a joint's <parent>, <mass>...)."""


class NoLinksError(UrdfStructureError):
    """The robot has no <link>."""


class DuplicateNameError(UrdfStructureError):
    """Two links, or two joints, share a name."""


class UnknownLinkError(UrdfStructureError, LookupError):
    """A joint's parent or child names a link that does not exist."""


class UnknownJointTypeError(UrdfStructureError):
    """A joint type other than revolute, continuous, prismatic, fixed, floating, planar."""


class BadNumberError(UrdfStructureError):
    """A numeric attribute that is not a plain decimal number or has the wrong number of values."""


class NonFiniteValueError(BadNumberError):
    """A numeric attribute that is NaN or infinite (or overflows to infinity)."""


class ZeroAxisError(UrdfStructureError):
    """A revolute, continuous, prismatic or planar joint whose axis is the zero vector."""


class MissingLimitError(UrdfStructureError):
    """A revolute or prismatic joint without <limit> (the URDF spec requires it)."""


class InvertedLimitError(UrdfStructureError):
    """A revolute or prismatic joint whose lower limit is above its upper limit."""


class InvalidInertialError(UrdfStructureError):
    """An <inertial> with a negative mass."""


class MultipleParentsError(UrdfStructureError):
    """A link that is the child of more than one joint."""


class MultipleRootsError(UrdfStructureError):
    """More than one link has no parent joint: the links do not form one tree."""


class KinematicLoopError(UrdfStructureError):
    """The joints form a closed loop (including a joint whose parent is its child)."""


class MimicError(UrdfStructureError):
    """A <mimic> that cannot be honoured: missing or self leader, a joint type that cannot mimic
    or be mimicked, or a leader that is itself a mimic joint."""


class MimicCycleError(MimicError):
    """Mimic joints that mimic each other in a cycle."""


class ModelTooLargeError(UrdfStructureError):
    """The model exceeds a size limit of the reader (``max_links`` or ``max_depth``)."""


class TooManyLinksError(ModelTooLargeError):
    """More links (or joints) than ``max_links``."""


class TooManyDofsError(ModelTooLargeError):
    """More joint degrees of freedom than ``max_dofs`` (Pinocchio's data grows ~cubically with them)."""


class TreeTooDeepError(ModelTooLargeError):
    """A link more than ``max_depth`` joints below the root."""


class DuplicateElementError(UrdfStructureError):
    """An element that may appear once appears twice (two <origin> in a joint, two <mass>...)."""


class InvalidGeometryError(UrdfStructureError):
    """A <visual> or <collision> <geometry> that is not exactly one box, cylinder, sphere or mesh."""


# warnings
# A URDF construct that the URDF spec does not allow but that Pinocchio's reader, yourdfpy and other
# engines read, and whose meaning is unambiguous, is read with one UrdfQuirkWarning naming the file,
# the line and what was tolerated (see urdfkin.model.quirks).


class UrdfkinWarning(UserWarning):
    """Base class of every warning urdfkin issues (the CLI prints each as one ``urdfkin: warning:`` line)."""


class UrdfQuirkWarning(UrdfkinWarning):
    """A URDF construct outside the spec that was read anyway: ``source`` (the file), ``line``, ``what``."""

    def __init__(self, source: str, line: int | None, what: str):
        self.source = source
        self.line = line
        self.what = what
        where = source if line is None else f"{source}: line {line}"
        super().__init__(f"{where}: {what}")


# xacro errors
# Raised by urdfkin.model.xacro, which expands a .xacro file in a subprocess with time and memory
# limits, its includes and $(find pkg) confined to the file's folder and the package directories.


class XacroError(UrdfSourceError):
    """A .xacro file that cannot be expanded into URDF: ``source`` (the file), ``problem``."""


class XacroUnavailableError(XacroError):
    """The expander (the ``xacrodoc`` package, installed by ``pip install 'urdfkin[xacro]'``) is missing."""


class XacroOutsideRootsError(XacroError):
    """An ``<xacro:include>`` (or another file the expansion opens) outside the file's folder and the
    package directories."""


class XacroPackageNotFoundError(XacroError):
    """``$(find pkg)`` names a package that is in none of the package directories."""


class XacroLimitError(XacroError):
    """The expansion ran past its time or memory limit, or produced more text than the size limit."""


class XacroExpansionError(XacroError):
    """xacro itself refused the file (bad syntax, an undefined property or argument ...)."""
