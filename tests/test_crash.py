"""Issue 13's crash acceptance: a server killed with SIGKILL mid-class (10 simulated students)
loses at most the last second of their state and no attempt that was acknowledged.

``python -m app --data DIR`` runs in a process (and session) of its own. Each of ten students
has a lab tab through the app's relay, carrying their resume cookie (``dinamica_resume``) as a
browser does after ``/lab/?resume=CODE``: the tab comes back to the student's saved state by
itself (a θ₁ prepared for each one, so the test knows the panel is the student's). Each student
then drags its θ₁ slider (viser's ``GuiUpdateMessage``, :data:`SEND_EVERY`, every value its own
and recorded with the time it was sent) and records exercise attempts through the JSON API
(``POST /api/me/attempts``; a 201 is the acknowledgement). The server is killed with SIGKILL
(its whole process group: the web app, the lab and the engine) while all of that goes on.

Then, on the same folder, a new store must open (SQLite's WAL recovered, the file intact), and
for every student:

- the saved state's θ₁ is a value that student sent, and the lab (its scene drew each value it
  applied: the elbow's echo, :data:`ELBOW`) had applied nothing newer earlier than
  :data:`SAVE_LOSS_ALLOWED` before the kill. The lab writes a student's state at most every
  0.8 s (``SAVE_INTERVAL``, :class:`app.store.saver.Saver`), so a kill loses what the lab had
  in the last second at most; 1.2 s allows for a write on a loaded 2-core machine. The way from
  the student to the lab (the relay, the lab's input queue) is measured apart, sent → drawn,
  and only bounded (:data:`LAG_ALLOWED`): on a loaded machine it alone has added ~0.5 s, and it
  is the lab's responsiveness, not its saving. Five values a second per student (50 a second
  for the class) keep the lab's one process below saturation; ten students all dragging at a
  browser's 20 a second saturate it and the lab's input lag alone adds ~0.5–1 s;
- every acknowledged attempt is there (by its answer, typed uniquely), none twice, none that was
  never sent.

Last, a restarted server gives one student's tab its saved θ₁ back, again by the cookie alone.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import socket
import sqlite3
import subprocess
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path

import httpx
import msgspec
import pytest
import viser
import zstandard
from conftest import TAB_CAMERA
from websockets.sync.client import connect

from app.lab.state import TabState
from app.store import open_store

pytestmark = pytest.mark.slow  # servers in processes of their own, on sockets

ROOT = Path(__file__).resolve().parents[1]
STUDENTS = 10
DRIVE_SECONDS = 6.0  # s the class works before the kill
SEND_EVERY = 0.2  # s between a student's slider values (5 a second: 50 moves a second in all)
ATTEMPT_EVERY = 1.0  # s between a student's attempts (10 a second in all)
SAVE_LOSS_ALLOWED = 1.2  # s: "at most the last second" (SAVE_INTERVAL 0.8 s + a write, 2 cores)
LAG_ALLOWED = 3.0  # s from a value sent to the lab drawing it (the lab answering at all)
ELBOW = "/lab/links/b0"
"""The planar 2R's first body node in the scene (the elbow's is nested below it, at (1, 0, 0) in
its frame): its orientation R₀ puts the elbow at R₀ (1, 0, 0) = (sin θ₁, 0, cos θ₁) (l₁ = 1 m,
the arm in the x-z plane), so it tells which θ₁ the lab had applied, and when."""
LESSON, EXERCISE = 5, "m11"  # a planar 2R lesson's exercise (any answer is a row)
START_TIMEOUT = 90.0
TAB_TIMEOUT = 60.0


def base(i: int) -> float:
    """Student ``i`` sends θ₁ = base + 0.001·k, k = 1, 2, …: values no other student sends."""
    return -2.9 + 0.55 * i


def prepared(i: int) -> float:
    """Student ``i``'s θ₁ saved before the class (never sent: the tab shows it once resumed)."""
    return base(i) + 0.5


def sent_after(sent: list[tuple[float, float]], j: int) -> set[float]:
    """The values sent after the ``j``-th (the saved one)."""
    return {v for _, v in sent[j + 1 :]}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(data: Path, port: int, log) -> subprocess.Popen:
    """``python -m app --data DATA --port PORT`` in a session of its own, up and answering."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "--data", str(data), "--port", str(port)],
        cwd=ROOT,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    deadline = time.monotonic() + START_TIMEOUT
    while time.monotonic() < deadline:
        assert proc.poll() is None, f"python -m app exited with {proc.returncode}"
        with contextlib.suppress(httpx.HTTPError):
            if httpx.get(f"http://127.0.0.1:{port}/", timeout=2).status_code == 200:
                return proc
        time.sleep(0.05)
    raise AssertionError(f"python -m app did not answer on port {port} in {START_TIMEOUT} s")


def _kill(proc: subprocess.Popen) -> None:
    """SIGKILL to the server's whole process group (its engine process too)."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
    with contextlib.suppress(subprocess.TimeoutExpired):
        proc.wait(timeout=10)


