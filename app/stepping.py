"""One group of arms advanced together: a pure function of arrays, for the classroom.

:class:`~app.classroom.Classroom` turns each group of arms (same robot, same integrator settings,
same number of steps in this tick) into a :class:`GroupJob`, and :func:`advance` returns a
:class:`GroupResult`: the new states, which arms diverged, and every panel's values at the new
states. Nothing here knows about sessions, locks or threads, so the jobs of a tick can run in the
classroom's own thread or in a separate engine process (:class:`EngineProcess`), which takes the
numpy work off the process that serves the students' pages.

Models travel to the engine process once: a job names its stacked models by a token, and carries
the models themselves only when the process may not have them yet (``models``); the process keeps
the last :data:`CACHE_SIZE` it was sent and answers :class:`MissingModelsError` for an unknown token,
which makes the classroom send the job again with its models.

An arm has diverged when its state is not finite, its speed or position is absurd
(:func:`app.dynamics.simulate.diverged`) or its kinetic energy has run away (more than
:data:`MAX_KINETIC` J at the end of a tick). A diverged arm is left out of the remaining steps
and put back to the state it started the tick from (the classroom's "last good state").

Pure numpy and ``app.dynamics``: no viser, no web framework.
"""

from __future__ import annotations

import dataclasses
import logging
import multiprocessing as mp
import pickle
import time
import traceback
from collections import OrderedDict

import numpy as np

from app.dynamics import DynamicsError, RobotModel
from app.dynamics.closed_chain import (
    ClosedChainSpec,
    closed_chain_steps_batch,
    constrained_dynamics_batch,
    slides_rail_system,
)
from app.dynamics.control import ControlLaw
from app.dynamics.panels import LabValues, lab_values
from app.dynamics.rnea import jacobian_transpose_times
from app.dynamics.simulate import diverged, step
from app.jobs import worker_init

CONTROL_FIELDS = ("tau_ff", "K_p", "K_d", "offset", "amplitude", "omega", "phase")
MAX_KINETIC = 1e6
"""J: a kinetic energy above this at the end of a tick is a runaway simulation (a lab arm
moving at a few rad/s has well under 1 kJ)."""
CACHE_SIZE = 256
STALL_SECONDS = 2.0
"""s: an engine process that has not answered a tick this long after it was due is stalled
(stopped, hung or starved): it is killed and a new one takes the tick (see
:meth:`EngineProcess.result`)."""

log = logging.getLogger(__name__)


@dataclasses.dataclass
class GroupJob:
    """B arms of one robot to advance ``steps`` steps of ``dt`` s together.

    Attributes:
        model_token, control_token: the tokens of the stacked model and of the controllers'
            stacked model (None: no controller needs a model).
        models: {token: model} for the tokens the engine may not have (empty: it has them).
        q, qd: (B, n) states at the start; t: (B,) each arm's clock, s.
        control: {field: (B, n)} of :class:`~app.dynamics.control.ControlLaw`;
            gravity_comp, computed_torque: (B,).
        f_ext: (B, 6) end-effector wrenches or None; x: (B, n) each arm's xᵀNx vector.
        steps, dt, method, fd_method: the integration.
    """

    model_token: int
    control_token: int | None
    models: dict
    q: np.ndarray
    qd: np.ndarray
    t: np.ndarray
    control: dict
    gravity_comp: np.ndarray
    computed_torque: np.ndarray
    f_ext: np.ndarray | None
    x: np.ndarray
    steps: int
    dt: float
    method: str
    fd_method: str
    closed_chain: ClosedChainSettings | None = None


@dataclasses.dataclass(frozen=True)
class ClosedChainSettings:
    """How the arms of a closed-chain robot are stepped (SYLLABUS §16).

    Attributes:
        spec: the loop closure (:class:`~app.dynamics.closed_chain.ClosedChainSpec`).
        baumgarte: (α, β) s⁻¹ of φ̈ + 2αφ̇ + β²φ = 0; (0, 0) off.
        project: move (θ, θ̇) back onto φ = 0, Aθ̇ = 0 at the end of every tick (the
            Baumgarte term holds the drift within the tick; projecting after every step costs
            ~20 % more engine time, ``bench/recursion.py``).
        load: "separate" (the carriage its own body m_c) or "arm" (its mass carried by the
            arm's tip): only how f_T is reported (slides 72–73); the motion is the same.
    """

    spec: ClosedChainSpec
    baumgarte: tuple[float, float] = (10.0, 10.0)
    project: bool = True
    load: str = "separate"


