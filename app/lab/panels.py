"""The live panels' numbers and their HTML: pure functions of (model, θ, θ̇, form, language).

:func:`live_matrices` computes what the matrices panel shows with :mod:`app.dynamics` only;
:func:`matrices_html` and :func:`link_info_html` turn numbers into HTML for viser's
``add_html``. Every number cell carries its full-precision value in a ``data-value`` attribute
(the text shows 4 significant digits), so a test can read back exactly what the panel shows.
"""

from __future__ import annotations

import dataclasses
import functools
import html
import math
import re

import numpy as np

from app.dynamics import (
    RobotModel,
    coriolis_matrix,
    gravity_vector,
    mass_matrix,
    parallel_axis,
    passivity_matrix,
    principal_axes,
    triangle_inequality_violation,
)
from app.i18n import t


@dataclasses.dataclass(frozen=True)
class LiveMatrices:
    """What the matrices panel shows at one state (SI units, see ``docs/symbols.md``).

    Attributes:
        q, qd: (n,) the state θ, θ̇.
        form: ``"slides"`` or ``"christoffel"``, the form of C.
        M: (n, n) mass matrix M(θ).
        eigenvalues: (n,) of M, ascending.
        condition: κ(M) = λ_max / λ_min (inf when M is singular).
        C: (n, n) C(θ, θ̇) in ``form``.
        G: (n,) G(θ).
        N: (n, n) N = Ṁ − 2C for this C.
        N_skew_norm: ‖N + Nᵀ‖ (Frobenius): 0 for Christoffel's C.
        qd_N_qd: θ̇ᵀ N θ̇, W: 0 for both forms.
    """

    q: np.ndarray
    qd: np.ndarray
    form: str
    M: np.ndarray
    eigenvalues: np.ndarray
    condition: float
    C: np.ndarray
    G: np.ndarray
    N: np.ndarray
    N_skew_norm: float
    qd_N_qd: float


def live_matrices(model: RobotModel, q, qd, form: str = "slides") -> LiveMatrices:
    """M, its eigenvalues and κ, C in ``form``, G, N = Ṁ − 2C at (θ, θ̇), all from the engine.

    Raises:
        StateError, DynamicsError: a state or form the engine refuses (ValueError subclasses).
    """
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    M = mass_matrix(model, q)
    eig = np.linalg.eigvalsh(M)
    condition = float(eig[-1] / eig[0]) if eig[0] > 0 else float("inf")
    N = passivity_matrix(model, q, qd, form=form)
    return LiveMatrices(
        q=q,
        qd=qd,
        form=form,
        M=M,
        eigenvalues=eig,
        condition=condition,
        C=coriolis_matrix(model, q, qd, form=form),
        G=gravity_vector(model, q),
        N=N,
        N_skew_norm=float(np.linalg.norm(N + N.T)),
        qd_N_qd=float(qd @ N @ qd),
    )


# ------------------------------------------------------------------------------------ HTML

STYLE = (
    "<style>.dl-t{border-collapse:collapse;font-family:monospace;font-size:0.74rem;"
    "margin:2px 0 6px 0}.dl-t td{border:1px solid #ccc;padding:1px 3px;text-align:right;"
    "min-width:2.6em}.dl-t th{padding:1px 4px;color:#666;font-weight:normal}"
    ".dl-n{font-size:0.75rem;color:#555}.dl-h{font-weight:600}</style>"
)


def fmt(x: float, scale: float = 0.0) -> str:
    """A number with 4 significant digits (what the panels show); "0" for |x| ≤ 1e-12·scale,
    rounding noise beside the table's largest entry ``scale``."""
    x = float(x)
    if not math.isfinite(x):
        return "∞" if x > 0 else ("−∞" if x < 0 else "NaN")
    if x == 0.0 or abs(x) <= 1e-12 * scale:
        return "0"
    return f"{x:.4g}".replace("-", "−")


