"""The web app (``app.web``) through ``TestClient``: every endpoint, its numbers against
``app.dynamics`` at the same state and edits, batches, a matrix of bad input (always a 4xx with
a message, never a 500), the start page in both languages, and no URL outside the app in
anything the pages load."""

import json
import re
import subprocess
import sys
from html import escape
from urllib.parse import urlsplit

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.dynamics import (
    aba,
    box_inertia,
    check_inertia,
    consistency_report,
    coriolis_matrix,
    cylinder_inertia,
    gravity_vector,
    kinetic_energy,
    load_robot,
    mass_matrix,
    parallel_axis,
    potential_energy,
    principal_axes,
    rnea,
    robot_names,
    rod_inertia,
    rotate_inertia,
    sphere_inertia,
)
from app.dynamics.library import robot_info
from app.dynamics.spatial import rpy_matrix
from app.web import Settings, create_app
from app.web.jsonable import finite_json

TOL = {"rtol": 1e-12, "atol": 1e-12}
ROBOTS = robot_names()


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(), raise_server_exceptions=False) as c:
        yield c


@pytest.fixture(scope="module")
def models():
    return {name: load_robot(name) for name in ROBOTS}


def random_state(model, rng, shape=()):
    """Random θ, θ̇, θ̈, τ of ``shape + (n,)`` (θ inside finite joint limits)."""
    lo = np.where(np.isfinite(model.q_lower), model.q_lower, -np.pi)
    hi = np.where(np.isfinite(model.q_upper), model.q_upper, np.pi)
    q = rng.uniform(lo, hi, size=(*shape, model.n))
    qd, qdd, tau = (rng.normal(size=(*shape, model.n)) for _ in range(3))
    return q, qd, qdd, tau


def post_dynamics(client, name, **body):
    body = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in body.items()}
    return client.post(f"/api/robots/{name}/dynamics", json=body)


def assert_engine(out, model, q, qd, qdd=None, tau=None):
    """The API's numbers equal the engine's at the same state."""
    np.testing.assert_allclose(out["M"], mass_matrix(model, q), **TOL)
    for form in ("slides", "christoffel"):
        np.testing.assert_allclose(out["C"][form], coriolis_matrix(model, q, qd, form=form), **TOL)
    np.testing.assert_allclose(out["G"], gravity_vector(model, q), **TOL)
    np.testing.assert_allclose(out["K"], kinetic_energy(model, q, qd), **TOL)
    np.testing.assert_allclose(out["P"], potential_energy(model, q), **TOL)
    if qdd is not None:
        np.testing.assert_allclose(out["tau"], rnea(model, q, qd, qdd), **TOL)
    if tau is not None:
        np.testing.assert_allclose(out["qdd"], aba(model, q, qd, tau), **TOL)


# ============================================================================ robots
def test_list_robots_is_the_library(client, models):
    r = client.get("/api/robots")
    assert r.status_code == 200
    listed = r.json()
    assert [x["name"] for x in listed] == ROBOTS
    for x in listed:
        info, model = robot_info(x["name"]), models[x["name"]]
        assert x["title"] == {k: info.title[k] for k in ("pt", "en")}
        assert x["description"] == {k: info.description[k] for k in ("pt", "en")}
        assert x["n"] == model.n
        assert x["joint_names"] == list(model.joint_names)
        assert x["joint_types"] == list(model.joint_type)
        assert (x["view"], x["kind"]) == (info.view, info.kind)


@pytest.mark.parametrize("name", ROBOTS)
def test_robot_parameters_and_report(client, models, name):
    model = models[name]
    r = client.get(f"/api/robots/{name}")
    assert r.status_code == 200
    d = r.json()
    assert d["n"] == model.n and d["gravity"] == model.gravity.tolist()
    assert d["ee_frame"] == model.ee_frame
    for i, body in enumerate(d["bodies"]):
        assert body["link"] == model.link_names[i] and body["joint"] == model.joint_names[i]
        assert body["joint_type"] == model.joint_type[i]
        assert body["mass"] == model.mass[i]
        assert body["com"] == model.com[i].tolist()
        assert body["inertia"] == model.inertia[i].tolist()
        assert body["axis"] == model.axis[i].tolist()
        assert body["rotor_inertia"] == model.rotor_inertia[i]
        assert body["reduction"] == model.reduction[i]
        assert body["friction"] == model.friction[i]
        for key, limit in (("lower", model.q_lower[i]), ("upper", model.q_upper[i])):
            assert body[key] == (float(limit) if np.isfinite(limit) else None)
        parent = model.parent[i]
        assert body["parent_link"] == (None if parent < 0 else model.link_names[parent])
    assert d["consistency"] == finite_json(consistency_report(model).to_dict())
    assert d["warnings"] == list(model.warnings)
    assert {"mass", "inertia", "gravity"} <= set(d["units"])


