"""The students' JSON API (``app/web/routers/students.py``, ``app/web/auth.py``) through
``TestClient`` on a real store (``store_url``: a SQLite file in the test's folder, and every
other database conftest offers): join, resume, the saved state and the attempts round trip; the
verdict is the server's, at the parameters it draws from the student's identity; a token reaches
its own student only; tampered, foreign and expired tokens are refused; hostile names are
stored literally or refused in both languages; the OpenAPI document lists it all."""

from __future__ import annotations

import json
import logging
import re
import time

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.lab.state import TabState
from app.lessons import load_lessons
from app.lessons.exercises import answer, draw
from app.store import StudentInfo
from app.web import Settings, create_app
from app.web.auth import TOKEN_SECONDS, RateLimits, Tokens
from app.web.routers.students import RESUME_FLOOR

SECRET = b"a test secret of thirty-two bytes"
RESUME = re.compile(r"[A-HJ-NP-Z2-9]{4}-[A-HJ-NP-Z2-9]{4}-[A-HJ-NP-Z2-9]{4}")
CATALOGUE = load_lessons()
LESSON = CATALOGUE.lessons[5]  # M(θ) of the 2R arm: a number
EXERCISE = next(e for e in LESSON.exercises if e.id == "m11")
VECTOR_LESSON = CATALOGUE.lessons[14]  # θ̈ by ABA: a vector
VECTOR_EXERCISE = next(e for e in VECTOR_LESSON.exercises if e.id == "qdd-by-aba")


def make_client(store, secret=SECRET, address=("10.0.0.7", 50000)) -> TestClient:
    app = create_app(Settings(robots=("planar_2r",)), store=store, secret=secret)
    app.state.lessons = CATALOGUE
    return TestClient(app, raise_server_exceptions=False, client=address)


@pytest.fixture
def client(store):
    with make_client(store) as c:
        yield c


@pytest.fixture
def classes(store):
    return store.create_class("Dinâmica A", "pt"), store.create_class("Dynamics B", "en")


def join(client, code: str, name: str = "Ana Souza", number: str = "7") -> dict:
    r = client.post(f"/api/classes/{code}/join", json={"name": name, "number": number})
    assert r.status_code == 201, r.text
    return r.json()


def bearer(token: str) -> dict:
    return {"Authorization": f"Bearer {token}"}


def refusal(r, status: int, code: str) -> dict:
    """The body of a refusal: its status, code, and a sentence in each language."""
    assert r.status_code == status, r.text
    body = r.json()
    assert body["code"] == code
    assert body["detail"] and body["detail_pt"] and body["detail"] != body["detail_pt"]
    return body


def fresh_state(lang: str = "pt") -> dict:
    """A new tab's state on the 2R arm, as JSON gives it (lists, not tuples)."""
    return json.loads(TabState.new("planar_2r", lang=lang).to_json())


def text_of(value: np.ndarray) -> str:
    """An answer as a student types it (full precision)."""
    return json.dumps(np.asarray(value).tolist())


# ================================================================= join and resume
def test_join_gives_the_public_fields_a_resume_code_and_a_token(client, store, classes):
    a, _ = classes
    body = join(client, a.code.lower(), "  Ana Souza ", "2024-0117")
    assert body["student"] == {"class_code": a.code, "name": "Ana Souza", "number": "2024-0117"}
    assert set(body) == {"student", "resume_code", "token", "token_expires_at"}
    assert RESUME.fullmatch(body["resume_code"])
    compact = body["resume_code"].replace("-", "")
    assert compact not in body["token"] and body["resume_code"] not in body["token"]
    assert body["token_expires_at"] == pytest.approx(time.time() + TOKEN_SECONDS, abs=5)
    [kept] = store.students(a.code)
    assert (kept.class_code, kept.name, kept.number) == (a.code, "Ana Souza", "2024-0117")
    assert store.resume(body["resume_code"]) == kept
    me = client.get("/api/me", headers=bearer(body["token"]))
    assert me.status_code == 200 and me.json() == body["student"]


