"""The top of a tab's panel: the teacher's banner (a class's tab) or the watch note (a read-only
watch tab), title, language, robot, the robot's description, the status line.

The banner is a teacher's text: shown through :func:`app.lab.guard.escape_markdown` (literally,
never as markup or HTML); so are the watched student's name and number."""

from __future__ import annotations

from app.i18n import LANGUAGE_NAMES, LANGUAGES, t
from app.lab import actions
from app.lab.guard import escape_markdown
from app.lab.state import info

from .context import LANG, RUN, Context


def robot_title(name: str, lang: str) -> str:
    """Robot ``name``'s title in ``lang`` (the library's description only: nothing loaded)."""
    title = info(name).title
    return title.get(lang) or title.get("en") or name


class Header:
    """Title, language and robot dropdowns, description and status line."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.language = self.robot = self.status = self.banner = None

    def _titles(self, lang: str) -> dict[str, str]:
        """Dropdown label → robot name (titles in this language; unique)."""
        out: dict[str, str] = {}
        for name in self.ctx.robots():
            title = robot_title(name, lang)
            out[title if title not in out else f"{title} ({name})"] = name
        return out

    def build(self, gui) -> None:
        ctx, state = self.ctx, self.ctx.state()
        lang = state.lang
        account = ctx.account()
        if account.watching is not None:
            watched = account.watching
            note = t(
                "watch_note",
                lang,
                name=escape_markdown(watched.name),
                number=escape_markdown(watched.number),
            )
            gui.add_markdown(note)
        text = self.banner_text()
        self.banner = gui.add_markdown(text, visible=bool(text))
        intro = "intro_watch" if account.watching is not None else "intro"
        gui.add_markdown(f"**{t('lab_title', lang)}** — {t(intro, lang)}")
        self.language = gui.add_dropdown(
            t("language", lang),
            [LANGUAGE_NAMES[code] for code in LANGUAGES],
            initial_value=LANGUAGE_NAMES[lang],
        )
        self.language.on_update(ctx.guard(self._on_language))
        titles = self._titles(lang)
        current = next(k for k, v in titles.items() if v == state.robot)
        self.robot = gui.add_dropdown(
            t("robot", lang), list(titles), initial_value=current, hint=t("robot_hint", lang)
        )
        self.robot.on_update(ctx.guard(self._on_robot))
        data = info(state.robot)
        description = data.description.get(lang) or ""
        view_note = t("view_planar" if data.view == "planar" else "view_spatial", lang)
        gui.add_markdown(f"{description}\n\n*{view_note}*")
        self.status = gui.add_markdown(ctx.notes.status)

    def banner_text(self) -> str:
        """The teacher's banner as markdown that shows it literally ("" when there is none)."""
        banner = self.ctx.account().banner
        if not banner:
            return ""
        return t("class_banner", self.ctx.lang, text=escape_markdown(banner))

    def show_banner(self) -> None:
        """Show the account's current banner (or hide it when there is none)."""
        if self.banner is None:
            return
        text = self.banner_text()
        if self.banner.content != text:
            self.banner.content = text
        self.banner.visible = bool(text)

    def show(self, state, changed) -> None:
        if self.status is not None and (RUN in changed or LANG in changed or changed):
            if self.status.content != self.ctx.notes.status:
                self.status.content = self.ctx.notes.status

    def _on_language(self) -> None:
        chosen = self.language.value
        code = next(k for k, v in LANGUAGE_NAMES.items() if v == chosen)
        self.ctx.dispatch(actions.set_language, code)

    def _on_robot(self) -> None:
        state = self.ctx.state()
        titles = self._titles(state.lang)
        name = titles.get(self.robot.value)
        if name is None or name == state.robot:
            return
        try:
            self.ctx.dispatch(actions.choose_robot, name)
        except ValueError:  # the robot did not load: show the one still in use
            current = next(k for k, v in titles.items() if v == self.ctx.state().robot)
            if self.robot is not None:
                self.robot.value = current
            raise
