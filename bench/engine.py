"""Benchmark of the dynamics engine (not a test): µs per call, single state and batched.

    python bench/engine.py            # all robots available
    python bench/engine.py --quick    # fewer repeats

Prints, for the 2R arm, the UR5 and the Panda (the last two when the pip package
``example-robot-data`` is installed): µs per call of RNEA, M, G, ABA, C and C θ̇ for one state and
µs per state for a batch of N = 10,000 states, each by the numpy route, by the compiled kernel
(app/dynamics/kernels.py) and through the public entry point; the Lab's per-frame bundle (M,
both C, G, K and P for one state); and, when Pinocchio is installed, Pinocchio's time for the
same single-state calls in the same run with the ratios ours / Pinocchio (see LEGEND).

Targets (issue 15, this 2-core machine, Panda): one state RNEA, M, G, ABA ≤ 5× Pinocchio, C ≤ 10×;
batched (N = 10⁴) RNEA ≤ 1× Pinocchio's single call per state, C ≤ 3×.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from functools import partial
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from app.dynamics import (  # noqa: E402
    aba,
    coriolis_matrix,
    gravity_vector,
    kernels,  # noqa: E402
    kinetic_energy,
    load_robot,
    mass_matrix,
    potential_energy,
    rnea,
)
from app.dynamics.aba import aba_bl  # noqa: E402
from app.dynamics.batch import WORKERS  # noqa: E402
from app.dynamics.lagrange import (  # noqa: E402
    coriolis_from_derivatives,
    gravity_bl,
    kinetic_energy_bl,
    mass_matrix_bl,
    mass_matrix_derivatives_bl,
    potential_energy_bl,
)
from app.dynamics.rnea import rnea_bl  # noqa: E402
from app.dynamics.spatial import batch_first, batch_last  # noqa: E402


def per_call_us(f, number: int, repeats: int) -> float:
    """Median over ``repeats`` of the mean time of ``number`` calls, in µs."""
    f()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            f()
        times.append((time.perf_counter() - t0) / number)
    return float(np.median(times)) * 1e6


def robots():
    yield "planar_2r", load_robot("planar_2r"), None
    try:
        import oracle_pinocchio as op
    except ImportError:
        return
    if not op.example_robot_data_available():
        print("(example-robot-data not installed: UR5 and Panda skipped)")
        return
    for name, locked in (("ur5", None), ("panda", op.PANDA_LOCKED_JOINTS)):
        model = load_robot(op.find_example_robot_urdf(name), locked_joints=locked)
        oracle = None
        if op.pinocchio_available():
            oracle = op.PinocchioOracle.from_example_robot(name)
        yield name, model.replace(friction=np.zeros(model.n)), oracle


def numpy_routes(m):
    """The numpy engine's routes, called below the public checks (batch-first in and out)."""

    def route(f):
        return lambda *xs: batch_first(f(m, *map(batch_last, xs)))

    def coriolis(Q, QD):
        return coriolis_from_derivatives(
            mass_matrix_derivatives_bl(m, batch_last(Q)), QD, "christoffel"
        )

    return {
        "RNEA": route(rnea_bl),
        "M": lambda Q: mass_matrix_bl(m, batch_last(Q)),
        "G": route(gravity_bl),
        "ABA": route(aba_bl),
        "C": coriolis,
        "Cθ̇": lambda Q, QD: np.einsum("bij,bj->bi", coriolis(Q, QD), QD),
    }


def compiled_routes(m):
    """The compiled kernels (app/dynamics/kernels.py), the same batch-first arrays."""
    return {
        "RNEA": lambda Q, QD, QDD: kernels.rnea_states(m, Q, QD, QDD),
        "M": lambda Q: kernels.mass_matrix_states(m, Q),
        "G": lambda Q: kernels.gravity_states(m, Q),
        "ABA": lambda Q, QD, TAU: kernels.aba_states(m, Q, QD, TAU),
        "C": lambda Q, QD: kernels.coriolis_states(m, Q, QD, "christoffel"),
        "Cθ̇": lambda Q, QD: kernels.coriolis_qd_states(m, Q, QD),
    }


