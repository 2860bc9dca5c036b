"""``/api/classes/{code}/join``, ``/api/resume``, ``/api/me…``: a student's lab and scripts.

A student joins a class with its code, a name and a student number and gets a resume code
(shown once: the store keeps only its hash) and a token (:mod:`app.web.auth`); later, on any
device, the resume code gives a new token. With the token the student reads and replaces their
saved lab state (a :class:`app.lab.state.TabState` as JSON, checked whole before it is stored)
and records exercise attempts: the server draws the exercise's parameters from the student's
identity in the class (``class code/number``) and computes the verdict itself; an attempt is
its own row, never overwritten. A token reaches its own student's records only: no route takes
a student id. An exercise's worked solution (``GET /api/me/solution?lesson=&exercise=``, at
the student's own parameters) comes only once the class's solution policy allows it: before,
403 saying when.

Refusals carry ``detail`` (en), ``detail_pt`` and ``code``: 401 (no token, a bad or expired
one, a wrong resume code), 403 (a solution not allowed yet), 404 (no such class, lesson or
exercise), 409 (the student number is taken: resume instead), 422 (a name, number or state the store or the lab refuses: its coded
text in both languages; a body that does not match its schema), 429 (too many joins or resumes
from one address, too many writes of one student), 503 (the app has no database, or it did not
answer).
"""

from __future__ import annotations

import asyncio
import json
import threading
import time
from typing import Annotated, Any

from fastapi import APIRouter, Depends, FastAPI, Path, Query, Request, Response
from fastapi.concurrency import run_in_threadpool
from pydantic import BaseModel, ConfigDict, Field

from app.dynamics import DynamicsError
from app.dynamics.errors import StateError
from app.lab.actions import verdict
from app.lab.state import ANSWER_CHARS, TabState
from app.lessons import Catalogue, Exercise, Lesson, load_lessons
from app.lessons.exercises import AnswerError, attempt, draw
from app.store import AttemptRow, Store, StudentInfo
from app.web.teacher.solutions import solution_texts

from ..auth import (
    ADDRESS_BURST,
    ADDRESS_RATE,
    WRITE_BURST,
    WRITE_RATE,
    RateLimits,
    RefusalError,
    StoreDep,
    StudentDep,
    Tokens,
    call,
    limit_address,
    limit_writes,
    refusal_doc,
    refusal_response,
)

router = APIRouter(tags=["students"])

RESUME_FLOOR = 0.1
"""s a refused resume takes at least, whether the code was malformed (refused without a
database look-up) or unknown (hashed and looked up): the answer's timing says nothing more."""

# ------------------------------------------------------------------------------- bodies
_EXAMPLE_STUDENT = {"class_code": "K7MQ2X", "name": "Ana Souza", "number": "2024-0117"}
_EXAMPLE_TOKEN = "v1.17.1767225600.zr8w1mXQ3b0aJpTq9uVh.Ts4JYdEJ0b3kR9Yb2xNw7pQn3vZ8cL1mF6hG5aS0dUe"


