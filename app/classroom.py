"""The classroom: every student's simulation, stepped together.

Per-student numpy calls cannot keep 60 arms live on a small server; stepping all copies of one
robot in one batched call can (``bench/lab_frame.py``). So sessions do not own threads or step
themselves: each registers an :class:`Arm` here, and one :class:`Classroom` thread advances every
running arm at the update rate. Arms of the same robot (same gravity, same integrator settings)
form a group; a group's edited models are stacked (:meth:`RobotModel.stack`, rebuilt only when a
model or the membership changes), its controllers merged into one :class:`ControlLaw`, and the
whole group moves with one :func:`app.dynamics.simulate.step` per sub-step, then one
:func:`app.dynamics.panels.lab_values` for the panels.

An arm is computed in a tick when it runs, when a single step was asked for (:meth:`Classroom.step`)
or when it changed since its last update (``dirty``: added, or :meth:`Classroom.update`); a paused,
unchanged arm costs nothing. After the tick, outside the classroom's lock, each computed arm's
``listener(arm, values, message)`` is called with its :class:`~app.dynamics.panels.LabValues`;
``arm.last`` is then a :class:`Tick`, a snapshot of what the values are about (state, torque,
and the arm's ``revision``, which :meth:`Classroom.update` moves on whenever it sets the state:
a listener that set the state itself since can tell that a tick is stale).

With an end-effector wrench f_ext the arm obeys Mθ̈ + Cθ̇ + Fθ̇ + G = τ − Jᵀf_ext, so the values are
computed for the net joint torque τ − Jᵀf_ext (θ̈, the split of the torque and θ̇ᵀτ all include
it; ``Tick.tau_ext`` is Jᵀf_ext).

A simulation that diverges (NaN, ∞, runaway speed) is paused and put back to its last good
state, with a message in both languages; the other arms are not affected. No exception leaves
the thread: a failing group pauses its arms with the engine's message.

Pure numpy and threading: no viser, no web framework (the lab's sessions call this).
"""

from __future__ import annotations

import collections
import dataclasses
import logging
import math
import threading
import time
from collections.abc import Callable, Hashable

import numpy as np

from app.dynamics import RobotModel
from app.dynamics.panels import LabValues
from app.dynamics.simulate import FD_METHODS, INTEGRATORS
from app.i18n import Text, t

from .engine_messages import error_text
from .stepping import (
    CONTROL_FIELDS,
    STALL_SECONDS,
    ClosedChainSettings,
    EngineProcess,
    GroupJob,
    GroupResult,
    advance,
)

log = logging.getLogger(__name__)

# The notices a student sees (texts in app/texts/<lang>/classroom.yaml).
DIVERGED = Text("classroom_diverged")
ENGINE_ERROR = Text("classroom_engine_error")
ENGINE_RESTARTED = Text("classroom_engine_restarted")

ENGINE_SHARE = 0.8
"""Of each tick's wall-clock time, the share of engine CPU time the class may use (the engine
process has a core of its own; the rest is slack, so that a tick ends before the next one is
due). A group whose steps would cost more than its fair part of it does fewer steps: it runs
slower than real time, alone."""
PRIOR_STEP_SECONDS = 3.5e-4
"""s per joint: the cost of one RK4 step of a group assumed before it was measured (numpy call
overhead dominates at these sizes: ~2.1 ms for one Panda arm's step on this machine)."""

INLINE_SECONDS = 1.5e-3
"""With ``engine="auto"``: a tick whose measured cost is at most this many seconds of CPU is
computed in the classroom's own thread rather than sent to the engine process. A lone
student's Puma tick (~0.4 ms in the compiled kernels) cost the engine process ~1.8 ms of CPU
(the pipe, the pickles and a process woken from sleep 30 times a second): 4–5 % of a core."""

SHED_ABOVE, SHED_BELOW = 0.85, 0.6
"""The classroom thread's load (its loops' busy time over their period, averaged) above which it
reports :attr:`Classroom.shedding` (the lab then shows its panels at half their rate, so the
scene keeps its 30 frames a second), and below which that ends."""

