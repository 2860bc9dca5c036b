"""The "Recursão / Recursion" tab's four folders (app/lab/analysis.py) on a real lab.

Each test opens a tab (a websocket client speaking viser 1.1's protocol, the
FakeTab of tests/conftest.py), builds :class:`AnalysisPanels` inside the session's panel itself (the
integration into :class:`~app.lab.session.Session` is done elsewhere) and checks the numbers
the folders show against independent routes of the engine.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
import viser
from conftest import FakeTab, wait_for

from app.dynamics import forward_dynamics, frame_pose, load_robot
from app.i18n import t
from app.lab.actions import set_joints
from app.lab.panels import read_table
from app.lab.server import create_lab
from app.lab.views.analysis import AnalysisPanels

pytestmark = [
    pytest.mark.slow,  # a real viser server on a socket
    pytest.mark.skipif(
        not viser.__version__.startswith("1.1."), reason="the fake tab speaks viser 1.1's protocol"
    ),
]


@pytest.fixture(scope="module")
def lab():
    # No classroom thread: a tick in flight (computed before a change of the load) would
    # otherwise overwrite the folder's values the tests read.
    lab = create_lab("127.0.0.1", 0, simulate=False)
    yield lab
    lab.stop()


@pytest.fixture(scope="module")
def session(lab):
    before = set(lab.tabs)
    tab = FakeTab(lab)
    (client_id,) = wait_for(lambda: set(lab.tabs) - before, what="a new session")
    s = lab.tabs[client_id]
    wait_for(lambda: s.matrices is not None, what="the session's panel")
    yield s
    tab.close()


def make_panels(session, robot: str, lang: str = "pt") -> AnalysisPanels:
    """Switch the session to ``robot`` and build the four folders in a folder of its panel."""
    session.switch_robot(robot)
    panels = AnalysisPanels(session.ctx)
    with session.lock:
        with session.client.gui.add_folder("test"):
            panels.build(session.client.gui, lang)
    return panels


def state(model, seed: int = 1):
    rng = np.random.default_rng(seed)
    n = model.n
    return rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)


# ------------------------------------------------------------------------------ ABA


@pytest.mark.parametrize("robot", ["planar_2r", "planar_3r", "puma560"])
def test_aba_folder_matches_the_mass_matrix_route(session, robot):
    panels = make_panels(session, robot)
    model = load_robot(robot)
    q, qd, tau = state(model)
    panels.refresh(model, q, qd, tau)
    expected = forward_dynamics(model, q, qd, tau, method="mass_matrix")
    assert np.allclose(panels.last_aba_qdd, expected, rtol=0, atol=1e-10)
    assert panels.last_aba_diff < 1e-10
    shown = read_table(panels.h.aba.content, "qdd")
    assert np.allclose(shown[1], expected, atol=1e-12)
    # The link shown: the last by default; P_i is 6×6 and D_i = H_iᵀ P_i H_i > 0.
    assert read_table(panels.h.aba.content, "P").shape == (6, 6)
    assert (panels.last_aba_trace.D > 0).all()
    options = panels.h.aba_link.options
    assert panels.h.aba_link.value == options[-1]
    panels.h.aba_link.value = options[0]
    P_shown = read_table(panels.h.aba.content, "P")
    assert np.allclose(P_shown, panels.last_aba_trace.P[0], atol=1e-12)


# ------------------------------------------------------------------------------ spatial


@pytest.mark.parametrize("robot", ["planar_2r", "puma560"])
def test_spatial_identities_hold(session, robot):
    panels = make_panels(session, robot, "en")
    model = load_robot(robot)
    q, qd, tau = state(model, 2)
    panels.refresh(model, q, qd, tau)
    res = panels.last_ops_residuals
    assert set(res) == {"M", "Cqd", "G", "JT"}
    assert max(res.values()) < 1e-10, res
    content = panels.h.spatial.content
    if model.n <= 3:
        assert read_table(content, "Phi").shape == (6 * model.n, 6 * model.n)
    else:
        assert "36 × 36" in content
        with pytest.raises(KeyError):
            read_table(content, "Phi")


# ------------------------------------------------------------------------------ operational


@pytest.mark.parametrize("robot", ["planar_3r", "puma560"])
def test_push_task_route_equals_joint_route(session, robot):
    panels = make_panels(session, robot)
    model = load_robot(robot)
    q, qd, tau = state(model, 3)
    if robot == "puma560":
        q = np.array([0.3, -0.6, 0.8, 0.4, 0.9, -0.2])  # away from the wrist singularity
    panels.refresh(model, q, qd, tau)
    push = panels.last_push
    assert push["diff"] < 1e-9
    assert np.allclose(push["xdd_task"], push["xdd_joint"], rtol=0, atol=1e-9)
    assert np.allclose(push["f"][:3], [5.0, 0.0, 0.0])
    # Finite differences: x(θ + θ̈ h²/2) − x(θ) ≈ ẍ h²/2 for the position rows.
    h = 1e-4
    qdd = push["qdd"]
    p0 = frame_pose(model, q)[:3, 3]
    p1 = frame_pose(model, q + qdd * h**2 / 2)[:3, 3]
    P = panels.last_ops.task.P[:2, :3] if model.n != 6 else np.eye(3)
    fd = P @ (p1 - p0) * 2 / h**2
    m_lin = 2 if model.n != 6 else 3
    assert np.allclose(fd, push["xdd_task"][:m_lin], rtol=1e-3, atol=1e-4)
    # A new push from the input: the folder follows.
    panels.h.push_force.value = (0.0, 2.0, 0.5)
    assert np.allclose(panels.last_push["f"][:3], [0.0, 2.0, 0.5])
    assert panels.last_push["diff"] < 1e-9
    shown = read_table(panels.h.ops.content, "xdd")
    assert np.allclose(shown[0], panels.last_push["xdd_task"], atol=1e-12)
    # f = J⁻ᵀτ as shown
    assert np.allclose(panels.last_ops.J.T @ read_table(panels.h.ops.content, "f_tau")[0], tau)


def test_planar_2r_operational_folder_shows_the_message(session):
    for lang in ("pt", "en"):
        session.set_language(lang)
        panels = make_panels(session, "planar_2r", lang)
        model = load_robot("planar_2r")
        q, qd, tau = state(model)
        panels.refresh(model, q, qd, tau)
        content = panels.h.ops.content
        prefix = t("ops_unavailable", lang, reason="")
        assert prefix.strip() in content
        assert "data-v" not in content
        assert panels.last_ops is None
    session.set_language("pt")


def test_refresh_never_raises_and_is_cheap(session):
    panels = make_panels(session, "puma560")
    model = load_robot("puma560")
    n = model.n
    panels.refresh(model, np.full(n, np.nan), np.zeros(n), np.zeros(n))
    assert panels.last_errors["aba"] and panels.last_errors["spatial"]
    assert "data-v" not in panels.h.aba.content
    q, qd, tau = state(model, 5)
    times = []
    for k in range(20):
        t0 = time.perf_counter()
        panels.refresh(model, q + 1e-3 * k, qd, tau)
        times.append(time.perf_counter() - t0)
    print(f"puma560 refresh: median {np.median(times) * 1e3:.2f} ms")
    assert np.median(times) < 0.05  # generous on a loaded CI machine; ~5 ms measured


# ------------------------------------------------------------------------------ cost


def test_cost_sweep_runs_in_the_background(session):
    panels = make_panels(session, "planar_2r")
    seen = []
    original = panels._on_progress

    def spy(fraction):
        original(fraction)
        seen.append(panels.h.cost_progress.value)

    panels._on_progress = spy
    t0 = time.perf_counter()
    panels.h.cost_button.value = True  # the click
    assert panels.cost_running
    assert panels.h.cost_button.disabled
    assert panels.start_cost() is False  # a second click while running does nothing
    panels.cost_thread.join(10.0)
    elapsed = time.perf_counter() - t0
    assert not panels.cost_thread.is_alive()
    assert elapsed < 10.0
    print(f"cost sweep: {panels.cost_seconds:.2f} s")
    assert panels.cost_seconds < 10.0
    assert panels.h.cost_progress.value == 100
    assert seen == sorted(seen) and seen[-1] == 100
    assert not panels.h.cost_button.disabled
    rows = panels.cost_rows
    assert [r["n"] for r in rows] == list(range(1, 13))
    assert set(np.diff([r["rnea_mul"] for r in rows])) == {201}
    assert set(np.diff([r["rnea_add"] for r in rows])) == {171}
    assert len(set(np.diff([r["lagrange_mul"] for r in rows], 4))) == 1
    assert len(set(np.diff([r["lagrange_add"] for r in rows], 4))) == 1
    fits = panels.cost_fits()
    assert fits["rnea_mul"] == (201, -36) and fits["rnea_add"] == (171, -42)
    table = panels.h.cost_table.content
    assert "201n − 36" in table and "171n − 42" in table
    assert "66,271" in table and "852" in table
    mul = panels.h.plot_mul.data
    assert np.array_equal(mul[1], [r["rnea_mul"] for r in rows])
    assert mul[4][5] == 66271 and np.isnan(mul[4][0])
    assert np.allclose(panels.h.plot_time.data[1], [r["t_rnea"] * 1e6 for r in rows])


# ---------------------------------------------------------------- the Recursion tab in a session
@pytest.mark.parametrize("robot", ["planar_3r", "spatial_3r"])
def test_the_newton_euler_step_through_walks_both_sweeps(session, robot):
    """▶ walks forward 1…n then backward n…1; the arrows sit at O_i (the engine's link pose);
    the forward parts are J_i θ̇ (partial Jacobians) and J_i θ̈ + J̇_i θ̇ − [g; 0] by finite
    differences; the backward step's τ_i = H_iᵀ f_i is the RNEA's τ; ◀ goes back."""
    from app.dynamics import link_poses, partial_jacobians, rnea

    with session.lock:
        session.switch_robot(robot)
        model = session.run.model
        session.dispatch(
            set_joints, np.linspace(0.3, -0.6, model.n), np.linspace(0.8, -0.5, model.n)
        )
        stepper = session.views.rnea
        stepper.next()  # starts at the current state
    snap = stepper.snap
    assert np.array_equal(snap.q, session.q) and stepper.k == 0
    J = partial_jacobians(model, snap.q)
    eps = 1e-6
    dJ = (
        partial_jacobians(model, snap.q + eps * snap.qd)
        - partial_jacobians(model, snap.q - eps * snap.qd)
    ) / (2 * eps)
    tau = rnea(model, snap.q, snap.qd, snap.qdd)
    seen = []
    for k in range(2 * model.n):
        if k:
            with session.lock:
                stepper.next()
        st = stepper.step
        seen.append((st.sweep, st.link))
        i = st.link - 1
        np.testing.assert_allclose(
            stepper.arrow_origin if stepper.arrow_origin is not None else snap.trace.p[i],
            link_poses(model, snap.q)[i][:3, 3],
            atol=1e-12,
        )
        parts = {name: x for name, x, _, _ in stepper.parts()}
        if st.sweep == "forward":
            V = J[i] @ snap.qd
            np.testing.assert_allclose(np.r_[parts["v"], parts["ω"]], V, atol=1e-12)
            A = J[i] @ snap.qdd + dJ[i] @ snap.qd - np.r_[model.gravity, 0, 0, 0]
            np.testing.assert_allclose(np.r_[parts["v̇"], parts["ω̇"]], A, atol=1e-6)
            assert "data-current" in stepper.h["equations"].content
        else:
            assert abs(snap.trace.tau[i] - tau[i]) < 1e-10
    n = model.n
    assert seen == [("forward", i) for i in range(1, n + 1)] + [
        ("backward", i) for i in range(n, 0, -1)
    ]
    with session.lock:
        stepper.next()  # at the end it stays there
        assert stepper.k == 2 * n - 1 and stepper.h["next"].disabled
        stepper.previous()
        assert stepper.k == 2 * n - 2
        stepper.restart()
        assert stepper.k == 0 and stepper.h["prev"].disabled


def test_the_closed_chain_folder_shows_lambda_and_the_slides_f_T(session):
    """λ equals the open-chain route (A M⁻¹ Aᵀ)⁻¹(−Ȧθ̇ − A θ̈_free) with θ̈_free by the ABA (not
    the KKT solve the folder uses); f_T = −λ, and with the load in the arm the slides' system."""
    from app.dynamics import aba, mass_matrix
    from app.dynamics.closed_chain import constraint, slides_rail_system

    with session.lock:
        session.switch_robot("planar_3r_rail")
        panel = session.views.closed
        assert panel.html is not None
        panel.refresh()
    model, spec = session.run.model, session.run.closed_spec
    q, qd = session.q, session.qd
    _, A, Adot_qd = constraint(model, spec, q, qd)
    free = aba(model, q, qd, np.zeros(model.n))
    lam = np.linalg.solve(A @ np.linalg.solve(mass_matrix(model, q), A.T), -Adot_qd - A @ free)
    np.testing.assert_allclose(panel.last["lam"], lam, atol=1e-10)
    np.testing.assert_allclose(panel.last["f_T"], -lam, atol=1e-10)
    assert np.abs(panel.last["phi"]).max() < 1e-12
    with session.lock:
        session.views.simulation.h.load.value = t("load_arm", "pt")
        panel.refresh()
    arm = slides_rail_system(model, spec, q, qd, np.zeros(model.n), load="arm").f_T
    np.testing.assert_allclose(panel.last["f_T"], arm, atol=1e-10)
    assert abs(panel.last["f_T"][0]) < 1e-12
    for lang in ("pt", "en"):
        assert t("closed_folder", lang)
    with session.lock:
        session.switch_robot("planar_3r")
        assert session.views.closed.html is None  # an open chain has no such folder


@pytest.mark.parametrize("robot", ["planar_3r", "puma560"])
def test_the_uses_folder_shows_slide_61_beside_the_direct_routes(session, robot):
    """G, Jᵀv, Jθ̇ and J̇θ̇ by the recursion equal gravity_vector, J(θ)ᵀv, J(θ)θ̇ and a central
    difference of J along θ̇; a typed wrench is used."""
    from app.dynamics import ee_jacobian, gravity_vector

    with session.lock:
        session.switch_robot(robot)
        model = session.run.model
        session.dispatch(
            set_joints, np.linspace(0.4, -0.7, model.n), np.linspace(-0.6, 0.9, model.n)
        )
        panel = session.views.uses
        panel.h["force"].value = (1.0, -2.0, 3.0)
        panel.h["moment"].value = (0.5, 0.0, -0.25)
        panel.refresh()  # (an unchanged input fires no callback)
    q, qd = session.q, session.qd
    v = np.array([1.0, -2.0, 3.0, 0.5, 0.0, -0.25])
    last = panel.last
    np.testing.assert_allclose(last["G"][0], gravity_vector(model, q), atol=1e-10)
    np.testing.assert_allclose(last["JT_v"][0], ee_jacobian(model, q).T @ v, atol=1e-10)
    np.testing.assert_allclose(last["J_x"][0], ee_jacobian(model, q) @ qd, atol=1e-12)
    eps = 1e-6
    dJ = (ee_jacobian(model, q + eps * qd) - ee_jacobian(model, q - eps * qd)) / (2 * eps)
    np.testing.assert_allclose(last["Jdot_x"][0], dJ @ qd, atol=1e-7)
    for rec, direct in last.values():
        np.testing.assert_allclose(rec, direct, atol=1e-10)
    assert t("uses_G", "pt") in panel.h["table"].content
