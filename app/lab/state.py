"""A lab tab's whole state as data: frozen dataclasses of plain values and codes, never labels.

:class:`TabState` is what a tab *is*: the robot and the student's edits of it, θ and θ̇, the
simulation's settings, what the panels show, the language and the lesson progress. It is changed
only by the pure functions of :mod:`app.lab.actions` (``state -> state``), drawn by the views
(:mod:`app.lab.views`), saved and restored as JSON (:meth:`TabState.to_json`,
:meth:`TabState.from_json`). Every choice is a code (``"pd_gravity"``, ``"christoffel"``), so a
state reads the same in both languages and no behaviour depends on a label's wording.

What is *not* here is the run itself: the arm in the classroom, the simulated time, the plots'
trace (:mod:`app.lab.tab` keeps them). No viser, no web framework: a grader, a test or a
database uses this module as it is.

Units: SI (rad, m, kg, kg·m², N, s); the orientation of a drawn solid in degrees (what the
editor's inputs show).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from app.dynamics import RobotModel, load_robot
from app.dynamics.errors import StateError
from app.dynamics.library import RobotInfo, pose_vector, robot_info, robot_names
from app.i18n import LANGUAGES

FORMAT = 1
"""The version of :meth:`TabState.to_json`'s format (a newer or unknown one is refused)."""

C_FORMS = ("slides", "christoffel")
SHAPES = ("keep", "box", "cylinder", "sphere", "rod", "tensor")
SOLIDS = ("box", "cylinder", "sphere", "rod")
CONTROLLERS = ("none", "damping", "pd_gravity", "computed_torque", "manual")
SETPOINTS = ("start", "home")
INTEGRATORS = ("rk4", "semi_implicit_euler")
FD_METHODS = ("aba", "mass_matrix")
DT_RANGE = (1e-4, 0.05)
TIME_SCALE_RANGE = (0.05, 2.0)
MODEL_ERROR_RANGE = (-90.0, 200.0)
DRIFT_CORRECTIONS = ("both", "baumgarte", "projection", "none")
LOADS = ("separate", "arm")
FEEDBACK = ("attempt", "solution", "need_student")
"""What the lesson tab shows under an exercise: its last attempt's verdict, its solution, or that
the student must type their identifier first."""
VERDICTS = ("right", "wrong", "unreadable", "not_finite")
STUDENT_CHARS = 100
ANSWER_CHARS = 2000


def floats(values: Iterable, what: str = "values") -> tuple[float, ...]:
    """A tuple of Python floats (refuses what is not a number)."""
    try:
        return tuple(float(v) for v in np.ravel(np.asarray(values, dtype=float)))
    except (TypeError, ValueError) as e:
        raise StateError("lab_not_numbers", what=what, got=repr(values)) from e


# ------------------------------------------------------------------------------ the robot


@functools.lru_cache(maxsize=64)
def base_model(robot: str) -> RobotModel:
    """The library's model of ``robot``, loaded once (immutable; shared by every tab)."""
    return load_robot(robot)


@functools.lru_cache(maxsize=64)
def info(robot: str) -> RobotInfo:
    """The library's description of ``robot`` (read once)."""
    return robot_info(robot)


