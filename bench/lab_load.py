"""Load benchmark (not a test): N students on one server, each simulating a Puma560 live.

    python bench/lab_load.py                          # N = 1, 30, 60; 0 and 2 lab workers
    python bench/lab_load.py --clients 60 120 --workers 2
    python bench/lab_load.py --clients 5 --seconds 4 --workers 0

The server (``app.server.start``: the FastAPI app and the lab behind one address; with
``--workers W`` the tabs are served by W lab processes, :mod:`app.lab.workers`) runs in a child
process, as in a classroom. N websocket clients join through the app's port like browser tabs
(``shared/notes/viser-facts.md``: subprotocol ``viser-v<version>``, one camera message); inside
each process that serves tabs (``start(lab_hook=...)``) every new tab is switched to the
Puma560 and its simulation started (RK4 at a 5 ms step, every panel and plot live), as a
student would with three clicks. Printed for each N and W, over a window after a warm-up:

- per tab: frames/s (arm poses shown), plot updates/s, real-time factor (simulated seconds per
  wall second), kB/s received;
- the server: CPU (% of one core) of the processes that serve (the app's and the workers'),
  their CPU ms per tab frame; the engine processes' CPU and their ms per simulated
  arm-second; the memory (RSS) of all its processes, MB;
- each classroom's ticks/s, and how long a tick waited for the engine and was busy (its
  period is 33 ms).

Targets (issue 15, this 2-core machine): 60 simulating clients each at ≥ 25 frames/s in real
time (≥ 0.98), server memory ≤ 1 GB, ≤ 60 kB/s per tab.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import threading
import time

ROBOT = "puma560"


# ---------------------------------------------------------------------- the server (child)
def _inside(lab, robot: str, ctl, out) -> None:
    """In each process that serves tabs (``start(lab_hook=...)``): every new tab is switched to
    ``robot`` and played, the frames and plot updates it is shown are counted; a snapshot is
    put on ``out`` for each request on ``ctl``."""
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

    def snapshot() -> dict:
        arms = {}
        for cid in list(configured):
            try:
                arms[cid] = lab.classroom.arm(cid).t
            except Exception:
                pass
        pid = os.getpid()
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


def _hook(lab, robot: str, ctls: list, out) -> None:
    """``lab_hook`` of a worker process (``lab-worker-I`` answers on ``ctls[I]``)."""
    index = int(mp.current_process().name.rsplit("-", 1)[1])
    _inside(lab, robot, ctls[index], out)


def _server(
    ctl: mp.Queue, out: mp.Queue, robot: str, workers: int, ctls: list, lab_out, engine: str
) -> None:
    import contextlib
    import io

    try:
        with contextlib.redirect_stdout(io.StringIO()):
            from app.server import start

            if workers:
                hook = (_hook, (robot, ctls, lab_out))
            else:
                hook = (_inside, (robot, ctls[0], lab_out))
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
    engine: str = "process",
) -> dict:
    ctx = mp.get_context("spawn")
    ctl, out = ctx.Queue(), ctx.Queue()
    ctls, lab_out = [ctx.Queue() for _ in range(max(1, workers))], ctx.Queue()
    # Not a daemon: the server starts an engine process (and workers) of its own.
    proc = ctx.Process(
        target=_server, args=(ctl, out, robot, workers, ctls, lab_out, engine), daemon=False
    )
    proc.start()
    try:
        kind, port = out.get(timeout=300)
        if kind == "error":
            raise RuntimeError(f"the server did not start:\n{port}")
        tabs = [Tab(port) for _ in range(n_clients)]
        deadline = time.time() + 60 + 5 * n_clients
        while True:
            snap = _snapshot(ctls, lab_out)
            if snap["running"] >= n_clients or time.time() > deadline:
                break
            time.sleep(0.2)
        if snap["errors"]:
            print("  server errors:", *snap["errors"][:3], sep="\n    ")
        time.sleep(warmup)
        received0 = [t.received for t in tabs]
        bytes0 = [t.bytes for t in tabs]
        a = _snapshot(ctls, lab_out)
        cpu0 = _cpu_seconds(proc.pid)
        time.sleep(seconds)
        b = _snapshot(ctls, lab_out)
        cpu1 = _cpu_seconds(proc.pid)
        received1 = [t.received for t in tabs]
        bytes1 = [t.bytes for t in tabs]
        rss = _rss_mb(proc.pid)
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
        for t in tabs:
            t.close()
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
    ("workers", "workers", "7d"),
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
        default="process",
        choices=("process", "inline"),
        help="the classroom's engine: a process of its own per lab (default) or in its thread",
    )
    args = ap.parse_args()
    print(
        f"robot {args.robot}, RK4 at 5 ms, {os.cpu_count()} CPUs; window {args.seconds} s after {args.warmup} s warm-up"
    )
    print(
        "per tab: frames/s (arm poses), plots/s, real time (simulated s per wall s), kB/s "
        "received; server: CPU % of one core (the app's and the lab workers' processes), "
        "their CPU ms per tab frame, the engines' CPU % and ms per simulated arm-second, "
        "memory of all its processes"
    )
    print(" ".join(f"{h:>{int(f.split('.')[0].rstrip('df'))}}" for h, _, f in COLUMNS))
    for n in args.clients:
        for w in args.workers:
            r = run(n, args.seconds, args.warmup, args.robot, w, args.engine)
            print(" ".join(f"{r[k]:{f}}" for _, k, f in COLUMNS), flush=True)


if __name__ == "__main__":
    main()
