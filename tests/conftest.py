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
from urllib.parse import urlsplit

import msgspec
import numpy as np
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
def store(store_url):
    """The app's store on the ``store_url`` database (closed after the test); a module with
    its own ``store`` fixture overrides this one."""
    from app.store import open_store

    s = open_store(store_url)
    yield s
    s.close()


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


# ---------------------------------------------------------------------- real browsers
# Playwright driving Debian's Chromium (headless, SwiftShader on a loaded 2-core machine): the
# fixtures and helpers the class and teacher browser tests share. Waits are for states, with
# generous limits; every request to a host other than the loopback is recorded and aborted.
try:
    from playwright import sync_api
except ImportError:  # the browser tests skip themselves
    sync_api = None
CHROMIUM = shutil.which("chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
BROWSER_MARKS = [
    pytest.mark.slow,  # a real browser (Playwright, chromium) and servers
    pytest.mark.skipif(
        sync_api is None, reason="Playwright is not installed (pip install playwright)"
    ),
    pytest.mark.skipif(
        CHROMIUM is None, reason="Debian chromium is not installed (apt-get install chromium)"
    ),
]
VIEWPORT = {"width": 1400, "height": 900}
LOCAL_HOSTS = {"127.0.0.1", "localhost"}
ARTIFACTS = Path(__file__).resolve().parents[1] / "test-artifacts"
PAGE_TIMEOUT = 60.0  # s; SwiftShader on 2 loaded cores is slow, a healthy wait ends in ~1 s
LAB_LANG = "pt"  # the lab's language in the browser tests (the texts the helpers look for)


def page_wait(page, predicate, what: str, timeout: float = PAGE_TIMEOUT):
    """Poll ``predicate`` until it returns something true; fail with ``what`` on timeout.

    Waits with ``page.wait_for_timeout`` (Playwright's sync API runs the page's events only
    while one of its calls is in progress). An array (a pose) counts as found."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if isinstance(value, np.ndarray) or value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}")
        page.wait_for_timeout(50)


def is_local(url: str) -> bool:
    parts = urlsplit(url)
    if parts.scheme in ("data", "blob", "about"):
        return True
    return parts.hostname in LOCAL_HOSTS


class Running:
    """The app on ``data_dir``'s store: :meth:`start` (a new port each time), :meth:`stop`."""

    def __init__(self, data_dir: Path):
        self.data_dir, self.servers = data_dir, None

    def start(self):
        from app.server import start

        assert self.servers is None
        self.servers = start("127.0.0.1", 0, data_dir=self.data_dir)
        return self.servers

    def stop(self) -> None:
        servers, self.servers = self.servers, None
        if servers is not None:
            servers.stop()


@pytest.fixture
def running(tmp_path):
    app = Running(tmp_path)
    yield app
    app.stop()


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


class Pages:
    """``pages()`` → a page in a fresh context (no cookies); what any page asked of a host
    other than the loopback is in :attr:`outside` (and aborted), its uncaught errors in
    :attr:`errors`."""

    def __init__(self, browser):
        self.browser, self.contexts = browser, []
        self.outside: list[str] = []
        self.errors: list[str] = []

    def _guard(self, route) -> None:
        url = route.request.url
        if is_local(url):
            route.continue_()
        else:
            self.outside.append(url)
            route.abort()

    def __call__(self, viewport: dict | None = None, locale: str = "pt-BR"):
        context = self.browser.new_context(
            viewport=viewport or VIEWPORT, locale=locale, service_workers="block"
        )
        context.route("**/*", self._guard)
        self.contexts.append(context)
        page = context.new_page()
        page.set_default_timeout(PAGE_TIMEOUT * 1000)
        page.on("pageerror", lambda e: self.errors.append(str(e)))
        page.on("websocket", lambda ws: None if is_local(ws.url) else self.outside.append(ws.url))
        return page

    def close(self) -> None:
        for context in self.contexts:
            context.close()


@pytest.fixture
def new_page(browser):
    pages = Pages(browser)
    yield pages
    pages.close()


def new_tab(page, lab, go, what: str):
    """Do ``go()`` (open, reload, follow a link) and return the new server-side tab once the
    page has its panel."""
    from app.i18n import t

    before = set(lab.tabs)
    go()
    new = page_wait(page, lambda: set(lab.tabs) - before, f"a new tab on the server ({what})")
    assert len(new) == 1, new
    tab = lab.tabs[new.pop()]
    page_wait(page, lambda: tab.matrices is not None, f"the tab's matrices ({what})")
    page.get_by_text(t("folder_class", LAB_LANG), exact=True).first.wait_for()
    return tab


def settled(page, tab, what: str):
    """Wait until the tab came back to a student by itself (the cookie); return the student."""
    student = page_wait(page, lambda: tab.student, f"the tab back to its student ({what})")
    with tab.lock:  # the tab took the store's answer under its lock: its panel is rebuilt
        pass
    return student


def text_input(page, label: str):
    """viser's text input whose label reads ``label`` (a text input's label does not point at
    its input: the input is found beside it)."""
    row = page.locator("label", has_text=label).first.locator(
        "xpath=ancestor::div[contains(@class, 'mantine-Flex-root')][1]"
    )
    return row.locator("input").first


def type_into(page, label: str, text: str, handle, what: str) -> None:
    """Type ``text`` into the text input ``label``; wait until the server's ``handle`` has it."""
    box = text_input(page, label)
    box.fill(text)
    box.press("Enter")
    page_wait(page, lambda: str(handle.value) == text, what)


def class_folder_open(page) -> None:
    """Open the Class folder if it is folded (it folds once the student is known)."""
    from app.i18n import t

    folder = page.get_by_text(t("folder_class", LAB_LANG), exact=True).first
    folder.wait_for()
    marker = page.get_by_role("link", name="o seu link pessoal")
    if marker.count() and marker.first.is_visible():
        return
    folder.click()
    marker.first.wait_for(state="visible")


def shown(page, text: str):
    """The first element in sight whose text contains ``text``."""
    return page.get_by_text(text, exact=False).locator("visible=true").first


def choose(page, label: str, option: str) -> None:
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def rendered(page, frames: int = 3) -> None:
    """Let the page draw a few animation frames (the WebGL canvas is slow on SwiftShader)."""
    page.evaluate(
        """n => new Promise(done => {
             const tick = k => k <= 0 ? done() : requestAnimationFrame(() => tick(k - 1));
             tick(n);
           })""",
        frames,
    )


def close_webgl_notice(page) -> None:
    """Dismiss viser's "Software WebGL rendering detected" notice (SwiftShader) and wait until
    it is gone, so that a screenshot shows the lab."""
    notice = page.locator(".mantine-Notification-root").filter(has_text="WebGL").first
    try:
        notice.wait_for(state="visible", timeout=10_000)
    except sync_api.TimeoutError:  # a browser with a GPU: no notice
        return
    notice.locator("button").first.click()
    notice.wait_for(state="detached")


def save_screenshot(
    page, name: str, lab: bool = True, min_bytes: int = 20_000, min_colours: int = 200
) -> Path:
    """Save ``test-artifacts/<name>`` and check it is a real, non-blank PNG of the whole
    viewport (``lab``: the viser page, its WebGL notice closed and a few frames drawn first)."""
    import io

    from PIL import Image  # Pillow comes with viser (through imageio)

    if lab:
        close_webgl_notice(page)
        rendered(page)
    ARTIFACTS.mkdir(exist_ok=True)
    path = ARTIFACTS / name
    page.screenshot(path=str(path))
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert len(data) > min_bytes, f"{path} is only {len(data)} bytes"
    size = page.viewport_size
    with Image.open(io.BytesIO(data)) as image:
        assert image.size == (size["width"], size["height"]), image.size
        colours = image.convert("RGB").getcolors(maxcolors=1 << 20)
    assert colours is None or len(colours) > min_colours, f"{path} looks blank ({len(colours)})"
    return path


def a_lesson_to_do(lab):
    """A lesson on the lab's default robot (an edit stays) with exercises, whose setup and
    first step leave the arm paused (the state holds still while it is compared)."""
    for lesson in lab.lessons:
        if (
            lesson.exercises
            and lesson.steps
            and lesson.robot == lab.default_robot
            and not lesson.lab.get("play")
            and not lesson.steps[0].setup.get("play")
        ):
            return lesson
    pytest.fail("no lesson with exercises on the default robot that leaves the arm paused")
