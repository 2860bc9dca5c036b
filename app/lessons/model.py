"""A lesson as data: what ``lessons/NN-slug/lesson.yaml`` holds, checked field by field.

Format: ``lessons/README.md``. Loading never runs code from the file: YAML is read with
``yaml.safe_load`` and every field is checked for its type; quantities are names from a fixed
table (:mod:`app.lessons.routes`), never expressions.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

LANGS = ("pt", "en")
CONTROLLERS = ("none", "damping", "pd_gravity", "computed_torque", "manual")
PANELS = (
    "matrices",
    "split",
    "plots",
    "editor",
    "rnea_steps",
    "cost",
    "aba",
    "spatial",
    "operational",
    "closed_chain",
)
PLOTS = ("theta", "energy", "power", "passivity", "tracking", "constraint")
SYMBOLIC = ("M", "C_slides", "C_christoffel", "G", "K", "P")
LAB_KEYS = {
    "q",
    "qd",
    "c_form",
    "controller",
    "gains",
    "gravity",
    "friction",
    "rotor",
    "panels",
    "plots",
    "integrator",
    "dt",
    "fd_method",
    "model_error",
    "force",
    "show_ee",
    "drift_correction",
    "load",
}
DRIFT_CORRECTIONS = ("none", "baumgarte", "projection", "both")
LOADS = ("separate", "arm")


class LessonError(ValueError):
    """A lesson file that cannot be used; the message names the file and the field."""


@dataclasses.dataclass(frozen=True)
class Step:
    id: str
    text: dict[str, str]
    setup: dict[str, Any]


@dataclasses.dataclass(frozen=True)
class Exercise:
    id: str
    text: dict[str, str]
    params: dict[str, dict[str, float]]
    answer: dict[str, Any]
    unit: str
    tolerance: dict[str, float]
    hint: dict[str, str]
    solution: dict[str, str]


@dataclasses.dataclass(frozen=True)
class Check:
    id: str
    text: dict[str, str]
    a: dict[str, Any]
    b: dict[str, Any]
    tolerance: dict[str, float]


@dataclasses.dataclass(frozen=True)
class Lesson:
    """One lesson: ``folder`` holds ``lesson.yaml``, ``pt.md`` and ``en.md``."""

    id: int
    slug: str
    folder: Path
    title: dict[str, str]
    syllabus: int
    slides: tuple[int, int]
    robot: str
    lab: dict[str, Any]
    steps: tuple[Step, ...]
    exercises: tuple[Exercise, ...]
    checks: tuple[Check, ...]
    text: dict[str, str]
    symbolic: dict[str, Any] | None = None  # {robot, show}: formulas derived with sympy

    @property
    def file(self) -> Path:
        return self.folder / "lesson.yaml"


class _Reader:
    """Field access on a YAML mapping with errors that say file and field."""

    def __init__(self, file: Path):
        self.file = file

    def fail(self, where: str, problem: str) -> LessonError:
        return LessonError(f"{self.file}: {where}: {problem}")

    def mapping(self, value, where: str) -> dict:
        if not isinstance(value, dict):
            raise self.fail(where, f"must be a mapping, got {type(value).__name__}")
        return value

    def required(self, data: dict, key: str, where: str):
        if key not in data:
            raise self.fail(f"{where}.{key}" if where else key, "missing")
        return data[key]

    def text(self, value, where: str) -> dict[str, str]:
        value = self.mapping(value, where)
        for lang in LANGS:
            if not isinstance(value.get(lang), str) or not value[lang].strip():
                raise self.fail(f"{where}.{lang}", "missing (a text in pt and en is required)")
        extra = set(value) - set(LANGS)
        if extra:
            raise self.fail(where, f"unknown language(s) {sorted(extra)}; use pt and en")
        return {lang: value[lang] for lang in LANGS}

    def ident(self, value, where: str) -> str:
        if not isinstance(value, str) or not value or not value.replace("-", "").isalnum():
            raise self.fail(where, f"must be a short name (letters, digits, -), got {value!r}")
        return value

    def number(self, value, where: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(where, f"must be a number, got {value!r}")
        return float(value)

    def tolerance(self, value, where: str) -> dict[str, float]:
        if isinstance(value, int | float) and not isinstance(value, bool):
            return {"rel": 0.0, "abs": self.number(value, where)}
        value = self.mapping(value, where)
        extra = set(value) - {"rel", "abs"}
        if extra:
            raise self.fail(where, f"unknown key(s) {sorted(extra)}; use rel and abs")
        out = {k: self.number(value.get(k, 0.0), f"{where}.{k}") for k in ("rel", "abs")}
        if out["rel"] < 0 or out["abs"] < 0 or out["rel"] == out["abs"] == 0:
            raise self.fail(where, "needs rel and/or abs ≥ 0, not both 0")
        return out


def parse_lesson(folder: Path, data: Any, robot_names: set[str]) -> Lesson:
    """The lesson of ``folder`` from its parsed ``lesson.yaml`` (``data``).

    Raises:
        LessonError: naming the file and the field.
    """
    from .routes import check_value_spec

    r = _Reader(folder / "lesson.yaml")
    data = r.mapping(data, "the file")
    known = {"id", "title", "syllabus", "slides", "robot", "lab", "steps", "exercises", "checks"}
    known |= {"symbolic"}
    extra = set(data) - known
    if extra:
        raise r.fail(", ".join(sorted(extra)), "unknown field")
    lesson_id = r.required(data, "id", "")
    if isinstance(lesson_id, bool) or not isinstance(lesson_id, int) or lesson_id < 1:
        raise r.fail("id", f"must be a lesson number ≥ 1, got {lesson_id!r}")
    title = r.text(r.required(data, "title", ""), "title")
    syllabus = r.required(data, "syllabus", "")
    if isinstance(syllabus, bool) or not isinstance(syllabus, int):
        raise r.fail("syllabus", f"must be a SYLLABUS section number, got {syllabus!r}")
    slides = r.required(data, "slides", "")
    if (
        not isinstance(slides, list)
        or len(slides) != 2
        or not all(isinstance(s, int) and not isinstance(s, bool) for s in slides)
    ):
        raise r.fail("slides", f"must be [first, last] slide numbers, got {slides!r}")
    robot = r.required(data, "robot", "")
    if robot not in robot_names:
        raise r.fail("robot", f"unknown robot {robot!r} (the library has {sorted(robot_names)})")
    lab = _lab(r, data.get("lab", {}) or {}, "lab", robot_names)
    steps = []
    for k, step in enumerate(r.required(data, "steps", "") or []):
        where = f"steps[{k}]"
        step = r.mapping(step, where)
        setup = _lab(r, step.get("setup", {}) or {}, f"{where}.setup", robot_names, play=True)
        steps.append(
            Step(
                r.ident(r.required(step, "id", where), f"{where}.id"),
                r.text(r.required(step, "text", where), f"{where}.text"),
                setup,
            )
        )
    exercises = []
    for k, ex in enumerate(r.required(data, "exercises", "") or []):
        where = f"exercises[{k}]"
        ex = r.mapping(ex, where)
        params = {}
        for name, spec in r.mapping(ex.get("params", {}) or {}, f"{where}.params").items():
            pw = f"{where}.params.{name}"
            spec = r.mapping(spec, pw)
            lo, hi = (r.number(r.required(spec, key, pw), f"{pw}.{key}") for key in ("min", "max"))
            digits = spec.get("digits", 3)
            if isinstance(digits, bool) or not isinstance(digits, int) or not 0 <= digits <= 12:
                raise r.fail(f"{pw}.digits", f"must be an integer 0…12, got {digits!r}")
            if not lo < hi:
                raise r.fail(pw, f"needs min < max, got {lo} and {hi}")
            params[str(name)] = {"min": lo, "max": hi, "digits": digits}
        answer = r.mapping(r.required(ex, "answer", where), f"{where}.answer")
        check_value_spec(answer, r, f"{where}.answer", set(params), robot_names)
        exercises.append(
            Exercise(
                id=r.ident(r.required(ex, "id", where), f"{where}.id"),
                text=r.text(r.required(ex, "text", where), f"{where}.text"),
                params=params,
                answer=answer,
                unit=str(ex.get("unit", "")),
                tolerance=r.tolerance(r.required(ex, "tolerance", where), f"{where}.tolerance"),
                hint=r.text(r.required(ex, "hint", where), f"{where}.hint"),
                solution=r.text(r.required(ex, "solution", where), f"{where}.solution"),
            )
        )
    checks = []
    for k, ch in enumerate(r.required(data, "checks", "") or []):
        where = f"checks[{k}]"
        ch = r.mapping(ch, where)
        a = r.mapping(r.required(ch, "a", where), f"{where}.a")
        b = r.mapping(r.required(ch, "b", where), f"{where}.b")
        check_value_spec(a, r, f"{where}.a", set(), robot_names)
        check_value_spec(b, r, f"{where}.b", set(), robot_names)
        checks.append(
            Check(
                id=r.ident(r.required(ch, "id", where), f"{where}.id"),
                text=r.text(r.required(ch, "text", where), f"{where}.text"),
                a=a,
                b=b,
                tolerance=r.tolerance(r.required(ch, "tolerance", where), f"{where}.tolerance"),
            )
        )
    for name, items in (("steps", steps), ("exercises", exercises), ("checks", checks)):
        ids = [item.id for item in items]
        if len(set(ids)) != len(ids):
            raise r.fail(name, f"ids must be unique, got {ids}")
    symbolic = None
    if "symbolic" in data:
        symbolic = r.mapping(data["symbolic"], "symbolic")
        extra = set(symbolic) - {"robot", "show"}
        if extra:
            raise r.fail(f"symbolic.{sorted(extra)[0]}", "unknown key (robot, show)")
        sym_robot = symbolic.get("robot", robot)
        if sym_robot not in robot_names:
            raise r.fail("symbolic.robot", f"unknown robot {sym_robot!r}")
        show = symbolic.get("show", ["M", "C_slides", "G"])
        if not isinstance(show, list) or any(x not in SYMBOLIC for x in show) or not show:
            raise r.fail("symbolic.show", f"must be a list from {SYMBOLIC}, got {show!r}")
        symbolic = {"robot": sym_robot, "show": list(show)}
    text = {}
    for lang in LANGS:
        path = folder / f"{lang}.md"
        if not path.is_file():
            raise LessonError(f"{path}: missing (the lesson's text in {lang})")
        text[lang] = path.read_text(encoding="utf-8")
    return Lesson(
        id=lesson_id,
        slug=folder.name,
        folder=folder,
        title=title,
        syllabus=syllabus,
        slides=(slides[0], slides[1]),
        robot=robot,
        lab=lab,
        steps=tuple(steps),
        exercises=tuple(exercises),
        checks=tuple(checks),
        text=text,
        symbolic=symbolic,
    )


def _lab(r: _Reader, lab, where: str, robot_names, play: bool = False) -> dict:
    lab = r.mapping(lab, where)
    if "robot" in lab and lab["robot"] not in robot_names:
        raise r.fail(f"{where}.robot", f"unknown robot {lab['robot']!r}")
    allowed = LAB_KEYS | ({"play", "robot"} if play else set())
    extra = set(lab) - allowed
    if extra:
        raise r.fail(f"{where}.{sorted(extra)[0]}", f"unknown key (known: {sorted(allowed)})")
    for key in ("q", "qd"):
        if key in lab:
            v = lab[key]
            if not isinstance(v, list) or not all(
                isinstance(x, int | float) and not isinstance(x, bool) for x in v
            ):
                raise r.fail(f"{where}.{key}", f"must be a list of numbers, got {v!r}")
    if "c_form" in lab and lab["c_form"] not in ("slides", "christoffel"):
        raise r.fail(f"{where}.c_form", f"must be slides or christoffel, got {lab['c_form']!r}")
    if "controller" in lab and lab["controller"] not in CONTROLLERS:
        raise r.fail(
            f"{where}.controller", f"must be one of {CONTROLLERS}, got {lab['controller']!r}"
        )
    if "gains" in lab:
        for k, v in r.mapping(lab["gains"], f"{where}.gains").items():
            if k not in ("K_p", "K_d"):
                raise r.fail(f"{where}.gains.{k}", "unknown gain (K_p, K_d)")
            r.number(v, f"{where}.gains.{k}")
    if "integrator" in lab and lab["integrator"] not in ("rk4", "semi_implicit_euler"):
        raise r.fail(
            f"{where}.integrator", f"must be rk4 or semi_implicit_euler, got {lab['integrator']!r}"
        )
    if "fd_method" in lab and lab["fd_method"] not in ("aba", "mass_matrix"):
        raise r.fail(f"{where}.fd_method", f"must be aba or mass_matrix, got {lab['fd_method']!r}")
    for key, lo, hi in (("dt", 1e-4, 0.05), ("model_error", -50.0, 50.0)):
        if key in lab:
            v = r.number(lab[key], f"{where}.{key}")
            if not lo <= v <= hi:
                raise r.fail(f"{where}.{key}", f"must be in [{lo:g}, {hi:g}], got {v:g}")
    if "force" in lab and lab["force"] is not None:
        f = lab["force"]
        if (
            not isinstance(f, list)
            or len(f) != 3
            or not all(isinstance(x, int | float) and not isinstance(x, bool) for x in f)
        ):
            raise r.fail(f"{where}.force", f"must be [Fx, Fy, Fz] in N (or null: off), got {f!r}")
    for key, choices in (("drift_correction", DRIFT_CORRECTIONS), ("load", LOADS)):
        if key in lab and lab[key] not in choices:
            raise r.fail(f"{where}.{key}", f"must be one of {choices}, got {lab[key]!r}")
    for key in ("gravity", "friction", "rotor", "play", "show_ee"):
        if key in lab and not isinstance(lab[key], bool):
            raise r.fail(f"{where}.{key}", f"must be true or false, got {lab[key]!r}")
    for key, allowed_items in (("panels", PANELS), ("plots", PLOTS)):
        if key in lab:
            items = lab[key]
            if not isinstance(items, list) or any(i not in allowed_items for i in items):
                raise r.fail(
                    f"{where}.{key}", f"must be a list from {allowed_items}, got {items!r}"
                )
    return dict(lab)
