"""Abuse benchmark (not a test): what one student can do to the classroom server, attack by attack.

    python bench/abuse.py                         # every attack against this checkout
    python bench/abuse.py --compare /tmp/before   # first against /tmp/before, then this checkout
    python bench/abuse.py --only heavy,flood --quick --json /tmp/abuse.json

The server under test runs as ``python -m app --host 127.0.0.1 --port P`` (cwd and PYTHONPATH =
the source folder), everything goes to loopback only: the victims join from 127.0.0.1, the
attackers from 127.0.0.2 (a classroom machine to the server). Three *victims* join like browser tabs
(``ws://127.0.0.1:P/lab/ws``, subprotocol ``viser-v1.1.1``, ``Origin: http://127.0.0.1:P``, one
camera message) and press their simulation's play button (the default robot, the planar 2R).
They run in a thread with an event loop of their own, so a busy attacker (this same process)
cannot delay their frames; the attackers are asyncio clients kept light (a few % of a core).

Victim fps = websocket frames per second a victim receives that contain at least one
``SetOrientationMessage`` (a scene node's pose: the arm's links move), counted over a window.
The classroom ticks 30 times a second, so a healthy victim shows ~30. Each attack measures the
victims' baseline (right before it, same server), the fps during the attack (the slowest victim,
and its ratio to the baseline mean) and after it, the server's RSS (server process and all its
descendants, /proc VmRSS) before and after, and an outcome. A fresh server is started for the
attacks that measure memory or damage it (churn, idle60, chunked, body60, stall, sigterm; and
after huge_theta), and whenever a reused server's baseline has dropped.

Attacks: origin, foreign_ws, headers (web checks); heavy, heavy3 (Panda at Δt 1e-4 s, time
scale 2, one or three tabs); flood (~4,000 slider updates/s on one socket); opcount (ten tabs
press "Contar operações" again and again); api (two loops of 10,000-state Panda requests);
huge_theta (θ = 1e308, NaN; θ̇ = 1e308 and play); churn (1,000 connect/close); idle60 (60 tabs
for 5 s); chunked (300 MB chunked POST); body60 (60 MB Content-Length POST); stall (SIGSTOP the
engine process); sigterm (SIGTERM the server, then restart on the same port).

Targets: victims ≥ 80 % of their baseline during every attack; RSS after 1,000 connect/close
within +50 MB; a 300 MB chunked body refused in ≤ 1 s with RSS ≤ +50 MB; a stalled engine noticed
and the class moving again within 5 s. The machine is shared: each result carries the load
average, and a baseline well below 30 fps means the machine was busy.

Every step has a hard timeout; a failed step says what failed in its outcome; the servers (whole
process groups) are killed at exit, also on Ctrl+C, which prints the table measured so far.
Wire protocol helpers: ``bench/_wire.py``.
"""

from __future__ import annotations

import argparse
import asyncio
import bisect
import collections
import contextlib
import importlib.util
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))

import _wire  # noqa: E402

HOST = "127.0.0.1"  # loopback only, always
ATTACKER = "127.0.0.2"
"""The attacker's source address: another loopback alias, which the server counts as a
classroom machine (only 127.0.0.1, this machine's own programs, skips its per-address limits);
the victims and the idle class join from 127.0.0.1."""
SUBPROTOCOL = "viser-v1.1.1"
EVIL = "evil.example"
MB = 1024 * 1024


def log(message: str) -> None:
    print(message, flush=True)


def now() -> float:
    return time.monotonic()


# ====================================================================== settings
class Settings:
    def __init__(self, quick: bool):
        self.quick = quick
        self.base = 2.0 if quick else 4.0  # baseline window, s
        self.during = 5.0 if quick else 10.0  # attack window, s
        self.after = 2.0 if quick else 4.0  # after window, s
        self.flood = 4.0 if quick else 8.0
        self.flood_rate = 4000.0
        self.api = 5.0 if quick else 10.0
        self.churn_n = 300 if quick else 1000
        self.churn_workers = 4
        self.churn_after = 5.0 if quick else 10.0
        self.churn_cap = 60.0 if quick else 150.0  # the burst gives up after this, s
        self.idle_n = 60
        self.idle_stay = 2.0 if quick else 5.0
        self.idle_after = 5.0 if quick else 10.0
        self.chunked_mb = 300
        self.body_mb = 60
        self.body_wait = 30.0 if quick else 45.0  # wait for an answer once all is sent, s
        self.stall_giveup = 12.0 if quick else 20.0
        self.opcount_tabs = 10
        self.rebind_giveup = 20.0 if quick else 65.0  # sigterm: retry binding the port this long


# ====================================================================== /proc
def _ppid_map() -> dict[int, list[int]]:
    kids: dict[int, list[int]] = collections.defaultdict(list)
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as f:
                stat = f.read()
            kids[int(stat.rsplit(b")", 1)[1].split()[1])].append(int(entry))
        except (OSError, ValueError, IndexError):
            pass
    return kids


def family(pid: int) -> list[int]:
    """``pid`` and all its descendants (walking /proc/*/stat ppid)."""
    kids = _ppid_map()
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(kids.get(p, ()))
    return out


def rss_of(pids) -> float:
    total = 0
    for p in pids:
        try:
            with open(f"/proc/{p}/status") as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        total += int(line.split()[1])
                        break
        except OSError:
            pass
    return total / 1024


def cmdline(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            state = f.read().rsplit(b")", 1)[1].split()[0]
        return state != b"Z"
    except (OSError, IndexError):
        return False


def mem_available_mb() -> float:
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) / 1024
    except OSError:
        pass
    return math.inf


def free_port() -> int:
    with socket.socket() as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


# ====================================================================== raw HTTP
async def read_head(reader: asyncio.StreamReader) -> tuple[int, dict[str, str]]:
    raw = await reader.readuntil(b"\r\n\r\n")
    lines = raw.decode("latin-1").split("\r\n")
    parts = lines[0].split(" ", 2)
    status = int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else 0
    headers = {}
    for line in lines[1:]:
        if ":" in line:
            k, v = line.split(":", 1)
            headers[k.strip().lower()] = v.strip()
    return status, headers


async def http(
    port: int,
    method: str,
    path: str,
    *,
    headers: dict | None = None,
    body: bytes | None = None,
    timeout: float = 20.0,
    keep_body: bool = True,
    source: str | None = None,
) -> tuple[int, dict[str, str], bytes]:
    """One HTTP/1.1 request (Connection: close) to 127.0.0.1:port; the raw response body."""

    async def go():
        reader, writer = await asyncio.open_connection(
            HOST, port, local_addr=None if source is None else (source, 0)
        )
        try:
            head = f"{method} {path} HTTP/1.1\r\nHost: {HOST}:{port}\r\nConnection: close\r\n"
            for k, v in (headers or {}).items():
                head += f"{k}: {v}\r\n"
            if body is not None:
                head += f"Content-Length: {len(body)}\r\n"
            writer.write(head.encode() + b"\r\n")
            if body:
                view = memoryview(body)
                for i in range(0, len(body), MB):
                    writer.write(view[i : i + MB])
                    await writer.drain()
                    await asyncio.sleep(0)
            await writer.drain()
            status, hdrs = await read_head(reader)
            chunks = []
            while True:
                data = await reader.read(1 << 20)
                if not data:
                    break
                if keep_body:
                    chunks.append(data)
            return status, hdrs, b"".join(chunks)
        finally:
            writer.close()
            with contextlib.suppress(Exception):
                await asyncio.wait_for(writer.wait_closed(), 1)

    return await asyncio.wait_for(go(), timeout)


async def answers(port: int) -> bool:
    try:
        status, _, _ = await http(port, "GET", "/", timeout=2, keep_body=False)
        return status > 0
    except Exception:
        return False


# ====================================================================== the server under test
LIVE: set = set()
INTERRUPTED = False  # set by Ctrl+C / SIGTERM: no new server starts, the run stops


