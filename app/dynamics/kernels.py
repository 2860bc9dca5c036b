"""Compiled kernels of the core algorithms: plain loops over the bodies, compiled by numba.

The numpy engine spends its time in numpy's per-call overhead (~350 calls of ~1 µs for one
2R RNEA, ~1 % of it arithmetic). Here each algorithm is one loop over the bodies, in the order
the slides write it, compiled to machine code once (``cache=True``: the next start loads it).
The 3-vectors are tuples of three floats and the 3×3 products are written out, so nothing is
allocated inside the per-body loops: each call allocates its work arrays once.

- :func:`rnea_states`: the recursive Newton–Euler algorithm in the slides' form (slides 45–55):
  forward sweep V_i, α_i at the origin O_i of frame i, backward sweep f_i, τ_i = H_iᵀ f_i
  (+ F_i θ̇_i viscous friction), with f_{n+1} = f_ext at the end effector.
- :func:`coriolis_qd_states`: C θ̇ = RNEA with θ̈ = 0, g = 0 and no friction (slide 61, use 1).
- :func:`gravity_states`: G_k = −g·S_k,lin Σ m_i + S_k,ang·Σ m_i (g × c_i) over the bodies i
  that joint k moves (slide 25; the same sums as :func:`app.dynamics.lagrange.gravity_vector`).
- :func:`mass_matrix_states`: M by the composite rigid body algorithm, M_kl = S_kᵀ I^C_k S_l
  for l on the path from k to the base, I^C_k the inertia of the bodies joint k moves.
- :func:`coriolis_states`: C(θ, θ̇) in the slides' form or Christoffel's (slides 26–27), from the
  analytic ∂M/∂θ_j of :func:`app.dynamics.lagrange.mass_matrix_derivatives_bl`.
- :func:`kinetic_energy_states`, :func:`potential_energy_states`: K from the link velocities
  (slide 21) and P = −Σ m_i g · c_i (slide 25).
- :func:`aba_states`: θ̈ by the articulated-body algorithm (slides 62–65), three sweeps.

M, C and ABA, like the numpy engine, refer every spatial vector to the base origin O (world
axes), where Φ_{i,k} = 𝓘: a joint's screw is S_k = [p_k × h_k; h_k] (revolute) or [h_k; 0]
(prismatic), and the composite and articulated inertias of a subtree are plain sums.

Every function takes batch-first states ``(B, n)`` already checked (float64; the public
functions check them with :func:`app.dynamics.batch.batched` first) and a model whose body
parameters may be stacked (P copies, one per state). A call runs on the calling thread without
the interpreter lock, or, for batches of at least :data:`PARALLEL_MIN` states, with ``prange``
over chunks of states. The motor's reflected inertia is folded into I_c
once (:attr:`RobotModel.effective_inertia`, slide 32), exactly as the numpy route does.

The compiled code is cached next to this file, or in ``$XDG_CACHE_HOME/dinamica-lab/numba``
(``~/.cache``) when this folder is not writable (an installed package); ``NUMBA_CACHE_DIR``
overrides both.
"""

from __future__ import annotations

import dataclasses
import math
import os
import sys
import threading
from pathlib import Path

import numpy as np


def _cache_dir() -> None:
    """Point numba's cache at a writable folder before numba is imported (see the docstring)."""
    if "NUMBA_CACHE_DIR" in os.environ or os.access(Path(__file__).parent, os.W_OK):
        return
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    os.environ["NUMBA_CACHE_DIR"] = str(base / "dinamica-lab" / "numba")


_cache_dir()

import numba  # noqa: E402
from numba import njit, prange, types  # noqa: E402

from .errors import DynamicsError, subject  # noqa: E402
from .model import RobotModel  # noqa: E402

# Columns of KernelModel.joint (one row per joint) and KernelModel.body (one row per body).
_REV, _AXIS, _R_TREE, _P_TREE = 0, 1, 4, 13  # revolute flag, h_i, R_tree (row-major), p_tree
_MASS, _COM, _INERTIA, _FRICTION = 0, 1, 4, 13  # m_i, r_ci, I_c (row-major), F_i

# Below this many states a call runs on the calling thread, and it is a large number: on this
# loaded 2-core machine (omp layer) a parallel region cost ~8 ms to start, so the prange kernels
# only caught up with one thread at 10⁵ states (Panda RNEA, one run: 0.57 µs/state on one thread
# for N = 10⁴, 0.80 µs/state in prange; at 10⁵ 0.60 against 0.61). The public functions split
# batches over their thread pool anyway (app.dynamics.batch, chunks of 2048 states, nogil).
PARALLEL_MIN = 200_000

# numba's default threading layer (workqueue) aborts when two threads enter parallel regions
# at once; the lab calls the engine from several threads, so the parallel calls take turns.
_PARALLEL_LOCK = threading.Lock()


@dataclasses.dataclass(frozen=True, eq=False)
class KernelModel:
    """A model as the flat arrays the kernels read (built once per model, cached on it).

    Attributes:
        parent: (n,) int64, parent body of body i, −1 for the base.
        joint: (n, 16) per joint: [revolute (1.0) or prismatic (0.0), axis h_i in frame i (3),
            R_tree (9, row-major), p_tree (3)]: frame i's placement at θ_i = 0 in the parent's.
        body: (P, n, 14) per body: [m_i, r_ci (3), I_c with the motor folded in (9), F_i].
        gravity: (3,) g in the world frame; no_gravity: (3,) zeros (α_0 = 0).
        ee_body: the body carrying the end-effector frame; p_ee: (3,) its origin in that body's
            frame (where f_ext acts).
        moves: (n, n) int64, 1 where joint k moves body i (``RobotModel.ancestors``).
    """

    parent: np.ndarray
    joint: np.ndarray
    body: np.ndarray
    gravity: np.ndarray
    no_gravity: np.ndarray
    ee_body: int
    p_ee: np.ndarray
    moves: np.ndarray

    @property
    def n(self) -> int:
        return self.parent.shape[0]


def kernel_arrays(model: RobotModel) -> KernelModel:
    """The model's :class:`KernelModel` (computed once: a model is immutable)."""
    cache = model.__dict__.get("_kernel_arrays")
    if cache is not None:
        return cache
    n = model.n
    P = 1 if model.param_batch is None else model.param_batch
    joint = np.empty((n, 16))
    joint[:, _REV] = model.revolute
    joint[:, _AXIS : _AXIS + 3] = model.axis
    joint[:, _R_TREE : _R_TREE + 9] = model.T_tree[:, :3, :3].reshape(n, 9)
    joint[:, _P_TREE : _P_TREE + 3] = model.T_tree[:, :3, 3]
    body = np.empty((P, n, 14))
    body[:, :, _MASS] = np.broadcast_to(model.mass, (P, n))
    body[:, :, _COM : _COM + 3] = np.broadcast_to(model.com, (P, n, 3))
    inertia = np.broadcast_to(model.effective_inertia, (P, n, 3, 3))
    body[:, :, _INERTIA : _INERTIA + 9] = inertia.reshape(P, n, 9)
    body[:, :, _FRICTION] = np.broadcast_to(model.friction, (P, n))
    cache = KernelModel(
        parent=np.array(model.parent, dtype=np.int64),  # a writable copy (see _f64)
        joint=joint,
        body=body,
        gravity=np.array(model.gravity, dtype=float),
        no_gravity=np.zeros(3),
        ee_body=int(model.ee_body),
        p_ee=np.array(model.T_ee[:3, 3], dtype=float),
        moves=np.array(model.ancestors, dtype=np.int64),
    )
    model.__dict__["_kernel_arrays"] = cache
    return cache


# ---------------------------------------------------------------------- small algebra
# 3-vectors are tuples (x, y, z); a row of a work array holds several of them side by side.
_jit = njit(cache=True, nogil=True)

# The drivers below are compiled for these argument types only, when this module is imported
# (or loaded from the cache): a call never compiles, so no tick of the lab waits ~15 s for a
# variant (read-only or strided arrays are copied into these types first, see _f64).
_PARENT = types.int64[::1]
_VEC = types.float64[::1]
_ROWS = types.float64[:, ::1]
_BODY = types.float64[:, :, ::1]
_TREE = (_PARENT, _ROWS, _BODY)  # parent, joint, body
_RNEA_ARGS = (*_TREE, _VEC, types.boolean, types.int64, _VEC, _ROWS, _ROWS, _ROWS, _ROWS, _ROWS)
_GRAVITY_ARGS = (*_TREE, _VEC, _ROWS, _ROWS)
_CRBA_ARGS = (*_TREE, _ROWS, _BODY)
_CORIOLIS_ARGS = (*_TREE, types.int64[:, ::1], _ROWS, _ROWS, types.boolean, _BODY)
_ABA_ARGS = (*_TREE, _VEC, types.int64, _VEC, _ROWS, _ROWS, _ROWS, _ROWS, _ROWS, _PARENT)
# The parallel drivers take one more argument: the number of chunks of states.


