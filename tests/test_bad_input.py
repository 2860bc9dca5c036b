"""Impossible or malformed input is refused with a message a student can act on.

Every refusal is a ``ValueError`` subclass of the engine's own (:mod:`app.dynamics.errors`),
never a bare numpy / lxml / yourdfpy exception, and its message names the link, joint, file or
argument at fault and the condition it violates. ``refused`` checks both: the ``match=`` text
and that the exception is ours.
"""

import contextlib
import re

import numpy as np
import pytest
from lxml import etree

from app.dynamics import (
    DynamicsError,
    InertiaError,
    RobotFileError,
    RobotModel,
    StateError,
    aba,
    check_inertia,
    coriolis_matrix,
    ee_jacobian,
    forward_dynamics,
    gravity_vector,
    kinetic_energy,
    load_robot,
    mass_matrix,
    mass_matrix_derivatives,
    partial_jacobians,
    passivity_matrix,
    potential_energy,
    rnea,
    rnea_trace,
)

FOREIGN = (np.linalg.LinAlgError, TypeError, AttributeError, etree.LxmlError)


def assert_ours(err: BaseException, kind: type = DynamicsError) -> None:
    """The exception is one of the engine's, with a one-line message of its own."""
    assert isinstance(err, kind), f"{type(err).__module__}.{type(err).__name__}: {err}"
    assert type(err).__module__ == "app.dynamics.errors"
    assert not isinstance(err, FOREIGN)
    msg = str(err)
    assert msg.strip(), "empty message"
    assert "Traceback" not in msg and "\n" not in msg


@contextlib.contextmanager
def refused(match: str, kind: type = DynamicsError):
    """``pytest.raises(ValueError, match=match)``, then :func:`assert_ours`."""
    with pytest.raises(ValueError, match=match) as info:
        yield info
    assert_ours(info.value, kind)


@pytest.fixture(scope="module")
def arm():
    return load_robot("planar_2r")


Z2 = np.zeros(2)

# =============================================================================================
# Masses and inertia tensors
# =============================================================================================

GOOD_I = np.diag([0.02, 0.03, 0.04])

BAD_BODIES = [
    pytest.param(-2.0, GOOD_I, r"mass must be positive, got -2\.0 kg", id="negative-mass"),
    pytest.param(0.0, GOOD_I, r"mass must be positive, got 0\.0 kg", id="zero-mass"),
    pytest.param(
        1.0, np.diag([0.02, 0.03, -0.04]), r"inertia must be positive definite", id="not-PD"
    ),
    pytest.param(
        1.0,
        np.array([[0.02, 0.05, 0.0], [0.05, 0.02, 0.0], [0.0, 0.0, 0.03]]),  # eigenvalue −0.03
        r"inertia must be positive definite, principal moments are \(-0\.03",
        id="indefinite-offdiagonal",
    ),
    pytest.param(
        1.0,
        np.diag([0.01, 0.01, 0.05]),
        r"inertia violates the triangle inequality I1 \+ I2 >= I3 \(0\.01 \+ 0\.01 < 0\.05",
        id="triangle",
    ),
    pytest.param(
        1.0,
        GOOD_I + np.triu(np.full((3, 3), 0.001), 1),
        r"inertia must be symmetric",
        id="not-symmetric",
    ),
    pytest.param(1.0, np.full((3, 3), np.nan), r"inertia must be finite", id="nan-inertia"),
    pytest.param(np.inf, GOOD_I, r"mass must be finite", id="inf-mass"),
]


@pytest.mark.parametrize("mass, I, problem", BAD_BODIES)
def test_check_inertia_refuses(mass, I, problem):
    with refused(r"^link 'forearm': " + problem, InertiaError):
        check_inertia(mass, I, name="link 'forearm'")


def test_check_inertia_default_name_and_shape():
    with refused(r"^body: mass must be positive", InertiaError):
        check_inertia(-1.0, GOOD_I)
    with refused(r"^body: inertia must be a 3×3 matrix, got shape \(2, 2\)", InertiaError):
        check_inertia(1.0, np.eye(2))


@pytest.mark.parametrize("mass, I, problem", BAD_BODIES)
@pytest.mark.parametrize("body", ["link2", "joint2", 1])
def test_replace_body_refuses_and_names_the_link(arm, body, mass, I, problem):
    with refused(r"^link 'link2': " + problem, InertiaError):
        arm.replace_body(body, mass=mass, inertia=I)
    # the model is immutable: nothing changed
    assert arm.mass[1] == 1.5 and arm.inertia[1][2, 2] == pytest.approx(0.08045)


