"""The classroom steps every student's arm together; each arm must move exactly as it would alone,
a diverging arm must pause and recover without touching the others, and the thread must stop."""

import time

import numpy as np
import pytest

from app.classroom import DIVERGED, Arm, Classroom
from app.dynamics import control, load_robot, mass_matrix
from app.dynamics.simulate import step


@pytest.fixture(scope="module")
def arm2r():
    return load_robot("planar_2r")


@pytest.fixture(params=["inline", pytest.param("process", marks=pytest.mark.slow)])
def room(request):
    """A classroom computing in its own thread, or in an engine process (same numbers)."""
    room = Classroom(rate=30, engine=request.param)
    yield room
    room.stop()  # also ends the engine process


def alone(model, q, qd, steps, dt, controller=None, method="rk4"):
    for k in range(steps):
        q, qd, _ = step(model, q, qd, dt, controller, t=k * dt, method=method)
    return q, qd


def test_edited_copies_stepped_together_move_as_each_alone(arm2r, room):
    heavy = arm2r.replace_body("link2", mass=3.0)
    frames = {}

    def listen(arm, values, message):
        frames[id(arm)] = (values, message)

    a = room.add("a", Arm(arm2r, [0.3, 0.2], [0.0, 0.0], running=True, listener=listen))
    b = room.add(
        "b", Arm(heavy, [0.3, 0.2], [0.0, 0.0], running=True, listener=listen, control={"K_d": 0.5})
    )
    c = room.add("c", Arm(arm2r, [0.1, -0.4], [1.0, 0.0], running=False, listener=listen))
    room.tick(0.1)  # 20 steps of 5 ms
    qa, qda = alone(arm2r, np.array([0.3, 0.2]), np.zeros(2), 20, 0.005)
    qb, qdb = alone(heavy, np.array([0.3, 0.2]), np.zeros(2), 20, 0.005, control.damping(0.5))
    np.testing.assert_allclose(a.q, qa, atol=1e-12)
    np.testing.assert_allclose(a.qd, qda, atol=1e-12)
    np.testing.assert_allclose(b.q, qb, atol=1e-12)
    np.testing.assert_allclose(b.qd, qdb, atol=1e-12)
    assert abs(a.t - 0.1) < 1e-12 and c.t == 0.0
    np.testing.assert_array_equal(c.q, [0.1, -0.4])  # paused: not moved
    # every arm got its panels, for its own model and state
    for arm in (a, b, c):
        values, message = frames[id(arm)]
        assert message is None
        np.testing.assert_allclose(values.M, mass_matrix(arm.model, arm.q), atol=1e-12)


def test_time_scale_and_fractional_steps_accumulate(arm2r):
    room = Classroom()
    a = room.add("a", Arm(arm2r, [0.3, 0.2], [0, 0], running=True, dt=0.01, time_scale=0.5))
    for _ in range(10):
        room.tick(1 / 30)  # 1/60 s of simulated time per tick: 1.67 steps
    assert abs(a.t - 0.16) < 1e-12  # 16 whole steps of 10 ms out of 166.7 ms
    q, qd = alone(arm2r, np.array([0.3, 0.2]), np.zeros(2), 16, 0.01)
    np.testing.assert_allclose(a.q, q, atol=1e-12)


def test_a_diverging_arm_pauses_and_recovers_alone(arm2r, room):
    messages = {}
    good = room.add("good", Arm(arm2r, [0.3, 0.2], [0, 0], running=True))
    bad = room.add(
        "bad",
        Arm(
            arm2r,
            [0.3, 0.2],
            [0, 0],
            running=True,
            dt=0.05,
            language="en",
            control={"tau_ff": [1e7, -1e7]},
            listener=lambda arm, v, m: messages.setdefault("bad", m),
        ),
    )
    room.tick(0.5)
    assert bad.running is False and messages["bad"] == DIVERGED["en"]
    np.testing.assert_array_equal(bad.q, [0.3, 0.2])  # back to the last good state
    assert good.running and good.t > 0.49
    room.update("bad", control={"tau_ff": [0.0, 0.0]}, running=True)
    room.tick(0.1)
    assert bad.running and np.isfinite(bad.q).all()


