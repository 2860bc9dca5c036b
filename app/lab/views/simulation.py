"""The Simulation and Physics folders: Play, Pause, One step, Reset, the integration, the
controller and its gains, the manual torques, the physics toggles, the end-effector force and a
closed chain's drift correction and load. Every input is read as a whole into the settings
(:func:`app.lab.actions.set_settings`); a refused value puts back the ones in use."""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from app.i18n import t
from app.lab import actions
from app.lab.panels import fmt
from app.lab.run import full_turn
from app.lab.sim_settings import last_massive_link
from app.lab.state import (
    CONTROLLERS,
    DRIFT_CORRECTIONS,
    DT_RANGE,
    FD_METHODS,
    INTEGRATORS,
    LOADS,
    MODEL_ERROR_RANGE,
    SETPOINTS,
    TIME_SCALE_RANGE,
)

from .context import LANG, PLAYING, RUN, SETTINGS, Context, Q

SLOW_REAL_TIME = 0.9
"""A running arm whose real-time factor is below this says so in its status (its fair share of
the engine cannot do the steps its Δt and time scale ask for: :class:`~app.classroom.Classroom`)."""

CHOICES = {
    "integrator": ("method", INTEGRATORS, "integrator_"),
    "fd_method": ("fd_method", FD_METHODS, "fd_"),
    "controller": ("controller", CONTROLLERS, "controller_"),
    "setpoint": ("setpoint", SETPOINTS, "setpoint_"),
    "drift_correction": ("drift_correction", DRIFT_CORRECTIONS, "drift_correction_"),
    "load": ("load", LOADS, "load_"),
}
"""A dropdown → (the settings' field, its codes, its labels' text-key prefix)."""

NUMBERS = {
    "kd_damping": "kd_damping",
    "kp_pd": "kp_pd",
    "kd_pd": "kd_pd",
    "kp_ct": "kp_ct",
    "kd_ct": "kd_ct",
    "amplitude": "amplitude",
    "frequency": "frequency",
    "model_error": "model_error",
    "dt": "dt",
    "time_scale": "time_scale",
}
FLAGS = ("per_joint", "gravity", "friction", "rotor", "force_on")


@dataclasses.dataclass
class SimHandles:
    """The handles of the Simulation and Physics folders (rebuilt with the panel)."""

    status: object = None
    play: object = None
    pause: object = None
    step: object = None
    reset: object = None
    time_scale: object = None
    integrator: object = None
    dt: object = None
    fd_method: object = None
    controller: object = None
    kd_damping: object = None
    kp_pd: object = None
    kd_pd: object = None
    setpoint: object = None
    kp_ct: object = None
    kd_ct: object = None
    amplitude: object = None
    frequency: object = None
    per_joint: object = None
    amplitudes: list = dataclasses.field(default_factory=list)
    frequencies: list = dataclasses.field(default_factory=list)
    model_error: object = None
    taus: list = dataclasses.field(default_factory=list)
    gravity: object = None
    friction: object = None
    rotor: object = None
    force_on: object = None
    force: object = None
    drift_correction: object = None
    load: object = None


def beyond_limits(state) -> list[str]:
    """ "θ3 = 3.52 rad" for each joint whose θ is outside the model's own (finite) limits:
    the slider cannot show it (it shows the limit), so the status says it."""
    model, q = state.model(), np.asarray(state.q, dtype=float)
    lower, upper = np.asarray(model.q_lower, float), np.asarray(model.q_upper, float)
    beyond = ((q < lower - 1e-12) | (q > upper + 1e-12)) & ~full_turn(model)
    out = []
    for i in np.flatnonzero(beyond):
        unit = "rad" if model.revolute[i] > 0 else "m"
        out.append(f"θ{i + 1} = {fmt(q[i])} {unit}")
    return out


