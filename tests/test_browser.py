"""The lab in a real browser (issue 4, acceptance 3): Playwright driving Debian's Chromium.

One server for the module (``app.server.start``: the FastAPI app and the lab behind one
address on 127.0.0.1), one headless Chromium; every page opens in a context whose route
records and aborts any request to a host other than 127.0.0.1 / localhost, and the last test
asserts that none was seen. Screenshots go to ``test-artifacts/`` at the repository root.

Few and patient (``shared/notes/viser-facts.md``): WebGL runs on SwiftShader (slow), a key
press on a slider takes about a second to reach the server, and viser's 50 ms GUI throttle
can lose an input followed at once by another, so each input is followed by an explicit poll
of the server's session state and then of the page.

Skipped, with the reason shown, where Playwright or ``chromium`` is not installed
(``playwright install`` is not used: the browser is Debian's ``/usr/bin/chromium``).
"""

from __future__ import annotations

import dataclasses
from urllib.parse import urlsplit

import numpy as np
import pytest
import viser.transforms as vtf
from conftest import (
    BROWSER_MARKS,
    PAGE_TIMEOUT,
    VIEWPORT,
    close_webgl_notice,
    is_local,
    rendered,
    save_screenshot,
)
from conftest import (
    page_wait as wait_for,
)

from app.dynamics import frame_pose, link_poses, mass_matrix
from app.i18n import t
from app.lab.scene import body_nodes

pytestmark = BROWSER_MARKS

# Everything the browser tried to reach outside 127.0.0.1, and uncaught page errors, over
# every test of this module (checked by the last test).
OUTSIDE: list[str] = []
PAGE_ERRORS: list[str] = []


# ------------------------------------------------------------------------------ fixtures


@pytest.fixture(scope="module")
def servers():
    from app.server import start

    servers = start("127.0.0.1", 0)
    yield servers
    servers.stop()


def _guard(route) -> None:
    url = route.request.url
    if is_local(url):
        route.continue_()
    else:
        OUTSIDE.append(url)
        route.abort()


def _refuse_socket(ws) -> None:
    OUTSIDE.append(ws.url)
    ws.close()


@pytest.fixture
def new_page(browser):
    """new_page() → a page in a fresh context whose outside requests are recorded, aborted."""
    contexts = []

    def _new():
        # Service workers blocked, so every request of the page passes the route.
        context = browser.new_context(viewport=VIEWPORT, locale="pt-BR", service_workers="block")
        context.route("**/*", _guard)
        if hasattr(context, "route_web_socket"):  # Playwright >= 1.48: refuse outside sockets
            context.route_web_socket(lambda url: not is_local(url), _refuse_socket)
        contexts.append(context)
        page = context.new_page()
        page.set_default_timeout(PAGE_TIMEOUT * 1000)
        page.on("pageerror", lambda e: PAGE_ERRORS.append(str(e)))
        page.on("websocket", lambda ws: None if is_local(ws.url) else OUTSIDE.append(ws.url))
        return page

    yield _new
    for context in contexts:
        context.close()


# ------------------------------------------------------------------------------ helpers


def open_lab(page, servers, *, via_start_page: bool = False):
    """Open the lab in ``page``; return its server-side session once its panel is there."""
    lab = servers.lab
    before = set(lab.tabs)
    if via_start_page:
        page.goto(servers.url)
        page.click("#lab-link")
    else:
        page.goto(servers.url + "lab/")
    new = wait_for(page, lambda: set(lab.tabs) - before, "a new session on the server")
    assert len(new) == 1, new
    session = lab.tabs[new.pop()]
    wait_for(page, lambda: session.matrices is not None, "the session's matrices")
    page.wait_for_selector('[data-m="M"][data-ij="0,0"]')
    joint_slider(page, session, session.model.n - 1).wait_for()
    return session


def joint_slider(page, session, joint: int):
    """The thumb of joint ``joint``'s θ slider, found by the label the server gave it."""
    label = session.views.joints.sliders[joint].label
    for_id = page.locator(f'label:text-is("{label}")').first.get_attribute("for")
    return page.locator(f'[id="{for_id}"] [role="slider"]')