_STATE_FIELDS = ("q", "qd", "t")
_EWMA = 0.3  # weight of the newest measurement in a group's cost estimate
_MAX_STACKS = 64  # cached stacked models (one per group and kind; rebuilt on a model change)


@dataclasses.dataclass(frozen=True)
class Tick:
    """What an arm's last update is about (a snapshot: the arm itself may change after).

    Attributes:
        q, qd: (n,) the state the values were computed at; t: its simulated time, s.
        tau: (n,) the controller's torque at that state; tau_ext: (n,) Jᵀf_ext, or None
            without an end-effector wrench (the values use τ − Jᵀf_ext).
        running: whether the arm is still running after this tick (False after a divergence).
        revision: the arm's revision the tick started from (see :meth:`Classroom.update`).
        steps: integration steps done in this tick (0: a paused arm's fresh values).
        restored: the arm was put back to its last good state (diverged or refused).
        index: the classroom's tick counter.
        closed: a closed chain's {"lam", "f_T", "phi"} (m,) each at q (see
            :class:`~app.stepping.GroupResult`), or None.
        needed: the steps real time asked for in this tick (``steps`` < ``needed``: the arm's
            fair share of the engine could not do them all; the rest is dropped).
        real_time: the arm's recent real-time factor (simulated s per wall-clock s, divided by
            its time scale; 1 = as asked), smoothed over about a second.
        notice: a note for the student in the arm's language (the engine was restarted), or
            None.
    """

    q: np.ndarray
    qd: np.ndarray
    t: float
    tau: np.ndarray
    tau_ext: np.ndarray | None
    running: bool
    revision: int
    steps: int
    restored: bool
    index: int
    closed: dict | None = None
    needed: int = 0
    real_time: float = 1.0
    notice: str | None = None


@dataclasses.dataclass
class Arm:
    """One student's simulation. Change it only through :meth:`Classroom.update`.

    Attributes:
        model: the student's (possibly edited) robot; control_model: the controller's model
            (for gravity compensation and computed torque; default: ``model``).
        q, qd: (n,) state; t: simulated time, s.
        running: advancing or paused. dt: integration step, s. method: "rk4" or
            "semi_implicit_euler". fd_method: "aba" or "mass_matrix". time_scale: simulated
            seconds per wall-clock second.
        control: per-joint arrays of :class:`ControlLaw` (tau_ff, K_p, K_d, offset, amplitude,
            omega, phase) and the flags gravity_comp, computed_torque.
        f_ext: (6,) end-effector wrench (world axes, at the end-effector origin; the wrench
            the end effector applies on its environment) or None. x: (n,) the fixed vector of
            the xᵀNx plot.
        listener: called in the classroom thread after each update with (arm, values, message).
        revision: moved on by every :meth:`Classroom.update` that sets q, qd or t.
        pending_steps: single steps asked for while paused (:meth:`Classroom.step`).
        last: the :class:`Tick` of the last update.
        closed_chain: how a closed-chain robot is stepped (:class:`~app.stepping.ClosedChainSettings`),
            None for an open chain.
        real_time: the real-time factor of its recent ticks (see :attr:`Tick.real_time`).
    """

    model: RobotModel
    q: np.ndarray
    qd: np.ndarray
    t: float = 0.0
    running: bool = False
    dt: float = 0.005
    method: str = "rk4"
    fd_method: str = "aba"
    time_scale: float = 1.0
    control: dict = dataclasses.field(default_factory=dict)
    gravity_comp: float = 0.0
    computed_torque: float = 0.0
    control_model: RobotModel | None = None
    f_ext: np.ndarray | None = None
    x: np.ndarray | None = None
    listener: Callable | None = None
    language: str = "pt"
    revision: int = 0
    pending_steps: int = 0
    last: Tick | None = None
    key: Hashable = None
    closed_chain: ClosedChainSettings | None = None
    real_time: float = 1.0
    _dirty: bool = True

    def __post_init__(self):
        n = self.model.n
        self.q = np.array(self.q, dtype=float).reshape(n)
        self.qd = np.array(self.qd, dtype=float).reshape(n)
        if self.x is None:
            self.x = np.random.default_rng(0).standard_normal(n)
        for f in CONTROL_FIELDS:
            self.control[f] = np.broadcast_to(
                np.asarray(self.control.get(f, 0.0), float), (n,)
            ).copy()
        if self.f_ext is not None:
            self.f_ext = np.array(self.f_ext, dtype=float).reshape(6)
        _check_settings(self.method, self.fd_method, self.dt, self.time_scale)


