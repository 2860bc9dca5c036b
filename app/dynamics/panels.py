"""Everything one lab update shows about a state, computed together and batched.

The lab's panels and plots need M(θ) with its eigenvalues, C(θ, θ̇) in both forms, G(θ),
N = Ṁ − 2C, the split of τ into Mθ̈, Cθ̇, G and Fθ̇, the energies and the powers of slide 29.
:func:`lab_values` computes them with the compiled kernels (:mod:`app.dynamics.kernels`: M, one
set of ∂M/∂θ_k for Ṁ and both forms of C, G, the ABA's θ̈, P), for one state or for a whole
class at once (a stacked model and states (P, n)).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .batch import batched
from .kernels import (
    aba_states,
    coriolis_forms_states,
    gravity_states,
    mass_matrix_states,
    panel_terms_states,
    potential_energy_states,
)
from .model import RobotModel


@dataclasses.dataclass(frozen=True)
class LabValues:
    """One state's dynamics, as the lab shows them (shapes for one state; a batch adds (B,)).

    Attributes:
        M: (n, n) kg·m². eig: (n,) eigenvalues of M, ascending. cond: condition number of M.
        C_slides, C_christoffel: (n, n) C(θ, θ̇) = M_D − ½M_Dᵀ and the Christoffel form.
        G: (n,) N·m. M_dot: (n, n) Ṁ.
        N_slides, N_christoffel: (n, n) Ṁ − 2C for each form.
        skew_slides, skew_christoffel: ‖N + Nᵀ‖ (Frobenius): 0 only for Christoffel.
        qdNqd_slides, qdNqd_christoffel: θ̇ᵀNθ̇ (0 for both). xNx_slides, xNx_christoffel: xᵀNx.
        qdd: (n,) θ̈ = FD(θ, θ̇, τ) by ABA. Mqdd, Cqd, F_qd: (n,) the parts of τ = Mθ̈ + Cθ̇ + Fθ̇ + G.
        K, P, E: energies, J. power: θ̇ᵀτ, W (the rate of E when friction is 0).
    """

    M: np.ndarray
    eig: np.ndarray
    cond: np.ndarray
    C_slides: np.ndarray
    C_christoffel: np.ndarray
    G: np.ndarray
    M_dot: np.ndarray
    N_slides: np.ndarray
    N_christoffel: np.ndarray
    skew_slides: np.ndarray
    skew_christoffel: np.ndarray
    qdNqd_slides: np.ndarray
    qdNqd_christoffel: np.ndarray
    xNx_slides: np.ndarray
    xNx_christoffel: np.ndarray
    qdd: np.ndarray
    Mqdd: np.ndarray
    Cqd: np.ndarray
    F_qd: np.ndarray
    K: np.ndarray
    P: np.ndarray
    E: np.ndarray
    power: np.ndarray


@batched(q="n", qd="n", tau="n", x="n")
def lab_values(model: RobotModel, q, qd, tau, x) -> LabValues:
    """All panel values at (θ, θ̇) with torque τ; ``x`` is the fixed vector of the xᵀNx plot."""
    M = mass_matrix_states(model, q)
    M_dot, C_s, C_c = coriolis_forms_states(model, q, qd)
    G = gravity_states(model, q)
    qdd = aba_states(model, q, qd, tau)
    eig = np.linalg.eigvalsh(M)
    terms = panel_terms_states(M, M_dot, C_s, C_c, qd, x, tau, qdd)
    P = potential_energy_states(model, q)
    return LabValues(
        M=M,
        eig=eig,
        cond=eig[:, -1] / eig[:, 0],
        C_slides=C_s,
        C_christoffel=C_c,
        G=G,
        M_dot=M_dot,
        qdd=qdd,
        F_qd=np.broadcast_to(model.friction, qd.shape) * qd,
        P=P,
        E=terms["K"] + P,
        **terms,
    )
