"""The teacher's room, lab side (issue 14): a real store (a SQLite file in a temp folder), a
real lab and tabs that speak viser's protocol.

- the solution gate: under "after 2 wrong attempts" a class student is refused after one wrong
  answer and shown the solution after the second; the refused tab never received its text;
- a closed lesson cannot be opened; the chooser offers the class's lessons in its order;
- a pushed step reaches every tab of the class, and no tab of another class nor a guest;
- the teacher's banner is shown escaped, and to a tab that joins later;
- a teacher's watch tab shows the student's state, follows it, and saves nothing; the app's
  relay lets a watch through only for a teacher of the student's class.
"""

from __future__ import annotations

import dataclasses
import threading

import pytest
from conftest import TAB_CAMERA, FakeTab, wait_for

from app.lab import actions
from app.lab.server import WATCH_HEADER, create_lab
from app.lab.state import TabState
from app.lessons.check import format_answer
from app.lessons.exercises import answer, draw
from app.store import Policy, open_store

pytestmark = pytest.mark.slow  # servers on sockets, threads


class RecordingTab(FakeTab):
    """A fake browser tab that keeps every frame the lab sent it (to search for a text)."""

    def __init__(self, lab, headers: dict | None = None):
        self.frames: list[bytes] = []
        if headers is None:
            super().__init__(lab)
            return
        import viser
        from websockets.sync.client import connect

        self.ws = connect(
            f"ws://127.0.0.1:{lab.port}",
            subprotocols=[f"viser-v{viser.__version__}"],
            additional_headers=headers,
            max_size=None,
            open_timeout=10,
        )
        self.received = 0
        self._reader = threading.Thread(target=self._drain, daemon=True)
        self._reader.start()
        self.send("ViewerCameraMessage", **TAB_CAMERA)

    def _drain(self) -> None:
        """Keep each frame's msgpack, unpacked (viser 1.1.1: two 8-byte lengths, then the
        zstd-compressed msgpack ``{"messages": [...]}``, then binary buffers)."""
        import zstandard

        zstd = zstandard.ZstdDecompressor()
        try:
            for frame in self.ws:
                if isinstance(frame, bytes) and len(frame) >= 16:
                    size = int.from_bytes(frame[:8], "little")
                    compressed = int.from_bytes(frame[8:16], "little")
                    inner = zstd.decompress(frame[16 : 16 + compressed], max_output_size=size)
                    self.frames.append(inner)
                self.received += 1
        except Exception:
            pass

    def saw(self, text: str) -> bool:
        data = text.encode("utf-8")
        return any(data in frame for frame in list(self.frames))


@pytest.fixture
def store(tmp_path):
    s = open_store(data_dir=tmp_path)
    yield s
    s.close()


@pytest.fixture
def lab(store):
    lab = create_lab("127.0.0.1", 0, simulate=False, store=store)
    yield lab
    lab.stop()


def _open(lab, headers: dict | None = None):
    before = set(lab.tabs)
    fake = RecordingTab(lab, headers)
    (cid,) = wait_for(lambda: set(lab.tabs) - before, 20, "a new tab")
    tab = lab.tabs[cid]
    wait_for(lambda: tab.matrices is not None, 20, "its panel")
    return fake, tab


def _join(tab, code, name, number):
    v = tab.views.account
    v.code.value, v.name.value, v.number.value = code, name, number
    v.join.value = True  # a click
    wait_for(lambda: tab.student is not None, 20, "the store's answer")
    with tab.lock:  # the tab took the store's answer under its lock: its panel is rebuilt
        pass


def _choose(tab, lesson_id):
    """Pick a lesson in the chooser, as a student does."""
    view = tab.views.lesson
    label = next(k for k, i in view._titles(tab.lang).items() if i == lesson_id)
    view.choose.value = label


def _teacher_class(store, lessons=(), policy: Policy | None = None):
    teacher = store.add_teacher("prof@example.org", "a long password!", "Prof")
    return teacher, store.create_class(
        "Dinâmica", lessons=list(lessons), teacher_id=teacher.id, policy=policy or Policy()
    )


