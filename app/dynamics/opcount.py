"""Multiplications and additions of inverse dynamics, counted by an instrumented run (slide 56).

Two small scalar-loop *reference implementations* are run on a counting number type:

- :func:`count_rnea`: the recursive Newton–Euler algorithm exactly as :mod:`app.dynamics.rnea`
  does it (spatial vectors about the base origin O): forward sweep V_i = V_parent + S_i θ̇_i,
  α_i = α_parent + S_i θ̈_i + V_i ×m S_i θ̇_i with α_0 = [−g; 0]; body wrenches
  F_i = m_i a_ci, N_i = I_c ω̇ + ω × I_c ω + c_i × F_i; backward sweep f_i = own wrench + the
  children's f; τ_i = H_iᵀ f_i = S_i · f_i.
- :func:`count_lagrange`: the Lagrangian route τ = M(θ)θ̈ + C(θ, θ̇)θ̇ + G(θ), with
  M = Σ_i (m_i J_viᵀ J_vi + J_ωiᵀ I_ci J_ωi) (centre-of-mass Jacobians; the engine's
  :mod:`app.dynamics.lagrange` sums the same Σ J_iᵀ M̄_i J_i),
  ∂M/∂θ_k by forward-mode differentiation of that same M routine (one dual-number pass per k —
  the counterpart of the engine's complex step), C by Christoffel symbols
  c_ijk = ½(∂M_ij/∂θ_k + ∂M_ik/∂θ_j − ∂M_jk/∂θ_i), and G_j = Σ_i J_vi,jᵀ (−m_i g).

Both return the torques they computed; the tests check them against the engine's
:func:`~app.dynamics.rnea` (minus viscous friction F θ̇, which neither count includes) and
``mass_matrix θ̈ + coriolis_matrix θ̇ + gravity_vector`` to 1e-10, so the counts are the counts
of implementations of the same algorithms, not of a formula.

What is counted. Every arithmetic operation whose operands include at least one quantity that
depends on the state (θ, θ̇, θ̈) — a :class:`Counted` number — is counted, whatever its value:
``*`` and ``/`` as multiplications, ``+``, ``−`` and unary minus as additions. sin and cos of a
joint angle are counted separately (``trig``, one each). Operations between model constants
only (T_tree, h_i, m_i, r_ci, I_c, g, and products such as R_tree ĥ_i) are not counted: they can
be done once per robot. Nothing is skipped because of its *value* (a multiplication by a
0.0 that happens to be in g is counted), so the counts depend only on the structure (n,
joint types, tree) and are exact, reproducible integers. Zeros of the *structure* are skipped,
as any hand-written code would: the base's V_0 = 0, the angular part of a prismatic screw, the
derivative of a quantity that does not depend on θ_k, and the engine's constant row
[0 0 0 1] of the 4×4 transforms (rotations and positions are kept as 3×3 and 3-vectors).

Comparison with slide 56 (recursive NE 150n − 48 multiplications, 131n − 48 additions; 852 / 738
at n = 6; Lagrangian 66,271 / 51,548 at n = 6). Measured here on serial revolute chains:
recursive NE exactly 201n − 36 multiplications and 171n − 42 additions (1,170 / 984 at n = 6,
plus 2n trig calls); Lagrangian an exact quartic in n (fourth differences 61 and 54, i.e.
≈ 2.5n⁴ and 2.25n⁴ leading terms): 18,661 / 15,129 at n = 6, 135,086 / 113,478 at n = 12.
Same shape as the slide (linear against n⁴, ratio ≈ 16 at n = 6), but the figures differ
because: the robots here are general (random joint-axis directions and link placements,
full 3×3 inertias and rotations, no Denavit–Hartenberg zeros exploited), the kinematics
(Rodrigues' formula and the products R_0i = R_0,i−1 R_loc) are included in the count, the
base-origin form trades the slides' per-link coordinate changes for cross products with p_i
and c_i, and the Lagrangian route here is a straightforward Σ Jᵀ M̄ J with forward-mode ∂M/∂θ
rather than the 4×4-matrix Lagrangian formulation behind the slide's figure (hence our
Lagrangian count is lower, our recursive one higher).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from .aba import aba, forward_dynamics
from .lagrange import coriolis_matrix, gravity_vector, mass_matrix
from .model import REVOLUTE, RobotModel
from .random_robot import random_state, random_tree
from .rnea import rnea

# ------------------------------------------------------------------ counting number types
_TALLY = {"mul": 0, "add": 0, "trig": 0}


class Counted:
    """A float whose arithmetic increments the module's counters (see the module docstring)."""

    __slots__ = ("v",)

    def __init__(self, v: float):
        self.v = float(v)

    @staticmethod
    def _other(o):
        if isinstance(o, Counted):
            return o.v
        if isinstance(o, (float, int)):
            return o
        return None

    def __add__(self, o):
        x = self._other(o)
        if x is None:
            return NotImplemented
        _TALLY["add"] += 1
        return Counted(self.v + x)

    __radd__ = __add__

    def __sub__(self, o):
        x = self._other(o)
        if x is None:
            return NotImplemented
        _TALLY["add"] += 1
        return Counted(self.v - x)

    def __rsub__(self, o):
        x = self._other(o)
        if x is None:
            return NotImplemented
        _TALLY["add"] += 1
        return Counted(x - self.v)

    def __mul__(self, o):
        x = self._other(o)
        if x is None:
            return NotImplemented
        _TALLY["mul"] += 1
        return Counted(self.v * x)

    __rmul__ = __mul__

    def __truediv__(self, o):
        x = self._other(o)
        if x is None:
            return NotImplemented
        _TALLY["mul"] += 1
        return Counted(self.v / x)

    def __neg__(self):
        _TALLY["add"] += 1
        return Counted(-self.v)