def public_routes(m):
    """The product's entry points, with their input checks (what the lab calls)."""
    return {
        "RNEA": lambda Q, QD, QDD: rnea(m, Q, QD, QDD),
        "M": lambda Q: mass_matrix(m, Q),
        "G": lambda Q: gravity_vector(m, Q),
        "ABA": lambda Q, QD, TAU: aba(m, Q, QD, TAU),
        "C": lambda Q, QD: coriolis_matrix(m, Q, QD, form="christoffel"),
        "Cθ̇": None,
    }


# Pinocchio's function for each row; Cθ̇ has no call of its own there: nonLinearEffects
# (C θ̇ + G) is the nearest, and the ratio is printed against it.
PIN_KEYS = {
    "RNEA": "rnea",
    "M": "crba",
    "G": "computeGeneralizedGravity",
    "ABA": "aba",
    "C": "computeCoriolisMatrix",
}


def pinocchio_nle_us(oracle, number: int, repeats: int) -> float:
    import pinocchio as pin

    q, v, _ = oracle.random_state(np.random.default_rng(1))
    q = oracle.to_pinocchio_q(q)
    return per_call_us(
        lambda: pin.nonLinearEffects(oracle.model, oracle.data, q, v), number, repeats
    )


def _arguments(label, q, qd, qdd):
    args = {"RNEA": (q, qd, qdd), "M": (q,), "G": (q,), "ABA": (q, qd, qdd)}
    return args.get(label, (q, qd))