class SimulationView:
    """The Simulation and Physics folders (see the module docstring)."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.h = SimHandles()
        self.filling = False

    # ---------------------------------------------------------------- status
    def status_text(self, state) -> str:
        run, lang = self.ctx.run, state.lang
        if run.running:
            line = t("sim_running", lang, t=f"{run.t:.3f}")
            if run.real_time < SLOW_REAL_TIME:
                comma = (lambda x: x.replace(".", ",")) if lang == "pt" else str
                line += "\n\n" + t(
                    "sim_slow",
                    lang,
                    factor=comma(f"{run.real_time:.2g}"),
                    dt=comma(f"{state.settings.dt:g}"),
                )
        elif run.start is None and run.trace is not None and not len(run.trace):
            line = t("sim_stopped", lang)
        else:
            line = t("sim_paused", lang, t=f"{run.t:.3f}")
        beyond = beyond_limits(state)
        if beyond:
            line += "\n\n" + t("beyond_limits", lang, joints=", ".join(beyond))
        if run.message:
            line += "\n\n" + t("sim_message", lang, message=run.message)
        if run.notice and time.monotonic() < run.notice_until:
            line += "\n\n" + run.notice
        return line

    def show_status(self, state) -> None:
        h, running = self.h, self.ctx.run.running
        if h.status is not None:
            text = self.status_text(state)
            if h.status.content != text:
                h.status.content = text
        if h.play is not None:
            h.play.disabled = running
            h.pause.disabled = not running

    # ---------------------------------------------------------------- building
    def _dropdown(self, gui, key: str, hint_key: str = ""):
        state = self.ctx.state()
        lang = state.lang
        field, options, prefix = CHOICES[key]
        hint = t(hint_key, lang) if hint_key else None
        return gui.add_dropdown(
            t(key, lang),
            [t(prefix + o, lang) for o in options],
            initial_value=t(prefix + getattr(state.settings, field), lang),
            hint=hint,
        )

    def build(self, gui) -> None:
        """The simulation and physics folders, in the current GUI container."""
        ctx = self.ctx
        state = ctx.state()
        run, s, lang, model, guard = ctx.run, state.settings, state.lang, state.model(), ctx.guard
        self.h = h = SimHandles()
        with gui.add_folder(t("folder_sim", lang)):
            h.status = gui.add_markdown(self.status_text(state))
            h.play = gui.add_button(t("play", lang), disabled=run.running)
            h.play.on_click(guard(lambda: ctx.dispatch(actions.play)))
            h.pause = gui.add_button(t("pause", lang), disabled=not run.running)
            h.pause.on_click(guard(lambda: ctx.dispatch(actions.pause)))
            h.step = gui.add_button(t("step", lang))
            h.step.on_click(guard(ctx.commands["step"]))
            h.reset = gui.add_button(t("reset_sim", lang))
            h.reset.on_click(guard(ctx.commands["reset"]))
            h.time_scale = gui.add_slider(
                t("time_scale", lang), *TIME_SCALE_RANGE, step=0.05,
                initial_value=s.time_scale, hint=t("time_scale_hint", lang),
            )  # fmt: skip
            h.integrator = self._dropdown(gui, "integrator")
            h.dt = gui.add_number(
                t("dt", lang), s.dt, min=DT_RANGE[0], max=DT_RANGE[1], step=1e-4,
                hint=t("dt_hint", lang),
            )  # fmt: skip
            h.fd_method = self._dropdown(gui, "fd_method")
            h.controller = self._dropdown(gui, "controller", "controller_hint")
            h.kd_damping = gui.add_number(t("K_d_damping", lang), s.kd_damping, min=0.0, step=0.1)
            h.kp_pd = gui.add_number(t("K_p_pd", lang), s.kp_pd, min=0.0, step=1.0)
            h.kd_pd = gui.add_number(t("K_d_pd", lang), s.kd_pd, min=0.0, step=0.1)
            h.setpoint = self._dropdown(gui, "setpoint")
            hint = t("gains_ct_hint", lang)
            h.kp_ct = gui.add_number(t("K_p_ct", lang), s.kp_ct, min=0.0, step=1.0, hint=hint)
            h.kd_ct = gui.add_number(t("K_d_ct", lang), s.kd_ct, min=0.0, step=0.1, hint=hint)
            hint = t("trajectory_hint", lang)
            h.amplitude = gui.add_number(t("amplitude", lang), s.amplitude, step=0.01, hint=hint)
            h.frequency = gui.add_number(
                t("frequency", lang), s.frequency, min=0.0, step=0.05, hint=hint
            )
            h.per_joint = gui.add_checkbox(t("per_joint", lang), s.per_joint)
            for i, joint in enumerate(model.joint_names):
                unit = "rad" if model.joint_type[i] == "revolute" else "m"
                h.amplitudes.append(
                    gui.add_number(
                        t("amplitude_i", lang, i=i + 1, joint=joint, unit=unit),
                        float(s.amplitudes[i]),
                        step=0.01,
                    )
                )
                h.frequencies.append(
                    gui.add_number(
                        t("frequency_i", lang, i=i + 1, joint=joint),
                        float(s.frequencies[i]),
                        min=0.0,
                        step=0.05,
                    )
                )
            link = model.link_names[last_massive_link(model)]
            h.model_error = gui.add_slider(
                t("model_error", lang), *MODEL_ERROR_RANGE, step=1.0,
                initial_value=s.model_error, hint=t("model_error_hint", lang, link=link),
            )  # fmt: skip
            for i, joint in enumerate(model.joint_names):
                unit = "N·m" if model.joint_type[i] == "revolute" else "N"
                limit = float(run.tau_range[i])
                h.taus.append(
                    gui.add_slider(
                        t("tau_i", lang, i=i + 1, joint=joint, unit=unit),
                        min=-limit,
                        max=limit,
                        step=limit / 200,
                        initial_value=float(np.clip(s.tau_manual[i], -limit, limit)),
                    )
                )
            gui.add_markdown(f"<small>{t('sim_help', lang)}</small>")
        with gui.add_folder(t("folder_physics", lang)):
            hint = t("physics_hint", lang)
            h.gravity = gui.add_checkbox(t("gravity", lang), s.gravity, hint=hint)
            h.friction = gui.add_checkbox(
                t("friction", lang), s.friction, hint=hint, disabled=not np.any(model.friction)
            )
            h.rotor = gui.add_checkbox(
                t("rotor", lang), s.rotor, hint=hint, disabled=not np.any(model.rotor_inertia)
            )
            hint = t("force_hint", lang)
            h.force_on = gui.add_checkbox(t("force_on", lang), s.force_on, hint=hint)
            h.force = gui.add_vector3(t("force", lang), s.force, step=0.1, hint=hint)
            if run.closed_spec is not None:
                h.drift_correction = self._dropdown(
                    gui, "drift_correction", "drift_correction_hint"
                )
                h.load = self._dropdown(gui, "load", "load_hint")
        for handle in self._inputs():
            handle.on_update(guard(self._on_settings))
        self._show_inputs(s)

    def _inputs(self) -> list:
        h = self.h
        return [
            h.time_scale, h.integrator, h.dt, h.fd_method, h.controller, h.kd_damping, h.kp_pd,
            h.kd_pd, h.setpoint, h.kp_ct, h.kd_ct, h.amplitude, h.frequency, h.per_joint,
            h.model_error, h.gravity, h.friction, h.rotor, h.force_on, h.force,
            *h.amplitudes, *h.frequencies, *h.taus,
            *filter(None, (h.drift_correction, h.load)),
        ]  # fmt: skip

    def _show_inputs(self, s) -> None:
        """Only the inputs of the chosen controller are visible."""
        h = self.h
        c = s.controller
        h.kd_damping.visible = c == "damping"
        for handle in (h.kp_pd, h.kd_pd, h.setpoint):
            handle.visible = c == "pd_gravity"
        for handle in (h.kp_ct, h.kd_ct, h.per_joint):
            handle.visible = c == "computed_torque"
        for handle in (h.amplitude, h.frequency):
            handle.visible = c == "computed_torque" and not s.per_joint
        for handle in (*h.amplitudes, *h.frequencies):
            handle.visible = c == "computed_torque" and s.per_joint
        h.model_error.visible = c in ("pd_gravity", "computed_torque")
        for handle in h.taus:
            handle.visible = c == "manual"
        h.force.visible = s.force_on

    # ---------------------------------------------------------------- inputs → settings
    def _code(self, key: str) -> str:
        field, options, prefix = CHOICES[key]
        handle, lang = getattr(self.h, key), self.ctx.lang
        return next(o for o in options if t(prefix + o, lang) == handle.value)

    def read(self) -> dict:
        """The settings the inputs hold (codes for the dropdowns)."""
        h = self.h
        out = {field: float(getattr(h, name).value) for name, field in NUMBERS.items()}
        out.update({name: bool(getattr(h, name).value) for name in FLAGS})
        for key in ("integrator", "fd_method", "controller", "setpoint"):
            out[CHOICES[key][0]] = self._code(key)
        for key in ("drift_correction", "load"):
            if getattr(h, key) is not None:
                out[key] = self._code(key)
        out["amplitudes"] = tuple(float(x.value) for x in h.amplitudes)
        out["frequencies"] = tuple(float(x.value) for x in h.frequencies)
        out["tau_manual"] = tuple(float(x.value) for x in h.taus)
        out["force"] = tuple(float(x) for x in h.force.value)
        return out

    def _on_settings(self) -> None:
        """Any simulation input changed: read them all (the latest values win) and apply."""
        state = self.ctx.state()
        if self.filling or self.h.controller is None or len(self.h.taus) != state.n:
            return  # inputs being filled in, or a panel being rebuilt
        try:
            self.ctx.dispatch(actions.set_settings, **self.read())
        except ValueError:
            self.fill(self.ctx.state().settings)  # show the values still in use
            raise

    def fill(self, s) -> None:
        """Show settings ``s`` in the inputs (a refused value, a lesson's setup)."""
        h, lang = self.h, self.ctx.lang
        if h.controller is None:
            return
        self.filling = True
        try:
            for name, field in NUMBERS.items():
                handle, value = getattr(h, name), float(getattr(s, field))
                if handle.value != value:
                    handle.value = value
            for name in FLAGS:
                handle = getattr(h, name)
                if handle.value != getattr(s, name):
                    handle.value = bool(getattr(s, name))
            for key, (field, _, prefix) in CHOICES.items():
                handle = getattr(h, key)
                label = t(prefix + getattr(s, field), lang)
                if handle is not None and handle.value != label:
                    handle.value = label
            for handles, values in (
                (h.amplitudes, s.amplitudes),
                (h.frequencies, s.frequencies),
                (h.taus, s.tau_manual),
            ):
                for handle, value in zip(handles, values, strict=True):
                    if handle.value != value:
                        handle.value = float(value)
            if tuple(h.force.value) != tuple(s.force):
                h.force.value = tuple(s.force)
        finally:
            self.filling = False

    # ---------------------------------------------------------------- showing
    def show(self, state, changed) -> None:
        if self.h.controller is None:
            return
        if SETTINGS in changed:
            self.fill(state.settings)
            self._show_inputs(state.settings)
        if changed & {SETTINGS, PLAYING, RUN, Q, LANG}:
            self.show_status(state)
