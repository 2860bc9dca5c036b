"""The web layer's defences in a real browser (Playwright driving Debian's Chromium, headless).

- The lab renders with its Content-Security-Policy enforced (its panels and scene appear, no
  ``securitypolicyviolation`` in the page or its workers, no page error), and so do the start
  page (its inline style applies) and ``/docs`` (Swagger UI runs a request).
- ``/lab/client?websocket=ws://127.0.0.1:OTHER/`` never reaches OTHER, a tiny websocket server
  that counts connections: the app redirects the page to its own relay and the lab connects
  there; and viser's page served *with* the foreign address (the redirect bypassed) is stopped
  by the policy alone (``connect-src 'self'``).

One server for the module (``app.server.start`` on 127.0.0.1, a free port), one headless
Chromium. Skipped where Playwright or ``chromium`` is missing, like ``tests/test_browser.py``.
"""

from __future__ import annotations

import socket
import threading

import pytest
from conftest import BROWSER_MARKS
from conftest import page_wait as wait_for

from app.server import viser_client_html
from app.web.security import viser_client_policy

pytestmark = BROWSER_MARKS
TIMEOUT = 30.0  # seconds; SwiftShader on 2 cores is slow, a healthy wait ends in ~1 s

# Collects the page's CSP violations (document and workers report to their own global).
VIOLATIONS = """
(() => {
  const seen = (self.__csp = self.__csp || []);
  self.addEventListener('securitypolicyviolation', e =>
    seen.push({directive: e.violatedDirective, blocked: e.blockedURI, line: e.lineNumber}));
})();
"""


@pytest.fixture(scope="module")
def servers():
    from app.server import start

    servers = start("127.0.0.1", 0)
    yield servers
    servers.stop()


class Watched:
    """A page in a fresh context, with what it did recorded: requests, websockets, page
    errors, console messages (its workers' too) that speak of the Content Security Policy."""

    def __init__(self, browser):
        self.context = browser.new_context(
            viewport={"width": 1200, "height": 800}, service_workers="block"
        )
        self.context.add_init_script(VIOLATIONS)
        self.page = self.context.new_page()
        self.page.set_default_timeout(TIMEOUT * 1000)
        self.requests: list[str] = []
        self.responses: list = []
        self.sockets: list[str] = []
        self.errors: list[str] = []
        self.csp_console: list[str] = []
        self.logs: list[str] = []
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("response", self.responses.append)
        self.page.on("websocket", lambda ws: self.sockets.append(ws.url))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("console", self._console)
        self.page.on("worker", lambda w: w.on("console", self._console))

    def _console(self, message) -> None:
        self.logs.append(message.text)
        if "Content Security Policy" in message.text:
            self.csp_console.append(message.text)

    def violations(self) -> list:
        return self.page.evaluate("() => self.__csp || []")

    def close(self) -> None:
        self.context.close()


@pytest.fixture
def watched(browser):
    opened = []

    def _new() -> Watched:
        opened.append(Watched(browser))
        return opened[-1]

    yield _new
    for w in opened:
        w.close()


def open_lab(w: Watched, servers, path: str = "lab/"):
    """Go to ``path``; return the tab's session once its M panel and arm frames are shown."""
    lab, page = servers.lab, w.page
    before = set(lab.tabs)
    response = page.goto(servers.url + path)
    new = wait_for(page, lambda: set(lab.tabs) - before, "a new session on the server")
    session = lab.tabs[new.pop()]
    wait_for(page, lambda: session.matrices is not None, "the session's matrices")
    page.wait_for_selector('[data-m="M"][data-ij="0,0"]')
    wait_for(
        page,
        lambda: page.evaluate(
            "() => Object.keys(window.__viserSceneTree?.getState?.() ?? {})"
            ".some(n => n.endsWith('/axes'))"
        ),
        "the arm's frames in the scene",
    )
    return session, response


def frames_drawn(page, n: int = 3) -> None:
    page.evaluate(
        """n => new Promise(done => {
             const tick = k => k <= 0 ? done() : requestAnimationFrame(() => tick(k - 1));
             tick(n);
           })""",
        n,
    )


def test_the_lab_renders_with_its_policy_enforced(servers, watched):
    w = watched()
    session, response = open_lab(w, servers)  # /lab/: its script sends the page on
    assert "script-src 'self' 'sha256-" in response.headers["content-security-policy"]
    (client,) = [r for r in w.responses if "/lab/client?" in r.url and r.status == 200]
    csp = client.headers["content-security-policy"]
    assert csp == viser_client_policy(viser_client_html())
    assert "connect-src 'self' data: blob:" in csp and "'wasm-unsafe-eval'" in csp
    frames_drawn(w.page)
    canvas = w.page.locator("canvas").first.bounding_box()
    assert canvas and canvas["width"] > 100 and canvas["height"] > 100
    assert any("Connected!" in m for m in w.logs), w.logs[-10:]
    assert w.violations() == []
    assert w.csp_console == []
    assert w.errors == []


