"""The store's tables (SQLAlchemy 2 declarative), the same on SQLite and PostgreSQL.

- ``classes``: a class a teacher creates; ``code`` is what students type to join.
- ``students``: one per student of a class; ``number`` unique within the class, and only the
  SHA-256 of the personal resume code (``resume_hash``, unique) is kept.
- ``tab_states``: a student's lab state (a ``TabState`` as JSON), one row per student, replaced.
- ``attempts``: every exercise attempt, its own row, appended and never updated.

The schema is versioned by Alembic (``app/store/migrations/``): a change here needs a new
revision there (``tests/test_store.py`` checks the migrated database matches these classes).
Times are POSIX seconds (float).
"""

from __future__ import annotations

from sqlalchemy import (
    JSON,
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


class Student(Base):
    __tablename__ = "students"
    __table_args__ = (UniqueConstraint("class_id", "number", name="uq_students_class_number"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    class_id: Mapped[int] = mapped_column(ForeignKey("classes.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(NAME_MAX))
    number: Mapped[str] = mapped_column(String(NUMBER_MAX))
    resume_hash: Mapped[str] = mapped_column(String(64), unique=True)
    created_at: Mapped[float] = mapped_column(Double)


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
