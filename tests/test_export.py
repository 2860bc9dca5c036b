"""Export: URDF and JSON round trips give back the robot's dynamics (app/dynamics/export.py).

URDF: written, read back by the engine's loader (through yourdfpy) and by Pinocchio, compared
with the model it came from: M, both C forms, G and τ at random states to 1e-12 (1e-10 against
Pinocchio), with rotor inertia, gravity and limits handled as the module docstring says.
JSON: to_dict → json.dumps → json.loads → from_dict gives every field back bit for bit.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
import yourdfpy
from lxml import etree

from app.dynamics import (
    DynamicsError,
    InertiaError,
    RobotFileError,
    RobotModel,
    coriolis_matrix,
    gravity_vector,
    load_robot,
    mass_matrix,
    rnea,
    robot_names,
)
from app.dynamics.export import (
    FORMAT,
    NO_LIMIT,
    from_dict,
    load_json,
    read_transmissions,
    save_json,
    save_urdf,
    to_dict,
    urdf_text,
    with_transmissions,
)
from app.dynamics.library import example_robot_urdf
from app.dynamics.random_robot import random_rotation, random_state, random_tree
from app.dynamics.spatial import rpy_from_matrix, rpy_matrix

DEFAULT_GRAVITY = [0.0, 0.0, -9.81]
PANDA_LOCKED = {"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}


# ----------------------------------------------------------------------------- robots
def _example(name: str) -> RobotModel:
    try:
        path = example_robot_urdf(name)
    except RobotFileError as e:
        pytest.skip(f"example-robot-data not installed: {e}")
    return load_robot(path, locked_joints=PANDA_LOCKED if name == "panda" else None)


def _random(kind: str) -> RobotModel:
    """Random trees with prismatic joints, rotors, friction and every kind of limit."""
    chain, seed = {"chain": (True, 1), "tree": (False, 2), "tree_limits": (False, 3)}[kind]
    model = random_tree(8, seed, chain=chain, prismatic=0.4)
    if kind == "tree_limits":  # finite, one-sided and absent limits on both joint types
        lo = np.array([-1.0, -np.inf, -0.5, -np.inf, -2.0, -np.inf, 0.0, -3.0])
        hi = np.array([1.0, 2.0, np.inf, np.inf, 2.5, np.inf, 0.7, np.inf])
        model = model.replace(q_lower=lo, q_upper=hi)
    return model


def _edited(name: str) -> RobotModel:
    """A replace_body-edited copy: new mass, CoM, inertia, rotor, reduction and friction."""
    base = _example("ur5") if name == "ur5_edited" else load_robot("planar_2r")
    R = random_rotation(np.random.default_rng(4))
    return base.replace_body(
        1,
        mass=3.25,
        com=[0.01, -0.2, 0.05],
        inertia=R @ np.diag([0.02, 0.05, 0.06]) @ R.T,
        rotor_inertia=2.5e-4,
        reduction=80.0,
        friction=0.7,
    )


MODELS = {
    **{name: (lambda name=name: load_robot(name)) for name in robot_names(extras=False)},
    "ur5": lambda: _example("ur5"),
    "panda": lambda: _example("panda"),
    "ur5_edited": lambda: _edited("ur5_edited"),
    "planar_2r_edited": lambda: _edited("planar_2r_edited"),
    "random_chain": lambda: _random("chain"),
    "random_tree": lambda: _random("tree"),
    "random_tree_limits": lambda: _random("tree_limits"),
}


@pytest.fixture(params=sorted(MODELS))
def model(request) -> RobotModel:
    return MODELS[request.param]()


# ----------------------------------------------------------------------------- helpers
def _perm(a: RobotModel, b: RobotModel) -> np.ndarray:
    """p with b's joint p[k] = a's joint k (the loader may renumber a tree's bodies)."""
    assert sorted(a.joint_names) == sorted(b.joint_names)
    return np.array([b.joint_names.index(name) for name in a.joint_names])


def _dynamics(model: RobotModel, q, qd, qdd) -> dict[str, np.ndarray]:
    return {
        "M": mass_matrix(model, q),
        "C_slides": coriolis_matrix(model, q, qd, form="slides"),
        "C_christoffel": coriolis_matrix(model, q, qd, form="christoffel"),
        "G": gravity_vector(model, q),
        "tau": rnea(model, q, qd, qdd),
    }


def _assert_same_dynamics(a: RobotModel, b: RobotModel, tol: float = 1e-12, seed: int = 0):
    """a and b (joints matched by name) give the same M, C (both forms), G, τ at 6 states."""
    p = _perm(a, b)
    q, qd, qdd = random_state(a, np.random.default_rng(seed), count=6)
    qb, qdb, qddb = (np.empty_like(x) for x in (q, qd, qdd))
    qb[:, p], qdb[:, p], qddb[:, p] = q, qd, qdd
    da, db = _dynamics(a, q, qd, qdd), _dynamics(b, qb, qdb, qddb)
    for key, ref in da.items():
        got = db[key][:, p][:, :, p] if ref.ndim == 3 else db[key][:, p]
        scale = max(1.0, float(np.abs(ref).max()))
        np.testing.assert_allclose(got, ref, rtol=0, atol=tol * scale, err_msg=key)


def _assert_same_frames(a: RobotModel, b: RobotModel, added: set[str] = frozenset()):
    p = _perm(a, b)
    assert set(b.frames) == set(a.frames) | added
    for name, (body, T) in a.frames.items():
        body_b, T_b = b.frames[name]
        assert body_b == (-1 if body < 0 else p[body]), name
        np.testing.assert_allclose(T_b, T, rtol=0, atol=1e-14, err_msg=name)


def _base_link(path) -> str:
    root = etree.parse(str(path)).getroot()
    children = {j.find("child").get("link") for j in root.findall("joint")}
    (base,) = [
        link.get("name") for link in root.findall("link") if link.get("name") not in children
    ]
    return base


def _expected_limits(model: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """What the loader reads back: ±inf of an unbounded revolute joint, ±NO_LIMIT otherwise."""
    lo, hi = np.array(model.q_lower), np.array(model.q_upper)
    continuous = model.revolute.astype(bool) & np.isinf(lo) & np.isinf(hi)
    lo[~continuous] = np.maximum(lo[~continuous], -NO_LIMIT)
    hi[~continuous] = np.minimum(hi[~continuous], NO_LIMIT)
    return lo, hi


def _reload(model: RobotModel, tmp_path, **kw) -> tuple[RobotModel, object]:
    """The model read back from its URDF, with gravity put back (URDF has none: the reader
    gives its default, checked here)."""
    path = save_urdf(model, tmp_path / f"{model.name}.urdf", **kw)
    back = load_robot(path, ee_frame=model.ee_frame)
    np.testing.assert_array_equal(back.gravity, DEFAULT_GRAVITY)
    return back.replace(gravity=model.gravity), path


# ----------------------------------------------------------------------------- rpy
def _gimbal_rotations(rng) -> list[np.ndarray]:
    Rs = [random_rotation(rng) for _ in range(200)]
    for eps in (0.0, 1e-16, 1e-13, 1e-10, 1e-8, 1e-6, 1e-4):
        for sign in (1.0, -1.0):
            for _ in range(10):
                roll, yaw = rng.uniform(-np.pi, np.pi, 2)
                Rs.append(rpy_matrix((roll, sign * (np.pi / 2 - eps), yaw)))
    for perm in ((0, 1, 2), (1, 2, 0), (2, 0, 1), (0, 2, 1), (2, 1, 0), (1, 0, 2)):
        for signs in np.ndindex(2, 2, 2):  # the 24 proper axis-aligned rotations
            R = np.eye(3)[list(perm)] * (1 - 2 * np.array(signs))[:, None]
            if np.linalg.det(R) > 0:
                Rs.append(R)
    return Rs


def test_rpy_rebuilds_the_rotation_also_at_gimbal_lock():
    """Rz(yaw) Ry(pitch) Rx(roll) of the rpy gives R back to rounding error, including pitch
    = ±π/2 exactly, within 1e-16 … 1e-4 of it, and the 24 axis-aligned rotations."""
    Rs = _gimbal_rotations(np.random.default_rng(0))
    errors = [np.abs(rpy_matrix(rpy_from_matrix(R)) - R).max() for R in Rs]
    assert max(errors) < 2e-15
    # The naive formula (roll = atan2(R21, R22), yaw = atan2(R10, R00)) fails there:
    R = rpy_matrix((0.3, np.pi / 2 - 1e-9, -1.1))
    pitch = math.asin(-R[2, 0])
    naive = rpy_matrix((math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])))
    assert np.abs(naive - R).max() > 1e-10  # asin near ±1 loses half the digits


