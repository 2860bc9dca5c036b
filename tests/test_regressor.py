"""Linearity in the parameters, τ = Y P, and identification (SYLLABUS §7.3, §10).

Every check compares two routes computed by different code:

- the standard parameters against point masses that carry the same mass, centre of mass and
  I_c, summed by the definition I = Σ m_k(‖x_k‖²𝓘 − x_k x_kᵀ) (slide 9), not by the parallel
  axis formula;
- Y P against the recursive Newton–Euler algorithm (slides 45–55) on every robot of the library
  and on seeded random chains and trees (revolute and prismatic joints, tilted gravity, motors,
  friction), and against the Lagrangian route M θ̈ + C θ̇ + F θ̇ + G (slides 21–27);
- Y itself against the matrix recovered from RNEA alone: τ at one state for K > 10n random
  physical parameter sets, T = 𝒫 Yᵀ solved for Y (the "RNEA with unit parameters" route,
  with physical parameter sets instead of unit vectors, which no body can have);
- the 2R arm's Π (SYLLABUS §10) against the engine's M and G, and its 5-column Y Π against RNEA;
- identification against the parameters the data were simulated with, and its standard errors
  against the scatter of the estimates over repeated noise.

Tolerance: 1e-12 relative to the largest |τ| between the engine's own algorithms, looser where a
least-squares solve stands between (stated at each check).
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from app.dynamics import (
    DynamicsError,
    InertiaError,
    RobotModel,
    StateError,
    coriolis_matrix,
    gravity_vector,
    load_robot,
    mass_matrix,
    rnea,
    robot_names,
)
from app.dynamics.inertia import box_inertia
from app.dynamics.random_robot import random_rotation, random_state, random_tree
from app.dynamics.regressor import (
    PARAMETER_SYMBOLS,
    base_parameters,
    excitation_trajectory,
    identify,
    model_from_parameters,
    parameter_names,
    parameter_vector,
    planar_2r_pi,
    planar_2r_regressor,
    regressor,
    standard_parameters,
)

RTOL = 1e-12  # Y P against RNEA / Lagrange: the same physics by different code
RTOL_LSTSQ = 1e-9  # where a least-squares solve stands between the two routes
N_STATES = 50


def assert_close(actual, expected, tol=RTOL, scale=None):
    """|actual − expected| ≤ tol · scale elementwise; scale = max |expected| by default."""
    actual, expected = np.asarray(actual), np.asarray(expected)
    assert actual.shape == expected.shape
    if scale is None:
        scale = float(np.abs(expected).max())
    assert scale > 0
    err = float(np.abs(actual - expected).max())
    assert err <= tol * scale, f"max error {err:.3g} > {tol:g} · {scale:.3g}"


# ----------------------------------------------------------------------------- the robots
@functools.cache
def get_model(key: str) -> RobotModel:
    """A library robot by name, or ``random_{chain,tree}_{n}``: seeded, mixed joint types.

    Random trees get a tilted gravity vector (|g| = 9.81); random bodies carry motors and
    friction (:func:`random_tree`).
    """
    if not key.startswith("random_"):
        return load_robot(key)
    _, kind, n = key.split("_")
    n, chain = int(n), kind == "chain"
    for seed in range(1000):
        model = random_tree(n, seed, chain=chain, prismatic=0.4, name=key)
        if n >= 2 and len(set(model.joint_type)) < 2:
            continue
        if not chain and n >= 3 and model.is_chain:
            continue
        if not chain:
            g = np.random.default_rng(seed).standard_normal(3)
            model = model.replace(gravity=9.81 * g / np.linalg.norm(g))
        return model
    raise AssertionError(f"no seed gives a mixed {key}")


RANDOM_KEYS = [f"random_{kind}_{n}" for kind in ("chain", "tree") for n in (1, 2, 3, 5, 8)]
ROBOT_KEYS = [*robot_names(), *RANDOM_KEYS]


def states(model, seed, count=N_STATES):
    return random_state(model, np.random.default_rng(seed), count)


def rigid(model: RobotModel) -> RobotModel:
    """The model without motors and friction: only the links' rigid-body dynamics."""
    return model.replace(rotor_inertia=np.zeros(model.n), friction=np.zeros(model.n))


