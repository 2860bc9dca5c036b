"""The browser lab without a browser (issue 4, acceptance 1 and 2).

Tabs are plain websocket clients that speak viser's wire protocol (subprotocol
``viser-v<version>``; one ``ViewerCameraMessage`` makes viser call ``on_client_connect``),
so every session here is a real :class:`viser.ClientHandle` on a real server on 127.0.0.1.
The tests then drive a session's inputs by setting ``handle.value`` (viser runs the callbacks
synchronously) and, once, by sending the ``GuiUpdateMessage`` a browser would send. This
depends on viser's private wire format: the tests are pinned to viser 1.1.x.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
import pytest
import viser
import viser.transforms as vtf
from conftest import FakeTab, wait_for
from viser import _messages

from app.dynamics import load_robot, mass_matrix, robot_names
from app.dynamics.library import robot_info
from app.i18n import TEXT
from app.lab.panels import live_matrices, read_table
from app.lab.scene import UrdfVisuals, camera_pose, inertia_ellipsoid
from app.lab.server import create_lab
from app.lab.state import base_model

pytestmark = [
    pytest.mark.slow,  # a real viser server on a socket
    pytest.mark.skipif(
        not viser.__version__.startswith("1.1."), reason="the fake tab speaks viser 1.1's protocol"
    ),
]


@pytest.fixture(scope="module")
def lab():
    lab = create_lab("127.0.0.1", 0)
    yield lab
    lab.stop()


@pytest.fixture
def open_tab(lab):
    """open_tab() → (tab, session): a new connected tab and its server-side session."""
    tabs = []

    def _open():
        before = set(lab.tabs)
        tab = FakeTab(lab)
        tabs.append(tab)
        new = wait_for(lambda: set(lab.tabs) - before, what="a new session")
        (client_id,) = new
        session = lab.tabs[client_id]
        wait_for(lambda: session.matrices is not None, what="the session's panel")
        return tab, session

    yield _open
    for tab in tabs:
        tab.close()


def panel_M(session) -> np.ndarray:
    return read_table(session.views.matrices.html.content, "M")


# ------------------------------------------------------------------------------ pure parts


def test_inertia_ellipsoid_reproduces_the_principal_moments():
    m, a = 2.0, np.array([0.3, 0.2, 0.1])
    I = m / 5.0 * np.diag([a[1] ** 2 + a[2] ** 2, a[0] ** 2 + a[2] ** 2, a[0] ** 2 + a[1] ** 2])
    semi, R = inertia_ellipsoid(m, I)
    assert np.allclose(sorted(semi), sorted(a), rtol=1e-12)
    s2 = semi**2
    moments = m / 5.0 * (s2.sum() - s2)  # I_k = m (a_j² + a_l²) / 5
    assert np.allclose(R @ np.diag(moments) @ R.T, I, rtol=1e-12, atol=1e-15)
    assert inertia_ellipsoid(0.0, I) is None


def test_planar_arms_are_seen_along_their_plane_normal():
    for name in robot_names():
        if robot_info(name).view != "planar":
            continue
        model = load_robot(name)
        q = np.zeros(model.n)
        position, look_at, up = camera_pose(model, "planar", q)
        direction = (position - look_at) / np.linalg.norm(position - look_at)
        from app.lab.scene import plane_normal

        assert abs(direction @ plane_normal(model, q)) == pytest.approx(1.0), name
        assert abs(up @ direction) < 1e-9, name


def test_urdf_visuals_agree_with_the_engine_kinematics():
    from app.dynamics import link_poses

    for name in ("planar_2r", "spatial_3r"):
        info, model = robot_info(name), load_robot(name)
        visuals = UrdfVisuals.load(info)
        q = np.random.default_rng(1).uniform(-1, 1, model.n)
        visuals.urdf.update_cfg(visuals.configuration(model, q))
        P = link_poses(model, q)
        for i, link in enumerate(model.link_names):
            T = visuals.urdf.get_transform(link, visuals.urdf.base_link)
            assert np.allclose(T, P[i], atol=1e-12), (name, link)


# ------------------------------------------------------------------------------ the server


def test_lab_is_offline_and_the_share_tunnel_cannot_be_opened(lab, open_tab, monkeypatch):
    import viser._viser as viser_impl

    created = []
    monkeypatch.setattr(viser_impl, "ViserTunnel", lambda *a, **k: created.append(a))
    tab, session = open_tab()
    assert lab.host == "127.0.0.1"
    handlers = lab.server._websock_server._incoming_handlers
    assert handlers[_messages.ShareUrlRequest] == [lab._refuse_share]
    assert _messages.ShareUrlDisconnect not in handlers
    tab.send("ShareUrlRequest")
    tab.send("ShareUrlDisconnect")
    assert lab.server.request_share_url() is None
    time.sleep(0.2)
    assert created == [] and lab.server._share_tunnel is None
    assert session.client_id in lab.tabs  # the tab is still served
    wait_for(lambda: tab.received > 0, what="messages to the tab")


def test_each_tab_has_its_own_scene_and_panel(lab, open_tab):
    _, a = open_tab()
    _, b = open_tab()
    assert lab.server.scene.get_handle_by_name("/lab") is None  # nothing shared
    assert a.client.scene.get_handle_by_name("/lab") is a.scene.root
    assert b.client.scene.get_handle_by_name("/lab") is b.scene.root
    assert a.scene.root is not b.scene.root
    assert a.views.joints.sliders[0]._impl.gui_api is a.client.gui


def test_panel_numbers_equal_the_engine_at_the_session_state(open_tab):
    _, session = open_tab()
    session.views.joints.sliders[0].value = 0.7
    session.views.joints.velocities[1].value = -1.5
    assert session.q[0] == 0.7 and session.qd[1] == -1.5
    M = mass_matrix(session.model, session.q)
    assert np.array_equal(panel_M(session), M)
    expected = live_matrices(session.model, session.q, session.qd, "slides")
    html = session.views.matrices.html.content
    for name in ("C", "N"):
        assert np.array_equal(read_table(html, name), getattr(expected, name)), name
    assert np.array_equal(read_table(html, "G")[0], expected.G)
    assert np.array_equal(read_table(html, "eigenvalues")[0], expected.eigenvalues)
    # The form switch: Christoffel's N is skew, the slides' in general not.
    session.views.matrices.c_form.value = TEXT["form_christoffel"][session.lang]
    chris = live_matrices(session.model, session.q, session.qd, "christoffel")
    assert np.array_equal(read_table(session.views.matrices.html.content, "C"), chris.C)
    assert session.matrices.N_skew_norm < 1e-12


def test_two_sessions_stay_independent(open_tab):
    tab_a, a = open_tab()
    _, b = open_tab()
    assert a.client is not b.client and a.robot == b.robot
    q_b, M_b = b.q.copy(), panel_M(b)
    a.views.joints.sliders[1].value = 1.1
    assert a.q[1] == 1.1
    assert np.array_equal(b.q, q_b) and np.array_equal(panel_M(b), M_b)
    assert not np.array_equal(panel_M(a), M_b)
    # The same through the wire, as a browser sends it (callback on viser's thread pool).
    uuid = a.views.joints.sliders[0]._impl.uuid
    tab_a.send("GuiUpdateMessage", uuid=uuid, updates={"value": -0.4})
    wait_for(lambda: a.q[0] == -0.4, what="the slider update from the wire")
    wait_for(lambda: np.array_equal(panel_M(a), mass_matrix(a.model, a.q)), what="panel")
    assert np.array_equal(b.q, q_b) and np.array_equal(panel_M(b), M_b)
    # An inertia edit in one tab changes only that tab's model.
    a.views.inertia.link.value = a.model.link_names[1]
    a.views.inertia.mass.value = 3.0
    a.views.inertia.apply.value = True
    assert a.model.mass[1] == 3.0 and b.model.mass[1] != 3.0
    assert np.array_equal(panel_M(b), M_b)


def test_an_inertia_edit_changes_that_sessions_M(open_tab):
    _, s = open_tab()
    c = s.views.inertia
    before = panel_M(s)
    model_before = s.model
    c.link.value = s.model.link_names[1]
    c.mass.value = 2.5
    c.com.value = (0.0, -0.3, 0.0)
    c.shape.value = TEXT["shape_box"][s.lang]
    c.box.value = (0.06, 0.6, 0.06)
    c.apply.value = True
    assert s.model is not model_before and model_before.mass[1] == 1.5  # the old model kept
    assert s.model.mass[1] == 2.5 and np.array_equal(s.model.com[1], [0.0, -0.3, 0.0])
    assert np.allclose(np.diag(s.model.inertia[1]), 2.5 / 12 * np.array([0.3636, 0.0072, 0.3636]))
    after = panel_M(s)
    assert not np.allclose(after, before)
    assert np.array_equal(after, mass_matrix(s.model, s.q))
    assert "link2" in s.notes.editor
    assert "2.5" in c.link_info.content
    # The ellipsoid follows the edit.
    semi, _ = inertia_ellipsoid(2.5, s.model.inertia[1])
    assert np.allclose(sorted(s.scene.ellipsoids[1].scale), sorted(semi))
    # The box itself is drawn, in link 2's frame, centred at its new C.
    solid = s.scene._solids[1]
    assert np.allclose(solid.dimensions, (0.06, 0.6, 0.06))
    assert np.allclose(solid.position, (0.0, -0.3, 0.0))
    # Reset this link, then all links.
    c.reset_link.value = True
    assert 1 not in s.scene._solids
    assert np.array_equal(s.model.mass, base_model(s.robot).mass)
    assert np.array_equal(panel_M(s), before)
    c.mass.value = 4.0
    c.apply.value = True
    c.reset_all.value = True
    assert s.model is base_model(s.robot)


@pytest.mark.parametrize("lang", ["pt", "en"])
@pytest.mark.parametrize(
    "edit, reasons",
    [
        ({"mass": -1.0}, ("a massa deve ser positiva", "mass must be positive")),
        (
            {"tensor": ((0.01, 0.01, 0.05), (0.0, 0.0, 0.0))},
            ("desigualdade triangular", "triangle inequality"),
        ),
        (
            {"tensor": ((0.01, 0.02, 0.02), (0.05, 0.0, 0.0))},
            ("positiva definida", "positive definite"),
        ),
        ({"box": (0.1, -0.2, 0.1)}, ("aresta ly da caixa", "box edge ly")),
    ],
)
def test_an_impossible_inertia_is_refused_and_the_previous_value_kept(
    open_tab, edit, reasons, lang
):
    _, s = open_tab()
    s.set_language(lang)
    reason = reasons[0] if lang == "pt" else reasons[1]
    c = s.views.inertia
    c.link.value = s.model.link_names[0]
    model, M = s.model, panel_M(s)
    if "mass" in edit:
        c.mass.value = edit["mass"]
    if "tensor" in edit:
        c.shape.value = TEXT["shape_tensor"][s.lang]
        c.tensor_diag.value, c.tensor_products.value = edit["tensor"]
    if "box" in edit:
        c.shape.value = TEXT["shape_box"][s.lang]
        c.box.value = edit["box"]
    c.apply.value = True
    assert s.model is model
    assert np.array_equal(panel_M(s), M)
    assert reason in s.notes.editor and "link1" in s.notes.editor, s.notes.editor
    if lang == "pt":  # the engine's English words translated, its numbers kept
        assert not any(w in s.notes.editor for w in ("must be", "violates", " got "))
    assert s.notes.editor.startswith(TEXT["refused"][s.lang].split("—")[0])
    assert c.status.content == s.notes.editor
    assert c.mass.value == model.mass[0]  # the inputs show the kept values again
    assert np.allclose(c.tensor_diag.value, np.diag(model.inertia[0]))


def test_switching_language_changes_labels(open_tab):
    _, s = open_tab()
    assert s.lang == "pt"
    s.views.joints.sliders[0].value = 0.25
    assert s.views.joints.home.label == TEXT["home"]["pt"]
    s.views.header.language.value = "English"
    assert s.lang == "en"
    v = s.views
    assert v.joints.home.label == TEXT["home"]["en"]
    assert v.inertia.apply.label == "Apply" and v.inertia.link.label == "Link"
    assert v.header.robot.value == robot_info(s.robot).title["en"]
    assert "Mass matrix M(θ)" in v.matrices.html.content
    assert v.joints.sliders[0].value == 0.25 and s.q[0] == 0.25  # the state survives
    v.header.language.value = "Português (Brasil)"
    assert s.views.inertia.apply.label == "Aplicar"
    assert "Matriz de massa M(θ)" in s.views.matrices.html.content


def test_robot_switch_to_a_urdf_robot_and_to_puma560(open_tab):
    _, s = open_tab()
    for name in ("spatial_3r", "puma560", "planar_3r"):
        title = robot_info(name).title[s.lang]
        s.views.header.robot.value = title
        assert s.robot == name
        model = load_robot(name)
        assert s.model.n == model.n and len(s.views.joints.sliders) == model.n
        assert np.array_equal(panel_M(s), mass_matrix(s.model, s.q))
        assert (s.scene.urdf is not None) == (name != "puma560")
        assert len(s.scene.bodies) == (model.n if name == "puma560" else 0)
        s.views.joints.sliders[-1].value = 0.3
        assert np.array_equal(panel_M(s), mass_matrix(s.model, s.q))
        pose = next(iter(robot_info(name).poses), None)
        if pose:
            s.views.joints.poses[pose].value = True
            assert np.allclose(s.views.joints.sliders[0].value, s.q[0])


def test_frames_and_inertia_toggles(open_tab):
    _, s = open_tab()
    s.views.scene.show_inertia.value = True
    assert s.scene.inertia_root.visible
    s.views.scene.show_frames.value = False
    assert not s.scene.frames_root.visible
    s.views.joints.sliders[0].value = 0.5
    from app.dynamics import link_poses

    # Frame i's axes hang below body node i, nested below body 0's: their poses composed are
    # the engine's pose of body 1.
    T = link_poses(s.model, s.q)[1]
    assert s.scene.nodes[1] == s.scene.nodes[0] + "/b1"
    (R0, p0), (R1, p1) = (
        (vtf.SO3(h.wxyz).as_matrix(), np.asarray(h.position)) for h in s.scene.links[:2]
    )
    assert np.allclose(p0 + R0 @ p1, T[:3, 3])
    assert np.allclose(R0 @ R1, T[:3, :3])
    assert np.allclose(s.scene.frames[1].position, 0.0) and not s.scene.frames[1].visible


def test_the_nested_local_poses_compose_to_the_engines_link_poses():
    """Every library robot (prismatic joints included): each body's node pose in its parent's,
    composed down the tree as the browser does, is link_poses' world pose."""
    from app.dynamics import link_poses
    from app.dynamics.library import robot_names
    from app.lab.scene import LocalPoses, body_nodes

    rng = np.random.default_rng(4)
    kinds = set()
    for name in robot_names():
        model = load_robot(name)
        kinds |= set(model.joint_type)
        nodes = body_nodes(model)
        for _ in range(3):
            q = rng.uniform(-1.5, 1.5, model.n)
            Q, P = LocalPoses(model).at(q)
            world = []
            for i, parent in enumerate(model.parent):
                T = np.eye(4)
                T[:3, :3], T[:3, 3] = vtf.SO3(np.array(Q[i])).as_matrix(), P[i]
                world.append(T if parent < 0 else world[parent] @ T)
                assert nodes[i].rsplit("/", 1)[0] == (
                    "/lab/links" if parent < 0 else nodes[parent]
                ), name
            np.testing.assert_allclose(np.array(world), link_poses(model, q), atol=1e-12)
    assert {"revolute", "prismatic"} <= kinds


