"""Lab workers: the lab served from several processes behind the one address.

One interpreter runs on one core, and a live tab costs about a millisecond of it per frame
(``bench/lab_load.py``): one process keeps ~30 students at 30 frames/s, not 60. So
``python -m app`` starts ``--workers N`` lab processes (default: one per core), each with its
own viser server (loopback only), classroom, engine and connection to the store, and the app's
process (FastAPI, the relay, the teacher's room) holds no tab. The relay (:mod:`app.server`)
asks :meth:`Workers.acquire` for a worker for each new tab: the one with the fewest tabs (it
counts the sockets it relays), or, for a teacher's watch, the one where the watched student is
connected (its live state; elsewhere a watch shows what the store holds).

The teacher's room reaches the tabs through :meth:`Workers.push_step`, :meth:`~Workers.show_banner`
and :meth:`~Workers.class_changed`, the same calls as one :class:`~app.lab.server.Lab`'s: each
worker is asked over its pipe and the counts are added.

A worker that dies (killed, out of memory, a crash) is started again; its tabs' sockets close,
the browser's client reconnects through the relay to a live worker, and a student's tab comes
back to its saved state (the resume cookie). A worker whose app process is gone (its pipe
closes) stops its lab, which writes what is pending, and exits; so does one sent SIGTERM.
Ctrl+C in the terminal reaches the whole process group: the workers ignore it and are stopped
in order by the app.
"""

from __future__ import annotations

import dataclasses
import logging
import multiprocessing as mp
import os
import pickle
import threading
import time
from collections.abc import Callable
from multiprocessing.connection import wait

log = logging.getLogger(__name__)

START_TIMEOUT = 180.0
"""s a worker may take to start (imports, the compiled kernels' cache, the lessons)."""
CALL_TIMEOUT = 30.0
"""s a worker may take to answer a call of the teacher's room."""
RESTART_PAUSE = 1.0
"""s between a worker's death and its restart (a worker dying at start does not spin)."""

CALLS = ("push_step", "show_banner", "class_changed", "hosts", "tab_count")
"""What the app's process may ask a worker (nothing else is run)."""


@dataclasses.dataclass(frozen=True)
class WorkerOptions:
    """How every worker starts its lab (picklable: sent to the spawned process).

    Attributes:
        engine: the classroom's engine ("auto", "process" or "inline", see
            :class:`~app.classroom.Classroom`).
        data_dir, database: the store (see :func:`app.store.open_store`); both None: guests only.
        resume_link: a student's personal link, ``{code}`` for the resume code.
        hook: called in the worker with its :class:`~app.lab.server.Lab` once it is up, with
            ``hook_args`` after it (benchmarks: what to measure inside); None.
    """

    engine: str = "auto"
    data_dir: str | None = None
    database: str | None = None
    resume_link: str | None = None
    hook: Callable | None = None
    hook_args: tuple = ()


def _answer(lab, name: str, args: tuple, kwargs: dict):
    if name == "hosts":  # is this student's tab connected here?
        return lab.live_state(*args) is not None
    if name == "tab_count":
        return len(lab.tabs)
    return getattr(lab, name)(*args, **kwargs)


def _worker_main(conn, options: WorkerOptions) -> None:
    """A worker process: its lab until the app says stop or is gone."""
    import contextlib
    import gc
    import io
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the app stops its workers in order

    def on_sigterm(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_sigterm)
    from app.lab.server import tune_interpreter

    tune_interpreter()
    store = lab = None
    try:
        if options.data_dir is not None or options.database is not None:
            from app.store import open_store

            store = open_store(options.database, options.data_dir)
        from app.lab.server import create_lab

        with contextlib.redirect_stdout(io.StringIO()):  # viser's banner names an inner port
            lab = create_lab("127.0.0.1", 0, engine=options.engine, store=store)
        lab.resume_link = options.resume_link
        if options.hook is not None:
            options.hook(lab, *options.hook_args)
        gc.collect()
        gc.freeze()
        conn.send(("ready", lab.port, os.getpid()))
        while True:
            message = conn.recv()
            if message[0] == "stop":
                break
            _, name, args, kwargs = message
            try:
                if name not in CALLS:
                    raise ValueError(f"a lab worker does not answer {name!r}")
                reply = ("ok", _answer(lab, name, args, kwargs))
            except Exception as e:  # the caller raises it (the same error as one Lab's)
                reply = ("error", e)
            try:
                conn.send(reply)
            except (pickle.PicklingError, TypeError, AttributeError):
                conn.send(("error", RuntimeError(f"{type(reply[1]).__name__}: {reply[1]}")))
    except (EOFError, OSError, KeyboardInterrupt):
        pass  # the app is gone, or asked to stop by a signal: stop in order below
    except BaseException:
        log.exception("lab worker %s failed", os.getpid())
        with contextlib.suppress(Exception):
            import traceback

            conn.send(("failed", traceback.format_exc()))
    finally:
        if lab is not None:
            lab.stop()  # the saver writes what the students did last
        if store is not None:
            store.close()
        from app.jobs import shutdown_shared

        shutdown_shared()