def random_bodies(n: int, K: int, rng: np.random.Generator):
    """K sets of n physical bodies: masses, centres of mass and rotated box inertias I_c."""
    mass = rng.uniform(0.5, 3.0, (K, n))
    com = rng.uniform(-0.3, 0.3, (K, n, 3))
    inertia = np.empty((K, n, 3, 3))
    for k in range(K):
        for i in range(n):
            R = random_rotation(rng)
            inertia[k, i] = R @ box_inertia(mass[k, i], *rng.uniform(0.05, 0.6, 3)) @ R.T
    return mass, com, inertia


# ============================================================================ standard parameters
def point_masses(m, c, I_c):
    """Six point masses with total mass m, centre of mass c and inertia I_c about c.

    With I_c = R diag(I₁, I₂, I₃) Rᵀ the second moment ∫ r rᵀ dm about c is R diag(s) Rᵀ with
    s_k = (I₁ + I₂ + I₃)/2 − I_k ≥ 0 (the triangle inequality); masses m/6 at c ± d_k R e_k with
    d_k = √(3 s_k / m) have exactly that second moment.
    """
    lam, R = np.linalg.eigh(I_c)
    s = np.maximum(lam.sum() / 2 - lam, 0.0)
    d = np.sqrt(3 * s / m)
    x = np.concatenate([c + d[k] * R[:, k] * sign for k in range(3) for sign in (1, -1)])
    return np.full(6, m / 6), x.reshape(6, 3)


@pytest.mark.parametrize("key", [k for k in ROBOT_KEYS if k not in ("puma560", "free_box")])
def test_standard_parameters_are_the_moments_of_the_mass(key):
    """P_i = [Σm, Σm x, entries of Σm(‖x‖²𝓘 − x xᵀ)] over point masses with the link's m, r_c, I_c.

    (The Puma 560's and the free box's massless links, and the Puma's link 3, which violates
    the triangle inequality, cannot be built of point masses.)
    """
    model = get_model(key)
    P = standard_parameters(model)
    assert P.shape == (model.n, 10)
    for i in range(model.n):
        mk, x = point_masses(model.mass[i], model.com[i], model.inertia[i])
        I_O = np.einsum("k,kij->ij", mk, (x * x).sum(1)[:, None, None] * np.eye(3))
        I_O -= np.einsum("k,ki,kj->ij", mk, x, x)
        expected = [mk.sum(), *(mk @ x), *(I_O[r, c] for r, c in [(0, 0), (1, 1), (2, 2)])]
        expected += [I_O[0, 1], I_O[0, 2], I_O[1, 2]]
        assert_close(P[i], np.array(expected))


@pytest.mark.parametrize("key", ROBOT_KEYS)
def test_model_from_parameters_inverts_standard_parameters(key):
    """Round trip P → model → P, with and without the motors folded in."""
    model = get_model(key)
    strict = key not in ("puma560", "free_box")  # massless links, a published triangle violation
    for rotor in (False, True):
        P = standard_parameters(model, rotor=rotor)
        back = model_from_parameters(model, P, rotor=rotor, strict=strict)
        np.testing.assert_allclose(back.mass, model.mass, rtol=1e-15)
        np.testing.assert_allclose(back.com, model.com, rtol=1e-12, atol=1e-15)
        assert_close(back.inertia, model.inertia)
        assert_close(standard_parameters(back, rotor=rotor), P)
        np.testing.assert_array_equal(back.friction, model.friction)


def test_model_from_parameters_builds_stacked_copies():
    model = rigid(get_model("random_tree_5"))
    mass, com, inertia = random_bodies(model.n, 4, np.random.default_rng(3))
    stacked = model.replace(mass=mass, com=com, inertia=inertia)
    P = standard_parameters(stacked)
    assert P.shape == (4, model.n, 10)
    again = model_from_parameters(model, P)
    assert again.param_batch == 4
    q, qd, qdd = states(model, 0, 4)
    assert_close(rnea(again, q, qd, qdd), rnea(stacked, q, qd, qdd))


def test_model_from_parameters_refuses_what_no_body_is():
    model = load_robot("planar_2r")
    P = standard_parameters(model)

    def refused(P_bad, match, **kw):
        with pytest.raises(InertiaError, match=match):
            model_from_parameters(model, P_bad, **kw)

    bad = P.copy()
    bad[1, 0] = -1.0
    refused(bad, "link 'link2': mass must not be negative")
    bad = P.copy()
    bad[0, 6] = -0.1  # Izz about O_1 below m r_c² leaves I_c indefinite
    refused(bad, "link 'link1'.*positive definite")
    bad = P.copy()
    bad[0, 4] = 10.0  # Ixx ≫ Iyy + Izz
    refused(bad, "link 'link1'.*triangle inequality")
    bad = P.copy()
    bad[0] = [0.0, 0.1, 0, 0, 0, 0, 0, 0, 0, 0]
    refused(bad, "link 'link1': a massless link cannot have a first moment", strict=False)
    refused(bad, "link 'link1': mass must be positive")
    refused(P[:, :9], r"shape \(2, 10\)")
    bad = P.copy()
    bad[1, 3] = np.nan
    refused(bad, "NaN")


