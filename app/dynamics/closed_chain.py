"""Closed kinematic chains (SYLLABUS §16, slides 69–73): holonomic loop closures φ(θ) = 0.

The whole mechanism is one open tree of n joints θ (for ``planar_3r_rail``: the arm's
joint1..joint3 and the carriage's prismatic joint, n = 4); the loop is closed by m holonomic
constraints φ(θ) = 0 with Jacobian A(θ) = ∂φ/∂θ (m × n), so that A θ̇ = 0 and
A θ̈ + Ȧ θ̇ = 0.

**The rail constraint.** ``robot.yaml``'s ``closed_chain`` section (exposed as
``RobotInfo.closed_chain``) reads, for ``planar_3r_rail``::

    kind: rail, arm_frame: tip, carriage_joint: carriage, constrained: [x, y, theta], free: x

and becomes a :class:`ClosedChainSpec`. The arm's frame ``arm_frame`` is held on the body that
``carriage_joint`` moves (the carriage), and the constraint is the pose of that frame relative
to the carriage's frame, in the carriage's axes (x_c, y_c the plane of motion, z_c its normal):

    φ = [x_c · (p_T − p_c),  y_c · (p_T − p_c),  angle of R_cᵀ R_T about z_c]   (m = 3)

which for the rail (carriage frame at (x_c, 0) with the axes of frame 0) is the slides'
x_T − x_c = 0, y_T = l₁s₁ + l₂s₁₂ + l₃s₁₂₃ = 0, θ_T = θ₁ + θ₂ + θ₃ = 0. Only the rows named in
``constrained`` are kept. The carriage frame must not rotate (a prismatic carriage on a fixed
rail): then A = Rᵀ(J_T − J_c) row-selected, and Ȧθ̇ = Rᵀ(J̇_Tθ̇ − J̇_cθ̇) row-selected.

**Sign convention.** The equations of motion with the constraint are

    M θ̈ + C θ̇ + F θ̇ + G = τ + Aᵀ λ,    A θ̈ = −Ȧ θ̇ − 2α φ̇ − β² φ,

solved as the slide 72–73 block system [[M, Aᵀ], [A, 0]] [θ̈; −λ] = [τ − Cθ̇ − Fθ̇ − G;
−Ȧθ̇ − 2αφ̇ − β²φ]. Aᵀλ is the generalised force of the loop closure, so λ = [f_x, f_y, τ_z]
is the wrench **the carriage exerts on the arm's tip** (force at the tip's origin and moment
about z_c, carriage axes): the arm's rows read M θ̈ + … = τ + J_Tᵀ λ and the carriage's row
m_c ẍ_c = τ_c − λ_x. The slides write M θ̈ + C θ̇ + G = τ − Jᵀ f_T and m_c ẍ_T = Aᵀ f_T with
f_T the wrench the arm exerts on the load, so **f_T = −λ** (Newton's third law).

**Drift correction.** Baumgarte stabilisation (α, β) makes φ obey φ̈ + 2α φ̇ + β² φ = 0
(critically damped for α = β), and :func:`simulate_closed_chain` can in addition project
(θ, θ̇) back onto the manifold after every step: Gauss–Newton θ ← θ − A⁺φ (minimum-norm
pseudo-inverse) until ‖φ‖ is at rounding level, then θ̇ ← θ̇ − M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹Aθ̇, the
M-orthogonal projection onto the null space of A (the velocity nearest in kinetic energy:
what an impulse along the constraint would give).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping

import numpy as np

from .errors import DynamicsError
from .kinematics import (
    body_velocities,
    ee_jacobian_bl,
    ee_point_bl,
    frame_pose,
    frame_T_bl,
    kinematics,
    velocity_product,
)
from .lagrange import kinetic_energy, mass_matrix, mass_matrix_bl, potential_energy
from .model import RobotModel
from .rnea import rnea, rnea_bl
from .spatial import cross

_ROWS = {"x": 0, "y": 1, "theta": 2}


@dataclasses.dataclass(frozen=True)
class ClosedChainSpec:
    """A loop closure: the arm's frame ``arm_frame`` held on the body of ``carriage_joint``.

    Attributes:
        arm_frame: the arm's frame that is held (``tip``).
        carriage_joint: the joint that moves the carriage (its own body, prismatic on a rail).
        constrained: which of the relative coordinates (x, y, theta) are held at 0, in that
            order (the rows of φ, A and λ).
        free: the coordinate the mechanism moves along (documentation; x for the rail).
        kind: ``rail``.
    """

    arm_frame: str = "tip"
    carriage_joint: str = "carriage"
    constrained: tuple[str, ...] = ("x", "y", "theta")
    free: str | None = "x"
    kind: str = "rail"

    @property
    def m(self) -> int:
        """Number of constraints."""
        return len(self.constrained)


def closed_chain_spec(source) -> ClosedChainSpec:
    """A :class:`ClosedChainSpec` from a spec, a ``RobotInfo`` or a ``closed_chain`` mapping."""
    if isinstance(source, ClosedChainSpec):
        return source
    data = getattr(source, "closed_chain", source)
    if data is None:
        raise DynamicsError("no_closed_chain")
    if not isinstance(data, Mapping):
        raise DynamicsError("closed_chain_mapping", got=repr(data))
    kind = data.get("kind", "rail")
    if kind != "rail":
        raise DynamicsError("closed_chain_kind", kind=repr(kind))
    constrained = tuple(data.get("constrained", ("x", "y", "theta")))
    bad = [c for c in constrained if c not in _ROWS]
    if bad or not constrained or len(set(constrained)) != len(constrained):
        raise DynamicsError("closed_chain_rows", got=list(constrained))
    return ClosedChainSpec(
        arm_frame=str(data.get("arm_frame", "tip")),
        carriage_joint=str(data.get("carriage_joint", "carriage")),
        constrained=constrained,
        free=data.get("free"),
        kind=kind,
    )


def _carriage_frame(model: RobotModel, spec: ClosedChainSpec) -> str:
    if spec.carriage_joint not in model.joint_names:
        raise DynamicsError("closed_chain_joint", robot=model.name, joint=spec.carriage_joint)
    return model.link_names[model.joint_names.index(spec.carriage_joint)]


def _rows(spec: ClosedChainSpec) -> list[int]:
    return [_ROWS[c] for c in spec.constrained]


def _check_q(model: RobotModel, x, name: str) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.shape != (model.n,):
        raise DynamicsError("closed_chain_shape", name=name, n=model.n, shape=x.shape)
    return x


def _planar_parts(model, spec, q, qd=None):
    """φ (3,), A (3, n) and, with qd, Ȧθ̇ (3,) for the full (x, y, theta) set, carriage axes."""
    phi, A, Adot_qd = _planar_parts_batch(model, spec, q[None], None if qd is None else qd[None])
    return phi[0], A[0], None if Adot_qd is None else Adot_qd[0]


def _planar_parts_batch(model, spec, Q, QD=None, kin=None):
    """φ (B, 3), A (B, 3, n) and, with QD, Ȧθ̇ (B, 3) at the states Q, QD (B, n).

    One kinematics pass for both frames (the same sums as :func:`ee_jacobian` and
    :func:`ee_jacobian_dot_qd`, which the tests use as the reference); ``model`` may be a
    stacked model (one copy per state).
    """
    car = _carriage_frame(model, spec)
    kin = kinematics(model, Q.T) if kin is None else kin
    (b_T, p_T), (b_c, p_c) = ee_point_bl(kin, spec.arm_frame), ee_point_bl(kin, car)
    T_T = frame_T_bl(kin, b_T, model.frames[spec.arm_frame][1])  # (4, 4, B)
    R = frame_T_bl(kin, b_c, model.frames[car][1])[:3, :3]  # (3, 3, B)
    R_rel = np.einsum("jib,jkb->ikb", R, T_T[:3, :3])  # R_cᵀ R_T
    d = np.einsum("jib,jb->ib", R, p_T - p_c)  # R_cᵀ (p_T − p_c)
    phi = np.stack([d[0], d[1], np.arctan2(R_rel[1, 0], R_rel[0, 0])], axis=1)
    J_T = ee_jacobian_bl(kin, spec.arm_frame)  # (6, n, B)
    J_c = ee_jacobian_bl(kin, car)
    if np.abs(J_c[3:]).max() > 1e-12:
        raise DynamicsError("carriage_rotates", body=car)
    dJ = J_T - J_c
    lin = np.einsum("jib,jnb->bin", R[:, :2], dJ[:3])  # (B, 2, n)
    ang = np.einsum("jb,jnb->bn", R[:, 2], dJ[3:])[:, None]  # (B, 1, n)
    A = np.concatenate((lin, ang), axis=1)
    if QD is None:
        return phi, A, None
    v, w, vJ, wJ = body_velocities(kin, QD.T)
    c_lin, c_ang = velocity_product(v, w, vJ, wJ)

    def accel(body, p_e):  # J̇θ̇ of a frame on ``body`` at p_e: the classical acceleration
        moves = model.ancestors[body][:, None, None]
        a = np.where(moves, c_lin, 0.0).sum(axis=0)
        wd = np.where(moves, c_ang, 0.0).sum(axis=0)
        v_e = v[body] + cross(w[body], p_e)
        return a + cross(wd, p_e) + cross(w[body], v_e), wd  # (3, B) each

    (lin_T, ang_T), (lin_c, ang_c) = accel(b_T, p_T), accel(b_c, p_c)
    # d/dt (R_cᵀ (p_T − p_c)) with R_c constant: R_cᵀ (J̇_Tθ̇ − J̇_cθ̇).
    Adot_qd = np.concatenate(
        (
            np.einsum("jib,jb->bi", R[:, :2], lin_T - lin_c),
            np.einsum("jb,jb->b", R[:, 2], ang_T - ang_c)[:, None],
        ),
        axis=1,
    )
    return phi, A, Adot_qd


def constraint(model: RobotModel, info_or_spec, q, qd=None):
    """The loop closure at θ: ``(phi, A, Adot_qd)``.

    Args:
        info_or_spec: a :class:`ClosedChainSpec`, a ``RobotInfo`` or its ``closed_chain`` dict.
        q: (n,) θ. qd: (n,) θ̇ (default 0, then Ȧθ̇ = 0).

    Returns:
        phi (m,) φ(θ), m and rad; A (m, n) ∂φ/∂θ; Adot_qd (m,) Ȧθ̇.
    """
    spec = closed_chain_spec(info_or_spec)
    q = _check_q(model, q, "q")
    qd = np.zeros(model.n) if qd is None else _check_q(model, qd, "qd")
    phi, A, Adot_qd = _planar_parts(model, spec, q, qd)
    rows = _rows(spec)
    return phi[rows], A[rows], Adot_qd[rows]


def _check_baumgarte(baumgarte) -> tuple[float, float]:
    try:
        alpha, beta = (float(v) for v in baumgarte)
    except (TypeError, ValueError):
        raise DynamicsError("baumgarte_pair", got=repr(baumgarte)) from None
    if not (np.isfinite(alpha) and np.isfinite(beta) and alpha >= 0 and beta >= 0):
        raise DynamicsError("baumgarte_gains", got=repr(baumgarte))
    return alpha, beta


def constrained_forward_dynamics(
    model: RobotModel, spec, q, qd, tau, *, baumgarte=(0.0, 0.0)
) -> tuple[np.ndarray, np.ndarray]:
    """θ̈ and λ of the closed chain at (θ, θ̇, τ), slides 72–73.

    Solves [[M, Aᵀ], [A, 0]] [θ̈; −λ] = [τ − Cθ̇ − Fθ̇ − G; −Ȧθ̇ − 2αφ̇ − β²φ] with φ̇ = Aθ̇.

    Returns:
        qdd (n,) θ̈; lam (m,) λ, the wrench the carriage exerts on the arm's frame in the
        constraint's coordinates (N, N, N·m for x, y, theta). The slides' f_T is −λ.
    """
    spec = closed_chain_spec(spec)
    q = _check_q(model, q, "q")
    qd = _check_q(model, qd, "qd")
    tau = _check_q(model, tau, "tau")
    qdd, lam, *_ = constrained_dynamics_batch(
        model, spec, q[None], qd[None], tau[None], _check_baumgarte(baumgarte)
    )
    return qdd[0], lam[0]


def project_state(
    model: RobotModel, spec, q, qd=None, *, tol: float = 1e-13, max_iter: int = 50
) -> tuple[np.ndarray, np.ndarray]:
    """(θ, θ̇) moved onto the constraint manifold: φ(θ) = 0 and A(θ) θ̇ = 0.

    θ by Gauss–Newton, θ ← θ − A⁺φ (minimum-norm step) until ‖φ‖∞ ≤ tol; θ̇ by the
    M-orthogonal projection θ̇ − M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹Aθ̇. Use it to make a consistent initial state
    from a guess. Raises DynamicsError if φ = 0 is not reached (e.g. out of reach).
    """
    spec = closed_chain_spec(spec)
    q = _check_q(model, q, "q")
    qd = np.zeros(model.n) if qd is None else _check_q(model, qd, "qd")
    Q, QD, failed = _project_batch(model, spec, q[None], qd[None], tol, max_iter)
    if failed[0]:
        phi, _, _ = _constraint_batch(model, spec, Q)
        raise DynamicsError("projection_failed", phi=float(np.abs(phi).max()), steps=max_iter)
    return Q[0], QD[0]


@dataclasses.dataclass(frozen=True)
class ClosedChainTrajectory:
    """A simulated closed-chain trajectory, sampled at every step (T = steps + 1 samples).

    Attributes:
        t: (T,) s. q, qd, tau: (T, n); tau[k] is the controller's torque at sample k
        (the one applied at the start of step k). lam: (T, m) λ at each sample (carriage on arm, see module doc).
        phi: (T, m) φ; phid: (T, m) φ̇ = Aθ̇. energy: (T,) K + P, J.
        work_tau, work_friction, work_constraint: (T,) ∫θ̇ᵀτ dt, ∫θ̇ᵀFθ̇ dt and ∫θ̇ᵀAᵀλ dt
        integrated with the state by RK4 (J), so E − E₀ = work_tau − work_friction +
        work_constraint up to integration and projection error.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    lam: np.ndarray
    phi: np.ndarray
    phid: np.ndarray
    energy: np.ndarray
    work_tau: np.ndarray
    work_friction: np.ndarray
    work_constraint: np.ndarray

    @property
    def lambda_(self) -> np.ndarray:
        """Alias of ``lam``."""
        return self.lam


