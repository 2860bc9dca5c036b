"""Hostile and broken robot files fail fast, with our error naming the file and the problem.

Each case writes its file into ``tmp_path`` and times the call with ``time.perf_counter``: a
refusal must come in well under a second (an entity bomb that were expanded, or a 50 MB file
that were parsed, would take far longer). A module fixture loads one good file first, so that
the timings measure the checks and not the first import of yourdfpy.

Mesh rule under test (``app.dynamics.urdf.resolve_mesh``): meshes only from the robot's folder;
``package://<pkg>/<path>`` tried as ``<path>``, ``<pkg>/<path>``, then ``<path>`` without its
leading folders; absolute paths, URLs and ``..`` out of the folder refused; a missing visual
mesh is a warning and the robot loads.
"""

import os
import re
import time

import numpy as np
import pytest

from app.dynamics import (
    DynamicsError,
    InertiaError,
    RobotFileError,
    load_robot,
    load_urdf,
    mass_matrix,
    model_from_urdf,
    robot_names,
)
from app.dynamics.urdf import (
    MAX_URDF_BYTES,
    MAX_URDF_ELEMENTS,
    MAX_URDF_JOINTS,
    MAX_URDF_LINKS,
    MAX_URDF_MESHES,
    resolve_mesh,
)

LIMIT = '<limit lower="-2" upper="2" effort="10" velocity="3"/>'


def inertial(mass=1.0, I=(0.02, 0.02, 0.01), rpy="0 0 0"):
    ixx, iyy, izz = I
    return (
        f'<inertial><origin xyz="0 0 0.2" rpy="{rpy}"/><mass value="{mass}"/>'
        f'<inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>'
    )


def mesh(filename, kind="visual"):
    return f'<{kind}><geometry><mesh filename="{filename}"/></geometry></{kind}>'


def arm(
    *,
    prolog="",
    forearm=None,
    forearm_extra="",
    elbow_type="revolute",
    elbow_axis="0 1 0",
    elbow_extra="",
    extra="",
    robot_name="test_arm",
):
    """base —shoulder→ upper_arm —elbow→ forearm (+ ``extra`` inside <robot>)."""
    forearm = inertial() if forearm is None else forearm
    return f"""<?xml version="1.0"?>
{prolog}<robot name="{robot_name}">
  <link name="base"/>
  <link name="upper_arm">{inertial()}</link>
  <link name="forearm">{forearm}{forearm_extra}</link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper_arm"/><axis xyz="0 1 0"/>{LIMIT}
  </joint>
  <joint name="elbow" type="{elbow_type}">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0 0 0.4"/>
    <axis xyz="{elbow_axis}"/>{LIMIT}{elbow_extra}
  </joint>
{extra}</robot>
"""


def write(folder, text, name="arm.urdf"):
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module", autouse=True)
def _warm_up(tmp_path_factory):
    """Import yourdfpy (half a second) before anything is timed."""
    load_urdf(write(tmp_path_factory.mktemp("warm"), arm()))


def fast(call):
    """(result, seconds) of ``call()``."""
    t0 = time.perf_counter()
    result = call()
    return result, time.perf_counter() - t0


def refused_fast(call, kind, match):
    """``call()`` raises ``kind`` (ours, one line) matching ``match``, in < 1 s."""
    t0 = time.perf_counter()
    with pytest.raises(kind, match=match) as info:
        call()
    elapsed = time.perf_counter() - t0
    assert elapsed < 1.0, f"took {elapsed:.2f} s"
    err = info.value
    assert type(err).__module__ == "app.dynamics.errors"
    assert "\n" not in str(err)
    return err


def test_the_test_arm_loads_clean(tmp_path):
    model, elapsed = fast(lambda: load_urdf(write(tmp_path, arm())))
    assert model.joint_names == ("shoulder", "elbow")
    assert model.warnings == ()
    assert elapsed < 1.0


# =============================================================================================
# XML attacks
# =============================================================================================

LOL = "".join(f'<!ENTITY lol{k} "{("&lol" + str(k - 1) + ";") * 10}">' for k in range(1, 10))
BILLION_LAUGHS = f'<!DOCTYPE robot [<!ENTITY lol0 "lol">{LOL}]>\n'


