"""The quantities a lesson can name (``lessons/README.md``), each a route to a number.

A value spec is a mapping ``{quantity: NAME, <arguments>, robot?, edits?, entry?}`` or
``{value: literal}``. :func:`check_value_spec` validates one when a lesson loads (the quantity
exists, its arguments are known, names refer to the exercise's parameters); :func:`evaluate`
computes it. The table is fixed here: a lesson file names routes, it never carries code.

Engine routes use :mod:`app.dynamics`; ``closed.*`` are the SYLLABUS's closed forms written out
here independently of the engine; ``numeric.*``, ``simulate.*``, ``rigid_body.*``, ``identify.*``
and ``symbolic.*`` integrate, simulate, identify or derive symbolically.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from typing import Any

import numpy as np

# quantity → (function(model, args) -> array, allowed argument names)
QUANTITIES: dict[str, tuple[Callable, frozenset[str]]] = {}
COMMON = frozenset({"quantity", "robot", "edits", "entry"})


def _route(name: str, *args: str):
    def register(f):
        QUANTITIES[name] = (f, frozenset(args))
        return f

    return register


def _vec(a, key, n=None, default=None):
    if key not in a:
        if default is not None:
            return np.asarray(default, dtype=float)
        raise ValueError(f"needs '{key}'")
    v = np.asarray(a[key], dtype=float)
    if n is not None and v.shape != (n,):
        raise ValueError(f"'{key}' must have {n} entries, got shape {v.shape}")
    return v


def _form(a) -> str:
    form = a.get("form", "slides")
    if form not in ("slides", "christoffel"):
        raise ValueError(f"form must be slides or christoffel, got {form!r}")
    return form


# ---------------------------------------------------------------------- the engine
def _dyn():
    import app.dynamics as d

    return d


@_route("mass_matrix", "q")
def _M(m, a):
    return _dyn().mass_matrix(m, _vec(a, "q", m.n))


@_route("coriolis_matrix", "q", "qd", "form")
def _C(m, a):
    return _dyn().coriolis_matrix(m, _vec(a, "q", m.n), _vec(a, "qd", m.n), form=_form(a))


@_route("coriolis_vector", "q", "qd", "form")
def _Cqd(m, a):
    return _C(m, a) @ _vec(a, "qd", m.n)


@_route("gravity_vector", "q")
def _G(m, a):
    return _dyn().gravity_vector(m, _vec(a, "q", m.n))


@_route("mass_matrix_dot", "q", "qd")
def _Mdot(m, a):
    return _dyn().mass_matrix_dot(m, _vec(a, "q", m.n), _vec(a, "qd", m.n))


@_route("passivity_matrix", "q", "qd", "form")
def _N(m, a):
    return _Mdot(m, a) - 2.0 * _C(m, a)


@_route("skew_defect", "q", "qd", "form")
def _skew(m, a):
    N = _N(m, a)
    return np.array(np.linalg.norm(N + N.T))


@_route("quadratic_form", "q", "qd", "form", "x")
def _xNx(m, a):
    x = _vec(a, "x", m.n, default=a.get("qd"))
    return np.array(x @ _N(m, a) @ x)


@_route("kinetic_energy", "q", "qd")
def _K(m, a):
    return np.asarray(_dyn().kinetic_energy(m, _vec(a, "q", m.n), _vec(a, "qd", m.n)))


@_route("kinetic_energy_matrix", "q", "qd")
def _K_matrix(m, a):
    qd = _vec(a, "qd", m.n)
    return np.array(0.5 * qd @ _M(m, a) @ qd)


@_route("potential_energy", "q")
def _P(m, a):
    return np.asarray(_dyn().potential_energy(m, _vec(a, "q", m.n)))


def _no_gravity(m):
    return m.replace(gravity=np.zeros(3))


def _flag(a, key: str, default: bool) -> bool:
    v = a.get(key, default)
    if not isinstance(v, bool):
        raise ValueError(f"'{key}' must be true or false, got {v!r}")
    return v


@_route("rnea", "q", "qd", "qdd", "f_ext", "gravity")
def _rnea(m, a):
    """τ by the RNEA; f_ext (6) the wrench the end effector applies on its environment."""
    m = m if _flag(a, "gravity", True) else _no_gravity(m)
    f_ext = _vec(a, "f_ext", 6) if "f_ext" in a else None
    return _dyn().rnea(m, _vec(a, "q", m.n), _vec(a, "qd", m.n), _vec(a, "qdd", m.n), f_ext)


@_route("lagrange_tau", "q", "qd", "qdd", "form")
def _lagrange(m, a):
    qd, qdd = _vec(a, "qd", m.n), _vec(a, "qdd", m.n)
    return _M(m, a) @ qdd + _C(m, a) @ qd + m.friction * qd + _G(m, a)


@_route("aba", "q", "qd", "tau")
def _aba(m, a):
    return _dyn().aba(m, _vec(a, "q", m.n), _vec(a, "qd", m.n), _vec(a, "tau", m.n))


@_route("mass_matrix_forward", "q", "qd", "tau")
def _mm_forward(m, a):
    qd, tau = _vec(a, "qd", m.n), _vec(a, "tau", m.n)
    rhs = tau - _C(m, {**a, "form": "christoffel"}) @ qd - m.friction * qd - _G(m, a)
    return np.linalg.solve(_M(m, a), rhs)


@_route("regressor_tau", "q", "qd", "qdd")
def _regressor_tau(m, a):
    from app.dynamics.regressor import parameter_vector, regressor

    q, qd, qdd = _vec(a, "q", m.n), _vec(a, "qd", m.n), _vec(a, "qdd", m.n)
    return regressor(m, q, qd, qdd, friction=True) @ parameter_vector(m, friction=True)


@_route("power", "qd", "tau")
def _power(m, a):
    return np.array(_vec(a, "qd", m.n) @ _vec(a, "tau", m.n))


# ---------------------------------------------------------------------- closed forms
def _pi_2r(m) -> np.ndarray:
    """π₁…π₅ of SYLLABUS §10 (corrected π₄) from the model's numbers
    (:func:`app.dynamics.regressor.planar_2r_pi`, which checks the slides' frames)."""
    from app.dynamics.regressor import planar_2r_pi

    return planar_2r_pi(m)


def _need(m, name: str):
    if m.name != name:
        raise ValueError(f"this closed form is for {name}, the robot is {m.name}")


@_route("closed.planar_2r.pi")
def _pi(m, a):
    _need(m, "planar_2r")
    return _pi_2r(m)


@_route("closed.planar_2r.M", "q")
def _M_2r(m, a):
    _need(m, "planar_2r")
    p1, p2, p3, _, _ = _pi_2r(m)
    s2 = np.sin(_vec(a, "q", 2)[1])
    return np.array([[p1 + 2 * p2 * s2, p3 + p2 * s2], [p3 + p2 * s2, p3]])


@_route("closed.planar_2r.C", "q", "qd")
def _C_2r(m, a):
    _need(m, "planar_2r")
    p2 = _pi_2r(m)[1]
    c2 = np.cos(_vec(a, "q", 2)[1])
    d1, d2 = _vec(a, "qd", 2)
    return np.array(
        [[0.0, p2 * c2 * (2 * d1 + d2)], [-0.5 * p2 * c2 * (2 * d1 + d2), 0.5 * p2 * c2 * d1]]
    )


@_route("closed.planar_2r.G", "q")
def _G_2r(m, a):
    _need(m, "planar_2r")
    _, _, _, p4, p5 = _pi_2r(m)
    t1, t2 = _vec(a, "q", 2)
    return np.array([-p4 * np.sin(t1) + p5 * np.cos(t1 + t2), p5 * np.cos(t1 + t2)])


@_route("closed.planar_2r.regressor_tau", "q", "qd", "qdd")
def _Y_2r(m, a):
    """Y Π with SYLLABUS §10's rows (:func:`app.dynamics.regressor.planar_2r_regressor`)."""
    from app.dynamics.regressor import planar_2r_regressor

    _need(m, "planar_2r")
    Y = planar_2r_regressor(_vec(a, "q", 2), _vec(a, "qd", 2), _vec(a, "qdd", 2))
    return Y @ _pi_2r(m)


@_route("closed.planar_pp.M", "q")
def _M_pp(m, a):
    _need(m, "planar_pp")
    m1, m2 = float(m.mass[0]), float(m.mass[1])
    return np.diag([m1 + m2, m2])


@_route("closed.planar_pp.C", "q", "qd")
def _C_pp(m, a):
    _need(m, "planar_pp")
    return np.zeros((2, 2))


@_route("closed.planar_pp.G", "q")
def _G_pp(m, a):
    _need(m, "planar_pp")
    return np.array([(m.mass[0] + m.mass[1]) * np.linalg.norm(m.gravity), 0.0])


def _num(a, key) -> float:
    if key not in a:
        raise ValueError(f"needs '{key}'")
    return float(a[key])


@_route("closed.box_inertia", "mass", "size")
def _box(m, a):
    mass = _num(a, "mass")
    lx, ly, lz = _vec(a, "size", 3)
    return mass / 12 * np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])


