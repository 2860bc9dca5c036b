"""What a view gets from its tab: a small :class:`Context` (never the tab itself)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from app.dynamics.errors import DynamicsError
from app.engine_messages import error_text as engine_error_text
from app.lab.state import TabState

ROBOT = "robot"
LANG = "lang"
MODEL = "model"
Q = "q"
SETTINGS = "settings"
PLAYING = "playing"
PANELS = "panels"
LESSON = "lesson"
RUN = "run"
EVERYTHING = frozenset({ROBOT, LANG, MODEL, Q, SETTINGS, PLAYING, PANELS, LESSON, RUN})
"""What a view's ``show(state, changed)`` may be told changed (the parts of the state, and
``run``: the run's start, reset, message or time)."""


def changes(old: TabState | None, new: TabState) -> frozenset[str]:
    """The parts of the state that differ between ``old`` and ``new``."""
    if old is None:
        return EVERYTHING
    out = set()
    if old.robot != new.robot:
        return EVERYTHING
    if old.lang != new.lang:
        out.add(LANG)
    if old.edits != new.edits:
        out.add(MODEL)
    if old.q != new.q or old.qd != new.qd:
        out.add(Q)
    if old.settings != new.settings:
        out.add(SETTINGS)
    if old.playing != new.playing:
        out.add(PLAYING)
    if old.panels != new.panels:
        out.add(PANELS)
    if old.lesson != new.lesson:
        out.add(LESSON)
    return frozenset(out)


@dataclasses.dataclass
class Notes:
    """The tab's messages: its status line (and whether it reports an error), the editor's."""

    status: str = ""
    error: bool = False
    editor: str = ""


@dataclasses.dataclass
class Account:
    """Who works in the tab (read by the views; the tab changes it).

    Attributes:
        enabled: the lab has a store (students can join a class); False: guests only.
        student: the :class:`app.store.StudentInfo` once joined (None: a guest).
        resume_code: the code just given on joining (shown in this tab only, never kept).
        joined_now: the student has just joined (their code was given now: the folder stays
            open so that it is seen).
        saved: the last save worked. save_error: why it did not.
        message: the last word on joining or resuming (an error, "one moment…").
        lessons: the student's class's lessons in its order (None: the class lists none, or a
            guest: every lesson of the catalogue, in its order).
        closed: the lessons of the class its teacher has closed (they cannot be opened).
        banner: the teacher's message to the class ("" none), shown at the top of the panel.
        watching: in a read-only watch tab, the :class:`app.store.StudentInfo` of the student
            watched (None: an ordinary tab). Such a tab saves nothing and has no Class folder.
    """

    enabled: bool = False
    student: Any = None
    resume_code: str = ""
    joined_now: bool = False
    saved: bool = True
    save_error: str = ""
    message: str = ""
    lessons: tuple[int, ...] | None = None
    closed: frozenset[int] = frozenset()
    banner: str = ""
    watching: Any = None


@dataclasses.dataclass
class Context:
    """A view's way to its tab.

    Attributes:
        client: the tab's viser client (``client.gui``, ``client.scene``).
        state: the tab's current state (a function: read it when needed).
        dispatch: ``dispatch(action, *args, **kwargs)`` applies a pure action of
            :mod:`app.lab.actions` to the state; the tab then asks every view to show it.
        guard: wraps a GUI callback: under the tab's lock, a no-op once the tab is closed, an
            engine error shown in the status line (never a traceback in the browser).
        run: the tab's :class:`~app.lab.run.Run` (read only: time, trace, last tick, values).
        robot: the state's robot as loaded by the lab (``info``, ``visuals``, ``visuals_note``).
        robots: the robots a tab can choose.
        lessons: the lab's lesson catalogue.
        scene: the tab's :class:`~app.lab.scene.RobotScene` (None until built).
        commands: the tab's run commands (``step``, ``reset``) and ``status(text, error)``.
        notes: the tab's messages.
        account: who works in the tab (:class:`Account`).
        key: the tab's key (its viser client id). lock: the tab's lock (a thread's results are
            shown under it). closed: whether the tab is gone.
        seen: ``seen(name)``: whether the tab's page shows the live panel or plot ``name``
            (:mod:`app.lab.seen`; True until the page has said).
    """

    client: Any
    state: Callable[[], TabState]
    dispatch: Callable[..., None]
    guard: Callable[[Callable], Callable]
    run: Any
    robot: Callable[[], Any]
    robots: Callable[[], list[str]]
    lessons: Any
    scene: Callable[[], Any]
    commands: dict[str, Callable]
    notes: Notes = dataclasses.field(default_factory=Notes)
    key: Any = None
    lock: Any = None
    closed: Callable[[], bool] = lambda: False
    account: Callable[[], Account] = Account
    seen: Callable[[str], bool] = lambda name: True

    @property
    def lang(self) -> str:
        return self.state().lang

    @property
    def gui(self):
        return self.client.gui


def error_text(error: BaseException, lang: str) -> str:
    """An error's message in ``lang``: the engine's coded errors by their code
    (:func:`app.engine_messages.error_text`), the lab's own long-job errors by their ``text``;
    any other (a message the lab already wrote in the tab's language) as it is."""
    if isinstance(error, DynamicsError):
        return engine_error_text(error, lang)
    text = getattr(error, "text", None)
    if callable(text):
        try:
            return str(text(lang))
        except (KeyError, TypeError, ValueError):
            pass
    return str(error)
