"""Long jobs off the serving process: a bounded pool of worker processes, a bounded queue, and a
limit per owner (a tab, a client address).

The serving process sends every student's updates; a long computation in it (an operation-count
sweep, a 10,000-state API request and its 30 MB answer) holds Python's interpreter lock and
slows every classmate's tab (an attack measured it: ten tabs counting operations took the class
from 30 to 5.5 frames per second). Here such work runs in separate processes, started at a lower
scheduling priority (``nice``) than the classroom's engine and the server, so the class keeps its
rate and the long job takes what is left.

:meth:`JobPool.submit` refuses at once, with :class:`BusyError`, a job that would exceed the owner's
limit (``reason="owner"``: HTTP 429) or the pool's queue (``reason="queue"``: HTTP 503); both say
so in pt-BR and English (:data:`BUSY`). :meth:`JobPool.run` waits for a result at most
``timeout`` s: a job that takes longer has its worker killed (a new one starts) and raises
:class:`JobTimeoutError`.

No viser, no web framework: the lab and the web app both use one pool (:func:`shared_pool`).
"""

from __future__ import annotations

import atexit
import ctypes
import ctypes.util
import gc
import logging
import multiprocessing as mp
import os
import signal
import threading
import time
from collections.abc import Callable, Hashable
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from app.i18n import Text, t

log = logging.getLogger(__name__)

WORKERS = 1
"""Worker processes (this 2-core machine: one core runs the engine, one the server)."""
QUEUE = 8
"""Jobs waiting or running at once in the whole pool, at most."""
PER_OWNER = 1
"""Jobs waiting or running at once for one owner (a tab, a client address), at most."""
NICE = 10
"""How much lower the workers' scheduling priority is than the server's."""
TIMEOUT = 60.0
"""s a caller of :meth:`JobPool.run` waits by default."""

BUSY = {
    "owner": Text("jobs_busy_owner"),
    "queue": Text("jobs_busy_queue"),
    "timeout": Text("jobs_timeout"),
    "failed": Text("jobs_failed"),
}
"""Why a job was refused or stopped, in every language (texts in app/texts/<lang>/web.yaml)."""


class BusyError(Exception):
    """A job refused at once: ``reason`` "owner" (that owner's limit) or "queue" (the pool's)."""

    def __init__(self, reason: str):
        super().__init__(t(f"jobs_busy_{reason}", "en"))
        self.reason = reason

    def text(self, lang: str) -> str:
        return t(f"jobs_busy_{self.reason}", lang)


class JobTimeoutError(Exception):
    """A job that took longer than its caller's timeout (its worker was killed)."""

    def __init__(self, seconds: float):
        super().__init__(t("jobs_timeout", "en", seconds=f"{seconds:g}"))
        self.seconds = seconds

    def text(self, lang: str) -> str:
        seconds = f"{self.seconds:g}"
        return t(
            "jobs_timeout", lang, seconds=seconds.replace(".", ",") if lang == "pt" else seconds
        )


def worker_init(nice: int = 0) -> None:
    """In a worker process: a lower priority (``nice``), Ctrl+C left to the server (which stops
    its workers itself), and the worker ends itself if the server dies without stopping it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if nice:
        try:
            os.nice(nice)
        except OSError:  # not allowed here: the job runs at the server's priority
            pass
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(0)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()


def kill_pool(pool: ProcessPoolExecutor) -> None:
    """End a process pool's workers now (SIGKILL: a stopped or hung one too) and wait for
    them; their pending futures fail."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for process in processes:
        process.kill()
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.join(timeout=5)


def _ready() -> int:
    return os.getpid()


def _job(fn: Callable, args: tuple, kwargs: dict):
    """In a worker: one job, then its garbage collected and the freed heap handed back to the
    system (a 10,000-state answer builds ~200 MB of lists that would otherwise stay resident)."""
    try:
        return fn(*args, **kwargs)
    finally:
        return_memory()


def _libc_trim():
    try:
        return ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").malloc_trim
    except (OSError, AttributeError):
        return None


_TRIM = _libc_trim()


def return_memory() -> None:
    """Collect garbage and hand the freed heap back to the system (glibc's ``malloc_trim``;
    elsewhere only the collection)."""
    gc.collect()
    if _TRIM is not None:
        _TRIM(0)


