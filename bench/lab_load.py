"""Load benchmark (not a test): N students on one server, each simulating a Puma560 live.

    python bench/lab_load.py                          # N = 1, 30, 60; 0 and 2 lab workers
    python bench/lab_load.py --clients 60 120 --workers 2
    python bench/lab_load.py --clients 5 --seconds 4 --workers 0

The server (``app.server.start``: the FastAPI app and the lab behind one address; with
``--workers W`` the tabs are served by W lab processes, :mod:`app.lab.workers`) runs in a child
process, as in a classroom. N websocket clients join through the app's port like browser tabs
(``shared/notes/viser-facts.md``: subprotocol ``viser-v<version>``, one camera message); inside
each process that serves tabs (``start(lab_hook=...)``) every new tab is switched to the
Puma560 and its simulation started (RK4 at a 5 ms step), as a student would with three clicks,
and told what its page shows as a browser's page tells it (``app/lab/seen.js``; ``--view``: the
Plots tab with the θ and energy plots in view, as at 1280×720; the Matrices tab; or ``all``, no
report, every panel and plot sent). Printed for each view, N and W, over a window after a
warm-up:

- per tab: frames/s (arm poses shown), plot updates/s, real-time factor (simulated seconds per
  wall second), kB/s received;
- the server: CPU (% of one core) of the processes that serve (the app's and the workers'),
  the whole server's CPU before any tab joined (idle %) and what each tab adds to it, engines
  included (% per tab: (serving + engines − idle) / N), the serving CPU ms per tab frame; the
  engine processes' CPU and their ms per simulated arm-second; the memory of all its processes, MB: RSS (a shared library's pages counted in
  every process that maps it) and PSS (shared pages split among the processes: what the machine
  gives the server);
- each classroom's ticks/s, and how long a tick waited for the engine and was busy (its
  period is 33 ms).

Targets (issue 15, this 2-core machine): 60 simulating clients each at ≥ 25 frames/s in real
time (≥ 0.98), server memory ≤ 1 GB, ≤ 60 kB/s per tab with the plots open.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import threading
import time

import _wire  # bench/_wire.py, beside this file

ROBOT = "puma560"


# ---------------------------------------------------------------------- the server (child)
VIEWS = {
    # what a browser at 1280×720 reports it shows (app/lab/seen.js), per tab of the left panel
    "matrices": "v1\nmatrices\nsplit",
    "plots": "v1\ntitle:{plot_theta}\ntitle:{plot_energy}",
    "all": None,  # no report: everything counts as shown (every plot and panel sent)
}


def _inside(lab, robot: str, view: str, ctl, out) -> None:
    """In each process that serves tabs (``start(lab_hook=...)``): every new tab is switched to
    ``robot``, told what its page shows (``view``, as ``seen.js`` would report it) and played;
    the frames and plot updates it is shown are counted; a snapshot is put on ``out`` for each
    request on ``ctl``."""
    import warnings

    # A tab closing at the end races its last update (viser warns; nothing is lost).
    warnings.filterwarnings("ignore", message="Queued a .* on a closed connection")
    plots: dict = {}  # plot updates sent, per tab
    plotted: dict = {}  # each tab's plots view (it counts the updates it sent)
    frames: dict = {}  # arm poses sent, per tab
    configured: set = set()
    errors: list[str] = []

    def configure() -> None:
        while True:
            for cid, session in list(lab.tabs.items()):
                if cid in configured or session.matrices is None:
                    continue  # done, or its panel not built yet
                configured.add(cid)
                try:
                    session.switch_robot(robot)
                    plots[cid] = frames[cid] = 0

                    def counting(method, counter, cid=cid):
                        def counted(*args, **kwargs):
                            counter[cid] += 1
                            return method(*args, **kwargs)

                        return counted

                    views = session.views
                    views.scene.show_pose = counting(views.scene.show_pose, frames)
                    plotted[cid] = views.plots
                    report = VIEWS[view]
                    if report is not None:
                        titles = {name: t for t, name in views.plots.titles().items()}
                        session.seen.take(report.format(**titles))
                    session.play()
                except Exception as e:  # reported, not fatal: the benchmark says what failed
                    errors.append(f"{type(e).__name__}: {e}")
            time.sleep(0.05)

    def snapshot() -> dict:
        arms = {}
        for cid in list(configured):
            try:
                arms[cid] = lab.classroom.arm(cid).t
            except Exception:
                pass
        pid = os.getpid()
        for cid, shown in list(plotted.items()):
            plots[cid] = shown.sent
        return {
            "pid": pid,
            "wall": time.perf_counter(),
            "plots": {(pid, k): v for k, v in plots.items()},
            "frames": {(pid, k): v for k, v in frames.items()},
            "t": {(pid, k): v for k, v in arms.items()},
            "sessions": len(lab.tabs),
            "running": sum(1 for cid in configured if _running(lab, cid)),
            "errors": list(errors),
            "ticks": lab.classroom.ticks,
            "loop": list(lab.classroom.loop_times),
        }

    def answer() -> None:
        while True:
            ctl.get()
            out.put(snapshot())

    threading.Thread(target=configure, daemon=True).start()
    threading.Thread(target=answer, daemon=True).start()


def _hook(lab, robot: str, view: str, ctls: list, out) -> None:
    """``lab_hook`` of a worker process (``lab-worker-I`` answers on ``ctls[I]``)."""
    index = int(mp.current_process().name.rsplit("-", 1)[1])
    _inside(lab, robot, view, ctls[index], out)


def _server(
    ctl: mp.Queue,
    out: mp.Queue,
    robot: str,
    view: str,
    workers: int,
    ctls: list,
    lab_out,
    engine: str,
) -> None:
    import contextlib
    import io

    try:
        with contextlib.redirect_stdout(io.StringIO()):
            from app.server import start

            if workers:
                hook = (_hook, (robot, view, ctls, lab_out))
            else:
                hook = (_inside, (robot, view, ctls[0], lab_out))
            servers = start("127.0.0.1", 0, workers=workers, lab_hook=hook, engine=engine)
    except BaseException:
        import traceback

        out.put(("error", traceback.format_exc()))
        return
    out.put(("port", servers.port))
    while True:
        cmd = ctl.get()
        if cmd == "stop":
            servers.stop()
            out.put(("stopped", None))
            return


def _running(lab, cid) -> bool:
    try:
        return bool(lab.classroom.arm(cid).running)
    except Exception:
        return False


# ---------------------------------------------------------------------- the clients
class Tabs:
    """N websocket clients that join like browser tabs and count what they receive, all read
    by one thread that parses only the frames' headers (the clients share the machine with the
    server they measure: 60 ``websockets`` clients, a thread each, took ~15 % of a core).

    Each does the websocket handshake itself (subprotocol ``viser-v<version>``) and sends one
    camera message (``_wire.CAMERA``), as a browser tab does; it answers the server's pings.
    ``received`` / ``bytes``: messages and payload bytes per client, as they arrive.
    """

    def __init__(self, port: int, count: int):
        import base64
        import selectors
        import socket

        import viser

        self.received, self.bytes = [0] * count, [0] * count
        self._socks, self._buffers = [], []
        self._closed = False
        self._selector = selectors.DefaultSelector()
        for k in range(count):
            sock = socket.create_connection(("127.0.0.1", port), timeout=30)
            key = base64.b64encode(os.urandom(16)).decode()
            sock.sendall(
                (
                    f"GET /lab/ws HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                    f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                    "Sec-WebSocket-Version: 13\r\n"
                    f"Sec-WebSocket-Protocol: viser-v{viser.__version__}\r\n\r\n"
                ).encode()
            )
            head = b""
            while b"\r\n\r\n" not in head:
                chunk = sock.recv(4096)
                if not chunk:
                    raise ConnectionError("the server closed the websocket handshake")
                head += chunk
            status, rest = head.split(b"\r\n\r\n", 1)
            if b" 101 " not in status.split(b"\r\n", 1)[0]:
                raise ConnectionError(status.split(b"\r\n", 1)[0].decode())
            sock.sendall(_frame(0x2, _wire.CAMERA_BYTES))
            sock.setblocking(False)
            self._socks.append(sock)
            self._buffers.append(bytearray(rest))
            self._selector.register(sock, selectors.EVENT_READ, k)
        self._thread = threading.Thread(target=self._drain, daemon=True)
        self._thread.start()

    def _drain(self) -> None:
        while not self._closed:
            for key, _ in self._selector.select(timeout=0.2):
                k = key.data
                try:
                    chunk = key.fileobj.recv(1 << 20)
                except (BlockingIOError, InterruptedError):
                    continue
                except OSError:
                    chunk = b""
                if not chunk:
                    self._selector.unregister(key.fileobj)
                    continue
                buf = self._buffers[k]
                buf += chunk
                self._parse(k, buf)

    def _parse(self, k: int, buf: bytearray) -> None:
        """Take the whole frames at the start of ``buf``: count data frames, answer pings."""
        at = 0
        while len(buf) - at >= 2:
            b0, b1 = buf[at], buf[at + 1]
            size, head = b1 & 0x7F, 2
            if size == 126:
                if len(buf) - at < 4:
                    break
                size, head = int.from_bytes(buf[at + 2 : at + 4], "big"), 4
            elif size == 127:
                if len(buf) - at < 10:
                    break
                size, head = int.from_bytes(buf[at + 2 : at + 10], "big"), 10
            if len(buf) - at < head + size:
                break
            opcode = b0 & 0x0F
            if opcode == 0x9:  # ping: pong with its payload
                payload = bytes(buf[at + head : at + head + size])
                try:
                    self._socks[k].sendall(_frame(0xA, payload))
                except OSError:
                    pass
            elif opcode in (0x0, 0x1, 0x2):
                self.bytes[k] += size
                if b0 & 0x80:  # FIN: a whole message
                    self.received[k] += 1
            at += head + size
        del buf[:at]

    def close(self) -> None:
        self._closed = True
        self._thread.join(timeout=5)
        for sock in self._socks:
            try:
                sock.sendall(_frame(0x8, (1000).to_bytes(2, "big")))
                sock.close()
            except OSError:
                pass


def _frame(opcode: int, payload: bytes) -> bytes:
    """One masked client frame (FIN set)."""
    mask = os.urandom(4)
    n = len(payload)
    if n < 126:
        head = bytes([0x80 | opcode, 0x80 | n])
    elif n < 1 << 16:
        head = bytes([0x80 | opcode, 0x80 | 126]) + n.to_bytes(2, "big")
    else:
        head = bytes([0x80 | opcode, 0x80 | 127]) + n.to_bytes(8, "big")
    masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
    return head + mask + masked


def _family(pid: int) -> list[int]:
    """The server process and all its descendants (workers, engine processes, trackers)."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        try:
            for task in os.listdir(f"/proc/{p}/task"):
                with open(f"/proc/{p}/task/{task}/children") as f:
                    todo += [int(c) for c in f.read().split()]
        except OSError:
            pass
    return out