def test_join_of_an_unknown_class_is_404(client, classes):
    r = client.post("/api/classes/ZZZZZZ/join", json={"name": "Ana", "number": "7"})
    refusal(r, 404, "no_class")


def test_a_taken_number_asks_for_the_resume_code_and_says_nothing_of_its_owner(
    client, store, classes
):
    a, b = classes
    first = join(client, a.code, "Beatriz Lima", "7")
    r = client.post(f"/api/classes/{a.code}/join", json={"name": "Intruso", "number": "7"})
    body = refusal(r, 409, "number_taken")
    assert "resume" in body["detail"] and "retomada" in body["detail_pt"]
    said = r.text
    assert "Beatriz" not in said and first["resume_code"] not in said and "token" not in body
    [kept] = store.students(a.code)
    assert kept.name == "Beatriz Lima"  # nothing of hers changed
    assert join(client, b.code, "Outra", "7")["student"]["class_code"] == b.code  # other class


def test_resume_gives_a_new_token_for_the_same_student(client, classes):
    a, _ = classes
    joined = join(client, a.code, "Ana", "11")
    code = joined["resume_code"]
    for typed in (code, code.lower(), code.replace("-", " "), code.replace("-", "")):
        r = client.post("/api/resume", json={"resume_code": typed})
        assert r.status_code == 200, r.text
        assert r.headers["cache-control"] == "no-store"
        assert r.json()["student"] == joined["student"]
        assert client.get("/api/me", headers=bearer(r.json()["token"])).json() == joined["student"]


def test_a_wrong_resume_code_is_401_alike_malformed_or_unknown(client, classes):
    a, _ = classes
    join(client, a.code)
    bodies, times = [], []
    for typed in ("ABCD-EFGH-JKLM", "nonsense", "", "X" * 10_000, "'; DROP TABLE students;--"):
        start = time.monotonic()
        r = client.post("/api/resume", json={"resume_code": typed})
        times.append(time.monotonic() - start)
        assert r.status_code == 401 and r.headers["www-authenticate"] == "Bearer"
        bodies.append(r.json())
    assert all(b == bodies[0] for b in bodies), bodies
    assert bodies[0]["code"] == "bad_resume" and bodies[0]["detail_pt"]
    assert min(times) >= RESUME_FLOOR
    assert max(times) - min(times) < 0.05, times  # the look-up is hidden under the floor


def test_joins_and_resumes_are_limited_per_address(store, classes):
    a, _ = classes
    with make_client(store, address=("10.9.9.9", 1)) as c, make_client(store) as other:
        c.app.state.address_limits = RateLimits(rate=0.01, burst=3)
        other.app.state.address_limits = c.app.state.address_limits  # one server, two clients
        said = [c.post("/api/resume", json={"resume_code": "ABCD-EFGH-JKLM"}) for _ in range(3)]
        assert [r.status_code for r in said] == [401, 401, 401]
        r = c.post(f"/api/classes/{a.code}/join", json={"name": "Ana", "number": "1"})
        refusal(r, 429, "too_many")
        assert r.headers["retry-after"] == "5"
        assert other.post("/api/resume", json={"resume_code": "x"}).status_code == 401
    with make_client(store, address=("127.0.0.1", 1)) as local:  # this machine's programs
        local.app.state.address_limits = RateLimits(rate=0.01, burst=1)
        for n in range(4):
            join(local, a.code, "Script", f"loop{n}")


