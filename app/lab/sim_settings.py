"""What a student chose for the simulation, and the pure functions that turn it into an arm.

:class:`SimSettings` holds the choices of one tab's simulation folder; :func:`physics_model`,
:func:`controller_model` and :func:`arm_control` turn them into the simulated model, the
controller's model and the :class:`~app.dynamics.control.ControlLaw` parameters of the tab's
:class:`~app.classroom.Arm`. No viser here: :mod:`app.lab.simulation` builds the inputs.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from app.dynamics import RobotModel, gravity_vector, mass_matrix
from app.dynamics.control import controller_model, last_massive_link  # noqa: F401 (re-exported)

CONTROLLERS = ("none", "damping", "pd_gravity", "computed_torque", "manual")
SETPOINTS = ("start", "home")
INTEGRATORS = ("rk4", "semi_implicit_euler")
FD_METHODS = ("aba", "mass_matrix")
DT_RANGE = (1e-4, 0.05)
TIME_SCALE_RANGE = (0.05, 2.0)
MODEL_ERROR_RANGE = (-90.0, 200.0)
DRIFT_CORRECTIONS = ("both", "baumgarte", "projection", "none")
LOADS = ("separate", "arm")
BAUMGARTE = (10.0, 10.0)
"""α, β (s⁻¹) of the closed chains' Baumgarte correction φ̈ + 2αφ̇ + β²φ = 0 (critically damped)."""


@dataclasses.dataclass
class SimSettings:
    """What the student chose in the simulation folder (SI units; per-joint arrays (n,)).

    Attributes:
        controller: one of :data:`CONTROLLERS`. kd_damping: K_d of τ = −K_d θ̇.
        kp_pd, kd_pd, setpoint: PD + gravity compensation (setpoint "start" or "home").
        kp_ct, kd_ct, amplitude, frequency, per_joint, amplitudes, frequencies: computed torque
            tracking θ_d(t) = θ_start + A sin(2π f t) (one A, f for all joints or one per joint).
        model_error: % by which the controller's model has the last link's mass wrong.
        tau_manual: the manual torques. gravity, friction, rotor: physics toggles (off: zero).
        force_on, force: the end-effector force f_ext (3,) N, world axes.
        dt, method, fd_method, time_scale: the integration.
        drift_correction, load: a closed chain's constraint correction (:data:`DRIFT_CORRECTIONS`)
            and how its load is counted in f_T (:data:`LOADS`).
    """

    n: int
    controller: str = "none"
    kd_damping: float = 1.0
    kp_pd: float = 50.0
    kd_pd: float = 10.0
    setpoint: str = "start"
    kp_ct: float = 100.0
    kd_ct: float = 20.0
    amplitude: float = 0.3
    frequency: float = 0.5
    per_joint: bool = False
    amplitudes: np.ndarray | None = None
    frequencies: np.ndarray | None = None
    model_error: float = 0.0
    tau_manual: np.ndarray | None = None
    gravity: bool = True
    friction: bool = True
    rotor: bool = True
    force_on: bool = False
    force: tuple[float, float, float] = (0.0, 0.0, -10.0)
    dt: float = 0.005
    method: str = "rk4"
    fd_method: str = "aba"
    time_scale: float = 1.0
    drift_correction: str = "both"
    load: str = "separate"

    def __post_init__(self):
        for name, default in (("amplitudes", self.amplitude), ("frequencies", self.frequency)):
            if getattr(self, name) is None:
                setattr(self, name, np.full(self.n, float(default)))
        if self.tau_manual is None:
            self.tau_manual = np.zeros(self.n)

    def resized(self, n: int) -> SimSettings:
        """The same choices for a robot with n joints (per-joint values start again)."""
        return dataclasses.replace(self, n=n, amplitudes=None, frequencies=None, tau_manual=None)

    def check(self) -> None:
        """Raise ValueError (with the reason) for values a simulation cannot use."""
        numbers = {
            "K_d": self.kd_damping,
            "K_p": self.kp_pd,
            "K_d (PD)": self.kd_pd,
            "K_p (CT)": self.kp_ct,
            "K_d (CT)": self.kd_ct,
            "f": self.frequency,
        }
        for name, v in numbers.items():
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be a finite number ≥ 0, got {v!r}")
        arrays = {
            "A": [self.amplitude, *self.amplitudes],
            "f": self.frequencies,
            "τ": self.tau_manual,
            "f_ext": self.force,
        }
        for name, v in arrays.items():
            if not np.isfinite(np.asarray(v, dtype=float)).all():
                raise ValueError(f"{name} must be finite numbers, got {list(np.ravel(v))!r}")
        if np.any(np.asarray(self.frequencies) < 0):
            raise ValueError("f must be ≥ 0 Hz")
        lo, hi = DT_RANGE
        if not (np.isfinite(self.dt) and lo <= self.dt <= hi):
            raise ValueError(f"Δt must be between {lo} and {hi} s, got {self.dt!r}")
        lo, hi = TIME_SCALE_RANGE
        if not (np.isfinite(self.time_scale) and lo <= self.time_scale <= hi):
            raise ValueError(
                f"the time scale must be between {lo} and {hi}, got {self.time_scale!r}"
            )
        lo, hi = MODEL_ERROR_RANGE
        if not (np.isfinite(self.model_error) and lo <= self.model_error <= hi):
            raise ValueError(f"the model error must be between {lo} and {hi} %")
        if self.controller not in CONTROLLERS or self.setpoint not in SETPOINTS:
            raise ValueError(
                f"unknown controller {self.controller!r} or set point {self.setpoint!r}"
            )
        if self.method not in INTEGRATORS or self.fd_method not in FD_METHODS:
            raise ValueError(f"unknown integrator {self.method!r} or method {self.fd_method!r}")
        if self.drift_correction not in DRIFT_CORRECTIONS or self.load not in LOADS:
            raise ValueError(
                f"unknown drift correction {self.drift_correction!r} or load {self.load!r}"
            )

    @property
    def has_reference(self) -> bool:
        return self.controller in ("pd_gravity", "computed_torque")

    @property
    def f_ext(self) -> np.ndarray | None:
        """(6,) the end-effector wrench [F; 0] or None."""
        if not self.force_on:
            return None
        return np.concatenate([np.asarray(self.force, dtype=float), np.zeros(3)])


