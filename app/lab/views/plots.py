"""The Plots tab: θ (and θ_d), energies, powers, passivity, tracking error, a closed chain's
constraint wrench and |φ|, and the energy drift of the run."""

from __future__ import annotations

import numpy as np

from app.i18n import t
from app.lab.panels import fmt
from app.lab.scene import plot_arrays, set_plot_data
from app.lab.trace import PLOT_POINTS, WINDOW_SECONDS

from .context import LANG, PANELS, RUN, SETTINGS, Context

COLOURS = ("#3373cc", "#f28c26", "#3ca05a", "#aa50aa", "#c83c3c", "#6b6b6b", "#1aa3a3")
SERIES = {
    "plot_energy": (("series_K", "#3373cc"), ("series_P", "#3ca05a"), ("series_E", "#222")),
    "plot_power": (
        ("series_power", "#c83c3c"),
        ("series_power_friction", "#f28c26"),
        ("series_dEdt", "#3373cc"),
    ),
    "plot_passivity": (("series_qdNqd", "#3373cc"), ("series_xNx", "#c83c3c")),
    "plot_constraint": (
        ("series_fT_x", "#3373cc"),
        ("series_fT_y", "#3ca05a"),
        ("series_tau_T", "#c83c3c"),
    ),
    "plot_phi": (("series_phi", "#aa50aa"),),
}
PLOTS = (
    "plot_theta", "plot_energy", "plot_power", "plot_passivity", "plot_tracking",
    "plot_constraint", "plot_phi",
)  # fmt: skip


