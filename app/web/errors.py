"""Every refusal is a 4xx with a JSON ``{"detail": "<one clear sentence>"}``, never a 500.

- the engine's errors (:class:`app.dynamics.DynamicsError`, all ``ValueError`` subclasses whose
  message names the link, joint or argument and the condition) → 422 with that message in
  English (``detail``) and Portuguese (``detail_pt``), the error's ``code`` and its ``fields``
  (:func:`engine_error_body`; the JSON API has no language of its own);
- numpy's ``LinAlgError`` (an eigenvalue solver fed numbers near the float range, e.g. an
  inertia entry of 1e308) → 422 saying so;
- request validation (pydantic) → 422, ``detail`` summing up the errors and ``errors`` listing
  each with its location (the input itself is not echoed: it may be 10,000 states);
- a body larger than its endpoint's cap (:class:`BodySizeLimit`; :attr:`Settings.max_body_bytes`,
  :attr:`Settings.max_dynamics_body_bytes`) → 413, before it is read or as soon as a streamed
  body passes it; an invalid Content-Length → 400;
- unknown robot → 404 (raised by :func:`app.web.deps.get_robot`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app.dynamics import DynamicsError
from app.engine_messages import error_text
from app.i18n import both

_SHOWN = 5  # errors summed up in ``detail``


def _where(loc) -> str:
    parts = [str(p) for p in loc if p != "body"]
    return ".".join(parts) if parts else "body"


def _message(error: dict) -> str:
    msg = str(error.get("msg", "invalid"))
    return msg.removeprefix("Value error, ")


def validation_detail(errors) -> tuple[str, list[dict]]:
    """One sentence for ``detail`` and the list of ``{loc, msg, type}`` of pydantic errors."""
    listed = []
    for e in errors:
        if e.get("type") == "json_invalid":  # loc is (body, character offset)
            why = (e.get("ctx") or {}).get("error", "")
            offset = e.get("loc", ("body", "?"))[-1]
            msg = f"not valid JSON at character {offset}" + (f" ({why})" if why else "")
            listed.append({"loc": ["body"], "msg": msg, "type": "json_invalid"})
            continue
        loc = [str(p) for p in e.get("loc", ())]
        listed.append({"loc": loc, "msg": _message(e), "type": e.get("type")})
    said = [f"{_where(e['loc'])}: {e['msg']}" for e in listed[:_SHOWN]]
    more = len(listed) - _SHOWN
    text = "; ".join(said) + (f"; and {more} more" if more > 0 else "")
    return f"invalid request: {text}" if text else "invalid request", listed


def engine_error_body(exc: DynamicsError) -> dict:
    """The 422 body of an engine error: ``{"detail", "detail_pt", "code", "fields"}`` (a
    non-finite number among the fields is written as text, "nan" or "inf": JSON has none)."""
    return {
        "detail": error_text(exc, "en"),
        "detail_pt": error_text(exc, "pt"),
        "code": exc.code,
        "fields": {k: _json_safe(v) for k, v in exc.fields.items()},
    }


def _json_safe(value):
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


async def _engine_error(request: Request, exc: DynamicsError) -> JSONResponse:
    return JSONResponse(status_code=422, content=engine_error_body(exc))


async def _numerical_error(request: Request, exc: np.linalg.LinAlgError) -> JSONResponse:
    return JSONResponse(status_code=422, content={"detail": numerical_detail(exc)})


def numerical_detail(exc: np.linalg.LinAlgError) -> str:
    """The 422 detail for numpy's ``LinAlgError`` (numbers near the float range)."""
    return (
        f"numerical failure ({exc}): the numbers given are too large or too small for double "
        "precision"
    )


async def _validation_error(request: Request, exc: RequestValidationError) -> JSONResponse:
    detail, errors = validation_detail(exc.errors())
    return JSONResponse(status_code=422, content={"detail": detail, "errors": errors})


def add_error_handlers(app: FastAPI) -> None:
    """Install the handlers above on ``app``."""
    app.add_exception_handler(DynamicsError, _engine_error)
    app.add_exception_handler(np.linalg.LinAlgError, _numerical_error)
    app.add_exception_handler(RequestValidationError, _validation_error)


def size_text(n: int) -> str:
    """``16 MiB``, ``64 KiB`` or ``1000 bytes``."""
    for unit, size in (("MiB", 1024 * 1024), ("KiB", 1024)):
        if n >= size and n % (size // 16) == 0:
            return f"{n / size:g} {unit}"
    return f"{n} bytes"


def too_large_detail(cap: int) -> str:
    return both("web_body_too_large", first="en", size=size_text(cap))


class BodySizeLimit:
    """ASGI middleware: a request body larger than its endpoint's cap is refused with 413.

    ``cap(scope)`` gives the cap of a request (or ``max_bytes`` every request's). A
    Content-Length above it is refused before anything is read; a body without one (chunked)
    or one that lies is counted as it streams in through ``receive``, and refused as soon as
    the count passes the cap: the 413 is sent at once with ``Connection: close``, the app is
    told the client went away (its own response, if any, is dropped), and the connection is
    closed, so the rest of the body is never read. An invalid Content-Length is a 400. A
    response sent before the app read the whole body also closes the connection (the server
    would otherwise read the rest to reuse it).
    """

    def __init__(
        self,
        app: ASGIApp,
        max_bytes: int | None = None,
        cap: Callable[[Scope], int] | None = None,
    ) -> None:
        if (max_bytes is None) == (cap is None):
            raise TypeError("give max_bytes or cap")
        self.app = app
        self.cap = cap if cap is not None else (lambda scope: max_bytes)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        cap = self.cap(scope)
        headers = scope.get("headers") or ()
        lengths = {v.strip() for k, v in headers if k.lower() == b"content-length"}
        chunked = any(k.lower() == b"transfer-encoding" for k, _ in headers)
        if lengths:
            if len(lengths) > 1 or not all(v.isdigit() for v in lengths):
                await _refuse(scope, receive, send, 400, both("web_invalid_length", first="en"))
                return
            if int(next(iter(lengths))) > cap:
                await _refuse(scope, receive, send, 413, too_large_detail(cap))
                return
        received = 0
        complete = not chunked and (not lengths or int(next(iter(lengths))) == 0)
        refused = started = False

        async def counting_receive() -> Message:
            nonlocal received, complete, refused
            if refused:
                return {"type": "http.disconnect"}
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > cap:
                    refused = True
                    if not started:
                        await _refuse(scope, receive, send, 413, too_large_detail(cap))
                    return {"type": "http.disconnect"}
                if not message.get("more_body", False):
                    complete = True
            return message

        async def guarded_send(message: Message) -> None:
            nonlocal started
            if refused and not started:  # the 413 is out: what the app says after is dropped
                return
            if message["type"] == "http.response.start":
                started = True
                if not complete:
                    message = {**message, "headers": [*message.get("headers", ()), _CLOSE]}
            await send(message)

        try:
            await self.app(scope, counting_receive, guarded_send)
        except Exception:
            if not refused:
                raise
            # the app failed on the disconnect it was handed; the client has its 413


_CLOSE = (b"connection", b"close")


async def _refuse(scope: Scope, receive: Receive, send: Send, status: int, detail: str) -> None:
    response = JSONResponse(
        status_code=status, content={"detail": detail}, headers={"Connection": "close"}
    )
    await response(scope, receive, send)