def _sin(x: Counted) -> Counted:
    _TALLY["trig"] += 1
    return Counted(math.sin(x.v))


def _cos(x: Counted) -> Counted:
    _TALLY["trig"] += 1
    return Counted(math.cos(x.v))


def _nadd(a, b):
    """a + b where None is a structural zero."""
    if a is None:
        return b
    return a if b is None else a + b


def _nmul(a, b):
    return None if a is None or b is None else a * b


class Dual:
    """a + d ε (ε² = 0) over Counted numbers; d = None is a structural zero (not counted)."""

    __slots__ = ("a", "d")

    def __init__(self, a, d=None):
        self.a, self.d = a, d

    @staticmethod
    def _parts(o):
        return (o.a, o.d) if isinstance(o, Dual) else (o, None)

    def __add__(self, o):
        oa, od = self._parts(o)
        return Dual(self.a + oa, _nadd(self.d, od))

    __radd__ = __add__

    def __sub__(self, o):
        oa, od = self._parts(o)
        return Dual(self.a - oa, self.d if od is None else (-od if self.d is None else self.d - od))

    def __rsub__(self, o):
        oa, od = self._parts(o)
        return Dual(oa - self.a, od if self.d is None else (-self.d if od is None else od - self.d))

    def __mul__(self, o):
        oa, od = self._parts(o)
        return Dual(self.a * oa, _nadd(_nmul(self.a, od), _nmul(self.d, oa)))

    __rmul__ = __mul__


def _value(x) -> float:
    if isinstance(x, Dual):
        x = x.a
    return x.v if isinstance(x, Counted) else float(x)


# ------------------------------------------------------------------ scalar vector helpers
# 3-vectors and 3×3 matrices are lists; None is a structural zero vector.
def _sum(xs):
    """Σ xs without the `0 +` that the builtin sum would count."""
    out = xs[0]
    for x in xs[1:]:
        out = out + x
    return out


def _add(a, b):
    if a is None:
        return b
    return a if b is None else [x + y for x, y in zip(a, b, strict=True)]


def _sub(a, b):
    return [x - y for x, y in zip(a, b, strict=True)]


def _scale(a, s):
    return None if a is None else [x * s for x in a]


def _dot(a, b):
    return _sum([x * y for x, y in zip(a, b, strict=True)])


def _cross(a, b):
    if a is None or b is None:
        return None
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _mv(A, x):
    return None if x is None else [_dot(row, x) for row in A]