# ================================================================= the saved state
def test_the_state_round_trips_and_a_broken_one_is_refused_and_not_stored(client, classes):
    a, _ = classes
    h = bearer(join(client, a.code)["token"])
    assert client.get("/api/me/state", headers=h).json() == {"state": None, "saved_at": None}
    state = fresh_state(lang="en")
    state["q"], state["qd"] = [0.25, -1.5], [0.5, 0.0]
    state["edits"] = [{"link": 1, "mass": 2.5, "com": [0.2, 0.0, 0.0], "inertia": None}]
    r = client.put("/api/me/state", headers=h, json={"state": state})
    assert r.status_code == 204 and r.content == b""
    saved = client.get("/api/me/state", headers=h).json()["state"]
    assert saved == json.loads(TabState.from_dict(state).to_json())
    assert saved["q"] == [0.25, -1.5] and saved["edits"][0]["mass"] == 2.5

    for broken, code in (
        ({**state, "q": [0.1]}, "lab_state_length"),
        ({**state, "robot": "nope"}, "lab_unknown_robot"),
        ({**state, "format": 99}, "lab_state_format"),
        ({k: v for k, v in state.items() if k != "settings"}, "lab_state_needs"),
        ({**state, "q": "1e999"}, "lab_state_length"),
        ({**state, "q": "[1e999, 0]"}, "lab_state_length"),  # JSON's 1e999 is inf
    ):
        if isinstance(broken["q"], str):  # JSON text that Python's encoder will not write
            text = json.dumps({"state": {**broken, "q": None}}).replace("null", broken["q"], 1)
            assert '"q": ' + broken["q"] in text
            r = client.put(
                "/api/me/state", headers=h | {"content-type": "application/json"}, content=text
            )
        else:
            r = client.put("/api/me/state", headers=h, json={"state": broken})
        assert r.status_code == 422, r.text
        body = r.json()
        if code is not None:
            assert body["code"] == code and body["detail"] != body["detail_pt"], body
    r = client.put(
        "/api/me/state", headers=h, json={"state": {**state, "edits": [{"link": 1, "mass": -2}]}}
    )
    assert r.status_code == 422 and r.json()["detail_pt"]
    for not_an_object in ([], "text", 3, None):
        assert (
            client.put("/api/me/state", headers=h, json={"state": not_an_object}).status_code == 422
        )
    assert client.get("/api/me/state", headers=h).json()["state"] == saved  # nothing stored


def test_a_state_larger_than_64_kib_is_kept_and_one_past_the_cap_is_413(client, classes):
    a, _ = classes
    h = bearer(join(client, a.code)["token"])
    state = fresh_state()
    attempt = {
        "lesson": 5,
        "exercise": "m11",
        "answer": "1" * 1000,
        "verdict": "wrong",
        "time": 1.0,
    }
    state["lesson"]["attempts"] = [attempt] * 100  # ~110 kB
    assert client.put("/api/me/state", headers=h, json={"state": state}).status_code == 204
    got = client.get("/api/me/state", headers=h).json()["state"]
    assert len(got["lesson"]["attempts"]) == 100
    state["lesson"]["attempts"] = [attempt] * 2200  # > 2 MiB
    assert client.put("/api/me/state", headers=h, json={"state": state}).status_code == 413
    r = client.post(f"/api/classes/{a.code}/join", json={"name": "x" * 70_000, "number": "9"})
    assert r.status_code == 413


