"""The background saver (app/store/saver.py) on a real store: a SQLite file in a temp folder.

What the saver wrote is read back through Python's own ``sqlite3`` module, not the store; the
writes are counted on the database's side of SQLAlchemy (each INSERT of a ``tab_states`` row that
the store's engine ran, seen by an engine event), never by replacing the store. A locked database
is a real lock: another connection holding ``BEGIN EXCLUSIVE`` on the same file.
"""

from __future__ import annotations

import dataclasses
import sqlite3
import threading
import time
import uuid

import numpy as np
import pytest
import sqlalchemy as sa
from conftest import wait_for

from app.lab.state import TabState
from app.store import open_store
from app.store.saver import PACE, Saver

PUMA = TabState.new("puma560")


def puma(k: int) -> TabState:
    """The k-th of a run of changing states: θ₁ moved by k µrad."""
    return dataclasses.replace(PUMA, q=(PUMA.q[0] + 1e-6 * k, *PUMA.q[1:]))


@pytest.fixture
def store(tmp_path):
    store = open_store(data_dir=tmp_path)
    yield store
    store.close()


@pytest.fixture
def students(store):
    code = store.create_class("Turma A", "pt").code
    return [store.join(code, name, str(i))[0].id for i, name in enumerate(("Ana", "Bruno", "Caio"))]


@pytest.fixture
def db(store):
    """A connection of our own to the store's SQLite file (autocommit: every read sees the
    latest commit)."""
    conn = sqlite3.connect(store.where, isolation_level=None, timeout=10)
    yield conn
    conn.close()


@pytest.fixture
def writes(store):
    """Every state and attempt INSERT the store's engine ran: (table, monotonic time, thread)."""
    seen: list[tuple[str, float, str]] = []
    where = store.where

    def after(conn, cursor, statement, parameters, context, executemany):
        if conn.engine.url.database != where or not statement.lstrip().upper().startswith("INSERT"):
            return
        for table in ("tab_states", "attempts"):
            if table in statement:
                seen.append((table, time.monotonic(), threading.current_thread().name))

    sa.event.listen(sa.engine.Engine, "after_cursor_execute", after)
    yield seen
    sa.event.remove(sa.engine.Engine, "after_cursor_execute", after)


def saver_cpu() -> float:
    """CPU seconds the running saver's thread has used (found by its name)."""
    (thread,) = [t for t in threading.enumerate() if t.name == "store-saver"]
    return time.clock_gettime(time.pthread_getcpuclockid(thread.ident))


def saved_state(db, student: int) -> str | None:
    row = db.execute("SELECT state FROM tab_states WHERE student_id = ?", (student,)).fetchone()
    return None if row is None else row[0]


def saved_answers(db, student: int) -> list[str]:
    rows = db.execute("SELECT answer FROM attempts WHERE student_id = ? ORDER BY id", (student,))
    return [r[0] for r in rows]


class Events:
    """What the saver told: ``status`` [(student, saved, reason)], ``done`` {key: [ok, ...]}."""

    def __init__(self):
        self.status: list[tuple[int, bool, str]] = []
        self.done: dict[str, list[bool]] = {}
        self.lock = threading.Lock()

    def on_status(self, student: int, saved: bool, reason: str) -> None:
        with self.lock:
            self.status.append((student, saved, reason))

    def of(self, student: int) -> list[bool]:
        with self.lock:
            return [saved for s, saved, _ in self.status if s == student]

    def on_done(self, key: str, check=None):
        def done(ok: bool) -> None:
            if check is not None:
                check(key, ok)
            with self.lock:
                self.done.setdefault(key, []).append(ok)

        return done


# ------------------------------------------------------------------------------ coalescing


