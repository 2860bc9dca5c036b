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

from .state import SimSettings

BAUMGARTE = (10.0, 10.0)
"""α, β (s⁻¹) of the closed chains' Baumgarte correction φ̈ + 2αφ̇ + β²φ = 0 (critically damped)."""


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
