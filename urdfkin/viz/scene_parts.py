"""Meshcat scene commands for the parts of a robot scene: primitives, meshes, triads, screw axes.

Every function returns *lowered* Meshcat commands: plain dicts in the format ``meshcat.Visualizer``
sends to its server (meshcat-python 0.3.2's ``geometry.py`` / ``commands.py``; three.js JSON object
format 4.5), written here directly so that exporting imports none of meshcat's Python (its
``Visualizer`` module pulls in zmq, tornado and IPython).  Object ids are deterministic
(:class:`Ids`) rather than meshcat's ``uuid1`` (which embeds the machine's MAC address), so an export
is reproducible byte for byte and leaks nothing about the machine.

Meshcat conventions: a node's ``set_transform`` matrix is column-major 4×4; a Cylinder's axis is its
local y (URDF cylinders are along z: :data:`Y_TO_Z`); colours are 0xRRGGBB integers.
"""

from __future__ import annotations

import re
import uuid

import numpy as np

from urdfkin.constants import ZERO_ROTATION
from urdfkin.lie import so3

from urdfkin.viz.meshes import MeshFile

Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
"""Rotation by +90° about x: maps meshcat's cylinder axis (y) onto the URDF's (z)."""
DEFAULT_RGBA = (0.7, 0.7, 0.72, 1.0)
TRIAD_RGB = (0xE41A1C, 0x4DAF4A, 0x377EB8)
"""x, y, z axes of a frame triad: red, green, blue."""
AXIS_COLORS = (0xD62728, 0x2CA02C, 0x1F77B4, 0xFF7F0E, 0x9467BD, 0x8C564B, 0xE377C2, 0x17BECF)
"""Screw axis i gets AXIS_COLORS[i mod 8] (joint 1 red, 2 green, 3 blue as in Figure 7.2)."""
TRIAD_RADIUS_RATIO = 1 / 25
ARROW_HEAD_RATIO = 0.25
FLOAT32_EXT_CODE = 0x17  # msgpack extension code of a Float32Array for the viewer
_UNSAFE_NAME = re.compile(r"[^A-Za-z0-9_.\-]")
MAX_NAME = 64


class Ids:
    """Deterministic ids for scene elements (``00000000-0000-0000-0000-000000000001``, ...)."""

    def __init__(self):
        self.count = 0

    def next(self) -> str:
        self.count += 1
        return str(uuid.UUID(int=self.count))


class Names:
    """Safe, unique Meshcat path segments for arbitrary URDF names (no '/', no markup)."""

    def __init__(self):
        self.used: dict[str, str] = {}
        self.taken: set[str] = set()

    def __call__(self, name: str) -> str:
        if name in self.used:
            return self.used[name]
        base = _UNSAFE_NAME.sub("_", name)[:MAX_NAME] or "_"
        safe, k = base, 1
        while safe in self.taken:
            k += 1
            safe = f"{base}~{k}"
        self.used[name] = safe
        self.taken.add(safe)
        return safe


