"""Consistency report of a robot model: what to check before trusting an imported file.

Per body (the bodies the engine uses: URDF links merged through fixed joints included): mass,
centre of mass, principal moments and axes of I_c (slide 10, property 4) and the margin of the
triangle inequality I1 + I2 ≥ I3 (SYLLABUS §2). For the robot: bodies with zero mass, joints
that move no inertia (M(θ) singular), and the warnings the loader gave.

A joint "moves no inertia" when the diagonal entry of the mass matrix is zero at every
configuration: M_ii(θ) is the inertia of joint i's whole subtree about joint i's axis (revolute;
the rotor's I_m N² included) or the subtree's mass (prismatic). M_ii is a non-negative
trigonometric polynomial in θ, so if it is not identically zero it vanishes only on a set of
measure zero: it is evaluated at a few seeded random configurations within the joint limits, and
a joint is flagged when M_ii is zero (to rounding) at all of them. The same argument for
det M(θ) finds an M(θ) that is singular everywhere although every M_ii > 0 (e.g. two coaxial
revolute joints that move only one point mass).

Negative masses, NaN and non-positive-semi-definite tensors cannot be in a :class:`RobotModel`
(it refuses them, naming the link); the report re-checks them anyway and lists them as errors.

    >>> from app.dynamics import load_robot
    >>> from app.dynamics.report import consistency_report
    >>> report = consistency_report(load_robot("planar_2r"))
    >>> report.ok
    True
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .errors import DynamicsError
from .inertia import principal_axes
from .lagrange import mass_matrix
from .model import PRISMATIC, RobotModel

# Flags of a body (short, stable strings; the lab translates them).
ZERO_MASS = "zero mass"
ZERO_INERTIA = "zero inertia tensor"
SINGULAR_INERTIA = "singular inertia tensor"
TRIANGLE_VIOLATED = "triangle inequality violated"
NO_INERTIA_DOWNSTREAM = "no inertia downstream"
NOT_PHYSICAL = "not a physical body"

TRIANGLE_RTOL = 1e-9
"""A violation counts when λ2 − λ0 − λ1 > TRIANGLE_RTOL · tr I (as the URDF loader)."""
ZERO_RTOL = 1e-12
"""M_ii (or an eigenvalue of M) is zero when ≤ ZERO_RTOL × the largest M_jj of its kind."""
N_SAMPLES = 16
"""Random configurations at which M(θ) is evaluated (seeded: the report is reproducible)."""


@dataclasses.dataclass(frozen=True)
class BodyReport:
    """One body's mass properties, in the frame of its link (frame i, on joint i's axis).

    Attributes:
        index: body index i in the model.
        link: the link's name (the body's name); ``com`` and the axes are in its frame.
        joint: the joint that moves it.
        joint_type: "revolute" or "prismatic".
        mass: m_i, kg.
        com: r_ci, centre of mass in the link's frame, m.
        principal_moments: λ0 ≤ λ1 ≤ λ2 of I_c, kg·m².
        principal_axes: the unit axis of each moment, in the link's frame.
        triangle_margin: λ0 + λ1 − λ2, kg·m² (negative: the triangle inequality is violated).
        flags: what is worth a look (:data:`ZERO_MASS`, :data:`TRIANGLE_VIOLATED`, ...).
        copy: which copy of a stacked model (None for a single model).
    """

    index: int
    link: str
    joint: str
    joint_type: str
    mass: float
    com: tuple[float, float, float]
    principal_moments: tuple[float, float, float]
    principal_axes: tuple[tuple[float, float, float], ...]
    triangle_margin: float
    flags: tuple[str, ...]
    copy: int | None = None

    @property
    def com_frame(self) -> str:
        """The frame of ``com`` and ``principal_axes``."""
        return f"frame of link '{self.link}'"

    @property
    def triangle_violation(self) -> float:
        """max(0, λ2 − λ0 − λ1), kg·m² (:func:`app.dynamics.triangle_inequality_violation`)."""
        return max(0.0, -self.triangle_margin)

    def to_dict(self) -> dict:
        return {
            "index": self.index,
            "link": self.link,
            "joint": self.joint,
            "joint_type": self.joint_type,
            "mass_kg": self.mass,
            "com_m": list(self.com),
            "com_frame": self.link,
            "principal_moments_kg_m2": list(self.principal_moments),
            "principal_axes": [list(a) for a in self.principal_axes],
            "triangle_margin_kg_m2": self.triangle_margin,
            "triangle_violation_kg_m2": self.triangle_violation,
            "flags": list(self.flags),
            "copy": self.copy,
        }


@dataclasses.dataclass(frozen=True)
class ConsistencyReport:
    """What :func:`consistency_report` found.

    Attributes:
        robot: the model's name.
        copy: the copy of a stacked model this report is about (None: a single model, or all
            copies, then listed in ``copies``).
        bodies: one :class:`BodyReport` per body (per body and copy when ``copies``).
        zero_mass_bodies: links whose mass is zero.
        joints_without_inertia: joints whose subtree has no inertia about (revolute) or no
            mass along (prismatic) their axis at any configuration: M(θ) is singular.
        mass_matrix_singular: M(θ) was singular at every configuration tried.
        load_warnings: the model's own warnings (from the file it was read from).
        findings: the report's own warnings, clear sentences naming the link or joint.
        errors: bodies that cannot exist (empty for any model RobotModel accepted).
        copies: for a stacked model reported whole, the report of each copy.
    """

    robot: str
    copy: int | None
    bodies: tuple[BodyReport, ...]
    zero_mass_bodies: tuple[str, ...]
    joints_without_inertia: tuple[str, ...]
    mass_matrix_singular: bool
    load_warnings: tuple[str, ...]
    findings: tuple[str, ...]
    errors: tuple[str, ...] = ()
    copies: tuple[ConsistencyReport, ...] = ()

    @property
    def warnings(self) -> list[str]:
        """The load warnings, then the report's findings."""
        return [*self.load_warnings, *self.findings]

    @property
    def ok(self) -> bool:
        """No errors and no warnings."""
        return not self.errors and not self.warnings

    def to_dict(self) -> dict:
        """A JSON-serialisable dict (units in the key names)."""
        return {
            "robot": self.robot,
            "copy": self.copy,
            "ok": self.ok,
            "bodies": [b.to_dict() for b in self.bodies],
            "zero_mass_bodies": list(self.zero_mass_bodies),
            "joints_without_inertia": list(self.joints_without_inertia),
            "mass_matrix_singular": self.mass_matrix_singular,
            "load_warnings": list(self.load_warnings),
            "findings": list(self.findings),
            "warnings": self.warnings,
            "errors": list(self.errors),
            "copies": [c.to_dict() for c in self.copies],
        }

    def __str__(self) -> str:
        if self.copies:
            head = f"Consistency report of robot '{self.robot}', {len(self.copies)} copies"
            parts = [head, ""] + [_table(c) for c in self.copies]
            return "\n".join(parts + [_summary(self)])
        return "\n".join([_title(self), _table(self), _summary(self)])