def test_billion_laughs(tmp_path):
    path = write(tmp_path, arm(prolog=BILLION_LAUGHS, robot_name="&lol9;"))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: declares XML entities (<!ENTITY …>)") + r".*billion laughs",
    )


def test_billion_laughs_in_utf16_is_seen_too(tmp_path):
    """The declarations are looked for whatever the encoding (NUL bytes stripped)."""
    text = arm(prolog=BILLION_LAUGHS, robot_name="&lol9;").replace(
        '<?xml version="1.0"?>', '<?xml version="1.0" encoding="UTF-16"?>'
    )
    path = tmp_path / "utf16.urdf"
    path.write_bytes(text.encode("utf-16"))
    refused_fast(lambda: load_urdf(path), RobotFileError, r"declares XML entities")


def test_billion_laughs_uploaded_as_bytes():
    data = arm(prolog=BILLION_LAUGHS, robot_name="&lol9;").encode()
    refused_fast(
        lambda: model_from_urdf(data, where="upload.urdf"),
        RobotFileError,
        r"^upload\.urdf: declares XML entities",
    )


@pytest.mark.parametrize(
    "declaration",
    [
        '<!ENTITY xxe SYSTEM "file:///etc/passwd">',
        '<!ENTITY xxe SYSTEM "http://example.com/robot-secret">',
        '<!ENTITY xxe PUBLIC "-//X//Y" "http://example.com/x.dtd">',
        '<!ENTITY % remote SYSTEM "http://example.com/evil.dtd"> %remote;',
    ],
    ids=["file", "http", "public", "parameter-entity"],
)
def test_external_entity(tmp_path, declaration):
    path = write(tmp_path, arm(prolog=f"<!DOCTYPE robot [{declaration}]>\n", robot_name="&xxe;"))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: declares an external XML entity") + r".*another file or a URL",
    )


@pytest.mark.parametrize(
    "doctype",
    [
        '<!DOCTYPE robot SYSTEM "http://example.com/robot.dtd">',
        '<!DOCTYPE robot SYSTEM "file:///etc/passwd">',
        "<!DOCTYPE robot>",
    ],
    ids=["external-dtd-http", "external-dtd-file", "bare"],
)
def test_doctype_is_refused(tmp_path, doctype):
    """An external DTD carries no <!ENTITY> in the file itself: refused for its DOCTYPE."""
    path = write(tmp_path, arm(prolog=doctype + "\n"))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: has a document type declaration (<!DOCTYPE …>)"),
    )


def test_fifty_megabyte_file(tmp_path):
    path = tmp_path / "huge.urdf"
    with path.open("wb") as f:  # sparse: written in no time, 50 MiB on stat
        f.write(arm().encode())
        f.truncate(50 * 2**20)
    assert path.stat().st_size == 50 * 2**20 > MAX_URDF_BYTES
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: file is 50.0 MiB; a URDF may be at most 10 MiB"),
    )


def test_fifty_megabytes_uploaded_as_bytes():
    data = arm().encode() + b" " * (50 * 2**20)
    refused_fast(
        lambda: model_from_urdf(data, where="upload.urdf"),
        RobotFileError,
        r"^upload\.urdf: file is 50\.0 MiB; a URDF may be at most 10 MiB",
    )


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_a_device_is_not_read():
    refused_fast(lambda: load_urdf("/dev/zero"), RobotFileError, r"^/dev/zero: not a regular file")


# =============================================================================================
# Counts: links, joints, mesh references, elements (checked on the tree, before yourdfpy)
# =============================================================================================


