"""The lesson tab: the text with rendered equations, guided steps that set the lab up with one
click (progress shown), and exercises drawn for the student.

What the tab remembers (the lesson, the identifier, the steps done, the answers, every attempt,
what is shown under each exercise) is the state's :class:`~app.lab.state.LessonProgress`, so a
rebuilt panel (language or robot switch) shows the same. Equations are MathML made on the server
(:mod:`app.lessons.mathml`). What a student typed (an answer, the identifier) and what a file
said (a broken lesson's error) is shown through :func:`app.lab.guard.escape_markdown`: literally,
never as markup.

For a student of a class (:class:`~app.lab.views.context.Account`) the chooser offers the class's
lessons in its order, a closed one marked; opening a lesson and showing a solution go through
the tab (``commands["open_lesson"]``, ``commands["solution"]``), which asks the store whether
they are allowed: a refused solution is never rendered (only the reason is shown, in the
exercise's feedback, until the lesson's state next changes). A lesson closed while it is open
stays open and says it was closed.
"""

from __future__ import annotations

import functools

import numpy as np

from app.i18n import t
from app.lab import actions
from app.lab.guard import escape_markdown
from app.lessons.exercises import AnswerError, answer, draw
from app.lessons.exercises import attempt as check
from app.lessons.mathml import render, symbolic_formulas
from app.lessons.routes import describe

from .context import LANG, LESSON, Context


def _format(text: str, params: dict) -> str:
    out = text
    for name, value in params.items():
        out = out.replace("{" + name + "}", f"{value:g}")
    return out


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


