"""The teacher's pages (``app/web/teacher/pages.py`` and its templates) through ``TestClient``
on a real store (``store_url``: SQLite and PostgreSQL): sign in and the classes, a class made
through the form, lesson control and policies through forms, every page of a class whose
students typed HTML and SQL metacharacters (escaped, never raw), another teacher's class
refused as unknown (404), forms without their CSRF field refused, the pages' languages, a new
resume code shown once, API tokens made and revoked, no script and a same-origin stylesheet
under the app's Content-Security-Policy."""

from __future__ import annotations

import re

import pytest
from fastapi.testclient import TestClient
from markupsafe import escape

from app.i18n import t
from app.lessons import load_lessons
from app.web import Settings, create_app

SECRET = b"a test secret of thirty-two bytes"
CATALOGUE = load_lessons()
LESSON = CATALOGUE.lessons[5]
PASSWORD = "correct horse battery"
CSRF = re.compile(r'name="csrf" value="([0-9a-f]+)"')
SCRIPT = "<script>alert(1)</script>"
SQL = "'; DROP TABLE students; --"
IMG = '<img src=x onerror="alert(2)">'


@pytest.fixture
def app(store):
    made = create_app(Settings(robots=("planar_2r",)), store=store, secret=SECRET)
    made.state.lessons = CATALOGUE
    return made


@pytest.fixture
def ana(store):
    return store.add_teacher("ana@escola.br", PASSWORD, "Ana")


def client_of(app) -> TestClient:
    return TestClient(app, raise_server_exceptions=False, client=("10.0.0.9", 50000))


def sign_in(client: TestClient, email: str = "ana@escola.br") -> str:
    r = client.post("/teacher/signin", data={"email": email, "password": PASSWORD})
    assert r.status_code == 200, r.text
    return CSRF.search(r.text).group(1)


def test_sign_in_then_the_classes_page(app, store, ana):
    info = store.create_class("Dinâmica A", "pt", (5,), ana.id)
    with client_of(app) as client:
        r = client.get("/teacher/")
        assert r.status_code == 200 and 'name="password"' in r.text
        assert t("teacher_sign_in", "pt") in r.text
        r = client.post("/teacher/signin", data={"email": ana.email, "password": "wrong one!!"})
        assert r.status_code == 401 and t("teacher_bad_sign_in", "pt") in r.text
        sign_in(client)
        r = client.get("/teacher/")
        assert info.code in r.text and "Dinâmica A" in r.text
        r = client.get("/teacher/classes/new")
        assert r.status_code == 200 and LESSON.title["pt"] in r.text
        # the English page, remembered
        r = client.get("/teacher/?lang=en")
        assert t("teacher_classes", "en") in r.text and '<html lang="en">' in r.text
        assert t("teacher_classes", "en") in client.get("/teacher/").text


def test_without_a_session_a_page_is_the_sign_in_form(app, store, ana):
    info = store.create_class("Turma", "pt", (5,), ana.id)
    with client_of(app) as client:
        for path in (f"/teacher/classes/{info.code}", "/teacher/tokens", "/teacher/classes/new"):
            r = client.get(path)
            assert r.status_code == 401 and 'name="password"' in r.text, path
            assert str(escape(t("teacher_no_session", "en"))) in r.text  # the other language too


def test_a_class_made_and_run_through_the_forms(app, store, ana):
    with client_of(app) as client:
        csrf = sign_in(client)
        form = {"csrf": csrf, "name": "Turma B", "class_lang": "en", "lessons_text": "5, 1"}
        r = client.post(
            "/teacher/classes/new", data={**form, "policy": "after_wrong", "wrong": "2"}
        )
        assert r.status_code == 200, r.text
        (info,) = store.classes_of(ana.id)
        assert info.lessons == (5, 1) and info.lang == "en"
        assert info.policy.kind == "after_wrong" and info.policy.wrong == 2
        assert f'class="huge code">{info.code}<' in r.text
        bad = client.post("/teacher/classes/new", data={**form, "lessons_text": "5, 999"})
        assert bad.status_code == 422 and "999" in bad.text
        base = f"/teacher/classes/{info.code}"
        r = client.post(
            f"{base}/lessons/5",
            data={"csrf": csrf, "state": "closed", "deadline": "2030-03-01T23:59"},
        )
        assert r.status_code == 200
        settings = store.lesson_settings(info.code)[5]
        assert settings.open is False and settings.deadline is not None
        exercise = LESSON.exercises[0].id
        data = {"csrf": csrf, "lesson": "5", "exercise": exercise, "policy": "never"}
        assert client.post(f"{base}/policy", data=data).status_code == 200
        assert store.policy(info.code, 5, exercise).kind == "never"
        r = client.post(f"{base}/policy", data={**data, "exercise": "no-such"})
        assert r.status_code == 404
        r = client.post(f"{base}/push", data={"csrf": csrf, "target": f"5:{LESSON.steps[0].id}"})
        assert r.status_code == 503 and str(escape(t("teacher_no_lab", "pt"))) in r.text
        r = client.get(f"{base}/sheet")
        assert info.code in r.text and "http://testserver/" in r.text
        assert client.get(f"{base}/roster").text.count('http-equiv="refresh" content="2"') == 1