def test_a_disconnected_session_is_freed(lab, open_tab):
    tab, s = open_tab()
    client_id, slider, q = s.client_id, s.views.joints.sliders[0], s.q
    tab.close()
    wait_for(lambda: client_id not in lab.tabs, what="the session to be freed")
    assert s.closed and s.views.matrices.html is None and s.scene is None
    with warnings.catch_warnings():  # viser: "queued a GuiUpdateMessage on a closed connection"
        warnings.simplefilter("ignore")
        slider.value = 1.0  # a late callback of the closed tab does nothing
    assert np.array_equal(s.q, q) and s.run.arm is None
    with pytest.raises(KeyError):  # its arm left the classroom
        lab.classroom.arm(s.client_id)


def test_a_state_the_engine_refuses_shows_its_message_and_changes_nothing(open_tab):
    _, s = open_tab()
    state, M = s.state, panel_M(s)
    s.views.joints.velocities[0].value = float("nan")
    assert s.state is state
    assert np.array_equal(panel_M(s), M)
    assert "NaN" in s.status and s.status.startswith("**Erro**")
    assert s.views.header.status.content == s.status
    assert s.views.joints.velocities[0].value == 0.0  # the input shows the kept value again
    s.views.joints.sliders[0].value = 0.2  # the next good input clears the message
    assert "Erro" not in s.status and s.q[0] == 0.2