class JobPool:
    """Worker processes for long jobs, with a bounded queue and a limit per owner.

    Args:
        workers: processes; queue: jobs in the pool at once (waiting or running); per_owner:
            jobs one owner may have at once; nice: the workers' lower priority.
    """

    def __init__(
        self,
        workers: int = WORKERS,
        queue: int = QUEUE,
        per_owner: int = PER_OWNER,
        nice: int = NICE,
    ):
        if workers < 1 or queue < workers or per_owner < 1:
            raise ValueError("need workers ≥ 1, queue ≥ workers and per_owner ≥ 1")
        self.workers, self.queue, self.per_owner, self.nice = workers, queue, per_owner, nice
        self._pool: ProcessPoolExecutor | None = None
        self._lock = threading.Lock()
        self._owners: dict[Hashable, int] = {}
        self._held: set[Future] = set()
        self._in_pool = 0
        self.refused = {"owner": 0, "queue": 0}
        self.done = 0
        self.timeouts = 0

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(
                max_workers=self.workers,
                mp_context=mp.get_context("spawn"),
                initializer=worker_init,
                initargs=(self.nice,),
            )
        return self._pool

    def start(self) -> None:
        """Start the workers now (else on the first job)."""
        with self._lock:
            pool = self._executor()
        pool.submit(_ready).result(timeout=120)

    @property
    def in_pool(self) -> int:
        """Jobs waiting or running now."""
        return self._in_pool

    def submit(self, owner: Hashable, fn: Callable, *args, **kwargs) -> Future:
        """Queue ``fn(*args, **kwargs)`` (a picklable module-level function) for ``owner``.

        Raises:
            BusyError: the owner already has ``per_owner`` jobs, or the pool ``queue`` jobs.
        """
        with self._lock:
            if self._owners.get(owner, 0) >= self.per_owner:
                self.refused["owner"] += 1
                raise BusyError("owner")
            if self._in_pool >= self.queue:
                self.refused["queue"] += 1
                raise BusyError("queue")
            self._owners[owner] = self._owners.get(owner, 0) + 1
            self._in_pool += 1
            try:
                future = self._executor().submit(_job, fn, args, kwargs)
            except (BrokenProcessPool, RuntimeError):  # a worker died: a new pool
                self._pool = None
                future = self._executor().submit(_job, fn, args, kwargs)
            self._held.add(future)
        future.add_done_callback(lambda f, owner=owner: self._release(owner, f))
        return future

    def _release(self, owner: Hashable, future: Future) -> None:
        """Give back ``future``'s slot (once: on its end, or at once when :meth:`run` kills it,
        so the owner may start another job right after a timeout)."""
        with self._lock:
            if future not in self._held:
                return
            self._held.discard(future)
            self._in_pool -= 1
            self.done += 1
            left = self._owners.get(owner, 0) - 1
            if left > 0:
                self._owners[owner] = left
            else:
                self._owners.pop(owner, None)

    def run(self, owner: Hashable, fn: Callable, *args, timeout: float = TIMEOUT, **kwargs):
        """:meth:`submit` and wait for the result.

        Raises:
            BusyError: refused at once (see :meth:`submit`).
            JobTimeoutError: no result within ``timeout`` s (the workers are killed and replaced:
                a job that long would hold the pool for everybody).
            RuntimeError: the worker died (message in :data:`BUSY` ``"failed"``).
        """
        future = self.submit(owner, fn, *args, **kwargs)
        try:
            return future.result(timeout=timeout)
        except TimeoutError:
            self.timeouts += 1
            log.warning("jobs: a job of %s took over %.0f s; its worker was killed", owner, timeout)
            self.kill()
            self._release(owner, future)
            raise JobTimeoutError(timeout) from None
        except BrokenProcessPool:
            with self._lock:
                self._pool = None
            raise RuntimeError(t("jobs_failed", "en")) from None

    def kill(self) -> None:
        """End the workers now (their jobs fail); the next job starts new ones."""
        with self._lock:
            pool, self._pool = self._pool, None
        if pool is not None:
            kill_pool(pool)

    def shutdown(self) -> None:
        """Stop the workers: idle ones end cleanly; running jobs are killed (they are only ever
        recomputations)."""
        if self._in_pool:
            self.kill()
            return
        with self._lock:
            pool, self._pool = self._pool, None
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)


_shared: JobPool | None = None
_shared_lock = threading.Lock()


def shared_pool() -> JobPool:
    """The process's one pool (the lab's tabs and the web API share it)."""
    global _shared
    with _shared_lock:
        if _shared is None:
            _shared = JobPool()
            atexit.register(shutdown_shared)
        return _shared


def shutdown_shared() -> None:
    """Stop the shared pool's workers, if it was started."""
    global _shared
    with _shared_lock:
        pool, _shared = _shared, None
    if pool is not None:
        pool.shutdown()
