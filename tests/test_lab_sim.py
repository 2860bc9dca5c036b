"""The lab's simulation without a browser (issue 4): each tab's arm stepped by the lab's classroom.

Tabs are :class:`conftest.FakeTab` websocket clients, so every session is a real viser client on
a real server on 127.0.0.1; the tests press buttons and move inputs by setting ``handle.value``
(viser runs the callbacks synchronously). Most tests use a lab whose classroom does not run its
own thread (``simulate=False``) and call ``lab.classroom.tick()`` themselves: every tick then
advances each running arm by 1/30 s of simulated time, exactly and repeatably. One test runs the
real thread. Pinned to viser 1.1.x like ``test_lab.py``.
"""

from __future__ import annotations

import dataclasses
import time
import warnings

import numpy as np
import pytest
import viser
from conftest import tab_opener, wait_for

from app.classroom import DIVERGED
from app.dynamics import (
    control,
    ee_jacobian,
    kinetic_energy,
    link_poses,
    mass_matrix,
    potential_energy,
)
from app.dynamics.simulate import step
from app.i18n import TEXT
from app.lab.panels import fmt, read_table
from app.lab.scene import quaternions
from app.lab.seen import MAX_NAMES, parse
from app.lab.server import create_lab
from app.lab.sim_settings import slider_values
from app.lab.trace import Trace

pytestmark = [
    pytest.mark.slow,  # a real viser server on a socket
    pytest.mark.skipif(
        not viser.__version__.startswith("1.1."), reason="the fake tab speaks viser 1.1's protocol"
    ),
]


@pytest.fixture(scope="module")
def lab():
    lab = create_lab("127.0.0.1", 0, simulate=False)
    yield lab
    lab.stop()


@pytest.fixture
def open_tab(lab):
    """open_tab(robot=None) → (tab, session) on the manually ticked lab."""
    _open, tabs = tab_opener(lab)
    yield _open
    for tab in tabs:
        tab.close()


def ticks(lab, count: int) -> None:
    for _ in range(count):
        lab.classroom.tick()


def pause_and_show(lab, session) -> None:
    """Pause, and let the next tick show everything (a running tab's panels follow only at
    ``panel_rate``)."""
    session.views.simulation.h.pause.value = True
    ticks(lab, 1)


def choose(session, handle, key: str) -> None:
    """Pick the dropdown option whose text is TEXT[key] in the session's language."""
    handle.value = TEXT[key][session.lang]


def alone(model, q, qd, steps, dt, controller=None):
    for k in range(steps):
        q, qd, _ = step(model, q, qd, dt, controller, t=k * dt)
    return q, qd


def energy(model, q, qd) -> float:
    return float(kinetic_energy(model, q, qd) + potential_energy(model, q))


# ------------------------------------------------------------------------------ the real thread


def test_play_advances_the_arm_and_the_inputs_follow_then_pause_stops():
    with create_lab("127.0.0.1", 0) as lab:  # the classroom's own thread
        assert lab.classroom.running
        _open, tabs = tab_opener(lab)
        _, s = _open()
        q0 = s.q.copy()
        s.views.simulation.h.play.value = True
        assert s.run.running and s.run.arm.running
        assert s.views.simulation.h.play.disabled and not s.views.simulation.h.pause.disabled
        wait_for(lambda: s.run.t > 0.3, what="simulated time")
        with s.lock:
            assert not np.allclose(s.q, q0)
            np.testing.assert_array_equal(s.q, s.run.tick.q)  # the classroom's state
            shown = slider_values(s.q, *_limits(s), s.run.wrap)
            if s._behind["panels"]:  # inputs follow at panel_rate: compare to what they show
                shown = s.views.joints.shown_q
            assert [h.value for h in s.views.joints.sliders] == pytest.approx(shown, abs=0)
        wait_for(lambda: s.updates["panels"] > 3, what="panel updates")
        s.views.simulation.h.pause.value = True
        wait_for(lambda: s.run.arm.last.running is False, what="the paused tick")
        t_paused, q_paused = s.run.t, s.q.copy()
        time.sleep(0.2)
        assert s.run.t == t_paused and np.array_equal(s.q, q_paused)
        assert [h.value for h in s.views.joints.sliders] == pytest.approx(
            slider_values(s.q, *_limits(s), s.run.wrap), abs=0
        )
        for tab in tabs:
            tab.close()
    assert not lab.classroom.running  # the lab's stop stopped the classroom