# ============================================================================ the regressor
@pytest.mark.parametrize("key", ROBOT_KEYS)
def test_regressor_times_parameters_is_rnea(key):
    """Y P = τ of RNEA, motors folded into P and friction as extra columns (every robot)."""
    model = get_model(key)
    q, qd, qdd = states(model, 1)
    tau = rnea(model, q, qd, qdd)
    Y = regressor(model, q, qd, qdd, friction=True)
    assert Y.shape == (N_STATES, model.n, 11 * model.n)
    assert_close(Y @ parameter_vector(model, friction=True), tau)
    # The rigid-body part alone: the 10n columns and the links' own parameters.
    bare = rigid(model)
    Y10 = regressor(bare, q, qd, qdd)
    np.testing.assert_array_equal(Y10, Y[..., : 10 * model.n])
    assert_close(Y10 @ standard_parameters(bare).ravel(), rnea(bare, q, qd, qdd))


@pytest.mark.parametrize("key", ["planar_2r", "spatial_3r", "puma560", "random_tree_5"])
def test_regressor_equals_lagrangian_route(key):
    """Y P = M θ̈ + C θ̇ + F θ̇ + G, computed with no Newton–Euler sweep (slides 21–27)."""
    model = get_model(key)
    q, qd, qdd = states(model, 2, 8)
    tau = (
        np.einsum("bij,bj->bi", mass_matrix(model, q), qdd)
        + np.einsum("bij,bj->bi", coriolis_matrix(model, q, qd), qd)
        + model.friction * qd
        + gravity_vector(model, q)
    )
    Y = regressor(model, q, qd, qdd, friction=True)
    assert_close(Y @ parameter_vector(model, friction=True), tau, tol=1e-10)


@pytest.mark.parametrize("key", ["planar_2r", "planar_3r_rail", "random_chain_3", "random_tree_3"])
def test_regressor_equals_the_matrix_rnea_reveals(key):
    """Y from RNEA alone: τ at one state for K = 10n + 6 random physical parameter sets.

    τ is linear in P, so T (K, n) = 𝒫 (K, 10n) Yᵀ; physical parameter sets span ℝ^{10n}, so the
    least-squares solve gives Y, with no regressor code involved.
    """
    model = rigid(get_model(key))
    n, K = model.n, 10 * model.n + 6
    rng = np.random.default_rng(5)
    mass, com, inertia = random_bodies(n, K, rng)
    stacked = model.replace(mass=mass, com=com, inertia=inertia)
    q, qd, qdd = (x[0] for x in states(model, 7, 1))
    T = rnea(stacked, q, qd, qdd)  # (K, n)
    Pmat = standard_parameters(stacked).reshape(K, 10 * n)
    Y_rnea = np.linalg.lstsq(Pmat, T, rcond=None)[0].T
    assert_close(regressor(model, q, qd, qdd), Y_rnea, tol=RTOL_LSTSQ)


def test_regressor_does_not_depend_on_the_body_parameters():
    model = rigid(get_model("random_tree_5"))
    mass, com, inertia = random_bodies(model.n, 3, np.random.default_rng(0))
    stacked = model.replace(mass=mass, com=com, inertia=inertia)
    q, qd, qdd = (x[0] for x in states(model, 3, 1))
    Y = regressor(model, q, qd, qdd)
    Y_stacked = regressor(stacked, q, qd, qdd)  # one state, three copies
    assert Y_stacked.shape == (3, *Y.shape)
    for k in range(3):
        assert_close(Y_stacked[k], Y)  # equal up to rounding (B = 3 against B = 1)
    tau = rnea(stacked, q, qd, qdd)
    assert_close(np.einsum("kij,kj->ki", Y_stacked, parameter_vector(stacked)), tau)


