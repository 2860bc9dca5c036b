"""Joint-torque controllers for the simulations (slides 29, 33, 61): pure functions of the state.

Each factory returns a controller ``tau(q, qd, t) -> (B, n)`` for states ``q, qd`` of shape
(B, n), so one controller drives a whole batch of students' arms at once.

    τ = 0                                   no control (free motion)
    τ = −K_d θ̇                              damping: energy can only decrease (slide 29)
    τ = K_p (θ_d − θ) − K_d θ̇ + G(θ)        PD + gravity compensation
    τ = M(θ)(θ̈_d + K_d ė + K_p e) + C θ̇ + F θ̇ + G    computed torque, e = θ_d − θ (slide 61)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from .kernels import gravity_states, rnea_states, steps_states
from .lagrange import gravity_vector
from .model import RobotModel
from .rnea import rnea

Controller = Callable[[np.ndarray, np.ndarray, float], np.ndarray]
# A trajectory: t -> (θ_d, θ̇_d, θ̈_d), each (n,) or (B, n).
Trajectory = Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]]


def zero() -> Controller:
    """τ = 0."""
    return lambda q, qd, t: np.zeros_like(q)


def constant(tau) -> Controller:
    """τ held at the given value (manual torque sliders)."""
    tau = np.asarray(tau, dtype=float)
    return lambda q, qd, t: np.broadcast_to(tau, q.shape).copy()


def damping(K_d) -> Controller:
    """τ = −K_d θ̇ (K_d a number or one per joint, N·m·s/rad)."""
    K_d = np.asarray(K_d, dtype=float)
    return lambda q, qd, t: -K_d * qd


def pd_gravity(model: RobotModel, K_p, K_d, q_ref) -> Controller:
    """τ = K_p (θ_ref − θ) − K_d θ̇ + G(θ), with G from ``model`` (the controller's model)."""
    K_p, K_d, q_ref = (np.asarray(x, dtype=float) for x in (K_p, K_d, q_ref))

    def tau(q, qd, t):
        return K_p * (q_ref - q) - K_d * qd + gravity_vector(model, q)

    return tau


def computed_torque(model: RobotModel, K_p, K_d, trajectory: Trajectory) -> Controller:
    """Feedback linearisation (slide 61, use 1): τ = RNEA(θ, θ̇, v), v = θ̈_d + K_d ė + K_p e.

    With ``model`` equal to the simulated robot, the closed loop is ë + K_d ė + K_p e = 0; a
    deliberately wrong ``model`` (e.g. a mass off by 20 %) shows what breaks.
    """
    K_p, K_d = np.asarray(K_p, dtype=float), np.asarray(K_d, dtype=float)

    def tau(q, qd, t):
        q_d, qd_d, qdd_d = (np.broadcast_to(np.asarray(x, float), q.shape) for x in trajectory(t))
        v = qdd_d + K_d * (qd_d - qd) + K_p * (q_d - q)
        return rnea(model, q, qd, v)

    return tau


@dataclasses.dataclass(frozen=True)
class ControlLaw:
    """One parametric control law for a batch of arms, each with its own parameters.

    For arm b, with e = θ_d(t) − θ, ė = θ̇_d(t) − θ̇ and the reference θ_d(t) = offset +
    amplitude · sin(ω t + phase) (per joint; amplitude 0 gives a set point):

        τ = τ_ff + K_p e + K_d ė + g_comp · G(θ)                       if computed_torque = 0
        τ = τ_ff + RNEA_ctrl(θ, θ̇, θ̈_d + K_d ė + K_p e)                 if computed_torque = 1

    so "none" is all zeros, damping is K_d > 0 with a zero reference velocity, PD + gravity
    compensation sets K_p, K_d and g_comp = 1, manual torque is τ_ff, and computed torque uses
    the controller's own (possibly wrong) model ``model`` (a stacked model: one per arm).

    Attributes (B = number of arms): tau_ff, K_p, K_d, offset, amplitude, omega, phase: (B, n);
    gravity_comp, computed_torque: (B,) 0 or 1; model: the controllers' model (None: not used).
    """

    tau_ff: np.ndarray
    K_p: np.ndarray
    K_d: np.ndarray
    offset: np.ndarray
    amplitude: np.ndarray
    omega: np.ndarray
    phase: np.ndarray
    gravity_comp: np.ndarray
    computed_torque: np.ndarray
    model: RobotModel | None = None

    @classmethod
    def zeros(cls, B: int, n: int) -> ControlLaw:
        z = np.zeros((B, n))
        return cls(z, z, z, z, z, z, z, np.zeros(B), np.zeros(B))

    def broadcast(self, B: int) -> ControlLaw:
        """The same law with its parameters as (B, n) and (B,) arrays of their own (so that
        :meth:`steps` hands them to the kernel without a copy at every call)."""
        n = self.tau_ff.shape[-1]
        per_joint = ("tau_ff", "K_p", "K_d", "offset", "amplitude", "omega", "phase")
        shapes = {name: (B, n) for name in per_joint} | {
            "gravity_comp": (B,),
            "computed_torque": (B,),
        }
        rows = {k: np.array(np.broadcast_to(getattr(self, k), s)) for k, s in shapes.items()}
        return dataclasses.replace(self, **rows)

    def reference(self, t: float):
        """(θ_d, θ̇_d, θ̈_d) at time t (a number, or one per arm: (B,)), each (B, n)."""
        t = np.asarray(t, dtype=float)
        arg = self.omega * (t[:, None] if t.ndim else t) + self.phase
        s, c = np.sin(arg), np.cos(arg)
        return (
            self.offset + self.amplitude * s,
            self.amplitude * self.omega * c,
            -self.amplitude * self.omega**2 * s,
        )

    def __call__(self, q: np.ndarray, qd: np.ndarray, t: float) -> np.ndarray:
        q_d, qd_d, qdd_d = self.reference(t)
        e, ed = q_d - q, qd_d - qd
        ct = self.computed_torque[:, None]
        pd_gain = self.K_p * e + self.K_d * ed
        tau = self.tau_ff + (1.0 - ct) * pd_gain
        # The model-based terms are computed for the whole batch (one batched call is cheaper
        # than picking arms out) and switched on per arm.
        g = self.gravity_comp[:, None] * (1.0 - ct)
        if g.any():
            tau = tau + g * gravity_states(self._checked_model(), q)
        if ct.any():
            v = qdd_d + pd_gain
            tau = tau + ct * rnea_states(self._checked_model(), q, qd, v)
        return tau

    def steps(
        self,
        model: RobotModel,
        q: np.ndarray,
        qd: np.ndarray,
        t: np.ndarray,
        dt: float,
        steps: int,
        method: str = "rk4",
        f_ext: np.ndarray | None = None,
        record: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``steps`` steps of ``dt`` of the B arms of ``model`` under this law, compiled in one
        call (:func:`app.dynamics.kernels.steps_states`; the same numbers as as many
        :func:`app.dynamics.simulate.step` calls with the ABA, to rounding): (q, qd, t,
        diverged), where an arm that diverged stopped at its first bad step; ``record``: see
        :func:`app.dynamics.kernels.steps_states`."""
        needs_model = bool(np.any(self.gravity_comp) or np.any(self.computed_torque))
        law = (self.tau_ff, self.K_p, self.K_d, self.offset, self.amplitude, self.omega, self.phase)
        return steps_states(
            model,
            q,
            qd,
            t,
            dt,
            steps,
            law,
            self.gravity_comp,
            self.computed_torque,
            self._checked_model() if needs_model else None,
            rk4=method == "rk4",
            f_ext=f_ext,
            record=record,
        )

    def _checked_model(self) -> RobotModel:
        if self.model is None:
            raise ValueError("ControlLaw: gravity compensation and computed torque need a model")
        return self.model


def last_massive_link(model: RobotModel) -> int:
    """The last body with a mass (the one the model-error slider changes)."""
    massive = np.flatnonzero(np.asarray(model.mass) > 0)
    return int(massive[-1]) if massive.size else model.n - 1


def controller_model(model: RobotModel, model_error: float) -> RobotModel:
    """The controller's model: the last link's mass off by ``model_error`` % (slide 61's
    "what if the model is wrong")."""
    if model_error == 0:
        return model
    i = last_massive_link(model)
    return model.replace_body(i, mass=float(model.mass[i]) * (1.0 + model_error / 100.0))