def bench_robot(name, m, oracle, rng, N, number, repeats) -> None:
    n = m.n
    q1 = rng.uniform(-np.pi, np.pi, (1, n))
    qd1, qdd1 = rng.standard_normal((1, n)), rng.standard_normal((1, n))
    q, qd, qdd = q1[0], qd1[0], qdd1[0]
    Q = rng.uniform(-np.pi, np.pi, (N, n))
    QD, QDD = rng.standard_normal((N, n)), rng.standard_normal((N, n))
    pin_times = {}
    if oracle is not None:
        from oracle_pinocchio import time_pinocchio

        pin_times = time_pinocchio(oracle, repeats=repeats, number=number * 2)
        pin_times["nonLinearEffects"] = pinocchio_nle_us(oracle, number * 2, repeats)
    routes = numpy_routes(m), compiled_routes(m), public_routes(m)
    for label in ("RNEA", "M", "G", "ABA", "C", "Cθ̇"):
        np_f, ours_f, pub_f = (r[label] for r in routes)
        one, many = _arguments(label, q1, qd1, qdd1), _arguments(label, Q, QD, QDD)
        # The numpy C matrix is slow: its batch is N / 10 states.
        few = N // 10 if label.startswith("C") else N
        many_np = tuple(x[:few] for x in many)
        t_np = per_call_us(partial(np_f, *one), max(1, number // 10), repeats)
        t_ours = per_call_us(partial(ours_f, *one), number, repeats)
        pub_one = _arguments(label, q, qd, qdd)
        t_pub = per_call_us(partial(pub_f, *pub_one), number, repeats) if pub_f else None
        b_np = per_call_us(partial(np_f, *many_np), 1, max(2, repeats // 2)) / few
        b_ours = per_call_us(partial(ours_f, *many), 1, max(5, repeats)) / N
        b_pub = per_call_us(partial(pub_f, *many), 1, max(5, repeats)) / N if pub_f else None
        pin = pin_times.get(PIN_KEYS.get(label, "nonLinearEffects"))

        def cell(x, fmt="10.2f"):
            return f"{x:{fmt}}" if x is not None else f"{'—':>{fmt.split('.')[0]}}"

        ratio = t_ours / pin if pin else None
        pub_ratio = t_pub / pin if pin and t_pub else None
        b_ratio = b_ours / pin if pin else None
        print(
            f"{name:<10}{label:<6}{t_np:9.1f}{t_ours:9.2f}{cell(t_pub, '9.2f')}{cell(pin, '8.2f')}"
            f"{cell(ratio, '8.1f')}{cell(pub_ratio, '8.1f')}{t_np / t_ours:8.0f}"
            f"{b_np:10.2f}{b_ours:10.3f}{cell(b_ratio, '8.2f')}{b_np / b_ours:7.1f}"
            f"{cell(b_pub, '9.3f')}{cell(b_pub / pin if pin and b_pub else None, '8.2f')}"
        )

    def frame():
        mass_matrix(m, q)
        coriolis_matrix(m, q, qd)
        coriolis_matrix(m, q, qd, form="slides")
        gravity_vector(m, q)
        kinetic_energy(m, q, qd)
        potential_energy(m, q)

    q_bl, qd_bl = batch_last(q1), batch_last(qd1)

    def frame_numpy():
        mass_matrix_bl(m, q_bl)
        dM = mass_matrix_derivatives_bl(m, q_bl)
        coriolis_from_derivatives(dM, qd1, "christoffel")
        coriolis_from_derivatives(dM, qd1, "slides")
        gravity_bl(m, q_bl)
        kinetic_energy_bl(m, q_bl, qd_bl)
        potential_energy_bl(m, q_bl)

    t = per_call_us(frame, max(1, number // 5), repeats)
    t_np = per_call_us(frame_numpy, max(1, number // 5), repeats)
    print(
        f"{name:<10}{'frame':<6}{t_np:9.1f}{t:9.2f}   (M + both C + G + K + P, one state: numpy "
        f"routes, then the public entry points; {t_np / t:.0f}×)"
    )
    print()


HEADER = (
    f"{'robot':<10}{'call':<6}{'numpy':>9}{'kernel':>9}{'public':>9}{'pin':>8}"
    f"{'ker/pin':>8}{'pub/pin':>8}{'np/ker':>8}{'N:numpy':>10}{'N:kernel':>10}{'N:k/pin':>8}"
    f"{'np/ker':>7}{'N:public':>9}{'N:p/pin':>8}"
)
LEGEND = """\
columns: µs per call for one state — numpy: the numpy route (below the input checks);
kernel: the compiled kernel (app/dynamics/kernels.py, (1, n) arrays); public: the product's entry
point (rnea, mass_matrix, … with their checks); pin: Pinocchio's call (Cθ̇: nonLinearEffects,
i.e. C θ̇ + G); ker/pin, pub/pin: ratios to Pinocchio; np/ker: speed-up of the kernel over numpy.
N: µs per state for a batch of N states (the numpy route on one thread, unchunked; its C and
Cθ̇: N/10 states), N:k/pin: the batched kernel per state over Pinocchio's single call, np/ker: the
batched speed-up; N:public, N:p/pin: the entry point on the same batch (chunks of 2048 states on
the engine's thread pool) and its ratio to Pinocchio's single call.
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    ap.add_argument("--batch", type=int, default=10_000, help="states in the batched runs")
    args = ap.parse_args()
    number, repeats = (200, 3) if args.quick else (1000, 5)
    N = args.batch
    print(
        f"numpy {np.__version__}, numba {numba.__version__} ({numba.get_num_threads()} threads), "
        f"{os.cpu_count()} CPUs, engine batch workers = {WORKERS}"
    )
    print(f"single state: median of {repeats} × {number} calls; batched: N = {N} states\n")
    rng = np.random.default_rng(0)
    print(LEGEND)
    print(HEADER)
    print("-" * len(HEADER))
    for name, m, oracle in robots():
        bench_robot(name, m, oracle, rng, N, number, repeats)


if __name__ == "__main__":
    main()