@dataclasses.dataclass
class GroupResult:
    """What :func:`advance` returns for a :class:`GroupJob` (B arms).

    Attributes:
        q, qd, t: the states at the end (a diverged arm: its state at the start).
        diverged: (B,) bool; error: the engine's refusal of the group, a coded
            :class:`~app.dynamics.DynamicsError` (it crosses the process boundary with its code
            and fields) or the message of another ``ValueError`` (then every arm is back at its
            start and there are no values).
        tau: (B, n) the controllers' torque at the end states; tau_ext: (B, n) Jᵀf_ext or None.
        values: the panels' :class:`~app.dynamics.panels.LabValues`, batched (B, …).
        closed: for a closed chain, {"lam": (B, m) λ (carriage on arm), "f_T": (B, m) the
            slides' f_T for the job's load, "phi": (B, m) φ} at the end states; else None.
        step_seconds, value_seconds: the engine's CPU time (its thread's, not the wall clock:
            a busy machine that preempts the engine does not inflate it) spent integrating the
            job's steps and computing the values at the end states (the
            classroom's fair share of the engine is budgeted with them).
    """

    q: np.ndarray
    qd: np.ndarray
    t: np.ndarray
    diverged: np.ndarray
    error: DynamicsError | str | None = None
    tau: np.ndarray | None = None
    tau_ext: np.ndarray | None = None
    values: LabValues | None = None
    closed: dict | None = None
    step_seconds: float = 0.0
    value_seconds: float = 0.0


class MissingModelsError(Exception):
    """The engine process does not have a model a job names (send the models again)."""


def _law(job: GroupJob, keep, control_model: RobotModel | None) -> ControlLaw:
    fields = {f: job.control[f][keep] for f in CONTROL_FIELDS}
    return ControlLaw(
        **fields,
        gravity_comp=job.gravity_comp[keep],
        computed_torque=job.computed_torque[keep],
        model=None if control_model is None else _take(control_model, keep),
    )


def _take(model: RobotModel, keep) -> RobotModel:
    if model.param_batch is None or len(keep) == model.param_batch:
        return model
    return model.take(keep)


def values_at(model, control_model, job: GroupJob, q, qd, t):
    """(τ, Jᵀf_ext or None, LabValues) for all B arms of ``job`` at (q, qd, t)."""
    everyone = np.arange(len(q))
    tau = _law(job, everyone, control_model)(q, qd, t)
    tau_ext = None
    if job.f_ext is not None:
        tau_ext = jacobian_transpose_times(model, q, job.f_ext)
    net = tau if tau_ext is None else tau - tau_ext
    return tau, tau_ext, lab_values(model, q, qd, net, job.x)


def advance(job: GroupJob, models: dict) -> GroupResult:
    """Advance the arms of ``job`` (its models looked up in ``models`` by token)."""
    model = models[job.model_token]
    control_model = None if job.control_token is None else models[job.control_token]
    q0, qd0, t0 = job.q, job.qd, job.t
    B = len(q0)
    bad = np.zeros(B, bool)
    started = time.thread_time()
    try:
        q, qd, t = q0.copy(), qd0.copy(), t0.copy()
        live = np.arange(B)  # the arms still moving
        sub, law = model, _law(job, live, control_model)
        f_ext = job.f_ext
        if job.closed_chain is not None:
            bad = _advance_closed(job, model, control_model, q, qd, t)
            live = np.arange(0)  # done: skip the open-chain loop
        if len(live) and job.fd_method == "aba":  # one compiled call for the whole tick
            q, qd, t, gone = law.steps(
                model, q0, qd0, t0, job.dt, job.steps, method=job.method, f_ext=f_ext
            )
            bad |= gone
            live = np.arange(0)
        with np.errstate(all="ignore"):  # a diverging arm's NaNs are handled below
            for _ in range(job.steps if len(live) else 0):  # θ̈ by solving M (a lesson's choice)
                Q, QD, _ = step(
                    sub,
                    q[live],
                    qd[live],
                    job.dt,
                    law,
                    t=t[live],
                    method=job.method,
                    fd_method=job.fd_method,
                    f_ext=None if f_ext is None else f_ext[live],
                )
                q[live], qd[live], t[live] = Q, QD, t[live] + job.dt
                gone = diverged(Q, QD)
                if gone.any():
                    bad[live[gone]] = True
                    live = live[~gone]
                    if not len(live):
                        break
                    sub, law = _take(model, live), _law(job, live, control_model)
        stepped = time.thread_time()
        for _ in range(2):  # the values; then again if an arm's energy ran away
            q[bad], qd[bad], t[bad] = q0[bad], qd0[bad], t0[bad]
            with np.errstate(all="ignore"):
                tau, tau_ext, values = values_at(model, control_model, job, q, qd, t)
            runaway = ~bad & ~(np.asarray(values.K) <= MAX_KINETIC)  # NaN K runs away too
            if not runaway.any():
                break
            bad |= runaway
        closed = None if job.closed_chain is None else _closed_values(job, model, q, qd, tau)
        done = time.thread_time()
        return GroupResult(
            q,
            qd,
            t,
            bad,
            None,
            tau,
            tau_ext,
            values,
            closed,
            stepped - started,
            done - stepped,
        )
    except ValueError as e:  # the engine's errors (DynamicsError is one)
        spent = time.thread_time() - started
        error = e if isinstance(e, DynamicsError) else str(e)
        return GroupResult(
            q0.copy(), qd0.copy(), t0.copy(), np.zeros(B, bool), error, step_seconds=spent
        )