@_route("closed.cylinder_inertia", "mass", "radius", "height")
def _cyl(m, a):
    mass, r, h = _num(a, "mass"), _num(a, "radius"), _num(a, "height")
    side = mass * (3 * r**2 + h**2) / 12
    return np.diag([side, side, mass * r**2 / 2])


@_route("closed.sphere_inertia", "mass", "radius")
def _sph(m, a):
    return 0.4 * _num(a, "mass") * _num(a, "radius") ** 2 * np.eye(3)


@_route("closed.rod_inertia", "mass", "length")
def _rod(m, a):
    return _num(a, "mass") * _num(a, "length") ** 2 / 12 * np.diag([1.0, 1.0, 0.0])


@_route("numeric.solid_inertia", "shape", "mass", "size", "radius", "height")
def _solid(m, a):
    import trimesh

    from app.dynamics import mesh_inertia

    shape = a.get("shape")
    if shape == "box":
        mesh = trimesh.creation.box(extents=_vec(a, "size", 3))
    elif shape == "cylinder":
        mesh = trimesh.creation.cylinder(
            radius=_num(a, "radius"), height=_num(a, "height"), sections=256
        )
    elif shape == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=5, radius=_num(a, "radius"))
    else:
        raise ValueError(f"shape must be box, cylinder or sphere, got {shape!r}")
    return mesh_inertia(mesh, mass=_num(a, "mass")).inertia