def test_student_texts_are_escaped_on_every_page(app, store, ana):
    info = store.create_class(f"Turma {SCRIPT}", "pt", (5,), ana.id)
    hostile = [
        store.join(info.code, name, number)[0] for name, number in ((SCRIPT, "1"), (SQL, "2"))
    ]
    exercise = LESSON.exercises[0].id
    for student in hostile:
        store.record_attempt(student.id, 5, exercise, {}, IMG, "wrong", 1.0e9)
        store.record_attempt(student.id, 5, exercise, {}, SCRIPT, "wrong", 1.0e9 + 1)
    with client_of(app) as client:
        sign_in(client)
        base = f"/teacher/classes/{info.code}"
        pages = ["/teacher/", base, f"{base}/roster", f"{base}/sheet"]
        pages += [f"{base}/students/{s.id}" for s in hostile]
        for path in pages:
            r = client.get(path)
            assert r.status_code == 200, (path, r.text)
            html = r.text
            assert SCRIPT not in html and "<img" not in html, path
            assert "&lt;script&gt;alert(1)&lt;/script&gt;" in html, path
        class_page = client.get(base).text
        assert "&#39;; DROP TABLE students; --" in class_page
        assert "&lt;img src=x onerror=&#34;alert(2)&#34;&gt;" in class_page  # a common wrong answer
    assert len(store.students(info.code)) == 2  # and the table is still there


def test_another_teachers_class_is_not_found(app, store, ana):
    bruno = store.add_teacher("bruno@escola.br", PASSWORD, "Bruno")
    info = store.create_class("Turma da Ana", "pt", (5,), ana.id)
    student, _ = store.join(info.code, "Eva", "3")
    with client_of(app) as client:
        csrf = sign_in(client, bruno.email)
        base = f"/teacher/classes/{info.code}"
        unknown = client.get("/teacher/classes/ZZZZZZ")
        assert unknown.status_code == 404
        for path in (base, f"{base}/roster", f"{base}/sheet", f"{base}/students/{student.id}"):
            r = client.get(path)
            assert r.status_code == 404, path
            assert "Turma da Ana" not in r.text and "Eva" not in r.text
        r = client.post(f"{base}/banner", data={"csrf": csrf, "text": "oi"})
        assert r.status_code == 404 and store.get_class(info.code).banner == ""
        r = client.post(f"{base}/students/{student.id}/reset-resume", data={"csrf": csrf})
        assert r.status_code == 404
        assert info.code not in client.get("/teacher/").text


def test_forms_without_their_csrf_field_are_refused(app, store, ana):
    info = store.create_class("Turma", "pt", (5,), ana.id)
    with client_of(app) as client:
        csrf = sign_in(client)
        r = client.post("/teacher/classes/new", data={"name": "X", "lessons_text": "5"})
        assert r.status_code == 403 and str(escape(t("teacher_csrf", "pt"))) in r.text
        r = client.post("/teacher/classes/new", data={"csrf": "f" * 64, "name": "X"})
        assert r.status_code == 403
        assert len(store.classes_of(ana.id)) == 1
        r = client.post(f"/teacher/classes/{info.code}/banner", data={"text": "oi"})
        assert r.status_code == 403 and store.get_class(info.code).banner == ""
        assert client.post("/teacher/signout", data={}).status_code == 403
        assert client.get("/teacher/tokens").status_code == 200  # still signed in
        r = client.post("/teacher/signout", data={"csrf": csrf})
        assert r.status_code == 200 and 'name="password"' in r.text


def test_a_new_resume_code_is_shown_once_and_works(app, store, ana):
    info = store.create_class("Turma", "pt", (5,), ana.id)
    student, old = store.join(info.code, "Eva", "3")
    with client_of(app) as client:
        csrf = sign_in(client)
        page = client.get(f"/teacher/classes/{info.code}/students/{student.id}").text
        assert f"?watch={student.id}" in page
        r = client.post(
            f"/teacher/classes/{info.code}/students/{student.id}/reset-resume", data={"csrf": csrf}
        )
        new = re.search(r'class="huge code">([A-Z0-9-]+)<', r.text).group(1)
        assert new != old
        assert client.post("/api/resume", json={"resume_code": new}).status_code == 200
        assert client.post("/api/resume", json={"resume_code": old}).status_code == 401


def test_tokens_page_shows_a_secret_once(app, store, ana):
    with client_of(app) as client:
        csrf = sign_in(client)
        r = client.post("/teacher/tokens", data={"csrf": csrf, "name": "planilha"})
        secret = re.search(r"<code>(dlt_[A-Za-z0-9_-]+)</code>", r.text).group(1)
        assert secret not in client.get("/teacher/tokens").text
        (token,) = store.tokens(ana.id)
        assert store.teacher_by_token(secret).id == ana.id
        client.post(f"/teacher/tokens/{token.id}/revoke", data={"csrf": csrf})
        assert store.teacher_by_token(secret) is None


def test_pages_have_no_script_and_a_same_origin_stylesheet(app, store, ana):
    info = store.create_class("Turma", "pt", (5,), ana.id)
    with client_of(app) as client:
        sign_in(client)
        css = client.get("/teacher/teacher.css")
        assert css.status_code == 200 and css.headers["content-type"].startswith("text/css")
        for path in ("/teacher/", f"/teacher/classes/{info.code}"):
            r = client.get(path)
            policy = r.headers["content-security-policy"]
            assert "unsafe-inline" not in policy and "default-src 'self'" in policy
            assert "<script" not in r.text and "style=" not in r.text and "<style" not in r.text
            assert 'href="/teacher/teacher.css"' in r.text
