"""The one place a robot's URDF text is read: a :class:`~urdfkin.model.robots.RobotSource` → a checked
:class:`~urdfkin.model.intake.UrdfDocument`.

A URDF file is read once by :func:`urdfkin.model.intake.read_urdf`; a ``.xacro`` file is expanded by
:func:`urdfkin.model.xacro.expand_xacro` (a subprocess with time and memory limits, its includes
confined) and the expansion goes through the same intake.  Everything downstream (Pinocchio, yourdfpy,
the visuals of a page) builds from ``document.data``, the bytes that were checked, never from the
file again.
"""

from __future__ import annotations

from urdfkin.model.intake import UrdfDocument, parse_urdf, read_urdf
from urdfkin.model.robots import KIND_XACRO, RobotSource

EXPANDED = "expanded by xacro"
"""Appended to a .xacro file's name in intake's messages: their lines are the expansion's."""


def read_source(source: RobotSource, *, ignore_broken_mimic: bool = False) -> UrdfDocument:
    """The checked document of ``source`` (intake's errors and warnings; XacroError subclasses)."""
    if source.kind == KIND_XACRO:
        from urdfkin.model.xacro import expand_xacro

        data = expand_xacro(source.urdf_path, package_dirs=source.package_dirs, args=dict(source.xacro_args))
        return parse_urdf(data, source=f"{source.urdf_path} ({EXPANDED})", path=source.urdf_path,
                          ignore_broken_mimic=ignore_broken_mimic)
    return read_urdf(source.urdf_path, ignore_broken_mimic=ignore_broken_mimic)
