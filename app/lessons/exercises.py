"""Exercises drawn per student: the same identifier always gives the same numbers.

A student types an identifier once (e.g. the enrolment number). Each exercise's parameters
are drawn uniformly in their [min, max] from a generator seeded by SHA-256 of (identifier,
lesson id, exercise id) and rounded to their digits, so neighbours get different numbers, a
reload gives the same ones, and a teacher reproduces anyone's (``python -m app exercises
--student ID``).
"""

from __future__ import annotations

import dataclasses
import hashlib

import numpy as np

from .model import Exercise, Lesson
from .routes import close, evaluate


def normalise_student(student: str) -> str:
    s = " ".join(str(student).split()).casefold()
    if not s:
        raise ValueError("the student identifier is empty")
    if len(s) > 100:
        raise ValueError("the student identifier is longer than 100 characters")
    return s


def draw(lesson: Lesson, exercise: Exercise, student: str) -> dict[str, float]:
    """The exercise's parameters for ``student``."""
    key = f"{normalise_student(student)}|{lesson.id}|{exercise.id}".encode()
    seed = int.from_bytes(hashlib.sha256(key).digest()[:8], "little")
    rng = np.random.default_rng(seed)
    out = {}
    for name, spec in exercise.params.items():
        x = rng.uniform(spec["min"], spec["max"])
        out[name] = round(float(x), int(spec["digits"]))
    return out


@dataclasses.dataclass(frozen=True)
class Attempt:
    correct: bool
    expected: np.ndarray
    error: float


def answer(lesson: Lesson, exercise: Exercise, params: dict[str, float]) -> np.ndarray:
    """The reference answer at ``params``."""
    return evaluate(exercise.answer, lesson.robot, params)


def parse_answer(text: str) -> np.ndarray:
    """A number, a vector "[1, 2]" / "1 2" or a matrix "[[1, 2], [3, 4]]" / "1 2; 3 4" typed
    by a student (decimal comma accepted: "0,5").

    Raises:
        ValueError: what could not be read.
    """
    s = str(text).strip()
    if not s:
        raise ValueError("empty answer")
    if len(s) > 2000:
        raise ValueError("answer too long")
    s = s.replace("−", "-")
    if ";" in s or "[[" in s:
        rows = [r for r in s.replace("[[", "").replace("]]", "").replace("],", ";").split(";")]
        parsed = [_numbers(r) for r in rows if r.strip()]
        if len({len(r) for r in parsed}) != 1:
            raise ValueError("the matrix's rows have different lengths")
        return np.array(parsed, dtype=float)
    values = _numbers(s)
    return np.array(values[0] if len(values) == 1 and "[" not in s else values, dtype=float)


def _numbers(s: str) -> list[float]:
    s = s.replace("[", " ").replace("]", " ")
    # "0,5" is one number; "1, 2" two.
    parts = [p for p in s.replace(", ", " ").replace(" ,", " ").split() if p]
    out = []
    for p in parts:
        p = p.rstrip(",")
        try:
            out.append(float(p.replace(",", ".")))
        except ValueError:
            raise ValueError(f"not a number: {p!r}") from None
    if not out:
        raise ValueError("no number found")
    return out


def attempt(lesson: Lesson, exercise: Exercise, student: str, text: str) -> Attempt:
    """Check a student's typed answer against the reference at their parameters."""
    expected = answer(lesson, exercise, draw(lesson, exercise, student))
    given = parse_answer(text)
    ok, err = close(given, expected, exercise.tolerance)
    return Attempt(ok, expected, err)