def test_joint_origins_survive_gimbal_lock_through_the_loader(tmp_path):
    """T_tree with pitch at and near ±π/2 comes back from the file to 1e-15 (yourdfpy's rpy)."""
    Rs = _gimbal_rotations(np.random.default_rng(1))[200:]
    n = len(Rs)
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3] = Rs
    T[:, :3, 3] = np.random.default_rng(2).uniform(-1, 1, (n, 3))
    base = random_tree(n, 5, chain=True)
    model = base.replace(T_tree=T)
    back, _ = _reload(model, tmp_path)
    np.testing.assert_allclose(back.T_tree, model.T_tree, rtol=0, atol=1e-15)
    _assert_same_dynamics(with_transmissions(back, tmp_path / f"{model.name}.urdf"), model)


# ----------------------------------------------------------------------------- URDF round trips
def test_urdf_round_trip_through_the_engines_loader(model, tmp_path):
    """load_robot(save_urdf(model)): same dynamics once the transmissions are read back; same
    frames, ee frame, friction, limits (as documented); rotor inertia 0 without them."""
    back, path = _reload(model, tmp_path)
    p = _perm(model, back)
    if model.is_chain:
        assert back.joint_names == model.joint_names
    # Documented: URDF readers get rotor inertia 0 and reduction 1 ...
    assert np.all(back.rotor_inertia == 0) and np.all(back.reduction == 1)
    # ... and with_transmissions restores them exactly.
    restored = with_transmissions(back, path)
    np.testing.assert_array_equal(restored.rotor_inertia[p], model.rotor_inertia)
    np.testing.assert_array_equal(restored.reduction[p], model.reduction)
    _assert_same_dynamics(model, restored)
    np.testing.assert_array_equal(back.friction[p], model.friction)
    np.testing.assert_array_equal(back.mass[p], model.mass)
    np.testing.assert_allclose(back.com[p], model.com, rtol=0, atol=1e-15)
    lo, hi = _expected_limits(model)
    np.testing.assert_array_equal(back.q_lower[p], lo)
    np.testing.assert_array_equal(back.q_upper[p], hi)
    np.testing.assert_array_equal(back.gravity, model.gravity)
    assert back.ee_frame == model.ee_frame
    added = {_base_link(path)} - set(model.frames)
    assert added <= {"base_link"}
    _assert_same_frames(model, back, added)


