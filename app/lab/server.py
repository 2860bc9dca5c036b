"""The lab server: one :class:`viser.ViserServer`, one :class:`~app.lab.tab.Tab` per tab.

Offline by construction: the environment map is viser's bundled one (sent by this server), no
viser logo link, no share
button, and the share tunnel cannot be opened — the server's handlers for the client's
``ShareUrlRequest`` / ``ShareUrlDisconnect`` messages are replaced by a refusal and the
server's ``request_share_url`` is shadowed on the instance, so neither a crafted websocket
message nor a stray call reaches ``share.viser.studio``.

Tabs live in :attr:`Lab.tabs`, keyed by viser's ``client_id``: created when the tab's
first camera message arrives (viser's ``on_client_connect``), freed on
``on_client_disconnect``. A tab's panel and scene are built by one builder thread, in
the order the tabs came, and only if the tab is still connected when its turn comes: a burst of
tabs that connect and close at once (500 in an attack) costs a queue entry each, not a panel
each. Building a panel takes ~60 ms of the interpreter; the builder uses at most
:data:`BUILD_SHARE` of the time (it rests in between), so a class arriving together is built
in a few seconds while the tabs already there keep their frame rate; a waiting tab says so.
After tabs close, the freed memory is handed back to the operating system (a collection and
``malloc_trim``, at most every :data:`TRIM_EVERY` s).

What a browser sends is checked before viser applies it (:mod:`app.lab.guard`), and viser's
message buffers take messages from any thread safely (:mod:`app.lab.viser_loop`). Models and
URDF visuals are loaded once per robot and shared: models are immutable, and the visuals are behind a lock (:class:`~app.lab.scene.UrdfVisuals`).

Simulation: one :class:`~app.classroom.Classroom` per lab (:attr:`Lab.classroom`), started with
the lab and stopped with it; each tab registers its :class:`~app.classroom.Arm` under its
client id and removes it when the tab goes (see :mod:`app.lab.run`). The classroom ticks
``sim_rate`` times a second; a running tab shows its arm, plots and panels on every
``gui_every``-th, ``plot_every``-th and ``panel_every``-th tick (the panels at half their rate
while the classroom's thread is overloaded).

The teacher's room (issue 14) reaches a class's tabs through :meth:`Lab.push_step`,
:meth:`Lab.show_banner` and :meth:`Lab.class_changed` (called from the web app's threads); a
websocket the app's relay opened with ``X-Dinamica-Watch`` becomes a read-only watch tab of
that student (:class:`~app.lab.tab.Tab`).
"""

from __future__ import annotations

import collections
import dataclasses
import logging
import threading
import time

import numpy as np
import viser
from viser import _messages

from app.classroom import Classroom
from app.dynamics import RobotModel, robot_names
from app.dynamics.errors import RobotFileError
from app.dynamics.library import RobotInfo
from app.i18n import t
from app.jobs import return_memory

from . import actions, guard, viser_loop
from .scene import UrdfVisuals
from .state import TabState, base_model, info
from .tab import Tab

log = logging.getLogger(__name__)

WATCH_HEADER = "X-Dinamica-Watch"
"""The header the app's relay gives the lab's own websocket (loopback) for a teacher's
read-only watch of a student's lab: the student's id (set only after checking the teacher)."""

BUILD_SHARE = 0.35
"""Of the wall-clock time, the share the builder thread may spend building new tabs' panels
(``bench/abuse.py``'s 60 tabs joining at once: the others' frame rate held)."""
SAVE_INTERVAL = 0.8
"""s between two saves of one student's state, at most: "about once a second", a little less so
that a crash loses at most about a second (the write's own time and the saver's pacing of a
whole class come on top: tests/test_crash.py measured 1.0–1.26 s lost at 1.0 s)."""
CLASS_EVERY = 3.0
"""s between two looks of the lab's class watcher at the classes of the connected students (a
lesson the teacher opened or closed, the lessons' order, the banner): what a tab shows of its
class is at most this old even when the teacher's room did not call :meth:`Lab.class_changed`."""
TRIM_EVERY = 5.0
"""s: after tabs close, memory is returned to the system at most this often."""