def test_200_changing_offers_in_half_a_second_make_at_most_two_writes_and_the_last_state_wins(
    store, students, db, writes
):
    student = students[0]
    serialised_in: list[str] = []

    class Recorded:
        """A state that says which thread serialised it (and is a real TabState's JSON)."""

        def __init__(self, state):
            self.state = state

        def to_json(self):
            serialised_in.append(threading.current_thread().name)
            return self.state.to_json()

    saver = Saver(store, interval=1.0)
    saver.start()
    try:
        start = time.monotonic()
        for k in range(200):
            saver.offer_state(student, Recorded(puma(k)))
            time.sleep(0.5 / 200)
        offered = time.monotonic() - start
        wait_for(lambda: not saver.unsaved(student), timeout=5.0, what="the last state written")
    finally:
        saver.stop()
    assert offered < 1.0  # the offers did not wait for the database
    states = [w for w in writes if w[0] == "tab_states"]
    assert 1 <= len(states) <= 2
    if len(states) == 2:
        assert states[1][1] - states[0][1] >= 1.0 - 0.05  # at most one write per interval
    assert saved_state(db, student) == puma(199).to_json()
    assert set(serialised_in) == {"store-saver"} and len(serialised_in) == len(states)
    assert {w[2] for w in writes} == {"store-saver"}
    assert saver.pending() == 0


def test_each_student_is_coalesced_on_their_own(store, students, db, writes):
    saver = Saver(store, interval=0.3)
    saver.start()
    try:
        for k in range(60):
            for i, student in enumerate(students):
                saver.offer_state(student, puma(100 * i + k).to_json())  # JSON text works too
        assert saver.flush(timeout=5.0)
    finally:
        saver.stop()
    for i, student in enumerate(students):
        assert saved_state(db, student) == puma(100 * i + 59).to_json()
    assert len([w for w in writes if w[0] == "tab_states"]) <= 2 * len(students)


def test_a_class_starting_together_is_written_spread_over_the_interval(store, db, writes):
    code = store.create_class("Turma B", "en").code
    students = [store.join(code, f"Aluno {i}", f"n{i}")[0].id for i in range(20)]
    saver = Saver(store, interval=0.5)
    saver.start()
    try:
        cpu0, t0 = saver_cpu(), time.monotonic()
        for k in range(40):  # 1.2 s of everybody offering at once, 33 times a second
            for student in students:
                saver.offer_state(student, puma(k))
            time.sleep(0.03)
        busy = (saver_cpu() - cpu0) / (time.monotonic() - t0)
        assert saver.flush(timeout=10.0)
    finally:
        saver.stop()
    assert busy < 0.5  # the saver sleeps between its paced writes (no busy loop)
    times = [t for table, t, _ in writes if table == "tab_states"]
    gaps = np.diff(times[:-20])  # (the last writes are the flush's, at once)
    assert len(times) >= 2 * len(students)
    # one every interval / (PACE × 20 students), not a burst
    assert gaps.min() >= 0.8 * 0.5 / (PACE * len(students))
    for student in students:
        assert saved_state(db, student) == puma(39).to_json()


def test_a_saver_with_nothing_due_sleeps(store, students):
    saver = Saver(store, interval=60.0)
    saver.start()
    try:
        saver.offer_state(students[0], puma(1))
        wait_for(lambda: not saver.unsaved(students[0]), what="the first state")
        saver.offer_state(students[0], puma(2))  # due in a minute
        saver.record_attempt(10**9, 1, "ex1", {}, "1", "right", 1.0)  # no such student: retried
        cpu0 = saver_cpu()
        time.sleep(1.0)
        assert saver_cpu() - cpu0 < 0.1  # s of CPU in 1 s: it waits, with its back-off
        assert saver.unsaved(students[0])
    finally:
        saver.stop(flush=False)


# ------------------------------------------------------------------------------ attempts