def test_urdf_round_trip_with_the_rotor_folded_into_the_links(model, tmp_path):
    """fold_rotor=True: the loader alone gives the same dynamics, with rotor inertia 0."""
    back, path = _reload(model, tmp_path, fold_rotor=True)
    assert np.all(back.rotor_inertia == 0)
    _assert_same_dynamics(model, back)
    # The transmissions say rotor inertia 0 then, so reading them counts nothing twice.
    _assert_same_dynamics(model, with_transmissions(back, path))


def test_pendulum_motor_without_transmissions_loses_exactly_the_reflected_inertia(tmp_path):
    """The DC motor lesson: I_m N² = 1e-4 · 50² = 0.25 kg·m² is what a plain URDF reader misses."""
    model = load_robot("pendulum_motor")
    back, path = _reload(model, tmp_path)
    q = np.array([0.4])
    np.testing.assert_allclose(mass_matrix(model, q) - mass_matrix(back, q), [[0.25]], atol=1e-15)
    assert read_transmissions(path) == {"joint1": (1e-4, 50.0)}
    # Folded, the load's tensor diag(0.02, 0.02 + 0.25, 0.001) is no rigid body's: a warning.
    folded, _ = _reload(model, tmp_path, fold_rotor=True)
    np.testing.assert_allclose(mass_matrix(folded, q), mass_matrix(model, q), atol=1e-15)
    assert any("triangle inequality" in w for w in folded.warnings)


