"""Denavit–Hartenberg tables (YAML) → :class:`RobotModel`.

A DH file describes a serial arm as one row per joint, in the **standard** (Denavit &
Hartenberg 1955, Craig's "distal" frames, Corke's ``RevoluteDH``) or the **modified**
convention (Craig 1986, the slides' choice, Corke's ``RevoluteMDH``). Teachers write these
files; everything is SI (m, rad, kg, kg·m²) and every value is a plain number (no ``pi/2``:
write ``1.5707963267948966``). Example, a two-link arm::

    name: two_link                     # optional (default: the file name)
    convention: modified               # required: standard | modified
    gravity: [0, 0, -9.81]             # optional, world frame, m/s²
    base: {xyz: [0, 0, 0.5], rpy: [0, 0, 0]}   # optional: DH frame 0 in the world
                                       # (or a 4×4 list of rows); rpy as in URDF
    tool: {xyz: [0.1, 0, 0]}           # optional: end-effector frame "tool" after the
                                       # last DH frame (xyz/rpy or 4×4)
    rotor_inertia: [1.0e-4, 1.0e-4]    # optional lists, one number per joint:
    reduction: [100, 50]               #   I_m (kg·m²), N (θ_motor = N θ),
    friction: [0.1, 0.05]              #   viscous F (N·m·s/rad or N·s/m)
    links:
      - name: upper_arm                # optional (default link1, link2, ...)
        joint: shoulder                # optional (default joint1, joint2, ...)
        type: revolute                 # optional: revolute (default) | prismatic
        a: 0.0                         # m     } the four DH parameters of this row,
        alpha: 0.0                     # rad   } named as in the convention chosen
        d: 0.3                         # m     } (see below)
        theta_offset: 0.0              # rad, optional (default 0)
        limits: [-3.14, 3.14]          # optional, rad or m (.inf allowed)
        inertial:
          frame: dh                    # required: dh | joint (see below)
          mass: 2.0                    # kg
          com: [0.2, 0.0, 0.0]         # m, the centre of mass in that frame
          inertia: [0.01, 0.05, 0.05, 0, 0, 0]   # kg·m², about the centre of mass,
                                       # axes of that frame (see below)
      - {a: 0.4, alpha: 0.0, d: 0.0,
         inertial: {frame: dh, mass: 1.0, com: [0.15, 0, 0], inertia: [0.001, 0.02, 0.02, 0, 0, 0]}}

Row i (1-based) and its joint variable q_i. **Revolute**: θ_i = q_i + theta_offset_i, d_i fixed.
**Prismatic**: d_i = d + q_i (``d`` is the displacement at q_i = 0), θ_i = theta_offset fixed.

- ``convention: standard`` (frame i at the distal end of link i, joint i turns about z_{i−1}):
  ¹⁻¹T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i).
- ``convention: modified`` (frame i on the axis of joint i): ¹⁻¹T_i = Rx(α_{i−1}) Tx(a_{i−1})
  Rz(θ_i) Tz(d_i); the row i holds a_{i−1}, α_{i−1} (of the link before) and d_i, θ_i.

Inertial data (``inertial.frame``), which the loader expresses in the engine's frame:

- ``dh``: the DH frame attached to this link **in the file's convention**. For the modified
  convention that is frame i itself, on the axis of joint i. For the standard convention it is
  frame i at the link's *far* end, whose z axis is the axis of joint i+1: Corke's ``r`` and
  ``I`` of a ``RevoluteDH`` link are given there, and pasting them into a frame on joint i's axis
  (a URDF link frame, a modified-DH frame) is the classic porting mistake.
- ``joint``: the frame on the axis of joint i that moves with link i, i.e. the modified-DH
  frame i (for a standard table: frame i−1 turned by θ_i about z_{i−1} and moved d_i along it).
  This is the engine's frame i.

``inertia`` is the tensor about the centre of mass, either six numbers in the order
``[ixx, iyy, izz, ixy, ixz, iyz]``, a mapping ``{ixx: .., iyy: .., izz: .., ixy: .., ixz: ..,
iyz: ..}`` (products default to 0) or a 3×3 list; products are the tensor's off-diagonal
entries (ixy = −∫xy dm, as in URDF). **Careful**: Corke's toolbox orders its 6-vector
``[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]``; the mapping form avoids the question.

The engine's frame i (:mod:`app.dynamics.model`) is the modified-DH frame i for **both**
conventions: for a standard table, frame i is the standard frame i−1 moved by Rz(θ_i) Tz(d_i),
and the standard frame i sits in it at Tx(a_i) Rx(α_i). So a link given in its standard DH frame
is converted with (R = Rx(α_i), p = [a_i, 0, 0]):

    r_ci = p + R r_ci^dh,      I_c = R I_c^dh Rᵀ        (slide 10: change of frame).

Frames of the model: ``world`` (the world origin), ``dh0`` (the table's base frame, at ``base``),
``dh1`` … ``dhn`` (the DH frames of the file's convention), one frame per link (the engine's
frame i), and ``tool`` (``tool`` after ``dhn``; the default end effector).

Checks, as for URDF (:func:`app.dynamics.urdf._link_inertial`): a missing or unknown field, a
wrong type, an unknown convention, a negative mass, a non-finite value or a tensor that is not
symmetric positive semi-definite is refused with a :class:`RobotFileError` or
:class:`InertiaError` naming the file and the field; a triangle-inequality violation or a
zero mass with a non-zero tensor is loaded as written and reported in ``model.warnings``.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np

from .errors import DynamicsError, InertiaError, RobotFileError
from .inertia import triangle_inequality_violation
from .model import PRISMATIC, REVOLUTE, RobotModel
from .spatial import rpy_matrix

MAX_DH_BYTES = 1024 * 1024
CONVENTIONS = ("standard", "modified")
INERTIAL_FRAMES = ("dh", "joint")

_TOP_KEYS = (
    "name",
    "convention",
    "gravity",
    "base",
    "tool",
    "rotor_inertia",
    "reduction",
    "friction",
    "links",
)
_ROW_KEYS = ("name", "joint", "type", "a", "alpha", "d", "theta_offset", "limits", "inertial")
_INERTIAL_KEYS = ("frame", "mass", "com", "inertia")
_INERTIA_KEYS = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
_PLACEMENT_KEYS = ("xyz", "rpy")
_RESERVED_FRAMES = re.compile(r"^(world|tool|dh\d+)$")
# YAML 1.1 reads 1e-3 and 2.0e3 (no dot, or no exponent sign) as text: accept such spellings.
_NUMBER_TEXT = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")


# ----------------------------------------------------------------------------- transforms
def rot_x(angle: float) -> np.ndarray:
    """4×4 Rx(angle)."""
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T


def rot_z(angle: float) -> np.ndarray:
    """4×4 Rz(angle)."""
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    T[0:2, 0:2] = [[c, -s], [s, c]]
    return T


def trans(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    """4×4 translation."""
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


# ----------------------------------------------------------------------------- the table
@dataclasses.dataclass(frozen=True)
class DhRow:
    """One row of a DH table, as written in the file (SI units, the file's convention).

    ``com`` (3,) and ``inertia`` (3, 3) are in the frame named by ``inertial_frame``.
    """

    link: str
    joint: str
    joint_type: str
    a: float
    alpha: float
    d: float
    theta_offset: float
    lower: float
    upper: float
    inertial_frame: str
    mass: float
    com: np.ndarray
    inertia: np.ndarray


@dataclasses.dataclass(frozen=True)
class DhTable:
    """A DH robot description as read from a file (see the module docstring)."""

    name: str
    convention: str
    rows: tuple[DhRow, ...]
    gravity: np.ndarray
    base: np.ndarray
    tool: np.ndarray
    rotor_inertia: np.ndarray | None
    reduction: np.ndarray | None
    friction: np.ndarray | None
    source: str
    warnings: tuple[str, ...] = ()


class _Reader:
    """Checks values of a parsed file, with messages naming the file and the field."""

    def __init__(self, where: str):
        self.where = where

    def fail(self, field: str, code: str, error: type[DynamicsError] = RobotFileError, **fields):
        raise error(code, within=f"{self.where}: {field}" if field else self.where, **fields)

    def mapping(self, value, field: str, keys: tuple[str, ...], required=()) -> dict:
        if not isinstance(value, dict):
            self.fail(field, "file_mapping", got=_show(value))
        unknown = [k for k in value if k not in keys]
        if unknown:
            self.fail(
                field,
                "unknown_keys",
                unknown=", ".join(map(repr, unknown)),
                known=", ".join(keys),
            )
        for k in required:
            if k not in value or value[k] is None:
                self.fail(f"{field}.{k}" if field else k, "file_missing")
        return value

    def number(self, value, field: str, *, inf_ok: bool = False, error=RobotFileError) -> float:
        if isinstance(value, bool) or value is None:
            self.fail(field, "file_number", error, got=_show(value))
        if isinstance(value, str):
            if not _NUMBER_TEXT.match(value):
                self.fail(field, "file_plain_number", error, got=_show(value))
            value = float(value)
        if not isinstance(value, (int, float)):
            self.fail(field, "file_number", error, got=_show(value))
        x = float(value)
        if math.isnan(x) or (math.isinf(x) and not inf_ok):
            self.fail(field, "file_finite", error, got=x)
        return x

    def vector(self, value, field: str, size: int, *, error=RobotFileError) -> np.ndarray:
        if not isinstance(value, (list, tuple)) or len(value) != size:
            self.fail(field, "file_vector", error, size=size, got=_show(value))
        return np.array([self.number(v, f"{field}[{k}]", error=error) for k, v in enumerate(value)])

    def name(self, value, field: str) -> str:
        if not isinstance(value, str) or not value.strip():
            self.fail(field, "file_name", got=_show(value))
        return value

    def placement(self, value, field: str) -> np.ndarray:
        """A 4×4 transform from {xyz, rpy} or a 4×4 list of rows."""
        if value is None:
            return np.eye(4)
        if isinstance(value, dict):
            self.mapping(value, field, _PLACEMENT_KEYS)
            xyz = self.vector(value.get("xyz", [0, 0, 0]), f"{field}.xyz", 3)
            rpy = self.vector(value.get("rpy", [0, 0, 0]), f"{field}.rpy", 3)
            T = np.eye(4)
            T[:3, :3] = rpy_matrix(rpy)
            T[:3, 3] = xyz
            return T
        if not isinstance(value, list) or len(value) != 4:
            self.fail(field, "file_placement", got=_show(value))
        T = np.array([self.vector(row, f"{field}[{k}]", 4) for k, row in enumerate(value)])
        R = T[:3, :3]
        if not np.array_equal(T[3], [0, 0, 0, 1]):
            self.fail(field, "transform_last_row", got=T[3].tolist())
        if not np.allclose(R @ R.T, np.eye(3), atol=1e-9) or np.linalg.det(R) <= 0:
            self.fail(field, "transform_rotation")
        return T

    def inertia(self, value, field: str) -> np.ndarray:
        err = InertiaError
        if isinstance(value, dict):
            self.mapping(value, field, _INERTIA_KEYS, required=("ixx", "iyy", "izz"))
            v = {
                k: self.number(value.get(k, 0.0), f"{field}.{k}", error=err) for k in _INERTIA_KEYS
            }
        elif isinstance(value, list) and len(value) == 6:
            v = dict(zip(_INERTIA_KEYS, self.vector(value, field, 6, error=err), strict=True))
        elif isinstance(value, list) and len(value) == 3:
            I = np.array(
                [self.vector(row, f"{field}[{k}]", 3, error=err) for k, row in enumerate(value)]
            )
            if np.max(np.abs(I - I.T)) > 1e-9 * max(np.max(np.abs(I)), 1e-300):
                self.fail(field, "file_inertia_symmetric", err, got=I.tolist())
            return 0.5 * (I + I.T)
        else:
            self.fail(field, "file_inertia_form", err, got=_show(value))
        return np.array(
            [
                [v["ixx"], v["ixy"], v["ixz"]],
                [v["ixy"], v["iyy"], v["iyz"]],
                [v["ixz"], v["iyz"], v["izz"]],
            ]
        )


def _show(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _row(rd: _Reader, raw, k: int, warnings: list[str]) -> DhRow:
    """Row k (0-based) of ``links``, checked."""
    field = f"links[{k}] (row {k + 1})"
    rd.mapping(raw, field, _ROW_KEYS)
    link = rd.name(raw.get("name", f"link{k + 1}"), f"{field}.name")
    joint = rd.name(raw.get("joint", f"joint{k + 1}"), f"{field}.joint")
    field = f"links[{k}] (row {k + 1}, link '{link}')"
    rd.mapping(raw, field, _ROW_KEYS, required=("a", "alpha", "d", "inertial"))
    jtype = raw.get("type", REVOLUTE)
    if jtype not in (REVOLUTE, PRISMATIC):
        rd.fail(f"{field}.type", "dh_joint_type", got=_show(jtype))
    a, alpha, d = (rd.number(raw[key], f"{field}.{key}") for key in ("a", "alpha", "d"))
    theta_offset = rd.number(raw.get("theta_offset", 0.0), f"{field}.theta_offset")
    lower, upper = -math.inf, math.inf
    if raw.get("limits") is not None:
        lim = raw["limits"]
        if not isinstance(lim, list) or len(lim) != 2:
            rd.fail(f"{field}.limits", "dh_limits", got=_show(lim))
        lower, upper = (
            rd.number(x, f"{field}.limits[{j}]", inf_ok=True) for j, x in enumerate(lim)
        )
        if lower > upper:
            rd.fail(f"{field}.limits", "dh_limits_order", lower=lower, upper=upper)
    ifield = f"{field}.inertial"
    inertial = rd.mapping(raw["inertial"], ifield, _INERTIAL_KEYS, required=_INERTIAL_KEYS)
    frame = inertial["frame"]
    if frame not in INERTIAL_FRAMES:
        rd.fail(f"{ifield}.frame", "dh_inertial_frame", joint=k + 1, got=_show(frame))
    m = rd.number(inertial["mass"], f"{ifield}.mass", error=InertiaError)
    if m < 0:
        rd.fail(f"{ifield}.mass", "mass_negative", InertiaError, mass=m)
    com = rd.vector(inertial["com"], f"{ifield}.com", 3, error=InertiaError)
    I = rd.inertia(inertial["inertia"], f"{ifield}.inertia")
    _check_body(rd, f"{ifield}.inertia", link, m, I, warnings)
    return DhRow(link, joint, jtype, a, alpha, d, theta_offset, lower, upper, frame, m, com, I)


def _check_body(rd: _Reader, field: str, link: str, m: float, I: np.ndarray, warnings: list[str]):
    """The URDF loader's rules (urdf._link_inertial): errors for what no body has, else warnings."""
    eig = np.linalg.eigvalsh(I)
    if np.any(eig < -1e-9 * max(abs(eig).max(), 1e-300)):
        rd.fail(field, "tensor_not_semidefinite", InertiaError, moments=np.round(eig, 12).tolist())
    if m == 0 and np.any(I != 0):
        warnings.append(f"link '{link}': zero mass with a non-zero inertia tensor")
    v = triangle_inequality_violation(I)
    if v > 1e-9 * max(float(np.trace(I)), 1e-300):
        warnings.append(
            f"link '{link}': principal moments {np.round(eig, 9).tolist()} kg·m² violate "
            f"the triangle inequality by {v:.3g} kg·m² (no real body has such an inertia)"
        )


def parse_dh(text: str, where: str = "DH file") -> DhTable:
    """Read and check the YAML text of a DH table. Raises RobotFileError / InertiaError."""
    import yaml

    try:
        data = yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError as e:
        raise RobotFileError("not_yaml", within=where, why=str(e)) from None
    except RecursionError:
        raise RobotFileError("yaml_too_deep", within=where) from None
    rd = _Reader(where)
    if not isinstance(data, dict):
        raise RobotFileError("dh_mapping", within=where)
    rd.mapping(data, "", _TOP_KEYS, required=("convention", "links"))
    convention = data["convention"]
    if convention not in CONVENTIONS:
        rd.fail("convention", "dh_convention", got=_show(convention))
    rows_raw = data["links"]
    if not isinstance(rows_raw, list) or not rows_raw:
        rd.fail("links", "dh_rows", got=_show(rows_raw))
    warnings: list[str] = []
    rows = tuple(_row(rd, raw, k, warnings) for k, raw in enumerate(rows_raw))
    n = len(rows)
    for what, names in (("name", [r.link for r in rows]), ("joint", [r.joint for r in rows])):
        for k, nm in enumerate(names):
            if names.index(nm) != k:
                rd.fail(f"links[{k}] (row {k + 1}).{what}", "dh_name_twice", name=nm)
            if what == "name" and _RESERVED_FRAMES.match(nm):
                rd.fail(f"links[{k}] (row {k + 1}).name", "dh_reserved_name", name=nm, n=n)
    per_joint = {}
    for key in ("rotor_inertia", "reduction", "friction"):
        if data.get(key) is None:
            per_joint[key] = None
            continue
        vals = rd.vector(data[key], key, n, error=InertiaError)
        low_ok = vals > 0 if key == "reduction" else vals >= 0
        if not low_ok.all():
            k = int(np.argmin(low_ok))
            low = "> 0" if key == "reduction" else "≥ 0"
            rd.fail(f"{key}[{k}]", "dh_per_joint", InertiaError, low=low, got=float(vals[k]))
        per_joint[key] = vals
    gravity = (
        np.array([0.0, 0.0, -9.81])
        if data.get("gravity") is None
        else rd.vector(data["gravity"], "gravity", 3)
    )
    name = data.get("name")
    if name is not None:
        name = rd.name(name, "name")
    return DhTable(
        name=name or _stem(where),
        convention=convention,
        rows=rows,
        gravity=gravity,
        base=rd.placement(data.get("base"), "base"),
        tool=rd.placement(data.get("tool"), "tool"),
        source=where,
        warnings=tuple(warnings),
        **per_joint,
    )


def _stem(where: str) -> str:
    name = Path(where).name
    for suffix in (".dh.yaml", ".dh.yml", ".yaml", ".yml"):
        if name.endswith(suffix):
            return name[: -len(suffix)] or "robot"
    return name or "robot"


# ----------------------------------------------------------------------------- conversion
def dh_frame_in_link(convention: str, row: DhRow) -> np.ndarray:
    """4×4 pose of the link's DH frame (file's convention) in the engine's frame i.

    Modified: the same frame (𝓘). Standard: Tx(a_i) Rx(α_i), since the engine's frame i is
    the standard frame i−1 moved by Rz(θ_i) Tz(d_i) and ¹⁻¹T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i).
    """
    if convention == "modified":
        return np.eye(4)
    return trans(row.a) @ rot_x(row.alpha)


def inertial_in_link(convention: str, row: DhRow) -> tuple[np.ndarray, np.ndarray]:
    """(r_ci, I_c) of a row in the engine's frame i: r = p + R r^dh, I = R I^dh Rᵀ (slide 10)."""
    if row.inertial_frame == "joint":
        return row.com.copy(), row.inertia.copy()
    T = dh_frame_in_link(convention, row)
    R, p = T[:3, :3], T[:3, 3]
    I = R @ row.inertia @ R.T
    return p + R @ row.com, 0.5 * (I + I.T)


def model_from_dh(
    table: DhTable, *, name: str | None = None, ee_frame: str | None = None
) -> RobotModel:
    """Build the engine's model from a checked :class:`DhTable` (frames: module docstring).

    T_tree_i = X_{i−1} Rz(θoff_i) Tz(d_i), the joint moving about (revolute) or along
    (prismatic) z_i, where X_{i−1} is the fixed part before the joint: ``base`` for row 1, then
    Tx(a_{i−1}) Rx(α_{i−1}) — taken from row i itself in the modified convention (the row holds
    a_{i−1}, α_{i−1}) and from row i−1 in the standard one, after ``base`` for row 1.
    """
    rows, conv = table.rows, table.convention
    n = len(rows)
    T_tree, com, inertia, frames = [], [], [], {}
    frames["world"] = (-1, np.eye(4))
    frames["dh0"] = (-1, table.base)
    for k, row in enumerate(rows):
        if conv == "modified":
            before = trans(row.a) @ rot_x(row.alpha)
        else:
            before = np.eye(4) if k == 0 else dh_frame_in_link(conv, rows[k - 1])
        if k == 0:
            before = table.base @ before
        T_tree.append(before @ rot_z(row.theta_offset) @ trans(z=row.d))
        r, I = inertial_in_link(conv, row)
        com.append(r)
        inertia.append(I)
        frames[f"dh{k + 1}"] = (k, dh_frame_in_link(conv, row))
    frames["tool"] = (n - 1, frames[f"dh{n}"][1] @ table.tool)
    where = table.source
    try:
        return RobotModel(
            name=name or table.name,
            joint_names=tuple(r.joint for r in rows),
            link_names=tuple(r.link for r in rows),
            parent=np.arange(-1, n - 1),
            joint_type=tuple(r.joint_type for r in rows),
            axis=np.tile([0.0, 0.0, 1.0], (n, 1)),
            T_tree=np.array(T_tree),
            mass=np.array([r.mass for r in rows]),
            com=np.array(com),
            inertia=np.array(inertia),
            rotor_inertia=table.rotor_inertia,
            reduction=table.reduction,
            friction=table.friction,
            gravity=table.gravity,
            q_lower=np.array([r.lower for r in rows]),
            q_upper=np.array([r.upper for r in rows]),
            frames=frames,
            ee_frame=ee_frame or "tool",
            warnings=table.warnings,
            source=where,
        )
    except DynamicsError as e:
        raise e.within(where) from None


def load_dh(
    path: str | Path, *, name: str | None = None, ee_frame: str | None = None
) -> RobotModel:
    """Read a DH table file (YAML, module docstring) into a :class:`RobotModel`.

    Raises:
        RobotFileError: missing or unreadable file, a missing, unknown or mistyped field.
        InertiaError: a negative mass, a non-finite or non-PSD inertia (naming the field).
    """
    path = Path(path)
    if path.is_dir():
        raise RobotFileError("folder_not_dh", within=str(path))
    if not path.is_file():
        raise RobotFileError("no_such_file", within=str(path))
    size = path.stat().st_size
    if size > MAX_DH_BYTES:
        raise RobotFileError("dh_size", within=str(path), size=size / 1e6, limit=MAX_DH_BYTES / 1e6)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise RobotFileError("not_utf8", within=str(path), why=str(e)) from None
    return model_from_dh(parse_dh(text, where=str(path)), name=name, ee_frame=ee_frame)