def joint_limits(model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """Slider limits: the model's joint limits; ±π for an unbounded revolute joint, ±1 m for
    an unbounded prismatic one."""
    lower = np.array(model.q_lower, dtype=float)
    upper = np.array(model.q_upper, dtype=float)
    default = np.where(np.asarray(model.revolute) > 0, np.pi, 1.0)
    lower = np.where(np.isfinite(lower), lower, -default)
    upper = np.where(np.isfinite(upper), upper, default)
    return lower, upper


def home_pose(robot: str, name: str | None = None) -> tuple[float, ...]:
    """θ of the robot's home pose (``name`` None) or of a named pose, within the sliders."""
    model, data = base_model(robot), info(robot)
    pose = data.home if name is None else data.poses[name]
    return floats(np.clip(pose_vector(model, pose), *joint_limits(model)))


@dataclasses.dataclass(frozen=True)
class Solid:
    """A solid the editor made a link's inertia from (drawn in the scene).

    Attributes:
        shape: one of :data:`SOLIDS`.
        sizes: box (l_x, l_y, l_z); cylinder (r, h); sphere (r,); rod (l,) — m.
        rpy: roll, pitch, yaw in degrees about frame i's x, y, z (R = Rz Ry Rx).
    """

    shape: str
    sizes: tuple[float, ...]
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclasses.dataclass(frozen=True)
class LinkEdit:
    """A student's edit of one link: its mass, centre of mass and inertia.

    Attributes:
        link: the link's index (0-based).
        mass: kg. com: (3,) m, in frame i.
        inertia: the six (I_xx, I_yy, I_zz, I_xy, I_xz, I_yz) of I_c in kg·m² (about C_i, in
            frame i's axes), or None: the library's tensor is kept.
        solid: the solid the tensor was made from (None: typed, or kept).
    """

    link: int
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, ...] | None = None
    solid: Solid | None = None

    def tensor(self) -> np.ndarray | None:
        if self.inertia is None:
            return None
        xx, yy, zz, xy, xz, yz = self.inertia
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def tensor_six(I_c: np.ndarray) -> tuple[float, ...]:
    """(I_xx, I_yy, I_zz, I_xy, I_xz, I_yz) of a 3×3 tensor."""
    I_c = np.asarray(I_c, dtype=float)
    return floats([I_c[0, 0], I_c[1, 1], I_c[2, 2], I_c[0, 1], I_c[0, 2], I_c[1, 2]])


@functools.lru_cache(maxsize=512)
def edited_model(robot: str, edits: tuple[LinkEdit, ...]) -> RobotModel:
    """The library's model of ``robot`` with ``edits`` applied (the same object for the same
    edits: models are immutable, so tabs with equal states share one).

    Raises:
        InertiaError: an edit no body can have.
    """
    model = base_model(robot)
    for e in edits:
        model = model.replace_body(
            e.link,
            mass=e.mass,
            com=e.com,
            inertia=e.tensor(),
            semidefinite_ok=e.solid is not None and e.solid.shape == "rod",
        )
    return model


# ------------------------------------------------------------------------------ simulation


