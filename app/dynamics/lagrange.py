"""The Lagrangian route (slides 21–27): M(θ), its derivatives, C(θ, θ̇), G(θ), K and P.

    K = ½ θ̇ᵀ M(θ) θ̇,   M(θ) = Σ_i J_iᵀ M̄_i J_i              (slides 21–25)
    P = −Σ_i m_i g · p_{0i}^c,   G(θ) = ∇_θ P                   (slide 25)
    M θ̈ + C(θ, θ̇) θ̇ + G(θ) = τ                                 (slides 25–27)

These functions never call the recursive Newton–Euler algorithm: they are the independent route
the tests check RNEA and ABA against. :func:`mass_matrix`, :func:`coriolis_matrix` and
:func:`gravity_vector` (and K, P) run compiled kernels (:mod:`app.dynamics.kernels`: composite
rigid bodies for M, the same analytic ∂M/∂θ_j for C, per-joint sums for G; none of them RNEA); the
Lagrangian sum Σ J_iᵀ M̄_i J_i itself stays here in numpy (:func:`mass_matrix_bl`,
:func:`mass_matrix_contributions`, and the complex-step derivatives).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .batch import batched
from .errors import DynamicsError
from .kernels import (
    coriolis_forms_states,
    coriolis_states,
    gravity_states,
    kinetic_energy_states,
    mass_matrix_states,
    potential_energy_states,
)
from .kinematics import body_velocities, kinematics, partial_jacobians_bl
from .model import BODY_PARAMS, RobotModel
from .spatial import batch_first, batch_last, cross, descendant_sum, dot

# Step of the complex-step derivative: f'(x) = Im f(x + i h) / h, exact to rounding for any h
# this small (no subtraction, so no cancellation; Martins, Sturdza & Alonso 2003).
_COMPLEX_STEP = 1e-30


def spatial_inertia_bl(m: np.ndarray, r: np.ndarray, I_c: np.ndarray) -> np.ndarray:
    """Spatial inertia about a point, batch-last: M̄ = [[m𝓘, −m r̂], [m r̂, I_c − m r̂ r̂]].

    Args:
        m: (n, B) or (n, 1) masses; r: (n, 3, B) from the point to C_i; I_c: (n, 3, 3, B) about
            C_i, world axes. Returns (n, 6, 6, B). (:func:`app.dynamics.inertia.spatial_inertia`
            is the same for the public batch-first layout.)
    """
    n, B = r.shape[0], r.shape[-1]
    out = np.zeros((n, 6, 6, B), dtype=np.result_type(r, I_c))
    mr = m[:, None] * r  # (n, 3, B)
    for k in range(3):
        out[:, k, k] = m
    x, y, z = mr[:, 0], mr[:, 1], mr[:, 2]
    # −m r̂ in the upper right, m r̂ in the lower left.
    out[:, 0, 4], out[:, 0, 5], out[:, 1, 5] = z, -y, x
    out[:, 1, 3], out[:, 2, 3], out[:, 2, 4] = -z, y, -x
    out[:, 3:, :3] = -out[:, :3, 3:]
    rr = np.einsum("nib,nib->nb", r, r)
    I_P = I_c - np.einsum("nb,nib,njb->nijb", m * np.ones_like(rr), r, r)
    for k in range(3):
        I_P[:, k, k] += m * rr
    out[:, 3:, 3:] = I_P
    return out


def _contributions(model: RobotModel, q: np.ndarray, kin=None) -> np.ndarray:
    """(n_links, n, n, B) J_iᵀ M̄_i J_i for each link i; q (n, B) batch-last, real or complex
    (``kin``: the kinematics at q when the caller has them already)."""
    kin = kinematics(model, q) if kin is None else kin
    J = partial_jacobians_bl(kin, kin.p)  # (i, k, 6, B) at O_i, world axes
    M_bar = spatial_inertia_bl(kin.params.mass, kin.r_c, kin.I_c)  # about O_i (slide 21)
    MJ = np.einsum("iabz,ilbz->ilaz", M_bar, J)
    return np.einsum("ikaz,ilaz->iklz", J, MJ)


@batched(q="n")
def mass_matrix_contributions(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(…, n, n, n): link i's share J_iᵀ M̄_i J_i of M(θ), indexed [i, :, :] (slide 24).

    M̄_i = [[m_i𝓘, −m_i r̂_ci], [m_i r̂_ci, I_i^i]] is link i's inertia about the origin of frame i
    (I_i^i by the parallel-axis theorem), J_i its partial Jacobian at that origin.
    """
    return batch_first(_contributions(model, batch_last(q)))


