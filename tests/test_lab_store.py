"""Students who come back to their own lab: a real store (a SQLite file in a temp folder, and a
PostgreSQL server where the conftest fixture can start one), a real lab and tabs that speak
viser's protocol. Join a class, edit a link, do a lesson step, answer (wrong, then right); the
saved state and the attempts are in the database; another tab with the resume code (and a new
lab on the same database: a restart) gets it all back; a classmate's number without its code
gets nothing."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import FakeTab, wait_for

from app.lab.server import create_lab
from app.lab.state import TabState
from app.lessons.check import format_answer
from app.lessons.exercises import answer, draw
from app.store import open_store

pytestmark = pytest.mark.slow  # servers on sockets, threads


@pytest.fixture
def store(tmp_path):
    s = open_store(data_dir=tmp_path)
    yield s
    s.close()


def _open(lab):
    before = set(lab.tabs)
    fake = FakeTab(lab)
    (cid,) = wait_for(lambda: set(lab.tabs) - before, what="a new tab")
    tab = lab.tabs[cid]
    wait_for(lambda: tab.matrices is not None, what="its panel")
    return fake, tab


def _join(tab, code, name, number):
    v = tab.views.account
    v.code.value, v.name.value, v.number.value = code, name, number
    v.join.value = True  # a click
    wait_for(lambda: tab.student is not None or "**" in (v.status.content or ""), 20, "the store")
    with tab.lock:  # the tab took the store's answer under its lock: its panel is rebuilt
        pass


def _lesson_with_exercises(lab):
    return next(les for les in lab.lessons if les.exercises and les.robot == "planar_2r")


def test_a_student_joins_works_and_comes_back_in_another_tab_and_after_a_restart(store):
    klass = store.create_class("Dinâmica 2027.1")
    lab = create_lab("127.0.0.1", 0, simulate=False, store=store)
    fakes = []
    try:
        fake, tab = _open(lab)
        fakes.append(fake)
        assert "convidado" in tab.views.account.who.content
        _join(tab, klass.code.lower(), "Ana <b>Souza</b>", "2027-001")
        student = tab.student
        assert student is not None and student.name == "Ana <b>Souza</b>"
        resume = tab.account.resume_code
        assert resume and resume in tab.views.account.who.content
        assert "<b>" not in tab.views.account.who.content  # the name shown literally
        # Work: a link edit, a lesson step, a wrong and a right answer.
        v = tab.views.inertia
        v.link.value = tab.model.link_names[1]
        v.mass.value = 3.25
        v.apply.value = True
        lesson = _lesson_with_exercises(lab)
        titles = tab.views.lesson._titles(tab.lang)
        tab.views.lesson.choose.value = next(k for k, i in titles.items() if i == lesson.id)
        tab.views.lesson.steps[0].value = True
        ex = lesson.exercises[0]
        right = format_answer(answer(lesson, ex, draw(lesson, ex, student.identity)))
        for typed in ("12345", right):
            tab.views.lesson.answers[ex.id].value = typed
            tab.views.lesson._on_check(ex.id)
        assert [a.verdict for a in tab.state.lesson.attempts] == ["wrong", "right"]
        assert lab.saver.flush(10)
        saved = TabState.from_json(store.load_state(student.id))
        assert saved == tab.state and saved.model().mass[1] == 3.25
        rows = store.attempts(student.id)
        assert [(r.answer, r.verdict) for r in rows] == [("12345", "wrong"), (right, "right")]
        assert rows[0].params == draw(lesson, ex, student.identity)  # the numbers it was asked
        # A classmate's number without the code: refused, and nothing of Ana's shown.
        fake2, other = _open(lab)
        fakes.append(fake2)
        _join(other, klass.code, "Intrusa", "2027-001")
        assert other.student is None and other.state.edits == ()
        assert "Ana" not in other.views.account.status.content
        # Another tab with the resume code: everything back.
        fake3, again = _open(lab)
        fakes.append(fake3)
        again.views.account.resume_code.value = resume.replace("-", " ").lower()
        again.views.account.resume.value = True
        wait_for(lambda: again.student is not None, 20, "the resumed student")
        with again.lock:
            pass
        assert again.state == saved
        assert again.views.joints.sliders and np.isclose(again.model.mass[1], 3.25)
    finally:
        for f in fakes:
            f.close()
        lab.stop()
    # A restart: a new lab on the same database.
    lab = create_lab("127.0.0.1", 0, simulate=False, store=store)
    try:
        fake, tab = _open(lab)
        tab.views.account.resume_code.value = resume
        tab.views.account.resume.value = True
        wait_for(lambda: tab.student is not None, 20, "the resumed student after a restart")
        with tab.lock:
            pass
        assert tab.state == saved
        assert len(store.attempts(student.id)) == 2  # nothing recorded twice on coming back
        fake.close()
    finally:
        lab.stop()


def test_a_wrong_class_code_or_resume_code_says_so_and_keeps_the_guest(store):
    lab = create_lab("127.0.0.1", 0, simulate=False, store=store)
    try:
        fake, tab = _open(lab)
        _join(tab, "ZZZZZZ", "Bia", "9")
        assert tab.student is None and "Não foi possível" in tab.views.account.status.content
        tab.views.account.resume_code.value = "AAAA-BBBB-CCCC"
        tab.views.account.resume.value = True
        wait_for(lambda: "Não foi possível" in tab.views.account.status.content, 20, "refusal")
        assert tab.student is None
        assert json.loads(tab.state.to_json())["lesson"]["attempts"] == []
        fake.close()
    finally:
        lab.stop()


def _relay_tab(servers, cookie: str | None):
    """A tab that joins through the app's relay (as a browser does), with ``cookie``."""
    import msgspec
    import viser
    from conftest import TAB_CAMERA
    from websockets.sync.client import connect

    headers = {"Origin": f"http://127.0.0.1:{servers.port}"}
    if cookie is not None:
        headers["Cookie"] = f"dinamica_resume={cookie}"
    before = set(servers.lab.tabs)
    ws = connect(
        f"ws://127.0.0.1:{servers.port}/lab/ws",
        additional_headers=headers,
        subprotocols=[f"viser-v{viser.__version__}"],
        max_size=None,
        open_timeout=10,
    )
    import threading

    threading.Thread(target=lambda: [None for _ in ws], daemon=True).start()  # drain
    ws.send(msgspec.msgpack.encode({"type": "ViewerCameraMessage", **TAB_CAMERA}))
    (cid,) = wait_for(lambda: set(servers.lab.tabs) - before, 30, "a tab through the relay")
    tab = servers.lab.tabs[cid]
    wait_for(lambda: tab.matrices is not None, 30, "its panel")
    return ws, tab


