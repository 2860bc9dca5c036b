"""What a browser sends is checked on the server (app.lab.guard), through a real websocket.

Each tab here is a websocket client speaking viser 1.1's wire protocol (like
``conftest.FakeTab``) that also decodes what the server sends back, so a test can see the
``GuiUpdateMessage`` with which the server restores a refused field. A refused update is
waited for by that answer; an accepted one by its effect on the session. The lab runs
without its classroom thread (``simulate=False``) and with :func:`app.lab.guard.install` on
its server (a no-op once ``app.lab.server`` installs it itself).
"""

from __future__ import annotations

import logging
import math
import threading
import time

import msgspec
import numpy as np
import pytest
import viser
import zstandard
from conftest import TAB_CAMERA, TIMEOUT, wait_for
from markdown_it import MarkdownIt
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from app.i18n import TEXT
from app.lab import guard
from app.lab.server import create_lab

pytestmark = [
    pytest.mark.slow,  # a real viser server on a socket
    pytest.mark.skipif(
        not viser.__version__.startswith("1.1."), reason="the tab speaks viser 1.1's protocol"
    ),
]


def _connect(lab):
    return connect(
        f"ws://127.0.0.1:{lab.port}",
        subprotocols=[f"viser-v{viser.__version__}"],
        max_size=None,
        open_timeout=TIMEOUT,
    )


