"""Symbolic M(θ), C(θ, θ̇), G(θ), K and P by the Lagrangian recipe, with sympy (SYLLABUS §5–§10).

The slides' recipe (SYLLABUS §9's summary) carried out on symbols instead of numbers, so that a
lesson can print a robot's equations of motion (§10, "Do"):

    c_i = p_0i + R_0i r_ci,   J_vi = ∂c_i/∂θ,   ω_i = J_ωi θ̇                      (slide 23)
    M(θ) = Σ_i (m_i J_viᵀ J_vi + J_ωiᵀ R_0i I_ci R_0iᵀ J_ωi),   K = ½ θ̇ᵀ M θ̇      (slides 21–25)
    P = −Σ_i m_i g · c_i,   G = ∇_θ P                                             (slide 25)
    C = M_D − ½ M_Dᵀ, M_D = [M_1 θ̇ ⋯ M_n θ̇], M_k = ∂M/∂θ_k                       (slides 26–27)
    C_kj = Σ_i ½ (∂M_kj/∂θ_i + ∂M_ki/∂θ_j − ∂M_ij/∂θ_k) θ̇_i                        (Christoffel)

It is a route independent of the engine's numeric code (:mod:`app.dynamics.lagrange` sums
J_iᵀ M̄_i J_i with screws about the base origin and gets M_k analytically): here the CoM
Jacobians are derivatives of the forward kinematics, ω_i is written in the body's own axes
(J_ωiᵀ R I_c Rᵀ J_ωi = (R_0iᵀ J_ωi)ᵀ I_c (R_0iᵀ J_ωi)), and the Christoffel C comes from its
definition, not from ½(Ṁ + M_D − M_Dᵀ). The tests check one route against the other.

Symbols: θ_i is ``th{i}``, θ̇_i ``dth{i}``, θ̈_i ``ddth{i}`` (prismatic joints too: there θ_i
is the slides' d_i), printed θ₁, θ̇₁, θ̈₁. With ``numeric=False`` the model's numbers become
symbols too, named as on the slides, and only for the entries the model has not zero (a
parameter that cannot matter gets no symbol; one that does not matter after all, such as I_xx of
a planar link, drops out of the result):

- m_i: ``m{i}``. r_ci with one non-zero component: ``r{i}``, the length, the sign and the axis
  staying in the vector (the 2R arm's r_c2 = −r₂ y₂); with more: the coordinates ``r{i}x``, ….
- p_{λ(i),i}, the translation of T_tree (in the parent's frame), likewise: ``l{λ}`` for the
  parent link λ (p_12 = l₁ x₁; ``l0`` from the base), or ``l{λ}x``, …; ``l{λ}_{i}`` when the parent
  has several children.
- I_ci entries: ``Ic{i}xx``, ``Ic{i}xy``, …; motors: ``Im{i}`` (I_m) and ``N{i}`` (reduction),
  folded in once as I_ci + I_m N² h hᵀ (slide 32, as :attr:`RobotModel.effective_inertia`).
- gravity: ``g`` (its direction stays: g = −g z₀ for [0, 0, −9.81]), or ``gx``, ``gy``, ``gz``.

Links and joints are numbered from 1 as on the slides (body index + 1). The joint axes, the
rotations of T_tree and the direction of gravity are snapped to exact 0 and ±1 where the file's
floats are within 1e-12 of them (cos(π/2) = 6e-17 from a URDF's rpy), so that the sums of angles
come out (cos θ₁ cos θ₂ − sin θ₁ sin θ₂ = cos(θ₁ + θ₂)). Friction does not enter M, C, G.

The derivation is cached per robot structure (which entries are zero, the geometry's exact
numbers), so a model with edited masses reuses it: only the substitution of numbers is redone.

sympy is imported here only; ``import app.dynamics`` does not load it.

    >>> from app.dynamics import load_robot
    >>> from app.dynamics.symbolic import symbolic_model
    >>> arm = symbolic_model(load_robot("planar_2r"), numeric=False)
    >>> arm.M[1, 1]
    Ic2zz + m2*r2**2
"""

from __future__ import annotations

import dataclasses
import threading
from collections import OrderedDict
from collections.abc import Callable, Iterable, Mapping, Sequence
from types import MappingProxyType

import numpy as np
import sympy as sp
from sympy.simplify.fu import TR5, TR10i

from .errors import DynamicsError
from .model import REVOLUTE, RobotModel

