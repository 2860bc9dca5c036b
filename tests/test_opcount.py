"""Operation counts of the two inverse-dynamics routes, by an instrumented run (slide 56)."""

import time

import numpy as np
import pytest

from app.dynamics import coriolis_matrix, gravity_vector, mass_matrix, rnea
from app.dynamics.opcount import Counts, count_lagrange, count_rnea, random_chain, sweep
from app.dynamics.random_robot import random_state, random_tree

N_FIT = range(1, 13)


def _state(model, seed):
    return random_state(model, np.random.default_rng(seed))


@pytest.fixture(scope="module")
def chain_counts():
    """Counts on random serial revolute chains n = 1 … 12 (random geometry, same structure)."""
    out = {}
    for n in N_FIT:
        model = random_chain(n, seed=100 + n)
        q, qd, qdd = _state(model, n)
        out[n] = (count_rnea(model, q, qd, qdd), count_lagrange(model, q, qd, qdd))
    return out


def test_counts_are_reproducible_integers():
    model = random_tree(5, 3, chain=True)
    q, qd, qdd = _state(model, 0)
    for count in (count_rnea, count_lagrange):
        a, b = count(model, q, qd, qdd), count(model, q, qd, qdd)
        assert isinstance(a, Counts)
        assert all(type(x) is int for x in (a.mul, a.add, a.trig))
        assert (a.mul, a.add, a.trig) == (b.mul, b.add, b.trig)
        assert a.tau == b.tau
        assert a.mul > 0 and a.add > 0


@pytest.mark.parametrize("chain", [True, False])
@pytest.mark.parametrize("n", range(1, 7))
def test_reference_values_equal_the_engine(n, chain):
    """The counted code computes the engine's τ: it is an implementation of the same thing."""
    model = random_tree(n, 10 * n + chain, chain=chain)  # mixed revolute/prismatic joints
    for seed in range(2):
        q, qd, qdd = _state(model, seed)
        tau_rnea = rnea(model, q, qd, qdd) - model.friction * qd  # counts exclude friction
        tau_lag = mass_matrix(model, q) @ qdd + coriolis_matrix(model, q, qd) @ qd
        tau_lag = tau_lag + gravity_vector(model, q)
        np.testing.assert_allclose(count_rnea(model, q, qd, qdd).tau, tau_rnea, rtol=0, atol=1e-10)
        np.testing.assert_allclose(
            count_lagrange(model, q, qd, qdd).tau, tau_lag, rtol=0, atol=1e-10
        )


def test_counts_depend_on_structure_only():
    a, b = random_chain(6, 1), random_chain(6, 2)
    for count in (count_rnea, count_lagrange):
        ca, cb = count(a, *_state(a, 0)), count(b, *_state(b, 5))
        assert (ca.mul, ca.add, ca.trig) == (cb.mul, cb.add, cb.trig)


def test_recursive_counts_are_exactly_linear(chain_counts):
    """Second differences over n = 1 … 12 are exactly 0 (integers): count = a n + b exactly."""
    for field in ("mul", "add", "trig"):
        c = np.array([getattr(chain_counts[n][0], field) for n in N_FIT], dtype=np.int64)
        assert np.all(np.diff(c, 2) == 0)
        assert np.diff(c)[0] > 0
    assert [chain_counts[n][0].trig for n in N_FIT] == [2 * n for n in N_FIT]


def test_lagrangian_counts_grow_like_n4(chain_counts):
    """Asserted: third differences positive and increasing, fourth differences constant > 0.

    So the Lagrangian counts are exactly a quartic polynomial in n with a positive n⁴
    coefficient (they grow at least as n³, in fact as n⁴), and exceed the recursive ones for
    every n, by a factor > 10 at n = 12.
    """
    for field in ("mul", "add"):
        c = np.array([getattr(chain_counts[n][1], field) for n in N_FIT], dtype=np.int64)
        d3, d4 = np.diff(c, 3), np.diff(c, 4)
        assert np.all(d3 > 0) and np.all(np.diff(d3) > 0)
        assert np.all(d4 == d4[0]) and d4[0] > 0
        r = np.array([getattr(chain_counts[n][0], field) for n in N_FIT])
        assert np.all(c > r)
        assert c[-1] > 10 * r[-1]


def test_sweep_is_fast_and_reports_progress():
    seen = []
    t0 = time.perf_counter()
    rows = sweep(range(1, 13), progress=seen.append)
    assert time.perf_counter() - t0 < 10.0
    assert [r["n"] for r in rows] == list(range(1, 13))
    assert seen == sorted(seen) and len(set(seen)) == len(seen) and seen[-1] == 1.0
    for r in rows:
        assert r["t_rnea"] > 0 and r["t_lagrange"] > 0
        assert r["lagrange_mul"] >= r["rnea_mul"]
