"""The symbolic Lagrangian route (app.dynamics.symbolic) against the engine and the slides (§5–§10).

- Numbers: at 20 seeded random states, the lambdified M, M_links, C (slides' and Christoffel's),
  G, K, P and τ of ``symbolic_model(numeric=True)`` equal the engine's ``mass_matrix``,
  ``mass_matrix_contributions``, ``coriolis_matrix(form=…)``, ``gravity_vector``,
  ``kinetic_energy``, ``potential_energy`` and ``rnea`` to 1e-10 (relative to the largest
  entry, absolute below 1), for the planar robots and two spatial ones. The pendulum's rotor
  inertia is included (folded in as I_c + I_m N² h hᵀ, as the engine does), not zeroed.
- Closed forms (SYLLABUS §10): with ``numeric=False``, the 2R arm's M, C (slides' choice) and G
  equal the slides' forms in π₁ … π₅ once the π's are written out (sympy ``simplify`` of the
  difference is 0), its regressor Y has §10's rows and Y Π = τ against RNEA; the PP arm's M, C, G
  are the slides' exactly.
- Properties (§7): θ̇ᵀ(Ṁ − 2C)θ̇ = 0 for both C, Ṁ − 2C skew only for Christoffel's (the 2R
  arm's slides' N has the diagonal §7 prints).
- Every ``latex()`` string converts with ``latex2mathml``; timing and caching of the derivation;
  ``import app.dynamics`` does not import sympy.
"""

from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import pytest
import sympy as sp
from latex2mathml.converter import convert

from app.dynamics import (
    DynamicsError,
    RobotModel,
    coriolis_matrix,
    gravity_vector,
    kinetic_energy,
    load_robot,
    mass_matrix,
    mass_matrix_contributions,
    potential_energy,
    rnea,
)
from app.dynamics import symbolic as symbolic_module
from app.dynamics.symbolic import (
    linear_parameters,
    rewrite_in_parameters,
    slides_2r_parameters,
    slides_2r_regressor,
    symbolic_model,
)

N_STATES = 20
TOL = 1e-10
PLANAR = ["planar_pp", "planar_2r", "planar_3r", "pendulum_motor", "planar_3r_rail"]
SPATIAL = ["spatial_3r", "free_box"]


def assert_close(actual, expected, tol=TOL):
    """|actual − expected| ≤ tol · max(1, max |expected|)."""
    actual, expected = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape
    scale = max(1.0, float(np.abs(expected).max(initial=0.0)))
    err = float(np.abs(actual - expected).max(initial=0.0))
    assert err <= tol * scale, f"max error {err:.3g} > {tol:g} · {scale:.3g}"


def random_states(seed, n):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (N_STATES, n))
    qd = rng.uniform(-3.0, 3.0, (N_STATES, n))
    qdd = rng.uniform(-5.0, 5.0, (N_STATES, n))
    return q, qd, qdd


def is_zero(A) -> bool:
    """sympy's simplify of every entry is 0."""
    A = sp.Matrix(A) if not isinstance(A, sp.Expr) else sp.Matrix([A])
    return all(sp.simplify(e) == 0 for e in A)


@pytest.fixture(scope="module")
def arm2r():
    return symbolic_model(load_robot("planar_2r"), numeric=False)


# =============================================================================================
# The symbolic route against the engine's numbers
# =============================================================================================


@pytest.mark.parametrize("name", PLANAR + SPATIAL)
def test_numbers_equal_the_engine(name):
    model = load_robot(name)
    f = symbolic_model(model, numeric=True).numeric_functions()
    q, qd, qdd = random_states(7, model.n)
    assert_close(f["M"](q), mass_matrix(model, q))
    for form in ("slides", "christoffel"):
        assert_close(f[f"C_{form}"](q, qd), coriolis_matrix(model, q, qd, form=form))
    assert_close(f["G"](q), gravity_vector(model, q))
    assert_close(f["K"](q, qd), kinetic_energy(model, q, qd))
    assert_close(f["P"](q), potential_energy(model, q))
    tau = rnea(model, q, qd, qdd) - qd * model.friction  # friction is not in M, C, G
    assert_close(f["tau"](q, qd, qdd), tau)