@_route("closed.parallel_axis", "mass", "inertia", "r")
def _parallel(m, a):
    mass, I_c, r = _num(a, "mass"), np.asarray(a["inertia"], float), _vec(a, "r", 3)
    return I_c + mass * (r @ r * np.eye(3) - np.outer(r, r))


@_route("closed.kinetic_energy_body", "mass", "inertia", "v_c", "w")
def _K_body(m, a):
    v, w, I_c = _vec(a, "v_c", 3), _vec(a, "w", 3), np.asarray(a["inertia"], float)
    return np.array(0.5 * _num(a, "mass") * v @ v + 0.5 * w @ I_c @ w)


@_route("closed.kinetic_energy_point", "mass", "inertia", "r", "v_o", "w")
def _K_point(m, a):
    """K from a point O of the body (slide 8): ½ m v_oᵀv_o + m v_oᵀ(ω × r) + ½ ωᵀ I_O ω."""
    mass, r, v, w = _num(a, "mass"), _vec(a, "r", 3), _vec(a, "v_o", 3), _vec(a, "w", 3)
    I_O = _parallel(m, a)
    return np.array(0.5 * mass * v @ v + mass * v @ np.cross(w, r) + 0.5 * w @ I_O @ w)


@_route("closed.reflected_inertia")
def _reflected(m, a):
    k = int(np.flatnonzero(np.asarray(m.rotor_inertia) > 0)[0]) if np.any(m.rotor_inertia) else 0
    return np.array(float(m.rotor_inertia[k]) * float(m.reduction[k]) ** 2)


@_route("closed.precession_rate", "inertia", "w")
def _precession_closed(m, a):
    I = np.asarray(a["inertia"], float)
    w = _vec(a, "w", 3)
    return np.array((I[2, 2] - I[0, 0]) / I[0, 0] * w[2])


# ---------------------------------------------------------------------- simulation
def _simulated_energy(m, a):
    from app.dynamics import control
    from app.dynamics.simulate import simulate

    q, qd = _vec(a, "q", m.n), _vec(a, "qd", m.n)
    kind = a.get("controller", "none")
    gains = a.get("gains", {}) or {}
    if kind == "none":
        law = None
    elif kind == "damping":  # τ = −K_d θ̇ (a law of the compiled loop: K_p = 0, θ_d = 0)
        law = dataclasses.replace(
            control.ControlLaw.zeros(1, m.n), K_d=np.full((1, m.n), float(gains.get("K_d", 1.0)))
        )
    else:
        raise ValueError(f"controller must be none or damping here, got {kind!r}")
    run = simulate(
        m,
        q,
        qd,
        float(a.get("duration", 2.0)),
        float(a.get("dt", 0.005)),
        law,
        method=a.get("method", "rk4"),
    )
    return run.E


@_route("simulate.energy_drift", "q", "qd", "duration", "dt", "method", "controller", "gains")
def _drift(m, a):
    E = _simulated_energy(m, a)
    return np.array(np.max(np.abs(E - E[0])))


@_route("simulate.energy_rise", "q", "qd", "duration", "dt", "method", "controller", "gains")
def _rise(m, a):
    return np.array(np.max(np.diff(_simulated_energy(m, a))))


def _rigid_body_run(a):
    from app.dynamics import rigid_body as rb

    I = np.asarray(a["inertia"], float)
    w0 = _vec(a, "w", 3)
    return (
        rb,
        I,
        w0,
        rb.simulate(
            rb.RigidBody(I, 1.0),
            np.eye(3),
            w0,
            float(a.get("duration", 10.0)),
            float(a.get("dt", 1e-3)),
        ),
    )


@_route("rigid_body.energy_drift", "inertia", "w", "duration", "dt")
def _rb_energy(m, a):
    _, _, _, run = _rigid_body_run(a)
    E = np.asarray(run.energy)
    return np.array(np.max(np.abs(E - E[0])) / abs(E[0]))


@_route("rigid_body.momentum_drift", "inertia", "w", "duration", "dt")
def _rb_momentum(m, a):
    _, _, _, run = _rigid_body_run(a)
    L = np.asarray(run.angular_momentum_world)
    return np.array(np.max(np.linalg.norm(L - L[0], axis=-1)) / np.linalg.norm(L[0]))


@_route("rigid_body.precession_rate", "inertia", "w", "duration", "dt")
def _rb_precession(m, a):
    """The rate at which the body-frame ω turns about the symmetry axis z (from the run)."""
    _, _, _, run = _rigid_body_run(a)
    w = np.asarray(run.w)
    angle = np.unwrap(np.arctan2(w[:, 1], w[:, 0]))
    t = np.asarray(run.t)
    return np.array(np.polyfit(t, angle, 1)[0])


