"""The robot library: one folder per robot in ``robots/``, plus extras from installed packages.

A robot folder holds the model file (``robot.urdf``, or a DH table ``*.dh.yaml``) and a
``robot.yaml`` with what URDF has no room for. Every key of ``robot.yaml`` is optional::

    title: {pt: "Braço planar 2R", en: "Planar 2R arm"}
    description: {pt: "...", en: "..."}
    model: robot.urdf                  # the model file in this folder (default robot.urdf)
    view: planar                       # planar (the lab opens in a side view) or spatial
    kind: arm                          # arm, or free_body (one free rigid body, §3)
    ee_frame: tip                      # where f_ext acts (default: farthest leaf link)
    gravity: [0, 0, -9.81]             # world frame, m/s²
    rotor_inertia: {joint1: 1.0e-4}    # I_m, kg·m², per joint name (revolute joints)
    reduction: {joint1: 50}            # N (θ_motor = N θ)
    friction: {joint1: 0.1}            # viscous F, overrides URDF <dynamics damping>
    locked_joints: {finger: 0.0}       # joints to lock at a value
    home: {joint1: 0.0}                # default pose, rad or m (missing joints: 0)
    poses: {ready: {joint1: 0.5}}      # named poses
    lessons: [5, 6, 10]                # lessons (SYLLABUS topics) that use it
    closed_chain: {...}                # a constraint the lab and lessons enforce (§16)
    free_body: {...}                   # for kind: free_body, the body's shape and mass

Extras: when the pip package ``example-robot-data`` is installed, its UR5 (``ur5``) and Panda
(``panda``, fingers locked) are listed too, read from the package's own files (not copied).
"""

from __future__ import annotations

import dataclasses
import importlib.metadata
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .errors import RobotFileError
from .inertia import triangle_inequality_violation
from .model import RobotModel
from .urdf import balance_inertia_tensor, load_urdf

ROBOTS_DIR = Path(os.environ.get("DINAMICA_ROBOTS", Path(__file__).resolve().parents[2] / "robots"))

_YAML_KEYS = {
    "title",
    "description",
    "model",
    "view",
    "kind",
    "ee_frame",
    "gravity",
    "rotor_inertia",
    "reduction",
    "friction",
    "locked_joints",
    "home",
    "poses",
    "lessons",
    "closed_chain",
    "free_body",
}

# example-robot-data's files (inside the installed distribution) and how to load them.
_EXTRAS = {
    "ur5": {
        "file": "robots/ur_description/urdf/ur5_robot.urdf",
        "locked_joints": None,
        "title": {"pt": "UR5 (Universal Robots)", "en": "UR5 (Universal Robots)"},
    },
    "panda": {
        "file": "robots/panda_description/urdf/panda.urdf",
        "locked_joints": {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0},
        "title": {"pt": "Franka Panda (dedos travados)", "en": "Franka Panda (fingers locked)"},
    },
}


def example_robot_urdf(name: str) -> Path:
    """Path of the UR5 or Panda URDF inside the installed ``example-robot-data`` package.

    Raises:
        RobotFileError: the package is not installed, or the file is not in it.
    """
    if name not in _EXTRAS:
        raise RobotFileError("no_extra", robot=name, extras=", ".join(_EXTRAS))
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        raise RobotFileError("extra_needs_package", robot=name) from None
    want = _EXTRAS[name]["file"]
    for f in dist.files or ():
        if str(f).endswith(want):
            return Path(dist.locate_file(f))
    raise RobotFileError("extra_file_missing", file=want)


def _extras_available() -> list[str]:
    try:
        importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return []
    return list(_EXTRAS)


def _library_folders() -> list[str]:
    if not ROBOTS_DIR.is_dir():
        return []
    return sorted(
        p.name
        for p in ROBOTS_DIR.iterdir()
        if p.is_dir() and ((p / "robot.yaml").is_file() or (p / "robot.urdf").is_file())
    )


def robot_names(extras: bool = True) -> list[str]:
    """Names of the robots of the library folder, then the available extras (UR5, Panda)."""
    return _library_folders() + (_extras_available() if extras else [])


@dataclasses.dataclass(frozen=True)
class RobotInfo:
    """What the library knows about a robot besides its model (from ``robot.yaml``)."""

    name: str
    title: dict
    description: dict
    view: str
    kind: str
    home: dict
    poses: dict
    lessons: tuple
    closed_chain: dict | None
    free_body: dict | None
    model_file: Path
    meta: dict
    mesh_dir: Path | None = None  # where the model's meshes are looked for (None: its folder)


