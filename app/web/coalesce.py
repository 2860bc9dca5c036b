"""The lab relay's browser → lab direction: inputs coalesced, reading bounded.

viser's client sends one msgpack map per websocket frame (``{"type": "<Message class>",
...fields}``; viser's server decodes each frame as one message, ``viser/infra/_infra.py``). A
tab dragging a slider sends a ``GuiUpdateMessage`` per pointer move, and a program can send
thousands a second: each costs the lab a callback (and the classroom a recomputation), so one
socket once slowed every classmate 15x. :class:`InputCoalescer` keeps, between two flushes,

- for ``GuiUpdateMessage`` only the latest per element ``uuid``, their ``updates`` merged
  (the latest value of each property wins);
- for ``ViewerCameraMessage`` only the latest;

and flushes at most ``flushes_per_second`` times a second (the first input after a quiet
moment goes through at once). Any other message first flushes what is pending, then goes
through, so the order of what reaches the lab is kept. Two clicks of one button within one
flush interval (1/60 s) reach the lab as one.

A frame that is not a viser message (not msgpack, not a map with a known ``type``, or a text
frame) is dropped, and logged once per connection: passed on, it would only make viser's
handler fail and drop the tab, with a traceback in the server's log each time.

Reading is bounded by the relay (a token bucket per socket, ``frames_per_second``): a socket
that sends faster is read more slowly, and the server's TCP back-pressure slows its sender.
"""

from __future__ import annotations

import asyncio
import logging
from collections import deque
from collections.abc import Awaitable, Callable, Container

import msgspec

log = logging.getLogger(__name__)

GUI_UPDATE = "GuiUpdateMessage"
CAMERA = "ViewerCameraMessage"


class InputCoalescer:
    """Coalesce a tab's frames before they reach the lab (see the module's doc).

    The relay's reading task calls :meth:`push` for each frame (then awaits :meth:`room`);
    one task runs :meth:`run`, which sends to the lab in order.

    Args:
        send: sends one frame to the lab.
        flushes_per_second: most coalesced flushes per second.
        known_types: the message type names viser knows (None: any ``type`` string).
        max_ready: frames waiting to be sent before :meth:`room` makes the reader wait.
        name: how the log names this connection.
    """

    def __init__(
        self,
        send: Callable[[bytes], Awaitable[None]],
        flushes_per_second: float = 60.0,
        *,
        known_types: Container[str] | None = None,
        max_ready: int = 64,
        name: str = "",
    ) -> None:
        self._send = send
        self.interval = 1.0 / flushes_per_second
        self.known_types = known_types
        self.max_ready = max_ready
        self.name = name
        self._pending: dict[tuple, list] = {}  # key → [raw frame or None, decoded map]
        self._ready: deque[bytes] = deque()
        self._wake = asyncio.Event()
        self._room = asyncio.Event()
        self._room.set()
        self._last_flush = float("-inf")
        self._warned = False
        self.received = self.forwarded = self.dropped = self.flushes = 0

    # ------------------------------------------------------------------ reader side
    def push(self, data: bytes | str) -> None:
        """Take one frame from the browser."""
        self.received += 1
        message = self._decode(data)
        if message is None:
            self.dropped += 1
            if not self._warned:
                self._warned = True
                size = len(data)
                log.warning(
                    "lab relay %s: dropped a frame that is not a viser message (%d %s); "
                    "later ones from this tab are dropped without a word",
                    self.name,
                    size,
                    "characters" if isinstance(data, str) else "bytes",
                )
            return
        kind = message["type"]
        if kind == GUI_UPDATE and isinstance(message.get("uuid"), str):
            if not isinstance(message.get("updates"), dict):
                self._through(data)
                return
            key = (GUI_UPDATE, message["uuid"])
            entry = self._pending.get(key)
            if entry is None:
                self._hold(key, [data, message])
            else:  # the same element again: merge, the latest value of each property wins
                entry[0] = None
                entry[1] = {**message, "updates": {**entry[1]["updates"], **message["updates"]}}
            return
        if kind == CAMERA:
            key = (CAMERA,)
            if key in self._pending:
                self._pending[key] = [data, message]
            else:
                self._hold(key, [data, message])
            return
        self._through(data)

    async def room(self) -> None:
        """Wait while too many frames wait to be sent (the lab is slow to take them)."""
        while len(self._ready) >= self.max_ready:
            self._room.clear()
            await self._room.wait()

    def _decode(self, data: bytes | str) -> dict | None:
        if not isinstance(data, (bytes, bytearray, memoryview)):
            return None
        try:
            message = msgspec.msgpack.decode(data)
        except (msgspec.DecodeError, ValueError, TypeError):
            return None
        if not isinstance(message, dict) or not isinstance(message.get("type"), str):
            return None
        if self.known_types is not None and message["type"] not in self.known_types:
            return None
        return message

    def _hold(self, key: tuple, entry: list) -> None:
        was_empty = not self._pending
        self._pending[key] = entry
        if was_empty:
            self._wake.set()

    def _through(self, data: bytes) -> None:
        self._flush()  # what came before goes first
        self._ready.append(bytes(data))
        self._wake.set()

    def _flush(self) -> None:
        if not self._pending:
            return
        for raw, message in self._pending.values():
            self._ready.append(raw if raw is not None else msgspec.msgpack.encode(message))
        self._pending.clear()
        self.flushes += 1
        self._last_flush = asyncio.get_running_loop().time()
        self._wake.set()

    # ------------------------------------------------------------------ sender side
    async def run(self) -> None:
        """Send to the lab, in order, forever (until cancelled or ``send`` raises)."""
        loop = asyncio.get_running_loop()
        while True:
            while self._ready:
                data = self._ready.popleft()
                if len(self._ready) < self.max_ready:
                    self._room.set()
                await self._send(data)
                self.forwarded += 1
            if self._pending:
                wait = self._last_flush + self.interval - loop.time()
                if wait <= 0:
                    self._flush()
                    continue
                self._wake.clear()
                try:
                    await asyncio.wait_for(self._wake.wait(), wait)
                except TimeoutError:
                    pass
                continue
            self._wake.clear()
            await self._wake.wait()