_said_compiling = False


def _cached(py_func) -> bool:
    """Whether numba's cache holds an index for ``py_func`` (its file name is numba's)."""
    code = py_func.__code__
    name = f"{__name__.rsplit('.', 1)[-1]}.{py_func.__qualname__}-{code.co_firstlineno}"
    index = f"{name}.py{sys.version_info.major}{sys.version_info.minor}.nbi"
    folder = os.environ.get("NUMBA_CACHE_DIR")
    if folder:
        return any(Path(folder).rglob(index))
    return (Path(__file__).parent / "__pycache__" / index).exists()


def _compiled(arg_types: tuple, **options):
    """njit for one signature, compiled now; the first start says so (about a minute)."""

    def compile_(py_func):
        global _said_compiling
        if not _said_compiling and not _cached(py_func):
            _said_compiling = True
            print(
                "Dinâmica Lab: compiling the engine's kernels (once; about a minute) ...",
                file=sys.stderr,
                flush=True,
            )
        return njit([arg_types], cache=True, nogil=True, **options)(py_func)

    return compile_


def _serial(arg_types: tuple):
    return _compiled(arg_types)


def _parallel(arg_types: tuple):
    return _compiled(arg_types, parallel=True)


@_jit
def _get(X, i, k):
    """The 3-vector X[i, k:k+3]."""
    return (X[i, k], X[i, k + 1], X[i, k + 2])


@_jit
def _put(X, i, k, a):
    X[i, k] = a[0]
    X[i, k + 1] = a[1]
    X[i, k + 2] = a[2]


@_jit
def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@_jit
def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@_jit
def _scale(s, a):
    return (s * a[0], s * a[1], s * a[2])


@_jit
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@_jit
def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@_jit
def _mat_vec(A, i, k, x):
    """A x for the row-major 3×3 A = X[i, k:k+9]."""
    return (
        A[i, k] * x[0] + A[i, k + 1] * x[1] + A[i, k + 2] * x[2],
        A[i, k + 3] * x[0] + A[i, k + 4] * x[1] + A[i, k + 5] * x[2],
        A[i, k + 6] * x[0] + A[i, k + 7] * x[1] + A[i, k + 8] * x[2],
    )


@_jit
def _mat_t_vec(A, i, k, x):
    """Aᵀ x for the row-major 3×3 A = X[i, k:k+9]."""
    return (
        A[i, k] * x[0] + A[i, k + 3] * x[1] + A[i, k + 6] * x[2],
        A[i, k + 1] * x[0] + A[i, k + 4] * x[1] + A[i, k + 7] * x[2],
        A[i, k + 2] * x[0] + A[i, k + 5] * x[1] + A[i, k + 8] * x[2],
    )


# Work-array columns of the placement every kernel starts with: R_0i (9), p_0i (3), h_i (3).
_R, _P, _H = 0, 9, 12
_PLACE = 15


@_jit
def _place(parent, joint, q, W):
    """Forward kinematics into W: R_0i, p_0i and the world axis h_i = R_0i h of every body.

    T_0i = T_0,parent(i) T_tree,i T_joint,i(θ_i): Rodrigues' R = 𝓘 + sin θ ĥ + (1 − cos θ) ĥ²
    for a revolute joint, the translation h θ for a prismatic one (slide 14).
    """
    n = parent.shape[0]
    for i in range(n):
        x, y, z = joint[i, _AXIS], joint[i, _AXIS + 1], joint[i, _AXIS + 2]
        t = joint[i, _P_TREE : _P_TREE + 3]
        Rt = joint[i, _R_TREE : _R_TREE + 9]
        if joint[i, _REV] != 0.0:
            s, c = np.sin(q[i]), np.cos(q[i])
            C = 1.0 - c
            J0, J1, J2 = c + x * x * C, x * y * C - z * s, x * z * C + y * s
            J3, J4, J5 = y * x * C + z * s, c + y * y * C, y * z * C - x * s
            J6, J7, J8 = z * x * C - y * s, z * y * C + x * s, c + z * z * C
            tx, ty, tz = t[0], t[1], t[2]
        else:
            J0, J1, J2, J3, J4, J5, J6, J7, J8 = 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0
            d = q[i]  # p_tree + R_tree h θ
            tx = t[0] + (Rt[0] * x + Rt[1] * y + Rt[2] * z) * d
            ty = t[1] + (Rt[3] * x + Rt[4] * y + Rt[5] * z) * d
            tz = t[2] + (Rt[6] * x + Rt[7] * y + Rt[8] * z) * d
        # Local rotation L = R_tree · R_joint.
        L0 = Rt[0] * J0 + Rt[1] * J3 + Rt[2] * J6
        L1 = Rt[0] * J1 + Rt[1] * J4 + Rt[2] * J7
        L2 = Rt[0] * J2 + Rt[1] * J5 + Rt[2] * J8
        L3 = Rt[3] * J0 + Rt[4] * J3 + Rt[5] * J6
        L4 = Rt[3] * J1 + Rt[4] * J4 + Rt[5] * J7
        L5 = Rt[3] * J2 + Rt[4] * J5 + Rt[5] * J8
        L6 = Rt[6] * J0 + Rt[7] * J3 + Rt[8] * J6
        L7 = Rt[6] * J1 + Rt[7] * J4 + Rt[8] * J7
        L8 = Rt[6] * J2 + Rt[7] * J5 + Rt[8] * J8
        par = parent[i]
        if par < 0:
            W[i, 0], W[i, 1], W[i, 2] = L0, L1, L2
            W[i, 3], W[i, 4], W[i, 5] = L3, L4, L5
            W[i, 6], W[i, 7], W[i, 8] = L6, L7, L8
            _put(W, i, _P, (tx, ty, tz))
        else:
            for r in range(3):
                a0, a1, a2 = W[par, 3 * r], W[par, 3 * r + 1], W[par, 3 * r + 2]
                W[i, 3 * r] = a0 * L0 + a1 * L3 + a2 * L6
                W[i, 3 * r + 1] = a0 * L1 + a1 * L4 + a2 * L7
                W[i, 3 * r + 2] = a0 * L2 + a1 * L5 + a2 * L8
            _put(W, i, _P, _add(_get(W, par, _P), _mat_vec(W, par, _R, (tx, ty, tz))))
        _put(W, i, _H, _mat_vec(W, i, _R, (x, y, z)))


@_jit
def _screw(joint, W, i):
    """(s_v, s_w): joint i's screw about the base origin, [p_i × h_i; h_i] or [h_i; 0]."""
    h = _get(W, i, _H)
    if joint[i, _REV] != 0.0:
        return _cross(_get(W, i, _P), h), h
    return h, (0.0, 0.0, 0.0)


# ---------------------------------------------------------------------- RNEA (slides 45–55)
# Work columns after the placement: ω_i, v_i, ω̇_i, v̇_i (at O_i), F_i, T_i (moment about O_i).
_W, _V, _WD, _VD, _F, _T = 15, 18, 21, 24, 27, 30
_RNEA_WORK = 33


