"""Singular configurations: where the task Jacobian J̃ loses rank, found, refined and classified.

Random configurations are almost never exactly singular, so the search starts from seeded random
configurations and walks each onto the singular set by Newton steps on the smallest relevant singular
value: with σ = σ_rank(J̃(q)) and its singular vectors u, v, f(q) = uᵀ J̃(q) v is smooth with
f = σ and ∇f_j = uᵀ (∂J̃/∂q_j) v (first-order perturbation of a simple singular value; central
differences of J̃), and q ← q − σ ∇f / ‖∇f‖² moves to the nearest point where σ = 0.
A configuration counts as singular when σ_rank / σ_1 < SINGULAR_RTOL (J̃ is dimensionless — its
velocity rows are divided by the arm's length scale — so the tolerance does not depend on units).

For each singular configuration q*:

- ``null``: the right singular vector v, the joint motion that moves the tip nowhere in the task
  space, and ``joints``: the joints taking part in it (|v_j| ≥ SUPPORT_TOL · max |v|);
- ``defining``: each joint's share of the normal space of the singular set (spanned by ∇(uᵀ J̃ v) over
  the null vectors v), i.e. which joints' values make the singularity, and ``defined_by`` those above
  DEFINING_TOL;
- ``kind``, from those shares: ``wrist`` when only wrist joints (the last three of an arm with six or
  more) define it (UR5: θ5 = 0); ``elbow`` when each defining joint fixes it alone (share 1), none of
  them the first (UR5: θ3 = 0, the arm stretched or folded; planar 2R: θ2 = 0, π); ``shoulder`` when
  a relation between joints, one of the first three among them, defines it (UR5: the wrist over the
  plane of axes 1 and 2); else ``other``;
- ``boundary``: the tip lies on the edge of the reached positions (its voxel has an unreached
  neighbour in the map), as stretched or folded arms do.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from urdfkin.workspace.measures import TaskSpace, task_jacobian
from urdfkin.workspace.sampling import chunk_generator

SINGULAR_RTOL = 1e-8
"""σ_rank / σ_1 of the dimensionless task Jacobian below this: singular."""
SUPPORT_TOL = 0.05
"""A joint takes part in the null motion when its share is at least this of the largest."""
DEFINING_TOL = 1e-6
"""A joint defines the singular set when its share of the normal space exceeds this; it fixes it alone
(an elbow) when its share is within this of 1 (finite differences make errors of ~1e-10)."""
REFINE_STEPS = 40
MAX_STEP = 0.5
"""Largest Newton step (rad or m): a start far from any singularity does not jump across the joint box."""
FD_STEP = 1e-6
"""Central-difference step of ∂J̃/∂q (rad, m)."""
DEFAULT_STARTS = 1000
SINGULARITY_STREAM = 1 << 62
"""spawn_key of the search's generator, far from the chunk indices of the map."""
WRIST_JOINTS = 3
KINDS = ("wrist", "elbow", "shoulder", "other")


@dataclass
class Singularities:
    """Singular configurations found (K of them, n joints):

    q (K, n); sigma (K,) σ_rank/σ_1 there; null (K, n) the null motion v (unit, largest entry positive)
    and null_joints (K,) the names taking part, joined by '+'; defining (K, n) each joint's share
    P_jj ∈ [0, 1] of the normal space of the singular set (1: that joint's value alone fixes it) and
    defined_by (K,) the names with a share above DEFINING_TOL; kind (K,) wrist / elbow / shoulder / other;
    tip (K, 3) tip positions (m); boundary (K,) bool; starts: configurations the search began from;
    names: the joint names."""

    q: np.ndarray
    sigma: np.ndarray
    null: np.ndarray
    null_joints: np.ndarray
    defining: np.ndarray
    defined_by: np.ndarray
    kind: np.ndarray
    tip: np.ndarray
    boundary: np.ndarray
    starts: int
    names: tuple = ()

    def families(self) -> list[dict]:
        """One row per (kind, defining joints): count, how many on the boundary, a representative q."""
        rows: dict = {}
        for i in range(len(self.q)):
            key = (str(self.kind[i]), str(self.defined_by[i]))
            row = rows.setdefault(key, {"kind": key[0], "defined_by": key[1], "count": 0, "boundary": 0,
                                        "example": self.q[i], "null_joints": str(self.null_joints[i])})
            row["count"] += 1
            row["boundary"] += int(self.boundary[i])
        return sorted(rows.values(), key=lambda r: (KINDS.index(r["kind"]), -r["count"]))

    def arrays(self) -> dict:
        """The arrays written to workspace.npz (keys singular_*)."""
        return {"singular_q": self.q, "singular_sigma": self.sigma, "singular_null": self.null,
                "singular_null_joints": self.null_joints, "singular_defining": self.defining,
                "singular_defined_by": self.defined_by, "singular_kind": self.kind, "singular_tip": self.tip,
                "singular_boundary": self.boundary}


def _support(x: np.ndarray) -> np.ndarray:
    a = np.abs(x)
    return a >= SUPPORT_TOL * a.max() if a.max() > 0 else np.zeros_like(a, dtype=bool)


def _support_names(x, names) -> str:
    return "+".join(n for n, keep in zip(names, _support(x)) if keep)


def _jt(chain, Q, space):
    return task_jacobian(chain.fk(Q), chain.jacobian(Q, "space"), space)


def _singular_triplets(A, rank: int):
    """σ_rank / σ_1, σ_rank, u, v of each A (k, d, n)."""
    U, s, Vt = np.linalg.svd(A)
    i = rank - 1
    top = np.where(s[:, 0] > 0, s[:, 0], 1.0)
    return s[:, i] / top, s[:, i], U[:, :, i], Vt[:, i, :]