# ------------------------------------------------------------------------------ pure parts


def closed_chain_settings(spec, s: SimSettings):
    """The classroom's :class:`~app.stepping.ClosedChainSettings` for a closed chain (None: open)."""
    if spec is None:
        return None
    from app.stepping import ClosedChainSettings

    c = s.drift_correction
    return ClosedChainSettings(
        spec=spec,
        baumgarte=BAUMGARTE if c in ("both", "baumgarte") else (0.0, 0.0),
        project=c in ("both", "projection"),
        load=s.load,
    )


def same_settings(a: SimSettings, b: SimSettings) -> bool:
    """Field by field (the per-joint arrays compared by value)."""
    return all(
        np.array_equal(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a)
    )


def physics_model(model: RobotModel, s: SimSettings) -> RobotModel:
    """``model`` with the physics toggles applied: g = 0, F = 0, I_m = 0 when off (the same
    object when nothing is switched off)."""
    changes: dict[str, Any] = {}
    if not s.gravity and np.any(model.gravity):
        changes["gravity"] = np.zeros(3)
    if not s.friction and np.any(model.friction):
        changes["friction"] = np.zeros_like(model.friction)
    if not s.rotor and np.any(model.rotor_inertia):
        changes["rotor_inertia"] = np.zeros_like(model.rotor_inertia)
    return model.replace(**changes) if changes else model


def reference_offset(s: SimSettings, q_start: np.ndarray, q_home: np.ndarray) -> np.ndarray:
    return q_home if (s.controller == "pd_gravity" and s.setpoint == "home") else q_start


def arm_control(s: SimSettings, q_start: np.ndarray, q_home: np.ndarray) -> dict:
    """The :class:`~app.dynamics.control.ControlLaw` parameters of the chosen controller."""
    n = s.n
    z = np.zeros(n)
    control = dict(tau_ff=z, K_p=z, K_d=z, offset=z, amplitude=z, omega=z, phase=z)
    gravity_comp = computed_torque = 0.0
    if s.controller == "damping":
        control["K_d"] = np.full(n, s.kd_damping)
    elif s.controller == "pd_gravity":
        control.update(K_p=np.full(n, s.kp_pd), K_d=np.full(n, s.kd_pd))
        control["offset"] = reference_offset(s, q_start, q_home)
        gravity_comp = 1.0
    elif s.controller == "computed_torque":
        A = s.amplitudes if s.per_joint else np.full(n, s.amplitude)
        f = s.frequencies if s.per_joint else np.full(n, s.frequency)
        control.update(K_p=np.full(n, s.kp_ct), K_d=np.full(n, s.kd_ct), offset=q_start)
        control.update(amplitude=np.asarray(A, float), omega=2 * np.pi * np.asarray(f, float))
        computed_torque = 1.0
    elif s.controller == "manual":
        control["tau_ff"] = np.asarray(s.tau_manual, dtype=float)
    return {"control": control, "gravity_comp": gravity_comp, "computed_torque": computed_torque}


def reference(control: dict, t: float) -> np.ndarray:
    """θ_d(t) = offset + A sin(ω t + phase) of a :func:`arm_control` dict."""
    c = control["control"]
    return c["offset"] + c["amplitude"] * np.sin(c["omega"] * t + c["phase"])


def torque_range(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(n,) a manual-torque slider's range ±τ_max: 1.5 |G| at θ and at zero, 10 rad/s² of M_ii,
    at least 1, rounded up to 2 significant digits."""
    G = np.maximum(
        np.abs(gravity_vector(model, q)), np.abs(gravity_vector(model, np.zeros(model.n)))
    )
    M = np.diag(mass_matrix(model, q))
    tau = np.maximum(np.maximum(1.5 * G, 10.0 * M), 1.0)
    digits = 10.0 ** (np.floor(np.log10(tau)) - 1)
    return np.ceil(tau / digits) * digits


def slider_values(q: np.ndarray, lower: np.ndarray, upper: np.ndarray, wrap: np.ndarray):
    """θ as the sliders can show it: an unbounded revolute joint (``wrap``) outside its range
    wrapped into (−π, π], any other clamped to the slider's range; inside, θ itself."""
    q = np.asarray(q, dtype=float)
    outside = (q < lower) | (q > upper)
    wrapped = np.where(wrap & outside, np.pi - np.mod(np.pi - q, 2 * np.pi), q)
    return np.clip(wrapped, lower, upper)