__all__ = [
    "SymbolicModel",
    "linear_parameters",
    "rewrite_in_parameters",
    "slides_2r_parameters",
    "slides_2r_regressor",
    "symbolic_model",
]

_SNAP = 1e-12  # a rotation entry this close to 0 or ±1 is that exact number
_ZERO = 1e-14  # a body or geometry number this small is a structural zero (no symbol)
_AXES = "xyz"
_FORMS = ("christoffel", "slides")


# ---------------------------------------------------------------------- simplification
def _trig(e: sp.Expr) -> sp.Expr:
    """Expand, fold products into sums of angles, and cancel sin² + cos² (fast trigsimp).

    TR10i: cos a cos b ∓ sin a sin b → cos(a ± b) and sin a cos b ± cos a sin b → sin(a ± b);
    TR5: sin² x → 1 − cos² x, so that sin² x + cos² x cancels on expansion. Two of the rules
    of ``sympy.trigsimp(method="fu")``, about 40 times faster than ``sympy.trigsimp`` on the
    planar 3R arm's M, with the same result there.
    """
    e = TR10i(sp.expand(e))
    return sp.expand(TR5(e))


def _neat(e: sp.Expr, first: Sequence[sp.Expr] = ()) -> sp.Expr:
    """A readable form for printing: collected by ``first`` (θ̇_i, θ̇_iθ̇_j), then by the sines and
    cosines, common factors out; the shortest of a few such forms (π₂ cθ₂ (2θ̇₁ + θ̇₂))."""
    e = sp.expand(e)

    def by_trig(c: sp.Expr) -> sp.Expr:
        atoms = sorted(c.atoms(sp.sin, sp.cos), key=sp.default_sort_key)
        return sp.collect(c, atoms, func=sp.factor_terms) if atoms else sp.factor_terms(c)

    nested = sp.collect(e, list(first), func=by_trig) if first else by_trig(e)
    forms = [nested, sp.factor_terms(nested)]
    if first:
        forms.append(sp.factor_terms(sp.collect(e, list(first))))
    return min(forms, key=sp.count_ops)


def _snap(x: float) -> sp.Expr:
    r = round(float(x))
    return sp.Integer(r) if abs(x - r) <= _SNAP else sp.Float(float(x))


# ---------------------------------------------------------------------- the model's symbols
class _Symbols:
    """The model's numbers as symbols (for ``numeric=False``), with their values and LaTeX."""

    def __init__(self) -> None:
        self.values: dict[sp.Symbol, float] = {}
        self.latex: dict[sp.Symbol, str] = {}

    def scalar(self, name: str, tex: str, value: float, positive: bool = True) -> sp.Symbol:
        s = sp.Symbol(name, positive=True) if positive else sp.Symbol(name, real=True)
        self.values[s] = float(value)
        self.latex[s] = tex
        return s

    def vector(self, name: str, letter: str, index: str, v: np.ndarray) -> list[sp.Expr]:
        """A 3-vector: one non-zero component → ± a length symbol; more → coordinates."""
        nonzero = [k for k in range(3) if abs(v[k]) > _ZERO]
        out: list[sp.Expr] = [sp.Integer(0)] * 3
        sub = f"_{{{index}}}" if index else ""
        if len(nonzero) == 1:
            k = nonzero[0]
            sign = 1 if v[k] > 0 else -1
            out[k] = sign * self.scalar(name, letter + sub, abs(v[k]))
            return out
        for k in nonzero:
            tex = f"{letter}_{{{index + ',' if index else ''}{_AXES[k]}}}"
            out[k] = self.scalar(name + _AXES[k], tex, v[k], positive=False)
        return out


@dataclasses.dataclass(frozen=True)
class _Slots:
    """Everything the derivation reads from a model, as sympy objects (hashable: the cache key)."""

    parent: tuple[int, ...]
    joint_type: tuple[str, ...]
    axis: tuple[sp.ImmutableMatrix, ...]  # h_i, frame i
    R_tree: tuple[sp.ImmutableMatrix, ...]  # rotation of T_tree[i]
    p_tree: tuple[sp.ImmutableMatrix, ...]  # p_{λ(i), i}, frame λ(i)
    mass: tuple[sp.Expr, ...]
    com: tuple[sp.ImmutableMatrix, ...]  # r_ci, frame i
    inertia: tuple[sp.ImmutableMatrix, ...]  # I_ci + I_m N² h hᵀ, frame i
    gravity: sp.ImmutableMatrix  # world frame


