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

import io
import shutil
import time
from pathlib import Path
from urllib.parse import urlsplit

import numpy as np
import pytest

from app.dynamics import mass_matrix
from app.i18n import t

try:
    from playwright import sync_api
except ImportError:
    sync_api = None
CHROMIUM = shutil.which("chromium")
pytestmark = [
    pytest.mark.slow,  # a real browser (Playwright, chromium), servers, a database
    pytest.mark.skipif(
        sync_api is None, reason="Playwright is not installed (pip install playwright)"
    ),
    pytest.mark.skipif(
        CHROMIUM is None, reason="Debian chromium is not installed (apt-get install chromium)"
    ),
]

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
VIEWPORT = {"width": 1400, "height": 900}
LOCAL_HOSTS = {"127.0.0.1", "localhost"}
ARTIFACTS = Path(__file__).resolve().parents[1] / "test-artifacts"
TIMEOUT = 60.0  # seconds; SwiftShader on 2 loaded cores is slow, a healthy wait ends in ~1 s
LANG = "pt"
NAME, NUMBER = "Ana Souza", "2027-001"
MASS = 3.25  # kg, the edited link's new mass
WRONG = "12345"

OUTSIDE: list[str] = []  # requests to a host other than 127.0.0.1 / localhost
PAGE_ERRORS: list[str] = []  # uncaught errors in the pages


def wait_for(page, predicate, what: str, timeout: float = TIMEOUT):
    """Poll ``predicate`` until it returns something true; fail with ``what`` on timeout.

    Waits with ``page.wait_for_timeout`` (Playwright's sync API runs the page's events only
    while one of its calls is in progress)."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}")
        page.wait_for_timeout(50)


def is_local(url: str) -> bool:
    parts = urlsplit(url)
    if parts.scheme in ("data", "blob", "about"):
        return True
    return parts.hostname in LOCAL_HOSTS


# ------------------------------------------------------------------------------ fixtures


class Running:
    """The app on ``data_dir``'s store: :meth:`start` (a new port each time), :meth:`stop`."""

    def __init__(self, data_dir: Path):
        self.data_dir, self.servers = data_dir, None

    def start(self):
        from app.server import start

        assert self.servers is None
        self.servers = start("127.0.0.1", 0, data_dir=self.data_dir)
        return self.servers

    def stop(self) -> None:
        servers, self.servers = self.servers, None
        if servers is not None:
            servers.stop()


@pytest.fixture
def running(tmp_path):
    app = Running(tmp_path)
    yield app
    app.stop()


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


def _guard(route) -> None:
    url = route.request.url
    if is_local(url):
        route.continue_()
    else:
        OUTSIDE.append(url)
        route.abort()


@pytest.fixture
def new_page(browser):
    """new_page() → a page in a fresh context (no cookies) whose outside requests are recorded
    and aborted."""
    contexts = []

    def _new():
        context = browser.new_context(viewport=VIEWPORT, locale="pt-BR", service_workers="block")
        context.route("**/*", _guard)
        contexts.append(context)
        page = context.new_page()
        page.set_default_timeout(TIMEOUT * 1000)
        page.on("pageerror", lambda e: PAGE_ERRORS.append(str(e)))
        page.on("websocket", lambda ws: None if is_local(ws.url) else OUTSIDE.append(ws.url))
        return page

    yield _new
    for context in contexts:
        context.close()


# ------------------------------------------------------------------------------ helpers


def new_tab(page, lab, go, what: str):
    """Do ``go()`` (open, reload, follow a link) and return the new server-side tab once the
    page has its panel."""
    before = set(lab.tabs)
    go()
    new = wait_for(page, lambda: set(lab.tabs) - before, f"a new tab on the server ({what})")
    assert len(new) == 1, new
    tab = lab.tabs[new.pop()]
    wait_for(page, lambda: tab.matrices is not None, f"the tab's matrices ({what})")
    page.get_by_text(t("folder_class", LANG), exact=True).first.wait_for()
    return tab