def test_a_robot_that_does_not_load_keeps_the_current_one(lab, open_tab, monkeypatch):
    from app.dynamics.errors import RobotFileError

    _, s = open_tab()
    real = lab.robot

    def broken(name):
        if name == "spatial_3r":
            raise RobotFileError("robots/spatial_3r/robot.urdf: not valid XML (test)")
        return real(name)

    monkeypatch.setattr(lab, "robot", broken)
    s.views.header.robot.value = robot_info("spatial_3r").title[s.lang]
    assert s.robot == "planar_2r" and s.model.n == 2
    assert "not valid XML (test)" in s.status
    assert s.views.header.robot.value == robot_info("planar_2r").title[s.lang]
    assert np.array_equal(panel_M(s), mass_matrix(s.model, s.q))


@pytest.mark.parametrize("shape", ["shape_keep", "shape_tensor"])
def test_the_mass_of_a_link_with_an_unphysical_published_tensor_can_be_edited(open_tab, shape):
    """The Puma 560's link 3 (I = 0.0125 + 0.066 < 0.086 kg·m², as published): a new mass
    with the tensor left as it is is accepted; a typed tensor that breaks the triangle
    inequality is still refused."""
    _, s = open_tab()
    s.views.header.robot.value = robot_info("puma560").title[s.lang]
    c = s.views.inertia
    c.link.value = s.model.link_names[2]
    I_before = s.model.inertia[2].copy()
    c.shape.value = TEXT[shape][s.lang]
    c.mass.value = 20.0
    c.apply.value = True
    assert s.model.mass[2] == 20.0, s.notes.editor
    np.testing.assert_array_equal(s.model.inertia[2], I_before)
    assert np.array_equal(panel_M(s), mass_matrix(s.model, s.q))
    c.shape.value = TEXT["shape_tensor"][s.lang]
    c.tensor_diag.value = (0.01, 0.01, 0.05)
    c.apply.value = True
    assert "desigualdade triangular" in s.notes.editor and s.model.mass[2] == 20.0


