"""Operational-space dynamics of a non-redundant arm (slides 66–68).

With the task coordinates x (m of them, m = n joints) and their Jacobian J (ẋ = J θ̇,
ẍ = J θ̈ + J̇ θ̇), the joint equations M θ̈ + C θ̇ + F θ̇ + G = τ become

    M̄ ẍ + C̄ẋ + F̄ẋ + Ḡ = f,    f = J⁻ᵀ τ,

    M̄ = J⁻ᵀ M J⁻¹ = (J M⁻¹ Jᵀ)⁻¹,   C̄ẋ = J⁻ᵀ C θ̇ − M̄ J̇ θ̇,   F̄ẋ = J⁻ᵀ F θ̇,   Ḡ = J⁻ᵀ G.

F is the engine's viscous joint friction (zero on the slides, which have no F̄ẋ term); it is kept
as its own term so that M̄ ẍ + C̄ẋ + Ḡ = f is the slides' equation whenever F = 0.

**Task rows.** The task Jacobian is J = P J_ee, with J_ee the engine's 6×n geometric Jacobian
of the end-effector frame ([v; ω], world axes, v the velocity of the frame origin,
:func:`app.dynamics.kinematics.ee_jacobian`) and P a constant m×6 selection matrix:

- ``task="full"``: P = 𝓘₆, x = [position; orientation] (6 joints). The angular rows are the
  angular velocity ω, so "ẍ" there is [a; ω̇] (geometric, not the derivative of Euler angles).
- ``task="planar"``: for a planar arm (every revolute axis parallel to one unit normal n, every
  prismatic axis perpendicular to it; n is the first revolute axis, world frame, at θ = 0),
  x = (e₁·p, e₂·p, φ) with e₁ the world x axis projected on the plane (world y if x is normal
  to the plane), e₂ = n × e₁ and φ the rotation angle about n: φ̇ = n·ω. For the library's
  planar 3R (axes along −y) this is (x, z, angle about −y).
- ``task=[i, j, ...]``: rows of J_ee (0–2 = v_x, v_y, v_z; 3–5 = ω_x, ω_y, ω_z).

P does not depend on θ, so the task J̇θ̇ is P times the engine's
:func:`app.dynamics.kinematics.ee_jacobian_dot_qd`.

**Singularities.** κ(J) = σ_max/σ_min (2-norm; mixes m and rad, so it depends on the length
unit). κ > :data:`SINGULAR_COND` raises :class:`SingularTaskError`; κ > ``near_singular_cond``
(default :data:`NEAR_SINGULAR_COND` = 100) sets ``near_singular``.

**Inertia ellipsoid.** Of the *linear* task rows only (positions), from the eigen-decomposition
of Λ_v⁻¹ = J_v M⁻¹ J_vᵀ (the translational block of M̄⁻¹, not of M̄): Λ_v⁻¹ maps a pure force
f on the end effector (no moment) to its linear acceleration. Eigenvector u_i with eigenvalue
μ_i gives the effective mass m_i = 1/μ_i felt when pushing along u_i; the ellipsoid drawn is
{x : xᵀ Λ_v⁻¹ x = 1}, with semi-axes √m_i (√kg) along u_i, so it stretches without bound in
the direction that loses mobility as the arm approaches a singularity.

All functions take one state (θ of shape (n,)), not a batch.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from .batch import as_state
from .errors import DynamicsError, subject
from .kinematics import ee_jacobian, ee_jacobian_dot_qd, kinematics
from .lagrange import coriolis_matrix, gravity_vector, mass_matrix
from .model import RobotModel

NEAR_SINGULAR_COND = 100.0
"""Default κ(J) above which :attr:`OperationalSpace.near_singular` is set."""

SINGULAR_COND = 1e10
"""κ(J) above which J is treated as singular and :class:`SingularTaskError` is raised."""

_PARALLEL_TOL = 1e-9

_ROW_NAMES = ("v_x", "v_y", "v_z", "ω_x", "ω_y", "ω_z")


class SingularTaskError(DynamicsError):
    """The task Jacobian is singular (or too ill-conditioned to invert): κ(J) > SINGULAR_COND."""


@dataclasses.dataclass(frozen=True)
class Task:
    """A task: x-rates = P [v; ω]. ``P`` (m, 6), ``labels`` (m,) and which rows are linear."""

    name: str
    P: np.ndarray
    labels: tuple[str, ...]
    linear_rows: tuple[int, ...]


def _planar_task(model: RobotModel) -> Task:
    kin = kinematics(model, np.zeros((model.n, 1)))
    axes = _world_axes(kin)  # (n, 3)
    rev = model.revolute.astype(bool)
    if not rev.any():
        raise DynamicsError("planar_needs_revolute", who=subject("robot", model.name))
    n = axes[np.argmax(rev)]
    for k in range(model.n):
        a = axes[k]
        bad = (
            np.linalg.norm(np.cross(a, n)) > _PARALLEL_TOL if rev[k] else abs(a @ n) > _PARALLEL_TOL
        )
        if bad:
            raise DynamicsError(
                "not_planar_parallel" if rev[k] else "not_planar_perpendicular",
                robot=model.name,
                joint=model.joint_names[k],
                axis=np.round(a, 6).tolist(),
                normal=np.round(n, 6).tolist(),
            )
    e1 = np.array([1.0, 0.0, 0.0]) - n[0] * n
    if np.linalg.norm(e1) < 1e-6:
        e1 = np.array([0.0, 1.0, 0.0]) - n[1] * n
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    P = np.zeros((3, 6))
    P[0, :3], P[1, :3], P[2, 3:] = e1, e2, n
    labels = (f"e1={_fmt(e1)}·p", f"e2={_fmt(e2)}·p", f"angle about n={_fmt(n)}")
    return Task("planar", P, labels, (0, 1))


def _fmt(u: np.ndarray) -> str:
    return "[" + ", ".join(f"{c:.3g}" for c in np.round(u, 12) + 0.0) + "]"


def _world_axes(kin) -> np.ndarray:
    """(n, 3) world direction of every joint axis (first batch entry)."""
    m = kin.model
    R = kin.R[..., 0]  # (n, 3, 3)
    return np.einsum("nij,nj->ni", R, m.axis)


def make_task(model: RobotModel, task: str | Sequence[int] | Task) -> Task:
    """The :class:`Task` for ``"full"``, ``"planar"``, a list of J_ee rows, or a Task."""
    if isinstance(task, Task):
        return task
    if isinstance(task, str):
        if task == "full":
            return Task("full", np.eye(6), _ROW_NAMES, (0, 1, 2))
        if task == "planar":
            return _planar_task(model)
        raise DynamicsError("unknown_task", task=repr(task))
    rows = [int(r) for r in task]
    if not rows or any(not 0 <= r < 6 for r in rows) or len(set(rows)) != len(rows):
        raise DynamicsError("task_rows", rows=list(task))
    P = np.eye(6)[rows]
    return Task(
        "rows " + ",".join(map(str, rows)),
        P,
        tuple(_ROW_NAMES[r] for r in rows),
        tuple(i for i, r in enumerate(rows) if r < 3),
    )


def _state(model: RobotModel, value, name: str) -> np.ndarray:
    arr, single = as_state(value, name, model.n)
    if not single:
        raise DynamicsError("operational_one_state", who=subject("state", name), n=model.n)
    return arr[0]


def task_jacobian(
    model: RobotModel, q, task: str | Sequence[int] | Task = "full", frame: str | None = None
) -> np.ndarray:
    """(m, n) task Jacobian J = P J_ee(θ) (see the module docstring for P)."""
    t = make_task(model, task)
    return t.P @ ee_jacobian(model, _state(model, q, "q"), frame)


def condition_number(J: np.ndarray) -> float:
    """κ(J) = σ_max/σ_min (inf when σ_min = 0)."""
    s = np.linalg.svd(J, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


@dataclasses.dataclass(frozen=True)
class InertiaEllipsoid:
    """End-effector inertia ellipsoid of the linear task rows (see the module docstring).

    Attributes:
        mobility: (k, k) Λ_v⁻¹ = J_v M⁻¹ J_vᵀ, m/s² per N, task coordinates.
        eigenvalues: (k,) μ_i of Λ_v⁻¹, ascending.
        effective_mass: (k,) 1/μ_i, kg (inf at a singularity).
        semi_axes: (k,) √(effective_mass), the ellipsoid {x: xᵀ Λ_v⁻¹ x = 1}.
        axes: (k, k) column i the unit direction u_i, task coordinates.
        axes_world: (3, k) the same directions in world axes.
    """

    mobility: np.ndarray
    eigenvalues: np.ndarray
    effective_mass: np.ndarray
    semi_axes: np.ndarray
    axes: np.ndarray
    axes_world: np.ndarray


@dataclasses.dataclass(frozen=True)
class OperationalSpace:
    """Operational-space terms at one state: M̄ ẍ + C̄ẋ + F̄ẋ + Ḡ = J⁻ᵀ τ.

    Attributes:
        task: the :class:`Task` (selection P, row labels).
        J: (m, n) task Jacobian; Jdot_qd: (m,) J̇θ̇; xd: (m,) ẋ = J θ̇.
        M_bar: (m, m) M̄ = J⁻ᵀ M J⁻¹ (symmetric).
        C_bar_xd: (m,) C̄ẋ = J⁻ᵀ C θ̇ − M̄ J̇ θ̇.
        F_bar_xd: (m,) J⁻ᵀ F θ̇ (joint viscous friction; 0 when the model has none).
        G_bar: (m,) Ḡ = J⁻ᵀ G.
        cond: κ(J); near_singular: κ > near_singular_cond.
        ellipsoid: :class:`InertiaEllipsoid` of the linear rows (None if the task has none).
    """

    task: Task
    J: np.ndarray
    Jdot_qd: np.ndarray
    xd: np.ndarray
    M_bar: np.ndarray
    C_bar_xd: np.ndarray
    F_bar_xd: np.ndarray
    G_bar: np.ndarray
    cond: float
    near_singular: bool
    near_singular_cond: float
    ellipsoid: InertiaEllipsoid | None

    def force(self, tau) -> np.ndarray:
        """(m,) task force f = J⁻ᵀ τ for joint torques τ (n,) or (N, n) → (N, m)."""
        tau = np.asarray(tau, dtype=float)
        return np.linalg.solve(self.J.T, tau.T).T

    def torque(self, f) -> np.ndarray:
        """(n,) joint torques τ = Jᵀ f that produce the task force f."""
        return np.asarray(f, dtype=float) @ self.J

    def acceleration(self, f) -> np.ndarray:
        """(m,) ẍ = M̄⁻¹ (f − C̄ẋ − F̄ẋ − Ḡ): the task acceleration under the task force f."""
        rhs = np.asarray(f, dtype=float) - self.C_bar_xd - self.F_bar_xd - self.G_bar
        return np.linalg.solve(self.M_bar, rhs)


def _ellipsoid(t: Task, J: np.ndarray, M: np.ndarray) -> InertiaEllipsoid | None:
    rows = list(t.linear_rows)
    if not rows:
        return None
    Jv = J[rows]
    mob = Jv @ np.linalg.solve(M, Jv.T)
    mob = 0.5 * (mob + mob.T)
    mu, U = np.linalg.eigh(mob)
    mu = np.clip(mu, 0.0, None)
    with np.errstate(divide="ignore"):
        mass = np.where(mu > 0, 1.0 / np.where(mu > 0, mu, 1.0), np.inf)
    return InertiaEllipsoid(mob, mu, mass, np.sqrt(mass), U, t.P[rows, :3].T @ U)


def operational_space(
    model: RobotModel,
    q,
    qd,
    task: str | Sequence[int] | Task = "full",
    *,
    frame: str | None = None,
    near_singular_cond: float = NEAR_SINGULAR_COND,
) -> OperationalSpace:
    """Operational-space dynamics at (θ, θ̇) for a square task (m = n).

    Raises:
        DynamicsError: the task has m ≠ n rows (the arm is redundant or under-actuated for it).
        SingularTaskError: κ(J) > SINGULAR_COND (the message gives κ).
    """
    q = _state(model, q, "q")
    qd = _state(model, qd, "qd")
    t = make_task(model, task)
    J = t.P @ ee_jacobian(model, q, frame)
    m, n = J.shape
    if m != n:
        raise DynamicsError("task_not_square", task=t.name, m=m, robot=model.name, n=n)
    kappa = condition_number(J)
    if not kappa <= SINGULAR_COND:
        raise SingularTaskError(
            "singular_task",
            who=subject("robot", model.name),
            q=np.round(q, 6).tolist(),
            kappa=float(kappa),
            limit=SINGULAR_COND,
        )
    Jdot_qd = t.P @ ee_jacobian_dot_qd(model, q, qd, frame)
    M = mass_matrix(model, q)
    Cqd = coriolis_matrix(model, q, qd) @ qd
    G = gravity_vector(model, q)
    Fqd = np.asarray(model.friction, dtype=float) * qd
    Jinv = np.linalg.solve(J, np.eye(n))
    M_bar = Jinv.T @ M @ Jinv
    M_bar = 0.5 * (M_bar + M_bar.T)
    JinvT = Jinv.T
    return OperationalSpace(
        task=t,
        J=J,
        Jdot_qd=Jdot_qd,
        xd=J @ qd,
        M_bar=M_bar,
        C_bar_xd=JinvT @ Cqd - M_bar @ Jdot_qd,
        F_bar_xd=JinvT @ Fqd,
        G_bar=JinvT @ G,
        cond=kappa,
        near_singular=bool(kappa > near_singular_cond),
        near_singular_cond=float(near_singular_cond),
        ellipsoid=_ellipsoid(t, J, M),
    )