def _model_symbols(model: RobotModel) -> tuple[_Slots, _Symbols]:
    if model.param_batch is not None:
        raise DynamicsError("stacked_model", function="symbolic_model")
    sym = _Symbols()
    n, parent = model.n, [int(p) for p in model.parent]
    children = {p: parent.count(p) for p in set(parent)}
    axis, R_tree, p_tree, mass, com, inertia = [], [], [], [], [], []
    for i in range(n):
        k, lam = str(i + 1), parent[i] + 1  # 1-based link numbers, 0 = base
        h = sp.ImmutableMatrix([_snap(x) for x in model.axis[i]])
        axis.append(h)
        T = model.T_tree[i]
        R_tree.append(sp.ImmutableMatrix(3, 3, [_snap(x) for x in T[:3, :3].ravel()]))
        name, index = (
            (f"l{lam}", str(lam)) if children[parent[i]] == 1 else (f"l{lam}_{k}", f"{lam},{k}")
        )
        p_tree.append(sp.ImmutableMatrix(sym.vector(name, "l", index, T[:3, 3])))
        m_i = float(model.mass[i])
        mass.append(sym.scalar(f"m{k}", f"m_{{{k}}}", m_i) if m_i > _ZERO else sp.Integer(0))
        com.append(sp.ImmutableMatrix(sym.vector(f"r{k}", "r", k, model.com[i])))
        I = sp.zeros(3, 3)
        for a in range(3):
            for b in range(a, 3):
                value = float(model.inertia[i][a, b])
                if abs(value) > _ZERO:
                    ab = _AXES[a] + _AXES[b]
                    s = sym.scalar(f"Ic{k}{ab}", f"I^{{c}}_{{{k},{ab}}}", value, positive=a == b)
                    I[a, b] = I[b, a] = s
        rotor = float(model.rotor_inertia[i])
        if rotor > _ZERO:
            Im = sym.scalar(f"Im{k}", f"I_{{m,{k}}}", rotor)
            reduction = float(model.reduction[i])
            N = 1 if reduction == 1.0 else sym.scalar(f"N{k}", f"N_{{{k}}}", reduction)
            I += Im * N**2 * h * h.T
        inertia.append(sp.ImmutableMatrix(I))
    # Gravity: one symbol g when it is along an axis (its direction is exact), else coordinates.
    gravity = np.asarray(model.gravity, dtype=float)
    g_norm = float(np.linalg.norm(gravity))
    if g_norm > 0 and np.count_nonzero(np.abs(gravity) > _SNAP * g_norm) == 1:
        g = sym.scalar("g", "g", g_norm)
        g_vec = sp.ImmutableMatrix([g * _snap(x / g_norm) for x in gravity])
    else:
        g_vec = sp.ImmutableMatrix(sym.vector("g", "g", "", gravity))
    slots = _Slots(
        parent=tuple(parent),
        joint_type=tuple(model.joint_type),
        axis=tuple(axis),
        R_tree=tuple(R_tree),
        p_tree=tuple(p_tree),
        mass=tuple(mass),
        com=tuple(com),
        inertia=tuple(inertia),
        gravity=g_vec,
    )
    return slots, sym


# ---------------------------------------------------------------------- the derivation
@dataclasses.dataclass(frozen=True)
class _Derived:
    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    qdd: tuple[sp.Symbol, ...]
    M_links: tuple[sp.ImmutableMatrix, ...]
    M: sp.ImmutableMatrix
    C_slides: sp.ImmutableMatrix
    C_christoffel: sp.ImmutableMatrix
    G: sp.ImmutableMatrix
    K: sp.Expr
    P: sp.Expr


def _joint_symbols(n: int) -> tuple[tuple[sp.Symbol, ...], ...]:
    make = [sp.symbols(f"{p}th1:{n + 1}", real=True) for p in ("", "d", "dd")]
    return tuple(tuple(s) for s in make)


def _rodrigues(h: sp.Matrix, angle: sp.Symbol) -> sp.Matrix:
    """Rodrigues' formula R = 𝓘 + sin θ ĥ + (1 − cos θ) ĥ²: rotation by θ about the unit h."""
    K = sp.Matrix([[0, -h[2], h[1]], [h[2], 0, -h[0]], [-h[1], h[0], 0]])
    return (sp.eye(3) + sp.sin(angle) * K + (1 - sp.cos(angle)) * K * K).applyfunc(sp.expand)


