"""An exercise's worked solution at one student's own parameters, as plain text in pt and en.

The lab shows the same text (``app/lab/views/lesson.py``) rendered as markdown; the students'
API (``GET /api/me/solution?lesson=&exercise=``) hands it out only once the class's
solution policy allows it (:meth:`app.store.Store.solution_allowed`).
"""

from __future__ import annotations

from app.i18n import LANGUAGES
from app.lessons import Exercise, Lesson
from app.lessons.exercises import answer, draw
from app.lessons.routes import describe


def fill(text: str, params: dict[str, float]) -> str:
    """``text`` with each ``{name}`` of ``params`` written as its value (``%g``)."""
    for name, value in params.items():
        text = text.replace("{" + name + "}", f"{value:g}")
    return text


def solution_texts(lesson: Lesson, exercise: Exercise, identity: str) -> dict:
    """``{"text": {pt, en}, "answer": the reference value as text, "unit", "params"}`` of
    ``exercise`` for the student whose identity (``class/number``) draws its parameters."""
    params = draw(lesson, exercise, identity)
    value = describe(answer(lesson, exercise, params))
    text = {
        lang: fill(exercise.solution.get(lang, ""), params).replace("{answer}", value)
        for lang in LANGUAGES
    }
    return {"text": text, "answer": value, "unit": exercise.unit, "params": params}