def test_unbounded_joints_and_limits_in_the_file(tmp_path):
    """An unbounded revolute joint is `continuous`; other unbounded sides are ±NO_LIMIT, which
    URDF parsers accept (they refuse 'inf'); effort and velocity are NO_LIMIT (never 0)."""
    model = _random("tree_limits")
    root = etree.fromstring(urdf_text(model).encode())
    for i, name in enumerate(model.joint_names):
        joint = root.find(f"joint[@name='{name}']")
        limit = joint.find("limit")
        unbounded = np.isinf(model.q_lower[i]) and np.isinf(model.q_upper[i])
        if model.joint_type[i] == "revolute" and unbounded:
            assert joint.get("type") == "continuous" and limit.get("lower") is None
        else:
            assert joint.get("type") == model.joint_type[i]
            lo, hi = float(limit.get("lower")), float(limit.get("upper"))
            assert (lo, hi) == (max(model.q_lower[i], -NO_LIMIT), min(model.q_upper[i], NO_LIMIT))
        assert float(limit.get("effort")) == float(limit.get("velocity")) == NO_LIMIT
        assert "inf" not in etree.tostring(joint).decode()


def test_gravity_is_not_in_urdf(tmp_path):
    """The documented loss: a non-default g comes back as the reader's default; the file's
    comment states it, and putting it back restores the dynamics."""
    model = load_robot("planar_2r").replace(gravity=[9.81, 0.0, -1.0])
    path = save_urdf(model, tmp_path / "robot.urdf")
    back = load_robot(path)
    np.testing.assert_array_equal(back.gravity, DEFAULT_GRAVITY)
    assert "gravity g = [9.81, 0.0, -1.0]" in path.read_text()
    with pytest.raises(AssertionError):
        _assert_same_dynamics(model, back)
    _assert_same_dynamics(model, back.replace(gravity=model.gravity))


def test_end_effector_and_tool_frames_survive(tmp_path):
    """UR5's tool0 and ee_link (merged fixed links) and the base frames are links of the file."""
    model = _example("ur5").replace(ee_frame="tool0")
    back, path = _reload(model, tmp_path)
    assert back.ee_frame == "tool0" and back.ee_body == model.ee_body
    np.testing.assert_allclose(back.T_ee, model.T_ee, rtol=0, atol=1e-15)
    assert _base_link(path) == "world"
    _assert_same_frames(model, back)


def test_the_file_loads_in_yourdfpy_with_the_same_names(model, tmp_path):
    path = save_urdf(model, tmp_path / "robot.urdf")
    urdf = yourdfpy.URDF.load(
        str(path), build_scene_graph=False, load_meshes=False, build_collision_scene_graph=False
    )
    assert urdf.robot.name == model.name
    assert urdf.actuated_joint_names == list(model.joint_names)
    base = _base_link(path)
    assert set(urdf.link_map) == set(model.frames) | {base}
    fixed = {f"{name}_joint" for name in model.frames if name not in model.link_names + (base,)}
    assert set(urdf.joint_map) == set(model.joint_names) | fixed
    for i, name in enumerate(model.joint_names):
        joint = urdf.joint_map[name]
        np.testing.assert_allclose(joint.origin, model.T_tree[i], rtol=0, atol=1e-15)
        np.testing.assert_array_equal(joint.axis, model.axis[i])
        parent = base if model.parent[i] < 0 else model.link_names[model.parent[i]]
        assert (joint.parent, joint.child) == (parent, model.link_names[i])