class PlotsView:
    """The live plots (in the left panel's Plots tab)."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.tab = None
        self.handles: dict = {}
        self.stale: set[str] = set()  # plots not sent while the page hid them
        self.sent = 0  # updates that sent at least one plot (benchmarks count them)
        self.drift = self.passivity_note = None
        self.reference = False  # θ's plot shows θ_d

    def __getattr__(self, name):  # plot_theta … as attributes
        if name.startswith("plot_"):
            return self.__dict__.get("handles", {}).get(name)
        raise AttributeError(name)

    # ---------------------------------------------------------------- data
    def plot_data(self, points: int | None = None) -> dict[str, tuple[np.ndarray, ...]]:
        """The plots' arrays: every sample, or at most about ``points`` of them (every k-th
        sample of the window, always with the newest: :meth:`Trace.view`)."""
        state = self.ctx.state()
        view, form = self.ctx.run.trace.view(points), state.panels.c_form
        time_s = view["t"]
        theta = tuple(view["theta"])
        if state.settings.has_reference:
            theta += tuple(view["theta_ref"])
        return {
            "plot_theta": (time_s, *theta),
            "plot_energy": (time_s, view["K"], view["P"], view["E"]),
            "plot_power": (time_s, view["power"], view["power_f"], view["dEdt"]),
            "plot_passivity": (time_s, view[f"qdNqd_{form}"], view[f"xNx_{form}"]),
            "plot_tracking": (time_s, *(view["theta_ref"] - view["theta"])),
            "plot_constraint": (time_s, view["fT_x"], view["fT_y"], view["fT_theta"]),
            # log scale: |φ| at rounding level is drawn at 1e-16
            "plot_phi": (time_s, np.maximum(view["phi"], 1e-16)),
        }

    def update(self, names=None) -> None:
        """Send the plots' data (at most :data:`PLOT_POINTS` points per series): the plots the
        page shows (``ctx.seen``), or only those of ``names`` it shows; a plot out of view is
        sent when it comes into view (:meth:`refresh`)."""
        if not self.handles or self.ctx.run.trace is None:
            return
        reference = self.ctx.state().settings.has_reference
        quiet = () if reference else ("plot_tracking",)  # NaN: not sent
        due = []
        for name, handle in self.handles.items():
            if handle is None or name in quiet or (names is not None and name not in names):
                continue
            if self.ctx.seen(name):
                due.append(name)
            else:
                self.stale.add(name)
        if not due:
            return
        data = self.plot_data(PLOT_POINTS)
        self.sent += 1
        for name in due:
            self.stale.discard(name)
            set_plot_data(self.handles[name], data[name])

    def refresh(self, names) -> None:
        """Send the plots among ``names`` that were not sent while out of view."""
        if self.stale & set(names):
            self.update(self.stale & set(names))

    def titles(self) -> dict[str, str]:
        """The plots' titles (as the page shows them) → their names."""
        lang = self.ctx.lang
        return {t(name, lang): name for name in self.handles}

    def drift_text(self) -> str:
        lang, trace = self.ctx.lang, self.ctx.run.trace
        drift = None if trace is None else trace.drift()
        if drift is None:
            return t("drift_none", lang)
        t0, d, biggest = drift
        return t("drift", lang, t0=f"{t0:.3f}", drift=fmt(d), max=fmt(biggest))

    def show_drift(self) -> None:
        if self.drift is not None:
            text = self.drift_text()
            if self.drift.content != text:
                self.drift.content = text

    # ---------------------------------------------------------------- building
    def _series(self, name: str) -> tuple[dict, ...]:
        state = self.ctx.state()
        lang, n = state.lang, state.n
        x = {"label": "t [s]"}
        if name == "plot_tracking":
            labels = (t("series_tracking", lang, i=i + 1) for i in range(n))
            return (x, *({"label": k, "stroke": COLOURS[i % 7]} for i, k in enumerate(labels)))
        if name == "plot_theta":
            out = [x]
            for i in range(n):
                out.append({"label": t("series_theta", lang, i=i + 1), "stroke": COLOURS[i % 7]})
            if state.settings.has_reference:
                for i in range(n):
                    label = t("series_theta_ref", lang, i=i + 1)
                    out.append({"label": label, "stroke": COLOURS[i % 7], "dash": (6, 4)})
            return tuple(out)
        return (x, *({"label": t(k, lang), "stroke": c, "width": 1.5} for k, c in SERIES[name]))

    def _add_plot(self, gui, name: str, order: float | None = None):
        y = {"auto": True, "distr": 3} if name == "plot_phi" else {"auto": True}
        return gui.add_uplot(
            data=plot_arrays(self.plot_data()[name]),
            series=self._series(name),
            title=t(name, self.ctx.lang),
            scales={"x": {"time": False}, "y": y},
            aspect=1.6,
            order=order,
        )

    def _passivity_note(self) -> str:
        state = self.ctx.state()
        form = t(f"form_{state.panels.c_form}", state.lang)
        return f"<small>{t('passivity_note', state.lang, form=form)}</small>"

    def build(self, gui, tab) -> None:
        """The live plots, in ``tab`` (the left panel's Plots tab)."""
        self.tab, lang, h = tab, self.ctx.lang, {}
        self.handles, self.stale = h, set()
        self.reference = self.ctx.state().settings.has_reference
        with tab:
            gui.add_markdown(
                f"<small>{t('plots_intro', lang, window=f'{WINDOW_SECONDS:g}')}</small>"
            )
            h["plot_theta"] = self._add_plot(gui, "plot_theta")
            h["plot_energy"] = self._add_plot(gui, "plot_energy")
            self.drift = gui.add_markdown(self.drift_text())
            gui.add_markdown(f"<small>{t('energy_note', lang)}</small>")
            h["plot_power"] = self._add_plot(gui, "plot_power")
            gui.add_markdown(f"<small>{t('power_note', lang)}</small>")
            h["plot_passivity"] = self._add_plot(gui, "plot_passivity")
            self.passivity_note = gui.add_markdown(self._passivity_note())
            h["plot_tracking"] = self._add_plot(gui, "plot_tracking")
            gui.add_markdown(f"<small>{t('tracking_note', lang)}</small>")
            if self.ctx.run.closed_spec is not None:
                h["plot_constraint"] = self._add_plot(gui, "plot_constraint")
                gui.add_markdown(f"<small>{t('constraint_note', lang)}</small>")
                h["plot_phi"] = self._add_plot(gui, "plot_phi")
                gui.add_markdown(f"<small>{t('phi_note', lang)}</small>")

    def _rebuild_theta_plot(self) -> None:
        """θ's plot with or without the reference θ_d (a controller with one, or not)."""
        handle = self.handles.get("plot_theta")
        if handle is None or self.tab is None:
            return
        if len(handle.series) == len(self._series("plot_theta")):
            return
        order = handle.order
        handle.remove()
        with self.tab:
            self.handles["plot_theta"] = self._add_plot(self.ctx.gui, "plot_theta", order=order)

    # ---------------------------------------------------------------- showing
    def show(self, state, changed) -> None:
        if not self.handles:
            return
        if SETTINGS in changed:
            self._rebuild_theta_plot()
            if not state.settings.has_reference and self.handles.get("plot_tracking"):
                set_plot_data(
                    self.handles["plot_tracking"], self.plot_data(PLOT_POINTS)["plot_tracking"]
                )
        if PANELS in changed or LANG in changed:
            self.update()
            if self.passivity_note is not None:
                self.passivity_note.content = self._passivity_note()
        if RUN in changed:
            self.update()
            self.show_drift()
