"""URDF → :class:`RobotModel`, with yourdfpy, read strictly.

yourdfpy recovers silently from broken files (a billion-laughs file "loads" as a robot with no
links, a truncated file loads its first half: ``shared/notes/urdf-facts.md``), so the text is
first checked here: at most :data:`MAX_URDF_BYTES`, no ``<!DOCTYPE>`` and no ``<!ENTITY>`` (a
URDF needs neither; they are how entity bombs and external entities get in), then parsed by a
strict lxml parser that resolves no entity and loads no DTD or network resource, and the parsed
tree is counted: at most :data:`MAX_URDF_LINKS` links, :data:`MAX_URDF_JOINTS` joints,
:data:`MAX_URDF_MESHES` mesh references and :data:`MAX_URDF_ELEMENTS` elements (yourdfpy takes
about 3 s for a 10,000-link chain, and 2 s for 64 links carrying 128,000 boxes). Only then does
yourdfpy build the robot. Every URDF the app reads goes through here: :func:`read_urdf_file`
opens it, :func:`parse_urdf` parses it (for the model, and with its meshes for the lab's
visuals), :func:`read_urdf_strict` is the check both run first.

Tree rules: revolute, continuous and prismatic joints become bodies; **fixed joints are merged
into their parent body** (mass, centre of mass and inertia combined by the parallel-axis
theorem: dropping them silently gives wrong torques); ``locked_joints={"name": value}`` turns a
moving joint into a fixed one at that value. Floating, planar and mimic joints are refused with
an error naming the joint, unless locked.

Physics rules: a negative mass, NaN or a tensor that is not positive semi-definite is an
:class:`InertiaError` naming the link. A tensor whose principal moments violate the triangle
inequality loads with a warning; with ``balance_inertia=True`` it is replaced as MuJoCo's
compiler option ``balanceinertia`` does (:func:`balance_inertia_tensor`).

Mesh rule (:func:`resolve_mesh`): meshes are read only from the robot's folder (the URDF file's
folder, or ``base_dir``). ``package://<package>/<path>`` is looked for as ``<path>``, then
``<package>/<path>``, then ``<path>`` without its leading folders one at a time (down to the bare
file name); a plain relative path only as given. Absolute paths, URLs and ``..`` leading out of
the folder are a :class:`RobotFileError` naming the link and the file name. A visual mesh that is
not there is a warning: the dynamics need no meshes, so the robot loads without it.
"""

from __future__ import annotations

import io
import logging
import math
import os
import posixpath
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .batch import as_numbers
from .errors import InertiaError, RobotFileError, subject
from .inertia import principal_axes, triangle_inequality_violation
from .model import PRISMATIC, REVOLUTE, RobotModel

MAX_URDF_BYTES = 10 * 1024 * 1024
"""Size cap of a URDF file (10 MiB; the UR5 and Panda files are about 20 kB)."""

MAX_URDF_LINKS = 256
"""Most ``<link>`` elements a URDF may have (the largest robot seen, example-robot-data's
TIAGo dual, has 130; the library's have at most 7)."""

MAX_URDF_JOINTS = 256
"""Most ``<joint>`` elements of ``<robot>`` (a transmission's joint references do not count)."""

MAX_URDF_MESHES = 512
"""Most ``<mesh>`` references, visual and collision (TIAGo dual: 129)."""

MAX_URDF_ELEMENTS = 50_000
"""Most XML elements in all (TIAGo dual: about 4,100)."""

_DOCTYPE = re.compile(rb"<!DOCTYPE", re.IGNORECASE)
_ENTITY = re.compile(rb"<!ENTITY", re.IGNORECASE)
_EXTERNAL_ENTITY = re.compile(rb"<!ENTITY\s+(?:%\s*)?[^\s>]+\s+(?:SYSTEM|PUBLIC)\b", re.IGNORECASE)


def _size_error(where: str, size: int) -> RobotFileError:
    return RobotFileError(
        "urdf_size", within=where, size=size / 2**20, limit=MAX_URDF_BYTES / 2**20
    )


