"""Linearity in the parameters: τ = Y(θ, θ̇, θ̈) P, and identification (SYLLABUS §7.3, §10).

Slide 31 (property 3): M θ̈ + C θ̇ + G is linear in the inertial parameters. Per link i the
**standard parameters** are ten numbers, in frame i (the body frame, origin O_i on joint i)::

    P_i = [m_i, m_i r_cx, m_i r_cy, m_i r_cz, Ixx, Iyy, Izz, Ixy, Ixz, Iyz]

with I = I_i^i the inertia about O_i, axes of frame i, by the parallel-axis theorem of slide 9,
I_i^i = I_i^c + m_i(‖r_ci‖²𝓘 − r_ci r_ciᵀ). Ixy, Ixz, Iyz are the **entries** I[0, 1], I[0, 2],
I[1, 2] of that tensor, I = ∫(‖r‖²𝓘 − r rᵀ) dm, so Ixy = −∫ x y dm (the sign convention of
:mod:`app.dynamics.inertia`). Stacked over the links, P.ravel() = [P_1, …, P_n] has 10n entries
and :func:`regressor` gives the (n, 10n) matrix Y with τ = Y P.ravel() for any robot of the
library: trees, revolute and prismatic joints, any gravity vector.

How Y is built (Atkeson, An & Hollerbach 1986; Khalil & Dombre, *Modeling, Identification and
Control of Robots*): the forward sweep of the recursive Newton–Euler algorithm (slides
45–55, :mod:`app.dynamics.rnea`) gives each body's velocity and acceleration; expressed in
frame i they give body i's wrench about O_i as A_i P_i, linear in P_i::

    F_i = m_i a_i + (ω̇̂_i + ω̂_i ω̂_i) m_i r_ci
    T_i = I_i^i ω̇_i + ω_i × I_i^i ω_i + m_i r_ci × a_i

(a_i the acceleration of O_i with the base's upward −g included, as α_0 = [−g; 0]). The backward
sweep is a sum of those wrenches, so τ_j = Σ_{i below j} H_jᵀ A_i P_i with H_j the screw of
joint j referred to O_i in frame i: column block i of row j of Y is H_j^{(i)ᵀ} A_i when joint j
moves body i, zero otherwise. No parameter enters Y: it depends only on the geometry and the state.

Motors and friction. The engine folds a motor's reflected rotor inertia into the link
(slide 32: I_i^i += I_mi N_i² h_i h_iᵀ, :attr:`RobotModel.effective_inertia`), so it is part of
the link's tensor entries: ``standard_parameters(model, rotor=True)`` includes it and
``rotor=False`` (the default) gives the link alone. Viscous friction F_i θ̇_i is one more
parameter per joint: ``regressor(..., friction=True)`` appends the n columns diag(θ̇) and
:func:`parameter_vector` the n coefficients F_i, so that for every robot::

    regressor(model, q, qd, qdd, friction=True) @ parameter_vector(model, friction=True)
        == rnea(model, q, qd, qdd)

Identification (slide 31): from N measured states, T = 𝒴 P with 𝒴 the regressors stacked,
P̂ = (𝒴ᵀ𝒴)⁻¹𝒴ᵀT (:func:`identify`, solved by QR, not by forming 𝒴ᵀ𝒴). Not every standard
parameter can be identified: some never move τ (the mass of a body on a fixed axis) and some
only in fixed combinations (a link's mass at the next joint acts as a point mass on the link
before). :func:`base_parameters` finds those combinations numerically. The planar 2R arm of
slides 38–44 in its 5-parameter form Π = [π₁ … π₅] is :func:`planar_2r_pi` and
:func:`planar_2r_regressor`.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from .batch import as_numbers, as_state, batched
from .errors import DynamicsError, InertiaError, StateError, subject
from .inertia import check_inertia, parallel_axis, parallel_axis_to_com
from .kinematics import body_velocities, kinematics, velocity_product
from .model import PRISMATIC, REVOLUTE, RobotModel
from .random_robot import random_state
from .spatial import ancestor_sum, cross

# The ten standard parameters of a link, in the order of P_i.
PARAMETER_SYMBOLS = ("m", "mx", "my", "mz", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")
# Tensor entries (row, column) of Ixx, Iyy, Izz, Ixy, Ixz, Iyz.
_TENSOR_INDEX = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


# ------------------------------------------------------------------------- standard parameters
def _tensor_to_six(I: np.ndarray) -> np.ndarray:
    """(…, 3, 3) → (…, 6) [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (the tensor's entries)."""
    return np.stack([I[..., r, c] for r, c in _TENSOR_INDEX], axis=-1)


def _six_to_tensor(x: np.ndarray) -> np.ndarray:
    """(…, 6) [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] → (…, 3, 3) symmetric tensor."""
    I = np.empty((*x.shape[:-1], 3, 3))
    for k, (r, c) in enumerate(_TENSOR_INDEX):
        I[..., r, c] = I[..., c, r] = x[..., k]
    return I


def standard_parameters(model: RobotModel, *, rotor: bool = False) -> np.ndarray:
    """(n, 10), or (P, n, 10) for a stacked model: each link's standard parameters.

    Row i is P_i = [m, m r_cx, m r_cy, m r_cz, Ixx, Iyy, Izz, Ixy, Ixz, Iyz] in frame i
    (kg, kg·m, kg·m²): mass, first moment of mass about O_i, and the entries of the inertia
    about O_i, I_i^i = I_i^c + m_i(‖r_ci‖²𝓘 − r_ci r_ciᵀ) (slide 9, parallel axis; slide 21's
    M̄_i is built from exactly these ten numbers).

    Args:
        rotor: fold the motor's reflected inertia I_m N² h hᵀ into I_i^i (slide 32), as the
            engine does; then ``regressor(...) @ P.ravel()`` is τ including the motors.
    """
    I_c = model.effective_inertia if rotor else model.inertia
    m, r = model.mass, model.com
    I_O = parallel_axis(I_c, m, r)
    return np.concatenate((m[..., None], m[..., None] * r, _tensor_to_six(I_O)), axis=-1)


def parameter_vector(model: RobotModel, *, friction: bool = False) -> np.ndarray:
    """(10n,) or (11n,) P.ravel() with the motors folded in, and F_i when ``friction``.

    The vector that :func:`regressor` (with the same ``friction``) multiplies to give the
    engine's τ exactly: ``standard_parameters(model, rotor=True)`` flattened link by link, then
    the viscous friction coefficients F_1 … F_n (N·m·s/rad or N·s/m). (P, …) for a stacked model.
    """
    P = standard_parameters(model, rotor=True)
    P = P.reshape(*P.shape[:-2], -1)
    if not friction:
        return P
    F = np.broadcast_to(model.friction, (*P.shape[:-1], model.n))
    return np.concatenate((P, F), axis=-1)


def parameter_names(model: RobotModel, *, friction: bool = False) -> tuple[str, ...]:
    """Names of the entries of :func:`parameter_vector`: ``"Izz[link1]"``, …, ``"F[joint1]"``."""
    names = tuple(f"{s}[{link}]" for link in model.link_names for s in PARAMETER_SYMBOLS)
    if friction:
        names += tuple(f"F[{joint}]" for joint in model.joint_names)
    return names


def model_from_parameters(
    model: RobotModel,
    P: np.ndarray,
    *,
    rotor: bool = False,
    strict: bool = True,
    semidefinite_ok: bool = False,
) -> RobotModel:
    """A new model with the links' mass, centre of mass and I_c given by standard parameters.

    The inverse of :func:`standard_parameters`: m_i = P_i[0], r_ci = P_i[1:4] / m_i and
    I_i^c = I_i^i − m_i(‖r_ci‖²𝓘 − r_ci r_ciᵀ) (slide 9 backwards). Joints, frames, gravity,
    motors and friction are those of ``model``.

    Args:
        model: the robot whose geometry the parameters belong to (not stacked).
        P: (n, 10) standard parameters, or (K, n, 10) for K copies (a stacked model, as
            :meth:`RobotModel.stack` builds).
        rotor: P includes the motors' I_m N² h hᵀ (``standard_parameters(..., rotor=True)``);
            it is taken out again, so that the motors are not counted twice.
        strict: check every link with :func:`check_inertia` (mass > 0, I_c positive definite,
            triangle inequality). With ``strict=False`` only what :class:`RobotModel` itself
            refuses is refused (negative mass, an indefinite tensor), and a massless link is
            accepted when its first moment is zero (the Puma 560's base link, the free box's
            carriers; its centre of mass is kept from ``model``).
        semidefinite_ok: with ``strict``, accept a singular I_c (a thin rod).

    Raises:
        InertiaError: P of the wrong shape or not finite, or a link that no physical body can
            be (the message names the link and, for K copies, the copy).
    """
    if model.param_batch is not None:
        raise DynamicsError("give_one_robot", function="model_from_parameters")
    n = model.n
    P = as_numbers(P, "standard_parameters", InertiaError)
    if P.ndim not in (2, 3) or P.shape[-2:] != (n, 10):
        raise InertiaError("parameters_shape", who=subject("robot", model.name), n=n, shape=P.shape)
    if not np.isfinite(P).all():
        raise InertiaError("parameters_not_finite", who=subject("robot", model.name))
    m, h = P[..., 0], P[..., 1:4]
    I_O = _six_to_tensor(P[..., 4:])
    if rotor:
        I_O = I_O - (model.effective_inertia - model.inertia)
    massless = m == 0.0
    for i, link in enumerate(model.link_names):
        who = subject("link", link)
        if np.any(m[..., i] < 0):
            raise InertiaError("mass_negative", who=who, mass=float(m[..., i].min()))
        if strict:
            continue
        first = np.linalg.norm(h[..., i, :], axis=-1)
        if np.any(massless[..., i] & (first > 0.0)):
            raise InertiaError("massless_first_moment", who=who, first=float(first.max()))
    com = np.where(
        massless[..., None],
        np.broadcast_to(model.com, h.shape),
        h / np.where(massless, 1.0, m)[..., None],
    )
    I_c = parallel_axis_to_com(I_O, m, com)
    if strict:
        for i, link in enumerate(model.link_names):
            check_inertia(m[..., i], I_c[..., i, :, :], f"link '{link}'", semidefinite_ok)
    return model.replace(mass=m, com=com, inertia=I_c)


# ------------------------------------------------------------------------- the regressor
def _skew(x: np.ndarray) -> np.ndarray:
    """(…, 3, B) → (…, 3, 3, B) x̂ with x̂ y = x × y (batch last)."""
    o = np.zeros_like(x[..., 0, :])
    a, b, c = x[..., 0, :], x[..., 1, :], x[..., 2, :]
    return np.stack(
        [np.stack([o, -c, b], -2), np.stack([c, o, -a], -2), np.stack([-b, a, o], -2)], -3
    )


def _inertia_times(x: np.ndarray) -> np.ndarray:
    """(…, 3, B) → (…, 3, 6, B) L(x) with I x = L(x) [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]."""
    o = np.zeros_like(x[..., 0, :])
    a, b, c = x[..., 0, :], x[..., 1, :], x[..., 2, :]
    return np.stack(
        [
            np.stack([a, o, o, b, c, o], -2),
            np.stack([o, b, o, a, o, c], -2),
            np.stack([o, o, c, o, a, b], -2),
        ],
        -3,
    )


def _to_body(R: np.ndarray, x: np.ndarray) -> np.ndarray:
    """R_0iᵀ x: world axes → axes of frame i; R (n, 3, 3, B), x (n, …, 3, B) (batch last)."""
    if x.ndim == 3:
        return np.einsum("nrcb,nrb->ncb", R, x)
    return np.einsum("nrcb,njrb->njcb", R, x)


def _body_regressor(w: np.ndarray, a: np.ndarray, wd: np.ndarray) -> np.ndarray:
    """(n, 6, 10, B) A_i with body i's wrench [F_i; T_i] about O_i = A_i P_i (frame i axes).

    Args:
        w: (n, 3, B) angular velocity ω_i, frame i axes.
        a, wd: (n, 3, B) acceleration of the point O_i (gravity's −g included) and ω̇_i,
            frame i axes.

    Newton–Euler about the point O_i of slides 16–17: F = m a + (ω̇̂ + ω̂ω̂) m r_c and
    T = I^i ω̇ + ω × I^i ω + m r_c × a.
    """
    n, B = w.shape[0], w.shape[-1]
    A = np.zeros((n, 6, 10, B))
    w_hat = _skew(w)
    A[:, :3, 0] = a
    A[:, :3, 1:4] = _skew(wd) + np.einsum("nijb,njkb->nikb", w_hat, w_hat)
    A[:, 3:, 1:4] = -_skew(a)
    A[:, 3:, 4:] = _inertia_times(wd) + np.einsum("nijb,njkb->nikb", w_hat, _inertia_times(w))
    return A


def _regressor(model: RobotModel, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """(B, n, 10n) Y for batch-last q, qd, qdd (n, B); the rigid-body part only."""
    n = model.n
    kin = kinematics(model, q)
    tree = (model.parent, model.is_chain)
    # Forward sweep (rnea._sweeps), twists and spatial accelerations about the base origin O.
    v, w, vJ, wJ = body_velocities(kin, qd)
    c_lin, c_ang = velocity_product(v, w, vJ, wJ)
    qdd3 = qdd[:, None, :]
    a = ancestor_sum(*tree, kin.S_lin * qdd3 + c_lin) - model.gravity[:, None]
    wd = ancestor_sum(*tree, kin.S_ang * qdd3 + c_ang)
    # To O_i, frame i axes: shift the reference point, rotate; then the classical
    # acceleration of O_i from its spatial acceleration, a_Oi = a_spatial + ω × v_Oi.
    p, R = kin.p, kin.R
    w_i = _to_body(R, w)
    v_i = _to_body(R, v + cross(w, p))
    wd_i = _to_body(R, wd)
    a_i = _to_body(R, a + cross(wd, p)) + cross(w_i, v_i)
    A = _body_regressor(w_i, a_i, wd_i)
    # H_j referred to O_i in frame i: [R_0iᵀ(S_lin,j + S_ang,j × p_i); R_0iᵀ S_ang,j], (i, j, 6, B).
    S_lin = kin.S_lin[None] + cross(kin.S_ang[None], p[:, None])
    H = np.concatenate(
        (_to_body(R, S_lin), _to_body(R, np.broadcast_to(kin.S_ang, S_lin.shape))), 2
    )
    H *= model.ancestors[:, :, None, None]  # joint j moves body i
    Y = np.einsum("ijsb,iskb->bjik", H, A)
    return Y.reshape(Y.shape[0], n, 10 * n)


@batched(q="n", qd="n", qdd="n")
def regressor(
    model: RobotModel,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    friction: bool = False,
) -> np.ndarray:
    """(…, n, 10n) Y(θ, θ̇, θ̈) with M θ̈ + C θ̇ + G = Y · P.ravel() (slide 31, property 3).

    P = :func:`standard_parameters`; column 10 i + k multiplies parameter k of link i. Y
    depends only on the joints, the frames and gravity, never on the body parameters, so one Y
    serves every edited copy of a robot. Exact (the same sweeps as :func:`rnea`, to rounding).

    Args:
        q, qd, qdd: θ, θ̇, θ̈, shape (n,) or (N, n) (rad or m, /s, /s²).
        friction: append n columns diag(θ̇) for the viscous friction F θ̇ (slide 32); then
            Y has shape (…, n, 11n) and multiplies ``parameter_vector(model, friction=True)``.

    Returns:
        Y, (…, n, 10n) or (…, n, 11n); τ in N·m or N when multiplied by P in SI units.
    """
    Y = _regressor(model, q.T.copy(), qd.T.copy(), qdd.T.copy())
    if friction:
        Y = np.concatenate((Y, qd[:, :, None] * np.eye(model.n)), axis=2)
    return Y


# ------------------------------------------------------------------------- base parameters
@dataclasses.dataclass(frozen=True)
class BaseParameters:
    """The identifiable combinations of the standard parameters (Gautier 1990; Khalil & Dombre).

    Attributes:
        K: (r, p) matrix: base parameters P_b = K P (p = 10n, or 11n with friction).
        columns: (r,) indices of the standard parameters kept: Y_b = Y[..., columns], and then
            Y P = Y_b (K P) for every state.
        rank: r, the number of base parameters (the rank of the stacked regressor).
        names: (p,) names of the standard parameters (:func:`parameter_names`).
        expressions: (r,) each base parameter written out, e.g.
            ``"Izz[link1] + 1·m[link2]"`` (coefficients in m or m², from the geometry).
    """

    K: np.ndarray
    columns: np.ndarray
    rank: int
    names: tuple[str, ...]
    expressions: tuple[str, ...]

    def values(self, model: RobotModel) -> np.ndarray:
        """(r,) the base parameters of a model (of the same robot): K P."""
        return self.K @ parameter_vector(model, friction=self.K.shape[1] == 11 * model.n)

    def regressor(self, Y: np.ndarray) -> np.ndarray:
        """(…, n, r) Y_b: the base columns of a full regressor Y (…, n, p)."""
        return Y[..., self.columns]


def _combination(coefs: np.ndarray, names: tuple[str, ...], tol: float) -> str:
    terms = []
    for c, name in zip(coefs, names, strict=True):
        if abs(c) <= tol:
            continue
        if abs(c - 1.0) <= tol:
            text = name
        else:
            text = f"{abs(c):.6g}·{name}"
        terms.append(("− " if c < 0 else "+ ") + text)
    return " ".join(terms).removeprefix("+ ")


def base_parameters(
    model: RobotModel,
    *,
    samples: int = 100,
    seed: int = 0,
    friction: bool = False,
    tol: float = 1e-8,
) -> BaseParameters:
    """The base parameters of a robot: which combinations of P the dynamics can reveal.

    Method (Gautier 1990, "Numerical calculation of the base inertial parameters of robots"):
    stack Y over ``samples`` random states (θ uniform in [−π, π], θ̇ and θ̈ standard normal,
    fixed ``seed``) into W, scale every column to unit norm, and take W = Q R (no pivoting).
    |R_kk| is then the distance of column k from the span of the columns before it: column k
    is kept when |R_kk| > ``tol``, else it is a combination of earlier columns, W_k = W_b β_k
    (β by least squares, checked exact to ``tol``). A column that is zero everywhere belongs to
    a parameter that never moves τ (β = 0). Then Y P = Y_b (P_b + β P_d) = Y_b K P.

    Parameters are visited link by link from the base, so a later link's parameter is regrouped
    onto an earlier one, as in Khalil's rules (e.g. m_2 onto the Izz and m x of link 1 when
    link 2 hangs at l₁ x₁ on it). The result holds for this model's gravity vector (with g = 0
    the gravity-only combinations, such as m r_c of a link on a fixed vertical axis, vanish).

    Args:
        samples: number of random states (at least p / n, the default is ample).
        friction: include the n friction coefficients (their columns are always independent).
        tol: relative tolerance of the rank decision (columns have unit norm).

    Returns:
        :class:`BaseParameters`.
    """
    if model.param_batch is not None:
        model = model.unstack(0)  # Y does not depend on the body parameters
    n = model.n
    p = (11 if friction else 10) * n
    if samples * n < p:
        raise DynamicsError("base_samples", need=-(-p // n), samples=samples)
    q, qd, qdd = random_state(model, np.random.default_rng(seed), samples)
    W = regressor(model, q, qd, qdd, friction=friction).reshape(-1, p)
    norms = np.linalg.norm(W, axis=0)
    nonzero = norms > tol * norms.max()
    Wn = W / np.where(nonzero, norms, 1.0)
    R = np.linalg.qr(Wn[:, nonzero], mode="r")
    independent = np.zeros(p, dtype=bool)
    independent[np.flatnonzero(nonzero)[np.abs(np.diag(R)) > tol]] = True
    columns = np.flatnonzero(independent)
    dependent = np.flatnonzero(~independent)
    beta = np.linalg.lstsq(W[:, columns], W[:, dependent], rcond=None)[0]
    misfit = np.abs(W[:, columns] @ beta - W[:, dependent]).max(initial=0.0)
    if misfit > 1e3 * tol * np.abs(W).max():
        raise DynamicsError("base_rank", robot=model.name, misfit=float(misfit))
    K = np.zeros((len(columns), p))
    K[np.arange(len(columns)), columns] = 1.0
    K[:, dependent] = beta
    names = parameter_names(model, friction=friction)
    expressions = tuple(_combination(row, names, 1e-10) for row in K)
    K.setflags(write=False)
    columns.setflags(write=False)
    return BaseParameters(K, columns, len(columns), names, expressions)


# ------------------------------------------------------------------------- identification
class Identification(NamedTuple):
    """Result of :func:`identify` (unpacks as ``P_hat, standard_errors, residual_sigma``)."""

    P_hat: np.ndarray
    standard_errors: np.ndarray
    residual_sigma: float


def identify(Y_stack: np.ndarray, T_stack: np.ndarray) -> Identification:
    """Least squares P̂ = (𝒴ᵀ𝒴)⁻¹𝒴ᵀT from measured torques (slide 31), with its uncertainty.

    Solved by a QR factorisation of the column-scaled 𝒴 (𝒴 D⁻¹ = Q R, R D P̂ = Qᵀ T), never by
    forming 𝒴ᵀ𝒴, whose condition number is the square of 𝒴's. With N·n rows and p parameters:
    σ̂² = ‖T − 𝒴P̂‖² / (N·n − p) and SE(P̂_k) = √(σ̂² [(𝒴ᵀ𝒴)⁻¹]_kk), (𝒴ᵀ𝒴)⁻¹ = D⁻¹R⁻¹R⁻ᵀD⁻¹.
    These are the usual standard errors for independent measurement noise of equal variance.

    Args:
        Y_stack: (N, n, p) regressors at N states, or (N·n, p) already stacked.
        T_stack: (N, n) measured τ (N·m or N), or (N·n,).

    Returns:
        :class:`Identification` (P_hat (p,), standard_errors (p,), residual_sigma σ̂ in the
        units of T).

    Raises:
        DynamicsError: shapes that do not match, too few rows (N·n ≤ p), or a regressor whose
            columns are (numerically) dependent: identify the base parameters instead
            (:func:`base_parameters`, :meth:`BaseParameters.regressor`).
    """
    Y = as_numbers(Y_stack, "identify: Y_stack", DynamicsError)
    T = as_numbers(T_stack, "identify: T_stack", DynamicsError)
    if Y.ndim == 3:
        Y = Y.reshape(-1, Y.shape[-1])
    T = T.reshape(-1)
    if Y.ndim != 2 or Y.shape[0] != T.shape[0]:
        raise DynamicsError("identify_shapes", Y=np.shape(Y_stack), T=np.shape(T_stack))
    if not (np.isfinite(Y).all() and np.isfinite(T).all()):
        raise DynamicsError("identify_not_finite")
    rows, p = Y.shape
    if rows <= p:
        raise DynamicsError("identify_rows", rows=rows, p=p)
    D = np.linalg.norm(Y, axis=0)
    zero = D <= 1e-12 * D.max()
    if np.any(zero):
        raise DynamicsError("identify_zero_columns", columns=np.flatnonzero(zero).tolist())
    Q, R = np.linalg.qr(Y / D)
    d = np.abs(np.diag(R))
    if d.min() <= 1e-10 * d.max():
        raise DynamicsError("identify_dependent", column=int(np.argmin(d)))
    x = np.linalg.solve(R, Q.T @ T)
    P_hat = x / D
    residual = T - Y @ P_hat
    sigma2 = float(residual @ residual) / (rows - p)
    R_inv = np.linalg.solve(R, np.eye(p))
    var = sigma2 * np.einsum("ij,ij->i", R_inv, R_inv) / D**2
    return Identification(P_hat, np.sqrt(var), float(np.sqrt(sigma2)))


def excitation_trajectory(
    model: RobotModel,
    duration: float,
    dt: float,
    seed: int = 0,
    *,
    harmonics: int = 5,
    amplitude: float | np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A periodic excitation for identification: a finite Fourier series per joint.

    Swevers, Ganseman, Tükel, De Schutter & Van Brussel (1997), with ω_f = 2π / duration::

        θ_j(t) = θ0_j + s_j Σ_{k=1}^{H} (a_jk sin(k ω_f t) − b_jk cos(k ω_f t)) / (k ω_f)
        θ̇_j(t) = s_j Σ_k a_jk cos(k ω_f t) + b_jk sin(k ω_f t)
        θ̈_j(t) = s_j Σ_k k ω_f (b_jk cos(k ω_f t) − a_jk sin(k ω_f t))

    a, b standard normal (``seed``); the scale s_j makes max_t |θ_j − θ0_j| = amplitude_j on
    the samples, θ0_j is the middle of joint j's limits (0 without limits), and the amplitude
    stays within 90 % of half the range of finite limits. θ̇ and θ̈ are the analytic
    derivatives, not differences.

    Args:
        duration: length of the trajectory, s (one period).
        dt: sample interval, s; the samples are t = 0, dt, … < duration.
        seed: seed of the coefficients.
        harmonics: H, number of harmonics.
        amplitude: (n,) or one number, rad or m; default 1 rad for revolute joints, 0.2 m for
            prismatic.

    Returns:
        t (N,), q, qd, qdd (N, n).
    """
    duration, dt = float(duration), float(dt)
    if not (np.isfinite(duration) and np.isfinite(dt) and 0 < dt <= duration):
        raise StateError("excitation_times", dt=dt, duration=duration)
    if int(harmonics) != harmonics or harmonics < 1:
        raise StateError("excitation_harmonics", got=repr(harmonics))
    n = model.n
    if amplitude is None:
        amp = np.where([t == PRISMATIC for t in model.joint_type], 0.2, 1.0)
    else:
        amp = np.broadcast_to(as_numbers(amplitude, "amplitude"), (n,)).copy()
        if not (np.isfinite(amp).all() and np.all(amp > 0)):
            raise StateError("excitation_amplitude")
    lo, hi = model.q_lower, model.q_upper
    limited = np.isfinite(lo) & np.isfinite(hi)
    lo, hi = np.where(limited, lo, 0.0), np.where(limited, hi, 0.0)
    centre = 0.5 * (lo + hi)
    amp = np.where(limited, np.minimum(amp, 0.45 * (hi - lo)), amp)
    rng = np.random.default_rng(seed)
    a, b = rng.standard_normal((2, n, int(harmonics)))
    t = np.arange(max(1, int(np.ceil(duration / dt - 1e-9)))) * dt  # all t < duration
    wf = 2.0 * np.pi / duration
    kw = wf * np.arange(1, int(harmonics) + 1)  # (H,)
    s, c = np.sin(np.outer(t, kw)), np.cos(np.outer(t, kw))  # (N, H)
    q = (s @ (a / kw).T) - (c @ (b / kw).T)
    qd = c @ a.T + s @ b.T
    qdd = c @ (b * kw).T - s @ (a * kw).T
    scale = amp / np.maximum(np.abs(q).max(axis=0), 1e-300)
    return t, centre + scale * q, scale * qd, scale * qdd


# ------------------------------------------------------------------------- the slides' 2R arm
def planar_2r_pi(model: RobotModel) -> np.ndarray:
    """(5,) Π = [π₁ … π₅] of the planar 2R arm (slides 38–44, SYLLABUS §10), from the model.

    In the slides' frames (p_12 = l₁x₁, r_c1 = r₁x₁, r_c2 = −r₂y₂, g = −g x₀)::

        π₁ = I^c_1zz + m₁r₁² + I^c_2zz + m₂r₂² + m₂l₁²,  π₂ = m₂r₂l₁,  π₃ = I^c_2zz + m₂r₂²,
        π₄ = m₁r₁g + m₂l₁g,  π₅ = m₂r₂g

    (kg·m², kg·m², kg·m², N·m, N·m). **Note**: the slides print π₄ = m₂r₁g + m₂l₁g; it is
    m₁r₁g + m₂l₁g (the misprint only works when m₁ = m₂). A motor's reflected inertia I_m N²
    is folded into I^c_zz (slide 32); viscous friction is not in Π (Y Π = τ − F θ̇).

    Raises:
        DynamicsError: the model is not a 2R arm with that geometry (parallel revolute axes z,
            p_12 along x₁, r_c1 along x₁, r_c2 along y₂, gravity along x₀), naming what differs.
    """
    who = f"planar_2r_pi: robot '{model.name}'"
    if model.param_batch is not None:
        raise DynamicsError("give_one_robot", function=who)
    if model.n != 2 or model.joint_type != (REVOLUTE, REVOLUTE) or model.parent.tolist() != [-1, 0]:
        raise DynamicsError("planar_2r_joints", function=who)
    atol = 1e-12
    T12 = model.T_tree[1]
    checks = (
        (np.allclose(model.axis, [[0, 0, 1], [0, 0, 1]], atol=atol), "planar_2r_axes"),
        (np.allclose(T12[:3, :3], np.eye(3), atol=atol), "planar_2r_parallel"),
        (np.allclose(T12[1:3, 3], 0.0, atol=atol), "planar_2r_p12"),
        (np.allclose(model.com[0][1:], 0.0, atol=atol), "planar_2r_rc1"),
        (np.allclose(model.com[1][[0, 2]], 0.0, atol=atol), "planar_2r_rc2"),
    )
    for ok, code in checks:
        if not ok:
            raise DynamicsError(code, function=who)
    x0 = model.T_tree[0][:3, 0]  # frame 0 = frame 1 at θ₁ = 0
    g = -float(model.gravity @ x0)
    if not np.allclose(model.gravity, -g * x0, atol=atol):
        raise DynamicsError("planar_2r_gravity", function=who)
    m1, m2 = model.mass
    r1, r2 = model.com[0][0], -model.com[1][1]
    l1 = T12[0, 3]
    I1zz, I2zz = model.effective_inertia[:, 2, 2]
    return np.array(
        [
            I1zz + m1 * r1**2 + I2zz + m2 * r2**2 + m2 * l1**2,
            m2 * r2 * l1,
            I2zz + m2 * r2**2,
            m1 * r1 * g + m2 * l1 * g,
            m2 * r2 * g,
        ]
    )


def planar_2r_regressor(q, qd, qdd) -> np.ndarray:
    """(…, 2, 5) Y(θ, θ̇, θ̈) of the planar 2R arm with τ = Y Π (SYLLABUS §10, slide 44)::

        row 1 = [θ̈₁, sθ₂(2θ̈₁ + θ̈₂) + cθ₂(2θ̇₁θ̇₂ + θ̇₂²), θ̈₂, −sθ₁, c(θ₁+θ₂)]
        row 2 = [0,   sθ₂θ̈₁ − cθ₂θ̇₁²,                    θ̈₁ + θ̈₂, 0, c(θ₁+θ₂)]

    derived from M, C (slides' choice) and G of slides 40–43. g is not an argument: it is
    inside π₄ and π₅ (:func:`planar_2r_pi`), so the gravity columns are pure trigonometry.

    Args:
        q, qd, qdd: θ (rad), θ̇ (rad/s), θ̈ (rad/s²), shape (2,) or (N, 2).
    """
    (q, s_q), (qd, s_qd), (qdd, s_qdd) = (
        as_state(x, name, 2) for x, name in ((q, "q"), (qd, "qd"), (qdd, "qdd"))
    )
    sizes = {len(x) for x in (q, qd, qdd)} - {1}
    if len(sizes) > 1:
        raise StateError("batch_counts", counts=f"{len(q)}, {len(qd)}, {len(qdd)}")
    q, qd, qdd = np.broadcast_arrays(q, qd, qdd)
    s1, s2, c2 = np.sin(q[:, 0]), np.sin(q[:, 1]), np.cos(q[:, 1])
    c12 = np.cos(q[:, 0] + q[:, 1])
    d1, d2, dd1, dd2 = qd[:, 0], qd[:, 1], qdd[:, 0], qdd[:, 1]
    zero = np.zeros_like(s1)
    row1 = [dd1, s2 * (2 * dd1 + dd2) + c2 * (2 * d1 * d2 + d2**2), dd2, -s1, c12]
    row2 = [zero, s2 * dd1 - c2 * d1**2, dd1 + dd2, zero, c12]
    Y = np.stack([np.stack(row1, -1), np.stack(row2, -1)], -2)
    return Y[0] if s_q and s_qd and s_qdd else Y