@dataclasses.dataclass(frozen=True)
class SimSettings:
    """What the student chose for the simulation (SI units; per-joint tuples of length n).

    Attributes:
        n: the robot's number of joints.
        controller: one of :data:`CONTROLLERS`. kd_damping: K_d of τ = −K_d θ̇.
        kp_pd, kd_pd, setpoint: PD + gravity compensation (setpoint "start" or "home").
        kp_ct, kd_ct, amplitude, frequency, per_joint, amplitudes, frequencies: computed torque
            tracking θ_d(t) = θ_start + A sin(2π f t) (one A, f for all joints or one per joint).
        model_error: % by which the controller's model has the last link's mass wrong.
        tau_manual: the manual torques. gravity, friction, rotor: physics toggles (off: zero).
        force_on, force: the end-effector force f_ext (3,) N, world axes.
        dt, method, fd_method, time_scale: the integration.
        drift_correction, load: a closed chain's constraint correction (:data:`DRIFT_CORRECTIONS`)
            and how its load is counted in f_T (:data:`LOADS`).
    """

    n: int
    controller: str = "none"
    kd_damping: float = 1.0
    kp_pd: float = 50.0
    kd_pd: float = 10.0
    setpoint: str = "start"
    kp_ct: float = 100.0
    kd_ct: float = 20.0
    amplitude: float = 0.3
    frequency: float = 0.5
    per_joint: bool = False
    amplitudes: tuple[float, ...] | None = None
    frequencies: tuple[float, ...] | None = None
    model_error: float = 0.0
    tau_manual: tuple[float, ...] | None = None
    gravity: bool = True
    friction: bool = True
    rotor: bool = True
    force_on: bool = False
    force: tuple[float, float, float] = (0.0, 0.0, -10.0)
    dt: float = 0.005
    method: str = "rk4"
    fd_method: str = "aba"
    time_scale: float = 1.0
    drift_correction: str = "both"
    load: str = "separate"

    def __post_init__(self):
        set_ = functools.partial(object.__setattr__, self)
        for name, default in (("amplitudes", self.amplitude), ("frequencies", self.frequency)):
            value = getattr(self, name)
            set_(name, (float(default),) * self.n if value is None else floats(value, name))
        set_("tau_manual", (0.0,) * self.n if self.tau_manual is None else floats(self.tau_manual))
        set_("force", floats(self.force, "f_ext"))

    def resized(self, n: int) -> SimSettings:
        """The same choices for a robot with n joints (per-joint values start again)."""
        return dataclasses.replace(self, n=n, amplitudes=None, frequencies=None, tau_manual=None)

    def check(self) -> None:
        """Raise ValueError (with the reason) for values a simulation cannot use."""
        numbers = {
            "K_d": self.kd_damping,
            "K_p": self.kp_pd,
            "K_d (PD)": self.kd_pd,
            "K_p (CT)": self.kp_ct,
            "K_d (CT)": self.kd_ct,
            "f": self.frequency,
        }
        for name, v in numbers.items():
            if not (np.isfinite(v) and v >= 0):
                raise StateError("lab_gain", name=name, got=repr(v))
        arrays = {
            "A": [self.amplitude, *self.amplitudes],
            "f": self.frequencies,
            "τ": self.tau_manual,
            "f_ext": self.force,
        }
        for name, v in arrays.items():
            if not np.isfinite(np.asarray(v, dtype=float)).all():
                raise StateError("lab_not_finite", name=name, got=repr(list(np.ravel(v))))
        for name in ("amplitudes", "frequencies", "tau_manual"):
            if len(getattr(self, name)) != self.n:
                raise StateError("lab_count", name=name, count=self.n, got=len(getattr(self, name)))
        if len(self.force) != 3:
            raise StateError("lab_count", name="f_ext", count=3, got=len(self.force))
        if np.any(np.asarray(self.frequencies) < 0):
            raise StateError("lab_frequency")
        lo, hi = DT_RANGE
        if not (np.isfinite(self.dt) and lo <= self.dt <= hi):
            raise StateError("lab_dt_range", low=lo, high=hi, got=repr(self.dt))
        lo, hi = TIME_SCALE_RANGE
        if not (np.isfinite(self.time_scale) and lo <= self.time_scale <= hi):
            raise StateError("lab_time_scale_range", low=lo, high=hi, got=repr(self.time_scale))
        lo, hi = MODEL_ERROR_RANGE
        if not (np.isfinite(self.model_error) and lo <= self.model_error <= hi):
            raise StateError("lab_model_error_range", low=lo, high=hi, got=repr(self.model_error))
        for what, value, choices in (
            ("controller", self.controller, CONTROLLERS),
            ("setpoint", self.setpoint, SETPOINTS),
            ("integrator", self.method, INTEGRATORS),
            ("fd_method", self.fd_method, FD_METHODS),
            ("drift_correction", self.drift_correction, DRIFT_CORRECTIONS),
            ("load", self.load, LOADS),
        ):
            if value not in choices:
                raise StateError("lab_choice", what=what, choices=list(choices), got=repr(value))

    @property
    def has_reference(self) -> bool:
        return self.controller in ("pd_gravity", "computed_torque")

    @property
    def f_ext(self) -> np.ndarray | None:
        """(6,) the end-effector wrench [F; 0] or None."""
        if not self.force_on:
            return None
        return np.concatenate([np.asarray(self.force, dtype=float), np.zeros(3)])


