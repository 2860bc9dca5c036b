"""``python -m app check``: every lesson's checks and exercises, without a browser.

A check compares its two routes within its tolerance. An exercise is checked by computing its
reference answer for a sample student (finite numbers), and by typing that answer back (it
must be accepted) and a wrong one (it must be refused). Broken lesson files are rows too.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np

from .exercises import answer, attempt, draw
from .loader import Catalogue, load_lessons
from .routes import close, describe, evaluate

SAMPLE_STUDENT = "check"


@dataclasses.dataclass(frozen=True)
class Row:
    lesson: str
    check: str
    value: str
    expected: str
    ok: bool
    detail: str = ""


def _format_answer(a: np.ndarray) -> str:
    a = np.asarray(a, dtype=float)
    if a.ndim == 0:
        return repr(float(a))
    return json.dumps(a.tolist())


def run(catalogue: Catalogue | None = None, lesson: int | None = None) -> list[Row]:
    catalogue = catalogue if catalogue is not None else load_lessons()
    rows = [Row("?", "lesson file", "", "", False, e) for e in catalogue.errors]
    chosen = [x for x in catalogue if lesson is None or x.id == lesson]
    if lesson is not None and not chosen:
        rows.append(Row(str(lesson), "lesson", "", "", False, f"no lesson {lesson}"))
    for les in chosen:
        name = f"{les.id:02d}"
        rows += _text_and_setup_rows(les, name)
        for ch in les.checks:
            try:
                a = evaluate(ch.a, les.robot)
                b = evaluate(ch.b, les.robot)
                ok, err = close(a, b, ch.tolerance)
                tol = ch.tolerance
                rows.append(
                    Row(
                        name,
                        ch.id,
                        describe(a),
                        describe(b),
                        ok,
                        f"max |a − b| = {err:.3g} (tol abs {tol['abs']:g}, rel {tol['rel']:g})",
                    )
                )
            except Exception as e:  # a route that fails is a failed check, with its reason
                rows.append(Row(name, ch.id, "", "", False, f"{type(e).__name__}: {e}"))
        for ex in les.exercises:
            label = f"exercise {ex.id}"
            try:
                params = draw(les, ex, SAMPLE_STUDENT)
                ref = answer(les, ex, params)
                finite = bool(np.all(np.isfinite(ref)))
                right = attempt(les, ex, SAMPLE_STUDENT, _format_answer(ref))
                wrong_value = np.asarray(ref) * 1.5 + 1.0
                wrong = attempt(les, ex, SAMPLE_STUDENT, _format_answer(wrong_value))
                ok = finite and right.correct and not wrong.correct
                detail = f"params {params}; right answer accepted: {right.correct}, wrong refused: {not wrong.correct}"
                rows.append(Row(name, label, describe(ref), "finite, checkable", ok, detail))
            except Exception as e:
                rows.append(Row(name, label, "", "", False, f"{type(e).__name__}: {e}"))
    return rows


def _text_and_setup_rows(les, name: str) -> list[Row]:
    """Every formula of both texts renders as MathML; every setup fits the robot."""

    from .mathml import formulas, latex_to_mathml

    rows = []
    for lang in ("pt", "en"):
        found = formulas(les.text[lang])
        bad = []
        for latex, display in found:
            try:
                latex_to_mathml(latex, display)
            except ValueError as e:
                bad.append(str(e))
        rows.append(
            Row(
                name,
                f"text {lang}: math",
                f"{len(found)} formulas",
                "all render",
                not bad and bool(found),
                "; ".join(bad[:3]),
            )
        )
    if les.symbolic is not None:
        from .mathml import symbolic_formulas

        try:
            shown = symbolic_formulas(les.symbolic["robot"], tuple(les.symbolic["show"]))
            for f in shown:
                latex_to_mathml(f, True)
            rows.append(
                Row(name, "symbolic formulas", f"{len(shown)} formulas", "derived, render", True)
            )
        except Exception as e:
            rows.append(Row(name, "symbolic formulas", "", "", False, f"{type(e).__name__}: {e}"))
    rows.append(_setup_row(les, name))
    return rows


def setup_state_problems(setup: dict, state) -> list[str]:
    """What of ``setup`` the state it was applied to does not show (robot, θ, θ̇, controller and
    gains, physics, integration, force, C form, play)."""
    from app.lab.actions import GAINS

    s, p, out = state.settings, state.panels, []

    def differs(what, want, got) -> None:
        if not np.array_equal(np.asarray(want, dtype=object), np.asarray(got, dtype=object)):
            if not (np.shape(want) == np.shape(got) and np.allclose(want, got, rtol=0, atol=0)):
                out.append(f"{what}: setup {want!r}, state {got!r}")

    if "robot" in setup:
        differs("robot", setup["robot"], state.robot)
    for key in ("q", "qd"):
        if key in setup:
            differs(key, [float(x) for x in setup[key]], list(getattr(state, key)))
    fields = {
        "controller": "controller",
        "integrator": "method",
        "fd_method": "fd_method",
        "dt": "dt",
        "model_error": "model_error",
        "gravity": "gravity",
        "friction": "friction",
        "rotor": "rotor",
        "drift_correction": "drift_correction",
        "load": "load",
    }
    for key, field in fields.items():
        if key in setup:
            differs(key, setup[key], getattr(s, field))
    for gain, field in GAINS.get(setup.get("controller"), {}).items():
        if gain in (setup.get("gains") or {}):
            differs(f"gains.{gain}", float(setup["gains"][gain]), getattr(s, field))
    if "force" in setup:
        if setup["force"] is None:
            differs("force on", False, s.force_on)
        else:
            differs("force", [float(x) for x in setup["force"]], list(s.force))
            differs("force on", True, s.force_on)
    if "c_form" in setup:
        differs("c_form", setup["c_form"], p.c_form)
    if "show_ee" in setup:
        differs("show_ee", bool(setup["show_ee"]), p.show_ee)
    differs("play", bool(setup.get("play", False)), state.playing)
    return out


def _setup_row(les, name: str) -> Row:
    """Every setup (the lesson's and each step's) applied to a fresh lab state with no browser
    (:func:`app.lab.actions.apply_setup`, as the lesson tab's buttons do) gives the state it
    declares; a setup that does not fit its robot, or that the state does not show, fails."""
    from app.lab.actions import lesson_setup, open_lesson, step_done
    from app.lab.state import TabState

    wrong = []
    try:
        opened = open_lesson(TabState.new(les.robot), les)
    except Exception as e:
        return Row(name, "lab setups", "", "", False, f"lesson setup: {type(e).__name__}: {e}")
    wrong += [f"lab: {w}" for w in setup_state_problems(lesson_setup(les), opened)]
    for st in les.steps:
        try:
            after = step_done(opened, les, st.id)
        except Exception as e:
            wrong.append(f"step {st.id}: {type(e).__name__}: {e}")
            continue
        if st.id not in after.lesson.done:
            wrong.append(f"step {st.id}: not marked done")
        # A step is applied to what the lab shows (θ of a closed chain projected onto φ = 0).
        setup = lesson_setup(les, st.id)
        robot = setup.get("robot", les.robot)
        if info_closed(robot):
            setup = {k: v for k, v in setup.items() if k not in ("q", "qd")}
            wrong += [f"step {st.id}: {w}" for w in off_constraint(robot, after)]
        wrong += [f"step {st.id}: {w}" for w in setup_state_problems(setup, after)]
    return Row(
        name,
        "lab setups",
        f"{len(les.steps)} steps",
        "states as declared",
        not wrong,
        "; ".join(wrong),
    )


def info_closed(robot: str) -> bool:
    from app.lab.state import info

    return info(robot).closed_chain is not None


def off_constraint(robot: str, state) -> list[str]:
    """A closed chain's state must be on its constraint: projecting it again moves nothing."""
    from app.dynamics.closed_chain import closed_chain_spec, project_state
    from app.lab.state import info

    q, qd = np.array(state.q), np.array(state.qd)
    q2, qd2 = project_state(state.model(), closed_chain_spec(info(robot).closed_chain), q, qd)
    if np.allclose(q2, q, rtol=0, atol=1e-10) and np.allclose(qd2, qd, rtol=0, atol=1e-10):
        return []
    return [f"θ, θ̇ off the constraint φ = 0 by {np.max(np.abs(q2 - q)):.3g}"]


def print_table(rows: list[Row]) -> None:
    width = max([len(r.check) for r in rows] + [5])
    for r in rows:
        mark = "✓" if r.ok else "✗"
        value = r.value.replace("\n", " ")
        expected = r.expected.replace("\n", " ")
        print(
            f"{mark} {r.lesson:>3}  {r.check:<{width}}  {value[:60]:<60}  {expected[:40]:<40}  {r.detail}"
        )
    failed = sum(not r.ok for r in rows)
    print(f"\n{len(rows) - failed} ✓, {failed} ✗")


def main(lesson: int | None = None, as_json: bool = False, directory=None) -> int:
    rows = run(load_lessons(directory), lesson)
    if as_json:
        print(json.dumps([dataclasses.asdict(r) for r in rows], ensure_ascii=False, indent=1))
    else:
        print_table(rows)
    return 0 if rows and all(r.ok for r in rows) else 1


def exercises_table(student: str, lesson: int | None = None, directory=None) -> int:
    """``python -m app exercises --student ID``: that student's numbers and answers."""
    catalogue = load_lessons(directory)
    for e in catalogue.errors:
        print(f"✗ {e}")
    for les in catalogue:
        if lesson is not None and les.id != lesson:
            continue
        print(f"\n# {les.id:02d} {les.title['pt']} / {les.title['en']}")
        for ex in les.exercises:
            params = draw(les, ex, student)
            ref = answer(les, ex, params)
            print(f"  {ex.id}: {params} → {describe(ref)} {ex.unit}".replace("\n", " "))
    return 1 if catalogue.errors else 0