# --------------------------------------------------------------------------------------------
# Building the report
# --------------------------------------------------------------------------------------------


def consistency_report(model: RobotModel, copy: int | None = None) -> ConsistencyReport:
    """Check a model's bodies and mass matrix (see the module docstring).

    Args:
        model: a robot, or a stacked model (:meth:`RobotModel.stack`).
        copy: for a stacked model, the copy to report; None reports every copy (the report's
            ``copies``; its warnings say "copy k: …").

    Raises:
        DynamicsError: ``copy`` given for a model that is not stacked, or out of range.
    """
    P = model.param_batch
    if P is None:
        if copy is not None:
            raise DynamicsError("report_not_stacked", robot=model.name, copy=repr(copy))
        return _report_one(model, None)
    if copy is None:
        copies = tuple(_report_one(model.unstack(k), k) for k in range(P))
        return ConsistencyReport(
            robot=model.name,
            copy=None,
            bodies=tuple(b for c in copies for b in c.bodies),
            zero_mass_bodies=_union(c.zero_mass_bodies for c in copies),
            joints_without_inertia=_union(c.joints_without_inertia for c in copies),
            mass_matrix_singular=any(c.mass_matrix_singular for c in copies),
            load_warnings=model.warnings,
            findings=tuple(f"copy {c.copy}: {f}" for c in copies for f in c.findings),
            errors=tuple(f"copy {c.copy}: {e}" for c in copies for e in c.errors),
            copies=copies,
        )
    if not isinstance(copy, (int, np.integer)) or not 0 <= copy < P:
        raise DynamicsError("report_copy", robot=model.name, last=P - 1, copy=repr(copy))
    return _report_one(model.unstack(int(copy)), int(copy))


def _union(groups) -> tuple[str, ...]:
    return tuple(dict.fromkeys(name for group in groups for name in group))


