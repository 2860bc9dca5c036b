"""A class's saved work: classes, students, their lab states and every exercise attempt.

:func:`open_store` opens (and migrates) a database — one SQLite file in a data folder by
default, or any SQLAlchemy URL (``postgresql+psycopg://…`` for a department) — and returns a
:class:`Store`. Every method is one short transaction with bound parameters only; every input
is untrusted and checked here (names, numbers, codes, sizes) whatever the caller checked.
A refusal is a :class:`StoreError` with a code and fields, worded in each language by the texts
``store.<code>`` (``app/texts/<lang>/store.yaml``).

Codes: a class code is 6 characters of :data:`ALPHABET`; a student's resume code is 12 of them
(~60 bits from :mod:`secrets`), shown once as ``XXXX-XXXX-XXXX`` and kept only as its SHA-256
(a random high-entropy token: a fast hash is right).

Pure Python (SQLAlchemy and Alembic): imports neither viser nor the web framework.
"""

from __future__ import annotations

import hashlib
import hmac
import json
import math
import secrets
import time
import unicodedata
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import argon2
import sqlalchemy as sa
from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from sqlalchemy import event, exc
from sqlalchemy.dialects import postgresql, sqlite
from sqlalchemy.engine import Connection, Engine

from app import i18n
from app.i18n import Text
from app.store.models import (
    EMAIL_MAX,
    EXERCISE_MAX,
    NAME_MAX,
    NUMBER_MAX,
    VERDICT_MAX,
    ApiToken,
    Attempt,
    Class,
    ClassTeacher,
    LessonSetting,
    SolutionPolicy,
    StepDone,
    Student,
    TabStateRow,
    Teacher,
)

ALPHABET = "ABCDEFGHJKLMNPQRSTUVWXYZ23456789"
"""The characters of class and resume codes: no 0/O, no 1/I (32 of them, 5 bits each)."""

CLASS_CODE_LEN = 6
RESUME_CODE_LEN = 12
DB_FILE = "dinamica.sqlite3"
"""The SQLite file's name in the data folder."""

STATE_MAX = 2_000_000
"""The largest lab state accepted (characters of JSON); a real TabState is a few kB."""
ANSWER_MAX = 4_000
PARAMS_MAX = 20_000
LESSONS_MAX = 200
LESSON_MAX = 9_999
PASSWORD_MIN, PASSWORD_MAX = 10, 1024
BANNER_MAX = 300
POLICIES = ("never", "deadline", "after_wrong", "always")
"""Solution policies: never; after the lesson's deadline; after ``wrong`` wrong attempts;
always."""
WRONG_MAX = 100
API_TOKEN_BYTES = 32

MIGRATIONS = Path(__file__).resolve().parent / "migrations"

MESSAGES = {
    "db_newer": Text("store.db_newer"),
    "db_older": Text("store.db_older"),
    "db_foreign": Text("store.db_foreign"),
    "db_corrupt": Text("store.db_corrupt"),
    "db_unreachable": Text("store.db_unreachable"),
    "bad_url": Text("store.bad_url"),
    "no_class": Text("store.no_class"),
    "no_student": Text("store.no_student"),
    "number_taken": Text("store.number_taken"),
    "bad_name": Text("store.bad_name"),
    "bad_number": Text("store.bad_number"),
    "bad_lang": Text("store.bad_lang"),
    "bad_lessons": Text("store.bad_lessons"),
    "bad_resume": Text("store.bad_resume"),
    "bad_state": Text("store.bad_state"),
    "bad_attempt": Text("store.bad_attempt"),
    "class_codes_exhausted": Text("store.class_codes_exhausted"),
    "bad_email": Text("store.bad_email"),
    "bad_password": Text("store.bad_password"),
    "teacher_exists": Text("store.teacher_exists"),
    "no_teacher": Text("store.no_teacher"),
    "bad_policy": Text("store.bad_policy"),
    "bad_deadline": Text("store.bad_deadline"),
    "bad_banner": Text("store.bad_banner"),
    "not_in_class": Text("store.not_in_class"),
}
"""Each :class:`StoreError` code and its text (``store.<code>``)."""


class StoreError(ValueError):
    """A refusal of the store: ``code`` (a key of :data:`MESSAGES`) and ``fields`` (plain
    values the sentence names); ``str(error)`` is the English sentence, :meth:`text` any."""

    def __init__(self, code: str, /, **fields: Any):
        if code not in MESSAGES:
            raise KeyError(f"unknown store error code {code!r}")
        self.code = code
        self.fields = fields
        super().__init__(self.text("en"))

    def text(self, lang: str) -> str:
        """The sentence in ``lang`` ("pt" or "en")."""
        return MESSAGES[self.code][lang].format(**self.fields)

    def __reduce__(self):
        return (_rebuild, (self.code, self.fields))


def _rebuild(code: str, fields: dict) -> StoreError:
    return StoreError(code, **fields)


@dataclass(frozen=True)
class Policy:
    """When an exercise's solution may be shown: ``kind`` one of :data:`POLICIES`; ``wrong``
    the wrong attempts needed first (kind "after_wrong")."""

    kind: str = "always"
    wrong: int = 0


@dataclass(frozen=True)
class ClassInfo:
    code: str
    name: str
    lang: str
    lessons: tuple[int, ...]
    created_at: float
    policy: Policy = Policy()
    """The class's solution policy (an exercise may have its own: :meth:`Store.policy`)."""
    banner: str = ""
    banner_at: float | None = None


@dataclass(frozen=True)
class TeacherInfo:
    id: int
    email: str
    name: str


@dataclass(frozen=True)
class LessonSettings:
    """A lesson of a class: open to its students or not, and its deadline (POSIX s or None)."""

    lesson: int
    open: bool = True
    deadline: float | None = None


@dataclass(frozen=True)
class TokenInfo:
    id: int
    name: str
    created_at: float
    revoked_at: float | None


