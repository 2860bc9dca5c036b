"""The compiled kernels (app/dynamics/kernels.py) against the numpy engine and other routes.

Every kernel — RNEA, C θ̇, C (both forms), Ṁ with both forms of C at once, G, M, ABA, K, P — is
compared with the numpy route
on every robot of the library and on seeded random trees (revolute and prismatic joints,
friction, rotor inertia, tilted gravity), one state and a batch of 100, each on the
single-thread drivers and on the ``prange`` ones, with and without an end-effector wrench, and
on a stacked model (one parameter copy per state). Agreement: |ours − numpy| ≤ 1e-12 (1 + max |numpy|); for θ̈ the bound is multiplied
by cond(M), which is what any two correct solvers may differ by (the free box reaches 2·10⁶).
The numpy routes are called below the public functions (``rnea_bl`` …), since the public ones
now run these kernels.

Independent routes: M from RNEA columns (τ(θ̈ = e_j) − G, Pinocchio's crba test), ABA against
solve(M, τ − C θ̇ − F θ̇ − G), RNEA(ABA(τ)) = τ, and Pinocchio on the UR5 and the Panda when
the ``oracle`` extra is installed.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import oracle_pinocchio
import pytest

from app.dynamics import (
    DynamicsError,
    RobotModel,
    kernels,
    load_robot,
    robot_names,
)
from app.dynamics.aba import aba_bl
from app.dynamics.kernels import (
    PARALLEL_MIN,
    aba_states,
    coriolis_forms_states,
    coriolis_qd_states,
    coriolis_states,
    gravity_states,
    kernel_arrays,
    kinetic_energy_states,
    mass_matrix_states,
    potential_energy_states,
    rnea_states,
)
from app.dynamics.lagrange import (
    coriolis_from_derivatives,
    gravity_bl,
    kinetic_energy_bl,
    mass_matrix_bl,
    mass_matrix_derivatives_bl,
    potential_energy_bl,
)
from app.dynamics.random_robot import random_tree
from app.dynamics.rnea import rnea_bl
from app.dynamics.spatial import batch_first, batch_last


# The numpy routes (the public rnea, mass_matrix, gravity_vector and aba call the kernels).
def rnea(model, q, qd, qdd, f_ext=None):
    f_bl = None if f_ext is None else batch_last(f_ext)
    return batch_first(rnea_bl(model, batch_last(q), batch_last(qd), batch_last(qdd), f_bl))


def mass_matrix(model, q):
    return mass_matrix_bl(model, batch_last(q))


def gravity_vector(model, q):
    return batch_first(gravity_bl(model, batch_last(q)))


def coriolis_matrix(model, q, qd, form):
    return coriolis_from_derivatives(mass_matrix_derivatives_bl(model, batch_last(q)), qd, form)


def aba(model, q, qd, tau, f_ext=None):
    f_bl = None if f_ext is None else batch_last(f_ext)
    return batch_first(aba_bl(model, batch_last(q), batch_last(qd), batch_last(tau), f_bl))


TOL = 1e-12
BATCH = 100


@pytest.fixture(params=["one thread", "prange"])
def drivers(request, monkeypatch) -> str:
    """Run a test on the single-thread drivers and again on the prange ones (any batch)."""
    monkeypatch.setattr(
        kernels, "PARALLEL_MIN", PARALLEL_MIN if request.param == "one thread" else 1
    )
    return request.param


RANDOM = ("random_tree_5", "random_tree_7", "random_chain_6")


@functools.cache
def get_model(key: str) -> RobotModel:
    """A library robot, or a random one with friction, rotor inertia and a tilted g."""
    if key not in RANDOM:
        return load_robot(key)
    n, seed = int(key.rsplit("_", 1)[1]), len(key)
    model = random_tree(n, seed, chain="chain" in key, prismatic=0.4, name=key)
    rng = np.random.default_rng(seed)
    g = rng.standard_normal(3)
    rotor = np.where(model.revolute > 0, rng.uniform(0.0, 1e-3, n), 0.0)
    return model.replace(
        gravity=9.81 * g / np.linalg.norm(g),
        friction=rng.uniform(0.0, 0.5, n),
        rotor_inertia=rotor,
        reduction=rng.uniform(1.0, 50.0, n),
    )


ROBOTS = tuple(robot_names()) + RANDOM


def states(model: RobotModel, seed: int, count: int):
    rng = np.random.default_rng(seed)
    shape = (count, model.n)
    q = rng.uniform(-np.pi, np.pi, shape)
    qd, qdd = rng.standard_normal(shape), rng.standard_normal(shape)
    return q, qd, qdd, 10.0 * rng.standard_normal((count, 6))


def assert_close(ours: np.ndarray, ref: np.ndarray, what: str, factor: float = 1.0) -> None:
    """|ours − ref| ≤ TOL · factor · (1 + max |ref|), everywhere."""
    assert ours.shape == ref.shape, f"{what}: shape {ours.shape} ≠ {ref.shape}"
    bound = TOL * factor * (1.0 + np.abs(ref).max())
    err = np.abs(ours - ref).max()
    assert err <= bound, f"{what}: differs by {err:.3g} (> {bound:.3g})"


def condition(model: RobotModel, q: np.ndarray) -> float:
    return float(np.linalg.cond(mass_matrix(model, q)).max())


@pytest.fixture(params=ROBOTS)
def model(request) -> RobotModel:
    return get_model(request.param)


@pytest.mark.parametrize("count", [1, BATCH])
@pytest.mark.parametrize("seed", [0, 1])
def test_against_numpy(model, seed, count, drivers):
    """RNEA (with and without f_ext), C θ̇, G, M and ABA equal the numpy engine's."""
    q, qd, qdd, f_ext = states(model, seed, count)
    name = f"{model.name} (B = {count}, seed {seed}, {drivers})"
    assert_close(rnea_states(model, q, qd, qdd), rnea(model, q, qd, qdd), f"{name}: RNEA τ")
    assert_close(
        rnea_states(model, q, qd, qdd, f_ext), rnea(model, q, qd, qdd, f_ext), f"{name}: τ, f_ext"
    )
    for form in ("christoffel", "slides"):
        C = coriolis_matrix(model, q, qd, form)
        assert_close(coriolis_states(model, q, qd, form), C, f"{name}: C ({form})")
    M_dot, C_slides, C_christoffel = coriolis_forms_states(model, q, qd)
    dM = mass_matrix_derivatives_bl(model, batch_last(q))
    assert_close(M_dot, np.einsum("bkij,bk->bij", dM, qd), f"{name}: Ṁ")
    assert_close(C_slides, coriolis_matrix(model, q, qd, "slides"), f"{name}: C slides (both)")
    C_c = coriolis_matrix(model, q, qd, "christoffel")
    assert_close(C_christoffel, C_c, f"{name}: C Christoffel (both)")
    Cqd = np.einsum("bij,bj->bi", C, qd)
    assert_close(coriolis_qd_states(model, q, qd), Cqd, f"{name}: C θ̇")
    assert_close(gravity_states(model, q), gravity_vector(model, q), f"{name}: G")
    K = kinetic_energy_bl(model, batch_last(q), batch_last(qd))
    assert_close(kinetic_energy_states(model, q, qd), K, f"{name}: K")
    P = potential_energy_bl(model, batch_last(q))
    assert_close(potential_energy_states(model, q), P, f"{name}: P")
    assert_close(mass_matrix_states(model, q), mass_matrix(model, q), f"{name}: M")
    cond = condition(model, q)
    assert_close(aba_states(model, q, qd, qdd), aba(model, q, qd, qdd), f"{name}: ABA θ̈", cond)
    assert_close(
        aba_states(model, q, qd, qdd, f_ext),
        aba(model, q, qd, qdd, f_ext),
        f"{name}: ABA θ̈, f_ext",
        cond,
    )


