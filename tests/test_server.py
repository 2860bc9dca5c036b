"""One address: the FastAPI app relays viser's websocket, so a client that talks only to the app's
port reaches the lab (its on_client_connect fires) and the lab's page comes from the app."""

import socket
import threading
import time
from urllib.parse import urlencode

import msgspec.msgpack
import pytest
import uvicorn
import viser
from conftest import CAMERA
from fastapi import FastAPI
from websockets.sync.client import connect

from app.server import mount_lab, viser_client_html

pytestmark = pytest.mark.slow  # viser and uvicorn servers on sockets


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def relay():
    lab = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    connected = threading.Event()
    lab.on_client_connect(lambda client: connected.set())
    app = FastAPI()
    mount_lab(app, lab.get_port())
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.time() + 10
    while not server.started and time.time() < deadline:
        time.sleep(0.02)
    assert server.started
    yield port, connected
    server.should_exit = True
    thread.join(timeout=5)
    lab.stop()


def test_a_client_reaches_the_lab_through_the_apps_port(relay):
    port, connected = relay
    subprotocol = f"viser-v{viser.__version__}"
    with connect(f"ws://127.0.0.1:{port}/lab/ws", subprotocols=[subprotocol], open_timeout=5) as ws:
        assert ws.subprotocol == subprotocol
        ws.send(msgspec.msgpack.encode(CAMERA))
        assert connected.wait(5), "the lab never saw the client"
        first = ws.recv(timeout=5)  # the lab talks back through the relay
        assert isinstance(first, bytes) and len(first) > 0


def test_the_lab_pages_come_from_the_app(relay):
    import httpx

    port, _ = relay
    page = httpx.get(f"http://127.0.0.1:{port}/lab/", timeout=5)
    assert page.status_code == 200
    assert "/lab/client?websocket=" in page.text and "/lab/ws" in page.text
    assert "http://" not in page.text and "https://" not in page.text  # nothing from outside
    own = f"ws://127.0.0.1:{port}/lab/ws"
    client = httpx.get(f"http://127.0.0.1:{port}/lab/client", params={"websocket": own}, timeout=5)
    assert client.status_code == 200
    assert client.content == viser_client_html().read_bytes()
    # without its own relay as ?websocket= the page is not served: a redirect to the right one
    for query in ("", "?websocket=ws://127.0.0.1:1/", f"?websocket={own}&websocket=ws://x/"):
        moved = httpx.get(f"http://127.0.0.1:{port}/lab/client{query}", timeout=5)
        assert moved.status_code == 303, query
        assert moved.headers["location"] == "/lab/client?" + urlencode({"websocket": own})