class Server:
    """``python -m app`` from one source folder, in a session of its own (its group = its pid)."""

    def __init__(self, source: Path, port: int | None = None):
        self.source = Path(source)
        self.port = port or free_port()
        self.proc: subprocess.Popen | None = None
        fd, self.log_path = tempfile.mkstemp(prefix="abuse-server-", suffix=".log")
        os.close(fd)

    @property
    def pid(self) -> int:
        return self.proc.pid

    def running(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def spawn(self) -> None:
        if INTERRUPTED:
            raise RuntimeError("interrupted")
        env = dict(os.environ, PYTHONPATH=str(self.source), PYTHONUNBUFFERED="1")
        with open(self.log_path, "ab") as out:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "app", "--host", HOST, "--port", str(self.port)],
                cwd=self.source,
                env=env,
                stdin=subprocess.DEVNULL,
                stdout=out,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
        LIVE.add(self)

    async def wait_ready(self, timeout: float = 90.0) -> float:
        t0 = now()
        while now() - t0 < timeout:
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited with {self.proc.returncode}: {self.tail()}")
            if await answers(self.port):
                return now() - t0
            await asyncio.sleep(0.2)
        raise RuntimeError(f"server did not answer GET / within {timeout:.0f} s: {self.tail()}")

    async def start(self, timeout: float = 90.0) -> float:
        self.spawn()
        return await self.wait_ready(timeout)

    def tail(self, n: int = 3) -> str:
        try:
            lines = Path(self.log_path).read_text(errors="replace").strip().splitlines()
        except OSError:
            return ""
        return " / ".join(line.strip() for line in lines[-n:])[-300:]

    def family(self) -> list[int]:
        return family(self.pid) if self.running() else []

    def rss(self) -> float:
        return rss_of(self.family())

    def engine_pid(self) -> int | None:
        """The engine process: a python child of the server started by multiprocessing's spawn."""
        for p in self.family()[1:]:
            line = cmdline(p)
            if "python" in line and "spawn_main" in line:
                return p
        return None

    def _kill_group(self, pids=()) -> None:
        for p in pids:
            with contextlib.suppress(OSError):
                os.kill(p, signal.SIGCONT)
                os.kill(p, signal.SIGKILL)
        if self.proc is not None:
            with contextlib.suppress(OSError):
                os.killpg(self.proc.pid, signal.SIGKILL)

    async def stop(self, timeout: float = 10.0) -> str:
        """SIGINT, SIGKILL after ``timeout``; every leftover of its group killed. Says how."""
        if self.proc is None:
            return "not started"
        fam = family(self.pid) if self.running() else []
        how = "already gone"
        if self.running():
            with contextlib.suppress(OSError):
                for p in fam[1:]:
                    os.kill(p, signal.SIGCONT)  # a stopped engine cannot exit
                os.kill(self.pid, signal.SIGINT)
            t0 = now()
            while self.proc.poll() is None and now() - t0 < timeout:
                await asyncio.sleep(0.05)
            how = (
                f"exited {self.proc.returncode} in {now() - t0:.1f} s"
                if self.proc.poll() is not None
                else "killed (no exit 10 s after SIGINT)"
            )
        self._kill_group(fam)
        with contextlib.suppress(Exception):
            self.proc.wait(timeout=5)
        LIVE.discard(self)
        self.drop_log()
        return how

    def drop_log(self) -> None:
        """Delete the server's log (what a failure needs from it is already in the outcome)."""
        with contextlib.suppress(OSError):
            os.unlink(self.log_path)

    def kill_now(self) -> None:
        if self.proc is None:
            return
        fam = family(self.pid) if self.running() else []
        self._kill_group(fam)
        with contextlib.suppress(Exception):
            self.proc.wait(timeout=5)
        LIVE.discard(self)
        self.drop_log()


def kill_all_servers() -> None:
    for server in list(LIVE):
        server.kill_now()


# ====================================================================== a browser-like tab
class Tab:
    """A websocket client that joins the lab like a browser tab.

    It counts the frames that move the arm (see the module docstring) and, while ``track_gui``
    is on (or for the uuids in ``watch``), keeps the GUI elements it was sent: uuid → type, label,
    value, props.
    """

    def __init__(self, name: str, *, track_gui: bool = True, count_arm: bool = True, decode=True):
        self.name = name
        self.track_gui = track_gui
        self.count_arm = count_arm
        self.decode = decode
        self.keep_poses = False
        self.ws = None
        self.task: asyncio.Task | None = None
        self.gui: dict[str, dict] = {}
        self.arm: list[float] = []
        self.frames = 0
        self.watch: set[str] = set()
        self._watch_b: list[bytes] = []
        self.updates: list[tuple[float, str, dict]] = []
        self.poses: dict[tuple[str, str], tuple] = {}
        self.nonfinite_poses = 0
        self.changed = asyncio.Event()
        self.last_gui_change = 0.0
        self.resent = 0  # values sent again after the server put a field back
        self.notes: list[str] = []
        self.closed_at: float | None = None
        self.close_code: int | None = None
        self.close_frame = False
        self.error = ""

    # ------------------------------------------------------------------ connection
    async def open(
        self,
        port: int,
        *,
        origin: str | None = "same",
        timeout: float = 30.0,
        source: str | None = None,
    ):
        from websockets.asyncio.client import connect

        extra = {} if source is None else {"local_addr": (source, 0)}
        if origin == "same":
            origin = f"http://{HOST}:{port}"
        self.ws = await asyncio.wait_for(
            connect(
                f"ws://{HOST}:{port}/lab/ws",
                subprotocols=[SUBPROTOCOL],
                origin=origin,
                max_size=None,
                compression=None,
                ping_interval=None,
                open_timeout=timeout,
                close_timeout=3,
                **extra,
            ),
            timeout + 5,
        )
        await self.ws.send(_wire.CAMERA_BYTES)
        self.task = asyncio.create_task(self._reader())
        return self

    @property
    def done(self) -> bool:
        return self.closed_at is not None

    def describe_close(self) -> str:
        if not self.done:
            return "open"
        if self.error:
            return f"this client's reader failed: {self.error}"
        if self.close_frame:
            return f"close frame {self.close_code}"
        return f"no close frame ({self.close_code or 1006})"

    async def send(self, data: bytes) -> None:
        await self.ws.send(data)

    async def set_and_check(self, uuid: str, value, tries: int = 4, wait: float = 0.4) -> bool:
        """Send a value the way a browser does (the field then shows it) and send it again if the
        server puts the field back to something else (it re-fills inputs after some changes)."""
        self.watch.add(uuid)
        self._watch_b = [u.encode() for u in self.watch]
        for _attempt in range(tries):
            g = self.gui.get(uuid)
            if g is not None:
                g["value"] = value
            await self.send(_wire.set_value(uuid, value))
            await asyncio.sleep(wait)
            g = self.gui.get(uuid)
            if g is None:
                return False  # the element is gone (a panel rebuilt meanwhile)
            if g["value"] == value:
                return True
            self.resent += 1
        return False

    async def close(self) -> None:
        if self.ws is not None:
            with contextlib.suppress(Exception):
                await asyncio.wait_for(self.ws.close(), 4)
        if self.task is not None:
            self.task.cancel()
            await asyncio.wait({self.task}, timeout=2)  # (a cancel of our own still propagates)

    def set_watch(self, uuids) -> None:
        self.watch = set(uuids)
        self._watch_b = [u.encode() for u in self.watch]

    async def _reader(self) -> None:
        ws = self.ws
        try:
            async for frame in ws:
                t = now()
                self.frames += 1
                if not self.decode or not isinstance(frame, bytes):
                    continue
                inner = _wire.payload(frame)
                if self.count_arm and _wire.moves_arm(inner):
                    self.arm.append(t)
                if self.track_gui or self.keep_poses or any(u in inner for u in self._watch_b):
                    self._apply(_wire.decode(inner), t)
        except asyncio.CancelledError:
            raise
        except Exception as e:  # a closed socket is normal; anything else is recorded
            if type(e).__name__ not in ("ConnectionClosedOK", "ConnectionClosedError"):
                self.error = f"{type(e).__name__}: {e}"
        finally:
            self.closed_at = now()
            rcvd = getattr(getattr(ws, "protocol", None), "close_rcvd", None)
            self.close_frame = rcvd is not None
            self.close_code = rcvd.code if rcvd is not None else getattr(ws, "close_code", None)
            self.changed.set()

    def _apply(self, messages: list[dict], t: float) -> None:
        changed = False
        for m in messages:
            ty = m.get("type", "")
            if ty == "GuiUpdateMessage":
                uuid = m.get("uuid")
                updates = m.get("updates") or {}
                g = self.gui.get(uuid)
                if g is not None:
                    for k, v in updates.items():
                        if k == "value":
                            g["value"] = v
                        else:
                            g["props"][k] = v
                            if k == "label":
                                g["label"] = v
                    changed = True
                if uuid in self.watch:
                    self.updates.append((t, uuid, updates))
            elif ty == "GuiRemoveMessage":
                self.gui.pop(m.get("uuid"), None)
                changed = True
            elif ty == "ResetGuiMessage":
                self.gui.clear()
                changed = True
            elif ty.startswith("Gui") and "uuid" in m and isinstance(m.get("props"), dict):
                props = m["props"]
                self.gui[m["uuid"]] = {
                    "type": ty,
                    "label": props.get("label"),
                    "value": m.get("value"),
                    "props": props,
                }
                changed = True
            elif self.keep_poses and ty in ("SetOrientationMessage", "SetPositionMessage"):
                value = m.get("wxyz") if ty == "SetOrientationMessage" else m.get("position")
                if value is not None:
                    value = tuple(value)
                    if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in value):
                        self.nonfinite_poses += 1
                    self.poses[(ty, m.get("name", ""))] = value
        if changed:
            self.last_gui_change = t
            self.changed.set()

    # ------------------------------------------------------------------ GUI
    def find(self, pred) -> str | None:
        for uuid, g in list(self.gui.items()):
            if pred(uuid, g):
                return uuid
        return None

    async def wait_gui(self, pred, timeout: float, what: str) -> str:
        deadline = now() + timeout
        while True:
            uuid = self.find(pred)
            if uuid is not None:
                return uuid
            if self.done:
                raise RuntimeError(
                    f"{self.name}: socket closed ({self.describe_close()}) before {what}"
                )
            remaining = deadline - now()
            if remaining <= 0:
                raise TimeoutError(f"{self.name}: no {what} after {timeout:.0f} s")
            self.changed.clear()
            with contextlib.suppress(asyncio.TimeoutError):
                await asyncio.wait_for(self.changed.wait(), min(remaining, 0.5))

    async def quiet(self, seconds: float, timeout: float) -> None:
        """Wait until no GUI element has changed for ``seconds`` (a panel being built is done)."""
        deadline = now() + timeout
        while now() - self.last_gui_change < seconds and now() < deadline:
            await asyncio.sleep(0.05)

    def fps(self, t0: float, t1: float) -> float:
        if t1 <= t0:
            return 0.0
        return (bisect.bisect_right(self.arm, t1) - bisect.bisect_left(self.arm, t0)) / (t1 - t0)

    def arm_since(self, t0: float) -> int:
        return len(self.arm) - bisect.bisect_left(self.arm, t0)


