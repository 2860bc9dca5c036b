"""``/teacher/…``: the teacher's room as server-rendered pages (Jinja2, autoescaped).

Sign in, the teacher's classes, a new class, one class (its code big, the join sheet, the
roster, the per-exercise table, lesson control, push to the class, the banner, co-teachers,
the gradebook's links), the live roster (reloads itself every 2 s), one student (attempts in
time order, their lab read-only, a new resume code) and the API tokens.

No script at all (the pages work under ``script-src 'none'``): forms post to the server, which
answers with a redirect (303) or a page. Styles come from one same-origin file
(``/teacher/teacher.css``). Every text is a ``teacher_*`` key of ``app/texts/<lang>/teacher.yaml``;
the language is ``?lang=`` (then remembered in a cookie), else the cookie, else the app's
default. Every value a student typed (names, answers) is escaped by the templates'
autoescape. A refusal is a page (:class:`.access.PageError`) in the reader's language with the
other language below; without a session, the sign-in page (401).
"""

from __future__ import annotations

import asyncio
import time
from datetime import datetime
from pathlib import Path
from typing import Annotated

import anyio.to_thread
from fastapi import APIRouter, FastAPI, Form, Request
from fastapi.responses import HTMLResponse, RedirectResponse, Response
from jinja2 import Environment, FileSystemLoader, select_autoescape

from app.i18n import LANGUAGE_NAMES, LANGUAGES, t
from app.store import POLICIES, ClassInfo, Store
from app.teacher.reports import class_report
from app.web.routers.students import lessons

from . import actions
from .access import Caller, PageError, check_csrf, identify, own_class, store_call, store_of
from .session import CSRF_FIELD, FAIL_DELAY, LANG_COOKIE, SESSION_SECONDS

HERE = Path(__file__).resolve().parent
CSS_FILE = HERE / "templates" / "teacher.css"
ROSTER_REFRESH_S = 2
"""The live roster reloads itself this often (a student's progress shows within it)."""

router = APIRouter(prefix="/teacher", include_in_schema=False)
templates = Environment(
    loader=FileSystemLoader(HERE / "templates"),
    autoescape=select_autoescape(default=True, default_for_string=True),
    trim_blocks=True,
    lstrip_blocks=True,
)
Text = Annotated[str, Form(max_length=4000)]


# ------------------------------------------------------------------------------- helpers
def page_lang(request: Request) -> str:
    """``?lang=``, else the remembered choice, else the app's default language."""
    asked = request.query_params.get("lang")
    if asked in LANGUAGES:
        return asked
    kept = request.cookies.get(LANG_COOKIE)
    if kept in LANGUAGES:
        return kept
    return request.app.state.settings.default_lang


def when(ts: float | None) -> str:
    """A moment as the server's local date and time, ``—`` for none."""
    if ts is None:
        return "—"
    return datetime.fromtimestamp(ts).strftime("%Y-%m-%d %H:%M:%S")


def share(value: float | None) -> str:
    return "—" if value is None else f"{round(100 * value)} %"


def render(
    request: Request,
    template: str,
    *,
    status: int = 200,
    caller: Caller | None = None,
    headers: dict[str, str] | None = None,
    **context: object,
) -> HTMLResponse:
    """The page ``template`` in the reader's language, with the session's CSRF token."""
    lang = page_lang(request)
    auth = request.app.state.teacher_auth
    csrf = auth.csrf_token(caller.session) if caller and caller.session else None
    html = templates.get_template(template).render(
        lang=lang,
        say=lambda key, **fields: t(key, lang, **fields),
        root=request.scope.get("root_path", ""),
        caller=caller,
        csrf=csrf,
        csrf_field=CSRF_FIELD,
        languages=LANGUAGE_NAMES,
        when=when,
        share=share,
        **context,
    )
    response = HTMLResponse(html, status_code=status, headers={"Cache-Control": "no-store"})
    response.headers.update(headers or {})
    if request.query_params.get("lang") in LANGUAGES:
        response.set_cookie(
            LANG_COOKIE, lang, max_age=SESSION_SECONDS * 60, path="/", samesite="lax"
        )
    return response


def back(request: Request, path: str) -> RedirectResponse:
    """303 to the teacher's page ``path`` (below ``/teacher``)."""
    return RedirectResponse(f"{request.scope.get('root_path', '')}/teacher{path}", status_code=303)


