"""The teacher's room in real browsers (issue 14's browser acceptance): Playwright driving
Debian's Chromium against ``app.server.start`` with a real store (a SQLite file in a temp data
folder); one teacher context at a projector's 1280×720 and three student contexts.

The teacher signs in, creates a class through the page (one lesson, solutions "after 2 wrong
attempts") and pushes the lesson to the class; three students join in the lab and answer its
first exercise (A right; B wrong twice; C wrong once). The roster, which reloads itself every
2 s, shows each student's counts; the teacher pushes the lesson's first step and every
student's lab takes its setup (checked by the lesson checker's own reading of a setup,
``app.lessons.check.setup_state_problems``); the banner reaches every lab; the solution reaches
B (after the second wrong answer) and never C's page; the teacher watches B's lab read-only;
the gradebook CSV the teacher downloads
has the three students with the counts worked out here. Screenshots of the teacher's pages and
a student's lab go to ``test-artifacts/``.
"""

from __future__ import annotations

import csv
import io
import time

from conftest import (
    BROWSER_MARKS,
    LAB_LANG,
    a_lesson_to_do,
    new_tab,
    page_wait,
    save_screenshot,
    settled,
    shown,
    text_input,
    type_into,
)

from app.i18n import t

pytestmark = BROWSER_MARKS

PROJECTOR = {"width": 1280, "height": 720}
EMAIL, PASSWORD = "ana.lima@escola.br", "a senha da professora"
STUDENTS = [("Bia <Souza>", "2027001"), ("Caio; Drop", "2027002"), ("Dani & Co", "2027003")]
WRONG = "12345"
BANNER = "Todos: olhem o passo 1 <agora>"
LANG = LAB_LANG


def answer_with(page, tab, ex, k: int, typed: str) -> None:
    """Type ``typed`` as the answer to exercise ``k`` and check it; wait for the new attempt."""
    before = len(tab.state.lesson.attempts)
    box = text_input(page, t("lesson_answer", LANG, k=k, unit=ex.unit or "—"))
    box.fill(typed)
    box.press("Enter")
    page_wait(
        page, lambda: str(tab.views.lesson.answers[ex.id].value) == typed, f"answer {typed!r}"
    )
    page.get_by_role("button", name=t("lesson_check", LANG, k=k)).click()
    page_wait(page, lambda: len(tab.state.lesson.attempts) == before + 1, "the attempt")