# ================================================================= attempts
def test_the_verdict_is_the_servers_at_the_students_own_parameters(client, store, classes):
    a, _ = classes
    joined = join(client, a.code, "Ana", "2024-0117")
    h = bearer(joined["token"])
    identity = f"{a.code}/2024-0117"
    params = draw(LESSON, EXERCISE, identity)
    right = answer(LESSON, EXERCISE, params)
    wrong = right * 1.5 + 1.0
    said = []
    for typed, verdict in (
        (text_of(wrong), "wrong"),
        (text_of(right), "right"),
        ("abc", "unreadable"),
        ("nan", "not_finite"),
    ):
        r = client.post(
            "/api/me/attempts",
            headers=h,
            json={"lesson": LESSON.id, "exercise": EXERCISE.id, "answer": typed},
        )
        assert r.status_code == 201, r.text
        body = r.json()
        assert (body["verdict"], body["params"], body["answer"]) == (verdict, params, typed)
        assert body["at"] == pytest.approx(time.time(), abs=5)
        said.append(body)
    assert said[2]["reason"]["en"] and said[2]["reason"]["pt"] and said[0]["reason"] is None

    vparams = draw(VECTOR_LESSON, VECTOR_EXERCISE, identity)
    vright = answer(VECTOR_LESSON, VECTOR_EXERCISE, vparams)
    assert vright.shape == (3,)
    r = client.post(
        "/api/me/attempts",
        headers=h,
        json={"lesson": 14, "exercise": VECTOR_EXERCISE.id, "answer": text_of(vright)},
    )
    assert r.json()["verdict"] == "right"

    listed = client.get("/api/me/attempts", headers=h).json()
    assert [x["id"] for x in listed] == [x["id"] for x in said] + [r.json()["id"]]
    assert [x["verdict"] for x in listed] == ["wrong", "right", "unreadable", "not_finite", "right"]
    student = store.resume(joined["resume_code"])
    rows = store.attempts(student.id)
    assert [(x.lesson, x.exercise, x.answer, x.verdict) for x in rows[:2]] == [
        (5, "m11", text_of(wrong), "wrong"),
        (5, "m11", text_of(right), "right"),
    ]
    assert rows[1].params == params


def test_a_client_cannot_send_its_own_verdict_or_parameters(client, classes):
    a, _ = classes
    h = bearer(join(client, a.code)["token"])
    for extra in ({"verdict": "right"}, {"params": {"m1": 1.0}}):
        body = {"lesson": 5, "exercise": "m11", "answer": "1", **extra}
        assert client.post("/api/me/attempts", headers=h, json=body).status_code == 422
    assert client.get("/api/me/attempts", headers=h).json() == []


def test_unknown_lessons_and_exercises_and_a_class_lessons_are_refused(client, store, classes):
    a, _ = classes
    h = bearer(join(client, a.code)["token"])

    def post(**b):
        return client.post("/api/me/attempts", headers=h, json=b)

    refusal(post(lesson=999, exercise="m11", answer="1"), 404, "no_lesson")
    refusal(post(lesson=5, exercise="<script>", answer="1"), 404, "no_exercise")
    assert post(lesson=5, exercise="m11", answer="1" * 2001).status_code == 422
    only = store.create_class("Só a aula 14", "pt", [14])
    h = bearer(join(client, only.code)["token"])
    refusal(
        client.post(
            "/api/me/attempts", headers=h, json={"lesson": 5, "exercise": "m11", "answer": "1"}
        ),
        404,
        "lesson_not_in_class",
    )
    assert client.get("/api/me/attempts", headers=h).json() == []


# ================================================================= isolation
def test_a_token_reaches_its_own_student_only(client, store, classes):
    a, b = classes
    ana, bia = join(client, a.code, "Ana", "7"), join(client, b.code, "Bia", "7")
    ha, hb = bearer(ana["token"]), bearer(bia["token"])
    assert client.get("/api/me", headers=ha).json()["name"] == "Ana"
    assert client.get("/api/me", headers=hb).json()["name"] == "Bia"

    state_a = fresh_state() | {"q": [1.0, 2.0]}
    state_b = fresh_state() | {"q": [-3.0, 0.5]}
    assert client.put("/api/me/state", headers=ha, json={"state": state_a}).status_code == 204
    assert client.get("/api/me/state", headers=hb).json()["state"] is None
    assert client.put("/api/me/state", headers=hb, json={"state": state_b}).status_code == 204
    assert client.get("/api/me/state", headers=ha).json()["state"]["q"] == [1.0, 2.0]
    assert client.get("/api/me/state", headers=hb).json()["state"]["q"] == [-3.0, 0.5]

    # the same number in two classes: two identities, two sets of numbers
    pa = draw(LESSON, EXERCISE, f"{a.code}/7")
    pb = draw(LESSON, EXERCISE, f"{b.code}/7")
    assert pa != pb
    typed = text_of(answer(LESSON, EXERCISE, pa))
    body = {"lesson": 5, "exercise": "m11", "answer": typed}
    ra = client.post("/api/me/attempts", headers=ha, json=body).json()
    rb = client.post("/api/me/attempts", headers=hb, json=body).json()
    assert (ra["verdict"], ra["params"]) == ("right", pa)
    assert (rb["verdict"], rb["params"]) == ("wrong", pb)  # Ana's answer is not Bia's
    assert [x["id"] for x in client.get("/api/me/attempts", headers=ha).json()] == [ra["id"]]
    assert [x["id"] for x in client.get("/api/me/attempts", headers=hb).json()] == [rb["id"]]
    sa = store.resume(ana["resume_code"])
    sb = store.resume(bia["resume_code"])
    assert [x.id for x in store.attempts(sa.id)] == [ra["id"]]
    assert json.loads(store.load_state(sb.id))["q"] == [-3.0, 0.5]

    # no route names a student: the token is the only way in
    paths = client.get("/openapi.json").json()["paths"]
    assert not any("{" in p for p in paths if p.startswith("/api/me"))