def test_pd_gravity_and_computed_torque_arms_share_a_group(arm2r, room):
    kp, kd, ref = np.array([30.0, 15.0]), np.array([4.0, 2.0]), np.array([0.8, -0.4])
    pd = room.add(
        "pd",
        Arm(
            arm2r,
            [0, 0],
            [0, 0],
            running=True,
            gravity_comp=1.0,
            control={"K_p": kp, "K_d": kd, "offset": ref},
        ),
    )
    ct = room.add(
        "ct",
        Arm(
            arm2r,
            [0, 0],
            [0, 0],
            running=True,
            computed_torque=1.0,
            control={"K_p": kp, "K_d": kd, "offset": ref},
        ),
    )
    room.tick(0.2)
    q1, _ = alone(
        arm2r, np.zeros(2), np.zeros(2), 40, 0.005, control.pd_gravity(arm2r, kp, kd, ref)
    )
    q2, _ = alone(
        arm2r,
        np.zeros(2),
        np.zeros(2),
        40,
        0.005,
        control.computed_torque(arm2r, kp, kd, lambda t: (ref, np.zeros(2), np.zeros(2))),
    )
    np.testing.assert_allclose(pd.q, q1, atol=1e-12)
    np.testing.assert_allclose(ct.q, q2, atol=1e-12)


@pytest.mark.parametrize("engine", ["inline", pytest.param("process", marks=pytest.mark.slow)])
def test_the_thread_runs_and_stops(arm2r, engine):
    room = Classroom(rate=50, engine=engine)
    seen = []
    a = room.add(
        "a", Arm(arm2r, [0.3, 0.2], [0, 0], running=True, listener=lambda *x: seen.append(x))
    )
    room.start()
    try:
        deadline = time.time() + 20
        while a.t < 0.1 and time.time() < deadline:
            time.sleep(0.01)
    finally:
        room.stop()
    assert a.t >= 0.1 and seen
    # The listener saw the arm's states (its last tick: the state the arm has now, or one
    # tick older when the loop stopped between computing a tick and calling its listeners).
    assert a.last.t <= a.t
    q, _ = alone(arm2r, np.array([0.3, 0.2]), np.zeros(2), round(a.t / 0.005), 0.005)
    np.testing.assert_allclose(a.q, q, atol=1e-12)
    t_stopped = a.t
    time.sleep(0.1)
    assert a.t == t_stopped
    room.remove("a")
    assert len(room) == 0


def test_bad_arm_settings_are_refused(arm2r):
    with pytest.raises(ValueError, match="unknown integrator"):
        Arm(arm2r, [0, 0], [0, 0], method="euler")
    with pytest.raises(ValueError, match="dt must be > 0"):
        Arm(arm2r, [0, 0], [0, 0], dt=0.0)


def test_an_overloaded_thread_sheds_with_hysteresis():
    """The loop's load is the moving average of busy / period (weight 0.2); ``shedding`` starts
    above SHED_ABOVE and ends only below SHED_BELOW."""
    from app.classroom import SHED_ABOVE, SHED_BELOW

    room = Classroom()
    expected, loads, seen = 0.0, [], []
    for fraction in [1.2] * 20 + [0.7] * 20 + [0.3] * 20:
        room.note_load(fraction)
        expected += 0.2 * (fraction - expected)
        assert room.load == pytest.approx(expected, rel=1e-12)
        loads.append(expected)
        seen.append(room.shedding)
    assert SHED_BELOW < 0.7 < SHED_ABOVE
    first_over = next(k for k, x in enumerate(loads) if x > SHED_ABOVE)
    first_under = next(k for k, x in enumerate(loads) if k > 20 and x < SHED_BELOW)
    assert not any(seen[:first_over]) and all(seen[first_over:first_under])
    assert not any(seen[first_under:]) and first_under > 40  # 0.7 alone never ends it