def _limits(s):
    from app.lab.state import joint_limits

    return joint_limits(s.model)


# ------------------------------------------------------------------------------ buttons


def test_step_reset_and_a_new_run(lab, open_tab):
    _, s = open_tab()
    s.views.joints.sliders[0].value = 0.4
    start = s.q.copy()
    s.views.simulation.h.step.value = True
    ticks(lab, 1)
    assert s.run.t == pytest.approx(s.state.settings.dt) and not s.run.running
    q1, _ = alone(s.model, start, np.zeros(2), 1, s.state.settings.dt)
    np.testing.assert_allclose(s.q, q1, atol=1e-14)
    s.views.simulation.h.play.value = True
    ticks(lab, 10)
    assert s.run.t > 0.3
    s.views.simulation.h.reset.value = True
    np.testing.assert_array_equal(s.q, start)
    np.testing.assert_array_equal(s.run.arm.q, start)
    assert s.run.t == 0.0 and s.run.arm.t == 0.0 and not s.run.arm.running
    assert len(s.run.trace) == 0
    # An empty plot is sent as one sample at t = 0 with no value (scene.plot_arrays): nothing
    # drawn, and the page keeps a usable x range for the next run's samples.
    time_s, *energies = s.views.plots.plot_energy.data
    assert time_s.tolist() == [0.0] and all(np.isnan(e).all() for e in energies)
    assert s.views.joints.sliders[0].value == 0.4
    ticks(lab, 3)
    np.testing.assert_array_equal(s.q, start)  # paused: nothing moves
    # Play after a reset starts again from the same pose, t = 0.
    s.views.simulation.h.play.value = True
    ticks(lab, 10)
    dt = s.state.settings.dt
    q_alone, _ = alone(s.model, start, np.zeros(2), round(s.run.t / dt), dt)
    np.testing.assert_allclose(s.q, q_alone, atol=1e-12)
    # Pause, move a slider: a new run from there.
    s.views.simulation.h.pause.value = True
    ticks(lab, 1)
    s.views.joints.sliders[1].value = -0.5
    s.views.simulation.h.play.value = True
    assert s.run.start[0][1] == -0.5 and s.run.t == 0.0
    assert s.run.trace.t[0] == 0.0 and len(s.run.trace) == 1


def test_pause_and_play_go_on(lab, open_tab):
    _, s = open_tab()
    s.views.simulation.h.play.value = True
    ticks(lab, 5)
    s.views.simulation.h.pause.value = True
    t_pause, q_pause, n = s.run.t, s.q.copy(), len(s.run.trace)
    ticks(lab, 5)
    assert s.run.t == t_pause and np.array_equal(s.q, q_pause) and len(s.run.trace) == n
    s.views.simulation.h.play.value = True
    ticks(lab, 5)
    assert s.run.t > t_pause and s.run.trace.t[0] == 0.0  # the same run goes on


# ------------------------------------------------------------------------------ energy


def test_free_motion_keeps_its_energy_and_shows_the_classroom_drift(lab, open_tab):
    _, s = open_tab()
    s.views.joints.sliders[0].value = 0.3  # τ = 0 (the default) and planar_2r has no friction
    assert not np.any(s.run.model.friction)
    E0 = energy(s.model, s.q, s.qd)
    s.views.simulation.h.play.value = True
    ticks(lab, 30)  # 1 s of simulated time
    pause_and_show(lab, s)
    assert s.run.t == pytest.approx(1.0, abs=0.006)
    E = s.run.trace.column("E")
    assert E[0] == pytest.approx(E0, abs=1e-12)
    assert np.ptp(E) < 1e-4  # RK4 at 5 ms: the drift is tiny, but not zero
    t0, drift, biggest = s.run.trace.drift()
    assert t0 == 0.0 and drift == float(s.run.values.E) - E[0]  # the classroom's E
    assert drift == pytest.approx(energy(s.model, s.q, s.qd) - E0, abs=1e-12)
    assert fmt(drift) in s.views.plots.drift.content and fmt(biggest) in s.views.plots.drift.content
    # dE/dt by finite difference against the injected power: both ~0 here.
    assert np.nanmax(np.abs(s.run.trace.column("dEdt"))) < 1e-3