def read_urdf_strict(data: bytes, where: str):
    """The strict reading of URDF bytes every reader of the engine goes through: size cap, no
    DOCTYPE, no entities, no network, at most so many links, joints, meshes and elements.

    Returns:
        The lxml root element (``<robot>``).

    Raises:
        RobotFileError: naming ``where`` and the problem.

    The declarations are looked for in the text with its NUL bytes removed, so that a file in
    UTF-16 or UTF-32 cannot hide them; the parser's own document info is checked again after.
    """
    from lxml import etree

    if len(data) > MAX_URDF_BYTES:
        raise _size_error(where, len(data))
    ascii_view = data.replace(b"\x00", b"") if b"\x00" in data else data
    if _EXTERNAL_ENTITY.search(ascii_view):
        raise RobotFileError("xml_external_entity", within=where)
    if _ENTITY.search(ascii_view):
        raise RobotFileError("xml_entity", within=where)
    if _DOCTYPE.search(ascii_view):
        raise RobotFileError("xml_doctype", within=where)
    parser = etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False
    )
    try:
        root = etree.fromstring(data, parser=parser)
    except etree.XMLSyntaxError as e:
        raise RobotFileError("not_xml", within=where, why=str(e)) from None
    if root is not None and root.getroottree().docinfo.doctype:
        raise RobotFileError("xml_doctype", within=where)
    if root is None or root.tag != "robot":
        tag = None if root is None else root.tag
        raise RobotFileError("urdf_root", within=where, tag=str(tag))
    _check_counts(root, where)
    return root


def _check_counts(root, where: str) -> None:
    """Refuse a tree with more links, joints, meshes or elements than the caps allow."""
    counts = (
        ("urdf_links", sum(1 for _ in root.iterchildren("link")), MAX_URDF_LINKS),
        ("urdf_joints", sum(1 for _ in root.iterchildren("joint")), MAX_URDF_JOINTS),
        ("urdf_meshes", sum(1 for _ in root.iter("mesh")), MAX_URDF_MESHES),
        ("urdf_elements", sum(1 for _ in root.iter()), MAX_URDF_ELEMENTS),
    )
    for what, count, limit in counts:
        if count > limit:
            raise RobotFileError("urdf_count", within=where, count=count, what=what, limit=limit)


# --------------------------------------------------------------------------------------------
# Meshes: only from the robot's own folder
# --------------------------------------------------------------------------------------------

_URI_SCHEME = re.compile(r"^([A-Za-z][A-Za-z0-9+.-]*):")
_DRIVE = re.compile(r"^[A-Za-z]:(/|$)")


def _mesh_error(code: str, filename: object, **fields: object) -> RobotFileError:
    return RobotFileError(code, mesh=str(filename), part="mesh", **fields)


def _mesh_candidates(filename: str) -> list[str]:
    """Relative paths (POSIX, normalised, no ``..``) where mesh ``filename`` is looked for.

    Raises:
        RobotFileError: with the reason (absolute path, URL, ``..`` leading out of the folder,
            ...).
    """
    if filename is None:
        raise _mesh_error("mesh_no_filename", filename)
    if not isinstance(filename, str) or not filename.strip():
        raise _mesh_error("mesh_empty", filename)
    if "\x00" in filename:
        raise _mesh_error("mesh_nul", filename)
    text = filename.strip().replace("\\", "/")
    if _DRIVE.match(text) or text.startswith("/"):
        raise _mesh_error("mesh_absolute", filename)
    package = None
    scheme = _URI_SCHEME.match(text)
    if scheme:
        kind, text = scheme.group(1).lower(), text[scheme.end() :]
        if kind == "package":
            if not text.startswith("//"):
                raise _mesh_error("mesh_package_form", filename)
            package, _, text = text[2:].partition("/")
            if not package or text.startswith("/"):
                raise _mesh_error("mesh_no_package", filename)
            if package in (".", ".."):
                raise _mesh_error("mesh_package_out", filename, package=package)
        elif kind == "file":
            text = text[2:] if text.startswith("//") else text
            if text.startswith("/") or _DRIVE.match(text):
                raise _mesh_error("mesh_file_absolute", filename)
        else:
            raise _mesh_error("mesh_url", filename, scheme=kind)
    norm = posixpath.normpath(text) if text else "."
    if norm == ".." or norm.startswith("../"):
        raise _mesh_error("mesh_leads_out", filename)
    if norm == ".":
        raise _mesh_error("mesh_no_file", filename)
    if package is None:
        return [norm]
    parts = norm.split("/")
    found = [norm, f"{package}/{norm}"] + ["/".join(parts[k:]) for k in range(1, len(parts))]
    return list(dict.fromkeys(found))


