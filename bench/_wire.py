"""viser 1.1.1's websocket wire format, for benchmarks that join the lab like a browser tab.

Private to viser (``viser/infra/_infra.py``, ``viser/_messages.py``, the client's
``GuiButton.tsx`` / ``setValue``); pinned to the version in ``pyproject.toml``.

Client → server: one websocket binary frame per message, ``msgspec.msgpack.encode(dict)`` of the
message's fields plus ``"type": <class name>``.

- camera (makes viser call ``on_client_connect``): :data:`CAMERA`.
- button click: ``{"type": "GuiUpdateMessage", "uuid": <button uuid>, "updates": {"value": True}}``
  (viser runs ``on_click`` for a button even though the value does not change).
- slider / number / dropdown / checkbox: ``{"type": "GuiUpdateMessage", "uuid": <uuid>,
  "updates": {"value": <new value>}}``; the server casts the value to the type of the handle's
  current value (``float(...)`` for sliders and numbers, ``str`` for a dropdown option) and calls
  ``on_update`` only if it changed. A browser sends these through a 50 ms throttle.

Server → client: one binary frame per *window* of messages::

    [8 bytes] len(msgpack) little-endian   [8 bytes] len(zstd(msgpack)) little-endian
    [zstd-compressed msgpack of {"messages": [...], "timestampSec": float,
                                 "binaryBufferLengths": [...]}]
    [8-byte aligned raw binary buffers (numpy arrays; in messages as {"__binary_index": i, ...})]

GUI elements arrive as ``Gui<Kind>Message`` (``GuiButtonMessage``, ``GuiSliderMessage``,
``GuiNumberMessage``, ``GuiDropdownMessage``, …) with ``uuid``, ``value``, ``container_uuid`` and
``props`` (``label``, ``options`` for a dropdown, ``min``/``max`` for a slider);
``GuiUpdateMessage`` changes their props or value; ``GuiRemoveMessage`` / ``ResetGuiMessage``
remove them. Scene poses arrive as ``SetOrientationMessage`` / ``SetPositionMessage``.
"""

from __future__ import annotations

import threading

import msgspec.msgpack
import zstandard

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

_encode = msgspec.msgpack.Encoder().encode
_decode = msgspec.msgpack.Decoder().decode
_local = threading.local()  # a zstd decompressor is not thread-safe: one per thread

CAMERA_BYTES = _encode(CAMERA)


def encode(message: dict) -> bytes:
    return _encode(message)


def click(uuid: str) -> bytes:
    """A button press, as viser's client sends it."""
    return _encode({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": True}})


def set_value(uuid: str, value) -> bytes:
    """A new value for an input (slider, number, dropdown option, checkbox)."""
    return _encode({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})


def payload(frame: bytes) -> bytes:
    """The decompressed msgpack of a server frame (cheap: no msgpack decoding)."""
    n = int.from_bytes(frame[:8], "little")
    m = int.from_bytes(frame[8:16], "little")
    zstd = getattr(_local, "zstd", None)
    if zstd is None:
        zstd = _local.zstd = zstandard.ZstdDecompressor()
    return zstd.decompress(frame[16 : 16 + m], max_output_size=n)


def decode(inner: bytes) -> list[dict]:
    """The messages of a decompressed frame (see :func:`payload`)."""
    return _decode(inner).get("messages", [])


def messages(frame: bytes) -> list[dict]:
    """Every message of a server frame (the binary buffers are left as placeholders)."""
    return decode(payload(frame))


POSE_MARK = b"SetOrientationMessage"


def moves_arm(inner: bytes) -> bool:
    """Whether a decompressed frame sets a scene node's orientation (the arm's links move)."""
    return POSE_MARK in inner