class WorkerError(OSError):
    """A worker did not start, is gone or did not answer (to the relay: like a refused
    connection)."""


class Worker:
    """One lab process, seen from the app's process."""

    def __init__(self, index: int, process, conn, port: int, pid: int):
        self.index, self.process, self.conn = index, process, conn
        self.port, self.pid = port, pid
        self.sockets = 0  # websockets the relay has open to it
        self._lock = threading.Lock()

    @property
    def alive(self) -> bool:
        return self.process.is_alive()

    def call(self, name: str, *args, timeout: float = CALL_TIMEOUT, **kwargs):
        """Ask the worker ``name(*args, **kwargs)`` (one of :data:`CALLS`); its error raised here.

        Raises:
            WorkerError: it did not answer within ``timeout`` s, or it is gone.
        """
        with self._lock:
            try:
                self.conn.send(("call", name, args, kwargs))
                if not self.conn.poll(timeout):
                    raise WorkerError(
                        f"lab worker {self.index} did not answer {name} in {timeout:g} s"
                    )
                kind, value = self.conn.recv()
            except (EOFError, OSError, BrokenPipeError) as e:
                raise WorkerError(f"lab worker {self.index} is gone ({e})") from None
        if kind != "ok":
            raise value if isinstance(value, BaseException) else WorkerError(str(value))
        return value

    def stop(self, timeout: float = 20.0) -> None:
        with self._lock:
            try:
                self.conn.send(("stop",))
            except (EOFError, OSError):
                pass
        self.process.join(timeout)
        if self.process.is_alive():
            self.process.kill()
            self.process.join(5)
        self.conn.close()

    def __repr__(self) -> str:
        return f"Worker({self.index}, pid={self.pid}, port={self.port}, sockets={self.sockets})"


def _spawn(index: int, options: WorkerOptions):
    ctx = mp.get_context("spawn")  # no fork of a process with threads and sockets
    parent, child = ctx.Pipe()
    # Not a daemon: a worker has an engine process of its own.
    process = ctx.Process(
        target=_worker_main, args=(child, options), name=f"lab-worker-{index}", daemon=False
    )
    process.start()
    child.close()
    return process, parent


def _ready(index: int, process, conn, timeout: float) -> Worker:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if conn.poll(0.2):
            try:
                message = conn.recv()
            except EOFError:
                break
            if message[0] == "ready":
                return Worker(index, process, conn, message[1], message[2])
            raise WorkerError(f"lab worker {index} did not start:\n{message[1]}")
        if not process.is_alive():
            break
    process.kill()
    process.join(5)
    raise WorkerError(f"lab worker {index} did not start (exit code {process.exitcode})")


