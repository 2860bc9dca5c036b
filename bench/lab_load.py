"""Load benchmark (not a test): N students on one server, each simulating a Puma560 live.

    python bench/lab_load.py                 # N = 1, 10, 30
    python bench/lab_load.py --clients 5 --seconds 4

The server (``app.server.start``: the FastAPI app and the lab behind one address) runs in a child
process, as in a classroom. N websocket clients join through the app's port like browser tabs
(``shared/notes/viser-facts.md``: subprotocol ``viser-v<version>``, one camera message); inside
the server each new session is switched to the Puma560 and its simulation started (RK4 at
a 5 ms step, every panel and plot live), as a student would with three clicks. Printed for each
N: per-client plot-update rate (updates/s the server pushed to each tab), per-client real-time
factor (simulated seconds per wall second), messages/s and kB/s each client received, server CPU
(% of one core: the serving process, and apart its engine process) and server memory (RSS of
both processes, MB), measured over a window after a warm-up; and the classroom loop's ticks/s,
how long each tick waited for the engine and how long it was busy (its period is 33 ms).

Target (issue 4, this 2-core machine): 30 simulating clients each at ≥ 25 updates/s in real
time, server memory ≤ 600 MB.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import threading
import time

ROBOT = "puma560"


# ---------------------------------------------------------------------- the server (child)
def _server(ctl: mp.Queue, out: mp.Queue, robot: str) -> None:
    import contextlib
    import io

    try:
        with contextlib.redirect_stdout(io.StringIO()):
            from app.server import start

            servers = start("127.0.0.1", 0)
    except BaseException:
        import traceback

        out.put(("error", traceback.format_exc()))
        return
    lab = servers.lab
    import warnings

    # A tab closing at the end races its last update (viser warns; nothing is lost).
    warnings.filterwarnings("ignore", message="Queued a .* on a closed connection")
    plots: dict = {}  # plot updates sent, per tab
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
                    views.plots.update = counting(views.plots.update, plots)
                    views.scene.show_pose = counting(views.scene.show_pose, frames)
                    session.play()
                except Exception as e:  # reported, not fatal: the benchmark says what failed
                    errors.append(f"{type(e).__name__}: {e}")
            time.sleep(0.05)

    threading.Thread(target=configure, daemon=True).start()
    out.put(("port", servers.port))

    def snapshot() -> dict:
        arms = {}
        for cid in list(configured):
            try:
                arms[cid] = lab.classroom.arm(cid).t
            except Exception:
                pass
        return {
            "wall": time.perf_counter(),
            "cpu": time.process_time(),
            "plots": dict(plots),
            "frames": dict(frames),
            "t": arms,
            "sessions": len(lab.tabs),
            "running": sum(1 for cid in configured if _running(lab, cid)),
            "errors": list(errors),
            "ticks": lab.classroom.ticks,
            "loop": list(lab.classroom.loop_times),
        }

    while True:
        cmd = ctl.get()
        if cmd == "snapshot":
            out.put(("snapshot", snapshot()))
        elif cmd == "stop":
            servers.stop()
            out.put(("stopped", None))
            return


def _running(lab, cid) -> bool:
    try:
        return bool(lab.classroom.arm(cid).running)
    except Exception:
        return False


# ---------------------------------------------------------------------- the clients
class Tab:
    """A websocket client that joins like a browser tab and counts what it receives."""

    def __init__(self, port: int):
        import msgspec.msgpack
        import viser
        from websockets.sync.client import connect

        self.ws = connect(
            f"ws://127.0.0.1:{port}/lab/ws",
            subprotocols=[f"viser-v{viser.__version__}"],
            max_size=None,
            open_timeout=30,
        )
        self.received = 0
        self.bytes = 0
        threading.Thread(target=self._drain, daemon=True).start()
        camera = {
            "type": "ViewerCameraMessage",
            "wxyz": [1.0, 0.0, 0.0, 0.0],
            "position": [2.0, 2.0, 1.5],
            "fov": 1.0,
            "near": 0.01,
            "far": 100.0,
            "image_height": 800,
            "image_width": 1200,
            "look_at": [0.0, 0.0, 0.5],
            "up_direction": [0.0, 0.0, 1.0],
        }
        self.ws.send(msgspec.msgpack.encode(camera))

    def _drain(self) -> None:
        try:
            for message in self.ws:
                self.received += 1
                self.bytes += len(message)
        except Exception:
            pass

    def close(self) -> None:
        try:
            self.ws.close()
        except Exception:
            pass


def _family(pid: int) -> list[int]:
    """The server process and its children (the engine process, multiprocessing's tracker)."""
    out = [pid]
    try:
        for task in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{task}/children") as f:
                out += [int(c) for c in f.read().split()]
    except OSError:
        pass
    return out


def _rss_mb(pid: int) -> float:
    """Resident memory of the server and its child processes, MB."""
    total = 0.0
    for p in _family(pid):
        try:
            with open(f"/proc/{p}/status") as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        total += int(line.split()[1]) / 1024
        except OSError:
            pass
    return total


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


def run(n_clients: int, seconds: float, warmup: float, robot: str = ROBOT) -> dict:
    ctx = mp.get_context("spawn")
    ctl, out = ctx.Queue(), ctx.Queue()
    # Not a daemon: the server starts an engine process of its own.
    proc = ctx.Process(target=_server, args=(ctl, out, robot), daemon=False)
    proc.start()
    try:
        kind, port = out.get(timeout=120)
        if kind == "error":
            raise RuntimeError(f"the server did not start:\n{port}")
        tabs = [Tab(port) for _ in range(n_clients)]
        deadline = time.time() + 60 + 5 * n_clients
        while True:
            ctl.put("snapshot")
            snap = out.get(timeout=60)[1]
            if snap["running"] >= n_clients or time.time() > deadline:
                break
            time.sleep(0.2)
        if snap["errors"]:
            print("  server errors:", *snap["errors"][:3], sep="\n    ")
        time.sleep(warmup)
        received0 = [t.received for t in tabs]
        bytes0 = [t.bytes for t in tabs]
        ctl.put("snapshot")
        a = out.get(timeout=60)[1]
        cpu0 = _cpu_seconds(proc.pid)
        time.sleep(seconds)
        ctl.put("snapshot")
        b = out.get(timeout=60)[1]
        cpu1 = _cpu_seconds(proc.pid)
        received1 = [t.received for t in tabs]
        bytes1 = [t.bytes for t in tabs]
        rss = _rss_mb(proc.pid)
        import numpy as np

        loop = np.array(b["loop"]) * 1e3
        print(
            f"  ticks/s {(b['ticks'] - a['ticks']) / (b['wall'] - a['wall']):.1f}; per tick: "
            f"waiting for the engine {np.median(loop[:, 0]):.1f} ms, busy {np.median(loop[:, 1]):.1f} ms "
            f"(median; mean {loop[:, 1].mean():.1f}, 90 % {np.percentile(loop[:, 1], 90):.1f})"
        )
        wall = b["wall"] - a["wall"]
        keys = [k for k in b["t"] if k in a["t"]]
        fps = [(b["frames"].get(k, 0) - a["frames"].get(k, 0)) / wall for k in keys]
        pps = [(b["plots"].get(k, 0) - a["plots"].get(k, 0)) / wall for k in keys]
        rtf = [(b["t"][k] - a["t"][k]) / wall for k in keys]
        msgs = [(r1 - r0) / wall for r0, r1 in zip(received0, received1, strict=True)]
        kbs = [(b1 - b0) / wall / 1e3 for b0, b1 in zip(bytes0, bytes1, strict=True)]
        for t in tabs:
            t.close()
        serving = b["cpu"] - a["cpu"]
        engine = sum(cpu1[p] - cpu0.get(p, 0.0) for p in cpu1 if p != proc.pid)
        frames = sum(fps) * wall
        arm_seconds = sum(rtf) * wall
        return {
            "clients": n_clients,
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
            "cpu_children": 100.0 * engine / wall,
            "ms_per_update": 1e3 * serving / frames if frames else float("nan"),
            "ms_per_arm_second": 1e3 * engine / arm_seconds if arm_seconds else float("nan"),
            "rss_mb": rss,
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
    ("playing", "running", "7d"),
    ("frames/s min", "frames_min", "12.1f"),
    ("mean", "frames_mean", "5.1f"),
    ("plots/s", "plots_mean", "7.1f"),
    ("real-time min", "rtf_min", "13.2f"),
    ("mean", "rtf_mean", "5.2f"),
    ("kB/s", "kb_mean", "5.0f"),
    ("CPU %", "cpu_percent", "5.0f"),
    ("ms/update", "ms_per_update", "9.2f"),
    ("engine %", "cpu_children", "8.0f"),
    ("ms/arm-s", "ms_per_arm_second", "8.1f"),
    ("RSS MB", "rss_mb", "6.0f"),
)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clients", type=int, nargs="*", default=[1, 10, 30])
    ap.add_argument("--seconds", type=float, default=8.0, help="measurement window, s")
    ap.add_argument("--warmup", type=float, default=3.0, help="wait after all are playing, s")
    ap.add_argument("--robot", default=ROBOT, help="the robot every client plays (default puma560)")
    args = ap.parse_args()
    print(
        f"robot {args.robot}, RK4 at 5 ms, {os.cpu_count()} CPUs; window {args.seconds} s after {args.warmup} s warm-up"
    )
    print(
        "per tab: frames/s (arm poses), plots/s, real time (simulated s per wall s), kB/s "
        "received; server: CPU % of one core (the serving process), its CPU ms per tab frame, "
        "the engine's CPU % and ms per simulated arm-second, memory of all its processes"
    )
    print(" ".join(f"{h:>{int(f.split('.')[0].rstrip('df'))}}" for h, _, f in COLUMNS))
    for n in args.clients:
        r = run(n, args.seconds, args.warmup, args.robot)
        print(" ".join(f"{r[k]:{f}}" for _, k, f in COLUMNS))

if __name__ == "__main__":
    main()
