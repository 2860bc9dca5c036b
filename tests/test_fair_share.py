"""One student cannot slow the class: the classroom shares the engine fairly, and a stalled
engine process is replaced.

The heavy settings are the ones the lab allows and an attack used (the Panda at Δt = 1e-4 s and
time scale 2 asks for 667 RK4 steps per tick, ~1.5 s of engine time per 33 ms tick with the
numpy engine, still several ticks' worth with the compiled kernels): that student's simulation
runs slower than real time and says so; a classmate's does not notice.
"""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

from app import classroom
from app.classroom import ENGINE_RESTARTED, Arm, Classroom
from app.dynamics import load_robot


@pytest.fixture(scope="module")
def panda():
    return load_robot("panda")


@pytest.fixture(scope="module")
def planar():
    return load_robot("planar_2r")


def heavy_arm(panda) -> Arm:
    return Arm(panda, np.full(panda.n, 0.3), np.zeros(panda.n), running=True, dt=1e-4, time_scale=2)


def light_arm(planar) -> Arm:
    """A classmate's arm whose steps (1.7 per tick) fit well within its share of the engine."""
    return Arm(planar, [0.4, -0.2], [0.0, 0.0], running=True, dt=0.02)


def test_a_heavy_tab_runs_slower_than_real_time_alone(panda, planar):
    """One heavy tab beside four classmates (one group of four arms, as the classroom batches
    them): the classmates do every step real time asks for, the heavy tab far fewer."""
    room = Classroom(rate=30)
    ticks = {}
    room.add("heavy", heavy_arm(panda))
    light = [f"light{k}" for k in range(4)]
    for key in light:
        room.add(key, light_arm(planar))
    for key in ("heavy", *light):
        room.arm(key).listener = lambda arm, values, message: ticks.setdefault(arm.key, []).append(
            arm.last
        )
    for _ in range(15):
        room.tick(1 / 30, fair=True)
    heavy = ticks["heavy"]
    for key in light:
        # Every step real time asked for: its clock is the class clock's.
        assert all(t.steps == t.needed for t in ticks[key])
        assert room.arm(key).t == pytest.approx(sum(t.needed for t in ticks[key]) * 0.02)
        assert room.arm(key).t == pytest.approx(15 / 30, abs=0.02)
        assert room.arm(key).real_time == pytest.approx(1.0)
    # The heavy one asked for 2 / 30 / 1e-4 ≈ 667 steps per tick and got far fewer: its share
    # of the engine's time, whatever the engine's speed (the compiled kernels gave it ~20 %
    # of real time, the numpy engine ~10 %).
    assert all(t.needed >= 666 for t in heavy)
    assert all(1 <= t.steps < t.needed / 2 for t in heavy[1:])
    assert heavy[-1].real_time < 0.5
    assert room.arm("heavy").t < 0.5 * 2 * 15 / 30
    assert np.isfinite(room.arm("heavy").q).all()


def test_without_fair_share_every_step_is_done(planar):
    room = Classroom(rate=30)
    room.add("a", Arm(planar, [0.4, -0.2], [0.0, 0.0], running=True, dt=0.001))
    room.tick(0.1)  # headless: exact, 100 steps
    assert room.arm("a").t == pytest.approx(0.1)


def _tick_rate(counter: dict, key, seconds: float) -> float:
    start, t0 = counter.get(key, 0), time.perf_counter()
    time.sleep(seconds)
    return (counter.get(key, 0) - start) / (time.perf_counter() - t0)


@pytest.mark.slow
def test_a_classmates_tick_rate_is_unchanged_by_a_heavy_tab(panda, planar):
    """The live classroom thread and its engine process: the light tab's updates per second
    with a heavy tab beside it, against the same tab alone, in the same run."""
    room = Classroom(rate=30, engine="process")
    counts: dict = {}
    lock = threading.Lock()

    def listener(arm, values, message):
        with lock:
            counts[arm.key] = counts.get(arm.key, 0) + 1

    light = light_arm(planar)
    light.listener = listener
    room.add("light", light)
    room.start()
    try:
        deadline = time.time() + 60
        while counts.get("light", 0) < 30 and time.time() < deadline:
            time.sleep(0.05)
        alone = _tick_rate(counts, "light", 3.0)
        heavy = heavy_arm(panda)
        heavy.listener = listener
        room.add("heavy", heavy)
        while counts.get("heavy", 0) < 10 and time.time() < deadline:
            time.sleep(0.05)
        beside = _tick_rate(counts, "light", 3.0)
        heavy_rt = room.arm("heavy").real_time
    finally:
        room.stop()
    assert alone > 10, f"the light tab alone got only {alone:.1f} updates/s"
    # Without the fair share this tab fell to ~2 updates/s (each tick waited for 200 Panda steps).
    assert beside >= 0.7 * alone, f"{beside:.1f} updates/s beside the heavy tab, {alone:.1f} alone"
    assert heavy_rt < 0.5