class LessonView:
    """The lesson tab (built inside the left panel's tab)."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.catalogue = ctx.lessons
        self.gui = self.tab = None
        self.body: list = []  # the open lesson's handles
        self.choose = self.student = self.progress = self.text = None
        self.steps: list = []
        self.step_texts: list = []
        self.answers: dict = {}
        self.feedback: dict = {}
        self.prompts: dict = {}
        self.shown_lesson: int | None = None
        self.closed_shown = False  # the open lesson's "closed" note is shown
        self._quiet = False  # the chooser is being set by the lab (not a choice: ignored)

    @property
    def lesson(self):
        lesson_id = self.ctx.state().lesson.lesson
        return None if lesson_id is None else self.catalogue.lessons.get(lesson_id)

    def _titles(self, lang: str) -> dict[str, int | None]:
        """Dropdown label → lesson id: the class's lessons in its order (a closed one marked),
        or every lesson of the catalogue; the open lesson is always among them."""
        account = self.ctx.account()
        lessons = self.catalogue.lessons
        if account.lessons is None:
            ids = [lesson.id for lesson in self.catalogue]
        else:
            ids = [n for n in account.lessons if n in lessons]
        current = self.ctx.state().lesson.lesson
        if current is not None and current in lessons and current not in ids:
            ids.append(current)
        out: dict[str, int | None] = {t("lesson_none", lang): None}
        for n in ids:
            label = f"{n}. {lessons[n].title[lang]}"
            if n in account.closed:
                label += f" {t('lesson_closed_mark', lang)}"
            out[label] = n
        return out

    def _current_title(self, titles: dict[str, int | None]) -> str:
        lesson_id = self.ctx.state().lesson.lesson
        return next((k for k, v in titles.items() if v == lesson_id), next(iter(titles)))

    # ---------------------------------------------------------------- building
    def build(self, gui, tab) -> None:
        state, ctx = self.ctx.state(), self.ctx
        lang = state.lang
        self.gui, self.tab, self.body = gui, tab, []
        with tab:
            titles = self._titles(lang)
            current = self._current_title(titles)
            gui.add_markdown(f"<small>{t('lesson_intro', lang)}</small>")
            self.choose = gui.add_dropdown(
                t("lesson_choose", lang), list(titles), initial_value=current
            )
            self.choose.on_update(ctx.guard(self._on_choose))
            if self.catalogue.errors:
                broken = "\n".join(
                    f"- <code>{escape_markdown(e)}</code>" for e in self.catalogue.errors
                )
                gui.add_markdown(f"{t('lesson_broken', lang)}\n\n{broken}")
            self._build_body()

    def _rebuild_body(self) -> None:
        for handle in self.body:
            handle.remove()
        self.body = []
        with self.tab:
            self._build_body()

    def _build_body(self) -> None:
        ctx, gui, body = self.ctx, self.gui, self.body
        state = ctx.state()
        lang, progress = state.lang, state.lesson
        self.steps, self.step_texts, self.answers, self.feedback, self.prompts = [], [], {}, {}, {}
        self.progress = self.text = self.student = None
        lesson = self.lesson
        self.shown_lesson = progress.lesson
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
        self.closed_shown = lesson.id in ctx.account().closed
        if self.closed_shown:
            body.append(gui.add_markdown(t("lesson_closed_now", lang)))
        button = gui.add_button(t("lesson_open_lab", lang))
        button.on_click(ctx.guard(functools.partial(self._on_step, None)))
        body.append(button)
        self.text = gui.add_markdown(render(lesson.text[lang]))
        body.append(self.text)
        if lesson.symbolic is not None:
            body.append(gui.add_markdown(self._symbolic_text(lesson, lang)))
        body.append(gui.add_markdown(f"#### {t('lesson_steps', lang)}"))
        self.progress = gui.add_markdown(self._progress_text(state))
        body.append(self.progress)
        for k, step in enumerate(lesson.steps, start=1):
            text = gui.add_markdown(self._step_text(state, k, step))
            button = gui.add_button(t("lesson_step", lang, k=k))
            button.on_click(ctx.guard(functools.partial(self._on_step, step.id)))
            self.steps.append(button)
            self.step_texts.append(text)
            body += [text, button]
        body.append(gui.add_markdown(f"#### {t('lesson_exercises', lang)}"))
        account = ctx.account()
        joined = account.student if account.watching is None else account.watching
        if joined is None:  # a guest types an identifier (nothing is kept)
            self.student = gui.add_text(
                t("lesson_student", lang), progress.student, hint=t("lesson_student_hint", lang)
            )
            self.student.on_update(ctx.guard(self._on_student))
            body.append(self.student)
        else:  # a student of a class: the numbers come from their place in it
            who = t(
                "lesson_identity",
                lang,
                name=escape_markdown(joined.name),
                number=escape_markdown(joined.number),
            )
            body.append(gui.add_markdown(who))
        for k, ex in enumerate(lesson.exercises, start=1):
            self.prompts[ex.id] = gui.add_markdown(self._prompt(state, k, ex))
            box = gui.add_text(
                t("lesson_answer", lang, k=k, unit=ex.unit or "—"),
                progress.answer(ex.id),
                hint=t("lesson_answer_hint", lang),
            )
            self.answers[ex.id] = box
            check = gui.add_button(t("lesson_check", lang, k=k))
            check.on_click(ctx.guard(functools.partial(self._on_check, ex.id)))
            reveal = gui.add_button(t("lesson_show_solution", lang, k=k))
            reveal.on_click(ctx.guard(functools.partial(self._on_solution, ex.id)))
            self.feedback[ex.id] = gui.add_markdown(self.feedback_text(state, ex.id))
            body += [self.prompts[ex.id], box, check, reveal, self.feedback[ex.id]]

    # ---------------------------------------------------------------- texts
    def _symbolic_text(self, lesson, lang: str) -> str:
        sym = lesson.symbolic
        title = t("lesson_symbolic", lang, robot=sym["robot"])
        try:
            formulas = symbolic_formulas(sym["robot"], tuple(sym["show"]))
        except Exception as e:  # shown, not raised: the rest of the lesson still works
            return f"#### {title}\n\n<code>{escape_markdown(f'{type(e).__name__}: {e}')}</code>"
        shown = "\n\n".join(f"$${f}$$" for f in formulas)
        return f"#### {title}\n\n{render(shown)}"

    def _step_text(self, state, k: int, step) -> str:
        mark = "✓ " if step.id in state.lesson.done else ""
        return f"{mark}**{k}.** {render(step.text[state.lang])}"

    def _progress_text(self, state) -> str:
        lesson = self.lesson
        total = len(lesson.steps) if lesson else 0
        ids = {st.id for st in lesson.steps} if lesson else set()
        done = len(set(state.lesson.done) & ids)
        return t("lesson_progress", state.lang, done=done, total=total)

    def _prompt(self, state, k: int, ex) -> str:
        lang, student = state.lang, state.lesson.student
        if not student:
            return f"**{k}.** {render(ex.text[lang])}\n\n<small>{t('lesson_need_student', lang)}</small>"
        params = draw(self.lesson, ex, student)
        return f"**{k}.** {render(_format(ex.text[lang], params))}"

    def feedback_text(self, state, exercise_id: str) -> str:
        """The markdown under an exercise: its last attempt's verdict, its solution, or that
        the identifier is needed (from the state's codes, in the state's language)."""
        progress, lang = state.lesson, state.lang
        kind = progress.shown(exercise_id)
        if kind is None:
            return ""
        if kind == "need_student":
            return t("lesson_need_student", lang)
        lesson = self.lesson
        ex = actions.exercise(lesson, exercise_id)
        if kind == "solution":
            params = draw(lesson, ex, progress.student)
            value = describe(answer(lesson, ex, params))
            solution = render(_format(ex.solution[lang], params).replace("{answer}", value))
            return t("lesson_solution", lang, solution=solution, answer=value, unit=ex.unit)
        attempt = progress.last_attempt(exercise_id)
        if attempt is None:
            return ""
        if attempt.verdict == "not_finite":
            return t("lesson_not_finite", lang)
        if attempt.verdict == "unreadable":
            try:
                check(lesson, ex, progress.student, attempt.answer)
                reason = ""
            except AnswerError as e:  # its reason may quote what was typed: shown literally
                reason = e.say(lang)
            return t("lesson_unreadable", lang, reason=escape_markdown(reason))
        if attempt.verdict == "wrong":
            return t("lesson_wrong", lang, hint=render(ex.hint[lang]))
        tol = ex.tolerance
        return t("lesson_right", lang, tol=f"rel {tol['rel']:g}, abs {tol['abs']:g}")

    # ---------------------------------------------------------------- callbacks
    def _on_choose(self) -> None:
        if self._quiet:
            return
        titles = self._titles(self.ctx.lang)
        if self.choose.value not in titles:  # a label of before the class's lessons changed
            self.show_choice()
            return
        chosen = titles[self.choose.value]
        lesson = None if chosen is None else self.catalogue.lessons.get(chosen)
        self.ctx.commands["open_lesson"](lesson)  # the tab asks whether it may be opened

    def _on_step(self, step_id: str | None) -> None:
        lesson = self.lesson
        self.ctx.dispatch(actions.pause)  # a setup starts from a paused lab
        self.ctx.dispatch(actions.step_done, lesson, step_id)
        self.ctx.commands["setup_done"](actions.lesson_setup(lesson, step_id))

    def _on_student(self) -> None:
        self.ctx.dispatch(actions.set_student, str(self.student.value))

    def _on_check(self, exercise_id: str) -> None:
        text = str(self.answers[exercise_id].value)
        self.ctx.dispatch(actions.check_answer, self.lesson, exercise_id, text)

    def _on_solution(self, exercise_id: str) -> None:
        self.ctx.commands["solution"](exercise_id)  # the tab asks whether it may be shown

    # ---------------------------------------------------------------- the class's word
    def say(self, exercise_id: str, text: str) -> None:
        """Show ``text`` (the lab's own words: why a solution is not shown yet, "one
        moment…") under an exercise, in place of its feedback, until the lesson's state next
        changes."""
        box = self.feedback.get(exercise_id)
        if box is not None:
            box.content = text

    def show_choice(self) -> None:
        """The chooser back on the open lesson (a refused choice)."""
        if self.choose is None:
            return
        self._set_choices(self._titles(self.ctx.lang))

    def _set_choices(self, titles: dict[str, int | None]) -> None:
        """The chooser's list and its value on the open lesson, set without it counting as a
        choice (viser calls the chooser's callback when its value is set)."""
        current = self._current_title(titles)
        self._quiet = True
        try:
            if list(self.choose.options) != list(titles):
                self.choose.options = list(titles)
            if self.choose.value != current:
                self.choose.value = current
        finally:
            self._quiet = False

    def show_class(self) -> None:
        """The class's lessons or their open / closed changed: the chooser's list again, and
        the open lesson's "closed" note."""
        if self.choose is None:
            return
        self._set_choices(self._titles(self.ctx.lang))
        lesson = self.lesson
        if lesson is not None and (lesson.id in self.ctx.account().closed) != self.closed_shown:
            self._rebuild_body()

    # ---------------------------------------------------------------- showing
    def show(self, state, changed) -> None:
        if self.tab is None or not changed & {LESSON, LANG}:
            return
        if state.lesson.lesson != self.shown_lesson:
            if self.choose is not None:
                self._set_choices(self._titles(state.lang))
            self._rebuild_body()
            return
        lesson = self.lesson
        if lesson is None or self.progress is None:
            return
        self.progress.content = self._progress_text(state)
        for k, (step, text) in enumerate(zip(lesson.steps, self.step_texts, strict=True), 1):
            text.content = self._step_text(state, k, step)
        for k, ex in enumerate(lesson.exercises, start=1):
            self.prompts[ex.id].content = self._prompt(state, k, ex)
            self.feedback[ex.id].content = self.feedback_text(state, ex.id)
