"""Meshcat scenes of a chain or a robot, static or animated along a trajectory.

:func:`build_scene` returns a :class:`Scene`: the list of lowered Meshcat commands that draw, in the
chain's **base frame**,

- the URDF's ``<visual>`` geometry of every link (primitives, and meshes read through the safe
  resolver :mod:`urdfkin.viz.meshes`), posed by Pinocchio's forward kinematics of the whole tree
  (joints off the chain at 0, locked joints at their values, mimic joints following their leaders);
  for a bare :class:`~urdfkin.chain.Chain` (no URDF) a stick figure through the joint axes instead;
- the base frame (at the origin) and the tool frame T_base_tip(q) as RGB triads;
- every screw axis: a revolute joint's as a line along ω through its axis point, a prismatic
  joint's as an arrow along v; each is attached to its joint's child link, so it moves with the arm
  and sits, at configuration q, on the axis of column i of the space Jacobian (App. C);
- optionally every link frame as a small triad;

at one configuration ``q`` (default: q = 0 clipped into the joint limits, :mod:`urdfkin.viz.shown`),
or animated through the rows of ``trajectory`` (one keyframe per row).  With ``interactive=True`` the
scene also carries what the page's joint sliders need (:mod:`urdfkin.viz.interactive`).
A robot with several leaves and no ``tip`` (no chain to speak of) is drawn whole at Pinocchio's neutral
configuration, with the axis of every 1-dof joint and no tool frame.
The scene is centred on the robot (the root node is shifted by −centre) and the camera placed to
frame it from a three-quarter view (:data:`VIEW_DIRECTION`); Meshcat's own grid and axes are hidden.
Nothing is opened but the URDF and the meshes the resolver allows; no Meshcat server is started (see :mod:`urdfkin.viz.html_export`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from urdfkin.lie import se3
from urdfkin.chain import Chain
from urdfkin.constants import ZERO_ROTATION
from urdfkin.errors import InvalidInputError

from urdfkin.viz import scene_parts as parts
from urdfkin.viz.limits import DEFAULT_LIMITS, Budget, ExportLimits
from urdfkin.viz.meshes import MeshError, load_mesh, mesh_roots
from urdfkin.viz.shown import default_configuration, describe
from urdfkin.viz.urdf_visuals import document_visuals

ROOT = "/meshcat/urdfkin"
DEFAULT_FPS = 30.0
CAMERA_FOV_DEG = 50.0
CAMERA_MARGIN = 1.5
VIEW_DIRECTION = (1.0, -0.75, 0.6)
"""Camera direction from the robot's centre, in the base frame (z up): a three-quarter view from the
front (+x), the right (−y) and above, the way robot arms are usually pictured."""
BASE_TRIAD, LINK_TRIAD, AXIS_LENGTH, AXIS_RADIUS, SKELETON_RADIUS = 0.15, 0.06, 0.35, 0.004, 0.012
"""Sizes as fractions of the robot's extent."""
MOVING_TOL = 1e-12
LOOP_REPEAT = 2201  # THREE.LoopRepeat
MESH_ERROR_POLICIES = ("raise", "skip")


@dataclass
class Scene:
    """A built scene: ``commands`` (lowered Meshcat commands, in order), ``warnings`` (meshes or
    textures left out), ``frames`` (keyframes of the animation, 0 when static), ``embedded_bytes``."""

    name: str
    commands: list[dict]
    warnings: list[str] = field(default_factory=list)
    frames: int = 0
    embedded_bytes: int = 0
    caption: str = ""  # which configuration is shown, whether within the limits (one line)
    interactive: dict | None = None  # the sliders' data (urdfkin.viz.interactive.page_data), or None


@dataclass
class PosedRobot:
    """What a scene draws, before it becomes commands (all poses in the base frame, meters)."""

    name: str
    Q: np.ndarray  # (N, n) configurations (N = 1 when static)
    poses: dict  # link name -> (N, 4, 4)
    axes: list  # (link name, unit twist (6,) in that link's frame), one per joint drawn
    tips: np.ndarray | None = None  # (N, 4, 4) T_base_tip, None without a chain
    visuals: list = field(default_factory=list)
    roots: object = None
    skeleton: Chain | None = None  # a bare chain, drawn as a stick figure
    chain: Chain | None = None  # the chain whose variables Q are (None for a whole robot)
    document: object = None  # the URDF's intake document (None for a bare chain)