def _advance_closed(job: GroupJob, model, control_model, q, qd, t) -> np.ndarray:
    """Step all the arms of a closed-chain job together (in place); (B,) diverged."""
    cc = job.closed_chain
    law = _law(job, np.arange(len(q)), control_model)
    f_ext = job.f_ext

    def torque(Q, QD, T):
        tau = law(Q, QD, T)
        if f_ext is not None:
            tau = tau - jacobian_transpose_times(model, Q, f_ext)
        return tau

    Q, QD, bad = closed_chain_steps_batch(
        model,
        cc.spec,
        q,
        qd,
        job.dt,
        job.steps,
        torque,
        t=t,
        baumgarte=cc.baumgarte,
        project=cc.project,
        project_every=job.steps,  # once per tick: the drift within a tick is Baumgarte's to hold
    )
    q[:], qd[:] = Q, QD
    t[~bad] += job.steps * job.dt
    return bad


def _closed_values(job: GroupJob, model, q, qd, tau) -> dict:
    """λ, the slides' f_T and φ of every arm at its end state (NaN where not computable).

    With the load separate f_T = −λ (Newton's third law; ``slides_rail_system`` gives the same,
    tests/test_closed_chain.py); with the load in the arm the slides' system is solved per arm.
    """
    cc = job.closed_chain
    net = tau if job.f_ext is None else tau - jacobian_transpose_times(model, q, job.f_ext)
    m = cc.spec.m
    nan = np.full((len(q), m), np.nan)
    try:
        with np.errstate(all="ignore"):
            _, lam, phi, _, _ = constrained_dynamics_batch(model, cc.spec, q, qd, net, (0.0, 0.0))
    except (ValueError, np.linalg.LinAlgError):
        return {"lam": nan, "f_T": nan.copy(), "phi": nan.copy()}
    f_T = -lam
    if cc.load == "arm":
        f_T = nan.copy()
        for i in range(len(q)):
            m_i = model.unstack(i) if model.param_batch is not None else model
            try:
                f_T[i] = slides_rail_system(m_i, cc.spec, q[i], qd[i], net[i], load="arm").f_T
            except (ValueError, np.linalg.LinAlgError):
                pass
    return {"lam": lam, "f_T": f_T, "phi": phi}


# ---------------------------------------------------------------------- the engine process
_CACHE: OrderedDict = OrderedDict()


def _remember(models: dict) -> None:
    for token, model in models.items():
        _CACHE[token] = model
        _CACHE.move_to_end(token)
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)


def advance_all(jobs: list[GroupJob]) -> list[GroupResult]:
    """Every job of one tick (in the engine process: with its model cache)."""
    for job in jobs:
        _remember(job.models)
    tokens = {j.model_token for j in jobs} | {j.control_token for j in jobs} - {None}
    if any(token not in _CACHE for token in tokens):
        raise MissingModelsError
    for token in tokens:
        _CACHE.move_to_end(token)
    return [advance(job, _CACHE) for job in jobs]


def _engine_main(conn) -> None:
    """The engine process: one tick's jobs in, their results out, over one pipe, until the
    pipe closes (the classroom stopped or its process died)."""
    worker_init()
    while True:
        try:
            data = conn.recv_bytes()
        except (EOFError, OSError):
            return
        try:
            answer = ("ok", advance_all(pickle.loads(data)))
        except MissingModelsError:
            answer = ("missing", None)
        except Exception:  # a bug: reported to the classroom, the process goes on
            answer = ("error", traceback.format_exc())
        try:
            conn.send_bytes(pickle.dumps(answer, protocol=pickle.HIGHEST_PROTOCOL))
        except (BrokenPipeError, OSError):
            return


class EngineDiedError(Exception):
    """The engine process ended or its pipe broke (a new one is started)."""


