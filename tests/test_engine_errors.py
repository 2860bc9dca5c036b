"""The engine's errors carry a code and fields, and each language says them from its texts.

For every code of ``app/texts/*/engine.yaml``: the real call a student (or an API user) would
make raises it where that is feasible, else the error is built with realistic fields; its
Portuguese text has the names and numbers, no English left, and the error pickles (it crosses
the engine process boundary) with its code and fields. Every code the engine raises (found in
the source with ``ast``) has texts in both languages. The classroom and the API say them by code.
"""

from __future__ import annotations

import ast
import math
import pickle
from pathlib import Path

import numpy as np
import pytest

from app import i18n
from app.dynamics import (
    DynamicsError,
    InertiaError,
    RobotFileError,
    StateError,
    aba,
    box_inertia,
    coriolis_matrix,
    load_robot,
    mass_matrix,
    sphere_inertia,
)
from app.dynamics.closed_chain import closed_chain_spec, project_state
from app.dynamics.errors import INTERNAL, subject
from app.dynamics.inertia import check_inertia, check_mass, rotate_inertia
from app.dynamics.library import robot_info
from app.dynamics.operational import SingularTaskError, make_task, operational_space
from app.dynamics.simulate import simulate
from app.engine_messages import error_text

APP = Path(__file__).resolve().parents[1] / "app"
CODES = sorted(
    key.removeprefix("engine.")
    for key in i18n.TEXT
    if key.startswith("engine.") and "." not in key.removeprefix("engine.")
)

# Words that give an English sentence away (the names and numbers put in are free of them).
ENGLISH = (" must ", " got ", " is not ", " needs ", " cannot ", " has ", " the ", " should ")


def _arm():
    return load_robot("planar_2r")


def _triggers() -> dict:
    """code → the call a student or an API user makes that raises it."""
    arm = _arm()
    massless = arm.replace(mass=np.zeros(2), inertia=np.zeros((2, 3, 3)))
    rail = load_robot("planar_3r_rail")
    rail_spec = closed_chain_spec(robot_info("planar_3r_rail"))
    z = np.zeros(2)
    return {
        "mass_not_positive": lambda: arm.replace_body(1, mass=-1.0),
        "mass_not_finite": lambda: arm.replace_body(1, mass=float("nan")),
        "com_not_finite": lambda: arm.replace_body(1, com=[0.0, float("inf"), 0.0]),
        "not_numbers": lambda: arm.replace_body(1, mass="heavy"),
        "param_not_finite": lambda: arm.replace_body(1, friction=-0.5),
        "inertia_not_definite": lambda: check_inertia(1.0, np.diag([0.01, 0.01, 0.0])),
        "inertia_not_semidefinite": lambda: check_inertia(
            1.0, np.diag([-0.01, 0.01, 0.01]), semidefinite_ok=True
        ),
        "triangle_inequality": lambda: check_inertia(1.0, np.diag([0.01, 0.01, 0.05])),
        "inertia_not_symmetric": lambda: check_inertia(
            1.0, [[0.01, 0.002, 0], [0, 0.01, 0], [0, 0, 0.01]], name=subject("link", "a")
        ),
        "inertia_shape": lambda: check_inertia(1.0, np.eye(2)),
        "inertia_not_finite": lambda: check_inertia(1.0, np.diag([0.01, np.inf, 0.01])),
        "mass_inertia_shapes": lambda: check_inertia([1.0, 2.0], np.tile(np.eye(3), (3, 1, 1))),
        "not_positive": lambda: box_inertia(1.0, 0.1, -0.2, 0.1, name=subject("link", "a")),
        "not_finite": lambda: sphere_inertia(1.0, float("nan")),
        "not_rotation": lambda: rotate_inertia(np.eye(3), 2 * np.eye(3)),
        "rotation_shape": lambda: rotate_inertia(np.eye(3), np.eye(2)),
        "moves_no_inertia": lambda: aba(massless, z, z, z),
        "projection_failed": lambda: project_state(
            rail, rail_spec, np.array([0.0, 1.0, 0.0, 9.0]), max_iter=1
        ),
        "state_shape": lambda: mass_matrix(arm, [0.1, 0.2, 0.3]),
        "state_not_finite": lambda: mass_matrix(arm, [0.1, np.nan]),
        "states_not_finite": lambda: mass_matrix(arm, [[0.1, 0.2], [np.inf, 0.0]]),
        "state_required": lambda: coriolis_matrix(arm, z, None),
        "batch_sizes": lambda: coriolis_matrix(arm, np.zeros((3, 2)), np.zeros((4, 2))),
        "coriolis_form": lambda: coriolis_matrix(arm, z, z, form="lagrange"),
        "integrator": lambda: simulate(arm, z, z, duration=0.1, dt=0.01, method="leapfrog"),
        "time_step": lambda: simulate(arm, z, z, duration=0.1, dt=-0.01),
        "duration_short": lambda: simulate(arm, z, z, duration=0.001, dt=0.01),
        "duration_steps": lambda: simulate(arm, z, z, duration=0.105, dt=0.01),
        "unknown_task": lambda: make_task(arm, "sideways"),
        "task_rows": lambda: make_task(arm, [0, 0]),
        "singular_task": lambda: operational_space(arm, z, z, task=[0, 1]),
        "task_not_square": lambda: operational_space(arm, [0.3, 0.5], z),
        "no_body_name": lambda: arm.replace_body("elbow2", mass=1.0),
        "no_body_index": lambda: arm.replace_body(7, mass=1.0),
        "unknown_robot_file": lambda: load_robot("no_such_robot"),
        "no_such_file": lambda: load_robot("/nonexistent/arm.urdf"),
        "no_closed_chain": lambda: closed_chain_spec(None),
        "closed_chain_kind": lambda: closed_chain_spec({"kind": "gear"}),
    }