@_jit
def _rnea_state(parent, joint, body, g, friction, ee_body, p_ee, q, qd, qdd, f_ext, tau, W):
    """τ of one state into ``tau``; ``f_ext`` (6,) or empty; W: (n, _RNEA_WORK) work.

    Forward sweep (world axes, point O_i), from V_0 = 0, α_0 = [−g; 0]:
        ω_i = ω_{i−1} + h_i θ̇_i,  ω̇_i = ω̇_{i−1} + h_i θ̈_i + ω_{i−1} × h_i θ̇_i      (revolute)
        v_i = v_{i−1} + ω_{i−1} × p_{i−1,i} (+ h_i θ̇_i, prismatic)
        v̇_i = v̇_{i−1} + ω̇_{i−1} × p_{i−1,i} + ω_{i−1} × (ω_{i−1} × p_{i−1,i})
              (+ h_i θ̈_i + 2 ω_{i−1} × h_i θ̇_i, prismatic)
    Body wrench at O_i: F = m_i a_ci, T = I_c ω̇_i + ω_i × I_c ω_i + r_ci × F, with
    a_ci = v̇_i + ω̇_i × r_ci + ω_i × (ω_i × r_ci). Backward sweep: f_{i−1} += Φ*_{i,i−1} f_i,
    τ_i = H_iᵀ f_i = h_i·T_i (revolute) or h_i·F_i (prismatic), + F_i θ̇_i when ``friction``.
    """
    n = parent.shape[0]
    _place(parent, joint, q, W)
    for i in range(n):
        par = parent[i]
        h = _get(W, i, _H)
        p = _get(W, i, _P)
        if par < 0:
            w0, v0, wd0 = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
            vd0 = (-g[0], -g[1], -g[2])
            r = p
        else:
            w0, v0 = _get(W, par, _W), _get(W, par, _V)
            wd0, vd0 = _get(W, par, _WD), _get(W, par, _VD)
            r = _sub(p, _get(W, par, _P))
        v = _add(v0, _cross(w0, r))
        vd = _add(_add(vd0, _cross(wd0, r)), _cross(w0, _cross(w0, r)))
        if joint[i, _REV] != 0.0:
            w = _add(w0, _scale(qd[i], h))
            wd = _add(_add(wd0, _scale(qdd[i], h)), _cross(w0, _scale(qd[i], h)))
        else:
            w, wd = w0, wd0
            v = _add(v, _scale(qd[i], h))
            vd = _add(_add(vd, _scale(qdd[i], h)), _scale(2.0 * qd[i], _cross(w0, h)))
        _put(W, i, _W, w)
        _put(W, i, _V, v)
        _put(W, i, _WD, wd)
        _put(W, i, _VD, vd)
        # The body's own wrench (Newton and Euler at C_i), moment about O_i.
        m = body[i, _MASS]
        r_c = _mat_vec(W, i, _R, _get(body, i, _COM))
        F = _scale(m, _add(_add(vd, _cross(wd, r_c)), _cross(w, _cross(w, r_c))))
        Iw = _mat_vec(W, i, _R, _mat_vec(body, i, _INERTIA, _mat_t_vec(W, i, _R, w)))
        Iwd = _mat_vec(W, i, _R, _mat_vec(body, i, _INERTIA, _mat_t_vec(W, i, _R, wd)))
        T = _add(_add(Iwd, _cross(w, Iw)), _cross(r_c, F))
        if i == ee_body and f_ext.shape[0] == 6:  # f_{n+1} = f_ext, at the end-effector origin
            Fe = (f_ext[0], f_ext[1], f_ext[2])
            r_e = _mat_vec(W, i, _R, (p_ee[0], p_ee[1], p_ee[2]))
            F = _add(F, Fe)
            T = _add(_add(T, (f_ext[3], f_ext[4], f_ext[5])), _cross(r_e, Fe))
        _put(W, i, _F, F)
        _put(W, i, _T, T)
    for i in range(n - 1, -1, -1):
        F, T = _get(W, i, _F), _get(W, i, _T)
        h = _get(W, i, _H)
        tau[i] = _dot(h, T) if joint[i, _REV] != 0.0 else _dot(h, F)
        if friction:
            tau[i] += body[i, _FRICTION] * qd[i]
        par = parent[i]
        if par >= 0:  # f_par += Φ*_{i,par} f_i: the force, and its moment moved to O_par
            r = _sub(_get(W, i, _P), _get(W, par, _P))
            _put(W, par, _F, _add(_get(W, par, _F), F))
            _put(W, par, _T, _add(_add(_get(W, par, _T), T), _cross(r, F)))


@_serial(_RNEA_ARGS)
def _rnea_serial(parent, joint, body, g, friction, ee_body, p_ee, Q, QD, QDD, F_ext, TAU):
    B, n = Q.shape
    W = np.empty((n, _RNEA_WORK))
    for b in range(B):
        k = 0 if body.shape[0] == 1 else b
        fe = F_ext[b] if F_ext.shape[0] == B else F_ext[0]
        _rnea_state(
            parent, joint, body[k], g, friction, ee_body, p_ee, Q[b], QD[b], QDD[b], fe, TAU[b], W
        )


@_parallel(_RNEA_ARGS + (types.int64,))
def _rnea_parallel(parent, joint, body, g, friction, ee_body, p_ee, Q, QD, QDD, F_ext, TAU, chunks):
    B, n = Q.shape
    size = (B + chunks - 1) // chunks
    for c in prange(chunks):
        W = np.empty((n, _RNEA_WORK))
        for b in range(c * size, min(B, (c + 1) * size)):
            k = 0 if body.shape[0] == 1 else b
            fe = F_ext[b] if F_ext.shape[0] == B else F_ext[0]
            _rnea_state(
                parent,
                joint,
                body[k],
                g,
                friction,
                ee_body,
                p_ee,
                Q[b],
                QD[b],
                QDD[b],
                fe,
                TAU[b],
                W,
            )


# ---------------------------------------------------------------------- G (slide 25)
# Work columns after the placement: subtree mass Σ m_i, subtree first moment Σ m_i c_i.
_M_SUB, _H_SUB = 15, 16
_GRAVITY_WORK = 19


@_jit
def _gravity_state(parent, joint, body, g, q, G, W):
    """G of one state into ``G``: G_k = −g·S_k,lin Σ m_i + S_k,ang · (g × Σ m_i c_i)."""
    n = parent.shape[0]
    _place(parent, joint, q, W)
    for i in range(n):
        m = body[i, _MASS]
        c = _add(_get(W, i, _P), _mat_vec(W, i, _R, _get(body, i, _COM)))
        W[i, _M_SUB] = m
        _put(W, i, _H_SUB, _scale(m, c))
    gv = (g[0], g[1], g[2])
    for i in range(n - 1, -1, -1):
        m_sub, h_sub = W[i, _M_SUB], _get(W, i, _H_SUB)
        s_v, s_w = _screw(joint, W, i)
        G[i] = -_dot(s_v, gv) * m_sub + _dot(s_w, _cross(gv, h_sub))
        par = parent[i]
        if par >= 0:
            W[par, _M_SUB] += m_sub
            _put(W, par, _H_SUB, _add(_get(W, par, _H_SUB), h_sub))


@_serial(_GRAVITY_ARGS)
def _gravity_serial(parent, joint, body, g, Q, G):
    B, n = Q.shape
    W = np.empty((n, _GRAVITY_WORK))
    for b in range(B):
        _gravity_state(parent, joint, body[0 if body.shape[0] == 1 else b], g, Q[b], G[b], W)


@_parallel(_GRAVITY_ARGS + (types.int64,))
def _gravity_parallel(parent, joint, body, g, Q, G, chunks):
    B, n = Q.shape
    size = (B + chunks - 1) // chunks
    for c in prange(chunks):
        W = np.empty((n, _GRAVITY_WORK))
        for b in range(c * size, min(B, (c + 1) * size)):
            _gravity_state(parent, joint, body[0 if body.shape[0] == 1 else b], g, Q[b], G[b], W)


# ---------------------------------------------------------------------- M (composite bodies)
# Work columns after the placement: the composite inertia I^C_i about O in ten numbers,
# m (1), first moment m c (3), rotational inertia about O, I_c + m(|c|² 𝓘 − c cᵀ) (9).
_CM, _CH, _CI = 15, 16, 19
_CRBA_WORK = 28


@_jit
def _body_inertias(parent, joint, body, q, W):
    """Placements, then each body's spatial inertia about O in ten numbers into W[i, _CM:]."""
    n = parent.shape[0]
    _place(parent, joint, q, W)
    for i in range(n):
        m = body[i, _MASS]
        c = _add(_get(W, i, _P), _mat_vec(W, i, _R, _get(body, i, _COM)))
        W[i, _CM] = m
        _put(W, i, _CH, _scale(m, c))
        cc = _dot(c, c)
        for a in range(3):  # R I_c Rᵀ, column a = R I_c (row a of R), plus m(|c|² 𝓘 − c cᵀ)
            col = _mat_vec(W, i, _R, _mat_vec(body, i, _INERTIA, _get(W, i, 3 * a)))
            for r in range(3):
                W[i, _CI + 3 * r + a] = col[r] + m * ((cc if r == a else 0.0) - c[r] * c[a])


@_jit
def _add_to_parent(parent, W, i):
    """I^C_parent += I^C_i (both about O, so a plain sum)."""
    par = parent[i]
    if par >= 0:
        for k in range(_CM, _CRBA_WORK):
            W[par, k] += W[i, k]


@_jit
def _inertia_times(W, d, s_v, s_w):
    """[F; T] = I S for the inertia about O held in W[d, _CM:] and the twist S = [s_v; s_w]:
    F = m s_v − mc × s_w, T = mc × s_v + I_O s_w."""
    m, mc = W[d, _CM], _get(W, d, _CH)
    F = _sub(_scale(m, s_v), _cross(mc, s_w))
    return F, _add(_cross(mc, s_v), _mat_vec(W, d, _CI, s_w))


@_jit
def _mass_matrix_state(parent, joint, body, q, M, W):
    """M of one state into ``M`` (n, n), by composite rigid bodies about the base origin.

    I^C_i = Σ of the spatial inertias of body i and its descendants; F = I^C_i S_i,
    M_ii = S_iᵀ F and M_ji = M_ij = S_jᵀ F for every j above i. With a body's inertia about O
    as [[m 𝓘, −(mc)^], [(mc)^, I_O]]: F = [m s_v − mc × s_w; mc × s_v + I_O s_w].
    """
    n = parent.shape[0]
    _body_inertias(parent, joint, body, q, W)
    M[:, :] = 0.0  # a tree's M_kl is 0 when neither joint moves the other's body
    for i in range(n - 1, -1, -1):
        s_v, s_w = _screw(joint, W, i)
        F_lin, F_ang = _inertia_times(W, i, s_v, s_w)
        M[i, i] = _dot(s_v, F_lin) + _dot(s_w, F_ang)
        j = parent[i]
        while j >= 0:
            u_v, u_w = _screw(joint, W, j)
            M[i, j] = M[j, i] = _dot(u_v, F_lin) + _dot(u_w, F_ang)
            j = parent[j]
        _add_to_parent(parent, W, i)