def _derive(s: _Slots) -> _Derived:
    n = len(s.parent)
    q, qd, qdd = _joint_symbols(n)
    # Local transform of joint i: T_tree,i · T_joint,i(θ_i).
    R_loc, p_loc = [], []
    for i in range(n):
        R_tree = sp.Matrix(s.R_tree[i])
        if s.joint_type[i] == REVOLUTE:
            R_loc.append(R_tree * _rodrigues(sp.Matrix(s.axis[i]), q[i]))
            p_loc.append(sp.Matrix(s.p_tree[i]))
        else:
            R_loc.append(R_tree)
            p_loc.append(sp.Matrix(s.p_tree[i]) + R_tree * sp.Matrix(s.axis[i]) * q[i])
    # Forward kinematics: T_0i = T_0λ(i) · T_loc,i.
    R0: list[sp.Matrix] = []
    p0: list[sp.Matrix] = []
    for i, lam in enumerate(s.parent):
        if lam < 0:
            R0.append(R_loc[i].applyfunc(_trig))
            p0.append(p_loc[i])
        else:
            R0.append((R0[lam] * R_loc[i]).applyfunc(_trig))
            p0.append((p0[lam] + R0[lam] * p_loc[i]).applyfunc(_trig))

    def ancestors(i: int) -> list[int]:
        out = [i]
        while s.parent[out[-1]] >= 0:
            out.append(s.parent[out[-1]])
        return out

    qd_vec = sp.Matrix(qd)
    M_links, P = [], sp.Integer(0)
    for i in range(n):
        c_i = (p0[i] + R0[i] * sp.Matrix(s.com[i])).applyfunc(_trig)  # CoM, world
        J_v = c_i.jacobian(q)  # zero columns for the joints that do not move link i
        # ω_i in frame i: Σ_k R_{k→i}ᵀ h_k θ̇_k over the revolute joints k that move link i, with
        # R_{k→i} = R_0kᵀ R_0i the product of the local rotations on the path from k down to i.
        J_w = sp.zeros(3, n)
        R_rel = sp.eye(3)
        for k in ancestors(i):  # i, λ(i), …: R_rel = R_{k→i} when column k is filled
            if s.joint_type[k] == REVOLUTE:
                J_w[:, k] = (R_rel.T * sp.Matrix(s.axis[k])).applyfunc(_trig)
            R_rel = (R_loc[k] * R_rel).applyfunc(_trig)
        M_i = s.mass[i] * J_v.T * J_v + J_w.T * sp.Matrix(s.inertia[i]) * J_w
        M_links.append(_symmetric(M_i, _trig))
        P -= s.mass[i] * (sp.Matrix(s.gravity).T * c_i)[0, 0]
    M = _symmetric(sum(M_links, sp.zeros(n, n)), _trig)
    P = _trig(P)
    G = sp.Matrix([_trig(sp.diff(P, q_k)) for q_k in q])
    dM = [M.diff(q_k) for q_k in q]  # M_k = ∂M/∂θ_k
    M_D = sp.Matrix.hstack(*[dM[k] * qd_vec for k in range(n)])  # column k: M_k θ̇
    C_slides = (M_D - M_D.T / 2).applyfunc(lambda e: _neat(e, qd))
    C_chr = sp.Matrix(
        n,
        n,
        lambda k, j: _neat(
            sum(
                sp.Rational(1, 2) * (dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * qd[i]
                for i in range(n)
            ),
            qd,
        ),
    )
    K = sp.Rational(1, 2) * (qd_vec.T * M * qd_vec)[0, 0]
    pairs = [qd[a] * qd[b] for a in range(n) for b in range(a, n)]

    def neat(A: sp.Matrix) -> sp.ImmutableMatrix:
        return sp.ImmutableMatrix(A.applyfunc(_neat))

    return _Derived(
        q=q,
        qd=qd,
        qdd=qdd,
        M_links=tuple(neat(Mi) for Mi in M_links),
        M=neat(M),
        C_slides=sp.ImmutableMatrix(C_slides),
        C_christoffel=sp.ImmutableMatrix(C_chr),
        G=neat(G),
        K=_neat(K, pairs),
        P=_neat(P),
    )


def _symmetric(A: sp.Matrix, f: Callable[[sp.Expr], sp.Expr]) -> sp.Matrix:
    """f on the upper triangle of a symmetric matrix, mirrored."""
    n = A.rows
    out = sp.zeros(n, n)
    for a in range(n):
        for b in range(a, n):
            out[a, b] = out[b, a] = f(A[a, b])
    return out


_CACHE: OrderedDict[_Slots, _Derived] = OrderedDict()
_CACHE_SIZE = 32
_CACHE_LOCK = threading.Lock()


def _derived(slots: _Slots) -> _Derived:
    with _CACHE_LOCK:
        hit = _CACHE.get(slots)
        if hit is not None:
            _CACHE.move_to_end(slots)
            return hit
    out = _derive(slots)
    with _CACHE_LOCK:
        _CACHE[slots] = out
        while len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
    return out


# ---------------------------------------------------------------------- the result
@dataclasses.dataclass(frozen=True, eq=False)
class SymbolicModel:
    """M, C, G, K, P of one robot as sympy expressions in θ, θ̇ (see the module docstring).

    Attributes:
        robot: the model's name.
        numeric: True when the model's numbers are in the expressions (floats), False when
            they are the symbols of :attr:`values`.
        q, qd, qdd: (n,) the symbols θ_i, θ̇_i, θ̈_i (``th1``, ``dth1``, ``ddth1``, …).
        M: (n, n) M(θ) = Σ_i M_links[i] (slide 24).
        M_links: (n,) of (n, n), link i's share m_i J_viᵀ J_vi + J_ωiᵀ R I_ci Rᵀ J_ωi, which is
            the engine's J_iᵀ M̄_i J_i (:func:`~app.dynamics.mass_matrix_contributions`).
        C_slides: (n, n) C = M_D − ½ M_Dᵀ (slides 26–27).
        C_christoffel: (n, n) C_kj = Σ_i ½ (∂M_kj/∂θ_i + ∂M_ki/∂θ_j − ∂M_ij/∂θ_k) θ̇_i.
        G: (n, 1) G(θ) = ∇_θ P (slide 25).
        K: ½ θ̇ᵀ M θ̇, J. P: −Σ_i m_i g · c_i, J (slides 21, 25).
        values: symbol → the model's number, for every parameter symbol that appears (empty
            when ``numeric``).
        symbol_latex: symbol → its LaTeX (θ_i, θ̇_i, θ̈_i and the parameters).
    """

    robot: str
    numeric: bool
    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    qdd: tuple[sp.Symbol, ...]
    M: sp.ImmutableMatrix
    M_links: tuple[sp.ImmutableMatrix, ...]
    C_slides: sp.ImmutableMatrix
    C_christoffel: sp.ImmutableMatrix
    G: sp.ImmutableMatrix
    K: sp.Expr
    P: sp.Expr
    values: Mapping[sp.Symbol, float]
    symbol_latex: Mapping[sp.Symbol, str]

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.q)

    @property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        """The parameter symbols that appear, sorted by name (empty when ``numeric``)."""
        return tuple(sorted(self.values, key=lambda s: s.name))

    def C(self, form: str = "christoffel") -> sp.ImmutableMatrix:
        """C(θ, θ̇) in one of the two forms of :func:`~app.dynamics.coriolis_matrix`."""
        if form not in _FORMS:
            raise DynamicsError("coriolis_form", forms=str(_FORMS), got=repr(form))
        return self.C_slides if form == "slides" else self.C_christoffel

    def tau(self) -> sp.ImmutableMatrix:
        """(n, 1) τ = M θ̈ + C θ̇ + G (slide 27; the same with either C), collected by θ̈."""
        q2 = sp.Matrix(self.qdd)
        tau = self.M * q2 + self.C_slides * sp.Matrix(self.qd) + self.G
        return sp.ImmutableMatrix(tau.applyfunc(lambda e: sp.collect(_trig(e), self.qdd)))

    def substitute(self, values: Mapping[sp.Symbol | str, float] | None = None) -> SymbolicModel:
        """The same robot with numbers in place of the parameter symbols (``numeric=True``).

        Args:
            values: numbers to use instead of the model's, keyed by symbol or by name
                (``{"m2": 2.0}``); the others keep :attr:`values`.
        """
        if self.numeric:
            if values:
                raise DynamicsError("no_symbols_left")
            return self
        numbers = {s: sp.Float(v) for s, v in self._merged(values).items()}

        def sub(e):
            return e.xreplace(numbers)

        return dataclasses.replace(
            self,
            numeric=True,
            M=sub(self.M),
            M_links=tuple(sub(Mi) for Mi in self.M_links),
            C_slides=sub(self.C_slides),
            C_christoffel=sub(self.C_christoffel),
            G=sub(self.G),
            K=sub(self.K),
            P=sub(self.P),
            values=MappingProxyType({}),
            symbol_latex=MappingProxyType(
                {s: t for s, t in self.symbol_latex.items() if s not in numbers}
            ),
        )

    def _merged(self, values: Mapping[sp.Symbol | str, float] | None) -> dict[sp.Symbol, float]:
        merged = dict(self.values)
        by_name = {s.name: s for s in self.values}
        for key, v in (values or {}).items():
            s = by_name.get(key if isinstance(key, str) else key.name)
            if s is None:
                raise DynamicsError(
                    "no_parameter", key=str(key), robot=self.robot, names=", ".join(sorted(by_name))
                )
            merged[s] = float(v)
        return merged

    # ------------------------------------------------------------------ printing
    def to_latex(self, expr, *, short: bool = False, digits: int | None = 4) -> str:
        """LaTeX of an expression or matrix in this model's symbols, for ``latex2mathml``.

        Plain ``\\sin``, ``\\cos``, ``\\dot{\\theta}_{1}``, matrices as ``bmatrix``, no
        ``\\left(`` … ``\\right)``.

        Args:
            short: the slides' abbreviations s_1 = sin θ₁, c_12 = cos(θ₁ + θ₂).
            digits: significant digits of the floats (None: all).
        """
        names = dict(self.symbol_latex)
        expr = sp.sympify(expr)
        if digits is not None:
            expr = expr.xreplace({f: sp.Float(f, digits) for f in expr.atoms(sp.Float)})
        if short:
            expr, abbreviations = _abbreviate(expr, self.q)
            names.update(abbreviations)
        text = sp.latex(expr, symbol_names=names, mat_str="bmatrix", mat_delim="")
        return text.replace(r"\left(", "(").replace(r"\right)", ")").replace(" )", ")")

    def latex(self, *, short: bool = False, digits: int | None = 4) -> dict[str, str]:
        """The equations ``M(θ) = …``, ``C(θ, θ̇) = …`` (both forms), ``G(θ) = …``, ``K = …``,
        ``P = …`` as LaTeX, keyed "M", "C_slides", "C_christoffel", "G", "K", "P" (see
        :meth:`to_latex` for the arguments)."""
        lhs = {
            "M": r"M(\theta)",
            "C_slides": r"C(\theta, \dot{\theta})",
            "C_christoffel": r"C(\theta, \dot{\theta})",
            "G": r"G(\theta)",
            "K": "K",
            "P": "P",
        }
        return {
            key: f"{left} = {self.to_latex(getattr(self, key), short=short, digits=digits)}"
            for key, left in lhs.items()
        }

    # ------------------------------------------------------------------ numbers
    def numeric_functions(
        self, values: Mapping[sp.Symbol | str, float] | None = None
    ) -> dict[str, Callable[..., np.ndarray]]:
        """numpy functions of the expressions (``sympy.lambdify``), the parameters substituted.

        Returns:
            "M"(q) → (n, n), "C_slides"(q, qd) and "C_christoffel"(q, qd) → (n, n),
            "G"(q) → (n,), "K"(q, qd) → (), "P"(q) → (), "tau"(q, qd, qdd) → (n,). Each
            takes one state (n,) or a batch (N, n) (then a leading N axis on the result).
        """
        num = self.substitute(values)
        tau = num.M * sp.Matrix(num.qdd) + num.C_slides * sp.Matrix(num.qd) + num.G
        exprs = {
            "M": (num.M, (num.q,), None),
            "C_slides": (num.C_slides, (num.q, num.qd), None),
            "C_christoffel": (num.C_christoffel, (num.q, num.qd), None),
            "G": (num.G, (num.q,), (self.n,)),
            "K": (num.K, (num.q, num.qd), ()),
            "P": (num.P, (num.q,), ()),
            "tau": (tau, (num.q, num.qd, num.qdd), (self.n,)),
        }
        return {
            key: _vectorised(sp.lambdify(args, e, modules="numpy"), len(args), self.n, shape)
            for key, (e, args, shape) in exprs.items()
        }