def test_regressor_batch_equals_single_calls_and_large_batches():
    model = get_model("random_tree_5")
    q, qd, qdd = states(model, 4, 3000)  # > CHUNK: runs in chunks, component-wise products
    Y = regressor(model, q, qd, qdd)
    for k in (0, 1234, 2999):
        assert_close(regressor(model, q[k], qd[k], qdd[k]), Y[k])
    assert_close(Y @ parameter_vector(model) + model.friction * qd, rnea(model, q, qd, qdd))
    with pytest.raises(StateError, match="qd"):
        regressor(model, q[0], qd[0, :2], qdd[0])


def test_parameter_names_match_the_layout():
    model = load_robot("planar_2r")
    names = parameter_names(model, friction=True)
    assert len(names) == len(parameter_vector(model, friction=True)) == 22
    assert names[:10] == tuple(f"{s}[link1]" for s in PARAMETER_SYMBOLS)
    assert names[16] == "Izz[link2]" and names[-1] == "F[joint2]"


# ============================================================================ the 2R arm (§10)
@pytest.fixture(scope="module")
def arm2r():
    return load_robot("planar_2r")


def test_2r_pi_agrees_with_the_engines_M_and_G(arm2r):
    """π₁…π₃ from M at θ₂ = 0 and π/2, π₄ and π₅ from G: the engine's Lagrangian route.

    M = [[π₁ + 2π₂sθ₂, π₃ + π₂sθ₂], [π₃ + π₂sθ₂, π₃]]; G = [−π₄sθ₁ + π₅c₁₂, π₅c₁₂].
    """
    Pi = planar_2r_pi(arm2r)
    M0, M90 = mass_matrix(arm2r, [[0.3, 0.0], [0.3, np.pi / 2]])
    G1, G2 = gravity_vector(arm2r, [[np.pi / 2, -np.pi / 2], [0.0, 0.0]])  # c₁₂ = 1, then s₁ = 0
    from_engine = [M0[0, 0], M90[0, 1] - M0[0, 1], M0[1, 1], -(G1[0] - G1[1]), G2[1]]
    assert_close(Pi, np.array(from_engine))


def test_2r_regressor_times_pi_is_rnea(arm2r):
    """SYLLABUS §10's rows times Π (corrected π₄) = RNEA at 50 random states, to 1e-12."""
    q, qd, qdd = states(arm2r, 10)
    Y = planar_2r_regressor(q, qd, qdd)
    assert Y.shape == (N_STATES, 2, 5)
    assert_close(Y @ planar_2r_pi(arm2r), rnea(arm2r, q, qd, qdd))
    assert_close(planar_2r_regressor(q[7], qd[7], qdd[7]), Y[7])


def test_2r_slides_misprint_of_pi4_fails_unless_equal_masses(arm2r):
    """The slides' π₄ = m₂r₁g + m₂l₁g is wrong for m₁ ≠ m₂ and right only when m₁ = m₂."""

    def misprinted(model):
        Pi = planar_2r_pi(model)
        m1, m2 = model.mass
        r1, l1, g = model.com[0][0], model.T_tree[1][0, 3], np.linalg.norm(model.gravity)
        assert Pi[3] == pytest.approx(m1 * r1 * g + m2 * l1 * g, rel=1e-15)
        Pi[3] = m2 * r1 * g + m2 * l1 * g
        return Pi

    q, qd, qdd = states(arm2r, 11)
    Y = planar_2r_regressor(q, qd, qdd)
    tau = rnea(arm2r, q, qd, qdd)
    assert arm2r.mass[0] != arm2r.mass[1]
    err = np.abs(Y @ misprinted(arm2r) - tau).max()
    assert err > 1e-2 * np.abs(tau).max()
    same = arm2r.replace_body(0, mass=arm2r.mass[1])
    assert_close(Y @ misprinted(same), rnea(same, q, qd, qdd))


def test_2r_pi_refuses_other_geometries(arm2r):
    with pytest.raises(DynamicsError, match="two revolute joints"):
        planar_2r_pi(load_robot("planar_3r"))
    with pytest.raises(DynamicsError, match="gravity must be along x₀"):
        planar_2r_pi(arm2r.replace(gravity=[9.81, 0.0, 0.0]))
    with pytest.raises(DynamicsError, match="r_c2 must lie along y₂"):
        planar_2r_pi(arm2r.replace_body(1, com=[0.1, -0.4, 0.0]))


def test_2r_pi_folds_in_motor_inertia(arm2r):
    """A motor I_m N² on each joint adds to I^c_zz (slide 32): Y Π = τ still holds."""
    motors = arm2r.replace(rotor_inertia=np.array([2e-4, 1e-4]), reduction=np.array([30.0, 20.0]))
    q, qd, qdd = states(arm2r, 12)
    assert_close(planar_2r_regressor(q, qd, qdd) @ planar_2r_pi(motors), rnea(motors, q, qd, qdd))


