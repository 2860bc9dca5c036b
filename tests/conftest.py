"""What several test modules share: the fake browser tab and its helpers.

No test module imports another (tests/test_lint.py checks it); modules take these by
``from conftest import FakeTab, wait_for`` (pytest puts tests/ on sys.path). The tab speaks
viser 1.1's private wire protocol (subprotocol ``viser-v<version>``; one
``ViewerCameraMessage`` makes viser call ``on_client_connect``).
"""

from __future__ import annotations

import threading
import time

import msgspec
import pytest
import viser
from websockets.sync.client import connect

TIMEOUT = 10.0

# The camera message a browser sends on joining (a dict with its "type", to msgpack-encode).
CAMERA = {
    "type": "ViewerCameraMessage",
    "wxyz": (1.0, 0.0, 0.0, 0.0),
    "position": (0.0, 0.0, 3.0),
    "fov": 1.0,
    "near": 0.01,
    "far": 100.0,
    "image_height": 600,
    "image_width": 800,
    "look_at": (0.0, 0.0, 0.0),
    "up_direction": (0.0, 0.0, 1.0),
}


TAB_CAMERA = dict(
    wxyz=[1.0, 0.0, 0.0, 0.0],
    position=[3.0, 3.0, 3.0],
    fov=1.0,
    near=0.01,
    far=100.0,
    image_height=600,
    image_width=800,
    look_at=[0.0, 0.0, 0.0],
    up_direction=[0.0, 0.0, 1.0],
)
"""The camera a :class:`FakeTab` reports on joining (the fields of a ViewerCameraMessage)."""


def wait_for(predicate, timeout: float = TIMEOUT, what: str = "condition"):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.01)
    raise AssertionError(f"timed out waiting for {what}")


class FakeTab:
    """A websocket client that joins like a browser tab and drains what the server sends."""

    def __init__(self, lab):
        self.ws = connect(
            f"ws://127.0.0.1:{lab.port}",
            subprotocols=[f"viser-v{viser.__version__}"],
            max_size=None,
            open_timeout=TIMEOUT,
        )
        self.received = 0
        self._reader = threading.Thread(target=self._drain, daemon=True)
        self._reader.start()
        self.send("ViewerCameraMessage", **TAB_CAMERA)

    def _drain(self) -> None:
        try:
            for _ in self.ws:
                self.received += 1
        except Exception:
            pass

    def send(self, message_type: str, **fields) -> None:
        self.ws.send(msgspec.msgpack.encode({"type": message_type, **fields}))

    def close(self) -> None:
        self.ws.close()


def tab_opener(lab):
    """(open, tabs): open(robot=None) → (tab, session), a new FakeTab on ``lab`` and its
    server-side session (switched to ``robot`` if given); ``tabs`` lists the tabs to close."""
    tabs = []

    def _open(robot: str | None = None):
        before = set(lab.tabs)
        tab = FakeTab(lab)
        tabs.append(tab)
        (client_id,) = wait_for(lambda: set(lab.tabs) - before, what="a new session")
        session = lab.tabs[client_id]
        wait_for(lambda: session.matrices is not None, what="the session's panel")
        if robot is not None:
            from app.dynamics.library import robot_info

            session.views.header.robot.value = robot_info(robot).title[session.lang]
            assert session.robot == robot
        return tab, session

    return _open, tabs


# ================================================================= databases for the store
STORE_BACKENDS = ("sqlite",)
"""The databases ``store_url`` runs every store test against."""


@pytest.fixture(params=STORE_BACKENDS)
def store_url(request, tmp_path):
    """A SQLAlchemy URL of a fresh, empty database for one test: a SQLite file in the test's
    temp folder, or (``postgresql``) a database of its own on the throw-away server."""
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'store.sqlite3'}"
        return
    raise AssertionError(request.param)