# ================================================================= tokens
def _student(client, store, code, number="7") -> tuple[dict, StudentInfo]:
    joined = join(client, code, "Ana", number)
    return joined, store.resume(joined["resume_code"])


def test_tampered_foreign_and_expired_tokens_are_401(client, store, classes):
    a, b = classes
    ana, sa = _student(client, store, a.code)
    bia, sb = _student(client, store, b.code)
    token = ana["token"]
    version, sid, issued, tag, sig = token.split(".")
    assert int(sid) == sa.id and abs(int(issued) - time.time()) < 5

    def says(t: str | None, code: str = "bad_token") -> None:
        headers = {} if t is None else bearer(t)
        for method, path in (
            ("GET", "/api/me"),
            ("GET", "/api/me/state"),
            ("PUT", "/api/me/state"),
        ):
            r = client.request(method, path, headers=headers, json={"state": {}})
            refusal(r, 401, code)
            assert r.headers["www-authenticate"].startswith("Bearer")

    flipped = sig[:-1] + ("A" if sig[-1] != "A" else "B")
    says(f"{version}.{sid}.{issued}.{tag}.{flipped}")  # signature altered
    says(f"{version}.{sb.id}.{issued}.{tag}.{sig}")  # another student's id, Ana's signature
    says(f"{version}.{sid}.{int(issued) + 3600}.{tag}.{sig}")  # a later issue time
    says(".".join(bia["token"].split(".")[:4]) + "." + sig)  # Bia's fields, Ana's signature
    says(Tokens(b"another server's secret!!").issue(sa)[0])  # another secret
    reused = Tokens(SECRET).issue(StudentInfo(sa.id, "ZZZZZZ", "Ana", "1"))[0]
    says(reused)  # the right id and secret, another identity (a database replaced)
    says(Tokens(SECRET, clock=lambda: time.time() + 3600).issue(sa)[0])  # issued in the future
    says("", "no_token")  # "Bearer " with nothing after it
    for junk in (
        "x",
        "v1",
        token + "x",
        token.replace("v1", "v2"),
        "v1." * 40,
        "v1.1.1.AAAAAAAAAAAAAAAA." + "A" * 43,
    ):
        says(junk)
    old = Tokens(SECRET, clock=lambda: time.time() - TOKEN_SECONDS - 60).issue(sa)[0]
    says(old, "expired_token")
    says(None, "no_token")
    utf8 = ("Bearer " + "é" * 50).encode("utf-8")
    for header in ("Basic YW5hOjEyMw==", "Bearer", token, "Bearer " + "A" * 10_000, utf8):
        r = client.get("/api/me", headers={"Authorization": header})
        assert r.status_code == 401 and r.json()["detail_pt"], (header[:20], r.text)
    # the real one still works, and one just within its 30 days too
    assert client.get("/api/me", headers=bearer(token)).status_code == 200
    late = Tokens(SECRET, clock=lambda: time.time() - TOKEN_SECONDS + 60).issue(sa)[0]
    assert client.get("/api/me", headers=bearer(late)).json()["name"] == "Ana"


