"""A student's credentials for the JSON API: a signed bearer token, and the API's refusals.

The token
    ``POST /api/classes/{code}/join`` and ``POST /api/resume`` hand a student a token; every
    ``/api/me…`` request sends it as ``Authorization: Bearer <token>``. It reads
    ``v1.<student id>.<issued at>.<identity tag>.<signature>``:

    - ``issued at``: whole seconds since the epoch; a token is good for :data:`TOKEN_SECONDS`
      (30 days) after it, and refused when it says it was issued more than
      :data:`CLOCK_SKEW` s in the future;
    - ``identity tag``: HMAC-SHA256 of the student's identity (``class code/number``), cut to
      12 bytes: a database replaced under a running secret (a restore, another ``--database``)
      that gave the same id to someone else does not hand them this token's records;
    - ``signature``: HMAC-SHA256 over everything before it.

    Both HMACs use keys derived from the app's secret (``create_app(..., secret=bytes)``, at
    least 16 bytes). Without one, :class:`Tokens` draws 32 random bytes (:mod:`secrets`) when
    the app is made: the tokens end with the process (a student resumes with their resume code
    after a restart). Signatures and tags are compared with :func:`hmac.compare_digest`. The
    resume code is never in a token (nor in a URL or a log: it travels in request and
    response bodies only). A token carries no secret either: it only proves who it was issued to.

Refusals
    :class:`RefusalError` is what a route or dependency raises to answer a 4xx/503 with the
    body the rest of the API uses: ``{"detail": <en>, "detail_pt": <pt>, "code": <code>}``
    (texts ``students_*`` of app/texts/<lang>/students.yaml, or the store's own coded texts).
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import logging
import re
import secrets
import threading
import time
from collections.abc import Callable
from typing import Annotated, TypeVar

from fastapi import Depends, Request
from fastapi.responses import JSONResponse
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer

from app.i18n import t
from app.store import Store, StoreError, StudentInfo

from .security import TokenBucket, is_this_machine

TOKEN_SECONDS = 30 * 24 * 3600
"""How long a token is good for: 30 days (a term's weeks between two resumes at most)."""
CLOCK_SKEW = 300
"""s a token's issue time may lie in the future (clocks of two servers of one secret)."""
MIN_SECRET_BYTES = 16
VERSION = "v1"
_TOKEN = re.compile(
    r"v1\.(?P<sid>[0-9]{1,19})\.(?P<iat>[0-9]{1,12})"
    r"\.(?P<tag>[A-Za-z0-9_-]{16})\.(?P<sig>[A-Za-z0-9_-]{43})"
)
MAX_TOKEN_CHARS = 128
"""Longer ``Authorization`` values are refused before any parsing (a real token has ~90)."""


def _b64(data: bytes) -> str:
    return base64.urlsafe_b64encode(data).rstrip(b"=").decode("ascii")


# ------------------------------------------------------------------------------- refusals
class RefusalError(Exception):
    """An answer other than success: HTTP ``status``, the text ``key`` in en and pt (or the
    store's error, said by :meth:`StoreError.text`), a ``code`` and extra headers."""

    def __init__(
        self,
        status: int,
        key: str | None = None,
        *,
        code: str | None = None,
        error: StoreError | None = None,
        headers: dict[str, str] | None = None,
        **fields: object,
    ):
        self.status, self.headers = status, headers or {}
        if error is not None:
            self.en, self.pt, self.code = error.text("en"), error.text("pt"), code or error.code
        else:
            self.en, self.pt = t(key, "en", **fields), t(key, "pt", **fields)
            self.code = code or key.removeprefix("students_")
        super().__init__(self.en)

    def body(self) -> dict:
        return {"detail": self.en, "detail_pt": self.pt, "code": self.code}


async def refusal_response(request: Request, exc: RefusalError) -> JSONResponse:
    return JSONResponse(status_code=exc.status, content=exc.body(), headers=exc.headers)


REFUSAL_SCHEMA = {
    "type": "object",
    "properties": {
        "detail": {"type": "string", "description": "why, in English"},
        "detail_pt": {"type": "string", "description": "por quê, em português"},
        "code": {"type": "string", "description": "the refusal's code, e.g. bad_token"},
    },
}


def refusal_doc(description: str) -> dict:
    """An OpenAPI ``responses`` entry for a :class:`RefusalError`."""
    return {"description": description, "content": {"application/json": {"schema": REFUSAL_SCHEMA}}}


# ------------------------------------------------------------------------------- tokens
class TokenError(ValueError):
    """A token refused: ``reason`` "malformed", "signature" or "expired" (an internal word, not
    a text code: every refusal answers the one 401 text)."""

    def __init__(self, *, reason: str):
        self.reason = reason
        super().__init__(reason)


class Tokens:
    """Issues and checks students' tokens (see the module's doc).

    Args:
        secret: the app's secret (≥ 16 bytes); None: 32 random bytes, for this object's life.
        lifetime: s a token is good for.
        clock: s since the epoch (a test's own clock).
    """

    def __init__(
        self,
        secret: bytes | None = None,
        *,
        lifetime: float = TOKEN_SECONDS,
        clock: Callable[[], float] = time.time,
    ):
        if secret is None:
            secret = secrets.token_bytes(32)
        if not isinstance(secret, (bytes, bytearray)) or len(secret) < MIN_SECRET_BYTES:
            raise ValueError(f"the token secret must be at least {MIN_SECRET_BYTES} bytes")
        self._sign_key = hmac.new(bytes(secret), b"dinamica-lab token signature", "sha256").digest()
        self._tag_key = hmac.new(bytes(secret), b"dinamica-lab token identity", "sha256").digest()
        self.lifetime, self.clock = float(lifetime), clock

    def _tag(self, identity: str) -> str:
        return _b64(hmac.new(self._tag_key, identity.encode("utf-8"), hashlib.sha256).digest()[:12])

    def _signature(self, payload: str) -> str:
        return _b64(hmac.new(self._sign_key, payload.encode("ascii"), hashlib.sha256).digest())

    def issue(self, student: StudentInfo) -> tuple[str, float]:
        """(token, when it expires: s since the epoch) for ``student``."""
        issued = int(self.clock())
        payload = f"{VERSION}.{int(student.id)}.{issued}.{self._tag(student.identity)}"
        return f"{payload}.{self._signature(payload)}", float(issued + self.lifetime)

    def student_id(self, token: str) -> tuple[int, str]:
        """(student id, identity tag) of a token whose signature and age are good; raises
        :class:`TokenError`."""
        if not isinstance(token, str) or len(token) > MAX_TOKEN_CHARS:
            raise TokenError(reason="malformed")
        m = _TOKEN.fullmatch(token)
        if m is None:
            raise TokenError(reason="malformed")
        payload = token[: m.start("sig") - 1]
        if not hmac.compare_digest(m["sig"].encode("ascii"), self._signature(payload).encode()):
            raise TokenError(reason="signature")
        issued, now = int(m["iat"]), self.clock()
        if issued > now + CLOCK_SKEW:
            raise TokenError(reason="signature")
        if now > issued + self.lifetime:
            raise TokenError(reason="expired")
        return int(m["sid"]), m["tag"]

    def check(self, token: str, load: Callable[[int], StudentInfo]) -> StudentInfo:
        """The student a token was issued to, loaded by ``load(id)`` (a :class:`StoreError`
        from it, e.g. "no_student", is a bad token); raises :class:`TokenError`."""
        sid, tag = self.student_id(token)
        try:
            student = load(sid)
        except StoreError as e:
            if e.code == "no_student":
                raise TokenError(reason="signature") from None
            raise
        if not hmac.compare_digest(tag.encode("ascii"), self._tag(student.identity).encode()):
            raise TokenError(reason="signature")
        return student


# ------------------------------------------------------------------------------- limits
class RateLimits:
    """A token bucket per key (a client address, a student): ``rate`` per second, ``burst``
    saved up. Thread-safe (the API's routes run in a thread pool); keys whose bucket is full
    again are forgotten when more than ``remember`` are known."""

    def __init__(self, rate: float, burst: int, remember: int = 4096):
        self.rate, self.burst, self.remember = rate, burst, remember
        self._buckets: dict[object, TokenBucket] = {}
        self._lock = threading.Lock()

    def take(self, key: object) -> bool:
        with self._lock:
            if len(self._buckets) > self.remember:
                for k in [k for k, b in self._buckets.items() if b.full]:
                    del self._buckets[k]
            bucket = self._buckets.get(key)
            if bucket is None:
                bucket = self._buckets[key] = TokenBucket(self.rate, self.burst)
            return bucket.try_take()


ADDRESS_RATE, ADDRESS_BURST = 1.0, 60
"""Joins and resumes per client address: 1 a second, 60 at once (a whole class behind one
classroom NAT); this machine's own programs (127.0.0.1, ::1) are not limited, as for the
lab's connections (``app/web/security.py``)."""
WRITE_RATE, WRITE_BURST = 5.0, 30
"""State saves and attempts per student: 5 a second, 30 at once (the lab saves about once a
second; a script has no reason to write faster)."""

RETRY = {"Retry-After": "5"}
_UNAUTHORISED = {"WWW-Authenticate": "Bearer"}
T = TypeVar("T")


def limit_address(request: Request) -> None:
    """Dependency: one join or resume taken from this client address's bucket (429 when empty)."""
    address = request.client.host if request.client else ""
    if is_this_machine(address):
        return
    if not request.app.state.address_limits.take(address):
        raise RefusalError(429, "students_too_many", headers=RETRY)


def limit_writes(request: Request, student: StudentInfo) -> None:
    """One save or attempt taken from ``student``'s bucket (429 when empty)."""
    if not request.app.state.write_limits.take(student.id):
        raise RefusalError(429, "students_too_many_writes", headers=RETRY)


# ------------------------------------------------------------------------------- the store
STORE_STATUS = {
    "no_class": 404,
    "number_taken": 409,
    "bad_name": 422,
    "bad_number": 422,
    "bad_state": 422,
    "bad_attempt": 422,
    "bad_resume": 401,
    "no_student": 401,
}
"""HTTP status of each :class:`StoreError` code a request can cause; any other (the database
down, locked, …) is a 503."""
_OWN_TEXT = {
    "number_taken": "students_number_taken",  # says the resume code is needed, nothing else
    "bad_resume": "students_bad_resume",  # one sentence, malformed or unknown
    "no_student": "students_bad_token",
}

log = logging.getLogger("app.web.students")


def call(fn: Callable[..., T], *args: object) -> T:
    """``fn(*args)``, a store method; its :class:`StoreError` answered by :data:`STORE_STATUS`
    (422 with the store's own text in en and pt), anything else it raises (the database down)
    by a 503 that says so, logged by its type only (its message may quote what was stored)."""
    try:
        return fn(*args)
    except StoreError as e:
        status = STORE_STATUS.get(e.code, 503)
        if e.code in _OWN_TEXT:
            headers = _UNAUTHORISED if status == 401 else None
            raise RefusalError(status, _OWN_TEXT[e.code], code=e.code, headers=headers) from None
        raise RefusalError(status, error=e) from None
    except RefusalError:
        raise
    except Exception as e:  # the database unreachable, locked, full: never a traceback
        log.warning("the store failed in %s: %s", getattr(fn, "__name__", "?"), type(e).__name__)
        raise RefusalError(503, "students_db_down", headers=RETRY) from None


# ------------------------------------------------------------------------------- dependencies
def get_store(request: Request) -> Store:
    """The app's store, or 503 when it was made without one."""
    store = getattr(request.app.state, "store", None)
    if store is None:
        raise RefusalError(503, "students_no_store")
    return store


StoreDep = Annotated[Store, Depends(get_store)]

bearer = HTTPBearer(
    auto_error=False,
    scheme_name="student token",
    description="The token of POST /api/classes/{code}/join or POST /api/resume (30 days).",
)


def current_student(
    request: Request,
    store: StoreDep,
    credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(bearer)],
) -> StudentInfo:
    """The student whose token the request carries; 401 without one or with a bad one."""
    if credentials is None:
        raise RefusalError(401, "students_no_token", headers=_UNAUTHORISED)
    tokens: Tokens = request.app.state.tokens
    try:
        return tokens.check(credentials.credentials, lambda sid: call(store.student, sid))
    except TokenError as e:
        key = "students_expired_token" if e.reason == "expired" else "students_bad_token"
        raise RefusalError(
            401, key, headers={"WWW-Authenticate": 'Bearer error="invalid_token"'}
        ) from None


StudentDep = Annotated[StudentInfo, Depends(current_student)]
