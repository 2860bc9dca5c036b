"""Operational-space dynamics (slides 66–68), checked against independent routes.

Tolerances: identities that only involve linear algebra on exact engine quantities are held to
1e-9 (relative to the size of the terms); finite differences (central, h = 1e-6) to 1e-6.
"""

from __future__ import annotations

import numpy as np
import pytest

from app.dynamics import DynamicsError, load_robot
from app.dynamics.aba import aba
from app.dynamics.kinematics import ee_jacobian, frame_pose
from app.dynamics.lagrange import mass_matrix
from app.dynamics.operational import (
    NEAR_SINGULAR_COND,
    SingularTaskError,
    make_task,
    operational_space,
    task_jacobian,
)

TASKS = {"planar_3r": "planar", "puma560": "full"}
TOL = 1e-9


@pytest.fixture(scope="module", params=sorted(TASKS))
def robot(request):
    return load_robot(request.param), TASKS[request.param]


def _states(model, task, k=4, seed=0):
    """k random (θ, θ̇) with κ(J) < NEAR_SINGULAR_COND (well away from singularities)."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < k:
        q = rng.uniform(-np.pi, np.pi, model.n)
        J = task_jacobian(model, q, task)
        if np.linalg.cond(J) < NEAR_SINGULAR_COND:
            out.append((q, rng.normal(size=model.n)))
    return out


def _close(a, b, tol=TOL):
    scale = max(1.0, np.abs(a).max(), np.abs(b).max())
    np.testing.assert_allclose(a, b, rtol=0, atol=tol * scale)


def test_M_bar_is_inverse_of_J_Minv_JT(robot):
    model, task = robot
    for q, qd in _states(model, task):
        op = operational_space(model, q, qd, task)
        M = mass_matrix(model, q)
        ref = np.linalg.inv(op.J @ np.linalg.solve(M, op.J.T))
        _close(op.M_bar, ref)
        np.testing.assert_array_equal(op.M_bar, op.M_bar.T)
        assert np.linalg.eigvalsh(op.M_bar).min() > 0


def test_operational_equation_reproduces_joint_dynamics(robot):
    """θ̈ from ABA, ẍ = J θ̈ + J̇θ̇ ⇒ M̄ ẍ + C̄ẋ + F̄ẋ + Ḡ = J⁻ᵀ τ (and without F̄ when F = 0)."""
    model, task = robot
    frictionless = model.replace(friction=np.zeros(model.n))
    rng = np.random.default_rng(1)
    for mdl in (model, frictionless):
        for q, qd in _states(mdl, task, seed=2):
            tau = rng.normal(scale=5.0, size=mdl.n)
            op = operational_space(mdl, q, qd, task)
            xdd = op.J @ aba(mdl, q, qd, tau) + op.Jdot_qd
            lhs = op.M_bar @ xdd + op.C_bar_xd + op.F_bar_xd + op.G_bar
            _close(lhs, op.force(tau))
            _close(op.acceleration(op.force(tau)), xdd)
    op = operational_space(frictionless, q, qd, task)
    assert not op.F_bar_xd.any()


def test_Jdot_qd_matches_finite_difference_along_motion(robot):
    """J̇θ̇ = d/dt (J(θ(t)) θ̇) with θ(t) = θ + t θ̇, central difference."""
    model, task = robot
    h = 1e-6
    for q, qd in _states(model, task, seed=3):
        op = operational_space(model, q, qd, task)
        fd = (task_jacobian(model, q + h * qd, task) - task_jacobian(model, q - h * qd, task)) @ qd
        _close(op.Jdot_qd, fd / (2 * h), tol=1e-6)
        _close(op.xd, op.J @ qd)


def test_task_jacobian_linear_rows_match_position_derivative(robot):
    model, task = robot
    t = make_task(model, task)
    E = t.P[list(t.linear_rows), :3]
    h = 1e-6
    for q, _ in _states(model, task, k=2, seed=4):
        J = task_jacobian(model, q, task)
        fd = np.column_stack(
            [
                E @ (frame_pose(model, q + h * e)[:3, 3] - frame_pose(model, q - h * e)[:3, 3])
                for e in np.eye(model.n)
            ]
        )
        _close(J[list(t.linear_rows)], fd / (2 * h), tol=1e-6)


def test_push_at_rest_without_gravity(robot):
    """τ = Jᵀ f, θ̇ = 0, g = 0: ẍ = M̄⁻¹ f; a pure force along an ellipsoid axis u_i gives a
    linear acceleration u_i / m_i."""
    model, task = robot
    model = model.replace(gravity=np.zeros(3))
    rng = np.random.default_rng(5)
    zero = np.zeros(model.n)
    for q, _ in _states(model, task, seed=6):
        op = operational_space(model, q, zero, task)
        assert not op.G_bar.any() and not op.C_bar_xd.any()
        f = rng.normal(size=model.n)
        xdd = op.J @ aba(model, q, zero, op.torque(f))
        _close(xdd, np.linalg.solve(op.M_bar, f))
        ell, rows = op.ellipsoid, list(op.task.linear_rows)
        for i in range(len(rows)):
            f = np.zeros(model.n)
            f[rows] = ell.axes[:, i]
            xdd = op.J @ aba(model, q, zero, op.torque(f))
            _close(xdd[rows], ell.axes[:, i] / ell.effective_mass[i])
        _close(ell.semi_axes**2, ell.effective_mass)


def test_planar_task_is_x_z_and_angle_for_planar_3r():
    model = load_robot("planar_3r")  # joint axes along −y
    t = make_task(model, "planar")
    np.testing.assert_allclose(t.P, np.eye(6)[[0, 2, 4]] * [[1], [1], [-1]], atol=1e-12)
    q = np.array([0.3, 0.5, -0.4])
    np.testing.assert_allclose(task_jacobian(model, q, "planar")[2], [1.0, 1.0, 1.0], atol=1e-12)
    rows = operational_space(model, q, np.ones(3), [0, 2, 4])
    planar = operational_space(model, q, np.ones(3), "planar")
    D = np.diag([1.0, 1.0, -1.0])
    _close(rows.M_bar, D @ planar.M_bar @ D)


def test_singularity_flag_as_planar_3r_stretches_out():
    model = load_robot("planar_3r")
    angles = [1.0, 0.3, 0.1, 0.03, 0.01, 1e-3]
    ops = [operational_space(model, [0.2, a, a], [0.1, 0.2, 0.3], "planar") for a in angles]
    conds = [op.cond for op in ops]
    masses = [op.ellipsoid.effective_mass.max() for op in ops]
    assert np.all(np.diff(conds) > 0) and np.all(np.diff(masses) > 0)
    assert not ops[0].near_singular and ops[-1].near_singular
    assert [op.near_singular for op in ops] == [c > NEAR_SINGULAR_COND for c in conds]
    J = ee_jacobian(model, np.array([0.2, 1e-3, 1e-3]))[[0, 2, 4]]
    assert conds[-1] == pytest.approx(np.linalg.cond(J), rel=1e-9)
    with pytest.raises(SingularTaskError, match="condition number"):
        operational_space(model, [0.2, 0.0, 0.0], np.zeros(3), "planar")


def test_bad_tasks_raise():
    planar, puma = load_robot("planar_3r"), load_robot("puma560")
    with pytest.raises(DynamicsError, match="square"):
        operational_space(planar, np.zeros(3), np.zeros(3), "full")
    with pytest.raises(DynamicsError, match="not planar"):
        make_task(puma, "planar")
    with pytest.raises(DynamicsError, match="rows"):
        make_task(planar, [0, 0, 7])
    with pytest.raises(DynamicsError, match="unknown task"):
        make_task(planar, "spherical")
