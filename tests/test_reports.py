"""The teacher's tables (app/teacher/reports.py) from a real store (SQLite and PostgreSQL) and
the real lesson catalogue: a class of three with attempts and steps written through the store,
the expected counts worked out here from the list of what each student did; the gradebook's
CSV read back with Python's csv module as a spreadsheet would (pt: ``;``, decimal comma, BOM)."""

from __future__ import annotations

import csv
import io
import json
import time

import pytest

from app.lessons import load_lessons
from app.store import Policy, open_store
from app.teacher.reports import class_report, gradebook, gradebook_csv

CATALOGUE = load_lessons()
# (student, lesson, exercise, answer, verdict): what the class did, in order.
DONE = [
    ("bia", 5, "m11", "3,2", "wrong"),
    ("bia", 5, "m11", "3.5", "right"),
    ("bia", 1, "k-translacao-rotacao", "10", "right"),
    ("caio", 5, "m11", "3,2", "wrong"),
    ("caio", 5, "m11", " 3,2 ", "wrong"),
    ("caio", 5, "energia-cinetica", "1", "unreadable"),
    ("dani", 5, "m11", "9", "wrong"),
    ("dani", 5, "m11", "3.5", "right"),
    ("dani", 5, "m11", "3.5", "right"),
]
STEPS = {"bia": (5, ["quem-muda-m", "extremos", "not-a-step"]), "dani": (1, ["so-rotacao"])}
NAMES = {"bia": "Bia <b>", "caio": '=HYPERLINK("x")', "dani": "Dani; Souza"}


@pytest.fixture
def report(store_url):
    store = open_store(store_url)
    try:
        klass = store.create_class("Turma", "pt", [5, 1], policy=Policy("after_wrong", 2))
        store.set_policy(klass.code, 5, "energia-cinetica", Policy("never"))
        ids = {}
        for i, key in enumerate(NAMES):
            ids[key] = store.join(klass.code, NAMES[key], f"2027{i:03d}")[0].id
        for who, lesson, exercise, answer, verdict in DONE:
            store.record_attempt(ids[who], lesson, exercise, {}, answer, verdict, time.time())
        for who, (lesson, done) in STEPS.items():
            store.save_state(ids[who], json.dumps({"lesson": {"lesson": lesson, "done": done}}))
        yield class_report(store, klass.code, CATALOGUE), ids
    finally:
        store.close()


def test_the_roster_counts_steps_and_exercises_right_and_attempted_per_lesson(report):
    r, ids = report
    assert [c.id for c in r.lessons] == [5, 1]  # the class's order
    cells = {row.student.id: row.lessons for row in r.students}
    five, one = CATALOGUE.lessons[5], CATALOGUE.lessons[1]
    bia, caio, dani = cells[ids["bia"]], cells[ids["caio"]], cells[ids["dani"]]
    assert (bia[5].steps_done, bia[5].steps_total) == (2, len(five.steps))  # unknown id dropped
    assert (bia[5].right, bia[5].attempted, bia[5].exercises_total) == (1, 1, len(five.exercises))
    assert (bia[1].right, bia[1].attempted) == (1, 1)
    assert (caio[5].right, caio[5].attempted) == (0, 2)
    assert (dani[5].right, dani[1].steps_done, dani[1].steps_total) == (1, 1, len(one.steps))


def test_the_exercise_table_has_attempts_share_right_and_the_common_wrong_answers(report):
    r, _ = report
    rows = {(e.lesson, e.exercise): e for e in r.exercises}
    m11 = rows[(5, "m11")]
    mine = [d for d in DONE if d[1:3] == (5, "m11")]
    assert m11.attempts == len(mine) == 7
    assert m11.students == 3 and m11.students_right == 2
    assert m11.share_right == pytest.approx(3 / 7)
    assert m11.common_wrong == (("3,2", 3), ("9", 1))  # " 3,2 " is the same answer
    assert m11.policy == Policy("after_wrong", 2)
    assert rows[(5, "energia-cinetica")].policy == Policy("never")
    assert rows[(5, "energia-potencial")].share_right is None


def test_the_gradebook_csv_opens_as_a_portuguese_spreadsheet_with_the_right_counts(report):
    r, _ = report
    text = gradebook_csv(r, "pt")
    assert text.startswith("\ufeff")
    table = list(csv.reader(io.StringIO(text[1:]), delimiter=";"))
    header, body = table[0], table[1:]
    n_ex = sum(len(CATALOGUE.lessons[n].exercises) for n in (5, 1))
    assert len(header) == 2 + n_ex + 2 + 2
    assert header[:2] == ["Número", "Nome"] and header[-1] == "Total (%)"
    by_number = {row[0]: dict(zip(header, row, strict=True)) for row in body}
    assert set(by_number) == {"2027000", "2027001", "2027002"}
    bia, caio, dani = by_number["2027000"], by_number["2027001"], by_number["2027002"]
    assert bia["Nome"] == "Bia <b>" and dani["Nome"] == "Dani; Souza"  # quoted, not split
    assert caio["Nome"] == '\'=HYPERLINK("x")'  # never a formula
    assert bia["Aula 5: m11 (0-1)"] == "1" and caio["Aula 5: m11 (0-1)"] == "0"
    assert bia[f"Aula 5 total (0-{len(CATALOGUE.lessons[5].exercises)})"] == "1"
    assert bia[f"Total (0-{n_ex})"] == "2" and dani[f"Total (0-{n_ex})"] == "1"
    assert bia["Total (%)"] == f"{100 * 2 / n_ex:.1f}".replace(".", ",")
    english = list(csv.reader(io.StringIO(gradebook_csv(r, "en")[1:])))
    assert english[0][0] == "Student number" and english[1][-1] == f"{100 * 2 / n_ex:.1f}"


def test_the_gradebook_json_matches_the_csv(report):
    r, ids = report
    book = gradebook(r)
    students = {s["id"]: s for s in book["students"]}
    assert students[ids["bia"]]["exercises"]["5/m11"] == 1
    assert students[ids["caio"]]["total"] == 0
    assert book["max_total"] == sum(len(CATALOGUE.lessons[n].exercises) for n in (5, 1))
    assert [c["key"] for c in book["exercises"]][:1] == ["5/m11"]
    json.dumps(book, allow_nan=False)