class RelayTab:
    """A lab tab through the app's relay with a student's resume cookie, as a browser opens it.

    A reader thread keeps the GUI elements the server has created and not removed (viser
    1.1.1's frames: two 8-byte lengths, then zstd-compressed msgpack ``{"messages": [...]}``).
    """

    def __init__(self, port: int, resume_code: str):
        self.ws = connect(
            f"ws://127.0.0.1:{port}/lab/ws",
            additional_headers={
                "Origin": f"http://127.0.0.1:{port}",
                "Cookie": f"dinamica_resume={resume_code}",
            },
            subprotocols=[f"viser-v{viser.__version__}"],
            max_size=None,
            open_timeout=30,
        )
        self.elements: dict[str, dict] = {}  # uuid → its creation message (value kept current)
        self.lock = threading.Lock()
        self.watching = True  # decode the panel (until theta1 has found the slider)
        self.echoes: list[tuple[float, float]] = []  # (monotonic time received, θ₁ drawn)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self.ws.send(msgspec.msgpack.encode({"type": "ViewerCameraMessage", **TAB_CAMERA}))

    def _read(self) -> None:
        zstd = zstandard.ZstdDecompressor()
        decode = msgspec.msgpack.Decoder().decode
        try:
            for frame in self.ws:
                if not isinstance(frame, bytes) or len(frame) < 16:
                    continue
                n = int.from_bytes(frame[:8], "little")
                m = int.from_bytes(frame[8:16], "little")
                inner = zstd.decompress(frame[16 : 16 + m], max_output_size=n)
                elbow = ELBOW.encode() in inner
                if not elbow and not (self.watching and b"Gui" in inner):
                    continue  # plots, other nodes: the test's CPU is left to the server
                at = time.monotonic()
                for msg in decode(inner).get("messages", []):
                    if msg.get("type") == "SetOrientationMessage" and msg.get("name") == ELBOW:
                        w, qx, qy, qz = msg["wxyz"]  # R₀'s first column: the elbow's position
                        x, z = 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qz - w * qy)
                        self.echoes.append((at, math.atan2(x, z)))
                    elif self.watching:
                        self._note(msg)
        except Exception:  # the connection closed (or the server was killed)
            pass

    def _note(self, msg: dict) -> None:
        kind = msg.get("type", "")
        with self.lock:
            if kind == "ResetGuiMessage":
                self.elements.clear()
            elif kind == "GuiRemoveMessage":
                self.elements.pop(msg.get("uuid"), None)
            elif kind == "GuiUpdateMessage":
                known = self.elements.get(msg.get("uuid"))
                for key, value in (msg.get("updates") or {}).items() if known else ():
                    if key == "value":
                        known["value"] = value
                    else:
                        known.setdefault("props", {})[key] = value
            elif kind.startswith("Gui") and "container_uuid" in msg and "uuid" in msg:
                self.elements[msg["uuid"]] = dict(msg)

    def theta1(self, value: float, number: str, timeout: float = TAB_TIMEOUT) -> str:
        """The uuid of the panel's θ₁ slider once the student's state is back: the Class folder
        names the student (``number``: the panel was rebuilt for them; the guest's panel, whose
        slider also shows ``value`` for a moment before it goes, is gone) and the slider shows
        ``value``, its folder still there."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                joined = any(
                    e.get("type") == "GuiMarkdownMessage"
                    and f"({number})" in str(e.get("props", {}).get("_markdown", ""))
                    for e in self.elements.values()
                )
                found = joined and [
                    uuid
                    for uuid, e in self.elements.items()
                    if e.get("type") == "GuiSliderMessage"
                    and str(e.get("props", {}).get("label", "")).startswith("θ1 ")
                    and abs(float(e.get("value", "nan")) - value) < 1e-9
                    and (e["container_uuid"] == "root" or e["container_uuid"] in self.elements)
                ]
            if found:
                self.watching = False
                return found[-1]
            time.sleep(0.05)
        raise AssertionError(f"no θ1 slider of student {number} showing {value} in {timeout} s")

    def move(self, uuid: str, value: float) -> None:
        self.ws.send(
            msgspec.msgpack.encode(
                {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}}
            )
        )

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.ws.close()


class Student:
    """One simulated student: their lab tab's θ₁ and their attempts, as sent and answered."""

    def __init__(self, i: int, student_id: int, number: str, resume_code: str):
        self.i, self.id, self.number, self.code = i, student_id, number, resume_code
        self.tab: RelayTab | None = None
        self.slider = ""
        self.token = ""
        self.sent: list[tuple[float, float]] = []  # (monotonic time before sending, θ₁)
        self.answers: list[str] = []  # every attempt sent
        self.acked: list[tuple[float, str]] = []  # (monotonic time of the 201, answer)
        self.refused: list[int] = []  # other statuses
        self.errors: list[str] = []

    def drive(self, stop: threading.Event) -> None:
        k = 0
        while not stop.is_set():
            k += 1
            value = round(base(self.i) + 0.001 * k, 6)
            at = time.monotonic()
            try:
                self.tab.move(self.slider, value)
            except Exception:
                break  # the server is gone
            self.sent.append((at, value))
            stop.wait(SEND_EVERY)

    def attempt(self, port: int, stop: threading.Event) -> None:
        k = 0
        headers = {"Authorization": f"Bearer {self.token}"}
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=10) as http:
            while not stop.is_set():
                k += 1
                answer = f"{self.i + 1}.{k:04d}"  # unique in the class
                self.answers.append(answer)
                try:
                    r = http.post(
                        "/api/me/attempts",
                        json={"lesson": LESSON, "exercise": EXERCISE, "answer": answer},
                        headers=headers,
                    )
                except httpx.HTTPError as e:
                    self.errors.append(type(e).__name__)
                    break  # the server is gone: no acknowledgement
                if r.status_code == 201:
                    assert r.json()["answer"] == answer
                    self.acked.append((time.monotonic(), answer))
                else:
                    self.refused.append(r.status_code)
                stop.wait(ATTEMPT_EVERY)