def configurations(chain: Chain, q=None, trajectory=None, limits: ExportLimits = DEFAULT_LIMITS) -> np.ndarray:
    """The (N, n) configurations shown: the ``trajectory`` rows if given, else ``q`` (default: q = 0
    clipped into the joint limits, :func:`urdfkin.viz.shown.default_configuration`)."""
    if trajectory is not None:
        T = chain.check_q(trajectory)
        if T.ndim != 2 or T.shape[0] < 1:
            raise InvalidInputError(f"trajectory: expected shape (N, {chain.n}), got {T.shape}")
        Budget(limits).check_count("max_frames", T.shape[0], "trajectory")
        return T
    return (default_configuration(chain) if q is None else chain.check_q(q)).reshape(1, chain.n)


def chain_axes(chain: Chain) -> list:
    """(link, ξ in the link frame) for each factor: Ad(T_link_base) ξ̄_i at rest, on the child link."""
    return [(chain.link_names[i], se3.adjoint(se3.inverse(chain.link_homes[i])) @ xi)
            for i, xi in enumerate(chain.screw_axes)]


def _pose_tree(model, data, frame_ids: dict, base_fid: int, pin_configs, budget: Budget) -> dict:
    """Pose (N, 4, 4) in the base frame of every link, by Pinocchio FK over the whole tree."""
    import pinocchio as pin

    poses = {link: np.empty((len(pin_configs), 4, 4)) for link in frame_ids}
    for k, pq in enumerate(pin_configs):
        budget.check_time("computing link poses")
        pin.framesForwardKinematics(model, data, pq)
        T_base_world = se3.inverse(data.oMf[base_fid].homogeneous)
        for link, fid in frame_ids.items():
            poses[link][k] = T_base_world @ data.oMf[fid].homogeneous
    return poses


def _urdf_joint_axes(doc) -> list:
    """(child link, ξ in the child link frame) of every 1-dof joint: the URDF axis through the
    joint origin, which is the child link's origin (revolute: (a, 0); prismatic: (0, a))."""
    out = []
    for j in doc.joints:
        a = np.asarray(j.axis, float)
        if j.type in ("revolute", "continuous"):
            out.append((j.child, np.concatenate([a, np.zeros(3)])))
        elif j.type == "prismatic":
            out.append((j.child, np.concatenate([np.zeros(3), a])))
    return out


def pose_robot(robot, *, tip=None, base=None, locked=None, q=None, trajectory=None, package_dirs=(),
               limits: ExportLimits = DEFAULT_LIMITS, budget: Budget | None = None) -> PosedRobot:
    """What a scene of ``robot`` draws (arguments as for :func:`build_scene`), before any command:
    every link's pose (N, 4, 4) in the base frame, the joints' axes, the tips, the URDF visuals."""
    from urdfkin.model import convert
    from urdfkin.errors import AmbiguousTipError
    from urdfkin.model.loading import open_robot

    budget = Budget(limits) if budget is None else budget
    if isinstance(robot, Chain) and getattr(robot, "source", None) is None:
        Q = configurations(robot, q, trajectory, limits)
        poses = {name: P for name, P in zip(robot.link_names, np.moveaxis(robot.link_poses(Q), 1, 0))}
        return PosedRobot(robot.name, Q, poses, chain_axes(robot), robot.fk(Q), skeleton=robot, chain=robot)
    if isinstance(robot, Chain):  # a UrdfChain: its loaded robot (Pinocchio model and data) is reused
        loaded = robot.loaded
        opened = loaded.robot
    else:
        opened, loaded = open_robot(robot), None
    visuals = document_visuals(opened.document, limits=limits)  # the checked bytes, not the file again
    roots = mesh_roots(opened.source, package_dirs)
    if loaded is None:
        try:
            loaded = opened.chain(tip, base, locked)
        except AmbiguousTipError:
            if tip is not None or q is not None or trajectory is not None:
                raise
            return _whole_robot(opened, base, visuals, roots, budget)  # no chain: draw the whole tree
    chain = loaded.chain
    Q = configurations(chain, q, trajectory, limits)
    model, name = loaded.model, opened.name
    frame_ids = {link: convert.link_frame_id(model, name, link) for link in opened.document.links}
    poses = _pose_tree(model, loaded.data, frame_ids, loaded.base_frame_id, [loaded.pinocchio_q(x) for x in Q],
                       budget)
    return PosedRobot(name, Q, poses, chain_axes(chain), chain.fk(Q), visuals, roots, chain=chain,
                      document=opened.document)