def chain(links: int, *, meshes_per_link: int = 0, padding: int = 0, joints: int | None = None):
    """A serial chain of ``links`` links (``links - 1`` revolute joints, or ``joints`` joint
    elements when given), each moving link with ``meshes_per_link`` visual meshes; ``padding``
    empty ``<gazebo/>`` elements (which yourdfpy ignores) at the end."""
    visual = mesh("meshes/part.stl") * meshes_per_link
    parts = ['<?xml version="1.0"?>\n<robot name="chain">', '<link name="l0"/>']
    for k in range(1, links):
        parts.append(f'<link name="l{k}">{inertial()}{visual}</link>')
    for k in range(1, (links if joints is None else joints + 1)):
        parent, child = (k - 1, k) if k < links else (0, 1)
        parts.append(
            f'<joint name="j{k}" type="revolute"><parent link="l{parent}"/>'
            f'<child link="l{child}"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>{LIMIT}</joint>'
        )
    parts.append("<gazebo/>" * padding + "</robot>\n")
    return "".join(parts)


def elements(text: str) -> int:
    from lxml import etree

    return sum(1 for _ in etree.fromstring(text.encode()).iter())


def test_ten_thousand_links_are_refused_naming_the_file_the_count_and_the_limit(tmp_path):
    path = write(tmp_path, chain(10_000))
    with pytest.raises(RobotFileError) as info:
        load_urdf(path)
    assert str(info.value) == (
        f"{path}: has 10,000 links (<link>); a URDF may have at most {MAX_URDF_LINKS}: refused"
    )
    assert type(info.value).__module__ == "app.dynamics.errors"