@_route("identify.planar_2r", "noise", "duration", "dt", "seed")
def _identify(m, a):
    """Π̂ by least squares from a simulated excitation (sum of sinusoids), τ by the RNEA with
    Gaussian noise of ``noise`` N·m added, Y by SYLLABUS §10's rows."""
    from app.dynamics import rnea
    from app.dynamics.regressor import excitation_trajectory, identify, planar_2r_regressor

    _need(m, "planar_2r")
    seed = int(a.get("seed", 0))
    _, q, qd, qdd = excitation_trajectory(
        m, float(a.get("duration", 10.0)), float(a.get("dt", 0.01)), seed=seed
    )
    T = rnea(m, q, qd, qdd)
    noise = float(a.get("noise", 0.0))
    if noise:
        T = T + np.random.default_rng(seed + 1).normal(0.0, noise, T.shape)
    Y = planar_2r_regressor(q, qd, qdd)
    return np.asarray(identify(Y.reshape(-1, 5), T.reshape(-1)).P_hat)


@functools.lru_cache(maxsize=16)
def _symbolic(m):
    from app.dynamics.symbolic import symbolic_model

    return symbolic_model(m).numeric_functions()


@_route("symbolic.M", "q")
def _sym_M(m, a):
    return np.asarray(_symbolic(m)["M"](_vec(a, "q", m.n)), dtype=float)


@_route("symbolic.G", "q")
def _sym_G(m, a):
    return np.asarray(_symbolic(m)["G"](_vec(a, "q", m.n)), dtype=float).ravel()


@_route("symbolic.C", "q", "qd", "form")
def _sym_C(m, a):
    key = "C_slides" if _form(a) == "slides" else "C_christoffel"
    return np.asarray(_symbolic(m)[key](_vec(a, "q", m.n), _vec(a, "qd", m.n)), dtype=float)


# ---------------------------------------------------------------------- §12, §15
@_route("ee_jacobian", "q")
def _J(m, a):
    return _dyn().ee_jacobian(m, _vec(a, "q", m.n))


def _ops(m, a):
    from app.dynamics.spatial_operators import spatial_operators

    return spatial_operators(m, _vec(a, "q", m.n), _vec(a, "qd", m.n, default=np.zeros(m.n)))


@_route("spatial.mass_matrix", "q")
def _ops_M(m, a):
    """H*Φ*MΦH (slide 59)."""
    return _ops(m, a).mass_matrix()


@_route("spatial.coriolis_vector", "q", "qd")
def _ops_C(m, a):
    """H*Φ*(MΦa + b)."""
    return _ops(m, a).coriolis_times_qd()


@_route("spatial.gravity", "q")
def _ops_G(m, a):
    """H*Φ*MΦEα₀."""
    return _ops(m, a).gravity()


@_route("spatial.jacobian_transpose", "q")
def _ops_JT(m, a):
    """H*Φ*B."""
    return _ops(m, a).jacobian_transpose()


def _opspace(m, a):
    from app.dynamics.operational import operational_space

    q, qd = _vec(a, "q", m.n), _vec(a, "qd", m.n, default=np.zeros(m.n))
    return operational_space(m, q, qd, a.get("task", "planar"))


@_route("operational.mass_matrix", "q", "task")
def _M_bar(m, a):
    """M̄ = J⁻ᵀ M J⁻¹."""
    return _opspace(m, a).M_bar


@_route("operational.mass_matrix_inverse_route", "q", "task")
def _M_bar_inverse(m, a):
    """(J M⁻¹ Jᵀ)⁻¹, another route to M̄."""
    from app.dynamics.operational import task_jacobian

    q = _vec(a, "q", m.n)
    J = task_jacobian(m, q, a.get("task", "planar"))
    return np.linalg.inv(J @ np.linalg.solve(_M(m, a), J.T))


@_route("operational.gravity", "q", "task")
def _G_bar(m, a):
    """Ḡ = J⁻ᵀ G."""
    return _opspace(m, a).G_bar


@_route("operational.force", "q", "tau", "task")
def _f_task(m, a):
    """f = J⁻ᵀ τ."""
    return _opspace(m, a).force(_vec(a, "tau", m.n))


@_route("operational.effective_masses", "q", "task")
def _eff_masses(m, a):
    """The end-effector inertia ellipsoid's effective masses 1/μ_i (kg), μ_i the eigenvalues of
    Λ_v⁻¹ = J_v M⁻¹ J_vᵀ (the linear rows), smallest first."""
    ell = _opspace(m, a).ellipsoid
    if ell is None:
        raise ValueError("the task has no linear rows: no inertia ellipsoid")
    return np.sort(np.asarray(ell.effective_mass, dtype=float))


@_route("operational.effective_masses_inverse_route", "q", "task")
def _eff_masses_inv(m, a):
    """The same masses from M̄ = J⁻ᵀ M J⁻¹ (no M⁻¹): 1/eig of the linear block of M̄⁻¹."""
    from app.dynamics.operational import make_task

    ops = _opspace(m, a)
    rows = list(make_task(m, a.get("task", "planar")).linear_rows)
    return np.sort(1.0 / np.linalg.eigvalsh(np.linalg.inv(ops.M_bar)[np.ix_(rows, rows)]))


@_route("operational.condition", "q", "task")
def _cond(m, a):
    return np.array(_opspace(m, a).cond)