def page_matrix(page, name: str = "M") -> np.ndarray:
    """Table ``name`` of the page's matrices panel, from the cells' ``data-v`` values."""
    cells = page.evaluate(
        """name => [...document.querySelectorAll(`[data-m="${name}"]`)]
             .map(td => [td.dataset.ij, td.dataset.v])""",
        name,
    )
    assert cells, f"no {name} table in the page"
    index = [tuple(int(k) for k in ij.split(",")) for ij, _ in cells]
    out = np.full((1 + max(i for i, _ in index), 1 + max(j for _, j in index)), np.nan)
    for (i, j), (_, v) in zip(index, cells, strict=True):
        out[i, j] = float(v)
    return out


def scene_pose(page, node: str) -> tuple[np.ndarray, np.ndarray] | None:
    """(wxyz, position) of scene node ``node`` as the page holds it, or None."""
    pose = page.evaluate(
        """name => {
             const m = window.__viserMutable?.current ?? window.__viserMutable;
             const tree = window.__viserSceneTree?.getState?.() ?? {};
             const p = m?.nodePoseData?.[name] ?? tree[name];
             return p && p.wxyz && p.position ? [Array.from(p.wxyz), Array.from(p.position)]
                                              : null;
           }""",
        node,
    )
    return None if pose is None else (np.array(pose[0]), np.array(pose[1]))


def world_pose(page, node: str) -> np.ndarray | None:
    """The 4×4 world pose of ``node`` in the page: its pose composed with its ancestors'
    (a node below another moves with it), or None if the page does not have the node."""
    parts = node.strip("/").split("/")
    T = np.eye(4)
    for k in range(1, len(parts) + 1):
        pose = scene_pose(page, "/" + "/".join(parts[:k]))
        if pose is None:
            if k == len(parts):
                return None
            continue
        local = np.eye(4)
        local[:3, :3], local[:3, 3] = vtf.SO3(pose[0]).as_matrix(), pose[1]
        T = T @ local
    return T


def page_matches_engine(page, session) -> bool:
    """The page's M equals app.dynamics.mass_matrix at the session's θ (and model)."""
    state = session.state
    try:
        shown = page_matrix(page)
    except AssertionError:  # the panel is being replaced
        return False
    engine = mass_matrix(state.model(), np.array(state.q))
    return shown.shape == engine.shape and np.allclose(shown, engine, rtol=1e-12, atol=1e-15)


def move_slider(page, session, joint: int, fraction: float = 0.75) -> np.ndarray:
    """Click joint ``joint``'s slider track at ``fraction`` of its length; wait for the server.

    (A click, not End: the default planar 2R's M depends on sin θ2, the same at ±π as at 0.)
    """
    q0 = session.q.copy()
    thumb = joint_slider(page, session, joint)
    lower = float(thumb.get_attribute("aria-valuemin"))
    upper = float(thumb.get_attribute("aria-valuemax"))
    track = thumb.locator("xpath=ancestor::*[contains(@class, 'mantine-Slider-root')][1]")
    box = track.bounding_box()
    track.click(position={"x": fraction * box["width"], "y": box["height"] / 2})
    wait_for(page, lambda: session.q[joint] != q0[joint], f"the server's θ{joint + 1} to move")
    q = session.q
    expected = lower + fraction * (upper - lower)
    assert abs(q[joint] - expected) < 0.05 * (upper - lower), (q, expected)
    assert np.array_equal(np.delete(q, joint), np.delete(q0, joint)), "other joints moved"
    return q


def curve_drawn(page, index: int, colour: str) -> bool:
    """Whether the page's uPlot number ``index`` has pixels of ``colour`` ("#rrggbb") on its
    canvas (a drawn curve; the grid and axes are grey)."""
    rgb = [int(colour[k : k + 2], 16) for k in (1, 3, 5)]
    return page.evaluate(
        """([index, rgb]) => {
             const canvas = document.querySelectorAll(".uplot canvas")[index];
             if (!canvas || !canvas.width) return false;
             const px = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
             let hits = 0;
             for (let i = 0; i < px.length; i += 4) {
               if (Math.abs(px[i] - rgb[0]) < 24 && Math.abs(px[i + 1] - rgb[1]) < 24
                   && Math.abs(px[i + 2] - rgb[2]) < 24 && px[i + 3] > 128) hits++;
             }
             return hits > 50;
           }""",
        [index, rgb],
    )