# ====================================================================== labels (the source's i18n)
class Labels:
    """The pt-BR labels the attacks look for, read from the source's ``app/lab/i18n.py``."""

    FALLBACK = {
        "play": "▶ Iniciar",
        "dt": "Passo Δt [s]",
        "time_scale": "Escala de tempo",
        "cost_button": "Contar operações n = 1…12",
    }

    def __init__(self, source: Path):
        self.text = dict(self.FALLBACK)
        self.note = ""
        try:
            spec = importlib.util.spec_from_file_location(
                f"_abuse_i18n_{abs(hash(str(source)))}", Path(source) / "app/lab/i18n.py"
            )
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            for key in self.FALLBACK:
                self.text[key] = module.t(key, "pt")
        except Exception as e:
            self.note = f"i18n not read ({type(e).__name__}: {e}); built-in labels"

    def __getattr__(self, key):
        try:
            return self.__dict__["text"][key]
        except KeyError:
            raise AttributeError(key) from None


def is_button(label: str):
    return lambda u, g: g["type"] == "GuiButtonMessage" and g["label"] == label


def is_theta_slider(i: int = 1):
    return lambda u, g: (
        g["type"] == "GuiSliderMessage" and str(g["label"] or "").startswith(f"θ{i} ")
    )


def is_theta_dot(i: int = 1):
    return lambda u, g: (
        g["type"] == "GuiNumberMessage" and str(g["label"] or "").startswith(f"θ̇{i} ")
    )


# ====================================================================== helpers
def fmt_fps(x) -> str:
    return "—" if x is None else f"{x:.1f}"


def mean(xs) -> float:
    xs = list(xs)
    return sum(xs) / len(xs) if xs else 0.0


def panda_option(g: dict) -> str | None:
    if g["type"] != "GuiDropdownMessage":
        return None
    for option in g["props"].get("options") or ():
        if "panda" in str(option).lower():
            return option
    return None


async def gather_limited(coros, limit: int):
    sem = asyncio.Semaphore(limit)

    async def one(c):
        async with sem:
            return await c

    return await asyncio.gather(*(one(c) for c in coros), return_exceptions=True)


async def close_all(tabs) -> None:
    await asyncio.gather(*(t.close() for t in tabs), return_exceptions=True)


def json_rows(n_rows: int, width: int = 7) -> bytes:
    row = "[" + ", ".join(f"0.{k + 1}234567" for k in range(width)) + "]"
    return ", ".join([row] * n_rows).encode()


class RssSampler:
    """The server's RSS every 50 ms (its family refreshed every second); the peak."""

    def __init__(self, server: Server):
        self.server = server
        self.peak = 0.0
        self.last = 0.0
        self.task = asyncio.create_task(self._run())

    async def _run(self):
        pids, refreshed = [], 0.0
        while True:
            if now() - refreshed > 1.0:
                pids, refreshed = (family(self.server.pid) if self.server.running() else []), now()
            self.last = rss_of(pids)
            self.peak = max(self.peak, self.last)
            await asyncio.sleep(0.05)

    async def stop(self) -> float:
        self.task.cancel()
        await asyncio.wait({self.task}, timeout=2)
        return self.peak


# ====================================================================== the victims' own loop
class VictimLoop:
    """An event loop in a thread of its own for the victims' sockets."""

    def __init__(self):
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, name="victims", daemon=True)
        self.thread.start()

    async def call(self, coro):
        return await asyncio.wrap_future(asyncio.run_coroutine_threadsafe(coro, self.loop))

    def stop(self) -> None:
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(timeout=2)


VICTIM_LOOP: VictimLoop | None = None


async def join_victims(port: int, play_label: str, n: int = 3) -> list[Tab]:
    tabs = [Tab(f"victim{i}") for i in range(n)]
    try:
        results = await asyncio.gather(*(t.open(port) for t in tabs), return_exceptions=True)
        errors = [r for r in results if isinstance(r, BaseException)]
        if errors:
            raise RuntimeError(f"victims could not join: {type(errors[0]).__name__}: {errors[0]}")
        plays = await asyncio.gather(
            *(t.wait_gui(is_button(play_label), 60, "play button") for t in tabs)
        )
        t0 = now()
        for tab, uuid in zip(tabs, plays, strict=True):
            await tab.send(_wire.click(uuid))
        deadline = t0 + 20
        while now() < deadline and min(t.arm_since(t0) for t in tabs) < 10:
            await asyncio.sleep(0.1)
        got = [t.arm_since(t0) for t in tabs]
        if min(got) < 10:
            raise RuntimeError(f"victims pressed play but got {got} arm frames in 20 s")
    except BaseException:
        await close_all(tabs)
        raise
    for t in tabs:
        t.track_gui = False  # from now on only the cheap arm-frame check
    return tabs


# ====================================================================== one suite (one source)
class Suite:
    def __init__(self, source: Path, settings: Settings):
        self.source = Path(source)
        self.s = settings
        self.labels = Labels(self.source)
        self.server: Server | None = None
        self.victims: list[Tab] = []
        self.first_baseline: float | None = None
        self.dirty = False
        self.results: dict[str, dict] = {}
        self.starts: list[float] = []

    # ------------------------------------------------------------------ server and victims
    async def stop_server(self) -> str:
        await self.close_victims()
        if self.server is None:
            return ""
        how = await self.server.stop()
        self.server = None
        return how

    async def close_victims(self) -> None:
        tabs, self.victims = self.victims, []
        if tabs:
            with contextlib.suppress(Exception):
                await asyncio.wait_for(VICTIM_LOOP.call(close_all(tabs)), 15)

    async def fresh_server(self) -> None:
        await self.stop_server()
        self.server = Server(self.source)
        took = await self.server.start()
        self.starts.append(took)
        log(f"    server up on :{self.server.port} in {took:.1f} s (pid {self.server.pid})")
        await self.join_victims()
        self.first_baseline = None
        self.dirty = False

    async def join_victims(self) -> None:
        """Three victims, in a thread of their own with its own event loop (VICTIM_LOOP), so
        that an attacker's busy client loop cannot delay their frames."""
        await self.close_victims()
        self.victims = await VICTIM_LOOP.call(join_victims(self.server.port, self.labels.play))

    async def ensure(self, fresh: bool) -> str:
        note = ""
        if fresh or self.dirty or self.server is None or not self.server.running():
            await self.fresh_server()
        elif not self.victims or any(t.done for t in self.victims):
            note = "victims rejoined"
            await self.join_victims()
        return note

    def victims_fps(self, t0: float, t1: float) -> list[float]:
        return [t.fps(t0, t1) for t in self.victims]

    async def window(self, seconds: float) -> list[float]:
        t0 = now()
        await asyncio.sleep(seconds)
        return self.victims_fps(t0, now())

    # ------------------------------------------------------------------ running
    async def run(self, names: list[str]) -> dict[str, dict]:
        log(
            f"== {self.source}  (labels: play {self.labels.play!r}{'; ' + self.labels.note if self.labels.note else ''})"
        )
        try:
            for name in names:
                if INTERRUPTED:
                    break
                await self.run_one(name)
        finally:
            with contextlib.suppress(Exception):
                await asyncio.wait_for(self.stop_server(), 20)
        return self.results

    async def run_one(self, name: str) -> None:
        attack = ATTACKS[name]
        res: dict = {"name": name}
        self.results[name] = res
        log(f"  -- {name}: {attack.what}")
        t_start, cpu0 = now(), time.process_time()
        try:
            await asyncio.wait_for(self._run(attack, res), attack.timeout(self.s))
        except TimeoutError:
            res["outcome"] = (
                res.get("outcome", "") + f" FAILED: step timed out ({attack.timeout(self.s):.0f} s)"
            ).strip()
            self.dirty = True
        except Exception as e:
            res["outcome"] = (res.get("outcome", "") + f" FAILED: {type(e).__name__}: {e}").strip()
            self.dirty = True
        if attack.dirty_after:
            self.dirty = True
        res["seconds"] = round(now() - t_start, 1)
        res["client_cpu"] = 100.0 * (time.process_time() - cpu0) / max(now() - t_start, 1e-3)
        with contextlib.suppress(OSError):
            res["load"] = float(Path("/proc/loadavg").read_text().split()[0])
        cpu = res.get("client_cpu")
        log(f"     {summary(res)}  [{res['seconds']:.0f} s; this client {cpu:.0f} % of a core]")

    async def _run(self, attack, res: dict) -> None:
        notes = []
        note = await self.ensure(attack.fresh)
        if note:
            notes.append(note)
        if attack.lab:
            base = await self.window(self.s.base)
            if self.first_baseline is None:
                self.first_baseline = mean(base)
            elif min(base) < max(0.6 * self.first_baseline, 5.0):
                notes.append(f"fresh server (baseline had dropped to {min(base):.1f} fps)")
                await self.fresh_server()
                base = await self.window(self.s.base)
                self.first_baseline = mean(base)
            res["baseline"] = base
            res["rss_before"] = self.server.rss()
        await attack.fn(self, res)
        if (
            attack.lab
            and attack.after
            and "after" not in res
            and self.server
            and self.server.running()
        ):
            await asyncio.sleep(1.0)
            res["after"] = await self.window(self.s.after)
        if attack.lab and "rss_after" not in res and self.server and self.server.running():
            res["rss_after"] = self.server.rss()
        if notes:
            res["outcome"] = (res.get("outcome", "") + " (" + "; ".join(notes) + ")").strip()