# ---------------------------------------------------------------------- §11, §14, §16
def _link(m, a) -> int:
    link = a.get("link", m.n)
    k = int(link) - 1
    if not 0 <= k < m.n:
        raise ValueError(f"link must be 1…{m.n}, got {link!r}")
    return k


@_route("rnea_trace.V", "q", "qd", "qdd", "link")
def _trace_V(m, a):
    """V_i = [v_i; ω_i] of link i from the RNEA's forward sweep (slides 47–50)."""
    zero = np.zeros(m.n)
    tr = _dyn().rnea_trace(m, _vec(a, "q", m.n), _vec(a, "qd", m.n), _vec(a, "qdd", m.n, zero))
    return tr.V[_link(m, a)]


@_route("rnea_trace.alpha", "q", "qd", "qdd", "link")
def _trace_alpha(m, a):
    """α_i = [v̇_i; ω̇_i] of link i from the forward sweep (with the base's −g)."""
    zero = np.zeros(m.n)
    tr = _dyn().rnea_trace(m, _vec(a, "q", m.n), _vec(a, "qd", m.n), _vec(a, "qdd", m.n, zero))
    return tr.alpha[_link(m, a)]


@_route("jacobian_velocity", "q", "qd", "link")
def _J_V(m, a):
    """J_i(θ) θ̇ for link i's origin (slide 23): another route to V_i."""
    J = _dyn().partial_jacobians(m, _vec(a, "q", m.n))
    return J[_link(m, a)] @ _vec(a, "qd", m.n)


@_route("rnea_trace.f", "q", "qd", "qdd", "link")
def _trace_f(m, a):
    """f_i = [F_i; T_i], the wrench through joint i about O_i (backward sweep)."""
    tr = _dyn().rnea_trace(m, _vec(a, "q", m.n), _vec(a, "qd", m.n), _vec(a, "qdd", m.n))
    return tr.f[_link(m, a)]


@_route("aba_trace.D", "q", "qd", "tau")
def _trace_D(m, a):
    """D_i = H_iᵀ P_i H_i of the articulated-body algorithm (slides 62–65)."""
    tr = _dyn().aba_trace(m, _vec(a, "q", m.n), _vec(a, "qd", m.n), _vec(a, "tau", m.n))
    return tr.D


def _chain(m):
    from app.dynamics.closed_chain import closed_chain_spec
    from app.dynamics.library import robot_info

    return closed_chain_spec(robot_info(m.name))


def _chain_run(m, a):
    from app.dynamics.closed_chain import project_state, simulate_closed_chain

    spec = _chain(m)
    q0, qd0 = project_state(m, spec, _vec(a, "q", m.n), _vec(a, "qd", m.n, np.zeros(m.n)))
    push = _vec(a, "tau", m.n, np.zeros(m.n))
    return simulate_closed_chain(
        m,
        spec,
        q0,
        qd0,
        float(a.get("duration", 5.0)),
        float(a.get("dt", 0.005)),
        (lambda q, qd, t: push) if np.any(push) else None,
        baumgarte=tuple(float(x) for x in a.get("baumgarte", (10.0, 10.0))),
        project=bool(a.get("project", True)),
    )


@_route("closed_chain.drift", "q", "qd", "tau", "duration", "dt", "project", "baumgarte")
def _chain_drift(m, a):
    """max |φ| along a simulation of the closed chain (slides 72–73)."""
    return np.array(np.max(np.abs(_chain_run(m, a).phi)))


@_route("closed_chain.energy_balance", "q", "qd", "tau", "duration", "dt", "project", "baumgarte")
def _chain_balance(m, a):
    """max |E(t) − E(0) − (∫θ̇ᵀτ − ∫θ̇ᵀFθ̇)| along the run: the rail does no work."""
    run = _chain_run(m, a)
    return np.array(np.max(np.abs(run.energy - run.energy[0] - (run.work_tau - run.work_friction))))


@_route("closed_chain.wrench", "q", "qd", "tau")
def _chain_lambda(m, a):
    """λ from the slides' system [[M, Aᵀ], [A, 0]] (the wrench the carriage applies on the arm)."""
    from app.dynamics.closed_chain import constrained_forward_dynamics, project_state

    spec = _chain(m)
    q, qd = project_state(m, spec, _vec(a, "q", m.n), _vec(a, "qd", m.n, np.zeros(m.n)))
    return constrained_forward_dynamics(m, spec, q, qd, _vec(a, "tau", m.n, np.zeros(m.n)))[1]


@_route("closed_chain.wrench_free_route", "q", "qd", "tau")
def _chain_lambda_free(m, a):
    """λ = (A M⁻¹ Aᵀ)⁻¹ (−Ȧθ̇ − A θ̈_free), θ̈_free from the ABA of the open chain."""
    from app.dynamics.closed_chain import constraint, project_state

    spec = _chain(m)
    q, qd = project_state(m, spec, _vec(a, "q", m.n), _vec(a, "qd", m.n, np.zeros(m.n)))
    tau = _vec(a, "tau", m.n, np.zeros(m.n))
    _, A, Adot_qd = constraint(m, spec, q, qd)
    free = _dyn().aba(m, q, qd, tau)
    Minv_At = np.linalg.solve(_dyn().mass_matrix(m, q), A.T)
    return np.linalg.solve(A @ Minv_At, -Adot_qd - A @ free)