@pytest.mark.parametrize("name", ["planar_2r", "planar_3r", "spatial_3r"])
def test_link_contributions_equal_the_engine(name):
    """m_i J_viᵀJ_vi + J_ωiᵀ R I_c Rᵀ J_ωi is the engine's J_iᵀ M̄_i J_i (SYLLABUS §5)."""
    model = load_robot(name)
    sym = symbolic_model(model)
    q, _, _ = random_states(11, model.n)
    expected = mass_matrix_contributions(model, q)
    for i, M_i in enumerate(sym.M_links):
        f = sp.lambdify((sym.q,), M_i, modules="numpy")
        got = np.array([np.asarray(f(x), dtype=float) for x in q])
        assert_close(got, expected[:, i])


def test_one_state_and_a_batch():
    model = load_robot("planar_3r")
    f = symbolic_model(model).numeric_functions()
    q, qd, _ = random_states(3, model.n)
    assert f["M"](q[0]).shape == (3, 3) and f["M"](q).shape == (N_STATES, 3, 3)
    assert f["G"](q[0]).shape == (3,) and f["K"](q[0], qd[0]).shape == ()
    np.testing.assert_array_equal(f["C_slides"](q, qd)[4], f["C_slides"](q[4], qd[4]))
    with pytest.raises(DynamicsError, match="shape"):
        f["M"](q[0, :2])


def test_rotor_inertia_is_folded_in():
    """Pendulum + motor (§4, §8): M = I_c,yy + m r² + I_m N², as the engine's I^i += I_m N² h hᵀ."""
    model = load_robot("pendulum_motor")
    sym = symbolic_model(model, numeric=False)
    names = {s.name: s for s in sym.parameters}
    Im, N, m, r, I = (names[k] for k in ("Im1", "N1", "m1", "r1", "Ic1yy"))
    assert sp.expand(sym.M[0, 0] - (I + m * r**2 + Im * N**2)) == 0
    q = np.array([[0.3]])
    assert_close(symbolic_model(model).numeric_functions()["M"](q), mass_matrix(model, q))
    bare = model.replace(rotor_inertia=np.zeros(1))
    M_bare = float(symbolic_model(bare).M[0, 0])
    assert M_bare == pytest.approx(0.02 + 1.0 * 0.5**2, abs=1e-12)
    assert_close(M_bare, mass_matrix(bare, q)[0, 0, 0])


def test_edited_masses_and_values():
    """A new mass (a lesson's slider) reuses the cached derivation and gives the engine's M."""
    model = load_robot("planar_2r")
    edited = model.replace_body(1, mass=3.0)
    q, qd, _ = random_states(5, 2)
    for sym in (symbolic_model(edited), symbolic_model(model, values={"m2": 3.0})):
        f = sym.numeric_functions()
        assert_close(f["M"](q), mass_matrix(edited, q))
        assert_close(f["C_slides"](q, qd), coriolis_matrix(edited, q, qd, form="slides"))
        assert_close(f["G"](q), gravity_vector(edited, q))
    with pytest.raises(DynamicsError, match="no parameter m9"):
        symbolic_model(model, values={"m9": 1.0})


# =============================================================================================
# The slides' closed forms (SYLLABUS §10)
# =============================================================================================


def test_2r_symbols_are_the_slides(arm2r):
    """p_12 = l₁x₁, r_c1 = r₁x₁, r_c2 = −r₂y₂, g = −g x₀; only the parameters that matter."""
    model = load_robot("planar_2r")
    values = {s.name: v for s, v in arm2r.values.items()}
    assert set(values) == {"m1", "m2", "r1", "r2", "l1", "Ic1zz", "Ic2zz", "g"}
    assert values["m2"] == model.mass[1] and values["r2"] == -model.com[1][1]
    assert values["l1"] == model.T_tree[1][0, 3] and values["Ic2zz"] == model.inertia[1][2, 2]
    assert values["g"] == pytest.approx(9.81)


