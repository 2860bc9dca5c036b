"""The background saver: students' lab states and attempts written off the classroom's tick.

A tab offers its state whenever it changes (:meth:`Saver.offer_state`, 30 times a second while
a simulation runs) and records each checked answer (:meth:`Saver.record_attempt`); neither call
touches the database nor waits for it. One daemon thread writes:

- **attempts first**, in the order recorded, each its own row; ``on_done(True)`` is called only
  after its commit (the acknowledgement a student's "saved" rests on). A failed try calls
  ``on_done(False)`` once; the attempt stays in memory and is retried until :meth:`Saver.stop`.
- **states coalesced per student**: the latest offer replaces an unwritten one, and a student's
  state is written at most once per ``interval`` (the first at once). A frozen ``TabState`` is
  serialised (``to_json()``) here, in the saver's thread, never in the caller's. The class's
  states are paced, one every ``interval`` / (:data:`PACE` × students saving), so that 60 students
  who started together are written spread over the second, not in a burst that keeps Python's
  interpreter lock from the classroom's tick (``bench/db_load.py``: a burst cost ~15 % of the
  ticks); :meth:`Saver.flush` and :meth:`Saver.stop` write at once.

A database that is down or locked never stalls the lab: a failed write keeps what it was writing,
tells ``on_status(student_id, False, reason)`` once for each student whose work waits, and is
retried after a short back-off (:data:`BACKOFF`, doubling); the first write of that student that
works again tells ``on_status(student_id, True, "")``. A failure that belongs to one record (a
student that no longer exists, a state the store refuses or that cannot be serialised) holds
back that student only (such a state is dropped, the next offer replaces it; an attempt is kept);
any other failure is taken as the database's and holds back every write until its back-off ends.
Failures are logged (``logging``), never raised into the caller.

The thread sleeps on a :class:`threading.Condition` until something is due (no busy loop).
"""

from __future__ import annotations

import collections
import dataclasses
import logging
import math
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from sqlalchemy import exc as sa_exc

if TYPE_CHECKING:
    from .store import Store

log = logging.getLogger(__name__)

BACKOFF = (0.05, 1.0)
"""The first and the longest wait, s, before a failed write is tried again (doubling between)."""
PACE = 1.1
"""States are written at most this many times as fast as the class needs (its students saving,
once per interval each): spread over the interval, with room to catch up."""
REASON_CHARS = 300
"""A failure's reason, as given to ``on_status``, is cut to this length."""

_RECORD_ERRORS = (sa_exc.IntegrityError, sa_exc.DataError)
"""Database errors about one record (the rest of the database still takes writes)."""


@dataclasses.dataclass(eq=False)
class _Attempt:
    student_id: int
    lesson: int
    exercise: str
    params: dict
    answer: str
    verdict: str
    at: float
    on_done: Callable[[bool], None] | None
    told_failed: bool = False


@dataclasses.dataclass(frozen=True)
class _Failure:
    reason: str
    whole_database: bool


