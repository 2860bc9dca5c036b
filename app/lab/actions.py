"""Everything a student can do in a lab tab, as pure functions ``state -> state``.

Each action takes a :class:`~app.lab.state.TabState` and returns the new one; it never changes
its argument, touches no GUI and keeps no hidden state. Invalid input raises the engine's error
(a ``ValueError``: :class:`~app.dynamics.errors.StateError`,
:class:`~app.dynamics.errors.InertiaError` …) and changes nothing. A tab (:mod:`app.lab.tab`)
dispatches them and its views draw the result; a grader, a test or ``python -m app check`` calls
them with no browser (``apply_setup`` sets the lab up as a lesson declares).

    >>> s = TabState.new("planar_2r")
    >>> s = set_joints(s, q=[0.5, -0.3])
    >>> s = set_settings(s, controller="damping", kd_damping=2.0)
    >>> s = apply_setup(s, {"c_form": "christoffel", "play": True})
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from app.dynamics import box_inertia, cylinder_inertia, rod_inertia, sphere_inertia
from app.dynamics.closed_chain import closed_chain_spec, project_state
from app.dynamics.errors import StateError
from app.dynamics.inertia import rotate_inertia
from app.dynamics.spatial import rpy_matrix
from app.i18n import LANGUAGES
from app.lessons.exercises import AnswerError, attempt, parse_answer

from .state import (
    ANSWER_CHARS,
    C_FORMS,
    SHAPES,
    STUDENT_CHARS,
    Attempt,
    LessonProgress,
    LinkEdit,
    Panels,
    Solid,
    TabState,
    floats,
    home_pose,
    info,
    tensor_six,
)

if TYPE_CHECKING:
    from app.lessons import Lesson

__all__ = [
    "apply_setup",
    "check_answer",
    "choose_robot",
    "edit_link",
    "go_pose",
    "lesson_setup",
    "move_joints",
    "open_lesson",
    "pause",
    "play",
    "reset_all",
    "reset_link",
    "set_answer",
    "set_joints",
    "set_language",
    "set_panels",
    "set_settings",
    "set_student",
    "show_solution",
    "step_done",
    "verdict",
    "zero_velocity",
]


# ------------------------------------------------------------------------------ joints


def _on_constraint(state: TabState, q: np.ndarray, qd: np.ndarray) -> tuple:
    """θ, θ̇ moved onto a closed chain's constraint φ = 0 (as given for an open chain)."""
    data = info(state.robot).closed_chain
    if data is None:
        return floats(q), floats(qd)
    q, qd = project_state(state.model(), closed_chain_spec(data), q, qd)
    return floats(q), floats(qd)


def set_joints(
    state: TabState, q: Sequence[float] | None = None, qd: Sequence[float] | None = None
):
    """θ and/or θ̇ (n finite values each; rad or m, rad/s or m/s). A closed chain's state is
    moved onto its constraint φ = 0.

    Raises:
        StateError: a wrong length or a value that is not a finite number.
    """
    n = state.n
    new = {}
    for name, value in (("q", q), ("qd", qd)):
        if value is None:
            continue
        v = np.asarray(floats(value, name))
        if v.shape != (n,):
            raise StateError("lab_state_length", what=name, n=n, robot=state.robot, got=len(v))
        if not np.isfinite(v).all():
            bad = int(np.flatnonzero(~np.isfinite(v))[0])
            raise StateError("state_not_finite", what=name, index=bad)
        new[name] = v
    if not new:
        return state
    q_new = new.get("q", np.asarray(state.q))
    qd_new = new.get("qd", np.asarray(state.qd))
    q_new, qd_new = _on_constraint(state, q_new, qd_new)
    return dataclasses.replace(state, q=q_new, qd=qd_new)


def move_joints(state: TabState, q_in, qd_in, held_q, held_qd) -> TabState:
    """The joint inputs the student touched (``held_q``, ``held_qd``: (n,) bool) take the
    inputs' values; the others keep θ, θ̇. While the simulation plays, a moved slider holds its
    joint: θ̇ᵢ = 0 there (a typed θ̇ᵢ gives it a push)."""
    held_q, held_qd = np.asarray(held_q, bool), np.asarray(held_qd, bool)
    q = np.where(held_q, np.asarray(q_in, float), state.q)
    qd = np.where(held_qd, np.asarray(qd_in, float), state.qd)
    if state.playing:
        qd = np.where(held_q & ~held_qd, 0.0, qd)
    return set_joints(state, q, qd)


def go_pose(state: TabState, name: str | None = None) -> TabState:
    """The robot's home pose (``name`` None) or one of its named poses; at rest while playing
    (the arm is held there), θ̇ kept while paused.

    Raises:
        StateError: a pose the robot does not have.
    """
    if name is not None and name not in info(state.robot).poses:
        raise StateError("lab_no_pose", robot=state.robot, pose=name)
    q = home_pose(state.robot, name)
    qd = (0.0,) * state.n if state.playing else state.qd
    return set_joints(state, q, qd)