class JoinRequest(BaseModel):
    """Who joins: the store checks both (422 with its reason in en and pt)."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={"examples": [{"name": "Ana Souza", "number": "2024-0117"}]},
    )
    name: str = Field(
        description="the student's name: 1–80 characters, no control characters; stored as typed "
        "(surrounding spaces stripped)",
        examples=["Ana Souza"],
    )
    number: str = Field(
        description="the student number: 1–32 of A–Z a–z 0–9 . _ -, unique within the class",
        examples=["2024-0117"],
    )


class StudentOut(BaseModel):
    """A student as the API shows them (no database id)."""

    class_code: str = Field(description="the class's code, 6 characters", examples=["K7MQ2X"])
    name: str = Field(examples=["Ana Souza"])
    number: str = Field(examples=["2024-0117"])


class Joined(BaseModel):
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "student": _EXAMPLE_STUDENT,
                    "resume_code": "H4TZ-9QWE-R2KP",
                    "token": _EXAMPLE_TOKEN,
                    "token_expires_at": 1769817600.0,
                }
            ]
        }
    )
    student: StudentOut
    resume_code: str = Field(
        description="the personal resume code, shown this once (the server keeps only its hash): "
        "it gives a new token on any device (POST /api/resume)",
        examples=["H4TZ-9QWE-R2KP"],
    )
    token: str = Field(description="send as `Authorization: Bearer <token>`")
    token_expires_at: float = Field(description="when the token expires, s since the epoch")


class ResumeRequest(BaseModel):
    model_config = ConfigDict(
        extra="forbid", json_schema_extra={"examples": [{"resume_code": "H4TZ-9QWE-R2KP"}]}
    )
    resume_code: str = Field(
        description="the code given at join; case, spaces and dashes do not matter",
        examples=["H4TZ-9QWE-R2KP"],
    )


class Resumed(BaseModel):
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "student": _EXAMPLE_STUDENT,
                    "token": _EXAMPLE_TOKEN,
                    "token_expires_at": 1769817600.0,
                }
            ]
        }
    )
    student: StudentOut
    token: str = Field(description="send as `Authorization: Bearer <token>`")
    token_expires_at: float = Field(description="when the token expires, s since the epoch")


_STATE_DOC = (
    "a lab tab's whole state, `TabState.to_dict()` (format 1): robot, θ (rad or m), θ̇ (rad/s "
    "or m/s), link edits (kg, m, kg·m²), simulation settings (Δt in s, gains in SI), panels, "
    "language and lesson progress"
)


class StateIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    state: dict[str, Any] = Field(
        description=_STATE_DOC + "; checked whole (422 saying why, nothing stored)",
        examples=[TabState.new("planar_2r").to_dict()],
    )


class SavedState(BaseModel):
    state: dict[str, Any] | None = Field(
        description=_STATE_DOC + "; null: nothing saved yet", examples=[None]
    )
    saved_at: float | None = Field(
        default=None, description="when it was saved, s since the epoch (null: not known)"
    )


class AttemptIn(BaseModel):
    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={"examples": [{"lesson": 1, "exercise": "m11", "answer": "0.5"}]},
    )
    lesson: int = Field(ge=0, le=1_000_000, description="the lesson's number", examples=[1])
    exercise: str = Field(max_length=200, description="the exercise's id in the lesson")
    answer: str = Field(
        max_length=ANSWER_CHARS,
        description='the answer as typed: a number "0.5" (or "0,5"), a vector "[1, 2]" or a '
        'matrix "[[1, 2], [3, 4]]", in the exercise\'s SI unit',
    )


class Reason(BaseModel):
    en: str
    pt: str


class AttemptOut(BaseModel):
    id: int = Field(description="the attempt's row")
    lesson: int
    exercise: str
    answer: str = Field(description="as typed")
    verdict: str = Field(description="right, wrong, unreadable (see reason) or not_finite")
    params: dict[str, float] = Field(
        description="the exercise's parameters drawn for this student (SI units, as the lesson "
        "states them)",
        examples=[{"m1": 1.3, "l1": 0.42}],
    )
    at: float = Field(description="when it was checked, s since the epoch")


class AttemptResult(AttemptOut):
    reason: Reason | None = Field(
        default=None, description="why an unreadable answer could not be read"
    )


# ------------------------------------------------------------------------------- helpers
def public(student: StudentInfo) -> dict:
    return {"class_code": student.class_code, "name": student.name, "number": student.number}


def _tokens(request: Request) -> Tokens:
    return request.app.state.tokens


_NO_STORE_DOC = {503: refusal_doc("the app has no database, or it did not answer")}
_TOKEN_DOCS = {
    401: refusal_doc("no token, or a bad or expired one"),
    429: refusal_doc("too many writes of this student"),
    **_NO_STORE_DOC,
}
Limited = Depends(limit_address)
ClassCode = Annotated[
    str,
    Path(
        description="the class's code (6 characters; case, spaces and dashes do not matter)",
        max_length=64,
        examples=["K7MQ2X"],
    ),
]
_PRIVATE = {"Cache-Control": "no-store"}


# ------------------------------------------------------------------------------- join, resume
@router.post(
    "/classes/{code}/join",
    status_code=201,
    response_model=Joined,
    summary="Join a class",
    dependencies=[Limited],
    responses={
        404: refusal_doc("no class has this code"),
        409: refusal_doc("this student number is taken in the class: resume with its code"),
        422: refusal_doc("a name or number the store refuses (its reason in en and pt)"),
        429: refusal_doc("too many joins or resumes from this address"),
        **_NO_STORE_DOC,
    },
)
def join(code: ClassCode, body: JoinRequest, store: StoreDep, request: Request, response: Response):
    """A new student in class `code`: their public fields, their **resume code** (shown this
    once; keep it to come back on any device) and a token. A number already in the class is
    refused (409) without a word about whoever has it."""
    student, resume_code = call(store.join, code, body.name, body.number)
    token, expires = _tokens(request).issue(student)
    response.headers.update(_PRIVATE)
    return {
        "student": public(student),
        "resume_code": resume_code,
        "token": token,
        "token_expires_at": expires,
    }


@router.post(
    "/resume",
    response_model=Resumed,
    summary="Come back with a resume code",
    dependencies=[Limited],
    responses={
        401: refusal_doc("not a valid resume code (the same answer, malformed or unknown)"),
        429: refusal_doc("too many joins or resumes from this address"),
        **_NO_STORE_DOC,
    },
)
async def resume(body: ResumeRequest, store: StoreDep, request: Request, response: Response):
    """A new token for the student of this resume code (a refused code takes at least
    0.1 s, malformed or not)."""
    start = time.monotonic()
    try:
        student = await run_in_threadpool(call, store.resume, body.resume_code)
    except RefusalError as e:
        if e.status == 401:
            await asyncio.sleep(max(0.0, start + RESUME_FLOOR - time.monotonic()))
        raise
    token, expires = _tokens(request).issue(student)
    response.headers.update(_PRIVATE)
    return {"student": public(student), "token": token, "token_expires_at": expires}


# ------------------------------------------------------------------------------- me
@router.get("/me", response_model=StudentOut, summary="Who this token is", responses=_TOKEN_DOCS)
def me(student: StudentDep):
    """The token's student: class code, name, number."""
    return public(student)


