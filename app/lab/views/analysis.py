"""The lab's "Recursão / Recursion" tab: cost of the algorithms, ABA, spatial operators and
operational space (lessons 11, 12, 14 and 15).

:class:`AnalysisPanels` adds four folders to the GUI container it is built in:

1. **Custo / Cost**: a button runs :func:`app.dynamics.opcount.sweep` for n = 1…12 in a
   background thread (not under the tab's lock), a progress bar follows it, then two uPlot
   plots (multiplications counted and slide 56's lines; measured time per call) and a table for
   n = 6 with the linear fit of the recursive Newton–Euler counts (found from the rows).
2. **ABA**: D_i, P_i, β_i of :func:`app.dynamics.aba_trace` for one link, and θ̈ by the ABA
   beside θ̈ = M⁻¹(τ − Cθ̇ − Fθ̇ − G).
3. **Operadores espaciais / Spatial operators**: the four identities of slides 58–60 from the
   stacked operators beside the engine's direct values.
4. **Espaço operacional / Operational space**: M̄, C̄ẋ, Ḡ, f = J⁻ᵀτ, κ(J) and the push
   experiment ẍ = M̄⁻¹f (arm at rest, gravity compensated) against J θ̈ of forward dynamics.

:meth:`AnalysisPanels.refresh` never raises: an engine ``ValueError`` becomes a short message in
the folder (the tab's language); the last numbers are kept in attributes (``last_*``) so tests
can check them by an independent route.
"""

from __future__ import annotations

import dataclasses
import html
import logging
import threading
import time
from typing import Any

import numpy as np

from app.dynamics import (
    aba_trace,
    coriolis_matrix,
    ee_jacobian,
    forward_dynamics,
    gravity_vector,
    mass_matrix,
)
from app.dynamics.operational import operational_space
from app.dynamics.spatial_operators import spatial_operators
from app.i18n import t
from app.lab import actions
from app.lab.panels import STYLE, fmt, matrix_table

from .context import error_text

log = logging.getLogger(__name__)

N_VALUES = tuple(range(1, 13))
COST_TIMEOUT = 30.0
"""s one n of the sweep may take in a worker (it takes ~0.1 s; a stuck one is stopped)."""
COST_WAIT = 120.0
"""s a sweep waits in line for the shared pool (other tabs counting) before it gives up."""
SLIDE_N6 = {"rnea_mul": 852, "rnea_add": 738, "lagrange_mul": 66271, "lagrange_add": 51548}
"""Slide 56's operation counts at n = 6."""

DEFAULT_PUSH = (5.0, 0.0, 0.0)


# ---------------------------------------------------------------------------------- helpers


def _kind(model) -> str:
    return "revolute" if all(jt == "revolute" for jt in model.joint_type) else "mixed"


def _div(text: str, cls: str = "dl-n", style: str = "") -> str:
    s = f' style="{style}"' if style else ""
    return f'<div class="{cls}"{s}>{html.escape(text)}</div>'


def _block(title: str, body: str, note: str = "") -> str:
    return (
        f'<div style="margin-bottom:6px"><div class="dl-h">{html.escape(title)}</div>{body}'
        + (_div(note) if note else "")
        + "</div>"
    )


def _wrap(parts: list[str]) -> str:
    return STYLE + '<div style="font-size:0.8rem">' + "".join(parts) + "</div>"


def _message(text: str, error: bool = True) -> str:
    colour = "#a00" if error else "#555"
    return _wrap([_div(text, "dl-n", f"color:{colour}")])


def _max_abs(a, b) -> float:
    d = np.abs(np.asarray(a, float) - np.asarray(b, float))
    return float(np.max(d)) if d.size else 0.0


def constant_difference(values, order: int) -> int | None:
    """The ``order``-th difference of integer ``values`` if it is constant, else None."""
    d = np.diff(np.asarray(values, dtype=np.int64), order)
    if d.size == 0 or not np.all(d == d[0]):
        return None
    return int(d[0])


