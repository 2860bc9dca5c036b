"""One browser tab of the lab: its :class:`~app.lab.state.TabState`, its lock, ``dispatch`` and
its arm in the classroom; after each change or tick it asks the views to show the new state.

A :class:`Tab` owns no thread. viser runs its GUI callbacks on a thread pool; every callback
takes the tab's lock, dispatches a pure action (:mod:`app.lab.actions`) and never lets an
exception out (an engine ``ValueError`` becomes a message in the status line, anything else a
generic message and a log line on the server — never a traceback in the browser). The lab's one
:class:`~app.classroom.Classroom` steps every tab's arm together and calls :meth:`Tab.on_tick`
in its thread; the classroom calls its listeners only after releasing its own lock, so the two
locks are never taken the other way round.

Rates (a running tab): every tick is recorded in the plots' trace, and a tick shows three parts,
each on every k-th tick (``lab.gui_every``, ``plot_every``, ``panel_every``) at the tab's own
phase, so the tabs' heavier updates are spread over the ticks: the *frame* — the 3-D arm (its
body poses come ready from the classroom) and the force arrow (30/s by default); the *plots*
(10/s, float32; at most :data:`~app.lab.trace.PLOT_POINTS` points per series); the *panels* — joint
inputs, status, energy drift, matrices and torque split (5/s: HTML tables cost more than a
frame to build and send, and 4-digit numbers cannot be read faster). A paused tab shows every
update in full.

A student of a class (issue 14): the tab keeps its class's lessons, the closed ones and the
banner (read on joining, kept fresh by the lab: :meth:`~app.lab.server.Lab.class_changed`), so
a closed lesson is refused at once; the store is asked off the tab's lock, in a thread of its
own, whether an exercise's solution may be shown (:meth:`app.store.Store.solution_allowed`; the tab first waits for the
saver's acknowledgement of its own attempts, so that the store's count of wrong attempts
includes them); a refused solution is never rendered. The teacher's pushed step
(:meth:`Tab.push`) and banner (:meth:`Tab.show_banner`) arrive from a web thread, under the
tab's lock. A *watch* tab (``watch``: a student id, set by the app's relay after checking the
teacher) shows that student's state, live from their tab or else as saved, refreshed every
:data:`WATCH_EVERY` s by a thread of its own; it ignores its own inputs and saves nothing.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import logging
import re
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from app.i18n import t
from app.lessons.exercises import draw
from app.store.store import resume_code as shown_resume

from . import actions
from .run import Run
from .seen import Seen
from .state import TabState, floats
from .views.account import AccountView
from .views.analysis import AnalysisPanels, LiveToggle
from .views.closed_chain import ClosedChainPanel
from .views.context import (
    LANG,
    MODEL,
    PANELS,
    PLAYING,
    ROBOT,
    RUN,
    SETTINGS,
    Account,
    Context,
    Notes,
    Q,
    error_text,
)
from .views.context import changes as state_changes
from .views.header import Header, robot_title
from .views.inertia import InertiaView
from .views.joints import JointsView
from .views.lesson import LessonView, setup_summary
from .views.matrices import MatricesView
from .views.plots import PlotsView
from .views.rnea_steps import RneaStepper
from .views.scene import SceneView
from .views.simulation import SimulationView
from .views.uses import RecursionUsesPanel

if TYPE_CHECKING:
    import viser

log = logging.getLogger(__name__)

NOTICE_SECONDS = 10.0
"""s a classroom notice (the engine was restarted) stays in the status."""
WATCH_EVERY = 1.0
"""s between two looks of a watch tab at the watched student's state."""
ACK_WAIT = 5.0
"""s a solution request waits for the saver to acknowledge the tab's own attempts."""
CLASS_IDENTITY = re.compile(r"\s*[A-Za-z0-9]{6}\s*/")
"""A guest identifier shaped like a class student's (``CODE/number``): with it a guest would get
that student's numbers, so a lab with classes shows a guest no solution for it."""
PARTS = ("frame", "plots", "panels")
_PHASES = itertools.count()


def _gone(client) -> bool:
    """The tab's connection closed, its tab not freed yet (viser 1.1's message buffer says so;
    anything written now would never arrive, and viser would warn)."""
    try:
        return bool(client._websock_connection.get_message_buffer().done)
    except AttributeError:
        return False


