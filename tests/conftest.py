"""What several test modules share: the fake browser tab and its helpers.

No test module imports another (tests/test_lint.py checks it); modules take these by
``from conftest import FakeTab, wait_for`` (pytest puts tests/ on sys.path). The tab speaks
viser 1.1's private wire protocol (subprotocol ``viser-v<version>``; one
``ViewerCameraMessage`` makes viser call ``on_client_connect``).
"""

from __future__ import annotations

import atexit
import contextlib
import glob
import os
import shutil
import socket
import subprocess
import tempfile
import threading
import time
import uuid
from pathlib import Path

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
PG_VERSION_GLOB = "/usr/lib/postgresql/*/bin/initdb"
"""Where Debian's PostgreSQL server programs are (not on PATH)."""


def _postgres_bin() -> Path | None:
    """The newest installed server's bin folder; installs Debian's ``postgresql`` with apt-get
    when none is there and that can be done (root), as .ci/run does."""

    def newest():
        found = sorted(
            (Path(p).parent for p in glob.glob(PG_VERSION_GLOB)),
            key=lambda b: int(b.parent.name) if b.parent.name.isdigit() else 0,
        )
        return found[-1] if found else None

    if newest() is None and shutil.which("apt-get") and os.geteuid() == 0:
        env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
        subprocess.run(["apt-get", "update", "-qq"], env=env, capture_output=True, timeout=300)
        subprocess.run(
            ["apt-get", "install", "-y", "-qq", "postgresql"],
            env=env,
            capture_output=True,
            timeout=600,
        )
    return newest()


class PostgresCluster:
    """A throw-away PostgreSQL server: a cluster in a temp folder (``initdb -A trust``), on a
    free port of 127.0.0.1, its socket in that folder; run as the ``postgres`` user when the
    tests run as root (the server refuses root). :meth:`stop` stops it and removes the folder."""

    def __init__(self, bin_dir: Path):
        self.bin = bin_dir
        self.dir = Path(tempfile.mkdtemp(prefix="dinamica-pg-"))
        self.data = self.dir / "data"
        self.log = self.dir / "log"
        self.as_user: list[str] = []
        if os.geteuid() == 0:
            shutil.chown(self.dir, "postgres")
            self.as_user = ["runuser", "-u", "postgres", "--"]
        with socket.socket() as sock:
            sock.bind(("127.0.0.1", 0))
            self.port = sock.getsockname()[1]
        self.started = False

    def _run(self, *args: str) -> None:
        done = subprocess.run([*self.as_user, *args], capture_output=True, text=True, timeout=120)
        if done.returncode != 0:
            log = self.log.read_text(errors="replace")[-2000:] if self.log.exists() else ""
            raise RuntimeError(f"{' '.join(args)} failed: {done.stdout}{done.stderr}{log}")

    def start(self) -> None:
        self._run(str(self.bin / "initdb"), "-D", str(self.data), "-A", "trust", "-U", "postgres")
        options = (
            f"-p {self.port} -k {self.dir} -c listen_addresses=127.0.0.1 "
            "-c fsync=off -c full_page_writes=off"  # a throw-away cluster: no need to survive a power cut
        )
        self._run(
            str(self.bin / "pg_ctl"),
            *("-D", str(self.data), "-l", str(self.log), "-o", options, "-w", "-t", "60"),
            "start",
        )
        self.started = True

    def url(self, database: str = "postgres") -> str:
        return f"postgresql+psycopg://postgres@127.0.0.1:{self.port}/{database}"

    def execute(self, sql: str) -> None:
        """One statement outside a transaction (CREATE / DROP DATABASE) on ``postgres``."""
        import psycopg

        with psycopg.connect(
            host="127.0.0.1", port=self.port, user="postgres", dbname="postgres", autocommit=True
        ) as conn:
            conn.execute(sql)

    def stop(self) -> None:
        if self.started:
            self.started = False
            with contextlib.suppress(Exception):
                self._run(str(self.bin / "pg_ctl"), "-D", str(self.data), "-m", "immediate", "stop")
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.fixture(scope="session")
def postgres_server():
    """The session's throw-away PostgreSQL server (skipped, with the reason, only where Debian's
    server programs are missing and cannot be installed)."""
    bin_dir = _postgres_bin()
    if bin_dir is None:
        pytest.skip(
            f"PostgreSQL's server is not installed ({PG_VERSION_GLOB}) and apt-get could not "
            "install it: apt-get install postgresql"
        )
    cluster = PostgresCluster(bin_dir)
    atexit.register(cluster.stop)  # a backstop: pytest killed between start and teardown
    try:
        cluster.start()
        cluster.execute("CREATE DATABASE dinamica_test")
        yield cluster
    finally:
        cluster.stop()
        atexit.unregister(cluster.stop)


@pytest.fixture(scope="session")
def postgres_url(postgres_server):
    """``postgresql+psycopg://postgres@127.0.0.1:PORT/dinamica_test`` on the session's server."""
    return postgres_server.url("dinamica_test")


STORE_BACKENDS = ("sqlite", pytest.param("postgresql", marks=pytest.mark.slow))
"""The databases ``store_url`` runs every store test against (PostgreSQL starts a server)."""


@pytest.fixture(params=STORE_BACKENDS)
def store_url(request, tmp_path):
    """A SQLAlchemy URL of a fresh, empty database for one test: a SQLite file in the test's
    temp folder, or (``postgresql``) a database of its own on the throw-away server, dropped
    after the test."""
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'store.sqlite3'}"
        return
    server = request.getfixturevalue("postgres_server")
    name = f"t_{uuid.uuid4().hex}"
    server.execute(f"CREATE DATABASE {name}")
    try:
        yield server.url(name)
    finally:
        server.execute(f"DROP DATABASE {name} WITH (FORCE)")


@pytest.fixture
def raw(store_url):
    """A plain SQLAlchemy engine on the ``store_url`` database: a test's own route to the rows
    (not the store's code)."""
    import sqlalchemy as sa

    engine = sa.create_engine(store_url)
    yield engine
    engine.dispose()


def rows(raw, sql: str, **params) -> list[tuple]:
    """The rows of ``sql`` on the ``raw`` engine, as tuples."""
    import sqlalchemy as sa

    with raw.connect() as conn:
        return [tuple(r) for r in conn.execute(sa.text(sql), params)]
