"""Tests of app.dynamics.rigid_body (SYLLABUS §3: Newton–Euler for one free rigid body).

Independent routes: the invariants of torque-free motion (K = ½ωᵀIω, π = R I ω, and
2K I_k − ‖Iω‖², computed here from the recorded states, not by the integrator); closed forms
(axisymmetric precession in the body and in space, the linearised growth rate about the
intermediate axis, constant torque and force from rest); scipy's DOP853 on Euler's equations with
quaternion kinematics q̇ = ½ q ⊗ (0, ω) (another parametrisation, another integrator); scipy's
Rotation and matrix exponential for the helpers; and convergence orders.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.dynamics.errors import DynamicsError, InertiaError, StateError
from app.dynamics.inertia import box_inertia, cylinder_inertia
from app.dynamics.rigid_body import (
    METHODS,
    BodyState,
    RigidBody,
    angular_momentum_world,
    check_rotation,
    euler_acceleration,
    exp_so3,
    log_so3,
    quat_exp,
    quat_from_rotation,
    quat_multiply,
    rotation_from_quat,
    rotational_kinetic_energy,
    simulate,
    step,
)

EYE = np.eye(3)
I123 = np.diag([1.0, 2.0, 3.0])  # kg·m², principal moments 1 : 2 : 3 (a box's proportions)


# --- independent helpers --------------------------------------------------------------------


def rot(axis, angle):
    """Rotation by ``angle`` about unit ``axis``: the matrix exponential of its skew matrix,
    by its Taylor series (30 terms after scaling by 1/4, then squaring twice; no Rodrigues).
    The angle is first reduced to [−π, π); the result is orthonormal to 2e-15."""
    angle = np.remainder(angle + np.pi, 2.0 * np.pi) - np.pi
    a = np.asarray(axis, float) * angle / 4.0
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    E, term = np.eye(3), np.eye(3)
    for n in range(1, 30):
        term = term @ K / n
        E = E + term
    return (E @ E) @ (E @ E)


def random_rotation(rng):
    q = rng.normal(size=4)
    return rot(q[1:] / np.linalg.norm(q[1:]), rng.uniform(0.0, np.pi))


def orthonormality_error(R):
    return np.abs(np.swapaxes(R, -1, -2) @ R - EYE).max()


def rel_drift(x, axis_norm=False):
    """max_t |x(t) − x(0)| / |x(0)| over a (T, …) or (T, …, 3) record."""
    if axis_norm:
        return (np.linalg.norm(x - x[0], axis=-1).max(0) / np.linalg.norm(x[0], axis=-1)).max()
    return (np.abs(x - x[0]).max(0) / np.abs(x[0])).max()


@pytest.fixture(scope="module")
def free_bodies():
    """Three bodies (one with body axes that are not principal) and generic spins, ‖ω‖ ≈ 1–2."""
    rng = np.random.default_rng(7)
    Rb = random_rotation(rng)
    inertia = np.stack(
        [I123, Rb @ np.diag([0.4, 0.9, 1.1]) @ Rb.T, box_inertia(3.0, 1.0, 0.6, 0.3)]
    )
    body = RigidBody(inertia, [1.0, 2.0, 3.0])
    R0 = np.stack([EYE, random_rotation(rng), random_rotation(rng)])
    w0 = np.array([[0.3, 1.0, 0.2], [1.0, -0.5, 1.2], [-1.5, 0.4, 0.8]])
    return body, R0, w0


# --- torque-free motion: invariants over 60 s -----------------------------------------------

# Achieved on these bodies (t = 60 s, Δt = 1e-3, ‖ω‖ ≈ 1–2 rad/s), asserted with a margin of
# about 5 (SYLLABUS §3 "Check"): relative drift of K and of π = R I ω, max over the run.
#   splitting    K 1.2e-8 (bounded, O(Δt²))   π 6e-14 (exact up to rounding)
#   splitting4   K 8e-14                      π 8e-14
#   rkmk4        K 3e-14                      π 1.2e-13
# and ‖RᵀR − 𝓘‖ ≤ 1.1e-15, |det R − 1| ≤ 9e-16 for all three.
CONSERVATION = {"splitting": (5e-8, 1e-12), "splitting4": (1e-12, 1e-12), "rkmk4": (1e-12, 1e-12)}


@pytest.fixture(scope="module")
def free_runs(free_bodies):
    body, R0, w0 = free_bodies
    return {m: simulate(body, R0, w0, 60.0, 1e-3, method=m, every=50) for m in METHODS}


@pytest.mark.parametrize("method", METHODS)
def test_torque_free_motion_conserves_energy_and_world_angular_momentum(
    free_bodies, free_runs, method
):
    body, _, _ = free_bodies
    tr = free_runs[method]
    # recomputed from the recorded states, not taken from the integrator
    K = rotational_kinetic_energy(body.inertia, tr.w)
    pi = angular_momentum_world(tr.R, body.inertia, tr.w)
    np.testing.assert_allclose(K, tr.rotational_energy, rtol=1e-13)
    np.testing.assert_allclose(pi, tr.angular_momentum_world, rtol=1e-12, atol=1e-14)
    tol_K, tol_pi = CONSERVATION[method]
    assert rel_drift(K) < tol_K, rel_drift(K)
    assert rel_drift(pi, axis_norm=True) < tol_pi, rel_drift(pi, axis_norm=True)
    # ‖I ω‖ too (slide 17's "‖I ω‖ stays constant")
    norm_m = np.linalg.norm(np.einsum("bij,tbj->tbi", body.inertia, tr.w), axis=-1)
    assert rel_drift(norm_m) < tol_pi, rel_drift(norm_m)


@pytest.mark.parametrize("method", METHODS)
def test_orientation_stays_orthonormal(free_runs, method):
    R = free_runs[method].R
    assert orthonormality_error(R) < 1e-14  # measured 1.1e-15: rounding, re-projected every step
    assert np.abs(np.linalg.det(R) - 1.0).max() < 1e-14


def test_splitting_energy_error_is_bounded_not_drifting(free_runs):
    """Symplectic: the energy error of the second half of the run is no larger than that of the
    first half (a drifting method's would be about twice as large)."""
    K = free_runs["splitting"].rotational_energy
    err = np.abs(K - K[0]) / K[0]
    half = len(err) // 2
    assert (err[half:].max(0) <= 1.2 * err[:half].max(0)).all()


def test_kinetic_energy_includes_translation():
    body = RigidBody(I123, 2.0)
    tr = simulate(body, EYE, [0.1, 0.2, 0.3], 1.0, 0.01, v0=[1.0, -2.0, 0.5])
    np.testing.assert_allclose(tr.energy - tr.rotational_energy, 0.5 * 2.0 * 5.25, rtol=1e-14)
    np.testing.assert_allclose(tr.p[-1], [1.0, -2.0, 0.5], rtol=1e-14)


# --- closed forms ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_axisymmetric_precession_matches_the_closed_form(method):
    """I1 = I2: in body axes ω₁ + iω₂ = a e^{iΩt}, Ω = (I3 − I1)/I1 · ω3, ω3 constant; in space
    the symmetry axis R e3 turns about π at the rate ‖π‖/I1 (Goldstein, Classical Mechanics,
    §5.6–5.7). The splitting methods are exact for an axisymmetric body, at any Δt."""
    I = cylinder_inertia(2.0, 0.3, 0.2)  # oblate: I3 > I1
    I1, I3 = I[0, 0], I[2, 2]
    a, w3 = 0.7, 5.0
    R0 = rot([1.0, 0.0, 0.0], 0.4)
    dt = 0.01
    tr = simulate(RigidBody(I, 2.0), R0, [a, 0.0, w3], 10.0, dt, method=method)
    Omega = (I3 - I1) / I1 * w3
    w_closed = np.stack(
        [a * np.cos(Omega * tr.t), a * np.sin(Omega * tr.t), np.full_like(tr.t, w3)], -1
    )
    pi = R0 @ (I @ [a, 0.0, w3])
    rate = np.linalg.norm(pi) / I1
    e3_closed = np.stack([rot(pi / np.linalg.norm(pi), rate * t) @ R0[:, 2] for t in tr.t])
    tol = 1e-12 if method.startswith("splitting") else 1e-7  # rkmk4: O(Δt⁴) at Δt = 0.01
    np.testing.assert_allclose(tr.w, w_closed, atol=tol * w3)
    np.testing.assert_allclose(tr.R[:, :, 2], e3_closed, atol=tol)


def test_tennis_racket_intermediate_axis_grows_at_the_linearised_rate():
    """About the intermediate axis e2 (I1 < I2 < I3) a perturbation along the unstable
    eigenvector grows as e^{σt}, σ = Ω √((I2 − I1)(I3 − I2)/(I1 I3)) (linearised Euler
    equations)."""
    I1, I2, I3 = np.diag(I123)
    Omega, eps = 2.0, 1e-9
    sigma = Omega * np.sqrt((I2 - I1) * (I3 - I2) / (I1 * I3))
    # ω̇1 = (I2 − I3)/I1 Ω ω3 = σ ω1 on the eigenvector: ω3/ω1 = σ I1 / ((I2 − I3) Ω)
    d = np.array([1.0, 0.0, sigma * I1 / ((I2 - I3) * Omega)])
    w0 = Omega * EYE[1] + eps * d / np.linalg.norm(d)
    for method in METHODS:
        tr = simulate(RigidBody(I123), EYE, w0, 8.0, 1e-3, method=method, every=1000)
        growth = np.linalg.norm(tr.w[:, [0, 2]], axis=-1) / eps
        np.testing.assert_allclose(growth, np.exp(sigma * tr.t), rtol=1e-3)
        assert growth[-1] > 1e4


def test_tennis_racket_largest_and_smallest_axes_are_stable_intermediate_is_not():
    """Spins about e1, e2, e3 with the same small perturbation, 30 s. With k the spin axis,
    Σ_l I_l (I_k − I_l) ω_l² = 2K I_k − ‖Iω‖² is a torque-free invariant; for k the smallest or
    largest axis both of its terms have one sign (|·| of it), so the transverse spin is bounded by
    ‖ω⊥‖² ≤ (that invariant) / min |I_l (I_k − I_l)|. About the intermediate axis the terms
    have opposite signs: the perturbation grows to the size of the spin and the body flips."""
    Omega, eps = 2.0, 1e-6
    w0 = Omega * EYE + eps * np.array([[0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]])
    tr = simulate(RigidBody(I123), np.stack([EYE] * 3), w0, 30.0, 1e-3, every=10)
    moments = np.diag(I123)
    for k in range(3):
        others = [l for l in range(3) if l != k]
        w_perp = np.linalg.norm(tr.w[:, k][:, others], axis=-1)
        growth = w_perp.max() / w_perp[0]
        coef = moments[others] * (moments[k] - moments[others])
        if k == 1:
            assert growth > 1e5, growth
            assert tr.w[:, 1, 1].min() < -0.9 * Omega  # it turned over (Dzhanibekov's flip)
        else:
            bound = np.sqrt(np.abs(coef @ w0[k, others] ** 2) / np.abs(coef).min()) / w_perp[0]
            assert growth <= bound * (1 + 1e-6), (k, growth, bound)
            assert growth < 2.0


@pytest.mark.parametrize("method", METHODS)
def test_constant_torque_about_a_principal_axis_from_rest(method):
    """τ = τ0 u about principal axis u (moment λ) from rest: ω = (τ0/λ) t u and
    R = R0 exp(θ û), θ = ½ (τ0/λ) t². Every method is exact here (to rounding), at any Δt."""
    rng = np.random.default_rng(3)
    Rb = random_rotation(rng)
    lam = np.array([0.5, 0.8, 1.2])
    I = Rb @ np.diag(lam) @ Rb.T  # body axes are not principal
    u, tau0 = Rb[:, 1], 0.6
    R0 = random_rotation(rng)
    tr = simulate(RigidBody(I, 1.5), R0, np.zeros(3), 2.0, 0.05, tau0 * u, method=method)
    alpha = tau0 / lam[1]
    np.testing.assert_allclose(tr.w, alpha * tr.t[:, None] * u, atol=1e-13)
    R_closed = np.stack([R0 @ rot(u, 0.5 * alpha * t**2) for t in tr.t])
    np.testing.assert_allclose(tr.R, R_closed, atol=1e-13)


@pytest.mark.parametrize("method", METHODS)
def test_constant_force_gives_uniform_acceleration(method):
    """m v̇ = F, exact for a constant F: p = p0 + v0 t + ½ (F/m) t²."""
    F, m = np.array([0.0, 0.0, -9.81 * 2.0]), 2.0
    p0, v0 = np.array([0.1, 0.2, 0.3]), np.array([1.0, 0.0, 4.0])
    tr = simulate(
        RigidBody(I123, m),
        EYE,
        [0.3, 2.0, 0.1],
        1.0,
        0.01,
        method=method,
        p0=p0,
        v0=v0,
        force_world=F,
    )
    t = tr.t[:, None]
    np.testing.assert_allclose(tr.p, p0 + v0 * t + 0.5 * F / m * t**2, atol=1e-13)
    np.testing.assert_allclose(tr.v, v0 + F / m * t, atol=1e-13)


# --- against another integrator -------------------------------------------------------------


@pytest.mark.parametrize(
    "method, dt, tol",
    [("splitting", 1e-3, 1e-6), ("splitting4", 1e-3, 1e-11), ("rkmk4", 1e-3, 1e-11)],
)
def test_against_quaternion_ode_with_scipy(method, dt, tol):
    """Euler's equations with a constant body torque and q̇ = ½ q ⊗ (0, ω), integrated by scipy's
    DOP853 at rtol 1e-13, on a body whose axes are not principal."""
    solve_ivp = pytest.importorskip("scipy.integrate").solve_ivp
    rng = np.random.default_rng(11)
    Rb = random_rotation(rng)
    I = Rb @ np.diag([0.4, 0.9, 1.1]) @ Rb.T
    w0, R0, tau = np.array([0.5, -1.5, 1.0]), random_rotation(rng), np.array([0.2, -0.1, 0.3])

    def rhs(t, y):
        q, w = y[:4], y[4:]
        q_dot = 0.5 * quat_multiply(q, np.r_[0.0, w])
        return np.r_[q_dot, np.linalg.solve(I, tau - np.cross(w, I @ w))]

    sol = solve_ivp(
        rhs, (0.0, 3.0), np.r_[quat_from_rotation(R0), w0], "DOP853", rtol=1e-13, atol=1e-13
    )
    tr = simulate(RigidBody(I, 1.0), R0, w0, 3.0, dt, tau, method=method)
    np.testing.assert_allclose(tr.R[-1], rotation_from_quat(sol.y[:4, -1]), atol=tol)
    np.testing.assert_allclose(tr.w[-1], sol.y[4:, -1], atol=tol)


@pytest.mark.parametrize("method, order", [("splitting", 2), ("splitting4", 4), ("rkmk4", 4)])
def test_convergence_order(method, order):
    body, w0 = RigidBody(I123), np.array([1.0, 2.0, -0.5])
    ref = simulate(body, EYE, w0, 2.0, 2e-4, method="splitting4")
    errors = []
    for dt in (0.02, 0.01):
        tr = simulate(body, EYE, w0, 2.0, dt, method=method)
        errors.append(np.abs(tr.R[-1] - ref.R[-1]).max() + np.abs(tr.w[-1] - ref.w[-1]).max())
    assert np.log2(errors[0] / errors[1]) == pytest.approx(order, abs=0.1)


@pytest.mark.parametrize(
    "name, torque, orders",
    [
        ("time", lambda t, s: np.array([np.sin(3 * t), 0.2, np.cos(t)]), (2, 4, 4)),
        ("damping", lambda t, s: -0.5 * s.w, (1, 1, 4)),
    ],
)
def test_convergence_order_with_a_torque(name, torque, orders):
    """As documented: a time-varying torque keeps every method's order; a torque that depends
    on ω makes the splitting methods first order, while rkmk4 stays fourth order."""
    body, w0 = RigidBody(I123), np.array([1.0, 2.0, -0.5])
    ref = simulate(body, EYE, w0, 2.0, 2e-4, torque, method="rkmk4")
    for method, order in zip(METHODS, orders, strict=True):
        errors = []
        for dt in (0.02, 0.01):
            tr = simulate(body, EYE, w0, 2.0, dt, torque, method=method)
            errors.append(np.abs(tr.R[-1] - ref.R[-1]).max() + np.abs(tr.w[-1] - ref.w[-1]).max())
        assert np.log2(errors[0] / errors[1]) == pytest.approx(order, abs=0.1), method


# --- torques that depend on the state -------------------------------------------------------


# Achieved (t = 10 s, Δt = 1e-3, ‖ω‖ up to 18 rad/s): K − F·(R r) to 1.7e-5, 6e-10, 1.1e-10 of
# its swing; π·F to 4e-14, 1.2e-13, 1.1e-9. The splitting methods' energy error is bounded.
@pytest.mark.parametrize(
    "method, tol_E, tol_pi",
    [("splitting", 5e-5, 1e-12), ("splitting4", 2e-9, 1e-12), ("rkmk4", 5e-10, 5e-9)],
)
def test_torque_of_a_world_force_at_a_body_point_conserves_its_energy(method, tol_E, tol_pi):
    """A constant world force F at body point r (about C), τ = r × RᵀF, a torque that depends on
    the state (a callable): K − F·(R r) is constant, and so is π·F (the world torque
    (R r) × F is normal to F)."""
    I = box_inertia(2.0, 0.4, 0.3, 0.2)
    r, F = np.array([0.05, 0.02, 0.1]), np.array([0.0, 0.0, -19.62])

    def torque(t, s: BodyState):
        assert s.R.shape == (3, 3) and s.w.shape == (3,)
        return np.cross(r, s.R.T @ F)

    R0, w0 = rot([1.0, 0.0, 0.0], 1.0), [3.0, 0.5, 1.0]
    tr = simulate(RigidBody(I, 2.0), R0, w0, 10.0, 1e-3, torque, method=method)
    E = tr.rotational_energy - np.einsum("i,tij,j->t", F, tr.R, r)
    scale = np.ptp(tr.rotational_energy)
    assert scale > 1.0  # the torque does work
    err = np.abs(E - E[0]) / scale
    assert err.max() < tol_E, err.max()
    if method.startswith("splitting"):  # bounded, not drifting
        half = len(err) // 2
        assert err[half:].max() <= 1.2 * err[:half].max()
    pi_F = tr.angular_momentum_world @ F
    pi_scale = np.linalg.norm(tr.angular_momentum_world[0]) * np.linalg.norm(F)
    assert np.abs(pi_F - pi_F[0]).max() / pi_scale < tol_pi


def test_work_energy_with_a_time_varying_torque():
    """ΔK = ∫ τ·ω dt (slide 3, W₁₂ = K₂ − K₁), the integral by Simpson's rule on the samples."""
    body = RigidBody(box_inertia(1.0, 0.3, 0.2, 0.1))

    def torque(t, s):
        return np.array([np.sin(t), 0.3 * np.cos(2 * t), -0.2]) * 0.01

    tr = simulate(body, EYE, [1.0, -2.0, 0.5], 4.0, 1e-3, torque, method="rkmk4")
    power = np.einsum("ti,ti->t", np.stack([torque(t, None) for t in tr.t]), tr.w)
    h = tr.t[1] - tr.t[0]
    work = h / 3 * (power[0] + power[-1] + 4 * power[1:-1:2].sum() + 2 * power[2:-1:2].sum())
    delta_K = tr.rotational_energy[-1] - tr.rotational_energy[0]
    assert work == pytest.approx(delta_K, rel=1e-9)


# --- one step, batches ----------------------------------------------------------------------


def test_simulate_is_repeated_step():
    body, R, w = RigidBody(I123, 2.0), rot([0.0, 1.0, 0.0], 0.3), np.array([0.4, 1.0, -0.3])
    p, v = np.zeros(3), np.array([0.0, 1.0, 0.0])
    tau, F = np.array([0.1, 0.0, 0.2]), np.array([0.0, 0.0, -1.0])
    for method in METHODS:
        tr = simulate(body, R, w, 0.1, 0.01, tau, method=method, v0=v, force_world=F)
        s = BodyState(R, w, p, v)
        for k in range(10):
            s = step(
                body, s.R, s.w, 0.01, tau, method=method, p=s.p, v=s.v, force_world=F, t=0.01 * k
            )
        for name, got in zip(BodyState._fields, s, strict=True):
            np.testing.assert_allclose(got, getattr(tr, name)[-1], rtol=0, atol=1e-15)


def test_a_batch_equals_one_body_at_a_time(free_bodies):
    body, R0, w0 = free_bodies
    tau = np.array([[0.1, 0.0, 0.0], [0.0, -0.2, 0.1], [0.0, 0.0, 0.0]])
    for method in METHODS:
        batch = simulate(body, R0, w0, 0.5, 0.01, tau, method=method)
        assert batch.R.shape == (51, 3, 3, 3) and batch.energy.shape == (51, 3)
        for b in range(3):
            one = RigidBody(body.inertia[b], body.mass[b])
            single = simulate(one, R0[b], w0[b], 0.5, 0.01, tau[b], method=method)
            assert single.R.shape == (51, 3, 3)
            np.testing.assert_allclose(batch.R[:, b], single.R, atol=1e-14, rtol=0)
            np.testing.assert_allclose(batch.w[:, b], single.w, atol=1e-14, rtol=0)


def test_one_body_many_states_broadcast():
    s = step(RigidBody(I123), EYE, np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]), 0.1)
    assert s.R.shape == (3, 3, 3) and s.w.shape == (3, 3) and s.p.shape == (3, 3)
    # a spin about a principal axis is a steady rotation, exactly (each method)
    for k in range(3):
        np.testing.assert_allclose(s.R[k], rot(EYE[k], 0.1), atol=1e-15)
        np.testing.assert_allclose(s.w[k], EYE[k], atol=1e-15)