def test_tokens_end_with_the_app_when_no_secret_is_given(store, classes):
    a, _ = classes
    with make_client(store, secret=None) as one, make_client(store, secret=None) as two:
        token = join(one, a.code)["token"]
        assert one.get("/api/me", headers=bearer(token)).status_code == 200
        refusal(two.get("/api/me", headers=bearer(token)), 401, "bad_token")
    with pytest.raises(ValueError):
        Tokens(b"short")


def test_the_resume_code_is_in_no_token_url_header_or_log(client, classes, caplog):
    a, _ = classes
    caplog.set_level(logging.DEBUG)
    joined = join(client, a.code, "Ana", "5")
    code = joined["resume_code"]
    r = client.post("/api/resume", json={"resume_code": code})
    for said in (joined["token"], r.json()["token"], str(r.headers), str(r.url), caplog.text):
        assert code not in said and code.replace("-", "") not in said


def test_writes_are_limited_per_student(client, classes):
    a, b = classes
    ha, hb = bearer(join(client, a.code)["token"]), bearer(join(client, b.code)["token"])
    client.app.state.write_limits = RateLimits(rate=0.01, burst=2)
    state = {"state": fresh_state()}
    for _ in range(2):
        assert client.put("/api/me/state", headers=ha, json=state).status_code == 204
    refusal(client.put("/api/me/state", headers=ha, json=state), 429, "too_many_writes")
    body = {"lesson": 5, "exercise": "m11", "answer": "1"}
    refusal(client.post("/api/me/attempts", headers=ha, json=body), 429, "too_many_writes")
    assert client.post("/api/me/attempts", headers=hb, json=body).status_code == 201


# ================================================================= bad input
HOSTILE_NAMES = (
    "Robert'); DROP TABLE students;--",
    "<script>alert('x')</script>",
    '"><img src=x onerror=alert(1)>',
    "Zoë Ñuñez 李 😀",
    "%s %n {0} ${x}",
    "a" * 80,
)


@pytest.mark.parametrize("name", HOSTILE_NAMES)
def test_metacharacters_are_stored_and_answered_literally(client, store, classes, name):
    a, _ = classes
    r = client.post(f"/api/classes/{a.code}/join", json={"name": name, "number": "7"})
    assert r.status_code == 201, r.text
    assert r.headers["content-type"] == "application/json"
    assert r.headers["x-content-type-options"] == "nosniff"
    assert r.json()["student"]["name"] == name
    assert [s.name for s in store.students(a.code)] == [name]
    me = client.get("/api/me", headers=bearer(r.json()["token"]))
    assert me.json()["name"] == name and me.headers["content-type"] == "application/json"


@pytest.mark.parametrize(
    "name, number, code",
    [
        ("x" * 10_000, "7", "bad_name"),
        ("a" * 81, "7", "bad_name"),
        ("", "7", "bad_name"),
        ("   ", "7", "bad_name"),
        ("Ana\x00", "7", "bad_name"),
        ("Ana\x1b[31m", "7", "bad_name"),
        ("Ana\nBia", "7", "bad_name"),
        ("Ana\u202e", "7", "bad_name"),
        ("Ana", "", "bad_number"),
        ("Ana", "7/../8", "bad_number"),
        ("Ana", "1' OR '1'='1", "bad_number"),
        ("Ana", "9" * 33, "bad_number"),
    ],
)
def test_impossible_names_and_numbers_are_refused_in_both_languages(
    client, store, classes, name, number, code
):
    a, _ = classes
    r = client.post(f"/api/classes/{a.code}/join", json={"name": name, "number": number})
    refusal(r, 422, code)
    assert name[:100] not in r.text or not name.strip()  # not echoed back
    assert store.students(a.code) == []