def zero_velocity(state: TabState) -> TabState:
    """θ̇ = 0."""
    return set_joints(state, qd=np.zeros(state.n))


# ------------------------------------------------------------------------------ robot, language


def choose_robot(state: TabState, robot: str) -> TabState:
    """Another robot of the library: its home pose, at rest, no edits, paused; the simulation's
    choices kept (per-joint values start again); language, panels and lesson kept.

    Raises:
        StateError / RobotFileError: an unknown robot or an unreadable file.
    """
    if robot == state.robot:
        return state
    fresh = TabState.new(robot, state.lang)
    return dataclasses.replace(
        fresh,
        settings=state.settings.resized(fresh.n),
        panels=state.panels,
        lesson=state.lesson,
    )


def set_language(state: TabState, lang: str) -> TabState:
    """Every text in ``lang`` (:data:`~app.i18n.LANGUAGES`)."""
    if lang not in LANGUAGES:
        raise StateError("lab_choice", what="language", choices=list(LANGUAGES), got=repr(lang))
    return dataclasses.replace(state, lang=lang)


# ------------------------------------------------------------------------------ the inertia editor


def edit_link(
    state: TabState,
    link: int,
    *,
    mass: float,
    com: Sequence[float],
    shape: str = "keep",
    sizes: Sequence[float] = (),
    rpy: Sequence[float] = (0.0, 0.0, 0.0),
    tensor: Sequence[float] | None = None,
) -> TabState:
    """Link ``link``'s mass (kg), centre of mass (m, frame i) and inertia from ``shape``:

    - ``keep``: the tensor the link has now (and its drawn solid);
    - ``box`` (sizes l_x, l_y, l_z), ``cylinder`` (r, h), ``rod`` (l), turned by ``rpy``
      (degrees about frame i's x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll), I_c = R I_shape Rᵀ);
      ``sphere`` (r);
    - ``tensor``: the six (I_xx, I_yy, I_zz, I_xy, I_xz, I_yz) in kg·m², about C_i in frame i's
      axes (the tensor the link has, retyped, is kept as it is: a mass-only edit of a link whose
      published tensor is not physical, as the Puma 560's link 3, is allowed).

    Raises:
        InertiaError: a body that cannot exist (the engine's reason names the link).
    """
    n = state.n
    if not 0 <= int(link) < n:
        raise StateError("lab_link_range", last=n - 1, got=repr(link))
    if shape not in SHAPES:
        raise StateError("lab_choice", what="shape", choices=list(SHAPES), got=repr(shape))
    link = int(link)
    model = state.model()
    who = f"link '{model.link_names[link]}'"
    mass = float(mass)
    com = floats(com, "com")
    rpy = floats(rpy, "rpy")
    sizes = floats(sizes, "sizes")
    previous = state.edit(link)
    inertia, solid = (previous.inertia, previous.solid) if previous else (None, None)
    R = rpy_matrix(np.radians(rpy))
    make = {
        "box": lambda: rotate_inertia(box_inertia(mass, *sizes, name=who), R),
        "cylinder": lambda: rotate_inertia(cylinder_inertia(mass, *sizes, name=who), R),
        "rod": lambda: rotate_inertia(rod_inertia(mass, *sizes, name=who), R),
        "sphere": lambda: sphere_inertia(mass, *sizes, name=who),
    }
    if shape in make:
        counts = {"box": 3, "cylinder": 2, "rod": 1, "sphere": 1}
        if len(sizes) != counts[shape]:
            raise StateError("lab_sizes", shape=shape, count=counts[shape], got=len(sizes))
        inertia = tensor_six(make[shape]())
        solid = Solid(shape, sizes, (0.0, 0.0, 0.0) if shape == "sphere" else rpy)
    elif shape == "tensor":
        six = floats(tensor if tensor is not None else (), "tensor")
        if len(six) != 6:
            raise StateError("lab_tensor_six", got=len(six))
        current = tensor_six(model.inertia[link])
        if not np.allclose(six, current, rtol=1e-9, atol=1e-15):
            inertia, solid = six, None
    edit = LinkEdit(link, mass, com, inertia, solid)
    edits = tuple(sorted((*(e for e in state.edits if e.link != link), edit), key=_link))
    new = dataclasses.replace(state, edits=edits)
    new.model()  # raises InertiaError for a body that cannot exist
    return new


def _link(edit: LinkEdit) -> int:
    return edit.link


def reset_link(state: TabState, link: int) -> TabState:
    """Link ``link`` back to the library's values."""
    return dataclasses.replace(state, edits=tuple(e for e in state.edits if e.link != int(link)))