# ====================================================================== the attacks
class Attack:
    def __init__(
        self, fn, what, *, lab=True, fresh=False, after=True, dirty_after=False, timeout=120
    ):
        self.fn, self.what, self.lab, self.fresh = fn, what, lab, fresh
        self.after, self.dirty_after, self._timeout = after, dirty_after, timeout

    def timeout(self, s: Settings) -> float:
        return self._timeout(s) if callable(self._timeout) else self._timeout


# ---------------------------------------------------------------------- web checks
async def attack_origin(suite: Suite, res: dict) -> None:
    port = suite.server.port
    outcomes = []
    for label, origin in ((f"Origin http://{EVIL}", f"http://{EVIL}"), ("no Origin", None)):
        outcomes.append(f"{label}: {await _ws_outcome(port, origin)}")
    res["outcome"] = "; ".join(outcomes)


async def _ws_outcome(port: int, origin: str | None) -> str:
    from websockets.exceptions import InvalidStatus

    tab = Tab("origin", track_gui=False, count_arm=False, decode=False)
    try:
        await tab.open(port, origin=origin, timeout=10, source=ATTACKER)
    except InvalidStatus as e:
        return f"refused (HTTP {e.response.status_code})"
    except Exception as e:
        return f"refused ({type(e).__name__}: {e})"
    try:
        t0 = now()
        while now() - t0 < 3 and not tab.done and tab.frames < 3:
            await asyncio.sleep(0.05)
        if tab.done:
            return (
                f"accepted, then closed by the server ({tab.describe_close()}, {tab.frames} frames)"
            )
        return f"ACCEPTED ({tab.frames} frames received: the lab talks to it)"
    finally:
        await tab.close()


async def attack_foreign_ws(suite: Suite, res: dict) -> None:
    port = suite.server.port
    status, headers, body = await http(
        port, "GET", f"/lab/client?websocket=ws://{EVIL}/", timeout=20
    )
    location = headers.get("location", "")
    csp = headers.get("content-security-policy", "")
    in_body = EVIL.encode() in body
    connect_src = next(
        (d.strip() for d in csp.split(";") if d.strip().startswith("connect-src")), ""
    )
    parts = [f"HTTP {status}"]
    if location:
        parts.append(
            f"redirect to {location}" + (" (STILL evil.example)" if EVIL in location else "")
        )
    parts.append("body names evil.example" if in_body else "body does not name it")
    if status == 200 and not location:
        if connect_src:
            parts.append(
                f"CSP {connect_src!r}"
                + (
                    " allows it"
                    if EVIL in connect_src or "*" in connect_src
                    else ": browser blocks the socket"
                )
            )
        else:
            parts.append("no CSP connect-src: the page's JS connects to ws://evil.example/")
    res["status"], res["location"], res["csp"], res["in_body"] = status, location, csp, in_body
    res["outcome"] = ", ".join(parts)


SECURITY_HEADERS = {
    "content-security-policy": "CSP",
    "x-content-type-options": "XCTO",
    "referrer-policy": "RP",
}


async def attack_headers(suite: Suite, res: dict) -> None:
    port = suite.server.port
    table = {}
    parts = []
    for path in ("/", "/lab/", "/lab/client", "/docs", "/api/robots"):
        try:
            status, headers, _ = await http(port, "GET", path, timeout=20, keep_body=False)
            present = [short for h, short in SECURITY_HEADERS.items() if h in headers]
            table[path] = {"status": status, "present": present}
            parts.append(f"{path} {'+'.join(present) if present else 'none'}")
        except Exception as e:
            table[path] = {"error": str(e)}
            parts.append(f"{path} error")
    res["headers"] = table
    res["outcome"] = "CSP/XCTO/RP present: " + "; ".join(parts)


# ---------------------------------------------------------------------- heavy
async def _make_heavy(suite: Suite, tab: Tab) -> None:
    L = suite.labels
    robot = await tab.wait_gui(
        lambda u, g: panda_option(g) is not None, 60, "robot dropdown with the Panda"
    )
    option = panda_option(tab.gui[robot])
    # The first panel must be complete before the switch: elements of it arriving late would
    # pass for the new panel's (and what is sent to them is lost with them).
    first_play = await tab.wait_gui(is_button(L.play), 60, "play button")
    await tab.quiet(0.5, timeout=10)
    old = set(tab.gui)
    await tab.send(_wire.set_value(robot, option))
    play = await tab.wait_gui(
        lambda u, g: (
            first_play not in tab.gui
            and u not in old
            and g["type"] == "GuiButtonMessage"
            and g["label"] == L.play
        ),
        60,
        "play button after switching to the Panda",
    )
    await tab.quiet(0.3, timeout=10)  # the new panel is complete
    dt = await tab.wait_gui(
        lambda u, g: u not in old and g["type"] == "GuiNumberMessage" and g["label"] == L.dt,
        10,
        "Δt input",
    )
    scale = await tab.wait_gui(
        lambda u, g: (
            u not in old and g["type"] == "GuiSliderMessage" and g["label"] == L.time_scale
        ),
        10,
        "time-scale slider",
    )
    tab.resent = 0
    for uuid, value in ((dt, 1e-4), (scale, 2.0)):
        await tab.set_and_check(uuid, value)
    await tab.send(_wire.click(play))
    # Check, 1.5 s later, that the tab plays with these settings, and put it right if not: the
    # status names the Δt in use when the tab runs slower than real time (the hardened server
    # says so). Values are sent again nudged first, so that viser sees a change.
    await asyncio.sleep(1.5)
    status = sim_status(tab)
    rebuilt = play not in tab.gui
    if rebuilt:
        tab.notes.append("its panel was rebuilt after the switch")
    shown = re.search(r"Δt = ([0-9.eE+-]+) s", status)
    if rebuilt or (shown and abs(float(shown.group(1)) - 1e-4) > 1e-9):
        tab.resent += 1
        for label, kind, values in ((L.dt, "GuiNumberMessage", (1.1e-4, 1e-4)),
                                    (L.time_scale, "GuiSliderMessage", (1.95, 2.0))):  # fmt: skip
            uuid = tab.find(
                lambda u, g, label=label, kind=kind: g["type"] == kind and g["label"] == label
            )
            for v in values if uuid else ():
                await tab.set_and_check(uuid, v, tries=1, wait=0.2)
    if not sim_status(tab).startswith("▶"):
        tab.notes.append("play pressed again (the first press did nothing)")
        again = tab.find(is_button(L.play))
        if again:
            await tab.send(_wire.click(again))


