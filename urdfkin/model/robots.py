"""Robot references to URDF files: tutorial arms, example-robot-data robots and file paths.

A *robot reference* is what a user types: ``"pincher"``, ``"ur5"``, ``"path/to/arm.urdf"`` or
``"path/to/arm.urdf.xacro"`` (expanded by :mod:`urdfkin.model.xacro` when it is read).
:func:`resolve_robot` turns it into a :class:`RobotSource` (the URDF file and the folders that
``package://`` URIs are resolved against); it reads no XML and builds no model.

Priority: a bare name (no path separator, no ``.urdf``/``.xml``/``.xacro`` suffix) that is a tutorial arm
(:data:`TUTORIAL_ARMS`) or an example-robot-data robot means that robot; anything else is a path
(``./pincher`` is the file even where ``pincher`` is also a robot's name).  The example-robot-data table is derived from the loader *classes* of
``example_robot_data.robots_loader.ROBOTS`` (their ``path``, ``urdf_subpath``, ``urdf_filename``,
``model_path`` attributes and ``getModelPath``), exactly as ``RobotLoader.__init__`` composes the
file name, without building a ``RobotWrapper``.  It is computed once and cached.

Importing this module is cheap: only the standard library; ``example_robot_data`` (which imports
Pinocchio) is imported the first time its table is needed.
"""

from __future__ import annotations

import functools
import os
import warnings
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from urdfkin.errors import InvalidInputError, UnknownRobotError, UrdfkinWarning, UrdfReadError

TUTORIAL_ARMS: tuple[str, ...] = ("planar_2r", "planar_3r", "planar_redundant", "pincher", "scara")
"""The tutorial's arms shipped with urdfkin (files ``urdf/<name>.urdf``, package ``urdfkin.arms``)."""

ARMS_PACKAGE = "urdfkin.arms"
URDF_SUFFIX = ".urdf"
XACRO_SUFFIX = ".xacro"

KIND_TUTORIAL = "tutorial"
KIND_EXAMPLE_ROBOT_DATA = "example-robot-data"
KIND_FILE = "file"
KIND_XACRO = "xacro"

# example-robot-data passes join(model_path, "../..") to Pinocchio as its package directory: its
# URDFs say package://example-robot-data/robots/<robot>_description/... and model_path ends in
# .../share/example-robot-data/robots.
_ERD_PACKAGE_ROOT = ("..", "..")


@dataclass(frozen=True)
class RobotSource:
    """Where a robot's URDF lives.

    Attributes:
        name: the robot's name (tutorial or example-robot-data name; the file stem for a file).
        urdf_path: absolute path of the URDF file.
        package_dirs: absolute folders against which ``package://`` URIs are resolved
            (``pin.buildGeomFromUrdf(..., package_dirs)``), most specific first.
        kind: ``"tutorial"``, ``"example-robot-data"``, ``"file"`` or ``"xacro"``.
        free_flyer: whether the example-robot-data loader adds a free-flyer root joint; validation
            then moves the base through that joint too (always ``False`` for tutorial arms and files).
        xacro_args: for a ``.xacro`` file, the ``(name, value)`` pairs given to its ``<xacro:arg>`` elements; its
            ``package_dirs`` are then where ``$(find pkg)`` and includes may look (with its folder).
    """

    name: str
    urdf_path: Path
    package_dirs: tuple[Path, ...]
    kind: str
    free_flyer: bool = False
    xacro_args: tuple[tuple[str, str], ...] = ()


SOURCE_TREE_ARMS = Path(__file__).resolve().parents[2] / "urdf"  # urdfkin/model/robots.py → the checkout
"""Where the tutorial arms are in a source checkout, where ``urdfkin.arms`` is not importable."""


def tutorial_urdf_path(name: str) -> Path:
    """Path of the tutorial arm ``name`` (one of :data:`TUTORIAL_ARMS`).

    Raises:
        UnknownRobotError: ``name`` is not a tutorial arm (lists the tutorial arms).
        UrdfReadError: the installed package lacks the file (a broken installation).
    """
    if name not in TUTORIAL_ARMS:
        raise UnknownRobotError(name, valid=TUTORIAL_ARMS)
    try:
        resource = resources.files(ARMS_PACKAGE).joinpath(name + URDF_SUFFIX)
    except ModuleNotFoundError:
        # Imported from a source checkout (e.g. Python started in the repository's root): the
        # arms are in the top-level urdf/ folder that installs as urdfkin.arms.
        resource = SOURCE_TREE_ARMS / (name + URDF_SUFFIX)
    if not isinstance(resource, Path) or not resource.is_file():
        raise UrdfReadError(f"tutorial arm {name!r}: {resource} is not a file in {ARMS_PACKAGE}")
    return resource