def test_attempts_are_committed_in_order_before_states_and_acknowledged_after_the_commit(
    store, students, db, writes
):
    events = Events()
    committed_when_told: list[tuple[str, bool]] = []

    def check(key: str, ok: bool) -> None:
        # Read the file from outside, with a connection of its own, while the acknowledgement
        # is being given.
        student, answer = key.split(":")
        outside = sqlite3.connect(store.where, isolation_level=None)
        try:
            committed_when_told.append((key, answer in saved_answers(outside, int(student))))
        finally:
            outside.close()

    saver = Saver(store, interval=1.0)
    expected = {s: [] for s in students[:2]}
    for k in range(20):
        student = students[k % 2]
        answer = f"{k * 0.25:.2f} ; <b>'{k}'</b>"
        expected[student].append(answer)
        saver.offer_state(student, puma(k))
        saver.record_attempt(
            student,
            3,
            "ex1",
            {"m": 1.5 + k, "L": [0.3, 0.2]},
            answer,
            "right" if k % 3 else "wrong",
            1_700_000_000.0 + k,
            on_done=events.on_done(f"{student}:{answer}", check),
        )
    assert saver.pending() == 20 + 2
    saver.start()  # everything was queued before the thread ran: attempts go first
    try:
        assert saver.flush(timeout=10.0)
    finally:
        saver.stop()
    tables = [w[0] for w in writes]
    assert tables == ["attempts"] * 20 + ["tab_states"] * 2
    assert all(events.done[key] == [True] for key, _ in committed_when_told)
    assert len(committed_when_told) == 20 and all(ok for _, ok in committed_when_told)
    for student, answers in expected.items():
        assert saved_answers(db, student) == answers
        rows = store.attempts(student)
        assert [r.answer for r in rows] == answers
        assert [r.at for r in rows] == sorted(r.at for r in rows)
        assert rows[0].params["L"] == [0.3, 0.2] and rows[0].lesson == 3
    ids = [r[0] for r in db.execute("SELECT id FROM attempts ORDER BY at")]
    assert ids == sorted(ids)  # committed in the order recorded, across students too
    assert saved_state(db, students[0]) == puma(18).to_json()
    assert saved_state(db, students[1]) == puma(19).to_json()


def test_one_students_refused_record_holds_back_nobody_else(store, students, db):
    events = Events()
    saver = Saver(store, interval=0.1, on_status=events.on_status)
    saver.start()

    class Broken:
        def to_json(self):
            raise RuntimeError("not serialisable")

    try:
        missing = max(students) + 1000
        saver.record_attempt(missing, 1, "ex1", {}, "42", "right", 1.0, events.on_done("gone"))
        saver.offer_state(students[0], Broken())  # raises in the saver, never in the caller
        saver.offer_state(students[1], puma(7))
        saver.record_attempt(students[1], 1, "ex1", {}, "7", "wrong", 2.0, events.on_done("b"))
        wait_for(lambda: events.done.get("b") == [True], what="the other student's attempt")
        wait_for(lambda: not saver.unsaved(students[1]), what="the other student's state")
        assert saved_state(db, students[1]) == puma(7).to_json()
        assert saved_answers(db, students[1]) == ["7"]
        wait_for(lambda: events.of(students[0]) == [False], what="the broken state reported")
        assert events.done["gone"] == [False] and saver.unsaved(missing)  # kept, retried
        assert not saver.unsaved(students[0])  # an unserialisable state is dropped
        saver.offer_state(students[0], puma(3))  # the next good one is saved and says so
        wait_for(lambda: events.of(students[0]) == [False, True], what="saved again")
        assert saved_state(db, students[0]) == puma(3).to_json()
        assert events.of(students[1]) == []
        assert not saver.flush(timeout=0.3)  # the missing student's attempt never goes in
    finally:
        saver.stop(timeout=1.0)
    assert events.done["gone"] == [False]  # told once


# ------------------------------------------------------------------------------ a locked database


