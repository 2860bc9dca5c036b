"""The stacked operators of slides 57–60 reproduce M, Cθ̇, G, Jᵀ and the RNEA sweeps."""

from __future__ import annotations

import numpy as np
import pytest

from app.dynamics import (
    DynamicsError,
    coriolis_matrix,
    ee_jacobian,
    gravity_vector,
    load_robot,
    mass_matrix,
    rnea,
    rnea_trace,
)
from app.dynamics.random_robot import random_state, random_tree
from app.dynamics.spatial_operators import force_cross, spatial_operators

TOL = 1e-10

_MODELS = {
    "planar_2r": lambda: load_robot("planar_2r"),
    "spatial_3r": lambda: load_robot("spatial_3r"),
    "puma560": lambda: load_robot("puma560"),
    # Prismatic joints and branches: the Coriolis term in a_i and a tree-shaped Φ.
    "planar_3r_rail": lambda: load_robot("planar_3r_rail"),
    "random_chain_5": lambda: random_tree(5, 11, chain=True, prismatic=0.4),
    "random_tree_6": lambda: random_tree(6, 12, chain=False, prismatic=0.4),
}
_CACHE: dict = {}


def _model(name):
    if name not in _CACHE:
        _CACHE[name] = _MODELS[name]()
    return _CACHE[name]


def _states(model, count=4, seed=0):
    rng = np.random.default_rng(seed)
    return [random_state(model, rng) for _ in range(count)]


def _close(a, b, scale=None):
    a, b = np.asarray(a), np.asarray(b)
    s = max(1.0, float(np.abs(b).max())) if scale is None else scale
    np.testing.assert_allclose(a, b, rtol=0, atol=TOL * s)


ALL = list(_MODELS)


@pytest.mark.parametrize("name", ALL)
def test_structure(name):
    model = _model(name)
    n = model.n
    q, qd, _ = _states(model, 1)[0]
    ops = spatial_operators(model, q, qd)
    assert ops.Phi.shape == (6 * n, 6 * n) and ops.M.shape == (6 * n, 6 * n)
    assert ops.H.shape == (6 * n, n) and ops.E.shape == (6 * n, 6) and ops.B.shape == (6 * n, 6)
    assert ops.a.shape == ops.b.shape == (6 * n,)
    # Φ block lower-triangular, identity on the diagonal, nonzero blocks only on ancestors.
    for i in range(n):
        for j in range(n):
            blk = ops.Phi[6 * i : 6 * i + 6, 6 * j : 6 * j + 6]
            if i == j:
                np.testing.assert_array_equal(blk, np.eye(6))
            elif not model.ancestors[i, j]:
                assert not blk.any()
    # Φ = (𝓘 − Φ_tree)⁻¹ with Φ_tree the parent blocks (slide 57).
    shift = np.zeros_like(ops.Phi)
    for i, par in enumerate(model.parent):
        if par >= 0:
            shift[6 * i : 6 * i + 6, 6 * par : 6 * par + 6] = ops.Phi[
                6 * i : 6 * i + 6, 6 * par : 6 * par + 6
            ]
    _close(ops.Phi @ (np.eye(6 * n) - shift), np.eye(6 * n))
    # M symmetric positive semi-definite.
    _close(ops.M, ops.M.T)
    assert np.linalg.eigvalsh(ops.M).min() > -1e-12


@pytest.mark.parametrize("name", ALL)
def test_mass_matrix(name):
    model = _model(name)
    for q, qd, _ in _states(model):
        ops = spatial_operators(model, q, qd)
        PH = ops.Phi @ ops.H
        _close(ops.H.T @ ops.Phi.T @ ops.M @ PH, mass_matrix(model, q))
        _close(ops.mass_matrix(), mass_matrix(model, q))


@pytest.mark.parametrize("name", ALL)
def test_coriolis(name):
    model = _model(name)
    for q, qd, _ in _states(model):
        ops = spatial_operators(model, q, qd)
        Cqd = ops.H.T @ ops.Phi.T @ (ops.M @ ops.Phi @ ops.a + ops.b)
        for form in ("christoffel", "slides"):
            _close(Cqd, coriolis_matrix(model, q, qd, form=form) @ qd)
        _close(ops.coriolis_times_qd(), Cqd)


@pytest.mark.parametrize("name", ALL)
def test_gravity(name):
    model = _model(name)
    for q, qd, _ in _states(model):
        ops = spatial_operators(model, q, qd)
        _close(ops.alpha0, np.concatenate((-model.gravity, np.zeros(3))))
        G = ops.H.T @ ops.Phi.T @ ops.M @ ops.Phi @ ops.E @ ops.alpha0
        _close(G, gravity_vector(model, q))
        _close(ops.gravity(), G)


@pytest.mark.parametrize("name", ALL)
def test_jacobian_transpose(name):
    model = _model(name)
    for q, qd, _ in _states(model):
        ops = spatial_operators(model, q, qd)
        J = ee_jacobian(model, q)  # (6, n), [linear; angular]
        _close(ops.H.T @ ops.Phi.T @ ops.B, J.T)
        _close(ops.B.T @ ops.Phi @ ops.H, J)
        _close(ops.jacobian_transpose(), J.T)


@pytest.mark.parametrize("name", ALL)
def test_sweeps_match_rnea_trace(name):
    model = _model(name)
    n = model.n
    rng = np.random.default_rng(5)
    for q, qd, qdd in _states(model):
        f_ext = rng.standard_normal(6)
        ops = spatial_operators(model, q, qd)
        tr = rnea_trace(model, q, qd, qdd, f_ext)
        _close(ops.V, tr.V.reshape(6 * n))
        _close(ops.p, tr.p)
        _close(ops.accelerations(qdd), tr.alpha.reshape(6 * n))
        _close(ops.forces(qdd, f_ext), tr.f.reshape(6 * n))
        tau = rnea(model, q, qd, qdd, f_ext) - np.asarray(model.friction) * qd
        _close(ops.torques(qdd, f_ext), tau)
        # Velocity sweep V_i = Σ_j Φ_{i,j} H_j θ̇_j, written out.
        for i in range(n):
            Vi = sum(
                ops.Phi[6 * i : 6 * i + 6, 6 * j : 6 * j + 6] @ ops.H[6 * j : 6 * j + 6, j] * qd[j]
                for j in range(n)
            )
            _close(Vi, tr.V[i])


@pytest.mark.parametrize("name", ALL)
def test_b_is_featherstone_gyroscopic_force(name):
    """b_i = V_i ×* M_i V_i − M_i [ω_i × v_i; 0] (classical vs spatial acceleration)."""
    model = _model(name)
    q, qd, _ = _states(model, 1)[0]
    ops = spatial_operators(model, q, qd)
    V = ops.V.reshape(-1, 6)
    for i in range(model.n):
        blk = slice(6 * i, 6 * i + 6)
        Mi = ops.M[blk, blk]
        corr = np.concatenate((np.cross(V[i, 3:], V[i, :3]), np.zeros(3)))
        _close(ops.b[blk], force_cross(V[i]) @ Mi @ V[i] - Mi @ corr)


def test_zero_velocity_has_no_bias():
    model = _model("puma560")
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, model.n)
    ops = spatial_operators(model, q, np.zeros(model.n))
    assert not ops.a.any() and not ops.b.any()


def test_bad_input():
    model = _model("planar_2r")
    with pytest.raises(DynamicsError):
        spatial_operators(model, [0.0], [0.0, 0.0])
    with pytest.raises(DynamicsError):
        spatial_operators(model, [0.0, np.nan], [0.0, 0.0])