def test_replace_body_checks_the_new_mass_against_the_old_inertia(arm):
    with refused(r"^link 'link1': mass must be positive, got -1\.0 kg", InertiaError):
        arm.replace_body("link1", mass=-1.0)
    with refused(r"^link 'link1': inertia violates the triangle inequality", InertiaError):
        arm.replace_body("link1", inertia=np.diag([0.01, 0.01, 0.05]))


@pytest.mark.parametrize(
    "changes, problem",
    [
        ({"com": [0.1, 0.2]}, r"centre of mass must be 3 finite numbers"),
        ({"com": [0.1, np.nan, 0.0]}, r"centre of mass must be 3 finite numbers"),
        ({"friction": -0.1}, r"friction must be a finite number ≥ 0"),
        ({"rotor_inertia": np.nan}, r"rotor_inertia must be a finite number ≥ 0"),
        ({"reduction": 0.0}, r"reduction must be a finite number > 0"),
        ({"inertia": np.eye(2)}, r"inertia must be a 3×3 matrix"),
    ],
)
def test_replace_body_refuses_other_parameters(arm, changes, problem):
    with refused(r"^link 'link2': " + problem, InertiaError):
        arm.replace_body("link2", **changes)


def test_replace_body_unknown_link(arm):
    with refused(r"no link or joint named 'elbow' \(links: link1, link2\)"):
        arm.replace_body("elbow", mass=1.0)
    with refused(r"no body 5 \(it has 2\)"):
        arm.replace_body(5, mass=1.0)


@pytest.mark.parametrize(
    "changes",
    [
        pytest.param(
            {"mass": "abc"},
        ),
        pytest.param(
            {"inertia": "abc"},
        ),
        pytest.param({"com": "abc"}),
        pytest.param(
            {"friction": "abc"},
        ),
    ],
)
def test_replace_body_refuses_text(arm, changes):
    with refused(r"^link 'link2': ", InertiaError):
        arm.replace_body("link2", **changes)


@pytest.mark.parametrize("mass, I", [("abc", GOOD_I), (1.0, "abc")])
def test_check_inertia_refuses_text(mass, I):
    with refused(r"^link 'forearm': ", InertiaError):
        check_inertia(mass, I, name="link 'forearm'")


# =============================================================================================
# URDF files
# =============================================================================================


def inertial(mass=1.0, I=(0.02, 0.02, 0.01)):
    ixx, iyy, izz = I
    return (
        f'<inertial><origin xyz="0 0 0.2"/><mass value="{mass}"/>'
        f'<inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>'
    )


def urdf(forearm=None, elbow_type="revolute", elbow_axis="0 1 0", elbow_extra="", tool=False):
    """A 2-link arm: base —shoulder→ upper_arm —elbow→ forearm (—wrist (floating)→ tool)."""
    limit = '<limit lower="-2" upper="2" effort="10" velocity="3"/>'
    elbow_limit = limit if elbow_type in ("revolute", "prismatic") else ""
    text = f"""<?xml version="1.0"?>
<robot name="test_arm">
  <link name="base"/>
  <link name="upper_arm">{inertial()}</link>
  <link name="forearm">{forearm if forearm is not None else inertial()}</link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper_arm"/><axis xyz="0 1 0"/>{limit}
  </joint>
  <joint name="elbow" type="{elbow_type}">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0 0 0.4"/>
    <axis xyz="{elbow_axis}"/>{elbow_limit}{elbow_extra}
  </joint>
"""
    if tool:
        text += f"""  <link name="tool">{inertial(0.3)}</link>
  <joint name="wrist" type="floating"><parent link="forearm"/><child link="tool"/></joint>
"""
    return text + "</robot>\n"