@dataclasses.dataclass
class Views:
    """A tab's views (each keeps its own handles)."""

    header: Header
    account: AccountView
    scene: SceneView
    joints: JointsView
    simulation: SimulationView
    matrices: MatricesView
    plots: PlotsView
    lesson: LessonView
    rnea: RneaStepper
    closed: ClosedChainPanel
    uses: RecursionUsesPanel
    analysis: AnalysisPanels
    live: LiveToggle
    inertia: InertiaView

    def all(self) -> tuple:
        return tuple(getattr(self, f.name) for f in dataclasses.fields(self))


class Tab:
    """One tab's lab (see the module docstring). Created and freed by :class:`~app.lab.server.Lab`.

    Args:
        lab: the lab (robots, lessons, classroom, default robot and language).
        client: the tab's viser client; everything is added to ``client.gui`` and
            ``client.scene``.
        resume: a resume code the browser came with (its cookie): the tab comes back to that
            student's work as soon as it is built.
        watch: a student id: the tab is a read-only watch of that student's lab (the app's
            relay gives it only to a teacher of the student's class).
    """

    def __init__(self, lab, client: viser.ClientHandle, resume: str = "", watch: int | None = None):
        self.lab = lab
        self.client = client
        self.client_id: int = client.client_id
        self.lock = threading.RLock()
        self.closed = False
        self.state: TabState | None = None
        self.notes = Notes()
        self.account = Account(enabled=lab.store is not None)
        self._resume_at_start = resume
        self.watch = watch
        self._gone = threading.Event()  # set on close: the watch thread ends
        self._acks = threading.Condition()
        self._unacked = 0  # this tab's attempts handed to the saver, not yet committed
        self.run = Run(lab.classroom, self.client_id, self.on_tick)
        self.seen = Seen(self._came_into_view)
        self.ctx = Context(
            client=client,
            state=lambda: self.state,
            dispatch=self.dispatch,
            guard=self.guard,
            run=self.run,
            robot=lab.robot,
            robots=lab.robot_names,
            lessons=lab.lessons,
            scene=lambda: self.views.scene.scene,
            commands={
                "step": self.step,
                "reset": self.reset,
                "setup_done": self._setup_done,
                "join": self.join,
                "resume": self.resume,
                "resume_link": self._resume_link,
                "solution": self.request_solution,
                "open_lesson": self.request_lesson,
            },
            notes=self.notes,
            key=self.client_id,
            lock=self.lock,
            closed=lambda: self.closed,
            account=lambda: self.account,
            seen=lambda name: self.seen.shows(name),
        )
        self.views = self._new_views()
        self.ticks_seen = 0
        self.updates = dict.fromkeys(PARTS, 0)  # how often each part was shown
        self._shown = dict.fromkeys(PARTS, -(10**9))  # the tick each part was last shown at
        self._phase = next(_PHASES)
        self._behind = dict.fromkeys(PARTS, False)  # the arm moved since
        self._analysis_at = -1e9  # when the Recursion tab's panels were last refreshed

    def _new_views(self) -> Views:
        c = self.ctx
        return Views(
            header=Header(c),
            account=AccountView(c),
            scene=SceneView(c),
            joints=JointsView(c),
            simulation=SimulationView(c),
            matrices=MatricesView(c),
            plots=PlotsView(c),
            lesson=LessonView(c),
            rnea=RneaStepper(c),
            closed=ClosedChainPanel(c),
            uses=RecursionUsesPanel(c),
            analysis=AnalysisPanels(c),
            live=LiveToggle(c),
            inertia=InertiaView(c),
        )

    # ---------------------------------------------------------------- read-only views of the state
    @property
    def robot(self) -> str:
        return "" if self.state is None else self.state.robot

    @property
    def lang(self) -> str:
        return self.lab.default_language if self.state is None else self.state.lang

    @property
    def model(self):
        return None if self.state is None else self.state.model()

    @property
    def q(self) -> np.ndarray:
        return np.zeros(0) if self.state is None else np.array(self.state.q)

    @property
    def qd(self) -> np.ndarray:
        return np.zeros(0) if self.state is None else np.array(self.state.qd)

    @property
    def student(self):
        """The :class:`app.store.StudentInfo` of who joined in this tab (None: a guest)."""
        return self.account.student

    @property
    def status(self) -> str:
        return self.notes.status

    @property
    def matrices(self):
        """What the matrices panel shows (None until the panel is built)."""
        return self.views.matrices.matrices

    @property
    def scene(self):
        return self.views.scene.scene

    # ================================================================ life cycle
    def start(self, robot: str | None = None) -> None:
        """Load the first robot and build the panel and the scene (once, after connect)."""
        with self.lock:
            if self.closed or self.state is not None:  # closed, or already built
                return
            state = TabState.new(robot or self.lab.default_robot, self.lab.default_language)
            self._enter(state)
            if self.lab.is_gone(self.client_id):  # the tab left meanwhile: build nothing more
                return
            self.views.scene.build_scene(reset_camera=True)
            if self.lab.is_gone(self.client_id):
                return
            self.build_gui()
            if self.watch is not None:  # a teacher's read-only watch of a student's lab
                threading.Thread(target=self._watch_loop, name="lab-watch", daemon=True).start()
            elif self._resume_at_start:  # a browser that comes back (its cookie)
                self.resume(self._resume_at_start)

    def _enter(self, state: TabState) -> None:
        """A new robot (or the first): a new arm, the editor at link 1, the status ready."""
        self.state = state
        self.run.attach(state)
        self.views.inertia.reset()
        self.views.rnea.reset()
        self._ready()
        self.notes.editor = ""

    def _ready(self) -> None:
        self.notes.status = t("status_ready", self.state.lang, title=self._title())
        self.notes.error = False

    def _title(self) -> str:
        return robot_title(self.state.robot, self.state.lang)

    def close(self) -> None:
        """Free the tab (it is gone): later callbacks do nothing."""
        with self.lock:
            self.closed = True
            self._gone.set()
            self.run.detach()
            self.views = self._new_views()  # the handles go (late callbacks do nothing)

    # ================================================================ actions
    def guard(self, fn: Callable[..., None]) -> Callable[[Any], None]:
        """A GUI callback: under the tab's lock, no-op once closed, errors as messages."""

        @functools.wraps(fn)
        def callback(event: Any = None) -> None:
            if self.watch is not None:  # a watch tab is read-only: its inputs do nothing
                return
            self.guarded(fn)

        return callback

    def guarded(self, fn: Callable[[], Any]) -> bool:
        """Run ``fn()`` under the tab's lock as a GUI callback is run (nothing once closed,
        an error shown in the status line, never raised); whether it ran without an error."""
        with self.lock:
            if self.closed or self.state is None:
                return False
            try:
                fn()
            except ValueError as e:  # the engine's errors (InertiaError, StateError, ...)
                self.set_status(t("error", self.lang, reason=error_text(e, self.lang)), True)
                return False
            except Exception:
                log.exception("lab tab %s: callback %s failed", self.client_id, fn)
                self.set_status(t("internal_error", self.lang), error=True)
                return False
            if self.notes.error:  # the error is over: say so
                self._ready()
                self.views.header.show(self.state, {RUN})
            return True

    def set_status(self, text: str, error: bool = False) -> None:
        self.notes.status, self.notes.error = text, error
        self.views.header.show(self.state, {RUN})

    def dispatch(self, action: Callable[..., TabState], *args, **kwargs) -> None:
        """Apply ``action(state, *args, **kwargs)`` and show the new state; an action that
        raises changes nothing (its error goes to the caller: the guard shows it)."""
        with self.lock:
            if self.closed or self.state is None:
                return
            old = self.state
            new = action(old, *args, **kwargs)
            if new is old or new == old:
                return
            self._apply(old, new)

    def apply_state(self, state: TabState) -> None:
        """Show a whole state (a restored tab, a test): as if every part changed."""
        state.check()
        self.dispatch(lambda _: state)

    def _apply(self, old: TabState, new: TabState) -> None:
        changed = state_changes(old, new)
        run = self.run
        if ROBOT in changed:
            self.lab.robot(new.robot)  # raises (nothing changed) if its files do not load
            self.notes.error = False
            self._enter(new)
            self.views.scene.build_scene(reset_camera=True)
            self.build_gui()
            if new.playing:
                run.play()
            self._save(old, new)
            return
        self.state = new
        if MODEL in changed or SETTINGS in changed:
            run.settings_set(new)
        if Q in changed:
            run.state_set(new)
        if LANG in changed:
            run.language_set(new)
        run.tick_state(new)
        if PLAYING in changed:
            if new.playing:
                run.play()  # a new run starts from here: its first sample is in the plots
                self.views.rnea.reset()  # the arm leaves the state the step-through froze
            else:
                run.pause()
            changed = changed | {RUN}
        if LANG in changed:
            self._ready()
            self.notes.editor = ""
            self.build_gui()
            self._save(old, new)
            return
        self._show(new, changed)
        self._save(old, new)

    def _show(self, state: TabState, changed) -> None:
        for view in (
            self.views.account,
            self.views.scene,
            self.views.joints,
            self.views.simulation,
            self.views.matrices,
            self.views.plots,
            self.views.live,
            self.views.lesson,
            self.views.inertia,
        ):
            view.show(state, changed)
        if not self.run.running and changed & {Q, MODEL, SETTINGS, PANELS, RUN}:
            self.refresh_analysis()
            self.views.closed.refresh()

    def refresh_analysis(self) -> None:
        """The Recursion tab's live folders at the current state (τ: the simulation's, when
        its last tick is at this state; 0 otherwise)."""
        if self.views.live.handle is None:
            return
        run, state = self.run, self.state
        model, tick, q = run.model, run.tick, np.array(state.q)
        tau = np.zeros(model.n)
        if tick is not None and tick.tau is not None and np.array_equal(tick.q, q):
            tau = np.array(tick.tau, dtype=float)
        self.views.analysis.refresh(model, q, np.array(state.qd), tau, state.settings.f_ext)
        self.views.uses.refresh()

    def switch_robot(self, name: str) -> None:
        """Another robot of the library (home pose, no edits)."""
        self.dispatch(actions.choose_robot, name)

    def set_language(self, lang: str) -> None:
        """Every label, message and title in ``lang`` ("pt" or "en")."""
        self.dispatch(actions.set_language, lang)

    def apply_setup(self, setup: dict) -> None:
        """Set the lab up as a lesson's ``setup`` declares (:func:`app.lab.actions.apply_setup`),
        from a paused lab, and say what changed."""
        with self.lock:
            self.dispatch(actions.pause)
            self.dispatch(actions.apply_setup, setup)
            self._setup_done(setup)

    # ---------------------------------------------------------------- a class, saved work
    def join(self, code: str, name: str, number: str) -> None:
        """Join class ``code`` as ``name``, ``number`` (the store is asked off the tab's lock,
        in a thread of its own: a slow database never holds the tab or the class)."""
        self._ask_store(lambda store: (*store.join(code, name, number), None))

    def resume(self, resume_code: str) -> None:
        """Come back to the work of the student whose resume code this is."""

        def ask(store):
            student = store.resume(resume_code)
            return student, shown_resume(resume_code), store.load_state(student.id)

        self._ask_store(ask)

    def _resume_link(self, code: str) -> tuple[str, str] | None:
        """(the link that keeps this browser on the student's work, the link that forgets it),
        when the lab is behind the app's page (``Lab.resume_link``)."""
        pattern = self.lab.resume_link
        if not pattern:
            return None
        return pattern.format(code=code), pattern.split("?")[0] + "?leave"

    def _ask_store(self, ask: Callable) -> None:
        store = self.lab.store
        if store is None or self.account.student is not None:
            return
        self.account.message = t("class_working", self.lang)
        self.views.account.show(self.state, {RUN})

        def work() -> None:
            try:
                student, resume_code, saved = ask(store)
            except ValueError as e:  # the store's refusals (no such class, number taken …)
                self._account_message(
                    t("class_refused", self.lang, reason=error_text(e, self.lang))
                )
                return
            except Exception:
                log.exception("lab tab %s: the store failed", self.client_id)
                self._account_message(t("internal_error", self.lang))
                return
            klass, settings = None, {}
            try:  # the class's lessons, their open / closed, its banner; the visit noted
                klass = store.get_class(student.class_code)
                settings = store.lesson_settings(student.class_code)
                store.seen(student.id)
            except Exception:  # the student still works (every lesson, no banner)
                log.exception("lab tab %s: the class's settings did not load", self.client_id)
            with self.lock:
                if not self.closed:
                    self._set_class(klass, settings)
                    self._enter_student(student, resume_code, saved)

        threading.Thread(target=work, name="lab-join", daemon=True).start()

    def _set_class(self, klass, settings: dict) -> None:
        """Keep what the tab shows of its class: its lessons in order (none listed: every
        lesson), the closed ones, the banner (under the tab's lock)."""
        account = self.account
        if klass is not None:
            account.lessons = tuple(klass.lessons) or None
            account.banner = klass.banner
        account.closed = frozenset(n for n, s in settings.items() if not s.open)

    def class_changed(self, klass, settings: dict) -> None:
        """The teacher changed the class (its lessons, their open / closed, the banner): the
        chooser, the open lesson's note and the banner show it (a web thread)."""
        with self.lock:
            student = self.account.student
            if self.closed or student is None or student.class_code != klass.code:
                return
            self._set_class(klass, settings)
            self.views.lesson.show_class()
            self.views.header.show_banner()

    def show_banner(self, text: str) -> None:
        """The teacher's message at the top of the panel ("" takes it down; a web thread)."""
        with self.lock:
            if self.closed:
                return
            self.account.banner = text
            self.views.header.show_banner()

    def push(self, lesson, step: str | None) -> bool:
        """The teacher's "everyone, look at this": open ``lesson`` if it is not the open one
        and set the lab up as its step ``step`` (None: the lesson itself) declares, as the
        student's own click on the step's button would (the step is marked done); whether
        it worked (a web thread)."""

        def go() -> None:
            if self.state.lesson.lesson != lesson.id:
                self.open_lesson(lesson)
            self.dispatch(actions.pause)  # a setup starts from a paused lab
            self.dispatch(actions.step_done, lesson, step)
            self._setup_done(actions.lesson_setup(lesson, step))

        return self.guarded(go)

    def open_lesson(self, lesson) -> None:
        """Open ``lesson`` (None: close it) and set the lab up for it (under the tab's lock)."""
        setup = None if lesson is None else actions.lesson_setup(lesson)
        if setup is not None:
            self.dispatch(actions.pause)  # a setup starts from a paused lab
        self.dispatch(actions.open_lesson, lesson)
        if setup is not None:
            self._setup_done(setup)

    def request_lesson(self, lesson) -> None:
        """The student chose ``lesson`` (None: none) in the chooser: it opens unless the
        student's class does not offer it or has it closed (what the tab keeps of its class:
        read from the store on joining and kept fresh by the lab, :meth:`Lab.class_changed`
        and its class watcher, so nothing here waits for the database); refused, the chooser
        goes back and the status says why."""
        with self.lock:
            if self.closed or self.state is None:
                return
            if lesson is not None and lesson.id == self.state.lesson.lesson:
                return
            account = self.account
            if lesson is not None and account.student is not None:
                offered = account.lessons is None or lesson.id in account.lessons
                if not offered or lesson.id in account.closed:
                    self._refuse_lesson(t("lesson_closed", self.lang, lesson=lesson.id))
                    return
            self.open_lesson(lesson)

    def _refuse_lesson(self, text: str) -> None:
        self.views.lesson.show_class()  # the chooser back on the open lesson
        self.set_status(text)  # a word, not an error (an error's status goes at the next click)

    def request_solution(self, exercise_id: str) -> None:
        """The student pressed "show solution": a guest sees it at once (not for a class
        student's identifier, in a lab with classes); a class student only once the store says
        their class's policy allows it, asked off the lock after the saver has acknowledged the
        tab's own attempts (each press asks again: a wrong answer may have changed it).
        Refused, the reason is shown under the exercise and the solution is never rendered."""
        with self.lock:
            if self.closed or self.state is None:
                return
            lesson, view = self.views.lesson.lesson, self.views.lesson
            student, store = self.account.student, self.lab.store
            if lesson is None:
                return
            actions.exercise(lesson, exercise_id)  # an unknown exercise raises here
            if student is None or store is None:
                if store is not None and CLASS_IDENTITY.match(self.state.lesson.student):
                    view.say(exercise_id, t("lesson_solution_join", self.lang))
                    return
                self.dispatch(actions.show_solution, lesson, exercise_id)
                return
            view.say(exercise_id, t("lesson_solution_wait", self.lang))

        def work() -> None:
            reason = None
            try:
                if not self._attempts_saved(ACK_WAIT):
                    reason = t("lesson_solution_unsaved", self.lang)
                else:
                    allowed, policy, wrong = store.solution_allowed(
                        student.id, lesson.id, exercise_id
                    )
                    if not allowed:
                        reason = self._refusal(store, student, lesson, policy, wrong)
            except Exception:
                log.exception("lab tab %s: the solution's policy did not load", self.client_id)
                reason = t("internal_error", self.lang)

            def answer() -> None:
                if self.account.student is not student or self.views.lesson.lesson is not lesson:
                    return
                if reason is not None:
                    self.views.lesson.say(exercise_id, reason)
                    return
                self.dispatch(actions.show_solution, lesson, exercise_id)
                self.views.lesson.say(
                    exercise_id, self.views.lesson.feedback_text(self.state, exercise_id)
                )

            self.guarded(answer)

        threading.Thread(target=work, name="lab-solution", daemon=True).start()

    def _refusal(self, store, student, lesson, policy, wrong: int) -> str:
        """Why a solution is not shown yet, in the tab's language (the store's thread)."""
        lang = self.lang
        if policy.kind == "after_wrong":
            return t("lesson_solution_after_wrong", lang, need=policy.wrong, wrong=wrong)
        if policy.kind == "deadline":
            setting = store.lesson_settings(student.class_code).get(lesson.id)
            deadline = None if setting is None else setting.deadline
            when = (
                t("lesson_solution_no_deadline", lang)
                if deadline is None
                else time.strftime("%d/%m/%Y %H:%M", time.localtime(deadline))
            )
            return t("lesson_solution_after_deadline", lang, deadline=when)
        return t("lesson_solution_never", lang)

    def _attempts_saved(self, timeout: float) -> bool:
        """Wait until the saver has committed every attempt this tab gave it (so that the
        store counts them); False if that takes longer than ``timeout`` s."""
        with self._acks:
            return self._acks.wait_for(lambda: self._unacked <= 0, timeout)

    def _attempt_written(self, ok: bool) -> None:
        """The saver's acknowledgement of one attempt (its thread): True once committed (a
        failed try is retried and acknowledged later)."""
        if ok:
            with self._acks:
                self._unacked -= 1
                self._acks.notify_all()

    # ---------------------------------------------------------------- a teacher's watch
    def _watch_loop(self) -> None:
        """A watch tab's thread: who is watched (the store), then every :data:`WATCH_EVERY` s
        their state — their live tab's in this lab, else their saved one — shown when it
        changed (paused: the watch runs no simulation of its own). Nothing is saved: the tab
        has no student of its own."""
        store = self.lab.store
        try:
            student = store.student(self.watch)
        except Exception as e:
            if not isinstance(e, ValueError):
                log.exception("lab tab %s: the watched student did not load", self.client_id)
            reason = error_text(e, self.lang) if isinstance(e, ValueError) else ""
            self.guarded(lambda: self.set_status(t("watch_failed", self.lang, reason=reason)))
            return
        with self.lock:
            if self.closed:
                return
            self.account.watching = student
            self.build_gui()  # the note at the top; no Class folder
        shown, saved_json = None, None
        while not self._gone.is_set():
            state = self.lab.live_state(student.id)
            if state is None:  # not connected here: what the store holds
                try:
                    text = store.load_state(student.id)
                    if text is not None and text != saved_json:
                        saved_json, state = text, TabState.from_json(text)
                except Exception:
                    log.exception("lab tab %s: the watched state did not load", self.client_id)
            if state is not None and state != shown:
                shown = state
                watched = dataclasses.replace(state, playing=False)
                self.guarded(lambda s=watched: self.apply_state(s))
            self._gone.wait(WATCH_EVERY)

    def _account_message(self, text: str) -> None:
        with self.lock:
            if not self.closed:
                self.account.message = text
                self.views.account.show(self.state, {RUN})

    def _enter_student(self, student, resume_code: str, saved: str | None) -> None:
        """The student is known: their saved state comes back (or the tab's goes on), their
        exercises are drawn from their place in the class, and it is saved from now on."""
        account = self.account
        account.resume_code, account.message = resume_code, ""
        account.joined_now = saved is None and bool(resume_code)  # a join, not a resume
        state = self.state
        if saved is not None:
            try:
                state = TabState.from_json(saved)
                account.message = t(
                    "class_restored",
                    state.lang,
                    robot=robot_title(state.robot, state.lang),
                    attempts=len(state.lesson.attempts),
                )
            except ValueError:
                log.exception("lab tab %s: a saved state that no longer reads", self.client_id)
        # Applied before the tab knows its student: what comes back from the store is not
        # recorded again (the saved attempts are rows already).
        self.apply_state(actions.set_student(state, student.identity))
        account.student = student
        self.build_gui()  # the Class folder and the lesson tab show who works here
        self.lab.saver.offer_state(student.id, self.state)

    def save_status(self, saved: bool, message: str) -> None:
        """The saver's word on this student's saving (its thread)."""
        with self.lock:
            if self.closed:
                return
            self.account.saved, self.account.save_error = saved, message
            self.views.account.show(self.state, {RUN})

    def _save(self, old: TabState, new: TabState) -> None:
        """Hand a changed state to the saver (it writes at most about once a second), and each
        new exercise attempt as its own row, with the parameters it was drawn with."""
        student = self.account.student
        if student is None or self.lab.saver is None:
            return
        saver = self.lab.saver
        saver.offer_state(student.id, new)
        for attempt in new.lesson.attempts[len(old.lesson.attempts) :]:
            lesson = self.lab.lessons.lessons.get(attempt.lesson)
            params = {}
            if lesson is not None:
                ex = actions.exercise(lesson, attempt.exercise)
                params = draw(lesson, ex, student.identity)
            with self._acks:
                self._unacked += 1
            saver.record_attempt(
                student.id,
                attempt.lesson,
                attempt.exercise,
                params,
                attempt.answer,
                attempt.verdict,
                attempt.time,
                on_done=self._attempt_written,
            )

    # ---------------------------------------------------------------- run commands
    def play(self) -> None:
        self.dispatch(actions.play)

    def pause(self) -> None:
        self.dispatch(actions.pause)

    def step(self) -> None:
        """One step of Δt (pauses a running simulation first)."""
        with self.lock:
            if self.closed or self.state is None:
                return
            self.dispatch(actions.pause)
            self.run.step()

    def reset(self) -> None:
        """Back to the pose the run started from, t = 0, paused, plots cleared."""
        with self.lock:
            if self.closed or self.state is None:
                return
            old, run = self.state, self.run
            new = dataclasses.replace(old, playing=False)
            if run.start is not None:
                new = dataclasses.replace(new, q=floats(run.start[0]), qd=floats(run.start[1]))
            run.reset(new)
            self.state = new
            self._show(new, state_changes(old, new) | {Q, RUN})

    def _setup_done(self, setup: dict) -> None:
        """A lesson's setup was applied: its frozen step-through is not the lesson's; say what
        changed."""
        self.views.rnea.reset()
        what = setup_summary({k: v for k, v in setup.items() if k != "robot"}, self.lang)
        self.set_status(t("lesson_setup_done", self.lang, what=what or "—"))

    # ================================================================ the panel
    def build_gui(self) -> None:
        """(Re)build this tab's whole panel in the state's language."""
        with self.lock:
            if self.closed or self.state is None:
                return
            gui, v, lang = self.client.gui, self.views, self.state.lang
            gui.reset()
            v.header.build(gui)
            v.account.build(gui)
            v.scene.build(gui)
            v.joints.build(gui)
            v.simulation.build(gui)
            # The matrices and plots in their own window docked on the left, beside the scene,
            # so they stay in sight while the joints (main panel, right) move.
            panel = gui.add_panel()
            # The lesson tab comes first while a lesson is open (a rebuilt panel, e.g. after
            # the lesson switched the robot, opens on its first tab), last otherwise.
            lesson_first = self.state.lesson.lesson is not None
            if lesson_first:
                v.lesson.build(gui, panel.add_tab(t("folder_lesson", lang)))
            with panel.add_tab(t("folder_matrices", lang)):
                v.matrices.build(gui)
            v.plots.build(gui, panel.add_tab(t("folder_plots", lang)))
            with panel.add_tab(t("folder_recursion", lang)):
                v.rnea.build(gui, lang)
                v.closed.build(gui, lang)
                v.uses.build(gui, lang)
                v.live.build(gui)
                v.analysis.build(gui, lang)
            if not lesson_first:
                v.lesson.build(gui, panel.add_tab(t("folder_lesson", lang)))
            panel.dock_left()
            panel.set_width(430)
            v.inertia.build(gui)
            self.seen.install(self.client, gui, v.plots.titles())
            self.views.scene.show_force(self.state)
            if not self.run.running:
                self.refresh_analysis()
            v.matrices.show_state(self.state)  # last: the panel is complete

    def _came_into_view(self, names: frozenset[str]) -> None:
        """The page now shows ``names``: send what was kept back while they were out of view
        (viser's thread)."""

        def show() -> None:
            if self.state is None or _gone(self.client):
                return
            with self.client.atomic():
                self.views.matrices.refresh(self.state, names)
                self.views.plots.refresh(names)

        self.guarded(show)

    # ================================================================ the classroom's listener
    def on_tick(self, arm, values, message: str | None) -> None:
        """The classroom's update of this tab's arm (classroom thread)."""
        with self.lock:
            run = self.run
            tick = arm.last
            if self.closed or arm is not run.arm or tick is None or _gone(self.client):
                return
            if tick.revision != run.revision:
                return  # computed before the student's latest change: stale
            self.ticks_seen += 1
            run.real_time = tick.real_time
            if tick.notice:
                run.notice, run.notice_until = tick.notice, time.monotonic() + NOTICE_SECONDS
                self.set_status(tick.notice)
            moved = tick.steps > 0 or tick.restored
            state = self.state
            if moved:
                state = dataclasses.replace(state, q=floats(tick.q), qd=floats(tick.qd))
                run.t = tick.t
            if tick.restored:
                run.running = False
                state = dataclasses.replace(state, playing=False)
            if state is not self.state:
                self.state = state
                run.tick_state(state)
                if self.account.student is not None:
                    self.lab.saver.offer_state(self.account.student.id, state)
            if message:
                run.message = message
                self.set_status(t("sim_message", state.lang, message=message), error=True)
            v = self.views
            if values is None:  # the engine refused the step: the arm is back, paused
                v.joints.sync(state)
                v.scene.show_pose(state)
                v.simulation.show_status(state)
                return
            run.values, run.tick = values, tick
            if moved and not tick.restored:
                run.record(tick, values)
            lab = self.lab
            every = {"frame": lab.gui_every, "plots": lab.plot_every, "panels": lab.panel_every}
            full = not run.running or bool(message) or tick.restored  # rare: show all of it
            # A part is due on every k-th tick, at this tab's own phase: the tabs' heavier
            # updates (the panels) are spread over the ticks instead of all landing on one.
            due = {
                p: full
                or (tick.index + self._phase) % every[p] == 0
                or tick.index - self._shown[p] > every[p]
                for p in PARTS
            }
            for part in PARTS:
                self._behind[part] |= moved
            if any(due.values()):
                self._show_tick(state, values, tick, due)

    def _show_tick(self, state, values, tick, due: dict[str, bool]) -> None:
        """Show the parts of a tick that are due: the ``frame`` (the arm's pose, the force
        arrow), the ``plots`` (and the drift), the ``panels`` (joint inputs, status, matrices,
        torque split); what depends on the state only if the arm moved since that part was
        last shown."""
        v, run = self.views, self.run
        with self.client.atomic():
            if self._begin_part("frame", tick, due):
                v.scene.show_pose(state)
                v.scene.show_force(state)
            if self._begin_part("plots", tick, due):
                v.plots.update()
            if due["panels"]:
                if self._begin_part("panels", tick, due):
                    v.joints.sync(state, respect_holds=True)
                    v.matrices.show_values(state, values, tick)
                v.matrices.show_split(state)
                v.simulation.show_status(state)
                v.plots.show_drift()
                if state.panels.show_ee and run.running:
                    v.scene.show_ee_ellipsoid(state)
                if tick.closed is not None:
                    v.closed.refresh(tick.closed)
                now = time.monotonic()
                if state.panels.analysis_live and run.running and now - self._analysis_at >= 1:
                    self._analysis_at = now
                    self.refresh_analysis()

    def _begin_part(self, part: str, tick, due: dict[str, bool]) -> bool:
        """Whether ``part`` is due and the arm moved since it was shown (then it is counted)."""
        if not due[part]:
            return False
        self._shown[part] = tick.index
        behind, self._behind[part] = self._behind[part], False
        if behind:
            self.updates[part] += 1
        return behind

    def __repr__(self) -> str:
        return f"Tab(client={self.client_id}, robot={self.robot!r}, lang={self.lang!r})"