def test_stacked_models_are_refused_with_the_way_out(tmp_path):
    a = load_robot("planar_2r")
    stack = RobotModel.stack([a, a.replace_body(0, mass=3.0)])
    with pytest.raises(DynamicsError, match=r"unstack"):
        urdf_text(stack)
    with pytest.raises(DynamicsError, match=r"unstack"):
        save_urdf(stack, tmp_path / "x.urdf")
    back, _ = _reload(stack.unstack(1), tmp_path)
    _assert_same_dynamics(stack.unstack(1), back)


def _named(joint_names, link_names, **kw) -> RobotModel:
    base = random_tree(len(joint_names), 7, chain=True)
    kw.setdefault("ee_frame", link_names[-1])
    return base.replace(joint_names=joint_names, link_names=link_names, frames={}, **kw)


def test_names_are_escaped_for_xml(tmp_path):
    """Quotes, <, >, & and non-ASCII names survive; a source cannot end the header comment."""
    joints = ('ombro "1" <a>', "cotovelo & punho'", "junta--3")
    links = ("braço <1>", 'antebraço "&"', "mão-")
    model = _named(joints, links, name="robô <&>", source="--> <evil/> -", ee_frame=links[-1])
    text = urdf_text(model)
    root = etree.fromstring(text.encode())  # well-formed
    assert root.find("evil") is None and root.get("name") == "robô <&>"
    back, path = _reload(model, tmp_path)
    assert back.joint_names == joints and back.link_names == links
    urdf = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False)
    assert urdf.actuated_joint_names == list(joints)
    _assert_same_dynamics(model, with_transmissions(back, path))


@pytest.mark.parametrize(
    ("joints", "links", "match"),
    [
        (("ok", "bad\x01"), ("l0", "l1"), "control character"),
        (("ok", ""), ("l0", "l1"), "non-empty"),
        (("same", "same"), ("l0", "l1"), "unique"),
        (("j0", "j1"), ("l0", "l0"), "unique"),
    ],
)
def test_names_urdf_cannot_hold_are_refused(joints, links, match):
    with pytest.raises(DynamicsError, match=match):
        urdf_text(_named(joints, links))


# ----------------------------------------------------------------------------- Pinocchio
def test_pinocchio_reads_the_exported_urdf_to_the_same_dynamics(model, tmp_path):
    """pin.buildModelFromUrdf(exported): crba and rnea equal the engine's to 1e-10.

    Pinocchio reads no transmission and ignores damping in rnea: with fold_rotor=True it must
    match the full model (rotor included) minus F θ̇; the plain file, the rotor-free model.
    """
    pytest.importorskip("pinocchio", reason="Pinocchio not installed: pip install -e '.[oracle]'")
    from oracle_pinocchio import PinocchioOracle

    model = model.replace(gravity=DEFAULT_GRAVITY)  # Pinocchio's; URDF has no gravity
    rotor_free = model.replace(rotor_inertia=np.zeros(model.n))
    for fold, ours in ((True, model), (False, rotor_free)):
        path = save_urdf(model, tmp_path / f"robot_{fold}.urdf", fold_rotor=fold)
        oracle = PinocchioOracle(path)
        p = oracle.permutation(model.joint_names)
        q, qd, qdd = random_state(model, np.random.default_rng(3), count=4)
        M, tau = mass_matrix(ours, q), rnea(ours, q, qd, qdd) - model.friction * qd
        for k in range(len(q)):
            M_pin = oracle.mass_matrix(q[k][p])
            tau_pin = oracle.rnea(q[k][p], qd[k][p], qdd[k][p])
            scale = max(1.0, float(np.abs(tau[k]).max()))
            np.testing.assert_allclose(M_pin, M[k][np.ix_(p, p)], rtol=0, atol=1e-10)
            np.testing.assert_allclose(tau_pin, tau[k][p], rtol=0, atol=1e-10 * scale)