def fmt_vector(v) -> str:
    """[a, b, c] with :func:`fmt` numbers."""
    return "[" + ", ".join(fmt(x) for x in np.ravel(v)) + "]"


def cell_colour(value: float, scale: float) -> str:
    """A diverging colour map: white at 0, red for positive, blue for negative values."""
    s = 0.0 if scale <= 0 else max(-1.0, min(1.0, value / scale))
    k = abs(s) * 0.75
    if s >= 0:
        r, g, b = 255, round(255 * (1 - k)), round(255 * (1 - k))
    else:
        r, g, b = round(255 * (1 - k)), round(255 * (1 - 0.6 * k)), 255
    return f"#{r:02x}{g:02x}{b:02x}"


_HEX = [f"{k:02x}" for k in range(256)]


def cell_colours(A: np.ndarray, scale: float) -> list[list[str]]:
    """:func:`cell_colour` of every entry of A (r, c), on Python floats (for the lab's small
    matrices faster than numpy's calls: the panels are rebuilt 5 times a second per tab)."""
    h, out = _HEX, []
    inv = 0.0 if scale <= 0 else 1.0 / scale
    for row in np.asarray(A, dtype=float).tolist():
        cells = []
        for v in row:
            x = v * inv if inv else 0.0
            x = -1.0 if x < -1.0 else (1.0 if x > 1.0 else x)
            k = abs(x) * 0.75
            fade = h[round(255 * (1 - k))]
            if x >= 0:
                cells.append(f"#ff{fade}{fade}")
            else:
                cells.append(f"#{fade}{h[round(255 * (1 - 0.6 * k))]}ff")
        out.append(cells)
    return out


@functools.lru_cache(maxsize=512)
def _cell_keys(name: str, rows: int, cols: int) -> tuple[tuple[str, ...], ...]:
    """The fixed part of every cell's attributes: `` data-m="name" data-ij="i,j" data-v="``."""
    return tuple(
        tuple(f' data-m="{name}" data-ij="{i},{j}" data-v="' for j in range(cols))
        for i in range(rows)
    )


@functools.lru_cache(maxsize=64)
def _header_row(cols: int) -> str:
    return "<tr><th></th>" + "".join(f"<th>{j + 1}</th>" for j in range(cols)) + "</tr>"