# ---------------------------------------------------------------------- §13 (slide 61)
def _uses(m, a, x=None, wrench=None):
    """Slide 61's uses at q by the RNEA's sweeps (:func:`app.dynamics.rnea.recursion_uses`)."""
    from app.dynamics.rnea import recursion_uses

    x = np.zeros(m.n) if x is None else x
    return recursion_uses(m, _vec(a, "q", m.n), x, np.zeros(6) if wrench is None else wrench)


@_route("recursion.gravity", "q")
def _rec_G(m, a):
    """RNEA with θ̇ = θ̈ = 0 and f_ext = 0: τ = G(θ) (use 2)."""
    return _uses(m, a).G


@_route("recursion.jacobian_transpose_times", "q", "wrench")
def _rec_JTv(m, a):
    """RNEA with f_ext = v, α₀ = 0, θ̇ = θ̈ = 0: τ = Jᵀ v (use 3)."""
    return _uses(m, a, wrench=_vec(a, "wrench", 6)).JT_v


@_route("recursion.jacobian_times", "q", "x")
def _rec_Jx(m, a):
    """The forward sweep's end-effector V_{n+1} = Φ_{n+1,n}V_n with θ̇ = x, α₀ = 0 (use 4)."""
    return _uses(m, a, x=_vec(a, "x", m.n)).J_x


@_route("recursion.jacobian_dot_times", "q", "x")
def _rec_Jdx(m, a):
    """Its α_{n+1} = Φ_{n+1,n}α_n + a_{n+1} with θ̈ = 0 (use 5)."""
    return _uses(m, a, x=_vec(a, "x", m.n)).Jdot_x


@_route("direct.jacobian_transpose_times", "q", "wrench")
def _dir_JTv(m, a):
    return _dyn().ee_jacobian(m, _vec(a, "q", m.n)).T @ _vec(a, "wrench", 6)


@_route("direct.jacobian_times", "q", "x")
def _dir_Jx(m, a):
    return _dyn().ee_jacobian(m, _vec(a, "q", m.n)) @ _vec(a, "x", m.n)


def _jdot_fd(m, q, x, eps=1e-5):
    """J̇ x with J̇ = dJ/dt along θ̇ = x, by a central difference of J (error ~ eps²)."""
    J = _dyn().ee_jacobian
    return (J(m, q + eps * x) - J(m, q - eps * x)) @ x / (2 * eps)


@_route("direct.jacobian_dot_times", "q", "x")
def _dir_Jdx(m, a):
    return _jdot_fd(m, _vec(a, "q", m.n), _vec(a, "x", m.n))


@_route(
    "simulate.tracking_error",
    "offset",
    "amplitude",
    "omega",
    "duration",
    "dt",
    "controller",
    "gains",
    "model_error",
)
def _tracking(m, a):
    """max_t max_i |θ_d,i − θ_i| tracking θ_d = offset + amplitude sin(ω t), starting on it."""
    from app.dynamics.control import ControlLaw, controller_model

    n = m.n
    offset = _vec(a, "offset", n, np.zeros(n))
    amp = _vec(a, "amplitude", n, np.zeros(n))
    omega = _vec(a, "omega", n, np.ones(n))
    kind = a.get("controller", "computed_torque")
    if kind not in ("computed_torque", "pd_gravity"):
        raise ValueError(f"controller must be computed_torque or pd_gravity, got {kind!r}")
    gains = dict(a.get("gains") or {})
    K_p, K_d = float(gains.get("K_p", 100.0)), float(gains.get("K_d", 20.0))
    ctrl_model = controller_model(m, float(a.get("model_error", 0.0)))
    one = np.ones((1, n))
    law = ControlLaw(
        tau_ff=0 * one,
        K_p=K_p * one,
        K_d=K_d * one,
        offset=offset[None],
        amplitude=amp[None],
        omega=omega[None],
        phase=0 * one,
        gravity_comp=np.array([1.0 if kind == "pd_gravity" else 0.0]),
        computed_torque=np.array([1.0 if kind == "computed_torque" else 0.0]),
        model=ctrl_model,
    )
    from app.dynamics.simulate import simulate

    traj = simulate(
        m,
        offset[None],
        (amp * omega)[None],
        float(a.get("duration", 5.0)),
        float(a.get("dt", 0.005)),
        law,
    )
    Q = np.asarray(traj.q).reshape(len(traj.t), n)
    t = np.asarray(traj.t)[:, None]
    q_d = offset + amp * np.sin(omega * t)
    return np.array(np.max(np.abs(q_d - Q)))


# ---------------------------------------------------------------------- §14, §15 more
def _aba_tr(m, a):
    return _dyn().aba_trace(
        m, _vec(a, "q", m.n), _vec(a, "qd", m.n, np.zeros(m.n)), _vec(a, "tau", m.n, np.zeros(m.n))
    )


@_route("aba_trace.P", "q", "qd", "tau", "link")
def _trace_P(m, a):
    """P_i, the articulated-body inertia of link i about O_i (world axes)."""
    return _aba_tr(m, a).P[_link(m, a)]