def test_a_turned_rod_and_cylinder_give_R_I_Rt_and_are_drawn_so(open_tab):
    """Orientation (roll, pitch, yaw): I_c = R I_shape Rᵀ, checked against the rod's tensor
    built directly along the turned axis (I = m l²/12 (𝓘 − u uᵀ)); the solid drawn with R."""
    _, s = open_tab()
    s.views.header.robot.value = robot_info("spatial_3r").title[s.lang]
    c = s.views.inertia
    c.link.value = s.model.link_names[1]
    c.shape.value = TEXT["shape_rod"][s.lang]
    c.mass.value, c.length.value = 2.0, 0.5
    c.rpy.value = (0.0, 90.0, 0.0)  # the rod's z axis turned onto frame 2's x axis
    c.apply.value = True
    u = np.array([1.0, 0.0, 0.0])
    expected = 2.0 * 0.5**2 / 12 * (np.eye(3) - np.outer(u, u))
    np.testing.assert_allclose(s.model.inertia[1], expected, atol=1e-15)
    assert np.array_equal(panel_M(s), mass_matrix(s.model, s.q))
    R = vtf.SO3(s.scene._solids[1].wxyz).as_matrix()
    np.testing.assert_allclose(R @ [0, 0, 1], u, atol=1e-12)
    # A cylinder turned about z by 90°: its x and y moments swap places with nothing else.
    c.shape.value = TEXT["shape_cylinder"][s.lang]
    c.radius.value, c.height.value, c.rpy.value = 0.05, 0.4, (0.0, 0.0, 90.0)
    c.apply.value = True
    I = s.model.inertia[1]
    m, r, h = 2.0, 0.05, 0.4
    np.testing.assert_allclose(np.diag(I), [m * (3 * r**2 + h**2) / 12] * 2 + [m * r**2 / 2])
    c.reset_all.value = True
    assert not s.scene._solids and s.model is base_model(s.robot)