class EngineProcess:
    """A separate process for the classroom's numpy work (restarted if it dies or stalls).

    :meth:`submit` sends one tick's jobs down a pipe; :meth:`result` waits for their results
    without holding Python's interpreter lock, so the serving process stays free for the
    students' pages meanwhile. (A pipe of its own rather than a ``ProcessPoolExecutor``: the
    executor's manager and feeder threads and its call items cost a lone student's tick about
    as much as the tick's own computation.)
    """

    def __init__(self):
        self._process = None
        self._conn = None
        self.sent: set[int] = set()  # tokens the current process was sent
        self.restarts = 0
        self.stalls = 0

    def _ensure(self):
        if self._process is None:
            ctx = mp.get_context("spawn")
            conn, child = ctx.Pipe()
            process = ctx.Process(target=_engine_main, args=(child,), name="dinamica-engine")
            process.daemon = True
            process.start()
            child.close()
            self._process, self._conn, self.sent = process, conn, set()
            self._send([])  # started and its kernels loaded (a cold cache compiles here)
            if not conn.poll(120):
                self.kill()
                raise RuntimeError("the engine process did not start in 120 s")
            self._receive()
        return self._conn

    def _send(self, jobs) -> None:
        try:
            self._conn.send_bytes(pickle.dumps(jobs, protocol=pickle.HIGHEST_PROTOCOL))
        except (BrokenPipeError, OSError) as e:
            raise EngineDiedError from e

    def _receive(self):
        try:
            kind, value = pickle.loads(self._conn.recv_bytes())
        except (EOFError, OSError) as e:
            raise EngineDiedError from e
        if kind == "missing":
            raise MissingModelsError
        if kind == "error":
            raise RuntimeError(f"the engine process failed:\n{value}")
        return value

    def start(self) -> None:
        self._ensure()

    def submit(self, jobs: list[GroupJob], stacks: dict):
        """Send one tick's jobs (``stacks`` = {token: model} of every token they name)."""
        if not jobs:
            return None
        for attempt in range(2):
            self._ensure()
            for job in jobs:
                need = {job.model_token, job.control_token} - {None} - self.sent
                job.models = {tok: stacks[tok] for tok in need}
            try:
                self._send(jobs)
                return jobs, stacks
            except EngineDiedError:  # the process died since the last tick: a new one
                self.restarts += 1
                self.shutdown()
                if attempt:
                    raise
        raise AssertionError("unreachable")

    def result(self, pending, timeout: float | None = None) -> list[GroupResult]:
        """The results of a :meth:`submit` (sent again if the process lacked a model or died).

        Args:
            timeout: s to wait for this tick before the process counts as stalled (default
                :data:`STALL_SECONDS`): a stalled process (stopped with SIGSTOP, hung, starved)
                is killed at once, logged, and a new one computes the tick (:attr:`stalls`
                counts them)."""
        if pending is None:
            return []
        jobs, stacks = pending
        wait = STALL_SECONDS if timeout is None else max(0.05, float(timeout))
        for attempt in range(3):
            try:
                if not self._conn.poll(wait):
                    raise TimeoutError
                results = self._receive()
            except MissingModelsError:
                self.sent = set()
            except TimeoutError:
                self.stalls += 1
                log.error(
                    "engine process: no answer for %.1f s (stopped or hung); killed, a new one "
                    "takes over",
                    wait,
                )
                self.kill()
                if attempt == 2:
                    raise
            except (EngineDiedError, OSError):
                self.restarts += 1
                self.shutdown()
                if attempt == 2:
                    raise
            else:
                for job in jobs:
                    self.sent |= set(job.models)
                    job.models = {}
                return results
            self.submit(jobs, stacks)
            wait = max(wait, STALL_SECONDS)
        raise RuntimeError("the engine process keeps missing its models")

    def kill(self) -> None:
        """End the engine process now (SIGKILL: a stopped or hung one too); the next
        :meth:`submit` starts a new one."""
        if self._process is None:
            return
        process, conn = self._process, self._conn
        self._process = self._conn = None
        self.sent = set()
        self.restarts += 1
        process.kill()
        process.join(timeout=10)
        conn.close()

    @property
    def pid(self) -> int | None:
        """The engine process's id (None before it started)."""
        return None if self._process is None else self._process.pid

    def shutdown(self) -> None:
        """Stop the engine process (waits for it: no process is left behind): its pipe is
        closed, so it ends by itself; one that does not end in time is killed."""
        if self._process is not None:
            process, conn = self._process, self._conn
            self._process = self._conn = None
            self.sent = set()
            conn.close()
            process.join(timeout=10)
            if process.is_alive():  # stuck: end it ourselves
                process.kill()
                process.join(timeout=5)