def reset_all(state: TabState) -> TabState:
    """Every link back to the library's values."""
    return dataclasses.replace(state, edits=())


# ------------------------------------------------------------------------------ simulation, panels


def set_settings(state: TabState, **changes: Any) -> TabState:
    """Some of the simulation's settings (:class:`~app.lab.state.SimSettings` fields).

    Raises:
        ValueError: an unknown field or a value a simulation cannot use (nothing changes).
    """
    unknown = set(changes) - ({f.name for f in dataclasses.fields(state.settings)} - {"n"})
    if unknown:
        raise StateError("lab_unknown_fields", what="settings", fields=sorted(map(str, unknown)))
    settings = dataclasses.replace(state.settings, **changes)
    settings.check()
    return dataclasses.replace(state, settings=settings)


def set_panels(state: TabState, **changes: Any) -> TabState:
    """What the panels show (:class:`~app.lab.state.Panels` fields)."""
    unknown = set(changes) - {f.name for f in dataclasses.fields(Panels)}
    if unknown:
        raise StateError("lab_unknown_fields", what="panels", fields=sorted(map(str, unknown)))
    if changes.get("c_form", state.panels.c_form) not in C_FORMS:
        raise StateError(
            "lab_choice", what="c_form", choices=list(C_FORMS), got=repr(changes["c_form"])
        )
    panels = dataclasses.replace(state.panels, **changes)
    return dataclasses.replace(state, panels=panels)


def play(state: TabState) -> TabState:
    return dataclasses.replace(state, playing=True)


def pause(state: TabState) -> TabState:
    return dataclasses.replace(state, playing=False)


# ------------------------------------------------------------------------------ lesson setups


GAINS = {
    "damping": {"K_d": "kd_damping"},
    "pd_gravity": {"K_p": "kp_pd", "K_d": "kd_pd"},
    "computed_torque": {"K_p": "kp_ct", "K_d": "kd_ct"},
}
"""A setup's gains → the settings' fields, by controller."""

LIVE_PANELS = {"aba", "spatial", "operational"}
"""Panels of a setup that turn the Recursion tab's live update on."""


def apply_setup(state: TabState, setup: Mapping[str, Any]) -> TabState:
    """The lab set up as a lesson declares (``lessons/README.md``: robot, q, qd, c_form,
    controller and gains, gravity, friction, rotor, integrator, dt, fd_method, model_error,
    force, show_ee, drift_correction, load, panels, play). The simulation is paused first;
    ``play`` starts it. A setup that does not fit the robot (θ of another length, say) raises
    and changes nothing.
    """
    new = pause(state)
    if "robot" in setup:
        new = choose_robot(new, setup["robot"])
    s = {}
    for key, field in (
        ("integrator", "method"),
        ("fd_method", "fd_method"),
        ("drift_correction", "drift_correction"),
        ("load", "load"),
        ("controller", "controller"),
    ):
        if key in setup:
            s[field] = str(setup[key])
    for key in ("dt", "model_error"):
        if key in setup:
            s[key] = float(setup[key])
    for key in ("gravity", "friction", "rotor"):
        if key in setup:
            s[key] = bool(setup[key])
    if "force" in setup:
        if setup["force"] is None:
            s["force_on"] = False
        else:
            s["force"], s["force_on"] = floats(setup["force"], "force"), True
    fields = GAINS.get(setup.get("controller"), {})
    for name, value in (setup.get("gains") or {}).items():
        if name in fields:
            s[fields[name]] = float(value)
    if s:
        new = set_settings(new, **s)
    p = {}
    if LIVE_PANELS & set(setup.get("panels", ())):
        p["analysis_live"] = True
    if "show_ee" in setup:
        p["show_ee"] = bool(setup["show_ee"])
    if "c_form" in setup:
        p["c_form"] = str(setup["c_form"])
    if p:
        new = set_panels(new, **p)
    if "q" in setup or "qd" in setup:
        q = setup.get("q", new.q)
        qd = setup.get("qd", np.zeros(new.n) if "q" in setup else new.qd)
        if np.shape(q) != (new.n,) or np.shape(qd) != (new.n,):
            raise StateError("lab_setup_length", n=new.n, robot=new.robot)
        new = set_joints(new, q, qd)
    if setup.get("play"):
        new = play(new)
    return new


def lesson_setup(lesson: Lesson, step_id: str | None = None) -> dict[str, Any]:
    """The setup of ``lesson`` (``step_id`` None) or of one of its steps, with its robot: a
    step's keys over the lesson's; a step on another robot starts from its own setup."""
    setup = dict(lesson.lab)
    if step_id is not None:
        step = _step(lesson, step_id)
        setup = dict(step.setup) if "robot" in step.setup else {**setup, **step.setup}
    setup.setdefault("robot", lesson.robot)
    return setup