def test_the_solution_shows_only_after_the_wrong_attempts_the_policy_asks(lab, store):
    _, klass = _teacher_class(store, [5], Policy("after_wrong", 2))
    fake, tab = _open(lab)
    _join(tab, klass.code, "Ana", "17")
    _choose(tab, 5)
    wait_for(lambda: tab.state.lesson.lesson == 5, 20, "lesson 5 open")
    lesson = lab.lessons.lessons[5]
    ex = lesson.exercises[0]
    view = tab.views.lesson
    with tab.lock:
        solution = view.feedback_text(actions.show_solution(tab.state, lesson, ex.id), ex.id)
    assert solution
    right = format_answer(answer(lesson, ex, draw(lesson, ex, tab.student.identity)))

    def press() -> str:
        view.feedback[ex.id].content = ""
        view._on_solution(ex.id)
        wait_for(lambda: "Um momento" not in view.feedback[ex.id].content, 20, "the answer")
        wait_for(lambda: view.feedback[ex.id].content, 20, "the answer")
        return view.feedback[ex.id].content

    assert "você tem 0" in press()
    view.answers[ex.id].value = "12345"
    view._on_check(ex.id)
    said = press()  # at once: the attempt may not be written yet, the tab waits for it
    assert "2 tentativas erradas (você tem 1)" in said
    assert tab.state.lesson.shown(ex.id) != "solution"
    fake.ws.ping().wait(5)  # what the lab sent so far has arrived
    assert not fake.saw(solution)  # the refused tab never received the solution's text
    view.answers[ex.id].value = "54321"
    view._on_check(ex.id)
    assert press() == solution
    assert tab.state.lesson.shown(ex.id) == "solution"
    wait_for(lambda: fake.saw(solution), 10, "the solution in the browser")  # the search works
    # The right answer does not undo it; the store holds the two wrong attempts.
    view.answers[ex.id].value = right
    view._on_check(ex.id)
    assert lab.saver.flush(10)
    assert [a.verdict for a in store.attempts(tab.student.id)] == ["wrong", "wrong", "right"]
    fake.close()


def test_a_never_policy_refuses_and_a_guest_keeps_the_solution(lab, store):
    _, klass = _teacher_class(store, [], Policy("never"))
    fake, tab = _open(lab)
    _join(tab, klass.code, "Bia", "2")
    _choose(tab, 6)
    wait_for(lambda: tab.state.lesson.lesson == 6, 20, "lesson 6 open")
    ex = lab.lessons.lessons[6].exercises[0]
    tab.views.lesson._on_solution(ex.id)
    wait_for(lambda: "não foi liberada" in tab.views.lesson.feedback[ex.id].content, 20, "never")
    # A guest: at once, as before; a guest typing a class student's identity gets none.
    gfake, guest = _open(lab)
    _choose(guest, 6)
    guest.views.lesson.student.value = "visitante"
    guest.views.lesson._on_solution(ex.id)
    assert guest.state.lesson.shown(ex.id) == "solution"
    guest.views.lesson.student.value = f"{klass.code}/2"
    guest.views.lesson._on_solution(ex.id)
    assert guest.state.lesson.shown(ex.id) != "solution"
    assert "entre na turma" in guest.views.lesson.feedback[ex.id].content
    fake.close()
    gfake.close()


def test_the_class_lessons_in_order_and_a_closed_one_cannot_be_opened(lab, store):
    _, klass = _teacher_class(store, [7, 5, 6])
    store.set_lesson(klass.code, 6, open=False)
    fake, tab = _open(lab)
    _join(tab, klass.code, "Caio", "3")
    titles = tab.views.lesson._titles(tab.lang)
    assert list(titles.values()) == [None, 7, 5, 6]
    assert "(fechada)" in next(k for k, v in titles.items() if v == 6)
    _choose(tab, 6)
    assert "fechada pelo professor" in tab.status  # refused at once
    assert tab.state.lesson.lesson is None
    assert tab.views.lesson._titles(tab.lang)[tab.views.lesson.choose.value] is None
    _choose(tab, 5)
    assert tab.state.lesson.lesson == 5
    # Closed while open: it stays, and says so; reopened, the note goes.
    store.set_lesson(klass.code, 5, open=False)
    assert lab.class_changed(klass.code) == 1
    assert tab.state.lesson.lesson == 5
    assert any(
        "foi fechada" in (h.content or "") for h in tab.views.lesson.body if hasattr(h, "content")
    )
    # Reopened in the store alone: the lab's class watcher sees it within a few seconds.
    store.set_lesson(klass.code, 5, open=True)
    store.set_lesson(klass.code, 6, open=True)
    wait_for(lambda: 6 not in tab.account.closed, 20, "the class watcher")
    with tab.lock:
        assert not any(
            "foi fechada" in (h.content or "")
            for h in tab.views.lesson.body
            if hasattr(h, "content")
        )
        assert "(fechada)" not in tab.views.lesson.choose.value
    _choose(tab, 6)
    assert tab.state.lesson.lesson == 6
    fake.close()