def _whole_robot(opened, base, visuals, roots, budget) -> PosedRobot:
    """A robot without a chain (several leaves, no tip): every link at Pinocchio's neutral
    configuration, every 1-dof joint's axis, the base frame at ``base`` (default: the root link)."""
    import pinocchio as pin

    from urdfkin.model import convert

    model = opened.check_model
    doc = opened.document
    base_link = doc.root if base is None else convert.resolve_frame(doc, opened.name, base)
    frame_ids = {link: convert.link_frame_id(model, opened.name, link) for link in doc.links}
    poses = _pose_tree(model, opened.check_data, frame_ids, frame_ids[base_link], [pin.neutral(model)], budget)
    return PosedRobot(opened.name, np.zeros((1, 0)), poses, _urdf_joint_axes(doc), None, visuals, roots, document=doc)


def _extent(posed: PosedRobot, frame_points=None) -> tuple[np.ndarray, np.ndarray]:
    """Centre (3,) and extent (3,) of the box around the base, the tips, every link origin and
    ``frame_points`` (k, 3)."""
    pts = [np.zeros((1, 3))] + ([posed.tips[:, :3, 3]] if posed.tips is not None else [])
    if frame_points is not None:
        pts.append(np.asarray(frame_points, dtype=float).reshape(-1, 3))
    pts = np.concatenate(pts + [P[:, :3, 3] for P in posed.poses.values()])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return (lo + hi) / 2, hi - lo


def _camera(radius: float) -> list[dict]:
    """Commands placing the default camera to frame a sphere of ``radius`` at the (shifted) origin,
    seen from :data:`VIEW_DIRECTION`, and hiding Meshcat's grid and axes."""
    direction = np.asarray(VIEW_DIRECTION, float) / np.linalg.norm(VIEW_DIRECTION)
    distance = CAMERA_MARGIN * radius / np.sin(np.radians(CAMERA_FOV_DEG) / 2)
    X, Y, Z = direction * distance
    camera = parts.perspective_camera(CAMERA_FOV_DEG, distance / 100, distance * 100)
    return [
        {"type": "set_object", "path": "/Cameras/default/rotated", "object": camera},
        # the camera's parent is rotated +90° about x (y up): world (X, Y, Z) is (X, Z, −Y) there
        parts.set_property("/Cameras/default/rotated/<object>", "position", [float(X), float(Z), float(-Y)]),
        parts.set_property("/Grid", "visible", False),
        parts.set_property("/Axes", "visible", False),
    ]


def _draw_visuals(posed: PosedRobot, node_path, ids, on_mesh_error, limits, budget, warnings) -> list[dict]:
    cmds = []
    for vis in posed.visuals:
        budget.check_time("embedding meshes")
        path = f"{node_path(vis.link)}/visual{vis.index}"
        T = vis.T_link_visual
        if vis.kind == "mesh":
            try:
                mesh_file = load_mesh(vis.filename, posed.roots, limits=limits, budget=budget)
            except MeshError as err:
                if on_mesh_error == "raise":
                    raise
                warnings.append(f"link {vis.link!r} visual {vis.index}: {err}")
                continue
            warnings += mesh_file.warnings
            cmds += parts.mesh(path, mesh_file, vis.rgba, ids)
            T = T @ np.diag([*vis.scale, 1.0])
        else:
            cmds += parts.primitive(path, vis.kind, vis.size, vis.rgba, ids)
        cmds.append(parts.set_transform(path, T))
    return cmds


