"""One student cannot hurt the class: the web layer's defences, observed on real servers.

- Bodies are capped while they stream: a 300 MB chunked POST is refused with 413 after about
  the endpoint's cap was read, in under a second and with the server's peak RSS hardly
  moving (a uvicorn server in a subprocess of its own, so its /proc numbers are its own); a
  Content-Length above the cap is refused before a byte of body is sent; the largest legal
  dynamics request still works.
- Security headers (a Content-Security-Policy per page, nosniff, referrer, frame options) on
  pages, the lab, the docs, the API and error answers; every inline script and style of a
  page is allowed by its own policy's hashes.
- ``/lab/client`` is served only with this server's own relay as ``?websocket=``.
- The relay: foreign Origins refused, same-origin accepted, per-address limits refuse a burst
  (small limits configured), GUI updates coalesced (a flood of slider updates: far fewer
  callbacks, the last value wins), reading bounded, bad frames dropped and logged once.
- SIGTERM stops ``python -m app`` like Ctrl+C (tabs get a close frame, exit 0 within 3 s),
  and a new server binds the same port at once.

Every server binds 127.0.0.1 on a free port and is stopped by its fixture.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from urllib.parse import urlencode

import httpx
import msgspec.msgpack
import numpy as np
import pytest
import uvicorn
import viser
from conftest import CAMERA, wait_for
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import connect

from app.server import PortInUseError, listen, mount_lab, viser_client_html
from app.web import Settings, create_app
from app.web.coalesce import InputCoalescer
from app.web.security import inline_hashes, origin_refusal, viser_client_hashes

REPO = Path(__file__).resolve().parents[1]
SUBPROTOCOL = f"viser-v{viser.__version__}"
CAMERA_FRAME = msgspec.msgpack.encode(CAMERA)
MiB = 1024 * 1024


# ================================================================= a server in a subprocess
API_SERVER = """
import sys, uvicorn
from app.server import listen
from app.web import Settings, create_app
sock = listen("127.0.0.1", 0)
print(sock.getsockname()[1], flush=True)
app = create_app(Settings(robots=("planar_2r", "panda")))
uvicorn.Server(uvicorn.Config(app, log_level="warning")).run(sockets=[sock])
"""


@pytest.fixture(scope="module")
def api_server():
    """(port, pid) of the web app (no lab) served by uvicorn in a process of its own."""
    proc = subprocess.Popen(
        [sys.executable, "-c", API_SERVER],
        cwd=REPO,
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(REPO)},
    )
    try:
        port = int(proc.stdout.readline())

        def up():
            with contextlib.suppress(httpx.HTTPError):
                return httpx.get(f"http://127.0.0.1:{port}/api/robots", timeout=2).status_code
            return None

        wait_for(up, 60, "the API server")
        yield port, proc.pid
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def peak_rss(pid: int) -> int:
    """The process's peak resident set (VmHWM), bytes."""
    text = Path(f"/proc/{pid}/status").read_text()
    return int(re.search(r"VmHWM:\s+(\d+) kB", text).group(1)) * 1024


def reset_peak_rss(pid: int) -> None:
    Path(f"/proc/{pid}/clear_refs").write_text("5")  # the peak is now the current RSS


def read_response(data: bytes) -> tuple[int, dict, bytes]:
    head, _, rest = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    status = int(lines[0].split()[1])
    headers = {k.strip().lower(): v.strip() for k, v in (ln.split(":", 1) for ln in lines[1:])}
    return status, headers, rest[: int(headers.get("content-length", len(rest)))]