def _rk4(deriv, q, qd, t, dt):
    """One RK4 step of (θ, θ̇) — (n,) or (B, n) — and of the rate ``deriv`` returns beside θ̈
    (the power integrals); also the first stage's extra outputs (τ, (λ, φ, φ̇)) at the start."""
    a1, p1, *first = deriv(q, qd, t)
    qa, va = q + 0.5 * dt * qd, qd + 0.5 * dt * a1
    a2, p2, *_ = deriv(qa, va, t + 0.5 * dt)
    qb, vb = q + 0.5 * dt * va, qd + 0.5 * dt * a2
    a3, p3, *_ = deriv(qb, vb, t + 0.5 * dt)
    qc, vc = q + dt * vb, qd + dt * a3
    a4, p4, *_ = deriv(qc, vc, t + dt)
    q_new = q + dt / 6.0 * (qd + 2 * va + 2 * vb + vc)
    qd_new = qd + dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
    dW = dt / 6.0 * (p1 + 2 * p2 + 2 * p3 + p4)
    return (q_new, qd_new, dW, *first)


def _deriv_fn(model, spec, gains, torque):
    F = np.asarray(model.friction, dtype=float)

    def deriv(q, qd, t):
        tau = torque(q, qd, t)
        qdd, lam, phi, _, phid = constrained_dynamics_batch(
            model, spec, q[None], qd[None], tau[None], gains
        )
        qdd, lam, phi, phid = qdd[0], lam[0], phi[0], phid[0]
        power = np.array([qd @ tau, qd @ (F * qd), phid @ lam])
        return qdd, power, tau, (lam, phi, phid)

    return deriv