@pytest.mark.parametrize(
    "make, what, count, limit",
    [
        (lambda: chain(MAX_URDF_LINKS + 1), "links (<link>)", MAX_URDF_LINKS + 1, MAX_URDF_LINKS),
        (
            lambda: chain(3, joints=MAX_URDF_JOINTS + 1),
            "joints (<joint>)",
            MAX_URDF_JOINTS + 1,
            MAX_URDF_JOINTS,
        ),
        (
            lambda: chain(3, meshes_per_link=(MAX_URDF_MESHES + 2) // 2),
            "mesh references (<mesh>)",
            MAX_URDF_MESHES + 2,
            MAX_URDF_MESHES,
        ),
    ],
    ids=["links", "joints", "meshes"],
)
def test_one_more_than_a_cap_is_refused_in_uploaded_bytes_too(make, what, count, limit):
    with pytest.raises(RobotFileError) as info:
        model_from_urdf(make().encode(), where="upload.urdf")
    assert str(info.value) == (
        f"upload.urdf: has {count:,} {what}; a URDF may have at most {limit:,}: refused"
    )


def test_too_many_elements_are_refused():
    text = chain(3)
    text = chain(3, padding=MAX_URDF_ELEMENTS + 1 - elements(text))
    with pytest.raises(
        RobotFileError, match=r"^upload\.urdf: has 50,001 XML elements; a URDF may "
    ):
        model_from_urdf(text.encode(), where="upload.urdf")


def test_a_chain_at_the_link_limit_loads(tmp_path):
    model = load_urdf(write(tmp_path, chain(MAX_URDF_LINKS)))
    assert model.n == MAX_URDF_LINKS - 1
    assert model.link_names[-1] == f"l{MAX_URDF_LINKS - 1}"


def test_mesh_references_at_the_limit_load(tmp_path):
    _touch(tmp_path / "meshes" / "part.stl")
    model = load_urdf(write(tmp_path, chain(3, meshes_per_link=MAX_URDF_MESHES // 2)))
    assert model.n == 2 and model.warnings == ()


def test_elements_at_the_limit_load():
    text = chain(3)
    text = chain(3, padding=MAX_URDF_ELEMENTS - elements(text))
    assert elements(text) == MAX_URDF_ELEMENTS
    assert model_from_urdf(text.encode(), where="upload.urdf").n == 2


def test_the_library_and_oracle_robots_fit_the_caps_with_room_to_spare():
    from lxml import etree
    from oracle_pinocchio import example_robot_data_available, find_example_robot_urdf

    from app.dynamics.library import robot_info

    paths = [robot_info(name).model_file for name in robot_names()]
    paths = [p for p in paths if p.suffix == ".urdf"]
    if example_robot_data_available():
        paths += [find_example_robot_urdf(name) for name in ("ur5", "panda")]
    assert paths
    for path in paths:
        root = etree.parse(str(path)).getroot()
        assert len(root.findall("link")) <= MAX_URDF_LINKS // 2, path
        assert len(root.findall("joint")) <= MAX_URDF_JOINTS // 2, path
        assert len(list(root.iter("mesh"))) <= MAX_URDF_MESHES // 2, path
        assert sum(1 for _ in root.iter()) <= MAX_URDF_ELEMENTS // 2, path


# =============================================================================================
# Mesh file names
# =============================================================================================

ESCAPES = [
    ("../../etc/passwd.stl", r"leads out of the robot's folder \('\.\.'\)"),
    ("meshes/../../../etc/passwd.stl", r"leads out of the robot's folder \('\.\.'\)"),
    ("..\\..\\etc\\passwd.stl", r"leads out of the robot's folder \('\.\.'\)"),
    ("package://my_robot/../../etc/passwd.stl", r"leads out of the robot's folder \('\.\.'\)"),
    ("package://../etc/passwd.stl", r"names the package '\.\.'"),
    ("/etc/passwd.stl", r"is an absolute path"),
    ("C:\\Windows\\win.ini", r"is an absolute path"),
    ("file:///etc/passwd.stl", r"is an absolute file:// path"),
    ("package:///etc/passwd.stl", r"names no package"),
    ("http://example.com/arm.stl", r"is a http: URL"),
]


@pytest.mark.parametrize("filename, problem", ESCAPES, ids=[e[0] for e in ESCAPES])
def test_mesh_outside_the_robot_folder(tmp_path, filename, problem):
    path = write(tmp_path / "robot", arm(forearm_extra=mesh(filename)))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        "^" + re.escape(f"{path}: link 'forearm': visual mesh '{filename}' ") + problem,
    )
    with pytest.raises(RobotFileError, match=re.escape(f"mesh '{filename}' ") + problem):
        resolve_mesh(tmp_path / "robot", filename)


def test_collision_mesh_outside_the_folder_is_refused_too(tmp_path):
    path = write(tmp_path, arm(forearm_extra=mesh("/etc/passwd.stl", "collision")))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: link 'forearm': collision mesh '/etc/passwd.stl' is an absolute path"),
    )


def test_escape_is_refused_in_uploaded_bytes_too():
    """No folder to read from, but the name itself is hostile: still an error."""
    data = arm(forearm_extra=mesh("../../etc/passwd.stl")).encode()
    refused_fast(
        lambda: model_from_urdf(data, where="upload.urdf"),
        RobotFileError,
        r"^upload\.urdf: link 'forearm': visual mesh '\.\./\.\./etc/passwd\.stl' leads out",
    )


def test_symbolic_link_out_of_the_folder(tmp_path):
    secret = tmp_path / "secret.stl"
    secret.write_text("solid secret\nendsolid\n")
    robot = tmp_path / "robot"
    robot.mkdir()
    (robot / "meshes").mkdir()
    (robot / "meshes" / "forearm.stl").symlink_to(secret)
    path = write(robot, arm(forearm_extra=mesh("meshes/forearm.stl")))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: link 'forearm': visual mesh 'meshes/forearm.stl' leads out of the ")
        + r"robot's folder through a symbolic link",
    )


def _touch(path):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("solid m\nendsolid m\n")
    return path


@pytest.mark.parametrize(
    "filename, stored_at",
    [
        ("package://my_robot/meshes/forearm.stl", "meshes/forearm.stl"),  # the path below pkg
        ("package://my_robot/meshes/forearm.stl", "my_robot/meshes/forearm.stl"),  # pkg/path
        ("package://my_robot/meshes/visual/forearm.stl", "visual/forearm.stl"),  # shorter
        ("package://my_robot/meshes/visual/forearm.stl", "forearm.stl"),  # the bare name
        ("package://my_robot\\meshes\\forearm.stl", "meshes/forearm.stl"),  # backslashes
        ("meshes/forearm.stl", "meshes/forearm.stl"),  # relative to the URDF's folder
        ("meshes/../meshes/forearm.stl", "meshes/forearm.stl"),  # '..' that stays inside
    ],
)
def test_mesh_found_inside_the_folder(tmp_path, filename, stored_at):
    robot = tmp_path / "robot"
    stored = _touch(robot / stored_at)
    path = write(robot, arm(forearm_extra=mesh(filename)))
    model, elapsed = fast(lambda: load_urdf(path))
    assert elapsed < 1.0
    assert model.warnings == ()
    assert resolve_mesh(robot, filename) == stored.resolve()


def test_path_below_the_package_comes_first(tmp_path):
    robot = tmp_path / "robot"
    first = _touch(robot / "meshes" / "forearm.stl")
    _touch(robot / "forearm.stl")
    assert resolve_mesh(robot, "package://my_robot/meshes/forearm.stl") == first.resolve()


def test_plain_relative_path_is_not_shortened(tmp_path):
    """Only package:// names get the shorter forms; a relative path means what it says."""
    robot = tmp_path / "robot"
    _touch(robot / "forearm.stl")
    missing = resolve_mesh(robot, "meshes/forearm.stl")
    assert missing == robot / "meshes" / "forearm.stl" and not missing.exists()


def test_missing_mesh_loads_with_a_warning(tmp_path):
    robot = tmp_path / "robot"
    filename = "package://my_robot/meshes/missing.stl"
    path = write(robot, arm(forearm_extra=mesh(filename)))
    model, elapsed = fast(lambda: load_urdf(path))
    assert elapsed < 1.0
    (warning,) = model.warnings
    assert warning.startswith(
        f"link 'forearm': visual mesh '{filename}' is not in the robot's folder {robot} "
        "(tried meshes/missing.stl and 2 other forms)"
    )
    assert warning.endswith("the robot loads without it (the dynamics need no meshes)")
    plain = load_urdf(write(tmp_path / "plain", arm()))
    q = np.random.default_rng(1).uniform(-2, 2, (5, 2))
    np.testing.assert_array_equal(mass_matrix(model, q), mass_matrix(plain, q))


def test_missing_collision_mesh_is_not_a_warning(tmp_path):
    """The lab neither draws nor uses collision meshes: only their names are checked."""
    path = write(tmp_path, arm(forearm_extra=mesh("meshes/missing.stl", "collision")))
    assert load_urdf(path).warnings == ()


def test_uploaded_bytes_without_a_folder(tmp_path):
    text = arm(forearm_extra=mesh("package://my_robot/meshes/forearm.stl") + mesh("meshes/x.stl"))
    model, elapsed = fast(lambda: model_from_urdf(text.encode(), where="upload.urdf"))
    assert elapsed < 1.0
    (warning,) = model.warnings
    assert warning.startswith("no folder to resolve meshes:")
    assert "link(s) 'forearm' were not looked for; the robot loads without them" in warning
    # the same bytes with the folder given resolve the mesh
    _touch(tmp_path / "meshes" / "forearm.stl")
    _touch(tmp_path / "meshes" / "x.stl")
    assert model_from_urdf(text.encode(), where="upload.urdf", base_dir=tmp_path).warnings == ()


def test_base_dir_must_be_a_folder(tmp_path):
    refused_fast(
        lambda: model_from_urdf(arm().encode(), where="u.urdf", base_dir=tmp_path / "none"),
        RobotFileError,
        r"^u\.urdf: base_dir .* is not a folder",
    )


# =============================================================================================
# Physics and tree
# =============================================================================================


def test_negative_mass(tmp_path):
    path = write(tmp_path, arm(forearm=inertial(mass=-2.0)))
    refused_fast(
        lambda: load_urdf(path),
        InertiaError,
        "^" + re.escape(f"{path}: link 'forearm': mass must not be negative, got -2.0 kg"),
    )


@pytest.mark.parametrize("elbow_type", ["revolute", "continuous", "prismatic"])
def test_zero_axis(tmp_path, elbow_type):
    path = write(tmp_path, arm(elbow_type=elbow_type, elbow_axis="0 0 0"))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: joint 'elbow' has a zero or invalid axis [0.0, 0.0, 0.0]"),
    )


