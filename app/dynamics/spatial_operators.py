"""The stacked spatial operators of slides 57–60: the recursion written as big matrices.

Slide 57 stacks the n bodies' spatial vectors into 6n-vectors and writes both Newton–Euler
sweeps (slides 45–55, SYLLABUS §11) as matrix products:

    V = Φ H θ̇
    α = Φ E α_0 + Φ [H θ̈ + a]
    f = Φ* B f_ext + Φ* [M α + b],        τ = H* f

so that (slides 58–60, SYLLABUS §12)

    M(θ) = H*Φ*MΦH,   C(θ, θ̇)θ̇ = H*Φ*(MΦa + b),   G(θ) = H*Φ*MΦE α_0,   J(θ)ᵀ = H*Φ*B.

This module builds those matrices explicitly, for one state, for teaching and checking: they cost
O(n²) memory and O(n³) to multiply, where :func:`app.dynamics.rnea` applies the same operators
in O(n). Friction and f_ext are not part of M, C, G; rotor inertia is (it is folded into the
bodies' inertias, as in :func:`app.dynamics.mass_matrix`).

Conventions (the slides' own, SYLLABUS §11):

- Every vector is in **world axes**; spatial vectors are stacked **linear first**,
  V_i = [v_i; ω_i], α_i = [v̇_i; ω̇_i], f_i = [F_i; T_i]. Block i of a 6n-vector is rows
  6i … 6i+5 (body i = joint i, in the model's numbering, parent[i] < i).
- The reference point of block i is the **origin O_i of frame i** (position p_i = p_0i):
  v_i is the velocity of O_i, T_i the moment about O_i. The base origin O_0 is the world origin.
- α_i is the *classical* acceleration [dv_i/dt; dω_i/dt] of the point O_i (what
  :func:`app.dynamics.rnea_trace` returns), not Featherstone's spatial acceleration.
- ``*`` is the adjoint; with real matrices in these coordinates it is the transpose, A* = Aᵀ.
- Φ (6n×6n) is block lower-triangular: Φ_{i,j} = [[𝓘, −p̂_{j,i}], [0, 𝓘]] with
  p_{j,i} = p_i − p_j, when body j is body i or one of its ancestors (𝓘₆ on the diagonal), and 0
  otherwise. It moves a twist from O_j to O_i: v_i = v_j + ω × p_{j,i}. Φ* = Φᵀ moves a wrench
  back up the tree: T_j = T_i + p_{j,i} × F_i. Φ = (𝓘 − Φ_tree)⁻¹ where Φ_tree has only the
  blocks Φ_{i,parent(i)} (slide 57's shift operator).
- H (6n×n) is block diagonal: H_i = [0; h_i] for a revolute joint, [h_i; 0] for a prismatic
  one, h_i the joint axis in world axes; then V_i = Σ_{j moves i} Φ_{i,j} H_j θ̇_j.
- M (6n×6n) is block diagonal: M_i = [[m_i𝓘, −m_i r̂_ci], [m_i r̂_ci, I_i]], the spatial inertia
  about O_i, r_ci = R_0i r_ci from O_i to C_i, I_i = I_c − m_i r̂_ci r̂_ci by the parallel-axis
  theorem (world axes).
- E (6n×6) injects the base: block i is Φ_{i,0} = [[𝓘, −p̂_i], [0, 𝓘]] when body i hangs from
  the base (parent[i] = −1) and 0 otherwise, so (ΦE)_i = Φ_{i,0} for every body.
  α_0 = [−g; 0], g the model's gravity vector (**the slides write [g; 0], which has the wrong
  sign**; see :mod:`app.dynamics.rnea`).
- B (6n×6) carries an end-effector wrench f_ext = [F; T] (applied by the end effector on the
  environment, at the end-effector frame's origin p_e, world axes) to the body k that carries
  the end effector: block k is Φ_{e,k}ᵀ = [[𝓘, 0], [p̂_{k,e}, 𝓘]], the others 0. Then
  BᵀΦH = J, the geometric Jacobian [v_e; ω_e] = J θ̇ of :func:`app.dynamics.ee_jacobian`.
- a (6n) holds the velocity-product accelerations of slide 47, with p = parent(i):
  a_i = [ω_p × (ω_p × p_{p,i}); ω_p × ω_i] for a revolute joint and
  a_i = [ω_p × (ω_p × p_{p,i}) + 2 θ̇_i ω_p × h_i; 0] for a prismatic one (the Coriolis term the
  slides leave out, SYLLABUS §11 **Note**); a_i = 0 for a body on the base.
- b (6n) holds the gyroscopic forces of slide 50, b_i = [m_i ω_i × (ω_i × r_ci); ω_i × I_i ω_i].
  In Featherstone's form this is b_i = V_i ×* M_i V_i − M_i [ω_i × v_i; 0], with
  V ×* = [[ω̂, 0], [v̂, ω̂]] the force cross product: the last term converts the spatial
  acceleration that V ×* MV goes with into the classical α used here.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .errors import DynamicsError, subject
from .inertia import skew
from .kinematics import kinematics
from .model import RobotModel


@dataclasses.dataclass(frozen=True, eq=False)
class SpatialOperators:
    """The stacked operators of slides 57–60 at one state (see the module docstring).

    Attributes:
        Phi: (6n, 6n) Φ, block lower-triangular, Φ_{i,j} from O_j to O_i.
        H: (6n, n) joint axes, [0; h_i] revolute, [h_i; 0] prismatic.
        M: (6n, 6n) block diagonal spatial inertias about O_i.
        E: (6n, 6) base injection: block i is Φ_{i,0} for the bodies on the base.
        B: (6n, 6) end-effector wrench → body forces, BᵀΦH = J.
        a: (6n,) velocity-product accelerations.
        b: (6n,) gyroscopic forces.
        alpha0: (6,) α_0 = [−g; 0].
        qd: (n,) the θ̇ the velocity terms were built with.
        p: (n, 3) origins p_i of the frames (world).
    """

    Phi: np.ndarray
    H: np.ndarray
    M: np.ndarray
    E: np.ndarray
    B: np.ndarray
    a: np.ndarray
    b: np.ndarray
    alpha0: np.ndarray
    qd: np.ndarray
    p: np.ndarray

    @property
    def V(self) -> np.ndarray:
        """(6n,) stacked twists V = Φ H θ̇."""
        return self.Phi @ (self.H @ self.qd)

    def mass_matrix(self) -> np.ndarray:
        """(n, n) M(θ) = H*Φ*MΦH."""
        PH = self.Phi @ self.H
        return PH.T @ self.M @ PH

    def coriolis_times_qd(self) -> np.ndarray:
        """(n,) C(θ, θ̇)θ̇ = H*Φ*(MΦa + b)."""
        return self.H.T @ (self.Phi.T @ (self.M @ (self.Phi @ self.a) + self.b))

    def gravity(self) -> np.ndarray:
        """(n,) G(θ) = H*Φ*MΦE α_0."""
        return self.H.T @ (self.Phi.T @ (self.M @ (self.Phi @ (self.E @ self.alpha0))))

    def jacobian_transpose(self) -> np.ndarray:
        """(n, 6) J(θ)ᵀ = H*Φ*B."""
        return self.H.T @ self.Phi.T @ self.B

    def accelerations(self, qdd: np.ndarray) -> np.ndarray:
        """(6n,) α = ΦEα_0 + Φ(Hθ̈ + a)."""
        return self.Phi @ (self.E @ self.alpha0 + self.H @ np.asarray(qdd, float) + self.a)

    def forces(self, qdd: np.ndarray, f_ext: np.ndarray | None = None) -> np.ndarray:
        """(6n,) f = Φ*B f_ext + Φ*(Mα + b), the joint wrenches f_i at O_i."""
        w = self.M @ self.accelerations(qdd) + self.b
        if f_ext is not None:
            w = w + self.B @ np.asarray(f_ext, float)
        return self.Phi.T @ w

    def torques(self, qdd: np.ndarray, f_ext: np.ndarray | None = None) -> np.ndarray:
        """(n,) τ = H* f = Mθ̈ + Cθ̇ + G + Jᵀ f_ext (no friction)."""
        return self.H.T @ self.forces(qdd, f_ext)


def _shift(p_from: np.ndarray, p_to: np.ndarray) -> np.ndarray:
    """(6, 6) Φ from point p_from to point p_to: [[𝓘, −(p_to − p_from)^], [0, 𝓘]]."""
    X = np.eye(6)
    X[:3, 3:] = -skew(p_to - p_from)
    return X


def _state(model: RobotModel, x, name: str) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.shape != (model.n,) or not np.isfinite(x).all():
        raise DynamicsError(
            "one_state", function="spatial_operators", name=name, n=model.n, shape=x.shape
        )
    return x


def spatial_operators(model: RobotModel, q, qd) -> SpatialOperators:
    """The stacked operators Φ, H, M, E, B, a, b of slides 57–60 at the state (θ, θ̇).

    Args:
        model: a serial chain or a tree (not a stacked model).
        q, qd: (n,) θ and θ̇.

    Raises:
        DynamicsError: a stacked model, or a state of the wrong shape.
    """
    if model.param_batch is not None:
        raise DynamicsError("stacked_model", function="spatial_operators")
    q, qd = _state(model, q, "q"), _state(model, qd, "qd")
    n = model.n
    kin = kinematics(model, q[:, None])
    R = kin.R[..., 0]  # (n, 3, 3)
    p = kin.p[..., 0]  # (n, 3)
    h = kin.h[..., 0]
    rev = model.revolute.astype(bool)
    A = model.ancestors

    Phi = np.zeros((6 * n, 6 * n))
    H = np.zeros((6 * n, n))
    Mb = np.zeros((6 * n, 6 * n))
    E = np.zeros((6 * n, 6))
    for i in range(n):
        blk = slice(6 * i, 6 * i + 6)
        for j in np.flatnonzero(A[i]):
            Phi[blk, 6 * j : 6 * j + 6] = _shift(p[j], p[i])
        H[6 * i + (3 if rev[i] else 0) : 6 * i + (6 if rev[i] else 3), i] = h[i]
        if model.parent[i] < 0:
            E[blk] = _shift(np.zeros(3), p[i])

    # Spatial inertias about O_i and the gyroscopic forces b_i.
    m = np.asarray(model.mass, float)
    r = np.einsum("nij,nj->ni", R, np.asarray(model.com, float))  # O_i → C_i, world
    I_c = np.einsum("nij,njk,nlk->nil", R, np.asarray(model.effective_inertia, float), R)
    V = np.zeros((n, 6))
    a = np.zeros((n, 6))
    b = np.zeros((n, 6))
    for i in range(n):
        rh = skew(r[i])
        I_O = I_c[i] - m[i] * rh @ rh
        blk = slice(6 * i, 6 * i + 6)
        Mb[blk, blk] = np.block([[m[i] * np.eye(3), -m[i] * rh], [m[i] * rh, I_O]])
        # Forward velocities and the velocity-product accelerations a_i.
        par = model.parent[i]
        Hi = H[blk, i]
        if par < 0:
            V[i] = Hi * qd[i]
        else:
            V[i] = _shift(p[par], p[i]) @ V[par] + Hi * qd[i]
            w_p, p_pi = V[par, 3:], p[i] - p[par]
            a[i, :3] = np.cross(w_p, np.cross(w_p, p_pi))
            if rev[i]:
                a[i, 3:] = np.cross(w_p, V[i, 3:])
            else:
                a[i, :3] += 2.0 * qd[i] * np.cross(w_p, h[i])
        w = V[i, 3:]
        b[i, :3] = m[i] * np.cross(w, np.cross(w, r[i]))
        b[i, 3:] = np.cross(w, I_O @ w)

    # End-effector wrench → the carrying body's force at its origin.
    body = model.ee_body
    if body < 0:
        raise DynamicsError("ee_on_base", who=subject("robot", model.name))
    p_e = (kin.T[body, :, :, 0] @ model.T_ee[:, 3])[:3]
    B = np.zeros((6 * n, 6))
    B[6 * body : 6 * body + 6] = _shift(p[body], p_e).T

    g = np.asarray(model.gravity, float)
    return SpatialOperators(
        Phi=Phi,
        H=H,
        M=Mb,
        E=E,
        B=B,
        a=a.reshape(-1),
        b=b.reshape(-1),
        alpha0=np.concatenate((-g, np.zeros(3))),
        qd=qd,
        p=p,
    )


def force_cross(V: np.ndarray) -> np.ndarray:
    """(6, 6) V ×* = [[ω̂, 0], [v̂, ω̂]] for V = [v; ω] (the force cross product, linear first)."""
    X = np.zeros((6, 6))
    X[:3, :3] = X[3:, 3:] = skew(V[3:])
    X[3:, :3] = skew(V[:3])
    return X
