"""The web app's settings: one class, passed to :func:`app.web.create_app`."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

MAX_BODY_BYTES = 64 * 1024
"""Every request but the dynamics endpoint: the largest legal inertia request (a 3×3 tensor, a
3×3 rotation, com and rpy) is under 2 kB even pretty-printed."""

MAX_DYNAMICS_BODY_BYTES = 16 * 1024 * 1024
"""The dynamics endpoint: its largest legal request is 10,000 states (``MAX_STATES``) of the
library's widest robot (panda, 7 joints) in four arrays (q, qd, qdd, tau) = 280,000 numbers;
as JSON text at most 24 characters a number plus ", " (``-1.2345678901234567e-100``) that is
7.0 MiB, 8.0 MiB pretty-printed (``indent=1``), plus 64 link edits (under 50 kB): 16 MiB leaves
twice that. A batch of the schema's 64 joints is larger and refused with 413 (a library robot
has at most 7 joints; the engine refuses any other width anyway)."""


class Settings(BaseModel):
    """What the FastAPI app needs to know about where it runs.

    Attributes:
        lab_url: where the viser lab is served (another server or a mounted path); the start
            page links it and does nothing else with it.
        robots: the robots the API offers, by library name; None offers the whole library
            (:func:`app.dynamics.robot_names`, extras included when installed).
        default_lang: the start page's language when the address has no ``?lang=``.
        max_body_bytes: the largest body of any request but the dynamics endpoint (inertia,
            pages, ...): larger is refused with 413, before it is read when Content-Length
            says so, as soon as the count passes it while a (chunked) body streams in.
        max_dynamics_body_bytes: the same for ``POST /api/robots/{name}/dynamics``.
        allowed_origins: origins (``http://host:port``) besides this server's own whose pages
            may open the lab's websocket (``/lab/ws``).
        ws_connections_per_second, ws_connection_burst: new lab websockets per second per
            client address (a token bucket that saves up to the burst); more are refused (429).
        ws_tabs_per_address: open lab websockets per client address (a classroom NAT may put
            a whole class behind one address); more are refused (429).
        ws_limit_loopback: apply the two limits above to loopback clients too. Off by default:
            they are programs on this machine (benchmarks, a reverse proxy that does not pass
            ``X-Forwarded-For``, which would otherwise put the whole class in one bucket).
        ws_flushes_per_second: the relay forwards a tab's GUI updates and camera poses,
            coalesced, at most this often.
        ws_frames_per_second, ws_bytes_per_second: a tab's websocket is read no faster than
            this, sustained (faster senders are slowed by TCP back-pressure).
        swagger_ui: serve Swagger UI at ``/docs`` from the installed ``swagger_ui_bundle``
            package; False (or the package missing) serves a self-contained page instead.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    lab_url: str = "/lab/"
    robots: tuple[str, ...] | None = None
    default_lang: Literal["pt", "en"] = "pt"
    max_body_bytes: int = Field(default=MAX_BODY_BYTES, gt=0)
    max_dynamics_body_bytes: int = Field(default=MAX_DYNAMICS_BODY_BYTES, gt=0)
    allowed_origins: tuple[str, ...] = ()
    ws_connections_per_second: float = Field(default=5.0, gt=0)
    ws_connection_burst: int = Field(default=20, ge=1)
    ws_tabs_per_address: int = Field(default=100, ge=1)
    ws_limit_loopback: bool = False
    ws_flushes_per_second: float = Field(default=60.0, gt=0)
    ws_frames_per_second: float = Field(default=600.0, gt=0)
    ws_bytes_per_second: float = Field(default=4 * 1024 * 1024, gt=0)
    swagger_ui: bool = True
