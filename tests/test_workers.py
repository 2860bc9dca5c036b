"""Lab workers (app.lab.workers): the tabs of one address served by several lab processes.

Real processes, real sockets through the app's relay: tabs go to the least-loaded worker, the
teacher's room reaches tabs on every worker, a killed worker is started again and a student's
tab comes back on a live one with the saved work, and workers whose app is killed stop and
exit by themselves.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import msgspec
import pytest
import viser
import zstandard
from conftest import TAB_CAMERA, wait_for
from websockets.sync.client import connect

from app.lab.state import TabState

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[1]
TIMEOUT = 90.0


class RelayTab:
    """A websocket through the app's relay (as a browser tab), keeping the text it receives."""

    def __init__(self, port: int, cookie: str | None = None):
        headers = {"Origin": f"http://127.0.0.1:{port}"}
        if cookie is not None:
            headers["Cookie"] = f"dinamica_resume={cookie}"
        self.ws = connect(
            f"ws://127.0.0.1:{port}/lab/ws",
            additional_headers=headers,
            subprotocols=[f"viser-v{viser.__version__}"],
            max_size=None,
            open_timeout=30,
        )
        self.inner: list[bytes] = []
        self.closed = threading.Event()
        threading.Thread(target=self._drain, daemon=True).start()
        self.ws.send(msgspec.msgpack.encode({"type": "ViewerCameraMessage", **TAB_CAMERA}))

    def _drain(self) -> None:
        # viser's frame: 8 bytes (msgpack length), 8 bytes (zstd length), zstd(msgpack), buffers
        zstd = zstandard.ZstdDecompressor()
        try:
            for frame in self.ws:
                if isinstance(frame, bytes):
                    n, m = (int.from_bytes(frame[k : k + 8], "little") for k in (0, 8))
                    self.inner.append(zstd.decompress(frame[16 : 16 + m], max_output_size=n))
        except Exception:
            pass
        self.closed.set()

    def saw(self, text: str) -> bool:
        mark = text.encode("utf-8")
        return any(mark in inner for inner in list(self.inner))

    def close(self) -> None:
        self.ws.close()


def _tabs(workers) -> list[int]:
    return [w.call("tab_count") for w in workers.workers]


def _hosting(pool, student_id: int):
    """The live workers where the student's tab is connected (a dying one counts as none)."""
    from app.lab.workers import WorkerError

    out = []
    for w in pool.workers:
        try:
            if w.alive and w.call("hosts", student_id):
                out.append(w)
        except WorkerError:
            pass
    return out