def _vectorised(f: Callable, n_args: int, n: int, shape: tuple[int, ...] | None) -> Callable:
    """f of one state each → a function of (n,) or (N, n) arrays with float results."""

    def one(*xs: np.ndarray) -> np.ndarray:
        out = np.asarray(f(*xs), dtype=float)
        return out if shape is None else out.reshape(shape)

    def call(*states: Iterable[float]) -> np.ndarray:
        if len(states) != n_args:
            raise DynamicsError("states_count", n=n_args, got=len(states))
        xs = [np.asarray(x, dtype=float) for x in states]
        if any(x.shape[-1:] != (n,) or x.ndim > 2 for x in xs):
            raise DynamicsError("states_shape", n=n)
        if all(x.ndim == 1 for x in xs):
            return one(*xs)
        xs = np.broadcast_arrays(*[np.atleast_2d(x) for x in xs])
        return np.stack([one(*row) for row in zip(*xs, strict=True)])

    return call


def _abbreviate(expr, q: Sequence[sp.Symbol]) -> tuple[sp.Expr, dict[sp.Symbol, str]]:
    """sin θ_i → s_i, cos(θ_i + θ_j) → c_ij: the slides' shorthand, as symbols."""
    index = {s: str(k + 1) for k, s in enumerate(q)}
    sep = "," if len(q) > 9 else ""
    swap, names = {}, {}
    for f in expr.atoms(sp.sin, sp.cos):
        terms = sp.Add.make_args(f.args[0])
        if all(t in index for t in terms):
            digits = sep.join(sorted((index[t] for t in terms), key=int))
            letter = "s" if isinstance(f, sp.sin) else "c"
            s = sp.Symbol(f"zz{letter}{digits}", real=True)  # sorts after the other factors
            swap[f], names[s] = s, f"{letter}_{{{digits}}}"
    return expr.xreplace(swap), names