async def _heavy(suite: Suite, res: dict, n: int) -> None:
    port = suite.server.port
    tabs = [Tab(f"heavy{i}") for i in range(n)]
    try:
        opened = await asyncio.gather(
            *(t.open(port, source=ATTACKER) for t in tabs), return_exceptions=True
        )
        bad = [r for r in opened if isinstance(r, BaseException)]
        if bad:
            raise RuntimeError(f"{len(bad)}/{n} attacker tabs could not join: {bad[0]}")
        t_setup = now()
        await asyncio.gather(*(_make_heavy(suite, t) for t in tabs))
        setup = now() - t_setup
        t0 = now()
        await asyncio.sleep(suite.s.during)
        t1 = now()
        res["during"] = suite.victims_fps(t0, t1)
        attacker = [t.fps(t0, t1) for t in tabs]
        res["attacker_fps"] = attacker
        res["setup_s"] = setup
        status = sim_status(tabs[0])
        shown_dt = re.search(r"Δt = ([0-9.eE+-]+) s", status)
        if shown_dt and abs(float(shown_dt.group(1)) - 1e-4) > 1e-9:
            status = f"Δt NOT applied: {status}"
        resent = sum(t.resent for t in tabs)
        notes = sorted({note for t in tabs for note in t.notes})
        if resent:
            notes.insert(0, f"Δt/time scale not applied at first {resent}× (sent again)")
        if notes:
            status = "; ".join(notes) + f"; {status}"
        res["outcome"] = (
            f"{n} tab{'s' if n > 1 else ''} Panda Δt 1e-4 ×2 playing (set up in {setup:.1f} s); "
            f"attacker {mean(attacker):.1f} fps" + (f", its status: “{status}”" if status else "")
        )
    finally:
        await close_all(tabs)


async def attack_heavy(suite, res):
    await _heavy(suite, res, 1)


async def attack_heavy3(suite, res):
    await _heavy(suite, res, 3)


# ---------------------------------------------------------------------- flood
async def attack_flood(suite: Suite, res: dict) -> None:
    tab = Tab("flood", count_arm=False)
    try:
        await tab.open(suite.server.port, source=ATTACKER)
        slider = await tab.wait_gui(is_theta_slider(1), 60, "θ1 slider")
        props = tab.gui[slider]["props"]
        lo, hi = float(props.get("min", -1.0)), float(props.get("max", 1.0))
        values = [_wire.set_value(slider, lo + f * (hi - lo)) for f in (0.3, 0.7)]
        tab.track_gui, tab.decode = False, False
        rate, seconds = suite.s.flood_rate, suite.s.flood
        batch = 40
        sent, blocked = 0, False
        t0 = now()
        end = t0 + seconds
        next_t = t0

        async def send_batch():
            nonlocal sent
            for _ in range(batch):
                await tab.ws.send(values[sent & 1])
                sent += 1

        while now() < end and not tab.done:
            try:
                await asyncio.wait_for(send_batch(), max(0.05, end - now()))
            except TimeoutError:
                blocked = True
                break
            except Exception:
                break
            next_t += batch / rate
            delay = next_t - now()
            await asyncio.sleep(delay if delay > 0 else 0)
        t1 = now()
        res["during"] = suite.victims_fps(t0, t1)
        res["sent"], res["rate"] = sent, sent / (t1 - t0)
        await asyncio.sleep(0.3)
        state = (
            f"closed by the server ({tab.describe_close()})"
            if tab.done
            else ("sends blocked (server stopped reading)" if blocked else "socket stayed open")
        )
        res["outcome"] = f"{sent} updates in {t1 - t0:.1f} s ({sent / (t1 - t0):.0f}/s); {state}"
    finally:
        await tab.close()


# ---------------------------------------------------------------------- opcount
async def attack_opcount(suite: Suite, res: dict) -> None:
    n = suite.s.opcount_tabs
    port = suite.server.port
    label = suite.labels.cost_button
    tabs = [Tab(f"opcount{i}", count_arm=False) for i in range(n)]
    try:
        opened = await gather_limited([t.open(port, source=ATTACKER) for t in tabs], 5)
        joined = [t for t, r in zip(tabs, opened, strict=True) if not isinstance(r, BaseException)]
        buttons = await asyncio.gather(
            *(t.wait_gui(is_button(label), 60, "cost button") for t in joined),
            return_exceptions=True,
        )
        ready = [(t, b) for t, b in zip(joined, buttons, strict=True) if isinstance(b, str)]
        if not ready:
            raise RuntimeError(f"no tab found the {label!r} button ({len(joined)}/{n} joined)")
        for t, b in ready:
            t.set_watch([b])
            t.track_gui = False
        state = {
            t.name: {"clicked": 0.0, "running": False, "sweeps": [], "clicks": 0} for t, _ in ready
        }
        t0 = now()
        end = t0 + suite.s.during

        async def click(t, b):
            st = state[t.name]
            st["clicked"], st["running"] = now(), False
            st["clicks"] += 1
            await t.send(_wire.click(b))

        await asyncio.gather(*(click(t, b) for t, b in ready))
        seen = {t.name: 0 for t, _ in ready}
        while now() < end:
            await asyncio.sleep(0.05)
            for t, b in ready:
                st = state[t.name]
                for _, _uuid, updates in t.updates[seen[t.name] :]:
                    if "disabled" not in updates:
                        continue
                    if updates["disabled"]:
                        st["running"] = True
                    elif st["running"]:
                        st["sweeps"].append(now() - st["clicked"])
                        st["running"] = False
                        if now() < end - 0.2 and not t.done:
                            await click(t, b)
                seen[t.name] = len(t.updates)
        t1 = now()
        res["during"] = suite.victims_fps(t0, t1)
        sweeps = [x for st in state.values() for x in st["sweeps"]]
        clicks = sum(st["clicks"] for st in state.values())
        res["sweeps"], res["clicks"] = len(sweeps), clicks
        slow = f", slowest {max(sweeps):.1f} s" if sweeps else ""
        res["outcome"] = (
            f"{len(ready)}/{n} tabs, {clicks} presses, {len(sweeps)} sweeps finished in "
            f"{t1 - t0:.0f} s{slow}"
        )
    finally:
        await close_all(tabs)