def post_streaming(port: int, path: str, head: str, total: int, chunked: bool):
    """Send ``head`` then up to ``total`` bytes of body (chunked or raw) while a reader thread
    waits for the answer; stop sending when it came or the server closed.
    Returns (status, headers, body, bytes of body sent, seconds until the answer)."""
    sock = socket.create_connection(("127.0.0.1", port), timeout=10)
    got = bytearray()
    answered = threading.Event()

    def read() -> None:
        try:
            while True:
                data = sock.recv(65536)
                if not data:
                    break
                got.extend(data)
                if b"\r\n\r\n" in got:
                    answered.set()
        except OSError:
            pass
        finally:
            answered.set()

    reader = threading.Thread(target=read, daemon=True)
    size = 64 * 1024
    piece = (f"{size:x}\r\n".encode() + b" " * size + b"\r\n") if chunked else b" " * size
    sent = 0
    t0 = time.monotonic()
    try:
        sock.sendall(head.encode("latin-1"))
        reader.start()
        while sent < total and not answered.is_set():
            sock.sendall(piece)
            sent += size
    except OSError:  # the server closed the connection: it is not reading any more
        pass
    answered.wait(10)
    elapsed = time.monotonic() - t0
    reader.join(5)
    sock.close()
    assert got, "no answer at all"
    return (*read_response(bytes(got)), sent, elapsed)


@pytest.mark.parametrize(
    ("path", "cap"),
    [("/api/robots/panda/dynamics", 16 * MiB), ("/api/inertia", 64 * 1024)],
)
@pytest.mark.slow
def test_a_300_MB_chunked_body_is_refused_once_past_the_cap(api_server, path, cap):
    port, pid = api_server
    reset_peak_rss(pid)
    before = peak_rss(pid)
    head = (
        f"POST {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
        "Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n"
    )
    status, headers, body, sent, elapsed = post_streaming(port, path, head, 300 * MiB, True)
    grew = peak_rss(pid) - before
    assert status == 413, body
    detail = json.loads(body)["detail"]
    assert "too large" in detail and "grande demais" in detail
    assert ("16 MiB" if cap > MiB else "64 KiB") in detail
    assert headers.get("connection") == "close"
    assert "content-security-policy" in headers
    # refused after about the cap was read: the client still had ~300 MB to send
    assert cap < sent < cap + 24 * MiB, sent
    assert elapsed <= 1.0, elapsed
    assert grew <= 50 * MiB, f"server peak RSS grew {grew / MiB:.0f} MB"


@pytest.mark.slow
def test_a_large_content_length_is_refused_before_the_body_is_sent(api_server):
    port, pid = api_server
    for path, cap in (("/api/robots/panda/dynamics", "16 MiB"), ("/api/inertia", "64 KiB")):
        head = (
            f"POST {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            f"Content-Type: application/json\r\nContent-Length: {300 * MiB}\r\n\r\n"
        )
        status, headers, body, sent, elapsed = post_streaming(port, path, head, 0, False)
        assert status == 413 and cap in json.loads(body)["detail"]
        assert sent == 0 and elapsed < 1.0
        assert headers.get("connection") == "close"
    # just past the cap (the body is sent whole) is refused; the cap itself is not
    small = {"shape": {"kind": "sphere", "radius": 0.1}, "mass": 1.0}
    text = json.dumps(small)
    for pad, expected in ((64 * 1024 - len(text), 200), (64 * 1024 - len(text) + 1, 413)):
        r = httpx.post(
            f"http://127.0.0.1:{port}/api/inertia",
            content=text + " " * pad,
            headers={"content-type": "application/json"},
            timeout=10,
        )
        assert r.status_code == expected, r.text


def test_an_invalid_content_length_is_400_with_a_detail():
    from fastapi.testclient import TestClient

    with TestClient(create_app(Settings(robots=("planar_2r",)))) as c:
        for value in ("12abc", "-1", ""):
            r = c.post("/api/inertia", content=b"{}", headers={"content-length": value})
            assert r.status_code == 400, (value, r.text)
            assert "Content-Length" in r.json()["detail"]


@pytest.mark.slow
def test_the_largest_legal_dynamics_request_still_works(api_server):
    """10,000 states of the panda (the widest library robot) in four arrays: ~6 MB of JSON."""
    port, _ = api_server
    rng = np.random.default_rng(3)
    body = {k: rng.uniform(-1, 1, size=(10_000, 7)).tolist() for k in ("q", "qd", "qdd", "tau")}
    body["form"] = "slides"  # one C: the answer is big enough (~20 MB)
    text = json.dumps(body)
    assert 4 * MiB < len(text) < 16 * MiB
    r = httpx.post(
        f"http://127.0.0.1:{port}/api/robots/panda/dynamics",
        content=text,
        headers={"content-type": "application/json"},
        timeout=120,
    )
    assert r.status_code == 200, r.text[:500]
    out = r.json()
    assert out["batch"] == 10_000 and np.shape(out["M"]) == (10_000, 7, 7)