def _constraint_batch(model, spec, Q, QD=None, kin=None):
    phi, A, Adot_qd = _planar_parts_batch(model, spec, Q, QD, kin)
    rows = _rows(spec)
    return phi[:, rows], A[:, rows], None if Adot_qd is None else Adot_qd[:, rows]


def constrained_dynamics_batch(model, spec, Q, QD, TAU, baumgarte):
    """The block system of slides 72–73 for B states at once (``model`` may be stacked).

    Solves [[M, Aᵀ], [A, 0]] [θ̈; −λ] = [τ − Cθ̇ − Fθ̇ − G; −Ȧθ̇ − 2αφ̇ − β²φ] per state, with
    one kinematics pass for φ, A, M and the bias. Q, QD, TAU (B, n); ``baumgarte`` (α, β).

    Returns:
        (θ̈ (B, n), λ (B, m), φ (B, m), A (B, m, n), φ̇ = Aθ̇ (B, m)); λ as in
        :func:`constrained_forward_dynamics`.
    """
    kin = kinematics(model, Q.T)  # one pass for φ, A, M and the bias
    phi, A, Adot_qd = _constraint_batch(model, spec, Q, QD, kin)
    M = mass_matrix_bl(model, Q.T, kin)
    h = rnea_bl(model, Q.T, QD.T, np.zeros_like(QD.T), kin=kin).T  # C θ̇ + F θ̇ + G
    alpha, beta = baumgarte
    phid = np.einsum("bmn,bn->bm", A, QD)
    rhs_c = -Adot_qd - 2.0 * alpha * phid - beta**2 * phi
    B, m, n = A.shape
    K = np.zeros((B, n + m, n + m))
    K[:, :n, :n], K[:, :n, n:], K[:, n:, :n] = M, A.transpose(0, 2, 1), A
    sol = np.linalg.solve(K, np.concatenate((TAU - h, rhs_c), axis=1)[..., None])[..., 0]
    return sol[:, :n], -sol[:, n:], phi, A, phid