def mass_matrix_bl(model: RobotModel, q: np.ndarray, kin=None) -> np.ndarray:
    """(B, n, n) M for batch-last q (n, B): :func:`mass_matrix`'s kernel (``kin``: the
    kinematics at q, if already computed)."""
    return batch_first(_contributions(model, q, kin).sum(axis=0))


@batched(q="n")
def mass_matrix(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(…, n, n) M(θ) = Σ_i J_iᵀ M̄_i J_i (slide 24); K = ½ θ̇ᵀ M θ̇.

    Computed by the compiled composite-rigid-body kernel
    (:func:`app.dynamics.kernels.mass_matrix_states`); :func:`mass_matrix_bl` is the Lagrangian
    sum itself, in numpy (complex states for the derivatives, the per-link contributions).
    """
    return mass_matrix_states(model, q)


def _repeat_params(model: RobotModel, r: int) -> RobotModel:
    """The same model with each of its P parameter copies repeated r times (P·r copies)."""
    if model.param_batch is None:
        return model
    return dataclasses.replace(
        model,
        **{
            name: np.repeat(
                np.broadcast_to(getattr(model, name), (model.param_batch, model.n, *t)), r, axis=0
            )
            for name, t in BODY_PARAMS.items()
        },
    )


def mass_matrix_derivatives_complex_step(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(B, n, n, n) M_k = ∂M/∂θ_k by the complex step on :func:`mass_matrix`'s own code, for
    batch-last q (n, B): a second route to the analytic :func:`mass_matrix_derivatives_bl`
    (exact to rounding: no difference is taken), which the tests check it against."""
    n, B = q.shape
    qc = q.T[:, None, :] + (1j * _COMPLEX_STEP) * np.eye(n)[None]  # (B, n, n): state, k, joint
    Mc = mass_matrix_bl(_repeat_params(model, n), batch_last(qc.reshape(B * n, n)))
    return (Mc.imag / _COMPLEX_STEP).reshape(B, n, n, n)


def _tree_masks(model: RobotModel):
    """Index tables of the analytic ∂M/∂θ_j (cached on the model)."""
    cache = model.__dict__.get("_dM_masks")
    if cache is None:
        A = model.ancestors  # A[i, k]: joint k moves body i
        related = A | A.T
        idx = np.arange(model.n)
        depth = A.sum(axis=1)
        deeper = np.where(depth[:, None] >= depth[None, :], idx[:, None], idx[None, :])
        strict = A & ~np.eye(model.n, dtype=bool)  # strict[j, k]: k is above j
        # mask1[j, k, l]: k above j and l on j's path; mask2: the same with k and l swapped.
        mask1 = strict[:, :, None] & related[:, None, :]
        mask2 = strict[:, None, :] & related[:, :, None]
        cache = (related, deeper, mask1.astype(float), mask2.astype(float))
        model.__dict__["_dM_masks"] = cache
    return cache


def _motion_cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a ×m b = [ω_a × v_b + v_a × ω_b; ω_a × ω_b] for 6-vectors (…, 6, B)."""
    va, wa, vb, wb = a[..., :3, :], a[..., 3:, :], b[..., :3, :], b[..., 3:, :]
    return np.concatenate((cross(wa, vb) + cross(va, wb), cross(wa, wb)), axis=-2)


def mass_matrix_derivatives_bl(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(B, n, n, n) M_j = ∂M/∂θ_j for batch-last q (n, B), analytic: the kernel of
    :func:`mass_matrix_derivatives`, :func:`coriolis_matrix` and :func:`mass_matrix_dot`.

    With screws S_k about the base origin and spatial inertias I_i there, M_kl = S_kᵀ I^C S_l,
    I^C the composite inertia of the bodies both joints move. Moving joint j turns every screw
    and inertia below it: ∂S_k/∂θ_j = S_j ×m S_k, ∂I_i/∂θ_j = S_j ×* I_i − I_i S_j ×m. The
    terms cancel except where j lies strictly below k (or l):

        ∂M_kl/∂θ_j = −[k above j] (S_j ×m S_k)ᵀ I^C_{j,l} S_l − [l above j] S_kᵀ I^C_{j,k} (S_j ×m S_l)

    with I^C_{j,l} the composite inertia of the deeper of j and l (zero unless on one path).
    """
    kin = kinematics(model, q)
    related, deeper, mask1, mask2 = _tree_masks(model)
    S = kin.S  # (n, 6, B)
    I = spatial_inertia_bl(kin.params.mass, kin.c, kin.I_c)  # (n, 6, 6, B) about O
    I_C = descendant_sum(model.parent, model.is_chain, I)
    F = np.einsum("dxyb,lyb->dlxb", I_C, S)  # F[d, l] = I^C_d S_l
    G = F[deeper, np.arange(model.n)[None, :]]  # G[j, l] = I^C_{deeper(j, l)} S_l
    X = _motion_cross(S[:, None], S[None])  # X[j, k] = S_j ×m S_k
    P = np.einsum("jkxb,jlxb->jklb", X, G)  # P[j, k, l] = X[j, k] · G[j, l]
    dM = -(mask1[..., None] * P + mask2[..., None] * np.swapaxes(P, 1, 2))
    return batch_first(dM)


@batched(q="n")
def mass_matrix_derivatives(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(…, n, n, n): M_k = ∂M/∂θ_k, indexed [k, :, :] (slide 25).

    Exact to rounding: computed by the complex step, Im M(θ + i h e_k) / h, on the same code as
    :func:`mass_matrix` (no finite-difference truncation error).
    """
    return mass_matrix_derivatives_bl(model, batch_last(q))


def coriolis_from_derivatives(dM: np.ndarray, qd: np.ndarray, form: str) -> np.ndarray:
    """(B, n, n) C(θ, θ̇) from dM = :func:`mass_matrix_derivatives_bl` (B, n, n, n) and θ̇ (B, n),
    in ``form`` "slides" or "christoffel" (see :func:`coriolis_matrix`; ``form`` unchecked)."""
    M_dot = np.einsum("bkij,bk->bij", dM, qd)
    M_D = np.einsum("bkij,bj->bik", dM, qd)  # column k is M_k θ̇
    M_Dt = np.swapaxes(M_D, -1, -2)
    if form == "slides":
        return M_D - 0.5 * M_Dt
    return 0.5 * (M_dot + M_D - M_Dt)


_FORMS = ("christoffel", "slides")


def _check_form(form: str) -> None:
    if form not in _FORMS:
        raise DynamicsError("coriolis_form", forms=str(_FORMS), got=repr(form))


@batched(q="n", qd="n")
def coriolis_matrix(
    model: RobotModel, q: np.ndarray, qd: np.ndarray, form: str = "christoffel"
) -> np.ndarray:
    """(…, n, n) C(θ, θ̇) with M θ̈ + C θ̇ + G = τ; C θ̇ is the same for both forms.

    With M_D(θ, z) = [M_1 z ⋯ M_n z] (slide 26):

    - ``form="slides"``: C = M_D − ½ M_Dᵀ (slides 26–27). Then θ̇ᵀ(Ṁ − 2C)θ̇ = 0 but Ṁ − 2C is
      in general *not* skew-symmetric.
    - ``form="christoffel"``: C_kj = Σ_i ½(∂M_kj/∂θ_i + ∂M_ki/∂θ_j − ∂M_ij/∂θ_k) θ̇_i
      = ½(Ṁ + M_D − M_Dᵀ); Ṁ − 2C is skew-symmetric.

    Computed by the compiled kernel :func:`app.dynamics.kernels.coriolis_states` (the same
    ∂M/∂θ_j as :func:`mass_matrix_derivatives_bl` and the same combination as
    :func:`coriolis_from_derivatives`, ~40× faster for one state).
    """
    _check_form(form)
    return coriolis_states(model, q, qd, form)


@batched(q="n", qd="n")
def mass_matrix_dot(model: RobotModel, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """(…, n, n) Ṁ = Σ_k M_k θ̇_k (compiled: :func:`app.dynamics.kernels.coriolis_forms_states`;
    :func:`mass_matrix_derivatives_bl` is the numpy route)."""
    return coriolis_forms_states(model, q, qd)[0]


@batched(q="n", qd="n")
def passivity_matrix(
    model: RobotModel, q: np.ndarray, qd: np.ndarray, form: str = "christoffel"
) -> np.ndarray:
    """(…, n, n) N = Ṁ − 2C (slide 29): θ̇ᵀNθ̇ = 0 always; N skew only for Christoffel's C."""
    _check_form(form)
    M_dot, C_slides, C_christoffel = coriolis_forms_states(model, q, qd)
    return M_dot - 2.0 * (C_slides if form == "slides" else C_christoffel)


def gravity_bl(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(n, B) G for batch-last q (n, B): :func:`gravity_vector`'s kernel."""
    kin = kinematics(model, q)
    g = model.gravity[:, None]
    m = kin.params.mass * np.ones(q.shape[-1])  # (n, B)
    tree = (model.parent, model.is_chain)
    # Σ over the bodies that joint k moves of m_i and of m_i (g × c_i).
    m_sub = descendant_sum(*tree, m)
    gxc_sub = descendant_sum(*tree, m[:, None] * cross(g, kin.c))
    return -np.einsum("nib,i->nb", kin.S_lin, model.gravity) * m_sub + dot(kin.S_ang, gxc_sub)


@batched(q="n")
def gravity_vector(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(…, n) G(θ) = ∇_θ P = Σ_i J_ciᵀ (−m_i g) (slide 25), J_ci the linear CoM Jacobian.

    Summed per joint: G_k = −g·S_k,lin Σ m_i + S_k,ang · Σ m_i (g × c_i), over the bodies i
    that joint k moves, with S_k the joint's screw about the base origin. Computed by the
    compiled kernel :func:`app.dynamics.kernels.gravity_states` (the same sums as
    :func:`gravity_bl`).
    """
    return gravity_states(model, q)


def kinetic_energy_bl(model: RobotModel, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """(B,) K for batch-last q, qd (n, B): :func:`kinetic_energy`'s numpy route."""
    kin = kinematics(model, q)
    v, w, _, _ = body_velocities(kin, qd)
    v_c = v + cross(w, kin.c)
    m = kin.params.mass
    return (0.5 * (m * dot(v_c, v_c) + dot(w, kin.inertia_times(w)))).sum(axis=0)


@batched(q="n", qd="n")
def kinetic_energy(model: RobotModel, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """(…,) K = ½ Σ_i (m_i ‖v_ci‖² + ω_iᵀ I_ci ω_i), summed link by link (slide 21), J.

    Computed from the link velocities, not from M, so that K = ½ θ̇ᵀMθ̇ is a check; by the
    compiled kernel :func:`app.dynamics.kernels.kinetic_energy_states` (numpy route:
    :func:`kinetic_energy_bl`).
    """
    return kinetic_energy_states(model, q, qd)


def potential_energy_bl(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(B,) P for batch-last q (n, B): :func:`potential_energy`'s numpy route."""
    kin = kinematics(model, q)
    return -(kin.params.mass * np.einsum("nib,i->nb", kin.c, model.gravity)).sum(axis=0)


@batched(q="n")
def potential_energy(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(…,) P = −Σ_i m_i g · p_{0i}^c (slide 25), J; zero when every CoM is at the origin.

    By the compiled kernel :func:`app.dynamics.kernels.potential_energy_states` (numpy route:
    :func:`potential_energy_bl`).
    """
    return potential_energy_states(model, q)