def _expected(state: TabState, lesson, step: str | None) -> TabState:
    """The step's setup on ``state``, computed without the tab."""
    return actions.apply_setup(state, actions.lesson_setup(lesson, step))


def test_a_pushed_step_reaches_every_tab_of_the_class_and_no_other(lab, store):
    _, klass = _teacher_class(store)
    other = store.create_class("Outra")
    fakes, tabs = [], []
    for code, number in ((klass.code, "1"), (klass.code, "2"), (other.code, "1"), (None, "")):
        fake, tab = _open(lab)
        fakes.append(fake)
        if code is not None:
            _join(tab, code, f"E{number}", number)
        tabs.append(tab)
    a1, a2, b, guest = tabs
    _choose(a2, 6)  # already in the lesson: not reopened
    wait_for(lambda: a2.state.lesson.lesson == 6, 20, "lesson 6 open")
    with a2.lock:
        a2.views.joints.sliders[0].value = 1.234  # the student had moved the arm
    before = {id(t): t.state for t in (b, guest)}
    lesson = lab.lessons.lessons[6]
    step = lesson.steps[1].id
    assert lab.push_step(klass.code, 6, step, wait=True) == 2
    for tab in (a1, a2):
        want = _expected(tab.state, lesson, step)
        got = tab.state
        assert (got.robot, got.q, got.qd, got.settings, got.playing) == (
            want.robot,
            want.q,
            want.qd,
            want.settings,
            want.playing,
        )
        assert got.lesson.lesson == 6 and step in got.lesson.done
        assert "Laboratório preparado" in tab.status or "setup" in tab.status.lower()
    assert _expected(TabState.new("planar_2r"), lesson, step).q == a1.state.q
    for tab in (b, guest):
        assert tab.state == before[id(tab)]
    with pytest.raises(ValueError):
        lab.push_step(klass.code, 6, "no-such-step")
    assert lab.push_step(klass.code, 6, None) == 2  # in the background: returns at once
    wait_for(lambda: not any(t.name == "lab-push" for t in threading.enumerate()), 20, "the push")
    want = _expected(TabState.new("planar_2r"), lesson, None)
    assert a1.state.q == a2.state.q == want.q
    for fake in fakes:
        fake.close()


def test_the_banner_is_shown_escaped_and_to_a_tab_that_joins_later(lab, store):
    _, klass = _teacher_class(store)
    fake, tab = _open(lab)
    _join(tab, klass.code, "Duda", "4")
    gfake, guest = _open(lab)
    text = "Olhem <b>aqui</b> *já* [link](http://x)"
    assert lab.show_banner(klass.code, text) == 1
    shown = tab.views.header.banner.content
    assert tab.views.header.banner.visible
    assert "&lt;b&gt;aqui&lt;\\/b&gt;" in shown and "<b>" not in shown
    assert "\\*já\\*" in shown and "\\[link\\]" in shown
    assert not guest.views.header.banner.visible
    fake2, later = _open(lab)
    _join(later, klass.code, "Edu", "5")
    assert later.views.header.banner.content == shown
    assert store.get_class(klass.code).banner == text
    lab.show_banner(klass.code, "")
    assert not tab.views.header.banner.visible
    for f in (fake, gfake, fake2):
        f.close()