def scene_nodes(page) -> list[str]:
    return page.evaluate("() => Object.keys(window.__viserSceneTree.getState())")


# ------------------------------------------------------------------------------ tests


def test_the_lab_loads_through_the_one_address(servers, new_page):
    page = new_page()
    page.goto(servers.url)
    assert page.locator("#lab-link").is_visible()
    save_screenshot(page, "start.png", lab=False)

    session = open_lab(page, servers, via_start_page=True)
    assert urlsplit(page.url).port == servers.port, page.url  # the app's port, not the lab's
    assert session.lang == "pt" and session.robot == servers.lab.default_robot
    # The scene: the arm's link frames as the server drew them.
    for i, node in enumerate(body_nodes(session.model)):
        wait_for(
            page, lambda node=node: scene_pose(page, f"{node}/axes"), f"frame {i} in the scene"
        )
    arm = [n for n in scene_nodes(page) if n.startswith("/lab/urdf/") or n.endswith("/joint")]
    assert arm, "no arm in the scene"
    page.get_by_text("Matriz de massa M(θ)").wait_for()
    assert page_matches_engine(page, session)

    save_screenshot(page, "lab.png")


def test_a_joint_slider_moves_the_arm_and_the_M_panel(servers, new_page):
    page = new_page()
    session = open_lab(page, servers)
    model = session.model
    joint = model.n - 1  # for the default planar 2R, M depends on θ2 only
    M0 = page_matrix(page)
    ee_node = f"{body_nodes(model)[model.ee_body]}/ee"
    ee0 = wait_for(page, lambda: world_pose(page, ee_node), "the end-effector frame")

    q = move_slider(page, session, joint)
    wait_for(page, lambda: page_matches_engine(page, session), "the page's M at the server's θ")
    M = page_matrix(page)
    np.testing.assert_allclose(M, mass_matrix(model, q), rtol=1e-12, atol=1e-15)
    assert not np.allclose(M, M0), "M did not change"
    slider = joint_slider(page, session, joint)
    assert float(slider.get_attribute("aria-valuenow")) == pytest.approx(q[joint])

    # The arm moved: the page's end-effector frame is where the engine puts it at θ.
    T_ee = frame_pose(model, q)

    def ee_at_engine_pose():
        pose = world_pose(page, ee_node)
        return pose is not None and np.allclose(pose, T_ee, atol=1e-9)

    wait_for(page, ee_at_engine_pose, "the end-effector frame at the engine's pose")
    assert not np.allclose(world_pose(page, ee_node)[:3, 3], ee0[:3, 3], atol=1e-6)

    save_screenshot(page, "lab-moved.png")


def test_the_language_switch(servers, new_page):
    page = new_page()
    session = open_lab(page, servers)
    assert page.get_by_text("Juntas", exact=True).is_visible()

    page.get_by_label("Idioma").click()
    page.get_by_role("option", name="English").click()
    wait_for(page, lambda: session.lang == "en", "the server's session in English")
    page.get_by_text("Joints", exact=True).wait_for()
    page.get_by_text("Mass matrix M(θ)", exact=True).wait_for()
    assert page.get_by_label("Language").input_value() == "English"
    assert page.get_by_text("Juntas", exact=True).count() == 0
    assert page.get_by_text("Idioma", exact=True).count() == 0
    # The rebuilt panel still shows the engine's M.
    wait_for(page, lambda: page_matches_engine(page, session), "the page's M after the switch")


def test_two_tabs_are_independent(servers, browser, new_page):
    page_a, page_b = new_page(), new_page()
    a = open_lab(page_a, servers)
    b = open_lab(page_b, servers)
    assert a.client_id != b.client_id
    qb, Mb = b.q.copy(), page_matrix(page_b)

    joint = a.model.n - 1
    qa = move_slider(page_a, a, joint)
    wait_for(page_a, lambda: page_matches_engine(page_a, a), "tab A's M at A's θ")
    assert not np.allclose(page_matrix(page_a), Mb)

    # Tab B: same θ on the server, same M on the page, and its slider did not move.
    assert np.array_equal(b.q, qb)
    np.testing.assert_array_equal(page_matrix(page_b), Mb)
    assert page_matches_engine(page_b, b)
    assert float(joint_slider(page_b, b, joint).get_attribute("aria-valuenow")) == qb[joint]
    assert float(joint_slider(page_a, a, joint).get_attribute("aria-valuenow")) == pytest.approx(
        qa[joint]
    )

    # Closing tab B frees its session and leaves A's alone.
    page_b.close()
    wait_for(page_a, lambda: b.client_id not in servers.lab.tabs, "tab B's session to be freed")
    assert a.client_id in servers.lab.tabs and np.array_equal(a.q, qa)


