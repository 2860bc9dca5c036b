"""``POST /api/inertia``: the inertia of a shape placed in a link frame (slides 9–14)."""

from __future__ import annotations

import numpy as np
from fastapi import APIRouter

from app.dynamics import (
    box_inertia,
    check_inertia,
    cylinder_inertia,
    parallel_axis,
    principal_axes,
    rod_inertia,
    rotate_inertia,
    sphere_inertia,
)
from app.dynamics.spatial import rpy_matrix
from app.i18n import LANGUAGES, t

from ..jsonable import result
from ..schemas import InertiaRequest, InertiaResponse

router = APIRouter(prefix="/inertia", tags=["inertia"])

UNITS = {
    "mass": "kg",
    "com": "m",
    "rotation": "1 (a rotation matrix)",
    "rpy": "rad",
    "I": "kg·m²",
    "moments": "kg·m²",
}

ABOUT = {
    "I_shape": {"point": "C", "axes": "shape"},
    "I_c": {"point": "C", "axes": "frame"},
    "I_origin": {"point": "O", "axes": "frame"},
    "principal": {"point": "C and O", "axes": "frame"},
}
"""What each tensor of the answer is about; its words (``en``, ``pt``) are the texts
``inertia_about_<name>`` of app/texts/<lang>/web.yaml (see :func:`about`)."""


def about() -> dict[str, dict[str, str]]:
    """:data:`ABOUT` with each entry's description in every language."""
    return {
        name: {**where, **{lang: t(f"inertia_about_{name}", lang) for lang in LANGUAGES}}
        for name, where in ABOUT.items()
    }


def shape_inertia(body: InertiaRequest) -> np.ndarray:
    """I about the centre of mass, in the shape's axes (the engine's formulas)."""
    s, m, name = body.shape, body.mass, body.shape.kind
    if s.kind == "box":
        return box_inertia(m, s.lx, s.ly, s.lz, name=name)
    if s.kind == "cylinder":
        return cylinder_inertia(m, s.radius, s.height, name=name)
    if s.kind == "sphere":
        return sphere_inertia(m, s.radius, name=name)
    if s.kind == "rod":
        return rod_inertia(m, s.length, name=name)
    return np.array(s.I_c, dtype=float)


def _principal(I: np.ndarray, what: str) -> dict:
    moments, axes = principal_axes(I)
    return {"moments": result(moments, f"{what} moments"), "axes": result(axes, f"{what} axes")}


@router.post("", response_model=InertiaResponse, summary="Inertia of a shape")
def inertia(body: InertiaRequest) -> dict:
    """I_c from the shape's formula (box l×w×h, solid cylinder r×h, sphere r, thin rod l, or a
    tensor typed in), turned into the link frame by `rotation` (or `rpy`), moved to the frame
    origin by the parallel-axis theorem, with principal moments and axes. `about` says about
    which point and in which axes each number is. An impossible body (mass ≤ 0, a tensor not
    symmetric, not positive definite or violating I1 + I2 ≥ I3) is refused (422) saying why."""
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused by result()
        return _inertia(body)


def _inertia(body: InertiaRequest) -> dict:
    I_shape = shape_inertia(body)
    check_inertia(
        body.mass, I_shape, name=body.shape.kind, semidefinite_ok=body.shape.kind == "rod"
    )
    if body.rpy is not None:
        R = rpy_matrix(body.rpy)
    elif body.rotation is not None:
        R = np.array(body.rotation, dtype=float)
    else:
        R = np.eye(3)
    I_c = rotate_inertia(I_shape, R, name="rotation")
    r = np.array(body.com, dtype=float)
    I_origin = parallel_axis(I_c, body.mass, r)
    return {
        "shape": body.shape.model_dump(),
        "mass": body.mass,
        "com": body.com,
        "rotation": result(R, "rotation"),
        "I_shape": result(I_shape, "I_shape"),
        "I_c": result(I_c, "I_c"),
        "I_origin": result(I_origin, "I_origin"),
        "principal": {
            "about_com": _principal(I_c, "I_c"),
            "about_origin": _principal(I_origin, "I_origin"),
        },
        "triangle_margin": _margin(I_c),
        "about": about(),
        "units": UNITS,
    }


def _margin(I: np.ndarray) -> float:
    """λ0 + λ1 − λ2 (ascending principal moments): negative when I1 + I2 ≥ I3 fails."""
    lam = np.linalg.eigvalsh(I)
    return result(lam[0] + lam[1] - lam[2], "triangle margin")