# ----------------------------------------------------------------------------- JSON
def _assert_bit_equal(a: RobotModel, b: RobotModel):
    for field in dataclasses.fields(RobotModel):
        x, y = getattr(a, field.name), getattr(b, field.name)
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and x.shape == y.shape, field.name
            assert x.tobytes() == y.tobytes(), field.name
        elif field.name == "frames":
            assert list(x) == list(y)
            for name, (body, T) in x.items():
                assert y[name][0] == body and y[name][1].tobytes() == T.tobytes(), name
        else:
            assert x == y, field.name


def _json_models():
    named = _named(('ombro "1"', "cotovelo"), ("braço", "mão"), name="robô", source="a.urdf")
    base = load_robot("planar_2r")
    stacked = RobotModel.stack([base, base.replace_body(1, mass=2.5, rotor_inertia=1e-3)])
    odd = base.replace(gravity=[1.5, -0.0, -9.7], warnings=("a warning", "another"))
    return [m() for m in MODELS.values()] + [named, stacked, odd]


def test_json_round_trip_is_bit_for_bit():
    for model in _json_models():
        data = to_dict(model)
        assert data["format"] == FORMAT
        text = json.dumps(data, allow_nan=False)  # strict JSON: infinities are strings
        back = from_dict(json.loads(text))
        _assert_bit_equal(model, back)
        q, qd, qdd = random_state(model, np.random.default_rng(0), count=3)
        if model.param_batch:
            q, qd, qdd = (x[: model.param_batch] for x in (q, qd, qdd))
        for key, value in _dynamics(model, q, qd, qdd).items():
            np.testing.assert_array_equal(_dynamics(back, q, qd, qdd)[key], value, err_msg=key)


def test_json_limits_are_strings_and_files_round_trip(tmp_path):
    model = _random("tree_limits")
    data = to_dict(model)
    assert data["q_lower"][1] == "-inf" and data["q_upper"][2] == "inf"
    path = save_json(model, tmp_path / "robot.json")
    _assert_bit_equal(model, load_json(path))


def test_a_hand_written_minimal_dict_gets_the_defaults():
    full = to_dict(load_robot("planar_2r"))
    minimal = {k: full[k] for k in ("format", "name", "joint_names", "link_names", "parent")}
    minimal.update({k: full[k] for k in ("joint_type", "axis", "T_tree", "mass", "com", "inertia")})
    minimal["mass"] = [2, 1.5]  # integers are numbers too
    model = from_dict(minimal)
    np.testing.assert_array_equal(model.rotor_inertia, [0.0, 0.0])
    np.testing.assert_array_equal(model.q_lower, [-np.inf, -np.inf])
    np.testing.assert_array_equal(model.gravity, [0.0, 0.0, -9.81])
    assert model.ee_frame == "link2"


def _bad(change):
    data = to_dict(load_robot("planar_2r"))
    data["frames"]["tool"] = {"body": 1, "pose": np.eye(4).tolist()}
    change(data)
    return data


def _set(key, value):
    return lambda d: d.__setitem__(key, value)


def _set_in(key, index, value):
    return lambda d: d[key].__setitem__(index, value)


