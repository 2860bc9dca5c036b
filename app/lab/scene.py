"""One session's 3-D scene, on its own ``client.scene`` (no other tab sees it).

Scene tree (all under ``/lab``, removed as one when the robot changes):

- ``/lab/urdf/...``: the robot's URDF visuals through :class:`viser.extras.ViserUrdf`, when the
  model file is a URDF with visuals;
- ``/lab/links/b0/…/b{i}``: body i's frame, nested below its parent's (:func:`body_nodes`) and
  posed in the parent's frame (T_tree,i · T_joint,i(θ_i), :class:`LocalPoses`), and below it
  what moves with the body, in its frame: the arm drawn from the model itself when
  there are no URDF visuals (``joint``: a cylinder on the joint axis; ``rod{k}``: a rod from O_i
  to each child's origin), ``axes``: frame i's axes (toggled, with ``b{ee}/ee``, the
  end-effector frame), ``inertia``: the centre of mass C_i and the inertia ellipsoid
  (toggled);
- ``/lab/force``: the end-effector force f_ext as an arrow from the end-effector origin (added
  the first time a force is shown, hidden when the force is off).

Poses come from the model's tree (T_tree,i · T_joint,i(θ_i), the factors of
:func:`app.dynamics.link_poses`), except the URDF visuals, which ViserUrdf poses from the same
URDF (the two agree to 1e-15, checked in the tests).

Speed (a running simulation reposes every tab ~30 times a second): a frame costs one message per
moving joint (the body nodes are nested, so a revolute joint sends its orientation only; what
hangs below a node follows in the browser; the Puma: 6 messages instead of 10 for world poses),
the local poses are a few float operations per body, the URDF's moving joint frames are posed
here from each joint's origin and axis (T = T_origin · Rot(h, θ), what yourdfpy computes; the
fixed ones once), a hidden layer is not reposed by a simulation tick
(:meth:`RobotScene.update_pose` with ``visible_only``; it catches up when shown), and with viser
1.1 the pose messages are queued directly and only for what changed (viser's public setters
compare every vector with ``np.allclose`` first, which costs more than the message). The URDF is read and parsed by the engine (:func:`app.dynamics.urdf.parse_urdf`: no DOCTYPE or
entity, meshes only from the robot's folder), once per robot: :class:`UrdfVisuals` is shared by every
session of that robot behind a lock, since ViserUrdf poses the meshes through yourdfpy's
mutable configuration.
"""

from __future__ import annotations

import logging
import math
import threading
from pathlib import Path

import numpy as np
import trimesh
import viser
import viser.transforms as vtf
from viser.extras import ViserUrdf

from app.dynamics import RobotModel, frame_pose, link_poses, principal_axes, rpy_matrix
from app.dynamics.kinematics import quaternions
from app.dynamics.library import RobotInfo
from app.dynamics.urdf import parse_urdf, read_urdf_file

log = logging.getLogger(__name__)

_COLOURS = [(51, 115, 204), (242, 140, 38), (60, 160, 90), (170, 80, 170), (200, 60, 60)]


# ------------------------------------------------------------------------------ geometry


def robot_size(model: RobotModel) -> float:
    """A length for the robot (m): the sum of the frame offsets, at least 0.3 m, and at least
    4 radii of gyration of its bodies (a free body's frames do not move apart: its size is
    its own, e.g. the free box's 0.3 m × 0.2 m × 0.1 m)."""
    offsets = np.linalg.norm(model.T_tree[:, :3, 3], axis=1).sum()
    mass = np.asarray(model.mass, dtype=float).reshape(-1)
    trace = np.trace(np.asarray(model.inertia, dtype=float).reshape(-1, 3, 3), axis1=1, axis2=2)
    heavy = mass > 0
    gyration = float(np.sqrt(np.max(trace[heavy] / mass[heavy]))) if heavy.any() else 0.0
    return max(0.3, float(offsets + np.linalg.norm(model.T_ee[:3, 3])), 4.0 * gyration)