def test_damping_only_takes_energy_out(lab, open_tab):
    _, s = open_tab()
    s.views.joints.sliders[0].value = 0.8
    choose(s, s.views.simulation.h.controller, "controller_damping")
    s.views.simulation.h.kd_damping.value = 2.0
    s.views.simulation.h.play.value = True
    ticks(lab, 60)
    E = s.run.trace.column("E")
    assert E[-1] < E[0] - 1.0  # visibly down
    assert np.all(np.diff(E) <= 1e-12 * np.abs(E[:-1]).max())
    power = s.run.trace.column("power")
    assert np.all(power <= 1e-12)  # θ̇ᵀτ = −K_d |θ̇|² ≤ 0
    # dE/dt between updates agrees with the mean of the injected power at both ends.
    t, dEdt = s.run.trace.t, s.run.trace.column("dEdt")
    mid = 0.5 * (power[1:] + power[:-1])
    np.testing.assert_allclose(dEdt[1:], mid, atol=0.05 * np.abs(mid).max())
    assert np.all(np.diff(t) > 0)


# ------------------------------------------------------------------------------ divergence


def test_a_diverging_simulation_pauses_shows_the_message_and_recovers(lab, open_tab):
    _, s = open_tab()
    s.views.joints.sliders[0].value = 0.2
    choose(s, s.views.simulation.h.controller, "controller_manual")
    assert s.views.simulation.h.taus[0].visible
    s.views.simulation.h.taus[0].value = 1e7  # far beyond the slider's range: a huge manual torque
    s.views.simulation.h.play.value = True
    ticks(lab, 1)
    assert not s.run.running and not s.run.arm.running
    assert s.run.message == DIVERGED["pt"]
    assert DIVERGED["pt"] in s.views.simulation.h.status.content and DIVERGED["pt"] in s.status
    np.testing.assert_array_equal(s.q, s.run.start[0])  # back to the last good state
    np.testing.assert_array_equal(s.run.arm.q, s.run.start[0])
    assert np.all(np.isfinite(s.q)) and s.views.joints.sliders[0].value == 0.2
    # A sane torque and Play: it runs again, and the message goes.
    s.views.simulation.h.taus[0].value = 0.0
    s.views.simulation.h.play.value = True
    assert s.run.message == "" and "divergiu" not in s.views.simulation.h.status.content
    ticks(lab, 5)
    assert s.run.running and s.run.t > 0.1 and np.all(np.isfinite(s.q))


# ------------------------------------------------------------------------------ many tabs


def test_two_tabs_simulate_independently_in_one_group(lab, open_tab):
    _, a = open_tab()
    _, b = open_tab()
    for s, q in ((a, (0.5, -0.2)), (b, (-0.3, 0.6))):
        s.views.joints.sliders[0].value, s.views.joints.sliders[1].value = q
    choose(a, a.views.simulation.h.controller, "controller_damping")
    a.views.simulation.h.kd_damping.value = 0.5
    choose(b, b.views.simulation.h.controller, "controller_pd_gravity")
    b.views.simulation.h.kp_pd.value, b.views.simulation.h.kd_pd.value = 40.0, 6.0
    choose(b, b.views.simulation.h.setpoint, "setpoint_home")
    qa, qb = a.q.copy(), b.q.copy()
    a.views.simulation.h.play.value = True
    b.views.simulation.h.play.value = True
    ticks(lab, 15)
    assert sorted(lab.classroom.last_groups) == [2]  # one robot, one engine call
    dt = a.state.settings.dt
    steps = round(a.run.t / dt)
    assert steps == round(b.run.t / dt) > 60
    model = a.model
    q1, qd1 = alone(model, qa, np.zeros(2), steps, dt, control.damping(0.5))
    home = b.run.q_home
    q2, qd2 = alone(model, qb, np.zeros(2), steps, dt, control.pd_gravity(model, 40.0, 6.0, home))
    np.testing.assert_allclose(a.q, q1, atol=1e-12)
    np.testing.assert_allclose(a.qd, qd1, atol=1e-12)
    np.testing.assert_allclose(b.q, q2, atol=1e-12)
    np.testing.assert_allclose(b.qd, qd2, atol=1e-12)
    # Each tab shows its own arm.
    pause_and_show(lab, a)
    pause_and_show(lab, b)
    assert a.views.joints.sliders[0].value != b.views.joints.sliders[0].value
    np.testing.assert_allclose(
        read_table(a.views.matrices.html.content, "M"), mass_matrix(model, a.q)
    )
    np.testing.assert_allclose(
        read_table(b.views.matrices.html.content, "M"), mass_matrix(model, b.q)
    )


