"""The classroom's engine (app/stepping.py) and the lab's speed-ups, each against an independent
route: the engine process against the same job computed in this process, the runaway-energy
check against K computed by the engine, the drawn poses against link_poses and frame_pose
through viser's own quaternion conversion, the decimated plots against the full trace, the
vectorised colour map against its scalar definition."""

import os
import signal
import time

import numpy as np
import pytest

from app import stepping
from app.classroom import DIVERGED, Arm, Classroom
from app.dynamics import RobotModel, kinetic_energy, load_robot
from app.lab.panels import cell_colour, cell_colours
from app.lab.trace import Trace
from app.stepping import EngineProcess, advance


@pytest.fixture(scope="module")
def puma():
    return load_robot("puma560")


def _group(model, B, seed=0, **arm_options):
    rng = np.random.default_rng(seed)
    room = Classroom()
    for k in range(B):
        edited = model.replace_body(1, mass=float(model.mass[1]) * (1 + 0.1 * k))
        q, qd = rng.uniform(-1, 1, model.n), rng.uniform(-1, 1, model.n)
        room.add(k, Arm(edited, q, qd, running=True, **arm_options))
    groups, stacks = room._prepare(1 / 30)
    assert len(groups) == 1
    return groups[0].job, stacks


def _same(a, b):
    for name in ("q", "qd", "t", "diverged", "tau"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(a.values.M, b.values.M)
    np.testing.assert_array_equal(a.values.C_christoffel, b.values.C_christoffel)
    assert a.error == b.error


@pytest.mark.slow
def test_the_engine_process_gives_the_numbers_of_this_process(puma):
    job, stacks = _group(puma, 5, control={"K_d": 2.0}, f_ext=[0, 0, 5.0, 0, 0, 0])
    here = advance(job, stacks)
    engine = EngineProcess()
    try:
        there = engine.result(engine.submit([job], stacks))[0]
        _same(here, there)
        # The process keeps the models: the next tick's job is sent without them.
        assert job.models == {} and engine.sent == set(stacks)
        again = engine.result(engine.submit([job], stacks))[0]
        assert job.models == {}
        _same(here, again)
        # A process that lacks a model the classroom thinks it sent (evicted from its cache,
        # say) answers so, and is sent the job again with its models.
        model = stacks[job.model_token]
        job.model_token = 999
        engine.sent.add(999)
        again = engine.result(engine.submit([job], {**stacks, 999: model}))[0]
        _same(here, again)
        assert 999 in engine.sent
    finally:
        engine.shutdown()


@pytest.mark.slow
def test_a_dead_engine_process_is_restarted(puma):
    job, stacks = _group(puma, 3)
    here = advance(job, stacks)
    engine = EngineProcess()
    try:
        engine.start()
        pid = engine.pid
        os.kill(pid, signal.SIGKILL)
        _wait_gone(pid)
        there = engine.result(engine.submit([job], stacks))[0]
        assert engine.pid not in (None, pid)
        assert engine.restarts >= 1
        _same(here, there)
    finally:
        engine.shutdown()


def _wait_gone(pid: int, seconds: float = 15.0) -> None:
    """Wait until process ``pid`` no longer exists (reaped or not a child of ours)."""
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            os.waitpid(pid, os.WNOHANG)
        except ChildProcessError:
            pass
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        try:
            with open(f"/proc/{pid}/stat") as f:
                if f.read().split(")")[1].split()[0] == "Z":
                    return  # a zombie: ended, not reaped yet
        except FileNotFoundError:
            return
        time.sleep(0.05)
    raise AssertionError(f"process {pid} is still alive after {seconds} s")


def test_a_missing_model_is_sent_again():
    stepping._CACHE.clear()
    model = load_robot("planar_2r")
    job, stacks = _group(model, 2)
    with pytest.raises(stepping.MissingModelsError):
        stepping.advance_all([job])  # the job names a model the cache does not have
    job.models = stacks
    assert stepping.advance_all([job])[0].error is None


def test_a_runaway_kinetic_energy_pauses_only_that_arm(monkeypatch):
    model = load_robot("planar_2r")
    room = Classroom()
    slow = room.add("slow", Arm(model, [0.3, 0.2], [0.1, 0.0], running=True))
    fast = room.add("fast", Arm(model, [0.3, 0.2], [20.0, -20.0], running=True, language="en"))
    K_slow = kinetic_energy(model, slow.q, slow.qd)
    K_fast = kinetic_energy(model, fast.q, fast.qd)
    assert K_fast > 100 * K_slow
    # Below the speed limit of diverged(), above this (lowered) energy limit: a runaway.
    monkeypatch.setattr(stepping, "MAX_KINETIC", np.sqrt(K_slow * K_fast))
    messages = {}
    fast.listener = lambda arm, values, m: messages.setdefault("fast", (m, values))
    start = fast.q.copy(), fast.qd.copy()
    room.tick(0.05)
    assert not fast.running and messages["fast"][0] == DIVERGED["en"]
    np.testing.assert_array_equal(fast.q, start[0])  # back where the tick started
    np.testing.assert_array_equal(fast.qd, start[1])
    # Its values are the restored state's (K there from the engine's own kinetic_energy).
    assert messages["fast"][1].K == pytest.approx(K_fast, rel=1e-12)
    assert slow.running and slow.t == pytest.approx(0.05)


def test_take_picks_copies_of_a_stacked_model(puma):
    models = [puma.replace_body(1, mass=float(puma.mass[1]) + k) for k in range(5)]
    stacked = RobotModel.stack(models)
    picked = stacked.take([4, 1])
    assert picked.param_batch == 2
    for got, want in zip(
        (picked.unstack(0), picked.unstack(1)), (models[4], models[1]), strict=True
    ):
        for name in ("mass", "com", "inertia"):
            np.testing.assert_array_equal(getattr(got, name), getattr(want, name))


def test_the_decimated_plots_keep_every_kth_sample_and_the_newest():
    class Values:  # what Trace.append reads
        def __init__(self, k):
            self.E = self.K = float(k)
            self.P = self.power = 0.0
            self.F_qd = np.zeros(1)
            for name in ("qdNqd_slides", "qdNqd_christoffel", "xNx_slides", "xNx_christoffel"):
                setattr(self, name, 0.0)

    trace = Trace(1)
    kept_before = None
    for k in range(400):
        trace.append(k / 30, [k], [0.0], None, Values(k))
        view = trace.view(160)
        full = trace.view()
        assert view["t"][-1] == full["t"][-1]  # the newest sample is always there
        assert len(view["t"]) <= 160 + 1
        assert set(view["K"]).issubset(set(full["K"]))
        if len(full["t"]) > 160:
            stride = -(-len(full["t"]) // 160)
            old = view["K"][:-1]
            assert np.all(old % stride == 0)  # by sample number: stable between updates
            if kept_before is not None and stride == kept_before[0]:
                common = set(kept_before[1]) & set(full["K"])
                assert common.issubset(set(view["K"]))
            kept_before = (stride, old)
    np.testing.assert_array_equal(trace.view()["K"], trace.column("K"))


def test_the_vectorised_colour_map_is_the_scalar_one():
    rng = np.random.default_rng(7)
    for _ in range(50):
        A = rng.standard_normal((6, 6)) * rng.uniform(0.01, 100)
        A[0, 0] = 0.0
        scale = float(np.abs(A).max())
        got = cell_colours(A, scale)
        assert got == [[cell_colour(v, scale) for v in row] for row in A.tolist()]


def test_a_mass_edit_keeps_the_tensor_and_checks_the_mass_alone(puma):
    edited = puma.replace_body(2, mass=20.0)  # link 3's published tensor is not physical
    assert edited.mass[2] == 20.0
    np.testing.assert_array_equal(edited.inertia[2], puma.inertia[2])
    from app.dynamics.errors import InertiaError

    with pytest.raises(InertiaError, match=r"^link 'link3': mass must be positive, got -1"):
        puma.replace_body(2, mass=-1.0)
    with pytest.raises(InertiaError, match="triangle inequality"):
        puma.replace_body(2, mass=20.0, inertia=puma.inertia[2])


@pytest.mark.slow
def test_the_engine_process_ends_with_the_classroom_and_with_a_killed_server(tmp_path):
    import subprocess
    import sys

    engine = EngineProcess()
    engine.start()
    pid = engine.pid
    engine.shutdown()
    assert engine.pid is None
    _wait_gone(pid, 1.0)  # shutdown waited for it: gone at once

    # A server killed outright: its engine process notices and ends within seconds.
    script = tmp_path / "server.py"
    script.write_text(
        "import time\n"
        "from app.stepping import EngineProcess\n"
        "if __name__ == '__main__':\n"
        "    e = EngineProcess(); e.start()\n"
        "    print(e.pid, flush=True)\n"
        "    time.sleep(60)\n"
    )
    server = subprocess.Popen(
        [sys.executable, str(script)], stdout=subprocess.PIPE, text=True, cwd=os.getcwd()
    )
    child = int(server.stdout.readline())
    os.kill(server.pid, signal.SIGKILL)
    server.wait()
    deadline = time.time() + 15
    while time.time() < deadline:
        try:
            os.kill(child, 0)
        except ProcessLookupError:
            break
        time.sleep(0.2)
    else:
        os.kill(child, signal.SIGKILL)
        raise AssertionError("the engine process outlived its killed server")


@pytest.mark.parametrize("engine", ["inline", pytest.param("process", marks=pytest.mark.slow)])
def test_closed_chain_arms_are_stepped_together_each_as_its_own_simulation(engine):
    """Edited copies of the rail robot (different carriage masses) stepped together in one
    classroom group follow simulate_closed_chain of each alone (to the integrator's error: the
    classroom projects once per tick, the simulation after every step); the tick's f_T is −λ
    (load separate) and the slides' system with the load in the arm gives f_Tx = 0."""
    from app.dynamics.closed_chain import (
        closed_chain_spec,
        project_state,
        simulate_closed_chain,
        slides_rail_system,
    )
    from app.dynamics.library import pose_vector, robot_info
    from app.stepping import ClosedChainSettings

    base = load_robot("planar_3r_rail")
    info = robot_info("planar_3r_rail")
    spec = closed_chain_spec(info)
    q0, qd0 = project_state(base, spec, pose_vector(base, info.home), np.array([1.0, -1, 0, 0]))
    models = [base.replace_body(3, mass=m_c) for m_c in (1.0, 2.0, 4.0)]
    room = Classroom(engine=engine)
    try:
        for k, model in enumerate(models):
            load = "arm" if k == 2 else "separate"
            room.add(
                k,
                Arm(
                    model=model,
                    q=q0,
                    qd=qd0,
                    running=True,
                    control={"tau_ff": [0.5, 0.0, 0.0, 0.0]},
                    closed_chain=ClosedChainSettings(spec, load=load),
                ),
            )
        for _ in range(15):
            room.tick(1 / 30)
        assert room.last_groups == [2, 1]  # the two loads are two groups
        for k, model in enumerate(models):
            arm = room.arm(k)
            assert arm.running and abs(arm.t - 0.5) < 1e-9
            run = simulate_closed_chain(
                model, spec, q0, qd0, 0.5, 0.005, lambda q, qd, t: np.array([0.5, 0, 0, 0])
            )
            np.testing.assert_allclose(arm.q, run.q[-1], atol=1e-6)
            closed = arm.last.closed
            assert np.abs(closed["phi"]).max() < 1e-12
            np.testing.assert_allclose(closed["lam"], run.lam[-1], rtol=1e-5, atol=1e-5)
            tau = np.array([0.5, 0, 0, 0])
            load = "arm" if k == 2 else "separate"
            sol = slides_rail_system(model, spec, arm.q, arm.qd, tau, load=load)
            np.testing.assert_allclose(closed["f_T"], sol.f_T, atol=1e-9)
            if load == "separate":
                np.testing.assert_allclose(closed["f_T"], -closed["lam"], atol=1e-12)
            else:
                assert abs(closed["f_T"][0]) < 1e-12
    finally:
        room.stop()
