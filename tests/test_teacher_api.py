"""The teacher's JSON API (``app/web/teacher/api.py``, ``access.py``, ``session.py``) and the
students' solution gate (``GET /api/me/solution``) through ``TestClient`` on a real store
(``store_url``: SQLite and PostgreSQL): who may call it (no session → 401, a student's token →
403, another teacher's class → 404 like an unknown one, a tampered cookie → 401, signed out →
401), CSRF on the cookie's state-changing requests, the sign-in's rate limit, API tokens until
revoked, push and banner without and with a live lab, and the gradebook CSV's counts checked
against the attempts the test made."""

from __future__ import annotations

import base64
import csv
import io
import json
import re

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.i18n import t
from app.lab.server import create_lab
from app.lessons import load_lessons
from app.lessons.exercises import answer, draw
from app.store import Policy
from app.web import Settings, create_app
from app.web.teacher.session import COOKIE, TeacherAuth

SECRET = b"a test secret of thirty-two bytes"
CATALOGUE = load_lessons()
LESSON = CATALOGUE.lessons[5]  # M(θ) of the 2R arm: numbers
EXERCISES = [e.id for e in LESSON.exercises]
PASSWORD = "correct horse battery"
CSRF = re.compile(r'name="csrf" value="([0-9a-f]+)"')


def make_client(app, address=("10.0.0.7", 50000)) -> TestClient:
    return TestClient(app, raise_server_exceptions=False, client=address)


@pytest.fixture
def app(store):
    made = create_app(Settings(robots=("planar_2r",)), store=store, secret=SECRET)
    made.state.lessons = CATALOGUE
    return made


@pytest.fixture
def teachers(store):
    return store.add_teacher("ana@escola.br", PASSWORD, "Ana"), store.add_teacher(
        "bruno@escola.br", PASSWORD, "Bruno"
    )


def sign_in(client: TestClient, email: str, password: str = PASSWORD) -> str:
    """Sign in through the page's form; the session's CSRF token (from the next page)."""
    r = client.post("/teacher/signin", data={"email": email, "password": password})
    assert r.status_code == 200, r.text  # the 303 followed to /teacher/
    match = CSRF.search(r.text)
    assert match, r.text
    return match.group(1)


def text_of(value) -> str:
    return json.dumps(np.asarray(value).tolist())


def right_answer(code: str, number: str, exercise_id: str) -> str:
    ex = next(e for e in LESSON.exercises if e.id == exercise_id)
    return text_of(answer(LESSON, ex, draw(LESSON, ex, f"{code}/{number}")))


def wrong_answer(code: str, number: str, exercise_id: str) -> str:
    ex = next(e for e in LESSON.exercises if e.id == exercise_id)
    return text_of(np.asarray(answer(LESSON, ex, draw(LESSON, ex, f"{code}/{number}"))) + 1000.0)


def join(client: TestClient, code: str, name: str, number: str) -> str:
    r = client.post(f"/api/classes/{code}/join", json={"name": name, "number": number})
    assert r.status_code == 201, r.text
    return r.json()["token"]


def attempt(client: TestClient, token: str, exercise: str, typed: str) -> str:
    r = client.post(
        "/api/me/attempts",
        json={"lesson": LESSON.id, "exercise": exercise, "answer": typed},
        headers={"Authorization": f"Bearer {token}"},
    )
    assert r.status_code == 201, r.text
    return r.json()["verdict"]


def refused(r, status: int, code: str) -> dict:
    assert r.status_code == status, r.text
    body = r.json()
    assert body["code"] == code, body
    assert body["detail"] and body["detail_pt"] and body["detail"] != body["detail_pt"]
    return body


# ------------------------------------------------------------------------------- who may call
def test_no_session_is_401_and_a_students_token_is_403(app, store, teachers):
    info = store.create_class("Turma", "pt", (5,), teachers[0].id)
    with make_client(app) as client:
        for path in ("/api/teacher/classes", f"/api/teacher/classes/{info.code}/report"):
            refused(client.get(path), 401, "no_session")
        token = join(client, info.code, "Ana Souza", "7")
        student = {"Authorization": f"Bearer {token}"}
        refused(client.get("/api/teacher/classes", headers=student), 403, "student_token")
        r = client.get(f"/api/teacher/classes/{info.code}/gradebook.csv", headers=student)
        refused(r, 403, "student_token")
        bogus = {"Authorization": "Bearer dlt_not-a-token"}
        refused(client.get("/api/teacher/classes", headers=bogus), 401, "bad_api_token")


