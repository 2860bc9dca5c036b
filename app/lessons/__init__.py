"""The course's lessons as data (``lessons/``): loading, the quantities they name, exercises
drawn per student, and the headless checks (``python -m app check``).

Format: ``lessons/README.md``. No viser and no web framework here: the lab and the web app
show what this package loads.
"""

from .loader import LESSONS_DIR, Catalogue, load_lessons
from .model import Check, Exercise, Lesson, LessonError, Step

__all__ = [
    "LESSONS_DIR",
    "Catalogue",
    "Check",
    "Exercise",
    "Lesson",
    "LessonError",
    "Step",
    "load_lessons",
]
