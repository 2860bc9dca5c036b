"""The teacher's room: teachers, who teaches which class, lessons open / closed with deadlines,
solution policies, the steps students did, API tokens; a class's own solution policy and banner,
a student's last visit.

Revision ID: 0002_teachers
Revises: 0001_first
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0002_teachers"
down_revision = "0001_first"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("classes") as batch:
        batch.add_column(
            sa.Column("solution_policy", sa.String(16), nullable=False, server_default="always")
        )
        batch.add_column(
            sa.Column("solution_wrong", sa.Integer(), nullable=False, server_default="0")
        )
        batch.add_column(sa.Column("banner", sa.Text(), nullable=False, server_default=""))
        batch.add_column(sa.Column("banner_at", sa.Double(), nullable=True))
    with op.batch_alter_table("students") as batch:
        batch.add_column(sa.Column("last_seen", sa.Double(), nullable=True))
    op.create_table(
        "teachers",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column("email", sa.String(254), nullable=False),
        sa.Column("name", sa.String(80), nullable=False),
        sa.Column("password_hash", sa.Text(), nullable=False),
        sa.Column("created_at", sa.Double(), nullable=False),
        sa.UniqueConstraint("email", name="uq_teachers_email"),
    )
    op.create_table(
        "class_teachers",
        sa.Column(
            "class_id",
            sa.Integer(),
            sa.ForeignKey("classes.id", ondelete="CASCADE", name="fk_class_teachers_class_id"),
            primary_key=True,
        ),
        sa.Column(
            "teacher_id",
            sa.Integer(),
            sa.ForeignKey("teachers.id", ondelete="CASCADE", name="fk_class_teachers_teacher_id"),
            primary_key=True,
        ),
        sa.Column("role", sa.String(8), nullable=False),
    )
    op.create_index("ix_class_teachers_teacher_id", "class_teachers", ["teacher_id"])
    op.create_table(
        "lesson_settings",
        sa.Column(
            "class_id",
            sa.Integer(),
            sa.ForeignKey("classes.id", ondelete="CASCADE", name="fk_lesson_settings_class_id"),
            primary_key=True,
        ),
        sa.Column("lesson", sa.Integer(), primary_key=True),
        sa.Column("is_open", sa.Boolean(), nullable=False),
        sa.Column("deadline", sa.Double(), nullable=True),
    )
    op.create_table(
        "solution_policies",
        sa.Column(
            "class_id",
            sa.Integer(),
            sa.ForeignKey("classes.id", ondelete="CASCADE", name="fk_solution_policies_class_id"),
            primary_key=True,
        ),
        sa.Column("lesson", sa.Integer(), primary_key=True),
        sa.Column("exercise", sa.String(80), primary_key=True),
        sa.Column("policy", sa.String(16), nullable=False),
        sa.Column("wrong", sa.Integer(), nullable=False),
    )
    op.create_table(
        "steps_done",
        sa.Column(
            "student_id",
            sa.Integer(),
            sa.ForeignKey("students.id", ondelete="CASCADE", name="fk_steps_done_student_id"),
            primary_key=True,
        ),
        sa.Column("lesson", sa.Integer(), primary_key=True),
        sa.Column("step", sa.String(80), primary_key=True),
        sa.Column("at", sa.Double(), nullable=False),
    )
    op.create_table(
        "api_tokens",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column(
            "teacher_id",
            sa.Integer(),
            sa.ForeignKey("teachers.id", ondelete="CASCADE", name="fk_api_tokens_teacher_id"),
            nullable=False,
        ),
        sa.Column("name", sa.String(80), nullable=False),
        sa.Column("token_hash", sa.String(64), nullable=False),
        sa.Column("created_at", sa.Double(), nullable=False),
        sa.Column("revoked_at", sa.Double(), nullable=True),
        sa.UniqueConstraint("token_hash", name="uq_api_tokens_token_hash"),
    )
    op.create_index("ix_api_tokens_teacher_id", "api_tokens", ["teacher_id"])


def downgrade() -> None:
    op.drop_index("ix_api_tokens_teacher_id", table_name="api_tokens")
    op.drop_table("api_tokens")
    op.drop_table("steps_done")
    op.drop_table("solution_policies")
    op.drop_table("lesson_settings")
    op.drop_index("ix_class_teachers_teacher_id", table_name="class_teachers")
    op.drop_table("class_teachers")
    op.drop_table("teachers")
    with op.batch_alter_table("students") as batch:
        batch.drop_column("last_seen")
    with op.batch_alter_table("classes") as batch:
        batch.drop_column("banner_at")
        batch.drop_column("banner")
        batch.drop_column("solution_wrong")
        batch.drop_column("solution_policy")
