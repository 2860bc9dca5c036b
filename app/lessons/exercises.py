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

from app.i18n import t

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


class AnswerError(ValueError):
    """A typed answer that cannot be read; :meth:`say` gives the reason in a language (the
    texts ``answer_<key>`` of app/texts/<lang>/lessons.yaml)."""

    def __init__(self, key: str, **fields):
        self.key, self.fields = key, fields
        super().__init__(self.say("en"))

    def say(self, lang: str) -> str:
        return t(f"answer_{self.key}", lang, **self.fields)


def parse_answer(text: str) -> np.ndarray:
    """A number, a vector "[1, 2]" / "1 2" or a matrix "[[1, 2], [3, 4]]" / "1 2; 3 4" typed
    by a student. A decimal comma ("0,5") is read only where a comma cannot be a separator:
    outside brackets and without ";" (so "0,5" and "0,5 1,5" are numbers with decimal
    commas, while "[1,2]" is the vector [1, 2]).

    Raises:
        ValueError: what could not be read.
    """
    s = str(text).strip()
    if not s:
        raise AnswerError("empty")
    if len(s) > 2000:
        raise AnswerError("long")
    s = s.replace("−", "-")
    listed = "[" in s or ";" in s
    if not listed:
        return _array([_numbers(s, decimal_comma=True)], single=len(s.split()) == 1)
    rows = s.replace("[[", "").replace("]]", "").replace("],", ";").split(";")
    parsed = [_numbers(r, decimal_comma=False) for r in rows if r.strip()]
    if ";" not in s and "[[" not in s:
        return _array(parsed, single=False)
    if len({len(r) for r in parsed}) != 1:
        raise AnswerError("rows")
    return np.array(parsed, dtype=float)


def _array(rows: list[list[float]], single: bool) -> np.ndarray:
    values = [x for row in rows for x in row]
    return np.array(values[0] if single and len(values) == 1 else values, dtype=float)


def _numbers(s: str, decimal_comma: bool) -> list[float]:
    s = s.replace("[", " ").replace("]", " ")
    s = s if decimal_comma else s.replace(",", " ")
    out = []
    for p in s.split():
        try:
            out.append(float(p.replace(",", ".")))
        except ValueError:
            raise AnswerError("nan", text=p) from None
    if not out:
        raise AnswerError("none")
    return out


def attempt(
    lesson: Lesson,
    exercise: Exercise,
    student: str,
    text: str,
    expected: np.ndarray | None = None,
) -> Attempt:
    """Check a student's typed answer against the reference at their parameters (``expected``:
    that reference, when the caller computed it already: an answer that is a simulation takes
    seconds)."""
    if expected is None:
        expected = answer(lesson, exercise, draw(lesson, exercise, student))
    expected = np.asarray(expected, dtype=float)
    given = parse_answer(text)
    if given.size != expected.size:
        raise AnswerError("size", count=expected.size, given=given.size)
    ok, err = close(given.reshape(expected.shape), expected, exercise.tolerance)
    return Attempt(ok, expected, err)
