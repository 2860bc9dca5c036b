"""One browser tab's session: its own robot copy, state, edits, language, GUI and scene.

A :class:`Session` owns no thread. viser runs its GUI callbacks on a thread pool; every
callback takes the session's lock, changes the session's state, redraws what depends on it
and never lets an exception out (an engine ``ValueError`` becomes a message in the panel,
anything else a generic message and a log line on the server — never a traceback in the
browser).

State (read with :meth:`Session.state`):

- ``model``: the session's :class:`~app.dynamics.RobotModel`, immutable; an inertia edit is
  ``model.replace_body(...)`` → a new model for this session only;
- ``q``, ``qd``: θ and θ̇, (n,) arrays, replaced (never mutated in place);
- ``version``: counts the student's own changes of state (joints, poses, edits, robot), so a
  central stepper can tell whether its result is stale (see :meth:`Session.apply_state`).

The GUI is a function of the state and the language: switching the language or the robot
rebuilds the whole panel (:meth:`Session.build_gui`). Inputs are read as a whole (all sliders
at once), so a value lost in viser's 50 ms throttle only delays, never corrupts, the state.
"""

from __future__ import annotations

import dataclasses
import functools
import logging
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
import viser

from app.dynamics import (
    RobotModel,
    box_inertia,
    cylinder_inertia,
    rod_inertia,
    sphere_inertia,
)
from app.dynamics.inertia import rotate_inertia
from app.dynamics.library import pose_vector
from app.engine_messages import in_language

from .analysis import AnalysisPanels
from .closed_panel import ClosedChainPanel
from .guard import escape_markdown
from app.i18n import LANGUAGE_NAMES, LANGUAGES, t
from .lesson_panel import LessonPanel, setup_summary
from .panels import LiveMatrices, link_info_html, live_matrices, matrices_html
from .rnea_steps import RneaStepper
from .scene import RobotScene, set_camera
from .sim_settings import slider_values
from .simulation import Simulation
from .uses_panel import RecursionUsesPanel

if TYPE_CHECKING:
    from .server import Lab, LoadedRobot

log = logging.getLogger(__name__)

C_FORMS = ("slides", "christoffel")
SHAPES = ("keep", "box", "cylinder", "sphere", "rod", "tensor")


@dataclasses.dataclass(frozen=True)
class SessionState:
    """A snapshot of what a central stepper needs from one session.

    Attributes:
        robot: the robot's library name (sessions of one robot can be stacked).
        model: the session's model (with its edits), immutable.
        q, qd: (n,) θ and θ̇.
        version: the session's change counter when the snapshot was taken.
    """

    robot: str
    model: RobotModel
    q: np.ndarray
    qd: np.ndarray
    version: int


@dataclasses.dataclass
class Controls:
    """The handles of one session's panel (rebuilt with the panel; tests drive them)."""

    language: Any = None
    robot: Any = None
    status: Any = None
    show_frames: Any = None
    show_inertia: Any = None
    sliders: list = dataclasses.field(default_factory=list)
    velocities: list = dataclasses.field(default_factory=list)
    home: Any = None
    poses: dict = dataclasses.field(default_factory=dict)
    zero_velocity: Any = None
    show_ee: Any = None
    ee_info: Any = None
    analysis_live: Any = None
    c_form: Any = None
    matrices: Any = None
    link: Any = None
    mass: Any = None
    com: Any = None
    shape: Any = None
    box: Any = None
    radius: Any = None
    height: Any = None
    length: Any = None
    rpy: Any = None
    tensor_diag: Any = None
    tensor_products: Any = None
    apply: Any = None
    reset_link: Any = None
    reset_all: Any = None
    editor_status: Any = None
    link_info: Any = None
    warnings: Any = None


