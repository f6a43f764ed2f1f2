"""urdfkin: screw axes, product-of-exponentials kinematics, Jacobians and IK for arms described in URDF.

    >>> import urdfkin
    >>> chain = urdfkin.load("pincher")          # a tutorial arm, an example-robot-data robot or a path
    >>> chain.screw_axes                          # (n, 6) unit twists (ω, v) in the base frame at q = 0
    >>> chain.fk([0.1, 0.2, 0.3, 0.4])            # (4, 4) T_base_tool
    >>> chain.jacobian([0.1, 0.2, 0.3, 0.4], "space")   # (6, n), rows (ω; v)

Heavy modules (Pinocchio, yourdfpy) are imported on first use, so ``import urdfkin`` stays cheap.
"""

from urdfkin.lazy import lazy_getattr

from urdfkin.chain import Chain, Coupling
from urdfkin.errors import UrdfkinError

__version__ = "0.1.0"

# public name -> module that defines it (imported lazily)
_LAZY = {
    "load": "model.loading",
    "list_tips": "model.loading",
    "load_robot": "model.loading",
    "from_dh": "dh",
    "to_dh": "dh_extract",
    "DHTable": "dh_table",
    "LinkChain": "links",
    "PlanarView": "planar",
    "is_planar": "planar",
    "validate": "model.validation",
    "analyze": "report",
    "resolve_robot": "model.robots",
}

# subpackages and modules reachable as attributes after a bare ``import urdfkin`` (urdfkin.ik.solve ...)
_SUBMODULES = ("ik", "control", "viz", "workspace", "lie", "kernels", "model", "dh", "dh_extract", "dh_table", "geometry", "links",
               "planar", "constants")

__all__ = ["Chain", "Coupling", "UrdfkinError", "__version__", *_LAZY, *_SUBMODULES]


__getattr__ = lazy_getattr(__name__, _LAZY, _SUBMODULES)


def __dir__():
    return sorted(set(globals()) | set(__all__))