def example_robot_names() -> list[str]:
    """Sorted names of the URDF-based example-robot-data robots whose file was found.

    SDF-only loaders (e.g. ``cassie``) and loaders whose file is missing are left out; see
    :func:`example_robot_unmapped` for them and the reason.
    """
    return sorted(_example_robot_table()[0])


def example_robot_unmapped() -> dict[str, str]:
    """example-robot-data names that do not resolve to a URDF file, with the reason."""
    return dict(_example_robot_table()[1])


def robot_names() -> list[str]:
    """Every robot name :func:`resolve_robot` accepts: tutorial arms, then example-robot-data."""
    return list(TUTORIAL_ARMS) + [n for n in example_robot_names() if n not in TUTORIAL_ARMS]


def resolve_robot(robot: str | os.PathLike, *, package_dirs=(), xacro_args=None) -> RobotSource:
    """Resolve a robot reference: an existing file, a tutorial arm or an example-robot-data name.

    Args:
        robot: a path (``str`` or ``os.PathLike``; ``~`` is expanded) to a URDF file, or a name.
            An ``os.PathLike`` is always taken as a path, never as a name.
        package_dirs, xacro_args: for a ``.xacro`` file only (see :func:`xacro_source`);
            ``xacro_args`` for anything else is an InvalidInputError.

    Returns:
        The :class:`RobotSource`.  For a file: ``name`` is the file stem, ``package_dirs`` its
        folder and the folder above.

    Raises:
        UrdfReadError: ``robot`` reads as a path (an ``os.PathLike``, a string with a path
            separator or a ``.urdf``/``.xml`` suffix, or an existing directory) but is not a file.
        UnknownRobotError: an unknown name; ``valid`` lists every name, the message the nearest.
        InvalidInputError: ``robot`` is empty, or neither a ``str`` nor an ``os.PathLike``.
    """
    if not isinstance(robot, (str, os.PathLike)):
        raise InvalidInputError(f"robot must be a name or a path, got {type(robot).__name__}")
    if not os.fspath(robot).strip():
        raise InvalidInputError("robot must be a name or a path, got an empty string")
    path = Path(robot).expanduser()
    if path.suffix.lower() == XACRO_SUFFIX and path.is_file():
        return xacro_source(path, package_dirs=package_dirs, xacro_args=xacro_args)
    if xacro_args:
        raise InvalidInputError(f"{os.fspath(robot)}: xacro arguments apply only to a .xacro file")
    # A bare known name ("pincher", "ur5") means the robot, even if a file of that name happens to
    # lie in the current folder; anything that reads as a path (separator, .urdf suffix) is a path.
    if isinstance(robot, str) and not _reads_as_path(robot, path):
        if robot in TUTORIAL_ARMS:
            urdf = tutorial_urdf_path(robot)
            return RobotSource(robot, urdf, (urdf.parent,), KIND_TUTORIAL, free_flyer=False)
        table = _example_robot_table()[0]
        if robot in table:
            owner = _example_robot_aliases().get(robot)
            if owner is not None:
                others = [n for n in sorted(table) if n.startswith(robot + "_")]
                warnings.warn(UrdfkinWarning(
                    f"{robot}: example-robot-data loads it with the {owner} loader, the same file "
                    f"({table[robot].urdf_path.name})" + (f"; {', '.join(others)} load files of their own" if others
                                                          else "")), stacklevel=2)
            return table[robot]
    if path.is_file():
        return _file_source(path)
    if _reads_as_path(robot, path) or path.exists():
        if path.is_dir():
            problem = "is a directory, not a URDF file"
        elif path.exists():
            problem = "is not a regular file"
        elif path.is_symlink():
            problem = "is a broken symbolic link"
        else:
            problem = "does not exist"
        raise UrdfReadError(f"{os.fspath(robot)}: {problem}")
    raise UnknownRobotError(os.fspath(robot), valid=robot_names())


def _reads_as_path(robot: str | os.PathLike, path: Path) -> bool:
    """True if an unresolved reference was meant as a path rather than a name."""
    if isinstance(robot, os.PathLike):
        return True
    text = os.fspath(robot)
    has_separator = os.sep in text or (os.altsep is not None and os.altsep in text)
    return has_separator or path.suffix.lower() in (URDF_SUFFIX, ".xml", XACRO_SUFFIX)