# ================================================================= app + relays in a thread
class Web:
    """The web app with the lab's pages and relays (``/lab``, and ``/limited``, ``/tabs``,
    ``/slow`` with small limits) in front of a bare viser server with one slider."""

    def __init__(self) -> None:
        self.lab = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
        self.slider = self.lab.gui.add_slider("s", min=0.0, max=1.0, step=1e-9, initial_value=0)
        self.updates: list[float] = []
        self.slider.on_update(lambda _: self.updates.append(self.slider.value))
        self.connected = 0
        self.lab.on_client_connect(lambda _: setattr(self, "connected", self.connected + 1))
        self.app = create_app(
            Settings(robots=("planar_2r",), allowed_origins=("http://lesson.example:8080",))
        )
        lab_port = self.lab.get_port()
        fast = {
            "ws_frames_per_second": 1e6,
            "ws_bytes_per_second": 1e12,
            "allowed_origins": ("http://lesson.example:8080",),
        }
        mount_lab(self.app, lab_port, settings=Settings(**fast))
        mount_lab(
            self.app,
            lab_port,
            "/limited",
            Settings(ws_connections_per_second=0.5, ws_connection_burst=3, ws_limit_loopback=True),
        )
        mount_lab(
            self.app,
            lab_port,
            "/tabs",
            Settings(ws_connection_burst=100, ws_tabs_per_address=2, ws_limit_loopback=True),
        )
        mount_lab(self.app, lab_port, "/slow", Settings(ws_frames_per_second=200))
        sock = listen("127.0.0.1", 0)
        self.port = sock.getsockname()[1]
        self.server = uvicorn.Server(uvicorn.Config(self.app, log_level="warning"))
        self.thread = threading.Thread(target=self.server.run, args=([sock],), daemon=True)
        self.thread.start()
        wait_for(lambda: self.server.started, 20, "the web server")

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def tab(self, prefix: str = "/lab", origin: str | None = "same", **kw):
        headers = {}
        if origin == "same":
            headers["Origin"] = self.url
        elif origin is not None:
            headers["Origin"] = origin
        return connect(
            f"ws://127.0.0.1:{self.port}{prefix}/ws",
            subprotocols=[SUBPROTOCOL],
            additional_headers=headers,
            open_timeout=10,
            max_size=None,
            **kw,
        )

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)
        self.lab.stop()


@pytest.fixture(scope="module")
def web():
    w = Web()
    yield w
    w.stop()


def joined(web: Web, ws) -> None:
    """Send the camera (a viser client's first message) and wait until the lab has the tab."""
    before = set(web.lab.get_clients())
    ws.send(CAMERA_FRAME)
    ws.recv(timeout=10)  # the lab talks back through the relay
    wait_for(lambda: set(web.lab.get_clients()) - before, 20, "the lab to see the tab")


# ----------------------------------------------------------------- security headers
HEADERS = {
    "x-content-type-options": "nosniff",
    "referrer-policy": "same-origin",
    "x-frame-options": "SAMEORIGIN",
}
BASE_DIRECTIVES = (
    "default-src 'self'",
    "connect-src 'self'",
    "frame-ancestors 'self'",
    "base-uri 'self'",
    "form-action 'self'",
    "object-src 'none'",
)


def directives(csp: str) -> dict[str, list[str]]:
    out = {}
    for part in csp.split(";"):
        name, *sources = part.split()
        out[name] = sources
    return out