LOOPS = {
    "second-parent": (
        '<joint name="back" type="revolute"><parent link="forearm"/><child link="upper_arm"/>'
        '<axis xyz="0 0 1"/></joint>',
        r"link 'upper_arm' is the child of two joints \('shoulder' and 'back'\): the joints "
        r"form a loop, URDF describes trees only",
    ),
    "detached-cycle": (
        '<link name="a"/><link name="b"/>'
        '<joint name="ab" type="revolute"><parent link="a"/><child link="b"/></joint>'
        '<joint name="ba" type="revolute"><parent link="b"/><child link="a"/></joint>',
        r"links not connected to the tree \(a loop\?\): \['a', 'b'\]",
    ),
}


@pytest.mark.parametrize("extra, problem", LOOPS.values(), ids=LOOPS.keys())
def test_loop_in_the_joint_tree(tmp_path, extra, problem):
    path = write(tmp_path, arm(extra=extra))
    refused_fast(lambda: load_urdf(path), RobotFileError, re.escape(str(path)) + ": " + problem)


def test_cycle_with_no_root(tmp_path):
    text = """<robot name="ring">
  <link name="a"/><link name="b"/>
  <joint name="ab" type="revolute"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="revolute"><parent link="b"/><child link="a"/></joint>
</robot>"""
    path = write(tmp_path, text)
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: the joints must form one tree with one root link; roots found: ")
        + r"none \(a loop\)",
    )


