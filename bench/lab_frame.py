"""Benchmark (not a test): the server's compute for one lab update of one Panda-sized arm.

    python bench/lab_frame.py

One update of a student's lab shows M(θ) with its eigenvalues and condition number, C(θ, θ̇)
in both forms, G(θ), N = Ṁ − 2C and ‖N + Nᵀ‖ for both, τ split into Mθ̈, Cθ̇, G and Fθ̇, the
energies K, P and the plotted θ̇ᵀNθ̇, xᵀNx and θ̇ᵀτ. At 30 updates/s with RK4 at a 5 ms step,
an update also advances the simulation by 1/30 s (7 RK4 steps = 28 forward-dynamics calls);
that part is printed separately, for one arm and per arm when a class of 30 steps together.
Last, the lab's own share: a connected tab simulating the same robot, every part of its update
(3-D frame, plots with a full window, panels) built and queued on every tick.

Target (issue 4): panels and plots of one Panda-sized state ≤ 5 ms per update.
"""

from __future__ import annotations

import numpy as np
from engine import per_call_us  # bench/engine.py, beside this file

from app.dynamics import (
    RobotFileError,
    RobotModel,
    aba,
    coriolis_matrix,
    gravity_vector,
    kinetic_energy,
    load_robot,
    mass_matrix,
    mass_matrix_dot,
    potential_energy,
)
from app.dynamics.panels import lab_values
from app.dynamics.simulate import step


def panels(model, q, qd, tau, x):
    M = mass_matrix(model, q)
    eig = np.linalg.eigvalsh(M)
    cond = eig[-1] / eig[0]
    G = gravity_vector(model, q)
    M_dot = mass_matrix_dot(model, q, qd)
    out = {"M": M, "eig": eig, "cond": cond, "G": G}
    for form in ("slides", "christoffel"):
        C = coriolis_matrix(model, q, qd, form=form)
        N = M_dot - 2 * C
        out[form] = (C, np.linalg.norm(N + N.T), qd @ N @ qd, x @ N @ x)
    qdd = aba(model, q, qd, tau)
    out["split"] = (M @ qdd, out["christoffel"][0] @ qd, G, model.friction * qd)
    out["K"], out["P"] = kinetic_energy(model, q, qd), potential_energy(model, q)
    out["power"] = qd @ tau
    return out


def per_call_ms(f, number=50, repeats=5):
    """Median per-call time in ms (bench/engine.py's timer)."""
    return per_call_us(f, number, repeats) / 1e3


def main() -> None:
    try:
        model = load_robot("panda")
        label = "Panda (7 joints)"
    except RobotFileError:
        model = load_robot("puma560")
        label = "Puma560 (6 joints; example-robot-data not installed)"
    rng = np.random.default_rng(0)
    n = model.n
    q, qd, tau, x = (
        rng.uniform(-1, 1, n),
        rng.standard_normal(n),
        rng.standard_normal(n),
        rng.standard_normal(n),
    )
    print(f"robot: {label}")
    t_panels = per_call_ms(lambda: panels(model, q, qd, tau, x))
    print(
        f"panels and plots, one state, separate calls: {t_panels:7.2f} ms per update  (target ≤ 5 ms)"
    )
    t_lv = per_call_ms(lambda: lab_values(model, q, qd, tau, x))
    print(f"panels and plots, one state, lab_values:     {t_lv:7.2f} ms per update")

    def advance(m, Q, QD):
        for k in range(7):
            Q, QD, _ = step(m, Q, QD, 0.005, t=k * 0.005)
        return Q, QD

    t_one = per_call_ms(lambda: advance(model, q, qd), number=10)
    print(f"RK4, 1/30 s at 5 ms, one arm:           {t_one:7.2f} ms per update")
    class_size = 30
    copies = [
        model.replace_body(i % n, mass=float(model.mass[i % n]) * (1 + 0.01 * i) + 0.1)
        for i in range(class_size)
    ]
    stacked = RobotModel.stack(copies)
    Q, QD = rng.uniform(-1, 1, (class_size, n)), rng.standard_normal((class_size, n))
    T, X = rng.standard_normal((class_size, n)), rng.standard_normal((class_size, n))
    t_lv_class = per_call_ms(lambda: lab_values(stacked, Q, QD, T, X))
    print(
        f"panels and plots, {class_size} edited arms together: {t_lv_class:7.2f} ms per update "
        f"({t_lv_class / class_size:.3f} ms per arm)"
    )
    t_class = per_call_ms(lambda: advance(stacked, Q, QD), number=10)
    print(
        f"RK4, 1/30 s at 5 ms, {class_size} edited arms together: {t_class:7.2f} ms per update "
        f"({t_class / class_size:.3f} ms per arm; real time needs < 33 ms)"
    )
    t_tab = lab_update_ms(model.name if label.startswith("Panda") else "puma560")
    print(f"showing it in a tab (frame, plots, panels built and queued): {t_tab:7.2f} ms")
    print(
        f"one tab's whole update, one state (lab_values + showing it): {t_lv + t_tab:7.2f} ms  "
        "(target ≤ 5 ms)"
    )


def lab_update_ms(robot: str, updates: int = 60) -> float:
    """Median time the lab takes to show one update to one connected, simulating tab with all
    its parts (3-D frame, plots with a full 10 s window, panels: matrices, torque split,
    inputs, status) built and queued for sending; the engine's values are timed apart."""
    import contextlib
    import io
    import time

    from lab_load import Tabs  # bench/lab_load.py: websocket clients that join like tabs

    from app.lab.server import create_lab

    with contextlib.redirect_stdout(io.StringIO()):
        lab = create_lab("127.0.0.1", 0, simulate=False)
    tab = Tabs(lab.port, 1)
    try:
        deadline = time.time() + 30
        while not lab.tabs and time.time() < deadline:
            time.sleep(0.05)
        session = next(iter(lab.tabs.values()))
        session.switch_robot(robot)
        session.play()
        for _ in range(330):  # 11 s of simulation: the plots' window is full
            lab.classroom.tick(1 / 30)
        lab.gui_every = lab.plot_every = lab.panel_every = 1  # every part on every tick
        room = lab.classroom
        shown = dict(session.updates)
        times = []
        for _ in range(updates):
            room.tick(1 / 30)
            times.append(room.last_listeners_seconds)
        assert all(session.updates[p] - shown[p] == updates for p in shown), "parts skipped"
        return 1e3 * float(np.median(times))
    finally:
        tab.close()
        lab.stop()


if __name__ == "__main__":
    main()