def test_a_teacher_cannot_read_another_teachers_class(app, store, teachers):
    ana, bruno = teachers
    info = store.create_class("Turma da Ana", "pt", (5,), ana.id)
    with make_client(app) as client:
        csrf = sign_in(client, bruno.email)
        paths = [
            f"/api/teacher/classes/{info.code}",
            f"/api/teacher/classes/{info.code}/report",
            f"/api/teacher/classes/{info.code}/gradebook.json",
            f"/api/teacher/classes/{info.code}/gradebook.csv",
        ]
        unknown = refused(client.get("/api/teacher/classes/ZZZZZZ"), 404, "no_class")
        for path in paths:
            body = refused(client.get(path), 404, "no_class")
            assert set(body) == set(unknown)  # the same answer as a class that does not exist
        assert client.get("/api/teacher/classes").json() == []
        headers = {"X-CSRF-Token": csrf}
        r = client.post(
            f"/api/teacher/classes/{info.code}/banner", json={"text": "x"}, headers=headers
        )
        refused(r, 404, "no_class")
        assert store.get_class(info.code).banner == ""
        # once Ana adds Bruno as a co-teacher, he reads it
        store.add_co_teacher(info.code, bruno.email)
        assert client.get(paths[0]).json()["code"] == info.code


def test_csrf_is_needed_with_the_cookie(app, store, teachers):
    with make_client(app) as client:
        csrf = sign_in(client, teachers[0].email)
        body = {"name": "Dinâmica A", "lang": "pt", "lessons": [5, 1]}
        refused(client.post("/api/teacher/classes", json=body), 403, "csrf")
        wrong = {"X-CSRF-Token": "0" * 64}
        refused(client.post("/api/teacher/classes", json=body, headers=wrong), 403, "csrf")
        assert store.classes_of(teachers[0].id) == []
        r = client.post("/api/teacher/classes", json=body, headers={"X-CSRF-Token": csrf})
        assert r.status_code == 201, r.text
        made = r.json()
        assert made["lessons"] == [5, 1] and made["policy"] == {"kind": "after_wrong", "wrong": 3}
        lesson = f"/api/teacher/classes/{made['code']}/lessons/5"
        refused(client.put(lesson, json={"open": False}), 403, "csrf")
        r = client.put(lesson, json={"open": False}, headers={"X-CSRF-Token": csrf})
        assert r.json() == {"lesson": 5, "open": False, "deadline": None}
        assert store.lesson_settings(made["code"])[5].open is False


def test_a_tampered_cookie_and_a_signed_out_session_are_401(app, teachers):
    with make_client(app) as client:
        csrf = sign_in(client, teachers[0].email)
        value = client.cookies.get(COOKIE)
        assert client.get("/api/teacher/classes").status_code == 200
        payload, stamp, signature = value.split(".")
        k = len(signature) // 2  # a middle character: all its 6 bits are the signature's
        flipped = signature[:k] + ("A" if signature[k] != "A" else "z") + signature[k + 1 :]
        use_cookie(client, f"{payload}.{stamp}.{flipped}")
        refused(client.get("/api/teacher/classes"), 401, "no_session")
        other = base64.urlsafe_b64encode(b'{"t":2,"s":"x"}').decode().rstrip("=")
        use_cookie(client, f"{other}.{stamp}.{signature}")  # someone else's id, same signature
        refused(client.get("/api/teacher/classes"), 401, "no_session")
        forged = TeacherAuth(b"another secret, not the app's one!")
        use_cookie(client, _cookie_of(forged, teachers[0].id))
        refused(client.get("/api/teacher/classes"), 401, "no_session")
        use_cookie(client, value)
        r = client.post("/teacher/signout", data={"csrf": csrf}, follow_redirects=False)
        assert r.status_code == 303
        cleared = r.headers["set-cookie"]
        assert cleared.startswith(f'{COOKIE}=""') and "Max-Age=0" in cleared, cleared
        use_cookie(client, value)  # a copy of the old cookie
        refused(client.get("/api/teacher/classes"), 401, "no_session")


def use_cookie(client: TestClient, value: str) -> None:
    """The client's one teacher cookie from now on."""
    client.cookies.clear()
    client.cookies.set(COOKIE, value)


def _cookie_of(auth: TeacherAuth, teacher_id: int) -> str:
    from starlette.requests import Request
    from starlette.responses import Response

    response = Response()
    request = Request({"type": "http", "scheme": "http", "headers": [], "path": "/"})
    auth.start(response, request, teacher_id)
    return response.headers["set-cookie"].split(";")[0].split("=", 1)[1]