def _check_settings(method: str, fd_method: str, dt: float, time_scale: float) -> None:
    if method not in INTEGRATORS or fd_method not in FD_METHODS:
        raise ValueError(f"unknown integrator {method!r} or forward dynamics {fd_method!r}")
    if not (np.isfinite(dt) and dt > 0 and np.isfinite(time_scale) and time_scale >= 0):
        raise ValueError("dt must be > 0 s and the time scale ≥ 0")


class _Inline:
    """The engine in the classroom's own thread (tests, headless use)."""

    restarts = 0
    stalls = 0

    def start(self) -> None:
        pass

    def submit(self, jobs: list[GroupJob], stacks: dict):
        return jobs, stacks

    def result(self, pending, timeout=None):
        jobs, stacks = pending
        return [advance(job, stacks) for job in jobs]

    def shutdown(self) -> None:
        pass


@dataclasses.dataclass
class _Group:
    arms: list[Arm]
    revisions: list[int]
    job: GroupJob
    needed: int = 0
    kind: tuple = ()


class Classroom:
    """Steps every registered arm at ``rate`` updates per second, batched by robot.

    Use :meth:`tick` directly (tests, headless) or :meth:`start` a daemon thread that calls it.

    Steps follow one clock for the whole class: a running arm with step dt and time scale s does
    ⌊c₁ s / dt⌋ − ⌊c₀ s / dt⌋ steps in a tick that moves the class clock from c₀ to c₁ (wall-clock
    seconds), so arms with the same dt and time scale always do the same number of steps and
    stay in one group, whenever they were started.

    **Fair share.** The engine may spend :data:`ENGINE_SHARE` of each tick's wall-clock time on
    the class. Each group's CPU cost per step and of its values is measured on every tick (in
    the engine); the time is shared among the groups by max-min fairness weighted by their number of
    arms (a group that needs less than its share leaves the rest to the others), and a group
    whose steps would cost more than it got does fewer steps: that student's simulation runs
    slower than real time (its :attr:`Tick.real_time` < 1 says by how much) and nobody else's
    does. Steps that do not fit are dropped, never owed.

    **Watchdog.** With an engine process, a tick whose results are more than
    :data:`~app.stepping.STALL_SECONDS` late (the process was stopped, hung or starved) kills that
    process; a new one computes the tick, the class goes on, each arm's next tick carries a
    notice (:data:`ENGINE_RESTARTED`) and the log says so.

    ``engine="process"`` runs the numpy work in a separate process (:class:`app.stepping.EngineProcess`):
    the classroom's thread waits for it without holding Python's interpreter lock, and its
    thread overlaps the two: while the engine computes tick k + 1, the listeners of tick k run
    (they build and send the students' updates). ``engine="inline"`` (the default) computes in
    the calling thread. ``engine="auto"`` (the served lab's) uses the process for every tick
    but the cheap ones: a tick of open chains stepped by the ABA whose groups were all measured
    and cost at most :data:`INLINE_SECONDS` in all is computed in the classroom's thread (a
    few students; the watchdog is for the process's ticks). All give the same numbers.

    Attributes:
        ticks: ticks done so far. clock: the class clock, s. last_tick_seconds: compute time of
            the last tick (the listeners excluded); last_listeners_seconds: time its listeners
            took; last_groups: the sizes of the groups computed in the last tick;
            last_inline: whether the last tick submitted was computed in this process.
        load: the thread's loops' busy time over their period (moving average);
            shedding: the load went over :data:`SHED_ABOVE` and has not come back under
            :data:`SHED_BELOW` (the lab slows its panels meanwhile).
        loop_times: (waited for the engine, busy) s of the thread's last 300 loops
            (``bench/lab_load.py`` prints them; the loop's period is 1/rate).
    """

    def __init__(
        self,
        rate: float = 30.0,
        max_steps_per_tick: int = 200,
        *,
        engine: str = "inline",
        engine_share: float | None = ENGINE_SHARE,
        stall_seconds: float = STALL_SECONDS,
    ):
        if engine not in ("inline", "process", "auto"):
            raise ValueError(f"engine must be 'inline', 'process' or 'auto', not {engine!r}")
        if engine_share is not None and not 0 < engine_share <= 1:
            raise ValueError("engine_share must be in (0, 1] (or None: no budget)")
        self.rate = float(rate)
        self.max_steps = int(max_steps_per_tick)
        self.engine_share = engine_share
        self.stall_seconds = float(stall_seconds)
        self._costs: dict[tuple, tuple[float, float]] = {}  # kind → (s per step, s of values)
        self._notice_pending = False
        self.engine = engine
        self._engine = _Inline() if engine == "inline" else EngineProcess()
        self._local = _Inline()  # the cheap ticks of engine="auto"
        self._arms: dict[Hashable, Arm] = {}
        self._lock = threading.RLock()
        self._stacks: dict[tuple, tuple[tuple[RobotModel, ...], RobotModel]] = {}
        self._tokens: dict[int, tuple[RobotModel, int]] = {}
        self._next_token = 0
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self.ticks = 0
        self.clock = 0.0
        self.last_groups: list[int] = []
        self.last_inline = False
        self.load = 0.0
        self.shedding = False
        self.last_tick_seconds = 0.0
        self.last_listeners_seconds = 0.0
        self.loop_times: collections.deque = collections.deque(maxlen=300)

    # ------------------------------------------------------------------ registry
    def add(self, key: Hashable, arm: Arm) -> Arm:
        with self._lock:
            arm.key = key
            self._arms[key] = arm
        return arm

    def remove(self, key: Hashable) -> None:
        with self._lock:
            self._arms.pop(key, None)
            self._stacks.clear()

    def arm(self, key: Hashable) -> Arm:
        return self._arms[key]

    def __contains__(self, key: Hashable) -> bool:
        return key in self._arms

    def __len__(self) -> int:
        return len(self._arms)

    def update(self, key: Hashable, **changes) -> Arm:
        """Change an arm's fields atomically (e.g. ``model=edited``, ``running=True``).

        Setting q, qd or t also makes that state the arm's last good one and moves the arm's
        ``revision`` on (a tick in flight then leaves the arm's state alone). Any change makes
        the arm compute (and call its listener) in the next tick even when paused.

        Raises:
            ValueError: an unknown integrator or forward-dynamics method, dt ≤ 0, a negative
                time scale, or a state of the wrong size (the arm is not changed).
            KeyError: no arm ``key``.
        """
        with self._lock:
            arm = self._arms[key]
            n = (changes.get("model") or arm.model).n
            _check_settings(
                changes.get("method", arm.method),
                changes.get("fd_method", arm.fd_method),
                float(changes.get("dt", arm.dt)),
                float(changes.get("time_scale", arm.time_scale)),
            )
            state = {}
            for name in ("q", "qd"):
                if name in changes:
                    state[name] = np.array(changes[name], dtype=float).reshape(n)
            for name, value in changes.items():
                if name == "control":
                    for f, v in value.items():
                        if f not in CONTROL_FIELDS:
                            raise ValueError(f"unknown control field {f!r}")
                        arm.control[f] = np.broadcast_to(np.asarray(v, float), (n,)).copy()
                elif name in state:
                    setattr(arm, name, state[name])
                elif name == "f_ext":
                    arm.f_ext = None if value is None else np.array(value, float).reshape(6)
                elif name == "t":
                    arm.t = float(value)
                else:
                    setattr(arm, name, value)
            if any(name in changes for name in _STATE_FIELDS):
                arm.revision += 1
            arm._dirty = True
            return arm

    def step(self, key: Hashable, count: int = 1) -> None:
        """Ask a paused arm for ``count`` single steps of its dt, done in the next tick."""
        with self._lock:
            arm = self._arms[key]
            arm.pending_steps += int(count)
            arm._dirty = True

    def values(self, key: Hashable) -> tuple[Tick, LabValues]:
        """The values of arm ``key`` at its current state, as a tick would compute them
        (computed here, in the caller's thread)."""
        with self._lock:
            arm = self._arms[key]
            stacks: dict = {}
            job = self._job([arm], stacks, 0, arm.dt, arm.method, arm.fd_method)
            revision = arm.revision
        result = advance(job, stacks)
        if isinstance(result.error, ValueError):
            raise result.error
        if result.error is not None:
            raise ValueError(result.error)
        tick = self._tick_of(arm, result, 0, 0, revision, restored=False)
        return tick, _row(result.values, 0)

    # ------------------------------------------------------------------ stepping
    def _stacked(self, arms: list[Arm], which: str) -> RobotModel:
        models = tuple(a.model if which == "model" else (a.control_model or a.model) for a in arms)
        if len(models) == 1:
            return models[0]
        key = (which, *(id(m) for m in models))
        cached = self._stacks.get(key)
        # Ids can be reused once a model is freed: the cache keeps the models and checks them.
        if cached is not None and all(a is b for a, b in zip(cached[0], models, strict=True)):
            return cached[1]
        if len(self._stacks) >= _MAX_STACKS:
            self._stacks.clear()
        stacked = RobotModel.stack(models)
        self._stacks[key] = (models, stacked)
        return stacked

    def _token(self, model: RobotModel, stacks: dict) -> int:
        """The engine's name for ``model`` (kept while the model lives in the stack cache)."""
        known = self._tokens.get(id(model))
        if known is None or known[0] is not model:
            if len(self._tokens) >= 8 * _MAX_STACKS:
                self._tokens.clear()
            self._next_token += 1
            known = self._tokens[id(model)] = (model, self._next_token)
        stacks[known[1]] = model
        return known[1]

    def _job(self, arms: list[Arm], stacks: dict, steps, dt, method, fd_method) -> GroupJob:
        needs_model = any(a.gravity_comp or a.computed_torque for a in arms)
        control_token = None
        if needs_model:
            control_token = self._token(self._stacked(arms, "control"), stacks)
        has_force = arms[0].f_ext is not None
        return GroupJob(
            model_token=self._token(self._stacked(arms, "model"), stacks),
            control_token=control_token,
            models={},
            q=np.array([a.q for a in arms]),
            qd=np.array([a.qd for a in arms]),
            t=np.array([a.t for a in arms]),
            control={f: np.array([a.control[f] for a in arms]) for f in CONTROL_FIELDS},
            gravity_comp=np.array([float(a.gravity_comp) for a in arms]),
            computed_torque=np.array([float(a.computed_torque) for a in arms]),
            f_ext=np.array([a.f_ext for a in arms]) if has_force else None,
            x=np.array([a.x for a in arms]),
            steps=int(steps),
            dt=float(dt),
            method=method,
            fd_method=fd_method,
            closed_chain=arms[0].closed_chain,
        )

    def _groups(self, wall_dt: float) -> dict[tuple, list[Arm]]:
        groups: dict[tuple, list[Arm]] = {}
        c0, c1 = self.clock, self.clock + wall_dt
        self.clock = c1
        for arm in self._arms.values():
            if arm.running:
                rate = arm.time_scale / arm.dt
                steps = math.floor(c1 * rate + 1e-9) - math.floor(c0 * rate + 1e-9)
            elif arm.pending_steps:
                steps = min(arm.pending_steps, self.max_steps)
                arm.pending_steps -= steps
            else:
                steps = 0
            if steps == 0 and not arm._dirty:
                continue  # nothing new to show
            m = arm.model
            g = (
                m.name,
                m.joint_names,
                m.gravity.tobytes(),
                steps,
                arm.dt,
                arm.method,
                arm.fd_method,
                arm.f_ext is None,
                arm.closed_chain,
            )
            groups.setdefault(g, []).append(arm)
        return groups

    # ------------------------------------------------------------------ fair share
    @staticmethod
    def _kind(arms: list[Arm], method: str, fd_method: str) -> tuple:
        """What a group's cost depends on (not dt, not its number of steps)."""
        a = arms[0]
        m = a.model
        controlled = any(x.gravity_comp or x.computed_torque for x in arms)
        return (
            m.name,
            m.n,
            len(arms),
            method,
            fd_method,
            a.f_ext is None,
            a.closed_chain,
            controlled,
        )

    def _cost(self, kind: tuple) -> tuple[float, float]:
        """(s per step, s of the values) of a group of this kind: measured, or estimated from
        the same robot's groups of another size (scaled up, never down), or a prior."""
        known = self._costs.get(kind)
        if known is not None:
            return known
        size = kind[2]
        similar = [
            (k[2], c) for k, c in self._costs.items() if k[:2] == kind[:2] and k[3:] == kind[3:]
        ]
        if similar:
            k0, (step, values) = min(similar, key=lambda x: abs(x[0] - size))
            scale = max(1.0, size / k0)
            return step * scale, values * scale
        prior = PRIOR_STEP_SECONDS * kind[1] * (3.0 if kind[6] is not None else 1.0)
        return prior, prior

    def _budget(self, groups: list[_Group], wall_dt: float | None) -> None:
        """Set each group's steps within the engine's share of this tick (see the class
        docstring): max-min fair, weighted by arms; at least one step for a group that needs
        any; never more than ``max_steps``."""
        for g in groups:
            g.job.steps = min(g.needed, self.max_steps)
        if self.engine_share is None or wall_dt is None:
            return
        total = self.engine_share * wall_dt
        costs = [self._cost(g.kind) for g in groups]
        total -= sum(values for _, values in costs)  # the values are computed in any case
        total = max(total, 0.2 * self.engine_share * wall_dt)
        wanting = sorted(
            (i for i, g in enumerate(groups) if g.job.steps > 0),
            key=lambda i: groups[i].job.steps * costs[i][0] / len(groups[i].arms),
        )
        weight = sum(len(groups[i].arms) for i in wanting)
        for i in wanting:
            g, per_step = groups[i], max(costs[i][0], 1e-7)
            share = total * len(g.arms) / weight
            steps = max(1, min(g.job.steps, int(share / per_step)))
            g.job.steps = steps
            total -= steps * per_step
            weight -= len(g.arms)

    def _measured(self, group: _Group, result) -> None:
        step, values = result.step_seconds, result.value_seconds
        old = self._costs.get(group.kind)
        per_step = step / group.job.steps if group.job.steps else None
        if old is None:
            prior = self._cost(group.kind)
            new = (per_step if per_step is not None else prior[0], values)
        else:
            new = (
                old[0] if per_step is None else (1 - _EWMA) * old[0] + _EWMA * per_step,
                (1 - _EWMA) * old[1] + _EWMA * values,
            )
        if len(self._costs) >= 4 * _MAX_STACKS and group.kind not in self._costs:
            self._costs.clear()
        self._costs[group.kind] = new

    def _prepare(self, wall_dt: float, fair: bool = True) -> tuple[list[_Group], dict]:
        """The jobs of the next tick (under the lock): the arms' states are read now."""
        with self._lock:
            self.ticks += 1
            stacks: dict = {}
            out = []
            for (*_, steps, dt, method, fd_method, _, _), arms in self._groups(wall_dt).items():
                for arm in arms:
                    arm._dirty = False  # a change from now on is computed in the next tick
                job = self._job(arms, stacks, steps, dt, method, fd_method)
                kind = self._kind(arms, method, fd_method)
                out.append(_Group(arms, [a.revision for a in arms], job, steps, kind))
            self._budget(out, wall_dt if fair else None)
            self.last_groups = [len(g.arms) for g in out]
            return out, stacks

    def _apply(self, groups: list[_Group], results, index: int) -> list[tuple]:
        """Write the results into the arms (under the lock); the listeners' calls to make.

        An arm whose state the student set meanwhile (its revision moved on) keeps that state;
        its listener still gets the tick, which it can tell is stale."""
        notes = []
        notice = self._notice_pending
        self._notice_pending = False
        with self._lock:
            for group, result in zip(groups, results, strict=True):
                if result.error is None:
                    self._measured(group, result)
                done, needed = group.job.steps, group.needed
                for i, arm in enumerate(group.arms):
                    if self._arms.get(arm.key) is not arm:
                        continue  # removed meanwhile
                    fresh = arm.revision == group.revisions[i]
                    message = None
                    if result.error is not None:
                        reason = error_text(result.error, arm.language)
                        message = t("classroom_engine_error", arm.language, reason=reason)
                    elif result.diverged[i]:
                        message = t("classroom_diverged", arm.language)
                    if fresh:
                        arm.q, arm.qd = result.q[i].copy(), result.qd[i].copy()
                        arm.t = float(result.t[i])
                        if message is not None:
                            arm.running = False
                            arm.pending_steps = 0
                    restored = message is not None
                    if arm.running and needed > 0:
                        arm.real_time += 0.1 * (done / needed - arm.real_time)
                    elif not arm.running:
                        arm.real_time = 1.0
                    arm.last = self._tick_of(
                        arm,
                        result,
                        i,
                        group.job.steps,
                        group.revisions[i],
                        restored,
                        index,
                        needed=needed,
                        notice=t("classroom_engine_restarted", arm.language) if notice else None,
                    )
                    if arm.listener is not None:
                        values = None if result.values is None else _row(result.values, i)
                        notes.append((arm, values, message))
        return notes

    def _tick_of(
        self, arm, result, i, steps, revision, restored, index=None, needed=0, notice=None
    ) -> Tick:
        return Tick(
            q=result.q[i].copy(),
            qd=result.qd[i].copy(),
            t=float(result.t[i]),
            tau=None if result.tau is None else np.array(result.tau[i]),
            tau_ext=None if result.tau_ext is None else np.array(result.tau_ext[i]),
            running=arm.running,
            revision=revision,
            steps=steps,
            restored=restored,
            index=self.ticks if index is None else index,
            closed=None
            if result.closed is None
            else {k: np.array(v[i]) for k, v in result.closed.items()},
            needed=needed,
            real_time=arm.real_time,
            notice=notice,
        )

    def _notify(self, notes: list[tuple]) -> None:
        t0 = time.perf_counter()
        for arm, values, message in notes:
            try:
                arm.listener(arm, values, message)
            except Exception:  # a listener's failure must not stop the class
                log.exception("classroom: a listener failed")
        self.last_listeners_seconds = time.perf_counter() - t0

    def _cheap(self, groups: list[_Group]) -> bool:
        """Whether this tick is computed here under ``engine="auto"`` (see the class docstring)."""
        if self.engine != "auto":
            return False
        total = 0.0
        for g in groups:
            job = g.job
            if job.closed_chain is not None or job.fd_method != "aba" or g.kind not in self._costs:
                return False
            per_step, values = self._costs[g.kind]
            total += job.steps * per_step + values
        return total <= INLINE_SECONDS

    def _submit(self, groups: list[_Group], stacks: dict):
        """(engine, handle): this tick's jobs handed to the engine that computes them."""
        self.last_inline = self._cheap(groups)
        engine = self._local if self.last_inline else self._engine
        return engine, engine.submit([g.job for g in groups], stacks)

    def _result(self, submitted, groups, timeout: float | None = None):
        engine, pending = submitted
        stalls = engine.stalls
        try:
            results = engine.result(pending, timeout)
        except Exception as e:  # the engine process failed for good: pause these arms
            log.exception("classroom: the engine failed")
            results = [_failed(g.job, f"{type(e).__name__}: {e}") for g in groups]
        if engine.stalls != stalls:
            self._notice_pending = True  # the students are told in their next tick
        return results

    def tick(self, wall_dt: float | None = None, *, fair: bool = False) -> None:
        """Advance every running arm by ``wall_dt`` wall-clock seconds (default 1/rate) and
        send every computed arm its update (the listeners run after the lock is released).

        Every step asked for is done (tests, headless use) unless ``fair``: then the engine's
        share of ``wall_dt`` is shared among the groups as the thread does (see the class
        docstring)."""
        wall_dt = 1.0 / self.rate if wall_dt is None else wall_dt
        t0 = time.perf_counter()
        groups, stacks = self._prepare(wall_dt, fair)
        index = self.ticks
        results = self._result(self._submit(groups, stacks), groups)
        notes = self._apply(groups, results, index)
        self.last_tick_seconds = time.perf_counter() - t0
        self._notify(notes)

    # ------------------------------------------------------------------ thread
    def start(self) -> None:
        """Tick in a daemon thread at ``rate`` until :meth:`stop` (starting the engine
        process first, when there is one)."""
        if self._thread is not None:
            return
        self._engine.start()
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="classroom", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        """The loop: tick k + 1 is computed (by the engine) while tick k's listeners run."""
        period = 1.0 / self.rate
        last = time.perf_counter()
        pending = None
        while not self._stop.is_set():
            begin = time.perf_counter()
            notes = []
            if pending is not None:
                groups, index, handle, t_sent = pending
                due = t_sent + period + self.stall_seconds  # the watchdog's deadline
                results = self._result(handle, groups, due - time.perf_counter())
                waited = time.perf_counter() - begin
                notes = self._apply(groups, results, index)
                self.last_tick_seconds = time.perf_counter() - t_sent
            else:
                waited = 0.0
            now = time.perf_counter()
            groups, stacks = self._prepare(min(now - last, 4 * period))
            last = now
            handle = self._submit(groups, stacks)
            pending = (groups, self.ticks, handle, now)
            self._notify(notes)
            busy = time.perf_counter() - begin
            self.loop_times.append((waited, busy))
            self.note_load(busy / period)
            self._stop.wait(max(0.0, period - busy))

    def note_load(self, busy_fraction: float) -> None:
        """One loop's busy time over its period: the moving average :attr:`load` and, with
        hysteresis, :attr:`shedding`."""
        self.load += 0.2 * (busy_fraction - self.load)
        if self.load > SHED_ABOVE:
            self.shedding = True
        elif self.load < SHED_BELOW:
            self.shedding = False

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
            self._thread = None
        self._engine.shutdown()

    @property
    def running(self) -> bool:
        """Whether the ticking thread is alive."""
        return self._thread is not None and self._thread.is_alive()


def _failed(job: GroupJob, reason: str) -> GroupResult:
    B = len(job.q)
    return GroupResult(job.q.copy(), job.qd.copy(), job.t.copy(), np.zeros(B, bool), reason)


def _row(values: LabValues, i: int) -> LabValues:
    """Arm i's values out of a group's batched ones."""
    return dataclasses.replace(
        values,
        **{f.name: np.asarray(getattr(values, f.name))[i] for f in dataclasses.fields(values)},
    )
