"""``/api/teacher/…``: the teacher's room as JSON, for scripts (tag "teacher" in ``/docs``).

The same data as the pages (:mod:`.pages`): the teacher's classes, one class (its lessons'
settings, solution policies, teachers), the report (roster and per-exercise table), one
student's attempts, the gradebook (JSON and CSV); and the same controls: open or close a
lesson and its deadline, an exercise's solution policy, push a step or a banner to the class's
live tabs, reset a student's resume code, add a co-teacher, API tokens.

Auth: the session cookie of the sign-in page (then every PUT, POST and DELETE needs the header
``X-CSRF-Token``, the token the pages put in their forms) or ``Authorization: Bearer dlt_…``
(an API token made on ``/teacher/tokens``; no CSRF). Without either: 401; a student's token:
403; a class the caller does not teach: 404, the same answer as a class that does not exist.
Refusals are ``{detail, detail_pt, code}``.
"""

from __future__ import annotations

from typing import Annotated, Literal

import anyio.to_thread
from fastapi import APIRouter, Depends, Path, Request, Response
from fastapi.encoders import jsonable_encoder
from pydantic import BaseModel, ConfigDict, Field

from app.store import POLICIES, ClassInfo, Store
from app.teacher.reports import ClassReport, class_report, gradebook, gradebook_csv
from app.web.auth import refusal_doc
from app.web.routers.students import attempt_json, lessons

from . import actions
from .access import Caller, identify, own_class, refuse, store_call, store_of

router = APIRouter(prefix="/api/teacher", tags=["teacher"])

_DOCS = {
    401: refusal_doc("no session cookie and no API token, or a bad one"),
    403: refusal_doc("a student's token, or the session's X-CSRF-Token missing or wrong"),
    404: refusal_doc("no such class among the caller's (or no such lesson, exercise, student)"),
    503: refusal_doc("the app has no database, or it did not answer"),
}
_PRIVATE = {"Cache-Control": "no-store"}


def api_caller(request: Request) -> Caller:
    """Dependency: the teacher behind the request (see the module's doc)."""
    return identify(request)


CallerDep = Annotated[Caller, Depends(api_caller)]
ClassCode = Annotated[str, Path(max_length=64, description="the class's code", examples=["K7MQ2X"])]


def _store(request: Request) -> Store:
    return store_of(request)


StoreDep = Annotated[Store, Depends(_store)]


# ------------------------------------------------------------------------------- bodies
class PolicyIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    kind: Literal[POLICIES] = Field(  # type: ignore[valid-type]
        description="never; deadline (after the lesson's deadline); after_wrong; always"
    )
    wrong: int = Field(default=0, ge=0, le=1000, description="after_wrong: wrong attempts first")


class ClassIn(BaseModel):
    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [{"name": "Dinâmica 2026/1", "lang": "pt", "lessons": [5, 1, 7]}]
        },
    )
    name: str = Field(max_length=200)
    lang: Literal["pt", "en"] = "pt"
    lessons: list[int] = Field(default=[], max_length=200, description="in the class's order")
    policy: PolicyIn | None = Field(default=None, description="default: after 3 wrong attempts")
    deadlines: dict[int, float | None] = Field(
        default={}, description="lesson → deadline (s since the epoch)"
    )


class LessonIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    open: bool | None = Field(default=None, description="open to the students or closed")
    deadline: float | None = Field(
        default=None, description="s since the epoch; null: no deadline; absent: unchanged"
    )


class PolicyBody(BaseModel):
    model_config = ConfigDict(extra="forbid")
    policy: PolicyIn | None = Field(description="the exercise's own policy; null: the class's")


class PushIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    lesson: int = Field(ge=0, le=1_000_000)
    step: str | None = Field(default=None, max_length=200, description="null: the lesson's start")


class BannerIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    text: str = Field(max_length=1000, description='the message; "" takes it down')


class EmailIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    email: str = Field(max_length=400)


class TokenIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str = Field(max_length=200, description="what the token is for")


# ------------------------------------------------------------------------------- views
def class_json(info: ClassInfo) -> dict:
    return {
        "code": info.code,
        "name": info.name,
        "lang": info.lang,
        "lessons": list(info.lessons),
        "created_at": info.created_at,
        "policy": {"kind": info.policy.kind, "wrong": info.policy.wrong},
        "banner": info.banner,
    }


def class_detail(store: Store, info: ClassInfo) -> dict:
    """A class with its lessons' settings, its exercises' own policies and its teachers."""
    settings = store_call(store.lesson_settings, info.code)
    own = store_call(store.policies, info.code)
    teachers = store_call(store.teachers_of, info.code)
    return {
        **class_json(info),
        "lesson_settings": [
            {"lesson": s.lesson, "open": s.open, "deadline": s.deadline} for s in settings.values()
        ],
        "policies": [
            {"lesson": lesson, "exercise": exercise, "kind": p.kind, "wrong": p.wrong}
            for (lesson, exercise), p in sorted(own.items())
        ],
        "teachers": [{"email": t.email, "name": t.name, "role": role} for t, role in teachers],
    }