def test_a_sigkill_mid_class_loses_at_most_the_last_second_and_no_acknowledged_attempt(
    tmp_path,
):
    started = time.monotonic()
    data = tmp_path / "data"
    store = open_store(data_dir=data)
    try:
        klass = store.create_class("Turma do crash")
        students = []
        for i in range(STUDENTS):
            number = f"2027{i:03d}"
            info, code = store.join(klass.code, f"Estudante {i}", number)
            state = TabState.new("planar_2r")
            state = replace(state, q=(prepared(i), *state.q[1:]))
            store.save_state(info.id, state.to_json())
            students.append(Student(i, info.id, number, code))
    finally:
        store.close()

    logs = tmp_path / "server.log"
    procs: list[subprocess.Popen] = []
    tabs: list[RelayTab] = []
    stop = threading.Event()
    threads: list[threading.Thread] = []
    try:
        with logs.open("ab") as log:
            port = _free_port()
            procs.append(_start(data, port, log))
        # Every student's tab through the relay, resumed by its cookie alone.
        for s in students:
            s.tab = RelayTab(port, s.code)
            tabs.append(s.tab)
        for s in students:
            s.slider = s.tab.theta1(prepared(s.i), s.number)
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=10) as http:
            for s in students:
                r = http.post("/api/resume", json={"resume_code": s.code})
                assert r.status_code == 200, r.text
                s.token = r.json()["token"]
        # The class works; the server is killed in the middle of it.
        for s in students:
            threads.append(threading.Thread(target=s.drive, args=(stop,), daemon=True))
            threads.append(threading.Thread(target=s.attempt, args=(port, stop), daemon=True))
        for th in threads:
            th.start()
        time.sleep(DRIVE_SECONDS)
        killed_at = time.monotonic()
        _kill(procs[0])
        stop.set()
        for th in threads:
            th.join(timeout=15)
        assert not any(th.is_alive() for th in threads), "a student's thread did not end"
        for tab in tabs:
            tab.close()
        tabs.clear()

        # What the database kept, read by a new store on the same folder.
        database = data / "dinamica.sqlite3"
        assert Path(f"{database}-wal").exists(), "the kill should leave SQLite's WAL behind"
        store = open_store(data_dir=data)  # recovers the WAL; must not raise
        try:
            with contextlib.closing(sqlite3.connect(database)) as db:
                assert db.execute("PRAGMA integrity_check").fetchone() == ("ok",)
            report, problems, saved_q = [], [], {}
            for s in students:
                sent = [(at, v) for at, v in s.sent if at <= killed_at]
                if len(sent) < DRIVE_SECONDS / SEND_EVERY / 3:
                    problems.append(f"student {s.i}: only {len(sent)} values sent")
                    continue
                theta = TabState.from_json(store.load_state(s.id)).q[0]
                saved_q[s.i] = theta
                j = next((j for j, (_, v) in enumerate(sent) if abs(v - theta) < 1e-9), None)
                if j is None:
                    problems.append(
                        f"student {s.i}: the saved θ1 = {theta!r} is not a value they sent "
                        f"(prepared {prepared(s.i)}, sent {sent[0][1]}…{sent[-1][1]})"
                    )
                    continue
                # Applied: when the lab drew each value (its elbow's echo). Lost: from the
                # first value the lab had applied and not saved on, to the kill: what the
                # saver is answerable for. Lag: from a value sent to it drawn (the relay and
                # the lab's input queue on a loaded machine, not the saving).
                drawn: dict[float, float] = {}
                for at, angle in s.tab.echoes:
                    drawn.setdefault(round(angle, 6), at)
                applied = [(drawn[v], at, v) for at, v in sent if v in drawn]
                if len(applied) < len(sent) / 3:
                    problems.append(
                        f"student {s.i}: only {len(applied)} of {len(sent)} values seen drawn"
                    )
                    continue
                after = [a for a, _, v in applied if a <= killed_at and v in sent_after(sent, j)]
                lost = killed_at - min(after) if after else 0.0
                lag = max(a - at for a, at, _ in applied)
                behind = killed_at - sent[j][0]
                report.append((s.i, lost, lag, behind, len(sent)))
                if lost > SAVE_LOSS_ALLOWED:
                    problems.append(
                        f"student {s.i}: the lab had their values of the last {lost:.3f} s "
                        f"before the kill and did not save them (allowed {SAVE_LOSS_ALLOWED} s)"
                    )
                if lag > LAG_ALLOWED:
                    problems.append(
                        f"student {s.i}: a value took {lag:.3f} s to reach the lab's scene "
                        f"(allowed {LAG_ALLOWED} s)"
                    )
                # Attempts: every acknowledged one there, none twice, none never sent.
                rows = store.attempts(s.id)
                answers = [r.answer for r in rows]
                acked = [a for _, a in s.acked]
                if len(acked) < DRIVE_SECONDS / ATTEMPT_EVERY / 3:
                    problems.append(
                        f"student {s.i}: only {len(acked)} attempts acknowledged "
                        f"(refused: {s.refused}, errors: {s.errors})"
                    )
                missing = [a for a in acked if a not in answers]
                if missing:
                    problems.append(f"student {s.i}: acknowledged attempts lost: {missing}")
                if len(answers) != len(set(answers)):
                    problems.append(f"student {s.i}: attempts recorded twice: {answers}")
                if not set(answers) <= set(s.answers):
                    problems.append(f"student {s.i}: attempts never sent: {answers}")
                if any((r.lesson, r.exercise) != (LESSON, EXERCISE) for r in rows):
                    problems.append(f"student {s.i}: attempts of another exercise: {rows}")
        finally:
            store.close()
        print(
            "\ncrash: per student (i, applied and not saved s, worst lag sent → drawn s, "
            "saved value sent s before the kill, values sent): "
            + ", ".join(f"({i}, {a:.3f}, {b:.3f}, {c:.3f}, {n})" for i, a, b, c, n in report)
        )
        if report:
            print(
                f"crash: worst lost {max(r[1] for r in report):.3f} s, worst lag "
                f"{max(r[2] for r in report):.3f} s; attempts acknowledged "
                f"{sum(len(s.acked) for s in students)}, unanswered at the kill "
                f"{sum(len(s.answers) - len(s.acked) for s in students)}"
            )
        assert not problems, "\n".join(problems)

        # A restart: the first student's tab comes back to what was saved, by its cookie.
        with logs.open("ab") as log:
            port = _free_port()
            procs.append(_start(data, port, log))
        first = students[0]
        tab = RelayTab(port, first.code)
        tabs.append(tab)
        tab.theta1(saved_q[0], first.number)
    finally:
        stop.set()
        for tab in tabs:
            tab.close()
        for proc in procs:
            _kill(proc)
        print(f"crash: the test took {time.monotonic() - started:.1f} s")