def test_the_end_effector_inertia_ellipsoid_follows_the_arm(open_tab):
    """Lesson 15's ellipsoid: at the end-effector origin, along the eigenvectors of
    J_v M⁻¹ J_vᵀ (computed here from the engine's J and M), effective masses listed; the 2R
    arm (2 joints, a 3-row planar task) is refused with a message."""
    from app.dynamics import ee_jacobian, frame_pose

    _, s = open_tab()
    s.views.scene.show_ee.value = True
    # planar_2r: J is 3 × 2, said in the tab's language
    assert s.views.scene.ee_info.content == TEXT["ee_not_square"]["pt"].format(m=3, n=2)
    s.views.header.robot.value = robot_info("planar_3r").title[s.lang]
    s.views.scene.show_ee.value = True
    s.views.joints.sliders[1].value = 0.6
    model, q = s.model, s.q
    J = ee_jacobian(model, q)
    Jv = J[[0, 2]]  # the plane x–z of planar_3r (joint axes along y)
    mobility = Jv @ np.linalg.solve(mass_matrix(model, q), Jv.T)
    masses = np.sort(1.0 / np.linalg.eigvalsh(mobility))
    for m in masses:
        assert f"{m:.4g}" in s.views.scene.ee_info.content
    e = s.scene._ee_ellipsoid
    assert e.visible
    np.testing.assert_allclose(e.position, frame_pose(model, q)[:3, 3], atol=1e-12)
    R = vtf.SO3(e.wxyz).as_matrix()
    # The drawn long axis is the direction of the largest effective mass.
    w, V = np.linalg.eigh(mobility)
    u = np.zeros(3)
    u[[0, 2]] = V[:, 0]
    longest = R[:, int(np.argmax(e.scale))]
    assert abs(abs(longest @ u) - 1.0) < 1e-9
    s.views.scene.show_ee.value = False
    assert not e.visible