def test_play_runs_the_simulation_in_the_page(servers, new_page):
    """Play: the classroom moves this tab's arm and the page follows; Pause: the page shows the
    engine's pose at the arm's final θ."""
    page = new_page()
    session = open_lab(page, servers)
    model = session.model
    ee_node = f"{body_nodes(model)[model.ee_body]}/ee"
    ee0 = wait_for(page, lambda: world_pose(page, ee_node), "the end-effector frame")
    page.get_by_role("button", name=t("play", "pt")).click()
    arm = wait_for(
        page, lambda: servers.lab.classroom._arms.get(session.client_id), "the tab's arm"
    )
    wait_for(page, lambda: arm.running and arm.t > 0.3, "the simulation to run")

    def ee_moved():
        pose = world_pose(page, ee_node)
        return pose is not None and not np.allclose(pose[:3, 3], ee0[:3, 3], atol=1e-3)

    wait_for(page, ee_moved, "the page's arm to move")
    save_screenshot(page, "lab-simulating.png")
    page.get_by_role("button", name=t("pause", "pt")).click()
    wait_for(page, lambda: not arm.running, "the simulation to pause")
    T_ee = frame_pose(model, arm.q)

    def ee_at_final_pose():
        pose = world_pose(page, ee_node)
        return pose is not None and np.allclose(pose, T_ee, atol=1e-9)

    wait_for(page, ee_at_final_pose, "the page's arm at the engine's final pose")
    assert arm.t > 0.3


def test_the_page_says_what_it_shows_and_what_it_hides_waits(servers, new_page):
    """app/lab/seen.js: the page reports which tab of the left panel is open; while the
    Matrices tab is, no plot is sent; the Plots tab gets them; back on the Matrices tab the
    page's M is the engine's at the arm's state at once (it was not sent while hidden)."""
    page = new_page()
    session = open_lab(page, servers)
    seen, plots = session.seen, session.views.plots
    wait_for(page, lambda: seen.names == {"matrices", "split"}, "the page's report: Matrices")
    page.get_by_role("button", name=t("play", "pt")).click()
    arm = wait_for(
        page, lambda: servers.lab.classroom._arms.get(session.client_id), "the tab's arm"
    )
    wait_for(page, lambda: arm.running and arm.t > 0.5, "the simulation to run")
    sent, t0 = plots.sent, arm.t
    wait_for(page, lambda: arm.t > t0 + 1.0, "one more simulated second")
    assert plots.sent == sent  # no plot sent to a page that shows none
    page.get_by_role("tab", name=t("folder_plots", "pt")).click()
    wait_for(
        page,
        lambda: seen.names and "plot_theta" in seen.names and "matrices" not in seen.names,
        "the page's report: the Plots tab",
    )
    wait_for(page, lambda: plots.sent > sent + 5, "the plots sent")
    assert float(plots.plot_theta.data[0][-1]) == pytest.approx(arm.t, abs=0.5)
    # ... and the page draws them: θ1's curve (its series colour) is on the plot's canvas. (A
    # plot first drawn with no samples kept NaN x bounds and never showed a curve.)
    colour = plots.plot_theta.series[1]["stroke"]
    wait_for(page, lambda: curve_drawn(page, 0, colour), "θ1's curve drawn in the page")
    page.get_by_role("button", name=t("pause", "pt")).click()
    wait_for(page, lambda: not arm.running, "the simulation to pause")
    page.get_by_role("tab", name=t("folder_matrices", "pt")).click()
    wait_for(page, lambda: page_matches_engine(page, session), "the page's M at the arm's θ")