def read_robot_yaml(folder: Path) -> dict:
    """The robot's ``robot.yaml`` as a checked dict ({} when absent). Raises RobotFileError."""
    import yaml

    path = folder / "robot.yaml"
    if not path.is_file():
        return {}
    try:
        data = (
            yaml.load(
                path.read_text(encoding="utf-8"),
                Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader),
            )
            or {}
        )
    except yaml.YAMLError as e:
        raise RobotFileError("not_yaml", within=str(path), why=str(e)) from None
    if not isinstance(data, dict):
        raise RobotFileError("yaml_mapping", within=str(path))
    unknown = sorted(set(data) - _YAML_KEYS)
    if unknown:
        raise RobotFileError(
            "unknown_keys",
            within=str(path),
            unknown=str(unknown),
            known=", ".join(sorted(_YAML_KEYS)),
        )
    for key in ("view",):
        if key in data and data[key] not in ("planar", "spatial"):
            raise RobotFileError("yaml_view", within=str(path))
    if "kind" in data and data["kind"] not in ("arm", "free_body"):
        raise RobotFileError("yaml_kind", within=str(path))
    return data


def robot_info(name: str) -> RobotInfo:
    """The library's description of robot ``name`` (a folder of ``robots/`` or an extra)."""
    if name in _EXTRAS and name not in _library_folders():
        extra = _EXTRAS[name]
        return RobotInfo(
            name=name,
            title=extra["title"],
            description={
                "pt": "Modelo do pacote example-robot-data.",
                "en": "Model from the example-robot-data package.",
            },
            view="spatial",
            kind="arm",
            home={},
            poses={},
            lessons=(),
            closed_chain=None,
            free_body=None,
            model_file=example_robot_urdf(name),
            meta={},
            # example-robot-data keeps meshes in <robot>_description/meshes, beside urdf/.
            mesh_dir=example_robot_urdf(name).parents[1],
        )
    folder = ROBOTS_DIR / name
    if not folder.is_dir():
        raise RobotFileError("unknown_robot", robot=name, robots=", ".join(robot_names()))
    meta = read_robot_yaml(folder)
    model_file = folder / str(meta.get("model", "robot.urdf"))
    if model_file.resolve().parent != folder.resolve():
        raise RobotFileError("yaml_model_outside", within=str(folder / "robot.yaml"))
    return RobotInfo(
        name=name,
        title=dict(meta.get("title") or {"pt": name, "en": name}),
        description=dict(meta.get("description") or {"pt": "", "en": ""}),
        view=meta.get("view", "spatial"),
        kind=meta.get("kind", "arm"),
        home=dict(meta.get("home") or {}),
        poses=dict(meta.get("poses") or {}),
        lessons=tuple(meta.get("lessons") or ()),
        closed_chain=meta.get("closed_chain"),
        free_body=meta.get("free_body"),
        model_file=model_file,
        meta=meta,
    )


def _per_joint(model: RobotModel, values: Mapping, key: str, where: Path) -> np.ndarray:
    out = np.array(getattr(model, key), dtype=float)
    if not isinstance(values, Mapping):
        raise RobotFileError("per_joint_mapping", within=str(where), key=key)
    for joint, v in values.items():
        if joint not in model.joint_names:
            raise RobotFileError("per_joint_unknown", within=str(where), key=key, joint=str(joint))
        try:
            out[model.joint_names.index(joint)] = float(v)
        except (TypeError, ValueError):
            raise RobotFileError(
                "per_joint_number", within=str(where), key=key, joint=str(joint), got=repr(v)
            ) from None
    return out


def pose_vector(model: RobotModel, pose: Mapping, where: str = "pose") -> np.ndarray:
    """(n,) joint values from a {joint name: value} mapping (missing joints: 0)."""
    q = np.zeros(model.n)
    for joint, v in (pose or {}).items():
        if joint not in model.joint_names:
            raise RobotFileError("pose_unknown_joint", within=str(where), joint=str(joint))
        q[model.joint_names.index(joint)] = float(v)
    return q