def test_a_whole_state_given_to_a_tab_is_what_its_panel_and_scene_show(open_tab):
    """A state made with no browser (a restored tab, issue 9): the tab's panel, matrices and
    scene show it, and the state it holds round-trips through JSON unchanged."""
    from app.lab import actions
    from app.lab.state import TabState

    _, s = open_tab()
    state = TabState.new("spatial_3r", "en")
    state = actions.set_joints(state, q=[0.3, -0.5, 0.8], qd=[0.1, 0.0, -0.2])
    state = actions.edit_link(state, 1, mass=2.0, com=[0, 0, 0], shape="sphere", sizes=[0.05])
    state = actions.set_panels(state, c_form="christoffel", show_inertia=True)
    s.apply_state(TabState.from_json(state.to_json()))
    assert s.state == state and s.robot == "spatial_3r" and s.lang == "en"
    v = s.views
    assert v.header.robot.value == robot_info("spatial_3r").title["en"]
    assert v.matrices.c_form.value == TEXT["form_christoffel"]["en"]
    assert [h.value for h in v.joints.sliders] == pytest.approx([0.3, -0.5, 0.8], abs=1e-12)
    assert [h.value for h in v.joints.velocities] == pytest.approx([0.1, 0.0, -0.2], abs=1e-12)
    assert s.model.mass[1] == 2.0 and s.scene._solids[1] is not None
    np.testing.assert_array_equal(panel_M(s), mass_matrix(s.model, s.q))
    assert s.scene.inertia_root.visible
    assert TabState.from_json(s.state.to_json()) == s.state


def test_a_reworded_portuguese_text_file_changes_the_lab(lab, open_tab, tmp_path):
    """Texts are data: a copy of app/texts with one Portuguese label changed, read instead of
    the real one, is what a new tab shows (no Python touched)."""
    import shutil

    from app import i18n

    folder = tmp_path / "texts"
    shutil.copytree(i18n.TEXTS_DIR, folder)
    lab_pt = folder / "pt" / "lab.yaml"
    text = lab_pt.read_text(encoding="utf-8")
    assert "\nhome: " in text
    lab_pt.write_text(text.replace("\nhome: ", "\nhome: Casa — "), encoding="utf-8")
    try:
        i18n.use_folder(folder)
        _, s = open_tab()
        assert s.views.joints.home.label.startswith("Casa — ")
    finally:
        i18n.use_folder(i18n.TEXTS_DIR)
    assert not i18n.t("home", "pt").startswith("Casa — ")  # the real texts again


def test_the_panels_go_at_half_rate_while_the_classroom_sheds(lab):
    base = lab.panel_every
    lab.classroom.shedding = True
    try:
        assert lab.panel_every == 2 * base
    finally:
        lab.classroom.shedding = False
    assert lab.panel_every == base
