"""One tab's simulation: its settings, its arm in the lab's classroom, its controls and live plots.

A :class:`Simulation` belongs to one :class:`~app.lab.session.Session` and, like it, owns no
thread: the lab's :class:`~app.classroom.Classroom` steps every tab's :class:`~app.classroom.Arm`
together and calls :meth:`Simulation.on_tick` (in the classroom's thread) with the arm's
:class:`~app.dynamics.panels.LabValues`, computed for the whole class in one batched call. The
session's lock orders everything: a GUI callback holds it while it changes the arm
(:meth:`Classroom.update`, which takes the classroom's lock), and the classroom calls its
listeners only after releasing its own lock, so the two locks are never taken the other way round.

How inputs and the running simulation interact:

- **Stale ticks are dropped.** Every state the student sets (slider, θ̇, pose, reset) moves the
  arm's ``revision`` on; a tick computed from an older revision arrives late and is ignored, so
  it never overwrites what the student just did. Changes of model, physics or controller do not
  move the revision: the state of a tick computed just before them is still the arm's.
- **While running**, the joint inputs follow θ and θ̇. Dragging a slider *holds* that joint: θᵢ jumps to the slider's value, θ̇ᵢ = 0, and the arm goes
  on from there; a typed θ̇ᵢ gives that joint a push. For :data:`HOLD_SECONDS` after the student
  touched an input the ticks do not write into it (so a dragged slider does not jump back under
  the pointer). Model, physics and controller changes apply at once.
- **While paused**, changing the state starts a new run: the next Play (or One step) records it
  as the start pose, sets t = 0 and clears the plots. Play after Pause without a change goes on.
  Reset puts back the start pose, t = 0, paused.
- A simulation that diverges is paused and put back to its last good state by the classroom;
  its message is shown in the simulation folder and the status line.

The panels while running come from the tick's values (:func:`matrices_from_values`,
:func:`torque_split_html`); while paused the session draws its matrices itself on each input, and
the ticks of a changed paused arm only refresh the torque split.

Rates (a running tab): every tick is recorded in the plots' trace, and a tick shows three parts,
each on every k-th tick (``lab.gui_every``, ``plot_every``, ``panel_every``) at the tab's own
phase, so the tabs' heavier updates are spread over the ticks: the *frame* — the 3-D arm (its
body poses come ready from the classroom) and the force arrow (``gui_rate``, 30/s by default);
the *plots* (``plot_rate``, 30/s; at most :data:`~app.lab.trace.PLOT_POINTS` points per series);
the *panels* — joint inputs, status, energy drift, matrices and torque split (``panel_rate``,
5/s: HTML tables cost more than a frame to build and send, and 4-digit numbers cannot be read
faster). A paused tab shows every update in full. Server CPU per tab and update (Puma 560, 10
tabs, ``bench/lab_load.py``'s setting): frame ≈ 0.1 ms, plots ≈ 0.1 ms, panels ≈ 1.3 ms each
(≈ 0.25 ms per update at 5/s), plus viser's sending ≈ 0.4 ms.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import logging
import time
from typing import TYPE_CHECKING, Any

import numpy as np

from app.classroom import Arm
from app.dynamics import RobotModel
from app.dynamics.library import pose_vector

from app.i18n import t
from .panels import fmt, matrices_from_values, matrices_html, torque_split_html
from .scene import set_plot_data
from .sim_settings import (
    CONTROLLERS,
    DRIFT_CORRECTIONS,
    DT_RANGE,
    FD_METHODS,
    INTEGRATORS,
    LOADS,
    MODEL_ERROR_RANGE,
    SETPOINTS,
    TIME_SCALE_RANGE,
    SimSettings,
    arm_control,
    closed_chain_settings,
    controller_model,
    last_massive_link,
    physics_model,
    reference,
    same_settings,
    torque_range,
)
from .trace import PLOT_POINTS, WINDOW_SECONDS, Trace

__all__ = ["HOLD_SECONDS", "SimControls", "Simulation"]

if TYPE_CHECKING:
    from .session import Session

log = logging.getLogger(__name__)

HOLD_SECONDS = 0.3
SLOW_REAL_TIME = 0.9
"""A running arm whose real-time factor is below this says so in its status (its fair share of
the engine cannot do the steps its Δt and time scale ask for: :class:`~app.classroom.Classroom`)."""
NOTICE_SECONDS = 10.0
"""s a classroom notice (the engine was restarted) stays in the status."""
_PHASES = itertools.count()
PARTS = ("frame", "plots", "panels")
COLOURS = ("#3373cc", "#f28c26", "#3ca05a", "#aa50aa", "#c83c3c", "#6b6b6b", "#1aa3a3")


@dataclasses.dataclass
class SimControls:
    """The handles of the simulation folder, the torque split and the plots (rebuilt with the panel)."""

    status: Any = None
    play: Any = None
    pause: Any = None
    step: Any = None
    reset: Any = None
    time_scale: Any = None
    integrator: Any = None
    dt: Any = None
    fd_method: Any = None
    controller: Any = None
    kd_damping: Any = None
    kp_pd: Any = None
    kd_pd: Any = None
    setpoint: Any = None
    kp_ct: Any = None
    kd_ct: Any = None
    amplitude: Any = None
    frequency: Any = None
    per_joint: Any = None
    amplitudes: list = dataclasses.field(default_factory=list)
    frequencies: list = dataclasses.field(default_factory=list)
    model_error: Any = None
    taus: list = dataclasses.field(default_factory=list)
    gravity: Any = None
    friction: Any = None
    rotor: Any = None
    force_on: Any = None
    force: Any = None
    split: Any = None
    plots_tab: Any = None
    plot_theta: Any = None
    plot_energy: Any = None
    plot_power: Any = None
    plot_passivity: Any = None
    plot_tracking: Any = None
    plot_constraint: Any = None
    plot_phi: Any = None
    drift_correction: Any = None
    load: Any = None
    drift: Any = None
    passivity_note: Any = None


# ------------------------------------------------------------------------------ the simulation


def _locked(method):
    """A button of the simulation, callable from any thread: under the session's lock (an RLock,
    so the GUI callbacks, which hold it already, call it too), a no-op once the tab is closed."""

    @functools.wraps(method)
    def locked(self, *args, **kwargs):
        with self.session._lock:
            if self.session.closed or self.arm is None:
                return None
            return method(self, *args, **kwargs)

    return locked


def full_turn(model: RobotModel) -> np.ndarray:
    """(n,) bool: revolute joints that turn freely, shown wrapped into (−π, π] by their slider:
    no limits, or limits a whole turn apart (the planar arms' ±π)."""
    lower, upper = np.asarray(model.q_lower, float), np.asarray(model.q_upper, float)
    free = ~np.isfinite(lower) & ~np.isfinite(upper)
    with np.errstate(invalid="ignore"):
        whole = upper - lower >= 2 * np.pi - 1e-4
    return (np.asarray(model.revolute) > 0) & (free | whole)


def _gone(client) -> bool:
    """The tab's connection closed, its session not freed yet (viser 1.1's message buffer
    says so; anything written now would never arrive, and viser would warn)."""
    try:
        return bool(client._websock_connection.get_message_buffer().done)
    except AttributeError:
        return False


class Simulation:
    """One session's simulation (see the module docstring); the session calls it under its lock."""

    def __init__(self, session: Session):
        self.session = session
        self.settings: SimSettings | None = None
        self.arm: Arm | None = None
        self.revision = 0
        self.running = False
        self.t = 0.0
        self.start: tuple[np.ndarray, np.ndarray] | None = None
        self.fresh = True
        self.message = ""
        self.real_time = 1.0  # the arm's real-time factor, from its last tick
        self.notice = ""  # a note from the classroom (the engine restarted), shown for a while
        self.notice_until = 0.0
        self.values = None
        self.tick = None
        self.trace: Trace | None = None
        self.h = SimControls()
        self.held_q = np.zeros(0)
        self.held_qd = np.zeros(0)
        self.ticks_seen = 0
        self.updates = dict.fromkeys(PARTS, 0)  # how often each part was shown
        self._shown = dict.fromkeys(PARTS, -(10**9))  # the tick each part was last shown at
        self._phase = next(_PHASES)
        self._behind = dict.fromkeys(PARTS, False)  # the arm moved since
        self._physics: tuple | None = None
        self._control_model: tuple | None = None
        self._control: dict | None = None
        self._tau_range = np.zeros(0)
        self._wrap = np.zeros(0, dtype=bool)
        self._analysis_at = -1e9  # when the Recursion tab's panels were last refreshed

    # ---------------------------------------------------------------- the arm
    @property
    def classroom(self):
        return self.session.lab.classroom

    @property
    def key(self) -> int:
        return self.session.client_id

    @property
    def model(self) -> RobotModel:
        """The simulated model: the session's (edited) model with the physics toggles applied."""
        base, s = self.session.model, self.settings
        if s is None:
            return base
        key = (id(base), s.gravity, s.friction, s.rotor)
        if self._physics is None or self._physics[0] != key or self._physics[1] is not base:
            self._physics = (key, base, physics_model(base, s))
        return self._physics[2]

    @property
    def closed_spec(self):
        """The robot's loop closure (:class:`~app.dynamics.closed_chain.ClosedChainSpec`) or None."""
        info = self.session.loaded.info if self.session.loaded is not None else None
        data = None if info is None else getattr(info, "closed_chain", None)
        if data is None:
            return None
        from app.dynamics.closed_chain import closed_chain_spec

        return closed_chain_spec(data)

    def _constraint_rows(self) -> list[int]:
        spec = self.closed_spec
        return [("x", "y", "theta").index(c) for c in spec.constrained] if spec else []

    @property
    def control_model(self) -> RobotModel:
        model, error = self.model, self.settings.model_error
        cached = self._control_model
        if cached is None or cached[0] is not model or cached[1] != error:
            self._control_model = cached = (model, error, controller_model(model, error))
        return cached[2]

    def attach(self) -> None:
        """A new arm for the session's robot (after a robot switch: the old one goes)."""
        s = self.session
        self.detach()
        n = s.model.n
        self.settings = SimSettings(n) if self.settings is None else self.settings.resized(n)
        self.running, self.t, self.start, self.fresh, self.message = False, 0.0, None, True, ""
        self.values = self.tick = None
        self.trace = Trace(n)
        self.held_q, self.held_qd = np.zeros(n), np.zeros(n)
        self._tau_range = torque_range(s.model, s.q)
        self._wrap = full_turn(s.model)
        settings = self.settings
        self._control = arm_control(settings, s.q, self.q_home)
        arm = Arm(
            model=self.model,
            q=s.q,
            qd=s.qd,
            dt=settings.dt,
            method=settings.method,
            fd_method=settings.fd_method,
            time_scale=settings.time_scale,
            control=dict(self._control["control"]),
            gravity_comp=self._control["gravity_comp"],
            computed_torque=self._control["computed_torque"],
            control_model=self.control_model,
            f_ext=settings.f_ext,
            listener=self.on_tick,
            language=s.lang,
            closed_chain=closed_chain_settings(self.closed_spec, settings),
        )
        self.arm = self.classroom.add(self.key, arm)
        self.revision = arm.revision

    def detach(self) -> None:
        if self.arm is not None:
            self.classroom.remove(self.key)
            self.arm = None

    def _push(self, **changes) -> None:
        if self.arm is None:
            return
        arm = self.classroom.update(self.key, **changes)
        self.revision = arm.revision

    @property
    def q_home(self) -> np.ndarray:
        from .session import joint_limits

        s = self.session
        return np.clip(pose_vector(s.model, s.loaded.info.home), *joint_limits(s.model))

    def _arm_settings(self) -> dict:
        """Everything of the settings the arm needs (for :meth:`Classroom.update`)."""
        s, session = self.settings, self.session
        q_start = session.q if (self.fresh or self.start is None) else self.start[0]
        self._control = arm_control(s, q_start, self.q_home)
        return dict(
            model=self.model,
            control_model=self.control_model,
            dt=s.dt,
            method=s.method,
            fd_method=s.fd_method,
            time_scale=s.time_scale,
            f_ext=s.f_ext,
            closed_chain=closed_chain_settings(self.closed_spec, s),
            **self._control,
        )

    # ---------------------------------------------------------------- from the session
    def state_set(self, held_q=None, held_qd=None) -> None:
        """The student set θ / θ̇ (already in the session): give it to the arm.

        While running, the inputs in ``held_q`` / ``held_qd`` are not written by the ticks for
        :data:`HOLD_SECONDS`; while paused, the state becomes the start of a new run.
        """
        session = self.session
        now = time.monotonic()
        if held_q is not None:
            self.held_q = np.where(held_q, now + HOLD_SECONDS, self.held_q)
        if held_qd is not None:
            self.held_qd = np.where(held_qd, now + HOLD_SECONDS, self.held_qd)
        spec = self.closed_spec
        if spec is not None:  # a closed chain: the state the student set, moved onto φ = 0
            from app.dynamics.closed_chain import project_state

            session.q, session.qd = project_state(self.model, spec, session.q, session.qd)
        changes = {"q": session.q, "qd": session.qd}
        if not self.running:
            self.fresh = True
            changes.update(self._arm_settings())  # a "start" set point follows the pose
        self._push(**changes)
        if self.trace is not None:
            self.trace.gap()

    def model_changed(self) -> None:
        """The session's model was edited: simulate (and control) the new one."""
        if self.arm is None:
            return
        self._push(**self._arm_settings())
        self.trace.gap()

    def language_changed(self) -> None:
        if self.arm is not None:
            self._push(language=self.session.lang)

    # ---------------------------------------------------------------- buttons
    @_locked
    def play(self) -> None:
        if self.running:
            return
        self._begin_run()
        self.session.rnea_steps.reset()  # the arm leaves the state the step-through froze
        self.running, self.message = True, ""
        self._push(running=True)
        self._show_status()

    @_locked
    def pause(self) -> None:
        if not self.running:
            return
        self.running = False
        self._push(running=False)
        self._show_status()

    @_locked
    def step(self) -> None:
        """One step of Δt (pauses a running simulation first)."""
        self.pause()
        self._begin_run()
        self.message = ""
        self.classroom.step(self.key)

    @_locked
    def reset(self) -> None:
        """Back to the pose the run started from, t = 0, paused, plots cleared."""
        session = self.session
        if self.start is not None:
            session.q, session.qd = self.start[0].copy(), self.start[1].copy()
        self.running, self.t, self.fresh, self.message = False, 0.0, True, ""
        self._push(q=session.q, qd=session.qd, t=0.0, running=False, **self._arm_settings())
        self.trace.clear()
        session.version += 1
        session._sync_joint_inputs()
        session._draw(pose=True)
        self._show_force()
        self._update_plots()
        self._show_drift()
        self._show_status()

    def _begin_run(self) -> None:
        """Before Play / One step: a changed state starts a new run at t = 0 from here."""
        if not (self.fresh or self.start is None):
            return
        session = self.session
        self.start = (session.q.copy(), session.qd.copy())
        self.fresh, self.t = False, 0.0
        self.trace.clear()
        self._push(q=session.q, qd=session.qd, t=0.0, **self._arm_settings())
        tick, values = self.classroom.values(self.key)  # the run's first sample, at t = 0
        self._record(tick, values)
        self._update_plots()
        self._show_drift()

    # ---------------------------------------------------------------- the classroom's listener
    def on_tick(self, arm: Arm, values, message: str | None) -> None:
        """The classroom's update of this arm (classroom thread; see the module docstring)."""
        session = self.session
        with session._lock:
            tick = arm.last
            if session.closed or arm is not self.arm or tick is None or _gone(session.client):
                return
            if tick.revision != self.revision:
                return  # computed before the student's latest change: stale
            self.ticks_seen += 1
            self.real_time = tick.real_time
            if tick.notice:
                self.notice, self.notice_until = tick.notice, time.monotonic() + NOTICE_SECONDS
                session._set_status(tick.notice)
            moved = tick.steps > 0 or tick.restored
            if moved:
                session.q, session.qd = tick.q, tick.qd
                self.t = tick.t
            if tick.restored:
                self.running = False
            if message:
                self.message = message
                session._set_status(t("sim_message", session.lang, message=message), error=True)
            if values is None:  # the engine refused the step: the arm is back, paused
                session._sync_joint_inputs()
                if session.scene is not None:
                    session.scene.update_pose(session.model, session.q)
                self._show_status()
                return
            self.values, self.tick = values, tick
            if moved and not tick.restored:
                self._record(tick, values)
            lab = session.lab
            every = {"frame": lab.gui_every, "plots": lab.plot_every, "panels": lab.panel_every}
            full = not self.running or bool(message) or tick.restored  # rare: show all of it
            # A part is due on every k-th tick, at this tab's own phase: the tabs' heavier
            # updates (the panels) are spread over the ticks instead of all landing on one.
            due = {
                p: full
                or (tick.index + self._phase) % every[p] == 0
                or tick.index - self._shown[p] > every[p]
                for p in PARTS
            }
            for part in PARTS:
                self._behind[part] |= moved
            if any(due.values()):
                self._show(values, tick, due)

    def _record(self, tick, values) -> None:
        q_ref = reference(self._control, tick.t) if self.settings.has_reference else None
        self.trace.append(
            tick.t, tick.q, tick.qd, q_ref, values, tick.closed, self._constraint_rows()
        )

    def _show(self, values, tick, due: dict[str, bool]) -> None:
        """Show the parts of a tick that are due (see the module docstring): the ``frame``
        (the arm's pose, the force arrow), the ``plots`` (and the drift), the ``panels`` (joint
        inputs, status, matrices, torque split); what depends on the state only if the arm
        moved since that part was last shown."""
        session = self.session
        with session.client.atomic():
            if self._begin_part("frame", tick, due):
                if session.scene is not None:
                    same = tick.frames is not None and np.array_equal(session.q, tick.q)
                    session.scene.update_pose(
                        session.model,
                        session.q,
                        visible_only=True,
                        frames=tick.frames if same else None,
                    )
                self._show_force()
            if self._begin_part("plots", tick, due):
                self._update_plots()
            if due["panels"]:
                if self._begin_part("panels", tick, due):
                    session._sync_joint_inputs(respect_holds=True)
                    mats = matrices_from_values(values, tick.q, tick.qd, session.c_form)
                    session.matrices = mats
                    if session.controls.matrices is not None:
                        session.controls.matrices.content = matrices_html(
                            mats, self.model, session.lang
                        )
                self._show_split()
                self._show_status()
                self._show_drift()
                if session.show_ee and self.running:
                    session.update_ee_ellipsoid()
                if tick.closed is not None:
                    session.closed_panel.refresh(tick.closed)
                now = time.monotonic()
                if session.analysis_live and self.running and now - self._analysis_at >= 1.0:
                    self._analysis_at = now
                    session.refresh_analysis()

    def _begin_part(self, part: str, tick, due: dict[str, bool]) -> bool:
        """Whether ``part`` is due and the arm moved since it was shown (then it is counted)."""
        if not due[part]:
            return False
        self._shown[part] = tick.index
        behind, self._behind[part] = self._behind[part], False
        if behind:
            self.updates[part] += 1
        return behind

    # ---------------------------------------------------------------- drawing
    def _show_split(self) -> None:
        if self.h.split is None:
            return
        session, tick = self.session, self.tick
        if self.values is None or tick is None or tick.tau is None:
            self.h.split.content = f"<div class='dl-n'>{t('split_waiting', session.lang)}</div>"
            return
        self.h.split.content = torque_split_html(
            self.values, tick.tau, tick.tau_ext, self.model, session.lang
        )

    def _show_force(self) -> None:
        session = self.session
        if session.scene is None or self.settings is None:
            return
        force = np.asarray(self.settings.force, float) if self.settings.force_on else None
        session.scene.show_force(session.model, session.q, force)

    def status_text(self) -> str:
        lang = self.session.lang
        if self.running:
            line = t("sim_running", lang, t=f"{self.t:.3f}")
            if self.real_time < SLOW_REAL_TIME:
                comma = (lambda x: x.replace(".", ",")) if lang == "pt" else str
                line += "\n\n" + t(
                    "sim_slow",
                    lang,
                    factor=comma(f"{self.real_time:.2g}"),
                    dt=comma(f"{self.settings.dt:g}"),
                )
        elif self.start is None and self.trace is not None and not len(self.trace):
            line = t("sim_stopped", lang)
        else:
            line = t("sim_paused", lang, t=f"{self.t:.3f}")
        beyond = self.beyond_limits()
        if beyond:
            line += "\n\n" + t("beyond_limits", lang, joints=", ".join(beyond))
        if self.message:
            line += "\n\n" + t("sim_message", lang, message=self.message)
        if self.notice and time.monotonic() < self.notice_until:
            line += "\n\n" + self.notice
        return line

    def beyond_limits(self) -> list[str]:
        """ "θ3 = 3.52 rad" for each joint whose θ is outside the model's own (finite) limits:
        the slider cannot show it (it shows the limit), so the status says it."""
        session = self.session
        model, q = session.model, np.asarray(session.q, dtype=float)
        lower, upper = np.asarray(model.q_lower, float), np.asarray(model.q_upper, float)
        beyond = ((q < lower - 1e-12) | (q > upper + 1e-12)) & ~full_turn(model)
        out = []
        for i in np.flatnonzero(beyond):
            unit = "rad" if model.revolute[i] > 0 else "m"
            out.append(f"θ{i + 1} = {fmt(q[i])} {unit}")
        return out

    def _show_status(self) -> None:
        h = self.h
        if h.status is not None:
            h.status.content = self.status_text()
        if h.play is not None:
            h.play.disabled = self.running
            h.pause.disabled = not self.running

    def _show_drift(self) -> None:
        if self.h.drift is not None:
            self.h.drift.content = self.drift_text()

    def drift_text(self) -> str:
        lang = self.session.lang
        drift = None if self.trace is None else self.trace.drift()
        if drift is None:
            return t("drift_none", lang)
        t0, d, biggest = drift
        return t("drift", lang, t0=f"{t0:.3f}", drift=fmt(d), max=fmt(biggest))

    def _plot_data(self, points: int | None = None) -> dict[str, tuple[np.ndarray, ...]]:
        """The plots' arrays: every sample, or at most about ``points`` of them (every k-th
        sample of the window, always with the newest: :meth:`Trace.view`)."""
        view, form = self.trace.view(points), self.session.c_form
        time_s = view["t"]
        theta = tuple(view["theta"])
        if self.settings.has_reference:
            theta += tuple(view["theta_ref"])
        return {
            "plot_theta": (time_s, *theta),
            "plot_energy": (time_s, view["K"], view["P"], view["E"]),
            "plot_power": (time_s, view["power"], view["power_f"], view["dEdt"]),
            "plot_passivity": (time_s, view[f"qdNqd_{form}"], view[f"xNx_{form}"]),
            "plot_tracking": (time_s, *(view["theta_ref"] - view["theta"])),
            "plot_constraint": (time_s, view["fT_x"], view["fT_y"], view["fT_theta"]),
            # log scale: |φ| at rounding level is drawn at 1e-16
            "plot_phi": (time_s, np.maximum(view["phi"], 1e-16)),
        }

    def _update_plots(self) -> None:
        if self.h.plot_theta is None or self.trace is None:
            return
        quiet = () if self.settings.has_reference else ("plot_tracking",)  # NaN: not sent
        for name, data in self._plot_data(PLOT_POINTS).items():
            handle = getattr(self.h, name)
            if handle is not None and name not in quiet:
                set_plot_data(handle, data)

    # ---------------------------------------------------------------- the panel
    def _series(self, name: str) -> tuple[dict, ...]:
        lang, n = self.session.lang, self.settings.n
        x = {"label": "t [s]"}
        if name == "plot_tracking":
            labels = (t("series_tracking", lang, i=i + 1) for i in range(n))
            return (x, *({"label": k, "stroke": COLOURS[i % 7]} for i, k in enumerate(labels)))
        if name == "plot_theta":
            out = [x]
            for i in range(n):
                out.append({"label": t("series_theta", lang, i=i + 1), "stroke": COLOURS[i % 7]})
            if self.settings.has_reference:
                for i in range(n):
                    label = t("series_theta_ref", lang, i=i + 1)
                    out.append({"label": label, "stroke": COLOURS[i % 7], "dash": (6, 4)})
            return tuple(out)
        keys = {
            "plot_energy": (("series_K", "#3373cc"), ("series_P", "#3ca05a"), ("series_E", "#222")),
            "plot_power": (
                ("series_power", "#c83c3c"),
                ("series_power_friction", "#f28c26"),
                ("series_dEdt", "#3373cc"),
            ),
            "plot_passivity": (("series_qdNqd", "#3373cc"), ("series_xNx", "#c83c3c")),
            "plot_constraint": (
                ("series_fT_x", "#3373cc"),
                ("series_fT_y", "#3ca05a"),
                ("series_tau_T", "#c83c3c"),
            ),
            "plot_phi": (("series_phi", "#aa50aa"),),
        }[name]
        return (x, *({"label": t(k, lang), "stroke": c, "width": 1.5} for k, c in keys))

    def _add_plot(self, gui, name: str, order: float | None = None):
        y = {"auto": True, "distr": 3} if name == "plot_phi" else {"auto": True}
        return gui.add_uplot(
            data=self._plot_data()[name],
            series=self._series(name),
            title=t(name, self.session.lang),
            scales={"x": {"time": False}, "y": y},
            aspect=1.6,
            order=order,
        )

    def build_plots(self, gui) -> None:
        """The live plots, in the current GUI container (a tab of the left panel)."""
        lang, h = self.session.lang, self.h
        gui.add_markdown(f"<small>{t('plots_intro', lang, window=f'{WINDOW_SECONDS:g}')}</small>")
        h.plot_theta = self._add_plot(gui, "plot_theta")
        h.plot_energy = self._add_plot(gui, "plot_energy")
        h.drift = gui.add_markdown(self.drift_text())
        gui.add_markdown(f"<small>{t('energy_note', lang)}</small>")
        h.plot_power = self._add_plot(gui, "plot_power")
        gui.add_markdown(f"<small>{t('power_note', lang)}</small>")
        h.plot_passivity = self._add_plot(gui, "plot_passivity")
        h.passivity_note = gui.add_markdown(self._passivity_note())
        h.plot_tracking = self._add_plot(gui, "plot_tracking")
        gui.add_markdown(f"<small>{t('tracking_note', lang)}</small>")
        h.plot_constraint = h.plot_phi = None
        if self.closed_spec is not None:
            h.plot_constraint = self._add_plot(gui, "plot_constraint")
            gui.add_markdown(f"<small>{t('constraint_note', lang)}</small>")
            h.plot_phi = self._add_plot(gui, "plot_phi")
            gui.add_markdown(f"<small>{t('phi_note', lang)}</small>")

    def _passivity_note(self) -> str:
        lang = self.session.lang
        form = t(f"form_{self.session.c_form}", lang)
        return f"<small>{t('passivity_note', lang, form=form)}</small>"

    def c_form_changed(self) -> None:
        self._update_plots()
        if self.h.passivity_note is not None:
            self.h.passivity_note.content = self._passivity_note()

    def _rebuild_theta_plot(self) -> None:
        """θ's plot with or without the reference θ_d (a controller with one, or not)."""
        h = self.h
        if h.plot_theta is None or h.plots_tab is None:
            return
        if len(h.plot_theta.series) == len(self._series("plot_theta")):
            return
        order = h.plot_theta.order
        h.plot_theta.remove()
        with h.plots_tab:
            h.plot_theta = self._add_plot(self.session.client.gui, "plot_theta", order=order)

    def build_split(self, gui) -> None:
        self.h.split = gui.add_html("")
        self._show_split()

    def build_controls(self, gui) -> None:
        """The simulation and physics folders, in the current GUI container."""
        session, s, h = self.session, self.settings, self.h
        lang, model, guard = session.lang, session.model, session._guarded
        with gui.add_folder(t("folder_sim", lang)):
            h.status = gui.add_markdown(self.status_text())
            h.play = gui.add_button(t("play", lang), disabled=self.running)
            h.play.on_click(guard(self.play))
            h.pause = gui.add_button(t("pause", lang), disabled=not self.running)
            h.pause.on_click(guard(self.pause))
            h.step = gui.add_button(t("step", lang))
            h.step.on_click(guard(self.step))
            h.reset = gui.add_button(t("reset_sim", lang))
            h.reset.on_click(guard(self.reset))
            h.time_scale = gui.add_slider(
                t("time_scale", lang), *TIME_SCALE_RANGE, step=0.05,
                initial_value=s.time_scale, hint=t("time_scale_hint", lang),
            )  # fmt: skip
            h.integrator = self._dropdown(gui, "integrator", INTEGRATORS, s.method, "integrator_")
            h.dt = gui.add_number(
                t("dt", lang), s.dt, min=DT_RANGE[0], max=DT_RANGE[1], step=1e-4,
                hint=t("dt_hint", lang),
            )  # fmt: skip
            h.fd_method = self._dropdown(gui, "fd_method", FD_METHODS, s.fd_method, "fd_")
            h.controller = self._dropdown(
                gui, "controller", CONTROLLERS, s.controller, "controller_", "controller_hint"
            )
            h.kd_damping = gui.add_number(t("K_d_damping", lang), s.kd_damping, min=0.0, step=0.1)
            h.kp_pd = gui.add_number(t("K_p_pd", lang), s.kp_pd, min=0.0, step=1.0)
            h.kd_pd = gui.add_number(t("K_d_pd", lang), s.kd_pd, min=0.0, step=0.1)
            h.setpoint = self._dropdown(gui, "setpoint", SETPOINTS, s.setpoint, "setpoint_")
            hint = t("gains_ct_hint", lang)
            h.kp_ct = gui.add_number(t("K_p_ct", lang), s.kp_ct, min=0.0, step=1.0, hint=hint)
            h.kd_ct = gui.add_number(t("K_d_ct", lang), s.kd_ct, min=0.0, step=0.1, hint=hint)
            hint = t("trajectory_hint", lang)
            h.amplitude = gui.add_number(t("amplitude", lang), s.amplitude, step=0.01, hint=hint)
            h.frequency = gui.add_number(
                t("frequency", lang), s.frequency, min=0.0, step=0.05, hint=hint
            )
            h.per_joint = gui.add_checkbox(t("per_joint", lang), s.per_joint)
            h.amplitudes, h.frequencies, h.taus = [], [], []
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
                limit = float(self._tau_range[i])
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
            h.drift_correction = h.load = None
            if self.closed_spec is not None:
                h.drift_correction = self._dropdown(
                    gui, "drift_correction", DRIFT_CORRECTIONS, s.drift_correction,
                    "drift_correction_", "drift_correction_hint",
                )  # fmt: skip
                h.load = self._dropdown(gui, "load", LOADS, s.load, "load_", "load_hint")
        inputs = [
            h.time_scale, h.integrator, h.dt, h.fd_method, h.controller, h.kd_damping, h.kp_pd,
            h.kd_pd, h.setpoint, h.kp_ct, h.kd_ct, h.amplitude, h.frequency, h.per_joint,
            h.model_error, h.gravity, h.friction, h.rotor, h.force_on, h.force,
            *h.amplitudes, *h.frequencies, *h.taus,
            *filter(None, (h.drift_correction, h.load)),
        ]  # fmt: skip
        for handle in inputs:
            handle.on_update(guard(self._on_settings))
        self._show_inputs()
        self._show_force()

    def _dropdown(self, gui, key: str, options, value: str, prefix: str, hint_key: str = ""):
        lang = self.session.lang
        hint = t(hint_key, lang) if hint_key else None
        return gui.add_dropdown(
            t(key, lang),
            [t(prefix + o, lang) for o in options],
            initial_value=t(prefix + value, lang),
            hint=hint,
        )

    def _choice(self, handle, options, prefix: str) -> str:
        lang = self.session.lang
        return next(o for o in options if t(prefix + o, lang) == handle.value)

    def _show_inputs(self) -> None:
        """Only the inputs of the chosen controller are visible."""
        h, s = self.h, self.settings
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

    def _read_settings(self) -> SimSettings:
        h, s = self.h, self.settings
        new = dataclasses.replace(
            s,
            controller=self._choice(h.controller, CONTROLLERS, "controller_"),
            kd_damping=float(h.kd_damping.value),
            kp_pd=float(h.kp_pd.value),
            kd_pd=float(h.kd_pd.value),
            setpoint=self._choice(h.setpoint, SETPOINTS, "setpoint_"),
            kp_ct=float(h.kp_ct.value),
            kd_ct=float(h.kd_ct.value),
            amplitude=float(h.amplitude.value),
            frequency=float(h.frequency.value),
            per_joint=bool(h.per_joint.value),
            amplitudes=np.array([float(x.value) for x in h.amplitudes]),
            frequencies=np.array([float(x.value) for x in h.frequencies]),
            model_error=float(h.model_error.value),
            tau_manual=np.array([float(x.value) for x in h.taus]),
            gravity=bool(h.gravity.value),
            friction=bool(h.friction.value),
            rotor=bool(h.rotor.value),
            force_on=bool(h.force_on.value),
            force=tuple(float(x) for x in h.force.value),
            dt=float(h.dt.value),
            method=self._choice(h.integrator, INTEGRATORS, "integrator_"),
            fd_method=self._choice(h.fd_method, FD_METHODS, "fd_"),
            time_scale=float(h.time_scale.value),
            drift_correction=s.drift_correction
            if h.drift_correction is None
            else self._choice(h.drift_correction, DRIFT_CORRECTIONS, "drift_correction_"),
            load=s.load if h.load is None else self._choice(h.load, LOADS, "load_"),
        )
        new.check()
        return new

    def _on_settings(self) -> None:
        """Any simulation input changed: read them all (the latest values win) and apply."""
        if self.session._syncing or self.h.controller is None:
            return  # inputs being filled in, or a panel being rebuilt
        if len(self.h.taus) != self.settings.n:
            return
        old, model_before = self.settings, self.model
        try:
            new = self._read_settings()
        except ValueError:
            self._fill_inputs()  # show the values still in use
            raise
        if same_settings(new, old):
            return
        self.settings = new
        self._push(**self._arm_settings())
        if model_before is not self.model:
            self.trace.gap()  # E itself changes (g = 0 changes P)
            if not self.running:
                self.session._draw()
        self._show_inputs()
        self._rebuild_theta_plot()
        if not new.has_reference and self.h.plot_tracking is not None:  # cleared once
            set_plot_data(self.h.plot_tracking, self._plot_data(PLOT_POINTS)["plot_tracking"])
        self._show_force()

    def _fill_inputs(self) -> None:
        """Show the settings in use in the inputs (after a refused value)."""
        h, s, lang = self.h, self.settings, self.session.lang
        session = self.session
        session._syncing = True
        try:
            for handle, value in (
                (h.kd_damping, s.kd_damping), (h.kp_pd, s.kp_pd), (h.kd_pd, s.kd_pd),
                (h.kp_ct, s.kp_ct), (h.kd_ct, s.kd_ct), (h.amplitude, s.amplitude),
                (h.frequency, s.frequency), (h.model_error, s.model_error), (h.dt, s.dt),
                (h.time_scale, s.time_scale),
            ):  # fmt: skip
                handle.value = float(value)
            for handles, values in (
                (h.amplitudes, s.amplitudes),
                (h.frequencies, s.frequencies),
                (h.taus, s.tau_manual),
            ):
                for handle, value in zip(handles, values, strict=True):
                    handle.value = float(value)
            h.force.value = tuple(s.force)
            h.controller.value = t("controller_" + s.controller, lang)
        finally:
            session._syncing = False
