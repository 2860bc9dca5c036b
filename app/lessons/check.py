"""``python -m app check``: every lesson's checks and exercises, without a browser.

A check compares its two routes within its tolerance. An exercise is checked by computing its
reference answer for a sample student (finite numbers), and by typing that answer back (it
must be accepted) and a wrong one (it must be refused). Broken lesson files are rows too.

The work is cut into pieces (:func:`plan`: each simulation alone, each lesson's quick rows
together) that ``--jobs`` worker processes take, the slowest first; the rows are put back in
lesson order, so the table and the JSON are the same, byte for byte, as in one process. An
exercise's reference answer is computed once per row (given to ``attempt``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import multiprocessing as mp
import os
import sys
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed

import numpy as np

from . import exercises
from .exercises import answer, attempt, draw
from .loader import Catalogue, load_lessons
from .model import Lesson
from .routes import QUANTITIES, close, describe, evaluate

SAMPLE_STUDENT = "check"


@dataclasses.dataclass(frozen=True)
class Row:
    lesson: str
    check: str
    value: str
    expected: str
    ok: bool
    detail: str = ""


def format_answer(a: np.ndarray) -> str:
    """An answer as a student would type it (a number, or a JSON list), to full precision."""
    a = np.asarray(a, dtype=float)
    if a.ndim == 0:
        return repr(float(a))
    return json.dumps(a.tolist())


def run(
    catalogue: Catalogue | None = None,
    lesson: int | None = None,
    jobs: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> list[Row]:
    """Every row of ``catalogue`` (or of one ``lesson``), in lesson order.

    ``jobs`` > 1 computes the lessons' rows in that many worker processes (:func:`run_parallel`)
    and gives the same rows in the same order as ``jobs=1``, which computes them here.
    ``progress(done, total)`` is told the rows computed so far after each piece of work.
    """
    catalogue = catalogue if catalogue is not None else load_lessons()
    if jobs > 1:
        with check_pool(jobs) as pool:
            return run_parallel(pool, catalogue, lesson, progress)
    rows, chosen = _head_rows(catalogue, lesson)
    total = len(rows) + sum(unit_size(les, u) for les in chosen for u in lesson_units(les))
    if progress is not None:
        progress(len(rows), total)
    for les in chosen:
        for unit in lesson_units(les):
            rows += unit_rows(les, unit)
            if progress is not None:
                progress(len(rows), total)
    return rows


def _head_rows(catalogue: Catalogue, lesson: int | None) -> tuple[list[Row], list[Lesson]]:
    """The rows that come before every lesson's (broken lesson files, an unknown ``lesson``)
    and the lessons to check."""
    rows = [Row("?", "lesson file", "", "", False, e) for e in catalogue.errors]
    chosen = [x for x in catalogue if lesson is None or x.id == lesson]
    if lesson is not None and not chosen:
        rows.append(Row(str(lesson), "lesson", "", "", False, f"no lesson {lesson}"))
    return rows, chosen


# ------------------------------------------------------------------ a lesson's units of work
# A unit is ("text", 0): the texts' math, the symbolic formulas and the lab setups (rows of
# _text_and_setup_rows); ("check", i): the lesson's i-th check; ("exercise", i): its i-th
# exercise. A lesson's rows are its units' rows in the order of lesson_units.


def lesson_units(les: Lesson) -> list[tuple[str, int]]:
    """The units of ``les`` in the order of its rows."""
    return (
        [("text", 0)]
        + [("check", i) for i in range(len(les.checks))]
        + [("exercise", i) for i in range(len(les.exercises))]
    )


def unit_size(les: Lesson, unit: tuple[str, int]) -> int:
    """How many rows ``unit`` gives (known before it runs, for the progress line)."""
    return 3 + (les.symbolic is not None) if unit[0] == "text" else 1


def unit_rows(les: Lesson, unit: tuple[str, int]) -> list[Row]:
    """The rows of one unit of lesson ``les`` (see :func:`lesson_units`)."""
    kind, i = unit
    name = f"{les.id:02d}"
    if kind == "text":
        return _text_and_setup_rows(les, name)
    if kind == "check":
        return [_check_row(les, name, les.checks[i])]
    return [_exercise_row(les, name, les.exercises[i])]


def _check_row(les: Lesson, name: str, ch) -> Row:
    try:
        a = evaluate(ch.a, les.robot)
        b = evaluate(ch.b, les.robot)
        ok, err = close(a, b, ch.tolerance)
        tol = ch.tolerance
        return Row(
            name,
            ch.id,
            describe(a),
            describe(b),
            ok,
            f"max |a − b| = {err:.3g} (tol abs {tol['abs']:g}, rel {tol['rel']:g})",
        )
    except Exception as e:  # a route that fails is a failed check, with its reason
        return Row(name, ch.id, "", "", False, f"{type(e).__name__}: {e}")


def _exercise_row(les: Lesson, name: str, ex) -> Row:
    label = f"exercise {ex.id}"
    try:
        params = draw(les, ex, SAMPLE_STUDENT)
        ref = exercises.answer(les, ex, params)
        finite = bool(np.all(np.isfinite(ref)))
        # The typed answers are checked as a student's are, against the reference just
        # computed (not computed again for each: lesson 13's is seconds of simulation).
        right = attempt(les, ex, SAMPLE_STUDENT, format_answer(ref), expected=ref)
        wrong_value = np.asarray(ref) * 1.5 + 1.0
        wrong = attempt(les, ex, SAMPLE_STUDENT, format_answer(wrong_value), expected=ref)
        ok = finite and right.correct and not wrong.correct
        detail = f"params {params}; right answer accepted: {right.correct}, wrong refused: {not wrong.correct}"
        return Row(name, label, describe(ref), "finite, checkable", ok, detail)
    except Exception as e:
        return Row(name, label, "", "", False, f"{type(e).__name__}: {e}")


# ------------------------------------------------------------------ lessons in parallel
STEP_COST = (
    ("simulate.tracking_error", 0.7, 5.0, 0.005),
    ("simulate.", 0.1, 2.0, 0.005),
    ("closed_chain.", 2.0, 5.0, 0.005),
    ("rigid_body.", 0.08, 10.0, 1e-3),
    ("identify.", 0.01, 10.0, 0.01),
)
"""For a quantity that runs over time: (name prefix, rough cost of one step in ms on this 2-core
machine with the compiled kernels, the route's default duration and dt in s). A free arm's RK4
step is one compiled ABA per stage; a controller that runs the numpy RNEA per stage costs more,
a closed chain's projected step more still; a sampled excitation does not integrate."""

HEAVY = 100.0
"""A unit estimated to cost at least this (ms) is a piece of work of its own; a lesson's lighter
units go together in one piece (they share its caches, e.g. the symbolic derivation)."""


def spec_cost(spec: dict) -> float:
    """A rough cost of evaluating ``spec`` (ms): for a quantity that takes a ``duration``, its
    steps times the cost of one step (:data:`STEP_COST`), else 1. Only the order in which the
    work is handed out depends on it, never a row."""
    quantity = str(spec.get("quantity", ""))
    if "duration" not in QUANTITIES.get(quantity, (None, ()))[1]:
        return 1.0
    per_step, duration, dt = next(
        (row[1:] for row in STEP_COST if quantity.startswith(row[0])), (1.0, 2.0, 0.005)
    )
    try:
        steps = float(spec.get("duration", duration)) / float(spec.get("dt", dt))
    except (TypeError, ValueError, ZeroDivisionError):  # an exercise's parameter: unknown
        steps = duration / dt
    return per_step * steps


def unit_cost(les: Lesson, unit: tuple[str, int]) -> float:
    """A rough cost of one unit (ms): a symbolic derivation ~500, a check its two sides, an
    exercise its reference answer (computed once per row)."""
    kind, i = unit
    if kind == "text":
        return 50.0 + (500.0 if les.symbolic is not None else 0.0)
    if kind == "check":
        return spec_cost(les.checks[i].a) + spec_cost(les.checks[i].b)
    return spec_cost(les.exercises[i].answer)


@dataclasses.dataclass(frozen=True)
class Piece:
    """Units of one lesson computed together in one worker, with their estimated cost (ms)."""

    position: int  # the lesson's place among the checked ones
    lesson: Lesson
    units: tuple[tuple[str, int], ...]
    cost: float


def plan(lessons: list[Lesson]) -> list[Piece]:
    """The pieces of work, the slowest first: each heavy unit alone, each lesson's light units
    together. Workers take them in this order, so a long simulation does not start last and
    keep one core busy while the other waits (the longest one first, the short ones fill in)."""
    pieces = []
    for position, les in enumerate(lessons):
        light = []
        for unit in lesson_units(les):
            cost = unit_cost(les, unit)
            if cost >= HEAVY and unit[0] != "text":
                pieces.append(Piece(position, les, (unit,), cost))
            else:
                light.append((unit, cost))
        pieces.append(Piece(position, les, tuple(u for u, _ in light), sum(c for _, c in light)))
    return sorted(pieces, key=lambda p: -p.cost)


def piece_rows(lesson: Lesson, units: tuple[tuple[str, int], ...]) -> list[list[Row]]:
    """In a worker: the rows of each of ``units`` of ``lesson``."""
    return [unit_rows(lesson, unit) for unit in units]


def warm_up() -> None:
    """In a worker: import what the units use, while the main process reads the lessons."""
    import app.lab.actions  # noqa: F401
    import app.lessons.mathml  # noqa: F401


@contextlib.contextmanager
def check_pool(jobs: int) -> Iterator[ProcessPoolExecutor]:
    """``jobs`` worker processes (spawned: a clean interpreter each, as on every platform),
    already importing the engine when this returns. They ignore Ctrl+C and end with this
    process; on an error or an interruption they are killed, else shut down."""
    from app.jobs import kill_pool, worker_init

    pool = ProcessPoolExecutor(
        max_workers=jobs, mp_context=mp.get_context("spawn"), initializer=worker_init
    )
    for _ in range(jobs):
        pool.submit(warm_up)
    try:
        yield pool
    except BaseException:
        kill_pool(pool)
        raise
    pool.shutdown(wait=True)


def run_parallel(
    pool: ProcessPoolExecutor,
    catalogue: Catalogue,
    lesson: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[Row]:
    """:func:`run`'s rows computed by ``pool``'s workers (:func:`plan`), merged back in lesson
    order: the same rows, in the same order, as the serial run."""
    rows, chosen = _head_rows(catalogue, lesson)
    total = len(rows) + sum(unit_size(les, u) for les in chosen for u in lesson_units(les))
    done = len(rows)
    if progress is not None:
        progress(done, total)
    futures = {pool.submit(piece_rows, p.lesson, p.units): p for p in plan(chosen)}
    got: dict[tuple[int, tuple[str, int]], list[Row]] = {}
    for future in as_completed(futures):
        piece = futures[future]
        for unit, unit_rows_ in zip(piece.units, future.result(), strict=True):
            got[(piece.position, unit)] = unit_rows_
            done += len(unit_rows_)
        if progress is not None:
            progress(done, total)
    for position, les in enumerate(chosen):
        for unit in lesson_units(les):
            rows += got[(position, unit)]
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


def main(
    lesson: int | None = None,
    as_json: bool = False,
    directory=None,
    jobs: int | None = None,
    lang: str = "pt",
) -> int:
    """``python -m app check``: the table (or ``--json``) on stdout, 0 when every row passed.

    ``jobs`` worker processes (default: one per core; 1: all in this process) check the
    lessons in parallel; the output is the same for every ``jobs``. While it runs, a terminal
    sees a progress line on stderr (in ``lang``), erased before the table is printed.
    """
    jobs = max(1, jobs if jobs is not None else os.cpu_count() or 1)
    progress = _progress_line(lang) if sys.stderr.isatty() else None
    try:
        if jobs > 1:
            with check_pool(jobs) as pool:  # the workers start while the lessons are read
                rows = run_parallel(pool, load_lessons(directory), lesson, progress)
        else:
            rows = run(load_lessons(directory), lesson, progress=progress)
    finally:
        if progress is not None:
            print("\r\033[K", end="", file=sys.stderr, flush=True)
    if as_json:
        print(json.dumps([dataclasses.asdict(r) for r in rows], ensure_ascii=False, indent=1))
    else:
        print_table(rows)
    return 0 if rows and all(r.ok for r in rows) else 1


def _progress_line(lang: str) -> Callable[[int, int], None]:
    """A ``progress(done, total)`` that rewrites one line of stderr (rows done, seconds)."""
    from app.i18n import t

    start = time.monotonic()

    def progress(done: int, total: int) -> None:
        seconds = f"{time.monotonic() - start:.0f}"
        text = t("check_progress", lang, done=done, total=total, seconds=seconds)
        print(f"\r\033[K{text}", end="", file=sys.stderr, flush=True)

    return progress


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
