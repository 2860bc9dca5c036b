"""A class that keeps its work, in a real browser (issue 13, acceptance 2): Playwright driving
Debian's Chromium against ``app.server.start`` with a real store (a SQLite file in a temp data
folder).

One flow, one test: browser context A joins the class in the lab's Class folder and follows its
personal link (``/lab/?resume=CODE``: an HttpOnly cookie); edits a link's mass, opens a lesson
with exercises, does its first guided step, answers its first exercise wrong then right; the
saver writes it (the store holds the tab's state and the two attempts). A reload brings the new
tab back by itself to the same state; so does a restart of the server on the same data folder
(the cookie is the host's, whatever the port). Context B (no cookie) joining with the same
student number is refused and sees none of A's work. Screenshots go to ``test-artifacts/``.

Patient like ``tests/test_browser.py`` (SwiftShader on a loaded 2-core machine): every input
is followed by a poll of the server's tab, then of the page; waits are for states, with 60 s
limits. Skipped, with the reason shown, where Playwright or ``chromium`` is not installed.
"""

from __future__ import annotations

import time
from urllib.parse import urlsplit

import numpy as np
from conftest import (
    BROWSER_MARKS,
    LAB_LANG,
    a_lesson_to_do,
    choose,
    class_folder_open,
    new_tab,
    page_wait,
    save_screenshot,
    settled,
    shown,
    text_input,
    type_into,
)

from app.dynamics import mass_matrix
from app.i18n import t

pytestmark = BROWSER_MARKS  # a real browser (Playwright, chromium), servers, a database

LANG = LAB_LANG
NAME, NUMBER = "Ana Souza", "2027-001"
MASS = 3.25  # kg, the edited link's new mass
WRONG = "12345"


# ------------------------------------------------------------------------------ helpers


def page_matrix(page, name: str = "M") -> np.ndarray:
    """Table ``name`` of the page's matrices panel, from the cells' ``data-v`` values."""
    cells = page.evaluate(
        """name => [...document.querySelectorAll(`[data-m="${name}"]`)]
             .map(td => [td.dataset.ij, td.dataset.v])""",
        name,
    )
    assert cells, f"no {name} table in the page"
    index = [tuple(int(k) for k in ij.split(",")) for ij, _ in cells]
    out = np.full((1 + max(i for i, _ in index), 1 + max(j for _, j in index)), np.nan)
    for (i, j), (_, v) in zip(index, cells, strict=True):
        out[i, j] = float(v)
    return out


def page_shows_M(page, model, q) -> bool:
    """The page's M equals app.dynamics.mass_matrix of ``model`` at ``q``."""
    try:
        shown = page_matrix(page)
    except AssertionError:  # the panel is being replaced
        return False
    engine = mass_matrix(model, np.array(q))
    return shown.shape == engine.shape and np.allclose(shown, engine, rtol=1e-12, atol=1e-15)


def choose_link(page, tab, index: int) -> None:
    """The inertia editor on link ``index``; wait until the page's mass field shows its mass."""
    name = tab.model.link_names[index]
    choose(page, t("link", LANG), name)
    page_wait(page, lambda: tab.views.inertia.link_index == index, f"the editor on {name}")
    mass = float(tab.model.mass[index])
    field = page.get_by_label(t("mass", LANG), exact=True)

    def shows_mass():
        try:
            return np.isclose(float(field.input_value()), mass, rtol=1e-9)
        except ValueError:
            return False

    page_wait(page, shows_mass, f"{name}'s mass {mass} in the page")


def the_work_is_shown(page, tab, lesson, edited_model) -> None:
    """The page shows A's work: the lesson open with its step done and both verdicts' last
    (✓), M of the edited model, the edited mass in the editor, and who is working."""
    state = tab.state
    shown(page, lesson.title[LANG]).wait_for()
    shown(page, t("lesson_progress", LANG, done=1, total=len(lesson.steps))).wait_for()
    shown(page, t("lesson_right", LANG, tol="").split(" (")[0]).wait_for()
    page.get_by_role("tab", name=t("folder_matrices", LANG)).click()
    page_wait(page, lambda: page_shows_M(page, edited_model, state.q), "M of the edited model")
    choose_link(page, tab, 1)
    assert float(page.get_by_label(t("mass", LANG), exact=True).input_value()) == MASS
    class_folder_open(page)
    shown(page, NAME).wait_for()
    shown(page, tab.account.resume_code).wait_for()