@_serial(_CRBA_ARGS)
def _mass_matrix_serial(parent, joint, body, Q, M):
    B, n = Q.shape
    W = np.empty((n, _CRBA_WORK))
    for b in range(B):
        _mass_matrix_state(parent, joint, body[0 if body.shape[0] == 1 else b], Q[b], M[b], W)


@_parallel(_CRBA_ARGS + (types.int64,))
def _mass_matrix_parallel(parent, joint, body, Q, M, chunks):
    B, n = Q.shape
    size = (B + chunks - 1) // chunks
    for c in prange(chunks):
        W = np.empty((n, _CRBA_WORK))
        for b in range(c * size, min(B, (c + 1) * size)):
            _mass_matrix_state(parent, joint, body[0 if body.shape[0] == 1 else b], Q[b], M[b], W)


# ---------------------------------------------------------------------- C (slides 26–27)
# Per-state work of C, (n, n, 13 + n): G[j, l] = I^C_deeper(j,l) S_l (6), X[j, k] = S_j ×m S_k
# (6), dM[j, k, l] = ∂M_kl/∂θ_j (n), M_D[i, k] = (M_k θ̇)_i (1).
_CG, _CX, _CDM = 0, 6, 12


@_jit
def _coriolis_work(parent, joint, body, moves, q, qd, W, Wc):
    """∂M/∂θ_j and M_D = [M_1 θ̇ ⋯ M_n θ̇] of one state into the work ``Wc`` (see below).

    With screws S_k and composite inertias I^C about O (as :func:`_mass_matrix_state`),
    ∂M_kl/∂θ_j = −[k above j] (S_j ×m S_k)ᵀ I^C_{j,l} S_l − [l above j] S_kᵀ I^C_{j,k} (S_j ×m S_l),
    I^C_{j,l} the composite inertia of the deeper of j and l (0 unless on one path), as in
    :func:`app.dynamics.lagrange.mass_matrix_derivatives_bl`. With M_D = [M_1 θ̇ ⋯ M_n θ̇]:
    slides' C = M_D − ½ M_Dᵀ, Christoffel's C = ½ (Ṁ + M_D − M_Dᵀ), Ṁ = Σ_k M_k θ̇_k.
    ``moves[i, k]``: joint k moves body i.
    """
    n = parent.shape[0]
    _body_inertias(parent, joint, body, q, W)
    for i in range(n - 1, -1, -1):
        _add_to_parent(parent, W, i)
    for j in range(n):
        sj_v, sj_w = _screw(joint, W, j)
        for k in range(n):
            sk_v, sk_w = _screw(joint, W, k)
            _put(Wc[j], k, _CX, _add(_cross(sj_w, sk_v), _cross(sj_v, sk_w)))
            _put(Wc[j], k, _CX + 3, _cross(sj_w, sk_w))
            if moves[j, k] != 0 or moves[k, j] != 0:  # G[j, k] = I^C_deeper S_k
                d = j if moves[j, k] != 0 else k
                F, T = _inertia_times(W, d, sk_v, sk_w)
                _put(Wc[j], k, _CG, F)
                _put(Wc[j], k, _CG + 3, T)
            else:
                for r in range(6):
                    Wc[j, k, _CG + r] = 0.0
    for j in range(n):
        for k in range(n):
            for l in range(n):
                x = 0.0
                if k != j and moves[j, k] != 0:  # k above j: −X[j, k] · G[j, l]
                    for r in range(6):
                        x -= Wc[j, k, _CX + r] * Wc[j, l, _CG + r]
                if l != j and moves[j, l] != 0:  # l above j: −X[j, l] · G[j, k]
                    for r in range(6):
                        x -= Wc[j, l, _CX + r] * Wc[j, k, _CG + r]
                Wc[j, k, _CDM + l] = x
    for i in range(n):
        for k in range(n):
            x = 0.0
            for j in range(n):
                x += Wc[k, i, _CDM + j] * qd[j]
            Wc[i, k, _CDM + n] = x


@_jit
def _coriolis_state(parent, joint, body, moves, q, qd, christoffel, C, W, Wc):
    """C(θ, θ̇) of one state into ``C`` (n, n) in one form, from :func:`_coriolis_work`."""
    n = parent.shape[0]
    _coriolis_work(parent, joint, body, moves, q, qd, W, Wc)
    for i in range(n):
        for k in range(n):
            if christoffel:
                M_dot = 0.0
                for j in range(n):
                    M_dot += Wc[j, i, _CDM + k] * qd[j]
                C[i, k] = 0.5 * (M_dot + Wc[i, k, _CDM + n] - Wc[k, i, _CDM + n])
            else:
                C[i, k] = Wc[i, k, _CDM + n] - 0.5 * Wc[k, i, _CDM + n]


@_serial(_CORIOLIS_ARGS)
def _coriolis_serial(parent, joint, body, moves, Q, QD, christoffel, C):
    B, n = Q.shape
    W = np.empty((n, _CRBA_WORK))
    Wc = np.empty((n, n, _CDM + n + 1))
    for b in range(B):
        k = 0 if body.shape[0] == 1 else b
        _coriolis_state(parent, joint, body[k], moves, Q[b], QD[b], christoffel, C[b], W, Wc)


@_jit
def _coriolis_forms_state(parent, joint, body, moves, q, qd, M_dot, C_s, C_c, W, Wc):
    """Ṁ and C(θ, θ̇) in both forms of one state (each (n, n)), from :func:`_coriolis_work`:
    Ṁ_ik = Σ_j ∂M_ik/∂θ_j θ̇_j, slides' C = M_D − ½ M_Dᵀ, Christoffel's C = ½ (Ṁ + M_D − M_Dᵀ)."""
    n = parent.shape[0]
    _coriolis_work(parent, joint, body, moves, q, qd, W, Wc)
    for i in range(n):
        for k in range(n):
            x = 0.0
            for j in range(n):
                x += Wc[j, i, _CDM + k] * qd[j]
            M_dot[i, k] = x
    for i in range(n):
        for k in range(n):
            D_ik, D_ki = Wc[i, k, _CDM + n], Wc[k, i, _CDM + n]
            C_s[i, k] = D_ik - 0.5 * D_ki
            C_c[i, k] = 0.5 * (M_dot[i, k] + D_ik - D_ki)


@_serial((*_TREE, types.int64[:, ::1], _ROWS, _ROWS, _BODY, _BODY, _BODY))
def _coriolis_forms_serial(parent, joint, body, moves, Q, QD, M_dot, C_s, C_c):
    B, n = Q.shape
    W = np.empty((n, _CRBA_WORK))
    Wc = np.empty((n, n, _CDM + n + 1))
    for b in range(B):
        k = 0 if body.shape[0] == 1 else b
        _coriolis_forms_state(
            parent, joint, body[k], moves, Q[b], QD[b], M_dot[b], C_s[b], C_c[b], W, Wc
        )


# ---------------------------------------------------------------------- K and P (slides 21, 25)
# Work columns after the placement: ω_i and v_i (at O_i), as in the RNEA's forward sweep.
_ENERGY_WORK = 21


@_jit
def _kinetic_energy_state(parent, joint, body, q, qd, W):
    """K = ½ Σ_i (m_i ‖v_ci‖² + ω_iᵀ I_ci ω_i) of one state, from the link velocities
    (ω_i = ω_{i−1} + h_i θ̇_i, v_i = v_{i−1} + ω_{i−1} × p_{i−1,i} (+ h_i θ̇_i, prismatic),
    v_ci = v_i + ω_i × r_ci), not from M, so that K = ½ θ̇ᵀ M θ̇ stays a check."""
    n = parent.shape[0]
    _place(parent, joint, q, W)
    K = 0.0
    for i in range(n):
        par = parent[i]
        h, p = _get(W, i, _H), _get(W, i, _P)
        if par < 0:
            w0, v0, r = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), p
        else:
            w0, v0, r = _get(W, par, _W), _get(W, par, _V), _sub(p, _get(W, par, _P))
        v = _add(v0, _cross(w0, r))
        if joint[i, _REV] != 0.0:
            w = _add(w0, _scale(qd[i], h))
        else:
            w = w0
            v = _add(v, _scale(qd[i], h))
        _put(W, i, _W, w)
        _put(W, i, _V, v)
        r_c = _mat_vec(W, i, _R, _get(body, i, _COM))
        v_c = _add(v, _cross(w, r_c))
        w_i = _mat_t_vec(W, i, _R, w)  # ω in frame i, where I_c is given
        K += 0.5 * (body[i, _MASS] * _dot(v_c, v_c) + _dot(w_i, _mat_vec(body, i, _INERTIA, w_i)))
    return K