@pytest.mark.parametrize("jtype", ["ball", "spherical", "hinge"])
def test_unknown_joint_type(tmp_path, jtype):
    path = write(tmp_path, arm(elbow_type=jtype))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: joint 'elbow' has unknown type '{jtype}'"),
    )


def test_mimic_joint_refused_unless_locked(tmp_path):
    path = write(tmp_path, arm(elbow_extra='<mimic joint="shoulder" multiplier="2"/>'))
    refused_fast(
        lambda: load_urdf(path),
        RobotFileError,
        re.escape(f"{path}: joint 'elbow' mimics joint 'shoulder'; mimic joints are not supported")
        + r" \(lock it with locked_joints\)",
    )
    model, elapsed = fast(lambda: load_urdf(path, locked_joints={"elbow": 0.3}))
    assert elapsed < 1.0 and model.joint_names == ("shoulder",)


# =============================================================================================
# Triangle inequality and MuJoCo's balanceinertia
# =============================================================================================

BAD_I = (0.01, 0.01, 0.05)  # 0.01 + 0.01 < 0.05
BAD_RPY = "0.3 -0.7 1.1"  # the tensor is given in a rotated inertial frame


def _rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _numbers(text):
    return [float(x) for x in re.split(r",\s*", text)]


def test_triangle_violation_loads_with_a_warning(tmp_path):
    path = write(tmp_path, arm(forearm=inertial(I=BAD_I, rpy=BAD_RPY)))
    model, elapsed = fast(lambda: load_urdf(path))
    assert elapsed < 1.0
    (warning,) = model.warnings
    assert warning.startswith("link 'forearm': principal moments [0.01, 0.01, 0.05] kg·m² violate")
    assert "by 0.03 kg·m²" in warning
    assert "load with balance_inertia=True to replace them by their mean" in warning


@pytest.mark.parametrize("loader", ["load_urdf", "load_robot"])
def test_balance_inertia_is_mujocos_rule(tmp_path, loader):
    """MuJoCo (``mjCBody::Compile``): when A + B ≥ C fails for the principal moments, all three
    become (A + B + C)/3. Computed here from the file's numbers, not by the loader's code."""
    path = write(tmp_path, arm(forearm=inertial(I=BAD_I, rpy=BAD_RPY)))
    load = load_urdf if loader == "load_urdf" else load_robot
    plain = load(path)
    (balanced, elapsed) = fast(lambda: load(path, balance_inertia=True))
    assert elapsed < 1.0
    # MuJoCo's rule, by hand: the file's principal moments and their mean
    old = np.sort(np.array(BAD_I))
    mean = old.sum() / 3.0
    # the forearm's inertia in its link frame: R diag(mean) Rᵀ with the inertial rotation R
    R = _rpy_matrix(*map(float, BAD_RPY.split()))
    expected = R @ np.diag([mean] * 3) @ R.T
    np.testing.assert_allclose(balanced.inertia[1], expected, rtol=0, atol=1e-15)
    lam = np.linalg.eigvalsh(balanced.inertia[1])
    np.testing.assert_allclose(lam, [mean] * 3, rtol=1e-12)
    assert lam[0] + lam[1] >= lam[2]
    # only the violating body changes
    np.testing.assert_array_equal(balanced.inertia[0], plain.inertia[0])
    np.testing.assert_array_equal(balanced.mass, plain.mass)
    np.testing.assert_array_equal(balanced.com, plain.com)
    # the warning says what changed: link, old and new principal moments
    (warning,) = balanced.warnings
    assert warning.startswith("link 'forearm': principal moments")
    assert "violate the triangle inequality by 0.03 kg·m²" in warning
    match = re.search(
        r"balance_inertia replaced them by their mean: \[([^\]]*)\] → \[([^\]]*)\] kg·m² "
        r"\(MuJoCo's balanceinertia rule; the trace is kept\)",
        warning,
    )
    assert match, warning
    np.testing.assert_allclose(_numbers(match.group(1)), old, rtol=1e-8)
    np.testing.assert_allclose(_numbers(match.group(2)), [mean] * 3, rtol=1e-8)