def settled(page, tab, what: str):
    """Wait until the tab came back to a student by itself (the cookie); return the student."""
    student = wait_for(page, lambda: tab.student, f"the tab back to its student ({what})")
    with tab.lock:  # the tab took the store's answer under its lock: its panel is rebuilt
        pass
    return student


def text_input(page, label: str):
    """viser's text input whose label reads ``label`` (a text input's label does not point at
    its input: the input is found beside it)."""
    row = page.locator("label", has_text=label).first.locator(
        "xpath=ancestor::div[contains(@class, 'mantine-Flex-root')][1]"
    )
    return row.locator("input").first


def type_into(page, label: str, text: str, handle, what: str) -> None:
    """Type ``text`` into the text input ``label``; wait until the server's ``handle`` has it."""
    box = text_input(page, label)
    box.fill(text)
    box.press("Enter")
    wait_for(page, lambda: str(handle.value) == text, what)


def class_folder_open(page) -> None:
    """Open the Class folder if it is folded (it folds once the student is known)."""
    folder = page.get_by_text(t("folder_class", LANG), exact=True).first
    folder.wait_for()
    marker = page.get_by_role("link", name="o seu link pessoal")
    if marker.count() and marker.first.is_visible():
        return
    folder.click()
    marker.first.wait_for(state="visible")


def shown(page, text: str):
    """The first element in sight whose text contains ``text``."""
    return page.get_by_text(text, exact=False).locator("visible=true").first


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


def choose(page, label: str, option: str) -> None:
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def choose_link(page, tab, index: int) -> None:
    """The inertia editor on link ``index``; wait until the page's mass field shows its mass."""
    name = tab.model.link_names[index]
    choose(page, t("link", LANG), name)
    wait_for(page, lambda: tab.views.inertia.link_index == index, f"the editor on {name}")
    mass = float(tab.model.mass[index])
    field = page.get_by_label(t("mass", LANG), exact=True)

    def shows_mass():
        try:
            return np.isclose(float(field.input_value()), mass, rtol=1e-9)
        except ValueError:
            return False

    wait_for(page, shows_mass, f"{name}'s mass {mass} in the page")


def rendered(page, frames: int = 3) -> None:
    """Let the page draw a few animation frames (the WebGL canvas is slow on SwiftShader)."""
    page.evaluate(
        """n => new Promise(done => {
             const tick = k => k <= 0 ? done() : requestAnimationFrame(() => tick(k - 1));
             tick(n);
           })""",
        frames,
    )


def close_webgl_notice(page) -> None:
    """Dismiss viser's "Software WebGL rendering detected" notice (SwiftShader) and wait until
    it is gone, so that a screenshot shows the lab."""
    notice = page.locator(".mantine-Notification-root").filter(has_text="WebGL").first
    try:
        notice.wait_for(state="visible", timeout=10_000)
    except sync_api.TimeoutError:  # a browser with a GPU: no notice
        return
    notice.locator("button").first.click()
    notice.wait_for(state="detached")


def save_screenshot(page, name: str) -> Path:
    """Save ``test-artifacts/<name>`` and check it is a real, non-blank PNG of the page."""
    from PIL import Image  # Pillow comes with viser (through imageio)

    close_webgl_notice(page)
    rendered(page)
    ARTIFACTS.mkdir(exist_ok=True)
    path = ARTIFACTS / name
    page.screenshot(path=str(path))
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert len(data) > 20_000, f"{path} is only {len(data)} bytes"
    with Image.open(io.BytesIO(data)) as image:
        assert image.size == (VIEWPORT["width"], VIEWPORT["height"]), image.size
        colours = image.convert("RGB").getcolors(maxcolors=1 << 20)
    assert colours is None or len(colours) > 200, f"{path} looks blank ({len(colours)} colours)"
    return path


def a_lesson_to_do(lab):
    """A lesson on the lab's default robot (the edit stays) with exercises, whose setup and
    first step leave the arm paused (the state holds still while it is compared)."""
    for lesson in lab.lessons:
        if (
            lesson.exercises
            and lesson.steps
            and lesson.robot == lab.default_robot
            and not lesson.lab.get("play")
            and not lesson.steps[0].setup.get("play")
        ):
            return lesson
    pytest.fail("no lesson with exercises on the default robot that leaves the arm paused")


