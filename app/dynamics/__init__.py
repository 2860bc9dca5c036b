"""The dynamics engine of Dinâmica Lab: numpy only (no viser, no web framework).

Model immutable, state passed in, results returned. Every function takes states of shape
``(n,)`` or ``(N, n)`` (see :mod:`app.dynamics.batch`). Symbols ↔ names: ``docs/symbols.md``.

    >>> from app.dynamics import load_robot, mass_matrix, rnea
    >>> arm = load_robot("planar_2r")
    >>> M = mass_matrix(arm, [0.3, -0.5])
"""

from .aba import AbaTrace, aba, aba_trace, forward_dynamics
from .errors import DynamicsError, InertiaError, RobotFileError, StateError
from .export import load_json, save_json, save_urdf, urdf_text
from .inertia import (
    MassProperties,
    box_inertia,
    check_inertia,
    cylinder_inertia,
    mesh_inertia,
    parallel_axis,
    parallel_axis_to_com,
    principal_axes,
    rod_inertia,
    rotate_inertia,
    spatial_inertia,
    sphere_inertia,
    triangle_inequality_violation,
)
from .kinematics import (
    ee_jacobian,
    ee_jacobian_dot_qd,
    frame_pose,
    link_poses,
    partial_jacobians,
)
from .lagrange import (
    coriolis_matrix,
    gravity_vector,
    kinetic_energy,
    mass_matrix,
    mass_matrix_contributions,
    mass_matrix_derivatives,
    mass_matrix_dot,
    passivity_matrix,
    potential_energy,
)
from .library import load_robot, robot_names
from .model import PRISMATIC, REVOLUTE, RobotModel
from .regressor import (
    BaseParameters,
    Identification,
    base_parameters,
    excitation_trajectory,
    identify,
    model_from_parameters,
    parameter_names,
    parameter_vector,
    planar_2r_pi,
    planar_2r_regressor,
    regressor,
    standard_parameters,
)
from .report import ConsistencyReport, consistency_report
from .rigid_body import (
    BodyState,
    RigidBody,
    angular_momentum_world,
    check_rotation,
    euler_acceleration,
    exp_so3,
    log_so3,
    quat_exp,
    quat_from_rotation,
    quat_multiply,
    rotation_from_quat,
    rotational_kinetic_energy,
)
from .rnea import RneaTrace, jacobian_transpose_times, rnea, rnea_trace
from .spatial import rpy_from_matrix, rpy_matrix
from .urdf import load_urdf, model_from_urdf, resolve_mesh

__all__ = [
    "PRISMATIC",
    "REVOLUTE",
    "AbaTrace",
    "ConsistencyReport",
    "DynamicsError",
    "InertiaError",
    "MassProperties",
    "RneaTrace",
    "RobotFileError",
    "RobotModel",
    "StateError",
    "aba",
    "aba_trace",
    "box_inertia",
    "check_inertia",
    "consistency_report",
    "coriolis_matrix",
    "cylinder_inertia",
    "ee_jacobian",
    "ee_jacobian_dot_qd",
    "forward_dynamics",
    "frame_pose",
    "gravity_vector",
    "jacobian_transpose_times",
    "kinetic_energy",
    "link_poses",
    "load_json",
    "load_robot",
    "load_urdf",
    "mass_matrix",
    "mass_matrix_contributions",
    "mass_matrix_derivatives",
    "mass_matrix_dot",
    "mesh_inertia",
    "model_from_urdf",
    "parallel_axis",
    "parallel_axis_to_com",
    "partial_jacobians",
    "passivity_matrix",
    "potential_energy",
    "principal_axes",
    "resolve_mesh",
    "rnea",
    "rnea_trace",
    "robot_names",
    "rod_inertia",
    "rotate_inertia",
    "save_json",
    "save_urdf",
    "spatial_inertia",
    "sphere_inertia",
    "triangle_inequality_violation",
    "urdf_text",
    "BaseParameters",
    "Identification",
    "base_parameters",
    "excitation_trajectory",
    "identify",
    "model_from_parameters",
    "parameter_names",
    "parameter_vector",
    "planar_2r_pi",
    "planar_2r_regressor",
    "regressor",
    "standard_parameters",
    "BodyState",
    "RigidBody",
    "angular_momentum_world",
    "check_rotation",
    "euler_acceleration",
    "exp_so3",
    "log_so3",
    "quat_exp",
    "quat_from_rotation",
    "quat_multiply",
    "rotation_from_quat",
    "rpy_from_matrix",
    "rpy_matrix",
    "rotational_kinetic_energy",
]
