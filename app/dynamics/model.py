"""The robot model: what never changes while a robot moves (Pinocchio's "model", spatial_v2's record).

A :class:`RobotModel` is immutable. It is a kinematic tree of n bodies; body i hangs from
body ``parent[i]`` (−1: the fixed base) through joint i, and ``parent[i] < i``. Edits return a
new model (:meth:`RobotModel.replace_body`, :meth:`RobotModel.replace`), so a model can be
shared between every session and thread without locks.

Frames (slides' conventions): frame i is attached to body i and sits on the axis of joint i;
at θ_i = 0 it has the placement ``T_tree[i]`` (a 4×4 homogeneous transform) in the frame of
body ``parent[i]`` (the world frame for the base). Joint i moves frame i about (revolute) or
along (prismatic) the unit axis h_i = ``axis[i]``, given in frame i. Body parameters are
given in frame i: mass m_i, centre of mass r_ci (from the frame origin to C_i), and the inertia
tensor I_c about C_i.

Body parameters may carry a leading batch axis P (P edited copies of one robot, built by
:meth:`RobotModel.stack`); every engine function then works on all P copies at once.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from functools import cached_property

import numpy as np

from .batch import as_numbers
from .errors import DynamicsError, InertiaError, subject
from .inertia import check_inertia, check_mass, skew

REVOLUTE = "revolute"
PRISMATIC = "prismatic"
JOINT_TYPES = (REVOLUTE, PRISMATIC)

#: The per-body parameters that may be batched (:meth:`RobotModel.stack`), with their per-body
#: trailing shape: the fields a reader, a writer or an algorithm handles body by body.
BODY_PARAMS = {
    "mass": (),
    "com": (3,),
    "inertia": (3, 3),
    "rotor_inertia": (),
    "reduction": (),
    "friction": (),
}


def _frozen(a, dtype=float) -> np.ndarray:
    a = np.array(a, dtype=dtype)
    a.setflags(write=False)
    return a


def homogeneous(R: np.ndarray | None = None, p: np.ndarray | None = None) -> np.ndarray:
    """The 4×4 transform [[R, p], [0, 1]]."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