def joint_limits(model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """Slider limits: the model's joint limits; ±π for an unbounded revolute joint, ±1 m for
    an unbounded prismatic one."""
    lower = np.array(model.q_lower, dtype=float)
    upper = np.array(model.q_upper, dtype=float)
    default = np.where(np.asarray(model.revolute) > 0, np.pi, 1.0)
    lower = np.where(np.isfinite(lower), lower, -default)
    upper = np.where(np.isfinite(upper), upper, default)
    return lower, upper


def rpy_matrix(rpy) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) for (roll, pitch, yaw) in radians (URDF's convention)."""
    r, p, y = (float(a) for a in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def shape_defaults(mass: float, I_c: np.ndarray) -> dict[str, Any]:
    """Box, cylinder and sphere sizes that roughly reproduce I_c's diagonal (editor defaults)."""
    m = max(float(mass), 1e-9)
    d = np.clip(np.diag(np.asarray(I_c, dtype=float)), 1e-12, None)
    s = d.sum()
    box = np.sqrt(np.clip(6.0 * (s - 2.0 * d) / m, 1e-6, None))  # l_x² = 6(I_y + I_z − I_x)/m
    r = float(np.sqrt(2.0 * d[2] / m))
    h2 = 12.0 * 0.5 * (d[0] + d[1]) / m - 3.0 * r**2
    return {
        "box": tuple(float(x) for x in box),
        "radius": max(r, 1e-3),
        "height": float(np.sqrt(max(h2, 1e-6))),
        "sphere": float(np.sqrt(2.5 * s / 3.0 / m)),
        "rod": float(np.sqrt(12.0 * max(d[0], d[1]) / m)),  # I = m l²/12 about x, y
    }


def _rounded(x: float, digits: int = 9) -> float:
    return float(np.round(float(x), digits))


class Session:
    """One tab's lab (see the module docstring). Created and freed by :class:`~app.lab.Lab`.

    Args:
        lab: the lab (robot cache, default robot and language).
        client: the tab's viser client handle; everything is added to ``client.gui`` and
            ``client.scene``.
    """

    def __init__(self, lab: Lab, client: viser.ClientHandle):
        self.lab = lab
        self.client = client
        self.client_id: int = client.client_id
        self.lang: str = lab.default_language
        self.c_form = "slides"
        self.show_frames = True
        self.show_inertia = False
        self.show_ee = False
        self.editor_link = 0
        self.editor_shape = "keep"
        self.shapes: dict[int, tuple] = {}  # link → (shape, sizes, R): the solids drawn
        self.version = 0
        self.closed = False
        self.status = ""
        self.editor_status = ""
        self.controls = Controls()
        self.scene: RobotScene | None = None
        self.matrices: LiveMatrices | None = None
        self._lock = threading.RLock()
        self._syncing = False
        self._status_is_error = False
        self.robot = ""
        self.loaded: LoadedRobot | None = None
        self.base_model: RobotModel | None = None
        self.model: RobotModel | None = None
        self.q = np.zeros(0)
        self.qd = np.zeros(0)
        self._shown_q = np.zeros(0)  # what the joint inputs show (see _on_joints)
        self._shown_qd = np.zeros(0)
        self.sim = Simulation(self)
        self.lessons = LessonPanel(self, lab.lessons)
        self.rnea_steps = RneaStepper(self)
        self.analysis = AnalysisPanels(self)
        self.closed_panel = ClosedChainPanel(self)
        self.uses_panel = RecursionUsesPanel(self)
        self.analysis_live = False  # refresh the Recursion tab's panels while running (1/s)

    # ================================================================ life cycle
    def start(self, robot: str | None = None) -> None:
        """Load the first robot and build the panel and the scene (once, after connect)."""
        with self._lock:
            if self.closed or self.robot:  # closed, or already built (e.g. by a robot switch)
                return
            self._set_robot(robot or self.lab.default_robot)
            if self.lab.is_gone(self.client_id):  # the tab left meanwhile: build nothing more
                return
            self._build_scene(reset_camera=True)
            if self.lab.is_gone(self.client_id):
                return
            self.build_gui()

    def close(self) -> None:
        """Free the session (the tab is gone): later callbacks do nothing."""
        with self._lock:
            self.closed = True
            self.sim.detach()
            self.scene = None
            self.controls = Controls()
            self.matrices = None

    # ================================================================ the stepper's hook
    def state(self) -> SessionState:
        """A consistent snapshot of robot, model, θ, θ̇ and version (for a central stepper)."""
        with self._lock:
            return SessionState(self.robot, self.model, self.q, self.qd, self.version)

    def apply_state(self, q, qd, version: int) -> bool:
        """Set θ, θ̇ computed from the snapshot of ``version`` and redraw; False if stale.

        The result of a stepper is dropped when the student changed something since the
        snapshot (the version moved on) or the tab is closed. Inputs are set from here; their
        callbacks see the value they already hold and do nothing.
        """
        with self._lock:
            if self.closed or version != self.version:
                return False
            q = np.array(q, dtype=float)
            qd = np.array(qd, dtype=float)
            if q.shape != self.q.shape or qd.shape != self.qd.shape:
                return False
            self.q, self.qd = q, qd
            self.sim.state_set()
            self._sync_joint_inputs()
            self._draw(pose=True)
            return True

    # ================================================================ callbacks
    def _guarded(self, fn: Callable[..., None]) -> Callable[[Any], None]:
        """A GUI callback: under the session lock, no-op once closed, errors as messages."""

        @functools.wraps(fn)
        def callback(event: Any = None) -> None:
            with self._lock:
                if self.closed:
                    return
                try:
                    fn()
                except ValueError as e:  # the engine's errors (InertiaError, StateError, ...)
                    self._set_status(t("error", self.lang, reason=str(e)), error=True)
                except Exception:
                    log.exception("lab session %s: callback %s failed", self.client_id, fn)
                    self._set_status(t("internal_error", self.lang), error=True)
                else:
                    if self._status_is_error:  # the error is over: say so
                        self._set_status(
                            t("status_ready", self.lang, title=self._title(self.robot))
                        )

        return callback

    def _set_status(self, text: str, error: bool = False) -> None:
        self.status = text
        self._status_is_error = error
        if self.controls.status is not None:
            self.controls.status.content = text

    def _set_editor_status(self, text: str) -> None:
        self.editor_status = text
        if self.controls.editor_status is not None:
            self.controls.editor_status.content = text

    # ---------------------------------------------------------------- robot and language
    def _set_robot(self, name: str) -> None:
        loaded = self.lab.robot(name)  # raises RobotFileError (a ValueError) if unknown
        self.robot = name
        self.loaded = loaded
        self.base_model = loaded.model
        self.model = loaded.model
        self.q = np.clip(pose_vector(loaded.model, loaded.info.home), *joint_limits(loaded.model))
        self.qd = np.zeros(loaded.model.n)
        self.editor_link = 0
        self.editor_shape = "keep"
        self.shapes = {}
        self.version += 1
        self.status = t("status_ready", self.lang, title=self._title(name))
        self._status_is_error = False
        self.editor_status = ""
        self.sim.attach()

    def switch_robot(self, name: str) -> None:
        """Load robot ``name`` (home pose, no edits) and rebuild this tab's scene and panel."""
        with self._lock:
            if self.closed or name == self.robot:
                return
            self._set_robot(name)
            self._build_scene(reset_camera=True)
            self.build_gui()

    def set_language(self, lang: str) -> None:
        """Show every label, message and title in ``lang`` ("pt" or "en")."""
        if lang not in LANGUAGES:
            raise ValueError(f"language must be one of {LANGUAGES}, got {lang!r}")
        with self._lock:
            if self.closed or lang == self.lang:
                return
            self.lang = lang
            self.status = t("status_ready", lang, title=self._title(self.robot))
            self._status_is_error = False
            self.editor_status = ""
            self.sim.language_changed()
            self.build_gui()

    def _title(self, name: str) -> str:
        title = self.lab.robot_info(name).title
        return title.get(self.lang) or title.get("en") or name

    def _robot_titles(self) -> dict[str, str]:
        """Dropdown option → robot name (titles in this language; unique)."""
        out: dict[str, str] = {}
        for name in self.lab.robot_names():
            title = self._title(name)
            out[title if title not in out else f"{title} ({name})"] = name
        return out

    # ---------------------------------------------------------------- scene
    def _build_scene(self, reset_camera: bool) -> None:
        if self.scene is not None:
            self.scene.remove()
            self.scene = None
        options = {"show_frames": self.show_frames, "show_inertia": self.show_inertia}
        try:
            self.scene = RobotScene(self.client, self.model, self.q, self.loaded.visuals, **options)
        except Exception:
            if self.loaded.visuals is None:
                raise
            # URDF visuals that viser cannot show: draw the arm from the model instead.
            log.exception("lab: URDF visuals of %s failed; drawing the arm", self.robot)
            self.client.scene.remove_by_name(RobotScene.ROOT)
            self.scene = RobotScene(self.client, self.model, self.q, None, **options)
        if reset_camera:
            try:
                set_camera(self.client, self.model, self.loaded.info.view, self.q)
            except (ValueError, AssertionError):  # camera not reported yet by this client
                log.debug("lab session %s: camera not set", self.client_id)

    # ---------------------------------------------------------------- drawing
    def _draw(
        self, pose: bool = False, inertia: bool = False, matrices: LiveMatrices | None = None
    ) -> None:
        """Recompute the matrices panel (unless given); repose / reshape the scene if asked."""
        if self.scene is not None:
            if inertia:
                self.scene.update_inertia(self.model)
                self.scene.show_solids(self.model, self.shapes)
            if pose:
                self.scene.update_pose(self.model, self.q)
                if self.show_ee:
                    self.update_ee_ellipsoid()
        if matrices is None:
            matrices = live_matrices(self.sim.model, self.q, self.qd, self.c_form)
        self.matrices = matrices
        if self.controls.matrices is not None:
            self.controls.matrices.content = matrices_html(self.matrices, self.model, self.lang)
        if not self.sim.running:
            self.refresh_analysis()
            self.closed_panel.refresh()

    def refresh_analysis(self) -> None:
        """The Recursion tab's live folders at the current state (τ: the simulation's, when
        its last tick is at this state; 0 otherwise)."""
        if self.controls.analysis_live is None:
            return
        model, tick = self.sim.model, self.sim.tick
        tau = np.zeros(model.n)
        if tick is not None and tick.tau is not None and np.array_equal(tick.q, self.q):
            tau = np.array(tick.tau, dtype=float)
        settings = self.sim.settings
        f_ext = None if settings is None else settings.f_ext
        self.analysis.refresh(model, self.q, self.qd, tau, f_ext)
        self.uses_panel.refresh()

    def _on_analysis_live(self) -> None:
        self.analysis_live = bool(self.controls.analysis_live.value)
        self.refresh_analysis()

    def _slider_values(self) -> np.ndarray:
        return slider_values(self.q, *joint_limits(self.model), self.sim._wrap)

    def _sync_joint_inputs(
        self, respect_holds: bool = False, angles: bool = True, velocities: bool = True
    ) -> None:
        """Show θ (``angles``), θ̇ (``velocities``) in the inputs; their callbacks (run here,
        synchronously) are ignored.

        θ outside a slider's range shows wrapped (unbounded revolute joints) or clamped; with
        ``respect_holds`` (a running simulation's tick) the inputs the student touched in the
        last :data:`~app.lab.simulation.HOLD_SECONDS` are left alone.
        """
        shown_q, shown_qd = self._slider_values(), np.array(self.qd, dtype=float)
        if respect_holds:
            now = time.monotonic()
            shown_q = np.where(self.sim.held_q > now, self._shown_q, shown_q)
            shown_qd = np.where(self.sim.held_qd > now, self._shown_qd, shown_qd)
        if not angles:
            shown_q = self._shown_q
        if not velocities:
            shown_qd = self._shown_qd
        self._syncing = True
        try:
            if angles:
                for handle, v in zip(self.controls.sliders, shown_q.tolist(), strict=False):
                    handle.value = v
            if velocities:
                for handle, v in zip(self.controls.velocities, shown_qd.tolist(), strict=False):
                    handle.value = v
        finally:
            self._syncing = False
        self._shown_q, self._shown_qd = shown_q, shown_qd

    # ================================================================ the panel
    def build_gui(self) -> None:
        """(Re)build this tab's whole panel in the session's language from its state."""
        with self._lock:
            if self.closed:
                return
            gui = self.client.gui
            gui.reset()
            self.controls = c = Controls()
            lang = self.lang
            info = self.loaded.info
            model = self.model

            gui.add_markdown(f"**{t('lab_title', lang)}** — {t('intro', lang)}")
            c.language = gui.add_dropdown(
                t("language", lang),
                [LANGUAGE_NAMES[code] for code in LANGUAGES],
                initial_value=LANGUAGE_NAMES[lang],
            )
            c.language.on_update(self._guarded(self._on_language))
            titles = self._robot_titles()
            current = next(k for k, v in titles.items() if v == self.robot)
            c.robot = gui.add_dropdown(
                t("robot", lang), list(titles), initial_value=current, hint=t("robot_hint", lang)
            )
            c.robot.on_update(self._guarded(self._on_robot))
            description = info.description.get(lang) or ""
            view_note = t("view_planar" if info.view == "planar" else "view_spatial", lang)
            gui.add_markdown(f"{description}\n\n*{view_note}*")
            c.status = gui.add_markdown(self.status)

            with gui.add_folder(t("folder_view", lang)):
                c.show_frames = gui.add_checkbox(
                    t("show_frames", lang), self.show_frames, hint=t("show_frames_hint", lang)
                )
                c.show_frames.on_update(self._guarded(self._on_toggles))
                c.show_inertia = gui.add_checkbox(
                    t("show_inertia", lang), self.show_inertia, hint=t("show_inertia_hint", lang)
                )
                c.show_inertia.on_update(self._guarded(self._on_toggles))
                c.show_ee = gui.add_checkbox(
                    t("show_ee", lang), self.show_ee, hint=t("show_ee_hint", lang)
                )
                c.show_ee.on_update(self._guarded(self._on_toggles))
                c.ee_info = gui.add_markdown("")

            self._build_joints(gui, c, lang, model, info)
            self.sim.h = type(self.sim.h)()
            self.sim.build_controls(gui)

            # The matrices and plots in their own window docked on the left, beside the scene,
            # so they stay in sight while the joints (main panel, right) move.
            matrices_panel = gui.add_panel()
            # The lesson tab comes first while a lesson is open (a rebuilt panel, e.g. after
            # the lesson switched the robot, opens on its first tab), last otherwise.
            lesson_first = self.lessons.state.lesson is not None
            if lesson_first:
                self._build_lesson_tab(gui, matrices_panel, lang)
            with matrices_panel.add_tab(t("folder_matrices", lang)):
                forms = {t(f"form_{f}", lang): f for f in C_FORMS}
                c.c_form = gui.add_dropdown(
                    t("c_form", lang),
                    list(forms),
                    initial_value=t(f"form_{self.c_form}", lang),
                    hint=t("c_form_hint", lang),
                )
                c.c_form.on_update(self._guarded(self._on_c_form))
                c.matrices = gui.add_html("")
                self.sim.build_split(gui)
            self.sim.h.plots_tab = matrices_panel.add_tab(t("folder_plots", lang))
            with self.sim.h.plots_tab:
                self.sim.build_plots(gui)
            with matrices_panel.add_tab(t("folder_recursion", lang)):
                self.rnea_steps.build(gui, lang)
                self.closed_panel.build(gui, lang)
                self.uses_panel.build(gui, lang)
                c.analysis_live = gui.add_checkbox(
                    t("analysis_live", lang), self.analysis_live, hint=t("analysis_live_hint", lang)
                )
                c.analysis_live.on_update(self._guarded(self._on_analysis_live))
                self.analysis.build(gui, lang)
            if not lesson_first:
                self._build_lesson_tab(gui, matrices_panel, lang)
            matrices_panel.dock_left()
            matrices_panel.set_width(430)

            self._build_editor(gui, c, lang, model)

            notes = [*model.warnings, *filter(None, [self.loaded.visuals_note])]
            if notes:
                with gui.add_folder(t("model_warnings", lang), expand_by_default=False):
                    # Names in these notes come from the robot's files: shown literally.
                    c.warnings = gui.add_markdown(
                        "\n".join(f"- {escape_markdown(w)}" for w in notes)
                    )
            self._draw()

    def _build_lesson_tab(self, gui, panel, lang: str) -> None:
        tab = panel.add_tab(t("folder_lesson", lang))
        with tab:
            self.lessons.build(gui, tab)

    def _build_joints(self, gui, c: Controls, lang: str, model: RobotModel, info) -> None:
        lower, upper = joint_limits(model)
        self._shown_q, self._shown_qd = self._slider_values(), np.array(self.qd, dtype=float)
        with gui.add_folder(t("folder_joints", lang)):
            for i, joint in enumerate(model.joint_names):
                unit = "rad" if model.joint_type[i] == "revolute" else "m"
                slider = gui.add_slider(
                    t("theta_label", lang, i=i + 1, joint=joint, unit=unit),
                    min=float(np.floor(lower[i] * 1e6) / 1e6),
                    max=float(np.ceil(upper[i] * 1e6) / 1e6),
                    step=0.001,
                    initial_value=float(self._shown_q[i]),
                    hint=t(
                        "theta_hint",
                        lang,
                        joint=joint,
                        lower=f"{lower[i]:.4g}",
                        upper=f"{upper[i]:.4g}",
                        unit=unit,
                    ),
                )
                slider.on_update(self._guarded(self._on_joints))
                c.sliders.append(slider)
            for i, joint in enumerate(model.joint_names):
                unit = "rad" if model.joint_type[i] == "revolute" else "m"
                number = gui.add_number(
                    t("theta_dot_label", lang, i=i + 1, joint=joint, unit=unit),
                    float(self.qd[i]),
                    step=0.01,
                    hint=t("theta_dot_hint", lang, joint=joint),
                )
                number.on_update(self._guarded(self._on_joints))
                c.velocities.append(number)
            c.home = gui.add_button(t("home", lang))
            c.home.on_click(self._guarded(functools.partial(self._on_pose, None)))
            for name in info.poses:
                button = gui.add_button(t("pose", lang, name=name))
                button.on_click(self._guarded(functools.partial(self._on_pose, name)))
                c.poses[name] = button
            c.zero_velocity = gui.add_button(t("zero_velocity", lang))
            c.zero_velocity.on_click(self._guarded(self._on_zero_velocity))

    def _build_editor(self, gui, c: Controls, lang: str, model: RobotModel) -> None:
        with gui.add_folder(t("folder_inertia", lang)):
            c.link = gui.add_dropdown(
                t("link", lang),
                list(model.link_names),
                initial_value=model.link_names[self.editor_link],
            )
            c.link.on_update(self._guarded(self._on_link))
            c.mass = gui.add_number(t("mass", lang), 1.0, step=0.001)
            c.com = gui.add_vector3(
                t("com", lang), (0.0, 0.0, 0.0), step=0.0001, hint=t("com_hint", lang)
            )
            shapes = {t(f"shape_{s}", lang): s for s in SHAPES}
            c.shape = gui.add_dropdown(
                t("shape", lang),
                list(shapes),
                initial_value=t(f"shape_{self.editor_shape}", lang),
                hint=t("shape_hint", lang),
            )
            c.shape.on_update(self._guarded(self._on_shape))
            c.box = gui.add_vector3(
                t("box_size", lang), (0.1, 0.1, 0.1), step=0.001, hint=t("box_size_hint", lang)
            )
            c.radius = gui.add_number(t("radius", lang), 0.05, step=0.001)
            c.height = gui.add_number(t("height", lang), 0.1, step=0.001)
            c.length = gui.add_number(t("rod_length", lang), 0.3, step=0.001)
            c.rpy = gui.add_vector3(
                t("shape_rpy", lang), (0.0, 0.0, 0.0), step=1.0, hint=t("shape_rpy_hint", lang)
            )
            c.tensor_diag = gui.add_vector3(
                t("tensor_diag", lang), (0.0, 0.0, 0.0), step=1e-6, hint=t("tensor_hint", lang)
            )
            c.tensor_products = gui.add_vector3(
                t("tensor_products", lang), (0.0, 0.0, 0.0), step=1e-6, hint=t("tensor_hint", lang)
            )
            c.apply = gui.add_button(t("apply", lang))
            c.apply.on_click(self._guarded(self._on_apply))
            c.editor_status = gui.add_markdown(self.editor_status)
            c.reset_link = gui.add_button(t("reset_link", lang))
            c.reset_link.on_click(self._guarded(self._on_reset_link))
            c.reset_all = gui.add_button(t("reset_all", lang))
            c.reset_all.on_click(self._guarded(self._on_reset_all))
            c.link_info = gui.add_html("")
        self._fill_editor()

    def _fill_editor(self) -> None:
        """Show link ``editor_link``'s current values in the editor (and its info panel)."""
        c, model, i = self.controls, self.model, self.editor_link
        if c.mass is None:
            return
        m = float(model.mass[i])
        I_c = np.asarray(model.inertia[i], dtype=float)
        c.mass.value = _rounded(m)
        c.com.value = tuple(_rounded(x) for x in model.com[i])
        c.tensor_diag.value = tuple(_rounded(x, 12) for x in np.diag(I_c))
        c.tensor_products.value = tuple(_rounded(x, 12) for x in (I_c[0, 1], I_c[0, 2], I_c[1, 2]))
        sizes = shape_defaults(m, I_c)
        c.box.value = tuple(_rounded(x, 6) for x in sizes["box"])
        if self.editor_shape == "sphere":
            c.radius.value = _rounded(sizes["sphere"], 6)
        else:
            c.radius.value = _rounded(sizes["radius"], 6)
        c.height.value = _rounded(sizes["height"], 6)
        c.length.value = _rounded(sizes["rod"], 6)
        drawn = self.shapes.get(i)
        c.rpy.value = (0.0, 0.0, 0.0) if drawn is None else drawn[3]
        self._show_shape_inputs()
        c.link_info.content = link_info_html(model, i, self.lang)

    def _show_shape_inputs(self) -> None:
        c, s = self.controls, self.editor_shape
        c.box.visible = s == "box"
        c.radius.visible = s in ("cylinder", "sphere")
        c.height.visible = s == "cylinder"
        c.length.visible = s == "rod"
        c.rpy.visible = s in ("box", "cylinder", "rod")
        c.tensor_diag.visible = s == "tensor"
        c.tensor_products.visible = s == "tensor"

    # ---------------------------------------------------------------- callback bodies
    def _on_language(self) -> None:
        chosen = self.controls.language.value
        code = next(k for k, v in LANGUAGE_NAMES.items() if v == chosen)
        self.set_language(code)

    def _on_robot(self) -> None:
        titles = self._robot_titles()
        name = titles.get(self.controls.robot.value)
        if name is None or name == self.robot:
            return
        try:
            self.switch_robot(name)
        except ValueError:  # the robot did not load: show the one still in use
            current = next(k for k, v in titles.items() if v == self.robot)
            if self.controls.robot is not None:
                self.controls.robot.value = current
            raise

    def _on_toggles(self) -> None:
        self.show_frames = bool(self.controls.show_frames.value)
        self.show_inertia = bool(self.controls.show_inertia.value)
        self.show_ee = bool(self.controls.show_ee.value)
        if self.scene is not None:
            self.scene.show(frames=self.show_frames, inertia=self.show_inertia)
        self.update_ee_ellipsoid()

    def update_ee_ellipsoid(self) -> None:
        """Draw (or hide) the end-effector inertia ellipsoid at the current θ (lesson 15)."""
        c = self.controls
        if self.scene is None or c.ee_info is None:
            return
        if not self.show_ee:
            self.scene.show_ee_ellipsoid(None, None, None)
            c.ee_info.content = ""
            return
        from app.dynamics import frame_pose
        from app.dynamics.operational import operational_space

        model, lang = self.sim.model, self.lang
        task = "full" if model.n == 6 else "planar"
        rows = 6 if task == "full" else 3
        if model.n != rows:
            self.scene.show_ee_ellipsoid(None, None, None)
            c.ee_info.content = t("ee_not_square", lang, m=rows, n=model.n)
            return
        try:
            ops = operational_space(model, self.q, np.zeros(model.n), task)
        except ValueError as e:
            self.scene.show_ee_ellipsoid(None, None, None)
            c.ee_info.content = t("ee_unavailable", lang, reason=in_language(str(e), lang))
            return
        ell = ops.ellipsoid
        axes = np.asarray(ell.axes_world, dtype=float)
        semi = np.sqrt(np.asarray(ell.effective_mass, dtype=float))
        # Drawn at 0.3 robot sizes for the largest semi-axis; a planar task's normal thin.
        size = (
            0.3 * self.scene.size / max(float(np.max(semi[np.isfinite(semi)], initial=1e-9)), 1e-9)
        )
        semi_drawn = np.minimum(semi * size, 3 * self.scene.size)
        if axes.shape[1] == 2:
            normal = np.cross(axes[:, 0], axes[:, 1])
            axes = np.column_stack([axes, normal])
            semi_drawn = np.append(semi_drawn, 0.01 * self.scene.size)
        if np.linalg.det(axes) < 0:
            axes[:, -1] *= -1
        self.scene.show_ee_ellipsoid(frame_pose(model, self.q)[:3, 3], semi_drawn, axes)
        masses = ", ".join(f"{m:.4g}" for m in ell.effective_mass)
        cond = f"{ops.cond:.3g}"
        text = t("ee_masses", lang, masses=masses, cond=cond)
        if ops.near_singular:
            text += "\n\n" + t("ee_singular", lang, cond=cond)
        c.ee_info.content = text

    def _on_joints(self) -> None:
        """A joint input changed: the inputs whose value differs from what they showed are the
        student's (the latest values win); the other joints keep θ, θ̇ (which may have moved on
        in a running simulation, or lie outside a slider's range).

        While the simulation runs, a moved slider holds its joint: θ̇ᵢ = 0 there (see
        :mod:`app.lab.simulation`)."""
        if self._syncing:
            return
        c = self.controls
        q_in = np.array([float(s.value) for s in c.sliders])
        qd_in = np.array([float(v.value) for v in c.velocities])
        if q_in.shape != self.q.shape or qd_in.shape != self.qd.shape:
            return  # a callback of a panel being rebuilt
        if self._shown_q.shape != q_in.shape:
            self._shown_q, self._shown_qd = self._slider_values(), np.array(self.qd)
        held_q = q_in != self._shown_q
        held_qd = (qd_in != self._shown_qd) & ~(np.isnan(qd_in) & np.isnan(self._shown_qd))
        if not held_q.any() and not held_qd.any():
            return
        q = np.where(held_q, q_in, self.q)
        qd = np.where(held_qd, qd_in, self.qd)
        if self.sim.running:
            qd = np.where(held_q & ~held_qd, 0.0, qd)
        try:  # a state the engine refuses (NaN, inf) changes nothing
            matrices = live_matrices(self.sim.model, q, qd, self.c_form)
        except ValueError:
            self._sync_joint_inputs()
            raise
        moved = not np.array_equal(q, self.q)
        self.q, self.qd = q, qd
        self._shown_q, self._shown_qd = q_in, qd_in
        self.version += 1
        self.sim.state_set(held_q=held_q, held_qd=held_qd)
        self._draw(pose=moved, matrices=matrices)

    def _on_pose(self, name: str | None) -> None:
        info = self.loaded.info
        pose = info.home if name is None else info.poses[name]
        self.q = np.clip(pose_vector(self.model, pose), *joint_limits(self.model))
        if self.sim.running:
            self.qd = np.zeros(self.model.n)  # a pose while running: held there, at rest
        self.version += 1
        self.sim.state_set()
        self._sync_joint_inputs()
        self._draw(pose=True)

    def apply_setup(self, robot: str, setup: dict) -> None:
        """Set the lab up as a lesson declares (``lessons/README.md``: robot, q, qd, c_form,
        controller and gains, gravity, friction, rotor, play); the panel's own inputs are set,
        so every change goes through the callbacks a student's clicks go through."""
        with self._lock:
            if self.closed:
                return
            if robot != self.robot:
                self.switch_robot(robot)
            sim, lang, n = self.sim, self.lang, self.model.n
            if sim.running:
                sim.pause()
            self.rnea_steps.reset()  # its frozen state is not the lesson's
            h = sim.h
            for key, handle, prefix in (
                ("integrator", h.integrator, "integrator_"),
                ("fd_method", h.fd_method, "fd_"),
            ):
                if key in setup and handle is not None:
                    handle.value = t(f"{prefix}{setup[key]}", lang)
            if "dt" in setup and h.dt is not None:
                h.dt.value = float(setup["dt"])
            if "model_error" in setup and h.model_error is not None:
                h.model_error.value = float(setup["model_error"])
            for key, handle, prefix in (
                ("drift_correction", h.drift_correction, "drift_correction_"),
                ("load", h.load, "load_"),
            ):
                if key in setup and handle is not None:
                    handle.value = t(f"{prefix}{setup[key]}", lang)
            live = {"aba", "spatial", "operational"} & set(setup.get("panels", ()))
            if live and self.controls.analysis_live is not None:
                self.controls.analysis_live.value = True
            if "show_ee" in setup and self.controls.show_ee is not None:
                self.controls.show_ee.value = bool(setup["show_ee"])
            if "force" in setup and h.force_on is not None:
                if setup["force"] is None:
                    h.force_on.value = False
                else:
                    h.force.value = tuple(float(x) for x in setup["force"])
                    h.force_on.value = True
            if "controller" in setup and h.controller is not None:
                h.controller.value = t(f"controller_{setup['controller']}", lang)
            gains = setup.get("gains", {}) or {}
            kind = setup.get("controller")
            targets = {
                "damping": {"K_d": h.kd_damping},
                "pd_gravity": {"K_p": h.kp_pd, "K_d": h.kd_pd},
                "computed_torque": {"K_p": h.kp_ct, "K_d": h.kd_ct},
            }.get(kind, {})
            for name, value in gains.items():
                if targets.get(name) is not None:
                    targets[name].value = float(value)
            for key in ("gravity", "friction", "rotor"):
                handle = getattr(h, key, None)
                if key in setup and handle is not None:
                    handle.value = bool(setup[key])
            if "c_form" in setup and self.controls.c_form is not None:
                self.controls.c_form.value = t(f"form_{setup['c_form']}", lang)
            if "q" in setup or "qd" in setup:
                q = np.array(setup.get("q", self.q), dtype=float)
                qd = np.array(setup.get("qd", np.zeros(n) if "q" in setup else self.qd), float)
                if q.shape != (n,) or qd.shape != (n,):
                    self._set_status(
                        t("refused", lang, reason=f"θ, θ̇ need {n} entries for {self.robot}"),
                        error=True,
                    )
                    return
                self.q, self.qd = q, qd
                self.version += 1
                sim.state_set()
                self._sync_joint_inputs()
                self._draw(pose=True)
            if setup.get("play"):
                sim.play()
            self._set_status(t("lesson_setup_done", lang, what=setup_summary(setup, lang) or "—"))

    def _on_zero_velocity(self) -> None:
        self.qd = np.zeros(self.model.n)
        self.version += 1
        self.sim.state_set()
        self._sync_joint_inputs()
        self._draw()

    def _on_c_form(self) -> None:
        chosen = self.controls.c_form.value
        self.c_form = next(f for f in C_FORMS if t(f"form_{f}", self.lang) == chosen)
        self._draw()
        self.sim.c_form_changed()

    def _on_link(self) -> None:
        self.editor_link = self.model.link_names.index(self.controls.link.value)
        self._set_editor_status("")
        self._fill_editor()

    def _on_shape(self) -> None:
        chosen = self.controls.shape.value
        self.editor_shape = next(s for s in SHAPES if t(f"shape_{s}", self.lang) == chosen)
        self._show_shape_inputs()  # the values typed so far stay

    def _editor_inertia(self, mass: float) -> tuple[np.ndarray | None, tuple | None]:
        """(I_c, solid) from the editor's inputs: I_c about C_i in frame i's axes (None: keep
        the current tensor) and the solid to draw, (shape, sizes, R, rpy) or None.

        A box, cylinder or rod is oriented by roll, pitch, yaw (degrees, about frame i's
        x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll)); its tensor is I_c = R I_shape Rᵀ."""
        c, s = self.controls, self.editor_shape
        who = f"link '{self.model.link_names[self.editor_link]}'"
        rpy = tuple(float(x) for x in c.rpy.value)
        R = rpy_matrix(np.radians(rpy))
        if s == "box":
            sizes = tuple(float(x) for x in c.box.value)
            return rotate_inertia(box_inertia(mass, *sizes, name=who), R), (s, sizes, R, rpy)
        if s == "cylinder":
            sizes = (float(c.radius.value), float(c.height.value))
            I_shape = cylinder_inertia(mass, *sizes, name=who)
            return rotate_inertia(I_shape, R), (s, sizes, R, rpy)
        if s == "rod":
            sizes = (float(c.length.value),)
            return rotate_inertia(rod_inertia(mass, *sizes, name=who), R), (s, sizes, R, rpy)
        if s == "sphere":
            sizes = (float(c.radius.value),)
            return sphere_inertia(mass, *sizes, name=who), (s, sizes, np.eye(3), rpy)
        if s == "tensor":
            ixx, iyy, izz = c.tensor_diag.value
            ixy, ixz, iyz = c.tensor_products.value
            I_c = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float)
            # The tensor as the editor showed it: kept (a mass-only edit of a link whose
            # published tensor is not physical, as the Puma 560's link 3, is allowed).
            if np.allclose(I_c, self.model.inertia[self.editor_link], rtol=1e-9, atol=1e-15):
                return None, None
            return I_c, None
        return None, None

    def _on_apply(self) -> None:
        """Apply the editor's values to the link; refuse what no body can have."""
        c, i = self.controls, self.editor_link
        link = self.model.link_names[i]
        try:
            mass = float(c.mass.value)
            inertia, solid = self._editor_inertia(mass)
            edited = self.model.replace_body(
                i,
                mass=mass,
                com=[float(x) for x in c.com.value],
                inertia=inertia,
                semidefinite_ok=self.editor_shape == "rod",  # no inertia about its own axis
            )
        except ValueError as e:  # InertiaError from the engine: keep the previous values
            reason = in_language(str(e), self.lang)
            self._set_editor_status(t("refused", self.lang, reason=reason))
            self._fill_editor()
            return
        if solid is not None:
            self.shapes[i] = solid
        elif inertia is not None:  # a typed tensor: no solid to draw
            self.shapes.pop(i, None)
        self._set_model(edited)
        self._set_editor_status(t("edit_ok", self.lang, link=link))

    def _on_reset_link(self) -> None:
        i, base = self.editor_link, self.base_model
        changes = {}
        for name in ("mass", "com", "inertia"):
            values = np.array(getattr(self.model, name))
            values[i] = getattr(base, name)[i]
            changes[name] = values
        self.shapes.pop(i, None)
        self._set_model(self.model.replace(**changes))
        self._set_editor_status(t("reset_link_ok", self.lang, link=self.model.link_names[i]))

    def _on_reset_all(self) -> None:
        self.shapes = {}
        self._set_model(self.base_model)
        self._set_editor_status(t("reset_all_ok", self.lang))

    def _set_model(self, model: RobotModel) -> None:
        self.model = model
        self.version += 1
        self.sim.model_changed()
        self._fill_editor()
        self._draw(inertia=True)

    def __repr__(self) -> str:
        return f"Session(client={self.client_id}, robot={self.robot!r}, lang={self.lang!r})"
