"""Time integration of M(θ) θ̈ + C(θ, θ̇) θ̇ + F θ̇ + G(θ) = τ − Jᵀ f_ext (slide 34).

Forward dynamics gives θ̈ = FD(θ, θ̇, τ) (articulated bodies or the mass matrix); an integrator
advances the state x = (θ, θ̇) by a step Δt:

- ``semi_implicit_euler``: θ̇⁺ = θ̇ + Δt θ̈, θ⁺ = θ + Δt θ̇⁺ (first order, symplectic: the energy
  error stays bounded instead of drifting);
- ``rk4``: the classical fourth-order Runge–Kutta method on ẋ = (θ̇, θ̈), the torque evaluated
  at each stage from the controller.

Everything is batched: ``q`` and ``qd`` of shape (B, n) step B arms in one call, and a model from
:meth:`RobotModel.stack` gives each of them its own body parameters — the lab steps all of a
class's copies of one robot together this way.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from .aba import forward_dynamics
from .batch import as_state
from .control import ControlLaw
from .errors import DynamicsError
from .kernels import MAX_POSITION, MAX_SPEED
from .lagrange import kinetic_energy, potential_energy
from .model import RobotModel

INTEGRATORS = ("semi_implicit_euler", "rk4")
FD_METHODS = ("aba", "mass_matrix")

_accel = forward_dynamics.core  # unchecked (B, n) version: states are checked once per step


def _check(method: str, fd_method: str, dt: float) -> None:
    if method not in INTEGRATORS:
        raise DynamicsError("integrator", known=list(INTEGRATORS), got=repr(method))
    if fd_method not in FD_METHODS:
        raise DynamicsError("fd_methods", known=list(FD_METHODS), got=repr(fd_method))
    if not (np.isfinite(dt) and dt > 0):
        raise DynamicsError("time_step", got=repr(dt))


def step(
    model: RobotModel,
    q,
    qd,
    dt: float,
    controller: Callable | None = None,
    *,
    t: float = 0.0,
    method: str = "rk4",
    fd_method: str = "aba",
    f_ext=None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Advance (θ, θ̇) by one step of ``dt`` seconds.

    Args:
        q, qd: (n,) or (B, n) state.
        controller: ``tau(q, qd, t) -> (B, n)`` (see :mod:`app.dynamics.control`); None: τ = 0.
        t: time at the start of the step, s (for trajectories).
        method: "rk4" or "semi_implicit_euler".
        fd_method: "aba" or "mass_matrix".
        f_ext: (6,) or (B, 6) end-effector wrench, held over the step.

    Returns:
        (q, qd, tau): the new state, and the torque applied at the start of the step.
    """
    _check(method, fd_method, dt)
    q2, single_q = as_state(q, "q", model.n)
    qd2, single_qd = as_state(qd, "qd", model.n)
    B = max(q2.shape[0], qd2.shape[0], model.param_batch or 1)
    q2, qd2 = np.broadcast_to(q2, (B, model.n)), np.broadcast_to(qd2, (B, model.n))
    fe = None if f_ext is None else np.broadcast_to(as_state(f_ext, "f_ext", 6)[0], (B, 6))
    ctrl = controller or (lambda q, qd, t: np.zeros_like(q))

    def torque(qs, qds, ts):
        tau = np.asarray(ctrl(qs, qds, ts), dtype=float)
        return np.broadcast_to(tau, qs.shape)

    tau0 = torque(q2, qd2, t)
    if method == "semi_implicit_euler":
        qdd = _accel(model, q2, qd2, tau0, fe, fd_method)
        qd_new = qd2 + dt * qdd
        q_new = q2 + dt * qd_new
    else:
        k1q, k1v = qd2, _accel(model, q2, qd2, tau0, fe, fd_method)
        q_a, v_a = q2 + 0.5 * dt * k1q, qd2 + 0.5 * dt * k1v
        k2q, k2v = v_a, _accel(model, q_a, v_a, torque(q_a, v_a, t + 0.5 * dt), fe, fd_method)
        q_b, v_b = q2 + 0.5 * dt * k2q, qd2 + 0.5 * dt * k2v
        k3q, k3v = v_b, _accel(model, q_b, v_b, torque(q_b, v_b, t + 0.5 * dt), fe, fd_method)
        q_c, v_c = q2 + dt * k3q, qd2 + dt * k3v
        k4q, k4v = v_c, _accel(model, q_c, v_c, torque(q_c, v_c, t + dt), fe, fd_method)
        q_new = q2 + dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qd_new = qd2 + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
    if single_q and single_qd and model.param_batch is None:
        return q_new[0], qd_new[0], np.array(tau0[0])
    return q_new, qd_new, np.array(tau0)