def _mtv(A, x):
    """Aᵀ x."""
    return None if x is None else [_sum([A[r][c] * x[r] for r in range(3)]) for c in range(3)]


def _mm(A, B):
    return [[_sum([A[r][k] * B[k][c] for k in range(3)]) for c in range(3)] for r in range(3)]


def _consts(a: np.ndarray):
    return a.tolist()


# ------------------------------------------------------------------ shared kinematics
def _kinematics(model: RobotModel, joint):
    """World R_0i, p_0i, h_i for each body; joint(i) gives (sin θ_i, 1 − cos θ_i) or θ_i.

    R_loc = R_tree + sin θ (R_tree ĥ) + (1 − cos θ)(R_tree ĥ²) (revolute),
    p_loc = p_tree + (R_tree h) θ (prismatic);
    R_0i = R_0,parent R_loc, p_0i = R_0,parent p_loc + p_0,parent, h_i = R_0i h.
    """
    K = np.array([[[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]] for a in model.axis])
    Rs, ps, hs = [], [], []
    for i in range(model.n):
        Rt, pt = model.T_tree[i, :3, :3], model.T_tree[i, :3, 3]
        if model.joint_type[i] == REVOLUTE:
            s, omc = joint(i)
            A1, A2 = _consts(Rt @ K[i]), _consts(Rt @ K[i] @ K[i])
            Rtl = _consts(Rt)
            R_loc = [
                [Rtl[r][c] + A1[r][c] * s + A2[r][c] * omc for c in range(3)] for r in range(3)
            ]
            p_loc = _consts(pt)
        else:
            R_loc = _consts(Rt)
            ht = (Rt @ model.axis[i]).tolist()
            p_loc = [x + y * joint(i) for x, y in zip(pt.tolist(), ht, strict=True)]
        par = model.parent[i]
        if par < 0:
            R, p = R_loc, p_loc
        else:
            R, p = _mm(Rs[par], R_loc), _add(_mv(Rs[par], p_loc), ps[par])
        Rs.append(R)
        ps.append(p)
        hs.append(_mv(R, _consts(model.axis[i])))
    return Rs, ps, hs


def _trig(model: RobotModel, q):
    """sin θ_i and 1 − cos θ_i of the revolute joints (2 trig calls, 1 addition each)."""
    out = {}
    for i in range(model.n):
        if model.joint_type[i] == REVOLUTE:
            out[i] = (_sin(q[i]), 1.0 - _cos(q[i]))
    return out


@dataclasses.dataclass(frozen=True)
class Counts:
    """Operation counts of one inverse-dynamics call, and the τ that call computed.

    Attributes:
        mul: multiplications (and divisions). add: additions, subtractions, negations.
        trig: sin/cos calls. tau: (n,) the torques computed (rigid-body only, no friction).
    """

    mul: int
    add: int
    trig: int
    tau: tuple[float, ...]


def _counted(model, q, qd, qdd, body: Callable) -> Counts:
    for k in _TALLY:
        _TALLY[k] = 0
    args = [[Counted(x) for x in np.asarray(a, float).reshape(model.n)] for a in (q, qd, qdd)]
    tau = body(model, *args)
    result = Counts(_TALLY["mul"], _TALLY["add"], _TALLY["trig"], tuple(map(_value, tau)))
    for k in _TALLY:
        _TALLY[k] = 0
    return result


