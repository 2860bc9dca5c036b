"""Inertia of rigid bodies: shapes, frame changes, checks, spatial inertia and kinetic energy.

Small pure numpy functions, one formula each, with the lecture slide (SYLLABUS §1–§3) or the
textbook it comes from cited beside it. Units are SI throughout: kg, m, kg·m².

Conventions:
    * ``I_c`` is the inertia tensor about the centre of mass C, ``I_P`` about a point P; the
      products of inertia enter with a minus sign, ``I = ∫(‖r‖²𝓘 − r rᵀ) dm`` (slide 9).
    * ``r_c`` / ``r`` is the vector **from P to C**.
    * Spatial vectors are stacked **linear first**: V = [v; ω] (slides 8, 21).
    * Every function broadcasts over leading batch axes ``...`` where that makes sense.

Functions that can meet impossible input raise :class:`~app.dynamics.errors.InertiaError`, whose
message starts with ``name`` (e.g. ``"link 'link2'"``, default ``"body"``) and states the
violated condition.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .batch import as_numbers
from .errors import InertiaError

if TYPE_CHECKING:
    import trimesh

__all__ = [
    "MassProperties",
    "box_inertia",
    "check_inertia",
    "cylinder_inertia",
    "kinetic_energy_about_com",
    "kinetic_energy_about_point",
    "mesh_inertia",
    "parallel_axis",
    "parallel_axis_to_com",
    "principal_axes",
    "rod_inertia",
    "rotate_inertia",
    "skew",
    "spatial_inertia",
    "sphere_inertia",
    "triangle_inequality_violation",
]

_EYE3 = np.eye(3)


# --------------------------------------------------------------------------------------------
# Small helpers
# --------------------------------------------------------------------------------------------


def _fmt(x: float) -> str:
    return f"{float(x):.6g}"


def _first_bad(bad: NDArray[np.bool_]) -> tuple[int, ...] | None:
    """Index of the first True of a (batch-shaped) mask, or None."""
    if not np.any(bad):
        return None
    return tuple(int(i) for i in np.argwhere(bad)[0])


def _positive(value: ArrayLike, what: str, unit: str, name: str) -> NDArray[np.float64]:
    """Return ``value`` as a float array after checking it is finite and > 0."""
    a = np.asarray(value, dtype=float)
    idx = _first_bad(~np.isfinite(a))
    if idx is not None:
        raise InertiaError(
            "not_finite", who=name, batch=idx, what=what, got=repr(float(a[idx])), unit=unit
        )
    idx = _first_bad(a <= 0.0)
    if idx is not None:
        raise InertiaError(
            "not_positive", who=name, batch=idx, what=what, got=repr(float(a[idx])), unit=unit
        )
    return a


def _diag(d0: NDArray, d1: NDArray, d2: NDArray) -> NDArray[np.float64]:
    """Stack broadcast arrays (...) into diagonal matrices (..., 3, 3)."""
    d = np.stack(np.broadcast_arrays(d0, d1, d2), axis=-1)
    return d[..., :, None] * _EYE3


def _real_or_complex(x: ArrayLike) -> NDArray:
    """As a float array, or a complex one if it is complex (the engine's complex-step
    derivatives run through these functions)."""
    x = np.asarray(x)
    return x if x.dtype == np.complex128 else np.asarray(x, dtype=float)


def _sym(I: NDArray) -> NDArray:
    """½(I + Iᵀ), written so that entries near the largest float do not overflow."""
    return 0.5 * I + 0.5 * np.swapaxes(I, -1, -2)


def _outer(r: NDArray) -> NDArray:
    return r[..., :, None] * r[..., None, :]


# --------------------------------------------------------------------------------------------
# Shapes (homogeneous solids, about their centre of mass, in their own frame)
# --------------------------------------------------------------------------------------------


def box_inertia(
    mass: ArrayLike, lx: ArrayLike, ly: ArrayLike, lz: ArrayLike, *, name: str = "body"
) -> NDArray[np.float64]:
    """Inertia of a homogeneous box about its centre, edges along x, y, z.

    (I^c)_c = m/12 · diag(ly² + lz², lx² + lz², lx² + ly²)   (slides 11–13, integrated over the
    box; the OCR's last entry "l² + av²" is lx² + ly², see SYLLABUS §2).

    Args:
        mass: (...) float, kg.
        lx: (...) float, edge length along x, m.
        ly: (...) float, edge length along y, m.
        lz: (...) float, edge length along z, m.
        name: how error messages name the body.

    Returns:
        I_c: (..., 3, 3) float, kg·m².

    Raises:
        InertiaError: a mass or length that is not finite and positive.
    """
    m = _positive(mass, "mass", "kg", name)
    x2 = _positive(lx, "box_lx", "m", name) ** 2
    y2 = _positive(ly, "box_ly", "m", name) ** 2
    z2 = _positive(lz, "box_lz", "m", name) ** 2
    return m[..., None, None] / 12.0 * _diag(y2 + z2, x2 + z2, x2 + y2)


def cylinder_inertia(
    mass: ArrayLike, radius: ArrayLike, height: ArrayLike, *, name: str = "body"
) -> NDArray[np.float64]:
    """Inertia of a homogeneous solid cylinder about its centre, axis along z.

    (I^c)_c = m/12 · diag(3r² + h², 3r² + h², 6r²)   (slide 14; 6r²·m/12 = m r²/2).

    Args:
        mass: (...) float, kg.
        radius: (...) float, m.
        height: (...) float, length along z, m.
        name: how error messages name the body.

    Returns:
        I_c: (..., 3, 3) float, kg·m².

    Raises:
        InertiaError: a mass, radius or height that is not finite and positive.
    """
    m = _positive(mass, "mass", "kg", name)
    r2 = _positive(radius, "cylinder_radius", "m", name) ** 2
    h2 = _positive(height, "cylinder_height", "m", name) ** 2
    side = 3.0 * r2 + h2
    return m[..., None, None] / 12.0 * _diag(side, side, 6.0 * r2)


def sphere_inertia(
    mass: ArrayLike, radius: ArrayLike, *, name: str = "body"
) -> NDArray[np.float64]:
    """Inertia of a homogeneous solid sphere about its centre.

    I_c = 2/5 · m r² 𝓘   (any rigid-body text, e.g. Goldstein, Classical Mechanics, ch. 5).

    Args:
        mass: (...) float, kg.
        radius: (...) float, m.
        name: how error messages name the body.

    Returns:
        I_c: (..., 3, 3) float, kg·m².

    Raises:
        InertiaError: a mass or radius that is not finite and positive.
    """
    m = _positive(mass, "mass", "kg", name)
    r = _positive(radius, "sphere_radius", "m", name)
    return (0.4 * m * r**2)[..., None, None] * _EYE3


def rod_inertia(mass: ArrayLike, length: ArrayLike, *, name: str = "body") -> NDArray[np.float64]:
    """Inertia of a thin homogeneous rod along z about its centre.

    I_c = m l²/12 · diag(1, 1, 0)   (the cylinder of slide 14 with r → 0).

    The tensor is only positive **semi**-definite (no inertia about the rod's own axis), so
    :func:`check_inertia` accepts it only with ``semidefinite_ok=True``.

    Args:
        mass: (...) float, kg.
        length: (...) float, m.
        name: how error messages name the body.

    Returns:
        I_c: (..., 3, 3) float, kg·m².

    Raises:
        InertiaError: a mass or length that is not finite and positive.
    """
    m = _positive(mass, "mass", "kg", name)
    side = m * _positive(length, "rod_length", "m", name) ** 2 / 12.0
    return _diag(side, side, np.zeros_like(side))


@dataclass(frozen=True)
class MassProperties:
    """Mass properties of a rigid body.

    Attributes:
        mass: kg.
        com: (3,) float, centre of mass C in the body's (mesh's) frame, m.
        inertia: (3, 3) float, I_c about C, axes of the body's (mesh's) frame, kg·m².
    """

    mass: float
    com: NDArray[np.float64]
    inertia: NDArray[np.float64]


def mesh_inertia(
    mesh: trimesh.Trimesh,
    mass: float | None = None,
    density: float | None = None,
    *,
    name: str = "body",
) -> MassProperties:
    """Mass properties of a homogeneous solid bounded by a closed triangle mesh.

    Volume integrals via the divergence theorem over the triangles (trimesh's
    ``triangles.mass_properties``, after Eberly, "Polyhedral Mass Properties", 2002).

    Args:
        mesh: a closed, consistently wound ``trimesh.Trimesh`` (``mesh.is_volume``), in m.
        mass: total mass, kg. Exactly one of ``mass`` and ``density`` is given.
        density: kg/m³.
        name: how error messages name the body.

    Returns:
        MassProperties with the CoM and I_c in the mesh frame.

    Raises:
        InertiaError: both or neither of mass/density, a non-positive one, or a mesh that
            does not enclose a volume.
    """
    import trimesh  # lazy: the rest of the module is pure numpy

    if (mass is None) == (density is None):
        raise InertiaError("mesh_mass_or_density", who=name)
    if not isinstance(mesh, trimesh.Trimesh):
        raise InertiaError("mesh_not_trimesh", who=name, got=type(mesh).__name__)
    if not mesh.is_volume:
        raise InertiaError(
            "mesh_not_volume",
            who=name,
            watertight=bool(mesh.is_watertight),
            winding=bool(mesh.is_winding_consistent),
            volume=float(mesh.volume),
        )
    if density is not None:
        rho = float(_positive(density, "density", "kg/m³", name))
    else:
        rho = float(_positive(mass, "mass", "kg", name)) / float(mesh.volume)
    props = trimesh.triangles.mass_properties(
        mesh.triangles, crosses=mesh.triangles_cross, density=rho
    )
    com = np.array(props.center_mass, dtype=float)
    inertia = np.array(props.inertia, dtype=float)
    com.flags.writeable = False
    inertia.flags.writeable = False
    return MassProperties(mass=float(props.mass), com=com, inertia=inertia)


# --------------------------------------------------------------------------------------------
# Change of point and of frame
# --------------------------------------------------------------------------------------------


def skew(v: ArrayLike) -> NDArray[np.float64]:
    """Skew matrix v̂ (the slides' v×) with skew(a) @ b = a × b.

    Args:
        v: (..., 3) float.

    Returns:
        v_hat: (..., 3, 3) float, antisymmetric.
    """
    v = _real_or_complex(v)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    return np.stack(
        [np.stack([o, -z, y], -1), np.stack([z, o, -x], -1), np.stack([-y, x, o], -1)], -2
    )


def parallel_axis(I_c: ArrayLike, mass: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
    """Inertia about a point P from the inertia about the centre of mass C.

    I^P = I^c + m(‖r‖²𝓘 − r rᵀ)   (slide 9, property 1, repeated on slide 14; parallel axis).

    Args:
        I_c: (..., 3, 3) float, about C, kg·m².
        mass: (...) float, kg.
        r: (..., 3) float, vector from P to C, m (same axes as I_c).

    Returns:
        I_P: (..., 3, 3) float, kg·m².
    """
    I_c, m, r = _real_or_complex(I_c), _real_or_complex(mass), _real_or_complex(r)
    rr = np.sum(r * r, axis=-1)
    return I_c + m[..., None, None] * (rr[..., None, None] * _EYE3 - _outer(r))


def parallel_axis_to_com(I_P: ArrayLike, mass: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
    """Inertia about the centre of mass C from the inertia about a point P (inverse of slide 9).

    I^c = I^P − m(‖r‖²𝓘 − r rᵀ).

    Args:
        I_P: (..., 3, 3) float, about P, kg·m².
        mass: (...) float, kg.
        r: (..., 3) float, vector from P to C, m.

    Returns:
        I_c: (..., 3, 3) float, kg·m².
    """
    I_P, m, r = np.asarray(I_P, float), np.asarray(mass, float), np.asarray(r, float)
    rr = np.sum(r * r, axis=-1)
    return I_P - m[..., None, None] * (rr[..., None, None] * _EYE3 - _outer(r))


def rotate_inertia(
    I_a: ArrayLike, R_0a: ArrayLike, *, name: str = "body", atol: float = 1e-9
) -> NDArray[np.float64]:
    """Express an inertia tensor given in frame a in frame 0.

    (I)_0 = R_0a (I)_a R_0aᵀ, the inverse of the slides' (I)_a = R_0aᵀ (I)_0 R_0a
    (slide 9, property 2).

    Args:
        I_a: (..., 3, 3) float, components in frame a, kg·m².
        R_0a: (..., 3, 3) float, rotation taking frame-a components to frame-0 components.
        name: how error messages name the body.
        atol: tolerance on ‖R Rᵀ − 𝓘‖ and on det R − 1.

    Returns:
        I_0: (..., 3, 3) float, kg·m².

    Raises:
        InertiaError: R_0a is not a 3×3 rotation matrix.
    """
    I_a, R = np.asarray(I_a, float), np.asarray(R_0a, float)
    if R.shape[-2:] != (3, 3):
        raise InertiaError("rotation_shape", who=name, shape=R.shape)
    Rt = np.swapaxes(R, -1, -2)
    ortho = np.max(np.abs(R @ Rt - _EYE3), axis=(-2, -1))
    bad = ~((ortho <= atol) & (np.abs(np.linalg.det(R) - 1.0) <= atol))
    idx = _first_bad(bad)
    if idx is not None:
        raise InertiaError(
            "not_rotation",
            who=name,
            batch=idx,
            ortho=float(ortho[idx]),
            det=float(np.linalg.det(R)[idx]),
        )
    return R @ I_a @ Rt


def principal_axes(I: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Principal moments and axes: (I)_0 = R_0b diag(I1, I2, I3) R_0bᵀ (slide 10, property 4).

    Args:
        I: (..., 3, 3) float, symmetric, kg·m².

    Returns:
        moments: (..., 3) float, ascending, kg·m².
        axes: (..., 3, 3) float, column k is the axis of moments[k]; a proper rotation (det = +1).
    """
    I = np.asarray(I, float)
    moments, axes = np.linalg.eigh(_sym(I))
    flip = np.where(np.linalg.det(axes) < 0.0, -1.0, 1.0)
    axes = axes.copy()
    axes[..., :, 2] *= flip[..., None]
    return moments, axes


# --------------------------------------------------------------------------------------------
# Physical validity
# --------------------------------------------------------------------------------------------


def triangle_inequality_violation(I: ArrayLike) -> NDArray[np.float64] | float:
    """How far the principal moments fall short of the triangle inequalities.

    A real body has I1 + I2 ≥ I3 for every ordering of its principal moments (SYLLABUS §2;
    e.g. Traversaro et al., "Identification of fully physical consistent inertial parameters",
    IROS 2016). With λ0 ≤ λ1 ≤ λ2 only λ0 + λ1 ≥ λ2 can fail.

    Args:
        I: (..., 3, 3) float, symmetric, kg·m².

    Returns:
        violation: (...) float, max(0, λ2 − λ0 − λ1) in kg·m² (a float for a single tensor).
    """
    lam = np.linalg.eigvalsh(_sym(np.asarray(I, float)))
    v = np.maximum(0.0, lam[..., 2] - lam[..., 0] - lam[..., 1])
    return float(v) if v.ndim == 0 else v


def check_mass(mass: ArrayLike, name: str = "body") -> None:
    """Reject a mass that no body can have (not finite, or ≤ 0 kg), naming ``name``."""
    _check_mass(as_numbers(mass, "mass_kg", InertiaError, who=name), name)


def _check_mass(m: np.ndarray, name: str) -> None:
    m = np.asarray(m)
    idx = _first_bad(~np.isfinite(m))
    if idx is not None:
        raise InertiaError("mass_not_finite", who=name, batch=idx, mass=float(m[idx]))
    idx = _first_bad(m <= 0.0)
    if idx is not None:
        raise InertiaError("mass_not_positive", who=name, batch=idx, mass=float(m[idx]))


def check_inertia(
    mass: ArrayLike,
    I: ArrayLike,
    name: str = "body",
    semidefinite_ok: bool = False,
    rtol: float = 1e-9,
) -> None:
    """Reject a mass and inertia tensor that no physical body can have (slide 9, SYLLABUS §2).

    Conditions, in this order: I is (..., 3, 3); all values finite; m > 0; I = Iᵀ
    (max |I − Iᵀ| ≤ rtol · max |I|); I positive definite (λ_min > rtol · tr I), or semidefinite
    with ``semidefinite_ok`` (λ_min ≥ −rtol · tr I); triangle inequality λ0 + λ1 ≥ λ2 within
    rtol · tr I.

    Args:
        mass: (...) float, kg.
        I: (..., 3, 3) float, kg·m², about any point.
        name: how the message names the body, e.g. ``"link 'link2'"``.
        semidefinite_ok: accept a singular tensor (thin rod, point mass on an axis).
        rtol: relative tolerance.

    Raises:
        InertiaError: naming the body (and batch index) and the first violated condition.
    """
    m = as_numbers(mass, "mass_kg", InertiaError, who=name)
    I = as_numbers(I, "inertia_kgm2", InertiaError, who=name)
    if I.ndim < 2 or I.shape[-2:] != (3, 3):
        raise InertiaError("inertia_shape", who=name, shape=I.shape)
    try:
        m = np.broadcast_to(m, I.shape[:-2])
    except ValueError:
        raise InertiaError(
            "mass_inertia_shapes", who=name, mass_shape=m.shape, shape=I.shape
        ) from None
    _check_mass(m, name)
    idx = _first_bad(~np.all(np.isfinite(I), axis=(-2, -1)))
    if idx is not None:
        raise InertiaError("inertia_not_finite", who=name, batch=idx, inertia=I[idx].tolist())
    asym = np.max(np.abs(I - np.swapaxes(I, -1, -2)), axis=(-2, -1))
    scale = np.max(np.abs(I), axis=(-2, -1))
    idx = _first_bad(asym > rtol * scale)
    if idx is not None:
        raise InertiaError(
            "inertia_not_symmetric", who=name, batch=idx, asymmetry=float(asym[idx]), rtol=rtol
        )
    lam = np.linalg.eigvalsh(_sym(I))
    tr = np.sum(lam, axis=-1)
    if semidefinite_ok:
        idx = _first_bad(lam[..., 0] < -rtol * np.abs(tr))
        code = "inertia_not_semidefinite"
    else:
        idx = _first_bad(lam[..., 0] <= rtol * np.abs(tr))
        code = "inertia_not_definite"
    if idx is not None:
        moments = ", ".join(_fmt(x) for x in lam[idx])
        raise InertiaError(code, who=name, batch=idx, moments=moments)
    short = lam[..., 2] - lam[..., 0] - lam[..., 1]
    idx = _first_bad(short > rtol * tr)
    if idx is not None:
        i1, i2, i3 = (float(x) for x in lam[idx])
        raise InertiaError("triangle_inequality", who=name, batch=idx, I1=i1, I2=i2, I3=i3)


# --------------------------------------------------------------------------------------------
# Spatial inertia and kinetic energy
# --------------------------------------------------------------------------------------------


def spatial_inertia(mass: ArrayLike, r_c: ArrayLike, I_c: ArrayLike) -> NDArray[np.float64]:
    """Spatial inertia of a body about a point P, linear first (slide 8, slide 21).

    M̄ = [[m𝓘, −m r̂_c], [m r̂_c, I^P]],  I^P = I^c + m(‖r_c‖²𝓘 − r_c r_cᵀ)  (slide 9),
    so that K = ½ [v_P; ω]ᵀ M̄ [v_P; ω].

    Args:
        mass: (...) float, kg.
        r_c: (..., 3) float, vector from P to the centre of mass C, m.
        I_c: (..., 3, 3) float, about C, kg·m².

    Returns:
        M_bar: (..., 6, 6) float.
    """
    m, r_c = _real_or_complex(mass), _real_or_complex(r_c)
    I_P = parallel_axis(I_c, m, r_c)
    mr = m[..., None, None] * skew(r_c)
    mI = m[..., None, None] * _EYE3
    shape = np.broadcast_shapes(I_P.shape, mr.shape, mI.shape)
    top = np.concatenate([np.broadcast_to(mI, shape), np.broadcast_to(-mr, shape)], axis=-1)
    bottom = np.concatenate([np.broadcast_to(mr, shape), np.broadcast_to(I_P, shape)], axis=-1)
    return np.concatenate([top, bottom], axis=-2)


def kinetic_energy_about_point(
    mass: ArrayLike, r_c: ArrayLike, I_c: ArrayLike, v_P: ArrayLike, omega: ArrayLike
) -> NDArray[np.float64]:
    """Kinetic energy from the motion of a point P: K = ½ [v_P; ω]ᵀ M̄ [v_P; ω] (slide 8).

    Args:
        mass: (...) float, kg.
        r_c: (..., 3) float, vector from P to C, m.
        I_c: (..., 3, 3) float, about C, kg·m².
        v_P: (..., 3) float, velocity of P, m/s.
        omega: (..., 3) float, angular velocity, rad/s.

    Returns:
        K: (...) float, J.
    """
    V = np.concatenate(np.broadcast_arrays(np.asarray(v_P, float), np.asarray(omega, float)), -1)
    M_bar = spatial_inertia(mass, r_c, I_c)
    return 0.5 * np.einsum("...i,...ij,...j->...", V, M_bar, V)


def kinetic_energy_about_com(
    mass: ArrayLike, r_c: ArrayLike, I_c: ArrayLike, v_P: ArrayLike, omega: ArrayLike
) -> NDArray[np.float64]:
    """Kinetic energy split at the centre of mass: K = ½ m‖v_C‖² + ½ ωᵀ I^c ω (slide 8, P = C).

    v_C = v_P + ω × r_c (slide 5).

    Args:
        mass: (...) float, kg.
        r_c: (..., 3) float, vector from P to C, m.
        I_c: (..., 3, 3) float, about C, kg·m².
        v_P: (..., 3) float, velocity of P, m/s.
        omega: (..., 3) float, angular velocity, rad/s.

    Returns:
        K: (...) float, J.
    """
    m, w = np.asarray(mass, float), np.asarray(omega, float)
    v_C = np.asarray(v_P, float) + np.cross(w, np.asarray(r_c, float))
    return 0.5 * m * np.sum(v_C * v_C, axis=-1) + 0.5 * np.einsum(
        "...i,...ij,...j->...", w, np.asarray(I_c, float), w
    )