def report_json(report: ClassReport) -> dict:
    """The report's roster and per-exercise table as JSON (lesson keys as text)."""
    return {
        "class": class_json(report.info),
        "lessons": jsonable_encoder(report.lessons),
        "students": [
            {
                **jsonable_encoder(row.student),
                "lessons": {str(n): jsonable_encoder(cell) for n, cell in row.lessons.items()},
                "right_total": row.right_total,
                "attempted_total": row.attempted_total,
            }
            for row in report.students
        ],
        "exercises": [
            {
                "lesson": ex.lesson,
                "exercise": ex.exercise,
                "attempts": ex.attempts,
                "students": ex.students,
                "right_attempts": ex.right_attempts,
                "students_right": ex.students_right,
                "share_right": ex.share_right,
                "common_wrong": [{"answer": a, "count": n} for a, n in ex.common_wrong],
                "policy": {"kind": ex.policy.kind, "wrong": ex.policy.wrong},
            }
            for ex in report.exercises
        ],
    }


# ------------------------------------------------------------------------------- classes
@router.get("/classes", summary="The caller's classes", responses=_DOCS)
def list_classes(caller: CallerDep, store: StoreDep):
    """Every class the caller teaches (owner or co-teacher), newest first."""
    return [class_json(c) for c in store_call(store.classes_of, caller.teacher.id)]


@router.post("/classes", status_code=201, summary="Create a class", responses=_DOCS)
def create_class(body: ClassIn, caller: CallerDep, store: StoreDep, request: Request):
    """A new class owned by the caller; its code is in the answer."""
    policy = (
        actions.policy_of(body.policy.kind, body.policy.wrong, page=False)
        if body.policy
        else actions.DEFAULT_POLICY
    )
    info = actions.create_class(
        store,
        caller,
        lessons(request.app),
        name=body.name,
        lang=body.lang,
        lessons=body.lessons,
        policy=policy,
        deadlines=body.deadlines,
    )
    return class_detail(store, info)


@router.get("/classes/{code}", summary="One class", responses=_DOCS)
def get_class(code: ClassCode, caller: CallerDep, store: StoreDep):
    """The class, its lessons' settings (open, deadline), policies and teachers."""
    return class_detail(store, own_class(store, caller, code))


@router.get("/classes/{code}/report", summary="Roster and exercises", responses=_DOCS)
def get_report(code: ClassCode, caller: CallerDep, store: StoreDep, request: Request):
    """The roster (each student, last seen, per lesson steps done and exercises right /
    attempted) and the per-exercise table (attempts, share right, most common wrong answers)."""
    info = own_class(store, caller, code)
    return report_json(store_call(class_report, store, info.code, lessons(request.app)))


@router.get("/classes/{code}/students/{student_id}", summary="One student", responses=_DOCS)
def get_student(
    code: ClassCode, student_id: Annotated[int, Path(ge=0)], caller: CallerDep, store: StoreDep
):
    """The student and their attempts in time order."""
    info = own_class(store, caller, code)
    student = actions.student_in_class(store, info, student_id, page=False)
    return {
        "id": student.id,
        "name": student.name,
        "number": student.number,
        "attempts": [attempt_json(a) for a in store_call(store.attempts, student.id)],
    }


@router.post(
    "/classes/{code}/students/{student_id}/reset-resume",
    summary="A new resume code for a student",
    responses=_DOCS,
)
def reset_resume(
    code: ClassCode,
    student_id: Annotated[int, Path(ge=0)],
    caller: CallerDep,
    store: StoreDep,
    response: Response,
):
    """The student's old resume code stops working; the new one is in this answer only."""
    info = own_class(store, caller, code)
    student = actions.student_in_class(store, info, student_id, page=False)
    response.headers.update(_PRIVATE)
    return {"resume_code": store_call(store.reset_resume, student.id)}


@router.put("/classes/{code}/lessons/{lesson}", summary="Open, close, deadline", responses=_DOCS)
def put_lesson(
    code: ClassCode,
    lesson: Annotated[int, Path(ge=0, le=1_000_000)],
    body: LessonIn,
    caller: CallerDep,
    store: StoreDep,
    request: Request,
):
    """Open or close a lesson of the class, or set its deadline (fields left out: unchanged)."""
    info = own_class(store, caller, code)
    actions.lesson_in_class(info, lessons(request.app), lesson, page=False)
    changes = {k: getattr(body, k) for k in body.model_fields_set}
    s = store_call(store.set_lesson, info.code, lesson, **changes)
    actions.class_changed(request.app, info)
    return {"lesson": s.lesson, "open": s.open, "deadline": s.deadline}


