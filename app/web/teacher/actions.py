"""What a teacher does to a class, shared by the pages and the JSON API: create it, open and
close its lessons, set solution policies and deadlines, push a step or a banner to the live
lab, reset a student's resume code. Each function checks its input against the course's
lessons and raises the refusal (a page's or JSON, ``page=``) that says why."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import anyio.to_thread
from fastapi import FastAPI

from app.lessons import Catalogue, Lesson
from app.store import POLICIES, ClassInfo, Policy, Store, StudentInfo
from app.web.auth import RefusalError

from .access import Caller, refuse, store_call

DEFAULT_POLICY = Policy("after_wrong", 3)
"""A new class's solution policy unless the teacher chooses another: after 3 wrong attempts."""


def known_lessons(lessons: Iterable[int], catalogue: Catalogue, *, page: bool) -> tuple[int, ...]:
    """``lessons`` in order, each once, each one of the course's (422 naming the others)."""
    out = tuple(dict.fromkeys(int(n) for n in lessons))
    unknown = [n for n in out if n not in catalogue.lessons]
    if unknown:
        raise refuse(
            page,
            422,
            "teacher_unknown_lessons",
            lessons=", ".join(map(str, unknown)),
            known=", ".join(map(str, sorted(catalogue.lessons))),
        )
    return out


def lessons_from_text(text: str, catalogue: Catalogue, *, page: bool) -> tuple[int, ...]:
    """``"5, 1, 7"`` (commas, spaces or semicolons) → (5, 1, 7), checked by :func:`known_lessons`."""
    parts = [p for p in text.replace(";", ",").replace(" ", ",").split(",") if p]
    if not all(p.isdigit() and len(p) <= 5 for p in parts):
        raise refuse(page, 422, "teacher_bad_lessons_text", text=text[:40])
    return known_lessons((int(p) for p in parts), catalogue, page=page)


def policy_of(kind: str, wrong: int | None, *, page: bool) -> Policy:
    """A :class:`Policy` from a form or a body (the store checks ``wrong``'s range)."""
    if kind not in POLICIES:
        raise refuse(page, 422, "teacher_bad_policy_kind", choices=", ".join(POLICIES))
    return Policy(kind, int(wrong or 0) if kind == "after_wrong" else 0)


def create_class(
    store: Store,
    caller: Caller,
    catalogue: Catalogue,
    *,
    name: str,
    lang: str,
    lessons: Iterable[int],
    policy: Policy = DEFAULT_POLICY,
    deadlines: Mapping[int, float | None] | None = None,
    page: bool = False,
) -> ClassInfo:
    """A new class owned by the caller, its lessons in order, their deadlines if given."""
    chosen = known_lessons(lessons, catalogue, page=page)
    for lesson in deadlines or {}:
        if lesson not in chosen:
            raise refuse(page, 422, "teacher_deadline_not_in_class", lesson=lesson)
    info = store_call(store.create_class, name, lang, chosen, caller.teacher.id, policy, page=page)
    for lesson, deadline in (deadlines or {}).items():
        store_call(store.set_lesson, info.code, lesson, deadline=deadline, page=page)
    return info


def lesson_in_class(info: ClassInfo, catalogue: Catalogue, lesson: int, *, page: bool) -> Lesson:
    """The lesson ``lesson`` of the class (404 if the course or the class has no such one)."""
    found = catalogue.lessons.get(lesson)
    if found is None or (info.lessons and lesson not in info.lessons):
        raise refuse(page, 404, "teacher_no_lesson", lesson=lesson)
    return found


def exercise_in_class(
    info: ClassInfo, catalogue: Catalogue, lesson: int, exercise: str, *, page: bool
) -> str:
    """The exercise id, checked to be one of the class's lesson's (404 otherwise)."""
    found = lesson_in_class(info, catalogue, lesson, page=page)
    if not any(e.id == exercise for e in found.exercises):
        raise refuse(page, 404, "teacher_no_exercise", lesson=lesson, exercise=exercise[:60])
    return exercise


def student_in_class(store: Store, info: ClassInfo, student_id: int, *, page: bool) -> StudentInfo:
    """The student ``student_id`` of the class (404 when they are in none or another)."""
    try:
        student = store_call(store.student, student_id, page=page)
    except RefusalError as e:
        if e.status != 404:
            raise
        raise refuse(page, 404, "teacher_no_student", id=student_id) from None
    if student.class_code != info.code:
        raise refuse(page, 404, "teacher_no_student", id=student_id)
    return student


def the_lab(app: FastAPI, *, page: bool):
    """The live lab of this process (503 when the app runs without one)."""
    lab = getattr(app.state, "lab", None)
    if lab is None:
        raise refuse(page, 503, "teacher_no_lab")
    return lab


def class_changed(app: FastAPI, info: ClassInfo) -> None:
    """Tell the live lab (if this process has one) that the class's lessons changed, so its
    students' tabs show it at once rather than at the lab's next look (a few seconds)."""
    lab = getattr(app.state, "lab", None)
    if lab is not None:
        lab.class_changed(info.code)


async def push_step(
    app: FastAPI,
    info: ClassInfo,
    catalogue: Catalogue,
    lesson: int,
    step: str | None,
    *,
    page: bool,
) -> int:
    """Send a lesson's step (None: the lesson's start) to every open tab of the class; the
    number of tabs reached."""
    found = lesson_in_class(info, catalogue, lesson, page=page)
    if step is not None and not any(s.id == step for s in found.steps):
        raise refuse(page, 404, "teacher_no_step", lesson=lesson, step=step[:60])
    lab = the_lab(app, page=page)
    return int(await anyio.to_thread.run_sync(lab.push_step, info.code, lesson, step))


async def show_banner(app: FastAPI, store: Store, info: ClassInfo, text: str, *, page: bool) -> int:
    """Keep the class's banner (``""`` takes it down) and show it in every open tab of the
    class; the tabs reached (503 after storing it when there is no live lab)."""
    saved = await anyio.to_thread.run_sync(
        lambda: store_call(store.set_banner, info.code, text, page=page)
    )
    lab = getattr(app.state, "lab", None)
    if lab is None:
        raise refuse(page, 503, "teacher_banner_kept_no_lab")
    return int(await anyio.to_thread.run_sync(lab.show_banner, info.code, saved.banner))