# Realistic fields by name, for the codes no short real call reaches (most are file errors).
FIELDS = {
    "who": ["link", "link2"],
    "within": "robots/arm/robot.urdf",
    "mass": -1.5,
    "got": "'abc'",
    "shape": (2, 3),
    "what": "mass",
    "unit": "kg",
    "n": 2,
    "width": 2,
    "index": 1,
    "state": 0,
    "joint": "elbow",
    "link": "forearm",
    "frame": "tool",
    "frames": "base, tool",
    "robot": "planar_2r",
    "robots": "planar_2r, puma560",
    "name": "m9",
    "names": ["elbow"],
    "key": "mass",
    "mesh": "meshes/arm.stl",
    "part": "visual",
    "path": "robots/arm/meshes/arm.stl",
    "real": "/etc/passwd",
    "why": "line 3, column 7",
    "tag": "html",
    "count": 50001,
    "limit": 50000,
    "size": 17.5,
    "t": 1.25,
    "dt": "0.01",
    "duration": "0.105",
    "nearest": "0.1",
    "phi": 0.0123,
    "steps": 20,
    "copies": 3,
    "parent": 2,
    "type": "floating",
    "axis": [0.0, 0.0, 0.0],
    "function": "planar_2r_pi",
    "param": "friction",
    "low": "≥ 0",
    "body": 5,
    "sizes": [("q", 3), ("qd", 4)],
    "states": [("q", 3), ("qd", 4)],
    "known": ["rk4", "euler"],
    "forms": "('christoffel', 'slides')",
    "message": "stack needs at least one model",
    "moments": [-0.01, 0.02, 0.03],
}


def _fields(code: str) -> dict:
    fields = {
        name: FIELDS.get(name, 7) for name in i18n.placeholders(i18n.t(f"engine.{code}", "en"))
    }
    fields.setdefault("who", FIELDS["who"])
    return fields


def _error(code: str) -> DynamicsError:
    call = _triggers().get(code)
    if call is None:
        return DynamicsError(code, **_fields(code))
    with pytest.raises(DynamicsError) as info:
        call()
    assert info.value.code == code, (code, info.value.code, str(info.value))
    return info.value


@pytest.mark.parametrize("code", CODES)
def test_every_code_is_said_in_portuguese_with_its_fields_and_pickles(code):
    error = _error(code)
    en, pt = error.text("en"), error_text(error, "pt")
    assert str(error) == en == error_text(error, "en")
    assert pt.strip() and pt != en
    for name, value in error.fields.items():  # names and numbers are kept
        if name in ("who", "batch"):  # the subject, worded in each language
            continue
        if isinstance(value, str) and value and not i18n.has(f"engine.what.{value}"):
            if not i18n.has(f"engine.part.{value}"):
                assert value in pt, (value, pt)
        elif isinstance(value, int) and not isinstance(value, bool):
            assert str(value) in pt.replace(",", ""), (value, pt)
        elif isinstance(value, float) and math.isfinite(value) and 1e-3 < abs(value) < 1e6:
            assert f"{value:g}"[:3] in pt, (value, pt)
    if code != INTERNAL:  # an uncoded message is English by definition, marked so
        assert not any(w in f" {pt} " for w in ENGLISH), pt
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error)
    assert (back.code, repr(back.fields), str(back)) == (error.code, repr(error.fields), en)