def test_rnea_options(model):
    """gravity=False is the model with g = 0; friction=False drops exactly F θ̇."""
    q, qd, qdd, _ = states(model, 2, 3)
    still = model.replace(gravity=np.zeros(3))
    assert_close(rnea_states(model, q, qd, qdd, gravity=False), rnea(still, q, qd, qdd), "g off")
    assert_close(
        rnea_states(model, q, qd, qdd, friction=False),
        rnea(model, q, qd, qdd) - model.friction * qd,
        "friction off",
    )


def test_coriolis_matrices_against_the_rnea(model):
    """Both compiled C give C θ̇ = RNEA(θ̈ = 0, g = 0) − F θ̇; Christoffel's Ṁ − 2C is skew,
    with Ṁ by central differences of the compiled M."""
    q, qd, _, _ = states(model, 11, 4)
    Cqd = coriolis_qd_states(model, q, qd)
    for form in ("christoffel", "slides"):
        C = coriolis_states(model, q, qd, form)
        assert_close(np.einsum("bij,bj->bi", C, qd), Cqd, f"{model.name}: C θ̇ ({form})")
    h = 1e-6
    M_dot = (mass_matrix_states(model, q + h * qd) - mass_matrix_states(model, q - h * qd)) / (
        2 * h
    )
    M_dot_kernel = coriolis_forms_states(model, q, qd)[0]
    err = np.abs(M_dot_kernel - M_dot).max()
    assert err <= 1e-6 * (1.0 + np.abs(M_dot).max()), f"{model.name}: Ṁ vs differences: {err:.3g}"
    N = M_dot - 2.0 * coriolis_states(model, q, qd, "christoffel")
    skew = np.abs(N + np.swapaxes(N, 1, 2)).max()
    assert skew <= 1e-6 * (1.0 + np.abs(M_dot).max()), f"{model.name}: Ṁ − 2C not skew: {skew:.3g}"