def page_caller(request: Request) -> Caller:
    return identify(request, page=True)


def form_caller(request: Request, csrf: str) -> Caller:
    """The caller of a form's POST, its CSRF field checked."""
    caller = identify(request, page=True)
    check_csrf(request, caller, csrf, page=True)
    return caller


def page_class(request: Request, code: str) -> tuple[Caller, Store, ClassInfo]:
    """(caller, store, class) of a page about the class ``code`` (404: not the caller's)."""
    caller = page_caller(request)
    store = store_of(request, page=True)
    return caller, store, own_class(store, caller, code, page=True)


def form_class(request: Request, code: str, csrf: str) -> tuple[Caller, Store, ClassInfo]:
    """The same for a form posted about the class, its CSRF field checked."""
    caller = form_caller(request, csrf)
    store = store_of(request, page=True)
    return caller, store, own_class(store, caller, code, page=True)


def number(text: str, default: int | None = None) -> int | None:
    text = text.strip()
    return int(text) if text.isdigit() and len(text) <= 9 else default


def deadline_of(text: str) -> float | None:
    """A ``datetime-local`` field (``2026-03-01T23:59``, the server's local time) → s since
    the epoch; an empty field: no deadline."""
    text = text.strip()
    if not text:
        return None
    try:
        return datetime.fromisoformat(text).timestamp()
    except ValueError:
        raise PageError(422, "teacher_bad_deadline_text", code="bad_deadline_text") from None


def deadline_field(ts: float | None) -> str:
    return "" if ts is None else datetime.fromtimestamp(ts).strftime("%Y-%m-%dT%H:%M")


# ------------------------------------------------------------------------------- signing in
@router.get("/teacher.css")
def stylesheet() -> Response:
    return Response(
        CSS_FILE.read_bytes(),
        media_type="text/css; charset=utf-8",
        headers={"Cache-Control": "max-age=3600"},
    )


@router.get("/")
def home(request: Request):
    """The sign-in form, or the signed-in teacher's classes."""
    store = store_of(request, page=True)
    caller = request.app.state.teacher_auth.session(request) and page_caller(request)
    if not caller:
        return render(request, "signin.html")
    classes = store_call(store.classes_of, caller.teacher.id, page=True)
    counts = {c.code: len(store_call(store.students, c.code, page=True)) for c in classes}
    return render(request, "classes.html", caller=caller, classes=classes, counts=counts)


@router.post("/signin")
async def sign_in(request: Request, email: Text = "", password: Text = ""):
    """Check the e-mail and password (rate-limited per address and per e-mail, see
    :mod:`.session`); on success a new session and back to ``/teacher/``."""
    store = store_of(request, page=True)
    auth = request.app.state.teacher_auth
    address = request.client.host if request.client else ""
    wait = auth.sign_in_wait(address, email)
    if wait:
        return render(
            request,
            "signin.html",
            status=429,
            headers={"Retry-After": str(wait)},
            error=t("teacher_slow_down", page_lang(request), seconds=wait),
            email=email,
        )
    teacher = await anyio.to_thread.run_sync(lambda: store_call(store.sign_in, email, password))
    if teacher is None:
        auth.sign_in_failed(address, email)
        await asyncio.sleep(FAIL_DELAY)
        error = t("teacher_bad_sign_in", page_lang(request))
        return render(request, "signin.html", status=401, error=error, email=email)
    response = back(request, "/")
    auth.start(response, request, teacher.id)
    return response


@router.post("/signout")
def sign_out(request: Request, csrf: Text = ""):
    """End the session (CSRF checked) and clear the cookie."""
    caller = form_caller(request, csrf)
    response = back(request, "/")
    request.app.state.teacher_auth.end(response, request, caller.session)
    return response


# ------------------------------------------------------------------------------- classes
@router.get("/classes/new")
def new_class(request: Request):
    caller = page_caller(request)
    return render(
        request,
        "new_class.html",
        caller=caller,
        catalogue=lessons(request.app),
        policies=POLICIES,
        default=actions.DEFAULT_POLICY,
    )