def test_a_closed_tab_removes_its_arm(lab, open_tab):
    tab, s = open_tab()
    key = s.client_id
    s.views.simulation.h.play.value = True
    ticks(lab, 2)
    assert key in lab.classroom
    tab.close()
    wait_for(lambda: key not in lab.tabs, what="the session to be freed")
    assert key not in lab.classroom and s.run.arm is None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ticks(lab, 2)  # nothing left to call back


# ------------------------------------------------------------------------------ plots, panels


def test_plots_grow_and_show_the_engine_values(lab, open_tab):
    _, s = open_tab()
    s.views.joints.sliders[0].value = 1.0
    choose(s, s.views.simulation.h.controller, "controller_damping")
    s.views.simulation.h.play.value = True
    lengths = []
    for _ in range(4):
        ticks(lab, lab.panel_every)
        lengths.append(len(s.views.plots.plot_energy.data[0]))
    assert lengths == sorted(lengths) and lengths[0] < lengths[-1]
    ticks(lab, lab.panel_every - (s.run.arm.last.index - s._shown["panels"]))  # just shown
    v = s.run.values
    # The plots hold the engine's values rounded to float32 (what is sent: set_plot_data).
    f32 = np.float32
    time_s, K, P, E = s.views.plots.plot_energy.data
    assert K.dtype == np.float32 and time_s[-1] == f32(s.run.t) and time_s[0] == 0.0
    model = s.run.model
    assert K[-1] == pytest.approx(float(kinetic_energy(model, s.q, s.qd)), rel=1e-6)
    assert P[-1] == pytest.approx(float(potential_energy(model, s.q)), rel=1e-6)
    assert (K[-1], P[-1], E[-1]) == (f32(v.K), f32(v.P), f32(v.E))
    theta = s.views.plots.plot_theta.data
    assert len(theta) == 1 + s.model.n and [x[-1] for x in theta[1:]] == list(f32(s.q))
    _, power, power_f, dEdt = s.views.plots.plot_power.data
    assert power[-1] == f32(v.power)
    assert power[-1] == pytest.approx(float(s.qd @ (-s.qd)), rel=1e-6)
    assert np.isnan(dEdt[0]) and np.isfinite(dEdt[1:]).all()
    _, qdNqd, xNx = s.views.plots.plot_passivity.data
    assert qdNqd[-1] == f32(v.qdNqd_slides) and xNx[-1] == f32(v.xNx_slides)
    assert abs(qdNqd[-1]) < 1e-10
    # The form switch shows the Christoffel series (xᵀNx = 0 for every x).
    choose(s, s.views.matrices.c_form, "form_christoffel")
    _, qdNqd, xNx = s.views.plots.plot_passivity.data
    assert np.max(np.abs(xNx)) < 1e-10
    # Live matrices and the torque split are the classroom's values at the state shown. (The
    # form switch redraws M with the tab's own call, the compiled kernel; the classroom's
    # values are still the numpy route: equal to rounding until both are the kernel.)
    np.testing.assert_allclose(
        read_table(s.views.matrices.html.content, "M"), v.M, rtol=1e-13, atol=1e-15
    )
    split = s.views.matrices.split.content
    np.testing.assert_array_equal(read_table(split, "tau")[0], s.run.tick.tau)
    parts = [read_table(split, k)[0] for k in ("Mqdd", "Cqd", "G_split", "Fqd")]
    np.testing.assert_allclose(sum(parts), s.run.tick.tau, atol=1e-10)