def test_mass_matrix_from_rnea_columns(model):
    """Column j of M is τ(θ̇ = 0, θ̈ = e_j) − G, and K = ½ θ̇ᵀMθ̇, all by the kernels."""
    q = states(model, 3, 1)[0]
    M = mass_matrix_states(model, q)[0]
    G = gravity_states(model, q)[0]
    zero = np.zeros((model.n, model.n))
    cols = rnea_states(model, np.repeat(q, model.n, axis=0), zero, np.eye(model.n)) - G
    assert_close(M, cols.T, f"{model.name}: M vs RNEA columns")
    np.testing.assert_array_equal(M, M.T)
    qd = states(model, 3, 1)[1]
    K = kinetic_energy_states(model, q, qd)[0]
    assert abs(K - 0.5 * qd[0] @ M @ qd[0]) <= TOL * (1.0 + abs(K)), f"{model.name}: K ≠ ½ θ̇ᵀMθ̇"
    assert np.linalg.eigvalsh(M).min() > 0.0


def test_aba_against_mass_matrix_solve(model, drivers):
    """θ̈_ABA = solve(M, τ − C θ̇ − F θ̇ − G) and RNEA(θ̈_ABA) = τ, all by the kernels."""
    q, qd, tau, _ = states(model, 4, BATCH)
    qdd = aba_states(model, q, qd, tau)
    M = mass_matrix_states(model, q)
    bias = rnea_states(model, q, qd, np.zeros_like(q))
    bias_parts = coriolis_qd_states(model, q, qd) + model.friction * qd + gravity_states(model, q)
    assert_close(bias_parts, bias, f"{model.name}: C θ̇ + F θ̇ + G vs RNEA(θ̈ = 0)")
    solved = np.linalg.solve(M, (tau - bias)[..., None])[..., 0]
    assert_close(qdd, solved, f"{model.name}: ABA vs M solve", condition(model, q))
    # A backward error: the residual of M θ̈ is rounding of |M| |θ̈|, whatever cond(M) is.
    size = (1.0 + np.abs(M).max() * np.abs(qdd).max()) / (1.0 + np.abs(tau).max())
    assert_close(rnea_states(model, q, qd, qdd), tau, f"{model.name}: RNEA(ABA(τ)) = τ", 10 * size)