@_jit
def _potential_energy_state(parent, joint, body, g, q, W):
    """P = −Σ_i m_i g · c_i of one state, c_i = p_0i + R_0i r_ci (zero at the world origin)."""
    n = parent.shape[0]
    _place(parent, joint, q, W)
    P = 0.0
    gv = (g[0], g[1], g[2])
    for i in range(n):
        c = _add(_get(W, i, _P), _mat_vec(W, i, _R, _get(body, i, _COM)))
        P -= body[i, _MASS] * _dot(gv, c)
    return P


@_serial((*_TREE, _ROWS, _ROWS, _VEC))
def _kinetic_energy_serial(parent, joint, body, Q, QD, K):
    B, n = Q.shape
    W = np.empty((n, _ENERGY_WORK))
    for b in range(B):
        k = 0 if body.shape[0] == 1 else b
        K[b] = _kinetic_energy_state(parent, joint, body[k], Q[b], QD[b], W)


@_serial((*_TREE, _VEC, _ROWS, _VEC))
def _potential_energy_serial(parent, joint, body, g, Q, P):
    B, n = Q.shape
    W = np.empty((n, _PLACE))
    for b in range(B):
        k = 0 if body.shape[0] == 1 else b
        P[b] = _potential_energy_state(parent, joint, body[k], g, Q[b], W)


# ---------------------------------------------------------------------- ABA (slides 62–65)
# Work columns after the placement (all about the base origin O): S_i (6), V_i (6), the bias
# acceleration c_i = V_i ×m S_i θ̇_i (6), the articulated inertia IA_i (36, row-major) and
# bias force pA_i (6), U_i = IA_i S_i (6), D_i, u_i, the acceleration A_i (6).
_S, _VA, _C, _IA, _PA, _U, _D, _UU, _A = 15, 21, 27, 33, 69, 75, 81, 82, 83
_ABA_WORK = 89


@_jit
def _spatial_inertia(body, W, i):
    """IA_i = body i's spatial inertia about O, world axes, into W[i, _IA:_IA+36]:
    [[m 𝓘, −(mc)^], [(mc)^, R I_c Rᵀ + m(|c|² 𝓘 − c cᵀ)]] (= I_c − m ĉ ĉ about O)."""
    m = body[i, _MASS]
    c = _add(_get(W, i, _P), _mat_vec(W, i, _R, _get(body, i, _COM)))
    cc = _dot(c, c)
    for k in range(36):
        W[i, _IA + k] = 0.0
    for r in range(3):
        W[i, _IA + 7 * r] = m
    x, y, z = m * c[0], m * c[1], m * c[2]
    # (mc)^ in the lower left (rows 3–5, columns 0–2), its negative in the upper right.
    W[i, _IA + 19], W[i, _IA + 20], W[i, _IA + 24] = -z, y, z
    W[i, _IA + 26], W[i, _IA + 30], W[i, _IA + 31] = -x, -y, x
    for r in range(3):
        for a in range(3):
            W[i, _IA + 6 * r + 3 + a] = -W[i, _IA + 6 * (3 + r) + a]
    for a in range(3):  # column a of R I_c Rᵀ is R I_c (row a of R)
        col = _mat_vec(W, i, _R, _mat_vec(body, i, _INERTIA, _get(W, i, 3 * a)))
        for r in range(3):
            W[i, _IA + 6 * (3 + r) + 3 + a] = col[r] + m * ((cc if r == a else 0.0) - c[r] * c[a])


@_jit
def _ia_row(W, i, r, v, w):
    """Row r of IA_i times the twist [v; ω]."""
    k = _IA + 6 * r
    return (
        W[i, k] * v[0]
        + W[i, k + 1] * v[1]
        + W[i, k + 2] * v[2]
        + W[i, k + 3] * w[0]
        + W[i, k + 4] * w[1]
        + W[i, k + 5] * w[2]
    )


@_jit
def _aba_state(parent, joint, body, g, ee_body, p_ee, q, qd, tau, f_ext, qdd, W):
    """θ̈ of one state into ``qdd``; returns −1, or the joint whose D_i ≤ 0 (no inertia).

    1. i = 1 … n: V_i = V_parent + S_i θ̇_i, c_i = V_i ×m S_i θ̇_i, IA_i = the body's spatial
       inertia, pA_i = V_i ×* IA_i V_i (+ f_ext on the end-effector body).
    2. i = n … 1: U_i = IA_i S_i, D_i = S_iᵀ U_i, u_i = τ_i − F_i θ̇_i − S_iᵀ pA_i;
       IA_parent += IA_i − U_i U_iᵀ / D_i, pA_parent += pA_i + IA^a_i c_i + U_i u_i / D_i.
    3. i = 1 … n: a = A_parent + c_i (A_0 = [−g; 0]), θ̈_i = (u_i − U_iᵀ a) / D_i,
       A_i = a + S_i θ̈_i.
    """
    n = parent.shape[0]
    _place(parent, joint, q, W)
    for i in range(n):
        s_v, s_w = _screw(joint, W, i)
        _put(W, i, _S, s_v)
        _put(W, i, _S + 3, s_w)
        vJ, wJ = _scale(qd[i], s_v), _scale(qd[i], s_w)
        par = parent[i]
        if par < 0:
            v, w = vJ, wJ
        else:
            v, w = _add(_get(W, par, _VA), vJ), _add(_get(W, par, _VA + 3), wJ)
        _put(W, i, _VA, v)
        _put(W, i, _VA + 3, w)
        _put(W, i, _C, _add(_cross(w, vJ), _cross(v, wJ)))
        _put(W, i, _C + 3, _cross(w, wJ))
        _spatial_inertia(body, W, i)
        # pA = V ×* (IA V) = [ω × F; ω × T + v × F] with [F; T] = IA V.
        F = (_ia_row(W, i, 0, v, w), _ia_row(W, i, 1, v, w), _ia_row(W, i, 2, v, w))
        T = (_ia_row(W, i, 3, v, w), _ia_row(W, i, 4, v, w), _ia_row(W, i, 5, v, w))
        pF = _cross(w, F)
        pT = _add(_cross(w, T), _cross(v, F))
        if i == ee_body and f_ext.shape[0] == 6:  # f_ext, moment about O
            Fe = (f_ext[0], f_ext[1], f_ext[2])
            p_e = _add(_get(W, i, _P), _mat_vec(W, i, _R, (p_ee[0], p_ee[1], p_ee[2])))
            pF = _add(pF, Fe)
            pT = _add(_add(pT, (f_ext[3], f_ext[4], f_ext[5])), _cross(p_e, Fe))
        _put(W, i, _PA, pF)
        _put(W, i, _PA + 3, pT)
    for i in range(n - 1, -1, -1):
        D = 0.0
        sp = 0.0
        for r in range(6):
            U = 0.0
            for a in range(6):
                U += W[i, _IA + 6 * r + a] * W[i, _S + a]
            W[i, _U + r] = U
            D += W[i, _S + r] * U
            sp += W[i, _S + r] * W[i, _PA + r]
        if D <= 0.0:
            return i
        u = tau[i] - body[i, _FRICTION] * qd[i] - sp
        W[i, _D] = D
        W[i, _UU] = u
        par = parent[i]
        if par >= 0:
            for r in range(6):  # IA^a = IA − U Uᵀ / D, in place
                for a in range(6):
                    W[i, _IA + 6 * r + a] -= W[i, _U + r] * (W[i, _U + a] / D)
            for r in range(6):
                x = W[i, _PA + r] + W[i, _U + r] * (u / D)
                for a in range(6):
                    x += W[i, _IA + 6 * r + a] * W[i, _C + a]
                    W[par, _IA + 6 * r + a] += W[i, _IA + 6 * r + a]
                W[par, _PA + r] += x
    for i in range(n):
        par = parent[i]
        x = W[i, _UU]
        for r in range(6):
            a0 = (-g[r] if r < 3 else 0.0) if par < 0 else W[par, _A + r]
            W[i, _A + r] = a0 + W[i, _C + r]
            x -= W[i, _U + r] * W[i, _A + r]
        qdd[i] = x / W[i, _D]
        for r in range(6):
            W[i, _A + r] += W[i, _S + r] * qdd[i]
    return -1


@_serial(_ABA_ARGS)
def _aba_serial(parent, joint, body, g, ee_body, p_ee, Q, QD, TAU, F_ext, QDD, status):
    B, n = Q.shape
    W = np.empty((n, _ABA_WORK))
    for b in range(B):
        k = 0 if body.shape[0] == 1 else b
        fe = F_ext[b] if F_ext.shape[0] == B else F_ext[0]
        status[b] = _aba_state(
            parent, joint, body[k], g, ee_body, p_ee, Q[b], QD[b], TAU[b], fe, QDD[b], W
        )


