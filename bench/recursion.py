"""Benchmark of lessons 11–16's live work (not a test): what the lab does for them, timed.

    python bench/recursion.py

Prints:
- the cost sweep of lesson 11 / 14 (``opcount.sweep``, n = 1…12: counted multiplications and
  additions of the app's RNEA and Lagrangian routes, and engine timings of RNEA, Lagrange,
  ABA and the M⁻¹ route), its wall time (target ≤ 10 s) and its progress calls;
- one classroom tick of 1, 10 and 30 rail robots stepped together (RK4 at 5 ms, 1/30 s of
  simulated time, Baumgarte + projection after every step);
- one refresh of the Recursion tab's live panels (ABA, spatial operators, operational space)
  for planar_3r and the Puma 560, without a browser.
"""

from __future__ import annotations

import time

import numpy as np

from app.dynamics import RobotModel, load_robot
from app.dynamics.closed_chain import closed_chain_spec, closed_chain_steps_batch, project_state
from app.dynamics.library import pose_vector, robot_info
from app.dynamics.opcount import sweep


def best(fn, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    calls = []
    t0 = time.perf_counter()
    rows = sweep(range(1, 13), progress=calls.append)
    wall = time.perf_counter() - t0
    print(f"cost sweep n = 1…12: {wall:.2f} s (target ≤ 10 s), {len(calls)} progress calls")
    print("   n   RNEA mul/add   Lagrange mul/add   µs: RNEA  Lagrange   ABA  M⁻¹ route")
    for r in rows:
        print(
            f"  {r['n']:2d}   {r['rnea_mul']:5d}/{r['rnea_add']:5d}   {r['lagrange_mul']:7d}/"
            f"{r['lagrange_add']:7d}   {r['t_rnea'] * 1e6:8.0f} {r['t_lagrange'] * 1e6:9.0f} "
            f"{r['t_aba'] * 1e6:5.0f} {r['t_mass_matrix_forward'] * 1e6:10.0f}"
        )

    model = load_robot("planar_3r_rail")
    info = robot_info("planar_3r_rail")
    spec = closed_chain_spec(info)
    q, qd = project_state(model, spec, pose_vector(model, info.home), np.array([1, -1, 0, 0.0]))
    steps = round((1 / 30) / 0.005)
    for B in (1, 10, 30):
        # B edited copies (the carriage's mass differs): the batch axis carries the parameters.
        stacked = RobotModel.stack([model.replace_body(3, mass=2.0 + 0.1 * k) for k in range(B)])
        Q, QD = np.tile(q, (B, 1)), np.tile(qd, (B, 1))
        tick = best(
            lambda s=stacked, Q=Q, QD=QD: closed_chain_steps_batch(s, spec, Q, QD, 0.005, steps)
        )
        print(
            f"closed chain (planar_3r_rail), {B:2d} arms stepped together, one tick = {steps} RK4 "
            f"steps of 5 ms with Baumgarte + projection: {tick * 1e3:6.2f} ms "
            f"({tick / B * 1e3:.2f} ms per arm; a tick lasts 33 ms)"
        )

    from app.lab.views.analysis import AnalysisPanels

    class Quiet:  # the panels without a GUI: refresh computes and keeps its numbers
        lang = "pt"

        def guard(self, fn):
            return fn

    for name in ("planar_3r", "puma560"):
        m = load_robot(name)
        panels = AnalysisPanels(Quiet())
        rng = np.random.default_rng(0)

        def refresh(m=m, panels=panels, rng=rng):
            panels.refresh(m, rng.uniform(-1, 1, m.n), rng.uniform(-1, 1, m.n), np.zeros(m.n))

        print(f"Recursion tab refresh, {name}: {best(refresh, 20) * 1e3:.2f} ms (state changing)")


if __name__ == "__main__":
    main()