def diverged(
    q, qd, *, max_speed: float = MAX_SPEED, max_position: float = MAX_POSITION
) -> np.ndarray:
    """(B,) or () bool: a state that is not finite or has run away (|θ̇| or |θ| absurd).

    The lab pauses such a simulation with a message and returns to its last good state.
    """
    q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
    bad = ~(np.isfinite(q).all(axis=-1) & np.isfinite(qd).all(axis=-1))
    with np.errstate(invalid="ignore"):
        bad |= (np.abs(qd) > max_speed).any(axis=-1) | (np.abs(q) > max_position).any(axis=-1)
    return bad


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """A simulated trajectory, sampled at every step.

    Attributes:
        t: (T,) s. q, qd, tau: (T, …, n). K, P: (T, …) kinetic and potential energy, J.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    K: np.ndarray
    P: np.ndarray

    @property
    def E(self) -> np.ndarray:
        """K + P, J."""
        return self.K + self.P


def simulate(
    model: RobotModel,
    q0,
    qd0,
    duration: float,
    dt: float,
    controller: Callable | None = None,
    *,
    method: str = "rk4",
    fd_method: str = "aba",
    f_ext=None,
    progress: Callable[[float], None] | None = None,
) -> Trajectory:
    """Integrate from (θ0, θ̇0) for ``duration`` seconds with steps of ``dt``.

    The torque recorded at sample k is the one applied at the start of step k (the last
    sample repeats it). ``progress(fraction)`` is called about 20 times along the way.
    """
    _check(method, fd_method, dt)
    steps = int(round(duration / dt))
    if steps < 1:
        raise DynamicsError("duration_short", duration=repr(duration), dt=repr(dt))
    if abs(steps * dt - duration) > 1e-9 * max(duration, dt):
        raise DynamicsError(
            "duration_steps", duration=repr(duration), dt=repr(dt), nearest=repr(steps * dt)
        )
    every = max(1, steps // 20)
    if fd_method == "aba" and (controller is None or isinstance(controller, ControlLaw)):
        qs, qds, taus = _compiled_steps(
            model, q0, qd0, steps, dt, controller, method, f_ext, progress, every
        )
        return _trajectory(model, qs, qds, taus, steps, dt)
    q, qd = np.asarray(q0, dtype=float), np.asarray(qd0, dtype=float)
    qs, qds, taus = [q], [qd], []
    for k in range(steps):
        q, qd, tau = step(
            model, q, qd, dt, controller, t=k * dt, method=method, fd_method=fd_method, f_ext=f_ext
        )
        if np.any(diverged(q, qd)):
            raise DynamicsError("diverged", t=float((k + 1) * dt))
        qs.append(q)
        qds.append(qd)
        taus.append(tau)
        if progress is not None and (k + 1) % every == 0:
            progress((k + 1) / steps)
    return _trajectory(model, qs, qds, taus, steps, dt)


def _compiled_steps(model, q0, qd0, steps, dt, law, method, f_ext, progress, every):
    """:func:`simulate`'s loop for a :class:`ControlLaw` (or none) and the ABA: one compiled
    call (:meth:`ControlLaw.steps`, every step recorded) per ~1/20 of the run, between which
    ``progress`` is told; the states checked once, before the first step (the same numbers as
    :func:`step`, to rounding)."""
    n = model.n
    q, single_q = as_state(q0, "q", n)
    qd, single_qd = as_state(qd0, "qd", n)
    B = max(q.shape[0], qd.shape[0], model.param_batch or 1)
    q = np.array(np.broadcast_to(q, (B, n)))
    qd = np.array(np.broadcast_to(qd, (B, n)))
    fe = None if f_ext is None else np.broadcast_to(as_state(f_ext, "f_ext", 6)[0], (B, 6))
    law = ControlLaw.zeros(B, n) if law is None else law.broadcast(B)
    single = single_q and single_qd and model.param_batch is None
    parts = []
    for k in range(0, steps, every):  # in pieces, to report progress between them
        c = min(every, steps - k)
        record = np.empty((c + 1, B, 3, n))
        q, qd, _, bad = law.steps(model, q, qd, np.full(B, k * dt), dt, c, method, fe, record)
        if bad.any():
            raise DynamicsError("diverged", t=float((k + _first_bad(record, c)) * dt))
        parts.append(record[:c])
        if progress is not None:
            progress((k + c) / steps)
    parts.append(record[c:])
    rec = np.concatenate(parts)  # (steps + 1, B, 3, n); the last row's τ: not a step's
    if single:
        rec = rec[:, 0]
    return list(rec[..., 0, :]), list(rec[..., 1, :]), list(rec[:-1, ..., 2, :])


def _first_bad(record: np.ndarray, c: int) -> int:
    """How many steps of the piece led to its first diverged state."""
    for s in range(1, c + 1):
        if np.any(diverged(record[s, :, 0], record[s, :, 1])):
            return s
    return c


def _trajectory(model, qs, qds, taus, steps, dt) -> Trajectory:
    """The :class:`Trajectory` of the sampled states (the last torque repeated), with K, P."""
    taus.append(taus[-1])
    Q, QD = np.array(qs), np.array(qds)
    flat_q = Q.reshape(-1, model.n)
    flat_qd = QD.reshape(-1, model.n)
    if model.param_batch is None:
        K = kinetic_energy(model, flat_q, flat_qd).reshape(Q.shape[:-1])
        P = potential_energy(model, flat_q).reshape(Q.shape[:-1])
    else:
        K = np.array([kinetic_energy(model, a, b) for a, b in zip(Q, QD, strict=True)])
        P = np.array([potential_energy(model, a) for a in Q])
    return Trajectory(t=np.arange(steps + 1) * dt, q=Q, qd=QD, tau=np.array(taus), K=K, P=P)
