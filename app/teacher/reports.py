"""What a class did, as the teacher's tables: the roster, the per-exercise table, the gradebook.

:func:`class_report` reads the class's students, attempts and steps from the store once and
arranges them by the class's lessons (in its order; a class that lists none has every lesson
of the catalogue). An exercise is *right* for a student when any of their attempts was right,
*attempted* when they made any attempt; the gradebook gives 1 or 0 per exercise, a lesson's sum
and the total. Wrong answers are grouped as typed, with spaces collapsed.

:func:`gradebook_csv` writes the spreadsheet a teacher opens in LibreOffice or Excel, or gives to
Moodle's grade import: UTF-8 with a byte-order mark (Excel reads UTF-8 only with it), one header
row, one row per student; in Portuguese ``;`` between fields and a decimal comma (what Excel and
LibreOffice in pt-BR read as numbers), in English ``,`` and a point. A cell a spreadsheet would
take for a formula (a name beginning with ``=``, ``+``, ``-``, ``@``) is written with a leading
``'``.
"""

from __future__ import annotations

import collections
import csv
import io
from dataclasses import dataclass, field

from app.i18n import t
from app.store import ClassInfo, LessonSettings, Policy, SeenStudent, Store

COMMON_WRONG = 3
"""The most common wrong answers shown per exercise."""


@dataclass(frozen=True)
class LessonColumn:
    id: int
    title: dict[str, str]
    steps: tuple[str, ...]
    exercises: tuple[str, ...]
    settings: LessonSettings


@dataclass(frozen=True)
class LessonCell:
    """One student in one lesson."""

    steps_done: int
    steps_total: int
    right: int
    attempted: int
    exercises_total: int


@dataclass(frozen=True)
class StudentRow:
    student: SeenStudent
    lessons: dict[int, LessonCell]
    right: frozenset[tuple[int, str]]
    """(lesson, exercise) the student got right."""
    attempted: frozenset[tuple[int, str]]

    @property
    def right_total(self) -> int:
        return len(self.right)

    @property
    def attempted_total(self) -> int:
        return len(self.attempted)


@dataclass(frozen=True)
class ExerciseRow:
    lesson: int
    exercise: str
    attempts: int
    students: int
    """Students who attempted it."""
    right_attempts: int
    students_right: int
    common_wrong: tuple[tuple[str, int], ...]
    """(answer as typed, how many times), the most common first."""
    policy: Policy

    @property
    def share_right(self) -> float | None:
        """Right attempts / attempts (None: no attempt yet)."""
        return self.right_attempts / self.attempts if self.attempts else None


@dataclass(frozen=True)
class ClassReport:
    info: ClassInfo
    lessons: tuple[LessonColumn, ...]
    students: tuple[StudentRow, ...]
    exercises: tuple[ExerciseRow, ...]
    exercise_total: int = field(default=0)


def class_lessons(info: ClassInfo, catalogue) -> list:
    """The class's lessons in its order (those the catalogue has); every lesson when it lists
    none."""
    if not info.lessons:
        return list(catalogue)
    return [catalogue.lessons[n] for n in info.lessons if n in catalogue.lessons]