def _skeleton(chain: Chain, node_path, radius: float, ids) -> list[dict]:
    """A stick figure: rods between consecutive joint axes, each rigid in the link it belongs to."""
    homes = chain.link_homes
    points, prev = [], np.zeros(3)
    for i, xi in enumerate(chain.screw_axes):
        w, v = xi[:3], xi[3:]
        if np.linalg.norm(w) < ZERO_ROTATION:
            p = homes[i][:3, 3]
        else:
            p0 = np.cross(w, v)
            p = p0 + w * float(w @ (prev - p0))
        points.append(p)
        prev = p
    points.append(chain.home[:3, 3])
    cmds, start, frame_home, parent = [], np.zeros(3), np.eye(4), ROOT + "/base"
    for i, p in enumerate(points):
        local = se3.inverse(frame_home)
        a, b = ((local @ np.append(x, 1.0))[:3] for x in (start, p))
        cmds += parts.rod(f"{parent}/bone", a, b, radius, 0x555555, ids)
        if i < chain.m:
            cmds += parts.primitive(f"{node_path(chain.link_names[i])}/joint", "sphere", [2 * radius],
                                    (0.25, 0.25, 0.25, 1.0), ids)
            cmds.append(parts.set_transform(f"{node_path(chain.link_names[i])}/joint",
                                            se3.translation((se3.inverse(homes[i]) @ np.append(p, 1))[:3])))
            start, frame_home, parent = p, homes[i], node_path(chain.link_names[i])
    return cmds


def _animation(moving: dict, frames: int, fps: float, budget: Budget) -> dict:
    """The set_animation command: a position + quaternion track per moving node, one key per row."""
    budget.check_count("max_animation_keys", len(moving) * frames, "animation keyframes")
    animations = []
    for path, P in moving.items():
        budget.check_time("building the animation")
        tracks = [
            {"name": ".position", "type": "vector3",
             "keys": [{"time": k, "value": [float(x) for x in T[:3, 3]]} for k, T in enumerate(P)]},
            {"name": ".quaternion", "type": "quaternion",
             "keys": [{"time": k, "value": parts.quaternion_xyzw(T)} for k, T in enumerate(P)]},
        ]
        animations.append({"path": path, "clip": {"fps": float(fps), "name": "default", "tracks": tracks}})
    return {"type": "set_animation", "path": "", "animations": animations,
            "options": {"play": True, "repetitions": float("inf"), "loopMode": LOOP_REPEAT}}


