"""Lesson 16's folder of the Recursion tab: the closed chain's constraint at the current state.

Shown only for a robot with a ``closed_chain`` section (the rail): φ (how far the loop is
open), φ̇ = Aθ̇, λ (the wrench the carriage exerts on the arm, from the tree's
[[M, Aᵀ], [A, 0]]), the slides' f_T for the chosen load (slides 72–73) and the correction in
use. While the simulation runs the numbers come from the classroom's tick (no extra work);
at rest they are computed here for the tab's state with the simulation's τ.
"""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Any

import numpy as np

from app.i18n import t
from app.lab.panels import fmt

if TYPE_CHECKING:
    from .context import Context

ROWS = {"x": ("x_T − x_c", "m", "f_x", "N"), "y": ("y_T", "m", "f_y", "N")}
ROWS["theta"] = ("θ_T", "rad", "τ_T", "N·m")


class ClosedChainPanel:
    """The "Cadeia fechada / Closed chain" folder (one per tab)."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.html: Any = None
        self.last: dict | None = None  # {"phi", "phid", "lam", "f_T"} of the last display

    def build(self, gui, lang: str) -> None:
        self.html = None
        if self.ctx.run.closed_spec is None:
            return
        with gui.add_folder(t("closed_folder", lang)):
            gui.add_markdown(f"<small>{t('closed_intro', lang)}</small>")
            self.html = gui.add_html("")
        self.refresh()

    def values_at_rest(self) -> dict:
        """φ, φ̇, λ and f_T at the tab's state with the simulation's current τ."""
        from app.dynamics.closed_chain import constrained_dynamics_batch, slides_rail_system

        s = self.ctx
        sim, model = s.run, s.run.model
        spec = sim.closed_spec
        tick = sim.tick
        tau = np.zeros(model.n)
        if tick is not None and tick.tau is not None and np.array_equal(tick.q, s.state().q):
            tau = np.array(tick.tau, float) - (0 if tick.tau_ext is None else tick.tau_ext)
        q, qd = np.asarray(s.state().q, float)[None], np.asarray(s.state().qd, float)[None]
        _, lam, phi, _, phid = constrained_dynamics_batch(model, spec, q, qd, tau[None], (0.0, 0.0))
        load = sim.settings.load
        f_T = slides_rail_system(model, spec, q[0], qd[0], tau, load=load).f_T
        return {"phi": phi[0], "phid": phid[0], "lam": lam[0], "f_T": f_T}

    def refresh(self, closed: dict | None = None) -> None:
        """Show ``closed`` (a tick's values) or, without it, the values at rest."""
        if self.html is None:
            return
        lang = self.ctx.lang
        try:
            values = dict(closed) if closed is not None else self.values_at_rest()
        except ValueError as e:
            text = html.escape(t("error", lang, reason=str(e)))
            self.html.content = f"<div class='dl-n'>{text}</div>"
            return
        if "phid" not in values:
            values["phid"] = None
        self.last = values
        spec = self.ctx.run.closed_spec
        settings = self.ctx.state().settings
        rows = []
        for k, name in enumerate(spec.constrained):
            coord, unit, force, funit = ROWS[name]
            phid = "—" if values["phid"] is None else fmt(float(values["phid"][k]))
            rows.append(
                f"<tr><td>{coord}</td><td>{fmt(float(values['phi'][k]))} {unit}</td>"
                f"<td>{phid}</td><td>{force}</td><td>{fmt(float(values['lam'][k]))}</td>"
                f"<td>{fmt(float(values['f_T'][k]))} {funit}</td></tr>"
            )
        head = t("closed_head", lang)
        correction = t(f"drift_correction_{settings.drift_correction}", lang)
        load = t(f"load_{settings.load}", lang)
        self.html.content = (
            f"<div class='dl-n'><table style='font-size:0.85em'>{head}{''.join(rows)}</table>"
            f"<small>{t('closed_settings', lang, correction=correction, load=load)}</small></div>"
        )