def decode_frame(frame: bytes) -> list[dict]:
    """The messages of one server → client frame (viser 1.1: two little-endian uint64 sizes,
    a zstd-compressed msgpack ``{"messages": [...]}``, then binary buffers)."""
    size = int.from_bytes(frame[0:8], "little")
    compressed = int.from_bytes(frame[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(frame[16 : 16 + compressed], size)
    return list(msgspec.msgpack.decode(inner)["messages"])


class WireTab:
    """A tab: joins like a browser, sends messages, keeps the server's GuiUpdateMessages."""

    def __init__(self, lab):
        self.ws = _connect(lab)
        self.updates: list[dict] = []
        self._lock = threading.Lock()
        threading.Thread(target=self._read, daemon=True).start()
        self.send("ViewerCameraMessage", **TAB_CAMERA)

    def _read(self) -> None:
        try:
            for frame in self.ws:
                for m in decode_frame(frame):
                    if m.get("type") == "GuiUpdateMessage":
                        with self._lock:
                            self.updates.append(m)
        except Exception:
            pass

    def send(self, message_type: str, **fields) -> None:
        self.ws.send(msgspec.msgpack.encode({"type": message_type, **fields}))

    def set(self, handle, value) -> None:
        """What a browser sends when the user sets ``handle`` to ``value``."""
        self.send("GuiUpdateMessage", uuid=handle._impl.uuid, updates={"value": value})

    def mark(self) -> int:
        with self._lock:
            return len(self.updates)

    def told(self, handle, since: int) -> list:
        """The values the server sent this tab for ``handle`` after ``mark()`` gave ``since``."""
        with self._lock:
            return [
                m["updates"]["value"]
                for m in self.updates[since:]
                if m.get("uuid") == handle._impl.uuid and "value" in m.get("updates", {})
            ]

    def close(self) -> None:
        self.ws.close()


@pytest.fixture(scope="module")
def lab():
    lab = create_lab("127.0.0.1", 0, simulate=False)
    guard.install(lab.server)
    yield lab
    lab.stop()


@pytest.fixture
def open_tab(lab):
    """open_tab() → (tab, session): a new connected tab and its server-side session."""
    tabs = []

    def _open():
        before = set(lab.tabs)
        tab = WireTab(lab)
        tabs.append(tab)
        (client_id,) = wait_for(lambda: set(lab.tabs) - before, what="a new session")
        session = lab.tabs[client_id]
        wait_for(lambda: session.matrices is not None, what="the session's panel")
        return tab, session

    yield _open
    for tab in tabs:
        tab.close()


def refused(tab, handle, value, *, updates=None):
    """Send ``value`` (or raw ``updates``) for ``handle``; wait for the server to tell the tab
    the handle's kept value again (a refusal's answer) and return what it told."""
    since = tab.mark()
    kept = handle.value
    if updates is None:
        tab.set(handle, value)
    else:
        tab.send("GuiUpdateMessage", uuid=handle._impl.uuid, updates=updates)
    told = wait_for(lambda: tab.told(handle, since), what=f"the refusal of {value!r}")
    assert told[-1] == (list(kept) if isinstance(kept, tuple) else kept)
    return told


# ------------------------------------------------------------------------------ numbers


BAD_NUMBERS = [1e308, -1e308, math.nan, math.inf, -math.inf, "0.3", "nan", "abc", [0.3], None, True]


def test_a_theta_slider_keeps_its_value_and_theta_when_sent_what_it_cannot_hold(open_tab):
    tab, s = open_tab()
    slider = s.views.joints.sliders[0]
    q0, value0 = s.q.copy(), slider.value
    assert slider.min <= 0.3 <= slider.max and value0 != 0.3
    for bad in BAD_NUMBERS:
        refused(tab, slider, bad)
        assert np.array_equal(s.q, q0), bad
        assert slider.value == value0, bad
    # Just outside the slider's range (a browser never sends it) is refused too.
    refused(tab, slider, slider.max + 0.01)
    assert np.array_equal(s.q, q0) and slider.value == value0
    # A legal value still moves the joint.
    tab.set(slider, 0.3)
    wait_for(lambda: s.q[0] == 0.3, what="θ1 = 0.3 from the wire")
    assert slider.value == 0.3


def test_a_theta_dot_number_without_bounds_refuses_huge_and_non_finite_values(open_tab):
    tab, s = open_tab()
    number = s.views.joints.velocities[0]
    assert number.min is None and number.max is None
    qd0, value0 = s.qd.copy(), number.value
    for bad in [1e308, 2 * guard.MAX_ABS_UNBOUNDED, math.nan, math.inf, "1", [1.0], False]:
        refused(tab, number, bad)
        assert np.array_equal(s.qd, qd0), bad
        assert number.value == value0, bad
    tab.set(number, 0.5)
    wait_for(lambda: s.qd[0] == 0.5, what="θ̇1 = 0.5 from the wire")


def test_vector3_inputs_need_three_finite_numbers(open_tab):
    tab, s = open_tab()
    com = s.views.inertia.com
    value0 = com.value
    for bad in [[0.1, 0.2], [0.1, 0.2, 0.3, 0.4], [0.1, math.nan, 0.3], [0.1, "0.2", 0.3], 0.1]:
        refused(tab, com, bad)
        assert com.value == value0, bad
    tab.set(com, [0.0, -0.25, 0.0])
    wait_for(lambda: com.value == (0.0, -0.25, 0.0), what="the centre of mass from the wire")


def test_only_the_value_can_be_updated_so_callbacks_survive(open_tab):
    """viser itself sets *any* attribute of the element's internal state a client names:
    ``{"update_cb": []}`` would silently unhook the slider from the session."""
    tab, s = open_tab()
    slider = s.views.joints.sliders[0]
    callbacks = list(slider._impl.update_cb)
    q0 = s.q.copy()
    for updates in ({"update_cb": []}, {"removed": True}, {"value": 0.2, "sync_cb": None}, {}):
        refused(tab, slider, None, updates=updates)
        assert slider._impl.update_cb == callbacks and not slider._impl.removed, updates
        assert np.array_equal(s.q, q0), updates
    tab.set(slider, -0.2)
    wait_for(lambda: s.q[0] == -0.2, what="the slider still moving θ1")


# ------------------------------------------------------------------------------ choices, texts


def test_a_dropdown_refuses_a_value_not_among_its_options(open_tab):
    tab, s = open_tab()
    c_form = s.views.matrices.c_form
    assert s.state.panels.c_form == "slides"
    for bad in ["bogus", "", 3, None, [c_form.options[1]]]:
        refused(tab, c_form, bad)
        assert c_form.value == TEXT["form_slides"][s.lang] and s.state.panels.c_form == "slides", (
            bad
        )
    other = TEXT["form_christoffel"][s.lang]
    assert other in c_form.options
    tab.set(c_form, other)
    wait_for(lambda: s.state.panels.c_form == "christoffel", what="the C form from the wire")


def test_a_checkbox_takes_only_true_or_false(open_tab):
    tab, s = open_tab()
    box = s.views.scene.show_frames
    value0 = box.value
    for bad in [1, 0, "true", None]:
        refused(tab, box, bad)
        assert box.value is value0, bad
    tab.set(box, not value0)
    wait_for(lambda: box.value is (not value0), what="the checkbox from the wire")


def _lesson_with_exercises(lab):
    return next(lesson for lesson in lab.lessons if lesson.exercises)


def _open_lesson(s, lesson):
    panel = s.views.lesson
    title = next(k for k, v in panel._titles(panel.ctx.lang).items() if v == lesson.id)
    panel.choose.value = title  # from Python: viser runs the callback here
    assert panel.ctx.state().lesson.lesson == lesson.id
    return panel


def test_a_text_input_takes_a_string_of_bounded_length(lab, open_tab):
    tab, s = open_tab()
    panel = _open_lesson(s, _lesson_with_exercises(lab))
    student = panel.student
    for bad in [12345, None, ["a"], "x" * (guard.MAX_TEXT_CHARS + 1)]:
        refused(tab, student, bad)
        assert student.value == "" and panel.ctx.state().lesson.student == "", repr(bad)[:40]
    tab.set(student, "aluna-" + "7" * (guard.MAX_TEXT_CHARS - 6))
    wait_for(lambda: panel.ctx.state().lesson.student.startswith("aluna-7"), what="the identifier")
    assert len(student.value) == guard.MAX_TEXT_CHARS


def _visible_text(markdown: str) -> tuple[str, str]:
    """(HTML, text) of ``markdown`` as a CommonMark renderer with raw HTML shows it."""
    from html import unescape
    from re import sub

    rendered = MarkdownIt("commonmark", {"html": True}).render(markdown)
    return rendered, unescape(sub(r"<[^>]*>", "", rendered))


def test_a_typed_answer_comes_back_literally_not_as_markup(lab, open_tab):
    tab, s = open_tab()
    lesson = _lesson_with_exercises(lab)
    panel = _open_lesson(s, lesson)
    ex = lesson.exercises[0]
    tab.set(panel.student, "estudante <b>1</b>")
    wait_for(
        lambda: panel.ctx.state().lesson.student == "estudante <b>1</b>", what="the identifier"
    )
    # One word (no space, comma, ";" or "["), so the parser's message quotes all of it.
    typed = "<img/src=x/onerror=alert(1)>**bold**_em_`code`<script>alert(2)</script>|#"
    tab.set(panel.answers[ex.id], typed)
    wait_for(lambda: panel.answers[ex.id].value == typed, what="the typed answer")
    check = next(
        b for b in panel.body if getattr(b, "label", "") == TEXT["lesson_check"][s.lang].format(k=1)
    )
    tab.set(check, True)  # the click a browser sends
    feedback = panel.feedback[ex.id]
    wait_for(lambda: "onerror" in feedback.content, what="the feedback")
    content = feedback.content
    assert "<img" not in content and "**bold**" not in content
    assert content.startswith(TEXT["lesson_unreadable"][s.lang].split("{")[0])
    html, text = _visible_text(content)
    assert "<img" not in html and "<strong>" not in html and "<a " not in html
    assert "<code>" not in html and "<script>" not in html and "<em>" not in html
    assert typed in text  # shown as typed, character for character
    progress = s.state.lesson  # kept as typed, with its verdict; the text made from them
    assert progress.last_attempt(ex.id).answer == typed
    assert progress.last_attempt(ex.id).verdict == "unreadable"
    assert panel.feedback_text(s.state, ex.id) == content


def test_a_non_finite_answer_is_said_so(lab, open_tab):
    tab, s = open_tab()
    lesson = _lesson_with_exercises(lab)
    panel = _open_lesson(s, lesson)
    ex = lesson.exercises[0]
    panel.student.value = "estudante 2"
    for typed in ("nan", "inf", "1e999"):
        panel.feedback[ex.id].content = ""
        panel.answers[ex.id].value = typed
        panel._on_check(ex.id)
        assert panel.feedback[ex.id].content == TEXT["lesson_not_finite"][s.lang], typed


def test_escape_markdown_leaves_letters_and_digits_alone():
    assert guard.escape_markdown("Aula 3: θ₁ = 0,5 rad") == "Aula 3\\: θ₁ \\= 0\\,5 rad"
    assert guard.escape_markdown("a\n\n# b") == "a  \\# b"
    assert guard.escape_markdown("<&>\"'") == "&lt;&amp;&gt;&quot;&#x27;"


# ------------------------------------------------------------------------------ scopes, ids


def test_another_tabs_element_and_unknown_ids_touch_nothing(lab, open_tab, caplog):
    """viser keeps one element table per tab: another tab's id is unknown in this tab's."""
    guard.quiet_bad_frames().reset()  # a handler's failure would be logged in full
    tab_a, a = open_tab()
    tab_b, b = open_tab()
    slider_b = b.views.joints.sliders[0]
    q_b, value_b = b.q.copy(), slider_b.value
    since_b = tab_b.mark()
    with caplog.at_level(logging.ERROR, logger="asyncio"):
        tab_a.set(slider_b, 0.25)  # b's slider, from tab a, a legal value
        tab_a.send("GuiUpdateMessage", uuid="no-such-element", updates={"value": 0.1})
        tab_a.send("GuiUpdateMessage", uuid=[1, 2], updates={"value": 0.1})
        tab_a.send("GuiUpdateMessage", uuid=a.views.joints.sliders[0]._impl.uuid, updates=[0.1])
        tab_a.set(a.views.joints.sliders[0], 0.35)  # handled after the ones above
        wait_for(lambda: a.q[0] == 0.35, what="tab a's own slider")
        time.sleep(0.1)
    assert np.array_equal(b.q, q_b) and slider_b.value == value_b
    assert tab_b.told(slider_b, since_b) == []
    assert not [r for r in caplog.records if r.name == "asyncio"]  # no handler failed
    assert a.client_id in lab.tabs  # the tab is still served


def test_a_tab_connected_before_install_is_guarded_too():
    with create_lab("127.0.0.1", 0, simulate=False) as lab:
        tab = WireTab(lab)
        try:
            (cid,) = wait_for(lambda: set(lab.tabs), what="a session")
            s = lab.tabs[cid]
            wait_for(lambda: s.matrices is not None, what="the panel")
            first = guard.install(lab.server)
            assert guard.install(lab.server) is first  # once per server
            refused(tab, s.views.joints.sliders[0], 1e308)
            assert first.refused >= 1 and s.q[0] != 1e308
        finally:
            tab.close()


# ------------------------------------------------------------------------------ uploads


def test_an_upload_into_an_input_that_is_not_an_upload_button_is_refused(open_tab):
    """viser would set the slider's value to the uploaded file and run its callbacks."""
    tab, s = open_tab()
    slider = s.views.joints.sliders[0]
    value0, q0 = slider.value, s.q.copy()
    tab.send(
        "FileTransferStartUpload",
        source_component_uuid=slider._impl.uuid,
        transfer_uuid="t1",
        filename="x.urdf",
        mime_type="text/plain",
        part_count=0,
        size_bytes=0,
    )
    tab.set(slider, 0.15)
    wait_for(lambda: s.q[0] == 0.15, what="the slider after the upload attempt")
    assert isinstance(slider.value, float) and value0 != slider.value
    assert not np.array_equal(q0, s.q)


# ------------------------------------------------------------------------------ the log


def test_refusals_are_logged_at_most_once_per_client_every_few_seconds(open_tab, caplog):
    tab, s = open_tab()
    slider = s.views.joints.sliders[0]
    with caplog.at_level(logging.WARNING, logger="app.lab.guard"):
        for bad in [1e308, math.nan, "x", 1e308, math.inf]:
            refused(tab, slider, bad)
    lines = [r.getMessage() for r in caplog.records if r.name == "app.lab.guard"]
    assert len(lines) == 1, lines
    assert f"client {s.client_id}" in lines[0] and "outside" in lines[0]
    assert len(lines[0]) < 300


def _send_bad_frame(lab, frame) -> None:
    """One connection, one frame viser cannot read; returns once the server closed it."""
    ws = _connect(lab)
    try:
        ws.send(frame)
        with pytest.raises(ConnectionClosed) as info:
            while True:
                ws.recv(timeout=TIMEOUT)
        assert info.value.rcvd is not None and info.value.rcvd.code == 1011
    finally:
        ws.close()


def test_bad_frames_log_one_traceback_per_client_then_a_short_line_a_minute(lab, caplog):
    quiet = guard.quiet_bad_frames()
    quiet.reset()
    frames = [b"\x00\x01 not msgpack", "a text frame", msgspec.msgpack.encode({"type": "Nope"})]
    with caplog.at_level(logging.ERROR, logger="websockets.server"):
        for frame in frames + frames:
            _send_bad_frame(lab, frame)
        records = [r for r in caplog.records if r.name == "websockets.server"]
        assert len(records) == 2, [r.getMessage() for r in records]
        first, second = records
        assert first.getMessage() == "connection handler failed"
        assert first.exc_info is not None and "msgspec" in type(first.exc_info[1]).__module__
        assert second.exc_info is None
        assert "127.0.0.1" in second.getMessage() and "failed again" in second.getMessage()
        assert len(second.getMessage()) < 300
        # A minute later (here: the filter's minute shortened), one more short line with the
        # number held back meanwhile.
        every, quiet.every = quiet.every, 0.2
        try:
            time.sleep(0.25)
            _send_bad_frame(lab, frames[0])
        finally:
            quiet.every = every
        records = [r for r in caplog.records if r.name == "websockets.server"]
        assert len(records) == 3
        assert (
            records[2].exc_info is None and "4 more since the last line" in records[2].getMessage()
        )
