"""Export a :class:`RobotModel`: URDF for other tools, a dict / JSON file that loses nothing.

Two formats, two purposes:

- **JSON** (:func:`to_dict` / :func:`from_dict`, :func:`save_json` / :func:`load_json`) is
  the lossless format: every field of the model comes back bit for bit (frames, ``ee_frame``,
  warnings, rotor inertia, reduction, friction, gravity, limits, a stacked model's batch axis).
  Its keys are the :class:`RobotModel` attributes, plus ``"format"`` (:data:`FORMAT`, the
  version). A teacher may edit the file by hand: :func:`from_dict` checks every key and raises
  :class:`RobotFileError` naming the key that is missing, unknown or wrong.
- **URDF** (:func:`urdf_text` / :func:`save_urdf`) is for other tools (yourdfpy, Pinocchio, ROS,
  Drake) and for the engine's own loader, :func:`app.dynamics.load_robot`, which all read it back
  to the same M, C, G and τ, with the exceptions listed below.

URDF layout. Body i becomes link ``link_names[i]``, whose frame *is* the engine's frame i; joint
i's ``<origin>`` is ``T_tree[i]`` (xyz, and rpy from :func:`rpy_from_matrix`, exact also near
gimbal lock); ``<inertial>`` holds the centre of mass r_ci and the inertia I_c about it in link
axes; every float is written in full precision (``repr``). ``<dynamics damping>`` is the viscous
friction F_i. Named frames of merged fixed links (``model.frames``: tool frames, the flange,
frames on the base) become massless links on fixed joints, so the end-effector frame survives.
The base link is the model's identity frame on the base (the original root link, e.g.
``base_link``, ``world``) or, when there is none, ``base_link``. Names are XML-escaped; a name
XML cannot hold (empty, control characters) is refused. No geometry: the model has none.

What URDF cannot say, and what loading the file back gives:

- **Rotor inertia and reduction.** URDF has no field for them. Each joint gets a
  ``<transmission>`` (SimpleTransmission, one actuator) with ``<mechanicalReduction>`` N, and
  ``<drake:rotor_inertia value=I_m>`` / ``<drake:gear_ratio value=N>`` (Drake's own tags, which
  Drake reads as a reflected inertia I_m N² on M's diagonal: the slides' folding, slide 32, adds
  the coupling terms as well). The links keep their own inertia. **Loading the URDF back gives
  rotor inertia 0 and reduction 1** (``load_robot``, yourdfpy and Pinocchio read no
  transmission), **unless** you either

  - read the transmissions back: ``with_transmissions(load_robot(path), path)`` restores I_m and
    N exactly (:func:`read_transmissions` gives them as a dict); or
  - export with ``fold_rotor=True``: each link's inertia then carries I_m N² h_i h_iᵀ (slide 32,
    ``model.effective_inertia``), so *every* reader computes the engine's M and τ, with rotor
    inertia 0; the transmissions then say ``drake:rotor_inertia`` 0 (nothing counted twice) and a
    comment gives I_m. The folded tensor is no longer a rigid body's (it may break the triangle
    inequality: the loader warns).
- **Gravity.** Not part of URDF; readers use their own (``load_robot`` and Pinocchio:
  [0, 0, −9.81] m/s²). A model with another ``gravity`` comes back with the default one; the file
  says the model's g in a comment. JSON keeps it.
- **End-effector frame.** Not part of URDF: the frame is in the file (a link), its name in a
  comment; load with ``load_robot(path, ee_frame=model.ee_frame)`` (the loader's default is the
  farthest leaf link of the last body).
- **Limits.** An unbounded revolute joint is written ``continuous`` (and comes back ±inf). URDF
  requires both bounds of a ``revolute``/``prismatic`` joint, and urdfdom (Pinocchio, ROS) rejects
  ``inf``: an unbounded side of such a joint is written as ±:data:`NO_LIMIT` (the largest double,
  Pinocchio's own "no limit") and is read back as that finite number. Effort and velocity limits,
  which the model does not have, are written as :data:`NO_LIMIT` too (0 would tell Drake that the
  joint has no actuator).
- **Joint order.** A chain comes back in the same order. The loader numbers a tree's bodies link
  by link (all children of a link, then their subtrees), so a tree may come back with the same
  joints in another order: match them by ``joint_names``.
- **Names of fixed joints** are not in the model: a frame ``f`` hangs on joint ``f_joint``.

Stacked models (:meth:`RobotModel.stack`) cannot be one URDF: export one copy,
``save_urdf(model.unstack(k), path)``. JSON keeps the whole stack.

JSON conventions: arrays are nested lists of floats; a missing joint limit is the string
``"-inf"`` (in ``q_lower``) or ``"inf"`` (in ``q_upper``), so the file is strict JSON
(``json.dumps(d, allow_nan=False)`` works); frames are ``{"name": {"body": b, "pose": 4×4}}``
with b = −1 for the base.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import DynamicsError, InertiaError, RobotFileError, subject
from .model import BODY_PARAMS, JOINT_TYPES, REVOLUTE, RobotModel
from .spatial import rpy_from_matrix
from .urdf import read_urdf_file, read_urdf_strict

#: Value of the ``"format"`` key of :func:`to_dict`: the format's name and version.
FORMAT = "dinamica-robot/1"

#: Written in URDF where the model has no limit (urdfdom refuses ``inf``): the largest double.
NO_LIMIT = float(np.finfo(float).max)

#: Namespace of Drake's URDF extensions (``drake:rotor_inertia``, ``drake:gear_ratio``).
DRAKE_NS = "http://drake.mit.edu"

_MAX_JSON_BYTES = 50 * 1024 * 1024
_XML_BAD_CHARS = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff]")
_HARDWARE_INTERFACE = "hardware_interface/EffortJointInterface"


# ====================================================================== URDF
def _num(x: float) -> str:
    """Full precision, shortest round-trip text of a float (``repr``)."""
    return repr(float(x) + 0.0)  # + 0.0: no "-0.0"


def _nums(values) -> str:
    return " ".join(_num(x) for x in np.ravel(values))


def _refuse_stack(model: RobotModel, what: str) -> None:
    if model.param_batch is not None:
        raise DynamicsError(
            "export_stack", who=subject("robot", model.name), copies=model.param_batch, what=what
        )


def _checked_name(name: Any, what: str) -> str:
    if not isinstance(name, str) or not name.strip():
        raise DynamicsError("urdf_name_empty", what=what, name=repr(name))
    if _XML_BAD_CHARS.search(name) or any(0xD800 <= ord(ch) <= 0xDFFF for ch in name):
        raise DynamicsError("urdf_name_chars", what=what, name=repr(name))
    return name


def _comment_text(text: str) -> str:
    """Text safe inside <!-- -->: no XML-invalid character, no '--', no trailing '-'."""
    text = _XML_BAD_CHARS.sub("?", text)
    while "--" in text:
        text = text.replace("--", "- -")
    return text + " " if text.endswith("-") else text


def _unique(wanted: str, taken: set[str]) -> str:
    name, k = wanted, 2
    while name in taken:
        name, k = f"{wanted}_{k}", k + 1
    taken.add(name)
    return name


def _urdf_layout(model: RobotModel):
    """(base link name, [(frame, parent link, pose)], {frame: fixed joint name}), checked."""
    who = f"robot '{model.name}'"
    _checked_name(model.name, "robot name")
    for names, what in ((model.joint_names, "joint"), (model.link_names, "link")):
        for name in names:
            _checked_name(name, f"{who}: {what}")
        if len(set(names)) != len(names):
            dup = sorted({x for x in names if names.count(x) > 1})
            raise DynamicsError(
                f"urdf_{what}_names_repeated", who=subject("robot", model.name), names=dup
            )
    for i, link in enumerate(model.link_names):
        body, T = model.frames[link]
        if body != i or not np.array_equal(T, np.eye(4)):
            raise DynamicsError(
                "urdf_frame_link_name", who=subject("robot", model.name), frame=link, link=i
            )
    links = set(model.link_names)
    base = next(
        (
            name
            for name, (body, T) in model.frames.items()
            if body == -1 and np.array_equal(T, np.eye(4))
        ),
        None,
    )
    taken = set(model.frames) | links
    if base is None:
        base = next((b for b in ("base_link", "base", "world") if b not in taken), None)
        base = base or _unique("base_link", taken)
    _checked_name(base, f"{who}: base link")
    fixed = []
    joint_taken = set(model.joint_names)
    fixed_joint = {}
    for name, (body, T) in model.frames.items():
        if name in links or name == base:
            continue
        _checked_name(name, f"{who}: frame")
        if not -1 <= body < model.n:
            raise DynamicsError(
                "frame_body_missing", who=subject("robot", model.name), frame=name, body=int(body)
            )
        parent = base if body < 0 else model.link_names[body]
        fixed.append((name, parent, T))
        fixed_joint[name] = _unique(f"{name}_joint", joint_taken)
    return base, fixed, fixed_joint


def _origin(parent, T: np.ndarray):
    from lxml import etree

    rpy = rpy_from_matrix(T[:3, :3])
    return etree.SubElement(parent, "origin", xyz=_nums(T[:3, 3]), rpy=_nums(rpy))


def urdf_text(model: RobotModel, *, fold_rotor: bool = False) -> str:
    """The robot as URDF text (see the module docstring for the layout and what URDF loses).

    Args:
        model: one robot (not a stack: ``model.unstack(k)``).
        fold_rotor: write the link inertias with the rotors folded in, I_c + I_m N² h hᵀ
            (slide 32), so that any URDF reader gets the engine's M and τ; by default the links
            keep their own inertia and I_m, N are only in the ``<transmission>`` elements.

    Raises:
        DynamicsError: a stacked model, or a name URDF cannot hold.
    """
    from lxml import etree

    _refuse_stack(model, "URDF")
    base, fixed, fixed_joint = _urdf_layout(model)
    inertia = model.effective_inertia if fold_rotor else model.inertia
    drake = f"{{{DRAKE_NS}}}"

    robot = etree.Element("robot", name=model.name, nsmap={"drake": DRAKE_NS})
    rotor_note = (
        "folded into the link inertias (I_c + I_m N^2 h h^T, slide 32); the transmissions "
        "give N and, in comments, I_m"
        if fold_rotor
        else "NOT in the links: see the <transmission> elements (load_robot reads rotor "
        "inertia 0; app.dynamics.export.with_transmissions(model, path) restores it)"
    )
    header = (
        f" Exported by Dinâmica Lab (app.dynamics.export) from robot '{model.name}' "
        f"({model.source or 'no source'}).\n"
        "     Link i's frame is the engine's frame i; <inertial> = centre of mass and the inertia "
        "about it, in link axes.\n"
        f"     Not part of URDF: gravity g = [{', '.join(map(_num, model.gravity))}] m/s^2 (world "
        "frame); "
        f"end-effector frame '{model.ee_frame}' (load_robot(path, ee_frame=...)).\n"
        f"     Rotor inertia I_m and reduction N: {rotor_note}.\n"
        f"     {_num(NO_LIMIT)} = no limit (URDF parsers refuse inf). "
    )
    robot.append(etree.Comment(_comment_text(header)))
    etree.SubElement(robot, "link", name=base)

    for i in range(model.n):
        parent = base if model.parent[i] < 0 else model.link_names[model.parent[i]]
        lo, hi = float(model.q_lower[i]), float(model.q_upper[i])
        revolute = model.joint_type[i] == REVOLUTE
        jtype = "continuous" if revolute and lo == -np.inf and hi == np.inf else model.joint_type[i]
        joint = etree.SubElement(robot, "joint", name=model.joint_names[i], type=jtype)
        etree.SubElement(joint, "parent", link=parent)
        etree.SubElement(joint, "child", link=model.link_names[i])
        _origin(joint, model.T_tree[i])
        etree.SubElement(joint, "axis", xyz=_nums(model.axis[i]))
        limit = {"effort": _num(NO_LIMIT), "velocity": _num(NO_LIMIT)}
        if jtype != "continuous":
            limit = {"lower": _num(max(lo, -NO_LIMIT)), "upper": _num(min(hi, NO_LIMIT)), **limit}
        etree.SubElement(joint, "limit", **limit)
        etree.SubElement(joint, "dynamics", damping=_num(model.friction[i]))

        link = etree.SubElement(robot, "link", name=model.link_names[i])
        inertial = etree.SubElement(link, "inertial")
        etree.SubElement(inertial, "origin", xyz=_nums(model.com[i]), rpy="0.0 0.0 0.0")
        etree.SubElement(inertial, "mass", value=_num(model.mass[i]))
        I = 0.5 * (inertia[i] + inertia[i].T)
        etree.SubElement(
            inertial,
            "inertia",
            **{
                f"i{'xyz'[a]}{'xyz'[b]}": _num(I[a, b])
                for a, b in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))
            },
        )

    for name, parent, T in fixed:
        joint = etree.SubElement(robot, "joint", name=fixed_joint[name], type="fixed")
        etree.SubElement(joint, "parent", link=parent)
        etree.SubElement(joint, "child", link=name)
        _origin(joint, T)
        etree.SubElement(robot, "link", name=name)

    for i, jname in enumerate(model.joint_names):
        I_m, N = float(model.rotor_inertia[i]), float(model.reduction[i])
        tr = etree.SubElement(robot, "transmission", name=f"{jname}_transmission")
        etree.SubElement(tr, "type").text = "transmission_interface/SimpleTransmission"
        etree.SubElement(
            etree.SubElement(tr, "joint", name=jname), "hardwareInterface"
        ).text = _HARDWARE_INTERFACE
        actuator = etree.SubElement(tr, "actuator", name=f"{jname}_motor")
        etree.SubElement(actuator, "mechanicalReduction").text = _num(N)
        if fold_rotor and I_m:
            actuator.append(
                etree.Comment(
                    _comment_text(
                        f" rotor inertia I_m = {_num(I_m)} kg m^2, folded into link "
                        f"'{model.link_names[i]}' (I_m N^2 = {_num(I_m * N**2)}) "
                    )
                )
            )
        etree.SubElement(actuator, f"{drake}rotor_inertia", value=_num(0.0 if fold_rotor else I_m))
        etree.SubElement(actuator, f"{drake}gear_ratio", value=_num(N))

    body = etree.tostring(robot, pretty_print=True, encoding="unicode")
    return '<?xml version="1.0" encoding="utf-8"?>\n' + body


def save_urdf(model: RobotModel, path: str | os.PathLike, *, fold_rotor: bool = False) -> Path:
    """Write :func:`urdf_text` to ``path`` (UTF-8); returns the path.

    ``load_robot(path, ee_frame=model.ee_frame)`` then gives the same M, C, G and τ, except for
    what URDF cannot hold (module docstring): rotor inertia (unless ``fold_rotor=True`` or
    :func:`with_transmissions`), gravity, and a tree's joint order.
    """
    path = Path(path)
    text = urdf_text(model, fold_rotor=fold_rotor)
    path.write_bytes(text.encode("utf-8"))
    return path


def read_transmissions(source: str | os.PathLike | bytes) -> dict[str, tuple[float, float]]:
    """{joint name: (rotor inertia I_m, reduction N)} from a URDF's ``<transmission>`` elements.

    Reads the SimpleTransmissions :func:`urdf_text` writes (one joint, one actuator): I_m from
    ``drake:rotor_inertia`` (0 when absent), N from ``drake:gear_ratio``, else from
    ``mechanicalReduction`` (1 when neither). Transmissions with several joints or actuators
    are skipped.

    Args:
        source: a URDF file path, or URDF text as bytes.

    Raises:
        RobotFileError: unreadable file, invalid XML, a value that is not a finite number, a
            negative I_m or a non-positive N.
    """
    if isinstance(source, bytes):
        data, where = source, "URDF"
    else:
        path = Path(source)
        try:
            data = read_urdf_file(path)  # the loader's checks: a regular file, the size cap
        except OSError as e:
            raise RobotFileError(
                "cannot_read", within=str(path), why=str(e.strerror or e)
            ) from None
        where = str(path)
    # The same strict reading as the loader: no DOCTYPE, no entities, no network, size cap.
    root = read_urdf_strict(data, where)

    def number(text: str | None, what: str) -> float:
        try:
            value = float(text)
        except (TypeError, ValueError):
            raise RobotFileError(
                "transmission_number", within=where, what=what, got=repr(text)
            ) from None
        if not math.isfinite(value):
            raise RobotFileError("transmission_finite", within=where, what=what, got=repr(text))
        return value

    out = {}
    for tr in root.iter("transmission"):
        joints, actuators = tr.findall("joint"), tr.findall("actuator")
        if len(joints) != 1 or len(actuators) != 1:
            continue
        joint, actuator = joints[0].get("name"), actuators[0]
        what = f"transmission '{tr.get('name')}'"
        rotor = actuator.find(f"{{{DRAKE_NS}}}rotor_inertia")
        gear = actuator.find(f"{{{DRAKE_NS}}}gear_ratio")
        reduction = actuator.find("mechanicalReduction")
        I_m = 0.0 if rotor is None else number(rotor.get("value"), f"{what}: rotor_inertia")
        if gear is not None:
            N = number(gear.get("value"), f"{what}: gear_ratio")
        elif reduction is not None:
            N = number(reduction.text, f"{what}: mechanicalReduction")
        else:
            N = 1.0
        if I_m < 0 or N <= 0:
            raise RobotFileError("transmission_values", within=where, what=what, I_m=I_m, N=N)
        out[joint] = (I_m, N)
    return out


def with_transmissions(model: RobotModel, source: str | os.PathLike | bytes) -> RobotModel:
    """``model`` with the rotor inertia and reduction of the URDF's transmissions.

    For a model loaded from a file :func:`save_urdf` wrote: ``with_transmissions(load_robot(path),
    path)`` has the exported model's I_m and N back. Transmissions of joints the model does not
    move (fixed or locked joints) are ignored.
    """
    found = read_transmissions(source)
    rotor, reduction = np.array(model.rotor_inertia), np.array(model.reduction)
    if model.param_batch is not None:
        raise DynamicsError("stacked_model", function="with_transmissions")
    for i, joint in enumerate(model.joint_names):
        if joint in found:
            rotor[i], reduction[i] = found[joint]
    return model.replace(rotor_inertia=rotor, reduction=reduction)


# ====================================================================== dict / JSON
_REQUIRED = (
    "format",
    "name",
    "joint_names",
    "link_names",
    "parent",
    "joint_type",
    "axis",
    "T_tree",
    "mass",
    "com",
    "inertia",
)
_OPTIONAL = (
    "rotor_inertia",
    "reduction",
    "friction",
    "gravity",
    "q_lower",
    "q_upper",
    "frames",
    "ee_frame",
    "warnings",
    "source",
)


def _limit_out(values: np.ndarray) -> list:
    return [("inf" if x > 0 else "-inf") if np.isinf(x) else float(x) for x in values]


def to_dict(model: RobotModel) -> dict:
    """The model as a JSON-ready dict that :func:`from_dict` turns back into the same model.

    Keys: ``"format"`` (:data:`FORMAT`) and every :class:`RobotModel` attribute. Arrays are
    nested lists of floats (a stacked model's body parameters keep their batch axis); a missing
    limit is ``"-inf"`` / ``"inf"``; frames are ``{name: {"body": b, "pose": 4×4}}``. Floats
    survive ``json.dumps``/``json.loads`` bit for bit.
    """
    out: dict[str, Any] = {
        "format": FORMAT,
        "name": model.name,
        "source": model.source,
        "joint_names": list(model.joint_names),
        "link_names": list(model.link_names),
        "parent": [int(p) for p in model.parent],
        "joint_type": list(model.joint_type),
        "axis": model.axis.tolist(),
        "T_tree": model.T_tree.tolist(),
    }
    for name in BODY_PARAMS:
        out[name] = getattr(model, name).tolist()
    out["gravity"] = model.gravity.tolist()
    out["q_lower"] = _limit_out(model.q_lower)
    out["q_upper"] = _limit_out(model.q_upper)
    out["frames"] = {
        name: {"body": int(body), "pose": T.tolist()} for name, (body, T) in model.frames.items()
    }
    out["ee_frame"] = model.ee_frame
    out["warnings"] = list(model.warnings)
    return out


class _Reader:
    """Checks the values of a robot dict, naming the key at fault."""

    def __init__(self, data: Mapping, where: str):
        self.data, self.where = data, where

    def fail(self, key: str, code: str, **fields: Any):
        raise RobotFileError(code, within=self.where, key=key, **fields)

    def string(self, key: str, value: Any = None) -> str:
        value = self.data[key] if value is None else value
        if not isinstance(value, str):
            self.fail(key, "json_string", got=_short(value))
        return value

    def strings(self, key: str, n: int | None = None) -> tuple[str, ...]:
        value = self.data[key]
        if not isinstance(value, (list, tuple)) or not all(isinstance(x, str) for x in value):
            self.fail(key, "json_strings", got=_short(value))
        if n is not None and len(value) != n:
            self.fail(key, "json_per_joint", n=n, got=len(value))
        return tuple(value)

    def array(self, key: str, shapes, value: Any = None) -> np.ndarray:
        """A finite float (or int) array whose shape is one of ``shapes``."""
        value = self.data[key] if value is None else value
        if not _is_numeric_tree(value):
            self.fail(key, "json_numbers", got=_short(value))
        try:
            a = np.array(value, dtype=float)
        except ValueError:
            self.fail(key, "json_ragged")
        if a.shape not in shapes:
            want = " or ".join(str(tuple(s)).replace("'", "") for s in shapes)
            self.fail(key, "json_shape", want=want, shape=a.shape)
        if not np.isfinite(a).all():
            self.fail(key, "json_not_finite")
        return a

    def limits(self, key: str, n: int, sign: str) -> np.ndarray:
        """Joint limits: numbers, or the string '-inf' (sign '-') / 'inf' (sign '+')."""
        value = self.data[key]
        word = "-inf" if sign == "-" else "inf"
        if not isinstance(value, (list, tuple)) or len(value) != n:
            self.fail(key, "json_limits", n=n, word=word, got=_short(value))
        words = {f"{sign}inf", f"{sign}infinity"} | ({"inf", "infinity"} if sign == "+" else set())
        out = np.empty(n)
        for i, x in enumerate(value):
            if isinstance(x, str) and x.strip().lower() in words:
                out[i] = -np.inf if sign == "-" else np.inf
            elif _is_number(x) and not math.isnan(x):
                out[i] = float(x)
            else:
                self.fail(key, "json_limit_entry", entry=i, word=word, got=repr(x))
        return out


class _BodyShapes:
    """The shapes a body parameter may have: (n, *tail), or (P, n, *tail) for a stack of P."""

    def __init__(self, n: int, tail: tuple[int, ...]):
        self.one = (n, *tail)

    def __contains__(self, shape: tuple[int, ...]) -> bool:
        return shape == self.one or (
            len(shape) == len(self.one) + 1 and shape[0] > 0 and shape[1:] == self.one
        )

    def __iter__(self):
        return iter([self.one, ("P", *self.one)])


def _is_number(value: Any) -> bool:
    """An int or float (also numpy's), not a bool: True is not a mass."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_)
    )


def _is_numeric_tree(value: Any) -> bool:
    """Nested lists (or tuples, or a numpy array) of numbers."""
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "iuf"
    if isinstance(value, (list, tuple)):
        return all(_is_numeric_tree(x) for x in value)
    return _is_number(value)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def from_dict(data: Mapping, *, where: str = "robot dict") -> RobotModel:
    """The :class:`RobotModel` of a :func:`to_dict` dict (for instance read from JSON).

    Keys ``rotor_inertia``, ``reduction``, ``friction``, ``gravity``, ``q_lower``, ``q_upper``,
    ``frames``, ``ee_frame``, ``warnings`` and ``source`` may be left out (the model's
    defaults); the others are required, and unknown keys are refused (a typo would otherwise
    be ignored).

    Raises:
        RobotFileError: a missing, unknown or malformed key (the message names it), or a
            structure the model refuses (a parent after its child, an axis that is not a unit
            vector, ...).
        InertiaError: a body no physical body can be (negative mass, non-PSD inertia).
    """
    if not isinstance(data, Mapping):
        raise RobotFileError("file_mapping", within=where, got=_short(data))
    for key in _REQUIRED:
        if key not in data:
            raise RobotFileError("json_key_missing", within=where, key=key)
    unknown = sorted(set(data) - set(_REQUIRED) - set(_OPTIONAL), key=str)
    if unknown:
        raise RobotFileError(
            "unknown_keys",
            within=where,
            unknown=str(unknown),
            known=", ".join(_REQUIRED + _OPTIONAL),
        )
    r = _Reader(data, where)
    if data["format"] != FORMAT:
        r.fail("format", "json_format", format=repr(FORMAT), got=_short(data["format"]))
    joint_names = r.strings("joint_names")
    n = len(joint_names)
    if n == 0:
        r.fail("joint_names", "json_no_joints")
    fields: dict[str, Any] = {
        "name": r.string("name"),
        "joint_names": joint_names,
        "link_names": r.strings("link_names", n),
        "joint_type": r.strings("joint_type", n),
    }
    for i, t in enumerate(fields["joint_type"]):
        if t not in JOINT_TYPES:
            r.fail("joint_type", "json_joint_type", entry=i, known=list(JOINT_TYPES), got=repr(t))
    parent = data["parent"]
    if (
        not isinstance(parent, (list, tuple))
        or len(parent) != n
        or not all(isinstance(p, (int, np.integer)) and not isinstance(p, bool) for p in parent)
    ):
        r.fail("parent", "json_parents", n=n, got=_short(parent))
    for i, p in enumerate(parent):
        if not -1 <= p < i:
            r.fail("parent", "json_parent_order", entry=i, parent=int(p))
    fields["parent"] = np.array([int(p) for p in parent], dtype=int)
    fields["axis"] = r.array("axis", [(n, 3)])
    fields["T_tree"] = r.array("T_tree", [(n, 4, 4)])
    for i in range(n):
        if abs(np.linalg.norm(fields["axis"][i]) - 1.0) > 1e-9:
            r.fail("axis", "json_axis", entry=i, got=fields["axis"][i].tolist())
        if not _is_transform(fields["T_tree"][i]):
            r.fail("T_tree", "json_transform", entry=i)
    for name, tail in BODY_PARAMS.items():
        if name in data:
            fields[name] = r.array(name, _BodyShapes(n, tail))
    batches = {
        fields[k].shape[0]
        for k, t in BODY_PARAMS.items()
        if k in fields and fields[k].ndim > 1 + len(t)
    }
    if len(batches) > 1:
        r.fail("mass", "json_batches", batches=sorted(batches))
    if "gravity" in data:
        fields["gravity"] = r.array("gravity", [(3,)])
    if "q_lower" in data:
        fields["q_lower"] = r.limits("q_lower", n, "-")
    if "q_upper" in data:
        fields["q_upper"] = r.limits("q_upper", n, "+")
    if "q_lower" in fields and "q_upper" in fields:
        for i in np.flatnonzero(fields["q_lower"] > fields["q_upper"]):
            r.fail(
                "q_lower",
                "json_limits_order",
                entry=int(i),
                lower=float(fields["q_lower"][i]),
                upper=float(fields["q_upper"][i]),
            )
    if "frames" in data:
        fields["frames"] = _read_frames(r, n)
    for key in ("source", "ee_frame"):
        if key in data and data[key] is not None:
            fields[key] = r.string(key)
    if "warnings" in data:
        fields["warnings"] = r.strings("warnings")
    ee = fields.get("ee_frame")
    if ee is not None and ee not in fields.get("frames", {}) and ee not in fields["link_names"]:
        r.fail("ee_frame", "json_ee_frame", frame=repr(ee))
    try:
        return RobotModel(**fields)
    except InertiaError as e:
        raise e.within(where) from None
    except DynamicsError as e:
        raise RobotFileError(e.code, **e.within(where).fields) from None


def _is_transform(T: np.ndarray) -> bool:
    """[[R, p], [0, 0, 0, 1]] with R a proper rotation (to 1e-9, the model's tolerance)."""
    R = T[:3, :3]
    return bool(
        np.array_equal(T[3], [0.0, 0.0, 0.0, 1.0])
        and np.allclose(R @ R.T, np.eye(3), atol=1e-9)
        and np.linalg.det(R) > 0
    )


def _read_frames(r: _Reader, n: int) -> dict[str, tuple[int, np.ndarray]]:
    frames = r.data["frames"]
    if not isinstance(frames, Mapping):
        r.fail("frames", "json_frames", got=_short(frames))
    out = {}
    for name, spec in frames.items():
        key = f"frames.{name}"
        if not isinstance(spec, Mapping) or set(spec) != {"body", "pose"}:
            r.fail(key, "json_frame", got=_short(spec))
        body = spec["body"]
        if not isinstance(body, (int, np.integer)) or isinstance(body, bool) or not -1 <= body < n:
            r.fail(f"{key}.body", "json_frame_body", last=n - 1, got=repr(body))
        T = r.array(f"{key}.pose", [(4, 4)], value=spec["pose"])
        if not _is_transform(T):
            r.fail(f"{key}.pose", "json_frame_pose")
        out[name] = (int(body), T)
    return out


def save_json(model: RobotModel, path: str | os.PathLike) -> Path:
    """Write :func:`to_dict` as strict JSON (UTF-8, indented); returns the path."""
    path = Path(path)
    text = json.dumps(to_dict(model), indent=1, ensure_ascii=False, allow_nan=False)
    path.write_text(text + "\n", encoding="utf-8")
    return path


def load_json(path: str | os.PathLike) -> RobotModel:
    """The model of a :func:`save_json` file. Raises RobotFileError (naming the bad key)."""
    path = Path(path)
    if not path.is_file():
        raise RobotFileError("no_such_file", within=str(path))
    if path.stat().st_size > _MAX_JSON_BYTES:
        raise RobotFileError("json_size", within=str(path), limit=_MAX_JSON_BYTES / 1e6)

    def no_constant(name: str):
        raise RobotFileError("json_constant", within=str(path), name=name)

    try:
        data = json.loads(path.read_text(encoding="utf-8"), parse_constant=no_constant)
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise RobotFileError("not_json", within=str(path), why=str(e)) from None
    return from_dict(data, where=str(path))


__all__ = [
    "DRAKE_NS",
    "FORMAT",
    "NO_LIMIT",
    "from_dict",
    "load_json",
    "read_transmissions",
    "save_json",
    "save_urdf",
    "to_dict",
    "urdf_text",
    "with_transmissions",
]