def build_scene(robot, *, tip: str | None = None, base: str | None = None, locked=None, q=None,
                trajectory=None, package_dirs=(), link_frames: bool = False, fps: float = DEFAULT_FPS,
                on_mesh_error: str = "raise", limits: ExportLimits = DEFAULT_LIMITS,
                interactive: bool = False, frame_points=None) -> Scene:
    """The Meshcat scene of ``robot`` (a name, URDF path, or Chain) at ``q`` or along ``trajectory``.

    Args:
        robot: robot reference (see :func:`urdfkin.load`) or a :class:`Chain` (a chain from
            ``urdfkin.load`` draws its URDF; any other chain a stick figure).
        tip, base, locked: the chain, as for :func:`urdfkin.load` (ignored for a Chain).
        q: (n,) configuration shown (default: q = 0 clipped into the joint limits), radians/meters.
        trajectory: (N, n) configurations, played as an animation at ``fps`` rows per second
            (the page opens at its first row; ``q`` is then ignored).
        package_dirs: extra mesh roots (``--package-dir``), see :mod:`urdfkin.viz.meshes`.
        link_frames: also draw every link frame.
        on_mesh_error: ``"raise"`` the first MeshError, or ``"skip"`` the visual and list it in
            ``Scene.warnings``.
        limits: :class:`~urdfkin.viz.limits.ExportLimits`.
        interactive: also attach the data of the page's joint sliders (``Scene.interactive``); needs a
            chain (a tip) and excludes ``trajectory``.
        frame_points: (k, 3) further points (base frame) the camera should frame, e.g. a workspace cloud.
    """
    if on_mesh_error not in MESH_ERROR_POLICIES:
        raise InvalidInputError(f"on_mesh_error must be one of {MESH_ERROR_POLICIES}, got {on_mesh_error!r}")
    if not (np.isfinite(fps) and fps > 0):
        raise InvalidInputError(f"fps must be positive, got {fps!r}")
    if interactive and trajectory is not None:
        raise InvalidInputError("interactive and trajectory exclude each other (sliders or an animation)")
    budget = Budget(limits)
    posed = pose_robot(robot, tip=tip, base=base, locked=locked, q=q, trajectory=trajectory,
                       package_dirs=package_dirs, limits=limits, budget=budget)
    if interactive and posed.chain is None:  # an interactive page needs a chain
        from urdfkin.errors import AmbiguousTipError

        raise AmbiguousTipError(posed.name, posed.document.leaves)
    _, extent = _extent(posed)  # sizes of triads and axes: the robot's
    center, view = _extent(posed, frame_points)  # what the camera frames
    size = max(float(np.linalg.norm(extent)), 1e-3)
    ids, names, warnings = parts.Ids(), parts.Names(), []
    node_path = lambda link: f"{ROOT}/links/{names(link)}"  # noqa: E731

    cmds = _camera(max(float(np.linalg.norm(view)), 1e-3) / 2)
    cmds.append(parts.set_transform(ROOT, se3.translation(-center)))
    cmds += parts.triad(f"{ROOT}/base/frame", BASE_TRIAD * size, ids)
    for link, P in posed.poses.items():
        cmds.append(parts.set_transform(node_path(link), P[0]))
    if posed.skeleton is not None:
        cmds += _skeleton(posed.skeleton, node_path, SKELETON_RADIUS * size, ids)
    else:
        cmds += _draw_visuals(posed, node_path, ids, on_mesh_error, limits, budget, warnings)
    if link_frames:
        for link in posed.poses:
            cmds += parts.triad(f"{node_path(link)}/frame", LINK_TRIAD * size, ids)
    for i, (link, xi_link) in enumerate(posed.axes):
        color = parts.AXIS_COLORS[i % len(parts.AXIS_COLORS)]
        cmds += parts.screw_axis(f"{node_path(link)}/axis{i + 1}", xi_link, np.zeros(3),
                                 AXIS_LENGTH * size, AXIS_RADIUS * size, color, ids)
    moving = {}
    if posed.tips is not None:
        cmds += parts.triad(f"{ROOT}/tool/frame", BASE_TRIAD * size, ids)
        cmds.append(parts.set_transform(f"{ROOT}/tool", posed.tips[0]))
        moving[f"{ROOT}/tool"] = posed.tips
    frames = len(posed.Q)
    if frames > 1:
        moving.update({node_path(link): P for link, P in posed.poses.items()
                       if np.max(np.abs(P - P[0])) > MOVING_TOL})
        cmds.append(_animation(moving, frames, fps, budget))
    budget.check_time("building the scene")
    scene = Scene(posed.name, cmds, warnings, frames=frames if frames > 1 else 0,
                  embedded_bytes=budget.embedded_bytes, caption=_caption(posed, q, trajectory))
    if interactive:
        from urdfkin.viz.interactive import page_data

        scene.interactive = page_data(posed, node_path, -center, size, describe(posed.chain, q))
    return scene


def _caption(posed: PosedRobot, q, trajectory) -> str:
    """One line saying what is shown: the configuration and whether it is within the joint limits."""
    chain = posed.chain
    if chain is None:
        return f"{posed.name}: every link at Pinocchio's neutral configuration (no chain: several leaves, no tip)."
    head = f"{chain.name}: {chain.base} → {chain.tip}. "
    if trajectory is not None:
        outside = int(np.count_nonzero(~chain.within_limits(posed.Q)))
        return head + (f"Animation of {len(posed.Q)} configurations, "
                       + ("all within the joint limits." if not outside else f"{outside} OUTSIDE the joint limits."))
    return head + describe(chain, q).sentence(chain)