@pytest.mark.slow
def test_security_headers_on_every_answer(web):
    own = f"ws://127.0.0.1:{web.port}/lab/ws"
    answers = {
        "/": httpx.get(web.url + "/"),
        "/lab/": httpx.get(web.url + "/lab/"),
        "/lab/client": httpx.get(web.url + "/lab/client", params={"websocket": own}),
        "/lab/client (redirect)": httpx.get(web.url + "/lab/client"),
        "/docs": httpx.get(web.url + "/docs"),
        "/docs/assets/swagger-ui.css": httpx.get(web.url + "/docs/assets/swagger-ui.css"),
        "/openapi.json": httpx.get(web.url + "/openapi.json"),
        "/api/robots": httpx.get(web.url + "/api/robots"),
        "404": httpx.get(web.url + "/api/robots/r2d2"),
        "404 (no route)": httpx.get(web.url + "/nothing/here"),
        "405": httpx.delete(web.url + "/api/robots"),
        "422": httpx.post(web.url + "/api/robots/planar_2r/dynamics", json={"q": "x"}),
        "413": httpx.post(web.url + "/api/inertia", content=b" " * (65 * 1024)),
    }
    expected = {"404": 404, "404 (no route)": 404, "405": 405, "422": 422, "413": 413}
    expected["/lab/client (redirect)"] = 303
    for what, r in answers.items():
        assert r.status_code == expected.get(what, 200), (what, r.status_code, r.text[:200])
        for name, value in HEADERS.items():
            assert r.headers.get(name) == value, (what, name, r.headers.get(name))
        csp = r.headers.get("content-security-policy", "")
        for directive in BASE_DIRECTIVES:
            name, source = directive.split()
            assert source in directives(csp).get(name, []), (what, directive, csp)
        if r.status_code >= 400:
            assert r.json()["detail"], what
    # no page but viser's may run string code, none may run inline code it was not given
    for what, r in answers.items():
        script = directives(r.headers["content-security-policy"]).get("script-src", [])
        assert "'unsafe-inline'" not in script, what
        assert ("'unsafe-eval'" in script) == (what == "/lab/client"), what
    assert directives(answers["/"].headers["content-security-policy"])["script-src"] == ["'none'"]


@pytest.mark.slow
def test_every_inline_script_and_style_is_allowed_by_its_pages_policy(web):
    own = f"ws://127.0.0.1:{web.port}/lab/ws"
    for path, params in (("/", {}), ("/?lang=en", {}), ("/lab/", {}), ("/docs", {})):
        r = httpx.get(web.url + path, params=params)
        scripts, styles = inline_hashes(r.text)
        policy = directives(r.headers["content-security-policy"])
        assert set(scripts) <= set(policy.get("script-src", [])), path
        assert set(styles) <= set(policy.get("style-src", [])), path
        assert scripts or styles, path  # there was something to check
    r = httpx.get(web.url + "/lab/client", params={"websocket": own})
    script_src = directives(r.headers["content-security-policy"])["script-src"]
    outer, _ = inline_hashes(r.text)
    extracted, _ = viser_client_hashes(viser_client_html())
    assert len(extracted) == 2 and set(outer) < set(extracted)  # the page's and the code's
    assert set(extracted) <= set(script_src)
    assert "'wasm-unsafe-eval'" in script_src


@pytest.mark.slow
def test_the_lab_client_is_served_only_with_its_own_relay(web):
    own = f"ws://127.0.0.1:{web.port}/lab/ws"
    right = "/lab/client?" + urlencode({"websocket": own})
    for query in (
        {},
        {"websocket": "ws://127.0.0.1:9/"},
        {"websocket": "ws://evil.example/lab/ws"},
        {"websocket": f"ws://127.0.0.1:{web.port}/lab/ws/../other"},
        {"websocket": own, "playbackPath": "/x.viser"},
    ):
        r = httpx.get(web.url + "/lab/client", params=query)
        assert r.status_code == 303 and r.headers["location"] == right, (query, r.headers)
        assert "evil" not in r.text and b"<script" not in r.content
    # two websocket parameters (viser's page takes the first): redirected too
    r = httpx.get(f"{web.url}/lab/client?websocket={own}&websocket=ws://evil.example/")
    assert r.status_code == 303 and r.headers["location"] == right
    # other parameters are kept; wss:// (behind a TLS proxy) is this relay too
    r = httpx.get(web.url + "/lab/client", params={"websocket": "ws://x/", "darkMode": ""})
    assert r.headers["location"] == right + "&darkMode="
    wss = "wss" + own.removeprefix("ws")
    for good in (own, wss):
        r = httpx.get(web.url + "/lab/client", params={"websocket": good})
        assert r.status_code == 200 and r.content == viser_client_html().read_bytes()
    # the Host the browser used decides: through "localhost" the relay is ws://localhost:P/
    r = httpx.get(f"http://localhost:{web.port}/lab/client", params={"websocket": own})
    assert r.status_code == 303
    assert r.headers["location"] == "/lab/client?" + urlencode(
        {"websocket": f"ws://localhost:{web.port}/lab/ws"}
    )