@router.get(
    "/me/state", response_model=SavedState, summary="The saved lab state", responses=_TOKEN_DOCS
)
def get_state(student: StudentDep, store: StoreDep):
    """The student's last saved lab state, or `null` when nothing was saved yet."""
    text = call(store.load_state, student.id)
    try:
        state = json.loads(text) if text is not None else None
    except ValueError:
        state = None
    saved_at = _saved_at(store, student.id)
    return {"state": state if isinstance(state, dict) else None, "saved_at": saved_at}


def _saved_at(store: Store, student_id: int) -> float | None:
    when = getattr(store, "state_saved_at", None)  # not in every store version
    return None if when is None else call(when, student_id)


@router.put(
    "/me/state",
    status_code=204,
    response_class=Response,
    summary="Save the lab state",
    responses={422: refusal_doc("a state the lab refuses (why, in en and pt)"), **_TOKEN_DOCS},
)
def put_state(body: StateIn, student: StudentDep, store: StoreDep, request: Request):
    """Replace the student's saved state with `state`, checked whole as the lab reads it
    (`TabState.from_dict`): a broken one is refused (422, the lab's coded reason in en and pt)
    and nothing is stored. What is stored is the state as the lab writes it back."""
    try:
        state = TabState.from_dict(body.state)
    except DynamicsError:
        raise
    except Exception as e:  # any other failure of a hostile document is still its fault
        raise StateError("lab_state_broken", reason=type(e).__name__) from None
    limit_writes(request, student)
    call(store.save_state, student.id, state.to_json())
    return Response(status_code=204)


# ------------------------------------------------------------------------------- attempts
def lessons(app: FastAPI) -> Catalogue:
    """The course's lessons: ``app.state.lessons`` when the app was given a catalogue (the
    lab's), else the project's ``lessons/``, loaded once."""
    state = app.state
    if getattr(state, "lessons", None) is None:
        with _LOADING:
            if getattr(state, "lessons", None) is None:
                state.lessons = load_lessons()
    return state.lessons


_LOADING = threading.Lock()


def class_exercise(
    request: Request, store: Store, student: StudentInfo, lesson_id: int, exercise_id: str
) -> tuple[Lesson, Exercise]:
    """The lesson and exercise a student's request names, refused (404) when the course has no
    such lesson, the student's class does not take it, or the lesson has no such exercise."""
    lesson = lessons(request.app).lessons.get(lesson_id)
    if lesson is None:
        raise RefusalError(404, "students_no_lesson", lesson=lesson_id)
    allowed = call(store.get_class, student.class_code).lessons
    if allowed and lesson.id not in allowed:
        raise RefusalError(
            404,
            "students_lesson_not_in_class",
            lesson=lesson.id,
            lessons=", ".join(map(str, allowed)),
        )
    exercise = next((e for e in lesson.exercises if e.id == exercise_id), None)
    if exercise is None:
        raise RefusalError(404, "students_no_exercise", lesson=lesson.id, exercise=exercise_id)
    return lesson, exercise