def _memory_mb(pid: int, key: str, path: str) -> float:
    total = 0.0
    for p in _family(pid):
        try:
            with open(f"/proc/{p}/{path}") as f:
                for line in f:
                    if line.startswith(key):
                        total += int(line.split()[1]) / 1024
        except OSError:
            pass
    return total


def _rss_mb(pid: int) -> float:
    """Resident memory of the server and its child processes, MB (the pages of a shared library
    — numpy's, LLVM's — counted once per process that maps it)."""
    return _memory_mb(pid, "VmRSS:", "status")


def _pss_mb(pid: int) -> float:
    """The memory the server and its child processes take from the machine, MB: their
    proportional set sizes (a page shared by k of them counted 1/k in each; Linux's smaps)."""
    return _memory_mb(pid, "Pss:", "smaps_rollup")


def _cpu_seconds(pid: int) -> dict[int, float]:
    """CPU time (user + system) of the server and of each of its child processes, s."""
    out = {}
    for p in _family(pid):
        try:
            with open(f"/proc/{p}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            out[p] = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        except OSError:
            pass
    return out


def _snapshot(ctls: list, lab_out) -> dict:
    """What every process that serves tabs counted, merged (tabs keyed by (pid, client id))."""
    for q in ctls:
        q.put("snapshot")
    parts = [lab_out.get(timeout=60) for _ in ctls]
    merged = {"wall": time.perf_counter(), "pids": [p["pid"] for p in parts], "errors": []}
    for key in ("plots", "frames", "t"):
        merged[key] = {k: v for p in parts for k, v in p[key].items()}
    for key in ("sessions", "running"):
        merged[key] = sum(p[key] for p in parts)
    merged["ticks"] = {p["pid"]: p["ticks"] for p in parts}
    merged["loop"] = [x for p in parts for x in p["loop"]]
    merged["errors"] = [e for p in parts for e in p["errors"]]
    return merged


def run(
    n_clients: int,
    seconds: float,
    warmup: float,
    robot: str = ROBOT,
    workers: int = 0,
    engine: str = "auto",
    view: str = "plots",
) -> dict:
    ctx = mp.get_context("spawn")
    ctl, out = ctx.Queue(), ctx.Queue()
    ctls, lab_out = [ctx.Queue() for _ in range(max(1, workers))], ctx.Queue()
    # Not a daemon: the server starts an engine process (and workers) of its own.
    proc = ctx.Process(
        target=_server,
        args=(ctl, out, robot, view, workers, ctls, lab_out, engine),
        daemon=False,
    )
    proc.start()
    try:
        kind, port = out.get(timeout=300)
        if kind == "error":
            raise RuntimeError(f"the server did not start:\n{port}")
        # The server's own cost with no tab (its loops, the idle workers and engines): what a
        # tab adds is measured against it.
        time.sleep(1.0)
        idle0, t_idle = _cpu_seconds(proc.pid), time.perf_counter()
        time.sleep(3.0)
        idle1 = _cpu_seconds(proc.pid)
        idle = sum(v - idle0.get(p, 0.0) for p, v in idle1.items()) / (time.perf_counter() - t_idle)
        tabs = Tabs(port, n_clients)
        deadline = time.time() + 60 + 5 * n_clients
        while True:
            snap = _snapshot(ctls, lab_out)
            if snap["running"] >= n_clients or time.time() > deadline:
                break
            time.sleep(0.2)
        if snap["errors"]:
            print("  server errors:", *snap["errors"][:3], sep="\n    ")
        time.sleep(warmup)
        received0, bytes0 = list(tabs.received), list(tabs.bytes)
        a = _snapshot(ctls, lab_out)
        cpu0 = _cpu_seconds(proc.pid)
        time.sleep(seconds)
        b = _snapshot(ctls, lab_out)
        cpu1 = _cpu_seconds(proc.pid)
        received1, bytes1 = list(tabs.received), list(tabs.bytes)
        rss, pss = _rss_mb(proc.pid), _pss_mb(proc.pid)
        import numpy as np

        wall = b["wall"] - a["wall"]
        loop = np.array(b["loop"]) * 1e3
        ticks = [(b["ticks"][p] - a["ticks"].get(p, 0)) / wall for p in b["ticks"]]
        print(
            f"  ticks/s {' '.join(f'{x:.1f}' for x in ticks)}; per tick: "
            f"waiting for the engine {np.median(loop[:, 0]):.1f} ms, busy {np.median(loop[:, 1]):.1f} ms "
            f"(median; mean {loop[:, 1].mean():.1f}, 90 % {np.percentile(loop[:, 1], 90):.1f})"
        )
        keys = [k for k in b["t"] if k in a["t"]]
        fps = [(b["frames"].get(k, 0) - a["frames"].get(k, 0)) / wall for k in keys]
        pps = [(b["plots"].get(k, 0) - a["plots"].get(k, 0)) / wall for k in keys]
        rtf = [(b["t"][k] - a["t"][k]) / wall for k in keys]
        msgs = [(r1 - r0) / wall for r0, r1 in zip(received0, received1, strict=True)]
        kbs = [(b1 - b0) / wall / 1e3 for b0, b1 in zip(bytes0, bytes1, strict=True)]
        tabs.close()
        serving_pids = {proc.pid, *b["pids"]}
        used = {p: cpu1[p] - cpu0.get(p, 0.0) for p in cpu1}
        serving = sum(v for p, v in used.items() if p in serving_pids)
        engine = sum(v for p, v in used.items() if p not in serving_pids)
        frames = sum(fps) * wall
        arm_seconds = sum(rtf) * wall
        return {
            "clients": n_clients,
            "workers": workers,
            "sessions": b["sessions"],
            "running": b["running"],
            "frames_min": min(fps, default=0.0),
            "frames_mean": _mean(fps),
            "plots_mean": _mean(pps),
            "rtf_min": min(rtf, default=0.0),
            "rtf_mean": _mean(rtf),
            "msgs_mean": _mean(msgs),
            "kb_mean": _mean(kbs),
            "cpu_percent": 100.0 * serving / wall,
            "idle_percent": 100.0 * idle,
            "per_tab_percent": 100.0 * ((serving + engine) / wall - idle) / n_clients,
            "cpu_children": 100.0 * engine / wall,
            "ms_per_update": 1e3 * serving / frames if frames else float("nan"),
            "ms_per_arm_second": 1e3 * engine / arm_seconds if arm_seconds else float("nan"),
            "rss_mb": rss,
            "pss_mb": pss,
        }
    finally:
        try:
            ctl.put("stop")
            out.get(timeout=20)
        except Exception:
            pass
        proc.join(timeout=10)
        if proc.is_alive():
            proc.kill()


def _mean(values: list[float]) -> float:
    return sum(values) / len(values) if values else 0.0


COLUMNS = (  # heading, key, format
    ("clients", "clients", "7d"),
    ("workers", "workers", "7d"),
    ("playing", "running", "7d"),
    ("frames/s min", "frames_min", "12.1f"),
    ("mean", "frames_mean", "5.1f"),
    ("plots/s", "plots_mean", "7.1f"),
    ("real-time min", "rtf_min", "13.2f"),
    ("mean", "rtf_mean", "5.2f"),
    ("kB/s", "kb_mean", "5.0f"),
    ("CPU %", "cpu_percent", "5.0f"),
    ("idle %", "idle_percent", "6.1f"),
    ("% per tab", "per_tab_percent", "9.1f"),
    ("ms/update", "ms_per_update", "9.2f"),
    ("engine %", "cpu_children", "8.0f"),
    ("ms/arm-s", "ms_per_arm_second", "8.1f"),
    ("RSS MB", "rss_mb", "6.0f"),
    ("PSS MB", "pss_mb", "6.0f"),
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clients", type=int, nargs="*", default=[1, 30, 60])
    ap.add_argument(
        "--workers",
        type=int,
        nargs="*",
        default=[0, 2],
        help="lab processes (0: the lab in the app's process); each count is run for each N",
    )
    ap.add_argument("--seconds", type=float, default=8.0, help="measurement window, s")
    ap.add_argument("--warmup", type=float, default=3.0, help="wait after all are playing, s")
    ap.add_argument("--robot", default=ROBOT, help="the robot every client plays (default puma560)")
    ap.add_argument(
        "--engine",
        default="auto",
        choices=("auto", "process", "inline"),
        help="the classroom's engine: a process of its own per lab for all but the cheap ticks "
        "(auto, the default), for every tick (process) or none (inline)",
    )
    ap.add_argument(
        "--view",
        nargs="*",
        default=["plots"],
        choices=tuple(VIEWS),
        help="what each tab's page shows: the Plots tab (θ and energy plots in view, as at "
        "1280×720; default), the Matrices tab, or all (no page report: everything sent)",
    )
    args = ap.parse_args()
    print(
        f"robot {args.robot}, RK4 at 5 ms, {os.cpu_count()} CPUs; window {args.seconds} s after {args.warmup} s warm-up"
    )
    print(
        "per tab: frames/s (arm poses), plots/s, real time (simulated s per wall s), kB/s "
        "received; server: CPU % of one core (the app's and the lab workers' processes), "
        "the whole server's before any tab (idle %) and what a tab adds, engines included, "
        "their CPU ms per tab frame, the engines' CPU % and ms per simulated arm-second, "
        "memory of all its processes (RSS: shared libraries counted in each; PSS: shared "
        "pages split among the processes that share them)"
    )
    print("    view", " ".join(f"{h:>{int(f.split('.')[0].rstrip('df'))}}" for h, _, f in COLUMNS))
    for view in args.view:
        for n in args.clients:
            for w in args.workers:
                r = run(n, args.seconds, args.warmup, args.robot, w, args.engine, view)
                print(f"{view:>8}", " ".join(f"{r[k]:{f}}" for _, k, f in COLUMNS), flush=True)


if __name__ == "__main__":
    main()
