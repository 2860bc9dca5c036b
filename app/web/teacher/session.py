"""Who the teacher is: a signed session cookie, its CSRF token, and the sign-in's rate limits.

The cookie
    ``dinamica_teacher`` holds ``{"t": teacher id, "s": session id}`` signed with
    :class:`itsdangerous.URLSafeTimedSerializer` (a key derived from the app's secret, or a
    random one per process: then the sessions end with it). HttpOnly, SameSite=Lax, Path=/,
    Secure when the request came over https, good for :data:`SESSION_SECONDS` (12 h). A cookie
    whose signature or age is wrong is no session at all (401). Signing out forgets the session
    id on the server too (:meth:`TeacherAuth.end`), so a copy of the cookie stops working.

CSRF
    Every form carries a hidden field ``csrf`` and every JSON request made with the cookie a
    header ``X-CSRF-Token``: an HMAC of the session id (:meth:`TeacherAuth.csrf_token`), which
    another site cannot read. A request authenticated by a teacher's API token
    (``Authorization: Bearer dlt_…``) carries no cookie and needs none.

Sign-in limits
    :class:`SignInLimits`: failed sign-ins per client address and per e-mail fill a leaky
    bucket; once full, sign-ins are refused (429 with ``Retry-After``) before any password is
    checked, until it drains. Only failures count, so a teacher typing the right password from
    another machine is not locked out by someone else's guesses at their address.
"""

from __future__ import annotations

import hashlib
import hmac
import math
import secrets
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from itsdangerous import BadSignature, URLSafeTimedSerializer
from starlette.requests import HTTPConnection
from starlette.responses import Response

COOKIE = "dinamica_teacher"
LANG_COOKIE = "dinamica_teacher_lang"
SESSION_SECONDS = 12 * 3600
CSRF_FIELD = "csrf"
CSRF_HEADER = "X-CSRF-Token"
FAIL_DELAY = 0.25
"""s every failed sign-in waits before its answer (a guesser's pace, whatever the limits)."""


@dataclass(frozen=True)
class Session:
    """A signed-in teacher's session: their id and the session's own random id."""

    teacher_id: int
    sid: str


class SignInLimits:
    """Failed sign-ins per key (a client address, an e-mail) in a leaky bucket: each failure
    adds one, the bucket drains ``rate`` per second, sign-ins are refused while it holds
    ``burst`` or more. Thread-safe."""

    def __init__(self, rate: float, burst: int, clock: Callable[[], float] = time.monotonic):
        self.rate, self.burst, self.clock = float(rate), float(burst), clock
        self._level: dict[str, tuple[float, float]] = {}
        self._lock = threading.Lock()

    def _now_level(self, key: str) -> float:
        level, stamp = self._level.get(key, (0.0, self.clock()))
        return max(0.0, level - (self.clock() - stamp) * self.rate)

    def wait(self, key: str) -> float:
        """s until a sign-in for ``key`` is allowed again (0: now)."""
        with self._lock:
            over = self._now_level(key) + 1.0 - self.burst
        return 0.0 if over <= 0 else over / self.rate

    def fail(self, key: str) -> None:
        """Count one failed sign-in for ``key``."""
        with self._lock:
            if len(self._level) > 4096:
                self._level = {k: v for k, v in self._level.items() if self._now_level(k) > 0}
            self._level[key] = (self._now_level(key) + 1.0, self.clock())


ADDRESS_RATE, ADDRESS_BURST = 1 / 12, 5
"""Failed sign-ins per client address: 5 at once, then one every 12 s."""
EMAIL_RATE, EMAIL_BURST = 1 / 30, 10
"""Failed sign-ins per e-mail (from any address): 10 at once, then one every 30 s."""