def _project_batch(model, spec, Q, QD, tol: float = 1e-13, max_iter: int = 50):
    """:func:`project_state` for B states at once; also (B,) bool: φ = 0 not reached."""
    Q, QD = Q.copy(), QD.copy()
    for k in range(max_iter + 1):
        kin = kinematics(model, Q.T)
        phi, A, _ = _constraint_batch(model, spec, Q, None, kin)
        todo = np.abs(phi).max(axis=1) > tol
        if not todo.any() or k == max_iter:
            break
        # The minimum-norm Gauss–Newton step A⁺φ = Aᵀ(AAᵀ)⁻¹φ (A has full row rank).
        At = A.transpose(0, 2, 1)
        step = np.einsum("bnm,bm->bn", At, np.linalg.solve(A @ At, phi[..., None])[..., 0])
        Q[todo] -= step[todo]
    failed = ~(np.abs(phi).max(axis=1) <= max(tol, 1e-9))
    M = mass_matrix_bl(model, Q.T, kin)
    At = A.transpose(0, 2, 1)
    MiAt = np.linalg.solve(M, At)
    Aqd = np.einsum("bmn,bn->bm", A, QD)
    QD = QD - np.einsum("bnm,bm->bn", MiAt, np.linalg.solve(A @ MiAt, Aqd[..., None])[..., 0])
    return Q, QD, failed