def test_twenty_wrong_passwords_are_slowed_down(app, teachers):
    clock = [1000.0]
    app.state.teacher_auth = TeacherAuth(SECRET, monotonic=lambda: clock[0])
    email = teachers[0].email
    with make_client(app, ("10.0.0.66", 40000)) as attacker:
        answers = [
            attacker.post("/teacher/signin", data={"email": email, "password": f"guess {k:04d}!"})
            for k in range(20)
        ]
    statuses = [r.status_code for r in answers]
    assert statuses[:5] == [401] * 5 and set(statuses[5:]) == {429}, statuses
    assert int(answers[-1].headers["Retry-After"]) > 0
    assert attacker.cookies.get(COOKIE) is None
    with make_client(app, ("10.0.0.66", 40000)) as same:  # the right password, still slowed
        r = same.post("/teacher/signin", data={"email": email, "password": PASSWORD})
        assert r.status_code == 429
    with make_client(app, ("10.0.0.8", 40001)) as teacher:  # the teacher, from elsewhere
        sign_in(teacher, email)
        assert teacher.get("/api/teacher/classes").status_code == 200
    clock[0] += 120.0  # after the wait
    with make_client(app, ("10.0.0.66", 40000)) as later:
        sign_in(later, email)


# ------------------------------------------------------------------------------- API tokens
def test_an_api_token_works_until_revoked(app, store, teachers):
    info = store.create_class("Turma", "pt", (5,), teachers[0].id)
    with make_client(app) as browser:
        csrf = sign_in(browser, teachers[0].email)
        r = browser.post(
            "/api/teacher/tokens", json={"name": "planilha"}, headers={"X-CSRF-Token": csrf}
        )
        assert r.status_code == 201, r.text
        token, token_id = r.json()["token"], r.json()["id"]
    with make_client(app) as script:
        headers = {"Authorization": f"Bearer {token}"}
        assert [c["code"] for c in script.get("/api/teacher/classes", headers=headers).json()] == [
            info.code
        ]
        r = script.post(  # no CSRF with a token
            f"/api/teacher/classes/{info.code}/banner", json={"text": "Olá"}, headers=headers
        )
        refused(r, 503, "banner_kept_no_lab")
        assert store.get_class(info.code).banner == "Olá"
        listed = script.get("/api/teacher/tokens", headers=headers).json()
        assert [(x["id"], x["revoked_at"]) for x in listed] == [(token_id, None)]
        assert script.delete(f"/api/teacher/tokens/{token_id}", headers=headers).status_code == 204
        refused(script.get("/api/teacher/classes", headers=headers), 401, "bad_api_token")


# ------------------------------------------------------------------------------- live class
def test_push_and_banner_reach_the_lab_after_checks(app, store, teachers, request):
    info = store.create_class("Turma", "pt", (5,), teachers[0].id)
    with make_client(app) as client:
        csrf = sign_in(client, teachers[0].email)
        headers = {"X-CSRF-Token": csrf}
        push = f"/api/teacher/classes/{info.code}/push"
        step = LESSON.steps[0].id
        refused(client.post(push, json={"lesson": 5, "step": step}, headers=headers), 503, "no_lab")
        # The real lab, with no student's tab open (the browser test has them): 0 reached.
        lab = app.state.lab = create_lab("127.0.0.1", 0, simulate=False, store=store)
        request.addfinalizer(lab.stop)
        r = client.post(push, json={"lesson": 5, "step": step}, headers=headers)
        assert r.json() == {"tabs": 0}, r.text
        refused(
            client.post(push, json={"lesson": 5, "step": "nope"}, headers=headers), 404, "no_step"
        )
        refused(
            client.post(push, json={"lesson": 1, "step": None}, headers=headers), 404, "no_lesson"
        )
        r = client.post(
            f"/api/teacher/classes/{info.code}/banner",
            json={"text": "Olhem  a aula 5"},
            headers=headers,
        )
        assert r.json() == {"tabs": 0}, r.text
        assert store.get_class(info.code).banner == "Olhem a aula 5"


# ------------------------------------------------------------------------------- solutions
def test_the_solution_comes_after_the_second_wrong_attempt(app, store, teachers):
    info = store.create_class("Turma", "pt", (5,), teachers[0].id, Policy("after_wrong", 2))
    exercise = EXERCISES[0]
    with make_client(app) as client:
        token = join(client, info.code, "Ana Souza", "7")
        me = {"Authorization": f"Bearer {token}"}
        url = f"/api/me/solution?lesson={LESSON.id}&exercise={exercise}"
        refused(client.get(url, headers=me), 403, "solution_after_wrong")
        assert attempt(client, token, exercise, wrong_answer(info.code, "7", exercise)) == "wrong"
        body = refused(client.get(url, headers=me), 403, "solution_after_wrong")
        assert "1" in body["detail"] and "2" in body["detail"]
        assert attempt(client, token, exercise, wrong_answer(info.code, "7", exercise)) == "wrong"
        r = client.get(url, headers=me)
        assert r.status_code == 200, r.text
        solution = r.json()
        ex = LESSON.exercises[0]
        assert solution["params"] == pytest.approx(draw(LESSON, ex, f"{info.code}/7"))
        assert solution["text"]["pt"] and solution["text"]["en"]
        assert not re.search(r"\{[a-z_0-9]+\}", solution["text"]["en"]), solution["text"]["en"]
        refused(client.get(url), 401, "no_token")
        # a teacher sets "never" for the exercise: closed again, decided by the server
        store.set_policy(info.code, LESSON.id, exercise, Policy("never"))
        refused(client.get(url, headers=me), 403, "solution_never")