class Workers:
    """``n`` lab processes and what the app's process needs of a lab (see the module's doc).

    Attributes:
        store: the app's own store (or None), as :attr:`Lab.store`; lessons: the catalogue.
        restarts: workers started again after they died.
    """

    def __init__(
        self,
        n: int,
        options: WorkerOptions,
        *,
        store=None,
        lessons=None,
        start_timeout: float = START_TIMEOUT,
    ):
        if n < 1:
            raise ValueError("at least one lab worker")
        from app.lessons import load_lessons

        self.options, self.store = options, store
        self.lessons = lessons if lessons is not None else load_lessons(None)
        self.restarts = 0
        self._start_timeout = start_timeout
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        started = [_spawn(i, options) for i in range(n)]  # they start side by side
        self.workers: list[Worker] = []
        try:
            for i, (process, conn) in enumerate(started):
                self.workers.append(_ready(i, process, conn, start_timeout))
        except BaseException:
            for w in self.workers:
                w.stop()
            for process, _ in started:
                if process.is_alive():
                    process.kill()
            raise
        self._monitor = threading.Thread(target=self._watch, name="lab-workers", daemon=True)
        self._monitor.start()

    # ------------------------------------------------------------------ the relay's
    def acquire(self, student_id: int | None = None) -> Worker:
        """The worker a new tab goes to (counted until :meth:`release`): with ``student_id``
        (a watch), the one where that student is connected if any; else the fewest tabs.

        Raises:
            WorkerError: no worker is up (one is being restarted: the browser tries again).
        """
        with self._lock:
            alive = [w for w in self.workers if w.alive]
        if not alive:
            raise WorkerError("no lab worker is up")
        chosen = None
        if student_id is not None:
            for w in alive:
                try:
                    if w.call("hosts", student_id, timeout=5.0):
                        chosen = w
                        break
                except Exception:  # a worker that cannot say is not chosen for it
                    continue
        with self._lock:
            if chosen is None:
                chosen = min(alive, key=lambda w: (w.sockets, w.index))
            chosen.sockets += 1
        return chosen

    def release(self, worker: Worker) -> None:
        with self._lock:
            worker.sockets = max(0, worker.sockets - 1)

    # ------------------------------------------------------------------ the teacher's room
    def _each(self, name: str, *args, **kwargs) -> int:
        total, first_error = 0, None
        with self._lock:
            workers = [w for w in self.workers if w.alive]
        for w in workers:
            try:
                total += w.call(name, *args, **kwargs)
            except WorkerError as e:  # a worker restarting: its tabs come back and read the store
                log.warning("%s: %s", name, e)
            except Exception as e:  # the call's own refusal: the same on every worker
                first_error = first_error or e
        if first_error is not None:
            raise first_error
        return total

    def push_step(
        self, class_code: str, lesson: int, step: str | None, *, wait: bool = False
    ) -> int:
        """:meth:`Lab.push_step` on every worker; the tabs reached, added up."""
        return self._each("push_step", class_code, lesson, step, wait=wait)

    def show_banner(self, class_code: str, text: str) -> int:
        """:meth:`Lab.show_banner` on every worker (each keeps it in the store: the same text)."""
        return self._each("show_banner", class_code, text)

    def class_changed(self, class_code: str) -> int:
        """:meth:`Lab.class_changed` on every worker."""
        return self._each("class_changed", class_code)

    # ------------------------------------------------------------------ restarts
    def _watch(self) -> None:
        while not self._stopping.is_set():
            with self._lock:
                sentinels = {w.process.sentinel: w for w in self.workers}
            ready = wait(list(sentinels), timeout=1.0)
            if self._stopping.is_set():
                return
            for sentinel in ready:
                dead = sentinels[sentinel]
                dead.process.join(5)  # reaped: ``alive`` is False from here on
                log.warning(
                    "lab worker %d (pid %d) died (exit code %s): starting it again",
                    dead.index,
                    dead.pid,
                    dead.process.exitcode,
                )
                dead.conn.close()
                self._restart(dead.index)

    def _restart(self, index: int) -> None:
        while not self._stopping.is_set():
            self._stopping.wait(RESTART_PAUSE)
            try:
                process, conn = _spawn(index, self.options)
                worker = _ready(index, process, conn, self._start_timeout)
            except WorkerError as e:
                log.error("%s", e)
                continue
            with self._lock:
                self.workers[index] = worker
            self.restarts += 1
            if self._stopping.is_set():
                worker.stop()
            return

    def stop(self) -> None:
        """Stop every worker (each saves what is pending), then return."""
        self._stopping.set()
        self._monitor.join(timeout=5)
        with self._lock:
            workers = list(self.workers)
        threads = [threading.Thread(target=w.stop) for w in workers]
        for th in threads:
            th.start()
        for th in threads:
            th.join()

    def __repr__(self) -> str:
        return f"Workers({self.workers})"