def test_errors_keep_their_type_and_are_value_errors():
    for kind in (DynamicsError, InertiaError, StateError, RobotFileError, SingularTaskError):
        error = kind("mass_not_positive", who=subject("link", "link2"), mass=-1.0)
        assert isinstance(error, ValueError) and isinstance(error, DynamicsError)
        assert str(error) == "link 'link2': mass must be positive, got -1.0 kg"
        assert error.text("pt") == "elo 'link2': a massa deve ser positiva; recebido -1.0 kg"
        assert type(pickle.loads(pickle.dumps(error))) is kind
    with pytest.raises(SingularTaskError):
        _triggers()["singular_task"]()


def test_an_error_without_a_code_is_english_marked_as_such():
    old = DynamicsError("some sentence nobody coded")
    assert old.code == INTERNAL and str(old) == "some sentence nobody coded"
    assert error_text(old, "pt") == "(mensagem do motor, em inglês) some sentence nobody coded"
    plain = np.linalg.LinAlgError("Singular matrix")
    assert error_text(plain, "en") == "Singular matrix"
    assert error_text(plain, "pt") == "(mensagem do motor, em inglês) Singular matrix"


def test_a_file_error_says_the_file_and_the_batch_index():
    with pytest.raises(InertiaError) as info:
        check_inertia([1.0, 2.0, -1.0], np.tile(np.eye(3) * 0.01, (3, 1, 1)))
    assert str(info.value) == "body [batch index (2,)]: mass must be positive, got -1.0 kg"
    assert info.value.text("pt") == (
        "corpo [índice no lote (2,)]: a massa deve ser positiva; recebido -1.0 kg"
    )
    inner = info.value.within("robot.yaml")
    assert inner.code == "mass_not_positive" and str(inner).startswith("robot.yaml: body [")
    with pytest.raises(InertiaError, match="mass"):
        check_mass(0.0)


def _raised_codes() -> set[str]:
    """Every literal code of an ``…Error("code", …)``, ``_mesh_error("code", …)`` or
    ``….fail(field, "code", …)`` call in the engine and the web API."""
    codes = set()
    for path in [*(APP / "dynamics").glob("*.py"), *(APP / "web").rglob("*.py")]:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, ast.Call):
                continue
            func = node.func
            name = func.id if isinstance(func, ast.Name) else getattr(func, "attr", "")
            position = 1 if name == "fail" else 0
            if not (name.endswith("Error") or name in ("_mesh_error", "fail")):
                continue
            if len(node.args) > position:
                arg = node.args[position]
                if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                    if node.keywords or arg.value.isidentifier():
                        codes.add((path.name, arg.value))
    return codes


def test_every_code_the_engine_raises_has_texts_in_both_languages():
    found = _raised_codes()
    assert len(found) > 150
    missing = sorted((f, c) for f, c in found if f"engine.{c}" not in i18n.TEXT)
    assert not missing, missing
    for _, code in found:
        assert set(i18n.TEXT[f"engine.{code}"]) == set(i18n.LANGUAGES)


def test_the_classroom_says_the_engines_refusal_in_the_students_language():
    from app import stepping
    from app.classroom import Arm, Classroom

    arm = _arm()
    room = Classroom()
    room.add("a", Arm(arm, np.zeros(2), np.zeros(2), running=True, language="pt"))
    groups, stacks = room._prepare(1 / 30)
    job = groups[0].job
    bad = type(job)(**{**vars(job), "q": np.full((1, 2), np.nan)})
    result = stepping.advance(bad, stacks)
    assert isinstance(result.error, StateError) and result.error.code == "states_not_finite"
    back = pickle.loads(pickle.dumps(result))  # as it comes back from the engine process
    assert back.error.code == "states_not_finite" and back.error.fields == result.error.fields
    assert error_text(back.error, "pt") == (
        "q: θ (rad ou m) contém NaN ou infinito (no estado 0, índice 0)"
    )


def test_the_api_returns_the_code_and_fields_of_an_engine_error():
    from fastapi.testclient import TestClient

    from app.web.app import create_app

    client = TestClient(create_app())
    body = {"q": [0.1, 0.2, 0.3]}
    r = client.post("/api/robots/planar_2r/dynamics", json=body)
    assert r.status_code == 422
    data = r.json()
    assert data["code"] == "state_joints"
    assert data["fields"]["n"] == 2 and data["fields"]["got"] == 3
    assert data["detail"].startswith("q: robot 'planar_2r' has 2 joints")
    assert data["detail_pt"].startswith("q: o robô 'planar_2r' tem 2 juntas")
    r = client.post(
        "/api/robots/planar_2r/dynamics",
        json={"q": [0.1, 0.2], "edits": [{"link": "link2", "mass": -1.0}]},
    )
    assert r.status_code == 422, r.text
    data = r.json()
    assert data["code"] == "mass_not_positive"
    assert data["fields"]["who"] == ["link", "link2"] and data["fields"]["mass"] == -1.0
    assert data["detail"] == "link 'link2': mass must be positive, got -1.0 kg"