def symbolic_model(
    model: RobotModel, *, numeric: bool = True, values: Mapping[str, float] | None = None
) -> SymbolicModel:
    """M(θ), C(θ, θ̇) (both forms), G(θ), K and P of a robot as sympy expressions (§5–§10).

    Args:
        model: any robot of the library (a chain or a tree, revolute and prismatic joints;
            one robot, not a stacked batch).
        numeric: True: the model's numbers are substituted (floats). False: the parameters
            are symbols (m_i, r_i, l_i, I^c_i entries, g, …; see the module docstring) and
            :attr:`SymbolicModel.values` holds the model's numbers for them.
        values: with ``numeric=True``, numbers to use instead of some of the model's, by
            symbol name (``{"m2": 2.0}``).

    Returns:
        A :class:`SymbolicModel`. The derivation takes about 1 s for a 3-link planar arm (about
        a minute for the 6-joint Puma 560) and is cached per robot structure; substituting
        numbers takes milliseconds.
    """
    slots, sym = _model_symbols(model)
    d = _derived(slots)
    used = set().union(*(e.free_symbols for e in (d.M, d.G, d.K, d.P, d.C_slides))) - set(
        d.q + d.qd
    )
    joints = {}
    for k, (a, b, c) in enumerate(zip(d.q, d.qd, d.qdd, strict=True), start=1):
        joints[a], joints[b], joints[c] = (
            rf"\theta_{{{k}}}",
            rf"\dot{{\theta}}_{{{k}}}",
            rf"\ddot{{\theta}}_{{{k}}}",
        )
    out = SymbolicModel(
        robot=model.name,
        numeric=False,
        q=d.q,
        qd=d.qd,
        qdd=d.qdd,
        M=d.M,
        M_links=d.M_links,
        C_slides=d.C_slides,
        C_christoffel=d.C_christoffel,
        G=d.G,
        K=d.K,
        P=d.P,
        values=MappingProxyType({s: v for s, v in sym.values.items() if s in used}),
        symbol_latex=MappingProxyType(joints | {s: t for s, t in sym.latex.items() if s in used}),
    )
    if numeric:
        return out.substitute(values)
    if values:
        raise DynamicsError("values_numeric")
    return out