def test_stacked_model(drivers):
    """A stacked model (P edited copies) uses copy b for state b, as the numpy route does."""
    base = get_model("random_tree_7")
    copies = [base.replace_body(k, mass=1.0 + k, friction=0.1 * k) for k in range(base.n)]
    stacked = RobotModel.stack(copies)
    q, qd, qdd, f_ext = states(base, 5, base.n)
    assert kernel_arrays(stacked).body.shape == (base.n, base.n, 14)
    assert_close(rnea_states(stacked, q, qd, qdd, f_ext), rnea(stacked, q, qd, qdd, f_ext), "τ")
    assert_close(mass_matrix_states(stacked, q), mass_matrix(stacked, q), "M")
    assert_close(gravity_states(stacked, q), gravity_vector(stacked, q), "G")
    forms = ("slides", "christoffel")
    for ours, form in zip(coriolis_forms_states(stacked, q, qd)[1:], forms, strict=True):
        assert_close(ours, coriolis_matrix(stacked, q, qd, form), f"C ({form})")
    assert_close(aba_states(stacked, q, qd, qdd), aba(stacked, q, qd, qdd), "θ̈", 1e3)
    for k in (0, base.n - 1):  # and copy k alone gives state k's numbers
        one = rnea_states(copies[k], q[k : k + 1], qd[k : k + 1], qdd[k : k + 1])
        assert_close(one[0], rnea_states(stacked, q, qd, qdd)[k], f"copy {k}")


def test_broadcast_and_readonly_inputs():
    """Broadcast views (as @batched hands over) and read-only arrays give the same numbers."""
    model = get_model("panda")
    q, qd, qdd, f_ext = states(model, 6, 1)
    Q = np.broadcast_to(q, (BATCH, model.n))
    tau = rnea_states(model, Q, np.broadcast_to(qd, Q.shape), np.broadcast_to(qdd, Q.shape))
    np.testing.assert_array_equal(tau, np.repeat(rnea_states(model, q, qd, qdd), BATCH, axis=0))
    q.setflags(write=False)
    np.testing.assert_array_equal(gravity_states(model, q)[0], gravity_states(model, q.copy())[0])


def test_kernel_arrays_cached():
    model = get_model("puma560")
    km = kernel_arrays(model)
    assert kernel_arrays(model) is km
    assert km.n == model.n and km.ee_body == model.ee_body
    np.testing.assert_array_equal(km.body[0, :, 4:13].reshape(-1, 3, 3), model.effective_inertia)


def test_aba_refuses_a_joint_that_moves_no_inertia(drivers):
    """A last body with no mass and no inertia: the numpy route's error, the same joint."""
    arm = load_robot("planar_2r")
    mass, inertia = arm.mass.copy(), arm.inertia.copy()
    mass[-1], inertia[-1] = 0.0, 0.0
    bare = arm.replace(mass=mass, inertia=inertia)
    q, qd, tau, _ = states(bare, 7, BATCH)
    for count in (1, BATCH):
        with pytest.raises(DynamicsError) as ours:
            aba_states(bare, q[:count], qd[:count], tau[:count])
        with pytest.raises(DynamicsError) as numpy_route:
            aba(bare, q[:count], qd[:count], tau[:count])
        assert ours.value.code == numpy_route.value.code == "moves_no_inertia"
        assert ours.value.fields == numpy_route.value.fields


def test_numba_cache_folder_when_package_is_read_only(monkeypatch, tmp_path):
    """An installed, read-only package caches the compiled code under the user's cache."""
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(kernels.os, "access", lambda path, mode: False)
    kernels._cache_dir()
    assert kernels.os.environ["NUMBA_CACHE_DIR"] == str(tmp_path / "dinamica-lab" / "numba")