def rgb_int(rgba) -> int:
    """(r, g, b[, a]) in [0, 1] → 0xRRGGBB."""
    r, g, b = (int(round(255 * min(max(float(c), 0.0), 1.0))) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


def set_transform(path: str, T) -> dict:
    """The lowered set_transform command placing node ``path`` at T (4, 4) in its parent's frame."""
    return {"type": "set_transform", "path": path, "matrix": [float(x) for x in np.asarray(T, float).T.ravel()]}


def set_property(path: str, prop: str, value) -> dict:
    return {"type": "set_property", "path": path, "property": prop, "value": value}


IDENTITY16 = [float(x) for x in np.eye(4).ravel()]
SPHERE_SEGMENTS, CYLINDER_SEGMENTS = 20, 50
DOUBLE_SIDE = 2  # THREE.DoubleSide


def box_geometry(size) -> dict:
    return {"type": "BoxGeometry", "width": float(size[0]), "height": float(size[1]), "depth": float(size[2])}


def sphere_geometry(radius: float) -> dict:
    return {"type": "SphereGeometry", "radius": float(radius), "widthSegments": SPHERE_SEGMENTS,
            "heightSegments": SPHERE_SEGMENTS}


def cylinder_geometry(height: float, radius_top: float, radius_bottom: float | None = None) -> dict:
    """A cylinder (cone if ``radius_top`` = 0) along the local y axis, centred at the origin."""
    return {"type": "CylinderGeometry", "radiusTop": float(radius_top),
            "radiusBottom": float(radius_top if radius_bottom is None else radius_bottom),
            "height": float(height), "radialSegments": CYLINDER_SEGMENTS}


def lambert(color: int, opacity: float = 1.0) -> dict:
    """A MeshLambertMaterial (as meshcat's GenericMaterial lowers it)."""
    return {"type": "MeshLambertMaterial", "color": int(color), "reflectivity": 0.5, "side": DOUBLE_SIDE,
            "transparent": bool(opacity != 1), "opacity": float(opacity), "linewidth": 1.0,
            "wireframe": False, "wireframeLinewidth": 1.0, "vertexColors": 0}


def set_mesh(path: str, geometry: dict, material: dict, ids: Ids) -> dict:
    """set_object of a three.js Mesh of ``geometry`` and ``material`` at ``path``."""
    geometry = {"uuid": ids.next(), **geometry}
    material = {"uuid": ids.next(), **material}
    obj = {"metadata": {"version": 4.5, "type": "Object"}, "geometries": [geometry], "materials": [material],
           "object": {"uuid": ids.next(), "type": "Mesh", "geometry": geometry["uuid"],
                      "material": material["uuid"], "matrix": list(IDENTITY16)}}
    return {"type": "set_object", "path": path, "object": obj}


def perspective_camera(fov: float, near: float, far: float) -> dict:
    """A three.js PerspectiveCamera object (as meshcat's PerspectiveCamera lowers it)."""
    return {"object": {"uuid": "camera", "type": "PerspectiveCamera", "aspect": 1.0, "far": float(far),
                       "filmGauge": 35, "filmOffset": 0, "focus": 10, "fov": float(fov), "near": float(near),
                       "zoom": 1}}


def primitive(path: str, kind: str, size, rgba, ids: Ids) -> list[dict]:
    """Commands drawing a URDF primitive (box, cylinder along z, sphere, capsule along z) at ``path``."""
    rgba = DEFAULT_RGBA if rgba is None else rgba
    mat = lambert(rgb_int(rgba), rgba[3])
    if kind == "box":
        return [set_mesh(path, box_geometry(size), mat, ids)]
    if kind == "sphere":
        return [set_mesh(path, sphere_geometry(size[0]), mat, ids)]
    radius, length = float(size[0]), float(size[1])
    cmds = [set_mesh(f"{path}/body", cylinder_geometry(length, radius), mat, ids),
            set_transform(f"{path}/body", Y_TO_Z)]
    if kind == "capsule":
        for k, z in enumerate((-length / 2, length / 2)):
            cmds += [set_mesh(f"{path}/cap{k}", sphere_geometry(radius), mat, ids),
                     set_transform(f"{path}/cap{k}", _translation([0, 0, z]))]
    return cmds


def mesh(path: str, mesh_file: MeshFile, rgba, ids: Ids) -> list[dict]:
    """Commands drawing a mesh read by :func:`urdfkin.viz.meshes.load_mesh` at ``path``.

    STL and OBJ (as triangles) take the URDF colour (default grey); a DAE keeps its own materials, its textures
    embedded from ``mesh_file.resources`` only.
    """
    import umsgpack

    if mesh_file.format == "dae":
        obj = {"metadata": {"version": 4.5, "type": "Object"}, "geometries": [], "materials": [],
               "object": {"uuid": ids.next(), "type": "_meshfile_object", "format": "dae",
                          "data": mesh_file.data, "resources": dict(mesh_file.resources),
                          "matrix": list(IDENTITY16)}}
        return [{"type": "set_object", "path": path, "object": obj}]
    # stl, obj: non-indexed triangles; the viewer computes flat normals
    geometry = {"type": "BufferGeometry", "data": {"attributes": {"position": {
        "itemSize": 3, "type": "Float32Array", "normalized": False,
        "array": umsgpack.Ext(FLOAT32_EXT_CODE, bytes(mesh_file.data))}}}}
    rgba = DEFAULT_RGBA if rgba is None else rgba
    return [set_mesh(path, geometry, lambert(rgb_int(rgba), rgba[3]), ids)]


def point_cloud(path: str, points, colors, size: float, ids: Ids, opacity: float = 1.0) -> dict:
    """set_object of a three.js Points cloud at ``path``: points (k, 3) in the parent frame (m), colors
    (k, 3) RGB in [0, 1], drawn as squares of ``size`` (m, shrinking with distance), see-through below
    opacity 1 (then they do not hide one another or the robot); as meshcat's PointCloud lowers it
    (float32 attributes)."""
    import umsgpack

    def attribute(a):
        data = np.ascontiguousarray(a, dtype=np.float32).tobytes()
        return {"itemSize": 3, "type": "Float32Array", "normalized": False,
                "array": umsgpack.Ext(FLOAT32_EXT_CODE, data)}

    geometry = {"uuid": ids.next(), "type": "BufferGeometry",
                "data": {"attributes": {"position": attribute(points), "color": attribute(colors)}}}
    material = {"uuid": ids.next(), "type": "PointsMaterial", "color": 0xFFFFFF, "size": float(size),
                "vertexColors": 2, "transparent": bool(opacity < 1), "opacity": float(opacity),
                "depthWrite": bool(opacity >= 1)}
    obj = {"metadata": {"version": 4.5, "type": "Object"}, "geometries": [geometry], "materials": [material],
           "object": {"uuid": ids.next(), "type": "Points", "geometry": geometry["uuid"],
                      "material": material["uuid"], "matrix": list(IDENTITY16)}}
    return {"type": "set_object", "path": path, "object": obj}


def _translation(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _y_to(direction) -> np.ndarray:
    """Rotation (3, 3) taking the unit y axis onto the unit vector ``direction``."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    y = np.array([0.0, 1.0, 0.0])
    axis = np.cross(y, d)
    s, c = np.linalg.norm(axis), float(y @ d)
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    return so3.exp(axis / s * np.arctan2(s, c))


def rod(path: str, start, end, radius: float, color: int, ids: Ids) -> list[dict]:
    """A cylinder of ``radius`` from point ``start`` to ``end`` (parent coordinates)."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    length = float(np.linalg.norm(end - start))
    if length < 1e-12:
        return []
    T = _translation((start + end) / 2)
    T[:3, :3] = _y_to(end - start)
    return [set_mesh(path, cylinder_geometry(length, radius), lambert(color), ids), set_transform(path, T)]


def arrow(path: str, start, direction, length: float, radius: float, color: int, ids: Ids) -> list[dict]:
    """An arrow from ``start`` along ``direction``: a shaft and a cone head (parent coordinates)."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    head = ARROW_HEAD_RATIO * length
    tip = np.asarray(start, float) + length * d
    T = _translation(tip - head / 2 * d)
    T[:3, :3] = _y_to(d)
    cone = cylinder_geometry(head, 0.0, 3 * radius)
    return rod(f"{path}/shaft", start, tip - head * d, radius, color, ids) + [
        set_mesh(f"{path}/head", cone, lambert(color), ids), set_transform(f"{path}/head", T)]


def triad(path: str, length: float, ids: Ids) -> list[dict]:
    """A frame triad at ``path``: x, y, z axes of ``length`` as red, green, blue rods."""
    cmds = []
    for k, (name, color) in enumerate(zip("xyz", TRIAD_RGB)):
        cmds += rod(f"{path}/{name}", np.zeros(3), length * np.eye(3)[k], length * TRIAD_RADIUS_RATIO, color, ids)
    return cmds


def screw_axis(path: str, xi, near, length: float, radius: float, color: int, ids: Ids) -> list[dict]:
    """A unit twist ξ = (ω, v) in the parent frame: revolute → a line (thin rod) along ω through the
    axis point nearest ``near``; prismatic (ω = 0) → an arrow along v starting at ``near``."""
    xi = np.asarray(xi, float)
    w, v = xi[:3], xi[3:]
    near = np.asarray(near, float)
    if np.linalg.norm(w) < ZERO_ROTATION:
        return arrow(path, near, v, length, radius, color, ids)
    w = w / np.linalg.norm(w)
    p0 = np.cross(w, v)  # axis point nearest the origin (|ω| = 1), App. B.3 / errata
    p = p0 + w * float(w @ (near - p0))
    return rod(path, p - w * length / 2, p + w * length / 2, radius, color, ids)


def quaternion_xyzw(T) -> list[float]:
    """Unit quaternion (x, y, z, w) of the rotation block of T (4, 4) (three.js order), w >= 0."""
    R = np.asarray(T, float)[:3, :3]
    t = np.trace(R)
    candidates = [1 + t, 1 + R[0, 0] - R[1, 1] - R[2, 2], 1 - R[0, 0] + R[1, 1] - R[2, 2],
                  1 - R[0, 0] - R[1, 1] + R[2, 2]]
    k = int(np.argmax(candidates))
    s = 2 * np.sqrt(max(candidates[k], 0.0))
    if k == 0:
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4]
    elif k == 1:
        q = [s / 4, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s, (R[2, 1] - R[1, 2]) / s]
    elif k == 2:
        q = [(R[0, 1] + R[1, 0]) / s, s / 4, (R[1, 2] + R[2, 1]) / s, (R[0, 2] - R[2, 0]) / s]
    else:
        q = [(R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, s / 4, (R[1, 0] - R[0, 1]) / s]
    q = np.array(q) / np.linalg.norm(q)
    return [float(x) for x in (q if q[3] >= 0 else -q)]
