"""Closed kinematic chains (SYLLABUS §16, slides 69–73) on planar_3r_rail.

Sign convention under test: M θ̈ + Cθ̇ + Fθ̇ + G = τ + Aᵀλ, λ = the wrench the carriage exerts on
the arm's tip (the slides' f_T = −λ).
"""

from __future__ import annotations

import numpy as np
import pytest

from app.dynamics import load_robot
from app.dynamics.aba import forward_dynamics
from app.dynamics.closed_chain import (
    ClosedChainSpec,
    closed_chain_spec,
    closed_chain_steps,
    closed_chain_steps_batch,
    constrained_forward_dynamics,
    constraint,
    project_state,
    simulate_closed_chain,
    slides_rail_system,
)
from app.dynamics.errors import DynamicsError
from app.dynamics.lagrange import mass_matrix
from app.dynamics.library import pose_vector, robot_info

L = (0.5, 0.4, 0.3)
MASS = (1.5, 1.2, 0.8)
G0 = 9.81
FRICTION = np.array([0.05, 0.05, 0.05, 0.5])


@pytest.fixture(scope="module")
def info():
    return robot_info("planar_3r_rail")


@pytest.fixture(scope="module")
def model():
    # Viscous friction added so that the energy balance has a dissipation term to close.
    return load_robot("planar_3r_rail").replace(friction=FRICTION)


@pytest.fixture(scope="module")
def spec(info):
    return closed_chain_spec(info)


@pytest.fixture(scope="module")
def home(model, info, spec):
    return project_state(model, spec, pose_vector(model, info.home))[0]


def controller(q, qd, t):
    """A constant torque on joint 1 and a PD on the carriage towards a moving reference."""
    x_ref = 0.85 + 0.12 * np.sin(0.8 * t)
    return np.array([1.0, 0.0, 0.0, 150.0 * (x_ref - q[3]) - 20.0 * qd[3]])


@pytest.fixture(scope="module")
def traj(model, spec, home):
    return simulate_closed_chain(model, spec, home, np.zeros(4), 10.0, 0.005, controller)


def phi_fd(model, spec, q):
    return constraint(model, spec, q)[0]


def test_spec_from_robot_yaml(info, spec):
    assert spec == ClosedChainSpec("tip", "carriage", ("x", "y", "theta"), "x", "rail")
    assert closed_chain_spec(info.closed_chain) == spec
    with pytest.raises(DynamicsError):
        closed_chain_spec({"kind": "rail", "constrained": ["z"]})
    with pytest.raises(DynamicsError):
        closed_chain_spec(robot_info("planar_2r"))


def test_phi_is_the_slides_rail_constraint(model, spec):
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = rng.uniform(-2, 2, 4)
        s1, s12, s123 = np.sin(q[0]), np.sin(q[0] + q[1]), np.sin(q[:3].sum())
        c1, c12, c123 = np.cos(q[0]), np.cos(q[0] + q[1]), np.cos(q[:3].sum())
        x_T = L[0] * c1 + L[1] * c12 + L[2] * c123
        y_T = L[0] * s1 + L[1] * s12 + L[2] * s123
        theta = np.angle(np.exp(1j * q[:3].sum()))
        phi, A, _ = constraint(model, spec, q)
        np.testing.assert_allclose(phi, [x_T - q[3], y_T, theta], atol=1e-12)
        np.testing.assert_allclose(A[2], [1, 1, 1, 0], atol=1e-12)
        np.testing.assert_allclose(A[:, 3], [-1, 0, 0], atol=1e-12)


def test_jacobian_and_adot_by_finite_differences(model, spec):
    rng = np.random.default_rng(2)
    for _ in range(4):
        q, qd = rng.uniform(-1, 1, 4), rng.uniform(-2, 2, 4)
        _, A, Adot_qd = constraint(model, spec, q, qd)
        h = 1e-6
        A_fd = np.column_stack(
            [
                (phi_fd(model, spec, q + h * e) - phi_fd(model, spec, q - h * e)) / (2 * h)
                for e in np.eye(4)
            ]
        )
        np.testing.assert_allclose(A, A_fd, atol=1e-8)
        # Along θ(s) = θ + s θ̇ (θ̈ = 0): d²φ/ds² = Ȧθ̇.
        e = 1e-4
        d2 = (
            phi_fd(model, spec, q + e * qd)
            - 2 * phi_fd(model, spec, q)
            + phi_fd(model, spec, q - e * qd)
        ) / e**2
        np.testing.assert_allclose(Adot_qd, d2, atol=1e-6)


