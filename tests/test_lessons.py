"""The lesson format (lessons/README.md): loading, clear errors for broken files, the checks
and exercises machinery, and `python -m app check` on the project's own lessons."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from app.dynamics import load_robot, mass_matrix
from app.dynamics.library import robot_info
from app.lab.actions import pause, step_done
from app.lessons import check as lesson_check
from app.lessons import load_lessons
from app.lessons.exercises import AnswerError, attempt, draw, parse_answer
from app.lessons.routes import evaluate

GOOD = textwrap.dedent(
    """\
    id: 1
    title: {pt: "Teste", en: "Test"}
    syllabus: 7
    slides: [28, 31]
    robot: planar_2r
    lab: {q: [0.5, -0.3], qd: [0.0, 0.0], c_form: slides, controller: none, panels: [matrices]}
    steps:
      - id: look
        text: {pt: "Olhe M.", en: "Look at M."}
        setup: {q: [0.1, 0.2], play: false}
    exercises:
      - id: m12
        text: {pt: "M12 em ({q1}, {q2})", en: "M12 at ({q1}, {q2})"}
        params:
          q1: {min: -1.5, max: 1.5, digits: 2}
          q2: {min: -1.5, max: 1.5, digits: 2}
          m2: {min: 0.5, max: 3.0, digits: 2}
        answer: {quantity: mass_matrix, q: [q1, q2], edits: {link2: {mass: m2}}, entry: [0, 1]}
        unit: "kg·m²"
        tolerance: {rel: 1.0e-3, abs: 1.0e-9}
        hint: {pt: "M = Σ JᵀM̄J", en: "M = Σ JᵀM̄J"}
        solution: {pt: "{answer}", en: "{answer}"}
      - id: g1
        text: {pt: "G1", en: "G1"}
        params: {q1: {min: 0, max: 1, digits: 3}}
        answer: {quantity: gravity_vector, q: [q1, 0.0], entry: [0]}
        tolerance: 1.0e-6
        hint: {pt: "G", en: "G"}
        solution: {pt: "s", en: "s"}
    checks:
      - id: m-closed
        text: {pt: "M fechada", en: "M closed form"}
        a: {quantity: mass_matrix, q: [0.3, -0.7]}
        b: {quantity: closed.planar_2r.M, q: [0.3, -0.7]}
        tolerance: 1.0e-12
      - id: rnea-lagrange
        text: {pt: "RNEA = Lagrange", en: "RNEA = Lagrange"}
        a: {quantity: rnea, q: [0.3, -0.7], qd: [1, 2], qdd: [0.5, -1]}
        b: {quantity: lagrange_tau, q: [0.3, -0.7], qd: [1, 2], qdd: [0.5, -1]}
        tolerance: 1.0e-12
    """
)


def write(folder: Path, yaml_text: str, texts=True) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "lesson.yaml").write_text(yaml_text, encoding="utf-8")
    if texts:
        (folder / "pt.md").write_text("# Aula\n\n$$M(\\theta)$$\n", encoding="utf-8")
        (folder / "en.md").write_text("# Lesson\n\n$$M(\\theta)$$\n", encoding="utf-8")
    return folder


def test_a_good_lesson_loads_and_its_checks_pass(tmp_path):
    write(tmp_path / "01-teste", GOOD)
    cat = load_lessons(tmp_path)
    assert cat.errors == () and len(cat) == 1
    lesson = cat.lessons[1]
    assert lesson.robot == "planar_2r" and lesson.steps[0].setup["q"] == [0.1, 0.2]
    rows = lesson_check.run(cat)
    # 2 texts' math, the setups, 2 checks, 2 exercises
    assert [r.ok for r in rows] == [True] * 7, rows


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda s: s.replace("robot: planar_2r", "robot: nonexistent"), "robot: unknown robot"),
        (lambda s: s.replace('title: {pt: "Teste", en: "Test"}\n', ""), "title: missing"),
        (lambda s: s.replace('en: "Look at M."', 'es: "Mira"'), "steps[0].text.en: missing"),
        (lambda s: s.replace("quantity: rnea,", "quantity: os.system,"), "checks[1].a.quantity"),
        (lambda s: s.replace("q: [q1, q2]", "q: [q1, qq]"), "exercises[0].answer.q[1]"),
        (
            lambda s: s.replace("\n    tolerance: 1.0e-12\n", "\n", 1),
            "checks[0].tolerance: missing",
        ),
        (lambda s: s.replace("c_form: slides", "c_form: other"), "lab.c_form"),
        (lambda s: s + "  - [unclosed\n", "not valid YAML"),
        (lambda s: s.replace("id: 1\n", "id: 1\nscript: rm -rf /\n", 1), "script: unknown field"),
    ],
)
def test_a_broken_lesson_is_named_with_its_field_and_the_others_load(tmp_path, change, field):
    write(tmp_path / "01-boa", GOOD)
    bad = write(tmp_path / "02-quebrada", change(GOOD).replace("id: 1\n", "id: 2\n", 1))
    cat = load_lessons(tmp_path)
    assert list(cat.lessons) == [1]  # the good one is still served
    (error,) = cat.errors
    assert str(bad / "lesson.yaml") in error and field in error, error
    # and `check` fails on it, naming it
    rows = lesson_check.run(cat)
    assert any(not r.ok and field in r.detail for r in rows)


def test_a_missing_text_file_is_named(tmp_path):
    folder = write(tmp_path / "01-teste", GOOD, texts=False)
    (folder / "pt.md").write_text("x", encoding="utf-8")
    (error,) = load_lessons(tmp_path).errors
    assert "en.md" in error and "missing" in error


@pytest.mark.slow
def test_a_deliberately_broken_check_fails_the_command(tmp_path):
    broken = GOOD.replace(
        "b: {quantity: closed.planar_2r.M, q: [0.3, -0.7]}",
        "b: {quantity: closed.planar_2r.M, q: [0.3, -0.6]}",
    )
    write(tmp_path / "01-teste", broken)
    rows = lesson_check.run(load_lessons(tmp_path))
    bad = [r for r in rows if not r.ok]
    assert [r.check for r in bad] == ["m-closed"]
    out = subprocess.run(
        [sys.executable, "-m", "app", "check", "--lessons-dir", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 1 and "✗" in out.stdout and "m-closed" in out.stdout


def test_exercises_are_per_student_reproducible_and_checked(tmp_path):
    write(tmp_path / "01-teste", GOOD)
    lesson = load_lessons(tmp_path).lessons[1]
    ex = lesson.exercises[0]
    a1, a2, b = (
        draw(lesson, ex, "DRE 123"),
        draw(lesson, ex, " dre  123 "),
        draw(lesson, ex, "DRE 124"),
    )
    assert a1 == a2 and a1 != b  # a reload gives the same numbers, a neighbour other ones
    for name, spec in ex.params.items():
        assert spec["min"] <= a1[name] <= spec["max"] and round(a1[name], 2) == a1[name]
    # The reference answer is the engine's M12 with link 2's mass edited.
    model = load_robot("planar_2r").replace_body("link2", mass=a1["m2"])
    M = mass_matrix(model, [a1["q1"], a1["q2"]])
    assert evaluate(ex.answer, lesson.robot, a1) == pytest.approx(M[0, 1], abs=1e-15)
    assert attempt(lesson, ex, "DRE 123", f"{M[0, 1]:.6f}".replace(".", ",")).correct
    assert not attempt(lesson, ex, "DRE 123", f"{M[0, 1] * 1.01:.6f}").correct
    with pytest.raises(AnswerError, match=r"needs 1 number\(s\); 2 given") as info:
        attempt(lesson, ex, "DRE 123", "[1, 2]")
    assert info.value.say("pt") == "a resposta pede 1 número(s); foram dados 2"


def test_typed_answers_are_read():
    assert parse_answer("0,5") == 0.5 and parse_answer("−2.5e-3") == -2.5e-3
    np.testing.assert_array_equal(parse_answer("[1,2]"), [1, 2])  # a comma in [...] separates
    np.testing.assert_array_equal(parse_answer("0,5 1,5"), [0.5, 1.5])
    np.testing.assert_array_equal(parse_answer("1, 2"), [1, 2])
    np.testing.assert_array_equal(parse_answer("[1, 2.5]"), [1, 2.5])
    np.testing.assert_array_equal(parse_answer("1 2; 3 4"), [[1, 2], [3, 4]])
    np.testing.assert_array_equal(parse_answer("[[1, 2], [3, 4]]"), [[1, 2], [3, 4]])
    for bad in ("", "abc", "1 2; 3"):
        with pytest.raises(ValueError):
            parse_answer(bad)


@pytest.mark.slow
def test_the_projects_lessons_pass_their_checks():
    """`python -m app check` on lessons/ (what CI runs as part of the suite)."""
    cat = load_lessons()
    assert cat.errors == ()
    rows = lesson_check.run(cat)
    failed = [r for r in rows if not r.ok]
    assert rows and not failed, "\n".join(f"{r.lesson} {r.check}: {r.detail}" for r in failed)
    assert {r.lesson for r in rows} == {f"{i:02d}" for i in cat.lessons}
    out = subprocess.run(
        [sys.executable, "-m", "app", "check", "--json"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]


@pytest.mark.slow
def test_the_lesson_tab_sets_the_lab_up_and_checks_an_answer(tmp_path):
    """Without a browser: pick the lesson, its text carries MathML, a step sets θ and the
    controller, an exercise accepts the right answer and refuses a wrong one with the hint."""
    from conftest import FakeTab, wait_for

    from app.i18n import t
    from app.lab.server import create_lab

    steps = (
        "setup: {q: [0.1, 0.2], controller: damping, gains: {K_d: 0.7}, c_form: christoffel}\n"
        "  - id: pp\n"
        '    text: {pt: "O braço PP.", en: "The PP arm."}\n'
        "    setup: {robot: planar_pp, q: [0.2, 0.1], fd_method: mass_matrix,"
        " integrator: semi_implicit_euler, dt: 0.002, force: [1.0, 0.0, 0.0]}"
    )
    write(tmp_path / "01-teste", GOOD.replace("setup: {q: [0.1, 0.2], play: false}", steps))
    lab = create_lab("127.0.0.1", 0, lessons=tmp_path, simulate=False)
    tab = FakeTab(lab)
    try:
        session = wait_for(lambda: next(iter(lab.tabs.values()), None), what="a session")
        wait_for(lambda: session.matrices is not None, what="the panel")
        panel = session.views.lesson
        panel.choose.value = "1. Teste"
        assert (
            panel.lesson.id == 1 and "<math" in panel.text.content and "$" not in panel.text.content
        )
        assert np.allclose(session.q, [0.5, -0.3])  # the lesson's lab setup
        before = session.state
        panel.steps[0].value = True  # viser buttons: a click from Python
        # The same step applied headless gives the same state.
        assert session.state == step_done(pause(before), panel.lesson, panel.lesson.steps[0].id)
        assert np.allclose(session.q, [0.1, 0.2]) and session.state.panels.c_form == "christoffel"
        assert session.state.settings.controller == "damping"
        assert session.state.settings.kd_damping == 0.7
        assert "1 de 2" in panel.progress.content
        # A step on another robot, with the integration and force settings.
        before = session.state
        panel.steps[1].value = True
        assert session.state == step_done(pause(before), panel.lesson, panel.lesson.steps[1].id)
        assert session.robot == "planar_pp" and np.allclose(session.q, [0.2, 0.1])
        st = session.state.settings
        assert (st.fd_method, st.method, st.dt) == ("mass_matrix", "semi_implicit_euler", 0.002)
        assert st.force_on and np.allclose(st.force, [1.0, 0.0, 0.0])
        assert "2 de 2" in session.views.lesson.progress.content
        panel = session.views.lesson
        # Exercise 1 for student "DRE 1": M12 with link 2's mass edited.
        panel.student.value = "DRE 1"
        ex = panel.lesson.exercises[0]
        params = draw(panel.lesson, ex, "DRE 1")
        assert f"{params['q1']:g}" in panel.prompts["m12"].content
        model = load_robot("planar_2r").replace_body("link2", mass=params["m2"])
        right = mass_matrix(model, [params["q1"], params["q2"]])[0, 1]
        panel.answers["m12"].value = f"{right * 1.2:.6f}"
        panel._on_check("m12")
        assert (
            panel.feedback["m12"].content.startswith("✗") and "Σ" in panel.feedback["m12"].content
        )
        panel.answers["m12"].value = f"{right:.8f}"
        panel._on_check("m12")
        assert panel.feedback["m12"].content == t("lesson_right", "pt", tol="rel 0.001, abs 1e-09")
    finally:
        tab.close()
        lab.stop()


def test_the_course_has_lessons_1_to_16_each_complete():
    cat = load_lessons()
    assert set(range(1, 17)) <= set(cat.lessons)
    for lesson in cat:
        where = lesson.slug
        assert lesson.syllabus == lesson.id, where
        assert lesson.steps and len(lesson.exercises) >= 2, where
        both_routes = [c for c in lesson.checks if "value" not in c.a and "value" not in c.b]
        assert len(both_routes) >= 2, f"{where}: fewer than 2 checks comparing two routes"
        for lang in ("pt", "en"):
            assert len(lesson.text[lang].split()) > 400, f"{where} {lang}: text too short"
    # The Notes of the SYLLABUS the lessons must carry (in both languages).
    notes = {
        2: ["w^2"],  # the box's l² + w²
        6: ["Christoffel"],
        7: ["Christoffel"],
        10: ["m_1 r_1 g", "r_2"],  # the corrected π₄ and r_c2 = −r₂ y₂
        11: ["-g", r"2\dot{\theta}_i"],  # α₀ = [−g; 0]; the prismatic Coriolis term
        14: ["P_{i+1}a_{i+1}"],  # not the slides' P_{i+1} a_i
    }
    for lid, needles in notes.items():
        for lang in ("pt", "en"):
            text = cat.lessons[lid].text[lang].replace(" ", "")
            for needle in needles:
                assert needle.replace(" ", "") in text, (lid, lang, needle)


@pytest.mark.slow
def test_a_teacher_reproduces_a_students_exercises():
    cat = load_lessons()
    lesson = cat.lessons[7]
    out = subprocess.run(
        [sys.executable, "-m", "app", "exercises", "--student", "DRE 7", "--lesson", "7"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    from app.lessons.exercises import answer
    from app.lessons.routes import describe

    for ex in lesson.exercises:
        params = draw(lesson, ex, "DRE 7")
        line = next(x for x in out.stdout.splitlines() if x.strip().startswith(f"{ex.id}:"))
        assert str(params) in line
        assert describe(answer(lesson, ex, params)).replace("\n", " ") in line


@pytest.mark.slow
def test_the_lab_lists_a_broken_lesson_and_serves_the_others(tmp_path):
    from conftest import FakeTab, wait_for

    from app.lab.server import create_lab

    write(tmp_path / "01-boa", GOOD)
    write(
        tmp_path / "02-quebrada",
        GOOD.replace("id: 1\n", "id: 2\n", 1).replace("robot: planar_2r", "robot: r2d2"),
    )
    lab = create_lab("127.0.0.1", 0, lessons=tmp_path, simulate=False)
    tab = FakeTab(lab)
    try:
        assert list(lab.lessons.lessons) == [1] and len(lab.lessons.errors) == 1
        session = wait_for(lambda: next(iter(lab.tabs.values()), None), what="a session")
        wait_for(lambda: session.matrices is not None, what="the panel")
        assert list(session.views.lesson._titles(session.lang).values()) == [None, 1]
        out = subprocess.run(
            [sys.executable, "-m", "app", "check", "--lessons-dir", str(tmp_path)],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert out.returncode == 1 and "02-quebrada" in out.stdout and "robot" in out.stdout
    finally:
        tab.close()
        lab.stop()


def test_a_lesson_shows_its_model_derived_symbolically(tmp_path):
    from app.lessons.mathml import symbolic_formulas

    text = GOOD.replace("robot: planar_2r\n", "robot: planar_2r\nsymbolic: {show: [M, G]}\n", 1)
    write(tmp_path / "01-teste", text)
    lesson = load_lessons(tmp_path).lessons[1]
    assert lesson.symbolic == {"robot": "planar_2r", "show": ["M", "G"]}
    M, G = symbolic_formulas("planar_2r", ("M", "G"))
    # §10's closed form in symbols: M₁₁ = π₁ + 2π₂ s₂ with π₂ = m₂ r₂ l₁; G₂ = π₅ c₁₂.
    assert M.startswith("M(\\theta)") and "2 l_{1} m_{2} r_{2} s_{2}" in M
    assert "g m_{2} r_{2} c_{12}" in G
    bad = write(
        tmp_path / "02-x", text.replace("id: 1\n", "id: 2\n", 1).replace("[M, G]", "[M, H]")
    )
    assert any(str(bad) in e and "symbolic.show" in e for e in load_lessons(tmp_path).errors)


def test_every_free_motion_step_keeps_its_energy():
    """A guided step that plays the arm with τ = 0 and no friction must keep E (RK4 at 5 ms,
    10 s, as the lab runs it): a setup that drives the model through a singularity (e.g. the
    free box's pitch = ±90°) would show a wrong simulation and fails here."""
    from app.dynamics.simulate import simulate

    checked = 0
    for lesson in load_lessons():
        for step in lesson.steps:
            setup = step.setup if "robot" in step.setup else {**lesson.lab, **step.setup}
            if not setup.get("play") or setup.get("controller", "none") != "none":
                continue
            model = load_robot(setup.get("robot", lesson.robot))
            if robot_info(model.name).closed_chain is not None:
                continue  # a closed chain: test_closed_chain.py checks its energy balance
            if setup.get("friction", True) and np.any(model.friction):
                continue
            if not setup.get("friction", True):
                model = model.replace(friction=np.zeros(model.n))
            if not setup.get("gravity", True):
                model = model.replace(gravity=np.zeros(3))
            q = np.array(setup.get("q", np.zeros(model.n)), float)
            qd = np.array(setup.get("qd", np.zeros(model.n)), float)
            run = simulate(model, q, qd, 10.0, 0.005)
            scale = max(float(np.max(np.abs(run.K))), float(np.ptp(run.P)), 1e-9)
            drift = float(np.max(np.abs(run.E - run.E[0])))
            assert drift < 1e-4 * scale, (lesson.slug, step.id, drift, scale)
            checked += 1
    assert checked >= 5


@pytest.mark.parametrize(
    "robot, a, b, tol",
    [
        ("planar_3r", {"quantity": "spatial.mass_matrix"}, {"quantity": "mass_matrix"}, 1e-12),
        ("puma560", {"quantity": "spatial.gravity"}, {"quantity": "gravity_vector"}, 1e-10),
        (
            "spatial_3r",
            {"quantity": "spatial.coriolis_vector", "qd": [1.0, -2.0, 0.5]},
            {"quantity": "coriolis_vector", "qd": [1.0, -2.0, 0.5]},
            1e-12,
        ),
        (
            "planar_3r",
            {"quantity": "operational.mass_matrix"},
            {"quantity": "operational.mass_matrix_inverse_route"},
            1e-10,
        ),
        (
            "planar_3r",
            {"quantity": "rnea_trace.V", "qd": [1.0, 2.0, -1.0], "link": 3},
            {"quantity": "jacobian_velocity", "qd": [1.0, 2.0, -1.0], "link": 3},
            1e-12,
        ),
        (
            "planar_3r_rail",
            {"quantity": "closed_chain.wrench", "tau": [1.0, 0.0, 0.0, 3.0]},
            {"quantity": "closed_chain.wrench_free_route", "tau": [1.0, 0.0, 0.0, 3.0]},
            1e-8,
        ),
        ("puma560", {"quantity": "recursion.gravity"}, {"quantity": "gravity_vector"}, 1e-12),
        *[
            (
                robot,
                {"quantity": f"recursion.{name}", **arg},
                {"quantity": f"direct.{name}", **arg},
                tol,
            )
            for robot, n in (("planar_3r", 3), ("spatial_3r", 3), ("puma560", 6))
            for name, arg, tol in (
                ("jacobian_transpose_times", {"wrench": [1.0, -2.0, 0.5, 0.3, -0.7, 0.2]}, 1e-12),
                ("jacobian_times", {"x": list(np.linspace(-1, 1, n))}, 1e-12),
                ("jacobian_dot_times", {"x": list(np.linspace(-1, 1, n))}, 1e-8),
            )
        ],
        (
            "puma560",
            {"quantity": "aba_trace.P", "qd": [0.1] * 6, "tau": [0.0] * 6, "link": 6},
            {"quantity": "link_spatial_inertia", "link": 6},
            1e-12,
        ),
        (
            "planar_3r",
            {"quantity": "operational.coriolis", "qd": [1.0, -0.5, 0.7]},
            {"quantity": "operational.coriolis_fd", "qd": [1.0, -0.5, 0.7]},
            1e-7,
        ),
        (
            "puma560",
            {"quantity": "operational.push", "force": [5.0, 0, -3.0, 0.1, 0, 0.2], "task": "full"},
            {"quantity": "joint_space.push", "force": [5.0, 0, -3.0, 0.1, 0, 0.2], "task": "full"},
            1e-9,
        ),
        (
            "planar_3r_rail",
            {"quantity": "closed_chain.slides_system", "qd": [0.3, 0, 0, 0], "entry": [0]},
            {"quantity": "closed_chain.carriage_acceleration", "qd": [0.3, 0, 0, 0]},
            1e-10,
        ),
        (
            "planar_3r_rail",
            {"quantity": "closed_chain.slides_system", "load": "arm", "entry": [0]},
            {"quantity": "closed_chain.slides_system", "load": "separate", "entry": [0]},
            1e-10,
        ),
    ],
)
def test_the_quantities_of_lessons_11_to_16_agree_by_two_routes(robot, a, b, tol):
    n = load_robot(robot).n
    q = list(np.random.default_rng(n).uniform(-1.0, 1.0, n))
    if robot == "planar_3r_rail":
        q = [0.3, 0.8, -1.0, 0.9]
    A, B = evaluate({**a, "q": q}, robot), evaluate({**b, "q": q}, robot)
    np.testing.assert_allclose(A, B, atol=tol, rtol=tol)


def test_a_closed_chain_run_keeps_its_constraint_and_energy_balance():
    spec = {"q": [0.3, 0.8, -1.0, 0.9], "tau": [1.0, 0.0, 0.0, 3.0], "duration": 2.0}
    assert evaluate({"quantity": "closed_chain.drift", **spec}, "planar_3r_rail") < 1e-9
    balance = evaluate({"quantity": "closed_chain.energy_balance", **spec}, "planar_3r_rail")
    assert balance < 1e-6