def test_unknown_robot_is_404_naming_the_robots(client):
    for r in (
        client.get("/api/robots/r2d2"),
        client.post("/api/robots/r2d2/dynamics", json={"q": [0.0]}),
    ):
        assert r.status_code == 404
        assert "unknown robot 'r2d2'" in r.json()["detail"] and "planar_2r" in r.json()["detail"]


# ============================================================================ dynamics
@pytest.mark.parametrize("name", ROBOTS)
def test_dynamics_at_one_state_equals_the_engine(client, models, name):
    model = models[name]
    q, qd, qdd, tau = random_state(model, np.random.default_rng(sum(map(ord, name))))
    r = post_dynamics(client, name, q=q, qd=qd, qdd=qdd, tau=tau)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["batch"] is None and out["n"] == model.n
    assert np.shape(out["M"]) == (model.n, model.n) and np.shape(out["G"]) == (model.n,)
    assert isinstance(out["K"], float) and isinstance(out["P"], float)
    assert_engine(out, model, q, qd, qdd, tau)
    assert {"M", "C", "G", "tau", "qdd", "K", "P"} <= set(out["units"])
    assert out["units"]["K"] == "J"


def test_dynamics_batch_mirrors_shapes(client, models):
    model, N = models["puma560"], 5
    q, qd, qdd, tau = random_state(model, np.random.default_rng(1), (N,))
    out = post_dynamics(client, "puma560", q=q, qd=qd, qdd=qdd, tau=tau).json()
    n = model.n
    assert out["batch"] == N
    assert np.shape(out["M"]) == (N, n, n) and np.shape(out["C"]["slides"]) == (N, n, n)
    assert np.shape(out["G"]) == (N, n) and np.shape(out["tau"]) == (N, n)
    assert np.shape(out["qdd"]) == (N, n) and np.shape(out["K"]) == (N,)
    assert_engine(out, model, q, qd, qdd, tau)


def test_one_state_against_a_batch_is_repeated(client, models):
    model = models["planar_3r"]
    q, qd, _, tau = random_state(model, np.random.default_rng(2), (4,))
    out = post_dynamics(client, "planar_3r", q=q[0], qd=qd, tau=tau[1]).json()
    assert out["batch"] == 4 and np.shape(out["M"]) == (4, 3, 3)
    Q = np.broadcast_to(q[0], (4, 3))
    assert_engine(out, model, Q, qd, tau=np.broadcast_to(tau[1], (4, 3)))


def test_qd_defaults_to_zero_and_optional_outputs(client, models):
    model = models["planar_2r"]
    out = post_dynamics(client, "planar_2r", q=[0.3, -0.4]).json()
    assert out["tau"] is None and out["qdd"] is None and out["K"] == 0.0
    assert_engine(out, model, np.array([0.3, -0.4]), np.zeros(2))


def test_form_selects_one_C(client, models):
    for form in ("slides", "christoffel"):
        out = post_dynamics(client, "planar_2r", q=[0.3, -0.4], qd=[1.0, 2.0], form=form).json()
        assert list(out["C"]) == [form]
        C = coriolis_matrix(models["planar_2r"], [0.3, -0.4], [1.0, 2.0], form=form)
        np.testing.assert_allclose(out["C"][form], C, **TOL)


