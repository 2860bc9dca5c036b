"""The lesson tab of a student's lab: the text with rendered equations, guided steps that set
the lab up with one click (progress shown), and exercises drawn for that student.

The lessons come from :func:`app.lessons.load_lessons` (loaded once per lab); what this tab
remembers (the chosen lesson, the identifier, the steps done, the last feedback) lives in
:class:`LessonState` on the session, so a rebuilt panel (language or robot switch) shows the
same. Equations are MathML made on the server (:mod:`app.lessons.mathml`).

What a student typed (an answer, the identifier) and what a file said (a broken lesson's
error) is shown through :func:`app.lab.guard.escape_markdown`: literally, never as markup.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import TYPE_CHECKING, Any

import numpy as np

from app.lessons.exercises import AnswerError, answer, attempt, draw, parse_answer
from app.lessons.mathml import render, symbolic_formulas
from app.lessons.routes import describe

from .guard import escape_markdown
from app.i18n import t

if TYPE_CHECKING:
    from app.lessons import Catalogue, Lesson

    from .session import Session


@dataclasses.dataclass
class LessonState:
    lesson: int | None = None
    student: str = ""
    done: set = dataclasses.field(default_factory=set)
    feedback: dict = dataclasses.field(default_factory=dict)  # exercise id → markdown
    answers: dict = dataclasses.field(default_factory=dict)  # exercise id → typed text


@dataclasses.dataclass
class LessonHandles:
    choose: Any = None
    student: Any = None
    progress: Any = None
    text: Any = None
    steps: list = dataclasses.field(default_factory=list)
    step_texts: list = dataclasses.field(default_factory=list)
    answers: dict = dataclasses.field(default_factory=dict)
    feedback: dict = dataclasses.field(default_factory=dict)
    prompts: dict = dataclasses.field(default_factory=dict)


def _format(text: str, params: dict) -> str:
    out = text
    for name, value in params.items():
        out = out.replace("{" + name + "}", f"{value:g}")
    return out


class LessonPanel:
    """Builds the lesson tab for one session (call :meth:`build` inside the tab)."""

    def __init__(self, session: Session, catalogue: Catalogue):
        self.session = session
        self.catalogue = catalogue
        self.state = LessonState()
        self.h = LessonHandles()
        self.gui, self.tab, self._body = None, None, []

    @property
    def lesson(self) -> Lesson | None:
        if self.state.lesson is None:
            return None
        return self.catalogue.lessons.get(self.state.lesson)

    def _titles(self) -> dict[str, int | None]:
        lang = self.session.lang
        out: dict[str, int | None] = {t("lesson_none", lang): None}
        for lesson in self.catalogue:
            out[f"{lesson.id}. {lesson.title[lang]}"] = lesson.id
        return out

    # ---------------------------------------------------------------- building
    def build(self, gui, tab=None) -> None:
        """The tab's content (inside ``tab``, the panel's lesson tab, when given)."""
        s, lang = self.session, self.session.lang
        self.h = h = LessonHandles()
        self.gui, self.tab, self._body = gui, tab, []  # _body: the chosen lesson's handles
        titles = self._titles()
        current = next(k for k, v in titles.items() if v == self.state.lesson)
        gui.add_markdown(f"<small>{t('lesson_intro', lang)}</small>")
        h.choose = gui.add_dropdown(t("lesson_choose", lang), list(titles), initial_value=current)
        h.choose.on_update(s._guarded(self._on_choose))
        if self.catalogue.errors:
            broken = "\n".join(
                f"- <code>{escape_markdown(e)}</code>" for e in self.catalogue.errors
            )
            gui.add_markdown(f"{t('lesson_broken', lang)}\n\n{broken}")
        self._build_body()

    def refresh(self) -> None:
        """Rebuild the chosen lesson's part of the tab (the tab itself stays open)."""
        for handle in self._body:
            handle.remove()
        self._body = []
        if self.tab is None:
            self._build_body()
        else:
            with self.tab:
                self._build_body()

    def _build_body(self) -> None:
        s, lang, gui, h = self.session, self.session.lang, self.gui, self.h
        body = self._body
        h.steps, h.step_texts, h.answers, h.feedback, h.prompts = [], [], {}, {}, {}
        lesson = self.lesson
        if lesson is None:
            return
        slides = t(
            "lesson_slides",
            lang,
            first=lesson.slides[0],
            last=lesson.slides[1],
            section=lesson.syllabus,
            robot=lesson.robot,
        )
        body.append(gui.add_markdown(f"### {lesson.title[lang]}\n\n<small>{slides}</small>"))
        button = gui.add_button(t("lesson_open_lab", lang))
        button.on_click(s._guarded(functools.partial(self._apply, None)))
        body.append(button)
        h.text = gui.add_markdown(render(lesson.text[lang]))
        body.append(h.text)
        if lesson.symbolic is not None:
            body.append(gui.add_markdown(self._symbolic_text(lesson)))
        body.append(gui.add_markdown(f"#### {t('lesson_steps', lang)}"))
        h.progress = gui.add_markdown(self._progress_text())
        body.append(h.progress)
        for k, step in enumerate(lesson.steps, start=1):
            text = gui.add_markdown(self._step_text(k, step))
            button = gui.add_button(t("lesson_step", lang, k=k))
            button.on_click(s._guarded(functools.partial(self._apply, step.id)))
            h.steps.append(button)
            h.step_texts.append(text)
            body += [text, button]
        body.append(gui.add_markdown(f"#### {t('lesson_exercises', lang)}"))
        h.student = gui.add_text(
            t("lesson_student", lang), self.state.student, hint=t("lesson_student_hint", lang)
        )
        h.student.on_update(s._guarded(self._on_student))
        body.append(h.student)
        for k, ex in enumerate(lesson.exercises, start=1):
            h.prompts[ex.id] = gui.add_markdown(self._prompt(k, ex))
            box = gui.add_text(
                t("lesson_answer", lang, k=k, unit=ex.unit or "—"),
                self.state.answers.get(ex.id, ""),
                hint=t("lesson_answer_hint", lang),
            )
            h.answers[ex.id] = box
            check = gui.add_button(t("lesson_check", lang, k=k))
            check.on_click(s._guarded(functools.partial(self._on_check, ex.id)))
            reveal = gui.add_button(t("lesson_show_solution", lang, k=k))
            reveal.on_click(s._guarded(functools.partial(self._on_solution, ex.id)))
            h.feedback[ex.id] = gui.add_markdown(self.state.feedback.get(ex.id, ""))
            body += [h.prompts[ex.id], box, check, reveal, h.feedback[ex.id]]

    def _symbolic_text(self, lesson) -> str:
        lang, sym = self.session.lang, lesson.symbolic
        title = t("lesson_symbolic", lang, robot=sym["robot"])
        try:
            formulas = symbolic_formulas(sym["robot"], tuple(sym["show"]))
        except Exception as e:  # shown, not raised: the rest of the lesson still works
            return f"#### {title}\n\n<code>{escape_markdown(f'{type(e).__name__}: {e}')}</code>"
        shown = "\n\n".join(f"$${f}$$" for f in formulas)
        return f"#### {title}\n\n{render(shown)}"

    def _step_text(self, k: int, step) -> str:
        mark = "✓ " if step.id in self.state.done else ""
        return f"{mark}**{k}.** {render(step.text[self.session.lang])}"

    def show_progress(self) -> None:
        lesson = self.lesson
        if lesson is None or self.h.progress is None:
            return
        self.h.progress.content = self._progress_text()
        for k, (step, text) in enumerate(zip(lesson.steps, self.h.step_texts, strict=True), 1):
            text.content = self._step_text(k, step)

    def _progress_text(self) -> str:
        lesson = self.lesson
        total = len(lesson.steps) if lesson else 0
        done = len(self.state.done & {st.id for st in lesson.steps}) if lesson else 0
        return t("lesson_progress", self.session.lang, done=done, total=total)

    def _prompt(self, k: int, ex) -> str:
        lang, lesson = self.session.lang, self.lesson
        if not self.state.student:
            return f"**{k}.** {render(ex.text[lang])}\n\n<small>{t('lesson_need_student', lang)}</small>"
        params = draw(lesson, ex, self.state.student)
        return f"**{k}.** {render(_format(ex.text[lang], params))}"

    # ---------------------------------------------------------------- callbacks
    def _on_choose(self) -> None:
        chosen = self._titles().get(self.h.choose.value)
        if chosen == self.state.lesson:
            return
        self.state = LessonState(lesson=chosen, student=self.state.student)
        self.refresh()
        if chosen is not None:
            self._apply(None)  # open the lab as the lesson declares

    def _on_student(self) -> None:
        self.state.student = str(self.h.student.value).strip()[:100]
        self.state.feedback.clear()
        lesson = self.lesson
        for k, ex in enumerate(lesson.exercises, start=1):
            self.h.prompts[ex.id].content = self._prompt(k, ex)
            self.h.feedback[ex.id].content = ""

    def _exercise(self, ex_id: str):
        return next(e for e in self.lesson.exercises if e.id == ex_id)

    def _on_check(self, ex_id: str) -> None:
        lang, ex = self.session.lang, self._exercise(ex_id)
        text = str(self.h.answers[ex_id].value)
        self.state.answers[ex_id] = text
        if not self.state.student:
            message = t("lesson_need_student", lang)
        else:
            message = self._verdict(ex, text)
        self.state.feedback[ex_id] = message
        self.h.feedback[ex_id].content = message

    def _verdict(self, ex, text: str) -> str:
        """The feedback (markdown) on answer ``text`` to exercise ``ex``."""
        lang = self.session.lang
        try:
            if not np.isfinite(parse_answer(text)).all():  # "nan", "inf", "1e999" are floats
                return t("lesson_not_finite", lang)
            result = attempt(self.lesson, ex, self.state.student, text)
        except AnswerError as e:  # its reason may quote what was typed: shown literally
            return t("lesson_unreadable", lang, reason=escape_markdown(e.say(lang)))
        if not result.correct:
            return t("lesson_wrong", lang, hint=render(ex.hint[lang]))
        tol = ex.tolerance
        return t("lesson_right", lang, tol=f"rel {tol['rel']:g}, abs {tol['abs']:g}")

    def _on_solution(self, ex_id: str) -> None:
        lang, ex = self.session.lang, self._exercise(ex_id)
        if not self.state.student:
            message = t("lesson_need_student", lang)
        else:
            params = draw(self.lesson, ex, self.state.student)
            value = describe(answer(self.lesson, ex, params))
            solution = render(_format(ex.solution[lang], params).replace("{answer}", value))
            message = t("lesson_solution", lang, solution=solution, answer=value, unit=ex.unit)
        self.state.feedback[ex_id] = message
        self.h.feedback[ex_id].content = message

    def _apply(self, step_id: str | None) -> None:
        """Set the lab up as the lesson (None) or one of its steps declares."""
        lesson = self.lesson
        setup = dict(lesson.lab)
        if step_id is not None:
            step = next(st for st in lesson.steps if st.id == step_id)
            # A step on another robot starts from its own setup (the lesson's is for its robot).
            setup = dict(step.setup) if "robot" in step.setup else {**setup, **step.setup}
            self.state.done.add(step_id)
        self.session.apply_setup(setup.pop("robot", lesson.robot), setup)
        self.show_progress()


def setup_summary(setup: dict, lang: str = "pt") -> str:
    """What a lesson's setup changed, in words of the lab's language."""
    parts = []
    for key in ("q", "qd"):
        if key in setup:
            parts.append(f"{'θ' if key == 'q' else 'θ̇'} = {np.round(setup[key], 4).tolist()}")
    if "controller" in setup:
        parts.append(t(f"controller_{setup['controller']}", lang))
    if "c_form" in setup:
        parts.append(f"C: {t('form_' + setup['c_form'], lang)}")
    if setup.get("play"):
        parts.append("▶")
    return "; ".join(parts)