def resolve_mesh(urdf_dir: str | os.PathLike, filename: str) -> Path:
    """Where mesh ``filename`` of a URDF in folder ``urdf_dir`` is read from, never outside it.

    The rule (the module docstring's): ``package://<package>/<path>`` is looked for as
    ``urdf_dir/<path>``, then ``urdf_dir/<package>/<path>``, then ``<path>`` without its
    leading folders one at a time down to the bare file name (``package://pkg/meshes/a.stl``:
    ``meshes/a.stl``, ``pkg/meshes/a.stl``, ``a.stl``); ``file://`` and plain relative paths
    only as given. Backslashes count as ``/``. ``..`` may appear only where it stays inside.

    Args:
        urdf_dir: the robot's folder (the URDF file's folder).
        filename: the ``<mesh filename=…>`` text.

    Returns:
        The first candidate that is a file (resolved), or else the first candidate (which does
        not exist: check ``.is_file()``).

    Raises:
        RobotFileError: an absolute path, a URL, ``..`` leading out of the folder, or a
            symbolic link inside it that points outside.
    """
    candidates = _mesh_candidates(filename)
    root = Path(urdf_dir)
    real_root = root.resolve()
    for rel in candidates:
        path = root / rel
        if path.is_file():
            real = path.resolve()
            if not real.is_relative_to(real_root):
                raise _mesh_error("mesh_symlink", filename, path=str(path), real=str(real))
            return real
    return root / candidates[0]


def _check_meshes(links, where: str, base_dir: Path | None, warnings: list[str]) -> None:
    """Refuse mesh names that lead out of the robot's folder; warn about missing visuals.

    Collision meshes are checked for the names only: this lab neither draws nor uses them.
    """
    unchecked = []
    for link in links:
        for kind, elements in (("visual", link.visuals), ("collision", link.collisions)):
            for element in elements or ():
                mesh = element.geometry.mesh if element.geometry is not None else None
                if mesh is None:
                    continue
                try:
                    candidates = _mesh_candidates(mesh.filename)
                except RobotFileError as e:
                    raise e.amended(
                        within=where, who=subject("link", link.name), part=kind
                    ) from None
                if kind != "visual":
                    continue
                if base_dir is None:
                    unchecked.append(link.name)
                    continue
                try:
                    path = resolve_mesh(base_dir, mesh.filename)
                except RobotFileError as e:
                    raise e.amended(
                        within=where, who=subject("link", link.name), part=kind
                    ) from None
                if not path.is_file():
                    tried = candidates[0] + (
                        f" and {len(candidates) - 1} other forms" if len(candidates) > 1 else ""
                    )
                    warnings.append(
                        f"link '{link.name}': visual mesh '{mesh.filename}' is not in the "
                        f"robot's folder {base_dir} (tried {tried}); the robot loads without it "
                        "(the dynamics need no meshes)"
                    )
    if unchecked:
        names = ", ".join(f"'{n}'" for n in dict.fromkeys(unchecked))
        warnings.append(
            f"no folder to resolve meshes: the URDF was read from bytes without base_dir, so the "
            f"visual meshes of link(s) {names} were not looked for; the robot loads without them "
            "(the dynamics need no meshes)"
        )


