"""A lab tab's state as data (app.lab.state) and the student's actions as pure functions
(app.lab.actions), with no viser and no browser: JSON round trips, refusals that change nothing,
values checked against closed forms and the engine, lesson setups as ``python -m app check``
applies them (a broken one fails the check)."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from app.dynamics import mass_matrix, robot_names
from app.dynamics.errors import DynamicsError, StateError
from app.lab import actions as act
from app.lab.state import FORMAT, TabState, base_model, home_pose
from app.lessons import load_lessons
from app.lessons.exercises import answer, draw

LESSONS = load_lessons()


@pytest.mark.slow  # a process of its own
def test_state_and_actions_import_with_viser_absent():
    """A grader's process with no viser (and no web framework) at all."""
    code = (
        "import sys\n"
        "for name in ('viser', 'fastapi', 'starlette', 'uvicorn'):\n"
        "    sys.modules[name] = None  # import of it fails\n"
        "from app.lab.state import TabState\n"
        "from app.lab import actions\n"
        "s = actions.set_joints(TabState.new('planar_2r'), q=[0.1, 0.2])\n"
        "assert TabState.from_json(s.to_json()) == s\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


@pytest.mark.parametrize("robot", robot_names())
def test_a_new_state_round_trips_for_every_library_robot(robot):
    s = TabState.new(robot)
    again = TabState.from_json(s.to_json())
    assert again == s
    model = base_model(robot)
    assert s.n == model.n and s.qd == (0.0,) * model.n
    assert np.all(np.asarray(s.q) >= np.where(np.isfinite(model.q_lower), model.q_lower, -np.inf))
    assert s.model() is model  # no edit: the library's model itself


def _lesson_with_exercises():
    return next(lesson for lesson in LESSONS if lesson.exercises and lesson.robot == "planar_2r")


def _worked_state() -> TabState:
    s = TabState.new("planar_2r", "en")
    s = act.set_joints(s, q=[0.3, -0.4], qd=[0.1, 0.0])
    s = act.edit_link(s, 1, mass=2.5, com=[0.0, -0.3, 0.0], shape="box", sizes=[0.06, 0.6, 0.06])
    s = act.edit_link(s, 0, mass=1.2, com=[0.1, 0.0, 0.0], shape="rod", sizes=[0.4], rpy=[0, 90, 0])
    s = act.set_settings(s, controller="pd_gravity", kp_pd=30.0, kd_pd=4.0, dt=0.002)
    s = act.set_panels(s, c_form="christoffel", show_inertia=True)
    lesson = _lesson_with_exercises()
    s = act.open_lesson(s, lesson)
    s = act.step_done(s, lesson, lesson.steps[0].id)
    s = act.set_student(s, "DRE 7")
    ex = lesson.exercises[0]
    right = answer(lesson, ex, draw(lesson, ex, "DRE 7"))
    s = act.check_answer(s, lesson, ex.id, "12345", now=1000.0)
    s = act.check_answer(s, lesson, ex.id, json.dumps(np.asarray(right).tolist()), now=1001.0)
    return s


def test_a_state_after_edits_lesson_steps_and_answers_round_trips():
    s = _worked_state()
    text = s.to_json()
    assert json.loads(text)["format"] == FORMAT
    assert TabState.from_json(text) == s
    assert TabState.from_json(text).model().mass[0] == 1.2


def test_every_attempt_is_kept_with_its_verdict_and_time():
    s = _worked_state()
    attempts = s.lesson.attempts
    assert [(a.answer[:5], a.verdict, a.time) for a in attempts][:1] == [("12345", "wrong", 1000.0)]
    assert attempts[-1].verdict == "right" and attempts[-1].time == 1001.0
    assert len(attempts) == 2 and s.lesson.shown(attempts[0].exercise) == "attempt"


@pytest.mark.parametrize(
    "broken",
    [
        "",
        "[]",
        "{}",
        '{"format": 99}',
        "not json",
    ],
)
def test_broken_json_is_refused_with_a_reason(broken):
    with pytest.raises(StateError):
        TabState.from_json(broken)


def _mutated(mutate) -> str:
    data = json.loads(_worked_state().to_json())
    mutate(data)
    return json.dumps(data)


@pytest.mark.parametrize(
    "mutate, says",
    [
        (lambda d: d.update(robot="no_such_robot"), "no_such_robot"),
        (lambda d: d.update(q=[0.1]), "2"),
        (lambda d: d.update(q=[0.1, "x"]), "numbers"),
        (lambda d: d["settings"].update(controller="bogus"), "bogus"),
        (lambda d: d["settings"].update(dt=5.0), "Δt"),
        (lambda d: d["panels"].update(c_form="other"), "other"),
        (lambda d: d["edits"][0].update(mass=-1.0), "mass"),
        (lambda d: d["edits"].append(dict(d["edits"][0])), "once"),
        (lambda d: d.update(lang="fr"), "fr"),
        (lambda d: d["panels"].update(colour="red"), "colour"),
        (lambda d: d.pop("lesson"), "lesson"),
        (lambda d: d.update(playing="yes"), "playing"),
    ],
)
def test_a_state_that_cannot_be_is_refused_whole(mutate, says):
    with pytest.raises(DynamicsError) as e:
        TabState.from_json(_mutated(mutate))
    assert says in str(e.value)
    assert e.value.text("pt") and e.value.text("pt") != str(e.value)  # said in Portuguese too


def test_a_refused_action_changes_nothing_and_says_why_in_both_languages():
    s = TabState.new("planar_2r")
    for call in (
        lambda: act.set_joints(s, q=[float("nan"), 0.0]),
        lambda: act.set_joints(s, q=[0.1, 0.2, 0.3]),
        lambda: act.edit_link(s, 1, mass=-1.0, com=[0, 0, 0]),
        lambda: act.edit_link(s, 1, mass=1.0, com=[0, 0, 0], shape="box", sizes=[0.1, -0.2, 0.1]),
        lambda: act.edit_link(s, 9, mass=1.0, com=[0, 0, 0]),
        lambda: act.set_settings(s, kd_damping=-2.0),
        lambda: act.set_settings(s, warp=9),
        lambda: act.set_language(s, "fr"),
        lambda: act.go_pose(s, "no such pose"),
        lambda: act.apply_setup(s, {"q": [0.1, 0.2, 0.3]}),
    ):
        with pytest.raises(DynamicsError) as e:
            call()
        assert e.value.text("pt") != e.value.text("en"), e.value
    assert s == TabState.new("planar_2r")


def test_a_box_edit_gives_the_closed_form_tensor_and_M_follows():
    s = TabState.new("planar_2r")
    m, (a, b, c) = 2.5, (0.06, 0.6, 0.06)
    edited = act.edit_link(s, 1, mass=m, com=[0.0, -0.3, 0.0], shape="box", sizes=[a, b, c])
    I = edited.model().inertia[1]
    np.testing.assert_allclose(
        np.diag(I), m / 12 * np.array([b**2 + c**2, a**2 + c**2, a**2 + b**2])
    )
    # M(θ) of the planar 2R with link 2's new parameters (SYLLABUS §10 closed form).
    # M22 of a planar arm: link 2's inertia about joint 2's axis, I_zz + m₂ |c₂|² (c₂ ⟂ z).
    model, q = edited.model(), np.array([0.3, -0.4])
    c2 = model.com[1]
    assert np.isclose(mass_matrix(model, q)[1, 1], I[2, 2] + m * (c2[0] ** 2 + c2[1] ** 2))
    # Reset: the library's values again, the same model object.
    assert act.reset_link(edited, 1).model() is base_model("planar_2r")


def test_a_rod_turned_by_rpy_gives_R_I_Rt():
    s = TabState.new("spatial_3r")
    edited = act.edit_link(s, 1, mass=2.0, com=[0, 0, 0], shape="rod", sizes=[0.5], rpy=[0, 90, 0])
    u = np.array([1.0, 0.0, 0.0])  # the rod's z axis turned onto frame 2's x axis
    expected = 2.0 * 0.5**2 / 12 * (np.eye(3) - np.outer(u, u))
    np.testing.assert_allclose(edited.model().inertia[1], expected, atol=1e-15)
    assert edited.solids()[1].shape == "rod" and edited.solids()[1].rpy == (0.0, 90.0, 0.0)


def test_a_moved_slider_holds_its_joint_while_playing():
    s = act.play(act.set_joints(TabState.new("planar_2r"), q=[0.1, 0.2], qd=[0.5, -0.5]))
    moved = act.move_joints(s, [0.7, 9.0], [9.0, 9.0], [True, False], [False, False])
    assert moved.q == (0.7, 0.2) and moved.qd == (0.0, -0.5)  # held: at rest; the other kept
    paused = act.move_joints(act.pause(s), [0.7, 9.0], [9.0, 9.0], [True, False], [False, False])
    assert paused.qd == (0.5, -0.5)


def test_choosing_a_robot_keeps_the_choices_and_starts_at_home():
    s = act.set_settings(TabState.new("planar_2r"), controller="damping", kd_damping=3.0)
    s = act.edit_link(s, 0, mass=4.0, com=[0, 0, 0])
    p = act.choose_robot(s, "puma560")
    assert p.robot == "puma560" and p.q == home_pose("puma560") and p.edits == ()
    assert p.settings.controller == "damping" and p.settings.kd_damping == 3.0
    assert len(p.settings.tau_manual) == 6 and p.playing is False


def test_a_closed_chains_state_is_moved_onto_its_constraint():
    s = TabState.new("planar_3r_rail")
    moved = act.set_joints(s, q=np.asarray(s.q) + 0.05)
    from app.dynamics.closed_chain import closed_chain_spec, project_state
    from app.lab.state import info

    spec = closed_chain_spec(info("planar_3r_rail").closed_chain)
    q2, _ = project_state(moved.model(), spec, np.array(moved.q), np.array(moved.qd))
    np.testing.assert_allclose(q2, moved.q, atol=1e-10)


def test_every_lesson_setup_applies_headless_and_shows_what_it_declares():
    from app.lessons.check import setup_state_problems

    for lesson in LESSONS:
        s = act.open_lesson(TabState.new("planar_2r"), lesson)
        assert s.robot == lesson.lab.get("robot", lesson.robot)
        assert setup_state_problems(act.lesson_setup(lesson), s) == [], lesson.id


def test_check_fails_a_setup_that_does_not_fit_its_robot():
    from app.lessons.check import run
    from app.lessons.loader import Catalogue

    lesson = next(iter(LESSONS))
    step = dataclasses.replace(lesson.steps[0], setup={"q": [0.1, 0.2, 0.3, 0.4, 0.5]})
    broken = dataclasses.replace(lesson, steps=(step, *lesson.steps[1:]), checks=(), exercises=())
    rows = run(Catalogue({broken.id: broken}, ()), broken.id)
    row = next(r for r in rows if r.check == "lab setups")
    assert not row.ok and step.id in row.detail