@dataclass(frozen=True)
class SeenStudent:
    """A student of a class with their last visit (POSIX s or None: never since joining)."""

    id: int
    name: str
    number: str
    created_at: float
    last_seen: float | None


@dataclass(frozen=True)
class StudentInfo:
    id: int
    class_code: str
    name: str
    number: str

    @property
    def identity(self) -> str:
        """What the student's exercise parameters are drawn from: ``"<class>/<number>"``."""
        return f"{self.class_code}/{self.number}"


@dataclass(frozen=True)
class AttemptRow:
    id: int
    student_id: int
    lesson: int
    exercise: str
    params: dict | None  # None: not read (Store.class_attempts(params=False))
    answer: str
    verdict: str
    at: float


def default_data_dir() -> Path:
    """Where the SQLite file goes by default: ``./dinamica-data``."""
    return Path.cwd() / "dinamica-data"


# ================================================================= checking what comes in
def _clean_code(code: object, length: int) -> str | None:
    """``code`` upper-cased without spaces and dashes, or None when it cannot be one."""
    if not isinstance(code, str) or len(code) > 4 * length:
        return None
    text = "".join(c for c in code.upper() if c not in " -\t")
    if len(text) != length or any(c not in ALPHABET for c in text):
        return None
    return text


def _check_name(name: object) -> str:
    """The name stripped; refused when empty, longer than :data:`NAME_MAX` or with a control
    character (stored literally otherwise: SQL and HTML metacharacters are characters)."""
    if not isinstance(name, str):
        raise StoreError("bad_name", max=NAME_MAX)
    text = name.strip()
    if not 1 <= len(text) <= NAME_MAX or any(unicodedata.category(c)[0] == "C" for c in text):
        raise StoreError("bad_name", max=NAME_MAX)
    return text


def _check_number(number: object) -> str:
    ok = set("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-")
    text = number.strip() if isinstance(number, str) else ""
    if not 1 <= len(text) <= NUMBER_MAX or any(c not in ok for c in text):
        raise StoreError("bad_number", max=NUMBER_MAX)
    return text


def _check_id(student_id: object) -> int:
    if isinstance(student_id, bool) or not isinstance(student_id, int):
        raise StoreError("no_student", id=repr(student_id)[:40])
    return student_id


def _check_lang(lang: object) -> str:
    if lang not in i18n.LANGUAGES:
        raise StoreError("bad_lang", lang=str(lang)[:20], choices=", ".join(i18n.LANGUAGES))
    return str(lang)


def _check_lessons(lessons: object) -> tuple[int, ...]:
    """Lesson numbers in the class's order (repeats dropped)."""
    if isinstance(lessons, str | bytes) or not isinstance(lessons, Sequence):
        raise StoreError("bad_lessons", max=LESSON_MAX)
    lessons = tuple(lessons)
    if len(lessons) > LESSONS_MAX or any(
        isinstance(n, bool) or not isinstance(n, int) or not 0 <= n <= LESSON_MAX for n in lessons
    ):
        raise StoreError("bad_lessons", max=LESSON_MAX)
    return tuple(dict.fromkeys(lessons))


def _check_lesson(lesson: object) -> int:
    if isinstance(lesson, bool) or not isinstance(lesson, int) or not 0 <= lesson <= LESSON_MAX:
        raise StoreError("bad_lessons", max=LESSON_MAX)
    return lesson


def _check_policy(policy: object) -> Policy:
    if (
        not isinstance(policy, Policy)
        or policy.kind not in POLICIES
        or isinstance(policy.wrong, bool)
        or not isinstance(policy.wrong, int)
        or not 0 <= policy.wrong <= WRONG_MAX
        or (policy.kind == "after_wrong" and policy.wrong < 1)
    ):
        raise StoreError("bad_policy", choices=", ".join(POLICIES), max=WRONG_MAX)
    return policy if policy.kind == "after_wrong" else Policy(policy.kind, 0)


def _check_exercise(exercise: object) -> str:
    if not isinstance(exercise, str) or not 1 <= len(exercise) <= EXERCISE_MAX:
        raise StoreError("bad_policy", choices=", ".join(POLICIES), max=WRONG_MAX)
    return exercise


def _check_email(email: object) -> str:
    """An e-mail address, lower-cased: one "@", no spaces or control characters."""
    text = email.strip().lower() if isinstance(email, str) else ""
    local, _, domain = text.partition("@")
    if (
        not 3 <= len(text) <= EMAIL_MAX
        or not local
        or not domain
        or "@" in domain
        or any(c.isspace() or unicodedata.category(c)[0] == "C" for c in text)
    ):
        raise StoreError("bad_email", max=EMAIL_MAX)
    return text


def _check_password(password: object) -> str:
    if not isinstance(password, str) or not PASSWORD_MIN <= len(password) <= PASSWORD_MAX:
        raise StoreError("bad_password", min=PASSWORD_MIN, max=PASSWORD_MAX)
    return password


_HASHER = argon2.PasswordHasher()
_DUMMY_HASH = _HASHER.hash("not a password of anybody's")
"""Verified against when the e-mail is unknown, so that a sign-in takes as long either way."""


def _hash(resume: str) -> str:
    return hashlib.sha256(resume.encode("ascii")).hexdigest()


def _new_code(length: int) -> str:
    return "".join(secrets.choice(ALPHABET) for _ in range(length))


def show_resume(code: str) -> str:
    """A 12-character resume code as it is shown: ``XXXX-XXXX-XXXX``."""
    return "-".join(code[i : i + 4] for i in range(0, len(code), 4))


def resume_code(text: object) -> str:
    """``text`` as a resume code is shown (``XXXX-XXXX-XXXX``; case, spaces and dashes as a
    student types them), or "" when it cannot be one (a cookie, a link: untrusted input)."""
    code = _clean_code(text, RESUME_CODE_LEN)
    return "" if code is None else show_resume(code)


# ================================================================= opening
def _config(connection: Connection | None = None) -> Config:
    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS).replace("%", "%%"))
    if connection is not None:
        cfg.attributes["connection"] = connection
    return cfg