# --------------------------------------------------------------------------------------------
# Inertia checks and MuJoCo's balanceinertia
# --------------------------------------------------------------------------------------------


def balance_inertia_tensor(I: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """MuJoCo's ``balanceinertia``: principal moments → their mean, in the principal frame.

    MuJoCo's compiler (``mjCBody::Compile``, ``src/user/user_objects.cc``) replaces a body's
    principal moments A, B, C by ``(A + B + C)/3`` when any of A + B ≥ C fails (XML reference,
    ``compiler/balanceinertia``: "set all three diagonal elements to their average value").
    Here the tensor is diagonalised, I = R diag(λ) Rᵀ, λ is replaced by its mean λ̄ and it is
    rotated back, R diag(λ̄, λ̄, λ̄) Rᵀ (= λ̄ 𝓘: the trace is kept, the tensor becomes isotropic).

    Args:
        I: (3, 3) float, symmetric, kg·m².

    Returns:
        (I_new, old moments (3,) ascending, new moments (3,)), kg·m².
    """
    moments, R = principal_axes(I)
    new = np.full(3, moments.mean())
    return R @ np.diag(new) @ R.T, moments, new


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def _joint_motion(jtype: str, axis: np.ndarray, value: float) -> np.ndarray:
    T = np.eye(4)
    if jtype in ("revolute", "continuous"):
        T[:3, :3] = _rotation(axis, value)
    elif jtype == "prismatic":
        T[:3, 3] = axis * value
    return T


def _link_inertial(link, where: str, warnings: list[str], balance_inertia: bool = False):
    """(mass, T_link_inertial, I_c) of a URDF link, checked (and balanced if asked)."""
    inertial = link.inertial
    if inertial is None:
        return 0.0, np.eye(4), np.zeros((3, 3))
    m = 0.0 if inertial.mass is None else float(inertial.mass)
    I = np.zeros((3, 3)) if inertial.inertia is None else np.asarray(inertial.inertia, dtype=float)
    T = np.eye(4) if inertial.origin is None else np.asarray(inertial.origin, dtype=float)
    who = subject("link", link.name)
    if not (np.isfinite(m) and np.isfinite(I).all() and np.isfinite(T).all()):
        raise InertiaError("inertial_not_finite", within=where, who=who)
    if m < 0:
        raise InertiaError("mass_negative", within=where, who=who, mass=m)
    if m == 0 and np.any(I != 0):
        warnings.append(f"link '{link.name}': zero mass with a non-zero inertia tensor")
    eig = np.linalg.eigvalsh(I)
    if np.any(eig < -1e-9 * max(abs(eig).max(), 1e-300)):
        raise InertiaError(
            "tensor_not_semidefinite", within=where, who=who, moments=np.round(eig, 12).tolist()
        )
    v = triangle_inequality_violation(I)
    if v > 1e-9 * max(float(np.trace(I)), 1e-300):
        said = (
            f"link '{link.name}': principal moments {_moments(eig)} kg·m² violate the triangle "
            f"inequality by {v:.3g} kg·m² (no real body has such an inertia)"
        )
        if balance_inertia:
            I, old, new = balance_inertia_tensor(I)
            warnings.append(
                f"{said}; balance_inertia replaced them by their mean: {_moments(old)} → "
                f"{_moments(new)} kg·m² (MuJoCo's balanceinertia rule; the trace is kept)"
            )
        else:
            warnings.append(
                f"{said}; load with balance_inertia=True to replace them by their mean, as "
                "MuJoCo's balanceinertia does"
            )
    return m, T, I


def _moments(lam: np.ndarray) -> list[float]:
    return [float(f"{x:.9g}") for x in lam]


class _Body:
    """Mass properties accumulated in one body's frame (its own link plus merged links)."""

    def __init__(self):
        self.parts: list[tuple[float, np.ndarray, np.ndarray]] = []  # (m, c, I_c) body frame

    def add(self, m: float, T_body_inertial: np.ndarray, I_c: np.ndarray) -> None:
        R = T_body_inertial[:3, :3]
        self.parts.append((m, T_body_inertial[:3, 3].copy(), R @ I_c @ R.T))

    def combined(self) -> tuple[float, np.ndarray, np.ndarray]:
        m = sum(p[0] for p in self.parts)
        if m <= 0:
            return 0.0, np.zeros(3), sum((p[2] for p in self.parts), np.zeros((3, 3)))
        c = sum(p[0] * p[1] for p in self.parts) / m
        I = np.zeros((3, 3))
        for mk, ck, Ik in self.parts:
            d = ck - c
            I += Ik + mk * (d @ d * np.eye(3) - np.outer(d, d))
        return m, c, 0.5 * (I + I.T)


def parse_urdf(data: bytes, where: str = "URDF", *, mesh_dir: str | os.PathLike | None = None):
    """The one place a URDF is parsed: :func:`read_urdf_strict` first, then yourdfpy.

    Args:
        data: the URDF file's bytes (:func:`read_urdf_file`, or an upload).
        where: how messages name the file.
        mesh_dir: ``None`` (what the model needs): links and joints only, no mesh is opened.
            A folder (what the lab draws): also the visual meshes, each found inside that folder
            by :func:`resolve_mesh` (one outside it is refused), and yourdfpy's visual scene.

    Returns:
        The ``yourdfpy.URDF``.

    Raises:
        RobotFileError: a file the strict reading refuses, or one yourdfpy cannot read.
    """
    read_urdf_strict(data, where)
    import yourdfpy  # lazy (half a second, trimesh included): only once the text is safe

    visuals = mesh_dir is not None
    options = {}
    if visuals:
        options["filename_handler"] = lambda fname: str(resolve_mesh(mesh_dir, fname))
    logging.getLogger("yourdfpy").setLevel(logging.CRITICAL)
    try:
        return yourdfpy.URDF.load(
            io.BytesIO(data),
            build_scene_graph=visuals,
            build_collision_scene_graph=False,
            load_meshes=visuals,
            load_collision_meshes=False,
            **options,
        )
    except RobotFileError:  # a mesh outside the folder (resolve_mesh)
        raise
    except Exception as e:  # yourdfpy raises many kinds for malformed content
        if visuals:
            raise RobotFileError(
                f"{where}: visuals not readable ({type(e).__name__}: {e})"
            ) from None
        raise RobotFileError("not_urdf", within=where, why=f"{type(e).__name__}: {e}") from None


def model_from_urdf(
    data: bytes,
    *,
    where: str = "URDF",
    name: str | None = None,
    locked_joints: Mapping[str, float] | None = None,
    ee_frame: str | None = None,
    balance_inertia: bool = False,
    base_dir: str | os.PathLike | None = None,
) -> RobotModel:
    """Build a :class:`RobotModel` from URDF text (see the module docstring for the rules).

    Args:
        data: the URDF file's bytes (e.g. an upload).
        where: how messages name the file.
        name: the model's name (default: the ``<robot name>``).
        locked_joints: joint name → value (rad or m): these joints become fixed there.
        ee_frame: the link whose frame is the end effector (default: farthest leaf link).
        balance_inertia: replace the principal moments of a link that violates the triangle
            inequality by their mean (MuJoCo's ``balanceinertia``), with a warning.
        base_dir: the robot's folder, where meshes are looked for (:func:`resolve_mesh`).
            ``None`` (bytes with no folder): mesh names are still checked, but a warning says
            that the meshes were not looked for.

    Raises:
        RobotFileError: unreadable, hostile or unsupported file (naming it and the problem).
        InertiaError: a link that cannot exist (negative mass, NaN, non-PSD inertia).
    """
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise RobotFileError("urdf_bytes", within=where, got=type(data).__name__)
    data = bytes(data)
    if base_dir is not None and not Path(base_dir).is_dir():
        raise RobotFileError("base_dir", within=where, base_dir=str(base_dir))
    locked = dict(locked_joints or {})
    robot = parse_urdf(data, where).robot
    links = {link.name: link for link in robot.links}
    joints = list(robot.joints)
    if not links:
        raise RobotFileError("urdf_no_links", within=where)
    warnings: list[str] = []
    _check_meshes(robot.links, where, None if base_dir is None else Path(base_dir), warnings)
    unknown = set(locked) - {j.name for j in joints}
    if unknown:
        raise RobotFileError("locked_unknown", within=where, joints=sorted(unknown))
    parent_joint = {}
    children: dict[str, list] = {k: [] for k in links}
    for j in joints:
        for end in (j.parent, j.child):
            if end not in links:
                raise RobotFileError("joint_link_missing", within=where, joint=j.name, link=end)
        if j.child in parent_joint:
            raise RobotFileError(
                "two_parents",
                within=where,
                link=j.child,
                first=parent_joint[j.child].name,
                second=j.name,
            )
        parent_joint[j.child] = j
        children[j.parent].append(j)
    roots = [k for k in links if k not in parent_joint]
    if len(roots) != 1:
        if not roots:
            raise RobotFileError("no_root", within=where)
        raise RobotFileError("many_roots", within=where, roots=roots)

    body_of = {roots[0]: -1}
    T_in_body = {roots[0]: np.eye(4)}
    bodies: list[_Body] = []
    rec = {k: [] for k in ("joint", "link", "parent", "type", "axis", "T", "lo", "hi", "fric")}
    order = [roots[0]]
    # Depth-first, joints in file order: a chain's joints are numbered along it, and each
    # subtree's bodies are consecutive (Pinocchio numbers them the same way).
    stack = list(reversed(children[roots[0]]))
    while stack:
        j = stack.pop()
        stack.extend(reversed(children[j.child]))
        link_name = j.parent
        b, T_bl = body_of[link_name], T_in_body[link_name]
        origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)
        jtype = j.type
        axis = np.array([1.0, 0.0, 0.0]) if j.axis is None else np.asarray(j.axis, dtype=float)
        if jtype in ("revolute", "continuous", "prismatic"):
            norm = float(np.linalg.norm(axis))
            if not np.isfinite(norm) or norm < 1e-12:
                raise RobotFileError("bad_axis", within=where, joint=j.name, axis=axis.tolist())
            axis = axis / norm
        if j.name in locked:
            value = as_numbers(locked[j.name], f"locked joint '{j.name}' value", RobotFileError)
            if value.shape != () or not np.isfinite(value):
                raise RobotFileError("locked_value", within=where, joint=j.name)
            T_child = T_bl @ origin @ _joint_motion(jtype, axis, float(value))
            body_of[j.child], T_in_body[j.child] = b, T_child
        elif jtype == "fixed":
            body_of[j.child], T_in_body[j.child] = b, T_bl @ origin
        elif jtype in ("floating", "planar"):
            raise RobotFileError("joint_unsupported", within=where, joint=j.name, type=jtype)
        elif jtype not in ("revolute", "continuous", "prismatic"):
            raise RobotFileError("joint_type", within=where, joint=j.name, type=jtype)
        elif j.mimic is not None:
            raise RobotFileError("joint_mimic", within=where, joint=j.name, mimic=j.mimic.joint)
        else:
            k = len(bodies)
            bodies.append(_Body())
            body_of[j.child], T_in_body[j.child] = k, np.eye(4)
            rec["joint"].append(j.name)
            rec["link"].append(j.child)
            rec["parent"].append(b)
            rec["type"].append(PRISMATIC if jtype == "prismatic" else REVOLUTE)
            rec["axis"].append(axis)
            rec["T"].append(T_bl @ origin)
            lim = j.limit
            bounded = jtype != "continuous" and lim is not None
            lo = lim.lower if bounded and lim.lower is not None else -np.inf
            hi = lim.upper if bounded and lim.upper is not None else np.inf
            if bounded and lo == hi == 0.0 and jtype != "prismatic":
                lo, hi = -np.inf, np.inf  # <limit> with effort/velocity only
            rec["lo"].append(lo)
            rec["hi"].append(hi)
            damping = j.dynamics.damping if j.dynamics is not None else None
            rec["fric"].append(0.0 if damping is None else float(damping))
        order.append(j.child)
    if len(order) != len(links):
        missing = sorted(set(links) - set(order))
        raise RobotFileError("links_unconnected", within=where, links=missing)
    if not bodies:
        raise RobotFileError("no_moving_joint", within=where)
    for link_name in order:
        m, T_inertial, I_c = _link_inertial(links[link_name], where, warnings, balance_inertia)
        b = body_of[link_name]
        if b >= 0:
            bodies[b].add(m, T_in_body[link_name] @ T_inertial, I_c)
    masses, coms, inertias = zip(*(body.combined() for body in bodies), strict=True)
    for k, m in enumerate(masses):
        if m == 0:
            warnings.append(f"link '{rec['link'][k]}': zero mass (merged links included)")
    frames = {ln: (body_of[ln], T_in_body[ln]) for ln in order}
    if ee_frame is None:
        ee_frame = _default_ee_frame(order, children, body_of, T_in_body, len(bodies) - 1)
    return RobotModel(
        name=name or robot.name or "robot",
        joint_names=tuple(rec["joint"]),
        link_names=tuple(rec["link"]),
        parent=np.array(rec["parent"], dtype=int),
        joint_type=tuple(rec["type"]),
        axis=np.array(rec["axis"]),
        T_tree=np.array(rec["T"]),
        mass=np.array(masses),
        com=np.array(coms),
        inertia=np.array(inertias),
        friction=np.array(rec["fric"]),
        q_lower=np.array(rec["lo"], dtype=float),
        q_upper=np.array(rec["hi"], dtype=float),
        frames=frames,
        ee_frame=ee_frame,
        warnings=tuple(warnings),
        source=where,
    )


