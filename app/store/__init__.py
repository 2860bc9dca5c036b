"""A class's saved work (issue 13): classes, students, lab states and exercise attempts in a
real database — one SQLite file in a data folder by default, PostgreSQL for a department —
with the schema versioned by Alembic (``migrations/``) and migrated at open.

``store.py`` holds :func:`open_store` and :class:`Store`; ``models.py`` the tables. The
background writer is :class:`app.store.saver.Saver`. Pure Python: neither viser nor the web.
"""

from app.store.store import (
    POLICIES,
    AttemptRow,
    ClassInfo,
    LessonSettings,
    Policy,
    SeenStudent,
    Store,
    StoreError,
    StudentInfo,
    TeacherInfo,
    TokenInfo,
    default_data_dir,
    head_revision,
    open_store,
)

__all__ = [
    "POLICIES",
    "AttemptRow",
    "ClassInfo",
    "LessonSettings",
    "Policy",
    "SeenStudent",
    "Store",
    "StoreError",
    "StudentInfo",
    "TeacherInfo",
    "TokenInfo",
    "default_data_dir",
    "head_revision",
    "open_store",
]