class Saver:
    """Writes students' states and attempts to a :class:`~app.store.Store` in one daemon thread.

    Args:
        store: where to write (``save_state`` and ``record_attempt`` are all the saver calls).
        interval: s; a student's state is written at most once per interval.
        on_status: ``(student_id, saved, reason)``, called in the saver's thread when a student's
            saving changes: ``saved=False`` with the reason when a write fails, ``saved=True``
            (reason ``""``) when one works again.
    """

    def __init__(
        self,
        store: Store,
        *,
        interval: float = 1.0,
        on_status: Callable[[int, bool, str], None] | None = None,
    ):
        if not (math.isfinite(interval) and interval >= 0):
            raise ValueError(f"interval must be a finite number of seconds ≥ 0, not {interval!r}")
        self.store = store
        self.interval = float(interval)
        self.on_status = on_status
        self._cond = threading.Condition()
        self._states: dict[int, Any] = {}  # student → the latest unwritten state (str or object)
        self._attempts: collections.deque[_Attempt] = collections.deque()
        self._in_flight: int | None = None  # the student whose state is being written
        # student → monotonic time its last state written was taken up (writes are timed from
        # their start, so that the time a write takes does not add up into the pace)
        self._written: dict[int, float] = {}
        self._last_state_at = -math.inf  # when the last state (any student) was taken up
        self._retry_at: dict[int, float] = {}  # student → not before (monotonic), after a failure
        self._backoff: dict[int, float] = {}
        self._retry_all_at = 0.0  # no write before this (the database failed)
        self._backoff_all = BACKOFF[0]
        self._failing: set[int] = set()  # students told saved=False
        self._flushes = 0  # callers of flush() waiting (states are then written at once)
        self._stopping = False
        self._stop_flush = False
        self._stop_deadline = 0.0
        self._thread: threading.Thread | None = None

    # ------------------------------------------------------------------ the caller's side
    def start(self) -> None:
        """Start the saver's thread (once; a stopped saver is not started again)."""
        with self._cond:
            if self._thread is not None:
                return
            self._thread = threading.Thread(target=self._run, name="store-saver", daemon=True)
        self._thread.start()

    def stop(self, flush: bool = True, timeout: float = 5.0) -> None:
        """Stop the thread; with ``flush``, first write what is pending, for ``timeout`` s at
        most in all (what is still unwritten then is logged and its attempts get
        ``on_done(False)``)."""
        thread = self._thread
        with self._cond:
            if self._stopping:
                return
            self._stopping = True
            self._stop_flush = flush
            self._stop_deadline = time.monotonic() + max(0.0, timeout)
            self._cond.notify_all()
        if thread is not None:
            thread.join(max(0.0, timeout))
            if thread.is_alive():
                log.warning(
                    "the saver's thread is still writing after %.1f s; left behind", timeout
                )
        with self._cond:
            states, attempts = len(self._states), len(self._attempts)
            untold = [a for a in self._attempts if not a.told_failed]
            for a in untold:
                a.told_failed = True
        if states or attempts:
            log.warning("saver stopped with %d states and %d attempts not saved", states, attempts)
        for a in untold:
            self._call(a.on_done, False)

    def offer_state(self, student_id: int, state) -> None:
        """Offer a student's state to save: a JSON string or an object with ``to_json()`` (a
        frozen :class:`~app.lab.state.TabState`, serialised later by the saver). Returns at once;
        the latest offer wins."""
        with self._cond:
            new = student_id not in self._states
            self._states[student_id] = state
            if new:
                self._cond.notify_all()

    def record_attempt(
        self,
        student_id: int,
        lesson: int,
        exercise: str,
        params: dict,
        answer: str,
        verdict: str,
        at: float,
        on_done: Callable[[bool], None] | None = None,
    ) -> None:
        """Queue an attempt (written before any state, in the order recorded). ``on_done(True)``
        once committed; ``on_done(False)`` once, at its first failed try (it is kept and tried
        again) or when the saver stops before writing it. Returns at once."""
        attempt = _Attempt(student_id, lesson, exercise, dict(params), answer, verdict, at, on_done)
        with self._cond:
            self._attempts.append(attempt)
            self._cond.notify_all()

    def flush(self, timeout: float = 5.0) -> bool:
        """Write everything pending now (states without waiting for their interval); True when
        nothing is left unwritten within ``timeout`` s."""
        with self._cond:
            self._flushes += 1
            self._cond.notify_all()
            try:
                return self._cond.wait_for(lambda: self._count() == 0, max(0.0, timeout))
            finally:
                self._flushes -= 1

    def unsaved(self, student_id: int) -> bool:
        """Whether the student has a state or an attempt not yet written."""
        with self._cond:
            return (
                student_id in self._states
                or self._in_flight == student_id
                or any(a.student_id == student_id for a in self._attempts)
            )

    def pending(self) -> int:
        """How many states and attempts are not yet written (in flight included)."""
        with self._cond:
            return self._count()

    # ------------------------------------------------------------------ the saver's thread
    def _count(self) -> int:
        return len(self._states) + len(self._attempts) + (self._in_flight is not None)

    def _next(self, now: float) -> tuple[tuple | None, float | None]:
        """The next write due (``("attempt", a)`` or ``("state", student, state)``), or None and
        when to look again (None: when woken)."""
        if self._retry_all_at > now:
            return None, self._retry_all_at
        wake = math.inf
        for a in self._attempts:
            at = self._retry_at.get(a.student_id, 0.0)
            if at <= now:
                return ("attempt", a), None
            wake = min(wake, at)
        force = self._flushes > 0 or self._stopping
        best, best_due = None, math.inf
        for student in self._states:
            due = self._retry_at.get(student, 0.0)
            if not force:
                due = max(due, self._written.get(student, -math.inf) + self.interval)
            if due > now:
                wake = min(wake, due)
            elif due < best_due:
                best, best_due = student, due
        if best is not None:
            # Paced: the class's states spread over the interval, one every interval / (PACE ×
            # students saving: written lately or waiting), not in a burst that stalls the lab.
            saving = len(self._written) + sum(s not in self._written for s in self._states)
            paced = self._last_state_at + self.interval / (PACE * max(1, saving))
            if force or paced <= now:
                self._last_state_at = now
                return ("state", best, self._states.pop(best), now), None
            wake = min(wake, paced)
        return None, (None if wake == math.inf else wake)

    def _finished(self, now: float) -> bool:
        if not self._stopping:
            return False
        return not self._stop_flush or now >= self._stop_deadline or self._count() == 0

    def _run(self) -> None:
        while True:
            with self._cond:
                while True:
                    now = time.monotonic()
                    if self._finished(now):
                        return
                    item, wake = self._next(now)
                    if item is not None:
                        break
                    if self._stopping:
                        wake = (
                            self._stop_deadline if wake is None else min(wake, self._stop_deadline)
                        )
                    self._cond.wait(None if wake is None else max(0.0, wake - now))
                if item[0] == "state":
                    self._in_flight = item[1]
            try:
                failure = self._write(item)
                with self._cond:
                    notes = self._settle(item, failure, time.monotonic())
                    self._cond.notify_all()
                for note in notes:
                    self._call(*note)
            except Exception:  # a bug here must not end the thread: log it, go on after a pause
                log.exception("the saver failed on %r", item[:2])
                with self._cond:
                    if item[0] == "state":
                        self._in_flight = None
                        self._states.setdefault(item[1], item[2])
                    self._retry_all_at = time.monotonic() + BACKOFF[1]
                    self._cond.notify_all()

    def _write(self, item: tuple) -> _Failure | None:
        if item[0] == "attempt":
            a = item[1]
            try:
                self.store.record_attempt(
                    a.student_id, a.lesson, a.exercise, a.params, a.answer, a.verdict, a.at
                )
            except Exception as e:
                return self._failure(e)
            return None
        _, student, state, _ = item
        try:
            text = state if isinstance(state, str) else state.to_json()
        except Exception as e:
            log.exception("the state of student %s cannot be serialised; dropped", student)
            return _Failure(_reason(e), whole_database=False)
        try:
            self.store.save_state(student, text)
        except Exception as e:
            return self._failure(e)
        return None

    @staticmethod
    def _failure(e: Exception) -> _Failure:
        if isinstance(e, _RECORD_ERRORS):
            whole = False
        elif isinstance(e, sa_exc.SQLAlchemyError):
            whole = True
        else:  # a StoreError: "db_…" codes are the database's, the others one record's
            code = getattr(e, "code", None)
            whole = not (isinstance(code, str) and not code.startswith("db_"))
        return _Failure(_reason(e), whole)

    def _settle(self, item: tuple, failure: _Failure | None, now: float) -> list[tuple]:
        """Record a write's outcome (under the lock); the callbacks to call, outside it."""
        notes: list[tuple] = []
        kind, student = item[0], (item[1].student_id if item[0] == "attempt" else item[1])
        if kind == "state":
            self._in_flight = None
        if failure is None:
            if kind == "attempt":
                self._attempts.remove(item[1])
                notes.append((item[1].on_done, True))
            else:
                self._written.pop(student, None)  # (kept oldest first)
                self._written[student] = item[3]
                # Forget the students that no longer save (they no longer count in the pace).
                old = now - 3 * (self.interval + BACKOFF[1])
                if next(iter(self._written.values())) < old:
                    self._written = {s: t for s, t in self._written.items() if t >= old}
            self._retry_at.pop(student, None)
            self._backoff.pop(student, None)
            self._backoff_all = BACKOFF[0]
            if student in self._failing:
                self._failing.discard(student)
                log.info("saving student %s works again", student)
                notes.append((self.on_status, student, True, ""))
            return notes

        if kind == "attempt" and not item[1].told_failed:
            item[1].told_failed = True
            notes.append((item[1].on_done, False))
        if kind == "state" and failure.whole_database:
            self._states.setdefault(student, item[2])  # unless a newer state came meanwhile
        # (a state refused for itself, by the store or its own to_json, is dropped: trying it
        # again would fail again; the student's next offer is written as usual)
        backoff = self._backoff.get(student, BACKOFF[0])
        self._retry_at[student] = now + backoff
        self._backoff[student] = min(2 * backoff, BACKOFF[1])
        waiting = {student}
        if failure.whole_database:
            self._retry_all_at = now + self._backoff_all
            self._backoff_all = min(2 * self._backoff_all, BACKOFF[1])
            waiting |= set(self._states) | {a.student_id for a in self._attempts}
        # The first failure of a student is a warning; its retries, until one works, are debug.
        level = logging.DEBUG if student in self._failing else logging.WARNING
        log.log(level, "saving student %s failed (%s): %s", student, kind, failure.reason)
        for s in sorted(waiting - self._failing):
            self._failing.add(s)
            notes.append((self.on_status, s, False, failure.reason))
        return notes

    @staticmethod
    def _call(callback: Callable | None, *args) -> None:
        if callback is None:
            return
        try:
            callback(*args)
        except Exception:
            log.exception("a saver callback failed")


def _reason(e: BaseException) -> str:
    lines = str(e).strip().splitlines()
    text = f"{type(e).__name__}: {lines[0] if lines else ''}"
    return text[:REASON_CHARS]