def test_the_start_page_and_the_docs_render_with_their_policies(servers, watched):
    w = watched()
    response = w.page.goto(servers.url)
    assert "script-src 'none'" in response.headers["content-security-policy"]
    background = w.page.evaluate(
        "() => getComputedStyle(document.querySelector('header')).backgroundColor"
    )
    assert background == "rgb(31, 58, 95)"  # the inline style applied
    response = w.page.goto(servers.url + "docs")
    assert "sha256-" in response.headers["content-security-policy"]
    w.page.locator(".opblock").first.wait_for()
    assert w.page.locator(".opblock").count() >= 4
    # Swagger UI runs a request (connect-src 'self')
    get_robots = w.page.locator(".opblock-get").filter(has_text="/api/robots").first
    get_robots.locator(".opblock-summary").click()
    get_robots.get_by_role("button", name="Execute").click()
    get_robots.locator(".responses-table.live-responses-table .response-col_status").filter(
        has_text="200"
    ).first.wait_for()
    assert w.violations() == []
    assert w.csp_console == []
    assert w.errors == []


class _CountingSocket(socket.socket):
    accepted = 0

    def accept(self):
        connection = super().accept()
        self.accepted += 1
        return connection


class CountingServer:
    """A websocket server on 127.0.0.1 (free port) that counts every TCP connection and
    every websocket handshake; it never reaches the lab."""

    def __init__(self) -> None:
        from websockets.sync.server import serve

        self.handshakes = 0

        def process_request(connection, request):
            self.handshakes += 1

        self.sock = _CountingSocket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen()
        self.port = self.sock.getsockname()[1]
        self.server = serve(lambda ws: ws.close(), sock=self.sock, process_request=process_request)
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()

    @property
    def connections(self) -> int:
        return self.sock.accepted

    def reset(self) -> None:
        self.sock.accepted = self.handshakes = 0

    def stop(self) -> None:
        self.server.shutdown()
        self.thread.join(timeout=5)


@pytest.fixture
def other():
    server = CountingServer()
    yield server
    server.stop()


def test_a_foreign_websocket_parameter_never_connects(servers, watched, other):
    # the counting server works: a websocket client does reach it
    from websockets.sync.client import connect

    with connect(f"ws://127.0.0.1:{other.port}/", open_timeout=5):
        pass
    assert other.connections == 1 and other.handshakes == 1
    other.reset()

    w = watched()
    session, response = open_lab(w, servers, f"lab/client?websocket=ws://127.0.0.1:{other.port}/")
    assert response.request.redirected_from is not None  # the app redirected the page
    assert response.request.redirected_from.url.endswith(f"127.0.0.1:{other.port}/")
    assert session.client_id in servers.lab.tabs  # connected to its own relay
    assert any(f"127.0.0.1:{servers.port}/lab/ws" in url for url in w.sockets), w.sockets
    assert other.connections == 0 and other.handshakes == 0
    said = [u for u in w.requests + w.sockets if f":{other.port}" in u.split("?")[0]]
    assert said == [], said
    assert w.errors == []


def test_the_policy_alone_keeps_the_page_off_a_foreign_server(servers, watched, other):
    """viser's page served as if for ``?websocket=ws://127.0.0.1:OTHER/`` (the app's redirect
    bypassed by the browser's own route): without a policy it connects to OTHER; with the
    app's policy (``connect-src 'self'``) it tries and never reaches it."""
    page_bytes = viser_client_html().read_bytes()
    target = f"{servers.url}lab/client?websocket=ws://127.0.0.1:{other.port}/"
    foreign = f"ws://127.0.0.1:{other.port}/"

    def serve_page(w: Watched, headers: dict) -> None:
        def fulfil(route) -> None:
            route.fulfill(status=200, body=page_bytes, headers=headers)

        w.context.route(lambda url: f"websocket=ws://127.0.0.1:{other.port}" in url, fulfil)
        w.page.goto(target)

    # the control: no policy, and the page does connect to whatever ?websocket= names
    bare = watched()
    serve_page(bare, {"content-type": "text/html"})
    wait_for(bare.page, lambda: other.connections > 0, "the page without a policy to connect")
    wait_for(bare.page, lambda: foreign in bare.sockets, "the page's own record of that socket")
    bare.close()
    other.reset()

    w = watched()
    serve_page(
        w,
        {
            "content-type": "text/html",
            "content-security-policy": viser_client_policy(viser_client_html()),
        },
    )
    wait_for(
        w.page,
        lambda: any(f"Connecting to: {foreign}" in m for m in w.logs),
        "the page to try the foreign address",
    )
    wait_for(
        w.page,
        lambda: any("websocket is not connected" in m for m in w.logs),
        "the page to go on without a connection",
    )
    assert other.connections == 0 and other.handshakes == 0
    assert w.sockets == []  # the browser opened no websocket at all