def _default_ee_frame(order, children, body_of, T_in_body, last_body: int) -> str:
    """The leaf link on the last body farthest from that body's origin (e.g. tool0, a tip)."""
    candidates = [ln for ln in order if body_of[ln] == last_body and not children[ln]]
    if not candidates:
        return next(ln for ln in order if body_of[ln] == last_body)
    return max(candidates, key=lambda ln: float(np.linalg.norm(T_in_body[ln][:3, 3])))


def read_urdf_file(path: str | os.PathLike) -> bytes:
    """The bytes of a URDF file, at most :data:`MAX_URDF_BYTES` (the one place a URDF is opened).

    Raises:
        RobotFileError: a folder, no such file, not a regular file (a device, a pipe), or a file
            larger than the cap.
    """
    path = Path(path)
    if path.is_dir():
        raise RobotFileError("folder_not_urdf", within=str(path))
    if not path.exists():
        raise RobotFileError("no_such_file", within=str(path))
    if not path.is_file():
        raise RobotFileError("not_regular_file", within=str(path))
    size = path.stat().st_size
    if size > MAX_URDF_BYTES:
        raise _size_error(str(path), size)
    with path.open("rb") as f:
        return f.read(MAX_URDF_BYTES + 1)  # the file may have grown since stat


def load_urdf(
    path: str | Path,
    *,
    locked_joints: Mapping[str, float] | None = None,
    ee_frame: str | None = None,
    name: str | None = None,
    balance_inertia: bool = False,
    base_dir: str | os.PathLike | None = None,
) -> RobotModel:
    """Read a URDF file into a :class:`RobotModel`. Raises RobotFileError / InertiaError.

    Meshes are looked for in ``base_dir``, by default the file's own folder (see
    :func:`model_from_urdf` for the other arguments).
    """
    path = Path(path)
    return model_from_urdf(
        read_urdf_file(path),
        where=str(path),
        name=name,
        locked_joints=locked_joints,
        ee_frame=ee_frame,
        balance_inertia=balance_inertia,
        base_dir=path.parent if base_dir is None else base_dir,
    )