def write(tmp_path, text, name="arm.urdf"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_test_urdf_loads(tmp_path):
    model = load_robot(write(tmp_path, urdf()))
    assert model.joint_names == ("shoulder", "elbow") and model.warnings == ()


def test_urdf_negative_mass_names_link_and_file(tmp_path):
    path = write(tmp_path, urdf(forearm=inertial(mass=-2.0)))
    with refused(
        re.escape(f"{path}: link 'forearm': mass must not be negative, got -2.0 kg"), InertiaError
    ):
        load_robot(path)


def test_urdf_not_positive_semidefinite_names_link(tmp_path):
    path = write(tmp_path, urdf(forearm=inertial(I=(0.02, 0.02, -0.01))))
    with refused(r"link 'forearm': inertia tensor is not positive semi-definite", InertiaError):
        load_robot(path)


def test_urdf_nan_mass_names_link(tmp_path):
    path = write(tmp_path, urdf(forearm=inertial(mass="nan")))
    with refused(r"link 'forearm': mass, inertia or inertial origin is NaN or inf", InertiaError):
        load_robot(path)


def test_urdf_triangle_violation_loads_with_a_warning(tmp_path):
    model = load_robot(write(tmp_path, urdf(forearm=inertial(I=(0.01, 0.01, 0.05)))))
    assert model.n == 2
    assert len(model.warnings) == 1
    (warning,) = model.warnings
    assert "link 'forearm'" in warning and "triangle inequality" in warning
    assert "upper_arm" not in warning
    # but editing that body through replace_body refuses the same tensor
    with refused(r"^link 'forearm': inertia violates the triangle inequality", InertiaError):
        model.replace_body("forearm", inertia=model.inertia[1])


def test_urdf_not_xml(tmp_path):
    path = write(tmp_path, "this is not a robot <robot")
    with refused(re.escape(str(path)) + r": not valid XML", RobotFileError):
        load_robot(path)


def test_urdf_empty_file(tmp_path):
    path = write(tmp_path, "")
    with refused(re.escape(str(path)) + r": not valid XML \(Document is empty", RobotFileError):
        load_robot(path)


def test_urdf_root_is_not_robot(tmp_path):
    path = write(tmp_path, '<?xml version="1.0"?><sdf version="1.6"/>')
    with refused(r"the root element must be <robot>, found <sdf>", RobotFileError):
        load_robot(path)


def test_urdf_missing_file(tmp_path):
    path = tmp_path / "nowhere.urdf"
    with refused(re.escape(f"{path}: no such file"), RobotFileError):
        load_robot(path)


def test_unknown_robot_name():
    with refused(
        r"unknown robot 'no_such_arm': not a robot of the library \(.*planar_2r.*\)", RobotFileError
    ):
        load_robot("no_such_arm")


def test_floating_joint_is_refused_unless_locked(tmp_path):
    path = write(tmp_path, urdf(tool=True))
    with refused(
        r"joint 'wrist' is floating; only revolute, continuous, prismatic and fixed "
        r"joints are supported \(lock it with locked_joints\)",
        RobotFileError,
    ):
        load_robot(path)
    model = load_robot(path, locked_joints={"wrist": 0.0})
    assert model.joint_names == ("shoulder", "elbow")
    assert model.mass[1] == pytest.approx(1.0 + 0.3)  # the tool is merged into the forearm


def test_mimic_joint_is_refused_unless_locked(tmp_path):
    path = write(tmp_path, urdf(elbow_extra='<mimic joint="shoulder" multiplier="2"/>'))
    with refused(
        r"joint 'elbow' mimics joint 'shoulder'; mimic joints are not supported", RobotFileError
    ):
        load_robot(path)
    model = load_robot(path, locked_joints={"elbow": 0.3})
    assert model.joint_names == ("shoulder",)
    assert model.mass[0] == pytest.approx(2.0)


def test_locking_an_unknown_joint(tmp_path):
    with refused(r"locked_joints names no joint of this robot: \['knee'\]", RobotFileError):
        load_robot(write(tmp_path, urdf()), locked_joints={"knee": 0.0})


def test_locking_at_a_non_number(tmp_path):
    with refused(r"elbow", RobotFileError):
        load_robot(write(tmp_path, urdf()), locked_joints={"elbow": "abc"})


@pytest.mark.parametrize("elbow_type", ["revolute", "prismatic", "continuous"])
def test_zero_joint_axis(tmp_path, elbow_type):
    path = write(tmp_path, urdf(elbow_type=elbow_type, elbow_axis="0 0 0"))
    with refused(r"joint 'elbow' has a zero or invalid axis \[0\.0, 0\.0, 0\.0\]", RobotFileError):
        load_robot(path)


# =============================================================================================
# Joint states
# =============================================================================================

# Every public function that takes a state, with a valid call for the 2R arm: name -> f(q).
STATE_FUNCTIONS = {
    "mass_matrix": lambda m, q: mass_matrix(m, q),
    "mass_matrix_derivatives": lambda m, q: mass_matrix_derivatives(m, q),
    "coriolis_matrix": lambda m, q: coriolis_matrix(m, q, Z2),
    "passivity_matrix": lambda m, q: passivity_matrix(m, q, Z2, form="slides"),
    "gravity_vector": lambda m, q: gravity_vector(m, q),
    "rnea": lambda m, q: rnea(m, q, Z2, Z2),
    "rnea_trace": lambda m, q: rnea_trace(m, q, Z2, Z2),
    "aba": lambda m, q: aba(m, q, Z2, Z2),
    "forward_dynamics": lambda m, q: forward_dynamics(m, q, Z2, Z2, method="mass_matrix"),
    "kinetic_energy": lambda m, q: kinetic_energy(m, q, Z2),
    "potential_energy": lambda m, q: potential_energy(m, q),
    "ee_jacobian": lambda m, q: ee_jacobian(m, q),
    "partial_jacobians": lambda m, q: partial_jacobians(m, q),
}


@pytest.mark.parametrize("fn", STATE_FUNCTIONS.values(), ids=STATE_FUNCTIONS.keys())
def test_every_function_refuses_a_bad_q(arm, fn):
    fn(arm, [0.1, 0.2])  # the valid call works
    with refused(r"^q: θ \(rad or m\) contains NaN or inf \(at index 1\)", StateError):
        fn(arm, [0.1, np.nan])
    with refused(
        r"^q: θ \(rad or m\) must have shape \(2,\) or \(N, 2\); got shape \(3,\)", StateError
    ):
        fn(arm, [0.1, 0.2, 0.3])
    with refused(r"^q: θ \(rad or m\) must be numbers, got str", StateError):
        fn(arm, "abc")


@pytest.mark.parametrize(
    "call, arg, what",
    [
        (lambda m, x: rnea(m, Z2, x, Z2), "qd", r"θ̇ \(rad/s or m/s\)"),
        (lambda m, x: rnea(m, Z2, Z2, x), "qdd", r"θ̈ \(rad/s² or m/s²\)"),
        (lambda m, x: aba(m, Z2, Z2, x), "tau", r"τ \(N·m or N\)"),
        (lambda m, x: kinetic_energy(m, Z2, x), "qd", r"θ̇ \(rad/s or m/s\)"),
    ],
)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_state_names_the_argument(arm, call, arg, what, bad):
    with refused(rf"^{arg}: {what} contains NaN or inf \(at index 0\)", StateError):
        call(arm, [bad, 0.0])


def test_non_finite_in_a_batch_names_state_and_index(arm):
    qd = np.zeros((5, 2))
    qd[3, 1] = np.nan
    with refused(r"^qd: .* contains NaN or inf \(at state 3, index 1\)", StateError):
        rnea(arm, np.zeros((5, 2)), qd, np.zeros((5, 2)))


@pytest.mark.parametrize(
    "q, shape",
    [
        ([0.1, 0.2, 0.3], r"\(3,\)"),
        (np.zeros((4, 2, 2)), r"\(4, 2, 2\)"),
        (np.zeros((4, 3)), r"\(4, 3\)"),
        (0.5, r"\(\)"),
        ([], r"\(0,\)"),
        (np.zeros((0, 2)), r"\(0, 2\)"),
    ],
    ids=["3-numbers", "3-D", "N-by-3", "scalar", "empty", "no-states"],
)
def test_wrong_state_shape(arm, q, shape):
    with refused(
        rf"^q: θ \(rad or m\) must have shape \(2,\) or \(N, 2\); got shape {shape}$", StateError
    ):
        rnea(arm, q, Z2, Z2)


@pytest.mark.parametrize(
    "q, kind",
    [
        ("abc", "str"),
        ("0.1 0.2", "str"),
        (b"ab", "bytes"),
        ([[0.1, 0.2], [0.3]], "list"),
        ({"joint1": 0.1}, "dict"),
        (object(), "object"),
    ],
    ids=["str", "str-of-numbers", "bytes", "ragged", "dict", "object"],
)
def test_state_that_is_not_numbers(arm, q, kind):
    with refused(rf"^q: θ \(rad or m\) must be numbers, got {kind}\b", StateError):
        mass_matrix(arm, q)


@pytest.mark.parametrize(
    "call",
    [
        pytest.param(
            lambda m: rnea(m, None, Z2, Z2),
            id="q=None",
        ),
        pytest.param(
            lambda m: rnea(m, Z2, Z2, qdd=None),
            id="qdd=None",
        ),
    ],
)
def test_required_state_given_as_none(arm, call):
    with refused(r"^q(dd)?: ", StateError):
        call(arm)


def test_mismatched_batch_sizes(arm):
    with refused(r"^batch sizes do not match: q has 3, qd has 4, qdd has 1$", StateError):
        rnea(arm, np.zeros((3, 2)), np.zeros((4, 2)), Z2)
    with refused(r"^batch sizes do not match: q has 2, qd has 5$", StateError):
        coriolis_matrix(arm, np.zeros((2, 2)), np.zeros((5, 2)))


def test_batch_size_against_a_stacked_model(arm):
    stacked = RobotModel.stack([arm, arm.replace_body("link2", mass=2.0), arm])
    with refused(r"batch sizes do not match: q has 4, .*the model has 3$", StateError):
        rnea(stacked, np.zeros((4, 2)), Z2, Z2)


def test_external_wrench_shape_and_values(arm):
    with refused(r"^f_ext: .* must have shape \(6,\) or \(N, 6\); got shape \(3,\)", StateError):
        rnea(arm, Z2, Z2, Z2, f_ext=[1.0, 2.0, 3.0])
    with refused(r"^f_ext: .* contains NaN or inf \(at index 5\)", StateError):
        rnea(arm, Z2, Z2, Z2, f_ext=[0, 0, 0, 0, 0, np.nan])


# =============================================================================================
# Options
# =============================================================================================


@pytest.mark.parametrize("form", ["lagrange", "Christoffel", "", None])
def test_unknown_coriolis_form(arm, form):
    pattern = r"^coriolis_matrix: form must be one of \('christoffel', 'slides'\), got "
    with refused(pattern + re.escape(repr(form))):
        coriolis_matrix(arm, Z2, Z2, form=form)
    with refused(pattern):
        passivity_matrix(arm, Z2, Z2, form=form)


@pytest.mark.parametrize("method", ["crba", "ABA", "inv"])
def test_unknown_forward_dynamics_method(arm, method):
    with refused(
        r"^forward_dynamics: method must be 'aba' or 'mass_matrix', got " + re.escape(f"'{method}'")
    ):
        forward_dynamics(arm, Z2, Z2, Z2, method=method)


def test_forward_dynamics_of_a_massless_robot(arm):
    """M(θ) singular: both methods refuse with our error, not numpy's LinAlgError."""
    massless = arm.replace(mass=np.zeros(2), inertia=np.zeros((2, 3, 3)))
    with refused(r"joint 'joint2' moves no inertia \(D_i = 0\)"):
        aba(massless, Z2, Z2, Z2)
    with refused(r"M\(θ\) is not positive definite at this state"):
        forward_dynamics(massless, Z2, Z2, Z2, method="mass_matrix")


def test_rotor_inertia_on_a_prismatic_joint_is_refused():
    pp = load_robot("planar_pp")
    with refused(
        r"^joint 'joint2': rotor inertia on a prismatic joint is not supported", InertiaError
    ):
        pp.replace_body("link2", rotor_inertia=1e-4)


def test_inertia_near_the_largest_float_is_refused_not_a_crash():
    I = np.diag([1e308, 1e308, 1e308])
    I[0, 1] = I[1, 0] = 1e308
    with refused(r"^x: inertia must be positive definite", InertiaError):
        check_inertia(1.0, I, name="x")


@pytest.mark.parametrize("states", [1, 10, 11, 400])  # 6, 60 (Python's check), 66, 2400 numbers
def test_nan_and_inf_are_refused_whichever_way_the_states_are_checked(states):
    """Small arrays are checked in Python, large ones by numpy (app.dynamics.batch.SMALL):
    both find a NaN or an inf anywhere, and let huge finite numbers through."""
    from app.dynamics import load_robot, mass_matrix
    from app.dynamics.errors import StateError

    puma = load_robot("puma560")
    for bad in (np.nan, np.inf, -np.inf):
        q = np.zeros((states, 6))
        q[-1, -1] = bad
        with pytest.raises(StateError):
            mass_matrix(puma, q if states > 1 else q[0])
    big = mass_matrix(puma, np.full((states, 6), 1e300))  # finite: accepted, whatever its size
    assert big.shape == (states, 6, 6) and np.isfinite(big).all()