# ---------------------------------------------------------------------- linearity in parameters
def linear_parameters(expr_tau, params: Sequence[sp.Symbol]) -> sp.ImmutableMatrix:
    """Y with τ = Y Π: the regressor of a τ linear in the parameters Π (SYLLABUS §7, property 3).

    Args:
        expr_tau: (n, 1) τ, in the parameters ``params`` and the joint symbols.
        params: Π, the symbols τ is linear in.

    Returns:
        (n, len(params)) Y(θ, θ̇, θ̈), its entries simplified.

    Raises:
        DynamicsError: τ is not linear in Π, or has a term that no parameter multiplies.
    """
    rows = [sp.expand(e) for e in sp.Matrix(expr_tau)]
    try:
        Y, rest = sp.linear_eq_to_matrix(rows, list(params))
    except ValueError as err:  # sympy's NonlinearError is a ValueError
        raise DynamicsError("not_linear", params=str(list(params)), why=str(err)) from None
    rest = [sp.simplify(r) for r in rest]
    if any(r != 0 for r in rest):
        raise DynamicsError("unmultiplied_terms", rest=str(rest), params=str(list(params)))
    return sp.ImmutableMatrix(Y.applyfunc(lambda e: _neat(_trig(e))))


def rewrite_in_parameters(
    expr, definitions: Mapping[sp.Symbol, sp.Expr], solve_for: Sequence[sp.Symbol]
):
    """``expr`` written in new parameters π_k = definitions[π_k] (e.g. SYLLABUS §10's π₁ … π₅).

    The definitions are solved for the symbols ``solve_for`` (as many as definitions), which
    are then replaced; every other symbol of the definitions must cancel.

    Raises:
        DynamicsError: the definitions cannot be solved, or ``expr`` does not depend on the old
            symbols through the new parameters only.
    """
    equations = [sp.Eq(pi, d) for pi, d in definitions.items()]
    solutions = sp.solve(equations, list(solve_for), dict=True)
    if len(solutions) != 1:
        raise DynamicsError("rewrite_solutions", count=len(solutions), symbols=str(list(solve_for)))
    expr = sp.sympify(expr)
    out = expr.xreplace(solutions[0])
    out = out.applyfunc(sp.simplify) if isinstance(out, sp.MatrixBase) else sp.simplify(out)
    old = set().union(*(d.free_symbols for d in definitions.values()))
    left = out.free_symbols & old
    if left:
        raise DynamicsError(
            "rewrite_left",
            left=", ".join(sorted(s.name for s in left)),
            definitions=str(list(definitions)),
        )
    return out