def test_project_state_from_a_guess(model, spec):
    q, qd = project_state(model, spec, [0.7, -1.3, 0.5, 0.9], [0.3, -0.2, 0.1, 0.5])
    phi, A, _ = constraint(model, spec, q)
    assert np.abs(phi).max() <= 1e-12
    assert np.abs(A @ qd).max() <= 1e-12
    with pytest.raises(DynamicsError):
        project_state(model, spec, [0.3, 0.3, 0.3, 3.0], max_iter=1)  # not converged


def independent_lambda(model, spec, q, qd, tau):
    """λ = (A M⁻¹ Aᵀ)⁻¹ (−Ȧθ̇ − A θ̈_free), θ̈_free = M⁻¹(τ − h) by ABA, A and Ȧθ̇ by
    finite differences of φ (from A θ̈ + Ȧθ̇ = 0 and M θ̈ = τ − h + Aᵀλ)."""
    h = 1e-6
    A = np.column_stack(
        [
            (phi_fd(model, spec, q + h * e) - phi_fd(model, spec, q - h * e)) / (2 * h)
            for e in np.eye(4)
        ]
    )
    e = 1e-4
    Adot_qd = (
        phi_fd(model, spec, q + e * qd)
        - 2 * phi_fd(model, spec, q)
        + phi_fd(model, spec, q - e * qd)
    ) / e**2
    qdd_free = forward_dynamics(model, q, qd, tau)
    MiAt = np.linalg.solve(mass_matrix(model, q), A.T)
    return np.linalg.solve(A @ MiAt, -Adot_qd - A @ qdd_free)


