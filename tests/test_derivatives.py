"""∂M/∂θ_k: the engine's analytic formula against the complex step on the Lagrangian M.

The two routes share nothing but the kinematics: the analytic one differentiates
M_kl = S_kᵀ I^C S_l with the screw and inertia derivatives, the complex step evaluates
M = Σ J_iᵀ M̄_i J_i at θ + i h e_k (exact to rounding, no truncation error).
"""

import numpy as np
import pytest

from app.dynamics import RobotModel, load_robot, mass_matrix, mass_matrix_derivatives, robot_names
from app.dynamics.lagrange import mass_matrix_derivatives_complex_step
from app.dynamics.random_robot import random_tree
from app.dynamics.spatial import batch_last

MODELS = [load_robot(name) for name in robot_names(extras=False)] + [
    random_tree(n, seed=100 + n, chain=chain) for n in (1, 2, 4, 7, 11) for chain in (True, False)
]


@pytest.mark.parametrize("model", MODELS, ids=lambda m: m.name)
def test_analytic_derivatives_equal_complex_step(model):
    rng = np.random.default_rng(7)
    q = rng.uniform(-np.pi, np.pi, (6, model.n))
    analytic = mass_matrix_derivatives(model, q)
    reference = mass_matrix_derivatives_complex_step(model, batch_last(q))
    # Rounding noise of the complex step is relative to M's own size (∂M is 0 for n = 1).
    scale = np.abs(mass_matrix(model, q)).max()
    assert analytic.shape == (6, model.n, model.n, model.n)
    np.testing.assert_allclose(analytic, reference, rtol=0, atol=1e-12 * scale)


def test_analytic_derivatives_of_stacked_copies():
    base = random_tree(5, seed=3, chain=False)
    copies = [base, base.replace_body(2, mass=3.0), base.replace_body(4, com=[0.1, -0.2, 0.3])]
    stacked = RobotModel.stack(copies)
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (3, base.n))
    together = mass_matrix_derivatives(stacked, q)
    for k, copy in enumerate(copies):
        np.testing.assert_allclose(together[k], mass_matrix_derivatives(copy, q[k]), atol=1e-12)
        ref = mass_matrix_derivatives_complex_step(copy, batch_last(q[k : k + 1]))[0]
        np.testing.assert_allclose(together[k], ref, atol=1e-11)