@router.put(
    "/classes/{code}/policies/{lesson}/{exercise}",
    summary="An exercise's solution policy",
    responses=_DOCS,
)
def put_policy(
    code: ClassCode,
    lesson: Annotated[int, Path(ge=0, le=1_000_000)],
    exercise: Annotated[str, Path(max_length=200)],
    body: PolicyBody,
    caller: CallerDep,
    store: StoreDep,
    request: Request,
):
    """The exercise's own policy (null: the class's again); the policy now in force."""
    info = own_class(store, caller, code)
    actions.exercise_in_class(info, lessons(request.app), lesson, exercise, page=False)
    policy = (
        actions.policy_of(body.policy.kind, body.policy.wrong, page=False) if body.policy else None
    )
    store_call(store.set_policy, info.code, lesson, exercise, policy)
    now = store_call(store.policy, info.code, lesson, exercise)
    return {"lesson": lesson, "exercise": exercise, "kind": now.kind, "wrong": now.wrong}


@router.post("/classes/{code}/push", summary="Push a step to the class", responses=_DOCS)
async def push(code: ClassCode, body: PushIn, caller: CallerDep, request: Request):
    """Every open lab tab of the class goes to the lesson's step (503: no live lab here)."""
    store = store_of(request)
    info = await _own_class(store, caller, code)
    reached = await actions.push_step(
        request.app, info, lessons(request.app), body.lesson, body.step, page=False
    )
    return {"tabs": reached}


@router.post("/classes/{code}/banner", summary="A message to the class", responses=_DOCS)
async def banner(code: ClassCode, body: BannerIn, caller: CallerDep, request: Request):
    """Keep the class's banner and show it in its open tabs (503 after keeping it when there
    is no live lab in this process)."""
    store = store_of(request)
    info = await _own_class(store, caller, code)
    return {"tabs": await actions.show_banner(request.app, store, info, body.text, page=False)}


async def _own_class(store: Store, caller: Caller, code: str) -> ClassInfo:
    return await anyio.to_thread.run_sync(lambda: own_class(store, caller, code))


@router.post("/classes/{code}/teachers", status_code=201, summary="Add a co-teacher")
def add_co_teacher(code: ClassCode, body: EmailIn, caller: CallerDep, store: StoreDep):
    """Let another teacher's account (by e-mail) teach the class too."""
    info = own_class(store, caller, code)
    teacher = store_call(store.add_co_teacher, info.code, body.email)
    return {"email": teacher.email, "name": teacher.name, "role": "co"}


@router.get("/classes/{code}/gradebook.json", summary="The gradebook", responses=_DOCS)
def gradebook_json(code: ClassCode, caller: CallerDep, store: StoreDep, request: Request):
    """One entry per student: per exercise and per lesson, totals."""
    info = own_class(store, caller, code)
    return gradebook(store_call(class_report, store, info.code, lessons(request.app)))


@router.get(
    "/classes/{code}/gradebook.csv",
    summary="The gradebook as CSV",
    responses={**_DOCS, 200: {"content": {"text/csv": {}}}},
)
def gradebook_file(
    code: ClassCode,
    caller: CallerDep,
    store: StoreDep,
    request: Request,
    lang: Literal["pt", "en"] | None = None,
):
    """UTF-8 with a header row, one row per student (pt: `;` and decimal comma, for
    LibreOffice and Excel in Portuguese; en: `,` and a dot); default: the class's language."""
    info = own_class(store, caller, code)
    report = store_call(class_report, store, info.code, lessons(request.app))
    lang = lang or info.lang
    text = gradebook_csv(report, lang)
    name = f"gradebook-{info.code}.csv"
    return Response(
        text.encode("utf-8"),
        media_type="text/csv; charset=utf-8",
        headers={"Content-Disposition": f'attachment; filename="{name}"', **_PRIVATE},
    )


# ------------------------------------------------------------------------------- tokens
def token_json(token) -> dict:
    return {
        "id": token.id,
        "name": token.name,
        "created_at": token.created_at,
        "revoked_at": token.revoked_at,
    }


@router.get("/tokens", summary="The caller's API tokens", responses=_DOCS)
def list_tokens(caller: CallerDep, store: StoreDep):
    return [token_json(tok) for tok in store_call(store.tokens, caller.teacher.id)]


@router.post("/tokens", status_code=201, summary="A new API token", responses=_DOCS)
def create_token(body: TokenIn, caller: CallerDep, store: StoreDep, response: Response):
    """The token itself is in this answer only (the server keeps its hash)."""
    info, secret = store_call(store.create_token, caller.teacher.id, body.name)
    response.headers.update(_PRIVATE)
    return {**token_json(info), "token": secret}


@router.delete("/tokens/{token_id}", status_code=204, summary="Revoke an API token")
def revoke_token(token_id: Annotated[int, Path(ge=0)], caller: CallerDep, store: StoreDep):
    if not store_call(store.revoke_token, caller.teacher.id, token_id):
        raise refuse(False, 404, "teacher_no_token", id=token_id)
    return Response(status_code=204)