# ------------------------------------------------------------------------------ the test


def test_a_student_keeps_their_work_and_a_classmate_cannot_take_it(running, new_page):
    from app.lab.state import TabState
    from app.lessons.check import format_answer
    from app.lessons.exercises import answer, draw

    t0 = time.monotonic()
    servers = running.start()
    store = servers.lab.store
    assert store is not None, "the app was started without its store"
    klass = store.create_class("Turma")

    # ---- 1. A joins the class and follows their personal link (the cookie).
    page = new_page()
    tab = new_tab(page, servers.lab, lambda: page.goto(servers.url + "lab/"), "A opens the lab")
    account = tab.views.account
    assert tab.student is None and account.join is not None, "the Class folder has no join"
    type_into(page, t("class_code", LANG), klass.code, account.code, "the class code")
    type_into(page, t("class_name", LANG), NAME, account.name, "the name")
    type_into(page, t("class_number", LANG), NUMBER, account.number, "the student number")
    page.get_by_role("button", name=t("class_join", LANG)).click()
    student = settled(page, tab, "A joined")
    assert (student.name, student.number, student.class_code) == (NAME, NUMBER, klass.code)
    resume = tab.account.resume_code
    assert resume and resume in tab.views.account.who.content
    class_folder_open(page)  # it folds once the student is known
    shown(page, resume).wait_for()
    link = page.get_by_role("link", name="o seu link pessoal")
    assert link.get_attribute("href") == f"/lab/?resume={resume}"
    save_screenshot(page, "class-joined.png")
    tab = new_tab(page, servers.lab, link.click, "A follows the personal link")
    assert urlsplit(page.url).path == "/lab/client", page.url  # the code left the address
    cookies = page.context.cookies()
    assert [(c["name"], c["value"], c["httpOnly"]) for c in cookies] == [
        ("dinamica_resume", resume, True)
    ], cookies
    assert settled(page, tab, "the personal link") == student

    # ---- 2. A works: a link's mass, a lesson's first step, its first exercise (✗, then ✓).
    lab, inertia = servers.lab, tab.views.inertia
    model0 = tab.model
    assert model0.n >= 2 and model0.mass[1] != MASS
    choose_link(page, tab, 1)
    field = page.get_by_label(t("mass", LANG), exact=True)
    field.fill(str(MASS))
    page_wait(page, lambda: inertia.mass.value == MASS, "the typed mass on the server")
    page.get_by_role("button", name=t("apply", LANG), exact=True).click()
    page_wait(page, lambda: tab.model.mass[1] == MASS, "the edited mass in the tab's model")
    edited = tab.model
    assert len(tab.state.edits) == 1

    lesson = a_lesson_to_do(lab)
    title = f"{lesson.id}. {lesson.title[LANG]}"
    page.get_by_role("tab", name=t("folder_lesson", LANG)).click()
    choose(page, t("lesson_choose", LANG), title)
    page_wait(page, lambda: tab.state.lesson.lesson == lesson.id, f"lesson {lesson.id} open")
    shown(page, lesson.title[LANG]).wait_for()
    step = lesson.steps[0]
    page.get_by_role("button", name=t("lesson_step", LANG, k=1)).click()
    page_wait(page, lambda: step.id in tab.state.lesson.done, "the first step done")
    assert tab.model.mass[1] == MASS, "the lesson took the edit away"

    ex = lesson.exercises[0]
    assert tab.state.lesson.student == student.identity  # the numbers: the student's place
    params = draw(lesson, ex, student.identity)
    right = format_answer(answer(lesson, ex, params))
    assert right != WRONG
    label = t("lesson_answer", LANG, k=1, unit=ex.unit or "—")
    wrong_shown = t("lesson_wrong", LANG, hint="").split(".")[0]  # "✗ Ainda não"
    right_shown = t("lesson_right", LANG, tol="").split(" (")[0]  # "✓ Correto"
    tries = ((WRONG, "wrong", wrong_shown), (right, "right", right_shown))
    for k, (typed, verdict, mark) in enumerate(tries):
        box = text_input(page, label)
        box.fill(typed)
        box.press("Enter")
        page_wait(
            page,
            lambda typed=typed: str(tab.views.lesson.answers[ex.id].value) == typed,
            f"the answer {typed!r} on the server",
        )
        page.get_by_role("button", name=t("lesson_check", LANG, k=1)).click()
        page_wait(page, lambda k=k: len(tab.state.lesson.attempts) == k + 1, f"attempt {k + 1}")
        assert tab.state.lesson.attempts[-1].verdict == verdict
        page_wait(
            page,
            lambda mark=mark: tab.views.lesson.feedback[ex.id].content.startswith(mark),
            f"the feedback {mark}",
        )
        shown(page, mark).wait_for()

    assert lab.saver.flush(30), "the saver did not write within 30 s"
    worked = tab.state
    saved = TabState.from_json(store.load_state(student.id))
    assert saved == worked
    assert saved.model().mass[1] == MASS and step.id in saved.lesson.done
    rows = store.attempts(student.id)
    assert [(r.lesson, r.exercise, r.answer, r.verdict) for r in rows] == [
        (lesson.id, ex.id, WRONG, "wrong"),
        (lesson.id, ex.id, right, "right"),
    ]
    assert all(r.params == params for r in rows)  # the numbers it was asked with

    # ---- 3. A reloads: the new tab comes back by itself.
    tab = new_tab(page, lab, page.reload, "A reloads")
    assert settled(page, tab, "the reload") == student
    assert tab.state == worked
    the_work_is_shown(page, tab, lesson, edited)
    save_screenshot(page, "class-reloaded.png")
    assert lab.saver.flush(30)
    assert len(store.attempts(student.id)) == 2  # nothing recorded twice on coming back

    # ---- 4. The server restarts on the same data folder (a new port, the same host).
    running.stop()
    servers = running.start()  # a port of its own: the cookie is the host's, whatever the port
    lab, store = servers.lab, servers.lab.store
    assert store.load_state(student.id) is not None
    tab = new_tab(page, lab, lambda: page.goto(servers.url + "lab/"), "A after the restart")
    assert settled(page, tab, "the restart") == student
    assert tab.state == worked
    the_work_is_shown(page, tab, lesson, edited)
    save_screenshot(page, "class-restarted.png")
    assert [(r.answer, r.verdict) for r in store.attempts(student.id)] == [
        (WRONG, "wrong"),
        (right, "right"),
    ]

    # ---- 5. B, in a browser without the cookie, joins with A's student number: refused.
    other = new_page()
    assert other.context.cookies() == []
    b = new_tab(other, lab, lambda: other.goto(servers.url + "lab/"), "B opens the lab")
    fresh = b.state
    assert b.student is None and b.views.account.join is not None
    type_into(other, t("class_code", LANG), klass.code, b.views.account.code, "B's class code")
    type_into(other, t("class_name", LANG), "Intrusa", b.views.account.name, "B's name")
    type_into(other, t("class_number", LANG), NUMBER, b.views.account.number, "B's number")
    other.get_by_role("button", name=t("class_join", LANG)).click()
    refused = t("class_refused", LANG, reason="").strip(" —*")
    page_wait(other, lambda: refused in (b.account.message or ""), "B refused")
    shown(other, refused).wait_for()
    shown(other, t("store.number_taken", LANG, number=NUMBER, code=klass.code)).wait_for()
    save_screenshot(other, "class-refused.png")
    with b.lock:
        state_b = b.state
        assert b.student is None and not b.account.resume_code
    assert state_b == fresh  # nothing of A's came to B
    assert state_b.edits == () and state_b.lesson.lesson is None
    assert state_b.lesson.done == () and state_b.lesson.attempts == ()
    assert state_b.lesson.student != student.identity
    assert page_shows_M(other, fresh.model(), fresh.q) and not page_shows_M(other, edited, fresh.q)
    html = other.content()
    assert resume not in html and resume.replace("-", "") not in html
    assert NAME not in html
    assert other.context.cookies() == []
    # … and A's work is untouched.
    assert lab.saver.flush(30)
    assert TabState.from_json(store.load_state(student.id)) == worked
    assert len(store.attempts(student.id)) == 2
    assert tab.state == worked and tab.student == student

    assert new_page.outside == [], f"requests outside 127.0.0.1: {new_page.outside}"
    assert new_page.errors == [], f"errors in the pages: {new_page.errors}"
    print(f"the flow took {time.monotonic() - t0:.0f} s")