@pytest.mark.slow
def test_the_lab_says_a_tab_runs_slower_than_real_time():
    """A real lab tab (a websocket client on a real viser server) with the heavy settings: its
    status line says how much slower than real time it runs, in its language."""
    from conftest import tab_opener

    from app.lab.server import create_lab

    lab = create_lab("127.0.0.1", 0, simulate=False)
    _open, tabs = tab_opener(lab)
    try:
        tab, session = _open("panda")
        h = session.views.simulation.h
        h.dt.value = 1e-4
        h.time_scale.value = 2.0
        session.play()
        for _ in range(30):
            lab.classroom.tick(1 / 30, fair=True)
        arm = lab.classroom.arm(session.client_id)
        assert arm.real_time < 0.5
        status = session.views.simulation.status_text(session.state)
        shown = f"{arm.real_time:.2g}".replace(".", ",")
        assert f"tempo real ×{shown}" in status and "Δt = 0,0001 s" in status
        session.set_language("en")
        status = session.views.simulation.status_text(session.state)
        assert f"real time ×{arm.real_time:.2g}" in status and "Δt = 0.0001 s" in status
        h = session.views.simulation.h  # the language switch rebuilt the panel
        h.dt.value = 0.02  # a step the lab can keep up with: the note goes away
        h.time_scale.value = 1.0
        for _ in range(60):
            lab.classroom.tick(1 / 30, fair=True)
        assert lab.classroom.arm(session.client_id).real_time > 0.9
        assert "real time ×" not in session.views.simulation.status_text(session.state)
    finally:
        for tab in tabs:
            tab.close()
        lab.stop()


@pytest.mark.slow
def test_a_stalled_engine_process_is_replaced_and_the_class_told(planar):
    room = Classroom(rate=30, engine="process", stall_seconds=1.0)
    notices, counts = [], {"n": 0}

    def listener(arm, values, message):
        counts["n"] += 1
        if arm.last.notice:
            notices.append(arm.last.notice)

    arm = light_arm(planar)
    arm.listener = listener
    room.add("a", arm)
    room.start()
    stopped = None
    try:
        deadline = time.time() + 60
        while counts["n"] < 10 and time.time() < deadline:
            time.sleep(0.05)
        stopped = room._engine.pid
        assert stopped is not None
        os.kill(stopped, signal.SIGSTOP)
        t_stop = time.time()
        before = counts["n"]
        while not notices and time.time() < t_stop + 30:
            time.sleep(0.05)
        recovered = time.time() - t_stop
        while counts["n"] < before + 30 and time.time() < t_stop + 30:
            time.sleep(0.05)
        assert notices == [ENGINE_RESTARTED["pt"]]
        assert room._engine.stalls == 1
        assert room._engine.pid not in (None, stopped)
        assert counts["n"] >= before + 30  # the class moves again
        assert recovered < 10
        t_before = room.arm("a").t
        time.sleep(0.5)
        assert room.arm("a").t > t_before
    finally:
        room.stop()
        if stopped is not None:
            try:
                os.kill(stopped, signal.SIGCONT)
                os.kill(stopped, signal.SIGKILL)
            except ProcessLookupError:
                pass
    with pytest.raises(ProcessLookupError):  # the stalled process was killed, not left behind
        for _ in range(50):
            os.kill(stopped, 0)
            time.sleep(0.1)


def test_the_auto_engine_keeps_cheap_ticks_here_and_sends_a_heavy_tab_to_the_process(
    panda, planar, monkeypatch
):
    """engine="auto": a few light arms are computed in the classroom's thread once their cost
    is measured (the first tick goes to the process, which measures it); a heavy tab sends the
    class's ticks to the process. Either way the same numbers as the inline classroom.

    The threshold is raised to 10 ms while the light arms alone run (they cost ~1 ms a tick,
    a few times that on a loaded machine), and is its own 1.5 ms for the heavy tab (~7 ms of
    compiled steps a tick)."""
    threshold = classroom.INLINE_SECONDS
    monkeypatch.setattr(classroom, "INLINE_SECONDS", 0.01)
    room, ref = Classroom(rate=30, engine="auto"), Classroom(rate=30)
    try:
        routes = []
        for r in (room, ref):
            r.add("a", light_arm(planar))
            r.add("b", Arm(planar, [0.1, 0.9], [1.0, 0.0], running=True, dt=0.005))
        for _ in range(10):
            room.tick(1 / 30)
            ref.tick(1 / 30)
            routes.append(room.last_inline)
        assert routes[0] is False and all(routes[1:]), routes
        for key in ("a", "b"):
            np.testing.assert_allclose(room.arm(key).q, ref.arm(key).q, rtol=0, atol=1e-12)
        monkeypatch.setattr(classroom, "INLINE_SECONDS", threshold)
        for r in (room, ref):
            r.add("heavy", heavy_arm(panda))
        routes = []
        for _ in range(4):
            room.tick(1 / 30, fair=True)
            ref.tick(1 / 30, fair=True)
            routes.append(room.last_inline)
        assert not any(routes), routes
        assert room.arm("heavy").t > 0
        for key in ("a", "b"):
            np.testing.assert_allclose(room.arm(key).q, ref.arm(key).q, rtol=0, atol=1e-12)
    finally:
        room.stop()
        ref.stop()