@dataclasses.dataclass(frozen=True)
class Panels:
    """What the panels and the scene show.

    Attributes:
        c_form: C(θ, θ̇)'s form in the matrices and the passivity plot (:data:`C_FORMS`).
        analysis_live: the Recursion tab's panels follow a running simulation (1/s).
        show_frames, show_inertia, show_ee: the scene's layers (frames, inertia ellipsoids,
            the end effector's inertia ellipsoid).
    """

    c_form: str = "slides"
    analysis_live: bool = False
    show_frames: bool = True
    show_inertia: bool = False
    show_ee: bool = False


# ------------------------------------------------------------------------------ lessons


@dataclasses.dataclass(frozen=True)
class Attempt:
    """One answer to an exercise, as typed, with its verdict (:data:`VERDICTS`) and the time
    (s since the epoch) it was checked; kept, never overwritten."""

    lesson: int
    exercise: str
    answer: str
    verdict: str
    time: float


@dataclasses.dataclass(frozen=True)
class LessonProgress:
    """The lesson tab's state.

    Attributes:
        lesson: the open lesson's id (None: none).
        student: the identifier the exercises' numbers are drawn from ("" : not typed).
        done: ids of the guided steps done (in the order first done).
        answers: (exercise id, text) the answer boxes hold.
        attempts: every checked answer of this tab, oldest first.
        feedback: (exercise id, one of :data:`FEEDBACK`) what is shown under each exercise.
    """

    lesson: int | None = None
    student: str = ""
    done: tuple[str, ...] = ()
    answers: tuple[tuple[str, str], ...] = ()
    attempts: tuple[Attempt, ...] = ()
    feedback: tuple[tuple[str, str], ...] = ()

    def answer(self, exercise: str) -> str:
        return dict(self.answers).get(exercise, "")

    def shown(self, exercise: str) -> str | None:
        return dict(self.feedback).get(exercise)

    def last_attempt(self, exercise: str) -> Attempt | None:
        for a in reversed(self.attempts):
            if a.exercise == exercise and a.lesson == self.lesson:
                return a
        return None


# ------------------------------------------------------------------------------ the tab


