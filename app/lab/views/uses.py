"""Lesson 13's folder of the Recursion tab: slide 61's uses of the recursion, beside the direct
computations, at the current state.

The RNEA with the slide's inputs (:func:`app.dynamics.rnea.recursion_uses`): G(θ) with
θ̇ = θ̈ = 0; Jᵀv with f_ext = v and α₀ = θ̇ = θ̈ = 0 (v typed in the folder); J q and J̇ q from the
forward sweep with θ̇ = q = the arm's current θ̇ and α₀ = θ̈ = 0. Beside them: G by the Lagrangian
route (``gravity_vector``), J(θ)ᵀv and J(θ)θ̇ with the geometric Jacobian, and J̇θ̇ by the
engine's own ``ee_jacobian_dot_qd``. Every value in SI units, world axes at the end effector.
"""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Any

import numpy as np

from app.dynamics import ee_jacobian, gravity_vector
from app.dynamics.kinematics import ee_jacobian_dot_qd
from app.dynamics.rnea import recursion_uses
from app.i18n import t
from app.lab.panels import fmt

from .context import error_text

if TYPE_CHECKING:
    from .context import Context

DEFAULT_WRENCH = (0.0, 0.0, -10.0, 0.0, 0.0, 0.0)


class RecursionUsesPanel:
    """The "Usos da recursão / Uses of the recursion" folder (one per tab)."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.wrench = np.array(DEFAULT_WRENCH)
        self.h: dict[str, Any] = {}
        self.last: dict | None = None  # {"G": (rec, direct), "JT_v": …, "J_x": …, "Jdot_x": …}

    def build(self, gui, lang: str) -> None:
        guard = self.ctx.guard
        with gui.add_folder(t("uses_folder", lang), expand_by_default=False):
            gui.add_markdown(f"<small>{t('uses_intro', lang)}</small>")
            self.h["force"] = gui.add_vector3(
                t("uses_force", lang), tuple(self.wrench[:3]), step=0.1
            )
            self.h["moment"] = gui.add_vector3(
                t("uses_moment", lang), tuple(self.wrench[3:]), step=0.1
            )
            for key in ("force", "moment"):
                self.h[key].on_update(guard(self._on_wrench))
            self.h["table"] = gui.add_html("")

    def _on_wrench(self) -> None:
        w = np.array([*self.h["force"].value, *self.h["moment"].value], dtype=float)
        if not np.isfinite(w).all():
            raise ValueError(t("uses_bad_wrench", self.ctx.lang))
        self.wrench = w
        self.refresh()

    def refresh(self) -> None:
        """Recompute at the tab's state (the simulation's model: gravity switch applied)."""
        table = self.h.get("table")
        if table is None:
            return
        s = self.ctx
        model, q, qd, lang = (
            s.run.model,
            np.asarray(s.state().q, float),
            np.asarray(s.state().qd, float),
            s.lang,
        )
        try:
            uses = recursion_uses(model, q, qd, self.wrench)
            J = ee_jacobian(model, q)
            direct = {
                "G": gravity_vector(model, q),
                "JT_v": J.T @ self.wrench,
                "J_x": J @ qd,
                "Jdot_x": ee_jacobian_dot_qd(model, q, qd),
            }
        except ValueError as e:
            table.content = html.escape(t("error", lang, reason=error_text(e, lang)))
            return
        self.last = {k: (getattr(uses, k), direct[k]) for k in direct}
        rows = []
        for key in ("G", "JT_v", "J_x", "Jdot_x"):
            rec, dir_ = self.last[key]
            diff = float(np.max(np.abs(rec - dir_))) if rec.size else 0.0
            rows.append(
                f"<tr><td><b>{t('uses_' + key, lang)}</b></td>"
                f"<td>{', '.join(fmt(float(x)) for x in rec)}</td>"
                f"<td>{', '.join(fmt(float(x)) for x in dir_)}</td><td>{fmt(diff)}</td></tr>"
            )
        table.content = (
            f"<div class='dl-n'><table style='font-size:0.8em'>{t('uses_head', lang)}"
            f"{''.join(rows)}</table><small>{t('uses_units', lang)}</small></div>"
        )