def linear_fit(ns, values) -> tuple[int, int] | None:
    """(a, b) with values = a n + b exactly, from constant first differences (n step 1)."""
    ns = list(ns)
    if len(ns) < 2 or any(b - a != 1 for a, b in zip(ns, ns[1:], strict=False)):
        return None
    a = constant_difference(values, 1)
    if a is None:
        return None
    return a, int(values[0]) - a * ns[0]


@dataclasses.dataclass
class Handles:
    """The GUI handles of the four folders (rebuilt with the panel)."""

    cost_button: Any = None
    cost_progress: Any = None
    cost_status: Any = None
    plot_mul: Any = None
    plot_time: Any = None
    cost_table: Any = None
    aba_link: Any = None
    aba: Any = None
    spatial: Any = None
    push_force: Any = None
    push_moment: Any = None
    ops: Any = None


class AnalysisPanels:
    """The four folders of the "Recursão / Recursion" tab (see the module docstring).

    Attributes read by tests:
        cost_rows: the last sweep's rows (list of dicts, see :func:`app.dynamics.opcount.sweep`).
        cost_seconds: that sweep's wall time (s). cost_progress: last progress value (0–100).
        cost_thread: the running (or last) sweep thread.
        last_aba_qdd, last_mm_qdd, last_aba_diff: θ̈ by the ABA, by M⁻¹(…), max |difference|.
        last_aba_trace: the :class:`~app.dynamics.AbaTrace`.
        last_ops_residuals: {"M", "Cqd", "G", "JT"} max |operators − direct|.
        last_ops: the :class:`~app.dynamics.operational.OperationalSpace` (None if refused).
        last_push: {"f", "xdd_task", "xdd_joint", "qdd", "diff"} of the push experiment.
        last_errors: folder → message of the last refusal ("" when fine).
    """

    def __init__(self, ctx):
        self.ctx = ctx
        self.h = Handles()
        self.lang = getattr(ctx, "lang", "pt")
        self.cost_rows: list[dict] | None = None
        self.cost_seconds: float | None = None
        self.cost_progress = 0.0
        self.cost_error = ""
        self.cost_thread: threading.Thread | None = None
        self._cost_lock = threading.Lock()
        self._cost_running = False
        self.aba_link: int | None = None  # None: the last link
        self.push = np.array(DEFAULT_PUSH + (0.0, 0.0, 0.0))  # [F; T] or (F1, F2, T, …)
        self._state: tuple | None = None
        self.last_aba_trace = None
        self.last_aba_qdd: np.ndarray | None = None
        self.last_mm_qdd: np.ndarray | None = None
        self.last_aba_diff: float | None = None
        self.last_ops_residuals: dict[str, float] = {}
        self.last_ops = None
        self.last_push: dict[str, Any] = {}
        self.last_errors: dict[str, str] = {"aba": "", "spatial": "", "ops": ""}
        self.refusals: dict[str, Exception] = {}  # folder → the engine's last refusal
        self.last_refresh_seconds: float | None = None
        self._G: np.ndarray | None = None
        self._spatial: tuple | None = None
        self._spatial_key: tuple | None = None  # (model id, θ, θ̇) of the operators shown
        self._spatial_cache: tuple | None = None  # ((key, lang), HTML)
        self._f_tau: np.ndarray | None = None

    # ================================================================ building
    @property
    def _lang(self) -> str:
        return getattr(self.ctx, "lang", self.lang)

    def build(self, gui, lang: str) -> None:
        """Add the four folders to the current container (call inside ``with tab:``)."""
        self.lang = lang
        self.h = h = Handles()
        guarded = self.ctx.guard
        model = self._model()

        with gui.add_folder(t("folder_cost", lang)):
            gui.add_markdown(f"<small>{html.escape(t('cost_intro', lang))}</small>")
            h.cost_button = gui.add_button(
                t("cost_button", lang), hint=t("cost_hint", lang), disabled=self._cost_running
            )
            h.cost_button.on_click(lambda _event: self.start_cost())
            h.cost_progress = gui.add_progress_bar(
                float(self.cost_progress), animated=self._cost_running
            )
            h.cost_status = gui.add_markdown(self._cost_status_text())
            h.plot_mul, h.plot_time = self._add_cost_plots(gui, lang)
            h.cost_table = gui.add_html(self._cost_table_html(lang))

        with gui.add_folder(t("folder_aba", lang)):
            gui.add_markdown(f"<small>{html.escape(t('aba_intro', lang))}</small>")
            options = self._link_options(model)
            h.aba_link = gui.add_dropdown(
                t("aba_link", lang), options, initial_value=options[self._link_index(model)]
            )
            h.aba_link.on_update(guarded(self._on_link))
            h.aba = gui.add_html(self._aba_html() if self.last_aba_trace is not None else "")

        with gui.add_folder(t("folder_spatial", lang)):
            h.spatial = gui.add_html("")

        with gui.add_folder(t("folder_ops", lang)):
            m = 6 if model is None or model.n == 6 else 3
            if m == 6:
                h.push_force = gui.add_vector3(
                    t("push_force", lang),
                    tuple(float(x) for x in self.push[:3]),
                    step=0.1,
                    hint=t("push_hint", lang),
                )
                h.push_moment = gui.add_vector3(
                    t("push_moment", lang),
                    tuple(float(x) for x in self.push[3:6]),
                    step=0.1,
                    hint=t("push_hint", lang),
                )
                h.push_moment.on_update(guarded(self._on_push))
            else:
                h.push_force = gui.add_vector3(
                    t("push_planar", lang),
                    tuple(float(x) for x in self.push[:3]),
                    step=0.1,
                    hint=t("push_hint", lang),
                )
            h.push_force.on_update(guarded(self._on_push))
            h.ops = gui.add_html("")
        if self._state is not None:
            self._render_all()

    def _model(self):
        state = getattr(self.ctx, "state", None)
        return None if state is None else state().model()

    def _closed(self) -> bool:
        closed = getattr(self.ctx, "closed", None)
        return bool(closed()) if closed is not None else False

    def _link_options(self, model) -> list[str]:
        if model is None:
            return ["1"]
        return [f"{i + 1}: {name}" for i, name in enumerate(model.link_names)]

    def _link_index(self, model) -> int:
        n = 1 if model is None else model.n
        i = n - 1 if self.aba_link is None else self.aba_link
        return min(max(i, 0), n - 1)

    # ================================================================ refreshing
    def refresh(self, model, q, qd, tau, f_ext=None) -> None:
        """Recompute the ABA, spatial and operational folders at (θ, θ̇, τ, f_ext); never raises."""
        t0 = time.perf_counter()
        try:
            q = np.array(q, dtype=float)
            qd = np.array(qd, dtype=float)
            tau = np.array(tau, dtype=float)
            f_ext = None if f_ext is None else np.array(f_ext, dtype=float)
            if self._state is not None and self._state[0] is not model:
                self._spatial_key = None
            self._state = (model, q, qd, tau, f_ext)
            self._compute_aba()
            self._compute_spatial()
            self._compute_ops()
            self._render_all()
        except Exception:
            log.exception("analysis panels: refresh failed")
            for handle in (self.h.aba, self.h.spatial, self.h.ops):
                self._set(handle, _message(t("analysis_internal_error", self._lang)))
        self.last_refresh_seconds = time.perf_counter() - t0

    def _refused(self, folder: str, e: Exception) -> None:
        self.last_errors[folder] = str(e)
        self.refusals[folder] = e

    def _compute_aba(self) -> None:
        model, q, qd, tau, f_ext = self._state
        self.last_errors["aba"] = ""
        try:
            tr = aba_trace(model, q, qd, tau, f_ext)
            mm = forward_dynamics(model, q, qd, tau, f_ext, method="mass_matrix")
        except ValueError as e:
            self.last_aba_trace = None
            self.last_aba_qdd = self.last_mm_qdd = self.last_aba_diff = None
            return self._refused("aba", e)
        self.last_aba_trace = tr
        self.last_aba_qdd = np.asarray(tr.qdd, float)
        self.last_mm_qdd = np.asarray(mm, float)
        self.last_aba_diff = _max_abs(self.last_aba_qdd, self.last_mm_qdd)

    def _compute_spatial(self) -> None:
        model, q, qd, _, _ = self._state
        key = (id(model), q.tobytes(), qd.tobytes())
        if key == self._spatial_key:  # the same state: the operators are already shown
            return
        self._spatial_key = key
        self.last_errors["spatial"] = ""
        self._G = None
        try:
            so = spatial_operators(model, q, qd)
            G = gravity_vector(model, q)
            self._G = G
            pairs = {
                "M": (so.mass_matrix(), mass_matrix(model, q)),
                "Cqd": (so.coriolis_times_qd(), coriolis_matrix(model, q, qd) @ qd),
                "G": (so.gravity(), G),
                "JT": (so.jacobian_transpose(), ee_jacobian(model, q).T),
            }
        except ValueError as e:
            self._spatial = None
            self.last_ops_residuals = {}
            return self._refused("spatial", e)
        self._spatial = (so, pairs)
        self.last_ops_residuals = {k: _max_abs(a, b) for k, (a, b) in pairs.items()}

    def _compute_ops(self) -> None:
        model, q, qd, tau, _ = self._state
        self.last_errors["ops"] = ""
        self.last_push = {}
        task = "full" if model.n == 6 else "planar"
        try:
            ops = operational_space(model, q, qd, task)
            f_tau = ops.force(tau)
        except ValueError as e:
            self.last_ops = None
            return self._refused("ops", e)
        self.last_ops = ops
        self._f_tau = f_tau
        self._compute_push()

    def _compute_push(self) -> None:
        ops = self.last_ops
        if ops is None:
            return
        model, q, _, _, _ = self._state
        m = ops.J.shape[0]
        f = np.zeros(m)
        k = min(m, self.push.size)
        f[:k] = self.push[:k]
        self.last_push = {"f": f}
        if not np.isfinite(f).all():
            self.last_push["error"] = t("push_bad", self._lang)
            return
        try:
            G = self._G if self._G is not None else gravity_vector(model, q)
            xdd_task = np.linalg.solve(ops.M_bar, f)
            qdd = forward_dynamics(model, q, np.zeros(model.n), G + ops.J.T @ f)
        except (ValueError, np.linalg.LinAlgError) as e:
            self.last_push["error"] = t("unavailable", self._lang, reason=str(e))
            return
        xdd_joint = ops.J @ np.asarray(qdd, float)  # θ̇ = 0: J̇θ̇ = 0
        self.last_push.update(
            xdd_task=xdd_task, xdd_joint=xdd_joint, qdd=qdd, diff=_max_abs(xdd_task, xdd_joint)
        )

    # ---------------------------------------------------------------- HTML
    def _set(self, handle, content: str) -> None:
        if handle is not None and handle.content != content:
            handle.content = content

    def _render_all(self) -> None:
        self._render_aba_options()
        self._set(self.h.aba, self._aba_html())
        cache_key = (self._spatial_key, self._lang)
        if self._spatial_cache is None or self._spatial_cache[0] != cache_key:
            self._spatial_cache = (cache_key, self._spatial_html())
        self._set(self.h.spatial, self._spatial_cache[1])
        self._set(self.h.ops, self._ops_html())

    def _render_aba_options(self) -> None:
        model = self._state[0]
        handle = self.h.aba_link
        if handle is None:
            return
        options = self._link_options(model)
        if tuple(handle.options) != tuple(options):
            handle.options = options
            handle.value = options[self._link_index(model)]

    def _unavailable(self, folder: str, key: str = "unavailable") -> str:
        lang = self._lang
        return _message(t(key, lang, reason=error_text(self.refusals[folder], lang)))

    def _aba_html(self) -> str:
        if self._state is None:
            return _message(t("no_state", self._lang), error=False)
        if self.last_errors["aba"]:
            return self._unavailable("aba")
        lang, model, tr = self._lang, self._state[0], self.last_aba_trace
        kind = _kind(model)
        i = self._link_index(model)
        link = model.link_names[i]
        qdd_unit = t(f"unit_qdd_{kind}", lang)
        both = np.vstack([self.last_aba_qdd, self.last_mm_qdd])
        parts = [
            _block(t("aba_D", lang, unit=t(f"unit_M_{kind}", lang)), matrix_table(tr.D, "D")),
            _block(t("aba_P", lang, i=i + 1, link=link), matrix_table(tr.P[i], "P")),
            _block(t("aba_beta", lang, i=i + 1, link=link), matrix_table(tr.beta[i], "beta")),
            _block(
                t("aba_qdd", lang, unit=qdd_unit),
                matrix_table(both, "qdd", colour=False),
                t("aba_diff", lang, diff=fmt(self.last_aba_diff), unit=qdd_unit),
            ),
        ]
        return _wrap(parts)

    def _spatial_html(self) -> str:
        lang = self._lang
        if self._state is None:
            return _message(t("no_state", lang), error=False)
        if self.last_errors["spatial"]:
            return self._unavailable("spatial")
        model = self._state[0]
        so, pairs = self._spatial
        kind = _kind(model)
        units = {
            "M": t(f"unit_M_{kind}", lang),
            "Cqd": t(f"unit_tau_{kind}", lang),
            "G": t(f"unit_tau_{kind}", lang),
        }
        parts = [_div(t("spatial_intro", lang))]
        for key, (left, right) in pairs.items():
            title = t(f"id_{key}", lang, **({"unit": units[key]} if key in units else {}))
            if left.ndim == 1:
                body = matrix_table(np.vstack([left, right]), key, colour=False)
            else:
                body = (
                    '<div style="display:flex;gap:6px;flex-wrap:wrap">'
                    f"<div>{_div(t('id_left', lang))}{matrix_table(left, key + '_ops')}</div>"
                    f"<div>{_div(t('id_right', lang))}{matrix_table(right, key)}</div></div>"
                )
            parts.append(
                _block(title, body, t("id_diff", lang, diff=fmt(self.last_ops_residuals[key])))
            )
        n, rows = model.n, 6 * model.n
        if n <= 3:
            parts.append(_block(t("spatial_phi", lang, rows=rows), matrix_table(so.Phi, "Phi")))
            parts.append(_block(t("spatial_H", lang, rows=rows, n=n), matrix_table(so.H, "H")))
            parts.append(_block(t("spatial_Mbig", lang, rows=rows), matrix_table(so.M, "Mbig")))
        else:
            parts.append(_div(t("spatial_big", lang, rows=rows, n=n)))
        return _wrap(parts)

    def _ops_html(self) -> str:
        lang = self._lang
        if self._state is None:
            return _message(t("no_state", lang), error=False)
        if self.last_errors["ops"]:
            return self._unavailable("ops", "ops_unavailable")
        ops = self.last_ops
        task = t("task_full" if ops.task.name == "full" else "task_planar", lang)
        parts = [
            _div(t("ops_intro", lang, task=task)),
            _div(t("ops_cond", lang, cond=fmt(ops.cond))),
        ]
        if ops.near_singular:
            warning = t("ops_singular", lang, cond=fmt(ops.cond), limit=fmt(ops.near_singular_cond))
            parts.append(_div(warning, "dl-h", "color:#a00"))
        parts += [
            _block(t("ops_Mbar", lang), matrix_table(ops.M_bar, "M_bar")),
            _block(t("ops_Cbar", lang), matrix_table(ops.C_bar_xd, "C_bar_xd")),
            _block(t("ops_Fbar", lang), matrix_table(ops.F_bar_xd, "F_bar_xd")),
            _block(t("ops_Gbar", lang), matrix_table(ops.G_bar, "G_bar")),
            _block(t("ops_f", lang), matrix_table(self._f_tau, "f_tau")),
        ]
        push = self.last_push
        f_text = "[" + ", ".join(fmt(x) for x in push.get("f", [])) + "]"
        title = t("push_title", lang, f=f_text)
        if "error" in push:
            parts.append(_block(title, _div(push["error"], "dl-n", "color:#a00")))
        elif "xdd_task" in push:
            both = np.vstack([push["xdd_task"], push["xdd_joint"]])
            parts.append(
                _block(
                    title,
                    _div(t("push_rows", lang)) + matrix_table(both, "xdd", colour=False),
                    t("push_diff", lang, diff=fmt(push["diff"])),
                )
            )
        return _wrap(parts)

    # ---------------------------------------------------------------- callbacks
    def _on_link(self) -> None:
        h, model = self.h, self._model()
        if self._state is not None:
            model = self._state[0]
        options = self._link_options(model)
        if h.aba_link is None or h.aba_link.value not in options:
            return
        i = options.index(h.aba_link.value)
        self.aba_link = None if model is None or i == model.n - 1 else i
        if self._state is not None:
            self._set(h.aba, self._aba_html())

    def _on_push(self) -> None:
        h = self.h
        values = list(h.push_force.value)
        if h.push_moment is not None:
            values += list(h.push_moment.value)
        push = np.array(self.push, dtype=float)
        push[: len(values)] = np.array(values, dtype=float)
        self.push = push
        if self._state is not None and self.last_ops is not None:
            self._compute_push()
            self._set(h.ops, self._ops_html())

    # ================================================================ cost sweep
    def start_cost(self) -> bool:
        """Start the operation-count sweep in a thread; False (nothing done) if one runs."""
        with self._cost_lock:
            if self._cost_running or self._closed():
                return False
            self._cost_running = True
        self.cost_error = ""
        self.cost_progress = 0.0
        h = self.h
        self._handle_set(h.cost_button, "disabled", True)
        self._handle_set(h.cost_progress, "value", 0.0)
        self._handle_set(h.cost_progress, "animated", True)
        self._handle_set(h.cost_status, "content", self._cost_status_text())
        self.cost_thread = threading.Thread(target=self._run_cost, daemon=True, name="opcount")
        self.cost_thread.start()
        return True

    @staticmethod
    def _handle_set(handle, attr: str, value) -> None:
        if handle is None:
            return
        try:
            setattr(handle, attr, value)
        except Exception:  # a handle of a panel rebuilt or a tab gone meanwhile
            log.debug("analysis panels: %s not set", attr)

    def _on_progress(self, fraction: float) -> None:
        self.cost_progress = round(100.0 * min(max(float(fraction), 0.0), 1.0), 1)
        self._handle_set(self.h.cost_progress, "value", self.cost_progress)
        self._handle_set(self.h.cost_status, "content", self._cost_status_text())

    def _run_cost(self) -> None:
        """The sweep, one n at a time in the shared pool of worker processes (never in this
        process: ten tabs counting at once must not slow the class); this thread only waits
        and moves the progress bar."""
        from app.dynamics.opcount import sweep
        from app.jobs import BusyError, JobTimeoutError

        rows, error = [], ""
        t0 = time.perf_counter()
        owner = ("tab", getattr(self.ctx, "key", id(self)))
        try:
            for k, n in enumerate(N_VALUES):
                if self._closed():
                    rows = None
                    break
                rows += self._in_line(owner, sweep, [n])
                self._on_progress((k + 1) / len(N_VALUES))
        except (BusyError, JobTimeoutError) as e:
            rows, error = None, e.text(self._lang)
        except Exception as e:  # never out of the thread
            log.exception("analysis panels: opcount sweep failed")
            rows, error = None, str(e) or type(e).__name__
        seconds = time.perf_counter() - t0
        lock = getattr(self.ctx, "lock", None) or threading.RLock()
        with lock:
            if rows is not None:
                self.cost_rows, self.cost_seconds = rows, seconds
                self.cost_progress = 100.0
            self.cost_error = error
            with self._cost_lock:
                self._cost_running = False
            if self._closed():
                return
            h, lang = self.h, self._lang
            self._handle_set(h.cost_progress, "value", self.cost_progress)
            self._handle_set(h.cost_progress, "animated", False)
            self._handle_set(h.cost_status, "content", self._cost_status_text())
            if rows is not None:
                mul, tim = self._cost_plot_data()
                self._handle_set(h.plot_mul, "data", mul)
                self._handle_set(h.plot_time, "data", tim)
                self._handle_set(h.cost_table, "content", self._cost_table_html(lang))
            self._handle_set(h.cost_button, "disabled", False)

    def _in_line(self, owner, fn, *args):
        """Run one job in the shared pool, waiting in line (up to :data:`COST_WAIT` s) while
        the pool's queue is full: other tabs are counting too."""
        from app.jobs import BusyError, shared_pool

        deadline = time.monotonic() + COST_WAIT
        while True:
            try:
                return shared_pool().run(owner, fn, *args, timeout=COST_TIMEOUT)
            except BusyError as e:
                if e.reason != "queue" or time.monotonic() > deadline:
                    raise
                if self._closed():
                    raise
                time.sleep(0.25)

    @property
    def cost_running(self) -> bool:
        return self._cost_running

    def _cost_status_text(self) -> str:
        lang = self._lang
        if self._cost_running:
            return t("cost_running", lang, percent=f"{self.cost_progress:.0f}")
        if self.cost_error:
            return t("cost_failed", lang, reason=self.cost_error)
        if self.cost_rows is not None:
            return t("cost_done", lang, seconds=f"{self.cost_seconds:.2f}")
        return t("cost_idle", lang)

    def _cost_plot_data(self) -> tuple[tuple, tuple]:
        n = np.array(N_VALUES, dtype=float)
        nan = np.full(n.shape, np.nan)
        slide_ne = 150.0 * n - 48.0
        slide_lg = np.where(n == 6, float(SLIDE_N6["lagrange_mul"]), np.nan)
        rows = {r["n"]: r for r in self.cost_rows or []}

        def col(key, scale=1.0):
            return np.array([rows[k][key] * scale if k in rows else np.nan for k in N_VALUES])

        if not rows:
            return (n, nan, nan, slide_ne, slide_lg), (n, nan, nan, nan, nan)
        mul = (n, col("rnea_mul"), col("lagrange_mul"), slide_ne, slide_lg)
        us = 1e6
        tim = (
            n,
            col("t_rnea", us),
            col("t_lagrange", us),
            col("t_aba", us),
            col("t_mass_matrix_forward", us),
        )
        return mul, tim

    def _add_cost_plots(self, gui, lang: str):
        mul, tim = self._cost_plot_data()
        x = {"label": "n"}
        line = {"width": 1.5}
        mul_series = (
            x,
            {"label": t("series_rnea_mul", lang), "stroke": "#3373cc", **line},
            {"label": t("series_lagrange_mul", lang), "stroke": "#c83c3c", **line},
            {"label": t("series_slide_ne", lang), "stroke": "#3373cc", "dash": (6, 4), **line},
            {
                "label": t("series_slide_lagrange", lang),
                "stroke": "#c83c3c",
                "width": 0,
                "points": {"show": True, "size": 9, "fill": "#c83c3c"},
            },
        )
        time_series = (
            x,
            {"label": t("series_t_rnea", lang), "stroke": "#3373cc", **line},
            {"label": t("series_t_lagrange", lang), "stroke": "#c83c3c", **line},
            {"label": t("series_t_aba", lang), "stroke": "#3ca05a", **line},
            {"label": t("series_t_mm", lang), "stroke": "#f28c26", **line},
        )
        scales = {"x": {"time": False}, "y": {"distr": 3, "log": 10}}
        plot_mul = gui.add_uplot(
            data=mul, series=mul_series, title=t("plot_mul", lang), scales=scales, aspect=1.4
        )
        plot_time = gui.add_uplot(
            data=tim, series=time_series, title=t("plot_time", lang), scales=scales, aspect=1.4
        )
        return plot_mul, plot_time

    def _cost_table_html(self, lang: str) -> str:
        rows = self.cost_rows
        if not rows:
            return ""
        by_n = {r["n"]: r for r in rows}
        parts = []
        if 6 in by_n:
            r6 = by_n[6]
            head = (
                f"<tr><th></th><th>{html.escape(t('cost_col_here', lang))}</th>"
                f"<th>{html.escape(t('cost_col_slide', lang))}</th></tr>"
            )
            body = [head]
            for key in ("rnea_mul", "rnea_add", "lagrange_mul", "lagrange_add"):
                body.append(
                    f'<tr><th style="text-align:left;font-family:sans-serif">'
                    f"{html.escape(t('cost_row_' + key, lang))}</th>"
                    f'<td data-m="n6" data-ij="{key},here" data-v="{r6[key]}">{r6[key]:,}</td>'
                    f'<td data-m="n6" data-ij="{key},slide" data-v="{SLIDE_N6[key]}">'
                    f"{SLIDE_N6[key]:,}</td></tr>"
                )
            table = f'<table class="dl-t">{"".join(body)}</table>'
            times = t(
                "cost_time_n6",
                lang,
                rnea=fmt(r6["t_rnea"] * 1e6),
                lagrange=fmt(r6["t_lagrange"] * 1e6),
                aba=fmt(r6["t_aba"] * 1e6),
                mm=fmt(r6["t_mass_matrix_forward"] * 1e6),
            )
            parts.append(_block(t("cost_table_title", lang), table, times))
        ns = [r["n"] for r in rows]
        for key in ("rnea_mul", "rnea_add"):
            what = t("what_" + key, lang)
            fit = linear_fit(ns, [r[key] for r in rows])
            if fit is None:
                parts.append(_div(t("cost_fit_none", lang, what=what)))
            else:
                a, b = fit
                sign = "+" if b >= 0 else "−"
                parts.append(_div(t("cost_fit_linear", lang, what=what, a=a, sign=sign, b=abs(b))))
        for key in ("lagrange_mul", "lagrange_add"):
            what = t("what_" + key, lang)
            d = constant_difference([r[key] for r in rows], 4) if len(rows) > 4 else None
            if d is None:
                parts.append(_div(t("cost_fit_none", lang, what=what)))
            else:
                parts.append(_div(t("cost_fit_quartic", lang, what=what, d=d, lead=fmt(d / 24))))
        parts.append(_div(t("cost_note", lang)))
        return _wrap(parts)

    # ---------------------------------------------------------------- fits (tests read)
    def cost_fits(self) -> dict[str, Any]:
        """The fits found from :attr:`cost_rows`: linear (a, b) for RNEA, 4th difference for
        Lagrange (None where the differences are not constant)."""
        rows = self.cost_rows or []
        ns = [r["n"] for r in rows]
        out: dict[str, Any] = {}
        for key in ("rnea_mul", "rnea_add"):
            out[key] = linear_fit(ns, [r[key] for r in rows])
        for key in ("lagrange_mul", "lagrange_add"):
            vals = [r[key] for r in rows]
            out[key] = constant_difference(vals, 4) if len(vals) > 4 else None
        return out


class LiveToggle:
    """The Recursion tab's "follow the simulation" checkbox (the state's ``analysis_live``)."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.handle = None

    def build(self, gui) -> None:
        state, lang = self.ctx.state(), self.ctx.lang
        self.handle = gui.add_checkbox(
            t("analysis_live", lang), state.panels.analysis_live, hint=t("analysis_live_hint", lang)
        )
        self.handle.on_update(
            self.ctx.guard(
                lambda: self.ctx.dispatch(actions.set_panels, analysis_live=bool(self.handle.value))
            )
        )

    def show(self, state, changed) -> None:
        if self.handle is not None and self.handle.value != state.panels.analysis_live:
            self.handle.value = state.panels.analysis_live