@router.post("/classes/new")
def create_class(
    request: Request,
    csrf: Text = "",
    name: Text = "",
    class_lang: Text = "pt",
    lessons_text: Text = "",
    policy: Text = "after_wrong",
    wrong: Text = "3",
):
    """Create the class (owner: the caller) and go to its page."""
    caller = form_caller(request, csrf)
    store = store_of(request, page=True)
    catalogue = lessons(request.app)
    info = actions.create_class(
        store,
        caller,
        catalogue,
        name=name,
        lang=class_lang,
        lessons=actions.lessons_from_text(lessons_text, catalogue, page=True),
        policy=actions.policy_of(policy, number(wrong, 0), page=True),
        page=True,
    )
    return back(request, f"/classes/{info.code}")


def _class_page_data(request: Request, store: Store, info: ClassInfo) -> dict:
    catalogue = lessons(request.app)
    report = store_call(class_report, store, info.code, catalogue, page=True)
    own = store_call(store.policies, info.code, page=True)
    return {
        "info": info,
        "report": report,
        "own_policies": own,
        "catalogue": catalogue,
        "policies": POLICIES,
        "deadline_field": deadline_field,
        "teachers": store_call(store.teachers_of, info.code, page=True),
        "has_lab": getattr(request.app.state, "lab", None) is not None,
    }


@router.get("/classes/{code}")
def class_page(request: Request, code: str):
    """The class: code, join sheet, roster, exercises, lesson control, push, banner."""
    caller, store, info = page_class(request, code)
    data = _class_page_data(request, store, info)
    return render(request, "class.html", caller=caller, **data)


@router.get("/classes/{code}/roster")
def roster_page(request: Request, code: str):
    """The roster alone, reloading itself every :data:`ROSTER_REFRESH_S` s (for the projector)."""
    caller, store, info = page_class(request, code)
    report = store_call(class_report, store, info.code, lessons(request.app), page=True)
    return render(
        request,
        "roster.html",
        caller=caller,
        info=info,
        report=report,
        refresh=ROSTER_REFRESH_S,
        now=time.time(),
    )


@router.get("/classes/{code}/sheet")
def join_sheet(request: Request, code: str):
    """A printable sheet: the code, the address to open and the steps to join."""
    caller, store, info = page_class(request, code)
    address = str(request.base_url)
    return render(request, "sheet.html", caller=caller, info=info, address=address)


@router.post("/classes/{code}/lessons/{lesson}")
def set_lesson(
    request: Request, code: str, lesson: int, csrf: Text = "", state: Text = "", deadline: Text = ""
):
    """Open or close a lesson and set its deadline."""
    caller, store, info = form_class(request, code, csrf)
    actions.lesson_in_class(info, lessons(request.app), lesson, page=True)
    store_call(
        store.set_lesson,
        info.code,
        lesson,
        open=state != "closed",
        deadline=deadline_of(deadline),
        page=True,
    )
    actions.class_changed(request.app, info)
    return back(request, f"/classes/{info.code}#lessons")


@router.post("/classes/{code}/policy")
def set_policy(
    request: Request,
    code: str,
    csrf: Text = "",
    lesson: Text = "",
    exercise: Text = "",
    policy: Text = "",
    wrong: Text = "0",
):
    """An exercise's own solution policy (``policy=class``: the class's again)."""
    caller, store, info = form_class(request, code, csrf)
    lesson_id = number(lesson, -1)
    actions.exercise_in_class(info, lessons(request.app), lesson_id, exercise, page=True)
    chosen = None if policy == "class" else actions.policy_of(policy, number(wrong, 0), page=True)
    store_call(store.set_policy, info.code, lesson_id, exercise, chosen, page=True)
    return back(request, f"/classes/{info.code}#exercises")


@router.post("/classes/{code}/teachers")
def add_co_teacher(request: Request, code: str, csrf: Text = "", email: Text = ""):
    caller, store, info = form_class(request, code, csrf)
    store_call(store.add_co_teacher, info.code, email, page=True)
    return back(request, f"/classes/{info.code}#teachers")


async def _form_class(request: Request, code: str, csrf: str) -> tuple[Caller, Store, ClassInfo]:
    return await anyio.to_thread.run_sync(form_class, request, code, csrf)