def test_a_watch_tab_shows_the_students_lab_follows_it_and_saves_nothing(lab, store):
    _, klass = _teacher_class(store)
    fake, tab = _open(lab)
    _join(tab, klass.code, "Fê <i>", "6")
    student = tab.student
    with tab.lock:
        tab.views.joints.sliders[0].value = 0.5
    wfake, watch = _open(lab, {WATCH_HEADER: str(student.id)})
    assert watch.watch == student.id and watch.student is None
    wait_for(lambda: watch.state.q == tab.state.q, 20, "the student's θ")
    assert watch.views.account.who is None  # no Class folder

    def noted() -> bool:  # the watch note reaches the client a moment after the state
        panel = [m for m in list(wfake.frames) if b"somente leitura" in m]
        return any("Fê &lt;i&gt;".encode() in m for m in panel)  # the name escaped

    wait_for(noted, 20, "the watch note with the student's name, escaped")
    assert not any("Fê <i>".encode() in m for m in wfake.frames)
    with tab.lock:
        tab.views.joints.sliders[0].value = -0.75
    wait_for(lambda: watch.state.q[0] == -0.75, 20, "the change followed")
    # The watcher's inputs change nothing, here or in the student's tab; nothing is saved.
    assert lab.saver.flush(10)
    saved = store.load_state(student.id)
    watch.views.joints.sliders[1].value = 2.0
    assert watch.state.q[1] == tab.state.q[1] != 2.0
    assert lab.saver.flush(10)
    assert store.load_state(student.id) == saved
    # The student gone: the saved state is shown.
    fake.close()
    wait_for(lambda: lab.live_state(student.id) is None, 20, "the student's tab gone")
    state = TabState.from_json(saved)
    store.save_state(student.id, dataclasses.replace(state, q=(0.25, 0.125)).to_json())
    wait_for(lambda: watch.state.q == (0.25, 0.125), 20, "the saved state")
    wfake.close()


def test_the_relay_lets_a_watch_through_only_for_a_teacher_of_the_class(tmp_path):
    import httpx
    import viser
    from websockets.sync.client import connect

    from app.server import start

    servers = start("127.0.0.1", 0, engine="inline", data_dir=tmp_path)
    sockets = []
    try:
        lab = servers.lab
        store = lab.store
        app = servers._server.config.app
        assert app.state.lab is lab
        teacher, klass = _teacher_class(store)
        stranger = store.add_teacher("outro@example.org", "another password", "Outro")
        student, _ = store.join(klass.code, "Gil", "7")
        base = f"http://127.0.0.1:{servers.port}"
        page = httpx.get(f"{base}/lab/", params={"watch": str(student.id)}).text
        assert f"/lab/ws?watch={student.id}" in page
        client = f"{base}/lab/client"
        own = f"ws://127.0.0.1:{servers.port}/lab/ws?watch={student.id}"
        r = httpx.get(client, params={"websocket": own}, follow_redirects=False)
        assert r.status_code == 200

        def socket(query: str, teacher_id: str | None, header: bool = False):
            headers = {"Origin": base}
            if teacher_id is not None:
                headers["Cookie"] = f"test_teacher={teacher_id}"
            if header:
                headers[WATCH_HEADER] = str(student.id)  # a browser's own: never passed on
            before = set(lab.tabs)
            ws = connect(
                f"ws://127.0.0.1:{servers.port}/lab/ws{query}",
                additional_headers=headers,
                subprotocols=[f"viser-v{viser.__version__}"],
                max_size=None,
                open_timeout=10,
            )
            sockets.append(ws)
            import msgspec

            threading.Thread(target=lambda: [None for _ in ws], daemon=True).start()
            ws.send(msgspec.msgpack.encode({"type": "ViewerCameraMessage", **TAB_CAMERA}))
            (cid,) = wait_for(lambda: set(lab.tabs) - before, 30, "a tab through the relay")
            return lab.tabs[cid]

        def refused(query: str, teacher_id: str | None) -> int:
            from websockets.exceptions import InvalidStatus

            with pytest.raises(InvalidStatus) as e:
                socket(query, teacher_id)
            return e.value.response.status_code

        q = f"?watch={student.id}"
        installed = getattr(app.state, "teacher_auth", None)
        app.state.teacher_auth = None  # no teacher's room: refused cleanly
        assert refused(q, str(teacher.id)) == 403

        class Auth:
            def teacher_id(self, connection):
                text = connection.cookies.get("test_teacher", "")
                return int(text) if text.isdigit() else None

        app.state.teacher_auth = Auth()
        assert refused(q, None) == 401
        assert refused(q, str(stranger.id)) == 403
        assert refused("?watch=999999", str(teacher.id)) == 403
        watch = socket(q, str(teacher.id))
        assert watch.watch == student.id
        plain = socket("", None, header=True)
        assert plain.watch is None
        if installed is not None:  # the app's own: without its session cookie, 401
            app.state.teacher_auth = installed
            assert refused(q, str(teacher.id)) == 401
    finally:
        for ws in sockets:
            ws.close()
        servers.stop()
