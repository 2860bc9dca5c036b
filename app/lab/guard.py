"""What a browser sends to the lab is checked on the server, and what a user typed is escaped.

viser applies a client's ``GuiUpdateMessage`` to the element's value on the server and then runs
its callbacks; the ranges of a slider or a number input are enforced only by the browser
(viser 1.1.1, ``GuiApi._handle_gui_updates``: the value is cast with ``type(old)(new)``, so
``1e308``, ``"nan"`` or ``"inf"`` become that float, and any *attribute* of the handle's internal
state can be set: ``{"update_cb": []}`` silently removes an input's callbacks). :func:`install`
puts a check in front of viser's own handler, in every GUI scope (the server's shared GUI and
each tab's ``client.gui``), the way :meth:`app.lab.server.Lab._offline` replaces the share
handlers:

- an update must be ``{"value": v}`` (all a browser sends), for an enabled element, with a ``v``
  the element can hold (:func:`refusal`): numbers (number input, slider, multi-slider,
  vector2/3) finite, of the element's shape, inside its ``[min, max]`` where it has them and
  within ±:data:`MAX_ABS_UNBOUNDED` where it has none, whole for an integer element; colours
  whole numbers 0–255; a dropdown's or button group's value one of its options; a checkbox's
  a bool; a text a ``str`` of at most :data:`MAX_TEXT_CHARS` characters; elements a browser
  never sets (progress bars, upload buttons' values) are refused;
- a refused update changes nothing and runs no callback; the tab is sent the element's value
  again, so the field does not keep showing what was refused; it is logged at most once per
  client every :data:`LOG_EVERY_S` seconds (with how many more were refused meanwhile);
- an update naming an element this client does not have (unknown, removed, or another tab's:
  viser keeps one element table per tab, so another tab's id is unknown here) touches nothing;
- a file upload (``FileTransferStartUpload``) is accepted only for an upload button of that scope
  and up to :data:`MAX_UPLOAD_BYTES`: viser would otherwise set any input's value to the
  uploaded file and run its callbacks.

:func:`quiet_bad_frames` (called by :func:`install`) limits what a malformed websocket frame
costs in the log: viser cannot decode it, closes that connection (code 1011) and websockets
logs ``connection handler failed`` with a ~1.2 kB traceback, once per frame; the filter lets the
first traceback per client address through, then at most one short line per address per
:data:`BAD_FRAME_EVERY_S` seconds. The same holds for a viser message handler that fails on a
client's message (asyncio's ``Task exception was never retrieved``), per failing place.

:func:`escape_markdown` makes typed text show literally in a markdown element.
"""

from __future__ import annotations

import collections
import logging
import math
import threading
import time
from typing import Any

import viser
from viser import _gui_api, _gui_handles, _messages

log = logging.getLogger(__name__)

MAX_TEXT_CHARS = 2000
"""Longest text a text input accepts from a browser (a lesson answer is checked up to the same)."""

MAX_ABS_UNBOUNDED = 1e9
"""Largest magnitude a numeric input without a bound accepts (no quantity of the lab comes near;
1e308 would overflow the engine's products)."""

MAX_UPLOAD_BYTES = 16 * 2**20
"""Largest upload accepted, for an upload button (the lab has none today)."""

LOG_EVERY_S = 5.0
"""At most one log line per client this often for refused GUI updates."""

BAD_FRAME_EVERY_S = 60.0
"""After the first traceback, at most one short line per client address this often."""

_KEYS = 4096  # rate-limit memory: at most this many clients / addresses remembered


# --------------------------------------------------------------------------------------------
# Escaping what a user typed
# --------------------------------------------------------------------------------------------