# ----------------------------------------------------------------- Origin
@pytest.mark.slow
def test_a_foreign_origin_is_refused_before_the_lab_is_reached(web):
    before = set(web.lab.get_clients())  # ids: another test's tabs may still be leaving
    for origin in (
        "http://evil.example",
        f"http://evil.example:{web.port}",
        f"http://localhost:{web.port}",  # another host name: another origin
        f"http://127.0.0.1:{web.port + 1}",
        "null",
        "garbage",
    ):
        with pytest.raises(InvalidStatus) as refused:
            web.tab(origin=origin)
        response = refused.value.response
        assert response.status_code == 403, origin
        detail = json.loads(response.body)["detail"]
        assert "origin" in detail.lower() and "origem" in detail, detail
    assert not set(web.lab.get_clients()) - before  # no new tab reached the lab


@pytest.mark.slow
def test_same_origin_listed_origins_and_local_tools_reach_the_lab(web):
    for origin in ("same", "http://lesson.example:8080", None):
        with web.tab(origin=origin) as ws:
            assert ws.subprotocol == SUBPROTOCOL
            joined(web, ws)


def test_origin_rules():
    same = {"host": "lab.school:8000", "origin": "http://lab.school:8000"}
    assert origin_refusal(same, "ws", "10.0.0.7") is None
    assert origin_refusal({**same, "origin": "http://LAB.school:8000"}, "ws", "10.0.0.7") is None
    # a Host without a port (a proxy on 80/443): an origin on a default port
    assert origin_refusal({"host": "lab.school", "origin": "https://lab.school"}, "ws", "1") is None
    assert origin_refusal({"host": "lab.school", "origin": "http://lab.school:8000"}, "ws", "1")
    # no Origin: only programs on this machine
    assert origin_refusal({"host": "lab.school:8000"}, "ws", "127.0.0.1") is None
    assert origin_refusal({"host": "lab.school:8000"}, "ws", "::1") is None
    refusal = origin_refusal({"host": "lab.school:8000"}, "ws", "10.0.0.7")
    assert refusal and "Origin" in refusal
    other = {"host": "lab.school:8000", "origin": "http://other.school:8000"}
    assert origin_refusal(other, "ws", "10.0.0.7")
    assert origin_refusal(other, "ws", "10.0.0.7", ["http://other.school:8000"]) is None


# ----------------------------------------------------------------- per-address limits
@pytest.mark.slow
def test_a_burst_of_connections_past_the_bucket_is_refused(web):
    """``/limited``: a bucket of 3, refilled at 0.5 per second."""
    before = set(web.lab.get_clients())  # ids: another test's tabs may still be leaving
    accepted = []
    try:
        for _ in range(3):
            accepted.append(web.tab("/limited"))
            joined(web, accepted[-1])  # each reaches the lab
        t0 = time.monotonic()
        with pytest.raises(InvalidStatus) as refused:
            web.tab("/limited")
        assert time.monotonic() - t0 < 1.0  # refused at once
        assert refused.value.response.status_code == 429
        detail = json.loads(refused.value.response.body)["detail"]
        assert "too many new connections" in detail and "conexões novas demais" in detail
        time.sleep(0.2)
        new = set(web.lab.get_clients()) - before
        assert len(new) == 3  # the refused one never reached it
        # the other relays are not affected
        with web.tab() as ws:
            joined(web, ws)
    finally:
        for ws in accepted:
            ws.close()


@pytest.mark.slow
def test_open_tabs_per_address_are_capped(web):
    """``/tabs``: at most 2 open tabs per address."""
    first, second = web.tab("/tabs"), web.tab("/tabs")
    try:
        with pytest.raises(InvalidStatus) as refused:
            web.tab("/tabs")
        assert refused.value.response.status_code == 429
        assert "at most 2" in json.loads(refused.value.response.body)["detail"]
        first.close()
        third = wait_for(lambda: _try(lambda: web.tab("/tabs")), 5, "a free place")
        third.close()
    finally:
        first.close()
        second.close()