# ---------------------------------------------------------------------- Pinocchio
needs_pinocchio = pytest.mark.skipif(
    not (
        oracle_pinocchio.pinocchio_available() and oracle_pinocchio.example_robot_data_available()
    ),
    reason="Pinocchio or example-robot-data not installed: pip install -e '.[oracle]'",
)


@needs_pinocchio
@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_against_pinocchio(name):
    """τ, M, G, θ̈ and Christoffel's C of the kernels equal Pinocchio's (rnea, crba, gravity,
    aba, computeCoriolisMatrix)."""
    oracle = oracle_pinocchio.PinocchioOracle.from_example_robot(name)
    urdf = oracle_pinocchio.find_example_robot_urdf(name)
    model = load_robot(urdf, locked_joints=oracle.locked_joints)
    model = model.replace(friction=np.zeros(model.n))  # Pinocchio ignores URDF damping
    perm = oracle.permutation(model.joint_names)
    back = np.argsort(perm)
    rng = np.random.default_rng(8)
    pin = [oracle.random_state(rng) for _ in range(5)]
    pq, pv, pa = (np.array([s[k] for s in pin]) for k in range(3))
    q, qd, qdd = pq[:, back], pv[:, back], pa[:, back]
    tau = rnea_states(model, q, qd, qdd)
    for k in range(len(pin)):
        scale = 1e-10 * (1.0 + np.abs(tau).max())
        np.testing.assert_allclose(tau[k, perm], oracle.rnea(pq[k], pv[k], pa[k]), atol=scale)
        M = mass_matrix_states(model, q[k : k + 1])[0][np.ix_(perm, perm)]
        np.testing.assert_allclose(M, oracle.mass_matrix(pq[k]), atol=1e-10)
        G = gravity_states(model, q[k : k + 1])[0, perm]
        np.testing.assert_allclose(G, oracle.gravity(pq[k]), atol=1e-9)
        qdd_k = aba_states(model, q[k : k + 1], qd[k : k + 1], tau[k : k + 1])[0, perm]
        np.testing.assert_allclose(qdd_k, oracle.aba(pq[k], pv[k], tau[k, perm]), atol=1e-8)
        np.testing.assert_allclose(qdd_k, pa[k], atol=1e-8)
        C = coriolis_states(model, q[k : k + 1], qd[k : k + 1])[0][np.ix_(perm, perm)]
        np.testing.assert_allclose(C, oracle.coriolis_matrix(pq[k], pv[k]), atol=1e-10)


def test_public_entry_points_run_the_kernels():
    """rnea, mass_matrix, gravity_vector, aba, forward_dynamics, coriolis_matrix and the
    energies give the kernels' numbers, one state without its batch axis."""
    import app.dynamics as engine

    model = get_model("random_tree_7")
    q, qd, qdd, f_ext = states(model, 9, 3)
    np.testing.assert_array_equal(
        engine.rnea(model, q, qd, qdd, f_ext), rnea_states(model, q, qd, qdd, f_ext)
    )
    np.testing.assert_array_equal(engine.mass_matrix(model, q[0]), mass_matrix_states(model, q)[0])
    np.testing.assert_array_equal(engine.gravity_vector(model, q[1]), gravity_states(model, q)[1])
    np.testing.assert_array_equal(engine.aba(model, q, qd, qdd), aba_states(model, q, qd, qdd))
    np.testing.assert_array_equal(
        engine.forward_dynamics(model, q, qd, qdd), aba_states(model, q, qd, qdd)
    )
    for form in ("christoffel", "slides"):
        np.testing.assert_array_equal(
            engine.coriolis_matrix(model, q, qd, form=form), coriolis_states(model, q, qd, form)
        )
    np.testing.assert_array_equal(
        engine.kinetic_energy(model, q, qd), kinetic_energy_states(model, q, qd)
    )
    assert engine.potential_energy(model, q[2]) == potential_energy_states(model, q)[2]