_HTML = {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#x27;"}
_PUNCTUATION = set("!#$%()*+,-./:;=?@[\\]^_`{|}~")  # ASCII punctuation but &<>"'


def escape_markdown(text: object) -> str:
    """``text`` as markdown (with raw HTML, as viser renders it) that shows it literally.

    ``& < > " '`` become HTML character references; every other ASCII punctuation character
    gets a backslash (CommonMark lets any of them be escaped so), so no ``*``, ``_``, `````,
    ``[``, ``#``, ``|`` or ``$`` is read as markup and no tag is made; line breaks and tabs become
    spaces (a typed blank line cannot start a heading or a list).
    """
    out = []
    for ch in str(text):
        if ch in _HTML:
            out.append(_HTML[ch])
        elif ch in _PUNCTUATION:
            out.append("\\" + ch)
        elif ch in "\r\n\t\v\f":
            out.append(" ")
        elif ch == "\x00":
            out.append("\N{REPLACEMENT CHARACTER}")
        else:
            out.append(ch)
    return "".join(out)


# --------------------------------------------------------------------------------------------
# What a GUI element can hold
# --------------------------------------------------------------------------------------------


def _show(value: Any) -> str:
    """A short, printable picture of a client's value for the log."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _is_whole(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


def _scalar_refusal(
    v: Any, lo: float | None, hi: float | None, whole: bool, max_abs: float
) -> str | None:
    if not _is_number(v):
        return f"{_show(v)} is not a number"
    try:
        x = float(v)
    except OverflowError:  # an int beyond float
        return f"{_show(v)} is too large"
    if not math.isfinite(x):
        return f"{_show(v)} is not a finite number"
    if whole and not x.is_integer():
        return f"{_show(v)} is not a whole number"
    lo = -max_abs if lo is None else float(lo)
    hi = max_abs if hi is None else float(hi)
    slack = 1e-9 * max(1.0, abs(lo), abs(hi))  # a browser's rounding at the ends
    if not lo - slack <= x <= hi + slack:
        return f"{_show(v)} is outside [{lo:g}, {hi:g}]"
    return None


def _vector_refusal(
    v: Any, current: tuple, lo: Any, hi: Any, max_abs: float, whole: bool = False
) -> str | None:
    if not isinstance(v, (list, tuple)):
        return f"{_show(v)} is not a list of {len(current)} numbers"
    if len(v) != len(current):
        return f"{_show(v)} has {len(v)} entries; {len(current)} expected"
    for k, x in enumerate(v):
        lo_k = lo[k] if isinstance(lo, (list, tuple)) else lo
        hi_k = hi[k] if isinstance(hi, (list, tuple)) else hi
        why = _scalar_refusal(x, lo_k, hi_k, whole, max_abs)
        if why is not None:
            return f"entry {k + 1}: {why}"
    return None


def refusal(handle: Any, updates: Any, *, max_abs: float = MAX_ABS_UNBOUNDED) -> str | None:
    """Why a client's ``updates`` for GUI element ``handle`` are refused, or None (accepted).

    Args:
        handle: a viser GUI input handle (``GuiApi._gui_input_handle_from_uuid`` value).
        updates: the message's ``updates`` as decoded (anything a client may send).
        max_abs: the bound of a numeric input without one (default :data:`MAX_ABS_UNBOUNDED`).
    """
    if not isinstance(updates, dict) or set(updates) != {"value"}:
        keys = sorted(map(str, updates)) if isinstance(updates, dict) else _show(updates)
        return f"updates {keys}: a browser sends only 'value'"
    v = updates["value"]
    impl = handle._impl
    props = impl.props
    if getattr(props, "disabled", False):
        return "the element is disabled"
    current = impl.value
    h = _gui_handles
    if isinstance(handle, h.GuiButtonHandle):
        return None if isinstance(v, bool) else f"{_show(v)} is not a click (true)"
    if isinstance(handle, (h.GuiDropdownHandle, h.GuiButtonGroupHandle)):
        options = tuple(props.options)
        if isinstance(v, str) and v in options:
            return None
        return f"{_show(v)} is not one of the {len(options)} options"
    if isinstance(handle, h.GuiCheckboxHandle):
        return None if isinstance(v, bool) else f"{_show(v)} is not true or false"
    if isinstance(handle, h.GuiTextHandle):
        if not isinstance(v, str):
            return f"{_show(v)} is not a text"
        if len(v) > MAX_TEXT_CHARS:
            return f"a text of {len(v)} characters; at most {MAX_TEXT_CHARS}"
        return None
    if isinstance(handle, (h.GuiNumberHandle, h.GuiSliderHandle)):
        whole = type(current) is int
        return _scalar_refusal(v, props.min, props.max, whole, max_abs)
    if isinstance(handle, h.GuiMultiSliderHandle):
        whole = bool(current) and type(current[0]) is int
        return _vector_refusal(v, tuple(current), props.min, props.max, max_abs, whole)
    if isinstance(handle, (h.GuiVector2Handle, h.GuiVector3Handle)):
        return _vector_refusal(v, tuple(current), props.min, props.max, max_abs)
    if isinstance(handle, (h.GuiRgbHandle, h.GuiRgbaHandle)):
        return _vector_refusal(v, tuple(current), 0, 255, max_abs, whole=True)
    return f"a {type(handle).__name__} is not set by a browser"


# --------------------------------------------------------------------------------------------
# Rate limits
# --------------------------------------------------------------------------------------------


class _Every:
    """Per key: may something be said now (at most once every ``seconds``)? Counts the rest."""

    def __init__(self, seconds: float):
        self.seconds = seconds
        self._lock = threading.Lock()
        self._last: collections.OrderedDict = collections.OrderedDict()  # key → time said
        self._held: dict = {}  # key → how many were not said since

    def ask(self, key) -> int | None:
        """None: stay quiet; else say it now, and this many were held back since the last."""
        now = time.monotonic()
        with self._lock:
            last = self._last.get(key)
            if last is not None and now - last < self.seconds:
                self._held[key] = self._held.get(key, 0) + 1
                return None
            self._last[key] = now
            self._last.move_to_end(key)
            while len(self._last) > _KEYS:
                old, _ = self._last.popitem(last=False)
                self._held.pop(old, None)
            return self._held.pop(key, 0)

    def forget(self, key) -> None:
        with self._lock:
            self._last.pop(key, None)
            self._held.pop(key, None)

    def reset(self) -> None:
        with self._lock:
            self._last.clear()
            self._held.clear()


_SHOWN = (
    _gui_handles.GuiNumberHandle,
    _gui_handles.GuiSliderHandle,
    _gui_handles.GuiMultiSliderHandle,
    _gui_handles.GuiVector2Handle,
    _gui_handles.GuiVector3Handle,
    _gui_handles.GuiRgbHandle,
    _gui_handles.GuiRgbaHandle,
    _gui_handles.GuiTextHandle,
    _gui_handles.GuiCheckboxHandle,
    _gui_handles.GuiDropdownHandle,
    _gui_handles.GuiButtonGroupHandle,
)
"""Elements whose value a browser shows (a refused value is answered with the kept one)."""


# --------------------------------------------------------------------------------------------
# The guard on one server
# --------------------------------------------------------------------------------------------


class Guard:
    """The checks in front of one server's GUI handlers (made by :func:`install`).

    Attributes:
        refused: how many client messages were refused so far (all clients).
        max_abs: the bound of numeric inputs that have none.
    """

    def __init__(self, server: viser.ViserServer, max_abs: float = MAX_ABS_UNBOUNDED):
        self.server = server
        self.max_abs = float(max_abs)
        self.refused = 0
        self._lock = threading.Lock()
        self._logs = _Every(LOG_EVERY_S)

    # ---------------------------------------------------------------- wiring
    def wrap(self, interface) -> None:
        """Put the checks in front of the GUI handlers registered on ``interface`` (the server's
        websocket server or one client's connection); once per interface."""
        if getattr(interface, "_dl_guarded", False):
            return
        handlers = interface._incoming_handlers
        for message_cls, check in (
            (_messages.GuiUpdateMessage, self._checked_update),
            (_messages.FileTransferStartUpload, self._checked_upload),
        ):
            callbacks = handlers.get(message_cls, [])
            for k, cb in enumerate(list(callbacks)):
                api = getattr(cb, "__self__", None)
                if isinstance(api, _gui_api.GuiApi):
                    callbacks[k] = check(api, cb)
        interface._dl_guarded = True

    def _on_connection(self, conn) -> None:
        # Runs after viser made the tab's ClientHandle (and its GuiApi registered its handlers
        # on ``conn``), before the first message of the tab is read.
        self.wrap(conn)

    def _on_disconnection(self, conn) -> None:
        self._logs.forget(conn.client_id)

    # ---------------------------------------------------------------- checks
    def _checked_update(self, api, original):
        async def guarded_gui_update(client_id, message) -> None:
            uuid, updates = getattr(message, "uuid", None), getattr(message, "updates", None)
            if not isinstance(uuid, str):
                if not isinstance(api._owner, viser.ViserServer):  # said once, by the tab's scope
                    self._refuse(client_id, f"an update with a malformed id {_show(uuid)}")
                return
            handle = api._gui_input_handle_from_uuid.get(uuid)
            if handle is None or handle._impl.removed:
                return  # not this scope's element (another tab's, removed, or made up)
            why = refusal(handle, updates, max_abs=self.max_abs)
            if why is None:
                await original(client_id, message)
                return
            label = getattr(handle._impl.props, "label", "")
            self._refuse(client_id, f"{type(handle).__name__} {label!r}: {why}")
            if isinstance(handle, _SHOWN):
                self._tell_old_value(api, client_id, handle)

        return guarded_gui_update

    def _checked_upload(self, api, original):
        def guarded_upload_start(client_id, message) -> None:
            uuid = getattr(message, "source_component_uuid", None)
            handle = api._gui_input_handle_from_uuid.get(uuid) if isinstance(uuid, str) else None
            if handle is None:
                return  # viser ignores it too
            size, parts = getattr(message, "size_bytes", None), getattr(message, "part_count", None)
            if not isinstance(handle, _gui_handles.GuiUploadButtonHandle):
                why = f"an upload into a {type(handle).__name__}, not an upload button"
            elif handle._impl.props.disabled:
                why = "an upload into a disabled upload button"
            elif not (_is_whole(size) and _is_whole(parts)):
                why = f"an upload of {_show(size)} bytes in {_show(parts)} parts"
            elif not 0 <= size <= MAX_UPLOAD_BYTES or not 0 <= parts <= max(1, size):
                why = f"an upload of {size} bytes in {parts} parts; at most {MAX_UPLOAD_BYTES}"
            else:
                original(client_id, message)
                return
            self._refuse(client_id, why)

        return guarded_upload_start

    def _tell_old_value(self, api, client_id, handle) -> None:
        """Send the element's value (unchanged) to the tab that sent the refused one."""
        message = _messages.GuiUpdateMessage(handle._impl.uuid, {"value": handle._impl.value})
        if isinstance(api._owner, viser.ViserServer):  # a shared element: to this tab only
            client = self.server.get_clients().get(client_id)
            if client is not None:
                client._websock_connection.queue_message(message)
        else:
            api._websock_interface.queue_message(message)

    def _refuse(self, client_id, what: str) -> None:
        with self._lock:
            self.refused += 1
        held = self._logs.ask(client_id)
        if held is None:
            return
        more = f" ({held} more refused since the last line)" if held else ""
        log.warning("lab guard: client %s: refused %s%s", client_id, what, more)


def install(server: viser.ViserServer, *, max_abs: float = MAX_ABS_UNBOUNDED) -> Guard:
    """Check every GUI update and upload a browser sends to ``server`` (see the module
    docstring); also :func:`quiet_bad_frames`. Call it right after the ``ViserServer`` is made,
    before tabs connect (tabs already connected are covered too, except one that has not sent
    its first camera message yet). Calling it again on the same server does nothing more.

    Returns:
        The server's :class:`Guard` (``refused`` counts refusals).
    """
    quiet_bad_frames()
    guard = getattr(server, "_dl_guard", None)
    if guard is not None:
        return guard
    guard = Guard(server, max_abs)
    server._dl_guard = guard
    websock = server._websock_server
    guard.wrap(websock)
    websock.on_client_connect(guard._on_connection)
    websock.on_client_disconnect(guard._on_disconnection)
    for client in server.get_clients().values():
        guard.wrap(client._websock_connection)
    return guard


# --------------------------------------------------------------------------------------------
# Bad frames in the log
# --------------------------------------------------------------------------------------------


class BadFrameFilter(logging.Filter):
    """On ``websockets.server``: one ``connection handler failed`` traceback per client
    address, then at most one short line per address every ``every`` seconds; on ``asyncio``:
    the same for a viser message handler's failure, per failing place (file and line)."""

    def __init__(self, every: float = BAD_FRAME_EVERY_S):
        super().__init__()
        self._seen: collections.OrderedDict = collections.OrderedDict()
        self._lines = _Every(every)
        self._lock = threading.Lock()

    @property
    def every(self) -> float:
        return self._lines.seconds

    @every.setter
    def every(self, seconds: float) -> None:
        self._lines.seconds = seconds

    def reset(self) -> None:
        with self._lock:
            self._seen.clear()
        self._lines.reset()

    def filter(self, record: logging.LogRecord) -> bool:
        if record.name == "websockets.server":
            if record.msg != "connection handler failed":
                return True
            key, who = self._address(record)
        elif record.name == "asyncio":
            text = str(record.msg)
            if "Task exception was never retrieved" not in text or "viser" not in text:
                return True
            key, who = self._place(record), "a viser message handler"
        else:
            return True
        with self._lock:
            first = key not in self._seen
            if first:
                self._seen[key] = None
                while len(self._seen) > _KEYS:
                    self._seen.popitem(last=False)
        if first:
            return True
        held = self._lines.ask(key)
        if held is None:
            return False
        error = record.exc_info[1] if record.exc_info else None
        what = type(error).__name__ if error is not None else "an error"
        what = f"{what}: {error}" if str(error or "") else what
        what = what.replace("\r", "\\r").replace("\n", "\\n")  # one line, whatever was sent
        what = what if len(what) <= 120 else what[:117] + "..."
        more = f"; {held} more since the last line" if held else ""
        record.msg = "%s failed again (%s)%s; its traceback was logged once, then a line a minute"
        record.args = (who, what, more)
        record.exc_info, record.exc_text, record.stack_info = None, None, None
        return True

    @staticmethod
    def _address(record) -> tuple:
        connection = getattr(record, "websocket", None)
        address = getattr(connection, "remote_address", None)
        host = address[0] if isinstance(address, (tuple, list)) and address else address
        return ("client", host), f"connection handler for the client at {host}"

    @staticmethod
    def _place(record) -> tuple:
        tb = record.exc_info[2] if record.exc_info else None
        while tb is not None and tb.tb_next is not None:
            tb = tb.tb_next
        where = (tb.tb_frame.f_code.co_filename, tb.tb_lineno) if tb is not None else None
        error = type(record.exc_info[1]).__name__ if record.exc_info else None
        return ("handler", where, error)


_FILTER: BadFrameFilter | None = None
_FILTER_LOCK = threading.Lock()


def quiet_bad_frames() -> BadFrameFilter:
    """Add the :class:`BadFrameFilter` to the ``websockets.server`` and ``asyncio`` loggers
    (once per process; :func:`install` calls it). Returns the filter."""
    global _FILTER
    with _FILTER_LOCK:
        if _FILTER is None:
            _FILTER = BadFrameFilter()
            logging.getLogger("websockets.server").addFilter(_FILTER)
            logging.getLogger("asyncio").addFilter(_FILTER)
        return _FILTER
