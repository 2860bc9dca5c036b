"""One tab's simulation run: its :class:`~app.classroom.Arm` in the lab's classroom, the simulated
time, the run's start pose and the plots' trace. No GUI here: the tab (:mod:`app.lab.tab`) calls
it with its :class:`~app.lab.state.TabState` and draws what it returns.

How a run and the student's changes interact:

- **Stale ticks are dropped.** Every state the student sets (slider, θ̇, pose, reset) moves the
  arm's ``revision`` on; a tick computed from an older revision arrives late and is ignored, so
  it never overwrites what the student just did. Changes of model, physics or controller do not
  move the revision: the state of a tick computed just before them is still the arm's.
- **While paused**, changing the state starts a new run: the next Play (or One step) records it
  as the start pose, sets t = 0 and clears the plots. Play after Pause without a change goes on.
  Reset puts back the start pose, t = 0, paused.
- A simulation that diverges is paused and put back to its last good state by the classroom.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable

import numpy as np

from app.classroom import Arm, Classroom
from app.dynamics import RobotModel
from app.dynamics.closed_chain import ClosedChainSpec, closed_chain_spec

from .sim_settings import (
    arm_control,
    closed_chain_settings,
    controller_model,
    physics_model,
    reference,
    torque_range,
)
from .state import TabState, home_pose, info
from .trace import Trace

__all__ = ["Run", "full_turn"]


def full_turn(model: RobotModel) -> np.ndarray:
    """(n,) bool: revolute joints that turn freely, shown wrapped into (−π, π] by their slider:
    no limits, or limits a whole turn apart (the planar arms' ±π)."""
    lower, upper = np.asarray(model.q_lower, float), np.asarray(model.q_upper, float)
    free = ~np.isfinite(lower) & ~np.isfinite(upper)
    with np.errstate(invalid="ignore"):
        whole = upper - lower >= 2 * np.pi - 1e-4
    return (np.asarray(model.revolute) > 0) & (free | whole)


class Run:
    """A tab's run (see the module docstring); called under the tab's lock.

    Args:
        classroom: the lab's classroom (steps every tab's arm).
        key: the tab's key in the classroom.
        listener: ``listener(arm, values, message)``, the classroom's update of this arm
            (called in the classroom's thread).
    """

    def __init__(self, classroom: Classroom, key: Hashable, listener: Callable):
        self.classroom = classroom
        self.key = key
        self.listener = listener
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
        self.state: TabState | None = None  # the state the arm was last given
        self.tau_range = np.zeros(0)
        self.wrap = np.zeros(0, dtype=bool)
        self.closed_spec: ClosedChainSpec | None = None
        self._physics: tuple | None = None
        self._control_model: tuple | None = None
        self._control: dict | None = None

    # ---------------------------------------------------------------- models
    @property
    def settings(self):
        return None if self.state is None else self.state.settings

    @property
    def base(self) -> RobotModel:
        """The tab's model with the student's edits."""
        return self.state.model()

    @property
    def model(self) -> RobotModel:
        """The simulated model: the tab's (edited) model with the physics toggles applied."""
        base, s = self.base, self.state.settings
        key = (s.gravity, s.friction, s.rotor)
        if self._physics is None or self._physics[0] != key or self._physics[1] is not base:
            self._physics = (key, base, physics_model(base, s))
        return self._physics[2]

    @property
    def control_model(self) -> RobotModel:
        model, error = self.model, self.state.settings.model_error
        cached = self._control_model
        if cached is None or cached[0] is not model or cached[1] != error:
            self._control_model = cached = (model, error, controller_model(model, error))
        return cached[2]

    def constraint_rows(self) -> list[int]:
        spec = self.closed_spec
        return [("x", "y", "theta").index(c) for c in spec.constrained] if spec else []

    @property
    def q_home(self) -> np.ndarray:
        return np.array(home_pose(self.state.robot))

    # ---------------------------------------------------------------- the arm
    def attach(self, state: TabState) -> None:
        """A new arm for the state's robot (after a robot switch: the old one goes)."""
        self.detach()
        self.state = state
        data = info(state.robot).closed_chain
        self.closed_spec = None if data is None else closed_chain_spec(data)
        n = state.n
        self.running, self.t, self.start, self.fresh, self.message = False, 0.0, None, True, ""
        self.values = self.tick = None
        self.trace = Trace(n)
        q, qd = np.array(state.q), np.array(state.qd)
        self.tau_range = torque_range(self.base, q)
        self.wrap = full_turn(self.base)
        settings = state.settings
        self._control = arm_control(settings, q, self.q_home)
        arm = Arm(
            model=self.model,
            q=q,
            qd=qd,
            dt=settings.dt,
            method=settings.method,
            fd_method=settings.fd_method,
            time_scale=settings.time_scale,
            control=dict(self._control["control"]),
            gravity_comp=self._control["gravity_comp"],
            computed_torque=self._control["computed_torque"],
            control_model=self.control_model,
            f_ext=settings.f_ext,
            listener=self.listener,
            language=state.lang,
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

    def _arm_settings(self) -> dict:
        """Everything of the settings the arm needs (for :meth:`Classroom.update`)."""
        s = self.state.settings
        q_start = np.array(self.state.q) if (self.fresh or self.start is None) else self.start[0]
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

    # ---------------------------------------------------------------- the tab's changes
    def state_set(self, state: TabState) -> None:
        """The student set θ / θ̇: give it to the arm; while paused, it becomes the start of a
        new run."""
        self.state = state
        changes = {"q": np.array(state.q), "qd": np.array(state.qd)}
        if not self.running:
            self.fresh = True
            changes.update(self._arm_settings())  # a "start" set point follows the pose
        self._push(**changes)
        if self.trace is not None:
            self.trace.gap()

    def settings_set(self, state: TabState) -> bool:
        """The model (edits) or the settings changed: simulate and control the new ones.
        Returns whether the simulated model changed (E itself may change: g = 0 changes P)."""
        before = self.model
        self.state = state
        self._push(**self._arm_settings())
        changed = self.model is not before
        if changed and self.trace is not None:
            self.trace.gap()
        return changed

    def tick_state(self, state: TabState) -> None:
        """The state a tick wrote (the arm has it already)."""
        self.state = state

    def language_set(self, state: TabState) -> None:
        self.state = state
        self._push(language=state.lang)

    def play(self) -> None:
        if self.running or self.arm is None:
            return
        self._begin_run()
        self.running, self.message = True, ""
        self._push(running=True)

    def pause(self) -> None:
        if not self.running or self.arm is None:
            return
        self.running = False
        self._push(running=False)

    def step(self) -> None:
        """One step of Δt (pauses a running simulation first)."""
        if self.arm is None:
            return
        self.pause()
        self._begin_run()
        self.message = ""
        self.classroom.step(self.key)

    def reset(self, state: TabState) -> None:
        """Back to ``state`` (the run's start pose), t = 0, paused, plots cleared."""
        self.state = state
        self.running, self.t, self.fresh, self.message = False, 0.0, True, ""
        q, qd = np.array(state.q), np.array(state.qd)
        self._push(q=q, qd=qd, t=0.0, running=False, **self._arm_settings())
        self.trace.clear()

    def _begin_run(self) -> None:
        """Before Play / One step: a changed state starts a new run at t = 0 from here."""
        if not (self.fresh or self.start is None):
            return
        q, qd = np.array(self.state.q), np.array(self.state.qd)
        self.start = (q.copy(), qd.copy())
        self.fresh, self.t = False, 0.0
        self.trace.clear()
        self._push(q=q, qd=qd, t=0.0, **self._arm_settings())
        tick, values = self.classroom.values(self.key)  # the run's first sample, at t = 0
        self.record(tick, values)

    def record(self, tick, values) -> None:
        s = self.state.settings
        q_ref = reference(self._control, tick.t) if s.has_reference else None
        self.trace.append(
            tick.t, tick.q, tick.qd, q_ref, values, tick.closed, self.constraint_rows()
        )
