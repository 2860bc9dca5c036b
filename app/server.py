"""One process, one address: the FastAPI app and the viser lab behind one port.

viser runs its own websocket server (it is not ASGI). The FastAPI app serves viser's built
client page at ``/lab/client`` and relays the client's websocket at ``/lab/ws`` to the lab's
loopback-only port, so a student opens one address (``/`` → the start page → ``/lab/``) and no
second port has to be reachable on the classroom network (``shared/notes/viser-facts.md``: the
client takes its websocket address from ``?websocket=``; a relay that keeps the
``viser-v1.1.1`` subprotocol works).
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import sys
from pathlib import Path

from fastapi import FastAPI, WebSocket, WebSocketDisconnect
from fastapi.responses import FileResponse, HTMLResponse

VISER_SUBPROTOCOL_PREFIX = "viser-v"
SWITCH_INTERVAL = 0.001  # s
GC_THRESHOLDS = (20_000, 20, 20)

_LAB_REDIRECT = """<!doctype html>
<html lang="pt-BR"><head><meta charset="utf-8"><title>Dinâmica Lab</title>
<link rel="icon" href="data:,">
<style>body{font-family:system-ui,sans-serif;margin:3rem;color:#222}</style></head>
<body><p>Abrindo o laboratório… / Opening the lab…</p>
<noscript><p>O laboratório precisa de JavaScript. / The lab needs JavaScript.</p></noscript>
<script>
const ws = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "{ws_path}";
location.replace("{client_path}?websocket=" + encodeURIComponent(ws));
</script></body></html>
"""


def viser_client_html() -> Path:
    """The self-contained viser client page shipped in the installed viser package."""
    import viser

    return Path(viser.__file__).resolve().parent / "client" / "build" / "index.html"


def mount_lab(app: FastAPI, lab_port: int, prefix: str = "/lab") -> None:
    """Add ``{prefix}/`` (a redirect with the websocket address), ``{prefix}/client`` (viser's
    page) and ``{prefix}/ws`` (a relay to ws://127.0.0.1:lab_port) to ``app``."""
    client_path, ws_path = f"{prefix}/client", f"{prefix}/ws"
    page = _LAB_REDIRECT.replace("{ws_path}", ws_path).replace("{client_path}", client_path)

    @app.get(f"{prefix}/", include_in_schema=False)
    async def lab_page() -> HTMLResponse:
        return HTMLResponse(page)

    @app.get(client_path, include_in_schema=False)
    async def lab_client() -> FileResponse:
        return FileResponse(viser_client_html(), media_type="text/html")

    @app.websocket(ws_path)
    async def lab_socket(websocket: WebSocket) -> None:
        import websockets

        offered = [
            p
            for p in websocket.scope.get("subprotocols", [])
            if p.startswith(VISER_SUBPROTOCOL_PREFIX)
        ]
        await websocket.accept(subprotocol=offered[0] if offered else None)
        try:
            upstream = await websockets.connect(
                f"ws://127.0.0.1:{lab_port}",
                subprotocols=offered or None,
                max_size=None,
                compression=None,
            )
        except OSError:
            await websocket.close(code=1011)
            return

        async def to_lab() -> None:
            while True:
                message = await websocket.receive()
                if message["type"] == "websocket.disconnect":
                    break
                data = message.get("bytes")
                await upstream.send(data if data is not None else message.get("text", ""))

        async def to_browser() -> None:
            async for data in upstream:
                if isinstance(data, bytes):
                    await websocket.send_bytes(data)
                else:
                    await websocket.send_text(data)

        tasks = [asyncio.create_task(to_lab()), asyncio.create_task(to_browser())]
        try:
            await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        except WebSocketDisconnect:
            pass
        finally:
            for task in tasks:
                task.cancel()
            with contextlib.suppress(Exception):
                await upstream.close()
            with contextlib.suppress(Exception):
                await websocket.close()


class PortInUseError(OSError):
    """The address to listen on cannot be had."""


class Servers:
    """The running lab and web app of one process (see :func:`start`)."""

    def __init__(self, lab, server, thread, host: str, port: int):
        self.lab, self._server, self._thread = lab, server, thread
        self.host, self.port = host, port

    @property
    def url(self) -> str:
        host = "127.0.0.1" if self.host in ("0.0.0.0", "::", "") else self.host
        return f"http://{host}:{self.port}/"

    def stop(self) -> None:
        self._server.should_exit = True
        if self._thread is not None:
            self._thread.join(timeout=10)
        self.lab.stop()


def build(host: str = "127.0.0.1", port: int = 8000, *, lang: str = "pt", engine: str = "process"):
    """The lab (on a loopback port of its own) and the FastAPI app that fronts it; the
    classroom's numpy work runs in an engine process of its own (``engine="process"``)."""
    import io

    import uvicorn

    from app.lab import create_lab
    from app.web.app import create_app
    from app.web.settings import Settings

    # Many threads share this process's interpreter lock (the classroom's, viser's and uvicorn's
    # event loops, the engine process's result reader); a shorter switch interval than the 5 ms
    # default lets a waiting one in sooner (bench/lab_load.py: the engine's results were late).
    sys.setswitchinterval(SWITCH_INTERVAL)
    # Each tab's update allocates thousands of short-lived messages; with the default
    # threshold (700) the collector ran so often that it cost ~10 % of the updates with 30
    # students (bench/lab_load.py). Collect less often, and never rescan what startup built.
    gc.set_threshold(*GC_THRESHOLDS)
    # viser prints a banner with the lab's internal port; students must open the app's address.
    with contextlib.redirect_stdout(io.StringIO()):
        lab = create_lab("127.0.0.1", 0, engine=engine)
    app = create_app(Settings(lab_url="/lab/", default_lang=lang))
    mount_lab(app, lab.port)
    gc.collect()
    gc.freeze()
    # No per-message deflate on the lab's websocket: the messages are mostly float arrays
    # (plots), which compress poorly, and deflating them cost ~15 % of the server's CPU with 30
    # students (bench/lab_load.py).
    config = uvicorn.Config(
        app, host=host, port=port, log_level="warning", ws_per_message_deflate=False
    )
    return lab, uvicorn.Server(config)


def start(
    host: str = "127.0.0.1", port: int = 0, *, lang: str = "pt", engine: str = "process"
) -> Servers:
    """Start everything in background threads (tests, notebooks); ``port=0`` picks a free one."""
    import socket
    import threading
    import time

    if port == 0:
        with socket.socket() as s:
            s.bind((host if host not in ("0.0.0.0", "::") else "127.0.0.1", 0))
            port = s.getsockname()[1]
    lab, server = build(host, port, lang=lang, engine=engine)
    thread = threading.Thread(target=server.run, name="uvicorn", daemon=True)
    thread.start()
    deadline = time.time() + 20
    while not server.started and time.time() < deadline and thread.is_alive():
        time.sleep(0.02)
    if not server.started:
        lab.stop()
        raise RuntimeError(f"the web server did not start on {host}:{port}")
    return Servers(lab, server, thread, host, port)


def serve(host: str = "127.0.0.1", port: int = 8000, *, lang: str = "pt") -> None:
    """Run until Ctrl+C, printing the address to open (the README's run command)."""
    import socket

    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
        try:
            s.bind((host, port))
        except OSError as e:
            raise PortInUseError(
                f"cannot listen on {host}:{port} ({e.strerror}); is the port in use? try --port"
            ) from None
    servers = start(host, port, lang=lang)
    shown = "127.0.0.1" if host in ("0.0.0.0", "::") else host
    print("Dinâmica Lab")
    print(f"  pt: abra http://{shown}:{port}/ no navegador (Ctrl+C para parar)")
    print(f"  en: open http://{shown}:{port}/ in a browser (Ctrl+C to stop)")
    lessons = servers.lab.lessons
    print(f"  pt/en: {len(lessons)} aulas / lessons")
    for problem in lessons.errors:
        print(f"  aula com erro, não carregada / lesson not loaded: {problem}")
    if host in ("0.0.0.0", "::"):
        print(
            "  pt/en: na rede da sala, use o endereço IP desta máquina / on the classroom network, use this machine's IP address"
        )
    # The web server runs in a thread; this (main) thread waits for Ctrl+C and then stops
    # everything in order (the web server, the lab, its engine process) without a traceback.
    try:
        while servers._thread.is_alive():
            servers._thread.join(timeout=0.5)
    except KeyboardInterrupt:
        print("  pt: parando… / en: stopping…")
    finally:
        servers.stop()