# ============================================================================ base parameters
def test_2r_base_parameters_are_six(arm2r):
    """Rank 6 for the 2R arm's 20 columns, with gravity in the plane of motion.

    Why 6 (Khalil's regrouping, derived by hand): both bodies only turn about z, so only the
    first moments m x, m y and Izz about O_i move τ; Ixx, Iyy, Ixy of either link, Ixz, Iyz
    (ω × Iω has no z part), m z and m₁ (its force acts at O₁, on the fixed axis) never do. m₂
    acts at O₂ = l₁x₁, as a point mass on link 1: it regroups into Izz₁ + l₁²m₂ and
    m x₁ + l₁m₂. That leaves Izz₁ + l₁²m₂, m x₁ + l₁m₂, m y₁, Izz₂, m x₂, m y₂. With g = 0 the
    first moments of link 1 vanish from τ as well (rank 4). The slides' five π's are not a
    sixth short: their frames set m y₁ = m x₂ = 0, and π₂ = m₂r₂l₁ and π₅ = m₂r₂g are the one
    parameter −m y₂ twice (π₅ = g π₂ / l₁), so Π holds 4 of the 6 combinations.
    """
    l1 = 0.7  # not 1 m, so that the coefficients l₁ and l₁² are told apart
    T_tree = arm2r.T_tree.copy()
    T_tree[1, 0, 3] = l1
    arm = arm2r.replace(T_tree=T_tree)
    base = base_parameters(arm)
    assert base.rank == 6
    kept = [base.names[c] for c in base.columns]
    assert kept == ["mx[link1]", "my[link1]", "Izz[link1]", "mx[link2]", "my[link2]", "Izz[link2]"]
    expected = np.zeros((6, 20))
    expected[np.arange(6), base.columns] = 1.0
    expected[0, 10] = l1  # m x₁ + l₁ m₂
    expected[2, 10] = l1**2  # Izz₁ + l₁² m₂
    assert_close(base.K, expected)
    assert base.expressions[2] == "Izz[link1] + 0.49·m[link2]"
    assert base_parameters(arm.replace(gravity=np.zeros(3))).rank == 4
    # Π from the six base values: a linear map that needs only l₁ and g.
    b = dict(zip(kept, base.values(arm), strict=True))
    g = np.linalg.norm(arm.gravity)
    Pi = [
        b["Izz[link1]"] + b["Izz[link2]"],
        -l1 * b["my[link2]"],
        b["Izz[link2]"],
        g * b["mx[link1]"],
        -g * b["my[link2]"],
    ]
    assert_close(np.array(Pi), planar_2r_pi(arm))


@pytest.mark.parametrize("key", ROBOT_KEYS)
def test_base_parameters_reproduce_tau(key):
    """Y_b (K P) = τ of RNEA at states the rank was not decided on; friction adds n columns."""
    model = get_model(key)
    base = base_parameters(model, friction=True)
    assert base.rank == base_parameters(model).rank + model.n
    assert np.linalg.matrix_rank(base.K) == base.rank
    q, qd, qdd = states(model, 20)
    Y_b = base.regressor(regressor(model, q, qd, qdd, friction=True))
    assert Y_b.shape == (N_STATES, model.n, base.rank)
    assert_close(Y_b @ base.values(model), rnea(model, q, qd, qdd), tol=1e-10)
    # and the base columns are independent there: the stacked Y_b has full rank
    assert np.linalg.matrix_rank(Y_b.reshape(-1, base.rank)) == base.rank


# ============================================================================ identification
def test_excitation_derivatives_are_analytic():
    """θ̇ and θ̈ against central differences of θ and θ̇ (step 1e-4 s: error ~1e-9 relative)."""
    model = load_robot("planar_3r_rail")
    t, q, qd, qdd = excitation_trajectory(model, duration=4.0, dt=1e-4, seed=2)
    assert t.shape == (40000,) and q.shape == qd.shape == qdd.shape == (40000, model.n)
    assert t[-1] < 4.0
    assert_close((q[2:] - q[:-2]) / 2e-4, qd[1:-1], tol=1e-6)
    assert_close((qd[2:] - qd[:-2]) / 2e-4, qdd[1:-1], tol=1e-6)
    # one period: θ(T) = θ(0), by a Taylor step from the last sample (error ~dt³)
    dt = t[1] - t[0]
    assert_close(q[-1] + dt * qd[-1] + dt**2 / 2 * qdd[-1], q[0], tol=1e-9, scale=1.0)
    lo, hi = model.q_lower, model.q_upper
    inside = np.isfinite(lo)
    assert np.all(q[:, inside] >= lo[inside]) and np.all(q[:, inside] <= hi[inside])
    again = excitation_trajectory(model, duration=4.0, dt=1e-4, seed=2)[1]
    np.testing.assert_array_equal(again, q)
    with pytest.raises(StateError):
        excitation_trajectory(model, duration=1.0, dt=0.0)