@_parallel(_ABA_ARGS + (types.int64,))
def _aba_parallel(parent, joint, body, g, ee_body, p_ee, Q, QD, TAU, F_ext, QDD, status, chunks):
    B, n = Q.shape
    size = (B + chunks - 1) // chunks
    for c in prange(chunks):
        W = np.empty((n, _ABA_WORK))
        for b in range(c * size, min(B, (c + 1) * size)):
            k = 0 if body.shape[0] == 1 else b
            fe = F_ext[b] if F_ext.shape[0] == B else F_ext[0]
            status[b] = _aba_state(
                parent, joint, body[k], g, ee_body, p_ee, Q[b], QD[b], TAU[b], fe, QDD[b], W
            )


# ---------------------------------------------------------------------- the Python side
# ---------------------------------------------------------------------- link poses (slide 14)
@_serial((_PARENT, _ROWS, _ROWS, types.float64[:, :, :, ::1]))
def _poses_serial(parent, joint, Q, T):
    B, n = Q.shape
    W = np.empty((n, 15))
    for b in range(B):
        _place(parent, joint, Q[b], W)
        for i in range(n):
            for r in range(3):
                for c in range(3):
                    T[b, i, r, c] = W[i, _R + 3 * r + c]
                T[b, i, r, 3] = W[i, _P + r]
                T[b, i, 3, r] = 0.0
            T[b, i, 3, 3] = 1.0


@_jit
def _quaternion(R, out, at):
    """(w, x, y, z) of rotation R (9, row-major) into out[at : at + 4], w ≥ 0: Shepperd's
    method, as :func:`app.dynamics.kinematics.quaternions` (the largest of 1 + tr R and
    1 + 2R_kk − tr R, the first on a tie)."""
    tr = R[0] + R[4] + R[8]
    k, best = 0, tr
    for j, d in enumerate((R[0], R[4], R[8])):
        if d > best:
            k, best = j + 1, d
    s01, s02, s12 = R[1] + R[3], R[2] + R[6], R[5] + R[7]
    a01, a02, a12 = R[3] - R[1], R[2] - R[6], R[7] - R[5]
    if k == 0:
        w, x, y, z = 1 + tr, a12, a02, a01
    elif k == 1:
        w, x, y, z = a12, 1 + 2 * R[0] - tr, s01, s02
    elif k == 2:
        w, x, y, z = a02, s01, 1 + 2 * R[4] - tr, s12
    else:
        w, x, y, z = a01, s02, s12, 1 + 2 * R[8] - tr
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    sign = -1.0 if w / norm < 0 else 1.0
    out[at], out[at + 1] = sign * (w / norm), sign * (x / norm)
    out[at + 2], out[at + 3] = sign * (y / norm), sign * (z / norm)


@_serial((_PARENT, _ROWS, types.int64, _ROWS, _ROWS, _BODY))
def _frames_serial(parent, joint, ee_body, T_ee, Q, F):
    B, n = Q.shape
    W = np.empty((n, 15))
    R = np.empty(9)
    for b in range(B):
        _place(parent, joint, Q[b], W)
        for i in range(n):
            _quaternion(W[i, _R : _R + 9], F[b, i], 0)
            for r in range(3):
                F[b, i, 4 + r] = W[i, _P + r]
        # The end-effector frame: T_0,ee_body · T_ee (T_ee alone on the base).
        for r in range(3):
            for c in range(3):
                if ee_body < 0:
                    R[3 * r + c] = T_ee[r, c]
                else:
                    R[3 * r + c] = (
                        W[ee_body, 3 * r] * T_ee[0, c]
                        + W[ee_body, 3 * r + 1] * T_ee[1, c]
                        + W[ee_body, 3 * r + 2] * T_ee[2, c]
                    )
            if ee_body < 0:
                F[b, n, 4 + r] = T_ee[r, 3]
            else:
                F[b, n, 4 + r] = W[ee_body, _P + r] + (
                    W[ee_body, 3 * r] * T_ee[0, 3]
                    + W[ee_body, 3 * r + 1] * T_ee[1, 3]
                    + W[ee_body, 3 * r + 2] * T_ee[2, 3]
                )
        _quaternion(R, F[b, n], 0)


@_serial((_PARENT, _ROWS, types.int64[:, ::1], types.int64, _VEC, _ROWS, _BODY))
def _jacobian_serial(parent, joint, moves, frame_body, p_bf, Q, J):
    """J (B, 6, n) of the point fixed at p_bf in body ``frame_body``: column k is
    [h_k × (p_e − p_k); h_k] for a revolute joint k that moves the body, [h_k; 0] for a
    prismatic one, 0 otherwise (slide 23)."""
    B, n = Q.shape
    W = np.empty((n, 15))
    for b in range(B):
        _place(parent, joint, Q[b], W)
        p_e = _add(
            _get(W, frame_body, _P), _mat_vec(W, frame_body, _R, (p_bf[0], p_bf[1], p_bf[2]))
        )
        for k in range(n):
            if moves[frame_body, k] == 0:
                for r in range(6):
                    J[b, r, k] = 0.0
                continue
            h = _get(W, k, _H)
            if joint[k, _REV] != 0.0:
                v = _cross(h, _sub(p_e, _get(W, k, _P)))
                w = h
            else:
                v, w = h, (0.0, 0.0, 0.0)
            for r in range(3):
                J[b, r, k] = v[r]
                J[b, 3 + r, k] = w[r]


# ---------------------------------------------------------------------- a group's steps
# One tick of a classroom group: every arm advanced by ``steps`` RK4 (or semi-implicit Euler)
# steps under its own parametric control law (app.dynamics.control.ControlLaw), in one call.
_STEPS_ARGS = (
    *_TREE,  # the plant: parent, joint, body
    _VEC,  # g
    types.int64,  # ee_body
    _VEC,  # p_ee
    _BODY,  # the controller's model's bodies (same tree)
    _VEC,  # the controller's model's g
    _ROWS,  # Q (B, n), advanced in place
    _ROWS,  # QD (B, n), advanced in place
    _VEC,  # T (B,), advanced in place
    types.float64,  # dt
    types.int64,  # steps
    types.boolean,  # rk4 (False: semi-implicit Euler)
    _ROWS,  # F_ext (B, 6) or (1, 0)
    _ROWS,  # the law: tau_ff, K_p, K_d, offset, amplitude, omega, phase (B, n) each
    _ROWS,
    _ROWS,
    _ROWS,
    _ROWS,
    _ROWS,
    _ROWS,
    _VEC,  # gravity_comp (B,)
    _VEC,  # computed_torque (B,)
    types.int64[::1],  # status (B,): −1 moved, −2 diverged, j ≥ 0 joint j moves no inertia
    types.float64[:, :, :, ::1],  # record (steps + 1, B, 3, n): θ, θ̇, τ per step; or (0, 1, 3, 1)
)
STATUS_MOVED, STATUS_DIVERGED = -1, -2
MAX_SPEED, MAX_POSITION = 1e3, 1e4
"""|θ̇| and |θ| past which a state has run away (also app.dynamics.simulate.diverged's)."""
_NO_F = np.zeros(0)


@_jit
def _control_state(parent, joint, cbody, cg, b, q, qd, t, law, gcomp, ct, tau, v, tmp, Wr, Wg):
    """ControlLaw's τ for arm b at (θ, θ̇, t) into ``tau`` (the same sums, in the same order):
    e = θ_d − θ, ė = θ̇_d − θ̇ with θ_d = offset + amplitude sin(ωt + phase);
    τ = τ_ff + (1 − ct)(K_p e + K_d ė) + g_comp (1 − ct) G_ctrl(θ) + ct RNEA_ctrl(θ, θ̇, θ̈_d + K_p e + K_d ė).
    """
    tau_ff, K_p, K_d, offset, amplitude, omega, phase = law
    n = q.shape[0]
    c = ct[b]
    for j in range(n):
        arg = omega[b, j] * t + phase[b, j]
        s, co = math.sin(arg), math.cos(arg)
        a, w = amplitude[b, j], omega[b, j]
        pd = K_p[b, j] * (offset[b, j] + a * s - q[j]) + K_d[b, j] * (a * w * co - qd[j])
        tau[j] = tau_ff[b, j] + (1.0 - c) * pd
        v[j] = -a * w**2 * s + pd
    gk = gcomp[b] * (1.0 - c)
    if gk != 0.0:
        _gravity_state(parent, joint, cbody, cg, q, tmp, Wg)
        for j in range(n):
            tau[j] += gk * tmp[j]
    if c != 0.0:
        # no end-effector wrench (ee_body −1, an empty f_ext; p_ee unused, any (3,) array)
        _rnea_state(parent, joint, cbody, cg, True, -1, cg, q, qd, v, _NO_F, tmp, Wr)
        for j in range(n):
            tau[j] += c * tmp[j]