class TeacherAuth:
    """Issues and reads teachers' session cookies and their CSRF tokens (see the module's doc).

    Args:
        secret: the app's secret (bytes); None: 32 random bytes for this object's life.
        clock: s since the epoch, for the cookies' age (a test's own clock).
        monotonic: the sign-in limits' clock.
    """

    def __init__(
        self,
        secret: bytes | None = None,
        *,
        clock: Callable[[], float] = time.time,
        monotonic: Callable[[], float] = time.monotonic,
    ):
        key = bytes(secret) if secret else secrets.token_bytes(32)
        session_key = hmac.new(key, b"dinamica-lab teacher session", hashlib.sha256).digest()
        self._csrf_key = hmac.new(key, b"dinamica-lab teacher csrf", hashlib.sha256).digest()
        self._cookies = URLSafeTimedSerializer(session_key, salt="teacher-session")
        self._clock = clock
        self._ended: dict[str, float] = {}
        self._lock = threading.Lock()
        self.by_address = SignInLimits(ADDRESS_RATE, ADDRESS_BURST, monotonic)
        self.by_email = SignInLimits(EMAIL_RATE, EMAIL_BURST, monotonic)

    # ------------------------------------------------------------------ sessions
    def start(self, response: Response, request: HTTPConnection, teacher_id: int) -> Session:
        """A new session for ``teacher_id``, its cookie set on ``response``."""
        session = Session(int(teacher_id), secrets.token_urlsafe(16))
        value = self._cookies.dumps({"t": session.teacher_id, "s": session.sid})
        response.set_cookie(
            COOKIE,
            value,
            max_age=SESSION_SECONDS,
            path="/",
            httponly=True,
            samesite="lax",
            secure=request.url.scheme == "https",
        )
        return session

    def session(self, conn: HTTPConnection) -> Session | None:
        """The session of a request's or a websocket's cookie, or None (no cookie, a bad
        signature, too old, or signed out)."""
        value = conn.cookies.get(COOKIE)
        if not value or len(value) > 512:
            return None
        try:
            data = self._cookies.loads(value, max_age=SESSION_SECONDS)
        except BadSignature:
            return None
        if not isinstance(data, dict):
            return None
        teacher_id, sid = data.get("t"), data.get("s")
        if isinstance(teacher_id, bool) or not isinstance(teacher_id, int):
            return None
        if not isinstance(sid, str) or sid in self._ended:
            return None
        return Session(teacher_id, sid)

    def teacher_id(self, conn: HTTPConnection) -> int | None:
        """The signed-in teacher's id of a request or a websocket (the lab's relay asks it to
        let a teacher watch a student's lab), or None."""
        session = self.session(conn)
        return None if session is None else session.teacher_id

    def end(self, response: Response, request: HTTPConnection, session: Session | None) -> None:
        """Sign out: the session id forgotten on the server, the cookie cleared."""
        if session is not None:
            now = self._clock()
            with self._lock:
                self._ended = {s: t for s, t in self._ended.items() if t > now}
                self._ended[session.sid] = now + SESSION_SECONDS
        response.delete_cookie(
            COOKIE, path="/", httponly=True, samesite="lax", secure=request.url.scheme == "https"
        )

    # ------------------------------------------------------------------ CSRF
    def csrf_token(self, session: Session) -> str:
        """The CSRF token of ``session``: forms send it as ``csrf``, scripts as ``X-CSRF-Token``."""
        return hmac.new(self._csrf_key, session.sid.encode(), hashlib.sha256).hexdigest()

    def csrf_ok(self, session: Session, token: object) -> bool:
        """Whether ``token`` is the session's CSRF token."""
        if not isinstance(token, str) or len(token) > 128:
            return False
        return hmac.compare_digest(token.encode(), self.csrf_token(session).encode())

    # ------------------------------------------------------------------ sign-in limits
    def sign_in_wait(self, address: str, email: str) -> int:
        """Whole seconds a sign-in from ``address`` for ``email`` must wait (0: go ahead)."""
        wait = max(self.by_address.wait(address), self.by_email.wait(_email_key(email)))
        return math.ceil(wait)

    def sign_in_failed(self, address: str, email: str) -> None:
        self.by_address.fail(address)
        self.by_email.fail(_email_key(email))


def _email_key(email: str) -> str:
    return "email:" + str(email).strip().lower()[:320]