def test_every_thins_the_record_and_keeps_the_last_sample():
    tr = simulate(RigidBody(I123), EYE, [0.1, 0.2, 0.3], 1.0, 0.1, every=3)
    np.testing.assert_allclose(tr.t, [0.0, 0.3, 0.6, 0.9, 1.0], atol=1e-15)
    full = simulate(RigidBody(I123), EYE, [0.1, 0.2, 0.3], 1.0, 0.1)
    np.testing.assert_allclose(tr.R, full.R[[0, 3, 6, 9, 10]], atol=1e-15)
    np.testing.assert_allclose(tr.quat, quat_from_rotation(tr.R))


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    dt=st.floats(1e-4, 0.2),
    method=st.sampled_from(METHODS),
)
def test_one_step_on_random_bodies(seed, dt, method):
    """Random physically valid inertias (principal moments drawn inside the triangle
    inequalities, random axes), random states: one step keeps R a rotation, and the splitting
    methods keep π and ‖Iω‖ to rounding whatever Δt."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(0.1, 1.0, size=3)
    lam = np.array([a[1] + a[2], a[0] + a[2], a[0] + a[1]])  # ∫y²+z² … form: triangle-valid
    Rb = random_rotation(rng)
    I = Rb @ np.diag(lam) @ Rb.T
    R, w = random_rotation(rng), rng.normal(size=3) * 3.0
    s = step(RigidBody(I, 1.0), R, w, dt, method=method)
    assert orthonormality_error(s.R) < 1e-14
    if method.startswith("splitting"):
        np.testing.assert_allclose(
            angular_momentum_world(s.R, I, s.w),
            angular_momentum_world(R, I, w),
            atol=1e-13 * (1 + np.abs(I @ w).max()),
        )


# --- rotations and quaternions --------------------------------------------------------------


def test_exp_and_log_against_scipy():
    Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    rng = np.random.default_rng(5)
    axes = rng.normal(size=(9, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.array([0.0, 1e-12, 1e-6, 5e-3, 0.3, 1.0, 2.5, np.pi - 1e-7, np.pi])
    phi = axes * angles[:, None]
    R = exp_so3(phi)
    np.testing.assert_allclose(R, Rotation.from_rotvec(phi).as_matrix(), atol=1e-15)
    np.testing.assert_allclose(R[4], rot(axes[4], angles[4]), atol=1e-15)
    back = log_so3(R)
    np.testing.assert_allclose(back[:-1], phi[:-1], atol=1e-9)  # at π, ±φ are the same rotation
    np.testing.assert_allclose(exp_so3(back), R, atol=1e-15)
    assert exp_so3(np.zeros((2, 4, 3))).shape == (2, 4, 3, 3)


def test_quaternion_helpers_against_scipy():
    Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    rng = np.random.default_rng(6)
    q = rng.normal(size=(20, 4))
    R = rotation_from_quat(q)
    xyzw = np.roll(q, -1, axis=1)  # scipy is scalar last
    np.testing.assert_allclose(R, Rotation.from_quat(xyzw).as_matrix(), atol=1e-15)
    unit = q / np.linalg.norm(q, axis=1, keepdims=True)
    unit *= np.sign(unit[:, :1])
    np.testing.assert_allclose(quat_from_rotation(R), unit, atol=1e-15)
    a, b = q[:10], q[10:]
    np.testing.assert_allclose(rotation_from_quat(quat_multiply(a, b)), R[:10] @ R[10:], atol=1e-15)
    phi = rng.normal(size=(5, 3))
    np.testing.assert_allclose(rotation_from_quat(quat_exp(phi)), exp_so3(phi), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(quat_exp(phi), axis=1), 1.0, atol=1e-15)


def test_euler_acceleration_is_eulers_equations():
    I = box_inertia(1.0, 0.3, 0.2, 0.1)
    w, tau = np.array([1.0, 2.0, 3.0]), np.array([0.01, -0.02, 0.0])
    w_dot = euler_acceleration(I, w, tau)
    np.testing.assert_allclose(I @ w_dot + np.cross(w, I @ w), tau, atol=1e-15)
    # batched; a torque-free ω̇ does not change when the whole tensor is scaled
    batch = euler_acceleration(np.stack([I, 2 * I]), w)
    np.testing.assert_allclose(batch[1], batch[0], rtol=1e-15)


# --- bad input ------------------------------------------------------------------------------


def test_bad_bodies_are_refused():
    with pytest.raises(InertiaError, match="triangle inequality"):
        RigidBody(np.diag([1.0, 1.0, 3.0]))
    with pytest.raises(InertiaError, match="positive definite"):
        RigidBody(np.diag([1.0, 1.0, 0.0]))
    with pytest.raises(InertiaError, match="mass must be positive"):
        RigidBody(I123, 0.0)
    with pytest.raises(InertiaError, match="shape"):
        RigidBody(np.eye(2))
    with pytest.raises(InertiaError, match="does not match"):
        RigidBody(I123, [1.0, 2.0])
    with pytest.raises(InertiaError, match="numbers"):
        RigidBody("diag(1, 2, 3)")
    with pytest.raises(DynamicsError, match="RigidBody"):
        step(I123, EYE, np.ones(3), 0.01)


def test_bad_orientations_are_refused():
    body = RigidBody(I123)
    with pytest.raises(StateError, match="not a rotation"):
        step(body, 1.01 * EYE, np.ones(3), 0.01)
    with pytest.raises(StateError, match="reflection"):
        step(body, np.diag([1.0, 1.0, -1.0]), np.ones(3), 0.01)
    with pytest.raises(StateError, match="shape"):
        step(body, np.eye(4), np.ones(3), 0.01)
    with pytest.raises(StateError, match="NaN"):
        step(body, np.full((3, 3), np.nan), np.ones(3), 0.01)
    with pytest.raises(StateError, match=r"batch index 1"):
        check_rotation(np.stack([EYE, 2 * EYE]))
    assert check_rotation(rot([0, 0, 1], 1.0)).shape == (3, 3)


def test_bad_states_and_steps_are_refused():
    body = RigidBody(I123)
    with pytest.raises(StateError, match="angular velocity"):
        step(body, EYE, [1.0, 2.0], 0.01)
    with pytest.raises(StateError, match="NaN"):
        step(body, EYE, [1.0, np.inf, 0.0], 0.01)
    with pytest.raises(StateError, match="torque"):
        step(body, EYE, np.ones(3), 0.01, [np.nan, 0, 0])
    with pytest.raises(StateError, match="torque"):
        step(body, EYE, np.ones(3), 0.01, lambda t, s: np.ones(4))
    with pytest.raises(StateError, match="batch sizes"):
        step(body, np.stack([EYE] * 2), np.ones((3, 3)), 0.01)
    for dt in (0.0, -1e-3, np.nan, np.inf, "0.01", None):
        with pytest.raises(DynamicsError, match="time step"):
            step(body, EYE, np.ones(3), dt)
    with pytest.raises(DynamicsError, match="method"):
        step(body, EYE, np.ones(3), 0.01, method="euler")
    with pytest.raises(DynamicsError, match="whole number"):
        simulate(body, EYE, np.ones(3), 1.05, 0.1)
    with pytest.raises(DynamicsError, match="shorter"):
        simulate(body, EYE, np.ones(3), 0.01, 0.1)
    with pytest.raises(DynamicsError, match="every"):
        simulate(body, EYE, np.ones(3), 1.0, 0.1, every=0)
    with pytest.raises(StateError, match="quaternion"):
        rotation_from_quat([0.0, 0.0, 0.0, 0.0])


def test_a_diverging_run_is_reported():
    with np.errstate(all="ignore"), pytest.raises(DynamicsError, match="diverged at t = 1 s"):
        simulate(RigidBody(I123), EYE, np.ones(3), 2.0, 1.0, [1e308, 0.0, 0.0])


def test_body_is_immutable():
    body = RigidBody(I123, 2.0)
    with pytest.raises(ValueError):
        body.inertia[0, 0] = 5.0
    np.testing.assert_allclose(body.moments, [1.0, 2.0, 3.0])