@dataclasses.dataclass(frozen=True)
class TabState:
    """A lab tab's whole state (see the module docstring).

    Attributes:
        robot: the library robot's name.
        edits: the student's link edits, one per link at most, by link.
        q, qd: θ, θ̇ (n values each; rad or m, rad/s or m/s).
        settings: the simulation's settings.
        playing: the simulation runs.
        panels: what the panels and the scene show.
        lang: the language of every text (:data:`~app.i18n.LANGUAGES`).
        lesson: the lesson tab's progress.
    """

    robot: str
    q: tuple[float, ...]
    qd: tuple[float, ...]
    settings: SimSettings
    edits: tuple[LinkEdit, ...] = ()
    playing: bool = False
    panels: Panels = Panels()
    lang: str = "pt"
    lesson: LessonProgress = LessonProgress()

    @classmethod
    def new(cls, robot: str, lang: str = "pt") -> TabState:
        """A fresh tab on ``robot``: its home pose, at rest, default settings, no lesson.

        Raises:
            RobotFileError: an unknown robot or an unreadable file.
        """
        if robot not in robot_names():
            raise StateError("lab_unknown_robot", robot=robot, names=", ".join(robot_names()))
        if lang not in LANGUAGES:
            raise StateError("lab_choice", what="language", choices=list(LANGUAGES), got=repr(lang))
        n = base_model(robot).n
        return cls(robot, home_pose(robot), (0.0,) * n, SimSettings(n), lang=lang)

    # ---------------------------------------------------------------- derived
    @property
    def n(self) -> int:
        return len(self.q)

    def model(self) -> RobotModel:
        """The robot's model with the student's edits (shared between equal states)."""
        return edited_model(self.robot, self.edits)

    def edit(self, link: int) -> LinkEdit | None:
        return next((e for e in self.edits if e.link == link), None)

    def solids(self) -> dict[int, Solid]:
        return {e.link: e.solid for e in self.edits if e.solid is not None}

    # ---------------------------------------------------------------- checking
    def check(self) -> TabState:
        """Raise a ``ValueError`` naming what is wrong (an unknown robot or code, a wrong length,
        a non-finite number, an edit no body can have); return the state when it is sound."""
        if self.robot not in robot_names():
            raise StateError("lab_unknown_robot", robot=self.robot, names=", ".join(robot_names()))
        n = base_model(self.robot).n
        if self.lang not in LANGUAGES:
            raise StateError(
                "lab_choice", what="language", choices=list(LANGUAGES), got=repr(self.lang)
            )
        for name in ("q", "qd"):
            v = getattr(self, name)
            if len(v) != n or not all(math.isfinite(x) for x in v):
                raise StateError("lab_state_length", what=name, n=n, robot=self.robot, got=repr(v))
        if self.settings.n != n:
            raise StateError("lab_settings_joints", count=self.settings.n, robot=self.robot, n=n)
        self.settings.check()
        p = self.panels
        if p.c_form not in C_FORMS:
            raise StateError("lab_choice", what="c_form", choices=list(C_FORMS), got=repr(p.c_form))
        links = [e.link for e in self.edits]
        if links != sorted(set(links)) or any(not 0 <= i < n for i in links):
            raise StateError("lab_edits_order", last=n - 1, links=links)
        for e in self.edits:
            if e.solid is not None and (
                e.solid.shape not in SOLIDS or not all(map(math.isfinite, e.solid.sizes))
            ):
                raise StateError("lab_solid", link=e.link, solid=repr(e.solid))
        self.model()  # raises InertiaError for an edit no body can have
        lesson = self.lesson
        if len(lesson.student) > STUDENT_CHARS:
            raise StateError("lab_student_long", count=STUDENT_CHARS)
        for _, kind in lesson.feedback:
            if kind not in FEEDBACK:
                raise StateError(
                    "lab_choice", what="feedback", choices=list(FEEDBACK), got=repr(kind)
                )
        for a in lesson.attempts:
            if a.verdict not in VERDICTS:
                raise StateError(
                    "lab_choice", what="verdict", choices=list(VERDICTS), got=repr(a.verdict)
                )
        return self

    # ---------------------------------------------------------------- JSON
    def to_dict(self) -> dict[str, Any]:
        """Plain JSON values (with the :data:`FORMAT` version)."""
        return {"format": FORMAT, **dataclasses.asdict(self)}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), ensure_ascii=False, separators=(",", ":"))

    @classmethod
    def from_dict(cls, data: Any) -> TabState:
        """The state :meth:`to_dict` wrote; anything else is refused whole with a
        ``ValueError`` that says why (never a half-read state)."""
        if not isinstance(data, dict):
            raise StateError("lab_state_object", got=type(data).__name__)
        version = data.get("format")
        if version != FORMAT:
            raise StateError("lab_state_format", got=repr(version), format=FORMAT)
        try:
            state = cls(
                robot=_typed(data["robot"], str, "robot"),
                q=floats(data["q"], "q"),
                qd=floats(data["qd"], "qd"),
                settings=_settings(data["settings"]),
                edits=tuple(_edit(e) for e in _typed(data["edits"], list, "edits")),
                playing=_typed(data["playing"], bool, "playing"),
                panels=_plain(Panels, data["panels"]),
                lang=_typed(data["lang"], str, "lang"),
                lesson=_lesson(data["lesson"]),
            )
        except KeyError as e:
            raise StateError("lab_state_needs", key=str(e.args[0])) from None
        except TypeError as e:
            raise StateError("lab_state_broken", reason=str(e)) from None
        return state.check()

    @classmethod
    def from_json(cls, text: str) -> TabState:
        try:
            data = json.loads(text)
        except (TypeError, ValueError) as e:
            raise StateError("lab_state_json", reason=str(e)) from None
        return cls.from_dict(data)