def _said_at_load(load_warnings: tuple[str, ...], link: str, what: str) -> bool:
    """Whether the loader already warned about ``what`` for ``link`` (the URDF loader's
    messages start with "link '<name>': <what>")."""
    return any(w.startswith(f"link '{link}': {what}") for w in load_warnings)


def _report_one(model: RobotModel, copy: int | None) -> ConsistencyReport:
    bodies, findings, errors = [], [], []
    zero_mass = []
    for i in range(model.n):
        body, body_findings, body_errors = _body(model, i, copy)
        bodies.append(body)
        findings += body_findings
        errors += body_errors
        if ZERO_MASS in body.flags:
            zero_mass.append(body.link)
    no_inertia, singular = (), False
    if not errors:
        no_inertia, singular, m_findings = _mass_matrix_checks(model)
        findings += m_findings
        for i, body in enumerate(bodies):
            if model.joint_names[i] in no_inertia:
                flags = (*body.flags, NO_INERTIA_DOWNSTREAM)
                bodies[i] = dataclasses.replace(body, flags=flags)
    return ConsistencyReport(
        robot=model.name,
        copy=copy,
        bodies=tuple(bodies),
        zero_mass_bodies=tuple(zero_mass),
        joints_without_inertia=no_inertia,
        mass_matrix_singular=singular,
        load_warnings=model.warnings,
        findings=tuple(findings),
        errors=tuple(errors),
    )


def _body(model: RobotModel, i: int, copy: int | None):
    link = model.link_names[i]
    m = float(model.mass[i])
    com = np.asarray(model.com[i], dtype=float)
    I = np.asarray(model.inertia[i], dtype=float)
    flags, findings, errors = [], [], []
    if not (math.isfinite(m) and np.isfinite(com).all() and np.isfinite(I).all()):
        errors.append(f"link '{link}': mass, centre of mass or inertia is NaN or inf")
        moments, axes = np.full(3, np.nan), np.full((3, 3), np.nan)
    else:
        moments, axes = principal_axes(I)
    scale = float(np.abs(moments).max()) if np.isfinite(moments).all() else 0.0
    margin = float(moments[0] + moments[1] - moments[2])
    if m < 0:
        errors.append(f"link '{link}': mass must not be negative, got {m} kg")
    if np.isfinite(moments).all() and moments[0] < -TRIANGLE_RTOL * scale:
        errors.append(
            f"link '{link}': inertia tensor is not positive semi-definite "
            f"(principal moments {_fmt_vec(moments)} kg·m²)"
        )
    if errors:
        flags.append(NOT_PHYSICAL)
    else:
        if m == 0:
            flags.append(ZERO_MASS)
            if not _said_at_load(model.warnings, link, "zero mass"):
                findings.append(
                    f"link '{link}' has zero mass: it adds no weight and no linear inertia to "
                    "the joints that move it (fine for a frame-only link, wrong for a part)"
                )
        if scale == 0:
            flags.append(ZERO_INERTIA)
        elif moments[0] <= TRIANGLE_RTOL * scale:
            flags.append(SINGULAR_INERTIA)
        if -margin > TRIANGLE_RTOL * max(float(moments.sum()), 1e-300):
            flags.append(TRIANGLE_VIOLATED)
            if not _said_at_load(model.warnings, link, "principal moments"):
                findings.append(
                    f"link '{link}': principal moments {_fmt_vec(moments)} kg·m² violate the "
                    f"triangle inequality I1 + I2 ≥ I3 by {-margin:.3g} kg·m² (no real body "
                    "has such an inertia)"
                )
    body = BodyReport(
        index=i,
        link=link,
        joint=model.joint_names[i],
        joint_type=model.joint_type[i],
        mass=m,
        com=tuple(float(x) for x in com),
        principal_moments=tuple(float(x) for x in moments),
        principal_axes=tuple(tuple(float(x) for x in axes[:, k]) for k in range(3)),
        triangle_margin=margin,
        flags=tuple(flags),
        copy=copy,
    )
    return body, findings, errors


def _sample_configurations(model: RobotModel) -> np.ndarray:
    """(N_SAMPLES, n) seeded random θ inside the joint limits (±π rad, ±1 m when unlimited)."""
    rng = np.random.default_rng(0)
    q = np.empty((N_SAMPLES, model.n))
    for i, t in enumerate(model.joint_type):
        half = 1.0 if t == PRISMATIC else math.pi
        lo, hi = float(model.q_lower[i]), float(model.q_upper[i])
        if not math.isfinite(lo) and not math.isfinite(hi):
            lo, hi = -half, half
        elif not math.isfinite(lo):
            lo = hi - 2 * half
        elif not math.isfinite(hi):
            hi = lo + 2 * half
        q[:, i] = rng.uniform(lo, hi, N_SAMPLES)
    return q