def test_edits_change_only_that_request(client, models):
    model = models["spatial_3r"]
    q, qd, qdd, tau = random_state(model, np.random.default_rng(3))
    I_new = box_inertia(3.0, 0.1, 0.1, 0.5)
    edits = [
        {"link": "upper_arm", "mass": 3.0, "inertia": I_new.tolist(), "com": [0.0, 0.0, 0.2]},
        {"link": "forearm", "com": [0.1, 0.0, 0.05]},
    ]
    r = post_dynamics(client, "spatial_3r", q=q, qd=qd, qdd=qdd, tau=tau, edits=edits)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["edited_links"] == ["upper_arm", "forearm"]
    edited = model.replace_body("upper_arm", mass=3.0, inertia=I_new, com=[0.0, 0.0, 0.2])
    edited = edited.replace_body("forearm", com=[0.1, 0.0, 0.05])
    assert_engine(out, edited, q, qd, qdd, tau)
    assert not np.allclose(out["M"], mass_matrix(model, q))
    plain = post_dynamics(client, "spatial_3r", q=q, qd=qd).json()  # the library is unchanged
    assert_engine(plain, model, q, qd)


@pytest.mark.slow  # a batch this large goes to the process pool
def test_largest_batch_is_accepted(client, models):
    q = np.random.default_rng(5).normal(size=(10_000, 2))
    out = post_dynamics(client, "planar_2r", q=q, form="slides").json()
    assert out["batch"] == 10_000
    np.testing.assert_allclose(out["M"], mass_matrix(models["planar_2r"], q), **TOL)


# ============================================================================ inertia
def post_inertia(client, shape, mass, **kw):
    return client.post("/api/inertia", json={"shape": shape, "mass": mass, **kw})


@pytest.mark.parametrize(
    ("shape", "formula"),
    [
        ({"kind": "box", "lx": 0.3, "ly": 0.2, "lz": 0.1}, lambda m: box_inertia(m, 0.3, 0.2, 0.1)),
        (
            {"kind": "cylinder", "radius": 0.05, "height": 0.4},
            lambda m: cylinder_inertia(m, 0.05, 0.4),
        ),
        ({"kind": "sphere", "radius": 0.1}, lambda m: sphere_inertia(m, 0.1)),
        ({"kind": "rod", "length": 0.7}, lambda m: rod_inertia(m, 0.7)),
        (
            {"kind": "tensor", "I_c": [[0.02, 0.001, 0.0], [0.001, 0.03, 0.0], [0.0, 0.0, 0.04]]},
            lambda m: np.array([[0.02, 0.001, 0.0], [0.001, 0.03, 0.0], [0.0, 0.0, 0.04]]),
        ),
    ],
)
def test_inertia_of_a_shape_equals_the_engine(client, shape, formula):
    m, r_c, rpy = 2.5, [0.15, -0.05, 0.2], [0.3, -0.7, 1.1]
    R = rpy_matrix(rpy)
    for kw in ({}, {"rpy": rpy}, {"rotation": R.tolist()}):
        resp = post_inertia(client, shape, m, com=r_c, **kw)
        assert resp.status_code == 200, resp.text
        out = resp.json()
        I_shape = formula(m)
        R_used = R if kw else np.eye(3)
        I_c = rotate_inertia(I_shape, R_used)
        I_O = parallel_axis(I_c, m, r_c)
        np.testing.assert_allclose(out["I_shape"], I_shape, **TOL)
        np.testing.assert_allclose(out["rotation"], R_used, **TOL)
        np.testing.assert_allclose(out["I_c"], I_c, **TOL)
        np.testing.assert_allclose(out["I_origin"], I_O, **TOL)
        for key, I in (("about_com", I_c), ("about_origin", I_O)):
            moments, axes = principal_axes(I)
            np.testing.assert_allclose(out["principal"][key]["moments"], moments, **TOL)
            A = np.array(out["principal"][key]["axes"])  # columns: axes, up to sign
            np.testing.assert_allclose(A @ np.diag(moments) @ A.T, I, rtol=1e-9, atol=1e-12)
        lam = np.linalg.eigvalsh(I_c)
        assert out["triangle_margin"] == pytest.approx(lam[0] + lam[1] - lam[2], abs=1e-12)
        assert out["about"]["I_c"]["point"] == "C" and out["about"]["I_origin"]["point"] == "O"
        assert {"pt", "en"} <= set(out["about"]["I_origin"])
        assert out["units"]["I"] == "kg·m²" and out["mass"] == m and out["com"] == r_c


