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
    EXERCISE_MAX,
    NAME_MAX,
    NUMBER_MAX,
    VERDICT_MAX,
    Attempt,
    Class,
    Student,
    TabStateRow,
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
class ClassInfo:
    code: str
    name: str
    lang: str
    lessons: tuple[int, ...]
    created_at: float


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
    params: dict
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

    # ---------------------------------------------------------------- classes
    def create_class(self, name: str, lang: str = "pt", lessons: Sequence[int] = ()) -> ClassInfo:
        """A new class with a fresh unique code.

        Raises:
            StoreError: "bad_name", "bad_lang", "bad_lessons".
        """
        name = _check_name(name)
        if lang not in i18n.LANGUAGES:
            raise StoreError("bad_lang", lang=str(lang)[:20], choices=", ".join(i18n.LANGUAGES))
        if isinstance(lessons, str | bytes) or not isinstance(lessons, Sequence):
            raise StoreError("bad_lessons", max=LESSON_MAX)
        lessons = tuple(lessons)
        if len(lessons) > LESSONS_MAX or any(
            isinstance(n, bool) or not isinstance(n, int) or not 0 <= n <= LESSON_MAX
            for n in lessons
        ):
            raise StoreError("bad_lessons", max=LESSON_MAX)
        lessons = tuple(dict.fromkeys(lessons))
        now = time.time()
        for _ in range(20):
            code = _new_code(CLASS_CODE_LEN)
            try:
                with self._write() as conn:
                    conn.execute(
                        sa.insert(Class).values(
                            code=code, name=name, lang=lang, lessons=list(lessons), created_at=now
                        )
                    )
            except exc.IntegrityError:
                continue  # that code is taken: draw another
            return ClassInfo(code, name, lang, lessons, now)
        raise StoreError("class_codes_exhausted")

    _CLASS_COLS = (Class.code, Class.name, Class.lang, Class.lessons, Class.created_at)

    @staticmethod
    def _class_info(row) -> ClassInfo:
        return ClassInfo(
            row.code, row.name, row.lang, tuple(int(n) for n in row.lessons), row.created_at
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
            json.loads(state_json)
        except ValueError:
            raise StoreError("bad_state", max=STATE_MAX) from None
        values = dict(student_id=student_id, state=state_json, updated_at=time.time())
        insert = (postgresql if self.dialect == "postgresql" else sqlite).insert(TabStateRow)
        upsert = insert.values(**values).on_conflict_do_update(
            index_elements=[TabStateRow.student_id],
            set_={"state": values["state"], "updated_at": values["updated_at"]},
        )
        try:
            with self._write() as conn:
                conn.execute(upsert)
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

    def attempts(self, student_id: int) -> list[AttemptRow]:
        """The student's attempts, oldest first."""
        student_id = _check_id(student_id)
        with self._read() as conn:
            rows = conn.execute(
                sa.select(
                    Attempt.id,
                    Attempt.student_id,
                    Attempt.lesson,
                    Attempt.exercise,
                    Attempt.params,
                    Attempt.answer,
                    Attempt.verdict,
                    Attempt.at,
                )
                .where(Attempt.student_id == student_id)
                .order_by(Attempt.id)
            ).all()
        return [AttemptRow(*row) for row in rows]