def test_a_browser_with_its_personal_link_comes_back_by_itself_on_reload(tmp_path):
    """/lab/?resume=CODE sets an HttpOnly cookie (the code leaves the address bar); every
    later tab of that browser (a reload) comes back to the student's work with no typing; a
    forged cookie is a guest; /lab/?leave forgets it."""
    import httpx

    from app.server import start

    servers = start("127.0.0.1", 0, engine="inline", data_dir=tmp_path)
    sockets = []
    try:
        store = servers.lab.store
        klass = store.create_class("Turma A")
        student, code = store.join(klass.code, "Ana", "17")
        saved = TabState.new("puma560", "en")
        store.save_state(student.id, saved.to_json())
        base = f"http://127.0.0.1:{servers.port}"
        with httpx.Client(base_url=base, follow_redirects=False) as http:
            r = http.get("/lab/", params={"resume": code.lower().replace("-", " ")})
            assert r.status_code == 303 and r.headers["location"] == "/lab/"
            cookie = r.headers["set-cookie"]
            assert f"dinamica_resume={code}" in cookie
            assert (
                "HttpOnly" in cookie and "Path=/lab" in cookie and "samesite=lax" in cookie.lower()
            )
            left = http.get("/lab/", params={"leave": ""})
            assert (
                'dinamica_resume=""' in left.headers["set-cookie"]
                or "Max-Age=0" in left.headers["set-cookie"]
            )
        ws, tab = _relay_tab(servers, code)
        sockets.append(ws)
        wait_for(lambda: tab.student is not None, 30, "the student from the cookie")
        with tab.lock:
            pass
        assert tab.student.id == student.id and tab.robot == "puma560" and tab.lang == "en"
        assert tab.state.lesson.student == student.identity
        ws2, guest = _relay_tab(servers, "ZZZZ-ZZZZ-ZZZ<")  # not a code: dropped by the relay
        sockets.append(ws2)
        ws3, forged = _relay_tab(servers, "AAAA-BBBB-CCCC")  # well-formed, unknown
        sockets.append(ws3)
        wait_for(lambda: "**" in (forged.views.account.status.content or ""), 30, "refusal")
        assert guest.student is None and forged.student is None
    finally:
        for ws in sockets:
            ws.close()
        servers.stop()


def test_a_locked_database_is_said_not_saved_and_the_work_is_saved_when_it_can(store, tmp_path):
    """Another program holds the SQLite file locked (BEGIN EXCLUSIVE): the tab goes on, its
    Class folder says "não salvo", and once the lock goes the state is written and it says
    so again."""
    import sqlite3

    klass = store.create_class("Turma B")
    lab = create_lab("127.0.0.1", 0, simulate=False, store=store)
    locker = sqlite3.connect(tmp_path / "dinamica.sqlite3", timeout=0.1, isolation_level=None)
    try:
        fake, tab = _open(lab)
        _join(tab, klass.code, "Caio", "42")
        assert lab.saver.flush(10)
        locker.execute("BEGIN EXCLUSIVE")
        tab.views.joints.sliders[0].value = 0.4321  # a change to save
        wait_for(lambda: "Não salvo" in tab.views.account.who.content, 30, "'não salvo'")
        assert tab.q[0] == 0.4321  # the lab went on
        locker.execute("ROLLBACK")
        wait_for(lambda: "Não salvo" not in tab.views.account.who.content, 30, "saved again")
        assert lab.saver.flush(10)
        saved = TabState.from_json(store.load_state(tab.student.id))
        assert saved.q[0] == 0.4321
        fake.close()
    finally:
        locker.close()
        lab.stop()