@router.post(
    "/me/attempts",
    status_code=201,
    response_model=AttemptResult,
    summary="Record an exercise attempt",
    responses={404: refusal_doc("no such lesson (in this class) or exercise"), **_TOKEN_DOCS},
)
def post_attempt(body: AttemptIn, student: StudentDep, store: StoreDep, request: Request):
    """Check `answer` at the parameters the server draws from the student's identity in the
    class and keep the attempt (a new row: never overwritten). The verdict is the server's
    (`app.lab.actions.verdict`): right, wrong, unreadable (with the reason) or not_finite."""
    lesson, exercise = class_exercise(request, store, student, body.lesson, body.exercise)
    identity = student.identity
    params = draw(lesson, exercise, identity)
    kind, _ = verdict(lesson, exercise.id, identity, body.answer)
    limit_writes(request, student)
    at = time.time()
    row = call(
        store.record_attempt, student.id, lesson.id, exercise.id, params, body.answer, kind, at
    )
    reason = _reason(lesson, exercise, identity, body.answer) if kind == "unreadable" else None
    return {
        "id": row,
        "lesson": lesson.id,
        "exercise": exercise.id,
        "answer": body.answer,
        "verdict": kind,
        "params": params,
        "at": at,
        "reason": reason,
    }


def _reason(lesson, exercise, identity: str, text: str) -> dict | None:
    """Why ``text`` cannot be read, in en and pt."""
    try:
        attempt(lesson, exercise, identity, text)
    except AnswerError as e:
        return {"en": e.say("en"), "pt": e.say("pt")}
    return None


@router.get(
    "/me/attempts",
    response_model=list[AttemptOut],
    summary="The student's attempts",
    responses=_TOKEN_DOCS,
)
def get_attempts(student: StudentDep, store: StoreDep):
    """Every attempt of the student, oldest first."""
    return [attempt_json(a) for a in call(store.attempts, student.id)]


def attempt_json(a: AttemptRow) -> dict:
    """An attempt as the API shows it (the students' own list, the teacher's view of it)."""
    return {
        "id": a.id,
        "lesson": a.lesson,
        "exercise": a.exercise,
        "answer": a.answer,
        "verdict": a.verdict,
        "params": a.params,
        "at": a.at,
    }


class SolutionOut(BaseModel):
    lesson: int
    exercise: str
    text: Reason = Field(description="the worked solution at the student's own parameters")
    answer: str = Field(description="the reference answer, as text")
    unit: str
    params: dict[str, float] = Field(description="the student's parameters (SI units)")


_LOCKED = {
    "never": "teacher_solution_locked_never",
    "deadline": "teacher_solution_locked_deadline",
    "after_wrong": "teacher_solution_locked_after_wrong",
}


@router.get(
    "/me/solution",
    response_model=SolutionOut,
    summary="An exercise's solution, when the class allows it",
    responses={
        403: refusal_doc("the class's solution policy does not allow it yet (it says when)"),
        404: refusal_doc("no such lesson (in this class) or exercise"),
        **_TOKEN_DOCS,
    },
)
def get_solution(
    lesson: Annotated[int, Query(ge=0, le=1_000_000, description="the lesson's number")],
    exercise: Annotated[str, Query(max_length=200, description="the exercise's id")],
    student: StudentDep,
    store: StoreDep,
    request: Request,
    response: Response,
):
    """The worked solution at the student's own parameters, once the solution policy of
    their class allows it (never / after the lesson's deadline / after N wrong attempts /
    always), decided by the server from the attempts it holds; 403 saying when, before."""
    found, ex = class_exercise(request, store, student, lesson, exercise)
    allowed, policy, wrong = call(store.solution_allowed, student.id, found.id, ex.id)
    if not allowed:
        key = _LOCKED.get(policy.kind, "teacher_solution_locked_never")
        raise RefusalError(403, key, code=f"solution_{policy.kind}", wrong=policy.wrong, done=wrong)
    response.headers.update(_PRIVATE)
    return {"lesson": found.id, "exercise": ex.id, **solution_texts(found, ex, student.identity)}


# ------------------------------------------------------------------------------- the app
def install(app: FastAPI, store: Store | None, secret: bytes | None) -> None:
    """Serve these routes under ``/api`` on ``app`` with ``store`` (None: every route answers
    503) and tokens signed with ``secret`` (None: a random one for this app's life)."""
    app.state.store = store
    app.state.tokens = Tokens(secret)
    app.state.address_limits = RateLimits(ADDRESS_RATE, ADDRESS_BURST)
    app.state.write_limits = RateLimits(WRITE_RATE, WRITE_BURST)
    if getattr(app.state, "lessons", None) is None:
        app.state.lessons = None
    app.add_exception_handler(RefusalError, refusal_response)
    app.include_router(router, prefix="/api")