@router.post("/classes/{code}/push")
async def push(request: Request, code: str, csrf: Text = "", target: Text = ""):
    """Send a step (``target`` = ``"<lesson>"`` or ``"<lesson>:<step>"``) to the class's tabs."""
    caller, _, info = await _form_class(request, code, csrf)
    lesson, _, step = target.partition(":")
    reached = await actions.push_step(
        request.app, info, lessons(request.app), number(lesson, -1), step or None, page=True
    )
    message = t("teacher_pushed", page_lang(request), tabs=reached)
    return _notice(request, caller, info, message)


@router.post("/classes/{code}/banner")
async def banner(request: Request, code: str, csrf: Text = "", text: Text = ""):
    """Keep the banner and show it in the class's tabs."""
    caller, store, info = await _form_class(request, code, csrf)
    reached = await actions.show_banner(request.app, store, info, text, page=True)
    message = t("teacher_banner_shown", page_lang(request), tabs=reached)
    return _notice(request, caller, info, message)


def _notice(request: Request, caller: Caller, info: ClassInfo, message: str) -> HTMLResponse:
    lang = page_lang(request)
    return render(
        request,
        "notice.html",
        caller=caller,
        title=t("teacher_done", lang),
        message=message,
        link=f"/classes/{info.code}",
    )


# ------------------------------------------------------------------------------- one student
@router.get("/classes/{code}/students/{student_id}")
def student_page(request: Request, code: str, student_id: int):
    """A student's attempts in time order, their lab read-only, a new resume code."""
    caller, store, info = page_class(request, code)
    student = actions.student_in_class(store, info, student_id, page=True)
    attempts = store_call(store.attempts, student.id, page=True)
    lab_url = request.app.state.settings.lab_url
    return render(
        request,
        "student.html",
        caller=caller,
        info=info,
        student=student,
        attempts=attempts,
        watch=f"{lab_url}?watch={student.id}",
    )


@router.post("/classes/{code}/students/{student_id}/reset-resume")
def reset_resume(request: Request, code: str, student_id: int, csrf: Text = ""):
    """A new resume code, shown on this page once."""
    caller, store, info = form_class(request, code, csrf)
    student = actions.student_in_class(store, info, student_id, page=True)
    resume_code = store_call(store.reset_resume, student.id, page=True)
    return render(
        request,
        "notice.html",
        caller=caller,
        title=t("teacher_new_resume_title", page_lang(request), name=student.name),
        message=t("teacher_new_resume_once", page_lang(request)),
        big=resume_code,
        link=f"/classes/{info.code}/students/{student.id}",
    )


# ------------------------------------------------------------------------------- tokens
@router.get("/tokens")
def tokens_page(request: Request):
    caller = page_caller(request)
    store = store_of(request, page=True)
    tokens = store_call(store.tokens, caller.teacher.id, page=True)
    return render(request, "tokens.html", caller=caller, tokens=tokens)


@router.post("/tokens")
def create_token(request: Request, csrf: Text = "", name: Text = ""):
    """A new API token, its secret shown on this page once."""
    caller = form_caller(request, csrf)
    store = store_of(request, page=True)
    _, secret = store_call(store.create_token, caller.teacher.id, name, page=True)
    tokens = store_call(store.tokens, caller.teacher.id, page=True)
    return render(request, "tokens.html", caller=caller, tokens=tokens, secret=secret)


@router.post("/tokens/{token_id}/revoke")
def revoke_token(request: Request, token_id: int, csrf: Text = ""):
    caller = form_caller(request, csrf)
    store = store_of(request, page=True)
    store_call(store.revoke_token, caller.teacher.id, token_id, page=True)
    return back(request, "/tokens")


# ------------------------------------------------------------------------------- refusals
async def page_refusal(request: Request, exc: PageError) -> HTMLResponse:
    """A refusal on a page: the sign-in form for 401, else a page saying why, both languages."""
    lang = page_lang(request)
    other = next(x for x in LANGUAGES if x != lang)
    said = {"en": exc.en, "pt": exc.pt}
    if exc.status == 401:
        return render(request, "signin.html", status=401, error=said[lang], other=said[other])
    return render(
        request,
        "notice.html",
        status=exc.status,
        headers=exc.headers,
        title=t("teacher_refused", lang),
        message=said[lang],
        other=said[other],
        link="/",
    )


def install(app: FastAPI) -> None:
    """Serve the pages on ``app`` and draw their refusals."""
    app.add_exception_handler(PageError, page_refusal)
    app.include_router(router)