def closed_chain_steps_batch(
    model: RobotModel,
    spec,
    Q,
    QD,
    dt: float,
    steps: int,
    controller: Callable | None = None,
    *,
    t=0.0,
    baumgarte=(10.0, 10.0),
    project: bool = True,
    project_every: int = 1,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """B closed chains (copies of one robot: ``model`` may be stacked) advanced together by
    ``steps`` RK4 steps of ``dt`` s, with the correction of :func:`simulate_closed_chain`.

    Args:
        Q, QD: (B, n) states. controller: ``tau(Q, QD, t) -> (B, n)`` with t (B,) s; None: 0.
        t: (B,) or a number, each chain's clock at the start.
        project_every: with ``project``, project after every k-th step and after the last one
            (1: every step, as :func:`simulate_closed_chain`; the lab projects once per tick).

    Returns:
        (Q, QD, diverged): the end states and (B,) bool; a diverged chain (non-finite state,
        |θ̇| > 1e3 or a projection that does not reach φ = 0) is left at its state before the
        step that failed and not advanced further.
    """
    spec = closed_chain_spec(spec)
    gains = _check_baumgarte(baumgarte)
    Q = np.array(Q, dtype=float)
    QD = np.array(QD, dtype=float)
    B, n = Q.shape
    if n != model.n or QD.shape != Q.shape:
        raise DynamicsError("closed_chain_batch", n=model.n, Q=Q.shape, QD=QD.shape)
    T = np.broadcast_to(np.asarray(t, dtype=float), (B,)).copy()
    ctrl = controller or (lambda q, qd, t: np.zeros_like(q))
    bad = np.zeros(B, bool)

    def deriv(q, qd, tt):
        tau = np.broadcast_to(np.asarray(ctrl(q, qd, tt), dtype=float), (B, n))
        qdd, *_ = constrained_dynamics_batch(model, spec, q, qd, tau, gains)
        return qdd, 0.0  # no power integrals here

    every = max(int(project_every), 1)
    with np.errstate(all="ignore"):
        for k in range(int(steps)):
            Qn, QDn, _ = _rk4(deriv, Q, QD, T, dt)
            fine = np.isfinite(Qn).all(axis=1) & np.isfinite(QDn).all(axis=1)
            Qn[~fine], QDn[~fine] = Q[~fine], QD[~fine]
            if project and ((k + 1) % every == 0 or k + 1 == int(steps)):
                Qn, QDn, failed = _project_batch(model, spec, Qn, QDn)
                fine &= ~failed
            fine &= np.isfinite(QDn).all(axis=1) & (np.abs(QDn).max(axis=1) <= 1e3)
            bad |= ~fine
            keep = ~bad
            Q[keep], QD[keep], T[keep] = Qn[keep], QDn[keep], T[keep] + dt
            if bad.all():
                break
    return Q, QD, bad


def closed_chain_steps(
    model: RobotModel,
    spec,
    q,
    qd,
    dt: float,
    steps: int,
    controller: Callable | None = None,
    *,
    t: float = 0.0,
    baumgarte=(10.0, 10.0),
    project: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """(θ, θ̇) after ``steps`` RK4 steps of one closed chain (:func:`closed_chain_steps_batch`
    with B = 1; ``controller(q, qd, t) -> (n,)``). Raises DynamicsError if it diverges."""
    ctrl = None
    if controller is not None:

        def ctrl(Q, QD, T):
            return np.asarray(controller(Q[0], QD[0], float(T[0])), dtype=float)[None]

    Q, QD, bad = closed_chain_steps_batch(
        model,
        spec,
        _check_q(model, q, "q")[None],
        _check_q(model, qd, "qd")[None],
        dt,
        steps,
        ctrl,
        t=t,
        baumgarte=baumgarte,
        project=project,
    )
    if bad[0]:
        raise DynamicsError("closed_chain_diverged")
    return Q[0], QD[0]


def simulate_closed_chain(
    model: RobotModel,
    spec,
    q0,
    qd0,
    duration: float,
    dt: float,
    controller: Callable | None = None,
    *,
    baumgarte=(10.0, 10.0),
    project: bool = True,
) -> ClosedChainTrajectory:
    """Integrate the closed chain from (θ0, θ̇0) by RK4 for ``duration`` s in steps of ``dt``.

    Args:
        q0, qd0: (n,) initial state (see :func:`project_state` for a consistent one).
        controller: ``tau(q, qd, t) -> (n,)``, evaluated at every RK4 stage; None: τ = 0.
        baumgarte: (α, β) of the correction φ̈ + 2αφ̇ + β²φ = 0; (0, 0) switches it off.
        project: after every step, move (θ, θ̇) back onto φ = 0, Aθ̇ = 0 (:func:`project_state`).
    """
    spec = closed_chain_spec(spec)
    gains = _check_baumgarte(baumgarte)
    if not (np.isfinite(dt) and dt > 0):
        raise DynamicsError("time_step", got=repr(dt))
    steps = int(round(duration / dt))
    if steps < 1 or abs(steps * dt - duration) > 1e-9 * max(duration, dt):
        raise DynamicsError("duration_whole", duration=repr(duration), dt=repr(dt))
    n = model.n
    ctrl = controller or (lambda q, qd, t: np.zeros(n))

    def torque(q, qd, t):
        return np.broadcast_to(np.asarray(ctrl(q, qd, t), dtype=float), (n,)).copy()

    deriv = _deriv_fn(model, spec, gains, torque)

    q = _check_q(model, q0, "q0").copy()
    qd = _check_q(model, qd0, "qd0").copy()
    W = np.zeros(3)
    out = {k: [] for k in ("q", "qd", "tau", "lam", "phi", "phid", "W")}

    def record(q, qd, W, tau, lam_phi_phid):
        for k, v in zip(out, (q, qd, tau, *lam_phi_phid, W), strict=True):
            out[k].append(np.array(v))

    for k in range(steps):
        q0_k, qd0_k = q, qd
        q, qd, dW, tau0, cons0 = _rk4(deriv, q, qd, k * dt, dt)
        record(q0_k, qd0_k, W, tau0, cons0)
        W = W + dW
        if project:
            q, qd = project_state(model, spec, q, qd)
        if not (np.isfinite(q).all() and np.isfinite(qd).all()) or np.abs(qd).max() > 1e3:
            raise DynamicsError("diverged", t=float((k + 1) * dt))
    _, _, tau_end, cons_end = deriv(q, qd, steps * dt)
    record(q, qd, W, tau_end, cons_end)
    Q, QD = np.array(out["q"]), np.array(out["qd"])
    Wa = np.array(out["W"])
    energy = kinetic_energy(model, Q, QD) + potential_energy(model, Q)
    return ClosedChainTrajectory(
        t=np.arange(steps + 1) * dt,
        q=Q,
        qd=QD,
        tau=np.array(out["tau"]),
        lam=np.array(out["lam"]),
        phi=np.array(out["phi"]),
        phid=np.array(out["phid"]),
        energy=np.asarray(energy),
        work_tau=Wa[:, 0],
        work_friction=Wa[:, 1],
        work_constraint=Wa[:, 2],
    )


@dataclasses.dataclass(frozen=True)
class SlidesRailSolution:
    """The rail solved as slides 72–73 write it (see :func:`slides_rail_system`).

    Attributes:
        alpha_c: ẍ_c, the carriage's acceleration (m/s²).
        f_T: (m,) the wrench the arm exerts on the load (f_x, f_y N; τ_T N·m), the slides' sign.
        qdd_arm: (n − 1,) the arm's θ̈ = M⁻¹(τ − Cθ̇ − Fθ̇ − G − Jᵀ f_T).
        load: "separate" or "arm".
    """

    alpha_c: float
    f_T: np.ndarray
    qdd_arm: np.ndarray
    load: str


def slides_rail_system(model: RobotModel, spec, q, qd, tau, *, load: str = "separate"):
    """α_c and f_T from the block systems of slides 72–73, written with the arm's own M, J.

    The arm is the tree without the carriage joint (its rows and columns of M and of
    Cθ̇ + Fθ̇ + G); J (m × (n−1)) the Jacobian of the held coordinates of its frame, A the
    carriage's column (v_T = J θ̇ = A v_c, A = [1, 0, 0]ᵀ for the rail), J̇θ̇ from the same
    kinematics. Two cases, as on the slides:

    - ``load="separate"``: the carriage is its own body M_c = m_c (B_c v_c + G_c its friction
      and gravity, τ_c any force on its joint):
      [[M_c, −Aᵀ], [A, J M⁻¹ Jᵀ]] [α_c; f_T] = [τ_c − B_c v_c − G_c; J M⁻¹(τ − Cθ̇ − G) + J̇θ̇ − Ȧ v_c];
    - ``load="arm"``: the carriage's mass is carried by the arm's frame (a point mass moving
      with x_T: M' = M + m_c J_xᵀ J_x, C'θ̇ = Cθ̇ + m_c J_xᵀ (J̇θ̇)_x, τ' = τ + J_xᵀ(τ_c − B_c v_c − G_c)
      and its weight across the rail G' = G − m_c g_y J_yᵀ, g_y along the carriage's y axis),
      and [[0, Aᵀ], [A, J M'⁻¹ Jᵀ]] [α_c; f_T] = [0; J M'⁻¹(τ' − C'θ̇ − G') + J̇θ̇ − Ȧ v_c]:
      then Aᵀ f_T = 0.

    The motion is the same in both (the same masses move the same way); only f_T differs.
    Ȧ = 0 for a straight rail. This is an independent route to :func:`constrained_forward_dynamics`
    (there f_T = −λ and α_c is the carriage joint's θ̈).
    """
    if load not in ("separate", "arm"):
        raise DynamicsError("rail_load", got=repr(load))
    spec = closed_chain_spec(spec)
    q = _check_q(model, q, "q")
    qd = _check_q(model, qd, "qd")
    tau = _check_q(model, tau, "tau")
    c = (
        model.joint_names.index(spec.carriage_joint)
        if spec.carriage_joint in model.joint_names
        else None
    )
    if c is None:
        _carriage_frame(model, spec)  # raises with the message
    arm = np.array([j for j in range(model.n) if j != c])
    _, A_tree, Jdot_qd = constraint(model, spec, q, qd)
    M_full = mass_matrix(model, q)
    if np.abs(M_full[arm, c]).max() > 1e-12 * max(1.0, np.abs(M_full).max()):
        raise DynamicsError("carriage_branch")
    A = -A_tree[:, c]  # v_T = J θ̇ = A v_c: the tree's constraint is J θ̇ − A v_c = 0
    J = A_tree[:, arm]
    h_full = rnea(model, q, qd, np.zeros(model.n))  # C θ̇ + F θ̇ + G
    M, h = M_full[np.ix_(arm, arm)], h_full[arm]
    m_c = M_full[c, c]
    force_c = tau[c] - h_full[c]  # τ_c − B_c v_c − G_c
    tau_a = tau[arm]
    m = len(A)
    K = np.zeros((1 + m, 1 + m))
    rhs = np.zeros(1 + m)
    if load == "separate":
        MinvJt = np.linalg.solve(M, J.T)
        K[0, 0], K[0, 1:] = m_c, -A
        rhs[0] = force_c
        rhs[1:] = J @ np.linalg.solve(M, tau_a - h) + Jdot_qd
    else:
        x = spec.constrained.index("x") if "x" in spec.constrained else None
        if x is None:
            raise DynamicsError("rail_needs_x")
        Jx, ax = J[x], Jdot_qd[x]
        M = M + m_c * np.outer(Jx, Jx)
        h = h + m_c * Jx * ax
        tau_a = tau_a + Jx * force_c  # the carriage's friction and its weight along the rail
        if "y" in spec.constrained:  # its weight across the rail, now carried by the arm
            R_c = frame_pose(model, q, _carriage_frame(model, spec))[:3, :3]
            g_y = float(R_c[:, 1] @ model.gravity)  # gravity along the carriage's y axis
            h = h - m_c * g_y * J[spec.constrained.index("y")]
        MinvJt = np.linalg.solve(M, J.T)
        K[0, 1:] = A
        rhs[1:] = J @ np.linalg.solve(M, tau_a - h) + Jdot_qd
    K[1:, 0], K[1:, 1:] = A, J @ MinvJt
    sol = np.linalg.solve(K, rhs)
    f_T = sol[1:]
    qdd_arm = np.linalg.solve(M, tau_a - h - J.T @ f_T)
    return SlidesRailSolution(float(sol[0]), f_T, qdd_arm, load)