@_route("aba_trace.beta", "q", "qd", "tau", "link")
def _trace_beta(m, a):
    """β_i, the articulated-body bias force of link i (f_i = P_i α_i + β_i)."""
    return _aba_tr(m, a).beta[_link(m, a)]


@_route("round_trip.rnea_of_aba", "q", "qd", "tau")
def _rnea_of_aba(m, a):
    """RNEA(θ, θ̇, ABA(θ, θ̇, τ)): τ back when the two algorithms invert each other."""
    q, qd, tau = _vec(a, "q", m.n), _vec(a, "qd", m.n), _vec(a, "tau", m.n)
    return _dyn().rnea(m, q, qd, _dyn().aba(m, q, qd, tau))


@_route("link_spatial_inertia", "q", "link")
def _link_M(m, a):
    """M_i = [[m𝓘, −m r_c×], [m r_c×, I_O]] of link i at O_i, world axes (from the pose and the
    link's own mass, centre of mass and I_c with the rotor's I_m N² h hᵀ folded in (slide 32):
    not the articulated-body sweep)."""
    k = _link(m, a)
    T = _dyn().link_poses(m, _vec(a, "q", m.n))[k]
    R = T[:3, :3]
    mass = float(m.mass[k])
    r = R @ np.asarray(m.com[k], dtype=float)
    I_c = R @ np.asarray(m.effective_inertia[k], dtype=float) @ R.T
    rx = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
    I_O = I_c + mass * (r @ r * np.eye(3) - np.outer(r, r))
    return np.block([[mass * np.eye(3), -mass * rx], [mass * rx, I_O]])


@_route("operational.coriolis", "q", "qd", "task")
def _C_bar(m, a):
    """C̄ẋ = M̄ J M⁻¹ C θ̇ − M̄ J̇ θ̇ (slide 67, as written)."""
    ops = _opspace(m, a)
    q, qd = _vec(a, "q", m.n), _vec(a, "qd", m.n)
    Cqd = _dyn().coriolis_matrix(m, q, qd) @ qd
    M = _dyn().mass_matrix(m, q)
    return ops.M_bar @ ops.J @ np.linalg.solve(M, Cqd) - ops.M_bar @ ops.Jdot_qd


@_route("operational.coriolis_fd", "q", "qd", "task")
def _C_bar_fd(m, a):
    """J⁻ᵀ C θ̇ − M̄ (J̇θ̇ by a central difference of the task Jacobian)."""
    from app.dynamics.operational import task_jacobian

    q, qd = _vec(a, "q", m.n), _vec(a, "qd", m.n)
    task = a.get("task", "planar")
    J = task_jacobian(m, q, task)
    eps = 1e-5
    Jdot_qd = (task_jacobian(m, q + eps * qd, task) - task_jacobian(m, q - eps * qd, task)) @ qd
    Jdot_qd /= 2 * eps
    Cqd = _dyn().coriolis_matrix(m, q, qd) @ qd
    M_bar = _M_bar_inverse(m, a)
    return np.linalg.solve(J.T, Cqd) - M_bar @ Jdot_qd


@_route("operational.push", "q", "force", "task")
def _push_task(m, a):
    """ẍ = M̄⁻¹ f: at rest, gravity compensated, f pushed on the end effector (task rows)."""
    ops = _opspace(m, {**a, "qd": np.zeros(m.n)})
    return np.linalg.solve(ops.M_bar, _vec(a, "force", len(ops.M_bar)))


@_route("joint_space.push", "q", "force", "task")
def _push_joint(m, a):
    """The same ẍ by the joint space: J θ̈, θ̈ = ABA(θ, 0, G + Jᵀ f)."""
    from app.dynamics.operational import task_jacobian

    q = _vec(a, "q", m.n)
    J = task_jacobian(m, q, a.get("task", "planar"))
    f = _vec(a, "force", len(J))
    z = np.zeros(m.n)
    qdd = _dyn().aba(m, q, z, _dyn().gravity_vector(m, q) + J.T @ f)
    return J @ qdd


# ---------------------------------------------------------------------- §16 more
@_route("closed_chain.slides_system", "q", "qd", "tau", "load")
def _chain_slides(m, a):
    """[α_c, f_T] from slides 72–73's block systems (f_T: the arm on the load)."""
    from app.dynamics.closed_chain import project_state, slides_rail_system

    spec = _chain(m)
    q, qd = project_state(m, spec, _vec(a, "q", m.n), _vec(a, "qd", m.n, np.zeros(m.n)))
    load = a.get("load", "separate")
    sol = slides_rail_system(m, spec, q, qd, _vec(a, "tau", m.n, np.zeros(m.n)), load=load)
    return np.concatenate(([sol.alpha_c], sol.f_T))


@_route("closed_chain.slides_f_T", "q", "qd", "tau", "load")
def _chain_slides_fT(m, a):
    """f_T alone from slides 72–73's systems (the wrench the arm exerts on the load)."""
    return _chain_slides(m, a)[1:]


@_route("closed_chain.f_T_tree", "q", "qd", "tau")
def _chain_fT_tree(m, a):
    """f_T = −λ from the tree's [[M, Aᵀ], [A, 0]] (Newton's third law on the carriage's λ)."""
    return -_chain_lambda(m, a)


