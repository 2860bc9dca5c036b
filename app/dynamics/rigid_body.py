"""One free rigid body: Euler's equations, an orientation that stays on SO(3) (SYLLABUS §3).

The state of a body, at its centre of mass C (slides 15–17):

    R ∈ SO(3)   orientation, body → world: (x)_world = R (x)_body;
    ω           angular velocity in **body** axes, rad/s (in world axes it is R ω);
    p, v        position and velocity of C, world axes, m and m/s.

The equations, with I = (I^c)_body constant (slide 16, τ_c = d((I^c)_0 ω)/dt written in the
body's own axes, where (I^c)_0 = R I Rᵀ and ω̂ = Rᵀ Ṙ):

    Ṙ = R ω̂,      I ω̇ + ω × I ω = τ   (Euler's equations, τ in body axes, N·m),
    ṗ = v,        m v̇ = F             (F in world axes, N).

Without torque the kinetic energy K = ½ ωᵀ I ω, the angular momentum about C in world axes
π = R I ω, and its length ‖I ω‖ are constant (slide 17; SYLLABUS §3 asks the integrator to
show it). Internally every integrator works in the principal axes of the body,
I = Q diag(λ₀, λ₁, λ₂) Qᵀ with λ₀ ≤ λ₁ ≤ λ₂ (:func:`~app.dynamics.inertia.principal_axes`), where
the inertia is diagonal; inputs and results are in the body axes the caller chose.

Integrators (``method``). All of them move R by products of exact rotations (Rodrigues'
formula) and remove the rounding error with one Newton step of the polar decomposition per step,
so R stays orthonormal to rounding (measured 1.1e-15 after 60 000 steps):

* ``"splitting"`` (default): a Lie–Poisson splitting (McLachlan, "Explicit Lie–Poisson
  integration and the Euler equations", Phys. Rev. Lett. 71, 3043, 1993; Dullweber, Leimkuhler
  and McLachlan, "Symplectic splitting methods for rigid body molecular dynamics",
  J. Chem. Phys. 107, 5840, 1997; Fassò, "Comparison of splitting algorithms for the rigid
  body", J. Comput. Phys. 189, 527, 2003). With m = I ω the body angular momentum in principal
  axes, the kinetic energy splits as

      K = ‖m‖²/(2λ₁) + ½ m₀² (1/λ₀ − 1/λ₁) + ½ m₂² (1/λ₂ − 1/λ₁) = K_sph + K₀ + K₂,

  and each piece's flow is a rotation known in closed form: K_sph turns R about the fixed m
  (R ← R exp(h m̂/λ₁)); K_k turns R about principal axis k by h c_k m_k and m the other way
  (c_k = 1/λ_k − 1/λ₁). ‖m‖² is a Casimir, so K_sph commutes with the other two and only
  K₀ + K₂ is split (Strang: K₀(h/2) K₂(h) K₀(h/2)). A torque and a force enter as half kicks
  around the free flow, m += ½h τ, v += ½h F/m (kick–drift–kick, like Störmer–Verlet). The method
  is second order, time-reversible and symplectic: π and ‖m‖ are conserved to rounding at any
  step, the energy error stays bounded (no drift): ≈ 1e-8 relative at Δt = 1e-3 for moments
  1 : 2 : 3 and ‖ω‖ ≈ 1 rad/s, growing as (Δt ‖ω‖)² (``tests/test_rigid_body.py`` states what
  each method achieves). It is **exact** (to rounding, any Δt)
  for an axisymmetric body, for a spin about a principal axis, and for a constant torque about a
  principal axis from rest (θ = ½ (τ/I) t²).
* ``"splitting4"``: the same step composed as Yoshida's triple jump S(γ₁h) S(γ₂h) S(γ₁h),
  γ₁ = 1/(2 − 2^{1/3}), γ₂ = 1 − 2γ₁ (Yoshida, Phys. Lett. A 150, 262, 1990): fourth order,
  the same conservation properties, three times the work (energy error ≈ 1e-13 in the case
  above).
* ``"rkmk4"``: Runge–Kutta–Munthe-Kaas of order 4 (Munthe-Kaas, BIT 38, 92, 1998; Iserles et
  al., "Lie-group methods", Acta Numerica 9, 215, 2000): the classical RK4 tableau on ω, v, p and
  on the Lie-algebra coordinate u of R = R_k exp(û), with the exact dexp⁻¹ of so(3). Not
  symplectic, so K and π drift, slowly (≈ 1e-13 relative over 60 s in the case above, 2e-11
  at ‖ω‖ ≈ 6 rad/s); about twice the work of ``"splitting"``. It evaluates torque and force at
  its four stages, so it stays fourth order when they depend on ω or v (damping), which makes
  the splitting methods first order.

Torques and forces are ``None`` (zero), a constant array, or a callable ``f(t, state)`` of the
time t (s) and a :class:`BodyState` (body axes, as the caller sees it) returning ``(3,)`` or
``(B, 3)``. The splitting methods evaluate it at the two ends of the step, for the half kicks:
a kick is exact when the load depends only on R and p (a force at an offset point, springs),
which keeps the method symplectic; a time-varying load keeps the order; a load that depends on
ω or v makes it first order. ``rkmk4`` samples the load at its stages.

Everything is batched like the rest of the engine: ``R`` of shape (3, 3) or (B, 3, 3), ω of
shape (3,) or (B, 3), and a body built from (P, 3, 3) inertias (P bodies) broadcast to one
batch B; results lose the batch axis when nothing was batched.

Quaternions are (w, x, y, z), scalar first and w ≥ 0 where a sign is chosen (viser's ``wxyz``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .batch import as_numbers
from .errors import DynamicsError, InertiaError, StateError, subject
from .inertia import check_inertia, principal_axes, skew
from .kinematics import quaternions

__all__ = [
    "METHODS",
    "BodyState",
    "RigidBody",
    "Trajectory",
    "angular_momentum_world",
    "check_rotation",
    "euler_acceleration",
    "exp_so3",
    "log_so3",
    "quat_exp",
    "quat_from_rotation",
    "quat_multiply",
    "rotation_from_quat",
    "rotational_kinetic_energy",
    "simulate",
    "step",
]

METHODS = ("splitting", "splitting4", "rkmk4")

_EYE3 = np.eye(3)
_ORTHO_ATOL = 1e-9  # accepted max |R Rᵀ − 𝓘| and |det R − 1| of an input orientation
_YOSHIDA_1 = 1.0 / (2.0 - 2.0 ** (1.0 / 3.0))
_YOSHIDA = (_YOSHIDA_1, 1.0 - 2.0 * _YOSHIDA_1, _YOSHIDA_1)


# --------------------------------------------------------------------------------------------
# The body and its state
# --------------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, eq=False)
class RigidBody:
    """A rigid body: its mass and its inertia about the centre of mass, in body axes.

    Built once and never changed (the state is passed to :func:`step` and :func:`simulate`).

    Args:
        inertia: (3, 3) or (P, 3, 3) float, I^c in body axes, kg·m²; symmetric, positive
            definite, triangle inequalities (checked by :func:`~app.dynamics.inertia.check_inertia`).
        mass: () or (P,) float, kg (only F = m v̇ uses it).
        name: how error messages name the body.

    Attributes:
        moments: (…, 3) principal moments λ₀ ≤ λ₁ ≤ λ₂, kg·m².
        axes: (…, 3, 3) Q, column k the principal axis of λ_k in body axes (det Q = +1).
        param_batch: P for a batch of bodies, None for one.

    Raises:
        InertiaError: a mass or inertia no body can have.
    """

    inertia: NDArray[np.float64]
    mass: NDArray[np.float64] | float = 1.0
    name: str = "body"
    moments: NDArray[np.float64] = dataclasses.field(init=False, repr=False)
    axes: NDArray[np.float64] = dataclasses.field(init=False, repr=False)

    def __post_init__(self) -> None:
        I = as_numbers(self.inertia, "inertia_kgm2", InertiaError, self.name)
        m = as_numbers(self.mass, "mass_kg", InertiaError, self.name)
        if I.ndim not in (2, 3) or I.shape[-2:] != (3, 3):
            raise InertiaError("body_inertia_shape", who=self.name, shape=I.shape)
        if m.ndim > 1 or (m.ndim == 1 and (I.ndim != 3 or m.shape[0] != I.shape[0])):
            raise InertiaError(
                "mass_inertia_shapes", who=self.name, mass_shape=m.shape, shape=I.shape
            )
        check_inertia(m, I, self.name)
        I = 0.5 * (I + np.swapaxes(I, -1, -2))
        m = np.broadcast_to(m, I.shape[:-2]).astype(float)
        moments, axes = principal_axes(I)
        for field, value in (("inertia", I), ("mass", m), ("moments", moments), ("axes", axes)):
            value = np.array(value, dtype=float)
            value.flags.writeable = False
            object.__setattr__(self, field, value)

    @property
    def param_batch(self) -> int | None:
        return None if self.inertia.ndim == 2 else self.inertia.shape[0]


class BodyState(NamedTuple):
    """The state of a body (batched: a leading axis B on every field).

    Attributes:
        R: (…, 3, 3) orientation, body → world.
        w: (…, 3) angular velocity ω, body axes, rad/s.
        p: (…, 3) position of the centre of mass, world axes, m.
        v: (…, 3) velocity of the centre of mass, world axes, m/s.
    """

    R: NDArray[np.float64]
    w: NDArray[np.float64]
    p: NDArray[np.float64]
    v: NDArray[np.float64]


@dataclasses.dataclass(frozen=True, eq=False)
class Trajectory:
    """A simulated free-body trajectory, sampled every ``every`` steps (and at the end).

    Attributes:
        t: (T,) s.
        R: (T, …, 3, 3) orientation, body → world.
        w: (T, …, 3) angular velocity, body axes, rad/s.
        p, v: (T, …, 3) position and velocity of the centre of mass, world axes, m and m/s.
        energy: (T, …) kinetic energy ½ ωᵀ I ω + ½ m ‖v‖², J.
        rotational_energy: (T, …) ½ ωᵀ I ω, J.
        angular_momentum_world: (T, …, 3) π = R I ω about the centre of mass, world axes, N·m·s.
    """

    t: NDArray[np.float64]
    R: NDArray[np.float64]
    w: NDArray[np.float64]
    p: NDArray[np.float64]
    v: NDArray[np.float64]
    energy: NDArray[np.float64]
    rotational_energy: NDArray[np.float64]
    angular_momentum_world: NDArray[np.float64]

    @property
    def quat(self) -> NDArray[np.float64]:
        """(T, …, 4) the orientations as unit quaternions (w, x, y, z), w ≥ 0."""
        return quat_from_rotation(self.R)


# --------------------------------------------------------------------------------------------
# Rotations and quaternions
# --------------------------------------------------------------------------------------------


def exp_so3(phi: ArrayLike) -> NDArray[np.float64]:
    """Rotation by the angle ‖φ‖ about the axis φ/‖φ‖: Rodrigues' formula.

    exp(φ̂) = 𝓘 + (sin θ/θ) φ̂ + ((1 − cos θ)/θ²) φ̂²,  θ = ‖φ‖ (slide 53's R = exp(ĥ θ)),
    with the coefficients written as sinc functions so that θ → 0 needs no special case.

    Args:
        phi: (..., 3) float, rotation vector, rad.

    Returns:
        R: (..., 3, 3) float, in SO(3).
    """
    phi = np.asarray(phi, dtype=float)
    return _exp(phi.reshape(-1, 3)).reshape(*phi.shape, 3)


def log_so3(R: ArrayLike) -> NDArray[np.float64]:
    """Rotation vector φ with exp(φ̂) = R and ‖φ‖ ≤ π (the inverse of :func:`exp_so3`).

    Through the unit quaternion (w, v) of R: φ = 2 atan2(‖v‖, w) v/‖v‖, accurate for every angle
    (arccos of the trace loses half the digits near 0 and π).

    Args:
        R: (..., 3, 3) float, a rotation matrix.

    Returns:
        phi: (..., 3) float, rad.
    """
    q = quat_from_rotation(R)
    w, vec = q[..., 0], q[..., 1:]
    n = np.sqrt(np.sum(vec * vec, axis=-1))
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(n > 1e-12, 2.0 * np.arctan2(n, w) / n, 2.0 / w)
    return scale[..., None] * vec


def quat_from_rotation(R: ArrayLike) -> NDArray[np.float64]:
    """(..., 4) unit quaternion (w, x, y, z), w ≥ 0, of rotation matrices R (..., 3, 3).

    Shepperd's method (:func:`app.dynamics.kinematics.quaternions`).
    """
    return quaternions(np.asarray(R, dtype=float))


def rotation_from_quat(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix of a quaternion (w, x, y, z), normalised first.

    R = (w² − vᵀv) 𝓘 + 2 v vᵀ + 2 w v̂  (the Euler–Rodrigues parametrisation).

    Args:
        q: (..., 4) float, not zero.

    Returns:
        R: (..., 3, 3) float, in SO(3).

    Raises:
        StateError: q not (..., 4), not finite, or zero.
    """
    q = as_numbers(q, "quaternion", who=subject("state", "q"))
    if q.ndim < 1 or q.shape[-1] != 4:
        raise StateError("quaternion_shape", who=subject("state", "q"), shape=q.shape)
    n = np.sqrt(np.sum(q * q, axis=-1))
    if not np.all(np.isfinite(n)) or np.any(n == 0.0):
        raise StateError("quaternion_zero", who=subject("state", "q"))
    q = q / n[..., None]
    w, vec = q[..., 0, None, None], q[..., 1:]
    vv = np.sum(vec * vec, axis=-1)[..., None, None]
    outer = vec[..., :, None] * vec[..., None, :]
    return (w * w - vv) * _EYE3 + 2.0 * outer + 2.0 * w * skew(vec)


def quat_multiply(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """Hamilton product a ⊗ b of quaternions (w, x, y, z): R(a ⊗ b) = R(a) R(b).

    Args:
        a, b: (..., 4) float, broadcast.

    Returns:
        (..., 4) float.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    wa, va, wb, vb = a[..., :1], a[..., 1:], b[..., :1], b[..., 1:]
    w = wa * wb - np.sum(va * vb, axis=-1, keepdims=True)
    return np.concatenate([w, wa * vb + wb * va + np.cross(va, vb)], axis=-1)


def quat_exp(phi: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternion of the rotation vector φ: (cos(θ/2), sin(θ/2) φ/θ), θ = ‖φ‖.

    A body-axes quaternion update is q ← q ⊗ quat_exp(Δt ω) (the quaternion form of
    R ← R exp(Δt ω̂)).

    Args:
        phi: (..., 3) float, rad.

    Returns:
        (..., 4) float.
    """
    phi = np.asarray(phi, dtype=float)
    half = 0.5 * np.sqrt(np.sum(phi * phi, axis=-1, keepdims=True))
    return np.concatenate([np.cos(half), 0.5 * np.sinc(half / np.pi) * phi], axis=-1)


def check_rotation(R: ArrayLike, name: str = "R", atol: float = _ORTHO_ATOL) -> NDArray:
    """``R`` as a float array after checking it is a rotation matrix (or a batch of them).

    Args:
        R: (3, 3) or (B, 3, 3).
        name: how the message names the argument.
        atol: tolerance on max |R Rᵀ − 𝓘| and on |det R − 1|.

    Returns:
        R: the same shape, float.

    Raises:
        StateError: not numbers, wrong shape, NaN or inf, not orthonormal, or det R = −1
            (a reflection), with the batch index of the first bad matrix.
    """
    who = subject("state", name)
    R = as_numbers(R, "orientation", who=who)
    if R.ndim not in (2, 3) or R.shape[-2:] != (3, 3):
        raise StateError("orientation_shape", who=who, shape=R.shape)
    R3 = R.reshape(-1, 3, 3)
    finite = np.isfinite(R3).all(axis=(-2, -1))
    if not finite.all():
        i = int(np.argmin(finite))
        raise StateError("orientation_not_finite", who=who, batch=None if R.ndim == 2 else i)
    ortho = np.max(np.abs(R3 @ np.swapaxes(R3, -1, -2) - _EYE3), axis=(-2, -1))
    det = np.linalg.det(R3)
    bad = (ortho > atol) | (np.abs(det - 1.0) > atol)
    if bad.any():
        i = int(np.argmax(bad))
        raise StateError(
            "orientation_reflection" if det[i] < 0 else "orientation_not_rotation",
            who=who,
            batch=None if R.ndim == 2 else i,
            ortho=float(ortho[i]),
            det=float(det[i]),
        )
    return R


# --------------------------------------------------------------------------------------------
# Energy, momentum, Euler's equations
# --------------------------------------------------------------------------------------------


def rotational_kinetic_energy(I: ArrayLike, w: ArrayLike) -> NDArray[np.float64]:
    """K = ½ ωᵀ I ω (slide 8 at P = C, rotational part), ω and I in the same axes.

    (:func:`app.dynamics.kinetic_energy` is a robot's K; for the translational part too see
    :func:`~app.dynamics.inertia.kinetic_energy_about_com`.)

    Args:
        I: (..., 3, 3) float, kg·m².
        w: (..., 3) float, rad/s.

    Returns:
        K: (...) float, J.
    """
    I, w = np.asarray(I, dtype=float), np.asarray(w, dtype=float)
    return 0.5 * np.einsum("...i,...ij,...j->...", w, I, w)


def angular_momentum_world(R: ArrayLike, I: ArrayLike, w: ArrayLike) -> NDArray[np.float64]:
    """Angular momentum about the centre of mass in world axes: π = R I ω (slide 16).

    Constant without torque: (I^c)_0 ω_world = R I Rᵀ R ω.

    Args:
        R: (..., 3, 3) float, body → world.
        I: (..., 3, 3) float, about C in body axes, kg·m².
        w: (..., 3) float, body axes, rad/s.

    Returns:
        pi: (..., 3) float, N·m·s.
    """
    R, I, w = (np.asarray(x, dtype=float) for x in (R, I, w))
    return np.einsum("...ij,...jk,...k->...i", R, I, w)


def euler_acceleration(I: ArrayLike, w: ArrayLike, torque: ArrayLike | None = None) -> NDArray:
    """ω̇ from Euler's equations in body axes: I ω̇ = τ − ω × I ω (slide 16).

    Args:
        I: (..., 3, 3) float, about C in body axes, kg·m².
        w: (..., 3) float, body axes, rad/s.
        torque: (..., 3) float, about C in body axes, N·m; None is zero.

    Returns:
        w_dot: (..., 3) float, rad/s².
    """
    I, w = np.asarray(I, dtype=float), np.asarray(w, dtype=float)
    rhs = -np.cross(w, np.einsum("...ij,...j->...i", I, w))
    if torque is not None:
        rhs = rhs + np.asarray(torque, dtype=float)
    shape = np.broadcast_shapes(I.shape[:-2], rhs.shape[:-1])
    I, rhs = np.broadcast_to(I, (*shape, 3, 3)), np.broadcast_to(rhs, (*shape, 3))
    return np.linalg.solve(I, rhs[..., None])[..., 0]


# --------------------------------------------------------------------------------------------
# Input checks and the batch: everything inside is (B, ...) in principal axes
# --------------------------------------------------------------------------------------------


def _vector(value: Any, name: str, what: str) -> tuple[NDArray, bool]:
    """A (3,) or (B, 3) finite float array as (B, 3), and whether it was a single vector."""
    who = subject("state", name)
    arr = as_numbers(value, what, who=who)
    if arr.shape == (3,):
        arr, single = arr[None, :], True
    elif arr.ndim == 2 and arr.shape[1] == 3 and arr.shape[0] >= 1:
        single = False
    else:
        raise StateError("vector_shape", who=who, what=what, shape=arr.shape)
    if not np.isfinite(arr).all():
        raise StateError("vector_not_finite", who=who, what=what)
    return arr, single


def _check_step(dt: Any, method: str) -> float:
    if method not in METHODS:
        raise DynamicsError("body_method", known=list(METHODS), got=repr(method))
    if isinstance(dt, str | bytes | bool):
        raise DynamicsError("dt_number", got=repr(dt))
    try:
        h = float(dt)
    except (TypeError, ValueError):
        raise DynamicsError("dt_number", got=repr(dt)) from None
    if not (np.isfinite(h) and h > 0.0):
        raise DynamicsError("dt_positive", got=repr(dt))
    return h


@dataclasses.dataclass(frozen=True, eq=False)
class _Frame:
    """The body's principal data broadcast to the batch B, and the changes of axes."""

    lam: NDArray  # (B, 3) principal moments λ₀ ≤ λ₁ ≤ λ₂, kg·m²
    Q: NDArray  # (B, 3, 3) principal axes, columns, in body axes
    mass: NDArray  # (B, 1) kg
    single: bool  # no input was batched
    c0: NDArray = dataclasses.field(init=False)  # (B,) 1/λ₀ − 1/λ₁
    c2: NDArray = dataclasses.field(init=False)  # (B,) 1/λ₂ − 1/λ₁
    inv_lam1: NDArray = dataclasses.field(init=False)  # (B,) 1/λ₁

    def __post_init__(self) -> None:
        inv = 1.0 / self.lam
        object.__setattr__(self, "c0", inv[:, 0] - inv[:, 1])
        object.__setattr__(self, "c2", inv[:, 2] - inv[:, 1])
        object.__setattr__(self, "inv_lam1", inv[:, 1])

    def to_principal(self, R: NDArray, w: NDArray) -> tuple[NDArray, NDArray]:
        """R_p = R Q (principal axes → world), ω_p = Qᵀ ω."""
        return R @ self.Q, np.einsum("bji,bj->bi", self.Q, w)

    def to_body(self, R_p: NDArray, w_p: NDArray) -> tuple[NDArray, NDArray]:
        """R = R_p Qᵀ, ω = Q ω_p (any leading axes before B)."""
        return R_p @ np.swapaxes(self.Q, -1, -2), np.einsum("bij,...bj->...bi", self.Q, w_p)

    def out(self, x: NDArray) -> NDArray:
        return x[0] if self.single else x


def _prepare(body: RigidBody, R, w, p, v) -> tuple[_Frame, NDArray, NDArray, NDArray, NDArray]:
    """Check a state and broadcast it and the body to one batch B, in principal axes."""
    if not isinstance(body, RigidBody):
        raise DynamicsError("not_rigid_body", got=type(body).__name__)
    R = check_rotation(R, "R")
    single = R.ndim == 2
    R = R.reshape(-1, 3, 3)
    w, s = _vector(w, "w", "body_w")
    single &= s
    p, s = _vector(np.zeros(3) if p is None else p, "p", "body_p")
    single &= s
    v, s = _vector(np.zeros(3) if v is None else v, "v", "body_v")
    single &= s
    sizes = {x.shape[0] for x in (R, w, p, v)} - {1}
    if body.param_batch is not None:
        sizes.add(body.param_batch)
        single = False
    if len(sizes) > 1:
        raise StateError(
            "body_batch_sizes",
            R=R.shape[0],
            w=w.shape[0],
            p=p.shape[0],
            v=v.shape[0],
            body=body.param_batch or 1,
        )
    B = sizes.pop() if sizes else 1
    frame = _Frame(
        lam=np.broadcast_to(body.moments, (B, 3)),
        Q=np.broadcast_to(body.axes, (B, 3, 3)),
        mass=np.broadcast_to(body.mass, (B,))[:, None],
        single=single,
    )
    R, w = np.broadcast_to(R, (B, 3, 3)), np.broadcast_to(w, (B, 3))
    p, v = np.broadcast_to(p, (B, 3)).copy(), np.broadcast_to(v, (B, 3)).copy()
    R_p, w_p = frame.to_principal(R, w)
    return frame, R_p, w_p, p, v


@dataclasses.dataclass(frozen=True)
class _Load:
    """Torque (principal axes) and force (world axes) as functions of (t, R_p, ω_p, p, v).

    ``zero``: both absent (the free flow alone); ``dynamic``: one of them is a callable (so the
    integrators must build the state it is evaluated at).
    """

    fn: Callable[[float, NDArray, NDArray, NDArray, NDArray], tuple[NDArray, NDArray]]
    zero: bool
    dynamic: bool


def _source(value: Any, name: str, what: str, frame: _Frame, body_axes: bool):
    """None / array / callable(t, state) as a function (t, R_p, ω_p, p, v) -> (B, 3)."""
    B = frame.lam.shape[0]

    def checked(x: Any) -> NDArray:
        arr, _ = _vector(x, name, what)
        if arr.shape[0] not in (1, B):
            raise StateError(
                "load_batch", who=subject("state", name), what=what, got=arr.shape[0], B=B
            )
        arr = np.broadcast_to(arr, (B, 3))
        return np.einsum("bji,bj->bi", frame.Q, arr) if body_axes else arr

    if value is None:
        zero = np.zeros((B, 3))
        return lambda t, R_p, w_p, p, v: zero
    if callable(value):

        def call(t, R_p, w_p, p, v):
            R, w = frame.to_body(R_p, w_p)
            state = BodyState(frame.out(R), frame.out(w), frame.out(p), frame.out(v))
            return checked(value(t, state))

        return call
    const = checked(value)
    return lambda t, R_p, w_p, p, v: const


def _load(torque_body: Any, force_world: Any, frame: _Frame) -> _Load:
    tau = _source(torque_body, "torque_body", "body_torque", frame, True)
    force = _source(force_world, "force_world", "body_force", frame, False)
    return _Load(
        fn=lambda t, R_p, w_p, p, v: (tau(t, R_p, w_p, p, v), force(t, R_p, w_p, p, v)),
        zero=torque_body is None and force_world is None,
        dynamic=callable(torque_body) or callable(force_world),
    )


# --------------------------------------------------------------------------------------------
# The integrators, in principal axes: R_p (B, 3, 3), ω_p (B, 3), p, v (B, 3)
# --------------------------------------------------------------------------------------------

# skew(φ) = φ @ _GEN, reshaped: one matrix product instead of nine assignments.
_GEN = skew(_EYE3).reshape(3, 9)


def _hat(phi: NDArray) -> NDArray:
    return (phi @ _GEN).reshape(*phi.shape[:-1], 3, 3)


def _cross(a: NDArray, b: NDArray) -> NDArray:
    """a × b for (B, 3) arrays (np.cross costs ~15 µs a call on small arrays)."""
    if a.shape[0] <= 48:
        return np.einsum("ijk,bj,bk->bi", _LEVI_CIVITA, a, b)
    a0, a1, a2, b0, b1, b2 = a[:, 0], a[:, 1], a[:, 2], b[:, 0], b[:, 1], b[:, 2]
    return np.column_stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


_LEVI_CIVITA = _GEN.reshape(3, 3, 3).transpose(1, 0, 2)  # ε_ijk, ε_012 = 1 (skew(e_j)_ik = ε_ijk)


def _exp(phi: NDArray) -> NDArray:
    """Rodrigues' formula for (B, 3) rotation vectors (see :func:`exp_so3`), as few numpy calls
    as possible: the integrators call it up to four times a step."""
    th2 = (phi * phi).sum(-1)
    if th2.max(initial=0.0) < 1e-4:  # θ < 0.01: Taylor series, error < 1e-16
        a = 1.0 - th2 / 6.0 + th2 * th2 / 120.0
        b = 0.5 - th2 / 24.0 + th2 * th2 / 720.0
    else:
        a = np.sinc(np.sqrt(th2) / np.pi)  # sin θ / θ
        b = 0.5 * np.sinc(np.sqrt(th2) / (2.0 * np.pi)) ** 2  # (1 − cos θ)/θ² = 2 sin²(θ/2)/θ²
    K = (phi @ _GEN).reshape(-1, 3, 3)
    return _EYE3 + a[:, None, None] * K + b[:, None, None] * (K @ K)


def _axis_rotation(k: int, c: NDArray, s: NDArray) -> NDArray:
    """(B, 3, 3) rotation about principal axis k with cos c and sin s of the angle."""
    i, j = (k + 1) % 3, (k + 2) % 3
    out = np.zeros((c.shape[0], 3, 3))
    out[:, k, k] = 1.0
    out[:, i, i] = out[:, j, j] = c
    out[:, j, i] = s
    out[:, i, j] = -s
    return out


def _reorthonormalise(R: NDArray) -> NDArray:
    """One Newton step towards the polar factor, R ← R (3𝓘 − RᵀR)/2.

    It moves R by the size of its rounding error only (about 1e-16 a step), which would
    otherwise pile up linearly over 10⁵ products of rotations.
    """
    return R @ (1.5 * _EYE3 - 0.5 * (np.swapaxes(R, -1, -2) @ R))


def _free_flow(frame: _Frame, R_p: NDArray, m: NDArray, h: float) -> tuple[NDArray, NDArray]:
    """Torque-free motion over h: K_sph(h) ∘ K₀(h/2) ∘ K₂(h) ∘ K₀(h/2) (module docstring).

    The flow of K_k = ½ c_k m_k² turns R_p by the angle h c_k m_k about axis k and m by the
    opposite angle (m_k is constant along it); the flow of K_sph = ‖m‖²/(2λ₁) turns R_p about m,
    R_p ← R_p exp(h m̂/λ₁), leaving m as it is.
    """
    m0, m1, m2 = m[:, 0], m[:, 1], m[:, 2]
    a = 0.5 * h * frame.c0 * m0
    ca, sa = np.cos(a), np.sin(a)
    m1, m2 = ca * m1 + sa * m2, ca * m2 - sa * m1
    b = h * frame.c2 * m2
    cb, sb = np.cos(b), np.sin(b)
    m0, m1 = cb * m0 + sb * m1, cb * m1 - sb * m0
    a2 = 0.5 * h * frame.c0 * m0
    ca2, sa2 = np.cos(a2), np.sin(a2)
    m1, m2 = ca2 * m1 + sa2 * m2, ca2 * m2 - sa2 * m1
    m = np.column_stack([m0, m1, m2])
    turn = _axis_rotation(0, ca, sa) @ _axis_rotation(2, cb, sb) @ _axis_rotation(0, ca2, sa2)
    return R_p @ (turn @ _exp((h * frame.inv_lam1)[:, None] * m)), m


def _splitting(frame: _Frame, load: _Load, t, R_p, w_p, p, v, h):
    """Kick (h/2) – free flow and drift (h) – kick (h/2): second order, symplectic."""
    m = frame.lam * w_p
    if not load.zero:
        tau, F = load.fn(t, R_p, w_p, p, v)
        m = m + 0.5 * h * tau
        v = v + (0.5 * h / frame.mass) * F
    R_p, m = _free_flow(frame, R_p, m, h)
    if not load.zero:
        p = p + h * v
        tau, F = load.fn(t + h, R_p, m / frame.lam, p, v)
        m = m + 0.5 * h * tau
        v = v + (0.5 * h / frame.mass) * F
    else:
        p = p + h * v
    return R_p, m / frame.lam, p, v


def _splitting4(frame: _Frame, load: _Load, t, R_p, w_p, p, v, h):
    """Yoshida's triple jump of :func:`_splitting`: fourth order."""
    for gamma in _YOSHIDA:
        R_p, w_p, p, v = _splitting(frame, load, t, R_p, w_p, p, v, gamma * h)
        t = t + gamma * h
    return R_p, w_p, p, v


def _dexp_inv(u: NDArray, w: NDArray) -> NDArray:
    """u̇ for R = R_k exp(û) and Ṙ = R ω̂: u̇ = dexp⁻¹_{−u}(ω) = ω + ½ u × ω + β(θ) u × (u × ω),
    β = (1 − (θ/2) cot(θ/2))/θ², θ = ‖u‖ (the closed form of the Bernoulli series on so(3),
    Iserles et al. 2000, §2.3; −u because R_k exp(û) multiplies on the right)."""
    th2 = (u * u).sum(-1)
    series = 1.0 / 12.0 + th2 / 720.0 + th2 * th2 / 30240.0  # error < 1e-15 for θ < 0.05
    if th2.max(initial=0.0) < 2.5e-3:
        beta = series
    else:
        th = np.sqrt(np.where(th2 < 2.5e-3, 1.0, th2))
        beta = np.where(th2 < 2.5e-3, series, (1.0 - 0.5 * th / np.tan(0.5 * th)) / th**2)
    uw = _cross(u, w)
    return w + 0.5 * uw + beta[:, None] * _cross(u, uw)


def _rkmk4(frame: _Frame, load: _Load, t, R_p, w_p, p, v, h):
    """Runge–Kutta–Munthe-Kaas, classical RK4 tableau, R = R_k exp(û), u(0) = 0."""
    lam, inv_mass = frame.lam, 1.0 / frame.mass

    def rates(tt, u, w, pp, vv):
        if load.zero:
            tau, F = 0.0, 0.0
        else:
            R = R_p @ _exp(u) if load.dynamic and u is not None else R_p
            tau, F = load.fn(tt, R, w, pp, vv)
        w_dot = (tau - _cross(w, lam * w)) / lam
        u_dot = w if u is None else _dexp_inv(u, w)
        return u_dot, w_dot, vv, inv_mass * F

    x0 = (0.0, w_p, p, v)
    k1 = rates(t, None, w_p, p, v)
    k2 = rates(t + 0.5 * h, *(x + 0.5 * h * k for x, k in zip(x0, k1, strict=True)))
    k3 = rates(t + 0.5 * h, *(x + 0.5 * h * k for x, k in zip(x0, k2, strict=True)))
    k4 = rates(t + h, *(x + h * k for x, k in zip(x0, k3, strict=True)))
    u, w_new, p_new, v_new = (
        x + (h / 6.0) * (a + 2.0 * b + 2.0 * c + d)
        for x, a, b, c, d in zip(x0, k1, k2, k3, k4, strict=True)
    )
    return R_p @ _exp(u), w_new, p_new, v_new


_STEPPERS = {"splitting": _splitting, "splitting4": _splitting4, "rkmk4": _rkmk4}


def _advance(stepper, frame: _Frame, load: _Load, t, R_p, w_p, p, v, h):
    R_p, w_p, p, v = stepper(frame, load, t, R_p, w_p, p, v, h)
    return _reorthonormalise(R_p), w_p, p, v


# --------------------------------------------------------------------------------------------
# Public stepping and simulation
# --------------------------------------------------------------------------------------------


def step(
    body: RigidBody,
    R: ArrayLike,
    w: ArrayLike,
    dt: float,
    torque_body: ArrayLike | Callable | None = None,
    *,
    method: str = "splitting",
    p: ArrayLike | None = None,
    v: ArrayLike | None = None,
    force_world: ArrayLike | Callable | None = None,
    t: float = 0.0,
) -> BodyState:
    """Advance a free body by one step of ``dt`` seconds (SYLLABUS §3, slides 15–17).

    Args:
        body: the body (one, or a batch of P).
        R: (3, 3) or (B, 3, 3) orientation, body → world.
        w: (3,) or (B, 3) angular velocity, body axes, rad/s.
        dt: time step, s.
        torque_body: torque about C in body axes, N·m: None, (3,) / (B, 3), or
            ``f(t, state) -> (3,) / (B, 3)`` with ``state`` a :class:`BodyState`.
        method: ``"splitting"`` (default), ``"splitting4"`` or ``"rkmk4"`` (module docstring).
        p, v: (3,) or (B, 3) centre of mass position and velocity, world axes, m and m/s;
            None is zero.
        force_world: force on the body, world axes, N, like ``torque_body``.
        t: time at the start of the step, s (passed to the callables).

    Returns:
        The new :class:`BodyState` (R, w, p, v).

    Raises:
        StateError: an orientation that is not a rotation, vectors of the wrong shape or not
            finite, batch sizes that do not match.
        DynamicsError: an unknown method or a time step that is not a positive number.
    """
    h = _check_step(dt, method)
    frame, R_p, w_p, p, v = _prepare(body, R, w, p, v)
    load = _load(torque_body, force_world, frame)
    R_p, w_p, p, v = _advance(_STEPPERS[method], frame, load, float(t), R_p, w_p, p, v, h)
    R, w = frame.to_body(R_p, w_p)
    return BodyState(*(frame.out(x) for x in (R, w, p, v)))


def simulate(
    body: RigidBody,
    R0: ArrayLike,
    w0: ArrayLike,
    duration: float,
    dt: float,
    torque_body: ArrayLike | Callable | None = None,
    *,
    method: str = "splitting",
    p0: ArrayLike | None = None,
    v0: ArrayLike | None = None,
    force_world: ArrayLike | Callable | None = None,
    every: int = 1,
) -> Trajectory:
    """Integrate a free body from (R0, ω0, p0, v0) for ``duration`` seconds in steps of ``dt``.

    Args:
        body, R0, w0, torque_body, method, p0, v0, force_world: as for :func:`step`.
        duration: s, a whole number of steps.
        dt: time step, s.
        every: keep every ``every``-th sample (the last one always), to thin long runs.

    Returns:
        A :class:`Trajectory` with energy and world angular momentum at every kept sample.

    Raises:
        StateError, DynamicsError: as for :func:`step`; also a duration that is not a whole
            number of steps, ``every`` not a positive integer, or a state that became NaN / inf.
    """
    h = _check_step(dt, method)
    try:
        T = float(duration)
    except (TypeError, ValueError):
        raise DynamicsError("duration_number", got=repr(duration)) from None
    steps = int(round(T / h)) if np.isfinite(T) else 0
    if steps < 1:
        raise DynamicsError("duration_short", duration=repr(duration), dt=repr(dt))
    if abs(steps * h - T) > 1e-9 * max(T, h):
        raise DynamicsError(
            "duration_steps", duration=repr(duration), dt=repr(dt), nearest=repr(steps * h)
        )
    if isinstance(every, bool) or not isinstance(every, int | np.integer) or every < 1:
        raise DynamicsError("every_positive", got=repr(every))
    frame, R_p, w_p, p, v = _prepare(body, R0, w0, p0, v0)
    load = _load(torque_body, force_world, frame)
    stepper = _STEPPERS[method]
    kept = [k for k in range(0, steps + 1, every)]
    if kept[-1] != steps:
        kept.append(steps)
    Rs, ws, ps, vs = [R_p], [w_p], [p], [v]
    for k in range(1, steps + 1):
        R_p, w_p, p, v = _advance(stepper, frame, load, (k - 1) * h, R_p, w_p, p, v, h)
        if k % every == 0 or k == steps:
            if not (np.isfinite(R_p).all() and np.isfinite(w_p).all() and np.isfinite(v).all()):
                raise DynamicsError("diverged", t=float(k * h))
            Rs.append(R_p)
            ws.append(w_p)
            ps.append(p)
            vs.append(v)
    R_p, w_p, p, v = (np.stack(x) for x in (Rs, ws, ps, vs))  # (T, B, ...)
    m_p = frame.lam * w_p
    K_rot = 0.5 * np.sum(w_p * m_p, axis=-1)
    K = K_rot + 0.5 * frame.mass[:, 0] * np.sum(v * v, axis=-1)
    pi = np.einsum("tbij,tbj->tbi", R_p, m_p)
    R = R_p @ np.swapaxes(frame.Q, -1, -2)
    w = np.einsum("bij,tbj->tbi", frame.Q, w_p)
    fields = {
        "R": R,
        "w": w,
        "p": p,
        "v": v,
        "energy": K,
        "rotational_energy": K_rot,
        "angular_momentum_world": pi,
    }
    if frame.single:
        fields = {k: x[:, 0] for k, x in fields.items()}
    return Trajectory(t=np.array(kept, dtype=float) * h, **fields)