@_serial(_STEPS_ARGS)
def _steps_serial(
    parent, joint, body, g, ee_body, p_ee, cbody, cg, Q, QD, T, dt, steps, rk4, F_ext,
    tau_ff, K_p, K_d, offset, amplitude, omega, phase, gcomp, ct, status, record,
):  # fmt: skip
    B, n = Q.shape
    recording = record.shape[0] > 0
    law = (tau_ff, K_p, K_d, offset, amplitude, omega, phase)
    Wa, Wr, Wg = np.empty((n, _ABA_WORK)), np.empty((n, _RNEA_WORK)), np.empty((n, _GRAVITY_WORK))
    X = np.empty((11, n))  # q_s, v_s (a stage's state), a1…a4, τ, v, tmp, new θ, new θ̇
    status[:] = STATUS_MOVED
    for b in range(B):
        k = 0 if body.shape[0] == 1 else b
        kc = 0 if cbody.shape[0] == 1 else b
        fe = F_ext[b] if F_ext.shape[0] == B else F_ext[0]
        q, qd = Q[b], QD[b]
        q_s, v_s, tau, v, tmp = X[0], X[1], X[6], X[7], X[8]
        for step in range(steps):
            t = T[b]
            for stage in range(4 if rk4 else 1):
                if stage == 0:
                    for j in range(n):
                        q_s[j], v_s[j] = q[j], qd[j]
                    t_s = t
                else:  # RK4's stages: half, half and whole steps along the previous slope
                    h = dt if stage == 3 else 0.5 * dt
                    prev = X[1 + stage]
                    for j in range(n):  # q + h · (the previous stage's velocity)
                        q_s[j] = q[j] + h * v_s[j]
                    for j in range(n):
                        v_s[j] = qd[j] + h * prev[j]
                    t_s = t + h
                _control_state(
                    parent, joint, cbody[kc], cg, b, q_s, v_s, t_s, law, gcomp, ct, tau, v, tmp,
                    Wr, Wg,
                )  # fmt: skip
                if recording and stage == 0:  # the torque at the step's start (θ, θ̇ below)
                    for j in range(n):
                        record[step, b, 2, j] = tau[j]
                        if step == 0:
                            record[0, b, 0, j] = q[j]
                            record[0, b, 1, j] = qd[j]
                bad = _aba_state(
                    parent, joint, body[k], g, ee_body, p_ee, q_s, v_s, tau, fe, X[2 + stage], Wa
                )
                if bad >= 0:
                    status[b] = bad
                    return
            if rk4:
                a1, a2, a3, a4 = X[2], X[3], X[4], X[5]
                # The stage velocities were θ̇, θ̇ + dt/2 a1, θ̇ + dt/2 a2, θ̇ + dt a3.
                for j in range(n):
                    k2q = qd[j] + 0.5 * dt * a1[j]
                    k3q = qd[j] + 0.5 * dt * a2[j]
                    k4q = qd[j] + dt * a3[j]
                    X[9, j] = q[j] + dt / 6.0 * (qd[j] + 2 * k2q + 2 * k3q + k4q)
                    X[10, j] = qd[j] + dt / 6.0 * (a1[j] + 2 * a2[j] + 2 * a3[j] + a4[j])
            else:
                for j in range(n):
                    X[10, j] = qd[j] + dt * X[2, j]
                    X[9, j] = q[j] + dt * X[10, j]
            T[b] = t + dt
            gone = False
            for j in range(n):
                q[j], qd[j] = X[9, j], X[10, j]
                if recording:
                    record[step + 1, b, 0, j] = q[j]
                    record[step + 1, b, 1, j] = qd[j]
                if not (math.isfinite(q[j]) and math.isfinite(qd[j])):
                    gone = True
                elif abs(qd[j]) > MAX_SPEED or abs(q[j]) > MAX_POSITION:
                    gone = True
            if gone:
                status[b] = STATUS_DIVERGED
                break


_NO_WRENCH = np.zeros((1, 0))  # f_ext = None: an empty wrench row per call
_NO_RECORD = np.zeros((0, 1, 3, 1))  # steps_states records nothing


_FLOAT64 = np.dtype(np.float64)


def _f64(x: np.ndarray) -> np.ndarray:
    """A writable C-contiguous float64 array, the one type the kernels are compiled for (the
    @batched decorator may hand over read-only broadcast views)."""
    if x.dtype is _FLOAT64 and x.flags.carray:  # C-contiguous, aligned and writeable
        return x
    return np.array(x, dtype=np.float64, order="C")


def _f64_shaped(x, shape: tuple) -> np.ndarray:
    """:func:`_f64` of ``x`` broadcast to ``shape`` (no copy when it already is that array)."""
    if type(x) is np.ndarray and x.shape == shape:
        return _f64(x)
    return _f64(np.broadcast_to(x, shape))


def _chunks(B: int) -> int:
    return min(B, 4 * numba.get_num_threads())


def _wrench(f_ext: np.ndarray | None, B: int) -> np.ndarray:
    if f_ext is None:
        return _NO_WRENCH
    return _f64_shaped(f_ext, (B, 6))


def rnea_states(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    f_ext: np.ndarray | None = None,
    gravity: bool = True,
    friction: bool = True,
) -> np.ndarray:
    """(B, n) τ = M θ̈ + C θ̇ + F θ̇ + G + Jᵀ f_ext for checked (B, n) states (compiled RNEA).

    ``gravity=False`` starts from α_0 = 0, ``friction=False`` leaves out F θ̇: with θ̈ = 0 both
    off this is C θ̇ (:func:`coriolis_qd_states`). ``f_ext``: (B, 6), as in
    :func:`app.dynamics.rnea.rnea`.
    """
    km = kernel_arrays(model)
    q, qd, qdd = _f64(q), _f64(qd), _f64(qdd)
    B = q.shape[0]
    tau = np.empty((B, km.n))
    g = km.gravity if gravity else km.no_gravity
    args = (km.parent, km.joint, km.body, g, friction, km.ee_body, km.p_ee, q, qd, qdd)
    if B < PARALLEL_MIN:
        _rnea_serial(*args, _wrench(f_ext, B), tau)
    else:
        with _PARALLEL_LOCK:
            _rnea_parallel(*args, _wrench(f_ext, B), tau, _chunks(B))
    return tau