def test_a_locked_database_is_reported_never_blocks_the_lab_and_loses_nothing(store, students, db):
    events = Events()
    saver = Saver(store, interval=0.2, on_status=events.on_status)
    saver.start()
    a, b = students[:2]
    try:
        saver.offer_state(a, puma(0))
        assert saver.flush(timeout=5.0) and saved_state(db, a) == puma(0).to_json()

        db.execute("BEGIN EXCLUSIVE")  # another program holds the write lock
        slowest = 0.0
        for k in range(1, 301):
            t0 = time.perf_counter()
            saver.offer_state(a, puma(k))
            saver.offer_state(b, puma(1000 + k))
            if k % 100 == 0:
                saver.record_attempt(a, 2, "ex2", {"k": k}, str(k), "right", float(k))
            slowest = max(slowest, time.perf_counter() - t0)
            time.sleep(0.001)
        assert slowest < 0.05  # s: the offers never waited for the locked database
        wait_for(lambda: events.of(a) == [False], timeout=15.0, what="a told 'not saved'")
        wait_for(lambda: events.of(b) == [False], timeout=15.0, what="b told 'not saved'")
        reason = next(r for s, ok, r in events.status if s == a)
        assert "locked" in reason
        assert saver.unsaved(a) and saver.unsaved(b) and saver.pending() >= 3
        assert not saver.flush(timeout=0.2)
        assert saved_state(db, a) == puma(0).to_json()  # our reads still work under WAL
        assert saved_answers(db, a) == []
        db.execute("ROLLBACK")  # the lock released

        assert saver.flush(timeout=15.0)
        wait_for(lambda: events.of(a) == [False, True], what="a told 'saved' again")
        wait_for(lambda: events.of(b) == [False, True], what="b told 'saved' again")
    finally:
        saver.stop()
    assert saved_state(db, a) == puma(300).to_json()
    assert saved_state(db, b) == puma(1300).to_json()
    assert saved_answers(db, a) == ["100", "200", "300"]
    assert not saver.unsaved(a) and not saver.unsaved(b)


# ------------------------------------------------------------------------------ stopping


def test_stop_with_flush_writes_what_is_pending(store, students, db):
    events = Events()
    saver = Saver(store, interval=60.0)
    saver.start()
    saver.offer_state(students[0], puma(1))
    wait_for(lambda: saved_state(db, students[0]) is not None, what="the first state")
    saver.offer_state(students[0], puma(2))  # not due for a minute
    saver.offer_state(students[1], puma(3))
    saver.record_attempt(students[1], 1, "ex1", {}, "9.81", "right", 5.0, events.on_done("x"))
    t0 = time.monotonic()
    saver.stop(flush=True, timeout=5.0)
    assert time.monotonic() - t0 < 5.0
    assert saved_state(db, students[0]) == puma(2).to_json()
    assert saved_state(db, students[1]) == puma(3).to_json()
    assert saved_answers(db, students[1]) == ["9.81"] and events.done["x"] == [True]
    assert saver.pending() == 0


def test_stop_is_bounded_by_its_timeout_when_the_database_is_locked(store, students, db):
    events = Events()
    saver = Saver(store, interval=0.1)
    saver.start()
    db.execute("BEGIN EXCLUSIVE")
    student = students[0]
    try:
        saver.record_attempt(student, 1, "ex1", {}, "1", "right", 1.0, events.on_done("x"))
        saver.offer_state(student, puma(5))
        time.sleep(0.2)  # the saver is now waiting on the lock
        t0 = time.monotonic()
        saver.stop(flush=True, timeout=1.0)
        assert time.monotonic() - t0 < 2.0
        assert events.done["x"] == [False]  # not acknowledged: it was not committed
        assert saver.unsaved(student)
    finally:
        db.execute("ROLLBACK")
    # The write under way when stop gave up goes on in the daemon thread and commits now that
    # the lock is gone (one write: the thread then ends); only a committed attempt is
    # acknowledged.
    wait_for(lambda: saved_answers(db, student) or saved_state(db, student), what="the last write")
    if saved_answers(db, student):
        wait_for(lambda: events.done["x"] == [False, True], what="the late acknowledgement")
        assert saved_state(db, student) is None
    else:
        assert saved_state(db, student) == puma(5).to_json() and events.done["x"] == [False]


