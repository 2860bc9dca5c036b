"""The store's side of the teacher's room (issue 14), on SQLite and a real PostgreSQL server:
teacher accounts (Argon2, never the password), who teaches which class, lessons open / closed
with deadlines, solution policies decided from the attempts the database holds, the steps a
student did (kept from their saved lab states), API tokens, the banner, a reset resume code,
and the upgrade of an issue-13 database (revision 0001) to this schema."""

from __future__ import annotations

import hashlib
import json
import time

import argon2
import pytest
import sqlalchemy as sa
from alembic import command
from alembic.config import Config
from conftest import rows

from app.store import Policy, StoreError, head_revision, open_store
from app.store.store import MIGRATIONS


def test_a_teachers_password_is_kept_only_as_an_argon2_hash_and_signs_them_in(store, raw):
    ana = store.add_teacher("  Ana@Escola.BR ", "uma senha comprida", "Ana Lima")
    assert (ana.email, ana.name) == ("ana@escola.br", "Ana Lima")
    [(digest,)] = rows(raw, "SELECT password_hash FROM teachers")
    assert "uma senha comprida" not in digest and digest.startswith("$argon2id$")
    argon2.PasswordHasher().verify(digest, "uma senha comprida")  # an outside check of it
    assert store.sign_in("ANA@escola.br", "uma senha comprida") == ana
    assert store.sign_in("ana@escola.br", "uma senha comprid") is None
    assert store.sign_in("bia@escola.br", "uma senha comprida") is None
    assert store.sign_in(None, ["not", "text"]) is None
    with pytest.raises(StoreError) as e:
        store.add_teacher("ana@escola.br", "outra senha longa")
    assert e.value.code == "teacher_exists"
    for email, password, code in [
        ("sem-arroba", "senha comprida", "bad_email"),
        ("a@b c", "senha comprida", "bad_email"),
        ("bia@escola.br", "curta", "bad_password"),
    ]:
        with pytest.raises(StoreError) as e:
            store.add_teacher(email, password)
        assert e.value.code == code
    assert store.teachers() == [ana]
    store.set_password("ana@escola.br", "a senha nova, longa")
    assert store.sign_in("ana@escola.br", "uma senha comprida") is None
    assert store.sign_in("ana@escola.br", "a senha nova, longa") == ana


def test_a_teacher_teaches_their_classes_and_those_they_are_added_to(store):
    ana = store.add_teacher("ana@escola.br", "senha da ana 123")
    bia = store.add_teacher("bia@escola.br", "senha da bia 123")
    mine = store.create_class("Dinâmica A", "pt", [5, 1], teacher_id=ana.id)
    theirs = store.create_class("Dynamics B", "en", [2], teacher_id=bia.id)
    assert [c.code for c in store.classes_of(ana.id)] == [mine.code]
    assert store.teaches(ana.id, mine.code) and not store.teaches(ana.id, theirs.code)
    assert not store.teaches(ana.id, "ZZZZZZ") and not store.teaches(True, mine.code)
    store.add_co_teacher(theirs.code, "ANA@escola.br")
    assert store.teaches(ana.id, theirs.code)
    assert [(t.email, role) for t, role in store.teachers_of(theirs.code)] == [
        ("bia@escola.br", "owner"),
        ("ana@escola.br", "co"),
    ]
    with pytest.raises(StoreError) as e:
        store.add_co_teacher(mine.code, "nobody@escola.br")
    assert e.value.code == "no_teacher"


def _wrong(store, student_id, lesson, exercise, k):
    for i in range(k):
        store.record_attempt(student_id, lesson, exercise, {}, f"{i}", "wrong", time.time())


def test_a_solution_is_allowed_by_the_policy_counted_from_the_saved_attempts(store):
    klass = store.create_class("Turma", "pt", [5, 7], policy=Policy("after_wrong", 2))
    other = store.create_class("Outra", "pt", [5])
    me, _ = store.join(klass.code, "Bia", "2027001")
    them, _ = store.join(other.code, "Caio", "2027001")
    assert store.solution_allowed(me.id, 5, "m11")[:2] == (False, Policy("after_wrong", 2))
    _wrong(store, me.id, 5, "m11", 1)
    store.record_attempt(me.id, 5, "m11", {}, "x", "unreadable", time.time())  # not wrong
    _wrong(store, me.id, 5, "m12", 3)  # another exercise
    _wrong(store, them.id, 5, "m11", 3)  # another student
    assert store.solution_allowed(me.id, 5, "m11") == (False, Policy("after_wrong", 2), 1)
    _wrong(store, me.id, 5, "m11", 1)
    assert store.solution_allowed(me.id, 5, "m11") == (True, Policy("after_wrong", 2), 2)
    # An exercise's own policy wins over the class's; None gives the class's back.
    store.set_policy(klass.code, 5, "m11", Policy("never"))
    assert store.solution_allowed(me.id, 5, "m11")[0] is False
    store.set_policy(klass.code, 5, "m11", Policy("deadline"))
    assert store.solution_allowed(me.id, 5, "m11")[0] is False  # no deadline yet
    store.set_lesson(klass.code, 5, deadline=time.time() + 3600)
    assert store.solution_allowed(me.id, 5, "m11")[0] is False
    assert store.solution_allowed(me.id, 5, "m11", now=time.time() + 7200)[0] is True
    store.set_policy(klass.code, 5, "m11", Policy("always"))
    assert store.solution_allowed(me.id, 5, "m11")[0] is True
    store.set_policy(klass.code, 5, "m11", None)
    assert store.policy(klass.code, 5, "m11") == Policy("after_wrong", 2)
    assert store.policy(other.code, 5, "m11") == Policy("always")  # a class's default
    for bad in (Policy("sometimes"), Policy("after_wrong", 0), Policy("after_wrong", True)):
        with pytest.raises(StoreError) as e:
            store.set_policy(klass.code, 5, "m11", bad)
        assert e.value.code == "bad_policy"