def test_balance_inertia_leaves_a_good_robot_alone(tmp_path):
    path = write(tmp_path, arm(forearm=inertial(I=(0.02, 0.03, 0.04), rpy=BAD_RPY)))
    plain, balanced = load_urdf(path), load_urdf(path, balance_inertia=True)
    assert balanced.warnings == plain.warnings == ()
    np.testing.assert_array_equal(balanced.inertia, plain.inertia)


def test_balanced_body_passes_the_checks_a_real_body_must(tmp_path):
    """After balancing, replace_body (which refuses impossible bodies) accepts the tensor."""
    path = write(tmp_path, arm(forearm=inertial(I=BAD_I, rpy=BAD_RPY)))
    balanced = load_urdf(path, balance_inertia=True)
    balanced.replace_body("forearm", inertia=balanced.inertia[1])
    plain = load_urdf(path)
    with pytest.raises(DynamicsError, match="triangle inequality"):
        plain.replace_body("forearm", inertia=plain.inertia[1])


def test_reading_transmissions_back_is_as_strict_as_loading(tmp_path):
    """export.read_transmissions parses the file itself: the same refusals apply."""
    from app.dynamics.export import read_transmissions

    path = write(tmp_path, arm(prolog=BILLION_LAUGHS, robot_name="&lol9;"))
    refused_fast(lambda: read_transmissions(path), RobotFileError, r"declares XML entities")
    refused_fast(lambda: read_transmissions("/dev/zero"), RobotFileError, r"not a regular file")


TRIANGLE_STL = (
    "solid t\nfacet normal 0 0 1\nouter loop\n"
    "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n"
)


def test_the_lab_visuals_are_parsed_by_the_engine_as_strictly(tmp_path):
    """The lab's visuals (app.lab.scene.UrdfVisuals) come from urdf.parse_urdf with a mesh
    folder: the same refusals as the model's reading, and meshes only from that folder."""
    from app.dynamics.urdf import parse_urdf, read_urdf_file

    def visuals(path):
        return parse_urdf(read_urdf_file(path), str(path), mesh_dir=path.parent)

    bomb = write(tmp_path / "bomb", arm(prolog=BILLION_LAUGHS, robot_name="&lol9;"))
    refused_fast(lambda: visuals(bomb), RobotFileError, r"declares XML entities")
    (tmp_path / "secret.stl").write_text(TRIANGLE_STL)
    outside = write(tmp_path / "outside", arm(forearm_extra=mesh("../secret.stl")))
    refused_fast(lambda: visuals(outside), RobotFileError, r"secret\.stl")
    inside = write(tmp_path / "inside", arm(forearm_extra=mesh("meshes/part.stl")))
    (inside.parent / "meshes").mkdir()
    (inside.parent / "meshes" / "part.stl").write_text(TRIANGLE_STL)
    assert len(visuals(inside).scene.geometry) == 1
    # The model's reading (no mesh folder) opens no mesh and builds no scene.
    assert parse_urdf(read_urdf_file(outside), str(outside)).scene is None
