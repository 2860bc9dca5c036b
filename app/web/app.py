"""The FastAPI app factory: start page, ``/docs`` served offline, and the JSON API under ``/api``."""

from __future__ import annotations

import re
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

import anyio.to_thread
from fastapi import FastAPI
from starlette.requests import Request
from starlette.types import Scope

from app.store import Store

from .errors import BodySizeLimit, add_error_handlers
from .library import RobotLibrary
from .routers import docs, dynamics, inertia, pages, robots, students
from .security import SecurityHeaders, page_policy, policy, relative_path, sha256_source
from .settings import Settings
from .teacher import room as teacher_room

TITLE = "Dinâmica Lab — API"
DESCRIPTION = """\
**pt-BR** — A API do laboratório de dinâmica de manipuladores: os robôs da biblioteca e os seus
parâmetros, M(θ), C(θ, θ̇) (nas formas dos slides e de Christoffel), G(θ), τ por RNEA, θ̈ por
ABA e as energias num estado ou num lote de estados, com edições de elos, e a inércia de
formas simples. Unidades SI; cada resposta traz o seu dicionário `units`.

**English** — The API of the manipulator dynamics lab: the library's robots and their
parameters, M(θ), C(θ, θ̇) (slides' and Christoffel's forms), G(θ), τ by RNEA, θ̈ by ABA and
the energies at one state or a batch of states, with link edits, and the inertia of simple
shapes. SI units; every response carries its `units` dictionary.

Errors: 404 for an unknown robot, 422 for any invalid input (`detail` says why), 413 for a
body that is too large (16 MiB for the dynamics endpoint, 2 MiB for a saved lab state, 64 KiB
for any other).

Students (`/api/classes/{code}/join`, `/api/resume`, `/api/me…`): join a class, come back with
the resume code, save and restore the lab state, record exercise attempts (the server draws the
parameters and gives the verdict); `/api/me…` needs `Authorization: Bearer <token>`, and a token
reaches its own student's records only. Refusals say why in English (`detail`) and Portuguese
(`detail_pt`) with a `code`.
"""

TAGS = [
    {"name": "robots", "description": "Robôs da biblioteca / the library's robots"},
    {"name": "dynamics", "description": "M, C, G, τ, θ̈, K, P num estado / at a state"},
    {"name": "inertia", "description": "Inércia de uma forma / inertia of a shape"},
    {"name": "students", "description": "Turma, estudante, estado e tentativas / a student's work"},
    {"name": "teacher", "description": "A sala do professor / the teacher's room"},
]


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Load the robots once; every request shares the (immutable) models."""
    if getattr(app.state, "library", None) is None:
        names = app.state.settings.robots
        app.state.library = await anyio.to_thread.run_sync(RobotLibrary.load, names)
    yield


def create_app(
    settings: Settings | None = None, *, store: Store | None = None, secret: bytes | None = None
) -> FastAPI:
    """A new app: ``/`` start page, ``/docs`` (offline Swagger UI), ``/api/...`` JSON API.

    Args:
        settings: where the lab is, which robots, ...; default :class:`Settings()`.
        store: the class's records (:func:`app.store.open_store`) the students' routes
            (``/api/classes/{code}/join``, ``/api/resume``, ``/api/me…``) use; None: they
            answer 503.
        secret: the key students' tokens are signed with (≥ 16 bytes, :mod:`app.web.auth`);
            None: a random one drawn now, so tokens end with the process (students resume
            with their resume code after a restart).
    """
    settings = settings or Settings()
    app = FastAPI(
        title=TITLE,
        description=DESCRIPTION,
        version="0.1.0",
        openapi_tags=TAGS,
        docs_url=None,  # FastAPI's /docs and /redoc load their scripts from a CDN
        redoc_url=None,
        lifespan=lifespan,
    )
    app.state.settings = settings
    app.state.library = None
    add_error_handlers(app)
    app.add_middleware(BodySizeLimit, cap=body_cap(settings))
    app.add_middleware(SecurityHeaders, policies=page_policies(app))  # outermost: on every answer
    app.include_router(pages.router)
    app.include_router(docs.router)
    for router in (robots.router, dynamics.router, inertia.router):
        app.include_router(router, prefix="/api")
    students.install(app, store, secret)
    teacher_room.install(app, secret)
    _with_components(app, dynamics.schema_components())
    return app


def _with_components(app: FastAPI, components: dict) -> None:
    """Add schemas to the OpenAPI document (bodies a route reads raw, e.g. the dynamics')."""
    generate = app.openapi

    def openapi() -> dict:
        if app.openapi_schema is None:
            schema = generate()
            schema.setdefault("components", {}).setdefault("schemas", {}).update(components)
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi


_DYNAMICS = re.compile(r"/api/robots/[^/]+/dynamics/?")
_STATE = re.compile(r"/api/me/state/?")
STATE_BODY_BYTES = 2 * 1024 * 1024
"""``PUT /api/me/state``: a lab state with its lesson's attempts (each answer up to 2,000
characters) outgrows 64 KiB; the store keeps up to 2,000,000 characters."""


def body_cap(settings: Settings):
    """``scope → the largest body allowed``: :attr:`Settings.max_dynamics_body_bytes` for
    ``POST /api/robots/{name}/dynamics``, :data:`STATE_BODY_BYTES` for ``PUT /api/me/state``,
    :attr:`Settings.max_body_bytes` for any other."""

    def cap(scope: Scope) -> int:
        path = relative_path(scope)
        if _DYNAMICS.fullmatch(path):
            return settings.max_dynamics_body_bytes
        if _STATE.fullmatch(path):
            return max(STATE_BODY_BYTES, settings.max_body_bytes)
        return settings.max_body_bytes

    return cap


def page_policies(app: FastAPI):
    """``scope → Content-Security-Policy`` for the app's pages: the start page (its one inline
    style, no script), ``/docs`` (its inline script and styles, by hash, from the page the docs
    router renders for this ``root_path``); None (the base policy) for everything else."""
    start = policy(script_src=["'none'"], style_src=["'self'", sha256_source(pages.CSS)])
    docs_policies: dict[str, str] = {}

    def choose(scope: Scope) -> str | None:
        path = relative_path(scope)
        if path == "/":
            return start
        if path == "/docs":
            root = scope.get("root_path", "")
            if root not in docs_policies:
                docs_policies[root] = _docs_policy(app, root)
            return docs_policies[root]
        return None

    return choose


def _docs_policy(app: FastAPI, root: str) -> str:
    """The policy of ``/docs`` rendered with no input from any request but the root path."""
    request = Request(
        {"type": "http", "app": app, "root_path": root, "headers": [], "query_string": b""}
    )
    html = docs.docs(request, app.state.settings).body.decode("utf-8")
    return page_policy(html)
