"""``POST /api/robots/{name}/dynamics``: M, both C, G, τ (RNEA), θ̈ (ABA), K, P at a state.

A request of up to 10,000 states is read, checked, computed and turned into its JSON answer
(~30 MB for 10,000 Panda states) by :func:`answer`, a pure function of the robot and the raw
body. A small request (at most :data:`INLINE_NUMBERS` numbers) runs in the server's thread pool;
a larger one in the shared pool of worker processes (:mod:`app.jobs`), so a batch never holds
the interpreter lock of the process that serves the students' lab tabs. One large request per
client address at a time (429 for the next), a bounded queue (503 when full), and at most
:data:`TIMEOUT` s each (503): the cost of one request is bounded.
"""

from __future__ import annotations

import asyncio
import functools
import json

import numpy as np
from fastapi import APIRouter, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import JSONResponse, Response
from pydantic import ValidationError

from app.dynamics import (
    DynamicsError,
    RobotModel,
    aba,
    coriolis_matrix,
    gravity_vector,
    kinetic_energy,
    load_robot,
    mass_matrix,
    potential_energy,
    rnea,
)
from app.jobs import BusyError, shared_pool

from ..deps import RobotDep, RobotName
from ..errors import engine_error_body, numerical_detail, validation_detail
from ..jsonable import result
from ..schemas import DynamicsRequest, DynamicsResponse, LinkEdit

INLINE_NUMBERS = 500
"""A body with at most this many commas (≈ numbers) is computed in the server's own threads."""
TIMEOUT = 30.0
"""s one large request may take in a worker (10,000 Panda states take ~5 s on this machine)."""

router = APIRouter(prefix="/robots", tags=["dynamics"])

FORMS = ("slides", "christoffel")
UNITS = {
    "q": "rad (revolute) or m (prismatic)",
    "qd": "rad/s or m/s",
    "qdd": "rad/s² or m/s²",
    "tau": "N·m (revolute) or N (prismatic)",
    "M": "M_ij: kg·m² (two revolute joints), kg·m (one of each), kg (two prismatic)",
    "C": "C_ij: the unit of M_ij per second (C θ̇ in N·m or N)",
    "G": "N·m (revolute) or N (prismatic)",
    "K": "J",
    "P": "J",
}


def apply_edits(model: RobotModel, edits: list[LinkEdit]) -> tuple[RobotModel, list[str]]:
    """The model with each edit applied in turn (:meth:`RobotModel.replace_body`), and the
    links it changed. An unknown link or an impossible body raises the engine's error."""
    links = []
    for edit in edits:
        model = model.replace_body(edit.link, mass=edit.mass, com=edit.com, inertia=edit.inertia)
        links.append(model.link_names[model.index(edit.link)])
    return model, list(dict.fromkeys(links))


def _states(model: RobotModel, body: DynamicsRequest) -> tuple[dict, int | None]:
    """The request's states, each (n,) or, when any of them is a batch, all (N, n)."""
    given = {"q": body.q, "qd": body.qd, "qdd": body.qdd, "tau": body.tau}
    given = {k: v for k, v in given.items() if v is not None}
    for key, value in given.items():
        if value.shape[-1] != model.n:
            raise DynamicsError(
                "state_joints",
                state=key,
                robot=model.name,
                n=model.n,
                joints=", ".join(model.joint_names),
                got=int(value.shape[-1]),
            )
    sizes = {k: v.shape[0] for k, v in given.items() if v.ndim == 2}
    if len(set(sizes.values())) > 1:
        raise DynamicsError("batch_sizes_differ", states=list(sizes.items()))
    N = next(iter(sizes.values()), None)
    if N is not None:
        given = {k: np.broadcast_to(v, (N, model.n)) for k, v in given.items()}
    given.setdefault("qd", np.zeros_like(given["q"]))
    return given, N


def compute(model: RobotModel, body: DynamicsRequest) -> dict:
    """The answer to a checked request (a dict of JSON values)."""
    x, N = _states(model, body)
    q, qd = x["q"], x["qd"]
    forms = FORMS if body.form is None else (body.form,)
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused by result()
        arm, edited = apply_edits(model, body.edits)
        out = {
            "M": result(mass_matrix(arm, q), "M"),
            "C": {f: result(coriolis_matrix(arm, q, qd, form=f), f"C ({f})") for f in forms},
            "G": result(gravity_vector(arm, q), "G"),
            "tau": result(rnea(arm, q, qd, x["qdd"]), "τ") if "qdd" in x else None,
            "qdd": result(aba(arm, q, qd, x["tau"]), "θ̈") if "tau" in x else None,
            "K": result(kinetic_energy(arm, q, qd), "K"),
            "P": result(potential_energy(arm, q), "P"),
        }
    return {
        "robot": model.name,
        "n": model.n,
        "batch": N,
        "joint_names": list(model.joint_names),
        "edited_links": edited,
        **out,
        "units": UNITS,
    }