def _balanced(model: RobotModel) -> RobotModel:
    """The model with each body that violates the triangle inequality rebalanced (MuJoCo's
    rule, :func:`app.dynamics.urdf.balance_inertia_tensor`), saying so in its warnings."""
    inertia = np.array(model.inertia)
    notes = []
    for i, link in enumerate(model.link_names):
        v = triangle_inequality_violation(inertia[i])
        if v > 1e-9 * max(float(np.trace(inertia[i])), 1e-300):
            inertia[i], old, new = balance_inertia_tensor(inertia[i])
            notes.append(
                f"link '{link}': balance_inertia replaced the principal moments "
                f"{np.round(old, 10).tolist()} by their mean {np.round(new, 10).tolist()} kg·m² "
                "(MuJoCo's balanceinertia rule; the trace is kept)"
            )
    if not notes:
        return model
    return model.replace(inertia=inertia, warnings=(*model.warnings, *notes))


def _load_model_file(path: Path, **kwargs) -> RobotModel:
    """A URDF, a DH table or a saved JSON model (by the file's suffix) into a model."""
    if path.suffix.lower() == ".json":
        from .export import load_json

        model = load_json(path)
        return _balanced(model) if kwargs.get("balance_inertia") else model
    if path.suffix.lower() in (".yaml", ".yml"):
        from .dh import load_dh

        if kwargs.get("locked_joints"):
            raise RobotFileError("dh_locked", within=str(path))
        model = load_dh(path, name=kwargs.get("name"), ee_frame=kwargs.get("ee_frame"))
        return _balanced(model) if kwargs.get("balance_inertia") else model
    return load_urdf(path, **kwargs)


def load_robot(
    source: str | os.PathLike,
    locked_joints: Mapping[str, float] | None = None,
    *,
    ee_frame: str | None = None,
    balance_inertia: bool = False,
) -> RobotModel:
    """Load a robot by library name (``robots/<name>/``, or an extra) or from a file path.

    Args:
        source: a name from :func:`robot_names`, or a path to a ``.urdf`` file, a DH table
            (``.yaml``, :mod:`app.dynamics.dh`) or a model saved as JSON
            (:func:`app.dynamics.export.save_json`).
        locked_joints: joint name → value (rad or m): these joints become fixed there.
        ee_frame: the link whose frame is the end effector (where f_ext acts).
        balance_inertia: for a body whose inertia violates the triangle inequality, replace
            its three principal moments by their mean (MuJoCo's ``balanceinertia`` rule; the
            trace is kept), saying in ``model.warnings`` what changed.

    Raises:
        RobotFileError: unknown robot, missing or unreadable file, unsupported joint.
        InertiaError: a body that cannot exist (negative mass, NaN, non-PSD inertia).
    """
    if not isinstance(source, (str, os.PathLike)) or not os.fspath(source):
        raise RobotFileError("robot_source", robots=", ".join(robot_names()), got=repr(source))
    source_str = os.fspath(source)
    options = {"balance_inertia": balance_inertia}
    if "/" not in source_str and source_str in robot_names():
        info = robot_info(source_str)
        meta = info.meta
        where = ROBOTS_DIR / source_str / "robot.yaml"
        locked = dict(meta.get("locked_joints") or {})
        if source_str in _EXTRAS and source_str not in _library_folders():
            locked.update(_EXTRAS[source_str]["locked_joints"] or {})
        if info.mesh_dir is not None:
            options["base_dir"] = info.mesh_dir
        locked.update(locked_joints or {})
        model = _load_model_file(
            info.model_file,
            locked_joints=locked,
            ee_frame=ee_frame or meta.get("ee_frame"),
            name=source_str,
            **options,
        )
        changes = {}
        for key in ("rotor_inertia", "reduction", "friction"):
            if key in meta:
                changes[key] = _per_joint(model, meta[key], key, where)
        if "gravity" in meta:
            g = np.asarray(meta["gravity"], dtype=float)
            if g.shape != (3,):
                raise RobotFileError("yaml_gravity", within=str(where))
            changes["gravity"] = g
        return model.replace(**changes) if changes else model
    path = Path(source_str)
    if path.suffix.lower() in (".urdf", ".yaml", ".yml", ".xml", ".json") or path.exists():
        return _load_model_file(path, locked_joints=locked_joints, ee_frame=ee_frame, **options)
    raise RobotFileError("unknown_robot_file", robot=source_str, robots=", ".join(robot_names()))