def test_the_theta_plot_shows_the_reference_of_a_tracking_controller(lab, open_tab):
    _, s = open_tab()
    choose(s, s.views.simulation.h.controller, "controller_computed_torque")
    assert len(s.views.plots.plot_theta.series) == 1 + 2 * s.model.n
    s.views.simulation.h.amplitude.value, s.views.simulation.h.frequency.value = 0.4, 0.5
    s.views.simulation.h.play.value = True
    ticks(lab, 45)
    trace = s.run.trace
    error = np.abs(trace.theta() - trace.theta_ref())[:, -10:]
    assert error.max() < 5e-3  # the exact model tracks
    choose(s, s.views.simulation.h.controller, "controller_none")
    assert len(s.views.plots.plot_theta.series) == 1 + s.model.n


def test_model_error_changes_only_the_controllers_model(lab, open_tab):
    _, s = open_tab()
    choose(s, s.views.simulation.h.controller, "controller_computed_torque")
    s.views.simulation.h.model_error.value = 50.0
    arm = s.run.arm
    assert arm.model is s.model  # the simulated robot is the tab's own
    assert arm.control_model.mass[-1] == pytest.approx(1.5 * s.model.mass[-1])
    assert arm.computed_torque == 1.0
    s.views.simulation.h.play.value = True
    ticks(lab, 45)
    error = np.abs(s.run.trace.theta() - s.run.trace.theta_ref())[:, -10:]
    assert error.max() > 5e-3  # a wrong model tracks worse


# ------------------------------------------------------------------------------ inputs while running


def test_a_slider_moved_while_running_holds_that_joint_and_a_stale_tick_is_dropped(lab, open_tab):
    _, s = open_tab()
    s.views.simulation.h.play.value = True
    ticks(lab, 6)
    old_tick, old_values = s.run.arm.last, s.run.values
    s.views.joints.sliders[1].value = 0.25  # the student grabs joint 2
    assert s.q[1] == 0.25 and s.qd[1] == 0.0
    assert s.run.arm.q[1] == 0.25 and s.run.arm.qd[1] == 0.0 and s.run.running
    # A tick computed before the input and delivered after it changes nothing.
    s.run.arm.last = old_tick
    s.on_tick(s.run.arm, old_values, None)
    assert s.q[1] == 0.25 and s.views.joints.sliders[1].value == 0.25
    ticks(lab, lab.panel_every)
    assert s.run.t > old_tick.t and s.q[1] != 0.25  # it goes on from there (gravity)
    assert s.views.joints.sliders[1].value == 0.25  # held under the pointer for a moment
    s.views.joints.held_q[:] = 0.0  # the hold is over
    pause_and_show(lab, s)
    assert s.views.joints.sliders[1].value == pytest.approx(s.q[1], abs=0)


def test_an_inertia_edit_while_running_goes_into_the_simulation(lab, open_tab):
    _, s = open_tab()
    s.views.simulation.h.play.value = True
    ticks(lab, 3)
    c = s.views.inertia
    c.link.value = s.model.link_names[1]
    c.mass.value = 4.0
    c.apply.value = True
    assert s.run.arm.model is s.model and s.model.mass[1] == 4.0
    ticks(lab, lab.panel_every)
    pause_and_show(lab, s)
    shown = read_table(s.views.matrices.html.content, "M")
    np.testing.assert_allclose(shown, mass_matrix(s.model, s.q))


# ------------------------------------------------------------------------------ settings, physics


def test_settings_reach_the_arm_and_a_bad_value_is_refused(lab, open_tab):
    _, s = open_tab()
    h, arm = s.views.simulation.h, s.run.arm
    choose(s, h.integrator, "integrator_semi_implicit_euler")
    choose(s, h.fd_method, "fd_mass_matrix")
    h.dt.value = 0.002
    h.time_scale.value = 0.5
    assert (arm.method, arm.fd_method, arm.dt, arm.time_scale) == (
        "semi_implicit_euler",
        "mass_matrix",
        0.002,
        0.5,
    )
    h.play.value = True
    ticks(lab, 30)  # 1 s of wall-clock time at half speed
    assert s.run.t == pytest.approx(0.5, abs=0.002)
    h.dt.value = -1.0  # what a crafted message could send
    assert arm.dt == 0.002 and h.dt.value == 0.002
    assert "Δt" in s.status and s.status.startswith("**Erro**")


