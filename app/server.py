"""One process, one address: the FastAPI app and the viser lab behind one port.

viser runs its own websocket server (it is not ASGI). The FastAPI app serves viser's built
client page at ``/lab/client`` and relays the client's websocket at ``/lab/ws`` to the lab's
loopback-only port, so a student opens one address (``/`` → the start page → ``/lab/``) and no
second port has to be reachable on the classroom network (``shared/notes/viser-facts.md``: the
client takes its websocket address from ``?websocket=``; a relay that keeps the
``viser-v1.1.1`` subprotocol works).

One student cannot hurt the class: ``/lab/client`` is served only with this server's own relay
as ``?websocket=`` (anything else is redirected) and with a Content-Security-Policy that lets
the page connect nowhere else; the relay checks the handshake's Origin, limits connections per
client address, coalesces a tab's GUI updates and camera poses and reads each socket at a
bounded rate (:mod:`app.web.security`, :mod:`app.web.coalesce`). :func:`serve` stops the same
way on SIGTERM as on Ctrl+C (tabs get a close frame), and a restart binds the port at once.

A teacher watches a student's lab read-only at ``/lab/?watch=STUDENT_ID``: the page opens the
client on ``/lab/ws?watch=STUDENT_ID``, and the relay lets that socket through only for a
signed-in teacher (``app.state.teacher_auth``) who teaches the student's class; only then does
it give the lab's socket the header ``X-Dinamica-Watch`` (the relay builds the lab's
handshake headers itself: nothing a browser sends is passed on, so no browser can set it).
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import logging
import socket
import sys
from pathlib import Path
from typing import TYPE_CHECKING
from urllib.parse import parse_qsl, urlencode

from fastapi import FastAPI, Request, Response, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, HTMLResponse, RedirectResponse

from app.i18n import both
from app.web.settings import Settings

if TYPE_CHECKING:
    from app.web.security import ConnectionLimits

log = logging.getLogger(__name__)

VISER_SUBPROTOCOL_PREFIX = "viser-v"

_LAB_REDIRECT = """<!doctype html>
<html lang="pt-BR"><head><meta charset="utf-8"><title>Dinâmica Lab</title>
<link rel="icon" href="data:,">
<style>body{font-family:system-ui,sans-serif;margin:3rem;color:#222}</style></head>
<body><p>Abrindo o laboratório… / Opening the lab…</p>
<noscript><p>O laboratório precisa de JavaScript. / The lab needs JavaScript.</p></noscript>
<script>
const ws = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "{ws_path}";
location.replace("{client_path}?websocket=" + encodeURIComponent(ws));
</script></body></html>
"""


def viser_client_html() -> Path:
    """The self-contained viser client page shipped in the installed viser package."""
    import viser

    return Path(viser.__file__).resolve().parent / "client" / "build" / "index.html"


def _viser_message_types() -> frozenset[str] | None:
    """The message type names of the installed viser (None if they cannot be listed)."""
    try:
        import viser._messages  # noqa: F401  (defines the messages)
        from viser.infra import Message

        return frozenset(c.__name__ for c in Message.get_subclasses())
    except Exception:  # another viser: the relay then checks only that a frame is a message
        return None


def mount_lab(
    app: FastAPI, lab_port, prefix: str = "/lab", settings: Settings | None = None
) -> None:
    """Add ``{prefix}/`` (a redirect with the websocket address), ``{prefix}/client`` (viser's
    page) and ``{prefix}/ws`` (a relay to ws://127.0.0.1:lab_port) to ``app``. ``lab_port``:
    the lab's port, or the :class:`~app.lab.workers.Workers` that give each tab one.

    ``settings`` (default: the app's ``app.state.settings``, else :class:`Settings()`) gives the
    relay's allowed origins and limits. ``{prefix}/client`` serves viser's page only with this
    server's own relay as its ``?websocket=``: any other address (or none) is redirected (303)
    to the right one, and the page's Content-Security-Policy (``connect-src 'self'``) keeps the
    browser from connecting anywhere else (viser's page would otherwise connect to whatever
    server a link names, which could then run JavaScript in this origin). The relay
    (:func:`relay`) checks the Origin, limits connections per address and coalesces inputs.
    """
    from app.store.store import resume_code
    from app.web.security import ConnectionLimits, page_policy, viser_client_policy

    if settings is None:
        settings = getattr(app.state, "settings", None) or Settings()
    client_path, ws_path = f"{prefix}/client", f"{prefix}/ws"
    page = _LAB_REDIRECT.replace("{ws_path}", ws_path).replace("{client_path}", client_path)
    page_headers = {"Content-Security-Policy": page_policy(page)}

    def watch_page(student_id: int) -> HTMLResponse:
        """The lab page whose client connects to ``{ws_path}?watch=ID`` (a teacher's watch)."""
        html = _LAB_REDIRECT.replace("{ws_path}", f"{ws_path}?watch={student_id}")
        html = html.replace("{client_path}", client_path)
        headers = {
            "Content-Security-Policy": page_policy(html),
            "Cache-Control": "no-store",
            "Referrer-Policy": "no-referrer",
        }
        return HTMLResponse(html, headers=headers)

    client_html = viser_client_html()
    client_headers = {
        "Content-Security-Policy": viser_client_policy(client_html),
        "Cache-Control": "no-cache",
    }
    limits = ConnectionLimits(
        settings.ws_connections_per_second,
        settings.ws_connection_burst,
        settings.ws_tabs_per_address,
    )
    known_types = _viser_message_types()

    @app.get(f"{prefix}/", include_in_schema=False)
    async def lab_page(request: Request) -> Response:
        # /lab/?resume=CODE (the personal link a student's Class folder shows): this browser
        # keeps the code in an HttpOnly cookie and comes back to that work by itself on every
        # reload; the code leaves the address bar at once. /lab/?leave: forget it.
        query = dict(parse_qsl(request.url.query, keep_blank_values=True))
        watched = _student_id(query.get("watch"))
        if watched is not None:  # the relay checks the teacher when the client connects
            return watch_page(watched)
        if "resume" in query or "leave" in query:
            response = RedirectResponse(f"{prefix}/", status_code=303)
            code = resume_code(query.get("resume", ""))
            if code and "leave" not in query:
                response.set_cookie(
                    RESUME_COOKIE,
                    code,
                    max_age=RESUME_COOKIE_SECONDS,
                    path=prefix,
                    httponly=True,
                    samesite="lax",
                    secure=request.url.scheme == "https",
                )
            else:
                response.delete_cookie(RESUME_COOKIE, path=prefix)
            response.headers["Cache-Control"] = "no-store"
            response.headers["Referrer-Policy"] = "no-referrer"
            return response
        return HTMLResponse(page, headers=page_headers)

    @app.get(client_path, include_in_schema=False)
    async def lab_client(request: Request) -> Response:
        root = request.scope.get("root_path", "").rstrip("/")
        host = request.headers.get("host") or request.url.netloc
        own = [f"{scheme}://{host}{root}{ws_path}" for scheme in ("ws", "wss")]
        query = parse_qsl(request.url.query, keep_blank_values=True)
        given = [v for k, v in query if k == "websocket"]
        if len(given) == 1 and given[0] not in own:  # a watch: the relay's own address too
            address, _, watch = given[0].partition("?watch=")
            if address in own and _student_id(watch) is not None:
                own.append(given[0])
        if len(given) == 1 and given[0] in own and not any(k in _REFUSED for k, _ in query):
            return FileResponse(client_html, media_type="text/html", headers=client_headers)
        scheme = "wss" if request.url.scheme in ("https", "wss") else "ws"
        kept = [(k, v) for k, v in query if k != "websocket" and k not in _REFUSED]
        target = urlencode([("websocket", f"{scheme}://{host}{root}{ws_path}"), *kept])
        return RedirectResponse(f"{root}{client_path}?{target}", status_code=303)

    @app.websocket(ws_path)
    async def lab_socket(websocket: WebSocket) -> None:
        await relay(websocket, lab_port, settings, limits, known_types)


RESUME_COOKIE = "dinamica_resume"
"""The cookie that brings a browser back to its student's work (set by ``/lab/?resume=CODE``)."""
RESUME_COOKIE_SECONDS = 180 * 24 * 3600
RESUME_HEADER = "X-Dinamica-Resume"
"""The header the relay gives the lab's own websocket (loopback) with the cookie's code."""
WATCH_HEADER = "X-Dinamica-Watch"
"""The header the relay gives the lab's own websocket for a teacher's read-only watch: the
student's id (the lab reads it: :data:`app.lab.server.WATCH_HEADER`)."""


def _student_id(text: object) -> int | None:
    """A student id as a query gives it (1 to 12 ASCII digits), or None."""
    if not isinstance(text, str) or not 1 <= len(text) <= 12:
        return None
    return int(text) if text.isascii() and text.isdigit() else None


async def _watch_refusal(websocket: WebSocket) -> tuple[int, str] | None:
    """Why the relay refuses a watch socket (``?watch=ID``): (HTTP status, reason), or None
    when a signed-in teacher (``app.state.teacher_auth``) teaches that student's class (the
    store is asked in a worker thread: never on the event loop)."""
    state = websocket.app.state
    auth = getattr(state, "teacher_auth", None)
    lab = getattr(state, "lab", None)
    store = getattr(lab, "store", None)
    if auth is None or store is None:
        return 403, both("watch_unavailable")
    teacher_id = auth.teacher_id(websocket)
    if teacher_id is None:
        return 401, both("watch_signed_out")
    student_id = _student_id(websocket.query_params.get("watch"))

    def teaches() -> bool:
        try:
            student = store.student(student_id)
        except ValueError:  # no such student: the same answer as another teacher's
            return False
        return bool(store.teaches(teacher_id, student.class_code))

    if student_id is None or not await asyncio.to_thread(teaches):
        return 403, both("watch_not_yours")
    return None


_REFUSED = ("playbackPath",)
"""Query parameters of viser's page it is not served with (a recording to play from a path)."""


async def _refuse(websocket: WebSocket, status: int, detail: str) -> None:
    """Refuse a websocket handshake: HTTP ``status`` with ``{"detail": ...}`` where the server
    can say it, a close (1008) before accepting otherwise."""
    from fastapi.responses import JSONResponse

    try:
        if "websocket.http.response" in websocket.scope.get("extensions", {}):
            await websocket.send_denial_response(
                JSONResponse(status_code=status, content={"detail": detail})
            )
        else:
            await websocket.close(code=1008, reason=detail[:120])
    except Exception:  # the client left first
        pass


async def relay(
    websocket: WebSocket,
    lab_port,
    settings: Settings,
    limits: ConnectionLimits,
    known_types: frozenset[str] | None = None,
) -> None:
    """The lab's websocket through the app's port: Origin checked, per-address limits, then
    frames both ways (browser → lab coalesced and read at a bounded rate,
    :mod:`app.web.coalesce`; lab → browser as they come). See :mod:`app.web.security`."""
    import websockets

    from app.store.store import resume_code
    from app.web.coalesce import InputCoalescer
    from app.web.security import TokenBucket, is_this_machine, origin_refusal

    scope = websocket.scope
    origins = [v for k, v in scope.get("headers", ()) if k.lower() == b"origin"]
    headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
    address = websocket.client.host if websocket.client else None
    if len(origins) > 1:
        refusal = both("web_origin_several")
    else:
        refusal = origin_refusal(
            headers, scope.get("scheme", "ws"), address, settings.allowed_origins
        )
    if refusal is not None:
        log.info("lab relay: refused %s: %s", address, refusal)
        await _refuse(websocket, 403, refusal)
        return
    watch = "watch" in websocket.query_params
    if watch:  # a teacher's read-only watch of a student's lab
        try:
            refused = await _watch_refusal(websocket)
        except Exception:
            log.exception("lab relay: the watch check failed")
            refused = 403, both("watch_unavailable")
        if refused is not None:
            log.info("lab relay: watch refused %s: %s", address, refused[1])
            await _refuse(websocket, *refused)
            return
    counted = settings.ws_limit_loopback or not is_this_machine(address)
    if counted:
        refusal = limits.admit(address or "?")
        if refusal is not None:
            log.info("lab relay: refused %s: %s", address, refusal)
            await _refuse(websocket, 429, refusal)
            return
    worker = None
    try:
        offered = [
            p for p in scope.get("subprotocols", []) if p.startswith(VISER_SUBPROTOCOL_PREFIX)
        ]
        await websocket.accept(subprotocol=offered[0] if offered else None)
        try:
            # The lab's handshake headers are made here, from nothing the browser sent as a
            # header: a watch socket gets the checked student id, any other the cookie's code.
            if watch:
                lab_headers = {WATCH_HEADER: str(_student_id(websocket.query_params["watch"]))}
            else:
                cookie = resume_code(websocket.cookies.get(RESUME_COOKIE, ""))
                lab_headers = {RESUME_HEADER: cookie} if cookie else None
            port = lab_port
            if not isinstance(lab_port, int):  # lab workers: the least loaded, or the watched
                watched = _student_id(websocket.query_params["watch"]) if watch else None
                worker = await asyncio.to_thread(lab_port.acquire, watched)
                port = worker.port
            upstream = await websockets.connect(
                f"ws://127.0.0.1:{port}",
                additional_headers=lab_headers,
                subprotocols=offered or None,
                max_size=None,
                compression=None,
                open_timeout=10,
                close_timeout=1,
            )
        except (OSError, TimeoutError, websockets.exceptions.WebSocketException) as e:
            log.info("lab relay: the lab did not take %s: %s", address, e)
            await websocket.close(code=1011)  # viser's client tries again by itself
            return
        name = f"{address}:{websocket.client.port if websocket.client else '?'}"
        inputs = InputCoalescer(
            upstream.send, settings.ws_flushes_per_second, known_types=known_types, name=name
        )
        rate = settings.ws_frames_per_second
        frames = TokenBucket(rate, max(1.0, rate / 4))
        volume = TokenBucket(settings.ws_bytes_per_second, settings.ws_bytes_per_second / 2)

        async def to_lab() -> None:
            while True:
                delay = frames.reserve()
                if delay > 0:  # faster than allowed: read later (TCP slows the sender)
                    await asyncio.sleep(delay)
                message = await websocket.receive()
                if message["type"] == "websocket.disconnect":
                    break
                data = message.get("bytes")
                if data is None:
                    data = message.get("text") or ""
                inputs.push(data)
                await inputs.room()
                delay = volume.reserve(len(data))
                if delay > 0:
                    await asyncio.sleep(delay)

        async def to_browser() -> None:
            async for data in upstream:
                if isinstance(data, bytes):
                    await websocket.send_bytes(data)
                else:
                    await websocket.send_text(data)

        tasks = [
            asyncio.create_task(to_lab()),
            asyncio.create_task(inputs.run()),
            asyncio.create_task(to_browser()),
        ]
        try:
            await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        finally:
            for task in tasks:
                task.cancel()
            results = await asyncio.gather(*tasks, return_exceptions=True)
            for result in results:
                if isinstance(result, Exception) and not isinstance(
                    result, (WebSocketDisconnect, websockets.exceptions.ConnectionClosed)
                ):
                    log.warning("lab relay %s: %s: %s", name, type(result).__name__, result)
            with contextlib.suppress(Exception):
                await upstream.close()
            with contextlib.suppress(Exception):
                await websocket.close()
    finally:
        if worker is not None:
            lab_port.release(worker)
        if counted:
            limits.release(address or "?")


class PortInUseError(OSError):
    """The address to listen on cannot be had."""


GRACEFUL_SHUTDOWN = 1.0  # s: open websockets get a close frame (1012), then the server stops
WS_MAX_FRAME = 1024 * 1024  # bytes: viser's client sends files in 512 KiB parts, all else is small


def listen(host: str, port: int) -> socket.socket:
    """A listening TCP socket on ``host:port`` (``port=0``: a free one), with SO_REUSEADDR so
    that a restart right after a stop or a kill binds at once (the old connections' TIME_WAIT
    does not count); a live server on the port still makes it fail: :class:`PortInUseError`."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
        sock.listen(2048)
    except OSError as e:
        sock.close()
        raise PortInUseError(
            both("web_port_in_use", first="en", address=f"{host}:{port}", reason=e.strerror)
        ) from None
    sock.set_inheritable(True)
    return sock


class Servers:
    """The running lab and web app of one process (see :func:`start`)."""

    def __init__(self, lab, server, thread, host: str, port: int):
        self.lab, self._server, self._thread = lab, server, thread
        self.host, self.port = host, port

    @property
    def url(self) -> str:
        host = "127.0.0.1" if self.host in ("0.0.0.0", "::", "") else self.host
        return f"http://{host}:{self.port}/"

    def stop(self) -> None:
        """Stop the web server (open tabs get a websocket close frame, then within
        :data:`GRACEFUL_SHUTDOWN` s the server stops), then the lab and its engine."""
        self._server.should_exit = True
        if self._thread is not None:
            self._thread.join(timeout=10)
        self.lab.stop()
        from app.jobs import shutdown_shared

        shutdown_shared()  # the long jobs' workers
        if self.lab.store is not None:  # the lab wrote what was pending when it stopped
            self.lab.store.close()


SECRET_FILE = "secret.key"
"""The key students' tokens and teachers' sessions are signed with, in the data folder."""
SECRET_ENV = "DINAMICA_SECRET"
"""An environment variable that gives that key instead (several servers share one)."""
SECRET_BYTES = 32


def app_secret(data_dir=None) -> bytes | None:
    """The key the app signs students' tokens and teachers' session cookies with, kept so that
    a restart signs nobody out: :data:`SECRET_ENV` if set (at least 16 characters), else the
    data folder's :data:`SECRET_FILE` (made on first start, readable by its owner only), else
    None (a random key per process: with a database URL and no data folder).

    Raises:
        ValueError: the variable is shorter than 16 characters, or the file is damaged.
    """
    import os
    import secrets

    given = os.environ.get(SECRET_ENV)
    if given is not None:
        if len(given) < 16:
            raise ValueError(f"{SECRET_ENV} needs at least 16 characters")
        return given.encode("utf-8")
    if data_dir is None:
        return None
    path = Path(data_dir) / SECRET_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:
        key = bytes.fromhex(path.read_text(encoding="ascii").strip())
        if len(key) < 16:
            raise ValueError(f"{path} is damaged: delete it (everyone signs in again)") from None
        return key
    key = secrets.token_bytes(SECRET_BYTES)
    with os.fdopen(fd, "w", encoding="ascii") as f:
        f.write(key.hex() + "\n")
    return key


def build(
    host: str = "127.0.0.1",
    port: int = 8000,
    *,
    lang: str = "pt",
    engine: str = "auto",
    allowed_origins: tuple[str, ...] = (),
    store=None,
    secret: bytes | None = None,
    workers: int = 0,
    data_dir=None,
    database: str | None = None,
    lab_hook: tuple | None = None,
):
    """The lab and the FastAPI app that fronts it; the classroom's work runs in an engine
    process of its own but for its cheap ticks (``engine="auto"``, see
    :class:`app.classroom.Classroom`). ``workers=0``: the lab in this process, on a
    loopback port of its own; ``workers=N``: N lab processes (:mod:`app.lab.workers`, each
    opening the store at ``data_dir`` / ``database`` itself), and the app relays each tab to
    one of them. ``allowed_origins``: other origins whose pages may open the lab's websocket.
    ``store``: an open :class:`app.store.Store` (classes, students, saved work), or None:
    guests only. ``secret``: the signing key (:func:`app_secret`; None: random for this
    process). ``lab_hook``: (function, args): ``function(lab, *args)`` is called in every
    process that serves tabs once its lab is up (benchmarks measure inside with it)."""
    import io

    import uvicorn

    from app.lab.server import create_lab, tune_interpreter
    from app.web.app import create_app

    tune_interpreter()
    resume_link = "/lab/?resume={code}"  # the page below sets the browser's cookie
    if workers:
        from app.lab.workers import WorkerOptions, Workers

        options = WorkerOptions(
            engine=engine,
            data_dir=None if data_dir is None else str(data_dir),
            database=database,
            resume_link=resume_link,
            hook=lab_hook[0] if lab_hook else None,
            hook_args=tuple(lab_hook[1]) if lab_hook else (),
        )
        lab = Workers(workers, options, store=store)
    else:
        # viser prints a banner with the lab's internal port; students open the app's address.
        with contextlib.redirect_stdout(io.StringIO()):
            lab = create_lab("127.0.0.1", 0, engine=engine, store=store)
        lab.resume_link = resume_link
        if lab_hook:
            lab_hook[0](lab, *lab_hook[1])
    app = create_app(
        Settings(lab_url="/lab/", default_lang=lang, allowed_origins=tuple(allowed_origins)),
        store=store,
        secret=secret,
    )
    app.state.lessons = lab.lessons  # one lesson catalogue for the lab and the API
    app.state.lab = lab  # the teacher's room pushes steps and banners, checks watches
    mount_lab(app, lab if workers else lab.port)
    gc.collect()
    gc.freeze()
    # No per-message deflate on the lab's websocket: the messages are mostly float arrays
    # (plots), which compress poorly, and deflating them cost ~15 % of the server's CPU with 30
    # students (bench/lab_load.py).
    config = uvicorn.Config(
        app,
        host=host,
        port=port,
        log_level="warning",
        access_log=False,  # no request lines: a personal link carries a resume code
        ws_per_message_deflate=False,
        ws_max_size=WS_MAX_FRAME,
        timeout_graceful_shutdown=GRACEFUL_SHUTDOWN,
    )
    return lab, uvicorn.Server(config)


def start(
    host: str = "127.0.0.1",
    port: int = 0,
    *,
    lang: str = "pt",
    engine: str = "auto",
    allowed_origins: tuple[str, ...] = (),
    data_dir=None,
    database: str | None = None,
    workers: int = 0,
    lab_hook: tuple | None = None,
) -> Servers:
    """Start everything in background threads (tests, notebooks); ``port=0`` picks a free one.
    ``workers``: lab processes (0: the lab in this process), ``lab_hook``: see :func:`build`.

    Saved work: with ``data_dir`` (the SQLite file ``data_dir/dinamica.sqlite3``) or ``database``
    (a SQLAlchemy URL, e.g. ``postgresql+psycopg://…``) classes and students are kept there;
    with neither, the lab has guests only and saves nothing. The signing key of tokens and
    sessions: :func:`app_secret` (kept in ``data_dir``, so a restart signs nobody out).

    Raises:
        PortInUseError: ``host:port`` cannot be listened on (checked before the lab starts).
        StoreError: the database cannot be used (newer than this code, not a database, …).
    """
    import threading
    import time

    sock = listen(host, port)
    port = sock.getsockname()[1]
    store = None
    try:
        if data_dir is not None or database is not None:
            from app.store import open_store

            store = open_store(database, data_dir)
        lab, server = build(
            host,
            port,
            lang=lang,
            engine=engine,
            allowed_origins=allowed_origins,
            store=store,
            secret=app_secret(data_dir) if store is not None else None,
            workers=workers,
            data_dir=data_dir,
            database=database,
            lab_hook=lab_hook,
        )
    except BaseException:
        sock.close()
        if store is not None:
            store.close()
        raise
    thread = threading.Thread(target=server.run, args=([sock],), name="uvicorn", daemon=True)
    thread.start()
    deadline = time.time() + 20
    while not server.started and time.time() < deadline and thread.is_alive():
        time.sleep(0.02)
    if not server.started:
        server.should_exit = True
        lab.stop()
        sock.close()
        raise RuntimeError(f"the web server did not start on {host}:{port}")
    return Servers(lab, server, thread, host, port)


def _stop_on_sigterm(signum, frame) -> None:
    raise KeyboardInterrupt  # the same way out as Ctrl+C


def serve(
    host: str = "127.0.0.1",
    port: int = 8000,
    *,
    lang: str = "pt",
    allowed_origins: tuple[str, ...] = (),
    data_dir=None,
    database: str | None = None,
    workers: int | None = None,
) -> None:
    """Run until Ctrl+C or SIGTERM, printing the address to open (the README's run command).
    ``workers``: lab processes (default: one per core; 0: the lab in this process).

    The students' work is kept in ``database`` (a SQLAlchemy URL) or else in the SQLite file of
    ``data_dir`` (default: ``dinamica-data/`` in the working directory, created on first start).

    Both stop the same way: open tabs get a websocket close frame, the web server, the lab
    and its engine stop, and the function returns (``python -m app`` exits with 0).
    """
    import signal
    import threading

    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _stop_on_sigterm)
    try:
        if database is None and data_dir is None:
            from app.store import default_data_dir

            data_dir = default_data_dir()
        if workers is None:
            workers = default_workers()
        _serve(
            host,
            port,
            lang=lang,
            allowed_origins=allowed_origins,
            data_dir=data_dir,
            database=database,
            workers=workers,
        )
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def default_workers() -> int:
    """One lab process per core this process may use."""
    import os

    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _serve(
    host: str,
    port: int,
    *,
    lang: str,
    allowed_origins: tuple[str, ...],
    data_dir,
    database,
    workers: int,
) -> None:
    if workers:
        print(
            f"  pt/en: iniciando {workers} processos do laboratório / starting {workers} lab processes…"
        )
        sys.stdout.flush()
    servers = start(
        host,
        port,
        lang=lang,
        allowed_origins=allowed_origins,
        data_dir=data_dir,
        database=database,
        workers=workers,
    )
    try:
        shown = "127.0.0.1" if host in ("0.0.0.0", "::") else host
        print("Dinâmica Lab")
        print(f"  pt: abra http://{shown}:{port}/ no navegador (Ctrl+C para parar)")
        print(f"  en: open http://{shown}:{port}/ in a browser (Ctrl+C to stop)")
        lessons = servers.lab.lessons
        print(f"  pt/en: {len(lessons)} aulas / lessons")
        if servers.lab.store is not None:
            print(f"  pt/en: dados / data: {servers.lab.store.where}")
        for problem in lessons.errors:
            print(f"  aula com erro, não carregada / lesson not loaded: {problem}")
        if host in ("0.0.0.0", "::"):
            print(
                "  pt/en: na rede da sala, use o endereço IP desta máquina / on the classroom network, use this machine's IP address"
            )
        sys.stdout.flush()
        # The web server runs in a thread; this (main) thread waits for Ctrl+C (or SIGTERM) and
        # then stops everything in order (the web server, the lab, its engine process) without
        # a traceback.
        while servers._thread.is_alive():
            servers._thread.join(timeout=0.5)
    except KeyboardInterrupt:
        print("  pt: parando… / en: stopping…")
        sys.stdout.flush()
    finally:
        servers.stop()