def test_inertia_box_about_a_corner_is_the_textbook_value(client):
    """A cube of side a about a corner, axes along its edges: I_xx = 2/3 m a², I_xy = −m a²/4."""
    a, m = 0.2, 3.0
    out = post_inertia(client, {"kind": "box", "lx": a, "ly": a, "lz": a}, m, com=[a / 2] * 3)
    I = np.array(out.json()["I_origin"])
    np.testing.assert_allclose(np.diag(I), [2 / 3 * m * a**2] * 3, rtol=1e-12)
    np.testing.assert_allclose(I[0, 1], -m * a**2 / 4, rtol=1e-12)
    check_inertia(m, I)


# ============================================================================ bad input
GOOD = {"q": [0.1, 0.2]}
BIG_INT = "1" + "0" * 400
I_TRIANGLE = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 5.0]]
DYN = "/api/robots/planar_2r/dynamics"
INERTIA = "/api/inertia"
BOX = {"kind": "box", "lx": 0.1, "ly": 0.2, "lz": 0.3}

# (path, body: a dict sent as JSON or a str sent raw, expected status, fragment of "detail")
BAD = [
    (DYN, {"q": [0.1]}, 422, "has 2 joints"),
    (DYN, {"q": [[[0.1, 0.2]]]}, 422, "must be a number"),
    (DYN, {"q": "abc"}, 422, "non-empty list"),
    (DYN, {"q": []}, 422, "non-empty list"),
    (DYN, {"q": [[]]}, 422, "at least one value"),
    (DYN, {"q": [True, False]}, 422, "must be a number"),
    (DYN, {"q": ["1", "2"]}, 422, "must be a number"),
    (DYN, {"q": [0.1, None]}, 422, "must be a number"),
    (DYN, {"q": [[0.1, 0.2], 0.3]}, 422, "mixes numbers and lists"),
    (DYN, {"q": [[0.1, 0.2], [0.3]]}, 422, "same length"),
    (DYN, '{"q": [NaN, 0.2]}', 422, "finite"),
    (DYN, '{"q": [Infinity, 0.2]}', 422, "finite"),
    (DYN, '{"q": [0.1, -Infinity]}', 422, "finite"),
    (DYN, '{"q": [1e999, 0.2]}', 422, "finite"),
    (DYN, '{"q": [' + BIG_INT + ", 0.2]}", 422, "finite"),
    (DYN, '{"q": [0.1, 0.2], "tau": [0.0, NaN]}', 422, "tau"),
    (DYN, {"q": [0.1, 0.2], "qd": [0.1, 0.2, 0.3]}, 422, "qd: robot 'planar_2r' has 2 joints"),
    (DYN, {"q": [[0.1, 0.2]] * 2, "qd": [[0.1, 0.2]] * 3}, 422, "batch sizes differ"),
    (DYN, {"q": [[0.0, 0.0]] * 10_001}, 422, "at most 10000 states"),
    (DYN, {"q": [0.0] * 65}, 422, "at most 64 joints"),
    (DYN, {"q": [[0.0] * 65]}, 422, "at most 64 joints"),
    (DYN, {"q": [0.1, 0.2], "qd": [1e200, 1e200]}, 422, "overflow"),
    (DYN, {"qd": [0.1, 0.2]}, 422, "q: Field required"),
    (DYN, {**GOOD, "extra": 1}, 422, "extra: Extra inputs are not permitted"),
    (DYN, {**GOOD, "form": "lagrange"}, 422, "form"),
    (
        DYN,
        {**GOOD, "edits": [{"link": "link9", "mass": 1.0}]},
        422,
        "no link or joint named 'link9'",
    ),
    (DYN, {**GOOD, "edits": [{"link": "link1", "mass": -1.0}]}, 422, "mass must be positive"),
    (DYN, {**GOOD, "edits": [{"link": "link1", "mass": 0}]}, 422, "mass must be positive"),
    (
        DYN,
        {**GOOD, "edits": [{"link": "link1", "inertia": I_TRIANGLE}]},
        422,
        "triangle inequality",
    ),
    (
        DYN,
        {**GOOD, "edits": [{"link": "link1", "inertia": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}]},
        422,
        "symmetric",
    ),
    (
        DYN,
        {**GOOD, "edits": [{"link": "link1", "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}]},
        422,
        "positive definite",
    ),
    (DYN, {**GOOD, "edits": [{"link": "link1", "com": [0.1, 0.2]}]}, 422, "at least 3 items"),
    (DYN, {**GOOD, "edits": [{"link": "link1"}]}, 422, "changes nothing"),
    (DYN, '{"q": [0.1, 0.2], "edits": [{"link": "link1", "mass": NaN}]}', 422, "finite"),
    (DYN, {**GOOD, "edits": [{"link": "link1", "mass": "2"}]}, 422, "valid number"),
    (DYN, {**GOOD, "edits": [{"link": "link1", "mass": 1.0}] * 65}, 422, "at most 64 items"),
    (DYN, "not json", 422, "not valid JSON"),
    (DYN, '{"q": [0.1, 0.2]', 422, "not valid JSON"),
    (DYN, "", 422, "body: Field required"),
    (DYN, "[0.1, 0.2]", 422, "valid dictionary"),
    (DYN, '"q"', 422, "valid dictionary"),
    ("/api/robots/nobody/dynamics", GOOD, 404, "unknown robot 'nobody'"),
    ("/api/robots/" + "x" * 300, None, 422, "at most 200 characters"),
    (INERTIA, {"shape": BOX, "mass": -1.0}, 422, "mass must be positive"),
    (INERTIA, {"shape": BOX, "mass": 0.0}, 422, "mass must be positive"),
    (INERTIA, {"shape": {**BOX, "lx": -0.1}, "mass": 1.0}, 422, "box edge lx must be positive"),
    (INERTIA, {"shape": {**BOX, "lx": 1e200}, "mass": 1.0}, 422, "finite"),
    (INERTIA, {"shape": {**BOX, "lx": "0.1"}, "mass": 1.0}, 422, "valid number"),
    (INERTIA, '{"shape": {"kind": "sphere", "radius": NaN}, "mass": 1.0}', 422, "finite"),
    (INERTIA, {"shape": {"kind": "cylinder", "radius": 0.1}, "mass": 1.0}, 422, "height"),
    (INERTIA, {"shape": {"kind": "cone", "radius": 0.1}, "mass": 1.0}, 422, "kind"),
    (
        INERTIA,
        {"shape": {"kind": "tensor", "I_c": I_TRIANGLE}, "mass": 1.0},
        422,
        "triangle inequality",
    ),
    (
        INERTIA,
        {"shape": {"kind": "tensor", "I_c": [[1, 0, 0], [0, 1, 0], [0, 0, 0]]}, "mass": 1.0},
        422,
        "positive definite",
    ),
    (
        INERTIA,
        {"shape": {"kind": "tensor", "I_c": [[1, 0.2, 0], [0, 1, 0], [0, 0, 1]]}, "mass": 1.0},
        422,
        "symmetric",
    ),
    (INERTIA, {"shape": {"kind": "tensor", "I_c": [[1, 0], [0, 1]]}, "mass": 1.0}, 422, "3 items"),
    (
        INERTIA,
        {"shape": BOX, "mass": 1.0, "rotation": [[2, 0, 0], [0, 1, 0], [0, 0, 1]]},
        422,
        "not a rotation matrix",
    ),
    (
        INERTIA,
        {
            "shape": BOX,
            "mass": 1.0,
            "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
            "rpy": [0, 0, 0],
        },
        422,
        "not both",
    ),
    (INERTIA, {"shape": BOX, "mass": 1.0, "com": [0, 0, 0, 0]}, 422, "at most 3 items"),
    (INERTIA, {"mass": 1.0}, 422, "shape: Field required"),
    (INERTIA, "{", 422, "not valid JSON"),
]


@pytest.mark.parametrize(("path", "body", "status", "fragment"), BAD)
def test_bad_input_is_a_4xx_with_a_message(client, path, body, status, fragment):
    if body is None:
        r = client.get(path)
    elif isinstance(body, str):
        r = client.post(path, content=body, headers={"content-type": "application/json"})
    else:
        r = client.post(path, json=body)
    assert r.status_code == status, r.text
    detail = r.json()["detail"]
    assert isinstance(detail, str) and fragment in detail, detail
    assert "Traceback" not in detail and len(detail) < 2000


def test_garbage_bodies_never_give_a_500(client):
    """Seeded random bodies of odd values (wrong types and shapes) on every POST endpoint."""
    rng = np.random.default_rng(7)
    odd = [None, True, "x", "NaN", -1, 0, 1e308, [], [[]], {}, [1] * 70, [[0.1, 0.2]],
           [0.1, 0.2], [[1, 0, 0], [0, 1, 0], [0, 0, 1]], {"kind": "box"}, [None] * 3]  # fmt: skip
    keys = {
        DYN: ["q", "qd", "qdd", "tau", "edits", "form"],
        INERTIA: ["shape", "mass", "com", "rotation", "rpy"],
    }
    shape_keys = ("lx", "ly", "lz", "radius", "height", "length", "I_c")
    for _ in range(300):
        path = DYN if rng.random() < 0.6 else INERTIA
        pick = lambda: odd[rng.integers(len(odd))]  # noqa: E731
        body = {k: pick() for k in keys[path] if rng.random() < 0.6}
        if path == DYN and rng.random() < 0.3:
            body["edits"] = [{"link": "link1", "mass": pick(), "com": pick(), "inertia": pick()}]
        if path == INERTIA and rng.random() < 0.5:
            kind = str(rng.choice(["box", "cylinder", "sphere", "rod", "tensor"]))
            body["shape"] = {"kind": kind, **{k: pick() for k in shape_keys}}
        r = client.post(path, json=body)
        assert 400 <= r.status_code < 500, (body, r.text)
        assert r.json()["detail"]


N_EXTREME = 200


def test_extreme_numbers_in_well_formed_bodies_never_give_a_500(client):
    """Bodies of the right shapes whose numbers are tiny, huge or zero: 200 with finite
    numbers, or 422 saying why (e.g. an overflow), never a 500 or a NaN in the response."""
    rng = np.random.default_rng(8)
    extreme = [0.0, -0.0, 5e-324, 1e-200, 1e-12, 1.0, -1.0, 3.14, 1e12, 1e200, 1e308, -1e308]
    pick = lambda *shape: rng.choice(extreme, size=shape).tolist()  # noqa: E731
    codes = set()
    for _ in range(N_EXTREME):
        if rng.random() < 0.6:
            path, N = DYN, int(rng.integers(0, 3))
            shape = (2,) if N == 0 else (N, 2)
            body = {"q": pick(*shape), "qd": pick(*shape), "qdd": pick(*shape), "tau": pick(*shape)}
            if rng.random() < 0.5:
                body["edits"] = [{"link": "link2", "mass": pick(), "com": pick(3),
                                  "inertia": np.diag(np.abs(pick(3))).tolist()}]  # fmt: skip
        else:
            path = INERTIA
            kind = str(rng.choice(["box", "cylinder", "sphere", "rod", "tensor"]))
            dims = {"box": ("lx", "ly", "lz"), "cylinder": ("radius", "height"),
                    "sphere": ("radius",), "rod": ("length",), "tensor": ()}[kind]  # fmt: skip
            shape = {"kind": kind, **{k: abs(pick()) for k in dims}}
            if kind == "tensor":
                shape["I_c"] = np.diag(np.abs(pick(3))).tolist()
            body = {"shape": shape, "mass": pick(), "com": pick(3), "rpy": pick(3)}
        r = client.post(path, json=body)
        codes.add(r.status_code)
        assert r.status_code in (200, 422), (body, r.text)
        assert "NaN" not in r.text and "Infinity" not in r.text
        if r.status_code == 422:
            assert r.json()["detail"]
    assert codes == {200, 422}


def test_too_large_a_body_is_413_before_it_is_read():
    settings = Settings(robots=("planar_2r",), max_dynamics_body_bytes=1000, max_body_bytes=500)
    with TestClient(create_app(settings)) as c:
        r = c.post(DYN, json={"q": [[0.0, 0.0]] * 200})
        assert r.status_code == 413 and "too large" in r.json()["detail"]
        assert "1000 bytes" in r.json()["detail"]
        assert c.post(DYN, json=GOOD).status_code == 200
        r = c.post(INERTIA, json={"shape": {"kind": "sphere", "radius": 0.1}, "x": "y" * 600})
        assert r.status_code == 413 and "500 bytes" in r.json()["detail"]


# ============================================================================ pages
def test_start_page_lists_every_robot_in_both_languages(client):
    for query, lang, other in (("", "pt", "en"), ("?lang=en", "en", "pt")):
        r = client.get("/" + query)
        assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
        html = r.text
        assert f'<html lang="{"pt-BR" if lang == "pt" else "en"}">' in html
        for name in ROBOTS:
            info = robot_info(name)
            assert escape(info.title[lang]) in html, (lang, name)
            assert escape(info.description[lang]) in html, (lang, name)
            assert f'href="/api/robots/{name}"' in html
        assert f'href="/?lang={other}"' in html
        assert 'href="/lab/"' in html and 'href="/docs"' in html
    assert "Abrir o laboratório" in client.get("/").text
    assert "Open the lab" in client.get("/?lang=en").text
    assert "Abrir o laboratório" in client.get("/?lang=xx").text  # unknown: the default


def test_start_page_links_the_configured_lab():
    settings = Settings(robots=("planar_2r", "puma560"), lab_url="/laboratorio/", default_lang="en")
    with TestClient(create_app(settings)) as c:
        html = c.get("/").text
        assert 'id="lab-link" href="/laboratorio/"' in html and "Open the lab" in html
        assert 'id="teacher-link" href="/teacher/?lang=en"' in html  # the teacher's room
        assert [r["name"] for r in c.get("/api/robots").json()] == ["planar_2r", "puma560"]
        assert c.get("/api/robots/ur5").status_code == 404


URL = re.compile(r"https?://[^\s\"'`<>)\\]*")

# Absolute URLs inside Swagger UI's own bundle (swagger-ui-bundle-v2 5.31): XML namespaces and
# JSON-Schema / OpenAPI dialect identifiers (compared as strings, never fetched), links in error
# messages and licence comments, and link patterns of its markdown renderer. None is requested
# when the page loads; the one URL Swagger UI does fetch by default, its online validator, is
# switched off by the page (``validatorUrl: null``, asserted below). A new host here after an
# upgrade of the package fails the test, so that someone looks at it.
SWAGGER_UI_HOSTS = {
    "www.w3.org",
    "spec.openapis.org",
    "json-schema.org",
    "datatracker.ietf.org",
    "www.rfc-editor.org",
    "validator.swagger.io",
    "swagger.io",
    "github.com",
    "reactjs.org",
    "redux.js.org",
    "fb.me",
    "spdx.org",
    "example.com",
    "vladimirgorej.com",
    "twitter.com",
    "www.facebook.com",
    "instagram.com",
    "www.tiktok.com",
    "soundcloud.com",
    "base",
    "",  # "https://" alone, or followed by a template or a non-ASCII example host
}


def crawl(client, start, elsewhere=("/lab/",)):
    """Every page and same-origin asset reachable from ``start`` by src / href / url: ...
    (the lab, served by its own server, is ``elsewhere``)."""
    seen, todo, bodies = set(elsewhere), list(start), {}
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        r = client.get(path)
        assert r.status_code == 200, path
        bodies[path] = (r.headers["content-type"], r.content)
        if "html" in r.headers["content-type"]:
            links = re.findall(r'(?:src|href)="([^"]+)"', r.text)
            links += re.findall(r"url: '([^']+)'", r.text)  # Swagger UI's OpenAPI document
            for link in links:
                if link.startswith("data:"):
                    continue
                parts = urlsplit(link)
                assert not parts.scheme and not parts.netloc, f"{path} links {link}"
                todo.append(parts.path + (f"?{parts.query}" if parts.query else ""))
    return bodies


def test_nothing_the_pages_load_names_an_outside_url(tmp_path):
    from app.store import open_store

    store = open_store(data_dir=tmp_path)  # the teacher's room needs one to answer its pages
    try:
        with TestClient(create_app(store=store), raise_server_exceptions=False) as client:
            bodies = crawl(client, ["/", "/?lang=en", "/docs"])
    finally:
        store.close()
    assert {
        "/docs/assets/swagger-ui-bundle.js",
        "/docs/assets/swagger-ui.css",
        "/openapi.json",
        "/teacher/?lang=pt",
        "/teacher/teacher.css",
    } <= set(bodies)
    assert "/api/robots/puma560" in bodies
    for path, (ctype, content) in bodies.items():
        if ctype.startswith("image/"):
            continue
        text = content.decode("utf-8")
        found = URL.findall(text)
        if path == "/docs/assets/swagger-ui-bundle.js":
            hosts = set(re.findall(r"https?://([A-Za-z0-9.-]*)", text))
            assert hosts <= SWAGGER_UI_HOSTS, hosts - SWAGGER_UI_HOSTS
        elif path.endswith(".css"):
            assert not re.search(r"@import|url\(\s*['\"]?(https?:)?//", text), path
        else:  # the app's own pages and JSON: no absolute URL at all
            assert found == [], (path, found)
    docs = bodies["/docs"][1].decode()
    assert '"validatorUrl": null' in docs
    assert "cdn" not in docs.lower()


def test_docs_is_swagger_ui_from_the_installed_package(client):
    bundle = pytest.importorskip("swagger_ui_bundle")
    from pathlib import Path

    r = client.get("/docs/assets/swagger-ui-bundle.js")
    assert r.status_code == 200 and "javascript" in r.headers["content-type"]
    assert r.content == (Path(str(bundle.swagger_ui_path)) / "swagger-ui-bundle.js").read_bytes()
    assert client.get("/docs/assets/index.j2").status_code == 404
    assert client.get("/docs/assets/..%2F..%2F__init__.py").status_code == 404
    assert client.get("/redoc").status_code == 404  # FastAPI's CDN page is off


def test_docs_without_swagger_ui_is_a_self_contained_page():
    with TestClient(create_app(Settings(robots=("planar_2r",), swagger_ui=False))) as c:
        bodies = crawl(c, ["/docs"])
        html = bodies["/docs"][1].decode()
        assert "<script" not in html
        for op in ("GET /api/robots", "POST /api/robots/{name}/dynamics", "POST /api/inertia"):
            assert escape(op) in html
        assert all(URL.findall(b.decode()) == [] for _, b in bodies.values())


def test_openapi_document(client):
    schema = client.get("/openapi.json").json()
    assert "pt-BR" in schema["info"]["description"] and "English" in schema["info"]["description"]
    assert set(schema["paths"]) == {
        "/api/robots",
        "/api/robots/{name}",
        "/api/robots/{name}/dynamics",
        "/api/inertia",
        # a student's lab and scripts (tests/test_students_api.py)
        "/api/classes/{code}/join",
        "/api/resume",
        "/api/me",
        "/api/me/state",
        "/api/me/attempts",
        "/api/me/solution",
        # the teacher's room (tests/test_teacher_api.py)
        "/api/teacher/classes",
        "/api/teacher/classes/{code}",
        "/api/teacher/classes/{code}/report",
        "/api/teacher/classes/{code}/students/{student_id}",
        "/api/teacher/classes/{code}/students/{student_id}/reset-resume",
        "/api/teacher/classes/{code}/lessons/{lesson}",
        "/api/teacher/classes/{code}/policies/{lesson}/{exercise}",
        "/api/teacher/classes/{code}/push",
        "/api/teacher/classes/{code}/banner",
        "/api/teacher/classes/{code}/teachers",
        "/api/teacher/classes/{code}/gradebook.json",
        "/api/teacher/classes/{code}/gradebook.csv",
        "/api/teacher/tokens",
        "/api/teacher/tokens/{token_id}",
    }
    for path, operations in schema["paths"].items():
        if path.startswith("/api/teacher/"):
            assert all(op["tags"] == ["teacher"] for op in operations.values()), path
    assert schema["paths"]["/api/inertia"]["post"]["tags"] == ["inertia"]
    assert schema["paths"]["/api/robots/{name}/dynamics"]["post"]["tags"] == ["dynamics"]
    json.dumps(schema, allow_nan=False)


# ============================================================================ the app
def test_robots_are_loaded_once_and_shared(client):
    library = client.app.state.library
    assert library is not None and set(library.names) == set(ROBOTS)
    client.get("/api/robots")
    post_dynamics(client, "planar_2r", q=[0.0, 0.0])
    assert client.app.state.library is library


def test_without_the_lifespan_robots_load_on_first_use():
    c = TestClient(create_app(Settings(robots=("planar_pp",))))  # not a context manager
    assert [r["name"] for r in c.get("/api/robots").json()] == ["planar_pp"]


@pytest.mark.slow
def test_the_web_app_does_not_import_viser():
    code = (
        "import sys; from app.web import create_app; from fastapi.testclient import TestClient\n"
        "c = TestClient(create_app()); c.get('/'); c.get('/docs')\n"
        "assert 'viser' not in sys.modules, 'viser imported'\n"
        "import app.web.main"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