def slides_2r_parameters(
    model: SymbolicModel,
) -> tuple[dict[sp.Symbol, sp.Expr], tuple[sp.Symbol, ...]]:
    """SYLLABUS §10's π₁ … π₅ of the 2R arm, in a ``numeric=False`` model's symbols.

        π₁ = I^c_1zz + m₁r₁² + I^c_2zz + m₂r₂² + m₂l₁², π₂ = m₂r₂l₁, π₃ = I^c_2zz + m₂r₂²,
        π₄ = m₁r₁g + m₂l₁g (the slides print m₂r₁g), π₅ = m₂r₂g

    Returns:
        (definitions π_k → expression, the symbols to solve them for: I^c_1zz, I^c_2zz, m₁, r₂,
        l₁), ready for :func:`rewrite_in_parameters`.

    Raises:
        DynamicsError: the model lacks one of the 2R arm's symbols (not the planar_2r robot).
    """
    by_name = {s.name: s for s in model.values}
    need = ("m1", "m2", "r1", "r2", "l1", "Ic1zz", "Ic2zz", "g")
    missing = [k for k in need if k not in by_name]
    if model.numeric:
        raise DynamicsError("slides_2r_numeric")
    if model.n != 2:
        raise DynamicsError("slides_2r_joints", n=model.n)
    if missing:
        raise DynamicsError("slides_2r_symbols", missing=", ".join(missing))
    m1, m2, r1, r2, l1, I1, I2, g = (by_name[k] for k in need)
    pi = sp.symbols("pi_1:6", real=True)
    definitions = {
        pi[0]: I1 + m1 * r1**2 + I2 + m2 * r2**2 + m2 * l1**2,
        pi[1]: m2 * r2 * l1,
        pi[2]: I2 + m2 * r2**2,
        pi[3]: m1 * r1 * g + m2 * l1 * g,
        pi[4]: m2 * r2 * g,
    }
    return definitions, (I1, I2, m1, r2, l1)


def slides_2r_regressor(
    model: SymbolicModel,
) -> tuple[sp.ImmutableMatrix, tuple[sp.Symbol, ...], dict[sp.Symbol, sp.Expr]]:
    """The 2R arm's regressor τ = Y(θ, θ̇, θ̈) Π, Π = [π₁ … π₅] (SYLLABUS §10), from M, C, G.

    Returns:
        (Y (2, 5), Π, the definitions of the π's).
    """
    definitions, solve_for = slides_2r_parameters(model)
    tau = rewrite_in_parameters(model.tau(), definitions, solve_for)
    Pi = tuple(definitions)
    return linear_parameters(tau, Pi), Pi, definitions
