"""Read every lesson of ``lessons/``; a broken one is reported and the others are kept."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import yaml

from .model import Lesson, LessonError, parse_lesson

# libyaml's parser when PyYAML was built with it (~10× faster), the same safe subset.
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

LESSONS_DIR = Path(__file__).resolve().parents[2] / "lessons"
MAX_BYTES = 1_000_000


@dataclasses.dataclass(frozen=True)
class Catalogue:
    """The lessons that loaded, by id, and one message per lesson file that did not."""

    lessons: dict[int, Lesson]
    errors: tuple[str, ...]

    def __iter__(self):
        return iter(sorted(self.lessons.values(), key=lambda lesson: lesson.id))

    def __len__(self) -> int:
        return len(self.lessons)


def _robot_names() -> set[str]:
    from app.dynamics.library import robot_names

    return set(robot_names(extras=True))


def load_lesson(folder: Path, robot_names: set[str] | None = None) -> Lesson:
    """One lesson folder (raises :class:`LessonError` naming the file and field)."""
    folder = Path(folder)
    file = folder / "lesson.yaml"
    if not file.is_file():
        raise LessonError(f"{file}: missing")
    if file.stat().st_size > MAX_BYTES:
        raise LessonError(f"{file}: larger than {MAX_BYTES} bytes")
    try:
        data = yaml.load(file.read_text(encoding="utf-8"), Loader=_YAML_LOADER)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "the file"
        problem = getattr(e, "problem", None) or str(e)
        raise LessonError(f"{file}: {where}: not valid YAML ({problem})") from None
    except UnicodeDecodeError:
        raise LessonError(f"{file}: not UTF-8 text") from None
    return parse_lesson(folder, data, robot_names if robot_names is not None else _robot_names())


def load_lessons(directory: Path | str | None = None) -> Catalogue:
    """Every ``NN-*/lesson.yaml`` under ``directory`` (default: the project's ``lessons/``)."""
    directory = Path(directory) if directory is not None else LESSONS_DIR
    names = _robot_names()
    lessons: dict[int, Lesson] = {}
    errors: list[str] = []
    for folder in sorted(p for p in directory.iterdir() if p.is_dir()):
        if not (folder / "lesson.yaml").exists():
            continue
        try:
            lesson = load_lesson(folder, names)
        except LessonError as e:
            errors.append(str(e))
            continue
        if lesson.id in lessons:
            errors.append(
                f"{lesson.file}: id: lesson {lesson.id} is also {lessons[lesson.id].file}"
            )
            continue
        lessons[lesson.id] = lesson
    return Catalogue(lessons, tuple(errors))
