"""Forward kinematics, partial Jacobians (slide 23), end-effector Jacobian and J̇θ̇.

All vectors are expressed in the world (base) frame, as on the slides.

Internally every spatial vector is also referred to the **base origin O** (Featherstone's
"spatial vectors in base coordinates"): a joint's motion is then the fixed screw
S_k = [p_k × h_k; h_k] (revolute) or [h_k; 0] (prismatic), and the velocity of body i is just
V_i = Σ_{k ancestor of i} S_k θ̇_k. Shifting the reference point from O to the origin O_i of frame
i (the slides' choice) is v_i = v_O + ω × p_i; the public functions return the slides' form.

Internal arrays are batch-last, ``(n, 3, B)`` (see :mod:`app.dynamics.spatial`); the public
functions return ``(B, ...)``.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property

import numpy as np

from .batch import batched
from .errors import DynamicsError, subject
from .kernels import jacobian_states, link_poses_states
from .model import RobotModel, skew_axes
from .spatial import ancestor_sum, batch_first, batch_last, cross, matvec


@dataclasses.dataclass(frozen=True)
class BodyParams:
    """A model's body parameters in the internal layout (batch axis last, or absent).

    Attributes:
        mass: (n, 1) or (n, P) m_i. com: (n, 3) or (n, 3, P) r_ci in frame i.
        inertia: (n, 3, 3) or (n, 3, 3, P) I_c with the motor folded in, frame i axes.
        friction: (n, 1) or (n, P).
    """

    mass: np.ndarray
    com: np.ndarray
    inertia: np.ndarray
    friction: np.ndarray


def body_params(model: RobotModel) -> BodyParams:
    """The model's body parameters, batch-last (cached on the model)."""
    cache = model.__dict__.get("_body_params")
    if cache is None:
        if model.param_batch is None:
            cache = BodyParams(
                mass=np.asarray(model.mass)[:, None],
                com=np.asarray(model.com),
                inertia=np.asarray(model.effective_inertia),
                friction=np.asarray(model.friction)[:, None],
            )
        else:
            P, n = model.param_batch, model.n
            cache = BodyParams(
                mass=np.ascontiguousarray(np.broadcast_to(model.mass, (P, n)).T),
                com=np.ascontiguousarray(np.moveaxis(np.broadcast_to(model.com, (P, n, 3)), 0, -1)),
                inertia=np.ascontiguousarray(
                    np.moveaxis(np.broadcast_to(model.effective_inertia, (P, n, 3, 3)), 0, -1)
                ),
                friction=np.ascontiguousarray(np.broadcast_to(model.friction, (P, n)).T),
            )
        model.__dict__["_body_params"] = cache
    return cache


@dataclasses.dataclass(frozen=True, eq=False)
class Kinematics:
    """Placements at a batch of configurations; what RNEA, M, G and the Jacobians share.

    All arrays batch-last. Attributes:
        T: (n, 4, 4, B) pose of frame i in the world; R: (n, 3, 3, B) its rotation R_0i;
        p: (n, 3, B) its origin p_0i; h: (n, 3, B) joint axis h_i in the world;
        c: (n, 3, B) centre of mass of body i in the world, p_0i + R_0i r_ci.
    """

    model: RobotModel
    T: np.ndarray

    @property
    def R(self) -> np.ndarray:
        return self.T[:, :3, :3]

    @property
    def p(self) -> np.ndarray:
        return self.T[:, :3, 3]

    @property
    def params(self) -> BodyParams:
        return body_params(self.model)

    @cached_property
    def h(self) -> np.ndarray:
        return matvec(self.R, self.model.axis)

    @cached_property
    def r_c(self) -> np.ndarray:
        """(n, 3, B) R_0i r_ci: from O_i to C_i, world axes."""
        return matvec(self.R, self.params.com)

    @cached_property
    def c(self) -> np.ndarray:
        return self.p + self.r_c

    def inertia_times(self, x: np.ndarray) -> np.ndarray:
        """I_c x in world axes, R I Rᵀ x, with I_c kept in the link frame (n, 3, B)."""
        R = self.R
        return matvec(R, matvec(self.params.inertia, np.einsum("nji...,nj...->ni...", R, x)))

    @cached_property
    def I_c(self) -> np.ndarray:
        """(n, 3, 3, B) R I_c Rᵀ: inertia about C_i in world axes, motor inertia included."""
        R, inertia = self.R, self.params.inertia
        sub = "nijb,njk->nikb" if inertia.ndim == 3 else "nijb,njkb->nikb"
        return np.einsum("nijb,nkjb->nikb", np.einsum(sub, R, inertia), R)

    @cached_property
    def S_lin(self) -> np.ndarray:
        """(n, 3, B) linear part of the joint screws about the base origin: p × h or h."""
        rev = self.model.revolute
        if not rev.any():
            return self.h
        out = cross(self.p, self.h)
        if not rev.all():
            pri = rev == 0
            out[pri] = self.h[pri]
        return out

    @cached_property
    def S_ang(self) -> np.ndarray:
        """(n, 3, B) angular part of the joint screws: h or 0."""
        return self.h * self.model.revolute[:, None, None]

    @cached_property
    def S(self) -> np.ndarray:
        """(n, 6, B) joint screws about the base origin: [p × h; h] or [h; 0]."""
        return np.concatenate((self.S_lin, self.S_ang), axis=1)