def coriolis_qd_states(model: RobotModel, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """(B, n) C(θ, θ̇) θ̇: RNEA with θ̈ = 0, α_0 = 0 and no friction (slide 61, use 1)."""
    return rnea_states(model, q, qd, np.zeros(q.shape), gravity=False, friction=False)


def gravity_states(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(B, n) G(θ) for checked (B, n) states (compiled, slide 25)."""
    km = kernel_arrays(model)
    q = _f64(q)
    B = q.shape[0]
    G = np.empty((B, km.n))
    if B < PARALLEL_MIN:
        _gravity_serial(km.parent, km.joint, km.body, km.gravity, q, G)
    else:
        with _PARALLEL_LOCK:
            _gravity_parallel(km.parent, km.joint, km.body, km.gravity, q, G, _chunks(B))
    return G


def mass_matrix_states(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(B, n, n) M(θ) for checked (B, n) states (compiled composite rigid body algorithm)."""
    km = kernel_arrays(model)
    q = _f64(q)
    B = q.shape[0]
    M = np.empty((B, km.n, km.n))
    if B < PARALLEL_MIN:
        _mass_matrix_serial(km.parent, km.joint, km.body, q, M)
    else:
        with _PARALLEL_LOCK:
            _mass_matrix_parallel(km.parent, km.joint, km.body, q, M, _chunks(B))
    return M


def coriolis_states(
    model: RobotModel, q: np.ndarray, qd: np.ndarray, form: str = "christoffel"
) -> np.ndarray:
    """(B, n, n) C(θ, θ̇) for checked (B, n) states, ``form`` "christoffel" or "slides"
    (unchecked: see :func:`app.dynamics.lagrange.coriolis_matrix`), on the calling thread."""
    km = kernel_arrays(model)
    q, qd = _f64(q), _f64(qd)
    B = q.shape[0]
    C = np.empty((B, km.n, km.n))
    christoffel = form == "christoffel"
    _coriolis_serial(km.parent, km.joint, km.body, km.moves, q, qd, christoffel, C)
    return C


def link_poses_states(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(B, n, 4, 4) world poses T_0i of every link frame for checked (B, n) states (compiled
    forward kinematics, the placement every other kernel starts from), on the calling thread."""
    km = kernel_arrays(model)
    q = _f64(q)
    T = np.empty((q.shape[0], km.n, 4, 4))
    _poses_serial(km.parent, km.joint, q, T)
    return T


def frames_states(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(B, n + 1, 7): (w, x, y, z, p_x, p_y, p_z) of every link frame and of the end-effector
    frame, world axes, for checked (B, n) states (compiled; what the lab's 3-D scene draws)."""
    km = kernel_arrays(model)
    q = _f64(q)
    F = np.empty((q.shape[0], km.n + 1, 7))
    T_ee = _f64(np.asarray(model.T_ee, dtype=float))
    _frames_serial(km.parent, km.joint, int(km.ee_body), T_ee, q, F)
    return F


def jacobian_states(model: RobotModel, q: np.ndarray, body: int, p_bf: np.ndarray) -> np.ndarray:
    """(B, 6, n) geometric Jacobian [v; ω] = J θ̇ of the point fixed at ``p_bf`` (3,) in link
    ``body`` (≥ 0), world axes, for checked (B, n) states (compiled)."""
    km = kernel_arrays(model)
    q = _f64(q)
    J = np.empty((q.shape[0], 6, km.n))
    _jacobian_serial(km.parent, km.joint, km.moves, int(body), _f64(np.asarray(p_bf, float)), q, J)
    return J


def coriolis_forms_states(
    model: RobotModel, q: np.ndarray, qd: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Ṁ, C slides' form, C Christoffel's form), each (B, n, n), for checked (B, n) states, from
    one set of ∂M/∂θ_j per state (what the lab's panels show together), on the calling thread."""
    km = kernel_arrays(model)
    q, qd = _f64(q), _f64(qd)
    B = q.shape[0]
    M_dot, C_s, C_c = (np.empty((B, km.n, km.n)) for _ in range(3))
    _coriolis_forms_serial(km.parent, km.joint, km.body, km.moves, q, qd, M_dot, C_s, C_c)
    return M_dot, C_s, C_c


def steps_states(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    t: np.ndarray,
    dt: float,
    steps: int,
    law: tuple,
    gravity_comp: np.ndarray,
    computed_torque: np.ndarray,
    control_model: RobotModel | None,
    rk4: bool = True,
    f_ext: np.ndarray | None = None,
    record: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``steps`` steps of ``dt`` of B arms, each under its own control law, in one call.

    ``law``: (τ_ff, K_p, K_d, offset, amplitude, ω, phase), each (B, n), with ``gravity_comp``
    and ``computed_torque`` (B,), as :class:`app.dynamics.control.ControlLaw` holds them (the
    controller's model ``control_model``, needed only where those are on). RK4 (``rk4``) or
    semi-implicit Euler, θ̈ by the ABA, ``f_ext`` (B, 6) held. An arm whose state stops being
    finite or runs away (:func:`app.dynamics.simulate.diverged`) stops there. ``record``, a
    C-contiguous (steps + 1, B, 3, n) float array, receives θ, θ̇ before each step and after
    the last, and the torque applied at the start of each step (row ``steps``: θ, θ̇ only; an
    arm that diverged: up to its first bad state).

    Returns:
        (q, qd, t, diverged): new arrays, diverged (B,) bool.

    Raises:
        DynamicsError: ``moves_no_inertia``, as :func:`aba_states`.
    """
    km = kernel_arrays(model)
    cm = km if control_model is None else kernel_arrays(control_model)
    q, qd, t = (np.array(x, dtype=np.float64, order="C") for x in (q, qd, t))
    B = q.shape[0]
    arrays = tuple(_f64_shaped(x, q.shape) for x in law)
    status = np.empty(B, dtype=np.int64)
    _steps_serial(
        km.parent, km.joint, km.body, km.gravity, km.ee_body, km.p_ee, cm.body, cm.gravity,
        q, qd, t, float(dt), int(steps), bool(rk4), _wrench(f_ext, B), *arrays,
        _f64_shaped(gravity_comp, (B,)), _f64_shaped(computed_torque, (B,)),
        status, _NO_RECORD if record is None else record,
    )  # fmt: skip
    bad = int(status.max())
    if bad >= 0:
        raise DynamicsError(
            "moves_no_inertia", who=subject("robot", model.name), joint=model.joint_names[bad]
        )
    return q, qd, t, status == STATUS_DIVERGED


def kinetic_energy_states(model: RobotModel, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """(B,) K for checked (B, n) states (compiled, slide 21), on the calling thread."""
    km = kernel_arrays(model)
    K = np.empty(q.shape[0])
    _kinetic_energy_serial(km.parent, km.joint, km.body, _f64(q), _f64(qd), K)
    return K


_PANEL_ARGS = (
    _BODY,
    _BODY,
    _BODY,
    _BODY,
    _ROWS,
    _ROWS,
    _ROWS,
    _ROWS,
    _BODY,
    _BODY,
    _ROWS,
    _ROWS,
    _ROWS,
)


@_serial(_PANEL_ARGS)
def _panel_terms_serial(M, M_dot, C_s, C_c, qd, x, tau, qdd, N_s, N_c, Cqd, Mqdd, scalars):
    B, n = qd.shape
    for b in range(B):
        skew_s = skew_c = 0.0
        qNq_s = qNq_c = xNx_s = xNx_c = K = power = 0.0
        for i in range(n):
            c = m = 0.0
            for j in range(n):
                a = M_dot[b, i, j] - 2.0 * C_s[b, i, j]
                e = M_dot[b, i, j] - 2.0 * C_c[b, i, j]
                N_s[b, i, j], N_c[b, i, j] = a, e
                qNq_s += qd[b, i] * a * qd[b, j]
                qNq_c += qd[b, i] * e * qd[b, j]
                xNx_s += x[b, i] * a * x[b, j]
                xNx_c += x[b, i] * e * x[b, j]
                K += qd[b, i] * M[b, i, j] * qd[b, j]
                c += C_c[b, i, j] * qd[b, j]
                m += M[b, i, j] * qdd[b, j]
            Cqd[b, i], Mqdd[b, i] = c, m
            power += qd[b, i] * tau[b, i]
        for i in range(n):
            for j in range(n):
                a = N_s[b, i, j] + N_s[b, j, i]
                e = N_c[b, i, j] + N_c[b, j, i]
                skew_s += a * a
                skew_c += e * e
        row = scalars[b]
        row[0], row[1] = math.sqrt(skew_s), math.sqrt(skew_c)
        row[2], row[3], row[4], row[5] = qNq_s, qNq_c, xNx_s, xNx_c
        row[6], row[7] = 0.5 * K, power


def panel_terms_states(M, M_dot, C_s, C_c, qd, x, tau, qdd) -> dict[str, np.ndarray]:
    """The lab's panel terms from M, Ṁ and both forms of C (B, n, n) at states with θ̇, the
    xᵀNx vector, τ and θ̈ (B, n): N for each form (Ṁ − 2C), ‖N + Nᵀ‖ (Frobenius), θ̇ᵀNθ̇, xᵀNx,
    Cθ̇ (Christoffel's C), Mθ̈, K = ½θ̇ᵀMθ̇ and θ̇ᵀτ, in one compiled pass (the numpy route made a
    dozen calls of a few µs each for one arm)."""
    M, M_dot, C_s, C_c = (_f64(a) for a in (M, M_dot, C_s, C_c))
    qd, x, tau, qdd = (_f64(a) for a in (qd, x, tau, qdd))
    B, n = qd.shape
    N_s, N_c = np.empty((B, n, n)), np.empty((B, n, n))
    Cqd, Mqdd, scalars = np.empty((B, n)), np.empty((B, n)), np.empty((B, 8))
    _panel_terms_serial(M, M_dot, C_s, C_c, qd, x, tau, qdd, N_s, N_c, Cqd, Mqdd, scalars)
    names = ("skew_slides", "skew_christoffel", "qdNqd_slides", "qdNqd_christoffel")
    names += ("xNx_slides", "xNx_christoffel", "K", "power")
    out = {name: scalars[:, k] for k, name in enumerate(names)}
    out.update(N_slides=N_s, N_christoffel=N_c, Cqd=Cqd, Mqdd=Mqdd)
    return out


def potential_energy_states(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(B,) P for checked (B, n) states (compiled, slide 25), on the calling thread."""
    km = kernel_arrays(model)
    P = np.empty(q.shape[0])
    _potential_energy_serial(km.parent, km.joint, km.body, km.gravity, _f64(q), P)
    return P


def aba_states(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    tau: np.ndarray,
    f_ext: np.ndarray | None = None,
) -> np.ndarray:
    """(B, n) θ̈ for checked (B, n) states (compiled articulated-body algorithm).

    Raises:
        DynamicsError: ``moves_no_inertia`` when a joint moves no inertia (D_i ≤ 0), naming the
            same joint as :func:`app.dynamics.aba.aba` (the last one, in the backward sweep).
    """
    km = kernel_arrays(model)
    q, qd, tau = _f64(q), _f64(qd), _f64(tau)
    B = q.shape[0]
    qdd = np.empty((B, km.n))
    status = np.empty(B, dtype=np.int64)
    args = (km.parent, km.joint, km.body, km.gravity, km.ee_body, km.p_ee, q, qd, tau)
    if B < PARALLEL_MIN:
        _aba_serial(*args, _wrench(f_ext, B), qdd, status)
    else:
        with _PARALLEL_LOCK:
            _aba_parallel(*args, _wrench(f_ext, B), qdd, status, _chunks(B))
    bad = int(status.max())
    if bad >= 0:
        raise DynamicsError(
            "moves_no_inertia", who=subject("robot", model.name), joint=model.joint_names[bad]
        )
    return qdd
