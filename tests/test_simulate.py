"""Integrators and controllers, against the properties of slides 29–34 and of the methods.

Energy is the independent route: with τ = 0 and no friction E = K + P is constant (K and P are
computed link by link, not from the integrator's state equation); with τ = −K_d θ̇ it can only
decrease; in general ΔE = ∫ θ̇ᵀτ dt (the power injected). RK4's error shrinks as Δt⁴.
"""

import numpy as np
import pytest

from app.dynamics import (
    DynamicsError,
    RobotModel,
    StateError,
    control,
    load_robot,
    mass_matrix,
    rnea,
)
from app.dynamics.simulate import diverged, simulate, step


@pytest.fixture(scope="module")
def arm():
    return load_robot("planar_2r")


def energy_scale(model, tr):
    return np.ptp(tr.K) + np.ptp(tr.P) + 1e-12


def test_rk4_conserves_energy_without_torque(arm):
    tr = simulate(arm, [0.3, 0.5], [1.0, -0.5], 2.0, 2e-3)
    drift = np.abs(tr.E - tr.E[0]).max() / energy_scale(arm, tr)
    assert drift < 1e-6, drift


def test_semi_implicit_euler_energy_error_stays_bounded(arm):
    """Symplectic: the energy error oscillates at O(Δt) instead of drifting away."""
    tr = simulate(arm, [0.3, 0.5], [1.0, -0.5], 4.0, 2e-3, method="semi_implicit_euler")
    err = np.abs(tr.E - tr.E[0]) / energy_scale(arm, tr)
    assert err.max() < 0.1
    first, last = err[: len(err) // 2].max(), err[len(err) // 2 :].max()
    assert last < 2.0 * first  # no secular growth


def test_rk4_is_fourth_order(arm):
    q0, qd0, T = [0.3, 0.5], [1.0, -0.5], 0.48  # a whole number of every step below
    reference = simulate(arm, q0, qd0, T, 1e-3).q[-1]
    errors = [np.abs(simulate(arm, q0, qd0, T, dt).q[-1] - reference).max() for dt in (0.04, 0.02)]
    ratio = errors[0] / errors[1]
    assert 12 < ratio < 20, ratio  # 2⁴ = 16


def test_damping_only_removes_energy(arm):
    tr = simulate(arm, [0.3, 0.5], [2.0, -1.0], 2.0, 2e-3, control.damping(0.8))
    assert np.diff(tr.E).max() < 1e-9
    assert tr.E[-1] < tr.E[0] - 0.1 * np.ptp(tr.K)


def test_injected_power_equals_the_energy_change(arm):
    """ΔE = ∫ θ̇ᵀτ dt for a PD + gravity-compensation controller (slide 29)."""
    ctrl = control.pd_gravity(arm, K_p=[20.0, 10.0], K_d=[2.0, 1.0], q_ref=[1.0, -0.5])
    dt = 1e-3
    tr = simulate(arm, [0.0, 0.0], [0.0, 0.0], 1.0, dt, ctrl)
    power = np.einsum(
        "ti,ti->t",
        tr.qd,
        np.array([ctrl(q[None], qd[None], 0)[0] for q, qd in zip(tr.q, tr.qd, strict=True)]),
    )
    work = np.sum(0.5 * (power[1:] + power[:-1])) * dt  # trapezoid
    dE = tr.E[-1] - tr.E[0]
    assert abs(work - dE) < 1e-4 * (abs(dE) + np.ptp(tr.K)), (work, dE)


def test_a_batch_steps_like_single_states(arm):
    rng = np.random.default_rng(0)
    Q, QD = rng.uniform(-1, 1, (5, 2)), rng.standard_normal((5, 2))
    ctrl = control.damping(0.3)
    for method in ("rk4", "semi_implicit_euler"):
        Qn, QDn, _ = step(arm, Q, QD, 0.01, ctrl, method=method)
        for k in range(5):
            qn, qdn, _ = step(arm, Q[k], QD[k], 0.01, ctrl, method=method)
            np.testing.assert_allclose(Qn[k], qn, atol=1e-14)
            np.testing.assert_allclose(QDn[k], qdn, atol=1e-14)


def test_stacked_students_step_together_like_each_alone(arm):
    """The lab's plan: each student's edited copy in one stacked model, stepped in one call."""
    copies = [
        arm,
        arm.replace_body("link2", mass=3.0),
        arm.replace_body("link1", com=[0.3, 0.1, 0]),
    ]
    stacked = RobotModel.stack(copies)
    rng = np.random.default_rng(1)
    Q, QD = rng.uniform(-1, 1, (3, 2)), rng.standard_normal((3, 2))
    for fd in ("aba", "mass_matrix"):
        Qn, QDn, _ = step(stacked, Q, QD, 0.005, fd_method=fd)
        for k, m in enumerate(copies):
            qn, qdn, _ = step(m, Q[k], QD[k], 0.005, fd_method=fd)
            np.testing.assert_allclose(Qn[k], qn, atol=1e-13)
            np.testing.assert_allclose(QDn[k], qdn, atol=1e-13)


def test_computed_torque_tracks_with_the_right_model_and_drifts_with_a_wrong_one(arm):
    """Slide 61: with the exact model the error obeys ë + K_d ė + K_p e = 0 (and starts at 0);
    with the last link's mass 30 % off it does not."""

    def trajectory(t):
        return (
            np.array([0.5 * np.sin(2 * t), 0.3 * np.cos(3 * t)]),
            np.array([1.0 * np.cos(2 * t), -0.9 * np.sin(3 * t)]),
            np.array([-2.0 * np.sin(2 * t), -2.7 * np.cos(3 * t)]),
        )

    q0, qd0, _ = trajectory(0.0)
    wrong = arm.replace_body("link2", mass=1.3 * arm.mass[1])
    errors = {}
    for label, model in (("right", arm), ("wrong", wrong)):
        ctrl = control.computed_torque(model, K_p=25.0, K_d=10.0, trajectory=trajectory)
        tr = simulate(arm, q0, qd0, 1.5, 2e-3, ctrl)
        desired = np.array([trajectory(t)[0] for t in tr.t])
        errors[label] = np.abs(tr.q - desired).max()
    assert errors["right"] < 1e-6, errors
    assert errors["wrong"] > 1e-3, errors


def test_computed_torque_is_the_inverse_dynamics(arm):
    """At e = ė = 0 the controller returns RNEA(θ, θ̇, θ̈_d) = M θ̈_d + C θ̇ + G."""
    q, qd, qdd = np.array([0.2, -0.4]), np.array([0.5, 1.0]), np.array([1.0, -2.0])
    ctrl = control.computed_torque(arm, 5.0, 1.0, lambda t: (q, qd, qdd))
    np.testing.assert_allclose(ctrl(q[None], qd[None], 0.0)[0], rnea(arm, q, qd, qdd), atol=1e-12)
    M = mass_matrix(arm, q)
    np.testing.assert_allclose(
        ctrl(q[None], qd[None], 0.0)[0] - rnea(arm, q, qd, np.zeros(2)), M @ qdd, atol=1e-12
    )


def test_divergence_is_detected():
    assert diverged([0.0, np.nan], [0.0, 0.0])
    assert diverged([0.0, 0.0], [1e5, 0.0])
    assert not diverged([0.1, 0.2], [1.0, -1.0])
    batch = diverged(np.array([[0.0, 0.0], [np.inf, 0.0]]), np.zeros((2, 2)))
    assert batch.tolist() == [False, True]


def test_a_runaway_simulation_stops_with_a_message(arm):
    with pytest.raises(DynamicsError, match=r"diverged at t = "):
        simulate(arm, [0.0, 0.0], [0.0, 0.0], 1.0, 0.05, control.constant([1e6, -1e6]))


def test_bad_options_are_refused(arm):
    with pytest.raises(DynamicsError, match="integrator must be one of"):
        step(arm, [0, 0], [0, 0], 0.01, method="euler")
    with pytest.raises(DynamicsError, match="forward dynamics must be one of"):
        step(arm, [0, 0], [0, 0], 0.01, fd_method="inv")
    with pytest.raises(DynamicsError, match="time step must be a positive number"):
        step(arm, [0, 0], [0, 0], -0.01)
    with pytest.raises(StateError, match=r"qd: .* contains NaN"):
        step(arm, [0, 0], [np.nan, 0], 0.01)


def test_a_duration_that_is_not_whole_steps_is_refused(arm):
    with pytest.raises(DynamicsError, match=r"not a whole number of steps"):
        simulate(arm, [0, 0], [0, 0], 0.5, 0.04)


def test_one_control_law_drives_arms_with_different_controllers(arm):
    """ControlLaw with per-arm parameters equals each arm's own controller."""
    from app.dynamics.control import ControlLaw

    n = 2
    law = ControlLaw.zeros(4, n)
    Kp, Kd, ref = np.array([20.0, 10.0]), np.array([2.0, 1.0]), np.array([0.5, -0.3])
    amp, om, ph = np.array([0.2, 0.1]), np.array([2.0, 3.0]), np.array([0.0, 0.5])
    law = ControlLaw(
        tau_ff=np.array([[0, 0], [0, 0], [0, 0], [0.5, -0.2]], dtype=float),
        K_p=np.array([[0, 0], Kp, Kp, [0, 0]], dtype=float),
        K_d=np.array([[0.7, 0.7], Kd, Kd, [0, 0]], dtype=float),
        offset=np.array([[0, 0], ref, ref, [0, 0]], dtype=float),
        amplitude=np.array([[0, 0], [0, 0], amp, [0, 0]], dtype=float),
        omega=np.array([[0, 0], [0, 0], om, [0, 0]], dtype=float),
        phase=np.array([[0, 0], [0, 0], ph, [0, 0]], dtype=float),
        gravity_comp=np.array([0.0, 1.0, 0.0, 0.0]),
        computed_torque=np.array([0.0, 0.0, 1.0, 0.0]),
        model=arm,
    )

    def traj(t):
        a = om * t + ph
        return ref + amp * np.sin(a), amp * om * np.cos(a), -amp * om**2 * np.sin(a)

    singles = [
        control.damping(0.7),
        control.pd_gravity(arm, Kp, Kd, ref),
        control.computed_torque(arm, Kp, Kd, traj),
        control.constant([0.5, -0.2]),
    ]
    rng = np.random.default_rng(3)
    Q, QD = rng.uniform(-1, 1, (4, n)), rng.standard_normal((4, n))
    for t in (0.0, 0.37):
        together = law(Q, QD, t)
        for k, ctrl in enumerate(singles):
            np.testing.assert_allclose(
                together[k], ctrl(Q[k : k + 1], QD[k : k + 1], t)[0], atol=1e-12
            )


@pytest.mark.parametrize("method", ["rk4", "semi_implicit_euler"])
def test_the_compiled_loop_gives_the_numpy_steps_trajectory(method):
    """simulate() with a ControlLaw (or none) and the ABA runs the compiled loop; wrapped in a
    plain function the same law takes the numpy route (step: four ABAs and the law in numpy)."""
    from app.dynamics.control import ControlLaw

    puma = load_robot("puma560")
    n, rng = puma.n, np.random.default_rng(5)
    row = np.ones((1, n))
    laws = [
        None,
        ControlLaw(0.1 * row, 0 * row, 0.7 * row, 0 * row, 0 * row, 0 * row, 0 * row,
                   np.zeros(1), np.zeros(1)),
        ControlLaw(0 * row, 40 * row, 6 * row, 0.2 * row, 0.1 * row, 2 * row, 0.3 * row,
                   np.ones(1), np.zeros(1), model=puma),
        ControlLaw(0 * row, 40 * row, 6 * row, 0.2 * row, 0.1 * row, 2 * row, 0.3 * row,
                   np.zeros(1), np.ones(1), model=puma.replace(mass=puma.mass * 1.2)),
    ]  # fmt: skip
    q0, qd0 = rng.uniform(-1, 1, n), rng.standard_normal(n)
    for law in laws:
        fast = simulate(puma, q0, qd0, 0.5, 0.005, law, method=method)
        plain = (lambda q, qd, t: np.zeros_like(q)) if law is None else law.__call__
        slow = simulate(puma, q0, qd0, 0.5, 0.005, plain, method=method)
        assert fast.q.shape == slow.q.shape == (101, n)
        for a, b in ((fast.q, slow.q), (fast.qd, slow.qd), (fast.tau, slow.tau), (fast.E, slow.E)):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-10)
    # B arms at once: the same as each alone
    Q0, QD0 = rng.uniform(-1, 1, (3, n)), rng.standard_normal((3, n))
    together = simulate(puma, Q0, QD0, 0.2, 0.005, laws[1], method=method)
    assert together.q.shape == (41, 3, n)
    for k in range(3):
        alone = simulate(puma, Q0[k], QD0[k], 0.2, 0.005, laws[1].__call__, method=method)
        np.testing.assert_allclose(together.q[:, k], alone.q, rtol=0, atol=1e-10)
        np.testing.assert_allclose(together.tau[:, k], alone.tau, rtol=0, atol=1e-10)


def test_the_compiled_loop_stops_a_runaway_arm_at_the_same_time_as_the_numpy_steps(arm):
    from app.dynamics.control import ControlLaw

    law = ControlLaw(np.array([[1e6, -1e6]]), *(np.zeros((1, 2)) for _ in range(6)),
                     np.zeros(1), np.zeros(1))  # fmt: skip
    said = []
    for ctrl in (law, law.__call__):
        with pytest.raises(DynamicsError, match=r"diverged at t = ") as e:
            simulate(arm, [0.0, 0.0], [0.0, 0.0], 1.0, 0.005, ctrl)
        said.append(str(e.value))
    assert said[0] == said[1]