def xacro_source(path: str | os.PathLike, *, package_dirs=(), xacro_args=None) -> RobotSource:
    """The RobotSource of the ``.xacro`` file at ``path``: name = the file name without ``.xacro`` and
    ``.urdf``; ``package_dirs`` = the given folders (canonical) where ``$(find pkg)``, includes and
    meshes may look besides the file's folder; ``xacro_args``: a mapping name → value (str).

    Raises UrdfReadError (not a file) and InvalidInputError (bad arguments)."""
    urdf = Path(path).expanduser().resolve()
    if not urdf.is_file():
        raise UrdfReadError(f"{os.fspath(path)}: is not a file")
    args = dict(xacro_args or {})
    for key, value in args.items():
        if not isinstance(key, str) or not key.strip() or not isinstance(value, str):
            raise InvalidInputError(f"xacro argument {key!r}: name and value must be strings (name:=value)")
    dirs = []
    for d in package_dirs:
        if not isinstance(d, (str, os.PathLike)):
            raise InvalidInputError(f"package_dirs: expected folder paths, got {type(d).__name__}")
        folder = Path(d).expanduser().resolve()
        if not folder.is_dir():
            raise InvalidInputError(f"package directory {os.fspath(d)}: is not a folder")
        dirs.append(folder)
    name = urdf.name[: -len(XACRO_SUFFIX)]
    name = name[: -len(URDF_SUFFIX)] if name.lower().endswith(URDF_SUFFIX) else name
    return RobotSource(name or urdf.stem, urdf, tuple(dict.fromkeys(dirs)), KIND_XACRO, free_flyer=False,
                       xacro_args=tuple(sorted(args.items())))


def ros_package_path(env=None) -> list[Path]:
    """The folders of ``ROS_PACKAGE_PATH`` (``os.pathsep``-separated; empty entries dropped)."""
    env = os.environ if env is None else env
    return [Path(p) for p in env.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p.strip()]


def _file_source(path: Path) -> RobotSource:
    urdf = path.resolve()
    return RobotSource(urdf.stem, urdf, (urdf.parent, urdf.parent.parent), KIND_FILE, free_flyer=False)


@functools.lru_cache(maxsize=1)
def _example_robot_aliases() -> dict[str, str]:
    """Names of example_robot_data ROBOTS whose loader class is another name's (the name its class is
    called after, UR5Loader → "ur5"): alias → that name. In example-robot-data 5.0.0 only "ur3" → "ur5"."""
    from example_robot_data import robots_loader

    out = {}
    for name, loader in robots_loader.ROBOTS.items():
        owner = loader.__name__.lower().removesuffix("loader")
        if owner != name and robots_loader.ROBOTS.get(owner) is loader:
            out[name] = owner
    return out


@functools.lru_cache(maxsize=1)
def _example_robot_table() -> tuple[dict[str, RobotSource], dict[str, str]]:
    """(name -> RobotSource, name -> reason it is unmapped) for example_robot_data ROBOTS.

    Mirrors ``example_robot_data.utils.RobotLoader.__init__``: a loader with ``urdf_filename``
    reads ``join(model_path, path, urdf_subpath, urdf_filename)`` where ``model_path`` is the
    class attribute or ``getModelPath(join(path, urdf_subpath, urdf_filename))``; one with only
    ``sdf_filename`` reads an SDF file (skipped here).  Subclasses that override ``__init__``
    (``PandaLoaderCollision``, ``TalosLegsLoader``, ``HumanLoader``) still read the same file;
    what they change afterwards in the Pinocchio model (collision capsules, a legs-only model,
    anthropometric scaling) is not reproduced: the source is the file the loader reads.
    """
    from example_robot_data import robots_loader  # lazy: imports pinocchio

    sources: dict[str, RobotSource] = {}
    unmapped: dict[str, str] = {}
    for name, loader in robots_loader.ROBOTS.items():
        source_or_reason = _source_from_loader(name, loader, robots_loader.getModelPath)
        if isinstance(source_or_reason, RobotSource):
            sources[name] = source_or_reason
        else:
            unmapped[name] = source_or_reason
    return sources, unmapped


def _source_from_loader(name: str, loader: type, get_model_path) -> RobotSource | str:
    """The RobotSource a loader class reads, or the reason (a string) it has none."""
    urdf_filename = getattr(loader, "urdf_filename", "")
    sdf_filename = getattr(loader, "sdf_filename", "")
    if not urdf_filename:
        if sdf_filename:
            return f"{loader.__name__} reads an SDF file ({sdf_filename}), not a URDF"
        return f"{loader.__name__} names no URDF file"
    if sdf_filename:
        return f"{loader.__name__} names both a URDF and an SDF file (the loader refuses it)"
    relative = os.path.join(loader.path, loader.urdf_subpath, urdf_filename)
    model_path = loader.model_path
    if model_path is None:
        try:
            model_path = get_model_path(relative)
        except OSError as err:
            return f"{loader.__name__}: {relative} not found in the installed data ({err})"
    urdf = Path(model_path, relative).resolve()
    if not urdf.is_file():
        return f"{loader.__name__}: {urdf} is not a file"
    # the loader's package directory, then the robots folder itself (for the few URDFs that say
    # package://<robot>_description/..., e.g. b1)
    package_dirs = (Path(model_path, *_ERD_PACKAGE_ROOT).resolve(), Path(model_path).resolve())
    return RobotSource(
        name=name,
        urdf_path=urdf,
        package_dirs=package_dirs,
        kind=KIND_EXAMPLE_ROBOT_DATA,
        free_flyer=bool(loader.free_flyer),
    )