def kinematics(model: RobotModel, q: np.ndarray) -> Kinematics:
    """Poses of every frame for ``q`` of shape (n, B) (batch last; real or complex, unchecked).

    T_0i = T_0,parent(i) · T_tree,i · T_joint,i(θ_i), with Rodrigues' formula
    R = 𝓘 + sin θ ĥ + (1 − cos θ) ĥ² for a revolute joint and a translation h θ for a
    prismatic one: the local transform is Σ_k coef_k basis_k with
    coef = [1, sin θ, 1 − cos θ, θ] and basis = [T_tree, R_tree ĥ, R_tree ĥ², R_tree h].
    """
    rev = model.revolute[:, None]
    coef = np.stack(
        (np.ones_like(q), np.sin(q) * rev, (1.0 - np.cos(q)) * rev, q * (1.0 - rev)), axis=1
    )
    local = np.einsum("nkij,nkb->nijb", _local_basis(model), coef)
    if model.n == 1:
        return Kinematics(model, local)
    frames: list[np.ndarray] = []
    for i, p in enumerate(model.parent):
        frames.append(local[i] if p < 0 else np.einsum("ijb,jkb->ikb", frames[p], local[i]))
    return Kinematics(model, np.stack(frames))


def _local_basis(model: RobotModel) -> np.ndarray:
    """(n, 4, 4, 4): the four 4×4 terms of each joint's local transform (cached on the model)."""
    cache = model.__dict__.get("_local_basis")
    if cache is None:
        K, K2 = skew_axes(model)
        R_tree = model.T_tree[:, :3, :3]
        cache = np.zeros((model.n, 4, 4, 4))
        cache[:, 0] = model.T_tree
        cache[:, 1, :3, :3] = R_tree @ K
        cache[:, 2, :3, :3] = R_tree @ K2
        cache[:, 3, :3, 3] = np.einsum("nij,nj->ni", R_tree, model.axis)
        model.__dict__["_local_basis"] = cache
    return cache


def shift_motion(V: np.ndarray, p: np.ndarray) -> np.ndarray:
    """A twist about the base origin → the same twist about point p: [v + ω × p; ω] (…, 6, B)."""
    out = V.copy()
    out[..., :3, :] += cross(V[..., 3:, :], p)
    return out


def _frame(model: RobotModel, frame: str | None) -> tuple[int, np.ndarray]:
    name = model.ee_frame if frame is None else frame
    if name not in model.frames:
        raise DynamicsError(
            "no_frame", who=subject("robot", model.name), frame=name, frames=", ".join(model.frames)
        )
    return model.frames[name]


def frame_T_bl(kin: Kinematics, body: int, T_bf: np.ndarray) -> np.ndarray:
    """(4, 4, B) world pose of a frame fixed to ``body`` at ``T_bf`` (:func:`frame_pose`)."""
    return np.einsum("ijb,jk->ikb", kin.T[body], T_bf)