@pytest.mark.parametrize(
    "body",
    [{"name": 3, "number": "7"}, {"name": "Ana"}, {"name": "Ana", "number": 7}, [], "x"],
)
def test_bodies_that_do_not_match_the_schema_are_422(client, classes, body):
    a, _ = classes
    r = client.post(f"/api/classes/{a.code}/join", json=body)
    assert r.status_code == 422 and r.json()["detail"]


def test_hostile_class_codes_in_the_path_are_404_or_422(client, classes):
    for code in ("'; DROP TABLE classes;--", "%3Cscript%3E", "A" * 64, "é ü", "a%00b"):
        r = client.post(f"/api/classes/{code}/join", json={"name": "Ana", "number": "7"})
        assert r.status_code == 404 and r.json()["code"] == "no_class", (code, r.text)
    r = client.post("/api/classes/..%2F..%2Fetc/join", json={"name": "Ana", "number": "7"})
    assert r.status_code == 404  # no route: the slash splits the path
    r = client.post(f"/api/classes/{'A' * 65}/join", json={"name": "Ana", "number": "7"})
    assert r.status_code == 422


# ================================================================= no store, OpenAPI
def test_every_route_is_503_without_a_store():
    with TestClient(create_app(Settings(robots=("planar_2r",))), client=("10.0.0.1", 1)) as c:
        for method, path, body in (
            ("POST", "/api/classes/ABCDEF/join", {"name": "Ana", "number": "7"}),
            ("POST", "/api/resume", {"resume_code": "ABCD-EFGH-JKLM"}),
            ("GET", "/api/me", None),
            ("GET", "/api/me/state", None),
            ("PUT", "/api/me/state", {"state": {}}),
            ("GET", "/api/me/attempts", None),
            ("POST", "/api/me/attempts", {"lesson": 5, "exercise": "m11", "answer": "1"}),
        ):
            body = refusal(c.request(method, path, json=body), 503, "no_store")
            assert "database" in body["detail"] and "banco de dados" in body["detail_pt"]


def test_the_openapi_document_lists_the_routes_bodies_and_the_bearer_scheme(client):
    doc = client.get("/openapi.json").json()
    paths = doc["paths"]
    expected = {
        "/api/classes/{code}/join": {"post"},
        "/api/resume": {"post"},
        "/api/me": {"get"},
        "/api/me/state": {"get", "put"},
        "/api/me/attempts": {"get", "post"},
    }
    for path, methods in expected.items():
        assert methods <= set(paths[path]), path

    def ref(op: dict) -> str:
        return op["requestBody"]["content"]["application/json"]["schema"]["$ref"]

    assert ref(paths["/api/classes/{code}/join"]["post"]).endswith("/JoinRequest")
    assert ref(paths["/api/resume"]["post"]).endswith("/ResumeRequest")
    assert ref(paths["/api/me/state"]["put"]).endswith("/StateIn")
    assert ref(paths["/api/me/attempts"]["post"]).endswith("/AttemptIn")
    join_op = paths["/api/classes/{code}/join"]["post"]
    assert {"201", "404", "409", "422", "429", "503"} <= set(join_op["responses"])
    assert "Joined" in json.dumps(join_op["responses"]["201"])
    schemas = doc["components"]["schemas"]
    assert set(schemas["AttemptIn"]["properties"]) == {"lesson", "exercise", "answer"}
    assert "s since the epoch" in schemas["AttemptOut"]["properties"]["at"]["description"]
    assert schemas["JoinRequest"]["examples"]
    scheme = doc["components"]["securitySchemes"]["student token"]
    assert scheme == {**scheme, "type": "http", "scheme": "bearer"}
    for path in ("/api/me", "/api/me/state", "/api/me/attempts"):
        for op in paths[path].values():
            assert op["security"] == [{"student token": []}], path
            assert "401" in op["responses"]
    assert "security" not in paths["/api/resume"]["post"]