def test_physics_toggles_change_the_simulated_model(lab, open_tab):
    _, s = open_tab("puma560")
    h = s.views.simulation.h
    assert s.run.arm.model is s.model  # all on: the robot as it is
    h.gravity.value = False
    h.friction.value = False
    h.rotor.value = False
    m = s.run.arm.model
    assert not np.any(m.gravity) and not np.any(m.friction) and not np.any(m.rotor_inertia)
    assert np.any(s.model.friction) and np.any(s.model.gravity)  # the tab's own model is kept
    assert np.allclose(read_table(s.views.matrices.html.content, "G"), 0.0)
    np.testing.assert_allclose(read_table(s.views.matrices.html.content, "M"), mass_matrix(m, s.q))
    # Free motion without gravity and friction from a spin: E = K stays.
    s.views.joints.velocities[0].value = 1.0
    s.views.simulation.h.play.value = True
    ticks(lab, 15)
    E = s.run.trace.column("E")
    assert np.ptp(E) < 1e-6 * E[0]
    # The Puma's joint friction is large next to its links' own inertia: without the rotors'
    # reflected inertia I_m N² the equations are stiff and RK4 at 5 ms diverges (the lab pauses
    # and says so); with them the friction just takes the energy out.
    h.rotor.value = True
    h.friction.value = True
    ticks(lab, 15)
    assert s.run.running and s.run.trace.column("E")[-1] < 0.9 * E[-1]


def test_an_end_effector_force_is_simulated_split_and_drawn(lab, open_tab):
    _, s = open_tab()
    h = s.views.simulation.h
    assert not h.force.visible
    h.force_on.value = True
    h.force.value = (5.0, 0.0, -20.0)
    np.testing.assert_array_equal(s.run.arm.f_ext, [5.0, 0.0, -20.0, 0.0, 0.0, 0.0])
    arrow = s.scene.force
    assert arrow is not None and arrow.visible
    T = link_poses(s.model, s.q)[s.model.ee_body] @ s.model.T_ee
    np.testing.assert_allclose(arrow.position, T[:3, 3], atol=1e-12)
    direction = arrow.points[0, 1] / np.linalg.norm(arrow.points[0, 1])
    np.testing.assert_allclose(direction, np.array([5.0, 0, -20]) / np.hypot(5, 20), atol=1e-6)
    ticks(lab, 1)
    J = ee_jacobian(s.model, s.q)
    JTf = J.T @ np.array([5.0, 0.0, -20.0, 0.0, 0.0, 0.0])
    split = s.views.matrices.split.content
    np.testing.assert_allclose(read_table(split, "JTf")[0], -JTf, atol=1e-12)
    s.views.simulation.h.play.value = True
    ticks(lab, 3)
    np.testing.assert_allclose(arrow.position, (link_poses(s.model, s.q)[-1] @ s.model.T_ee)[:3, 3])
    h.force_on.value = False
    assert s.run.arm.f_ext is None and not arrow.visible


def test_the_language_switch_keeps_the_simulation(lab, open_tab):
    _, s = open_tab()
    s.views.simulation.h.play.value = True
    ticks(lab, 6)
    n, t_before = len(s.run.trace), s.run.t
    s.views.header.language.value = "English"
    assert s.run.arm.language == "en"
    assert (
        s.views.simulation.h.play.label == TEXT["play"]["en"]
        and "running" in s.views.simulation.h.status.content
    )
    assert s.views.plots.plot_energy.title == TEXT["plot_energy"]["en"]
    assert len(s.views.plots.plot_energy.data[0]) == n and s.run.t == t_before
    ticks(lab, 3)
    assert s.run.running and s.run.t > t_before


# ------------------------------------------------------------------------------ pure parts