# ------------------------------------------------------------------ recursive Newton–Euler
def _rnea_ref(model: RobotModel, q, qd, qdd):
    n, parent = model.n, model.parent
    trig = _trig(model, q)
    Rs, ps, hs = _kinematics(model, lambda i: trig[i] if i in trig else q[i])
    g = model.gravity.tolist()
    v, w, a, wd = [None] * n, [None] * n, [None] * n, [None] * n
    S_lin, F, N = [None] * n, [None] * n, [None] * n
    for i in range(n):  # forward sweep
        rev = model.joint_type[i] == REVOLUTE
        h, par = hs[i], parent[i]
        S_lin[i] = _cross(ps[i], h) if rev else h
        vJ, wJ = _scale(S_lin[i], qd[i]), (_scale(h, qd[i]) if rev else None)
        v_p, w_p, a_p, wd_p = (
            (None, None, [-x for x in g], None) if par < 0 else (v[par], w[par], a[par], wd[par])
        )
        v[i], w[i] = _add(v_p, vJ), _add(w_p, wJ)
        c_lin = _add(_cross(w[i], vJ), _cross(v[i], wJ))  # V_i ×m S_i θ̇_i
        c_ang = _cross(w[i], wJ)
        a[i] = _add(a_p, _add(_scale(S_lin[i], qdd[i]), c_lin))
        wd[i] = _add(wd_p, _add(_scale(h, qdd[i]) if rev else None, c_ang))
        # body wrench, moments about O
        R, inertia = Rs[i], _consts(model.effective_inertia[i])
        c = _add(ps[i], _mv(R, _consts(model.com[i])))
        v_c = _add(v[i], _cross(w[i], c))

        def I_world(x, R=R, inertia=inertia):
            return _mv(R, _mv(inertia, _mtv(R, x)))

        F[i] = _scale(_add(a[i], _add(_cross(wd[i], c), _cross(w[i], v_c))), float(model.mass[i]))
        N[i] = _add(_add(I_world(wd[i]), _cross(w[i], I_world(w[i]))), _cross(c, F[i]))
    tau = [None] * n
    for i in reversed(range(n)):  # backward sweep: children (> i) are already added in
        if model.joint_type[i] == REVOLUTE:
            tau[i] = _dot(S_lin[i], F[i]) + _dot(hs[i], N[i])
        else:
            tau[i] = _dot(hs[i], F[i])
        if parent[i] >= 0:
            F[parent[i]] = _add(F[parent[i]], F[i])
            N[parent[i]] = _add(N[parent[i]], N[i])
    return tau


# ------------------------------------------------------------------ Lagrangian route
def _mass_and_jacobians(model: RobotModel, joint):
    """M (upper triangle filled into both halves) and the CoM Jacobians J_vi,j."""
    n = model.n
    Rs, ps, hs = _kinematics(model, joint)
    rev = [t == REVOLUTE for t in model.joint_type]
    M = [[None] * n for _ in range(n)]
    Jv_all = []
    for i in range(n):
        R, m = Rs[i], float(model.mass[i])
        c = _add(ps[i], _mv(R, _consts(model.com[i])))
        I_w = _mm(
            _mm(R, _consts(model.effective_inertia[i])), [list(r) for r in zip(*R, strict=True)]
        )
        cols = [j for j in range(n) if model.ancestors[i, j]]
        Jv = {j: (_cross(hs[j], _sub(c, ps[j])) if rev[j] else hs[j]) for j in cols}
        IJw = {j: _mv(I_w, hs[j]) for j in cols if rev[j]}
        for a_, j in enumerate(cols):
            for k in cols[a_:]:
                term = _dot(Jv[j], Jv[k]) * m
                if rev[j] and rev[k]:
                    term = term + _dot(hs[j], IJw[k])
                M[j][k] = _nadd(M[j][k], term)
        Jv_all.append(Jv)
    for j in range(n):
        for k in range(j):
            M[j][k] = M[k][j]
    return M, Jv_all