MALFORMED = {
    **{
        f"missing {key}": ((lambda d, key=key: d.pop(key)), key)
        for key in (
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
    },  # fmt: skip
    "old format": (_set("format", "dinamica-robot/0"), "format"),
    "mass a string": (_set("mass", "heavy"), "mass"),
    "mass too short": (_set("mass", [1.0]), "mass"),
    "mass a bool": (_set_in("mass", 0, True), "mass"),
    "mass negative": (_set_in("mass", 0, -1.0), "mass"),
    "stack sizes differ": (
        lambda d: d.update(mass=[d["mass"]] * 2, friction=[d["friction"]] * 3),
        "mass",
    ),
    "com ragged": (_set("com", [[0.0, 0.0, 0.0], [0.0, 0.0]]), "com"),
    "inertia NaN": (lambda d: d["inertia"][0][0].__setitem__(0, float("nan")), "inertia"),
    "axis shape": (_set("axis", [[0.0, 0.0, 1.0]]), "axis"),
    "axis not unit": (_set_in("axis", 0, [0.0, 0.0, 2.0]), "axis"),
    "T_tree not numbers": (_set("T_tree", "identity"), "T_tree"),
    "T_tree not a transform": (
        lambda d: d["T_tree"][1][3].__setitem__(0, 1.0),
        "T_tree",
    ),
    "parent after child": (_set("parent", [0, 0]), "parent"),
    "parent a float": (_set("parent", [-1, 0.5]), "parent"),
    "joint type": (_set_in("joint_type", 0, "spherical"), "joint_type"),
    "joint names not strings": (_set("joint_names", ["a", 2]), "joint_names"),
    "link names count": (_set("link_names", ["a"]), "link_names"),
    "no joints": (lambda d: d.update(joint_names=[]), "joint_names"),
    "lower limit +inf": (_set_in("q_lower", 0, "inf"), "q_lower"),
    "upper limit null": (_set_in("q_upper", 0, None), "q_upper"),
    "upper limit word": (_set_in("q_upper", 0, "none"), "q_upper"),
    "limits crossed": (_set("q_lower", [5.0, 0.0]), "q_lower"),
    "frames not a mapping": (_set("frames", ["tool"]), "frames"),
    "frame body": (lambda d: d["frames"]["tool"].__setitem__("body", 9), "frames.tool.body"),
    "frame key": (lambda d: d["frames"]["tool"].pop("pose"), "frames.tool"),
    "frame pose": (
        lambda d: d["frames"]["tool"].__setitem__("pose", (2 * np.eye(4)).tolist()),
        "frames.tool.pose",
    ),
    "ee frame unknown": (_set("ee_frame", "nowhere"), "ee_frame"),
    "ee frame number": (_set("ee_frame", 3), "ee_frame"),
    "gravity shape": (_set("gravity", [0.0, -9.81]), "gravity"),
    "name not a string": (_set("name", 3), "name"),
    "warnings a string": (_set("warnings", "oops"), "warnings"),
    "typo in a key": (_set("frcition", [0.1, 0.1]), "frcition"),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_dicts_name_the_key(case):
    change, key = MALFORMED[case]
    with pytest.raises((RobotFileError, InertiaError)) as err:
        from_dict(_bad(change))
    if case == "mass negative":  # a body no physical body can be: the loaders' InertiaError
        assert err.type is InertiaError and "mass must not be negative" in str(err.value)
    else:
        assert err.type is RobotFileError and f"'{key}'" in str(err.value), str(err.value)


def test_from_dict_takes_numpy_arrays_too():
    """A Python caller may hand numpy arrays and tuples instead of lists."""
    model = _random("tree")
    data = {
        k: np.asarray(v) if k in ("axis", "T_tree", "mass", "com") else v
        for k, v in to_dict(model).items()
    }
    data["parent"] = tuple(np.asarray(data["parent"]))
    _assert_bit_equal(model, from_dict(data))


def test_from_dict_refuses_what_is_not_a_dict():
    with pytest.raises(RobotFileError, match="mapping"):
        from_dict([1, 2, 3])


@pytest.mark.parametrize(
    ("text", "match"),
    [("{not json", "not valid JSON"), ('{"format": NaN}', "NaN is not JSON"), ("[]", "mapping")],
)
def test_bad_json_files_are_robot_file_errors(tmp_path, text, match):
    path = tmp_path / "robot.json"
    path.write_text(text)
    with pytest.raises(RobotFileError, match=match):
        load_json(path)