def test_lessons_open_and_close_and_take_deadlines_in_the_classs_order(store):
    klass = store.create_class("Turma", "pt", [7, 5, 1])
    assert list(store.lesson_settings(klass.code)) == [7, 5, 1]
    assert all(s.open and s.deadline is None for s in store.lesson_settings(klass.code).values())
    store.set_lesson(klass.code, 5, open=False)
    store.set_lesson(klass.code, 5, deadline=1.8e9)
    settings = store.lesson_settings(klass.code)
    assert (settings[5].open, settings[5].deadline) == (False, 1.8e9)
    store.set_lesson(klass.code, 5, open=True, deadline=None)
    assert store.lesson_settings(klass.code)[5].deadline is None
    for bad in ({"deadline": float("nan")}, {"deadline": "amanhã"}, {"deadline": -1}):
        with pytest.raises(StoreError) as e:
            store.set_lesson(klass.code, 5, **bad)
        assert e.value.code == "bad_deadline"
    with pytest.raises(StoreError):
        store.set_lesson(klass.code, 3, open=False)  # not a lesson of the class
    store.update_class(klass.code, lessons=[1, 7])
    assert list(store.lesson_settings(klass.code)) == [1, 7]


def test_steps_done_are_kept_per_lesson_from_the_saved_states_and_never_lost(store):
    klass = store.create_class("Turma", "pt", [5, 7])
    bia, _ = store.join(klass.code, "Bia", "1")
    caio, _ = store.join(klass.code, "Caio", "2")

    def state(lesson, done):
        return json.dumps({"lesson": {"lesson": lesson, "done": done}})

    store.save_state(bia.id, state(5, ["a", "b"]))
    store.save_state(bia.id, state(7, ["x"]))  # another lesson opened: 5's steps stay
    store.save_state(bia.id, state(5, ["c"]))  # reopened: a, b stay
    store.save_state(caio.id, '{"not": "a lab state"}')
    assert store.steps_done(klass.code) == {bia.id: {5: {"a", "b", "c"}, 7: {"x"}}}
    seen = {s.id: s.last_seen for s in store.roster(klass.code)}
    assert seen[bia.id] is not None and seen[caio.id] is not None


def test_api_tokens_are_kept_hashed_work_until_revoked_and_only_by_their_teacher(store, raw):
    ana = store.add_teacher("ana@escola.br", "senha da ana 123")
    bia = store.add_teacher("bia@escola.br", "senha da bia 123")
    info, secret = store.create_token(ana.id, "planilha")
    [(digest,)] = rows(raw, "SELECT token_hash FROM api_tokens")
    assert digest == hashlib.sha256(secret.encode()).hexdigest() and secret not in digest
    assert store.teacher_by_token(secret) == ana
    assert store.teacher_by_token(secret + "x") is None and store.teacher_by_token(None) is None
    assert store.revoke_token(bia.id, info.id) is False  # not hers
    assert store.teacher_by_token(secret) == ana
    assert store.revoke_token(ana.id, info.id) is True
    assert store.teacher_by_token(secret) is None
    assert [t.revoked_at is not None for t in store.tokens(ana.id)] == [True]


def test_a_reset_resume_code_replaces_the_old_one(store):
    klass = store.create_class("Turma")
    bia, old = store.join(klass.code, "Bia", "1")
    new = store.reset_resume(bia.id)
    assert new != old and store.resume(new) == bia
    with pytest.raises(StoreError):
        store.resume(old)


def test_the_banner_is_one_line_of_plain_text(store):
    klass = store.create_class("Turma")
    assert store.set_banner(klass.code, "  Olhem   a\taula 5 ").banner == "Olhem a aula 5"
    assert store.get_class(klass.code).banner_at is not None
    assert store.set_banner(klass.code, "").banner_at is None
    for bad in ("x" * 301, "a\x00b", 5):
        with pytest.raises(StoreError) as e:
            store.set_banner(klass.code, bad)
        assert e.value.code == "bad_banner"


def test_an_issue_13_database_is_upgraded_with_its_classes_students_and_work(store_url, raw):
    with raw.begin() as conn:
        config = Config()
        config.set_main_option("script_location", str(MIGRATIONS))
        config.attributes["connection"] = conn
        command.upgrade(config, "0001_first")
        conn.execute(
            sa.text(
                "INSERT INTO classes (code, name, lang, lessons, created_at) "
                "VALUES ('ABCDEF', 'Antiga', 'pt', '[5]', 1.0)"
            )
        )
        conn.execute(
            sa.text(
                "INSERT INTO students (class_id, name, number, resume_hash, created_at) "
                "VALUES (1, 'Bia', '1', :h, 2.0)"
            ),
            {"h": hashlib.sha256(b"ABCDEFGHJKLM").hexdigest()},
        )
    store = open_store(store_url)
    try:
        assert rows(raw, "SELECT version_num FROM alembic_version") == [(head_revision(),)]
        klass = store.get_class("ABCDEF")
        assert (klass.name, klass.policy, klass.banner) == ("Antiga", Policy("always"), "")
        bia = store.resume("ABCD-EFGH-JKLM")
        assert bia.name == "Bia" and store.roster("ABCDEF")[0].last_seen is None
    finally:
        store.close()