@_route("closed_chain.carriage_acceleration", "q", "qd", "tau")
def _chain_carriage(m, a):
    """ẍ_c, the carriage joint's θ̈ from the tree's [[M, Aᵀ], [A, 0]]."""
    from app.dynamics.closed_chain import constrained_forward_dynamics, project_state

    spec = _chain(m)
    q, qd = project_state(m, spec, _vec(a, "q", m.n), _vec(a, "qd", m.n, np.zeros(m.n)))
    qdd, _ = constrained_forward_dynamics(m, spec, q, qd, _vec(a, "tau", m.n, np.zeros(m.n)))
    return np.array(qdd[m.joint_names.index(spec.carriage_joint)])


# ---------------------------------------------------------------------- specs
def check_value_spec(spec: dict, reader, where: str, params: set[str], robot_names) -> None:
    """Validate a value spec when the lesson loads (raises the reader's LessonError)."""
    if "value" in spec:
        if set(spec) != {"value"}:
            raise reader.fail(where, "a literal is {value: …} alone")
        _literal(spec["value"], reader, f"{where}.value")
        return
    name = spec.get("quantity")
    if name not in QUANTITIES:
        raise reader.fail(
            f"{where}.quantity", f"unknown quantity {name!r} (lessons/README.md lists them)"
        )
    _, allowed = QUANTITIES[name]
    extra = set(spec) - COMMON - allowed
    if extra:
        raise reader.fail(
            f"{where}.{sorted(extra)[0]}", f"not an argument of {name} (it takes {sorted(allowed)})"
        )
    if "robot" in spec and spec["robot"] not in robot_names:
        raise reader.fail(f"{where}.robot", f"unknown robot {spec['robot']!r}")
    for key, value in spec.items():
        if key in ("quantity", "robot"):
            continue
        _names_known(value, params, reader, f"{where}.{key}")


_WORDS = {
    "slides",
    "christoffel",
    "none",
    "damping",
    "rk4",
    "semi_implicit_euler",
    "box",
    "cylinder",
    "sphere",
    "planar",
    "full",
    "separate",
    "arm",
    "computed_torque",
    "pd_gravity",
}


def _names_known(value, params, reader, where) -> None:
    if isinstance(value, str):
        if value not in params and value not in _WORDS:
            raise reader.fail(
                where, f"{value!r} is neither a number nor a parameter of this exercise"
            )
    elif isinstance(value, list):
        for k, v in enumerate(value):
            _names_known(v, params, reader, f"{where}[{k}]")
    elif isinstance(value, dict):
        for k, v in value.items():
            _names_known(v, params, reader, f"{where}.{k}")


def _literal(value, reader, where):
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise reader.fail(where, f"must be a number or a list of numbers, got {value!r}") from None
    if not np.isfinite(a).all():
        raise reader.fail(where, "must be finite")


def _substitute(value, params: dict[str, float]):
    if isinstance(value, str):
        return params.get(value, value)
    if isinstance(value, list):
        return [_substitute(v, params) for v in value]
    if isinstance(value, dict):
        return {k: _substitute(v, params) for k, v in value.items()}
    return value


@functools.lru_cache(maxsize=32)
def _robot(name: str):
    from app.dynamics import load_robot

    return load_robot(name)


def edited_model(model, edits: dict | None):
    """The model with each link edit applied (link name → mass, com, inertia)."""
    for link, change in (edits or {}).items():
        change = dict(change)
        model = model.replace_body(
            link,
            mass=change.get("mass"),
            com=change.get("com"),
            inertia=None if change.get("inertia") is None else np.asarray(change["inertia"], float),
        )
    return model


def evaluate(spec: dict, robot: str, params: dict[str, float] | None = None) -> np.ndarray:
    """The value of ``spec`` for the lesson robot ``robot`` at the exercise's ``params``."""
    spec = _substitute(dict(spec), params or {})
    if "value" in spec:
        return np.asarray(spec["value"], dtype=float)
    f, _ = QUANTITIES[spec["quantity"]]
    model = edited_model(_robot(spec.get("robot", robot)), spec.get("edits"))
    args = {k: v for k, v in spec.items() if k not in COMMON}
    out = np.asarray(f(model, args), dtype=float)
    entry = spec.get("entry")
    if entry is not None:
        out = out[tuple(int(i) for i in entry)]
    return np.asarray(out, dtype=float)


def close(a: np.ndarray, b: np.ndarray, tolerance: dict[str, float]) -> tuple[bool, float]:
    """(|a − b| ≤ abs + rel·|b| everywhere, max |a − b|); shapes must match."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        if a.size == b.size == 1:
            a, b = a.reshape(()), b.reshape(())
        else:
            return False, float("inf")
    err = np.abs(a - b)
    ok = bool(np.all(err <= tolerance["abs"] + tolerance["rel"] * np.abs(b)))
    return ok, float(np.max(err)) if err.size else 0.0


def describe(value: Any) -> str:
    a = np.asarray(value, dtype=float)
    return np.array2string(a, precision=6, suppress_small=False, max_line_width=120)