def test_a_teacher_runs_a_class_of_three_live(running, new_page):
    from app.lab import actions
    from app.lessons.check import format_answer, setup_state_problems
    from app.lessons.exercises import answer, draw
    from app.lessons.routes import describe

    t0 = time.monotonic()
    servers = running.start()
    lab, store = servers.lab, servers.lab.store
    ana = store.add_teacher(EMAIL, PASSWORD, "Ana Lima")
    lesson = a_lesson_to_do(lab)
    ex, step = lesson.exercises[0], lesson.steps[0]

    # ---- the teacher signs in and creates the class through the pages
    teacher = new_page(viewport=PROJECTOR)
    teacher.goto(servers.url + "teacher/?lang=pt")
    teacher.fill("input[name=email]", EMAIL)
    teacher.fill("input[name=password]", PASSWORD)
    teacher.locator("form[action$='/teacher/signin'] button[type=submit]").click()
    teacher.goto(servers.url + "teacher/classes/new")
    teacher.fill("input[name=name]", "Dinâmica 2027.1")
    teacher.fill("input[name=lessons_text]", str(lesson.id))
    teacher.select_option("select[name=policy]", "after_wrong")
    teacher.fill("input[name=wrong]", "2")
    teacher.locator("form[action$='/teacher/classes/new'] button[type=submit]").click()
    klass = page_wait(teacher, lambda: store.classes_of(ana.id), "the class in the store")[0]
    assert klass.lessons == (lesson.id,) and (klass.policy.kind, klass.policy.wrong) == (
        "after_wrong",
        2,
    )
    class_page = f"{servers.url}teacher/classes/{klass.code}"
    teacher.goto(class_page)
    shown(teacher, klass.code).wait_for()

    # ---- three students join the class in their labs
    students = []
    for name, number in STUDENTS:
        page = new_page()
        tab = new_tab(page, lab, lambda page=page: page.goto(servers.url + "lab/"), name)
        account = tab.views.account
        type_into(page, t("class_code", LANG), klass.code, account.code, "the class code")
        type_into(page, t("class_name", LANG), name, account.name, "the name")
        type_into(page, t("class_number", LANG), number, account.number, "the number")
        page.get_by_role("button", name=t("class_join", LANG)).click()
        student = settled(page, tab, f"{name} joined")
        assert (student.name, student.number) == (name, number)
        students.append((page, tab, student))

    # ---- "everyone, look at this": the lesson pushed; every lab opens it
    teacher.goto(class_page)
    teacher.select_option("select[name=target]", str(lesson.id))
    teacher.locator("form[action$='/push'] button[type=submit]").click()
    shown(teacher, t("teacher_pushed", "pt", tabs=3)).wait_for()
    for page, tab, _ in students:
        page_wait(page, lambda tab=tab: tab.state.lesson.lesson == lesson.id, "the lesson open")
        page.get_by_role("tab", name=t("folder_lesson", LANG)).click()
        shown(page, lesson.title[LANG]).wait_for()

    # ---- they answer: A right; B wrong twice; C wrong once
    (pa, ta, sa), (pb, tb, sb), (pc, tc, sc) = students
    right = {}
    for _, _, student in students:
        params = draw(lesson, ex, student.identity)
        right[student.id] = format_answer(answer(lesson, ex, params))
        assert right[student.id] != WRONG
    answer_with(pa, ta, ex, 1, right[sa.id])
    answer_with(pb, tb, ex, 1, WRONG)
    answer_with(pb, tb, ex, 1, WRONG)
    answer_with(pc, tc, ex, 1, WRONG)
    assert lab.saver.flush(30), "the saver did not write within 30 s"
    saved_at = time.monotonic()

    # ---- the roster (it reloads itself every 2 s) shows each one's progress
    teacher.goto(f"{class_page}/roster")
    refresh = teacher.locator("meta[http-equiv=refresh]").get_attribute("content")
    assert float(refresh) <= 2, refresh
    n_ex, n_steps = len(lesson.exercises), len(lesson.steps)
    expected = {
        sa.name: t("teacher_cell", "pt", done=0, steps=n_steps, right=1, attempted=1),
        sb.name: t("teacher_cell", "pt", done=0, steps=n_steps, right=0, attempted=1),
        sc.name: t("teacher_cell", "pt", done=0, steps=n_steps, right=0, attempted=1),
    }

    def roster_shows() -> bool:
        rows = teacher.locator("table.roster tbody tr")
        texts = [rows.nth(i).inner_text() for i in range(rows.count())]
        return all(
            any(name in row and cell in row for row in texts) for name, cell in expected.items()
        )

    page_wait(teacher, roster_shows, "the three students' progress in the roster")
    print(f"roster showed the answers {time.monotonic() - saved_at:.1f} s after they were saved")
    html = teacher.content()
    assert "<Souza>" not in html and "&lt;Souza&gt;" in html  # a name is text, never markup
    save_screenshot(teacher, "teacher-roster.png", lab=False, min_bytes=5_000, min_colours=2)

    # ---- the teacher pushes the first step: every lab takes its setup
    teacher.goto(class_page)
    teacher.select_option("select[name=target]", f"{lesson.id}:{step.id}")
    teacher.locator("form[action$='/push'] button[type=submit]").click()
    shown(teacher, t("teacher_pushed", "pt", tabs=3)).wait_for()
    setup = actions.lesson_setup(lesson, step.id)
    for page, tab, _ in students:
        page_wait(page, lambda tab=tab: step.id in tab.state.lesson.done, "the step done")
        assert setup_state_problems(setup, tab.state) == []
        shown(page, t("lesson_progress", LANG, done=1, total=n_steps)).wait_for()

    # ---- a banner to the class
    teacher.goto(class_page)
    teacher.fill("form[action$='/banner'] input[name=text]", BANNER)
    teacher.locator("form[action$='/banner'] button[type=submit]").click()
    for page, _, _ in students:
        shown(page, BANNER).wait_for()
    save_screenshot(pb, "teacher-pushed-lab.png")

    # ---- solutions under "after 2 wrong attempts": B (2 wrong) sees it, C (1 wrong) never
    solution_button = t("lesson_show_solution", LANG, k=1)
    solution = {  # the answer as a solution shows it, and the words a solution begins with
        s.id: describe(answer(lesson, ex, draw(lesson, ex, s.identity))) for s in (sb, sc)
    }
    opening = t("lesson_solution", LANG, solution="", answer="", unit="").split(":")[0]
    pc.get_by_role("button", name=solution_button).click()
    refusal = t("lesson_solution_after_wrong", LANG, need=2, wrong=1)
    page_wait(pc, lambda: refusal in tc.views.lesson.feedback[ex.id].content, "C refused")
    shown(pc, refusal.split(" (")[0]).wait_for()
    assert solution[sc.id] not in pc.content(), "C's page got the answer before it was allowed"
    assert opening not in tc.views.lesson.feedback[ex.id].content
    pb.get_by_role("button", name=solution_button).click()
    page_wait(
        pb, lambda: solution[sb.id] in tb.views.lesson.feedback[ex.id].content, "B's solution"
    )
    shown(pb, opening).wait_for()
    assert solution[sc.id] not in pc.content()

    # ---- the class page, the join sheet and one student's page, on the projector
    teacher.goto(class_page)
    save_screenshot(teacher, "teacher-class.png", lab=False, min_bytes=5_000, min_colours=2)
    teacher.goto(f"{class_page}/sheet")
    shown(teacher, klass.code).wait_for()
    save_screenshot(teacher, "teacher-sheet.png", lab=False, min_bytes=5_000, min_colours=2)
    teacher.goto(f"{class_page}/students/{sb.id}")
    assert teacher.content().count(WRONG) >= 2  # both wrong attempts, in time order
    save_screenshot(teacher, "teacher-student.png", lab=False, min_bytes=5_000, min_colours=2)

    # ---- B's lab opened read-only from the student's page: B's state, saved by nobody
    before = set(lab.tabs)
    teacher.goto(f"{servers.url}lab/?watch={sb.id}")
    (cid,) = page_wait(teacher, lambda: set(lab.tabs) - before, "the teacher's watch tab")
    watch = lab.tabs[cid]
    assert watch.watch == sb.id and watch.student is None
    page_wait(  # the tab is listed a moment before its state is set
        teacher,
        lambda: watch.state is not None and watch.state.lesson == tb.state.lesson,
        "B's lesson in the watch",
    )
    assert watch.state.q == tb.state.q and watch.state.edits == tb.state.edits
    shown(teacher, t("watch_note", LANG, name="", number=sb.number).split("**")[0]).wait_for()
    shown(teacher, sb.name).wait_for()
    save_screenshot(teacher, "teacher-watch.png")

    # ---- the gradebook the teacher downloads
    reply = teacher.request.get(
        f"{servers.url}api/teacher/classes/{klass.code}/gradebook.csv?lang=pt"
    )
    assert reply.status == 200, reply.text()
    text = reply.body().decode("utf-8")
    assert text.startswith("\ufeff")
    table = list(csv.reader(io.StringIO(text[1:]), delimiter=";"))
    header, body = table[0], table[1:]
    by_number = {row[0]: dict(zip(header, row, strict=True)) for row in body}
    assert set(by_number) == {number for _, number in STUDENTS}
    column = t("gradebook.exercise", "pt", lesson=lesson.id, exercise=ex.id)
    total = t("gradebook.total", "pt", max=n_ex)
    counts = {
        number: (by_number[number][column], by_number[number][total]) for _, number in STUDENTS
    }
    assert counts == {"2027001": ("1", "1"), "2027002": ("0", "0"), "2027003": ("0", "0")}
    assert by_number["2027002"][t("gradebook.name", "pt")] == "Caio; Drop"

    assert new_page.outside == [], f"requests outside 127.0.0.1: {new_page.outside}"
    assert new_page.errors == [], f"errors in the pages: {new_page.errors}"
    print(f"the teacher's flow took {time.monotonic() - t0:.0f} s")