def head_revision() -> str:
    """The newest schema revision this code knows."""
    return ScriptDirectory.from_config(_config()).get_current_head()


def _sqlite_pragmas(dbapi_connection, _record) -> None:
    dbapi_connection.isolation_level = None  # transactions begun by _begin below
    cursor = dbapi_connection.cursor()
    cursor.execute("PRAGMA busy_timeout = 5000")
    cursor.execute("PRAGMA journal_mode = WAL")
    cursor.execute("PRAGMA foreign_keys = ON")
    cursor.close()


def _sqlite_begin(conn: Connection) -> None:
    # A writer takes the write lock at once (BEGIN IMMEDIATE), so busy_timeout applies instead
    # of a read transaction failing when it turns into a write.
    immediate = conn.get_execution_options().get("write", False)
    conn.exec_driver_sql("BEGIN IMMEDIATE" if immediate else "BEGIN")


def _url(database: str | None, data_dir: str | Path | None) -> sa.URL:
    if database is None:
        folder = Path(data_dir) if data_dir is not None else default_data_dir()
        folder = folder.expanduser().resolve()
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise StoreError("db_unreachable", where=str(folder), reason=str(e)) from None
        return sa.URL.create("sqlite", database=str(folder / DB_FILE))
    try:
        url = sa.make_url(database)
    except (exc.ArgumentError, ValueError):
        raise StoreError("bad_url", url=str(database)[:200]) from None
    if url.get_backend_name() not in ("sqlite", "postgresql"):
        raise StoreError("bad_url", url=url.render_as_string(hide_password=True)[:200])
    if url.get_backend_name() == "sqlite" and url.database in (None, "", ":memory:"):
        raise StoreError("bad_url", url=url.render_as_string(hide_password=True)[:200])
    return url


def _where(url: sa.URL) -> str:
    if url.get_backend_name() == "sqlite":
        return str(Path(url.database).resolve())
    return f"postgresql://{url.host or 'localhost'}:{url.port or 5432}/{url.database}"


def open_store(
    database: str | None = None, data_dir: str | Path | None = None, *, upgrade: bool = True
) -> Store:
    """The store of ``database`` (a SQLAlchemy URL) or, when None, of the SQLite file
    ``<data_dir>/dinamica.sqlite3`` (``data_dir`` default :func:`default_data_dir`, created),
    migrated to the newest schema when ``upgrade``.

    Raises:
        StoreError: "db_newer" (a schema revision this code does not know), "db_older" (an old
            schema and ``upgrade`` False), "db_foreign" (tables but not ours), "db_corrupt" (not
            a database file), "db_unreachable" (cannot connect), "bad_url".
    """
    url = _url(database, data_dir)
    where = _where(url)
    sqlite_file = url.get_backend_name() == "sqlite"
    if sqlite_file:
        path = Path(url.database)
        if path.is_file() and path.stat().st_size > 0:
            with path.open("rb") as f:
                if f.read(16) != b"SQLite format 3\x00":
                    raise StoreError("db_corrupt", where=where, reason="not a SQLite file")
        engine = sa.create_engine(url, connect_args={"timeout": 5.0})
        event.listen(engine, "connect", _sqlite_pragmas)
        event.listen(engine, "begin", _sqlite_begin)
    else:
        engine = sa.create_engine(
            url, pool_pre_ping=True, connect_args={"connect_timeout": 5}, pool_size=5
        )
    try:
        _prepare(engine, where, upgrade)
    except StoreError:
        engine.dispose()
        raise
    except exc.OperationalError as e:
        engine.dispose()
        reason = str(e.orig if e.orig is not None else e).strip().splitlines()[0][:300]
        if sqlite_file and "not a database" in reason:
            raise StoreError("db_corrupt", where=where, reason=reason) from None
        raise StoreError("db_unreachable", where=where, reason=reason) from None
    except exc.DatabaseError as e:
        engine.dispose()
        reason = str(e.orig if e.orig is not None else e).strip().splitlines()[0][:300]
        raise StoreError("db_corrupt", where=where, reason=reason) from None
    return Store(engine, where)


def _prepare(engine: Engine, where: str, upgrade: bool) -> None:
    """Refuse a database that is not ours or newer than the code; migrate it to head."""
    script = ScriptDirectory.from_config(_config())
    head = script.get_current_head()
    with engine.connect().execution_options(write=True) as conn:
        tables = set(sa.inspect(conn).get_table_names())
        current = MigrationContext.configure(conn).get_current_revision()
        conn.rollback()
        if tables and "alembic_version" not in tables:
            raise StoreError("db_foreign", where=where, tables=", ".join(sorted(tables))[:300])
        if current is not None:
            try:
                known = script.get_revision(current)
            except Exception:  # alembic raises several kinds for an unknown id
                known = None
            if known is None:
                raise StoreError("db_newer", where=where, found=current, known=head)
        if current != head:
            if not upgrade:
                raise StoreError("db_older", where=where, found=current or "-", known=head)
            command.upgrade(_config(conn), "head")
            conn.commit()