def matrix_table(A: np.ndarray, name: str, colour: bool = True) -> str:
    """An HTML table of matrix (r, c) or vector (n,) (one row) ``A``; cells coloured by value.

    Each ``<td>`` carries ``data-m="{name}"``, ``data-ij="{row},{col}"`` and ``data-v``, the
    ``repr`` of the float (full precision); the text shows :func:`fmt` (rounding noise
    below 1e-12 of the largest entry as 0).
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    rows, cols = A.shape
    values = A.tolist()  # Python floats: much faster per cell than numpy's
    flat = [v for row in values for v in row]
    finite = all(map(math.isfinite, flat))
    scale = max(map(abs, flat)) if flat and finite else 0.0
    keys = _cell_keys(name, rows, cols)
    colours = cell_colours(A, scale) if colour and scale > 0 else None
    plain = f' style="background:{cell_colour(0.0, 0.0)}"' if colour else ""
    out = ['<table class="dl-t">', _header_row(cols)]
    for i, row in enumerate(values):
        out.append(f"<tr><th>{i + 1}</th>")
        key_row = keys[i]
        for j, v in enumerate(row):
            if finite:  # fmt, inlined for the common case (every entry finite)
                text = "0" if v == 0.0 or abs(v) <= 1e-12 * scale else f"{v:.4g}"
                if v < 0:
                    text = text.replace("-", "−")
            else:
                text = fmt(v, scale)
            bg = plain if colours is None else f' style="background:{colours[i][j]}"'
            out.append(f'<td{bg}{key_row[j]}{v!r}">{text}</td>')
        out.append("</tr>")
    out.append("</table>")
    return "".join(out)


def _units(model: RobotModel, lang: str) -> dict[str, str]:
    mixed = any(jt != "revolute" for jt in model.joint_type)
    kind = "mixed" if mixed else "revolute"
    return {
        "M": t(f"units_M_{kind}", lang),
        "C": t(f"units_C_{kind}", lang),
        "torque": t(f"units_torque_{kind}", lang),
    }


def _section(title: str, body: str, note: str) -> str:
    return (
        f'<div style="margin-bottom:6px"><div class="dl-h">{html.escape(title)}</div>'
        f'{body}<div class="dl-n">{html.escape(note)}</div></div>'
    )


def matrices_html(mats: LiveMatrices, model: RobotModel, lang: str) -> str:
    """The matrices panel: M (numbers + colour map), eigenvalues, κ, C, G, N, ‖N + Nᵀ‖."""
    units = _units(model, lang)
    form = t(f"form_{mats.form}", lang)
    parts = [
        STYLE,
        '<div style="font-size:0.8rem">',
        '<div class="dl-n" style="margin-bottom:4px">'
        + html.escape(t("state_line", lang, q=fmt_vector(mats.q), qd=fmt_vector(mats.qd)))
        + "</div>",
        _section(
            t("M_title", lang), matrix_table(mats.M, "M"), t("M_units", lang, units=units["M"])
        ),
        _section(
            t("eigenvalues", lang),
            matrix_table(mats.eigenvalues, "eigenvalues", colour=False),
            f"{t('condition', lang)} = {fmt(mats.condition)}"
            + ("" if np.isfinite(mats.condition) else f" ({t('singular', lang)})"),
        ),
        _section(
            t("C_title", lang),
            matrix_table(mats.C, "C"),
            t("C_units", lang, units=units["C"], form=form, torque=units["torque"]),
        ),
        _section(
            t("G_title", lang),
            matrix_table(mats.G, "G"),
            t("G_units", lang, torque=units["torque"]),
        ),
        _section(
            t("N_title", lang),
            matrix_table(mats.N, "N"),
            t(
                "N_units",
                lang,
                units=units["C"],
                skew=fmt(mats.N_skew_norm),
                power=fmt(mats.qd_N_qd),
            ),
        ),
        "</div>",
    ]
    return "".join(parts)


def link_info_html(model: RobotModel, i: int, lang: str) -> str:
    """Link i's mass, r_c, I_c (about C_i), I^i (about O_i) and principal moments and axes,
    each saying about which point and in which frame's axes it is."""
    link = model.link_names[i]
    m = float(model.mass[i])
    r = np.asarray(model.com[i], dtype=float)
    I_c = np.asarray(model.inertia[i], dtype=float)
    moments, axes = principal_axes(I_c)
    parts = [
        STYLE,
        '<div style="font-size:0.8rem">',
        f'<div class="dl-h">{html.escape(t("info_title", lang, link=link))}</div>',
        f"<div>{html.escape(t('info_mass', lang, mass=fmt(m)))}</div>",
        f"<div>{html.escape(t('info_com', lang, com=fmt_vector(r)))}</div>",
        f"<div>{html.escape(t('info_Ic', lang))}</div>",
        matrix_table(I_c, "I_c"),
        f"<div>{html.escape(t('info_Ii', lang))}</div>",
        matrix_table(parallel_axis(I_c, m, r), "I_i"),
        f"<div>{html.escape(t('info_principal', lang, moments=fmt_vector(moments)))}</div>",
        matrix_table(axes, "axes", colour=False),
    ]
    if triangle_inequality_violation(I_c) > 1e-9 * max(float(np.trace(I_c)), 1e-300):
        parts.append(f'<div style="color:#a00">{html.escape(t("info_triangle", lang))}</div>')
    parts.append("</div>")
    return "".join(parts)