def test_large_batches_through_the_thread_pool():
    """A public call of more than CHUNK states runs the kernels in chunks on the engine's thread
    pool, at the same time (nogil): the numbers of one kernel call over the whole batch."""
    from app.dynamics import rnea as public_rnea
    from app.dynamics.batch import CHUNK

    model = get_model("panda")
    q, qd, qdd, _ = states(model, 10, 2 * CHUNK + 17)
    np.testing.assert_array_equal(public_rnea(model, q, qd, qdd), rnea_states(model, q, qd, qdd))


@pytest.mark.parametrize("method", ["rk4", "semi_implicit_euler"])
@pytest.mark.parametrize("key", ["puma560", "planar_2r", "random_tree_7", "random_chain_6"])
def test_group_steps_against_numpy_steps(key, method):
    """ControlLaw.steps (one compiled call for a group's tick) gives what as many
    app.dynamics.simulate.step calls give with the same law (the numpy RK4 around the ABA),
    for arms with no torque, damping, PD + gravity compensation, a sine reference and computed
    torque on a controller's model with a wrong mass, with and without a wrench; an arm sent
    off at an absurd speed is flagged diverged at its first step and left there."""
    from app.dynamics.control import ControlLaw
    from app.dynamics.simulate import diverged, step

    model = get_model(key)
    B, n, steps, dt = 6, model.n, 7, 0.005
    rng = np.random.default_rng(len(key))
    q, qd, _, f_ext = states(model, 8, B)
    qd[5] = 5e3  # runs away
    t = rng.uniform(0.0, 2.0, B)
    law = ControlLaw.zeros(B, n)
    law.K_d[1] = 2.0
    law.K_p[2], law.K_d[2], law.offset[2] = 50.0, 5.0, 0.3
    law.gravity_comp[2] = 1.0
    law.K_p[3], law.K_d[3] = 80.0, 10.0
    law.amplitude[3], law.omega[3], law.phase[3] = 0.4, 3.0, rng.uniform(0, 1, n)
    law.computed_torque[3:5] = 1.0
    law.tau_ff[4] = rng.standard_normal(n)
    wrong = [model.replace_body(n - 1, mass=float(model.mass[n - 1]) * 1.2) for _ in range(B)]
    law = dataclasses.replace(law, model=RobotModel.stack(wrong))
    for wrench in (None, f_ext):
        Q, QD, T, gone = law.steps(model, q, qd, t, dt, steps, method=method, f_ext=wrench)
        ref_q, ref_qd, ref_t = q.copy(), qd.copy(), t.copy()
        for b in range(B):  # each arm alone, as the classroom drops an arm that diverged
            one = dataclasses.replace(
                law,
                **{f.name: getattr(law, f.name)[b : b + 1] for f in dataclasses.fields(law)[:-1]},
                model=law.model.take([b]),
            )
            wb = None if wrench is None else wrench[b : b + 1]
            for _ in range(steps):
                with np.errstate(all="ignore"):
                    a, v, _ = step(
                        model, ref_q[b : b + 1], ref_qd[b : b + 1], dt, one, t=ref_t[b : b + 1],
                        method=method, f_ext=wb,
                    )  # fmt: skip
                ref_q[b], ref_qd[b] = a[0], v[0]
                ref_t[b] += dt
                if diverged(a, v)[0]:
                    break
        assert gone.tolist() == [False] * 5 + [True]
        ok = ~gone
        assert_close(Q[ok], ref_q[ok], f"{key} ({method}): θ after {steps} steps", 10.0)
        assert_close(QD[ok], ref_qd[ok], f"{key} ({method}): θ̇ after {steps} steps", 10.0)
        np.testing.assert_allclose(T[ok], t[ok] + steps * dt, rtol=0, atol=1e-12)
        assert T[5] == t[5] + dt  # stopped at its first (bad) step


