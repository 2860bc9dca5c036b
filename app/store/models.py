"""The store's tables (SQLAlchemy 2 declarative), the same on SQLite and PostgreSQL.

- ``classes``: a class a teacher creates; ``code`` is what students type to join.
- ``students``: one per student of a class; ``number`` unique within the class, and only the
  SHA-256 of the personal resume code (``resume_hash``, unique) is kept.
- ``tab_states``: a student's lab state (a ``TabState`` as JSON), one row per student, replaced.
- ``attempts``: every exercise attempt, its own row, appended and never updated.
- ``teachers``, ``class_teachers`` (owner and co-teachers), ``lesson_settings`` (open / closed,
  deadline), ``solution_policies``, ``steps_done``, ``api_tokens``: the teacher's room.

The schema is versioned by Alembic (``app/store/migrations/``): a change here needs a new
revision there (``tests/test_store.py`` checks the migrated database matches these classes).
Times are POSIX seconds (float).
"""

from __future__ import annotations

from sqlalchemy import (
    JSON,
    Boolean,
    Double,
    ForeignKey,
    Integer,
    MetaData,
    String,
    Text,
    UniqueConstraint,
)
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column

NAME_MAX = 80
NUMBER_MAX = 32
EXERCISE_MAX = 80
VERDICT_MAX = 32


class Base(DeclarativeBase):
    # Constraint names fixed here and in the migrations, the same on every database.
    metadata = MetaData(
        naming_convention={
            "ix": "ix_%(table_name)s_%(column_0_name)s",
            "uq": "uq_%(table_name)s_%(column_0_name)s",
            "fk": "fk_%(table_name)s_%(column_0_name)s",
        }
    )


class Class(Base):
    __tablename__ = "classes"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    code: Mapped[str] = mapped_column(String(6), unique=True)
    name: Mapped[str] = mapped_column(String(NAME_MAX))
    lang: Mapped[str] = mapped_column(String(8))
    lessons: Mapped[list] = mapped_column(JSON)
    created_at: Mapped[float] = mapped_column(Double)
    # 0002_teachers: the class's own solution policy (an exercise may have its own), the
    # teacher's banner to the class
    solution_policy: Mapped[str] = mapped_column(String(16), server_default="always")
    solution_wrong: Mapped[int] = mapped_column(Integer, server_default="0")
    banner: Mapped[str] = mapped_column(Text, server_default="")
    banner_at: Mapped[float | None] = mapped_column(Double, nullable=True)


class Student(Base):
    __tablename__ = "students"
    __table_args__ = (UniqueConstraint("class_id", "number", name="uq_students_class_number"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    class_id: Mapped[int] = mapped_column(ForeignKey("classes.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(NAME_MAX))
    number: Mapped[str] = mapped_column(String(NUMBER_MAX))
    resume_hash: Mapped[str] = mapped_column(String(64), unique=True)
    created_at: Mapped[float] = mapped_column(Double)
    last_seen: Mapped[float | None] = mapped_column(Double, nullable=True)  # 0002_teachers


class TabStateRow(Base):
    __tablename__ = "tab_states"

    student_id: Mapped[int] = mapped_column(
        ForeignKey("students.id", ondelete="CASCADE"), primary_key=True
    )
    state: Mapped[str] = mapped_column(Text)
    updated_at: Mapped[float] = mapped_column(Double)


class Attempt(Base):
    __tablename__ = "attempts"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    student_id: Mapped[int] = mapped_column(
        ForeignKey("students.id", ondelete="CASCADE"), index=True
    )
    lesson: Mapped[int] = mapped_column(Integer)
    exercise: Mapped[str] = mapped_column(String(EXERCISE_MAX))
    params: Mapped[dict] = mapped_column(JSON)
    answer: Mapped[str] = mapped_column(Text)
    verdict: Mapped[str] = mapped_column(String(VERDICT_MAX))
    at: Mapped[float] = mapped_column(Double)


# ---------------------------------------------------------------------- the teacher's room
# (revision 0002_teachers)
EMAIL_MAX = 254
POLICY_MAX = 16


class Teacher(Base):
    """A teacher's account: the e-mail signs in, the password is kept only as an Argon2 hash."""

    __tablename__ = "teachers"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    email: Mapped[str] = mapped_column(String(EMAIL_MAX), unique=True)
    name: Mapped[str] = mapped_column(String(NAME_MAX))
    password_hash: Mapped[str] = mapped_column(Text)
    created_at: Mapped[float] = mapped_column(Double)


class ClassTeacher(Base):
    """Who teaches a class: its owner (who created it) and co-teachers."""

    __tablename__ = "class_teachers"

    class_id: Mapped[int] = mapped_column(
        ForeignKey("classes.id", ondelete="CASCADE"), primary_key=True
    )
    teacher_id: Mapped[int] = mapped_column(
        ForeignKey("teachers.id", ondelete="CASCADE"), primary_key=True, index=True
    )
    role: Mapped[str] = mapped_column(String(8))


class LessonSetting(Base):
    """A lesson of a class: open or closed to its students, and its deadline (none: no row)."""

    __tablename__ = "lesson_settings"

    class_id: Mapped[int] = mapped_column(
        ForeignKey("classes.id", ondelete="CASCADE"), primary_key=True
    )
    lesson: Mapped[int] = mapped_column(Integer, primary_key=True)
    is_open: Mapped[bool] = mapped_column(Boolean)
    deadline: Mapped[float | None] = mapped_column(Double, nullable=True)


class SolutionPolicy(Base):
    """When an exercise's solution may reach a student of the class (none: the class's own)."""

    __tablename__ = "solution_policies"

    class_id: Mapped[int] = mapped_column(
        ForeignKey("classes.id", ondelete="CASCADE"), primary_key=True
    )
    lesson: Mapped[int] = mapped_column(Integer, primary_key=True)
    exercise: Mapped[str] = mapped_column(String(EXERCISE_MAX), primary_key=True)
    policy: Mapped[str] = mapped_column(String(POLICY_MAX))
    wrong: Mapped[int] = mapped_column(Integer)


class StepDone(Base):
    """A guided step a student has done (taken from their saved lab state)."""

    __tablename__ = "steps_done"

    student_id: Mapped[int] = mapped_column(
        ForeignKey("students.id", ondelete="CASCADE"), primary_key=True
    )
    lesson: Mapped[int] = mapped_column(Integer, primary_key=True)
    step: Mapped[str] = mapped_column(String(EXERCISE_MAX), primary_key=True)
    at: Mapped[float] = mapped_column(Double)


class ApiToken(Base):
    """A teacher's API token for scripts: only its SHA-256 is kept; revoked, it stays listed."""

    __tablename__ = "api_tokens"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    teacher_id: Mapped[int] = mapped_column(
        ForeignKey("teachers.id", ondelete="CASCADE"), index=True
    )
    name: Mapped[str] = mapped_column(String(NAME_MAX))
    token_hash: Mapped[str] = mapped_column(String(64), unique=True)
    created_at: Mapped[float] = mapped_column(Double)
    revoked_at: Mapped[float | None] = mapped_column(Double, nullable=True)