def test_2r_closed_forms_in_pi(arm2r):
    """M, C (slides' choice) and G of §10 in π₁ … π₅, the π's written out."""
    definitions, _ = slides_2r_parameters(arm2r)
    p1, p2, p3, p4, p5 = definitions
    th1, th2 = arm2r.q
    dth1, dth2 = arm2r.qd
    s1, s2, c2, c12 = sp.sin(th1), sp.sin(th2), sp.cos(th2), sp.cos(th1 + th2)
    M = sp.Matrix([[p1 + 2 * p2 * s2, p3 + p2 * s2], [p3 + p2 * s2, p3]])
    C = sp.Matrix(
        [
            [0, p2 * c2 * (2 * dth1 + dth2)],
            [-p2 * c2 * (2 * dth1 + dth2) / 2, p2 * c2 * dth1 / 2],
        ]
    )
    G = sp.Matrix([-p4 * s1 + p5 * c12, p5 * c12])
    written_out = definitions
    assert is_zero(M.xreplace(written_out) - arm2r.M)
    assert is_zero(C.xreplace(written_out) - arm2r.C_slides)
    assert is_zero(G.xreplace(written_out) - arm2r.G)


def test_2r_regressor_rows(arm2r):
    """τ = Y Π with §10's rows, from M, C, G; and Y Π = τ against RNEA at random states."""
    Y, Pi, definitions = slides_2r_regressor(arm2r)
    th1, th2 = arm2r.q
    dth1, dth2 = arm2r.qd
    ddth1, ddth2 = arm2r.qdd
    s1, s2, c2, c12 = sp.sin(th1), sp.sin(th2), sp.cos(th2), sp.cos(th1 + th2)
    rows = sp.Matrix(
        [
            [ddth1, s2 * (2 * ddth1 + ddth2) + c2 * (2 * dth1 * dth2 + dth2**2), ddth2, -s1, c12],
            [0, s2 * ddth1 - c2 * dth1**2, ddth1 + ddth2, 0, c12],
        ]
    )
    assert Y.shape == (2, 5)
    assert is_zero(Y - rows)
    model = load_robot("planar_2r")
    values = dict(arm2r.values)
    Pi_value = np.array([float(definitions[p].xreplace(values)) for p in Pi])
    f = sp.lambdify((arm2r.q, arm2r.qd, arm2r.qdd), Y, modules="numpy")
    q, qd, qdd = random_states(13, 2)
    got = np.array(
        [np.asarray(f(*x), dtype=float) @ Pi_value for x in zip(q, qd, qdd, strict=True)]
    )
    assert_close(got, rnea(model, q, qd, qdd))


def test_pp_closed_form():
    """Planar cartesian PP arm (§10): M = diag(m₁ + m₂, m₂), C = 0, G = [(m₁ + m₂) g, 0]."""
    sym = symbolic_model(load_robot("planar_pp"), numeric=False)
    names = {s.name: s for s in sym.parameters}
    m1, m2, g = names["m1"], names["m2"], names["g"]
    assert set(names) == {"m1", "m2", "g"}
    assert is_zero(sym.M - sp.diag(m1 + m2, m2))
    assert sym.C_slides == sp.zeros(2, 2) and sym.C_christoffel == sp.zeros(2, 2)
    assert is_zero(sym.G - sp.Matrix([(m1 + m2) * g, 0]))


# =============================================================================================
# Properties of the model (SYLLABUS §7)
# =============================================================================================


@pytest.mark.parametrize("name", ["planar_2r", "planar_3r"])
def test_passivity(name):
    """θ̇ᵀ(Ṁ − 2C)θ̇ = 0 for both C; Ṁ − 2C skew for Christoffel's, not for the slides'."""
    sym = symbolic_model(load_robot(name), numeric=False)
    qd = sp.Matrix(sym.qd)
    M_dot = sum(
        (sym.M.diff(q_k) * dq_k for q_k, dq_k in zip(sym.q, sym.qd, strict=True)),
        sp.zeros(sym.n, sym.n),
    )
    for form in ("slides", "christoffel"):
        N = M_dot - 2 * sym.C(form)
        assert is_zero(qd.T * N * qd)
    N_chr = M_dot - 2 * sym.C_christoffel
    assert is_zero(N_chr + N_chr.T)
    N_slides = M_dot - 2 * sym.C_slides
    assert not is_zero(N_slides + N_slides.T)