def _try(fn):
    try:
        return fn()
    except InvalidStatus:
        return None


# ----------------------------------------------------------------- coalescing
def gui_update(uuid: str, value: float) -> bytes:
    return msgspec.msgpack.encode(
        {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}}
    )


@pytest.mark.slow
def test_a_flood_of_slider_updates_reaches_the_lab_coalesced(web):
    N = 3000
    uuid = web.slider._impl.uuid
    with web.tab() as ws:
        joined(web, ws)
        web.updates.clear()
        t0 = time.monotonic()
        for i in range(1, N + 1):
            ws.send(gui_update(uuid, i / N))
        sent = time.monotonic() - t0
        wait_for(lambda: web.slider.value == 1.0, 20, "the last value in the lab")
        elapsed = time.monotonic() - t0
        time.sleep(0.1)  # nothing else comes after the last value
    calls = len(web.updates)
    assert web.updates[-1] == 1.0 and web.slider.value == 1.0
    # at most ~60 flushes a second (plus the first, sent at once)
    assert 1 <= calls <= 60 * elapsed + 5, (calls, elapsed, sent)
    assert calls < N / 10, calls
    assert web.updates == sorted(web.updates)  # in order


@pytest.mark.slow
def test_reading_a_fast_socket_is_bounded(web):
    """``/slow`` reads at most 200 frames a second (a burst of 50): 300 frames take >1 s to
    be read, however fast they were sent; the last value still arrives."""
    uuid = web.slider._impl.uuid
    with web.tab("/slow") as ws:
        joined(web, ws)
        t0 = time.monotonic()
        for i in range(300):
            ws.send(gui_update(uuid, 0.5 + i / 1000))
        wait_for(lambda: web.slider.value == pytest.approx(0.5 + 299 / 1000), 20, "the last value")
        assert time.monotonic() - t0 >= 1.0


@pytest.mark.slow
def test_bad_frames_are_dropped_logged_once_and_the_tab_lives_on(web, caplog):
    uuid = web.slider._impl.uuid
    caplog.set_level(logging.WARNING, logger="app.web.coalesce")
    with web.tab() as ws:
        before = set(web.lab.get_clients())
        joined(web, ws)
        (me,) = set(web.lab.get_clients()) - before
        for bad in (
            b"\xc1\xc1\xc1",
            b"\x93\x01\x02\x03",
            "text",
            msgspec.msgpack.encode({"type": "Nope"}),
        ):
            ws.send(bad)
        ws.send(gui_update(uuid, 0.25))
        wait_for(lambda: web.slider.value == 0.25, 20, "the good update after the bad frames")
        time.sleep(0.2)
        assert me in web.lab.get_clients()  # the lab kept the tab
        ws.ping().wait(5)  # and so did the relay
    warnings = [r for r in caplog.records if r.name == "app.web.coalesce"]
    assert len(warnings) == 1 and "dropped a frame" in warnings[0].getMessage()


async def _coalesced(frames: list[bytes], between=None) -> list[dict]:
    import asyncio

    out: list[bytes] = []

    async def send(data: bytes) -> None:
        out.append(data)

    inputs = InputCoalescer(send, flushes_per_second=5)  # a 200 ms interval
    runner = asyncio.create_task(inputs.run())
    for frame in frames:
        inputs.push(frame)
        await asyncio.sleep(0)
    await asyncio.sleep(0.45)
    runner.cancel()
    return [msgspec.msgpack.decode(x) for x in out]