def test_trace_window_gaps_and_drift():
    class V:
        K, P, power = 1.0, 2.0, 0.5
        F_qd = np.zeros(2)
        qdNqd_slides = qdNqd_christoffel = xNx_slides = xNx_christoffel = 0.0

        def __init__(self, E):
            self.E = E

    trace = Trace(2)
    for k in range(700):
        trace.append(k * 0.05, np.zeros(2), np.zeros(2), None, V(3.0 + 1e-3 * k))
    assert trace.t[-1] - trace.t[0] <= 10.0 and trace.t[0] > 0  # the window moved
    np.testing.assert_allclose(trace.column("dEdt"), 0.02)
    assert trace.drift() == pytest.approx((0.0, 0.699, 0.699))
    trace.gap()
    trace.append(35.0, np.zeros(2), np.zeros(2), None, V(10.0))
    assert np.isnan(trace.column("dEdt")[-1]) and trace.drift() == (35.0, 0.0, 0.0)
    assert not trace.append(35.0, np.zeros(2), np.zeros(2), None, V(1.0))  # not later


def test_quaternions_and_the_urdf_poses_agree_with_viser_and_yourdfpy(lab, open_tab):
    import viser.transforms as vtf

    rng = np.random.default_rng(3)
    R = np.array([vtf.SO3.exp(rng.normal(size=3) * 2).as_matrix() for _ in range(50)])
    R = np.concatenate([R, np.diag([1.0, -1, -1])[None], np.diag([-1.0, -1, 1])[None]])
    for Q, Rk in zip(quaternions(R), R, strict=True):
        np.testing.assert_allclose(vtf.SO3(Q).as_matrix(), Rk, atol=1e-12)
    _, s = open_tab("spatial_3r")
    q = np.array([0.4, -0.7, 1.1])
    s.scene.update_pose(s.model, q)
    visuals = s.scene.visuals
    with visuals.lock:
        visuals.urdf.update_cfg(visuals.configuration(s.model, q))
        for handle, joint in zip(
            s.scene.urdf._joint_frames, s.scene.urdf._joint_map_values, strict=True
        ):
            T = visuals.urdf.get_transform(joint.child, joint.parent)
            np.testing.assert_allclose(handle.position, T[:3, 3], atol=1e-12)
            np.testing.assert_allclose(vtf.SO3(handle.wxyz).as_matrix(), T[:3, :3], atol=1e-12)


def test_a_joint_past_its_limits_is_said_and_a_free_joint_wraps(lab, open_tab):
    """The simulation has no joint stops (nor do the course's equations): a limited joint
    that runs past its limit is named in the status (its slider can only show the limit);
    the planar arm's ±π joints turn freely and their sliders show θ wrapped."""
    _, s = open_tab("puma560")
    upper = float(s.model.q_upper[1])
    q = np.array(s.q, dtype=float)
    q[1] = upper + 0.5
    s.views.simulation.h.pause.value = True
    status_of = s.views.simulation.status_text
    for lang, word in (("pt", "além dos limites"), ("en", "beyond the joint limits")):
        state = dataclasses.replace(s.state, q=tuple(q), lang=lang)
        status = status_of(state)
        assert word in status and f"θ2 = {upper + 0.5:.4g} rad" in status, status
    state = dataclasses.replace(s.state, q=tuple(q))
    assert s.views.joints._slider_values(state)[1] == pytest.approx(upper)  # at its limit
    q[1] = upper - 0.1
    assert "θ2 =" not in status_of(dataclasses.replace(s.state, q=tuple(q)))

    _, r = open_tab("planar_2r")
    state = dataclasses.replace(r.state, q=(np.pi + 0.3, -np.pi - 0.2))
    np.testing.assert_allclose(
        r.views.joints._slider_values(state), [-np.pi + 0.3, np.pi - 0.2], atol=1e-12
    )
    status = r.views.simulation.status_text(state)
    assert "θ1 =" not in status and "θ2 =" not in status


# ------------------------------------------------- what the page does not show (issue 15)
# The page's reports are what app/lab/seen.js sends (test_browser.py checks that a real page
# sends them); here they are handed to the tab as they arrive.
TITLES = {"Energia [J]": "plot_energy", "Posições θ(t)": "plot_theta"}