def _step(lesson: Lesson, step_id: str):
    step = next((st for st in lesson.steps if st.id == step_id), None)
    if step is None:
        raise StateError("lab_no_step", lesson=lesson.id, step=step_id)
    return step


# ------------------------------------------------------------------------------ lesson progress


def open_lesson(state: TabState, lesson: Lesson | None) -> TabState:
    """Open ``lesson`` (None: close it) and set the lab up for it; the identifier stays."""
    lesson_id = None if lesson is None else lesson.id
    if lesson_id == state.lesson.lesson:
        return state
    progress = LessonProgress(
        lesson=lesson_id, student=state.lesson.student, attempts=state.lesson.attempts
    )
    new = dataclasses.replace(state, lesson=progress)
    return new if lesson is None else apply_setup(new, lesson_setup(lesson))


def step_done(state: TabState, lesson: Lesson, step_id: str | None) -> TabState:
    """The lab set up as ``lesson``'s step (None: the lesson itself) declares; a step is marked
    done."""
    _check_open(state, lesson)
    new = apply_setup(state, lesson_setup(lesson, step_id))
    if step_id is not None and step_id not in state.lesson.done:
        new = _progress(new, done=(*state.lesson.done, step_id))
    return new


def set_student(state: TabState, text: str) -> TabState:
    """The identifier the exercises' numbers are drawn from (stripped, at most 100 characters);
    the feedback shown goes."""
    student = str(text).strip()[:STUDENT_CHARS]
    if student == state.lesson.student:
        return state
    return _progress(state, student=student, feedback=())


def set_answer(state: TabState, exercise: str, text: str) -> TabState:
    """What an answer box holds (not checked yet)."""
    answers = {**dict(state.lesson.answers), exercise: str(text)[:ANSWER_CHARS]}
    return _progress(state, answers=tuple(answers.items()))


def verdict(lesson: Lesson, exercise_id: str, student: str, text: str) -> tuple[str, str]:
    """(verdict, reason) of answer ``text``: one of ``right``, ``wrong``, ``unreadable`` (with
    the reason's code path in the exercise module), ``not_finite``."""
    ex = exercise(lesson, exercise_id)
    try:
        if not np.isfinite(parse_answer(text)).all():  # "nan", "inf", "1e999" are floats
            return "not_finite", ""
        result = attempt(lesson, ex, student, text)
    except AnswerError as e:
        return "unreadable", str(e)
    return ("right" if result.correct else "wrong"), ""


def check_answer(
    state: TabState, lesson: Lesson, exercise_id: str, text: str, now: float | None = None
) -> TabState:
    """Check answer ``text`` to an exercise of the open lesson: the attempt is kept (answer as
    typed, verdict, time ``now``, s since the epoch) and its verdict shown; without an
    identifier nothing is checked and the tab says it needs one."""
    _check_open(state, lesson)
    exercise(lesson, exercise_id)
    text = str(text)[:ANSWER_CHARS]
    new = set_answer(state, exercise_id, text)
    progress = new.lesson
    if not progress.student:
        return _progress(new, feedback=_shown(progress, exercise_id, "need_student"))
    kind, _ = verdict(lesson, exercise_id, progress.student, text)
    at = time.time() if now is None else float(now)
    attempt = Attempt(lesson.id, exercise_id, text, kind, at)
    return _progress(
        new,
        attempts=(*progress.attempts, attempt),
        feedback=_shown(progress, exercise_id, "attempt"),
    )


def show_solution(state: TabState, lesson: Lesson, exercise_id: str) -> TabState:
    """Show an exercise's solution at the student's numbers (needs the identifier)."""
    _check_open(state, lesson)
    exercise(lesson, exercise_id)
    kind = "solution" if state.lesson.student else "need_student"
    return _progress(state, feedback=_shown(state.lesson, exercise_id, kind))


def exercise(lesson: Lesson, exercise_id: str):
    ex = next((e for e in lesson.exercises if e.id == exercise_id), None)
    if ex is None:
        raise StateError("lab_no_exercise", lesson=lesson.id, exercise=exercise_id)
    return ex


def _check_open(state: TabState, lesson: Lesson) -> None:
    if state.lesson.lesson != lesson.id:
        raise StateError("lab_not_open", lesson=lesson.id, open=str(state.lesson.lesson))


def _shown(progress: LessonProgress, exercise_id: str, kind: str) -> tuple:
    return tuple({**dict(progress.feedback), exercise_id: kind}.items())


def _progress(state: TabState, **changes: Any) -> TabState:
    return dataclasses.replace(state, lesson=dataclasses.replace(state.lesson, **changes))