def class_report(store: Store, code: str, catalogue) -> ClassReport:
    """The class ``code``'s roster, per-exercise table and grades, from the store now."""
    info = store.get_class(code)
    settings = store.lesson_settings(info.code)
    policies = store.policies(info.code)
    lessons = tuple(
        LessonColumn(
            lesson.id,
            dict(lesson.title),
            tuple(s.id for s in lesson.steps),
            tuple(e.id for e in lesson.exercises),
            settings.get(lesson.id, LessonSettings(lesson.id)),
        )
        for lesson in class_lessons(info, catalogue)
    )
    known = {(c.id, e) for c in lessons for e in c.exercises}
    steps = store.steps_done(info.code)
    by_student: dict[int, list] = collections.defaultdict(list)
    by_exercise: dict[tuple[int, str], list] = collections.defaultdict(list)
    for a in store.class_attempts(info.code, params=False):
        if (a.lesson, a.exercise) in known:
            by_student[a.student_id].append(a)
            by_exercise[(a.lesson, a.exercise)].append(a)
    rows = []
    for student in store.roster(info.code):
        mine = by_student.get(student.id, [])
        right = frozenset((a.lesson, a.exercise) for a in mine if a.verdict == "right")
        attempted = frozenset((a.lesson, a.exercise) for a in mine)
        done = steps.get(student.id, {})
        cells = {
            c.id: LessonCell(
                steps_done=len(done.get(c.id, set()) & set(c.steps)),
                steps_total=len(c.steps),
                right=sum((c.id, e) in right for e in c.exercises),
                attempted=sum((c.id, e) in attempted for e in c.exercises),
                exercises_total=len(c.exercises),
            )
            for c in lessons
        }
        rows.append(StudentRow(student, cells, right, attempted))
    exercises = []
    for c in lessons:
        for e in c.exercises:
            made = by_exercise.get((c.id, e), [])
            wrong = collections.Counter(
                " ".join(a.answer.split()) for a in made if a.verdict == "wrong"
            )
            exercises.append(
                ExerciseRow(
                    lesson=c.id,
                    exercise=e,
                    attempts=len(made),
                    students=len({a.student_id for a in made}),
                    right_attempts=sum(a.verdict == "right" for a in made),
                    students_right=len({a.student_id for a in made if a.verdict == "right"}),
                    common_wrong=tuple(wrong.most_common(COMMON_WRONG)),
                    policy=policies.get((c.id, e), info.policy),
                )
            )
    return ClassReport(info, lessons, tuple(rows), tuple(exercises), len(known))


def exercise_key(lesson: int, exercise: str) -> str:
    """An exercise's column key in the gradebook: ``"5/m11"``."""
    return f"{lesson}/{exercise}"


def gradebook(report: ClassReport) -> dict:
    """The gradebook as JSON-able data: per student 1 or 0 per exercise, per lesson the sum, the
    total and the share of the class's exercises right (%)."""
    columns = [
        {"lesson": c.id, "exercise": e, "key": exercise_key(c.id, e)}
        for c in report.lessons
        for e in c.exercises
    ]
    students = []
    for row in report.students:
        s = row.student
        students.append(
            {
                "id": s.id,
                "number": s.number,
                "name": s.name,
                "last_seen": s.last_seen,
                "exercises": {
                    exercise_key(c.id, e): int((c.id, e) in row.right)
                    for c in report.lessons
                    for e in c.exercises
                },
                "lessons": {str(c.id): row.lessons[c.id].right for c in report.lessons},
                "steps": {str(c.id): row.lessons[c.id].steps_done for c in report.lessons},
                "total": row.right_total,
                "percent": _percent(row.right_total, report.exercise_total),
            }
        )
    return {
        "class": {"code": report.info.code, "name": report.info.name, "lang": report.info.lang},
        "exercises": columns,
        "lessons": [
            {"lesson": c.id, "title": c.title, "exercises": len(c.exercises)}
            for c in report.lessons
        ],
        "max_total": report.exercise_total,
        "students": students,
    }


def _percent(right: int, total: int) -> float:
    return round(100.0 * right / total, 1) if total else 0.0


FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def _cell(text: str) -> str:
    """A text cell a spreadsheet will not run as a formula."""
    return "'" + text if text.startswith(FORMULA_START) else text


def gradebook_csv(report: ClassReport, lang: str) -> str:
    """The gradebook as CSV text (prefix it with nothing: the byte-order mark is included)."""
    book = gradebook(report)
    decimal = "," if lang == "pt" else "."
    out = io.StringIO()
    writer = csv.writer(out, delimiter=";" if lang == "pt" else ",", lineterminator="\r\n")
    header = [t("gradebook.number", lang), t("gradebook.name", lang)]
    for c in report.lessons:
        header += [t("gradebook.exercise", lang, lesson=c.id, exercise=e) for e in c.exercises]
        header.append(t("gradebook.lesson", lang, lesson=c.id, max=len(c.exercises)))
    header += [
        t("gradebook.total", lang, max=report.exercise_total),
        t("gradebook.percent", lang),
    ]
    writer.writerow(header)
    for s in book["students"]:
        cells = [_cell(s["number"]), _cell(s["name"])]
        for c in report.lessons:
            cells += [str(s["exercises"][exercise_key(c.id, e)]) for e in c.exercises]
            cells.append(str(s["lessons"][str(c.id)]))
        cells += [str(s["total"]), f"{s['percent']:.1f}".replace(".", decimal)]
        writer.writerow(cells)
    return "\ufeff" + out.getvalue()