def test_coalescing_keeps_the_order_and_merges_updates():
    import asyncio

    other = msgspec.msgpack.encode({"type": "GuiButtonHoldMessage", "uuid": "b"})
    two = msgspec.msgpack.encode(
        {"type": "GuiUpdateMessage", "uuid": "a", "updates": {"value": 9, "label": "x"}}
    )
    frames = [
        gui_update("a", 1),  # the first goes through at once
        gui_update("a", 2),
        msgspec.msgpack.encode({**CAMERA, "fov": 0.5}),
        gui_update("b", 1),
        two,
        gui_update("a", 3),
        msgspec.msgpack.encode({**CAMERA, "fov": 0.7}),
        other,  # flushes what is pending, then goes through
        gui_update("a", 4),  # pending after it, flushed at the next interval
    ]
    got = asyncio.run(_coalesced(frames))
    summary = [(m["type"], m.get("uuid"), m.get("updates"), m.get("fov")) for m in got]
    assert summary == [
        ("GuiUpdateMessage", "a", {"value": 1}, None),
        ("GuiUpdateMessage", "a", {"value": 3, "label": "x"}, None),
        ("ViewerCameraMessage", None, None, 0.7),
        ("GuiUpdateMessage", "b", {"value": 1}, None),
        ("GuiButtonHoldMessage", "b", None, None),
        ("GuiUpdateMessage", "a", {"value": 4}, None),
    ]


# ================================================================= SIGTERM and restart
def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_app(port: int) -> subprocess.Popen:
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "--port", str(port)],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )

    def up():
        assert proc.poll() is None, proc.communicate()
        with contextlib.suppress(httpx.HTTPError):
            return httpx.get(f"http://127.0.0.1:{port}/", timeout=2).status_code == 200
        return False

    wait_for(up, 90, f"python -m app on port {port}")
    return proc


@pytest.mark.slow
def test_sigterm_stops_like_ctrl_c_and_the_port_is_free_at_once():
    port = free_port()
    first = start_app(port)
    second = None
    try:
        # the port is really in use: a clear error, not a traceback
        with pytest.raises(PortInUseError, match="in use"):
            listen("127.0.0.1", port)
        ws = connect(f"ws://127.0.0.1:{port}/lab/ws", subprotocols=[SUBPROTOCOL], max_size=None)
        ws.send(CAMERA_FRAME)
        ws.recv(timeout=20)
        t0 = time.monotonic()
        first.send_signal(signal.SIGTERM)
        with pytest.raises(ConnectionClosed) as closed:
            while True:
                ws.recv(timeout=5)
        assert closed.value.rcvd is not None, "no close frame: the tab was cut off"
        assert first.wait(timeout=5) == 0, first.communicate()
        assert time.monotonic() - t0 <= 3.0
        out, err = first.communicate()
        assert "parando" in out and "Traceback" not in err, err
        # a new server on the same port at once (the old connections are in TIME_WAIT)
        second = start_app(port)
        assert httpx.get(f"http://127.0.0.1:{port}/", timeout=5).status_code == 200
    finally:
        for proc in (first, second):
            if proc is not None and proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()


def _from(address: str, port: int) -> socket.socket:
    """A TCP connection to 127.0.0.1:port from ``address`` (another loopback alias: to the
    server, a classroom machine)."""
    sock = socket.socket()
    sock.bind((address, 0))
    sock.connect(("127.0.0.1", port))
    return sock


@pytest.mark.slow
def test_only_this_machines_own_address_is_exempt_from_the_limits(web):
    """The default relay (no ``ws_limit_loopback``) counts 127.0.0.2 like any classroom
    machine: past its burst of 20 a flood from there gets 429, while 127.0.0.1 (this machine's
    own programs) is never counted."""
    opened, refused = [], 0
    try:
        for _ in range(40):
            try:
                opened.append(web.tab(sock=_from("127.0.0.2", web.port)))
            except InvalidStatus as e:
                assert e.response.status_code == 429
                refused += 1
        assert refused > 0 and len(opened) <= 25  # the burst of 20 (+ refill), then 429
        for _ in range(30):  # this machine: not counted
            with web.tab():
                pass
    finally:
        for ws in opened:
            ws.close()


@pytest.mark.slow
def test_a_handshake_without_origin_is_refused_from_another_address(web):
    with pytest.raises(InvalidStatus) as refused:
        web.tab(origin=None, sock=_from("127.0.0.3", web.port))
    assert refused.value.response.status_code == 403
    with web.tab(origin=None):  # from 127.0.0.1, a program on this machine: accepted
        pass
