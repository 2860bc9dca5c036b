"""Vector primitives on the engine's internal **batch-last** layout.

Inside the algorithms every quantity carries the link index first and the batch last:
3-vectors of all links are ``(n, 3, B)``, 3×3 matrices ``(n, 3, 3, B)``, joint scalars
``(n, B)``. Each elementwise numpy operation then runs one long contiguous loop over the B states
(numpy's cost per call is ~1 µs, its cost per element tiny only for long inner loops), and a
single state (B = 1) costs the same number of calls as any other. Per-link constants broadcast
with a trailing axis of 1: ``(n, 3, 1)``. The public functions take and return the usual
``(B, ...)`` layout (see :mod:`app.dynamics.batch`); only these internals differ.

Spatial vectors are stacked **linear first**: V = [v; ω], f = [F; T] (SYLLABUS notation).

The engine's one roll-pitch-yaw helper is here too (:func:`rpy_matrix` and its inverse
:func:`rpy_from_matrix`, URDF's convention), for the DH tables, the URDF writer and the lab.
"""

from __future__ import annotations

import math

import numpy as np

_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0

# Batch sizes up to this one are computed with one einsum call per primitive; larger ones with
# component-wise products, which numpy runs faster on long rows.
_SMALL_BATCH = 48


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b over axis −2 of broadcastable ``(..., 3, B)`` arrays (real or complex)."""
    if a.shape[-1] <= _SMALL_BATCH and b.shape[-1] <= _SMALL_BATCH:
        return np.einsum("ijk,...jb,...kb->...ib", _EPS, a, b)
    shape = np.broadcast_shapes(a.shape, b.shape)
    out = np.empty(shape, dtype=np.result_type(a, b))
    a0, a1, a2 = a[..., 0, :], a[..., 1, :], a[..., 2, :]
    b0, b1, b2 = b[..., 0, :], b[..., 1, :], b[..., 2, :]
    np.multiply(a1, b2, out=out[..., 0, :])
    out[..., 0, :] -= a2 * b1
    np.multiply(a2, b0, out=out[..., 1, :])
    out[..., 1, :] -= a0 * b2
    np.multiply(a0, b1, out=out[..., 2, :])
    out[..., 2, :] -= a1 * b0
    return out


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a · b over axis −2: ``(..., k, B)`` × ``(..., k, B)`` → ``(..., B)``."""
    return np.einsum("...ib,...ib->...b", a, b)


def matvec(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A x over the last matrix axes, batch last; either side may lack the batch axis.

    ``A`` is ``(..., r, c, B)`` or a per-link constant ``(..., r, c)``; ``x`` is ``(..., c, B)``
    or ``(..., c)``. Returns ``(..., r, B)``.
    """
    if A.ndim == x.ndim + 1:
        if A.shape[-1] == x.shape[-1]:
            return np.einsum("...ijb,...jb->...ib", A, x)
        return (A * x[..., None, :, :]).sum(axis=-2)
    if A.ndim == x.ndim + 2:
        return np.einsum("...ijb,...j->...ib", A, x)
    return np.einsum("...ij,...jb->...ib", A, x)


def batch_first(x: np.ndarray) -> np.ndarray:
    """Internal ``(n, ..., B)`` → public ``(B, n, ...)``, contiguous."""
    return np.ascontiguousarray(x.transpose((x.ndim - 1, *range(x.ndim - 1))))


def batch_last(x: np.ndarray) -> np.ndarray:
    """Public ``(B, n, ...)`` → internal ``(n, ..., B)``, contiguous."""
    return np.ascontiguousarray(x.transpose((*range(1, x.ndim), 0)))


def batch_last_or_none(x: np.ndarray | None) -> np.ndarray | None:
    """:func:`batch_last` of an optional argument (``f_ext=None`` stays None)."""
    return None if x is None else batch_last(x)


def ancestor_sum(parent: np.ndarray, is_chain: bool, x: np.ndarray) -> np.ndarray:
    """y_i = Σ over k ∈ {i and its ancestors} of x_k, along axis 0 of ``x`` (n, ..., B).

    This is how the recursion V_i = V_{parent(i)} + H_i θ̇_i unrolls when every spatial
    vector is referred to the base origin (then Φ_{i,k} = 𝓘): a running sum down the tree,
    the stacked operator Φ of slides 57–60 applied in O(n) additions.
    """
    if is_chain and x.shape[-1] <= _SMALL_BATCH:
        return np.cumsum(x, axis=0)
    y = x.copy()
    for i, p in enumerate(parent):
        if p >= 0:
            y[i] += y[p]
    return y


def descendant_sum(parent: np.ndarray, is_chain: bool, x: np.ndarray) -> np.ndarray:
    """y_i = Σ over k ∈ {i and its descendants} of x_k, along axis 0 of ``x`` (n, ..., B).

    The backward sweep f_i = Φ*_{i+1,i} f_{i+1} + (own wrench) with wrenches referred to the
    base origin (Φ* = 𝓘): the transpose of :func:`ancestor_sum`.
    """
    if is_chain and x.shape[-1] <= _SMALL_BATCH:
        return np.cumsum(x[::-1], axis=0)[::-1]
    y = x.copy()
    for i in range(len(parent) - 1, -1, -1):
        p = parent[i]
        if p >= 0:
            y[p] += y[i]
    return y


# ---------------------------------------------------------------------- rotations
def rpy_matrix(rpy) -> np.ndarray:
    """(3, 3) R = Rz(yaw) Ry(pitch) Rx(roll), URDF's convention (fixed axes x, y, z).

    Args:
        rpy: (3,) roll, pitch, yaw in rad.
    """
    r, p, y = (float(a) for a in rpy)
    cr, sr = math.cos(r), math.sin(r)
    cp, sp = math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def rpy_from_matrix(R: np.ndarray) -> tuple[float, float, float]:
    """URDF's (roll, pitch, yaw) of a rotation, the inverse of :func:`rpy_matrix`.

    Args:
        R: (3, 3) rotation matrix.

    Returns:
        (roll, pitch, yaw) in rad, pitch in [−π/2, π/2].

    Robust near gimbal lock (cos pitch ≈ 0, where yaw and roll are not separately defined):
    yaw = atan2(R₁₀, R₀₀) makes R' = Rz(−yaw) R = Ry(pitch) Rx(roll) have R'₁₀ = 0 *exactly*
    even when R₁₀ and R₀₀ are tiny and noisy; pitch and roll are then read from entries of R'
    that stay well conditioned (R'₀₀ = cos p, R'₂₀ = −sin p; R'₁₁ = cos r, R'₁₂ = −sin r), so any
    error in yaw is absorbed by roll and Rz Ry Rx rebuilds R to rounding error.
    """
    R = np.asarray(R, dtype=float)
    yaw = math.atan2(R[1, 0], R[0, 0])
    c, s = math.cos(yaw), math.sin(yaw)
    row0 = c * R[0] + s * R[1]  # rows of Rz(−yaw) R
    row1 = -s * R[0] + c * R[1]
    pitch = math.atan2(-R[2, 0], row0[0])
    roll = math.atan2(-row1[2], row1[1])
    return roll, pitch, yaw
