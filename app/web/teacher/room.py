"""Install the teacher's room on the web app: its session auth, pages and JSON API."""

from __future__ import annotations

from fastapi import FastAPI

from . import api, pages
from .session import TeacherAuth


def install(app: FastAPI, secret: bytes | None) -> None:
    """``app.state.teacher_auth`` (sessions signed with a key from ``secret``; None: a random
    one for this process), the pages under ``/teacher`` and the API under ``/api/teacher``."""
    app.state.teacher_auth = TeacherAuth(secret)
    pages.install(app)
    app.include_router(api.router)