def _mass_matrix_checks(model: RobotModel) -> tuple[tuple[str, ...], bool, list[str]]:
    """(joints moving no inertia, M singular everywhere, findings) from M(θ) at random θ."""
    M = mass_matrix(model, _sample_configurations(model))  # (N, n, n)
    diag = np.diagonal(M, axis1=-2, axis2=-1)  # (N, n)
    prismatic = np.array([t == PRISMATIC for t in model.joint_type])
    findings, none_moved = [], []
    for kind in (False, True):  # revolute (kg·m²), then prismatic (kg): compare like with like
        cols = prismatic == kind
        if not cols.any():
            continue
        scale = max(float(diag[:, cols].max()), 1e-300)
        for i in np.flatnonzero(cols):
            if np.all(diag[:, i] <= ZERO_RTOL * scale):
                none_moved.append(i)
    for i in sorted(none_moved):
        joint = model.joint_names[i]
        subtree = ", ".join(
            f"'{model.link_names[k]}'" for k in np.flatnonzero(model.ancestors[:, i])
        )
        if prismatic[i]:
            what = f"joint '{joint}' (prismatic) moves no mass: its whole subtree (link(s) {subtree}) has zero mass"
        else:
            what = (
                f"joint '{joint}' (revolute) moves no inertia: its whole subtree (link(s) "
                f"{subtree}) has zero inertia about its axis at every configuration"
            )
        findings.append(
            f"{what}, so M(θ) is singular and forward dynamics is undefined (give those links "
            "mass and inertia, or lock the joint)"
        )
    eig = np.linalg.eigvalsh(M)  # (N, n) ascending
    singular = bool(np.all(eig[:, 0] <= ZERO_RTOL * np.maximum(eig[:, -1], 1e-300)))
    if singular and not none_moved:
        findings.append(
            "M(θ) is singular at every configuration tried although every joint moves some "
            "inertia: some joints move the same inertia in the same way (e.g. two coaxial "
            "revolute joints with nothing but a point mass after them), so forward dynamics "
            "is undefined"
        )
    names = tuple(model.joint_names[i] for i in sorted(none_moved))
    return names, singular, findings


# --------------------------------------------------------------------------------------------
# Text
# --------------------------------------------------------------------------------------------


def _fmt(x: float) -> str:
    s = f"{x:.6g}"
    return "0" if s in ("-0", "0") else s


def _fmt_vec(v) -> str:
    return "(" + ", ".join(_fmt(float(x)) for x in v) + ")"


def _title(report: ConsistencyReport) -> str:
    copy = "" if report.copy is None else f", copy {report.copy}"
    return f"Consistency report of robot '{report.robot}'{copy}, {len(report.bodies)} bodies"


def _table(report: ConsistencyReport) -> str:
    header = (
        "link",
        "joint",
        "type",
        "mass (kg)",
        "CoM (m, link frame)",
        "principal moments (kg·m²)",
        "triangle margin",
        "flags",
    )
    rows = [
        (
            b.link,
            b.joint,
            b.joint_type,
            _fmt(b.mass),
            _fmt_vec(b.com),
            _fmt_vec(b.principal_moments),
            _fmt(b.triangle_margin),
            ", ".join(b.flags) or "-",
        )
        for b in report.bodies
    ]
    widths = [max(len(r[k]) for r in (header, *rows)) for k in range(len(header))]
    lines = [] if report.copy is None else [f"copy {report.copy}:"]
    for r in (header, *rows):
        lines.append("  " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    for b in report.bodies:
        axes = " ".join(_fmt_vec(a) for a in b.principal_axes)
        lines.append(f"  principal axes of '{b.link}' (in its frame, moment order): {axes}")
    return "\n".join(lines)


def _summary(report: ConsistencyReport) -> str:
    def listed(names):
        return ", ".join(f"'{n}'" for n in names) or "none"

    lines = [
        f"Bodies with zero mass: {listed(report.zero_mass_bodies)}",
        f"Joints with no inertia downstream: {listed(report.joints_without_inertia)}",
    ]
    for title, items in (("Errors", report.errors), ("Warnings", report.warnings)):
        lines.append(f"{title}: {'none' if not items else len(items)}")
        lines += [f"  - {s}" for s in items]
    lines.append("Result: OK" if report.ok else "Result: needs a look")
    return "\n".join(lines)