def body_nodes(model: RobotModel, root: str = "/lab") -> list[str]:
    """Each body's scene node, nested as the tree is: ``{root}/links/b0/b1/…`` (body i below
    its parent's node, a root body below ``{root}/links``), so that a node is posed in its
    parent's frame and a revolute joint moves one orientation."""
    names: list[str] = []
    for i, p in enumerate(model.parent):
        if p >= i:
            raise ValueError(f"body {i}'s parent {p} comes after it")
        names.append(f"{names[p] if p >= 0 else root + '/links'}/b{i}")
    return names


class LocalPoses:
    """Each body's pose in its parent's frame, T_tree,i · T_joint,i(θ_i) (the factor
    :func:`app.dynamics.link_poses` multiplies onto the parent's), as quaternions (w, x, y, z)
    and positions, on Python floats: a revolute joint turns q_tree,i by (cos θ/2, h sin θ/2)
    and keeps p_tree,i; a prismatic one keeps q_tree,i and moves p_tree,i + R_tree,i h θ."""

    def __init__(self, model: RobotModel):
        T = np.asarray(model.T_tree, dtype=float)
        h = np.asarray(model.axis, dtype=float)
        self.q_tree = quaternions(T[:, :3, :3]).tolist()
        self.p_tree = T[:, :3, 3].tolist()
        self.axis = h.tolist()
        self.slide = np.einsum("kij,kj->ki", T[:, :3, :3], h).tolist()  # R_tree h
        self.revolute = [jt == "revolute" for jt in model.joint_type]

    def at(self, q) -> tuple[list, list]:
        """([w, x, y, z] per body, [x, y, z] per body) at θ."""
        Q, P = [], []
        for i, theta in enumerate(np.asarray(q, dtype=float).tolist()):
            w1, x1, y1, z1 = self.q_tree[i]
            if self.revolute[i]:
                c, s = math.cos(0.5 * theta), math.sin(0.5 * theta)
                hx, hy, hz = self.axis[i]
                x2, y2, z2 = s * hx, s * hy, s * hz
                Q.append([
                    w1 * c - x1 * x2 - y1 * y2 - z1 * z2,
                    w1 * x2 + x1 * c + y1 * z2 - z1 * y2,
                    w1 * y2 - x1 * z2 + y1 * c + z1 * x2,
                    w1 * z2 + x1 * y2 - y1 * x2 + z1 * c,
                ])  # fmt: skip
                P.append(self.p_tree[i])
            else:
                Q.append(self.q_tree[i])
                (px, py, pz), (sx, sy, sz) = self.p_tree[i], self.slide[i]
                P.append([px + sx * theta, py + sy * theta, pz + sz * theta])
        return Q, P


def wxyz(R: np.ndarray) -> np.ndarray:
    """Quaternion (w, x, y, z) of rotation matrix R."""
    return vtf.SO3.from_matrix(np.asarray(R, dtype=float)).wxyz


