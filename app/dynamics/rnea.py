"""Recursive Newton–Euler inverse dynamics (slides 45–55; Luh, Walker & Paul 1980).

Forward sweep, i = 1 … n, with V_0 = 0 and α_0 = [−g; 0] (gravity enters as an upward
acceleration of the base; **the slides write α_0 = [g; 0]: with g the gravity vector that has
the wrong sign**):

    V_i = Φ_{i,i−1} V_{i−1} + H_i θ̇_i
    α_i = Φ_{i,i−1} α_{i−1} + H_i θ̈_i + a_i

Backward sweep, i = n … 1, with f_{n+1} = f_ext (the wrench the end effector applies on the
environment):

    f_i = Φ*_{i+1,i} f_{i+1} + M_i α_i + b_i,     τ_i = H_iᵀ f_i  (+ F_i θ̇_i viscous friction)

Implementation. Every spatial vector is referred to the base origin O instead of the origin O_i
of frame i. Then Φ_{i,k} = 𝓘, so each sweep is a running sum over the tree (the stacked
operator Φ of slides 57–60, applied in O(n)): V_i = Σ S_k θ̇_k over the joints k that move body
i, the accelerations likewise, and f_i = Σ of the body wrenches hanging from joint i. The
slides' a_i and the prismatic Coriolis term 2 θ̇_i ω_{i−1} × h_i (missing on the slides) are
both the single product V_i ×m S_i θ̇_i in this form. :func:`rnea_trace` converts back to the
slides' V_i, α_i and f_i at O_i.

:func:`rnea` itself runs the compiled kernel :func:`app.dynamics.kernels.rnea_states`, which
loops over the bodies in the slides' own form (at O_i); this module's numpy sweeps serve the
trace and the engine's batch-last callers (:func:`rnea_bl`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .batch import batched
from .kernels import rnea_states
from .kinematics import Kinematics, body_velocities, kinematics, link_poses, velocity_product
from .model import RobotModel
from .spatial import (
    ancestor_sum,
    batch_first,
    batch_last,
    batch_last_or_none,
    cross,
    descendant_sum,
    dot,
)


@dataclasses.dataclass(frozen=True)
class RneaTrace:
    """Everything the two sweeps computed, in the slides' form (world axes, point O_i).

    Attributes:
        tau: (…, n) joint torques/forces τ.
        p: (…, n, 3) origin p_0i of frame i.
        V: (…, n, 6) V_i = [v_i; ω_i], v_i the velocity of O_i.
        alpha: (…, n, 6) α_i = [v̇_i; ω̇_i], including the base's upward −g.
        f: (…, n, 6) f_i = [F_i; T_i], the wrench body i−1 applies on body i through joint i,
            moment about O_i.
        f_body: (…, n, 6) M_i α_i + b_i, body i's own inertial wrench about O_i.
    """

    tau: np.ndarray
    p: np.ndarray
    V: np.ndarray
    alpha: np.ndarray
    f: np.ndarray
    f_body: np.ndarray


def ee_wrench_bl(model: RobotModel, kin: Kinematics, f_ext: np.ndarray):
    """f_ext = [F; T] (6, B) at the end-effector origin → (body, F, moment about O), (3, B).

    The end-effector wrench as :func:`rnea` and :func:`app.dynamics.aba.aba` add it to the body
    it acts on (batch-last, kinematics ``kin`` at θ).
    """
    body = model.ee_body
    p_e = np.einsum("ijb,j->ib", kin.T[body], model.T_ee[:, 3])[:3]
    F, T = f_ext[:3], f_ext[3:]
    return body, F, T + cross(p_e, F)


def _sweeps(model, q, qd, qdd, f_ext, gravity: bool = True, kin=None) -> dict[str, np.ndarray]:
    """Both sweeps in base-origin form, batch-last: q, qd, qdd (n, B), f_ext (6, B) or None.

    Returns a dict with kin, the twist (v, w), the spatial acceleration (a, wd) about O (gravity
    included as α_0 = [−g; 0]), each body's own wrench (F, N) and the joint wrenches
    (F_tot, N_tot), moments about O; all (n, 3, B). ``kin``: the kinematics at q, if known.
    """
    kin = kinematics(model, q) if kin is None else kin
    tree = (model.parent, model.is_chain)
    # Forward sweep: V_i = V_parent + S_i θ̇_i, A_i = A_parent + S_i θ̈_i + V_i ×m S_i θ̇_i.
    v, w, vJ, wJ = body_velocities(kin, qd)
    c_lin, c_ang = velocity_product(v, w, vJ, wJ)
    qdd3 = qdd[:, None, :]
    a = ancestor_sum(*tree, kin.S_lin * qdd3 + c_lin)
    wd = ancestor_sum(*tree, kin.S_ang * qdd3 + c_ang)
    if gravity:
        a -= model.gravity[:, None]
    # Body wrenches (Newton and Euler at C_i, moments taken about O).
    c = kin.c
    v_c = v + cross(w, c)  # velocity of C_i
    Iw = kin.inertia_times(w)  # I_c ω in world axes
    F = kin.params.mass[:, None] * (a + cross(wd, c) + cross(w, v_c))  # m a_c
    N = kin.inertia_times(wd) + cross(w, Iw) + cross(c, F)  # I_c ω̇ + ω × I_c ω + c × F
    if f_ext is not None:
        body, Fe, Ne = ee_wrench_bl(model, kin, f_ext)
        F[body] += Fe
        N[body] += Ne
    # Backward sweep: f_i = own wrench + everything hanging from joint i.
    return dict(
        kin=kin,
        v=v,
        w=w,
        a=a,
        wd=wd,
        F=F,
        N=N,
        F_tot=descendant_sum(*tree, F),
        N_tot=descendant_sum(*tree, N),
    )


def _tau(model, kin, qd, F_tot, N_tot):
    """τ_i = H_iᵀ f_i (+ viscous friction F_i θ̇_i), (n, B)."""
    return dot(kin.S_lin, F_tot) + dot(kin.S_ang, N_tot) + kin.params.friction * qd


def rnea_bl(model, q, qd, qdd, f_ext=None, gravity=True, kin=None):
    """τ (n, B) for batch-last q, qd, qdd (n, B) and f_ext (6, B) or None: :func:`rnea`'s
    kernel, for engine code that already holds batch-last states (or their ``kin``).
    """
    s = _sweeps(model, q, qd, qdd, f_ext, gravity, kin)
    return _tau(model, s["kin"], qd, s["F_tot"], s["N_tot"])


@batched(q="n", qd="n", qdd="n", f_ext=6)
def rnea(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    f_ext: np.ndarray | None = None,
) -> np.ndarray:
    """(…, n) τ = M θ̈ + C θ̇ + F θ̇ + G + Jᵀ f_ext by the recursive Newton–Euler algorithm.

    Args:
        q, qd, qdd: θ, θ̇, θ̈, shape (n,) or (N, n).
        f_ext: (6,) or (N, 6) wrench [F; T] the end effector applies on the environment, at
            the end-effector frame's origin, world axes (N, N·m).

    Computed by the compiled kernel :func:`app.dynamics.kernels.rnea_states` (the same sweeps
    as :func:`rnea_bl`, ~50× faster for one state; :func:`rnea_trace` stays numpy).
    """
    return rnea_states(model, q, qd, qdd, f_ext)


@batched(q="n", qd="n", qdd="n", f_ext=6)
def rnea_trace(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    f_ext: np.ndarray | None = None,
) -> RneaTrace:
    """τ and every V_i, α_i, f_i of the two sweeps, as on slides 45–55 (see :class:`RneaTrace`)."""
    qd_bl, fe = batch_last(qd), batch_last_or_none(f_ext)
    s = _sweeps(model, batch_last(q), qd_bl, batch_last(qdd), fe)
    kin, w, wd, F, N, F_tot, N_tot = (s[k] for k in ("kin", "w", "wd", "F", "N", "F_tot", "N_tot"))
    p = kin.p
    # Back to the slides' reference point O_i.
    v_i = s["v"] + cross(w, p)
    alpha = np.concatenate((s["a"] + cross(wd, p) + cross(w, v_i), wd), axis=1)
    f = np.concatenate((F_tot, N_tot - cross(p, F_tot)), axis=1)
    f_body = np.concatenate((F, N - cross(p, F)), axis=1)
    if fe is not None:  # f_body is the body's own wrench, without f_ext
        body, Fe, Ne = ee_wrench_bl(model, kin, fe)
        f_body[body, :3] -= Fe
        f_body[body, 3:] -= Ne - cross(p[body], Fe)
    return RneaTrace(
        tau=batch_first(_tau(model, kin, qd_bl, F_tot, N_tot)),
        p=batch_first(p),
        V=batch_first(np.concatenate((v_i, w), axis=1)),
        alpha=batch_first(alpha),
        f=batch_first(f),
        f_body=batch_first(f_body),
    )


@batched(q="n", f_ext=6)
def jacobian_transpose_times(model: RobotModel, q: np.ndarray, f_ext: np.ndarray) -> np.ndarray:
    """(…, n) Jᵀ f_ext by the recursion (slide 61, use 3: f_ext = v, α_0 = θ̇ = θ̈ = 0 → τ = Jᵀv).

    The joint torques that balance a wrench f_ext = [F; T] applied by the end effector on the
    environment, at the end-effector frame's origin, world axes. Computed by the compiled RNEA
    with those inputs and no friction (:func:`app.dynamics.kernels.rnea_states`).
    """
    zero = np.zeros(q.shape)
    return rnea_states(model, q, zero, zero, f_ext, gravity=False, friction=False)


@dataclasses.dataclass(frozen=True)
class RecursionUses:
    """Slide 61's uses of the recursion at one state (world axes, end-effector origin).

    Attributes:
        G: (n,) τ of the RNEA with θ̇ = θ̈ = 0, f_ext = 0 (use 2: G(θ)).
        JT_v: (n,) τ of the RNEA with f_ext = v, α₀ = θ̇ = θ̈ = 0 (use 3: Jᵀv).
        J_x: (6,) the forward sweep's end-effector V with θ̇ = x, α₀ = 0 (use 4: J x).
        Jdot_x: (6,) its end-effector α with θ̇ = x, θ̈ = 0, α₀ = 0 (use 5: J̇ x).
    """

    G: np.ndarray
    JT_v: np.ndarray
    J_x: np.ndarray
    Jdot_x: np.ndarray


def recursion_uses(model: RobotModel, q, x, v) -> RecursionUses:
    """Slide 61's uses 2–5 computed by the RNEA's own sweeps with the slide's inputs.

    Args:
        q: (n,) θ. x: (n,) the vector multiplied by J and J̇ (as θ̇ in the forward sweep).
        v: (6,) the wrench [F; T] multiplied by Jᵀ (as f_ext at the end effector).
    """
    q, x, v = (np.asarray(a, dtype=float) for a in (q, x, v))
    zero = np.zeros(model.n)
    G = rnea(model, q, zero, zero)
    still = model.replace(gravity=np.zeros(3))  # α₀ = 0
    JT_v = rnea(still, q, zero, zero, v)
    tr = rnea_trace(still, q, x, zero)
    b = model.ee_body
    T = tr.p[b]
    p_e = np.einsum("ij,j->i", link_poses(model, q)[b], model.T_ee[:, 3])[:3]
    r = p_e - T  # O_b → end-effector origin: V_{n+1} = Φ_{n+1,n} V_n
    v_b, w = tr.V[b, :3], tr.V[b, 3:]
    dv, dw = tr.alpha[b, :3], tr.alpha[b, 3:]
    J_x = np.concatenate((v_b + np.cross(w, r), w))
    Jdot_x = np.concatenate((dv + np.cross(dw, r) + np.cross(w, np.cross(w, r)), dw))
    return RecursionUses(G, JT_v, J_x, Jdot_x)