def test_link_poses_and_scene_frames_against_numpy(model):
    """The compiled forward kinematics (link poses, and the scene's quaternion + position of
    every link and of the end effector) equal the numpy route (kinematics, quaternions)."""
    from app.dynamics.kernels import frames_states, link_poses_states
    from app.dynamics.kinematics import kinematics, quaternions

    q = states(model, 12, 20)[0]
    T = batch_first(kinematics(model, batch_last(q)).T)
    assert_close(link_poses_states(model, q), T, f"{model.name}: link poses")
    ee = (T[:, model.ee_body] @ model.T_ee)[:, None]
    T = np.concatenate((T, ee), axis=1)
    ref = np.concatenate((quaternions(T[..., :3, :3]), T[..., :3, 3]), axis=-1)
    assert_close(frames_states(model, q), ref, f"{model.name}: scene frames")


def test_jacobian_against_numpy_and_differences(model):
    """The compiled end-effector Jacobian equals the numpy route, its linear rows are the
    central differences of the frame's position, and Jᵀf (the compiled RNEA with only f_ext)
    is J's transpose times f."""
    from app.dynamics import ee_jacobian, frame_pose
    from app.dynamics.kinematics import ee_jacobian_bl, kinematics
    from app.dynamics.rnea import jacobian_transpose_times

    q, qd, _, f = states(model, 13, 6)
    J = ee_jacobian(model, q)
    ref = batch_first(ee_jacobian_bl(kinematics(model, batch_last(q)), None))
    assert_close(J, ref, f"{model.name}: J")
    h = 1e-6
    dp = (frame_pose(model, q + h * qd)[:, :3, 3] - frame_pose(model, q - h * qd)[:, :3, 3]) / (
        2 * h
    )
    v = np.einsum("bij,bj->bi", J[:, :3], qd)
    err = np.abs(v - dp).max()
    assert err <= 1e-6 * (1.0 + np.abs(dp).max()), f"{model.name}: J θ̇ vs differences: {err:.3g}"
    JTf = np.einsum("bij,bi->bj", J, f)
    assert_close(jacobian_transpose_times(model, q, f), JTf, f"{model.name}: Jᵀf")


def test_the_panel_terms_against_numpy():
    """panel_terms_states against numpy's einsum and Frobenius norm on random (B, n, n) data."""
    from app.dynamics.kernels import panel_terms_states

    rng = np.random.default_rng(11)
    for B, n in ((1, 2), (5, 6), (3, 7)):
        M, M_dot, C_s, C_c = rng.standard_normal((4, B, n, n))
        qd, x, tau, qdd = rng.standard_normal((4, B, n))
        got = panel_terms_states(M, M_dot, C_s, C_c, qd, x, tau, qdd)
        N_s, N_c = M_dot - 2 * C_s, M_dot - 2 * C_c

        def quad(N, v):
            return np.einsum("bi,bij,bj->b", v, N, v)

        def skew(N):
            return np.linalg.norm(N + np.swapaxes(N, -1, -2), axis=(-2, -1))

        want = {
            "N_slides": N_s,
            "N_christoffel": N_c,
            "skew_slides": skew(N_s),
            "skew_christoffel": skew(N_c),
            "qdNqd_slides": quad(N_s, qd),
            "qdNqd_christoffel": quad(N_c, qd),
            "xNx_slides": quad(N_s, x),
            "xNx_christoffel": quad(N_c, x),
            "Cqd": np.einsum("bij,bj->bi", C_c, qd),
            "Mqdd": np.einsum("bij,bj->bi", M, qdd),
            "K": 0.5 * quad(M, qd),
            "power": np.einsum("bi,bi->b", qd, tau),
        }
        assert set(got) == set(want)
        for name, value in want.items():
            np.testing.assert_allclose(got[name], value, rtol=1e-12, atol=1e-12, err_msg=name)