@dataclasses.dataclass(frozen=True, eq=False)
class RobotModel:
    """A rigid-body tree with revolute and prismatic joints (see the module docstring).

    Attributes:
        name: robot name.
        joint_names: (n,) joint i's name.
        link_names: (n,) body i's name (the URDF link the joint moves).
        parent: (n,) int, parent body of body i, −1 for the base; parent[i] < i.
        joint_type: (n,) "revolute" or "prismatic".
        axis: (n, 3) unit joint axis h_i in frame i.
        T_tree: (n, 4, 4) placement of frame i (at θ_i = 0) in the parent's frame.
        mass: (n,) or (P, n) m_i, kg.
        com: (n, 3) or (P, n, 3) r_ci in frame i, m.
        inertia: (n, 3, 3) or (P, n, 3, 3) I_c about C_i, axes of frame i, kg·m².
        rotor_inertia: (n,) or (P, n) motor rotor inertia I_m, kg·m² (0 = none).
        reduction: (n,) or (P, n) gear ratio N (θ_motor = N θ; 1 = direct drive).
        friction: (n,) or (P, n) viscous friction coefficient F_i, N·m·s/rad or N·s/m.
        gravity: (3,) the gravity vector g in the world frame, m/s² (default [0, 0, −9.81]).
        q_lower, q_upper: (n,) joint limits (±inf when the joint has none).
        frames: name -> (body index, 4×4 pose in that body's frame) for every URDF link,
            including those merged through fixed joints; body −1 is the base.
        ee_frame: name of the end-effector frame, where f_ext acts.
        warnings: messages about the model found when it was built (e.g. a triangle
            inequality violated in a file).
        source: where the model came from (a path or a description).
    """

    name: str
    joint_names: tuple[str, ...]
    link_names: tuple[str, ...]
    parent: np.ndarray
    joint_type: tuple[str, ...]
    axis: np.ndarray
    T_tree: np.ndarray
    mass: np.ndarray
    com: np.ndarray
    inertia: np.ndarray
    rotor_inertia: np.ndarray | None = None
    reduction: np.ndarray | None = None
    friction: np.ndarray | None = None
    gravity: np.ndarray = dataclasses.field(default_factory=lambda: np.array([0.0, 0.0, -9.81]))
    q_lower: np.ndarray | None = None
    q_upper: np.ndarray | None = None
    frames: Mapping[str, tuple[int, np.ndarray]] = dataclasses.field(default_factory=dict)
    ee_frame: str | None = None
    warnings: tuple[str, ...] = ()
    source: str = ""

    def __post_init__(self):
        set_ = object.__setattr__
        n = len(self.joint_names)
        if n == 0:
            raise DynamicsError("no_moving_joint", who=subject("robot", self.name))
        set_(self, "joint_names", tuple(self.joint_names))
        set_(self, "link_names", tuple(self.link_names))
        set_(self, "joint_type", tuple(self.joint_type))
        set_(self, "parent", _frozen(self.parent, dtype=int))
        defaults = {"rotor_inertia": 0.0, "reduction": 1.0, "friction": 0.0}
        for name, value in defaults.items():
            if getattr(self, name) is None:
                set_(self, name, np.full(n, value))
        for name in ("q_lower", "q_upper"):
            if getattr(self, name) is None:
                set_(self, name, np.full(n, -np.inf if name == "q_lower" else np.inf))
            set_(self, name, _frozen(getattr(self, name)))
        set_(self, "axis", _frozen(self.axis))
        set_(self, "T_tree", _frozen(self.T_tree))
        set_(self, "gravity", _frozen(self.gravity))
        for name in BODY_PARAMS:
            set_(self, name, _frozen(getattr(self, name)))
        set_(self, "frames", {k: (int(b), _frozen(T)) for k, (b, T) in dict(self.frames).items()})
        set_(self, "warnings", tuple(self.warnings))
        self._check_structure(n)
        self._check_bodies()
        if self.ee_frame is None:
            set_(self, "ee_frame", self.link_names[-1])
        if self.ee_frame not in self.frames:
            if self.ee_frame in self.link_names:
                self.frames[self.ee_frame] = (self.link_names.index(self.ee_frame), np.eye(4))
            else:
                raise DynamicsError(
                    "ee_frame_not_link", who=subject("robot", self.name), frame=self.ee_frame
                )
        for i, link in enumerate(self.link_names):
            self.frames.setdefault(link, (i, _frozen(np.eye(4))))

    # ------------------------------------------------------------------ checks
    def _check_structure(self, n: int) -> None:
        who = subject("robot", self.name)
        if len(self.link_names) != n or len(self.joint_type) != n or self.parent.shape != (n,):
            raise DynamicsError("structure_lengths", who=who)
        for i, (p, t) in enumerate(zip(self.parent, self.joint_type, strict=True)):
            if not -1 <= p < i:
                raise DynamicsError(
                    "parent_order", who=who, joint=self.joint_names[i], parent=int(p)
                )
            if t not in JOINT_TYPES:
                raise DynamicsError("joint_type", who=who, joint=self.joint_names[i], type=t)
        if self.axis.shape != (n, 3) or self.T_tree.shape != (n, 4, 4):
            raise DynamicsError("axis_tree_shape", who=who)
        norms = np.linalg.norm(self.axis, axis=1)
        for i, nrm in enumerate(norms):
            if not np.isfinite(nrm) or abs(nrm - 1.0) > 1e-9:
                raise DynamicsError(
                    "axis_not_unit", who=who, joint=self.joint_names[i], axis=self.axis[i].tolist()
                )
        R = self.T_tree[:, :3, :3]
        if not np.allclose(R @ R.transpose(0, 2, 1), np.eye(3), atol=1e-9) or not np.all(
            np.linalg.det(R) > 0
        ):
            raise DynamicsError("tree_not_rotation", who=who)
        if self.gravity.shape != (3,) or not np.isfinite(self.gravity).all():
            raise DynamicsError("gravity_vector", who=who)

    def _check_bodies(self) -> None:
        """Errors for what no body can have; collects nothing (warnings come from loaders)."""
        n = self.n
        who = subject("robot", self.name)
        shapes = {}
        for name, tail in BODY_PARAMS.items():
            a = getattr(self, name)
            if a.shape[-len(tail) - 1 :] != (n, *tail) or a.ndim > len(tail) + 2:
                raise InertiaError(
                    "body_param_shape",
                    who=who,
                    param=name,
                    shape=(n, *tail),
                    stacked=f"(P, {', '.join(map(str, (n, *tail)))})",
                    got=a.shape,
                )
            shapes[name] = a.shape[0] if a.ndim == len(tail) + 2 else None
            if not np.isfinite(a).all():
                raise InertiaError("body_param_not_finite", who=who, param=name)
        batches = {s for s in shapes.values() if s is not None}
        if len(batches) > 1:
            raise InertiaError("body_param_batches", who=who)
        object.__setattr__(self, "_param_batch", batches.pop() if batches else None)
        m = np.broadcast_to(self.mass, self._batch_shape + (n,))
        inertia = np.broadcast_to(self.inertia, self._batch_shape + (n, 3, 3))
        for i in range(n):
            link = self.link_names[i]
            if np.any(m[..., i] < 0):
                raise InertiaError(
                    "mass_negative", who=subject("link", link), mass=float(m[..., i].min())
                )
            Ii = inertia[..., i, :, :]
            if not np.allclose(Ii, np.swapaxes(Ii, -1, -2), rtol=1e-9, atol=1e-12):
                raise InertiaError("tensor_not_symmetric", who=subject("link", link))
            eig = np.linalg.eigvalsh(Ii)
            scale = max(float(np.abs(eig).max()), 1e-300)
            if np.any(eig < -1e-9 * scale):
                raise InertiaError(
                    "tensor_not_semidefinite",
                    who=subject("link", link),
                    moments=np.round(eig.reshape(-1, 3)[0], 12).tolist(),
                )
        for name in ("rotor_inertia", "friction"):
            if np.any(getattr(self, name) < 0):
                raise InertiaError("param_negative", who=who, param=name)
        if np.any(self.reduction <= 0):
            raise InertiaError("reduction_not_positive", who=who)
        rotor = np.broadcast_to(self.rotor_inertia, self._batch_shape + (n,))
        for i, t in enumerate(self.joint_type):
            if t == PRISMATIC and np.any(rotor[..., i] != 0):
                raise InertiaError("rotor_on_prismatic", who=subject("joint", self.joint_names[i]))

    # ------------------------------------------------------------------ sizes
    @property
    def n(self) -> int:
        """Number of moving joints (= bodies)."""
        return len(self.joint_names)

    @property
    def param_batch(self) -> int | None:
        """P when the body parameters carry a batch axis (P edited copies), else None."""
        return self._param_batch

    @property
    def _batch_shape(self) -> tuple[int, ...]:
        return () if self._param_batch is None else (self._param_batch,)

    # ------------------------------------------------------------------ derived, cached
    @cached_property
    def is_chain(self) -> bool:
        """True when body i hangs from body i − 1 for every i (a serial arm)."""
        return bool(np.all(self.parent == np.arange(-1, self.n - 1)))

    @cached_property
    def ancestors(self) -> np.ndarray:
        """(n, n) bool: ``ancestors[i, k]`` when joint k moves body i (k = i or k above i)."""
        A = np.eye(self.n, dtype=bool)
        for i, p in enumerate(self.parent):
            if p >= 0:
                A[i] |= A[p]
        A.setflags(write=False)
        return A

    @cached_property
    def revolute(self) -> np.ndarray:
        """(n,) 1.0 for revolute joints, 0.0 for prismatic."""
        return _frozen([t == REVOLUTE for t in self.joint_type])

    @cached_property
    def effective_inertia(self) -> np.ndarray:
        """I_c with the motor folded in: I_c + I_m N² h hᵀ (slide 32; the same added to I^i).

        The rotor's reflected inertia I_m N² acts about the joint axis, which passes through
        the frame origin; adding it to I_c or to I^i is the same since the mass is unchanged.
        """
        hh = self.axis[:, :, None] * self.axis[:, None, :]
        Im = (self.rotor_inertia * self.reduction**2)[..., None, None]
        return self.inertia + Im * hh

    @cached_property
    def ee_body(self) -> int:
        """Index of the body that carries the end-effector frame."""
        return self.frames[self.ee_frame][0]

    @cached_property
    def T_ee(self) -> np.ndarray:
        """(4, 4) pose of the end-effector frame in the frame of :attr:`ee_body`."""
        return self.frames[self.ee_frame][1]

    # ------------------------------------------------------------------ edits
    def index(self, body: int | str) -> int:
        """Body index from an index, a link name or a joint name."""
        if isinstance(body, (int, np.integer)):
            if not 0 <= body < self.n:
                raise DynamicsError(
                    "no_body_index", who=subject("robot", self.name), body=int(body), n=self.n
                )
            return int(body)
        if body in self.link_names:
            return self.link_names.index(body)
        if body in self.joint_names:
            return self.joint_names.index(body)
        raise DynamicsError(
            "no_body_name",
            who=subject("robot", self.name),
            body=str(body),
            links=", ".join(self.link_names),
        )

    def replace(self, **changes) -> RobotModel:
        """A new model with some fields changed (``dataclasses.replace``), checked again."""
        return dataclasses.replace(self, **changes)

    def replace_body(
        self,
        body: int | str,
        *,
        mass: float | None = None,
        com: Sequence[float] | None = None,
        inertia: np.ndarray | None = None,
        rotor_inertia: float | None = None,
        reduction: float | None = None,
        friction: float | None = None,
        semidefinite_ok: bool = False,
    ) -> RobotModel:
        """A new model with body ``body``'s parameters changed; the others are shared.

        The new mass and inertia must be those of a real body: :func:`check_inertia` refuses
        non-positive mass, a non-symmetric or non-positive-definite tensor and a triangle
        inequality violation, with an :class:`InertiaError` that names the link. A new mass
        alone is checked alone: the body keeps its tensor I_c as the model had it (the
        Puma 560's published link 3 violates the triangle inequality, and its mass can still
        be edited). ``semidefinite_ok`` accepts a singular tensor (a thin rod: nothing about
        its own axis).
        """
        if self.param_batch is not None:
            raise DynamicsError("stacked_model", function="replace_body")
        i = self.index(body)
        who = subject("link", self.link_names[i])
        new = {}
        m = self.mass[i] if mass is None else as_numbers(mass, "mass_kg", InertiaError, who)
        I_c = (
            self.inertia[i]
            if inertia is None
            else as_numbers(inertia, "inertia_kgm2", InertiaError, who)
        )
        if inertia is not None:
            check_inertia(m, I_c, name=who, semidefinite_ok=semidefinite_ok)
        elif mass is not None:  # the tensor is kept as it is (it was accepted with the model)
            check_mass(m, name=who)
        if mass is not None:
            new["mass"] = self.mass.copy()
            new["mass"][i] = float(m)
        if inertia is not None:
            new["inertia"] = self.inertia.copy()
            new["inertia"][i] = I_c
        if com is not None:
            c = as_numbers(com, "com_m", InertiaError, who)
            if c.shape != (3,) or not np.isfinite(c).all():
                raise InertiaError("com_not_finite", who=who)
            new["com"] = self.com.copy()
            new["com"][i] = c
        for name, value in (
            ("rotor_inertia", rotor_inertia),
            ("reduction", reduction),
            ("friction", friction),
        ):
            if value is not None:
                v = as_numbers(value, name, InertiaError, who)
                if v.shape != () or not np.isfinite(v) or v < 0 or (name == "reduction" and v == 0):
                    low = "> 0" if name == "reduction" else "≥ 0"
                    raise InertiaError(
                        "param_not_finite", who=who, param=name, low=low, what=f"unit_{name}"
                    )
                new[name] = getattr(self, name).copy()
                new[name][i] = float(v)
        return dataclasses.replace(self, **new)

    @classmethod
    def stack(cls, models: Sequence[RobotModel]) -> RobotModel:
        """One model whose body parameters carry a batch axis P = len(models).

        All models must be edited copies of one robot (same joints, frames and gravity); only
        mass, com, inertia, rotor inertia, reduction and friction may differ. Every engine
        function then computes all P copies in one call: ``rnea(stacked, q (P, n), ...)``.
        """
        if not models:
            raise DynamicsError("internal", message="stack needs at least one model")
        first = models[0]
        for m in models[1:]:
            if (
                m.joint_names != first.joint_names
                or m.joint_type != first.joint_type
                or not np.array_equal(m.parent, first.parent)
                or not np.array_equal(m.axis, first.axis)
                or not np.array_equal(m.T_tree, first.T_tree)
                or not np.array_equal(m.gravity, first.gravity)
            ):
                raise DynamicsError("stack_not_copies")
            if m.param_batch is not None:
                raise DynamicsError(
                    "internal", message="stack: the models must not be stacked already"
                )
        params = {
            name: np.stack([np.broadcast_to(getattr(m, name), (first.n, *tail)) for m in models])
            for name, tail in BODY_PARAMS.items()
        }
        return dataclasses.replace(first, **params)

    def unstack(self, k: int) -> RobotModel:
        """Copy k of a stacked model, as a model of its own."""
        if self.param_batch is None:
            return self
        params = {
            name: np.broadcast_to(getattr(self, name), (self.param_batch, self.n, *tail))[k]
            for name, tail in BODY_PARAMS.items()
        }
        return dataclasses.replace(self, **params)

    def take(self, indices) -> RobotModel:
        """The copies ``indices`` of a stacked model, stacked (e.g. the arms still running)."""
        if self.param_batch is None:
            raise DynamicsError("internal", message="take: the model is not stacked")
        idx = np.asarray(indices, dtype=int)
        params = {
            name: np.broadcast_to(getattr(self, name), (self.param_batch, self.n, *tail))[idx]
            for name, tail in BODY_PARAMS.items()
        }
        return dataclasses.replace(self, **params)

    def __repr__(self) -> str:
        batch = "" if self.param_batch is None else f", P={self.param_batch}"
        return f"RobotModel('{self.name}', n={self.n}{batch})"


def skew_axes(model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """(K, K²) with K = ĥ_i for each joint axis, for Rodrigues' formula."""
    K = skew(model.axis)
    return K, K @ K
