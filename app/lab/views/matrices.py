"""The Matrices tab: M(θ) with its eigenvalues and condition number, C(θ, θ̇) in the chosen
form, G(θ), N = Ṁ − 2C, and the split of τ into its parts."""

from __future__ import annotations

import numpy as np

from app.i18n import t
from app.lab import actions
from app.lab.panels import (
    LiveMatrices,
    live_matrices,
    matrices_from_values,
    matrices_html,
    torque_split_html,
)
from app.lab.seen import marker
from app.lab.state import C_FORMS

from .context import LANG, MODEL, PANELS, SETTINGS, Context, Q


class MatricesView:
    """The C form, the matrices and the torque split."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.c_form = self.html = self.split = None
        self.matrices: LiveMatrices | None = None  # what the panel shows (tests read it)
        self._stale: set[str] = set()  # marked panels not sent while the page hid them

    def build(self, gui) -> None:
        state, ctx = self.ctx.state(), self.ctx
        lang = state.lang
        forms = {t(f"form_{f}", lang): f for f in C_FORMS}
        self.c_form = gui.add_dropdown(
            t("c_form", lang),
            list(forms),
            initial_value=t(f"form_{state.panels.c_form}", lang),
            hint=t("c_form_hint", lang),
        )
        self.c_form.on_update(ctx.guard(self._on_c_form))
        self.html = gui.add_html("")
        self.split = gui.add_html("")
        self.matrices = None  # shown once the whole panel is built (Tab.build_gui)
        self.show_split(state)

    def _on_c_form(self) -> None:
        lang = self.ctx.lang
        form = next(f for f in C_FORMS if t(f"form_{f}", lang) == self.c_form.value)
        self.ctx.dispatch(actions.set_panels, c_form=form)

    def show_state(self, state) -> None:
        """The matrices at the state (computed here: a paused tab, an input)."""
        mats = live_matrices(
            self.ctx.run.model, np.array(state.q), np.array(state.qd), state.panels.c_form
        )
        self.show_matrices(state, mats)

    def show_values(self, state, values, tick) -> None:
        """The matrices of a tick (computed by the classroom for the whole class)."""
        self.show_matrices(
            state, matrices_from_values(values, tick.q, tick.qd, state.panels.c_form)
        )

    def show_matrices(self, state, mats: LiveMatrices) -> None:
        self.matrices = mats
        if self.html is None:
            return
        if not self.ctx.seen("matrices"):  # built and sent once it is in view (refresh)
            self._stale.add("matrices")
            return
        self._stale.discard("matrices")
        text = matrices_html(mats, state.model(), state.lang)
        self.html.content = f"<div {marker('matrices')}>{text}</div>"

    def refresh(self, state, names) -> None:
        """Show the marked panels among ``names`` that were not sent while out of view."""
        if "matrices" in names and "matrices" in self._stale:
            self.show_state(state)  # at the tab's θ now (a running tab's panels lag a tick)
        if "split" in names and "split" in self._stale:
            self.show_split(state)

    def show_split(self, state) -> None:
        if self.split is None:
            return
        if not self.ctx.seen("split"):
            self._stale.add("split")
            return
        self._stale.discard("split")
        run = self.ctx.run
        tick = run.tick
        if run.values is None or tick is None or tick.tau is None:
            text = f"<div class='dl-n'>{t('split_waiting', state.lang)}</div>"
        else:
            text = torque_split_html(run.values, tick.tau, tick.tau_ext, run.model, state.lang)
        self.split.content = f"<div {marker('split')}>{text}</div>"

    def show(self, state, changed) -> None:
        if PANELS in changed and self.c_form is not None:
            label = t(f"form_{state.panels.c_form}", state.lang)
            if self.c_form.value != label:
                self.c_form.value = label
        if changed & {Q, MODEL, SETTINGS, PANELS, LANG}:
            self.show_state(state)