def test_lambda_matches_an_independent_computation(model, spec, traj):
    for k in (0, 400, 1100, 1999):
        q, qd, tau = traj.q[k], traj.qd[k], traj.tau[k]
        qdd, lam = constrained_forward_dynamics(model, spec, q, qd, tau)
        lam_ref = independent_lambda(model, spec, q, qd, tau)
        np.testing.assert_allclose(lam, lam_ref, rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(traj.lam[k], lam, rtol=1e-6, atol=1e-6)
        # The block system's θ̈ is the free one plus M⁻¹Aᵀλ, and it keeps A θ̈ + Ȧθ̇ = 0.
        _, A, Adot_qd = constraint(model, spec, q, qd)
        M = mass_matrix(model, q)
        np.testing.assert_allclose(
            qdd, forward_dynamics(model, q, qd, tau) + np.linalg.solve(M, A.T @ lam), atol=1e-9
        )
        np.testing.assert_allclose(A @ qdd, -Adot_qd, atol=1e-9)


def cross2(r, f):
    return r[0] * f[1] - r[1] * f[0]


def test_static_equilibrium_free_body(model, spec, home):
    """At rest, joints 2 and 3 passive, carriage pushed by τ_c: free-body diagrams by hand."""
    q = home
    a1, a12 = q[0], q[0] + q[1]
    u = [np.array([np.cos(a1), np.sin(a1)]), np.array([np.cos(a12), np.sin(a12)]), np.array([1, 0])]
    p = [np.zeros(2)]
    for i in range(3):
        p.append(p[-1] + L[i] * u[i])
    c = [p[i] + 0.5 * L[i] * u[i] for i in range(3)]
    W = [np.array([0.0, -MASS[i] * G0]) for i in range(3)]
    tau_c = 3.0
    lam_x = tau_c  # carriage along the rail: m_c ẍ = τ_c − λ_x = 0
    # Σ moments about joint j of links j..3 = 0 (passive joint), unknowns λ_y, λ_θ:
    #   Σ_i cross(c_i − p_j, W_i) + cross(p_T − p_j, (λ_x, λ_y)) + λ_θ = 0.
    rows, rhs = [], []
    for j in (1, 2):
        r = p[3] - p[j]
        rows.append([r[0], 1.0])
        rhs.append(-sum(cross2(c[i] - p[j], W[i]) for i in range(j, 3)) + r[1] * lam_x)
    lam_y, lam_th = np.linalg.solve(rows, rhs)
    lam_f = np.array([lam_x, lam_y])
    tau1 = -sum(cross2(c[i], W[i]) for i in range(3)) - cross2(p[3], lam_f) - lam_th
    qdd, lam = constrained_forward_dynamics(
        model, spec, q, np.zeros(4), np.array([tau1, 0.0, 0.0, tau_c])
    )
    np.testing.assert_allclose(qdd, 0.0, atol=1e-10)
    np.testing.assert_allclose(lam, [lam_x, lam_y, lam_th], atol=1e-10)
    # The tip's vertical force and the base's reaction carry the arm's weight together;
    # the carriage's weight goes to the rail and never enters λ.
    assert 0 < lam_y < sum(MASS) * G0


def test_constraints_hold_along_10_s(traj):
    assert traj.t[-1] == pytest.approx(10.0)
    assert np.abs(traj.phi).max() <= 1e-6
    assert np.abs(traj.phid).max() <= 1e-6
    assert np.ptp(traj.q[:, 3]) > 0.2  # the carriage really moved


def test_energy_balance(model, traj):
    # The constraint force does no work: θ̇ᵀAᵀλ = (Aθ̇)ᵀλ ≈ 0 sample by sample and integrated.
    assert np.abs(np.einsum("ti,ti->t", traj.phid, traj.lam)).max() <= 1e-9
    assert np.abs(traj.work_constraint).max() <= 1e-6
    balance = traj.energy - traj.energy[0] - (traj.work_tau - traj.work_friction)
    assert np.abs(balance).max() <= 1e-6
    assert traj.work_friction[-1] > 1e-2  # friction dissipated something measurable
    # The same balance from the recorded samples by the trapezoidal rule (looser: O(dt²)).
    p_in = np.einsum("ti,ti->t", traj.qd, traj.tau)
    p_f = np.einsum("ti,i,ti->t", traj.qd, FRICTION, traj.qd)
    dt = np.diff(traj.t)
    w = np.concatenate(([0.0], np.cumsum(0.5 * dt * ((p_in - p_f)[1:] + (p_in - p_f)[:-1]))))
    assert np.abs(traj.energy - traj.energy[0] - w).max() <= 1e-3


def test_baumgarte_corrects_a_drift_without_projection(model, spec, home):
    q0 = home + np.array([0.0, 1e-3, 0.0, 0.0])  # φ ≈ 1e-3 off the manifold
    corrected = simulate_closed_chain(
        model, spec, q0, np.zeros(4), 1.5, 0.005, baumgarte=(10.0, 10.0), project=False
    )
    assert np.abs(corrected.phi[0]).max() > 1e-4
    assert np.abs(corrected.phi[-40:]).max() <= 1e-6
    assert np.abs(corrected.phid[-40:]).max() <= 1e-6
    plain = simulate_closed_chain(
        model, spec, q0, np.zeros(4), 0.25, 0.005, baumgarte=(0.0, 0.0), project=False
    )
    assert np.abs(plain.phi[-1]).max() > 1e-4  # uncorrected, the error stays


def test_baumgarte_alone_keeps_the_drift_small(model, spec, home):
    traj = simulate_closed_chain(
        model, spec, home, np.zeros(4), 1.0, 0.005, controller, project=False
    )
    assert np.abs(traj.phi).max() <= 1e-6
    assert np.abs(traj.phid).max() <= 1e-6


def test_bad_input(model, spec, home):
    with pytest.raises(DynamicsError):
        constrained_forward_dynamics(model, spec, home, np.zeros(3), np.zeros(4))
    with pytest.raises(DynamicsError):
        constrained_forward_dynamics(model, spec, home, np.zeros(4), np.zeros(4), baumgarte=(-1, 0))
    with pytest.raises(DynamicsError):
        simulate_closed_chain(model, spec, home, np.zeros(4), 0.0101, 0.005)


@pytest.mark.parametrize("gravity", [(0.0, 0.0, -9.81), (0.0, -9.81, 0.0)])
def test_the_slides_systems_give_the_trees_motion_and_f_T(model, spec, home, gravity):
    """Slides 72–73, written with the arm's own M, J (load separate, or carried by the arm):
    α_c and the arm's θ̈ equal the tree's [[M, Aᵀ], [A, 0]]; separate: f_T = −λ; in the arm:
    Aᵀ f_T = 0 (f_Tx = 0). The rail robot's plane is vertical (x–z, gravity in it); also with
    gravity normal to the plane (along −y)."""
    m = model.replace(gravity=np.array(gravity))
    rng = np.random.default_rng(7)
    for _ in range(5):
        q, qd = project_state(m, spec, home + rng.normal(0, 0.05, 4), rng.normal(0, 0.5, 4))
        tau = rng.normal(0, 2.0, 4)
        qdd, lam = constrained_forward_dynamics(m, spec, q, qd, tau)
        sep = slides_rail_system(m, spec, q, qd, tau, load="separate")
        arm = slides_rail_system(m, spec, q, qd, tau, load="arm")
        for sol in (sep, arm):
            assert abs(sol.alpha_c - qdd[3]) < 1e-10
            np.testing.assert_allclose(sol.qdd_arm, qdd[:3], atol=1e-9)
        np.testing.assert_allclose(sep.f_T, -lam, atol=1e-9)
        assert abs(arm.f_T[0]) < 1e-12
        # The carriage's row by hand: m_c ẍ_c = τ_c − b_c v_c + f_Tx (slide 73, B_c = b_c).
        m_c = float(m.mass[3])
        assert abs(m_c * qdd[3] - (tau[3] - FRICTION[3] * qd[3] + sep.f_T[0])) < 1e-9


def test_the_labs_stepper_is_the_simulation(model, spec, home):
    """closed_chain_steps (what the classroom calls) ends where simulate_closed_chain does."""
    qd0 = np.array([0.4, -0.2, 0.1, 0.0])
    q0, qd0 = project_state(model, spec, home, qd0)
    run = simulate_closed_chain(model, spec, q0, qd0, 0.5, 0.005, controller)
    q, qd = closed_chain_steps(model, spec, q0, qd0, 0.005, 100, controller)
    np.testing.assert_allclose(q, run.q[-1], atol=1e-13)
    np.testing.assert_allclose(qd, run.qd[-1], atol=1e-12)


def test_projecting_once_per_tick_stays_on_the_constraint_and_near_every_step(model, spec, home):
    """The lab's mode (Baumgarte within a tick, a projection at its end): φ = 0 at the tick
    ends and the motion within the integrator's error of projecting after every step."""
    q0, qd0 = project_state(model, spec, home, np.array([0.8, -0.4, 0.2, 0.0]))
    Q, QD = q0[None], qd0[None]
    for _ in range(30):  # 30 ticks of 7 steps
        Q, QD, bad = closed_chain_steps_batch(model, spec, Q, QD, 0.005, 7, project_every=7)
        assert not bad.any()
        phi, A, _ = constraint(model, spec, Q[0])
        assert np.abs(phi).max() < 1e-12 and np.abs(A @ QD[0]).max() < 1e-12
    q, _ = closed_chain_steps(model, spec, q0, qd0, 0.005, 210)
    np.testing.assert_allclose(Q[0], q, atol=1e-6)


def test_without_correction_the_constraint_drifts_and_baumgarte_pulls_it_back(model, spec, home):
    q0, qd0 = project_state(model, spec, home, np.array([1.0, -0.5, 0.2, 0.0]))
    args = (model, spec, q0, qd0, 2.0, 0.01, controller)
    free = simulate_closed_chain(*args, baumgarte=(0.0, 0.0), project=False)
    held = simulate_closed_chain(*args, baumgarte=(10.0, 10.0), project=False)
    drift_free = np.abs(free.phi).max()
    drift_held = np.abs(held.phi).max()
    assert drift_free > 1e-9
    assert drift_held < drift_free / 10