def read_table(html_text: str, name: str) -> np.ndarray:
    """The full-precision numbers of table ``name`` in panel HTML (for tests and graders)."""
    cells = re.findall(
        rf'data-m="{re.escape(name)}" data-ij="(\d+),(\d+)" data-v="([^"]+)"', html_text
    )
    if not cells:
        raise KeyError(f"no table named {name!r} in the panel")
    rows = 1 + max(int(r) for r, _, _ in cells)
    cols = 1 + max(int(c) for _, c, _ in cells)
    out = np.full((rows, cols), np.nan)
    for r, c, v in cells:
        out[int(r), int(c)] = float(v)
    return out


# ------------------------------------------------------------------------------ simulation


def matrices_from_values(values, q, qd, form: str) -> LiveMatrices:
    """The matrices panel's numbers out of one arm's :class:`~app.dynamics.panels.LabValues`
    (computed by the classroom for the whole class at once: nothing is recomputed here)."""
    N = np.asarray(getattr(values, f"N_{form}"))
    return LiveMatrices(
        q=np.asarray(q, dtype=float),
        qd=np.asarray(qd, dtype=float),
        form=form,
        M=np.asarray(values.M),
        eigenvalues=np.asarray(values.eig),
        condition=float(values.cond) if values.eig[0] > 0 else float("inf"),
        C=np.asarray(getattr(values, f"C_{form}")),
        G=np.asarray(values.G),
        N=N,
        N_skew_norm=float(getattr(values, f"skew_{form}")),
        qd_N_qd=float(getattr(values, f"qdNqd_{form}")),
    )


def torque_split_html(values, tau, tau_ext, model: RobotModel, lang: str) -> str:
    """τ split into M θ̈, C θ̇, G and F θ̇ (slide 34) at one arm's state, as an HTML table.

    Rows (``data-m`` names for :func:`read_table`): ``tau`` the controller's τ, ``JTf`` −Jᵀf_ext
    (only with an end-effector wrench), ``Mqdd``, ``Cqd``, ``G_split``, ``Fqd``. The residual
    τ − Jᵀf_ext − (Mθ̈ + Cθ̇ + G + Fθ̇) is shown below (rounding only: θ̈ comes from the ABA).
    """
    units = _units(model, lang)
    tau = np.asarray(tau, dtype=float)
    rows = [("split_tau", "tau", tau)]
    net = tau
    if tau_ext is not None:
        rows.append(("split_ext", "JTf", -np.asarray(tau_ext, dtype=float)))
        net = tau - np.asarray(tau_ext, dtype=float)
    parts = [
        ("split_Mqdd", "Mqdd", np.asarray(values.Mqdd)),
        ("split_Cqd", "Cqd", np.asarray(values.Cqd)),
        ("split_G", "G_split", np.asarray(values.G)),
        ("split_Fqd", "Fqd", np.asarray(values.F_qd)),
    ]
    rows += parts
    residual = net - sum(v for _, _, v in parts)
    scale = max(float(np.max(np.abs(np.vstack([v for _, _, v in rows])))), 1e-300)
    n = tau.shape[0]
    header = "".join(f"<th>{j + 1}</th>" for j in range(n))
    body = [f"<tr><th></th>{header}</tr>"]
    for key, name, v in rows:
        cells = "".join(
            f'<td data-m="{name}" data-ij="0,{j}" data-v="{float(x)!r}">{fmt(x, scale)}</td>'
            for j, x in enumerate(v)
        )
        label = html.escape(t(key, lang))  # a proportional font: θ̈, θ̇ are combining marks
        body.append(
            f'<tr><th style="text-align:left;font-family:sans-serif">{label}</th>{cells}</tr>'
        )
    table = f'<table class="dl-t">{"".join(body)}</table>'
    note = t(
        "split_note",
        lang,
        torque=units["torque"],
        residual=fmt(float(np.max(np.abs(residual)))),
    )
    return STYLE + _section(t("split_title", lang), table, note)
