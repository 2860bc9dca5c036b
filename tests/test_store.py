"""The class's saved work (app/store/), on real databases: a SQLite file in a temp folder and a
PostgreSQL server started by the tests (``store_url`` in conftest runs each test on both).

What the store says is checked by another route too: the rows read back with plain SQL on a
connection of the test's own (``sqlite3`` for the file, SQLAlchemy text queries for both), the
resume code's hash with :mod:`hashlib`, the schema against the models with Alembic's compare.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import sqlite3
import subprocess
import sys
import threading
from pathlib import Path

import pytest
import sqlalchemy as sa
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from conftest import rows

from app.i18n import LANGUAGES, TEXT, placeholders
from app.lab.state import TabState
from app.store import StoreError, head_revision, open_store
from app.store.models import Base
from app.store.store import ALPHABET, MESSAGES

REPO = Path(__file__).resolve().parents[1]
CLASS_CODE = re.compile(f"^[{ALPHABET}]{{6}}$")
RESUME_CODE = re.compile(f"^[{ALPHABET}]{{4}}-[{ALPHABET}]{{4}}-[{ALPHABET}]{{4}}$")


# ================================================================= classes
def test_a_class_gets_a_short_unambiguous_unique_code(store, raw):
    made = [store.create_class(f"Turma {i}", "en" if i % 2 else "pt", [1, 2, 7]) for i in range(40)]
    codes = [c.code for c in made]
    assert all(CLASS_CODE.match(code) for code in codes), codes
    assert not set("".join(codes)) & set("0O1I")
    assert len(set(codes)) == len(codes)
    assert rows(raw, "SELECT count(*) FROM classes") == [(40,)]
    first = made[0]
    assert first.lessons == (1, 2, 7) and first.lang == "pt" and first.name == "Turma 0"
    # the code read case-insensitively, with spaces and dashes ignored
    messy = f" {first.code[:3].lower()}-{first.code[3:]} "
    assert store.get_class(messy) == first
    assert store.classes() == made
    assert rows(raw, "SELECT name, lang FROM classes WHERE code = :c", c=made[1].code) == [
        ("Turma 1", "en")
    ]


@pytest.mark.parametrize("code", ["", "ABCDE", "ABCDEFG", "ABCD0F", "x" * 10_000, None, 123])
def test_an_unknown_class_code_is_no_class(store, code):
    store.create_class("Turma")
    with pytest.raises(StoreError) as e:
        store.get_class(code)
    assert e.value.code == "no_class"
    with pytest.raises(StoreError) as e:
        store.join(code, "Ana", "1")
    assert e.value.code == "no_class"


@pytest.mark.parametrize(
    "lang, lessons, code",
    [("de", (), "bad_lang"), ("pt", (1, "2"), "bad_lessons"), ("pt", "12", "bad_lessons")],
)
def test_a_class_with_a_bad_language_or_lessons_is_refused(store, raw, lang, lessons, code):
    with pytest.raises(StoreError) as e:
        store.create_class("Turma", lang, lessons)
    assert e.value.code == code
    assert rows(raw, "SELECT count(*) FROM classes") == [(0,)]


# ================================================================= students
def test_join_gives_a_resume_code_kept_only_as_its_hash(store, raw):
    klass = store.create_class("Dinâmica 2026", "pt", [1])
    ana, code = store.join(klass.code, "Ana Souza", "2026-017")
    assert RESUME_CODE.match(code), code
    assert (ana.class_code, ana.name, ana.number) == (klass.code, "Ana Souza", "2026-017")
    assert ana.identity == f"{klass.code}/2026-017"
    stored = rows(raw, "SELECT id, name, number, resume_hash FROM students")
    digest = hashlib.sha256(code.replace("-", "").encode()).hexdigest()
    assert stored == [(ana.id, "Ana Souza", "2026-017", digest)]
    # the code comes back from any device: dashes, spaces and case ignored
    assert store.resume(code) == ana
    assert store.resume(code.lower().replace("-", " ")) == ana
    assert store.resume(code.replace("-", "")) == ana
    assert store.student(ana.id) == ana
    assert store.students(klass.code) == [ana]


def test_the_resume_code_itself_is_nowhere_in_the_sqlite_file(tmp_path):
    s = open_store(data_dir=tmp_path)
    klass = s.create_class("T")
    _, code = s.join(klass.code, "Ana", "7")
    s.close()
    data = b"".join(p.read_bytes() for p in tmp_path.iterdir() if p.is_file())
    assert code.replace("-", "").encode() not in data and code.encode() not in data
    assert hashlib.sha256(code.replace("-", "").encode()).hexdigest().encode() in data


def test_a_second_join_with_the_same_number_is_number_taken(store, raw):
    klass = store.create_class("Turma")
    other = store.create_class("Outra")
    ana, _ = store.join(klass.code, "Ana", "42")
    with pytest.raises(StoreError) as e:
        store.join(klass.code, "Intruso", "42")
    assert e.value.code == "number_taken" and e.value.fields["number"] == "42"
    assert "42" in e.value.text("pt") and "42" in str(e.value)
    # the classmate's row is unchanged, and the same number in another class is someone else
    assert rows(raw, "SELECT name FROM students WHERE id = :i", i=ana.id) == [("Ana",)]
    bruno, _ = store.join(other.code, "Bruno", "42")
    assert bruno.id != ana.id and store.students(klass.code) == [ana]


def test_joining_at_the_same_moment_with_one_number_gives_one_student(store, raw):
    klass = store.create_class("Turma")
    results: list = []

    def join(i):
        try:
            results.append(store.join(klass.code, f"Aluno {i}", "99")[0])
        except StoreError as e:
            results.append(e.code)

    threads = [threading.Thread(target=join, args=(i,)) for i in range(8)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert (
        sorted(r if isinstance(r, str) else "joined" for r in results)
        == ["joined"] + ["number_taken"] * 7
    )
    assert rows(raw, "SELECT count(*) FROM students") == [(1,)]


@pytest.mark.parametrize(
    "wrong", ["", "AAAA-AAAA-AAAA", "0000-0000-0000", "ABCD", "x" * 10_000, None, "' OR 1=1 --"]
)
def test_a_wrong_resume_code_is_bad_resume(store, wrong):
    klass = store.create_class("Turma")
    _, code = store.join(klass.code, "Ana", "1")
    if wrong == "AAAA-AAAA-AAAA" and code == wrong:  # one chance in 2^60
        wrong = "BBBB-BBBB-BBBB"
    with pytest.raises(StoreError) as e:
        store.resume(wrong)
    assert e.value.code == "bad_resume"


@pytest.mark.parametrize("number", ["", " ", "a b", "x" * 33, "1;DROP", "ñ", "1\n2", None])
def test_a_bad_student_number_is_refused(store, raw, number):
    klass = store.create_class("Turma")
    with pytest.raises(StoreError) as e:
        store.join(klass.code, "Ana", number)
    assert e.value.code == "bad_number"
    assert rows(raw, "SELECT count(*) FROM students") == [(0,)]


ABSURD_NAMES = [
    "x" * 10_000,
    "A" * 80,
    "Ana\x00Souza",
    "Ana\x1b[31mSouza",
    "Ana\nSouza",
    "Ana\u202eazuoS",  # a right-to-left override (a format character)
    "'); DROP TABLE students;--",
    "Robert'); DROP TABLE classes; --",
    "<script>alert(1)</script>",
    '"><img src=x onerror=alert(1)>',
    "  José da Silva Ñúñez 田中  ",
    "%s %(name)s {0} {name}",
]


@pytest.mark.parametrize("name", ABSURD_NAMES, ids=range(len(ABSURD_NAMES)))
def test_absurd_names_are_stored_literally_or_refused(store, raw, name):
    klass = store.create_class("Turma")
    try:
        student, _ = store.join(klass.code, name, "1")
    except StoreError as e:
        assert e.code == "bad_name"
        assert rows(raw, "SELECT count(*) FROM students") == [(0,)]
        refused = True
    else:
        refused = False
        assert student.name == name.strip()
        assert rows(raw, "SELECT name FROM students") == [(name.strip(),)]
        assert store.student(student.id).name == name.strip()
    # which ones are refused: too long, or with a control or format character
    assert refused == (len(name.strip()) > 80 or bool(re.search(r"[\x00-\x1f\u202e]", name)))
    # the tables are all still there, and class names go through the same check
    assert rows(raw, "SELECT count(*) FROM classes") == [(1,)]
    try:
        assert store.create_class(name).name == name.strip()
    except StoreError as e:
        assert e.code == "bad_name" and refused


# ================================================================= states and attempts
def test_a_real_tab_state_round_trips_and_is_replaced(store, raw):
    klass = store.create_class("Turma")
    ana, _ = store.join(klass.code, "Ana", "1")
    assert store.load_state(ana.id) is None
    first = TabState.new("planar_2r")
    store.save_state(ana.id, first.to_json())
    assert TabState.from_json(store.load_state(ana.id)) == first
    moved = TabState.from_json(
        json.dumps({**json.loads(first.to_json()), "q": [0.25, -0.5], "lang": "en"})
    )
    assert moved != first
    store.save_state(ana.id, moved.to_json())
    assert TabState.from_json(store.load_state(ana.id)) == moved
    (saved,) = rows(raw, "SELECT student_id, state FROM tab_states")
    assert saved[0] == ana.id and json.loads(saved[1]) == json.loads(moved.to_json())


@pytest.mark.parametrize("bad", ["not json", "{", "x" * 2_000_001, None, b"{}"])
def test_a_state_that_is_not_json_is_refused(store, raw, bad):
    klass = store.create_class("Turma")
    ana, _ = store.join(klass.code, "Ana", "1")
    with pytest.raises(StoreError) as e:
        store.save_state(ana.id, bad)
    assert e.value.code == "bad_state"
    assert rows(raw, "SELECT count(*) FROM tab_states") == [(0,)]


def test_saving_for_a_student_who_does_not_exist_is_no_student(store, raw):
    for call in (
        lambda: store.save_state(12345, "{}"),
        lambda: store.record_attempt(12345, 1, "e", {}, "1", "right", 1.0),
        lambda: store.student(12345),
        lambda: store.save_state("1", "{}"),
    ):
        with pytest.raises(StoreError) as e:
            call()
        assert e.value.code == "no_student"
    assert rows(raw, "SELECT count(*) FROM tab_states") == [(0,)]
    assert rows(raw, "SELECT count(*) FROM attempts") == [(0,)]


def test_attempts_are_appended_never_overwritten_oldest_first(store, raw):
    klass = store.create_class("Turma")
    ana, _ = store.join(klass.code, "Ana", "1")
    params = {"m1": 1.5, "l": [0.3, 0.25], "robot": "planar_2r"}
    ids = [
        store.record_attempt(ana.id, 2, "ex_inertia", params, "0.41", "wrong", 100.0),
        store.record_attempt(ana.id, 2, "ex_inertia", params, "0.42 ", "right", 101.5),
        store.record_attempt(ana.id, 2, "ex_inertia", params, "0.42", "right", 99.0),
    ]
    assert ids == sorted(ids) and len(set(ids)) == 3
    got = store.attempts(ana.id)
    assert [a.id for a in got] == ids
    assert [(a.answer, a.verdict, a.at) for a in got] == [
        ("0.41", "wrong", 100.0),
        ("0.42 ", "right", 101.5),  # the answer as typed
        ("0.42", "right", 99.0),
    ]
    assert all(a.params == params and a.lesson == 2 and a.student_id == ana.id for a in got)
    stored = rows(raw, "SELECT id, answer, verdict FROM attempts ORDER BY id")
    assert stored == [(a.id, a.answer, a.verdict) for a in got]


@pytest.mark.parametrize(
    "lesson, exercise, params, answer, verdict, at",
    [
        ("2", "e", {}, "1", "right", 1.0),
        (2, "", {}, "1", "right", 1.0),
        (2, "e", [], "1", "right", 1.0),
        (2, "e", {"x": float("nan")}, "1", "right", 1.0),
        (2, "e", {"x": object()}, "1", "right", 1.0),
        (2, "e", {}, "1" * 4001, "right", 1.0),
        (2, "e", {}, "1", "", 1.0),
        (2, "e", {}, "1", "right", float("inf")),
        (True, "e", {}, "1", "right", 1.0),
    ],
)
def test_a_malformed_attempt_is_refused(store, raw, lesson, exercise, params, answer, verdict, at):
    klass = store.create_class("Turma")
    ana, _ = store.join(klass.code, "Ana", "1")
    with pytest.raises(StoreError) as e:
        store.record_attempt(ana.id, lesson, exercise, params, answer, verdict, at)
    assert e.value.code == "bad_attempt"
    assert rows(raw, "SELECT count(*) FROM attempts") == [(0,)]


def test_a_student_reaches_only_their_own_rows(store):
    klass = store.create_class("Turma")
    ana, ana_code = store.join(klass.code, "Ana", "1")
    bia, bia_code = store.join(klass.code, "Bia", "2")
    ana_state = TabState.new("planar_2r").to_json()
    store.save_state(ana.id, ana_state)
    store.record_attempt(ana.id, 1, "e1", {"a": 1}, "ana's answer", "right", 1.0)
    assert store.load_state(bia.id) is None and store.attempts(bia.id) == []
    bia_state = TabState.new("planar_2r", lang="en").to_json()
    store.save_state(bia.id, bia_state)
    store.record_attempt(bia.id, 1, "e1", {"a": 2}, "bia's answer", "wrong", 2.0)
    # each resume code leads to its own student, and that student's id to their own rows
    assert store.resume(ana_code) == ana and store.resume(bia_code) == bia
    assert store.load_state(store.resume(ana_code).id) == ana_state
    assert store.load_state(store.resume(bia_code).id) == bia_state
    assert [a.answer for a in store.attempts(ana.id)] == ["ana's answer"]
    assert [a.answer for a in store.attempts(bia.id)] == ["bia's answer"]


def test_many_writers_at_once_all_land(store, raw):
    """Threads saving states and attempts together (the saver and the API do): nothing lost,
    no "database is locked"."""
    klass = store.create_class("Turma")
    students = [store.join(klass.code, f"S{i}", str(i))[0] for i in range(6)]
    errors: list = []

    def work(student):
        try:
            for k in range(15):
                store.save_state(student.id, json.dumps({"k": k}))
                store.record_attempt(student.id, 1, "e", {"k": k}, str(k), "right", float(k))
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(repr(e))

    threads = [threading.Thread(target=work, args=(s,)) for s in students]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert errors == []
    assert rows(raw, "SELECT count(*) FROM attempts") == [(90,)]
    for s in students:
        assert json.loads(store.load_state(s.id)) == {"k": 14}
        assert [a.answer for a in store.attempts(s.id)] == [str(k) for k in range(15)]


# ================================================================= the schema
def test_migrations_make_the_models_schema_and_are_idempotent(store_url, raw):
    s = open_store(store_url)
    klass = s.create_class("Turma")
    s.close()
    again = open_store(store_url)  # a second open finds head and changes nothing
    assert again.classes() == [klass]
    again.close()
    assert rows(raw, "SELECT version_num FROM alembic_version") == [(head_revision(),)]
    with raw.connect() as conn:
        diff = compare_metadata(MigrationContext.configure(conn), Base.metadata)
    assert diff == []
    assert set(sa.inspect(raw).get_table_names()) == {
        "alembic_version",
        "classes",
        "students",
        "tab_states",
        "attempts",
        "teachers",
        "class_teachers",
        "lesson_settings",
        "solution_policies",
        "steps_done",
        "api_tokens",
    }


def test_a_database_newer_than_the_code_is_refused(store_url, raw):
    open_store(store_url).close()
    with raw.begin() as conn:
        conn.execute(sa.text("UPDATE alembic_version SET version_num = '9999_from_the_future'"))
    with pytest.raises(StoreError) as e:
        open_store(store_url)
    assert e.value.code == "db_newer"
    for lang in LANGUAGES:
        text = e.value.text(lang)
        assert "9999_from_the_future" in text and head_revision() in text
    # nothing was touched
    assert rows(raw, "SELECT version_num FROM alembic_version") == [("9999_from_the_future",)]


def test_a_database_of_another_app_is_refused(store_url, raw):
    with raw.begin() as conn:
        conn.execute(sa.text("CREATE TABLE invoices (id INTEGER PRIMARY KEY, total REAL)"))
        conn.execute(sa.text("INSERT INTO invoices VALUES (1, 9.5)"))
    with pytest.raises(StoreError) as e:
        open_store(store_url)
    assert e.value.code == "db_foreign" and "invoices" in str(e.value)
    assert set(sa.inspect(raw).get_table_names()) == {"invoices"}
    assert rows(raw, "SELECT total FROM invoices") == [(9.5,)]


def test_an_old_schema_without_upgrade_is_refused(store_url):
    with pytest.raises(StoreError) as e:
        open_store(store_url, upgrade=False)
    assert e.value.code == "db_older"
    open_store(store_url).close()
    open_store(store_url, upgrade=False).close()


# ================================================================= SQLite only
def test_a_file_of_random_bytes_is_db_corrupt(tmp_path):
    path = tmp_path / "dinamica.sqlite3"
    junk = os.urandom(64 * 1024)
    path.write_bytes(junk)
    with pytest.raises(StoreError) as e:
        open_store(data_dir=tmp_path)
    assert e.value.code == "db_corrupt" and str(path) in str(e.value)
    assert path.read_bytes() == junk  # left as it was


def test_a_damaged_sqlite_file_is_db_corrupt(tmp_path):
    path = tmp_path / "dinamica.sqlite3"
    open_store(data_dir=tmp_path).close()
    data = bytearray(path.read_bytes())
    data[16:4096] = os.urandom(4096 - 16)  # the header's magic kept, the rest of page 1 garbage
    path.write_bytes(bytes(data))
    for extra in tmp_path.glob("dinamica.sqlite3-*"):
        extra.unlink()
    with pytest.raises(StoreError) as e:
        open_store(data_dir=tmp_path)
    assert e.value.code == "db_corrupt"


def test_a_sqlite_file_of_another_app_is_db_foreign(tmp_path):
    path = tmp_path / "dinamica.sqlite3"
    with sqlite3.connect(path) as conn:
        conn.execute("CREATE TABLE moz_places (id INTEGER PRIMARY KEY, url TEXT)")
    with pytest.raises(StoreError) as e:
        open_store(data_dir=tmp_path)
    assert e.value.code == "db_foreign" and "moz_places" in e.value.text("pt")


def test_sqlite_is_in_wal_mode_with_foreign_keys(tmp_path):
    s = open_store(data_dir=tmp_path / "data")
    assert s.where == str((tmp_path / "data" / "dinamica.sqlite3").resolve())
    klass = s.create_class("Turma")
    ana, _ = s.join(klass.code, "Ana", "1")
    s.save_state(ana.id, "{}")
    with sqlite3.connect(s.where) as conn:
        assert conn.execute("PRAGMA journal_mode").fetchone() == ("wal",)
    # the foreign key is enforced on the store's connections: a state for nobody is refused
    with pytest.raises(StoreError) as e:
        s.save_state(ana.id + 1, "{}")
    assert e.value.code == "no_student"
    s.close()


def test_the_default_data_folder_is_created_in_the_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    s = open_store()
    assert Path(s.where) == tmp_path / "dinamica-data" / "dinamica.sqlite3"
    assert Path(s.where).is_file()
    s.close()


@pytest.mark.parametrize("url", ["mysql://x@y/z", "not a url at all", "sqlite://", "sqlite:///"])
def test_a_database_url_the_store_cannot_use_is_refused(url):
    with pytest.raises(StoreError) as e:
        open_store(url)
    assert e.value.code == "bad_url"


def test_a_server_that_is_not_there_is_db_unreachable():
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]  # free, and nobody listens on it once closed
    with pytest.raises(StoreError) as e:
        open_store(f"postgresql+psycopg://nobody:secret@127.0.0.1:{port}/none")
    assert e.value.code == "db_unreachable"
    assert f"127.0.0.1:{port}" in str(e.value) and "secret" not in str(e.value)


# ================================================================= texts
def test_every_store_error_has_its_text_in_both_languages():
    for code, text in MESSAGES.items():
        assert text.key == f"store.{code}"
        assert set(TEXT[text.key]) == set(LANGUAGES)
        assert placeholders(TEXT[text.key]["pt"]) == placeholders(TEXT[text.key]["en"])
    store_keys = {key for key in TEXT if key.startswith("store.")}
    assert store_keys == {f"store.{code}" for code in MESSAGES}


@pytest.mark.slow  # it starts the PostgreSQL server
def test_the_session_postgres_url_is_a_store_said_without_its_password(postgres_url):
    s = open_store(postgres_url)
    url = sa.make_url(postgres_url)
    assert s.where == f"postgresql://127.0.0.1:{url.port}/dinamica_test"
    assert s.dialect == "postgresql" and s.url.startswith("postgresql+psycopg://postgres@")
    s.close()
    hidden = open_store(postgres_url.replace("postgres@", "postgres:hunter2@"))
    assert "hunter2" not in hidden.url and "hunter2" not in hidden.where
    hidden.close()


# ================================================================= the command line
def run_app(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run(
        [sys.executable, "-m", "app", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.mark.slow  # processes of their own
def test_db_upgrade_and_class_create_on_a_data_folder(tmp_path):
    data = tmp_path / "turma data"
    done = run_app("db", "upgrade", "--data", str(data))
    assert done.returncode == 0, done.stderr
    path = data / "dinamica.sqlite3"
    assert str(path) in done.stdout and head_revision() in done.stdout
    with sqlite3.connect(path) as conn:
        assert conn.execute("SELECT version_num FROM alembic_version").fetchall() == [
            (head_revision(),)
        ]
    done = run_app(
        "class", "create", "--name", "Dinâmica <A>", "--lessons", "1,2,7", "--data", str(data)
    )
    assert done.returncode == 0, done.stderr
    code = done.stdout.splitlines()[0]
    assert CLASS_CODE.match(code), done.stdout
    s = open_store(data_dir=data)
    assert s.get_class(code) == s.classes()[0]
    assert (s.get_class(code).name, s.get_class(code).lessons) == ("Dinâmica <A>", (1, 2, 7))
    assert s.get_class(code).lang == "pt"
    s.close()
    done = run_app("class", "list", "--data", str(data))
    assert done.returncode == 0 and code in done.stdout and "Dinâmica <A>" in done.stdout


@pytest.mark.slow
def test_the_commands_work_on_any_database_url(store_url):
    done = run_app(
        "class", "create", "--name", "Turma B", "--class-lang", "en", "--database", store_url
    )
    assert done.returncode == 0, done.stderr
    code = done.stdout.splitlines()[0]
    s = open_store(store_url)
    assert s.get_class(code).lang == "en" and s.get_class(code).lessons == ()
    s.close()
    listed = run_app("class", "list", "--database", store_url)
    assert listed.returncode == 0 and code in listed.stdout and "Turma B" in listed.stdout


@pytest.mark.slow
def test_the_commands_refuse_with_a_message_and_exit_2(tmp_path):
    junk = tmp_path / "junk"
    junk.mkdir()
    (junk / "dinamica.sqlite3").write_bytes(os.urandom(4096))
    newer = tmp_path / "newer"
    open_store(data_dir=newer).close()
    with sqlite3.connect(newer / "dinamica.sqlite3") as conn:
        conn.execute("UPDATE alembic_version SET version_num = '0099_later'")
    cases = [
        (("db", "upgrade", "--data", str(junk)), ["dinamica.sqlite3", "damaged", "danificado"]),
        (("db", "upgrade", "--data", str(newer)), ["0099_later", head_revision()]),
        (("class", "create", "--name", "T", "--lessons", "1,99", "--data", str(tmp_path)), ["99"]),
        (("class", "create", "--name", "T", "--lessons", "1;x", "--data", str(tmp_path)), ["1;x"]),
        (("class", "create", "--name", "a\x07b", "--data", str(tmp_path)), ["80"]),
        (("class", "create", "--data", str(tmp_path)), ["--name"]),
        (("class", "drop", "--data", str(tmp_path)), ["create | list"]),
        (("db", "upgrade", "--data", str(tmp_path), "--database", "sqlite:///x"), ["--data"]),
        (("db", "upgrade", "--database", "mysql://root@localhost/x"), ["mysql"]),
    ]
    for args, words in cases:
        done = run_app(*args)
        assert done.returncode == 2, (args, done.stdout, done.stderr)
        assert done.stderr.startswith("erro / error: "), (args, done.stderr)
        assert "Traceback" not in done.stderr
        for word in words:
            assert word in done.stderr, (args, word, done.stderr)
    assert (junk / "dinamica.sqlite3").stat().st_size == 4096
