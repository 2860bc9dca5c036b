"""Who may do what in the teacher's room: the caller (a session or an API token), CSRF, a
class the caller teaches, and the store's refusals as HTTP answers.

A caller is a teacher signed in with the session cookie (:mod:`.session`) or a script with a
teacher's API token (``Authorization: Bearer dlt_…``). Without either: 401. A student's token
(:mod:`app.web.auth`) on a teacher's route: 403 (it is a valid credential, of the wrong kind).
A class the caller does not teach (owner or co-teacher) is answered exactly as a class that
does not exist, 404: the answer says nothing about other teachers' classes.

The JSON API raises :class:`app.web.auth.RefusalError` (``{detail, detail_pt, code}``); the
pages raise :class:`PageError`, the same refusal drawn as a page in the reader's language with
the other language below (:mod:`.pages` installs its handler).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

from starlette.requests import Request

from app.store import ClassInfo, Store, StoreError, TeacherInfo
from app.web.auth import RefusalError, TokenError

from .session import CSRF_HEADER, Session, TeacherAuth

log = logging.getLogger("app.web.teacher")
T = TypeVar("T")
SAFE_METHODS = ("GET", "HEAD", "OPTIONS")
API_TOKEN_PREFIX = "dlt_"


class PageError(RefusalError):
    """A refusal on one of the teacher's pages: drawn as a page, not JSON."""


def refuse(page: bool, status: int, key: str, **fields: object) -> RefusalError:
    """The refusal ``key`` (a ``teacher_*`` text) as a page or JSON answer."""
    kind = PageError if page else RefusalError
    return kind(status, key, code=key.removeprefix("teacher_"), **fields)


@dataclass(frozen=True)
class Caller:
    """The teacher behind a request and how they proved it: ``session`` (the cookie) or None
    (an API token: no CSRF needed)."""

    teacher: TeacherInfo
    session: Session | None


def auth(request: Request) -> TeacherAuth:
    return request.app.state.teacher_auth


def store_of(request: Request, page: bool = False) -> Store:
    store = getattr(request.app.state, "store", None)
    if store is None:
        raise refuse(page, 503, "teacher_no_store")
    return store


def identify(request: Request, *, page: bool = False) -> Caller:
    """The caller of ``request`` (see the module's doc), CSRF checked on a JSON request's
    state-changing method made with the cookie (a form's field is checked by :func:`check_csrf`)."""
    store = store_of(request, page)
    header = request.headers.get("authorization")
    if header is not None:
        scheme, _, credential = header.partition(" ")
        credential = credential.strip()
        if scheme.lower() != "bearer" or not credential:
            raise refuse(page, 401, "teacher_no_session", headers=_BEARER)
        if credential.startswith(API_TOKEN_PREFIX):
            teacher = store_call(store.teacher_by_token, credential, page=page)
            if teacher is None:
                raise refuse(page, 401, "teacher_bad_api_token", headers=_BEARER)
            return Caller(teacher, None)
        if _is_student_token(request, credential):
            raise refuse(page, 403, "teacher_student_token")
        raise refuse(page, 401, "teacher_bad_api_token", headers=_BEARER)
    session = auth(request).session(request)
    if session is None:
        raise refuse(page, 401, "teacher_no_session", headers=_BEARER)
    try:
        teacher = store.teacher(session.teacher_id)
    except StoreError:
        raise refuse(page, 401, "teacher_no_session", headers=_BEARER) from None
    caller = Caller(teacher, session)
    if not page and request.method not in SAFE_METHODS:
        check_csrf(request, caller, request.headers.get(CSRF_HEADER), page=False)
    return caller


_BEARER = {"WWW-Authenticate": "Bearer"}


def _is_student_token(request: Request, credential: str) -> bool:
    tokens = getattr(request.app.state, "tokens", None)
    if tokens is None:
        return False
    try:
        tokens.student_id(credential)
    except TokenError:
        return False
    return True


def check_csrf(request: Request, caller: Caller, token: object, *, page: bool) -> None:
    """Refuse (403) a state-changing request made with the cookie whose CSRF token is wrong."""
    if caller.session is None:
        return
    if not auth(request).csrf_ok(caller.session, token):
        raise refuse(page, 403, "teacher_csrf")


def own_class(store: Store, caller: Caller, code: str, *, page: bool = False) -> ClassInfo:
    """The class ``code`` if the caller teaches it; 404 otherwise (unknown or not theirs)."""
    if not store_call(store.teaches, caller.teacher.id, code, page=page):
        raise refuse(page, 404, "teacher_no_class", class_code=str(code)[:20])
    return store_call(store.get_class, code, page=page)


STORE_STATUS = {
    "no_class": 404,
    "no_student": 404,
    "not_in_class": 404,
    "no_teacher": 404,
    "teacher_exists": 409,
    "number_taken": 409,
    "bad_name": 422,
    "bad_number": 422,
    "bad_lang": 422,
    "bad_lessons": 422,
    "bad_email": 422,
    "bad_password": 422,
    "bad_policy": 422,
    "bad_deadline": 422,
    "bad_banner": 422,
}
"""HTTP status of each :class:`StoreError` a teacher's request can cause; any other (the
database down, locked, …) is a 503."""


def store_call(fn: Callable[..., T], *args: object, page: bool = False, **kwargs: object) -> T:
    """``fn(*args, **kwargs)``, a store method; its refusal answered by :data:`STORE_STATUS`
    with the store's own text in both languages, any other failure by a 503 saying so."""
    kind = PageError if page else RefusalError
    try:
        return fn(*args, **kwargs)
    except StoreError as e:
        status = STORE_STATUS.get(e.code)
        if status is None:
            log.warning("the store refused in %s: %s", getattr(fn, "__name__", "?"), e.code)
            raise refuse(page, 503, "teacher_db_down", headers={"Retry-After": "5"}) from None
        raise kind(status, error=e) from None
    except RefusalError:
        raise
    except Exception as e:  # the database unreachable, locked: never a traceback
        log.warning("the store failed in %s: %s", getattr(fn, "__name__", "?"), type(e).__name__)
        raise refuse(page, 503, "teacher_db_down", headers={"Retry-After": "5"}) from None