def test_tabs_spread_over_workers_the_teacher_reaches_all_and_a_killed_worker_comes_back(
    tmp_path,
):
    from app.server import start

    servers = start("127.0.0.1", 0, engine="inline", data_dir=tmp_path, workers=2)
    tabs: list[RelayTab] = []
    try:
        pool = servers.lab
        pids = [w.pid for w in pool.workers]
        assert len(set(pids)) == 2 and os.getpid() not in pids
        store = pool.store
        klass = store.create_class("Turma W")
        students = [store.join(klass.code, f"Aluno {i}", str(i)) for i in range(4)]
        saved = TabState.new("puma560", "en")
        for student, _ in students:
            store.save_state(student.id, saved.to_json())
        # Four students' tabs through the relay: two on each worker (the fewest tabs first).
        for _, code in students:
            tabs.append(RelayTab(servers.port, code))
        wait_for(lambda: _tabs(pool) == [2, 2], TIMEOUT, "two tabs on each worker")
        assert [w.sockets for w in pool.workers] == [2, 2]
        hosts = {}
        for student, _ in students:
            (hosts[student.id],) = wait_for(
                lambda s=student: _hosting(pool, s.id), TIMEOUT, "the student's tab resumed"
            )
        assert {w.index for w in hosts.values()} == {0, 1}
        # The teacher's room: the banner and a class change reach the tabs of both workers.
        assert pool.show_banner(klass.code, "Olhem o quadro / look at the board") == 4
        for tab in tabs:
            wait_for(lambda tab=tab: tab.saw("Olhem o quadro"), TIMEOUT, "the banner in a tab")
        assert pool.class_changed(klass.code) == 4
        assert store.get_class(klass.code).banner == "Olhem o quadro / look at the board"
        with pytest.raises(ValueError):
            pool.push_step(klass.code, 999, None)  # no such lesson: refused, as one lab's
        # A watch goes to the worker where the watched student is connected.
        first = students[0][0]
        watched = pool.acquire(first.id)
        pool.release(watched)
        assert watched is hosts[first.id]
        # kill -9 of one worker: its tabs' sockets close; it is started again; the student's
        # tab opened again lands on a live worker with the saved work.
        victim = hosts[first.id]
        os.kill(victim.pid, signal.SIGKILL)
        on_victim = [t for (s, _), t in zip(students, tabs, strict=True) if hosts[s.id] is victim]
        for tab in on_victim:
            assert tab.closed.wait(TIMEOUT), "a tab of the killed worker was not closed"
        reopened = RelayTab(servers.port, students[0][1])
        tabs.append(reopened)
        (back,) = wait_for(lambda: _hosting(pool, first.id), TIMEOUT, "the student back")
        assert back.pid != victim.pid
        wait_for(lambda: pool.restarts == 1, TIMEOUT, "the killed worker started again")
        assert len({w.pid for w in pool.workers} - set(pids)) == 1
        assert all(w.alive for w in pool.workers)
        # What the store holds for the student is what it had (the robot and language).
        state = TabState.from_json(store.load_state(first.id))
        assert (state.robot, state.lang) == ("puma560", "en")
    finally:
        for tab in tabs:
            tab.close()
        servers.stop()
    for pid in pids:
        wait_for(lambda pid=pid: not _alive(pid), 30, f"worker {pid} gone after stop")


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _children(pid: int) -> list[int]:
    out = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as f:
            out += [int(c) for c in f.read().split()]
    return out


def test_workers_of_a_killed_app_save_and_exit_by_themselves(tmp_path):
    """``python -m app --workers 2`` SIGKILLed: its workers see their pipe close, stop their
    labs (the saver writes what is pending) and exit; none is left behind."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    log = open(tmp_path / "log", "w+")
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "--data", str(tmp_path / "d"), "--port", str(port),
         "--workers", "2"],
        cwd=ROOT,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )  # fmt: skip
    try:
        import httpx

        def up():
            assert proc.poll() is None, "python -m app exited"
            try:
                return httpx.get(f"http://127.0.0.1:{port}/", timeout=2).status_code == 200
            except httpx.HTTPError:
                return False

        wait_for(up, 180, "the app up")
        workers = [p for p in _children(proc.pid) if "multiprocessing" in _cmdline(p)]
        workers = [p for p in workers if "spawn_main" in _cmdline(p) and _has_children(p)]
        assert len(workers) == 2, "two lab workers, each with its engine process"
        tab = RelayTab(port)
        # Served: its panel built and sent (the M table is in it). Not a count of frames: an idle
        # tab's whole panel can come in 5 websocket frames, and then nothing until it moves.
        wait_for(lambda: tab.saw('data-m="M"'), TIMEOUT, "a tab served")
        proc.kill()
        proc.wait(10)
        for pid in workers:
            wait_for(lambda pid=pid: not _alive(pid), 60, f"worker {pid} exited")
        tab.close()
    finally:
        if proc.poll() is None:
            proc.kill()
        with open(tmp_path / "log") as f:
            text = f.read()
        assert "Traceback" not in text, text
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except OSError:
            pass
        time.sleep(0)


def _cmdline(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline") as f:
            return f.read().replace("\0", " ")
    except OSError:
        return ""


def _has_children(pid: int) -> bool:
    try:
        return bool(_children(pid))
    except OSError:
        return False