def test_a_lesson_in_the_page(servers, new_page):
    """Lesson 7 (and 2): rendered math, a guided step sets the lab up, an exercise accepts
    the right answer and refuses a wrong one with its hint; screenshots of both lessons."""
    from app.lab.actions import pause, step_done
    from app.lessons.check import format_answer
    from app.lessons.exercises import answer, draw

    page = new_page()
    session = open_lab(page, servers)
    lessons = servers.lab.lessons.lessons
    assert {2, 7} <= set(lessons), "lessons 2 and 7 are missing"
    page.get_by_role("tab", name=t("folder_lesson", "pt")).click()
    for lid in (2, 7):
        page.get_by_label(t("lesson_choose", "pt"), exact=True).click()
        page.get_by_role("option", name=f"{lid}. {lessons[lid].title['pt']}").click()
        wait_for(page, lambda lid=lid: session.state.lesson.lesson == lid, f"lesson {lid}")
        page.get_by_text(lessons[lid].title["pt"], exact=True).last.wait_for()
        wait_for(page, lambda: page.locator("math").count() > 5, "the lesson's equations")
        assert page.get_by_text("$$").count() == 0  # no raw LaTeX left
        save_screenshot(page, f"lesson-{lid:02d}.png")
    lesson = lessons[7]
    step = lesson.steps[0]
    before = session.state
    page.get_by_role("button", name=t("lesson_step", "pt", k=1)).click()
    wait_for(page, lambda: step.id in session.state.lesson.done, "the step to be applied")
    # The same step applied headless (the lesson's own setup, no browser) gives the same state
    # (θ, θ̇ aside while the step plays: the arm moves on).
    expected = step_done(pause(before), lesson, step.id)
    got = session.state
    if expected.playing:
        got = dataclasses.replace(got, q=expected.q, qd=expected.qd)
    assert got == expected
    setup = {**lesson.lab, **step.setup}
    if "q" in setup:
        wait_for(page, lambda: np.allclose(session.q, setup["q"]), "θ as the step sets it")
    if "c_form" in setup:
        assert session.state.panels.c_form == setup["c_form"]
    if "controller" in setup:
        assert session.state.settings.controller == setup["controller"]
    # The first exercise, for student "DRE 42".
    box = text_input(page, t("lesson_student", "pt"))
    box.fill("DRE 42")
    box.press("Enter")
    wait_for(page, lambda: session.state.lesson.student == "DRE 42", "the identifier")
    ex = lesson.exercises[0]
    right = format_answer(answer(lesson, ex, draw(lesson, ex, "DRE 42")))
    label = t("lesson_answer", "pt", k=1, unit=ex.unit or "—")
    for typed, mark in ((right.replace("[", "[ "), "✓"), ("12345", "✗")):
        field = text_input(page, label)
        field.fill(typed)
        field.press("Enter")
        wait_for(
            page,
            lambda typed=typed: str(session.views.lesson.answers[ex.id].value) == typed,
            "the answer",
        )
        page.get_by_role("button", name=t("lesson_check", "pt", k=1)).click()
        wait_for(
            page,
            lambda mark=mark: session.views.lesson.feedback[ex.id].content.startswith(mark),
            f"the feedback {mark}",
        )
        page.get_by_text(mark, exact=False).last.wait_for()
    assert render_hint_shown(page, lesson, ex)


def choose_lesson(page, session, lessons, lid: int) -> None:
    page.get_by_role("tab", name=t("folder_lesson", "pt")).click()
    page.get_by_label(t("lesson_choose", "pt"), exact=True).click()
    page.get_by_role("option", name=f"{lid}. {lessons[lid].title['pt']}").click()
    wait_for(page, lambda: session.state.lesson.lesson == lid, f"lesson {lid}")
    wait_for(page, lambda: session.robot == lessons[lid].robot, f"lesson {lid}'s robot")
    page.get_by_text(lessons[lid].title["pt"], exact=True).last.wait_for()