def _gradients(chain, Q, space, u, v) -> np.ndarray:
    """∇_q (uᵀ J̃(q) v) (k, n) by central differences, u and v held fixed."""
    k, n = Q.shape
    steps = np.eye(n) * FD_STEP
    shifted = np.concatenate([(Q[:, None, :] + steps).reshape(-1, n), (Q[:, None, :] - steps).reshape(-1, n)])
    A = _jt(chain, shifted, space).reshape(2, k, n, *u.shape[1:], n)
    f = np.einsum("skjdm,kd,km->skj", A, u, v)
    return (f[0] - f[1]) / (2 * FD_STEP)


def _classify(share: np.ndarray, n: int, task: int) -> str:
    """The kind of a singular set from each joint's share (n,) of its normal space (see the module)."""
    support = np.flatnonzero(share > DEFINING_TOL)
    wrist = set(range(n - WRIST_JOINTS, n)) if (task == 0 and n >= 6) else set()
    if support.size and set(support.tolist()) <= wrist:
        return "wrist"
    if support.size and 0 not in support and np.all(share[support] >= 1 - DEFINING_TOL):
        return "elbow"  # each defining joint at a value of its own: stretched or folded links
    if support.size and np.any(support < WRIST_JOINTS):
        return "shoulder"
    return "other"


def _normal_shares(chain, Q, space, U, Vt) -> np.ndarray:
    """Each joint's share (K, n) of the normal space of the singular set at Q (K, n): the span of
    ∇(uᵀ J̃ v) over the right null vectors v (u: the left singular vector of σ_rank)."""
    K, n = Q.shape
    if K == 0:
        return np.zeros((0, n))
    u = U[:, :, space.rank - 1]
    grads = np.stack([_gradients(chain, Q, space, u, Vt[:, k, :]) for k in range(space.rank - 1, n)], axis=1)
    _, s, basis = np.linalg.svd(grads, full_matrices=False)  # (K, c, n): rows span the normal space
    keep = s > DEFINING_TOL * s[:, :1]
    return np.einsum("kc,kcn->kn", keep, basis ** 2)


def _on_boundary(vmap, tips: np.ndarray) -> np.ndarray:
    """Whether each tip's voxel has an unreached neighbour (26-neighbourhood; outside the grid counts)."""
    if vmap is None:
        return np.zeros(len(tips), dtype=bool)
    from urdfkin.workspace.measures import voxel_index

    g = vmap.grid
    reached = np.pad(vmap.counts.reshape(g.shape) > 0, 1, constant_values=False)
    ijk = np.stack(np.unravel_index(voxel_index(tips, g), g.shape), axis=-1) + 1
    offsets = np.stack(np.meshgrid(*[(-1, 0, 1)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    flat_dims = [s for s in g.shape]
    out = np.zeros(len(tips), dtype=bool)
    for i, c in enumerate(ijk):
        for o in offsets:
            x, y, z = c + o
            if flat_dims[2] == 1 and o[2] != 0:  # a planar map: one layer, no neighbours above or below
                continue
            if not reached[x, y, z]:
                out[i] = True
                break
    return out


def find_singularities(chain, space: TaskSpace, lo, hi, *, starts: int = DEFAULT_STARTS, seed: int = 0,
                       vmap=None) -> Singularities:
    """Walk ``starts`` seeded configurations in [lo, hi] onto the singular set and classify them."""
    n = chain.n
    rng = chunk_generator(seed, SINGULARITY_STREAM)
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    Q = lo + (hi - lo) * rng.random((int(starts), n))
    active = np.ones(len(Q), dtype=bool)
    for _ in range(REFINE_STEPS):
        if not active.any():
            break
        idx = np.flatnonzero(active)
        ratio, sigma, u, v = _singular_triplets(_jt(chain, Q[idx], space), space.rank)
        done = ratio < SINGULAR_RTOL * 1e-3
        g = _gradients(chain, Q[idx], space, u, v)
        norm2 = np.sum(g * g, axis=1)
        stuck = norm2 <= 1e-300
        step = -(sigma / np.where(stuck, 1.0, norm2))[:, None] * g
        length = np.linalg.norm(step, axis=1)
        step *= np.minimum(1.0, MAX_STEP / np.maximum(length, 1e-300))[:, None]
        move = ~done & ~stuck
        Q[idx[move]] += step[move]
        active[idx[done | stuck]] = False
    ratio, _, _, _ = _singular_triplets(_jt(chain, Q, space), space.rank)
    keep = (ratio < SINGULAR_RTOL) & np.all((Q >= lo) & (Q <= hi), axis=1)
    Q = Q[keep]
    U, s, Vt = np.linalg.svd(_jt(chain, Q, space)) if len(Q) else (None, None, np.zeros((0, n, n)))
    v = Vt[:, space.rank - 1, :]
    v = v * np.where(v[np.arange(len(v)), np.argmax(np.abs(v), axis=1)] < 0, -1.0, 1.0)[:, None]
    shares = _normal_shares(chain, Q, space, U, Vt)
    names = tuple(chain.joint_names)
    tips = chain.fk(Q)[:, :3, 3] if len(Q) else np.zeros((0, 3))
    text = lambda rows: np.array(rows, dtype=str).reshape(-1)  # noqa: E731
    return Singularities(
        q=Q, sigma=ratio[keep], null=v, null_joints=text([_support_names(x, names) for x in v]),
        defining=shares, defined_by=text(["+".join(nm for nm, sh in zip(names, x) if sh > DEFINING_TOL)
                                          for x in shares]),
        kind=text([_classify(x, n, space.task) for x in shares]), tip=tips, boundary=_on_boundary(vmap, tips),
        starts=int(starts), names=names)