def test_2r_slides_passivity_diagonal(arm2r):
    """§7: with the slides' C the 2R arm's N has diagonal 2π₂cθ₂θ̇₂ and −π₂cθ₂θ̇₁."""
    definitions, _ = slides_2r_parameters(arm2r)
    p2 = definitions[sp.Symbol("pi_2", real=True)]
    (_, th2), (dth1, dth2) = arm2r.q, arm2r.qd
    M_dot = arm2r.M.diff(arm2r.q[0]) * dth1 + arm2r.M.diff(th2) * dth2
    N = M_dot - 2 * arm2r.C_slides
    assert is_zero(N[0, 0] - 2 * p2 * sp.cos(th2) * dth2)
    assert is_zero(N[1, 1] + p2 * sp.cos(th2) * dth1)


# =============================================================================================
# Printing, timing, packaging, errors
# =============================================================================================


@pytest.mark.parametrize("name", PLANAR)
@pytest.mark.parametrize("numeric", [False, True])
def test_latex_converts_to_mathml(name, numeric):
    sym = symbolic_model(load_robot(name), numeric=numeric)
    for short in (False, True):
        equations = sym.latex(short=short)
        assert set(equations) == {"M", "C_slides", "C_christoffel", "G", "K", "P"}
        for key, text in equations.items():
            assert r"\operatorname" not in text and r"\left" not in text, (key, text)
            assert "<math" in convert(text), (key, text)
        assert r"\begin{bmatrix}" in equations["M"]
    if name == "planar_2r":
        assert r"\dot{\theta}_{1}" in sym.latex()["C_slides"]
        assert r"\sin" in sym.latex()["M"] and "s_{2}" in sym.latex(short=True)["M"]


def test_2r_regressor_latex_converts(arm2r):
    Y, _, _ = slides_2r_regressor(arm2r)
    text = arm2r.to_latex(Y, short=True)
    assert r"\ddot{\theta}_{1}" in text and "c_{12}" in text
    convert(text)


def test_3r_derivation_time_and_cache():
    """A 3-link planar arm in well under 10 s from a cold cache; a cached structure is fast."""
    symbolic_module._CACHE.clear()
    model = load_robot("planar_3r")
    t0 = time.perf_counter()
    symbolic_model(model, numeric=False)
    cold = time.perf_counter() - t0
    t0 = time.perf_counter()
    symbolic_model(model.replace_body(2, mass=0.5))  # same structure: substitution only
    warm = time.perf_counter() - t0
    assert cold < 10.0, f"symbolic_model(planar_3r) took {cold:.1f} s"
    assert warm < 0.5, f"a cached structure took {warm:.2f} s"


@pytest.mark.slow
def test_package_import_does_not_load_sympy():
    code = "import sys, app.dynamics; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_errors(arm2r):
    model = load_robot("planar_2r")
    with pytest.raises(DynamicsError, match="stacked"):
        symbolic_model(RobotModel.stack([model, model]))
    with pytest.raises(DynamicsError, match="form"):
        arm2r.C("lagrange")
    with pytest.raises(DynamicsError, match="planar 2R"):
        slides_2r_parameters(symbolic_model(load_robot("planar_3r"), numeric=False))
    with pytest.raises(DynamicsError, match="planar 2R"):
        slides_2r_parameters(symbolic_model(model))
    a, b, x = sp.symbols("a b x")
    with pytest.raises(DynamicsError, match="not linear"):
        linear_parameters(sp.Matrix([a * b * x]), [a, b])
    with pytest.raises(DynamicsError, match="no parameter multiplies"):
        linear_parameters(sp.Matrix([a * x + 1]), [a])
    assert linear_parameters(sp.Matrix([a * x + b * x**2]), [a, b]) == sp.Matrix([[x, x**2]])
    p = sp.Symbol("p")
    with pytest.raises(DynamicsError, match="still has"):
        rewrite_in_parameters(a * x + b, {p: a * b}, [a])