# ------------------------------------------------------------------------------- gradebook
def test_the_gradebook_csv_has_the_students_with_their_counts(app, store, teachers):
    info = store.create_class("Turma", "pt", (5,), teachers[0].id)
    first, second = EXERCISES[0], EXERCISES[1]
    plan = {  # number → [(exercise, right?)] in order
        "101": [(first, True), (second, False), (second, True)],
        "102": [(first, False), (first, False)],
        "103": [(second, True), (first, True), (first, False)],
    }
    with make_client(app) as client:
        for number, tries in plan.items():
            token = join(client, info.code, f"Estudante {number}", number)
            for exercise, right in tries:
                typed = (right_answer if right else wrong_answer)(info.code, number, exercise)
                assert attempt(client, token, exercise, typed) == ("right" if right else "wrong")
        csrf = sign_in(client, teachers[0].email)
        assert csrf
        r = client.get(f"/api/teacher/classes/{info.code}/gradebook.csv")
        assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
        assert r.content.startswith("\ufeff".encode())
        rows = list(csv.reader(io.StringIO(r.content.decode("utf-8-sig")), delimiter=";"))
        header, body = rows[0], rows[1:]
        total = header.index(t("gradebook.total", "pt", max=len(EXERCISES)))
        by_number = {row[0]: row for row in body}
        assert set(by_number) == set(plan)
        for number, tries in plan.items():
            expected = len({exercise for exercise, right in tries if right})
            assert int(by_number[number][total]) == expected, (number, by_number[number])
            assert by_number[number][1] == f"Estudante {number}"
        en = client.get(f"/api/teacher/classes/{info.code}/gradebook.csv?lang=en")
        assert list(csv.reader(io.StringIO(en.content.decode("utf-8-sig"))))[1:] != []
        report = client.get(f"/api/teacher/classes/{info.code}/report").json()
        rows = {s["number"]: s for s in report["students"]}
        assert rows["102"]["right_total"] == 0 and rows["102"]["attempted_total"] == 1
        wrong_first = next(e for e in report["exercises"] if e["exercise"] == first)
        assert wrong_first["attempts"] == 5 and wrong_first["right_attempts"] == 2
        assert sum(w["count"] for w in wrong_first["common_wrong"]) == 3


def test_the_api_is_in_the_openapi_document_under_teacher(app):
    with make_client(app) as client:
        doc = client.get("/openapi.json").json()
    tagged = [
        p
        for p, ops in doc["paths"].items()
        if any("teacher" in o.get("tags", []) for o in ops.values())
    ]
    assert "/api/teacher/classes/{code}/gradebook.csv" in tagged
    assert "/api/me/solution" in doc["paths"]
    assert not any(p.startswith("/teacher") for p in doc["paths"])


# ------------------------------------------------------------------------------- the CLI
def test_the_cli_makes_a_teacher_who_owns_a_class(app, store_url, monkeypatch, capsys):
    from app.__main__ import main

    where = ["--database", store_url]
    monkeypatch.setattr("sys.stdin", io.StringIO(PASSWORD + "\n"))
    assert (
        main(["teacher", "add", "carla@escola.br", "--name", "Carla", "--password-stdin", *where])
        == 0
    )
    assert "carla@escola.br" in capsys.readouterr().out
    typed = iter(["a password one", "a password two"])
    monkeypatch.setattr("getpass.getpass", lambda prompt="": next(typed))
    assert main(["teacher", "passwd", "carla@escola.br", *where]) == 2  # they differ
    assert "erro / error" in capsys.readouterr().err
    assert (
        main(["class", "create", "--name", "Turma C", "--teacher", "carla@escola.br", *where]) == 0
    )
    code = capsys.readouterr().out.split()[0]
    assert main(["class", "create", "--name", "X", "--teacher", "nobody@escola.br", *where]) == 2
    assert main(["teacher", "list", *where]) == 0
    assert "carla@escola.br" in capsys.readouterr().out
    with make_client(app) as client:
        sign_in(client, "carla@escola.br")
        assert [c["code"] for c in client.get("/api/teacher/classes").json()] == [code]