# ================================================================= the store
class Store:
    """One database's classes, students, states and attempts (thread-safe: every method is a
    transaction of its own on a pooled connection)."""

    def __init__(self, engine: Engine, where: str):
        self._engine = engine
        self.url = engine.url.render_as_string(hide_password=True)
        self.where = where
        """What to tell a teacher: the SQLite file's path or ``postgresql://host:port/db``."""

    def __repr__(self) -> str:
        return f"Store({self.where!r})"

    @property
    def dialect(self) -> str:
        """The database kind: "sqlite" or "postgresql"."""
        return self._engine.dialect.name

    @contextmanager
    def _read(self) -> Iterator[Connection]:
        with self._engine.connect() as conn:
            yield conn
            conn.rollback()

    @contextmanager
    def _write(self) -> Iterator[Connection]:
        with self._engine.connect().execution_options(write=True) as conn:
            with conn.begin():
                yield conn

    def close(self) -> None:
        self._engine.dispose()

    def _insert(self, table):
        """An INSERT with this database's ``ON CONFLICT`` clauses (SQLite or PostgreSQL)."""
        return (postgresql if self.dialect == "postgresql" else sqlite).insert(table)

    # ---------------------------------------------------------------- classes
    def create_class(
        self,
        name: str,
        lang: str = "pt",
        lessons: Sequence[int] = (),
        teacher_id: int | None = None,
        policy: Policy = Policy(),
    ) -> ClassInfo:
        """A new class with a fresh unique code; ``teacher_id`` becomes its owner; ``policy``
        is its solution policy (an exercise may get its own: :meth:`set_policy`).

        Raises:
            StoreError: "bad_name", "bad_lang", "bad_lessons", "bad_policy", "no_teacher".
        """
        name = _check_name(name)
        lang = _check_lang(lang)
        lessons = _check_lessons(lessons)
        policy = _check_policy(policy)
        now = time.time()
        for _ in range(20):
            code = _new_code(CLASS_CODE_LEN)
            try:
                with self._write() as conn:
                    class_id = conn.execute(
                        sa.insert(Class)
                        .values(
                            code=code,
                            name=name,
                            lang=lang,
                            lessons=list(lessons),
                            created_at=now,
                            solution_policy=policy.kind,
                            solution_wrong=policy.wrong,
                        )
                        .returning(Class.id)
                    ).scalar_one()
                    if teacher_id is not None:
                        self._check_teacher(conn, teacher_id)
                        conn.execute(
                            sa.insert(ClassTeacher).values(
                                class_id=class_id, teacher_id=teacher_id, role="owner"
                            )
                        )
            except exc.IntegrityError:
                continue  # that code is taken: draw another
            return ClassInfo(code, name, lang, lessons, now, policy)
        raise StoreError("class_codes_exhausted")

    _CLASS_COLS = (
        Class.code,
        Class.name,
        Class.lang,
        Class.lessons,
        Class.created_at,
        Class.solution_policy,
        Class.solution_wrong,
        Class.banner,
        Class.banner_at,
    )

    @staticmethod
    def _class_info(row) -> ClassInfo:
        return ClassInfo(
            row.code,
            row.name,
            row.lang,
            tuple(int(n) for n in row.lessons),
            row.created_at,
            Policy(row.solution_policy, int(row.solution_wrong)),
            row.banner or "",
            row.banner_at,
        )

    def get_class(self, code: str) -> ClassInfo:
        """The class of ``code`` (case, spaces and dashes ignored). Raises StoreError("no_class")."""
        clean = _clean_code(code, CLASS_CODE_LEN)
        if clean is None:
            raise StoreError("no_class", code=str(code)[:20])
        with self._read() as conn:
            row = conn.execute(sa.select(*self._CLASS_COLS).where(Class.code == clean)).first()
        if row is None:
            raise StoreError("no_class", code=clean)
        return self._class_info(row)

    def classes(self) -> list[ClassInfo]:
        """Every class, oldest first."""
        with self._read() as conn:
            rows = conn.execute(sa.select(*self._CLASS_COLS).order_by(Class.id)).all()
        return [self._class_info(row) for row in rows]

    # ---------------------------------------------------------------- students
    _STUDENT_COLS = (Student.id, Class.code, Student.name, Student.number)

    def _students(self):
        return sa.select(*self._STUDENT_COLS).join(Class, Student.class_id == Class.id)

    def join(self, code: str, name: str, number: str) -> tuple[StudentInfo, str]:
        """A new student of the class ``code`` and their resume code (``XXXX-XXXX-XXXX``: shown
        once, only its hash is kept).

        Raises:
            StoreError: "no_class", "bad_name", "bad_number", "number_taken" (a classmate has
                that number: they come back with their resume code).
        """
        clean = _clean_code(code, CLASS_CODE_LEN)
        if clean is None:
            raise StoreError("no_class", code=str(code)[:20])
        name = _check_name(name)
        number = _check_number(number)
        resume = _new_code(RESUME_CODE_LEN)
        try:
            with self._write() as conn:
                class_id = conn.execute(sa.select(Class.id).where(Class.code == clean)).scalar()
                if class_id is None:
                    raise StoreError("no_class", code=clean)
                taken = conn.execute(
                    sa.select(Student.id).where(
                        Student.class_id == class_id, Student.number == number
                    )
                ).first()
                if taken is not None:
                    raise StoreError("number_taken", number=number, code=clean)
                student_id = conn.execute(
                    sa.insert(Student)
                    .values(
                        class_id=class_id,
                        name=name,
                        number=number,
                        resume_hash=_hash(resume),
                        created_at=time.time(),
                    )
                    .returning(Student.id)
                ).scalar_one()
        except exc.IntegrityError:  # the same number joined at the same moment
            raise StoreError("number_taken", number=number, code=clean) from None
        return StudentInfo(student_id, clean, name, number), show_resume(resume)

    def resume(self, resume_code: str) -> StudentInfo:
        """The student whose resume code this is (dashes, spaces, case ignored).

        Raises:
            StoreError: "bad_resume".
        """
        clean = _clean_code(resume_code, RESUME_CODE_LEN)
        if clean is None:
            raise StoreError("bad_resume")
        digest = _hash(clean)
        with self._read() as conn:
            row = conn.execute(
                self._students()
                .add_columns(Student.resume_hash)
                .where(Student.resume_hash == digest)
            ).first()
        if row is None or not hmac.compare_digest(row.resume_hash, digest):
            raise StoreError("bad_resume")
        return StudentInfo(row.id, row.code, row.name, row.number)

    def student(self, student_id: int) -> StudentInfo:
        """The student ``student_id``. Raises StoreError("no_student")."""
        student_id = _check_id(student_id)
        with self._read() as conn:
            row = conn.execute(self._students().where(Student.id == student_id)).first()
        if row is None:
            raise StoreError("no_student", id=student_id)
        return StudentInfo(row.id, row.code, row.name, row.number)

    def students(self, code: str) -> list[StudentInfo]:
        """The students of the class ``code``, in the order they joined. Raises "no_class"."""
        info = self.get_class(code)
        with self._read() as conn:
            rows = conn.execute(
                self._students().where(Class.code == info.code).order_by(Student.id)
            ).all()
        return [StudentInfo(r.id, r.code, r.name, r.number) for r in rows]

    # ---------------------------------------------------------------- states
    def save_state(self, student_id: int, state_json: str) -> None:
        """Keep ``state_json`` (a TabState's JSON) as the student's lab state, replacing theirs.

        Raises:
            StoreError: "no_student", "bad_state" (not JSON, or larger than STATE_MAX).
        """
        student_id = _check_id(student_id)
        if not isinstance(state_json, str) or len(state_json) > STATE_MAX:
            raise StoreError("bad_state", max=STATE_MAX)
        try:
            parsed = json.loads(state_json)
        except ValueError:
            raise StoreError("bad_state", max=STATE_MAX) from None
        values = dict(student_id=student_id, state=state_json, updated_at=time.time())
        insert = self._insert(TabStateRow)
        upsert = insert.values(**values).on_conflict_do_update(
            index_elements=[TabStateRow.student_id],
            set_={"state": values["state"], "updated_at": values["updated_at"]},
        )
        try:
            with self._write() as conn:
                conn.execute(upsert)
                self._note_steps(conn, student_id, parsed, values["updated_at"])
                conn.execute(
                    sa.update(Student)
                    .where(Student.id == student_id)
                    .values(last_seen=values["updated_at"])
                )
        except exc.IntegrityError:  # no such student (the foreign key)
            raise StoreError("no_student", id=student_id) from None

    def load_state(self, student_id: int) -> str | None:
        """The student's saved lab state (JSON), or None when nothing was saved yet."""
        student_id = _check_id(student_id)
        with self._read() as conn:
            return conn.execute(
                sa.select(TabStateRow.state).where(TabStateRow.student_id == student_id)
            ).scalar()

    # ---------------------------------------------------------------- attempts
    def record_attempt(
        self,
        student_id: int,
        lesson: int,
        exercise: str,
        params: dict,
        answer: str,
        verdict: str,
        at: float,
    ) -> int:
        """Append one exercise attempt (never overwritten); its id.

        Raises:
            StoreError: "no_student", "bad_attempt" (a field of the wrong kind or too large).
        """
        student_id = _check_id(student_id)
        ok = (
            isinstance(lesson, int)
            and not isinstance(lesson, bool)
            and 0 <= lesson <= LESSON_MAX
            and isinstance(exercise, str)
            and 1 <= len(exercise) <= EXERCISE_MAX
            and isinstance(params, dict)
            and isinstance(answer, str)
            and len(answer) <= ANSWER_MAX
            and isinstance(verdict, str)
            and 1 <= len(verdict) <= VERDICT_MAX
            and isinstance(at, int | float)
            and not isinstance(at, bool)
            and math.isfinite(at)
        )
        if ok:
            try:
                ok = len(json.dumps(params, allow_nan=False)) <= PARAMS_MAX
            except (TypeError, ValueError):
                ok = False
        if not ok:
            raise StoreError("bad_attempt", answer_max=ANSWER_MAX)
        try:
            with self._write() as conn:
                conn.execute(
                    sa.update(Student).where(Student.id == student_id).values(last_seen=at)
                )
                return conn.execute(
                    sa.insert(Attempt)
                    .values(
                        student_id=student_id,
                        lesson=lesson,
                        exercise=exercise,
                        params=params,
                        answer=answer,
                        verdict=verdict,
                        at=float(at),
                    )
                    .returning(Attempt.id)
                ).scalar_one()
        except exc.IntegrityError:
            raise StoreError("no_student", id=student_id) from None

    @staticmethod
    def _attempt_rows(params: bool = True):
        """SELECT of attempts as :class:`AttemptRow` columns (``params`` False: not read)."""
        return sa.select(
            Attempt.id,
            Attempt.student_id,
            Attempt.lesson,
            Attempt.exercise,
            Attempt.params if params else sa.null(),
            Attempt.answer,
            Attempt.verdict,
            Attempt.at,
        ).order_by(Attempt.id)

    def attempts(self, student_id: int) -> list[AttemptRow]:
        """The student's attempts, oldest first."""
        student_id = _check_id(student_id)
        with self._read() as conn:
            rows = conn.execute(self._attempt_rows().where(Attempt.student_id == student_id)).all()
        return [AttemptRow(*row) for row in rows]

    # ---------------------------------------------------------------- last visits, steps
    def seen(self, student_id: int, at: float | None = None) -> None:
        """Note the student's visit now (or at ``at``): the roster's "last seen"."""
        student_id = _check_id(student_id)
        with self._write() as conn:
            conn.execute(
                sa.update(Student)
                .where(Student.id == student_id)
                .values(last_seen=time.time() if at is None else float(at))
            )

    def _note_steps(self, conn: Connection, student_id: int, state: Any, now: float) -> None:
        """The guided steps a saved state (parsed JSON) says are done, kept per lesson (never
        removed: a student who reopens a lesson keeps what they did)."""
        try:
            progress = state.get("lesson") or {}
            lesson, done = progress.get("lesson"), progress.get("done") or []
        except AttributeError:  # not a lab state's shape: nothing to note
            return
        if isinstance(lesson, bool) or not isinstance(lesson, int) or not isinstance(done, list):
            return
        steps = [d for d in done if isinstance(d, str) and 1 <= len(d) <= EXERCISE_MAX][:200]
        if not steps or not 0 <= lesson <= LESSON_MAX:
            return
        insert = self._insert(StepDone)
        conn.execute(
            insert.values(
                [dict(student_id=student_id, lesson=lesson, step=d, at=now) for d in steps]
            ).on_conflict_do_nothing()
        )

    def steps_done(self, code: str) -> dict[int, dict[int, set[str]]]:
        """Student id → lesson → the ids of the guided steps they did, for the class ``code``."""
        info = self.get_class(code)
        out: dict[int, dict[int, set[str]]] = {}
        with self._read() as conn:
            rows = conn.execute(
                sa.select(StepDone.student_id, StepDone.lesson, StepDone.step)
                .join(Student, Student.id == StepDone.student_id)
                .join(Class, Class.id == Student.class_id)
                .where(Class.code == info.code)
            ).all()
        for row in rows:
            out.setdefault(row.student_id, {}).setdefault(row.lesson, set()).add(row.step)
        return out

    def roster(self, code: str) -> list[SeenStudent]:
        """The students of the class ``code`` with their last visits, in the order they joined."""
        info = self.get_class(code)
        with self._read() as conn:
            rows = conn.execute(
                sa.select(
                    Student.id, Student.name, Student.number, Student.created_at, Student.last_seen
                )
                .join(Class, Student.class_id == Class.id)
                .where(Class.code == info.code)
                .order_by(Student.id)
            ).all()
        return [SeenStudent(*row) for row in rows]

    def class_attempts(self, code: str, params: bool = True) -> list[AttemptRow]:
        """Every attempt of every student of the class ``code``, oldest first; without
        ``params`` their parameters are not read (``params`` None: the teacher's tables need
        none, and reading them is most of the time a big class's report takes)."""
        info = self.get_class(code)
        with self._read() as conn:
            rows = conn.execute(
                self._attempt_rows(params)
                .join(Student, Student.id == Attempt.student_id)
                .join(Class, Class.id == Student.class_id)
                .where(Class.code == info.code)
            ).all()
        return [AttemptRow(*row) for row in rows]

    def reset_resume(self, student_id: int) -> str:
        """A new resume code for the student (the old one stops working); shown once."""
        student_id = _check_id(student_id)
        resume = _new_code(RESUME_CODE_LEN)
        with self._write() as conn:
            done = conn.execute(
                sa.update(Student).where(Student.id == student_id).values(resume_hash=_hash(resume))
            ).rowcount
        if not done:
            raise StoreError("no_student", id=student_id)
        return show_resume(resume)

    # ---------------------------------------------------------------- teachers
    def add_teacher(self, email: str, password: str, name: str = "") -> TeacherInfo:
        """A teacher's account (the password kept only as its Argon2 hash).

        Raises:
            StoreError: "bad_email", "bad_password", "bad_name", "teacher_exists".
        """
        email = _check_email(email)
        password = _check_password(password)
        name = _check_name(name) if str(name).strip() else email.partition("@")[0][:NAME_MAX]
        digest = _HASHER.hash(password)
        try:
            with self._write() as conn:
                teacher_id = conn.execute(
                    sa.insert(Teacher)
                    .values(email=email, name=name, password_hash=digest, created_at=time.time())
                    .returning(Teacher.id)
                ).scalar_one()
        except exc.IntegrityError:
            raise StoreError("teacher_exists", email=email) from None
        return TeacherInfo(teacher_id, email, name)

    def set_password(self, email: str, password: str) -> TeacherInfo:
        """A teacher's new password. Raises StoreError("no_teacher", "bad_password")."""
        teacher = self.teacher_by_email(email)
        digest = _HASHER.hash(_check_password(password))
        with self._write() as conn:
            conn.execute(
                sa.update(Teacher).where(Teacher.id == teacher.id).values(password_hash=digest)
            )
        return teacher

    def sign_in(self, email: object, password: object) -> TeacherInfo | None:
        """The teacher whose e-mail and password these are, or None (an unknown e-mail takes
        the same Argon2 verification as a wrong password)."""
        try:
            email = _check_email(email)
        except StoreError:
            email = ""
        if not isinstance(password, str) or len(password) > PASSWORD_MAX:
            password = ""
        with self._read() as conn:
            row = conn.execute(
                sa.select(Teacher.id, Teacher.email, Teacher.name, Teacher.password_hash).where(
                    Teacher.email == email
                )
            ).first()
        try:
            _HASHER.verify(row.password_hash if row else _DUMMY_HASH, password)
        except (argon2.exceptions.VerificationError, argon2.exceptions.InvalidHashError):
            return None
        if row is None:
            return None
        if _HASHER.check_needs_rehash(row.password_hash):
            with self._write() as conn:
                conn.execute(
                    sa.update(Teacher)
                    .where(Teacher.id == row.id)
                    .values(password_hash=_HASHER.hash(password))
                )
        return TeacherInfo(row.id, row.email, row.name)

    def teachers(self) -> list[TeacherInfo]:
        """Every teacher's account, oldest first."""
        with self._read() as conn:
            rows = conn.execute(
                sa.select(Teacher.id, Teacher.email, Teacher.name).order_by(Teacher.id)
            ).all()
        return [TeacherInfo(*row) for row in rows]

    def teacher(self, teacher_id: int) -> TeacherInfo:
        """The teacher ``teacher_id``. Raises StoreError("no_teacher")."""
        with self._read() as conn:
            return self._check_teacher(conn, teacher_id)

    def teacher_by_email(self, email: str) -> TeacherInfo:
        email = _check_email(email)
        with self._read() as conn:
            row = conn.execute(
                sa.select(Teacher.id, Teacher.email, Teacher.name).where(Teacher.email == email)
            ).first()
        if row is None:
            raise StoreError("no_teacher", who=email)
        return TeacherInfo(*row)

    @staticmethod
    def _check_teacher(conn: Connection, teacher_id: object) -> TeacherInfo:
        if isinstance(teacher_id, bool) or not isinstance(teacher_id, int):
            raise StoreError("no_teacher", who=repr(teacher_id)[:40])
        row = conn.execute(
            sa.select(Teacher.id, Teacher.email, Teacher.name).where(Teacher.id == teacher_id)
        ).first()
        if row is None:
            raise StoreError("no_teacher", who=teacher_id)
        return TeacherInfo(*row)

    def classes_of(self, teacher_id: int) -> list[ClassInfo]:
        """The classes the teacher teaches (owner or co-teacher), newest first."""
        with self._read() as conn:
            rows = conn.execute(
                sa.select(*self._CLASS_COLS)
                .join(ClassTeacher, ClassTeacher.class_id == Class.id)
                .where(ClassTeacher.teacher_id == teacher_id)
                .order_by(Class.id.desc())
            ).all()
        return [self._class_info(row) for row in rows]

    def teaches(self, teacher_id: int, code: str) -> bool:
        """Whether the teacher teaches the class ``code`` (False for an unknown class too)."""
        clean = _clean_code(code, CLASS_CODE_LEN)
        if clean is None or isinstance(teacher_id, bool) or not isinstance(teacher_id, int):
            return False
        with self._read() as conn:
            return (
                conn.execute(
                    sa.select(ClassTeacher.role)
                    .join(Class, Class.id == ClassTeacher.class_id)
                    .where(Class.code == clean, ClassTeacher.teacher_id == teacher_id)
                ).first()
                is not None
            )

    def teachers_of(self, code: str) -> list[tuple[TeacherInfo, str]]:
        """(teacher, role "owner" or "co") of the class ``code``."""
        info = self.get_class(code)
        with self._read() as conn:
            rows = conn.execute(
                sa.select(Teacher.id, Teacher.email, Teacher.name, ClassTeacher.role)
                .join(ClassTeacher, ClassTeacher.teacher_id == Teacher.id)
                .join(Class, Class.id == ClassTeacher.class_id)
                .where(Class.code == info.code)
                .order_by(ClassTeacher.role.desc(), Teacher.id)
            ).all()
        return [(TeacherInfo(r.id, r.email, r.name), r.role) for r in rows]

    def add_co_teacher(self, code: str, email: str) -> TeacherInfo:
        """Let the teacher of ``email`` (an existing account) teach the class ``code`` too."""
        info = self.get_class(code)
        teacher = self.teacher_by_email(email)
        insert = self._insert(ClassTeacher)
        with self._write() as conn:
            class_id = conn.execute(sa.select(Class.id).where(Class.code == info.code)).scalar()
            conn.execute(
                insert.values(
                    class_id=class_id, teacher_id=teacher.id, role="co"
                ).on_conflict_do_nothing()
            )
        return teacher

    # ---------------------------------------------------------------- a class's settings
    def _class_id(self, conn: Connection, code: str) -> int:
        clean = _clean_code(code, CLASS_CODE_LEN)
        class_id = (
            None
            if clean is None
            else conn.execute(sa.select(Class.id).where(Class.code == clean)).scalar()
        )
        if class_id is None:
            raise StoreError("no_class", code=str(code)[:20])
        return class_id

    def update_class(
        self,
        code: str,
        *,
        name: str | None = None,
        lang: str | None = None,
        lessons: Sequence[int] | None = None,
        policy: Policy | None = None,
    ) -> ClassInfo:
        """Change a class's name, language, lessons (in order) or solution policy."""
        values: dict[str, Any] = {}
        if name is not None:
            values["name"] = _check_name(name)
        if lang is not None:
            values["lang"] = _check_lang(lang)
        if lessons is not None:
            values["lessons"] = list(_check_lessons(lessons))
        if policy is not None:
            policy = _check_policy(policy)
            values.update(solution_policy=policy.kind, solution_wrong=policy.wrong)
        with self._write() as conn:
            class_id = self._class_id(conn, code)
            if values:
                conn.execute(sa.update(Class).where(Class.id == class_id).values(**values))
        return self.get_class(code)

    def lesson_settings(self, code: str) -> dict[int, LessonSettings]:
        """Each lesson of the class (in its order): open or not, its deadline."""
        info = self.get_class(code)
        with self._read() as conn:
            rows = conn.execute(
                sa.select(LessonSetting.lesson, LessonSetting.is_open, LessonSetting.deadline)
                .join(Class, Class.id == LessonSetting.class_id)
                .where(Class.code == info.code)
            ).all()
        kept = {r.lesson: LessonSettings(r.lesson, bool(r.is_open), r.deadline) for r in rows}
        return {n: kept.get(n, LessonSettings(n)) for n in info.lessons}

    _UNSET: Any = object()

    def set_lesson(
        self, code: str, lesson: int, *, open: bool | None = None, deadline: Any = _UNSET
    ) -> LessonSettings:
        """Open or close a lesson of the class, or set its deadline (POSIX s; None: none).

        Raises:
            StoreError: "no_class", "bad_lessons" (not a lesson of the class), "bad_deadline".
        """
        lesson = _check_lesson(lesson)
        if (
            deadline is not self._UNSET
            and deadline is not None
            and (
                isinstance(deadline, bool)
                or not isinstance(deadline, int | float)
                or not math.isfinite(deadline)
                or not 0 <= deadline < 1e11
            )
        ):
            raise StoreError("bad_deadline")
        info = self.get_class(code)
        if lesson not in info.lessons:
            raise StoreError("bad_lessons", max=LESSON_MAX)
        current = self.lesson_settings(code)[lesson]
        new = LessonSettings(
            lesson,
            current.open if open is None else bool(open),
            current.deadline
            if deadline is self._UNSET
            else (None if deadline is None else float(deadline)),
        )
        insert = self._insert(LessonSetting)
        with self._write() as conn:
            class_id = self._class_id(conn, code)
            conn.execute(
                insert.values(
                    class_id=class_id, lesson=lesson, is_open=new.open, deadline=new.deadline
                ).on_conflict_do_update(
                    index_elements=[LessonSetting.class_id, LessonSetting.lesson],
                    set_={"is_open": new.open, "deadline": new.deadline},
                )
            )
        return new

    def set_policy(self, code: str, lesson: int, exercise: str, policy: Policy | None) -> None:
        """An exercise's own solution policy (None: the class's again)."""
        lesson, exercise = _check_lesson(lesson), _check_exercise(exercise)
        with self._write() as conn:
            class_id = self._class_id(conn, code)
            conn.execute(
                sa.delete(SolutionPolicy).where(
                    SolutionPolicy.class_id == class_id,
                    SolutionPolicy.lesson == lesson,
                    SolutionPolicy.exercise == exercise,
                )
            )
            if policy is not None:
                policy = _check_policy(policy)
                conn.execute(
                    sa.insert(SolutionPolicy).values(
                        class_id=class_id,
                        lesson=lesson,
                        exercise=exercise,
                        policy=policy.kind,
                        wrong=policy.wrong,
                    )
                )

    def policies(self, code: str) -> dict[tuple[int, str], Policy]:
        """The exercises of the class ``code`` that have their own policy."""
        info = self.get_class(code)
        with self._read() as conn:
            rows = conn.execute(
                sa.select(
                    SolutionPolicy.lesson,
                    SolutionPolicy.exercise,
                    SolutionPolicy.policy,
                    SolutionPolicy.wrong,
                )
                .join(Class, Class.id == SolutionPolicy.class_id)
                .where(Class.code == info.code)
            ).all()
        return {(r.lesson, r.exercise): Policy(r.policy, int(r.wrong)) for r in rows}

    def policy(self, code: str, lesson: int, exercise: str) -> Policy:
        """The solution policy of an exercise in the class (its own or the class's)."""
        info = self.get_class(code)
        return self.policies(code).get((lesson, exercise), info.policy)

    def solution_allowed(
        self, student_id: int, lesson: int, exercise: str, now: float | None = None
    ) -> tuple[bool, Policy, int]:
        """Whether the student may see the exercise's solution now, by their class's policy:
        (allowed, the policy, their wrong attempts at it so far). Decided here, on the server,
        from the attempts the database holds."""
        student = self.student(student_id)
        lesson, exercise = _check_lesson(lesson), _check_exercise(exercise)
        policy = self.policy(student.class_code, lesson, exercise)
        with self._read() as conn:
            wrong = conn.execute(
                sa.select(sa.func.count())
                .select_from(Attempt)
                .where(
                    Attempt.student_id == student_id,
                    Attempt.lesson == lesson,
                    Attempt.exercise == exercise,
                    Attempt.verdict == "wrong",
                )
            ).scalar_one()
        now = time.time() if now is None else float(now)
        if policy.kind == "always":
            allowed = True
        elif policy.kind == "after_wrong":
            allowed = wrong >= policy.wrong
        elif policy.kind == "deadline":
            settings = self.lesson_settings(student.class_code).get(lesson)
            allowed = bool(settings and settings.deadline is not None and now >= settings.deadline)
        else:
            allowed = False
        return allowed, policy, int(wrong)

    def set_banner(self, code: str, text: str) -> ClassInfo:
        """The teacher's short message to the class ("" takes it down)."""
        if not isinstance(text, str):
            raise StoreError("bad_banner", max=BANNER_MAX)
        text = " ".join(text.split())
        if len(text) > BANNER_MAX or any(unicodedata.category(c)[0] == "C" for c in text):
            raise StoreError("bad_banner", max=BANNER_MAX)
        with self._write() as conn:
            class_id = self._class_id(conn, code)
            conn.execute(
                sa.update(Class)
                .where(Class.id == class_id)
                .values(banner=text, banner_at=time.time() if text else None)
            )
        return self.get_class(code)

    # ---------------------------------------------------------------- API tokens
    def create_token(self, teacher_id: int, name: str) -> tuple[TokenInfo, str]:
        """A new API token for the teacher's scripts: (its info, the token: shown once)."""
        name = _check_name(name)
        secret = "dlt_" + secrets.token_urlsafe(API_TOKEN_BYTES)
        now = time.time()
        with self._write() as conn:
            self._check_teacher(conn, teacher_id)
            token_id = conn.execute(
                sa.insert(ApiToken)
                .values(
                    teacher_id=teacher_id,
                    name=name,
                    token_hash=hashlib.sha256(secret.encode()).hexdigest(),
                    created_at=now,
                )
                .returning(ApiToken.id)
            ).scalar_one()
        return TokenInfo(token_id, name, now, None), secret

    def tokens(self, teacher_id: int) -> list[TokenInfo]:
        with self._read() as conn:
            rows = conn.execute(
                sa.select(ApiToken.id, ApiToken.name, ApiToken.created_at, ApiToken.revoked_at)
                .where(ApiToken.teacher_id == teacher_id)
                .order_by(ApiToken.id)
            ).all()
        return [TokenInfo(*row) for row in rows]

    def revoke_token(self, teacher_id: int, token_id: int) -> bool:
        """Revoke one of the teacher's tokens (another teacher's: nothing, False)."""
        with self._write() as conn:
            return bool(
                conn.execute(
                    sa.update(ApiToken)
                    .where(
                        ApiToken.id == token_id,
                        ApiToken.teacher_id == teacher_id,
                        ApiToken.revoked_at.is_(None),
                    )
                    .values(revoked_at=time.time())
                ).rowcount
            )

    def teacher_by_token(self, secret: object) -> TeacherInfo | None:
        """The teacher of a live API token, or None."""
        if not isinstance(secret, str) or not secret.startswith("dlt_") or len(secret) > 100:
            return None
        digest = hashlib.sha256(secret.encode()).hexdigest()
        with self._read() as conn:
            row = conn.execute(
                sa.select(Teacher.id, Teacher.email, Teacher.name, ApiToken.token_hash)
                .join(ApiToken, ApiToken.teacher_id == Teacher.id)
                .where(ApiToken.token_hash == digest, ApiToken.revoked_at.is_(None))
            ).first()
        if row is None or not hmac.compare_digest(row.token_hash, digest):
            return None
        return TeacherInfo(row.id, row.email, row.name)