def test_a_report_is_read_as_untrusted_input():
    assert parse("v1\nmatrices\ntitle:Energia [J]\nsplit", TITLES) == {
        "matrices",
        "split",
        "plot_energy",
    }
    assert parse("v1", TITLES) == frozenset()  # the page shows none of them
    # Names it does not know are dropped; a plot title must be one of the tab's.
    assert parse("v1\nscene\ntitle:Other\n<b>matrices</b>\nplot_energy", TITLES) == frozenset()
    # Not a report: everything keeps counting as shown.
    for bad in ("", "v2\nmatrices", "matrices", None, 5, ["v1", "matrices"]):
        assert parse(bad, TITLES) is None
    # A long report is read up to MAX_NAMES lines.
    long = "v1\n" + "\n".join(["x"] * MAX_NAMES) + "\nmatrices"
    assert parse(long, TITLES) == frozenset()


def report(session, *names: str) -> None:
    """What the page says it shows: marked panels by name, plots by their titles."""
    titles = {name: title for title, name in session.views.plots.titles().items()}
    lines = [f"title:{titles[n]}" if n.startswith("plot_") else n for n in names]
    session.seen.take("\n".join(["v1", *lines]))


def last_time(handle) -> float:
    return float(handle.data[0][-1])


def test_hidden_panels_and_plots_wait_and_come_back_current(lab, open_tab):
    _, s = open_tab("planar_3r")
    s.views.joints.sliders[0].value = 1.0
    s.views.simulation.h.controller.value = TEXT["controller_damping"][s.lang]
    s.views.simulation.h.play.value = True
    ticks(lab, 2 * lab.panel_every)
    plots, mats = s.views.plots, s.views.matrices
    lag = lab.plot_every / 30 + 1e-6  # a plot is sent every plot_every ticks, at its phase
    assert s.run.t - lag <= last_time(plots.plot_energy) <= s.run.t + 1e-6  # all shown

    # The Matrices tab is open: the plots are not sent, the matrices follow the arm.
    report(s, "matrices", "split")
    sent, t_hidden, q_hidden = plots.sent, last_time(plots.plot_energy), mats.matrices.q
    ticks(lab, 3 * lab.panel_every)
    assert plots.sent == sent and last_time(plots.plot_energy) == t_hidden < s.run.t - 0.05
    # (the panels follow at panel_every ticks, at the tab's own phase: M at the θ they show)
    assert not np.array_equal(mats.matrices.q, q_hidden)
    M_shown = read_table(mats.html.content, "M")
    np.testing.assert_allclose(M_shown, mass_matrix(s.run.model, mats.matrices.q), rtol=1e-12)

    # The Plots tab opens with the energy plot in view: it is sent at once, with the values
    # at the arm's state now; θ's plot (scrolled out of view) still waits.
    t_theta = last_time(plots.plot_theta)
    report(s, "plot_energy")
    time_s, K, _, _ = plots.plot_energy.data
    assert time_s[-1] == np.float32(s.run.t)
    assert K[-1] == pytest.approx(float(kinetic_energy(s.run.model, s.q, s.qd)), rel=1e-6)
    assert last_time(plots.plot_theta) == t_theta
    # ... and the matrices, out of view now, are not rebuilt while the arm moves on.
    content = mats.html.content
    ticks(lab, 3 * lab.panel_every)
    assert mats.html.content == content
    assert s.run.t - lag <= last_time(plots.plot_energy) <= s.run.t + 1e-6
    assert mats.matrices is not None and np.array_equal(mats.matrices.q, s.run.tick.q)

    # Back on the Matrices tab: M is at once the one of the arm's state now.
    report(s, "matrices")
    np.testing.assert_allclose(
        read_table(mats.html.content, "M"), mass_matrix(s.run.model, s.q), rtol=1e-12
    )
    # A malformed report changes nothing.
    s.seen.take("garbage")
    assert s.seen.names == {"matrices"}


def test_a_rebuilt_panel_counts_everything_shown_until_its_page_reports(lab, open_tab):
    _, s = open_tab()
    report(s, "matrices")
    assert not s.seen.shows("plot_energy")
    s.views.header.language.value = "English"  # the panel is rebuilt in English
    assert s.seen.names is None and s.seen.shows("plot_energy")
    assert s.views.plots.titles()[TEXT["plot_energy"]["en"]] == "plot_energy"