# ---------------------------------------------------------------------- public functions
@batched(q="n")
def link_poses(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """(…, n, 4, 4) world pose T_0i of every link frame (compiled:
    :func:`app.dynamics.kernels.link_poses_states`; :func:`kinematics` is the numpy route)."""
    return link_poses_states(model, q)


@batched(q="n")
def frame_pose(model: RobotModel, q: np.ndarray, frame: str | None = None) -> np.ndarray:
    """(…, 4, 4) world pose of a named frame (default: the end effector)."""
    body, T_bf = _frame(model, frame)
    if body < 0:
        return np.broadcast_to(T_bf, (q.shape[0], 4, 4)).copy()
    return batch_first(frame_T_bl(kinematics(model, batch_last(q)), body, T_bf))


def partial_jacobians_bl(kin: Kinematics, point: np.ndarray) -> np.ndarray:
    """(n_links, n, 6, B) J_i at a point of each link (n, 3, B), column k = [k, :, :]: the
    kernel of :func:`partial_jacobians` (and of the Lagrangian M)."""
    A = kin.model.ancestors[:, :, None, None]  # (i, k, 1, 1): joint k moves body i
    J = np.where(A, kin.S[None], 0.0)  # (i, k, 6, B)
    # Shift from the base origin to the point: v_point = v_O + ω × point.
    J[:, :, :3] += cross(J[:, :, 3:], point[:, None])
    return J


def _public_jacobians(J: np.ndarray) -> np.ndarray:
    """(i, k, 6, B) → (B, i, 6, k)."""
    return np.ascontiguousarray(J.transpose(3, 0, 2, 1))


@batched(q="n")
def partial_jacobians(model: RobotModel, q: np.ndarray, point: str = "origin") -> np.ndarray:
    """Partial Jacobians J_i(θ) of every link (slide 23): [v_i; ω_i] = J_i θ̇.

    Column k of J_i is [h_k × p_{k,i}; h_k] for a revolute joint k that moves link i,
    [h_k; 0] for a prismatic one, and 0 when joint k does not move link i.

    Args:
        point: "origin" for the velocity of the origin O_i of frame i, "com" for the
            velocity of the centre of mass C_i.

    Returns:
        (…, n, 6, n): link index, [v; ω] row, joint column.
    """
    if point not in ("origin", "com"):
        raise DynamicsError("jacobian_point", got=repr(point))
    kin = kinematics(model, batch_last(q))
    return _public_jacobians(partial_jacobians_bl(kin, kin.p if point == "origin" else kin.c))


def ee_point_bl(kin: Kinematics, frame: str | None) -> tuple[int, np.ndarray]:
    """(body, p) of a named frame (default the end effector): the body it is fixed to and its
    origin's world position p (3, B). Raises DynamicsError for a frame fixed to the base."""
    body, T_bf = _frame(kin.model, frame)
    if body < 0:
        raise DynamicsError("frame_on_base", frame=str(frame))
    return body, frame_T_bl(kin, body, T_bf)[:3, 3]


def ee_jacobian_bl(kin: Kinematics, frame: str | None = None) -> np.ndarray:
    """(6, n, B) geometric Jacobian of a frame, internal layout: :func:`ee_jacobian`'s kernel."""
    body, p_e = ee_point_bl(kin, frame)
    S = np.where(kin.model.ancestors[body][:, None, None], kin.S, 0.0)  # (n, 6, B)
    return shift_motion(S, p_e[None]).transpose(1, 0, 2)


@batched(q="n")
def ee_jacobian(model: RobotModel, q: np.ndarray, frame: str | None = None) -> np.ndarray:
    """(…, 6, n) geometric Jacobian of a frame (default the end effector): [v; ω] = J θ̇.

    v is the velocity of the frame's origin, ω the angular velocity, both in world axes.
    Computed by the compiled kernel :func:`app.dynamics.kernels.jacobian_states`
    (:func:`ee_jacobian_bl` is the numpy route).
    """
    body, T_bf = _frame(model, frame)
    if body < 0:  # a frame fixed to the base: refused with the numpy route's coded error
        return batch_first(ee_jacobian_bl(kinematics(model, batch_last(q)), frame))
    return jacobian_states(model, q, body, T_bf[:3, 3])


def body_velocities(kin: Kinematics, qd: np.ndarray) -> tuple[np.ndarray, ...]:
    """V_i = Σ_{k moves i} S_k θ̇_k, every body's twist about the base origin.

    Args:
        qd: (n, B) θ̇, batch last.

    Returns:
        (v, ω, v_J, ω_J), each (n, 3, B): the twist V_i = [v; ω] and the joint's own
        contribution S_i θ̇_i = [v_J; ω_J].
    """
    m = kin.model
    tree = (m.parent, m.is_chain)
    qd3 = qd[:, None, :]
    vJ, wJ = kin.S_lin * qd3, kin.S_ang * qd3
    return ancestor_sum(*tree, vJ), ancestor_sum(*tree, wJ), vJ, wJ


def velocity_product(v, w, vJ, wJ) -> tuple[np.ndarray, np.ndarray]:
    """V ×m V_J = [ω × v_J + v × ω_J; ω × ω_J], the spatial motion cross product.

    With V the body's own twist and V_J = S_i θ̇_i this is the slides' a_i term (in base-origin
    form): the acceleration the joint motion produces because the joint axis itself moves. It
    also holds the prismatic Coriolis term 2 θ̇_i ω_{i−1} × h_i that the slides leave out.
    """
    return cross(w, vJ) + cross(v, wJ), cross(w, wJ)


@batched(q="n", qd="n")
def ee_jacobian_dot_qd(
    model: RobotModel, q: np.ndarray, qd: np.ndarray, frame: str | None = None
) -> np.ndarray:
    """(…, 6) J̇θ̇ of a frame (default the end effector): its acceleration when θ̈ = 0, g = 0.

    Slide 61, use 5: the forward sweep with α_0 = 0 and θ̈ = 0 gives α_{n+1} = J̇θ̇. The
    linear part is the classical acceleration of the frame's origin.
    """
    kin = kinematics(model, batch_last(q))
    body, p_e = ee_point_bl(kin, frame)
    v, w, vJ, wJ = body_velocities(kin, batch_last(qd))
    c_lin, c_ang = velocity_product(v, w, vJ, wJ)
    moves = model.ancestors[body][:, None, None]
    a = np.where(moves, c_lin, 0.0).sum(axis=0)  # spatial acceleration about O
    wd = np.where(moves, c_ang, 0.0).sum(axis=0)
    w = w[body]
    v_e = v[body] + cross(w, p_e)
    return batch_first(np.concatenate((a + cross(wd, p_e) + cross(w, v_e), wd), axis=0))


def quaternions(R: np.ndarray) -> np.ndarray:
    """(…, 4) unit quaternions (w, x, y, z) of rotation matrices R (…, 3, 3), w ≥ 0.

    Shepperd's method, vectorised: from the largest of 1 + tr R, 1 + 2R_kk − tr R (k = x, y, z),
    so that the division is always by a number ≥ 1/2.
    """
    R = np.asarray(R, dtype=float)
    tr = R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2]
    d = np.stack([tr, R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]], axis=-1)
    k = np.argmax(d, axis=-1)
    s01, s02, s12 = (
        R[..., 0, 1] + R[..., 1, 0],
        R[..., 0, 2] + R[..., 2, 0],
        R[..., 1, 2] + R[..., 2, 1],
    )
    a01, a02, a12 = (
        R[..., 1, 0] - R[..., 0, 1],
        R[..., 0, 2] - R[..., 2, 0],
        R[..., 2, 1] - R[..., 1, 2],
    )
    cases = np.stack(
        [
            np.stack([1 + tr, a12, a02, a01], axis=-1),
            np.stack([a12, 1 + 2 * R[..., 0, 0] - tr, s01, s02], axis=-1),
            np.stack([a02, s01, 1 + 2 * R[..., 1, 1] - tr, s12], axis=-1),
            np.stack([a01, s02, s12, 1 + 2 * R[..., 2, 2] - tr], axis=-1),
        ],
        axis=-2,
    )
    Q = np.take_along_axis(cases, k[..., None, None], axis=-2)[..., 0, :]
    Q /= np.linalg.norm(Q, axis=-1, keepdims=True)
    return np.where(Q[..., :1] < 0, -Q, Q)
