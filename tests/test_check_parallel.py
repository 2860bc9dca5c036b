"""`python -m app check --jobs N`: the lessons checked in worker processes give the same table
and JSON, byte for byte, as the serial run, and the same exit code (non-zero on a failed check).

The lessons are copies of a few of the project's fast ones (a symbolic one among them) in a
temporary folder, so each run takes seconds; the slow test compares the whole course.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.lessons import check as lesson_check
from app.lessons import load_lessons

ROOT = Path(__file__).resolve().parents[1]
FAST = ("02-", "05-", "09-", "12-")  # quick lessons; 05 derives its model with sympy


def copy_lessons(into: Path, prefixes=FAST) -> Path:
    for folder in sorted((ROOT / "lessons").iterdir()):
        if folder.is_dir() and folder.name.startswith(prefixes):
            shutil.copytree(folder, into / folder.name)
    return into


def check(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "app", "check", *args],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
    )


def break_one_check(folder: Path) -> str:
    """Lesson 02's box check with its second route's mass changed (2.0 → 2.1 kg); its id."""
    (file,) = folder.glob("02-*/lesson.yaml")
    good = "b: {quantity: numeric.solid_inertia, shape: box, mass: 2.0,"
    text = file.read_text(encoding="utf-8")
    assert text.count(good) == 1
    file.write_text(text.replace(good, good.replace("2.0", "2.1")), encoding="utf-8")
    return "caixa-formula-vs-integral"


def test_the_parallel_rows_are_the_serial_rows_in_lesson_order(tmp_path):
    cat = load_lessons(copy_lessons(tmp_path))
    serial = lesson_check.run(cat, jobs=1)
    parallel = lesson_check.run(cat, jobs=2)
    assert parallel == serial and len(serial) > 40
    assert [r.lesson for r in serial] == sorted(r.lesson for r in serial)
    one = lesson_check.run(cat, lesson=5, jobs=2)
    assert one == [r for r in serial if r.lesson == "05"]


@pytest.mark.slow
def test_the_table_and_json_are_byte_identical_for_every_jobs(tmp_path):
    folder = copy_lessons(tmp_path)
    for extra in ((), ("--json",), ("--lesson", "5")):
        runs = [check("--lessons-dir", str(folder), "--jobs", n, *extra) for n in ("1", "2")]
        assert runs[0].returncode == runs[1].returncode == 0, runs[1].stderr[-2000:]
        assert runs[0].stdout == runs[1].stdout
        if extra == ("--json",):
            assert all(row["ok"] for row in json.loads(runs[1].stdout))
        else:
            assert runs[1].stdout.endswith(" ✓, 0 ✗\n")


@pytest.mark.slow
def test_a_failed_check_fails_the_parallel_command_and_is_named(tmp_path):
    folder = copy_lessons(tmp_path)
    broken = break_one_check(folder)
    (tmp_path / "99-broken").mkdir()
    (tmp_path / "99-broken" / "lesson.yaml").write_text("id: [not a lesson\n", encoding="utf-8")
    runs = [check("--lessons-dir", str(folder), "--jobs", n) for n in ("1", "2")]
    assert runs[0].returncode == runs[1].returncode == 1
    assert runs[0].stdout == runs[1].stdout
    failed = [line for line in runs[1].stdout.splitlines() if line.startswith("✗")]
    assert len(failed) == 2 and "lesson file" in failed[0] and f" {broken} " in failed[1]


def test_jobs_must_be_a_whole_number_of_at_least_one():
    out = check("--jobs", "0")
    assert out.returncode == 2 and "--jobs" in out.stderr


def test_the_slowest_work_is_handed_out_first():
    """The simulations go first, each alone; a lesson's light units go together in one piece
    (its symbolic derivation with the check that reuses it); every unit is in one piece."""
    lessons = list(load_lessons())
    pieces = lesson_check.plan(lessons)
    costs = [p.cost for p in pieces]
    assert costs == sorted(costs, reverse=True)
    first = pieces[0].lesson.checks[pieces[0].units[0][1]]
    assert "duration" in first.a or "duration" in first.b
    units = [(p.position, u) for p in pieces for u in p.units]
    expected = [(i, u) for i, les in enumerate(lessons) for u in lesson_check.lesson_units(les)]
    assert sorted(units) == sorted(expected) and len(units) == len(set(units))
    (five,) = [p for p in pieces if p.lesson.id == 5 and ("text", 0) in p.units]
    assert len(five.units) == len(lesson_check.lesson_units(five.lesson))


def test_an_attempt_is_checked_against_the_reference_it_is_given():
    """The check computes an exercise's reference once and gives it to both attempts (the
    typed right and wrong answers), instead of each attempt computing it again."""
    from app.lessons.exercises import answer, attempt, draw

    lesson = load_lessons().lessons[5]
    ex = lesson.exercises[0]
    ref = answer(lesson, ex, draw(lesson, ex, lesson_check.SAMPLE_STUDENT))
    typed = lesson_check.format_answer(ref)
    assert attempt(lesson, ex, lesson_check.SAMPLE_STUDENT, typed).correct
    assert attempt(lesson, ex, lesson_check.SAMPLE_STUDENT, typed, expected=ref).correct
    other = np.asarray(ref) * 2 + 1  # a reference given: that one is the measure
    assert not attempt(lesson, ex, lesson_check.SAMPLE_STUDENT, typed, expected=other).correct