def test_stop_without_flush_leaves_pending_work_unwritten(store, students, db):
    events = Events()
    saver = Saver(store, interval=60.0)  # never started: nothing is written
    saver.offer_state(students[0], puma(1))
    saver.record_attempt(students[0], 1, "ex1", {}, "1", "right", 1.0, events.on_done("x"))
    saver.stop(flush=False)
    assert saver.unsaved(students[0]) and saver.pending() == 2
    assert events.done["x"] == [False]
    assert saved_state(db, students[0]) is None and saved_answers(db, students[0]) == []


# ------------------------------------------------------------------------------ PostgreSQL down


@pytest.mark.slow  # it starts a PostgreSQL server
def test_a_postgresql_database_that_refuses_connections_is_reported_and_caught_up(
    postgres_server,
):
    import psycopg

    name = f"t_{uuid.uuid4().hex}"
    postgres_server.execute(f"CREATE DATABASE {name}")
    store = open_store(postgres_server.url(name))
    events = Events()
    saver = Saver(store, interval=0.2, on_status=events.on_status)
    try:
        code = store.create_class("Turma PG", "en").code
        a, b = (store.join(code, n, str(i))[0].id for i, n in enumerate(("Ana", "Bruno")))
        saver.start()
        saver.offer_state(a, puma(0))
        assert saver.flush(timeout=10.0)

        # The database goes away: no new connections, and every open one (the pool's) is cut.
        postgres_server.execute(f"ALTER DATABASE {name} ALLOW_CONNECTIONS false")
        postgres_server.execute(
            "SELECT pg_terminate_backend(pid) FROM pg_stat_activity "
            f"WHERE datname = '{name}' AND pid <> pg_backend_pid()"
        )
        slowest = 0.0
        for k in range(1, 201):
            t0 = time.perf_counter()
            saver.offer_state(a, puma(k))
            saver.offer_state(b, puma(1000 + k))
            if k % 50 == 0:
                saver.record_attempt(b, 4, "ex3", {"k": k}, str(k), "wrong", float(k))
            slowest = max(slowest, time.perf_counter() - t0)
            time.sleep(0.002)
        assert slowest < 0.05  # s: the lab never waited for the database
        wait_for(lambda: events.of(a) == [False], timeout=20.0, what="a told 'not saved'")
        wait_for(lambda: events.of(b) == [False], timeout=20.0, what="b told 'not saved'")
        assert saver.unsaved(a) and saver.unsaved(b)
        assert not saver.flush(timeout=0.5)

        postgres_server.execute(f"ALTER DATABASE {name} ALLOW_CONNECTIONS true")
        assert saver.flush(timeout=20.0)
        wait_for(lambda: events.of(a) == [False, True], what="a told 'saved' again")
        wait_for(lambda: events.of(b) == [False, True], what="b told 'saved' again")
        saver.stop()
        with psycopg.connect(
            host="127.0.0.1", port=postgres_server.port, user="postgres", dbname=name
        ) as conn:
            states = dict(conn.execute("SELECT student_id, state FROM tab_states").fetchall())
            answers = conn.execute(
                "SELECT answer FROM attempts WHERE student_id = %s ORDER BY id", (b,)
            ).fetchall()
        assert states == {a: puma(200).to_json(), b: puma(1200).to_json()}
        assert [r[0] for r in answers] == ["50", "100", "150", "200"]
    finally:
        saver.stop(timeout=1.0)
        store.close()
        postgres_server.execute(f"ALTER DATABASE {name} ALLOW_CONNECTIONS true")
        postgres_server.execute(f"DROP DATABASE {name} WITH (FORCE)")