@dataclasses.dataclass(frozen=True)
class LoadedRobot:
    """A library robot loaded once for every tab: model (immutable), info, visuals."""

    name: str
    info: RobotInfo
    model: RobotModel
    visuals: UrdfVisuals | None
    visuals_note: str = ""


class Lab:
    """The browser lab on ``http://host:port`` (port 0: any free port, see :attr:`port`).

    Args:
        host: address to listen on (127.0.0.1: this machine only; 0.0.0.0: a classroom LAN).
        port: TCP port; 0 picks a free one.
        default_robot: the robot a new tab opens with.
        default_language: "pt" (default) or "en".
        verbose: let viser print each connection.
        sim_rate: classroom ticks per second (every running arm advances by 1/sim_rate s of
            wall-clock time, times its time scale, per tick).
        gui_rate: a running tab's frames per second, at most (pose, θ sliders, status; every
            ``round(sim_rate / gui_rate)``-th tick).
        plot_rate: a running tab's plot updates per second, at most (default 10: as often as
            a person reads a moving curve; viser sends a plot's whole window each time, so
            this sets most of a tab's bytes).
        panel_rate: a running tab's panel updates per second, at most (joint inputs, status,
            matrices, torque split: heavier to build and to send, and numbers cannot be read
            faster anyway).
        simulate: start the classroom's thread (False: call ``lab.classroom.tick()`` yourself,
            as the tests do for exact, repeatable steps).
        lessons: the lessons' folder (default: the project's ``lessons/``) or a loaded
            :class:`app.lessons.Catalogue`.
        engine: where the classroom's numpy work runs: "inline" (its own thread) or
            "process" (a separate engine process, which leaves this process's interpreter
            to the students' pages: what a whole class needs, ``bench/lab_load.py``).
        store: an open :class:`app.store.Store`: students join a class in their tab and their
            work is saved there (by one :class:`app.store.saver.Saver` thread, never in the
            classroom's tick) and restored when they come back; None: guests only, nothing
            saved.
    """

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 0,
        *,
        default_robot: str = "planar_2r",
        default_language: str = "pt",
        verbose: bool = False,
        sim_rate: float = 30.0,
        gui_rate: float = 30.0,
        plot_rate: float = 10.0,
        panel_rate: float = 5.0,
        simulate: bool = True,
        engine: str = "inline",
        lessons=None,
        store=None,
    ):
        self.default_robot = default_robot
        self.default_language = default_language
        self.store = store
        self.saver = None
        self.resume_link: str | None = None
        """A student's personal link, ``{code}`` for their resume code (set by the app that
        serves the lab's page: ``"/lab/?resume={code}"``); None: no link shown."""
        if store is not None:
            from app.store.saver import Saver

            self.saver = Saver(store, interval=SAVE_INTERVAL, on_status=self._on_save_status)
            self.saver.start()
        rates = np.array([sim_rate, gui_rate, plot_rate, panel_rate], dtype=float)
        if not (np.isfinite(rates).all() and (rates > 0).all()):
            raise ValueError("sim_rate, gui_rate, plot_rate, panel_rate must be > 0 per second")
        self.classroom = Classroom(rate=sim_rate, engine=engine)
        self.gui_every = max(1, round(sim_rate / gui_rate))
        self.plot_every = max(1, round(sim_rate / plot_rate))
        self._panel_every = max(1, round(sim_rate / panel_rate))
        self._lock = threading.Lock()
        self._tabs: dict[int, Tab] = {}
        self._robots: dict[str, LoadedRobot] = {}
        self._robot_locks: dict[str, threading.Lock] = {}
        info(default_robot)  # an unknown default robot fails here, not per tab
        from app.lessons import Catalogue, load_lessons

        # The course's lessons, once (a Catalogue, or a folder of lessons; default lessons/);
        # broken ones are listed in the lesson tab and in the log.
        self.lessons = lessons if isinstance(lessons, Catalogue) else load_lessons(lessons)
        for problem in self.lessons.errors:
            log.warning("lesson not loaded: %s", problem)
        viser_loop.install()  # before the server: every connection's buffer is loop-safe
        self.server = viser.ViserServer(
            host=host, port=port, label=t("lab_title", default_language), verbose=verbose
        )
        self.guard = guard.install(self.server)
        self._offline()
        self._builds: collections.deque = collections.deque()
        self._build_ready = threading.Condition()
        self._stopping = False
        self._stopped = threading.Event()
        self._trim_due = 0.0
        self._trimmer: threading.Timer | None = None
        self.builds_skipped = 0  # tabs gone before their panel was built
        self._builder = threading.Thread(target=self._build_loop, name="lab-build", daemon=True)
        self._builder.start()
        self._class_seen: dict[str, tuple] = {}  # class code → (ClassInfo, lesson settings)
        if store is not None:
            threading.Thread(target=self._class_loop, name="lab-classes", daemon=True).start()
        self.server.scene.add_grid("/ground", width=4.0, height=4.0, cell_size=0.1)
        self.server.on_client_connect(self._on_connect)
        self.server.on_client_disconnect(self._on_disconnect)
        if simulate:
            self.classroom.start()

    # ------------------------------------------------------------------ offline
    def _offline(self) -> None:
        server = self.server
        server.gui.configure_theme(show_share_button=False, show_logo=False, control_width="large")
        # viser's own bundled HDRI, sent over the lab's websocket (~30 kB): lighting without
        # any outside request (hdri=None works too, but the arm looks nearly black).
        server.scene.configure_environment_map(hdri="studio", environment_intensity=0.8)
        server.scene.configure_default_lights(enabled=True, cast_shadow=False)
        websock = server._websock_server
        for message in (_messages.ShareUrlRequest, _messages.ShareUrlDisconnect):
            if message in websock._incoming_handlers:
                websock.unregister_handler(message)
        websock.register_handler(_messages.ShareUrlRequest, self._refuse_share)
        server.request_share_url = self._refused_share_url  # shadows the method

    def _refuse_share(self, client_id, message) -> None:
        log.warning("lab: client %s asked for a share URL; refused (the lab is offline)", client_id)

    def _refused_share_url(self, verbose: bool = True) -> None:
        log.warning("lab: request_share_url refused (the lab is offline)")
        return None

    # ------------------------------------------------------------------ address, life
    @property
    def host(self) -> str:
        return self.server.get_host()

    @property
    def port(self) -> int:
        return self.server.get_port()

    @property
    def url(self) -> str:
        """The address to open in a browser."""
        host = "127.0.0.1" if self.host in ("0.0.0.0", "") else self.host
        return f"http://{host}:{self.port}"

    def stop(self) -> None:
        """Stop the classroom and the server (their threads end); every tab is freed."""
        with self._build_ready:
            self._stopping = True
            self._builds.clear()
            self._build_ready.notify_all()
        self._stopped.set()
        if self._trimmer is not None:
            self._trimmer.cancel()
        self.classroom.stop()
        if self.saver is not None:
            self.saver.stop(flush=True)  # what the students did last is written
        with self._lock:
            tabs = list(self._tabs.values())
            self._tabs.clear()
        for s in tabs:
            s.close()
        self.server.stop()

    def __enter__(self) -> Lab:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    # ------------------------------------------------------------------ tabs
    @property
    def tabs(self) -> dict[int, Tab]:
        """A copy of client id → tab, for the tabs connected now."""
        with self._lock:
            return dict(self._tabs)

    def _on_connect(self, client: viser.ClientHandle) -> None:
        watch = self._watched(client.client_id)
        resume = "" if watch is not None else self._resume_code(client.client_id)
        tab = Tab(self, client, resume=resume, watch=watch)
        with self._lock:
            self._tabs[client.client_id] = tab
        # viser runs a client's connect and disconnect callbacks on its thread pool, so a tab
        # that closed at once may have had its disconnect run before it was listed above:
        # viser no longer lists it then, and it is freed here (or it would stay for ever).
        if self.is_gone(client.client_id):
            self._on_disconnect(client)
            return
        with self._build_ready:
            self._builds.append(tab)
            waiting = len(self._builds)
            self._build_ready.notify()
        if waiting > 1:  # a class arriving together: say why the panel is not there yet
            try:
                client.gui.add_markdown(t("lab_waiting", self.default_language, position=waiting))
            except Exception:  # the tab went meanwhile
                log.debug("lab: tab %s gone before its waiting note", client.client_id)

    def _build_loop(self) -> None:
        """A builder thread: the next waiting tab's panel and scene, if the tab is still there."""
        while True:
            with self._build_ready:
                while not self._builds and not self._stopping:
                    self._build_ready.wait()
                if self._stopping:
                    return
                tab = self._builds.popleft()
            if tab.closed or self.is_gone(tab.client_id):
                self.builds_skipped += 1
                continue
            began = time.perf_counter()
            self._build(tab)
            spent = time.perf_counter() - began
            if self._builds:  # rest, so that the class's own updates keep their rate
                self._stopped.wait(min(spent * (1 - BUILD_SHARE) / BUILD_SHARE, 2.0))

    @property
    def panel_every(self) -> int:
        """A running tab's panels (matrices, torque split, inputs, status) are shown on every
        k-th tick: 5 a second, half that while the classroom's thread is overloaded
        (:attr:`app.classroom.Classroom.shedding`): the scene keeps its rate first."""
        return self._panel_every * (2 if self.classroom.shedding else 1)

    @panel_every.setter
    def panel_every(self, every: int) -> None:
        self._panel_every = max(1, int(every))

    def is_gone(self, client_id: int) -> bool:
        """Whether the tab ``client_id`` is no longer connected."""
        return client_id not in self.server.get_clients()

    def _build(self, tab: Tab) -> None:
        client = tab.client
        try:
            tab.start()
        except Exception as e:  # never a traceback in the browser
            if tab.closed:
                return
            log.exception("lab: tab %s could not start", client.client_id)
            reason = str(e) if isinstance(e, ValueError) else ""
            text = t("error", self.default_language, reason=guard.escape_markdown(reason))
            try:
                client.gui.add_markdown(
                    text if reason else t("internal_error", self.default_language)
                )
            except Exception:  # the tab went meanwhile
                log.debug("lab: tab %s gone before its error was shown", client.client_id)

    def _on_disconnect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            tab = self._tabs.pop(client.client_id, None)
        if tab is not None:
            tab.close()
        self._return_memory_soon()

    def _return_memory_soon(self) -> None:
        """Collect and hand freed memory back to the system, once, a little after tabs close
        (debounced: a class leaving together costs one collection)."""
        with self._lock:
            if self._stopping or (self._trimmer is not None and self._trimmer.is_alive()):
                return
            delay = max(1.0, self._trim_due - time.monotonic())
            self._trimmer = threading.Timer(delay, self._return_memory)
            self._trimmer.daemon = True
            self._trimmer.start()

    def _return_memory(self) -> None:
        self._trim_due = time.monotonic() + TRIM_EVERY
        return_memory()

    # ------------------------------------------------------------------ saving
    def _resume_code(self, client_id: int) -> str:
        """The resume code the app's relay gave this tab's websocket (from the browser's
        cookie, header ``X-Dinamica-Resume``), or "" (a direct connection sends none)."""
        if self.store is None:
            return ""
        try:
            connection = self.server._websock_server._live_connections[client_id]
            return str(connection.request.headers.get("X-Dinamica-Resume", ""))[:32]
        except (AttributeError, KeyError):  # viser's internals, or the tab already gone
            return ""

    def _watched(self, client_id: int) -> int | None:
        """The student id a teacher's watch tab is for (header ``X-Dinamica-Watch``, which
        only the app's relay sets, after checking the teacher teaches that student's class),
        or None: an ordinary tab."""
        if self.store is None:
            return None
        try:
            connection = self.server._websock_server._live_connections[client_id]
            text = str(connection.request.headers.get(WATCH_HEADER, ""))[:20]
        except (AttributeError, KeyError):  # viser's internals, or the tab already gone
            return None
        return int(text) if text.isascii() and text.isdigit() else None

    # ------------------------------------------------------------------ the teacher's room
    def class_tabs(self, class_code: str) -> list[Tab]:
        """The connected tabs of the students of class ``class_code`` (no watch tab)."""
        return [
            tab
            for tab in self.tabs.values()
            if tab.watch is None
            and tab.student is not None
            and tab.student.class_code == class_code
        ]

    def live_state(self, student_id: int) -> TabState | None:
        """The state of the student's tab connected here now (its latest, read without its
        lock: a state is immutable), or None."""
        for tab in self.tabs.values():
            student = tab.student
            if tab.watch is None and student is not None and student.id == student_id:
                state = tab.state
                if state is not None:
                    return state
        return None

    def push_step(
        self, class_code: str, lesson: int, step: str | None, *, wait: bool = False
    ) -> int:
        """The teacher's "everyone, look at this": every connected tab of the class opens
        ``lesson`` if needed and is set up as its step ``step`` (None: the lesson itself)
        declares, as the student's own click on it would (:meth:`Tab.push`). Thread-safe (a
        web thread). The tabs are set up by a thread of this call's (a robot switch rebuilds
        a panel: a class of them takes a while), so this returns at once with how many tabs it
        reaches; ``wait=True``: it returns when they are set up, with how many were.

        Raises:
            ValueError: no such lesson (or step) in the lab's catalogue; no tab is changed.
        """
        found = self.lessons.lessons.get(lesson)
        if found is None:
            raise ValueError(f"no lesson {lesson!r} in the lab's catalogue")
        actions.lesson_setup(found, step)  # an unknown step raises here (StateError)
        tabs = self.class_tabs(class_code)
        done: list[bool] = []

        def go() -> None:
            for tab in tabs:
                done.append(tab.push(found, step))

        thread = threading.Thread(target=go, name="lab-push", daemon=True)
        thread.start()
        if not wait:
            return len(tabs)
        thread.join()
        return sum(done)

    def show_banner(self, class_code: str, text: str) -> int:
        """The teacher's short message at the top of every connected tab of the class ("":
        taken down); kept in the store (:meth:`app.store.Store.set_banner`, whose cleaned text
        is shown), so a tab that joins or resumes later shows it too: a caller that stored it
        already may call this as well. Shown escaped (never as markup). Thread-safe; returns how
        many tabs show it.

        Raises:
            StoreError: no such class, or a text the store refuses (nothing is shown then).
        """
        if self.store is not None:
            text = self.store.set_banner(class_code, text).banner
        tabs = self.class_tabs(class_code)
        for tab in tabs:
            tab.show_banner(text)
        return len(tabs)

    def class_changed(self, class_code: str) -> int:
        """The teacher changed class ``class_code`` (its lessons, their order, a lesson opened
        or closed, the banner): its connected tabs show it at once (the chooser, the open
        lesson's note, the banner). Call it after the store's change (a web thread; the class
        watcher would see it within :data:`CLASS_EVERY` s anyway); how many tabs were told.

        Raises:
            StoreError: no such class.
        """
        if self.store is None:
            return 0
        klass = self.store.get_class(class_code)
        settings = self.store.lesson_settings(class_code)
        return self._tell_class(klass, settings)

    def _tell_class(self, klass, settings: dict) -> int:
        self._class_seen[klass.code] = (klass, settings)
        tabs = self.class_tabs(klass.code)
        for tab in tabs:
            tab.class_changed(klass, settings)
        return len(tabs)

    def _class_loop(self) -> None:
        """The class watcher's thread: every :data:`CLASS_EVERY` s, each class with a student
        connected is read from the store (off every tab's lock and the classroom's tick) and
        its tabs are told when it changed."""
        while not self._stopped.wait(CLASS_EVERY):
            codes = {tab.student.class_code for tab in self.tabs.values() if tab.student}
            for code in codes:
                try:
                    klass = self.store.get_class(code)
                    settings = self.store.lesson_settings(code)
                except Exception:  # the database is away: the tabs keep what they know
                    log.warning("lab: class %s could not be read", code, exc_info=True)
                    continue
                if self._class_seen.get(code) != (klass, settings):
                    self._tell_class(klass, settings)
            for code in set(self._class_seen) - codes:
                self._class_seen.pop(code, None)

    def _on_save_status(self, student_id: int, saved: bool, message: str) -> None:
        """The saver's word on a student's saving (its thread): their open tabs say it."""
        for tab in self.tabs.values():
            if tab.student is not None and tab.student.id == student_id:
                tab.save_status(saved, message)

    # ------------------------------------------------------------------ robots, shared
    def robot_names(self) -> list[str]:
        """The robots a tab can choose (the library's, then the installed extras)."""
        return robot_names()

    def robot_info(self, name: str) -> RobotInfo:
        """The library's description of robot ``name`` (read once)."""
        return info(name)

    def robot(self, name: str) -> LoadedRobot:
        """Robot ``name`` loaded once (model, info, URDF visuals), shared by all tabs.

        Raises:
            RobotFileError: unknown robot or unreadable file (a ValueError).
        """
        loaded = self._robots.get(name)
        if loaded is not None:
            return loaded
        with self._lock:
            lock = self._robot_locks.setdefault(name, threading.Lock())
        with lock:
            loaded = self._robots.get(name)
            if loaded is not None:
                return loaded
            if name not in robot_names():
                raise RobotFileError("unknown_robot", robot=name, robots=", ".join(robot_names()))
            data = self.robot_info(name)
            model = base_model(name)  # the same object as every TabState's unedited model
            note = ""
            try:
                visuals = UrdfVisuals.load(data)
            except (RobotFileError, OSError) as e:
                visuals, note = None, str(e)
                log.warning("lab: %s: URDF visuals not loaded (%s); drawing the arm", name, e)
            loaded = LoadedRobot(name, data, model, visuals, note)
            self._robots[name] = loaded
            return loaded


SWITCH_INTERVAL = 0.001  # s
GC_THRESHOLDS = (20_000, 20, 20)


def tune_interpreter() -> None:
    """Settings of the interpreter of a process that serves tabs (call once, before the lab)."""
    import gc
    import sys

    # Many threads share this process's interpreter lock (the classroom's, viser's and uvicorn's
    # event loops, the engine process's result reader); a shorter switch interval than the 5 ms
    # default lets a waiting one in sooner (bench/lab_load.py: the engine's results were late).
    sys.setswitchinterval(SWITCH_INTERVAL)
    # Each tab's update allocates thousands of short-lived messages; with the default
    # threshold (700) the collector ran so often that it cost ~10 % of the updates with 30
    # students (bench/lab_load.py). Collect less often, and never rescan what startup built.
    gc.set_threshold(*GC_THRESHOLDS)


def create_lab(host: str = "127.0.0.1", port: int = 0, **options) -> Lab:
    """Start the lab on ``host:port`` (see :class:`Lab`); stop it with ``lab.stop()``."""
    return Lab(host, port, **options)