def rotations(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(k, 3, 3) Rodrigues' rotations about unit axes (k, 3) by angles (k,)."""
    K = np.zeros((len(angle), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -axis[:, 2], axis[:, 1], -axis[:, 0]
    K = K - np.swapaxes(K, 1, 2)
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * K + (1 - c) * (K @ K)


_FAST_POSES = viser.__version__.startswith("1.1.")


def set_poses(handles, Q, p) -> None:
    """Set scene nodes' orientations Q (k, 4) and positions p (k, 3) (arrays or lists).

    With viser 1.1 the messages are queued directly (what the public setters do after their
    ``np.allclose`` check), and only for what changed: a link whose origin stays put while the
    arm moves (the first links of most arms: 2 of the Puma's 6 positions) sends its orientation
    alone. Otherwise the public setters are used.
    """
    if not _FAST_POSES:
        for handle, q, x in zip(handles, Q, p, strict=True):
            handle.wxyz, handle.position = q, x
        return
    from viser import _messages

    Q = Q.tolist() if isinstance(Q, np.ndarray) else Q
    p = p.tolist() if isinstance(p, np.ndarray) else p
    for handle, q, x in zip(handles, Q, p, strict=True):
        impl = handle._impl
        if impl.removed:
            continue
        if impl.wxyz.tolist() != q:
            impl.wxyz[:] = q
            impl.api._queue_scene_message(_messages.SetOrientationMessage(impl.name, tuple(q)))
        if impl.position.tolist() != x:
            impl.position[:] = x
            impl.api._queue_scene_message(_messages.SetPositionMessage(impl.name, tuple(x)))


def plot_arrays(data: tuple[np.ndarray, ...]) -> tuple[np.ndarray, ...]:
    """A plot's arrays as they are sent: float32, and never without a sample. A uPlot that the
    page first draws with no x values keeps NaN x bounds for good (viser 1.1's client keeps
    the x range relative to the data's, and the empty data's span is −inf): its curves never
    show. An empty plot is sent one sample at t = 0 with NaN values instead (nothing drawn)."""
    if len(data[0]) == 0:
        return (np.zeros(1, np.float32), *(np.full(1, np.nan, np.float32) for _ in data[1:]))
    return tuple(np.asarray(a, dtype=np.float32) for a in data)


def set_plot_data(handle, data: tuple[np.ndarray, ...]) -> None:
    """Send a uPlot handle new data (what ``handle.data = data`` does, with viser 1.1 without
    its per-element type casting and comparison: a tab's plots are the heaviest thing a
    simulation sends).

    The samples go as float32 (7 significant digits, more than a plot of 300 px can show; a
    numpy array is sent raw, outside the message's compression, so this halves a plot's
    bytes); the numbers a student reads are in the panels, in double precision."""
    data = plot_arrays(data)
    if not _FAST_POSES:
        handle.data = data
        return
    from viser import _messages

    impl = handle._impl
    if impl.removed:
        return
    impl.props.data = data
    impl.gui_api._websock_interface.queue_message(
        _messages.GuiUpdateMessage(impl.uuid, {"data": data})
    )


def inertia_ellipsoid(mass: float, I_c: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Semi-axes (3,) and axes R (3, 3) of the uniform solid ellipsoid with mass m and I_c.

    For semi-axes a_k the ellipsoid has I_1 = m(a_2² + a_3²)/5, so
    a_k² = 5 (I_1 + I_2 + I_3 − 2 I_k) / (2m), along the principal axes of I_c (columns of R).
    A tensor that violates the triangle inequality has no such ellipsoid: its short axes are
    drawn at a small size. None for a massless body.
    """
    if not mass > 0:
        return None
    moments, R = principal_axes(I_c)
    a2 = 5.0 * (moments.sum() - 2.0 * moments) / (2.0 * mass)
    floor = 1e-3 * max(float(np.sqrt(max(a2.max(), 0.0))), 1e-3)
    return np.maximum(np.sqrt(np.clip(a2, 0.0, None)), floor), R


def plane_normal(model: RobotModel, q: np.ndarray) -> np.ndarray | None:
    """Unit normal of a planar arm's plane of motion at θ (world axes), or None.

    The first revolute joint's axis (a planar arm's revolute axes are all normal to its
    plane), else the cross product of the first two non-parallel prismatic axes.
    """
    P = link_poses(model, q)
    h = np.einsum("nij,nj->ni", P[:, :3, :3], model.axis)
    revolute = [h[i] for i, jt in enumerate(model.joint_type) if jt == "revolute"]
    if revolute:
        return revolute[0] / np.linalg.norm(revolute[0])
    prismatic = [h[i] for i, jt in enumerate(model.joint_type) if jt == "prismatic"]
    for a in prismatic[1:]:
        n = np.cross(prismatic[0], a)
        if np.linalg.norm(n) > 1e-6:
            return n / np.linalg.norm(n)
    return None


def camera_pose(
    model: RobotModel, view: str, q: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(position, look_at, up) of the camera that opens the robot's view.

    Planar arms: on the plane's normal, on the side from which positive joint rotations turn
    counter-clockwise, with "up" against gravity. Spatial arms: an oblique view to orbit from.
    """
    P = link_poses(model, q)
    points = np.vstack([P[:, :3, 3], frame_pose(model, q)[:3, 3], np.zeros(3)])
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    size = robot_size(model)
    g = np.asarray(model.gravity, dtype=float)
    up = -g / np.linalg.norm(g) if np.linalg.norm(g) > 0 else np.array([0.0, 0.0, 1.0])
    normal = plane_normal(model, q) if view == "planar" else None
    if normal is not None:
        up_in_plane = up - (up @ normal) * normal
        if np.linalg.norm(up_in_plane) < 1e-6:  # a horizontal plane: seen from above
            helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.eye(3)[1]
            up_in_plane = helper - (helper @ normal) * normal
        up_in_plane /= np.linalg.norm(up_in_plane)
        return centre + 2.2 * size * normal, centre, up_in_plane
    direction = np.array([1.0, -1.3, 0.8])
    return centre + 1.6 * size * direction / np.linalg.norm(direction), centre, up


def set_camera(client: viser.ClientHandle, model: RobotModel, view: str, q: np.ndarray) -> None:
    """Point this client's camera at the robot (see :func:`camera_pose`)."""
    position, look_at, up = camera_pose(model, view, q)
    camera = client.camera
    camera.up_direction = up
    camera.position = position
    camera.look_at = look_at


# ------------------------------------------------------------------------------ URDF visuals


def mesh_folder(info: RobotInfo) -> Path:
    """The folder a robot's meshes are read from (what :func:`app.dynamics.load_robot` uses:
    ``RobotInfo.mesh_dir``, else the model file's folder)."""
    return info.mesh_dir if info.mesh_dir is not None else info.model_file.parent


class UrdfVisuals:
    """A robot's URDF visuals, parsed once and shared by every session of that robot.

    ViserUrdf poses its meshes by setting yourdfpy's configuration and reading transforms
    back: :attr:`lock` makes that pair atomic across sessions (threads).
    """

    def __init__(self, urdf, locked: dict[str, float]):
        self.urdf = urdf
        self.lock = threading.Lock()
        self.locked = dict(locked)

    @classmethod
    def load(cls, info: RobotInfo) -> UrdfVisuals | None:
        """The visuals of ``info``'s URDF, or None for a DH table or a URDF with no visuals.

        Raises:
            RobotFileError: a file the engine would refuse (size, DOCTYPE, entities, a mesh
                outside the robot's folder).
        """
        path = info.model_file
        if path.suffix.lower() != ".urdf":
            return None
        # The engine's reading: size cap, no DOCTYPE or entity, meshes only from the folder.
        urdf = parse_urdf(read_urdf_file(path), str(path), mesh_dir=mesh_folder(info))
        if urdf.scene is None or not urdf.scene.geometry:
            return None
        locked = dict(info.meta.get("locked_joints") or {})
        return cls(urdf, locked)

    def configuration(self, model: RobotModel, q: np.ndarray) -> np.ndarray:
        """yourdfpy's actuated-joint vector for the engine's θ (locked joints at their value)."""
        names = self.urdf.actuated_joint_names
        index = {j: k for k, j in enumerate(model.joint_names)}
        return np.array(
            [float(q[index[j]]) if j in index else float(self.locked.get(j, 0.0)) for j in names]
        )


# ------------------------------------------------------------------------------ the scene


class Layer:
    """Scene nodes shown and hidden together (the link frames; the CoM and ellipsoids)."""

    def __init__(self, handles: list, visible: bool):
        self.handles = list(handles)
        self.visible = visible

    @property
    def visible(self) -> bool:
        return self._visible

    @visible.setter
    def visible(self, value: bool) -> None:
        self._visible = bool(value)
        for handle in self.handles:
            handle.visible = self._visible


class RobotScene:
    """The robot of one session on ``client.scene``: arm, link frames, CoM and ellipsoids.

    Build it with the session's model and state; then call :meth:`update_pose` when θ
    changes, :meth:`update_inertia` when a link's mass properties change, and
    :meth:`remove` before building another robot's scene.
    """

    ROOT = "/lab"

    def __init__(
        self,
        client: viser.ClientHandle,
        model: RobotModel,
        q: np.ndarray,
        visuals: UrdfVisuals | None,
        *,
        show_frames: bool = True,
        show_inertia: bool = False,
    ):
        self.client = client
        self.visuals = visuals
        self.size = robot_size(model)
        scene = client.scene
        self.root = scene.add_frame(self.ROOT, show_axes=False)
        self.urdf: ViserUrdf | None = None
        self.bodies: list[viser.FrameHandle] = []
        self._urdf_joints: list | None = None
        # One node per body, below its parent's and posed in its frame; what moves with a body
        # hangs below it (the drawn arm, its frame's axes, its CoM and ellipsoid), so a frame
        # of the simulation costs one message per moving joint (an orientation, or a prismatic
        # joint's position).
        scene.add_frame(f"{self.ROOT}/links", show_axes=False)
        self.nodes = body_nodes(model, self.ROOT)
        self._local = LocalPoses(model)
        self.links = [scene.add_frame(name, show_axes=False) for name in self.nodes]
        if visuals is not None:
            with visuals.lock:
                visuals.urdf.update_cfg(visuals.configuration(model, q))
                self.urdf = ViserUrdf(client, visuals.urdf, root_node_name=f"{self.ROOT}/urdf")
                self.urdf.update_cfg(visuals.configuration(model, q))  # the fixed joints too
            self._urdf_joints = self._moving_urdf_joints(model)
        else:
            self._draw_arm(model)
        L = self.size
        self.frames = [
            scene.add_frame(f"{name}/axes", axes_length=0.12 * L, axes_radius=0.006 * L)
            for name in self.nodes
        ]
        T_ee = np.asarray(model.T_ee, dtype=float)
        self.ee_frame = scene.add_frame(
            f"{self.nodes[model.ee_body]}/ee",
            axes_length=0.08 * L,
            axes_radius=0.004 * L,
            wxyz=wxyz(T_ee[:3, :3]),
            position=T_ee[:3, 3],
        )
        self.frames_root = Layer([*self.frames, self.ee_frame], show_frames)
        self.inertia_frames = [
            scene.add_frame(f"{name}/inertia", show_axes=False) for name in self.nodes
        ]
        self.coms: list = []
        self.ellipsoids: list = []
        for i in range(model.n):
            base = f"{self.nodes[i]}/inertia"
            self.coms.append(
                scene.add_icosphere(
                    f"{base}/com", radius=0.015 * L, color=(20, 20, 20), subdivisions=2
                )
            )
            self.ellipsoids.append(
                scene.add_icosphere(
                    f"{base}/ellipsoid",
                    radius=1.0,
                    color=_COLOURS[i % len(_COLOURS)],
                    opacity=0.35,
                    subdivisions=3,
                    cast_shadow=False,
                )
            )
        self.inertia_root = Layer(self.inertia_frames, show_inertia)
        self._solids: dict[int, object] = {}
        self._solid_keys: dict[int, tuple] = {}
        self.force = None
        self._last_pose: tuple | None = None
        self.update_inertia(model)
        self.update_pose(model, q)

    # ---------------------------------------------------------------- the drawn arm
    def _draw_arm(self, model: RobotModel) -> None:
        """A cylinder on each joint axis and a rod from O_λ(i) to O_i (DH tables, fallback)."""
        scene = self.client.scene
        L = self.size
        r_rod, r_joint, h_joint = 0.02 * L, 0.035 * L, 0.1 * L
        self.bodies = list(self.links)
        for i in range(model.n):
            colour = _COLOURS[i % len(_COLOURS)]
            axis = np.asarray(model.axis[i], dtype=float)
            if model.joint_type[i] == "revolute":
                joint = trimesh.creation.cylinder(
                    radius=r_joint, segment=[-0.5 * h_joint * axis, 0.5 * h_joint * axis]
                )
            else:
                joint = trimesh.creation.box(extents=[2 * r_joint] * 3)
            scene.add_mesh_simple(
                f"{self.nodes[i]}/joint", joint.vertices, joint.faces, color=(150, 150, 158)
            )
            p = model.parent[i]
            parent = f"{self.ROOT}/links" if p < 0 else self.nodes[p]
            end = np.asarray(model.T_tree[i][:3, 3], dtype=float)
            self._rod(f"{parent}/rod{i}", end, r_rod, colour if p >= 0 else (170, 170, 176))
        ee = np.asarray(model.T_ee[:3, 3], dtype=float)
        self._rod(f"{self.nodes[model.ee_body]}/rod_ee", ee, r_rod, (150, 150, 158))

    def _rod(self, name: str, end: np.ndarray, radius: float, colour) -> None:
        if np.linalg.norm(end) < 1e-6:
            return
        rod = trimesh.creation.cylinder(radius=radius, segment=[np.zeros(3), end])
        self.client.scene.add_mesh_simple(name, rod.vertices, rod.faces, color=colour)

    # ---------------------------------------------------------------- updates
    def _moving_urdf_joints(self, model: RobotModel):
        """(frame handles, origins (k, 4, 4), axes (k, 3), prismatic (k,), engine index (k,)) of
        the URDF joints that move with θ; the others keep the pose ViserUrdf gave them. None:
        pose through ViserUrdf.update_cfg (a mimic joint, a scale, another viser)."""
        frames = getattr(self.urdf, "_joint_frames", None)
        joints = getattr(self.urdf, "_joint_map_values", None)
        if frames is None or joints is None or getattr(self.urdf, "_scale", 1.0) != 1.0:
            return None
        index = {j: k for k, j in enumerate(model.joint_names)}
        moving = []
        for joint, frame in zip(joints, frames, strict=True):
            if joint.name not in index:
                continue
            if getattr(joint, "mimic", None) is not None:
                return None
            if joint.type not in ("revolute", "continuous", "prismatic"):
                return None
            origin = np.eye(4) if joint.origin is None else np.asarray(joint.origin, dtype=float)
            axis = np.asarray(joint.axis, dtype=float)
            axis = axis / np.linalg.norm(axis)
            moving.append((frame, origin, axis, joint.type == "prismatic", index[joint.name]))
        if not moving:
            return None
        handles, origins, axes, prismatic, idx = zip(*moving, strict=True)
        return list(handles), np.array(origins), np.array(axes), np.array(prismatic), np.array(idx)

    def _pose_urdf(self, model: RobotModel, q: np.ndarray) -> None:
        if self.urdf is None or self.visuals is None:
            return
        if self._urdf_joints is None:
            with self.visuals.lock:
                self.urdf.update_cfg(self.visuals.configuration(model, q))
            return
        handles, origins, axes, prismatic, idx = self._urdf_joints
        x = np.asarray(q, dtype=float)[idx]
        R0, p0 = origins[:, :3, :3], origins[:, :3, 3]
        R = R0 @ rotations(axes, np.where(prismatic, 0.0, x))
        p = p0 + np.einsum("kij,kj->ki", R0, axes * np.where(prismatic, x, 0.0)[:, None])
        set_poses(handles, quaternions(R), p)

    def update_pose(self, model: RobotModel, q: np.ndarray, visible_only: bool = False) -> None:
        """Pose everything at θ: each body's node in its parent's frame (:class:`LocalPoses`).

        ``visible_only``: leave the hidden layers (frames, CoM/ellipsoids) as they are; they are
        posed when shown (a simulation tick does this; a student's input poses everything).
        """
        self._last_pose = (model, np.array(q, dtype=float))
        # With URDF visuals the body nodes carry only the optional layers.
        shown = self.bodies or self.frames_root.visible or self.inertia_root.visible
        with self.client.atomic():
            self._pose_urdf(model, q)
            if shown or not visible_only:
                set_poses(self.links, *self._local.at(q))

    def show_solids(self, model: RobotModel, solids: dict) -> None:
        """Draw the solid each edited link was given in the inertia editor, translucent,
        centred at its C_i and turned by R = Rz(yaw) Ry(pitch) Rx(roll) (frame i's axes);
        remove the others.

        ``solids``: {link: :class:`~app.lab.state.Solid`}: shape "box" (l, w, h), "cylinder"
        (r, h), "sphere" (r,) or "rod" (l,), m; rpy in degrees; axes along frame i's after R
        (a cylinder's and a rod's along z)."""
        scene = self.client.scene
        with self.client.atomic():
            keys = {i: (v.shape, tuple(v.sizes), tuple(v.rpy)) for i, v in solids.items()}
            for i, handle in list(self._solids.items()):
                if keys.get(i) != self._solid_keys.get(i):
                    handle.remove()
                    del self._solids[i]
            for i, solid in solids.items():
                key, shape, sizes = keys[i], solid.shape, solid.sizes
                R = rpy_matrix(np.radians(solid.rpy))
                com = np.asarray(model.com[i], dtype=float)
                if i in self._solids:
                    self._solids[i].position = com
                    continue
                name = f"{self.nodes[i]}/solid"
                colour = _COLOURS[i % len(_COLOURS)]
                q = wxyz(np.asarray(R, dtype=float))
                if shape == "box":
                    handle = scene.add_box(
                        name, colour, tuple(sizes), opacity=0.45, wxyz=q, position=com
                    )
                elif shape == "sphere":
                    handle = scene.add_icosphere(
                        name, radius=sizes[0], color=colour, opacity=0.45, position=com
                    )
                else:
                    r, h = (
                        (sizes[0], sizes[1])
                        if shape == "cylinder"
                        else (0.01 * self.size, sizes[0])
                    )
                    mesh = trimesh.creation.cylinder(radius=r, height=h, sections=32)
                    handle = scene.add_mesh_simple(
                        name,
                        mesh.vertices,
                        mesh.faces,
                        color=colour,
                        opacity=0.45,
                        wxyz=q,
                        position=com,
                    )
                self._solids[i] = handle
                self._solid_keys[i] = key

    def show_ee_ellipsoid(self, centre, semi_axes, R) -> None:
        """The end-effector inertia ellipsoid at ``centre`` (world), semi-axes (3,) m along
        the columns of R (world axes); None hides it."""
        scene = self.client.scene
        if centre is None:
            if getattr(self, "_ee_ellipsoid", None) is not None:
                self._ee_ellipsoid.visible = False
            return
        if getattr(self, "_ee_ellipsoid", None) is None:
            self._ee_ellipsoid = scene.add_icosphere(
                f"{self.ROOT}/ee_inertia",
                radius=1.0,
                color=(200, 60, 60),
                opacity=0.3,
                subdivisions=3,
                cast_shadow=False,
            )
        with self.client.atomic():
            e = self._ee_ellipsoid
            e.position = np.asarray(centre, dtype=float)
            e.wxyz = wxyz(R)
            e.scale = tuple(float(a) for a in semi_axes)
            e.visible = True

    def update_inertia(self, model: RobotModel) -> None:
        """Move each CoM sphere to r_ci and shape each ellipsoid from m_i and I_c (frame i)."""
        with self.client.atomic():
            for i in range(model.n):
                com = np.asarray(model.com[i], dtype=float)
                self.coms[i].position = com
                shape = inertia_ellipsoid(float(model.mass[i]), model.inertia[i])
                if shape is None:
                    self.ellipsoids[i].visible = False
                    continue
                semi_axes, R = shape
                self.ellipsoids[i].position = com
                self.ellipsoids[i].wxyz = wxyz(R)
                self.ellipsoids[i].scale = tuple(float(a) for a in semi_axes)
                self.ellipsoids[i].visible = True

    def show_force(self, model: RobotModel, q: np.ndarray, force: np.ndarray | None) -> None:
        """Draw force ``force`` (3,) N, world axes, as an arrow from the end-effector origin at
        θ (None: hide it). Its length is 0.4 L per m·g of the whole arm (L the robot's size),
        between 0.05 L and 1.5 L, so it reads the same on a light and a heavy robot."""
        if force is None or not np.any(force):
            if self.force is not None:
                self.force.visible = False
            return
        force = np.asarray(force, dtype=float)
        L = self.size
        weight = max(float(np.sum(np.asarray(model.mass))) * 9.81, 1e-6)
        size = float(np.linalg.norm(force))
        length = float(np.clip(0.4 * L * size / weight, 0.05 * L, 1.5 * L))
        points = np.array([[np.zeros(3), force / size * length]])
        origin = frame_pose(model, q)[:3, 3]
        if self.force is None:
            self.force = self.client.scene.add_arrows(
                f"{self.ROOT}/force",
                points=points,
                colors=(220, 30, 30),
                shaft_radius=0.012 * L,
                head_radius=0.03 * L,
                head_length=0.08 * L,
                position=origin,
            )
            return
        with self.client.atomic():
            self.force.points = points
            self.force.position = origin
            self.force.visible = True

    def show(self, *, frames: bool | None = None, inertia: bool | None = None) -> None:
        """Toggle the link frames and the CoM/ellipsoid layer."""
        if frames is not None:
            self.frames_root.visible = frames
        if inertia is not None:
            self.inertia_root.visible = inertia
        if self._last_pose is not None:  # hidden layers were not posed by the ticks
            self.update_pose(*self._last_pose)

    def remove(self) -> None:
        """Remove this robot from the client's scene (the whole ``/lab`` subtree)."""
        self.root.remove()
