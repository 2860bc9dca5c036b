"""The "Class" folder: join a class (class code, name, student number), or come back with a
resume code; once joined, who the student is, their resume code (shown in this tab only) and
whether their work is saved. Without a store the lab has guests only, and says so.

What a student types is handed to the tab (``commands["join"]``, ``commands["resume"]``), which
asks the store off the tab's lock; names are shown through
:func:`app.lab.guard.escape_markdown` (literally, never as markup).
"""

from __future__ import annotations

from app.i18n import t
from app.lab.guard import escape_markdown

from .context import LANG, RUN, Context


class AccountView:
    """The Class folder (built only when the lab has a store; a note otherwise)."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.code = self.name = self.number = self.join = None
        self.resume_code = self.resume = self.status = self.who = None

    def build(self, gui) -> None:
        ctx, lang = self.ctx, self.ctx.lang
        account = ctx.account()
        self.code = self.name = self.number = self.join = None
        self.resume_code = self.resume = self.status = self.who = None
        if account.watching is not None:  # a teacher's read-only watch tab: no Class folder
            return
        if not account.enabled:
            gui.add_markdown(f"<small>{t('class_no_store', lang)}</small>")
            return
        # Open for a guest (to join) and right after joining (the resume code is given once).
        expand = account.student is None or account.joined_now
        with gui.add_folder(t("folder_class", lang), expand_by_default=expand):
            self.who = gui.add_markdown(self._who_text())
            if account.student is None:
                self.code = gui.add_text(t("class_code", lang), "", hint=t("class_code_hint", lang))
                self.name = gui.add_text(t("class_name", lang), "")
                self.number = gui.add_text(
                    t("class_number", lang), "", hint=t("class_number_hint", lang)
                )
                self.join = gui.add_button(t("class_join", lang))
                self.join.on_click(ctx.guard(self._on_join))
                self.resume_code = gui.add_text(
                    t("class_resume_code", lang), "", hint=t("class_resume_hint", lang)
                )
                self.resume = gui.add_button(t("class_resume", lang))
                self.resume.on_click(ctx.guard(self._on_resume))
            self.status = gui.add_markdown(account.message)

    def _who_text(self) -> str:
        account, lang = self.ctx.account(), self.ctx.lang
        student = account.student
        if student is None:
            return t("class_guest", lang)
        text = t(
            "class_joined",
            lang,
            name=escape_markdown(student.name),
            number=escape_markdown(student.number),
            code=student.class_code,
        )
        if account.resume_code:
            text += "\n\n" + t("class_resume_note", lang, resume=account.resume_code)
            link = self.ctx.commands.get("resume_link")
            if link is not None and link(account.resume_code):
                url, leave = link(account.resume_code)
                text += "\n\n" + t("class_link", lang, link=url, leave=leave)
        saved = t("class_saved", lang)
        if not account.saved:
            saved = t("class_not_saved", lang, reason=escape_markdown(account.save_error))
        return f"{text}\n\n{saved}"

    def show(self, state, changed) -> None:
        if self.status is None:
            return
        if changed & {RUN, LANG}:
            who = self._who_text()
            if self.who.content != who:
                self.who.content = who
            message = self.ctx.account().message
            if self.status.content != message:
                self.status.content = message

    def _on_join(self) -> None:
        self.ctx.commands["join"](
            str(self.code.value), str(self.name.value), str(self.number.value)
        )

    def _on_resume(self) -> None:
        self.ctx.commands["resume"](str(self.resume_code.value))