def the_work_is_shown(page, tab, lesson, edited_model) -> None:
    """The page shows A's work: the lesson open with its step done and both verdicts' last
    (✓), M of the edited model, the edited mass in the editor, and who is working."""
    state = tab.state
    shown(page, lesson.title[LANG]).wait_for()
    shown(page, t("lesson_progress", LANG, done=1, total=len(lesson.steps))).wait_for()
    shown(page, t("lesson_right", LANG, tol="").split(" (")[0]).wait_for()
    page.get_by_role("tab", name=t("folder_matrices", LANG)).click()
    wait_for(page, lambda: page_shows_M(page, edited_model, state.q), "M of the edited model")
    choose_link(page, tab, 1)
    assert float(page.get_by_label(t("mass", LANG), exact=True).input_value()) == MASS
    class_folder_open(page)
    shown(page, NAME).wait_for()
    shown(page, tab.account.resume_code).wait_for()


# ------------------------------------------------------------------------------ the test


def test_a_student_keeps_their_work_and_a_classmate_cannot_take_it(running, new_page):
    from app.lab.state import TabState
    from app.lessons.check import _format_answer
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
    wait_for(page, lambda: inertia.mass.value == MASS, "the typed mass on the server")
    page.get_by_role("button", name=t("apply", LANG), exact=True).click()
    wait_for(page, lambda: tab.model.mass[1] == MASS, "the edited mass in the tab's model")
    edited = tab.model
    assert len(tab.state.edits) == 1

    lesson = a_lesson_to_do(lab)
    title = f"{lesson.id}. {lesson.title[LANG]}"
    page.get_by_role("tab", name=t("folder_lesson", LANG)).click()
    choose(page, t("lesson_choose", LANG), title)
    wait_for(page, lambda: tab.state.lesson.lesson == lesson.id, f"lesson {lesson.id} open")
    shown(page, lesson.title[LANG]).wait_for()
    step = lesson.steps[0]
    page.get_by_role("button", name=t("lesson_step", LANG, k=1)).click()
    wait_for(page, lambda: step.id in tab.state.lesson.done, "the first step done")
    assert tab.model.mass[1] == MASS, "the lesson took the edit away"

    ex = lesson.exercises[0]
    assert tab.state.lesson.student == student.identity  # the numbers: the student's place
    params = draw(lesson, ex, student.identity)
    right = _format_answer(answer(lesson, ex, params))
    assert right != WRONG
    label = t("lesson_answer", LANG, k=1, unit=ex.unit or "—")
    wrong_shown = t("lesson_wrong", LANG, hint="").split(".")[0]  # "✗ Ainda não"
    right_shown = t("lesson_right", LANG, tol="").split(" (")[0]  # "✓ Correto"
    tries = ((WRONG, "wrong", wrong_shown), (right, "right", right_shown))
    for k, (typed, verdict, mark) in enumerate(tries):
        box = text_input(page, label)
        box.fill(typed)
        box.press("Enter")
        wait_for(
            page,
            lambda typed=typed: str(tab.views.lesson.answers[ex.id].value) == typed,
            f"the answer {typed!r} on the server",
        )
        page.get_by_role("button", name=t("lesson_check", LANG, k=1)).click()
        wait_for(page, lambda k=k: len(tab.state.lesson.attempts) == k + 1, f"attempt {k + 1}")
        assert tab.state.lesson.attempts[-1].verdict == verdict
        wait_for(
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
    wait_for(other, lambda: refused in (b.account.message or ""), "B refused")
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

    assert OUTSIDE == [], f"requests outside 127.0.0.1: {OUTSIDE}"
    assert PAGE_ERRORS == [], f"errors in the pages: {PAGE_ERRORS}"
    print(f"the flow took {time.monotonic() - t0:.0f} s")
