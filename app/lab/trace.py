"""The live plots' samples: a rolling window of simulated time, one column per update."""

from __future__ import annotations

import numpy as np

WINDOW_SECONDS = 10.0
"""The plots show the last 10 s of simulated time (at most :data:`MAX_POINTS` samples)."""
MAX_POINTS = 1200
PLOT_POINTS = 100
"""A live plot is sent at most this many points per series (every k-th sample of the window: a
10 s window at 30 samples/s is drawn from 100 of them, one every 0.1 s). Sending all 300, 30
times a second, to 30 students was ~1.6 MB/s per tab, and most of the server's work; 150 points
(every 2nd) put a tab with the Plots tab open at ~75 kB/s, over the 60 kB/s a classroom's
Wi-Fi can give 60 students (issue 15; bench/lab_load.py)."""


class Trace:
    """The live plots' samples, one column per update, over the last :data:`WINDOW_SECONDS`.

    Rows: t, θ (n), θ_d (n), K, P, E, θ̇ᵀτ, θ̇ᵀτ − θ̇ᵀFθ̇, dE/dt, θ̇ᵀNθ̇ and xᵀNx for both forms of C
    and, for a closed chain, the slides' f_T (x, y, θ rows; NaN for a row not held) and max |φ|
    (NaN for open chains).
    dE/dt is the finite difference of E between two updates (NaN after a :meth:`gap`: a change
    of state or model by the student, where E jumps). The drift of E counts from the first
    sample after the last gap.
    """

    SCALARS = ("K", "P", "E", "power", "power_f", "dEdt", "qdNqd_slides", "qdNqd_christoffel")
    SCALARS += ("xNx_slides", "xNx_christoffel")
    SCALARS += ("fT_x", "fT_y", "fT_theta", "phi")

    def __init__(self, n: int):
        self.n = n
        self.row = {"t": 0}
        for k, name in enumerate(self.SCALARS):
            self.row[name] = 1 + 2 * n + k
        self._data = np.full((1 + 2 * n + len(self.SCALARS), 2 * MAX_POINTS), np.nan)
        self._number = np.zeros(2 * MAX_POINTS, dtype=np.int64)  # each column's sample number
        self._count = 0
        self.clear()

    def clear(self) -> None:
        self._start = self._end = 0
        self.E_ref, self.t_ref, self.max_drift = np.nan, np.nan, 0.0
        self.gap()

    def gap(self) -> None:
        """The next sample starts a new segment: no dE/dt across, a new energy reference."""
        self._gap = True

    def __len__(self) -> int:
        return self._end - self._start

    def append(self, time_s: float, q, qd, q_ref, values, closed=None, rows=None) -> bool:
        """Add one update's sample at (θ, θ̇) with the classroom's ``values`` there (False: not
        later than the last sample, not added). ``closed``: the tick's closed-chain values
        ({"f_T", "phi"}), ``rows``: which of x, y, θ its rows are (indices 0, 1, 2)."""
        if len(self) and time_s <= self._data[0, self._end - 1]:
            return False
        if self._end == self._data.shape[1]:  # compact: move the window to the front
            k = len(self)
            self._data[:, :k] = self._data[:, self._start : self._end]
            self._number[:k] = self._number[self._start : self._end]
            self._start, self._end = 0, k
        col = self._data[:, self._end]
        self._number[self._end] = self._count
        self._count += 1
        n = self.n
        col[0] = time_s
        col[1 : 1 + n] = q
        col[1 + n : 1 + 2 * n] = np.nan if q_ref is None else q_ref
        r = self.row
        E = float(values.E)
        friction_power = float(np.dot(values.F_qd, qd))
        col[r["K"]], col[r["P"]], col[r["E"]] = float(values.K), float(values.P), E
        col[r["power"]] = float(values.power)
        col[r["power_f"]] = float(values.power) - friction_power
        previous = self._end - 1
        if self._gap or not len(self):
            col[r["dEdt"]] = np.nan
            self.E_ref, self.t_ref, self.max_drift = E, time_s, 0.0
        else:
            dt = time_s - self._data[0, previous]
            col[r["dEdt"]] = (E - self._data[r["E"], previous]) / dt
        for name in ("qdNqd_slides", "qdNqd_christoffel", "xNx_slides", "xNx_christoffel"):
            col[r[name]] = float(getattr(values, name))
        for name in ("fT_x", "fT_y", "fT_theta", "phi"):
            col[r[name]] = np.nan
        if closed is not None:
            names = ("fT_x", "fT_y", "fT_theta")
            for k, row in enumerate(rows if rows is not None else range(len(closed["f_T"]))):
                col[r[names[row]]] = float(closed["f_T"][k])
            col[r["phi"]] = float(np.max(np.abs(closed["phi"])))
        self._gap = False
        self.max_drift = max(self.max_drift, abs(E - self.E_ref))
        self._end += 1
        times = self._data[0, self._start : self._end]
        first = int(np.searchsorted(times, time_s - WINDOW_SECONDS, side="left"))
        self._start += max(first, len(self) - MAX_POINTS)
        return True

    def view(self, points: int | None = None) -> dict[str, np.ndarray]:
        """The window's columns by name ("t", "theta" (n, k), "theta_ref" (n, k) and the
        scalars), all samples or, with ``points``, every k-th (by sample number, so the kept
        samples stay the same from one update to the next) and always the newest."""
        cols = slice(self._start, self._end)
        if points is not None and len(self) > points:
            k = -(-len(self) // points)
            numbers = self._number[cols]
            keep = numbers % k == 0
            keep[-1] = True
            cols = np.flatnonzero(keep) + self._start
        data = self._data[:, cols]
        n = self.n
        out = {"t": data[0], "theta": data[1 : 1 + n], "theta_ref": data[1 + n : 1 + 2 * n]}
        for name in self.SCALARS:
            out[name] = data[self.row[name]]
        return out

    def column(self, name: str) -> np.ndarray:
        return self._data[self.row[name], self._start : self._end]

    @property
    def t(self) -> np.ndarray:
        return self._data[0, self._start : self._end]

    def theta(self) -> np.ndarray:
        return self._data[1 : 1 + self.n, self._start : self._end]

    def theta_ref(self) -> np.ndarray:
        return self._data[1 + self.n : 1 + 2 * self.n, self._start : self._end]

    def drift(self) -> tuple[float, float, float] | None:
        """(t_ref, E(t) − E(t_ref), max |ΔE|) or None before the first sample."""
        if not len(self):
            return None
        return self.t_ref, float(self.column("E")[-1] - self.E_ref), self.max_drift