def _typed(value, kind, what: str):
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
        raise StateError("lab_state_type", what=what, kind=kind.__name__, got=repr(value)[:80])
    return value


def _plain(cls, data):
    """A dataclass of plain fields from a dict (every field typed as its default's type)."""
    _typed(data, dict, cls.__name__)
    known = {f.name: f for f in dataclasses.fields(cls)}
    unknown = set(data) - set(known)
    if unknown:
        raise StateError("lab_unknown_fields", what=cls.__name__, fields=sorted(map(str, unknown)))
    values = {}
    for name, value in data.items():
        default = known[name].default
        kind = type(default) if default is not dataclasses.MISSING else int
        if default is None:
            values[name] = value
        elif kind in (tuple,):
            values[name] = floats(value, name)
        else:
            values[name] = _typed(value, kind, f"{cls.__name__}.{name}")
    return cls(**values)


def _settings(data) -> SimSettings:
    data = dict(_typed(data, dict, "settings"))
    for name in ("amplitudes", "frequencies", "tau_manual", "force"):
        if name in data:
            data[name] = floats(_typed(data[name], list, name), name)
    n = _typed(data.pop("n", None), int, "settings.n")
    fields = {f.name: f for f in dataclasses.fields(SimSettings) if f.name != "n"}
    unknown = set(data) - set(fields)
    if unknown:
        raise StateError("lab_unknown_fields", what="settings", fields=sorted(map(str, unknown)))
    for name, value in list(data.items()):
        default = fields[name].default
        if isinstance(default, bool):
            data[name] = _typed(value, bool, f"settings.{name}")
        elif isinstance(default, float):
            data[name] = _typed(value, float, f"settings.{name}")
        elif isinstance(default, str):
            data[name] = _typed(value, str, f"settings.{name}")
    return SimSettings(n=n, **data)


def _edit(data) -> LinkEdit:
    data = _typed(data, dict, "edit")
    solid = data.get("solid")
    if solid is not None:
        _typed(solid, dict, "solid")
        solid = Solid(
            shape=_typed(solid["shape"], str, "solid.shape"),
            sizes=floats(solid["sizes"], "solid.sizes"),
            rpy=floats(solid["rpy"], "solid.rpy"),
        )
    inertia = data.get("inertia")
    return LinkEdit(
        link=_typed(data["link"], int, "edit.link"),
        mass=_typed(data["mass"], float, "edit.mass"),
        com=floats(data["com"], "edit.com"),
        inertia=None if inertia is None else floats(inertia, "edit.inertia"),
        solid=solid,
    )


def _lesson(data) -> LessonProgress:
    data = _typed(data, dict, "lesson")
    lesson = data.get("lesson")
    if lesson is not None:
        lesson = _typed(lesson, int, "lesson.lesson")
    pairs = {
        name: tuple(
            (_typed(k, str, name), _typed(v, str, name))
            for k, v in _typed(data.get(name, []), list, name)
        )
        for name in ("answers", "feedback")
    }
    attempts = tuple(
        Attempt(
            lesson=_typed(a["lesson"], int, "attempt.lesson"),
            exercise=_typed(a["exercise"], str, "attempt.exercise"),
            answer=_typed(a["answer"], str, "attempt.answer")[:ANSWER_CHARS],
            verdict=_typed(a["verdict"], str, "attempt.verdict"),
            time=_typed(a["time"], float, "attempt.time"),
        )
        for a in _typed(data.get("attempts", []), list, "attempts")
    )
    return LessonProgress(
        lesson=lesson,
        student=_typed(data.get("student", ""), str, "lesson.student"),
        done=tuple(
            _typed(s, str, "lesson.done") for s in _typed(data.get("done", []), list, "done")
        ),
        attempts=attempts,
        **pairs,
    )
