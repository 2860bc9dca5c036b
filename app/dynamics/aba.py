"""Forward dynamics: the articulated-body algorithm (slides 62–65) and the mass-matrix route.

Articulated-body algorithm (SYLLABUS §14), three sweeps:

1. i = 1 … n: velocities V_i and the terms a_i, b_i.
2. i = n … 1: articulated-body inertia P_i and bias β_i, with f_i = P_i α_i + β_i:
   P_n = M_n, β_n = b_n + Φ*_{n+1,n} f_ext, and for the parent of i

       P_{i−1} += Φ*_{i,i−1} (P_i − P_i H_i D_i⁻¹ H_iᵀ P_i) Φ_{i,i−1}
       β_{i−1} += Φ*_{i,i−1} (β_i + P_i a_i + P_i H_i D_i⁻¹ (τ_i − H_iᵀ(P_i a_i + β_i)))

   with D_i = H_iᵀ P_i H_i. (**The slides write P_{i+1} a_i; it is P_{i+1} a_{i+1}.**)
3. i = 1 … n: θ̈_i = (τ_i − H_iᵀ P_i (Φ_{i,i−1} α_{i−1} + a_i) − H_iᵀ β_i) / D_i,
   α_i = Φ_{i,i−1} α_{i−1} + H_i θ̈_i + a_i, from α_0 = [−g; 0].

As in :mod:`app.dynamics.rnea`, the sweeps run with spatial vectors referred to the base origin,
where Φ = 𝓘 (and the velocity-product term is the spatial acceleration bias); :func:`aba_trace`
returns P_i and β_i in the slides' form, at O_i, with f_i = P_i α_i + β_i for the slides' α_i.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .batch import batched
from .errors import DynamicsError, subject
from .kernels import aba_states
from .kinematics import body_velocities, kinematics, velocity_product
from .lagrange import mass_matrix_bl, spatial_inertia_bl
from .model import RobotModel
from .rnea import ee_wrench_bl, rnea_bl
from .spatial import batch_first, batch_last, batch_last_or_none, cross


@dataclasses.dataclass(frozen=True)
class AbaTrace:
    """θ̈ and the articulated-body quantities, slides' form (world axes, point O_i).

    Attributes:
        qdd: (…, n) θ̈.
        P: (…, n, 6, 6) articulated-body inertia P_i about O_i.
        beta: (…, n, 6) bias β_i, so that f_i = P_i α_i + β_i.
        D: (…, n) D_i = H_iᵀ P_i H_i.
        alpha: (…, n, 6) α_i = [v̇_i; ω̇_i] at O_i (with the base's −g).
    """

    qdd: np.ndarray
    P: np.ndarray
    beta: np.ndarray
    D: np.ndarray
    alpha: np.ndarray


def _spatial_cross_force(V: np.ndarray, f: np.ndarray) -> np.ndarray:
    """V ×* f = [ω × F; ω × T + v × F] for V = [v; ω], f = [F; T], (…, 6, B)."""
    v, w = V[..., :3, :], V[..., 3:, :]
    F, T = f[..., :3, :], f[..., 3:, :]
    return np.concatenate((cross(w, F), cross(w, T) + cross(v, F)), axis=-2)


def aba_bl(model, q, qd, tau, f_ext=None, trace=False):
    """θ̈ (n, B) for batch-last q, qd, tau (n, B), f_ext (6, B) or None; with ``trace`` the
    :class:`AbaTrace`: the kernel of :func:`aba` and :func:`aba_trace`."""
    kin = kinematics(model, q)
    n, B = q.shape
    S = kin.S  # (n, 6, B)
    v, w, vJ, wJ = body_velocities(kin, qd)
    V = np.concatenate((v, w), axis=1)
    c = np.concatenate(velocity_product(v, w, vJ, wJ), axis=1)  # the slides' a_i, at O
    # Spatial inertia of every body about O, and its bias V ×* I V (+ f_ext).
    IA = spatial_inertia_bl(kin.params.mass, kin.c, kin.I_c)  # (n, 6, 6, B)
    pA = _spatial_cross_force(V, np.einsum("nxyb,nyb->nxb", IA, V))
    if f_ext is not None:
        body, Fe, Ne = ee_wrench_bl(model, kin, f_ext)
        pA[body, :3] += Fe
        pA[body, 3:] += Ne
    u = tau - kin.params.friction * qd
    U = np.empty((n, 6, B))
    D = np.empty((n, B))
    uu = np.empty((n, B))
    P_keep = IA.copy() if trace else None
    beta_keep = pA.copy() if trace else None
    for i in range(n - 1, -1, -1):
        Si = S[i]
        Ui = np.einsum("xyb,yb->xb", IA[i], Si)
        Di = (Si * Ui).sum(axis=0)
        if np.any(Di <= 0.0):
            raise DynamicsError(
                "moves_no_inertia", who=subject("robot", model.name), joint=model.joint_names[i]
            )
        ui = u[i] - (Si * pA[i]).sum(axis=0)
        U[i], D[i], uu[i] = Ui, Di, ui
        if trace:
            P_keep[i], beta_keep[i] = IA[i], pA[i]
        par = model.parent[i]
        if par >= 0:
            Ia = IA[i] - Ui[:, None] * (Ui[None, :] / Di)
            IA[par] += Ia
            pA[par] += pA[i] + np.einsum("xyb,yb->xb", Ia, c[i]) + Ui * (ui / Di)
    qdd = np.empty((n, B))
    A = np.empty((n, 6, B))
    a0 = np.zeros((6, B))
    a0[:3] = -model.gravity[:, None]
    for i in range(n):
        par = model.parent[i]
        a = (a0 if par < 0 else A[par]) + c[i]
        qdd[i] = (uu[i] - (U[i] * a).sum(axis=0)) / D[i]
        A[i] = a + S[i] * qdd[i]
    if not trace:
        return qdd
    return _slides_form(kin, V, A, qdd, P_keep, beta_keep, D)


def _slides_form(kin, V, A, qdd, P0, beta0, D):
    """Refer P_i, β_i, α_i from the base origin to O_i (slides' form); public layout."""
    p = kin.p  # (n, 3, B)
    n, B = p.shape[0], p.shape[-1]
    X = np.zeros((n, 6, 6, B))  # force transform to O_i: [F; T − p × F]
    for k in range(6):
        X[:, k, k] = 1.0
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    # −p̂ in the lower-left block.
    X[:, 3, 1], X[:, 3, 2], X[:, 4, 2] = z, -y, x
    X[:, 4, 0], X[:, 5, 0], X[:, 5, 1] = -z, y, -x
    P = np.einsum("nxyb,nyzb,nwzb->nxwb", X, P0, X)
    w, wd = V[:, 3:], A[:, 3:]
    v_i = V[:, :3] + cross(w, p)
    corr = np.zeros((n, 6, B))  # classical minus spatial acceleration at O_i: [ω × v_i; 0]
    corr[:, :3] = cross(w, v_i)
    beta = np.einsum("nxyb,nyb->nxb", X, beta0) - np.einsum("nxyb,nyb->nxb", P, corr)
    alpha = np.concatenate((A[:, :3] + cross(wd, p) + corr[:, :3], wd), axis=1)
    return AbaTrace(
        qdd=batch_first(qdd),
        P=batch_first(P),
        beta=batch_first(beta),
        D=batch_first(D),
        alpha=batch_first(alpha),
    )


@batched(q="n", qd="n", tau="n", f_ext=6)
def aba(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    tau: np.ndarray,
    f_ext: np.ndarray | None = None,
) -> np.ndarray:
    """(…, n) θ̈ from τ by the articulated-body algorithm, O(n) (slides 62–65).

    Solves M θ̈ + C θ̇ + F θ̇ + G = τ − Jᵀ f_ext, f_ext as in :func:`app.dynamics.rnea`.
    Computed by the compiled kernel :func:`app.dynamics.kernels.aba_states` (the same sweeps as
    :func:`aba_bl`; :func:`aba_trace` stays numpy).
    """
    return aba_states(model, q, qd, tau, f_ext)


@batched(q="n", qd="n", tau="n", f_ext=6)
def aba_trace(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    tau: np.ndarray,
    f_ext: np.ndarray | None = None,
) -> AbaTrace:
    """θ̈ with every P_i, β_i, D_i and α_i of the sweeps (see :class:`AbaTrace`)."""
    return aba_bl(model, *map(batch_last_or_none, (q, qd, tau, f_ext)), trace=True)


def _cholesky_solve(M: np.ndarray, b: np.ndarray, model: RobotModel) -> np.ndarray:
    """x = M⁻¹ b for SPD M (B, n, n) by Cholesky, M = L Lᵀ, and two triangular substitutions."""
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        raise DynamicsError("M_not_definite", who=subject("robot", model.name)) from None
    n = b.shape[-1]
    y = np.empty_like(b)
    for i in range(n):  # L y = b
        y[:, i] = (b[:, i] - np.einsum("bj,bj->b", L[:, i, :i], y[:, :i])) / L[:, i, i]
    x = np.empty_like(b)
    for i in range(n - 1, -1, -1):  # Lᵀ x = y
        x[:, i] = (y[:, i] - np.einsum("bj,bj->b", L[:, i + 1 :, i], x[:, i + 1 :])) / L[:, i, i]
    return x


@batched(q="n", qd="n", tau="n", f_ext=6)
def forward_dynamics(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    tau: np.ndarray,
    f_ext: np.ndarray | None = None,
    method: str = "aba",
) -> np.ndarray:
    """(…, n) θ̈ = M⁻¹(τ − C θ̇ − F θ̇ − G − Jᵀ f_ext) (slide 34).

    Args:
        method: "aba" (articulated bodies, O(n)) or "mass_matrix" (M from the Lagrangian
            route, the bias C θ̇ + F θ̇ + G + Jᵀ f_ext by RNEA with θ̈ = 0, and a Cholesky solve;
            O(n³)).
    """
    if method == "aba":
        return aba_states(model, q, qd, tau, f_ext)  # what :func:`aba` computes
    if method != "mass_matrix":
        raise DynamicsError("fd_method", got=repr(method))
    q_bl, qd_bl = batch_last(q), batch_last(qd)
    M = mass_matrix_bl(model, q_bl)
    bias = rnea_bl(model, q_bl, qd_bl, np.zeros_like(q_bl), batch_last_or_none(f_ext))
    return _cholesky_solve(M, tau - batch_first(bias), model)