def _lagrange_ref(model: RobotModel, q, qd, qdd):
    n = model.n
    trig = _trig(model, q)

    def joint(i):
        return trig[i] if i in trig else q[i]

    M, Jv = _mass_and_jacobians(model, joint)
    # ∂M/∂θ_k: the same routine on dual numbers, θ_k carrying the derivative.
    dM = []
    for k in range(n):

        def joint_k(i, k=k):
            if i != k:
                return joint(i)
            if i in trig:
                s, omc = trig[i]
                return Dual(s, 1.0 - omc), Dual(omc, s)  # (sin)' = cos, (1 − cos)' = sin
            return Dual(q[i], 1.0)

        Mk, _ = _mass_and_jacobians(model, joint_k)
        dM.append([[x.d if isinstance(x, Dual) else None for x in row] for row in Mk])
    # G_j = Σ_i J_vi,jᵀ (−m_i g)
    G = [None] * n
    for i in range(n):
        wg = (-float(model.mass[i]) * model.gravity).tolist()
        for j, col in Jv[i].items():
            G[j] = _nadd(G[j], _dot(col, wg))
    # C_ij = Σ_k ½(∂M_ij/∂θ_k + ∂M_ik/∂θ_j − ∂M_jk/∂θ_i) θ̇_k, then τ = M θ̈ + C θ̇ + G
    tau = []
    for i in range(n):
        Cqd = None
        for j in range(n):
            C_ij = None
            for k in range(n):
                s = _nadd(dM[k][i][j], dM[j][i][k])
                if dM[i][j][k] is not None:
                    s = -dM[i][j][k] if s is None else s - dM[i][j][k]
                if s is not None:
                    C_ij = _nadd(C_ij, s * 0.5 * qd[k])
            Cqd = _nadd(Cqd, _nmul(C_ij, qd[j]))
        row = _sum([M[i][j] * qdd[j] for j in range(n) if M[i][j] is not None])
        tau.append(_nadd(_nadd(row, Cqd), G[i]))
    return tau


# ------------------------------------------------------------------ public API
def count_rnea(model: RobotModel, q, qd, qdd) -> Counts:
    """Counted run of the recursive Newton–Euler reference: τ (without friction) and its cost."""
    return _counted(model, q, qd, qdd, _rnea_ref)


def count_lagrange(model: RobotModel, q, qd, qdd) -> Counts:
    """Counted run of τ = M θ̈ + C θ̇ + G (Christoffel C from forward-mode ∂M/∂θ)."""
    return _counted(model, q, qd, qdd, _lagrange_ref)


def random_chain(n: int, seed: int = 0) -> RobotModel:
    """A random serial chain of n revolute joints (the same structure for every seed)."""
    return random_tree(n, seed, chain=True, prismatic=0.0, name=f"random_chain_{n}")


def _time_per_call(fn, repeat: int) -> float:
    fn()  # warm caches
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def sweep(
    n_values: Sequence[int] = range(1, 13),
    *,
    progress: Callable[[float], None] | None = None,
    seed: int = 0,
    repeat: int = 5,
) -> list[dict]:
    """Counts and engine timings for random revolute chains of each n (the slide 56 plot).

    Each row: n, rnea_mul, rnea_add, lagrange_mul, lagrange_add (counted on the reference
    implementations), t_rnea and t_lagrange (s, best of ``repeat`` calls of the engine's
    :func:`rnea` and of ``mass_matrix`` + ``coriolis_matrix`` + ``gravity_vector``), t_aba and
    t_mass_matrix_forward (s, forward dynamics θ̈ by the ABA and by M⁻¹(τ − Cθ̇ − Fθ̇ − G)).
    ``progress(fraction)`` is called after each n, with fractions increasing to 1.
    """
    n_values = list(n_values)
    rows = []
    for idx, n in enumerate(n_values):
        model = random_chain(n, seed)
        q, qd, qdd = random_state(model, np.random.default_rng(seed))
        r, lg = count_rnea(model, q, qd, qdd), count_lagrange(model, q, qd, qdd)
        t_r = _time_per_call(lambda m=model, x=(q, qd, qdd): rnea(m, *x), repeat)

        def lagrange_engine(m=model, q=q, qd=qd):
            return mass_matrix(m, q), coriolis_matrix(m, q, qd), gravity_vector(m, q)

        t_l = _time_per_call(lagrange_engine, repeat)
        t_a = _time_per_call(lambda m=model, x=(q, qd, qdd): aba(m, *x), repeat)
        t_f = _time_per_call(
            lambda m=model, x=(q, qd, qdd): forward_dynamics(m, *x, method="mass_matrix"), repeat
        )
        rows.append(
            dict(
                n=n,
                rnea_mul=r.mul,
                rnea_add=r.add,
                lagrange_mul=lg.mul,
                lagrange_add=lg.add,
                t_rnea=t_r,
                t_lagrange=t_l,
                t_aba=t_a,
                t_mass_matrix_forward=t_f,
            )
        )
        if progress is not None:
            progress((idx + 1) / len(n_values))
    return rows