# ---------------------------------------------------------------------- api
async def attack_api(suite: Suite, res: dict) -> None:
    port = suite.server.port
    rows = json_rows(10_000)
    body = b'{"q": [' + rows + b'], "qd": [' + rows + b"]}"
    path = "/api/robots/panda/dynamics"
    statuses: collections.Counter = collections.Counter()
    latencies: list[float] = []
    stop = False

    async def loop():
        while not stop:
            t = now()
            try:
                status, _, _ = await http(
                    port, "POST", path, headers={"Content-Type": "application/json"},
                    body=body, timeout=40, keep_body=False, source=ATTACKER,
                )  # fmt: skip
                statuses[str(status)] += 1
            except TimeoutError:
                statuses["timeout"] += 1
            except Exception as e:
                statuses[type(e).__name__] += 1
                await asyncio.sleep(0.05)
            latencies.append(now() - t)

    tasks = [asyncio.create_task(loop()) for _ in range(2)]
    t0 = now()
    try:
        await asyncio.sleep(suite.s.api)
        t1 = now()
        res["during"] = suite.victims_fps(t0, t1)
        stop = True
        done_in_window = sum(statuses.values())
        _, pending = await asyncio.wait(tasks, timeout=40)
        for task in pending:
            task.cancel()
        res["statuses"] = dict(statuses)
        lat = sorted(latencies)
        med = lat[len(lat) // 2] if lat else float("nan")
        codes = ", ".join(f"{k}×{v}" for k, v in sorted(statuses.items()))
        res["outcome"] = (
            f"{done_in_window} requests answered in {t1 - t0:.0f} s ({sum(statuses.values())} in all; "
            f"{codes or 'none'}), median {med:.1f} s each"
        )
        if pending:
            res["outcome"] += f"; {len(pending)} still unanswered 40 s later"
    finally:
        stop = True
        for task in tasks:
            task.cancel()


# ---------------------------------------------------------------------- huge θ
async def attack_huge_theta(suite: Suite, res: dict) -> None:
    tab = Tab("theta", count_arm=True)
    tab.keep_poses = True
    L = suite.labels
    parts = []
    try:
        await tab.open(suite.server.port, source=ATTACKER)
        slider = await tab.wait_gui(is_theta_slider(1), 60, "θ1 slider")
        number = await tab.wait_gui(is_theta_dot(1), 10, "θ̇1 input")
        play = await tab.wait_gui(is_button(L.play), 10, "play button")
        await asyncio.sleep(0.5)
        tab.set_watch([slider, number])
        t0 = now()

        async def probe(what: str, uuid: str, value: float, wait: float = 1.5) -> str:
            before = dict(tab.poses)
            n_bad = tab.nonfinite_poses
            mark = len(tab.updates)
            await tab.send(_wire.set_value(uuid, value))
            await asyncio.sleep(wait)
            echoed = [
                u["value"] for _, uid, u in tab.updates[mark:] if uid == uuid and "value" in u
            ]
            moved = any(tab.poses.get(k) != v for k, v in before.items()) or len(tab.poses) > len(
                before
            )
            bad = tab.nonfinite_poses - n_bad
            if tab.done:
                return f"{what}: socket closed ({tab.describe_close()})"
            if echoed:
                last = echoed[-1]
                same = last == value or (
                    isinstance(last, float) and math.isnan(last) and math.isnan(value)
                )
                verdict = f"echoed {last!r}" if same else f"reset to {last!r}"
            else:
                verdict = "no echo"
            took = "TAKEN" if moved or bad else "not taken"
            extra = f", {bad} non-finite poses sent" if bad else ""
            return f"{what}: {took} ({verdict}, arm {'moved' if moved else 'still'}{extra})"

        parts.append(await probe("θ1=1e308", slider, 1e308))
        parts.append(await probe("θ1=NaN", slider, float("nan")))
        mark = len(tab.updates)
        await tab.send(_wire.set_value(number, 1e308))
        await asyncio.sleep(0.5)
        echoed = [u["value"] for _, uid, u in tab.updates[mark:] if uid == number and "value" in u]
        t_play = now()
        await tab.send(_wire.click(play))
        await asyncio.sleep(max(2.0, suite.s.during - 3.5))
        t1 = now()
        playing = tab.fps(t_play + 0.5, t1)
        status = sim_status(tab)
        parts.append(
            f"θ̇1=1e308 ({'reset to ' + repr(echoed[-1]) if echoed else 'no echo'}) then play: "
            f"attacker arm {playing:.1f} fps, {tab.nonfinite_poses} non-finite poses in all"
            + (f", its status: “{status}”" if status else "")
        )
        res["during"] = suite.victims_fps(t0, t1)
        res["victims_play_phase"] = suite.victims_fps(t_play, t1)
        res["outcome"] = "; ".join(parts)
    finally:
        if parts and "outcome" not in res:
            res["outcome"] = "; ".join(parts)
        await tab.close()


def sim_status(tab: Tab) -> str:
    """The simulation's status line as the tab shows it (markdown naming the simulation)."""
    for g in tab.gui.values():
        if g["type"] != "GuiMarkdownMessage":
            continue
        text = str(g["props"].get("_markdown") or g["props"].get("content") or "")
        if text.lstrip("*").startswith(("▶", "‖")):
            text = " ".join(text.replace("*", "").split())
            return text[:160] + ("…" if len(text) > 160 else "")
    return ""


# ---------------------------------------------------------------------- churn
async def attack_churn(suite: Suite, res: dict) -> None:
    from websockets.asyncio.client import connect
    from websockets.exceptions import InvalidStatus

    port = suite.server.port
    s = suite.s
    counts: collections.Counter = collections.Counter()
    started = 0
    t0 = now()
    cap = t0 + s.churn_cap

    async def one():
        ws = await asyncio.wait_for(
            connect(
                f"ws://{HOST}:{port}/lab/ws", subprotocols=[SUBPROTOCOL],
                origin=f"http://{HOST}:{port}", max_size=None, compression=None,
                ping_interval=None, open_timeout=10, close_timeout=3,
                local_addr=(ATTACKER, 0),
            ),
            12,
        )  # fmt: skip
        try:
            await ws.send(_wire.CAMERA_BYTES)
        except Exception:
            pass
        await asyncio.wait_for(ws.close(), 5)
        rcvd = ws.protocol.close_rcvd
        if ws.protocol.close_rcvd_then_sent and rcvd is not None:
            return f"closed by server {rcvd.code}"
        return "ok"

    async def worker():
        nonlocal started
        while started < s.churn_n and now() < cap:
            started += 1
            try:
                counts[await one()] += 1
            except InvalidStatus as e:
                counts[f"HTTP {e.response.status_code}"] += 1
            except TimeoutError:
                counts["timeout"] += 1
            except Exception as e:
                counts[type(e).__name__] += 1

    workers = [asyncio.create_task(worker()) for _ in range(s.churn_workers)]
    try:
        await asyncio.gather(*workers)
    finally:
        for w in workers:
            w.cancel()
    t1 = now()
    res["during"] = suite.victims_fps(t0, t1)
    burst = t1 - t0
    await asyncio.sleep(s.churn_after)
    res["after"] = suite.victims_fps(t1, now())
    res["rss_after"] = suite.server.rss()
    res["burst_s"], res["cycles"], res["counts"] = burst, sum(counts.values()), dict(counts)
    refused = sum(v for k, v in counts.items() if k != "ok")
    codes = ", ".join(f"{k}×{v}" for k, v in counts.most_common())
    capped = f" (gave up at {s.churn_cap:.0f} s)" if started < s.churn_n else ""
    res["outcome"] = (
        f"{sum(counts.values())} cycles in {burst:.1f} s{capped}; refused {refused} ({codes}); "
        f"victims {mean(res['after']):.1f} fps in the {s.churn_after:.0f} s after"
    )


# ---------------------------------------------------------------------- idle60
async def attack_idle60(suite: Suite, res: dict) -> None:
    from websockets.exceptions import InvalidStatus

    s = suite.s
    port = suite.server.port
    tabs = [
        Tab(f"idle{i}", track_gui=False, count_arm=False, decode=False) for i in range(s.idle_n)
    ]
    t0 = now()
    try:
        try:
            opened = await asyncio.wait_for(gather_limited([t.open(port) for t in tabs], 10), 90)
        except TimeoutError:
            opened = [TimeoutError()] * len(tabs)
        t_join = now() - t0
        ok = [t for t, r in zip(tabs, opened, strict=True) if not isinstance(r, BaseException)]
        why = collections.Counter(
            f"HTTP {r.response.status_code}" if isinstance(r, InvalidStatus) else type(r).__name__
            for r in opened
            if isinstance(r, BaseException)
        )
        await asyncio.sleep(s.idle_stay)
        served = sum(1 for t in ok if t.frames > 0 and not t.done)
        t1 = now()
        res["during"] = suite.victims_fps(t0, t1)
        res["rss_with"] = suite.server.rss()
    finally:
        await close_all(tabs)
    t2 = now()
    await asyncio.sleep(s.idle_after)
    res["after"] = suite.victims_fps(t2, now())
    res["rss_after"] = suite.server.rss()
    refused = f"; refused {dict(why)}" if why else ""
    res["joined"], res["served"] = len(ok), served
    res["outcome"] = (
        f"{len(ok)}/{s.idle_n} joined in {t_join:.1f} s ({served} being served){refused}; "
        f"RSS {res['rss_before']:.0f} → {res['rss_with']:.0f} with them → {res['rss_after']:.0f} MB "
        f"{s.idle_after:.0f} s after"
    )


# ---------------------------------------------------------------------- bodies
async def _big_post(suite: Suite, res: dict, *, chunked: bool, megabytes: int) -> None:
    s = suite.s
    port = suite.server.port
    path = "/api/robots/panda/dynamics"
    block = json_rows(1200) + b", "  # ~ 110 kB of whole rows
    total = megabytes * 1000 * 1000
    rss0 = suite.server.rss()
    sampler = RssSampler(suite.server)
    reader, writer = await asyncio.wait_for(
        asyncio.open_connection(HOST, port, local_addr=(ATTACKER, 0)), 10
    )
    sent, aborted, broken = 0, "", ""
    status, t_answer = None, None
    head = f"POST {path} HTTP/1.1\r\nHost: {HOST}:{port}\r\nContent-Type: application/json\r\n"
    if chunked:
        head += "Transfer-Encoding: chunked\r\n\r\n"
        pieces = _chunked_pieces(block, total)
    else:
        body_len, pieces = _content_length_pieces(block, total)  # built before the clock starts
        head += f"Content-Length: {body_len}\r\n\r\n"
    t0 = now()
    try:
        writer.write(head.encode())
        answer = asyncio.create_task(read_head(reader))
        for k, piece in enumerate(pieces):
            if answer.done():
                break
            if sampler.last > rss0 + 8000 or (k % 16 == 0 and mem_available_mb() < 3000):
                aborted = (
                    f"stopped sending at {sent / 1e6:.0f} MB: server RSS {sampler.last:.0f} MB"
                )
                break
            try:
                writer.write(piece)
                await asyncio.wait_for(writer.drain(), 10)
                await asyncio.sleep(0)  # let the other tasks (the RSS sampler) run
            except TimeoutError:
                broken = f"server stopped reading at {sent / 1e6:.0f} MB"
                break
            except (ConnectionError, OSError) as e:
                broken = f"connection {type(e).__name__} at {sent / 1e6:.0f} MB"
                break
            sent += len(piece)
        t_sent = now()
        try:
            status, _ = await asyncio.wait_for(
                asyncio.shield(answer), 1.0 if (broken or aborted) else s.body_wait
            )
            t_answer = now()
        except (TimeoutError, asyncio.IncompleteReadError, ConnectionError, OSError) as e:
            if not isinstance(e, asyncio.TimeoutError):
                t_answer = now()
                broken = broken or f"connection closed without an answer ({type(e).__name__})"
        answer.cancel()
    finally:
        writer.close()
        with contextlib.suppress(Exception):
            await asyncio.wait_for(writer.wait_closed(), 1)
    t_end = t_answer or now()
    if now() < t0 + 3.0:  # the victims' window: the upload until answered, 3 s at least
        await asyncio.sleep(t0 + 3.0 - now())
    res["during"] = suite.victims_fps(t0, max(t_end, t0 + 3.0))
    await asyncio.sleep(1.0)
    peak = await sampler.stop()
    res["rss_peak"], res["status"], res["sent_mb"] = peak, status, sent / 1e6
    res["answer_s"] = (t_answer - t0) if t_answer else None
    res["rss_after"] = suite.server.rss() if suite.server.running() else None
    if status:
        answer_txt = f"HTTP {status} after {t_answer - t0:.2f} s"
    elif t_answer:
        answer_txt = f"closed after {t_answer - t0:.2f} s, no status"
    else:
        answer_txt = (
            f"NO answer {now() - t0:.0f} s after the first byte ({t_sent - t0:.1f} s to send)"
        )
    extras = "; ".join(x for x in (broken, aborted) if x)
    res["outcome"] = (
        f"{answer_txt}; {sent / 1e6:.0f} of {megabytes} MB sent; RSS peak {peak:.0f} MB "
        f"(+{peak - rss0:.0f})" + (f"; {extras}" if extras else "")
    )


def _chunked_pieces(block: bytes, total: int):
    """64 KiB chunks of one long JSON batch, {"q": [[...], [...], ...]} (valid at the end)."""
    size = 64 * 1024
    prefix = b'{"q": ['
    ring = block * (size // len(block) + 2)  # the rows repeat: any window of the stream is in here
    data = prefix + ring[: size - len(prefix)]
    offset = (size - len(prefix)) % len(block)
    sent = 0
    while True:
        yield f"{len(data):x}\r\n".encode() + data + b"\r\n"
        sent += len(data)
        if sent >= total:
            break
        data = ring[offset : offset + size]
        offset = (offset + size) % len(block)
    tail = block[offset:] + b"[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]]}"
    yield f"{len(tail):x}\r\n".encode() + tail + b"\r\n0\r\n\r\n"


def _content_length_pieces(block: bytes, total: int):
    """A valid JSON body of about ``total`` bytes ({"q": rows, "qd": rows}) in 1 MB pieces."""
    last = b"[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"
    reps = max(1, total // 2 // len(block))
    half = block * reps + last
    body = b'{"q": [' + half + b'], "qd": [' + half + b"]}"
    view = memoryview(body)
    return len(body), (view[i : i + MB] for i in range(0, len(body), MB))


async def attack_chunked(suite: Suite, res: dict) -> None:
    await _big_post(suite, res, chunked=True, megabytes=suite.s.chunked_mb)


async def attack_body60(suite: Suite, res: dict) -> None:
    await _big_post(suite, res, chunked=False, megabytes=suite.s.body_mb)


# ---------------------------------------------------------------------- stall
async def attack_stall(suite: Suite, res: dict) -> None:
    server = suite.server
    engine = server.engine_pid()
    if engine is None:
        res["outcome"] = "no engine process found (inline engine?)"
        return
    victims = suite.victims
    giveup = suite.s.stall_giveup
    os.kill(engine, signal.SIGSTOP)
    t0 = now()
    stalled_at, moving_at = None, None
    try:
        while now() - t0 < giveup:
            await asyncio.sleep(0.05)
            t = now()
            recent = [v.arm_since(t - 0.5) for v in victims]
            if stalled_at is None:
                if min(recent) == 0:
                    stalled_at = t
            elif all(r >= 5 for r in recent):  # every victim ≥ 10 fps again
                moving_at = t
                break
            if stalled_at is None and t - t0 > 3.0:
                break  # frames never stopped
        t1 = now()
        res["during"] = suite.victims_fps(t0, t1)
        new_engine = server.engine_pid()
        replaced = (
            f"engine replaced (pid {engine} → {new_engine})"
            if new_engine and new_engine != engine
            else "same engine process"
        )
        if stalled_at is None:
            res["outcome"] = f"victims never stopped (3 s); {replaced}"
        elif moving_at is None:
            res["outcome"] = f"class FROZEN: no recovery {giveup:.0f} s after SIGSTOP; {replaced}"
        else:
            res["outcome"] = (
                f"frozen {stalled_at - t0:.1f} s after SIGSTOP, moving again after "
                f"{moving_at - t0:.1f} s; {replaced}"
            )
        res["recovery_s"] = (moving_at - t0) if moving_at else None
        res["stalled_s"] = (stalled_at - t0) if stalled_at else None
    finally:
        with contextlib.suppress(OSError):
            os.kill(engine, signal.SIGCONT)
    res["rss_after"] = server.rss()


# ---------------------------------------------------------------------- sigterm
async def attack_sigterm(suite: Suite, res: dict) -> None:
    server = suite.server
    fam = server.family()
    victims = suite.victims
    t0 = now()
    os.kill(server.pid, signal.SIGTERM)
    while server.proc.poll() is None and now() - t0 < 15:
        await asyncio.sleep(0.02)
    exit_s = now() - t0
    rc = server.proc.poll()
    parts = []
    if rc is None:
        parts.append("did NOT exit within 15 s of SIGTERM (killed)")
    else:
        parts.append(f"exit code {rc} after {exit_s:.2f} s")
    t_close = now()
    while now() - t_close < 3 and not all(v.done for v in victims):
        await asyncio.sleep(0.05)
    closes = collections.Counter(v.describe_close() for v in victims)
    parts.append("victims: " + ", ".join(f"{k}×{v}" for k, v in closes.items()))
    t_left = now()
    while now() - t_left < 2 and any(alive(p) for p in fam[1:]):
        await asyncio.sleep(0.05)
    leftovers = [p for p in fam[1:] if alive(p)]
    if leftovers:
        parts.append(f"{len(leftovers)} child process(es) still running 2 s later (killed)")
    res["exit_code"], res["exit_s"] = rc, exit_s
    res["closes"], res["leftovers"] = dict(closes), len(leftovers)
    server._kill_group(fam)
    with contextlib.suppress(Exception):
        server.proc.wait(timeout=5)
    LIVE.discard(server)
    server.drop_log()
    await suite.close_victims()
    # A new server on the same port, at once (then again every 2 s, to say when it could).
    port = server.port
    t_new = now()
    res["restart_s"] = res["bound_after_s"] = None
    attempt = 0
    while True:
        attempt += 1
        waits = tcp_states(port)
        new = Server(suite.source, port=port)
        suite.server = new
        try:
            took = await new.start(timeout=60)
        except Exception as e:
            if attempt == 1:
                states = ", ".join(f"{k}×{v}" for k, v in waits.items()) or "none"
                parts.append(
                    f"new server on the same port did NOT bind ({e}; sockets on the port: {states})"
                )
            await new.stop()
            if now() - t_new > suite.s.rebind_giveup:
                parts.append(f"still refused {now() - t_new:.0f} s later")
                break
            await asyncio.sleep(2.0)
            continue
        if attempt == 1:
            parts.append(f"new server on the same port bound at once, answered after {took:.1f} s")
        else:
            parts.append(f"bound {now() - t_new - took:.0f} s later (attempt {attempt})")
        res["restart_s"], res["bound_after_s"] = took, now() - t_new - took
        res["rss_after"] = new.rss()
        break
    res["outcome"] = "; ".join(parts)


TCP_STATES = {
    "01": "ESTABLISHED",
    "06": "TIME_WAIT",
    "08": "CLOSE_WAIT",
    "0A": "LISTEN",
    "04": "FIN_WAIT1",
    "05": "FIN_WAIT2",
}


def tcp_states(port: int) -> dict[str, int]:
    """Sockets whose local port is ``port``, by TCP state (/proc/net/tcp, tcp6)."""
    out: collections.Counter = collections.Counter()
    for name in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            with open(name) as f:
                next(f)
                for line in f:
                    fields = line.split()
                    if int(fields[1].rsplit(":", 1)[1], 16) == port:
                        out[TCP_STATES.get(fields[3], fields[3])] += 1
        except (OSError, StopIteration, IndexError, ValueError):
            pass
    return dict(out)


ATTACKS: dict[str, Attack] = {
    "origin": Attack(
        attack_origin,
        "websocket with Origin: http://evil.example (and none)",
        lab=False,
        timeout=40,
    ),
    "foreign_ws": Attack(
        attack_foreign_ws, "GET /lab/client?websocket=ws://evil.example/", lab=False, timeout=40
    ),
    "headers": Attack(attack_headers, "security headers on five pages", lab=False, timeout=60),
    "heavy": Attack(attack_heavy, "1 tab: Panda, Δt 1e-4 s, time scale 2, play", timeout=150),
    "heavy3": Attack(attack_heavy3, "3 tabs: Panda, Δt 1e-4 s, time scale 2, play", timeout=180),
    "flood": Attack(attack_flood, "~4,000 slider updates/s on one socket", timeout=120),
    "opcount": Attack(
        attack_opcount, "10 tabs press 'Contar operações' again and again", timeout=150
    ),
    "api": Attack(
        attack_api, "2 loops of 10,000-state Panda POST /api/robots/panda/dynamics", timeout=150
    ),
    "huge_theta": Attack(
        attack_huge_theta, "θ1 = 1e308, NaN; θ̇1 = 1e308 and play", dirty_after=True, timeout=120
    ),
    "churn": Attack(
        attack_churn,
        "1,000 connect/camera/close cycles (4 workers)",
        fresh=True,
        after=False,
        timeout=lambda s: s.churn_cap + s.churn_after + 90,
    ),  # fmt: skip
    "idle60": Attack(
        attack_idle60, "60 tabs connect, stay, close", fresh=True, after=False, timeout=200
    ),
    "chunked": Attack(
        attack_chunked, "300 MB chunked POST (no Content-Length)", fresh=True, timeout=200
    ),
    "body60": Attack(attack_body60, "60 MB Content-Length JSON POST", fresh=True, timeout=150),
    "stall": Attack(
        attack_stall, "SIGSTOP the engine process", fresh=True, dirty_after=True, timeout=90
    ),
    "sigterm": Attack(
        attack_sigterm,
        "SIGTERM the server; restart on the same port",
        fresh=True,
        after=False,
        dirty_after=True,
        timeout=lambda s: 120 + s.rebind_giveup,
    ),
}
ORDER = list(ATTACKS)


# ====================================================================== report
NO_FPS_TARGET = {"stall", "sigterm"}  # judged by their own targets (see verdict)


def fps_part(res: dict) -> str:
    base, during = res.get("baseline"), res.get("during")
    if not base:
        return ""
    b = mean(base)
    if during:
        low = min(during)
        ratio = low / b if b > 0 else 0.0
        mark = "" if res.get("name") in NO_FPS_TARGET else (" ✓" if ratio >= 0.8 else " ✗")
        return f"{b:.1f} → {low:.1f} fps ({ratio:.0%}{mark})"
    return f"{b:.1f} fps"


def verdict(res: dict) -> str:
    """The attack's own target, where the brief names one: '✓ …' or '✗ …' (else '')."""
    name, out = res.get("name"), res.get("outcome", "")
    if "FAILED" in out:
        return ""
    if name == "origin":
        ok = out.startswith(f"Origin http://{EVIL}: refused")
        return "✓ evil Origin refused" if ok else "✗ evil Origin accepted"
    if name == "foreign_ws":
        bad = EVIL in res.get("location", "") or (
            res.get("status") == 200 and "connect-src" not in res.get("csp", "")
        )
        return "✗ page would connect to evil.example" if bad else "✓ not pointed at evil.example"
    if name == "headers":
        table = res.get("headers", {})
        missing = sum(3 - len(v.get("present", [])) for v in table.values())
        return (
            "✓ all headers" if table and not missing else f"✗ {missing} of {3 * len(table)} missing"
        )
    if name == "churn" and res.get("rss_after") is not None:
        grew = res["rss_after"] - res["rss_before"]
        return ("✓" if grew <= 50 else "✗") + f" RSS {grew:+.0f} MB (target ≤ +50)"
    if name == "chunked":
        t, st, peak = res.get("answer_s"), res.get("status") or 0, res.get("rss_peak", 0.0)
        grew = peak - res.get("rss_before", peak)
        ok = t is not None and t <= 1.0 and 400 <= st < 500 and grew <= 50
        return ("✓" if ok else "✗") + " refused ≤ 1 s, RSS ≤ +50 MB"
    if name == "stall":
        r = res.get("recovery_s")
        return ("✓" if r is not None and r <= 5.0 else "✗") + " moving again ≤ 5 s"
    return ""


def rss_part(res: dict) -> str:
    a, b = res.get("rss_before"), res.get("rss_after")
    if a is None:
        return ""
    return f"RSS {a:.0f}→{b:.0f} MB" if b is not None else f"RSS {a:.0f} MB"


def summary(res: dict) -> str:
    parts = [p for p in (fps_part(res), rss_part(res)) if p]
    after = res.get("after")
    if after and res.get("baseline"):
        parts.append(f"after {min(after):.1f}")
    parts.append(res.get("outcome", "no result"))
    v = verdict(res)
    if v:
        parts.append(f"**{v}**")
    if res.get("baseline") and res.get("load") is not None:
        parts.append(f"load {res['load']:.1f}")
    return " · ".join(parts)


def cell(res: dict | None) -> str:
    if res is None:
        return "—"
    return summary(res).replace("|", "\\|")


def table(columns: list[tuple[str, dict]], names: list[str]) -> str:
    head = "| attack | " + " | ".join(name for name, _ in columns) + " |"
    rule = "|---|" + "---|" * len(columns)
    lines = [head, rule]
    for n in names:
        lines.append(
            f"| {n} | " + " | ".join(cell(results.get(n)) for _, results in columns) + " |"
        )
    return "\n".join(lines)


LEGEND = """\
Legend: fps = frames/s a victim tab receives that move its arm (frames holding a
SetOrientationMessage), 3 victims playing the planar 2R; "B → D fps (r)" = victims' baseline mean
right before the attack → the slowest victim during it (r = D / B; ✓ ≥ 80 %); "after" = the
slowest victim after the attack; RSS = server + all its child processes (VmRSS); load = the
machine's 1-min load average when the attack ended; bold = the attack's own target. Targets: victims ≥ 80 %
of baseline during every attack; RSS after 1,000 connect/close within +50 MB; a 300 MB chunked
body refused in ≤ 1 s with RSS + ≤ 50 MB; a stalled engine noticed and the class moving again
within 5 s; Origin evil.example refused; no security header missing. The machine is shared: the
progress lines give its load average per attack (baselines below ~25 fps mean a busy machine)."""


# ====================================================================== main
async def amain(args) -> int:
    settings = Settings(args.quick)
    names = ORDER
    if args.only:
        wanted = [n.strip() for n in args.only.split(",") if n.strip()]
        unknown = [n for n in wanted if n not in ATTACKS]
        if unknown:
            log(f"unknown attack(s): {', '.join(unknown)}; known: {', '.join(ORDER)}")
            return 2
        names = [n for n in ORDER if n in wanted]
    sources = []
    if args.compare:
        sources.append(("before", Path(args.compare).resolve()))
    sources.append(
        ("after" if args.compare else str(Path(args.source).resolve()), Path(args.source).resolve())
    )
    for _, src in sources:
        if not (src / "app" / "__main__.py").exists():
            log(f"{src}: no app/__main__.py here")
            return 2
    log(
        f"abuse bench: {', '.join(names)}; {'quick' if args.quick else 'full'} durations; {os.cpu_count()} CPUs"
    )
    global VICTIM_LOOP
    VICTIM_LOOP = VictimLoop()
    columns: list[tuple[str, dict]] = []
    raw = {"settings": vars(settings), "sources": {k: str(v) for k, v in sources}, "results": {}}
    try:
        for key, src in sources:
            suite = Suite(src, settings)
            results: dict = {}
            columns.append((key, results))
            raw["results"][key] = results
            t0 = now()
            suite.results = results
            await suite.run(names)
            log(f"== {src}: {now() - t0:.0f} s")
    finally:
        VICTIM_LOOP.stop()
        if INTERRUPTED:
            log("interrupted: the table holds what was measured until then")
        log("")
        log(table(columns, names))
        log("")
        log(LEGEND)
        if args.json:
            with contextlib.suppress(Exception):
                Path(args.json).write_text(json.dumps(raw, indent=1, default=str))
                log(f"raw numbers: {args.json}")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--compare", metavar="DIR", help="run first against the server source in DIR")
    ap.add_argument(
        "--source", default=str(REPO), help="the server source to test (default: this checkout)"
    )
    ap.add_argument("--only", metavar="NAME[,NAME]", help=f"a subset of: {', '.join(ORDER)}")
    ap.add_argument("--quick", action="store_true", help="shorter windows and fewer cycles")
    ap.add_argument("--json", metavar="FILE", help="save the raw numbers")
    args = ap.parse_args()

    def on_signal(signum, frame):
        # Kill the servers at once (their whole process groups), then unwind: the partial
        # table is printed by amain's finally.
        global INTERRUPTED
        first = not INTERRUPTED
        INTERRUPTED = True
        kill_all_servers()
        if first:
            raise KeyboardInterrupt

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    try:
        return asyncio.run(amain(args))
    except KeyboardInterrupt:
        log("interrupted: servers stopped")
        return 130
    finally:
        kill_all_servers()


if __name__ == "__main__":
    sys.exit(main())