def simulated_2r(arm, noise=0.0, seed=0):
    t, q, qd, qdd = excitation_trajectory(arm, duration=10.0, dt=0.01, seed=seed)
    tau = rnea(arm, q, qd, qdd)
    tau = tau + noise * np.random.default_rng(100 + seed).standard_normal(tau.shape)
    return planar_2r_regressor(q, qd, qdd), tau


def test_identify_2r_pi_from_noise_free_data(arm2r):
    Y, tau = simulated_2r(arm2r)
    Pi = planar_2r_pi(arm2r)
    P_hat, se, sigma = identify(Y, tau)
    assert_close(P_hat, Pi, tol=1e-8)
    assert sigma < 1e-10 * np.abs(tau).max()
    # the same from the pre-stacked (N·n, p) form
    assert_close(identify(Y.reshape(-1, 5), tau.reshape(-1)).P_hat, Pi, tol=1e-8)


def test_identify_2r_pi_with_noise(arm2r):
    """Noise 0.1 N·m: every π̂ within 3 standard errors, σ̂ close to 0.1 N·m."""
    noise = 0.1
    Y, tau = simulated_2r(arm2r, noise=noise)
    Pi = planar_2r_pi(arm2r)
    P_hat, se, sigma = identify(Y, tau)
    assert np.all(np.abs(P_hat - Pi) < 3 * se), (P_hat - Pi) / se
    assert sigma == pytest.approx(noise, rel=0.1)


def test_identify_standard_errors_match_the_scatter(arm2r):
    """Over 400 noise draws: about 95 % of π̂ within 1.96 SE; SE ≈ the estimates' spread."""
    noise, draws = 0.1, 400
    Y, tau = simulated_2r(arm2r)
    rng = np.random.default_rng(7)
    Pi = planar_2r_pi(arm2r)
    fits = [identify(Y, tau + noise * rng.standard_normal(tau.shape)) for _ in range(draws)]
    P_hat = np.array([f.P_hat for f in fits])
    se = np.array([f.standard_errors for f in fits])
    covered = np.mean(np.abs(P_hat - Pi) < 1.96 * se, axis=0)
    assert np.all((covered > 0.91) & (covered < 0.99)), covered  # ±3.5 binomial SDs
    np.testing.assert_allclose(se.mean(axis=0), P_hat.std(axis=0), rtol=0.15)


@pytest.mark.parametrize("key", ["puma560", "random_tree_5"])
def test_identify_base_parameters_from_noise_free_data(key):
    """The general route: base columns of the 11n regressor, motors and friction included."""
    model = get_model(key)
    base = base_parameters(model, friction=True)
    t, q, qd, qdd = excitation_trajectory(model, duration=10.0, dt=0.01, seed=4)
    tau = rnea(model, q, qd, qdd)
    Y_b = base.regressor(regressor(model, q, qd, qdd, friction=True))
    P_hat, se, sigma = identify(Y_b, tau)
    assert_close(P_hat, base.values(model), tol=1e-8)
    dependent = np.concatenate((Y_b, Y_b[..., :1] - 2.0 * Y_b[..., 1:2]), axis=-1)
    with pytest.raises(DynamicsError, match="base_parameters"):
        identify(dependent, tau)


def test_identify_refuses_what_it_cannot_solve(arm2r):
    Y, tau = simulated_2r(arm2r)
    full = regressor(arm2r, *excitation_trajectory(arm2r, 10.0, 0.01)[1:])
    with pytest.raises(DynamicsError, match="zero"):
        identify(full, tau)  # m₁, Ixx, … never move τ
    with pytest.raises(DynamicsError, match="do not match"):
        identify(Y, tau[:-1])
    with pytest.raises(DynamicsError, match="equations for 5 parameters"):
        identify(Y[:2], tau[:2])