def test_lessons_11_15_and_16_in_the_page(servers, new_page):
    """Lesson 11: the Newton–Euler step-through advances and its arrows move to O_i of each
    link in the page; lesson 15: its setup in the page; lesson 16: a step runs the closed
    chain (the carriage moves, φ stays 0, f_T comes back). Screenshots of the three."""
    page = new_page()
    session = open_lab(page, servers)
    lessons = servers.lab.lessons.lessons
    assert {11, 15, 16} <= set(lessons), "lessons 11, 15 and 16 are missing"
    close_webgl_notice(page)

    choose_lesson(page, session, lessons, 11)
    page.get_by_role("tab", name=t("folder_recursion", "pt")).click()
    stepper = session.views.rnea
    origins = []
    for k in range(3):
        page.get_by_role("button", name=t("rnea_next", "pt")).click()
        wait_for(page, lambda k=k: stepper.snap is not None and stepper.k == k, f"step {k + 1}")
        i = stepper.step.link - 1
        expected = link_poses(stepper.snap.model, stepper.snap.q)[i][:3, 3]
        assert np.allclose(stepper.snap.trace.p[i], expected, atol=1e-12)

        def arrows_at(expected=expected):
            pose = scene_pose(page, "/lab_rnea/arrows")
            return pose is not None and np.allclose(pose[1], expected, atol=1e-6)

        wait_for(page, arrows_at, f"the arrows at O_{i + 1} in the page")
        origins.append(expected)
        where = t(
            "rnea_where_forward",
            "pt",
            i=i + 1,
            n=session.model.n,
            k=k + 1,
            total=2 * session.model.n,
        )
        page.get_by_text(where.replace("**", ""), exact=False).first.wait_for()
    assert not np.allclose(origins[0], origins[1]) and not np.allclose(origins[1], origins[2])
    assert page.locator("[data-current]").count() == 3  # ω, v and α highlighted
    rendered(page)
    save_screenshot(page, "lesson-11.png", lab=False)  # the notice closed above

    choose_lesson(page, session, lessons, 15)
    wait_for(page, lambda: page.locator("math").count() > 5, "lesson 15's equations")
    # a lesson's setup takes the step-through's arrows away (their frozen state is gone)
    wait_for(page, lambda: scene_pose(page, "/lab_rnea/arrows") is None, "the arrows removed")
    rendered(page)
    save_screenshot(page, "lesson-15.png", lab=False)  # the notice closed above

    choose_lesson(page, session, lessons, 16)
    lesson = lessons[16]
    k = next(k for k, st in enumerate(lesson.steps, 1) if st.setup.get("play"))
    page.get_by_role("button", name=t("lesson_step", "pt", k=k)).click()
    arm = wait_for(page, lambda: servers.lab.classroom._arms.get(session.client_id), "the arm")
    wait_for(page, lambda: arm.running and arm.t > 1.0, "the closed chain to run")
    tick = arm.last
    assert tick.closed is not None
    assert np.abs(tick.closed["phi"]).max() < 1e-6
    car = session.model.joint_names.index("carriage")
    wait_for(page, lambda: session.run.trace is not None and len(session.run.trace) > 10, "plots")
    carriage = session.run.trace.theta()[car]
    assert np.ptp(carriage) > 1e-4, "the carriage did not move"
    rendered(page)
    save_screenshot(page, "lesson-16.png", lab=False)  # the notice closed above


def text_input(page, label: str):
    """viser's text input whose label reads ``label`` (viser breaks labels with <wbr>, and a
    text input's label does not point at its input: the input is found beside it)."""
    row = page.locator("label", has_text=label).first.locator(
        "xpath=ancestor::div[contains(@class, 'mantine-Flex-root')][1]"
    )
    return row.locator("input").first


def render_hint_shown(page, lesson, ex) -> bool:
    """The wrong answer's feedback on the page carries the exercise's hint."""
    words = [w for w in ex.hint["pt"].split() if w.isalpha() and len(w) > 4][:2]
    return all(page.get_by_text(w, exact=False).count() > 0 for w in words)


def test_no_request_leaves_127_0_0_1(servers, new_page):
    # Run last: covers every page the tests above opened, and this one on its own.
    page = new_page()
    open_lab(page, servers, via_start_page=True)
    rendered(page)
    assert OUTSIDE == [], f"requests outside 127.0.0.1: {OUTSIDE}"
    assert PAGE_ERRORS == [], f"errors in the page: {PAGE_ERRORS}"