def _json(status: int, content: dict) -> tuple[int, bytes]:
    text = json.dumps(content, ensure_ascii=False, allow_nan=False, separators=(",", ":"))
    return status, text.encode()


def answer(model: RobotModel | str, raw: bytes) -> tuple[int, bytes]:
    """(HTTP status, JSON bytes) for a raw request body: 200 with the dynamics, or 422 with
    ``{"detail", "errors"?}`` as the app's error handlers word it. ``model`` may be a library
    robot's name (in a worker process: loaded there once)."""
    if isinstance(model, str):
        model = _library_model(model)
    if not raw.strip():
        return _json(422, {"detail": "invalid request: body: Field required"})
    try:
        data = json.loads(raw)
    except (ValueError, RecursionError) as e:
        where = getattr(e, "pos", "?")
        why = getattr(e, "msg", type(e).__name__)
        return _json(
            422, {"detail": f"invalid request: body: not valid JSON at character {where} ({why})"}
        )
    try:
        body = DynamicsRequest.model_validate(data)
    except ValidationError as e:
        detail, errors = validation_detail(e.errors())
        return _json(422, {"detail": detail, "errors": errors})
    try:
        return _json(200, compute(model, body))
    except DynamicsError as e:
        return _json(422, engine_error_body(e))
    except np.linalg.LinAlgError as e:
        return _json(422, {"detail": numerical_detail(e)})


@functools.lru_cache(maxsize=32)
def _library_model(name: str) -> RobotModel:
    return load_robot(name)


REQUEST_BODY = {
    "requestBody": {
        "required": True,
        "content": {
            "application/json": {"schema": {"$ref": "#/components/schemas/DynamicsRequest"}}
        },
    }
}


def schema_components() -> dict:
    """The request body's schemas for the OpenAPI document (the body is read raw, so FastAPI
    does not list them itself)."""
    schema = DynamicsRequest.model_json_schema(ref_template="#/components/schemas/{model}")
    defs = schema.pop("$defs", {})
    return {"DynamicsRequest": schema, **defs}


@router.post(
    "/{name}/dynamics",
    response_model=DynamicsResponse,
    summary="Dynamics at a state",
    openapi_extra=REQUEST_BODY,
    responses={
        429: {"description": "this client already has a large request running"},
        503: {"description": "the server is busy with other large requests, or it took too long"},
    },
)
async def dynamics(model: RobotDep, name: RobotName, request: Request) -> Response:
    """M(θ), C(θ, θ̇) in both forms (or `form`'s), G(θ), K, P; τ = RNEA(θ, θ̇, θ̈) when `qdd`
    is given; θ̈ = ABA(θ, θ̇, τ) when `tau` is given.

    Each state is one state `(n,)` or a batch `(N, n)`; `qd` defaults to zero. When any of
    them is a batch, a single state among them is repeated and every result is batched
    (M `(N, n, n)`, G `(N, n)`, K `(N,)`, ...); otherwise results are unbatched. `edits`
    change link parameters for this request only. A large batch is computed in a worker
    process: one at a time per client (429), a bounded queue (503)."""
    raw = await request.body()
    if raw.count(b",") <= INLINE_NUMBERS:
        status, data = await run_in_threadpool(answer, model, raw)
    else:
        owner = ("address", request.client.host if request.client else "")
        try:
            future = shared_pool().submit(owner, answer, name, raw)
        except BusyError as e:
            return _busy(429 if e.reason == "owner" else 503, e.text("en"), e.text("pt"))
        try:
            status, data = await asyncio.wait_for(asyncio.wrap_future(future), TIMEOUT)
        except TimeoutError:
            shared_pool().kill()  # the worker would hold the pool for everybody
            return _busy(
                503,
                f"the request took more than {TIMEOUT:g} s and was stopped; send fewer states at once",
                "",
            )
        except Exception:  # the worker died
            return _busy(503, "the computation was interrupted; try again", "")
    return Response(data, status_code=status, media_type="application/json")


def _busy(status: int, detail: str, detail_pt: str) -> JSONResponse:
    content = {"detail": detail} | ({"detail_pt": detail_pt} if detail_pt else {})
    return JSONResponse(status_code=status, content=content, headers={"Retry-After": "5"})
