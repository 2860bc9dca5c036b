"""Load benchmark (not a test): a class of 60 students saving through one background Saver.

    python bench/db_load.py                          # SQLite, and PostgreSQL when it can start one
    python bench/db_load.py --seconds 20 --postgres postgresql+psycopg://user@host:5432/db
    python bench/db_load.py --no-postgres

Each simulated student offers a changing lab state (a real ``TabState.new("puma560")`` with θ₁
moved a little each time) 30 times a second and records an exercise attempt every few seconds
(staggered), all through one :class:`app.store.saver.Saver` (interval 1 s), for ``--seconds``
against SQLite in a temp data folder and against PostgreSQL: ``--postgres URL`` (a class and 60
students are added to that database), or else a throw-away cluster this script starts itself as
the ``postgres`` user on a free port (Debian's server in /usr/lib/postgresql/*/bin) and stops at
the end.

In the same process, a classroom (``app.classroom.Classroom(rate=30, engine="inline")``, 60
running ``planar_2r`` arms) ticks all along; its ticks/s are measured in windows of equal length
(``--seconds``), alternately without and with saving (``--pairs`` windows with saving, each
between two without; the spread of the "without" windows is the noise). The students' states are
made in every window (only whether they are offered to the saver differs).

Printed per database: state writes/s (in the saving windows; each window's first write of a
student comes at once, so a short window reads a little over 60/s); latency of a written state (its
offer → its commit), of every offer (offer → the commit of it or of a later state of that
student: how much a crash could lose), of a database write (the store's call alone), and of an
attempt (recorded → acknowledged, ``on_done(True)``); attempts acknowledged of those recorded;
and the classroom's ticks/s in each window.

Target (issue 13): the tick rate unchanged within noise while 60 students save.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import pwd
import shutil
import socket
import subprocess
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from app.classroom import Arm, Classroom
from app.lab.state import TabState, base_model
from app.store import open_store
from app.store.saver import Saver

STUDENTS = 60
OFFER_RATE = 30.0  # state offers per second per student
ATTEMPT_EVERY = 4.0  # s between one student's attempts
ROBOT = "puma560"
STEP = 1e-6  # rad: θ₁ moves by this much per offer (every offered state is distinct)


class TimedStore:
    """The store, with the time each state write committed and which offer it carried.

    It only delegates (the real store does the writing) and notes, in the saver's thread, when
    ``save_state`` returned: ``commits[student]`` is a list of (offer number, monotonic time)."""

    def __init__(self, store, home: float):
        self.store = store
        self.home = home
        self.commits: dict[int, list[tuple[int, float]]] = {}
        self.write_seconds: list[float] = []

    def save_state(self, student_id: int, state_json: str) -> None:
        t0 = time.monotonic()
        self.store.save_state(student_id, state_json)
        t1 = time.monotonic()
        self.write_seconds.append(t1 - t0)
        start = state_json.index('"q":[') + 5
        q0 = float(state_json[start : state_json.index(",", start)])
        self.commits.setdefault(student_id, []).append((round((q0 - self.home) / STEP), t1))

    def record_attempt(self, *args) -> int:
        t0 = time.monotonic()
        row = self.store.record_attempt(*args)
        self.write_seconds.append(time.monotonic() - t0)
        return row


class Students:
    """60 students' tabs: a thread that makes each one's next state 30 times a second and, while
    ``saver`` is set, offers it and records an attempt every ``ATTEMPT_EVERY`` s."""

    def __init__(self, ids: list[int], base: TabState):
        self.ids = ids
        self.base = base
        self.saver: Saver | None = None
        self.offers: dict[int, list[float]] = {s: [] for s in ids}  # offer k's monotonic time
        self.attempts_recorded = 0
        self.attempt_latency: list[float] = []
        self.acknowledged = 0
        self.failed_tries = 0
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="students", daemon=True)
        self.made = 0

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._thread.join()

    def _done(self, recorded: float):
        def on_done(ok: bool) -> None:
            with self._lock:
                if ok:
                    self.acknowledged += 1
                    self.attempt_latency.append(time.monotonic() - recorded)
                else:
                    self.failed_tries += 1

        return on_done

    def _run(self) -> None:
        period = 1.0 / OFFER_RATE
        q = self.base.q
        next_attempt: dict[int, float] = {}
        tick = time.monotonic()
        while not self._stop.is_set():
            saver = self.saver
            if saver is None:
                next_attempt.clear()
            elif not next_attempt:  # saving starts: attempts staggered
                start = time.monotonic()
                for i, s in enumerate(self.ids):
                    next_attempt[s] = start + ATTEMPT_EVERY * (i + 0.5) / len(self.ids)
            for s in self.ids:
                offers = self.offers[s]
                k = len(offers) if saver is not None else 0
                state = dataclasses.replace(self.base, q=(q[0] + STEP * k, *q[1:]))
                self.made += 1
                if saver is None:
                    continue
                now = time.monotonic()
                offers.append(now)
                saver.offer_state(s, state)
                if now >= next_attempt[s]:
                    next_attempt[s] = now + ATTEMPT_EVERY
                    self.attempts_recorded += 1
                    saver.record_attempt(
                        s, 1, "ex1", {"m": 1.0, "k": k}, f"{k * 0.01:.2f}", "right",
                        time.time(), on_done=self._done(now),
                    )  # fmt: skip
            tick += period
            self._stop.wait(max(0.0, tick - time.monotonic()))


def percentiles(values) -> str:
    if len(values) == 0:
        return "-"
    p50, p99 = np.percentile(np.asarray(values) * 1e3, [50, 99])
    return f"{p50:.1f} / {p99:.1f}"


def offer_latencies(offers: dict[int, list[float]], commits: dict[int, list[tuple[int, float]]]):
    """(written, every): offer → commit of each written state; offer → the first commit of it or
    of a later state of the same student, for every offer (those never covered are left out)."""
    written, every = [], []
    for s, times in offers.items():
        done = commits.get(s, [])
        if not done:
            continue
        k = np.array([v for v, _ in done])
        c = np.array([t for _, t in done])
        o = np.asarray(times)
        written.extend(c - o[k])
        # states are written in offer order, so a commit covers every earlier offer
        first = np.searchsorted(k, np.arange(len(o)), side="left")
        covered = first < len(k)
        every.extend(c[first[covered]] - o[covered])
    return written, every


def run(label: str, store, seconds: float, pairs: int) -> dict:
    cls = store.create_class(f"bench {label}", "pt")
    ids = [store.join(cls.code, f"Aluno {i}", f"b{i}")[0].id for i in range(STUDENTS)]
    base = TabState.new(ROBOT)
    timed = TimedStore(store, base.q[0])
    saver = Saver(timed, interval=1.0)

    model = base_model("planar_2r")
    classroom = Classroom(rate=30, engine="inline")
    for i in range(STUDENTS):
        classroom.add(i, Arm(model, q=[0.3 + 0.01 * i, -0.5], qd=[0.0, 0.0], running=True))
    students = Students(ids, base)
    classroom.start()
    students.start()

    def window() -> float:
        t0, n0 = time.monotonic(), classroom.ticks
        time.sleep(seconds)
        return (classroom.ticks - n0) / (time.monotonic() - t0)

    time.sleep(1.0)  # warm-up
    saver.start()
    ticks: dict[bool, list[float]] = {False: [], True: []}  # saving → ticks/s of each window
    elapsed, flushed = 0.0, True
    for i in range(2 * pairs + 1):  # without, with, without, …, without
        saving = i % 2 == 1
        students.saver = saver if saving else None
        t0 = time.monotonic()
        ticks[saving].append(window())
        if saving:
            elapsed += time.monotonic() - t0
            students.saver = None
            flushed &= saver.flush(timeout=10.0)
            time.sleep(0.5)  # the saver idle again before the next window
    saver.stop(timeout=5.0)
    students.stop()
    classroom.stop()

    written, every = offer_latencies(students.offers, timed.commits)
    state_writes = sum(len(c) for c in timed.commits.values())
    rows = store.attempts(ids[0])
    assert all(r.verdict == "right" for r in rows)
    return {
        "ticks/s without saving, mean": f"{np.mean(ticks[False]):.1f}",
        "ticks/s with saving, mean": f"{np.mean(ticks[True]):.1f}",
        "ticks/s without, each window": " ".join(f"{r:.1f}" for r in ticks[False]),
        "ticks/s with, each window": " ".join(f"{r:.1f}" for r in ticks[True]),
        "state offers/s (all students)": f"{sum(map(len, students.offers.values())) / elapsed:.0f}",
        "state writes/s": f"{state_writes / elapsed:.1f}",
        "attempts acknowledged / recorded": f"{students.acknowledged} / {students.attempts_recorded}",
        "written state: offer → commit, ms p50 / p99": percentiles(written),
        "any offer → saved, ms p50 / p99": percentiles(every),
        "one database write, ms p50 / p99": percentiles(timed.write_seconds),
        "attempt → acknowledged, ms p50 / p99": percentiles(students.attempt_latency),
        "failed tries": str(students.failed_tries),
        "everything flushed at the end": "yes" if flushed else "NO",
    }


# ---------------------------------------------------------------------- a throw-away PostgreSQL
@contextlib.contextmanager
def throwaway_postgres():
    """A PostgreSQL cluster in a temp folder on a free port (run as the ``postgres`` user when
    root); yields its URL, or a string saying why there is none (then nothing was started)."""
    bins = sorted(Path("/usr/lib/postgresql").glob("*/bin/initdb"))
    if not bins:
        yield None, "no PostgreSQL server here (apt-get install postgresql)"
        return
    bin_dir = bins[-1].parent
    run_as: list[str] = []
    folder = Path(tempfile.mkdtemp(prefix="db_load_pg_"))
    if os.geteuid() == 0:  # the server refuses to run as root
        try:
            user = pwd.getpwnam("postgres")
        except KeyError:
            shutil.rmtree(folder, ignore_errors=True)
            yield None, "root, and no postgres user to run the server as"
            return
        os.chown(folder, user.pw_uid, user.pw_gid)
        run_as = ["runuser", "-u", "postgres", "--"]
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    data, logfile = folder / "data", folder / "log"
    started = False
    try:
        quiet = dict(check=True, capture_output=True, text=True)
        subprocess.run(
            [*run_as, str(bin_dir / "initdb"), "-D", str(data), "-A", "trust", "-U", "postgres"],
            **quiet,
        )
        options = f"-p {port} -k {folder} -c listen_addresses=127.0.0.1"
        subprocess.run(
            [*run_as, str(bin_dir / "pg_ctl"), "-D", str(data), "-l", str(logfile)]
            + ["-o", options, "-w", "start"],
            **quiet,
        )
        started = True
        yield f"postgresql+psycopg://postgres@127.0.0.1:{port}/postgres", None
    except subprocess.CalledProcessError as e:
        yield None, f"could not start PostgreSQL: {(e.stderr or e.stdout or '').strip()[:300]}"
    finally:
        if started:
            subprocess.run(
                [*run_as, str(bin_dir / "pg_ctl"), "-D", str(data), "-m", "fast", "stop"],
                capture_output=True,
            )
        shutil.rmtree(folder, ignore_errors=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=8.0, help="length of each window, s")
    parser.add_argument(
        "--pairs", type=int, default=2, help="windows with saving (each between two without)"
    )
    parser.add_argument("--postgres", metavar="URL", help="a PostgreSQL database to use")
    parser.add_argument("--no-postgres", action="store_true", help="SQLite only")
    args = parser.parse_args()

    results: dict[str, dict] = {}
    notes: list[str] = []
    with tempfile.TemporaryDirectory(prefix="db_load_") as folder:
        store = open_store(data_dir=folder)
        try:
            print(f"SQLite: {store.where} …", flush=True)
            results["SQLite"] = run("sqlite", store, args.seconds, args.pairs)
        finally:
            store.close()
    if not args.no_postgres:
        with contextlib.ExitStack() as stack:
            url, why = args.postgres, None
            if url is None:
                url, why = stack.enter_context(throwaway_postgres())
            if url is None:
                notes.append(f"PostgreSQL not measured: {why}")
            else:
                store = open_store(url)
                try:
                    print(f"PostgreSQL: {store.where} …", flush=True)
                    results["PostgreSQL"] = run("postgresql", store, args.seconds, args.pairs)
                finally:
                    store.close()

    names = list(results)
    keys = list(next(iter(results.values())))
    width = max(map(len, keys))
    print()
    print(
        f"{STUDENTS} students, {OFFER_RATE:.0f} state offers/s each ({ROBOT}), an attempt every "
        f"{ATTEMPT_EVERY:.0f} s each, one Saver (interval 1 s); classroom: {STUDENTS} planar_2r "
        f"arms at 30 ticks/s (inline); windows of {args.seconds:.0f} s; {os.cpu_count()} CPUs"
    )
    cols = [max(len(n), *(len(v) for v in results[n].values())) for n in names]
    print(f"{'':{width}}  " + "  ".join(f"{n:>{w}}" for n, w in zip(names, cols, strict=True)))
    for key in keys:
        cells = (f"{results[n][key]:>{w}}" for n, w in zip(names, cols, strict=True))
        print(f"{key:{width}}  " + "  ".join(cells))
    for note in notes:
        print(note)


if __name__ == "__main__":
    main()
