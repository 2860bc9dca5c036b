"""Lesson 11's step-through of the recursive Newton–Euler algorithm, one link at a time.

The student freezes the arm's state (θ, θ̇ and θ̈ = ABA(θ, θ̇, τ) with the simulation's
current τ, 0 when nothing drives it) and walks the 2n steps: the forward sweep i = 1 … n
(V_i = [v_i; ω_i] and α_i = [v̇_i; ω̇_i] at O_i) and the backward sweep i = n … 1
(f_i = [F_i; T_i], the wrench link i − 1 applies on link i through joint i, and τ_i = H_iᵀ f_i).
Every value comes from :func:`app.dynamics.rnea_trace` (world axes, point O_i, α₀ = [−g; 0]);
the step's parts are drawn as arrows at O_i — forward: v (blue), ω (purple), v̇ (green),
ω̇ (orange); backward: F (red), T (brown) — each scaled against the largest of its kind along
the chain, and the equations of the sweep are listed with the ones in use highlighted.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

from app.dynamics import aba, rnea_trace
from app.dynamics.model import REVOLUTE
from app.i18n import t
from app.lab.panels import fmt
from app.lessons.mathml import latex_to_mathml

if TYPE_CHECKING:
    from .context import Context

LINEAR_COLOUR = (40, 90, 220)
ANGULAR_COLOUR = (160, 60, 190)
LINEAR_ACCEL_COLOUR = (30, 160, 90)
ANGULAR_ACCEL_COLOUR = (235, 140, 30)
FORCE_COLOUR = (210, 40, 40)
MOMENT_COLOUR = (120, 60, 30)

# The sweep's equations (SYLLABUS §11), world axes; which of them each kind of step uses.
EQUATIONS = {
    "omega": r"\omega_i = \omega_{i-1} + h_i \dot{\theta}_i",
    "v_rev": r"v_i = v_{i-1} + \omega_{i-1} \times p_{i-1,i}",
    "v_pri": r"v_i = v_{i-1} + \omega_{i-1} \times p_{i-1,i} + h_i \dot{\theta}_i",
    "alpha": r"\alpha_i = \Phi_{i,i-1} \alpha_{i-1} + H_i \ddot{\theta}_i + a_i",
    "f": r"f_i = \Phi_{i+1,i}^{*} f_{i+1} + M_i \alpha_i + b_i",
    "tau": r"\tau_i = H_i^{\top} f_i",
}
FORWARD = ("omega", "v_rev", "v_pri", "alpha")
BACKWARD = ("f", "tau")


@dataclasses.dataclass(frozen=True)
class Step:
    """Step k of the walk: ``sweep`` "forward" or "backward", ``link`` 1 … n."""

    sweep: str
    link: int


def steps(n: int) -> list[Step]:
    """The 2n steps: forward 1 … n, then backward n … 1."""
    return [Step("forward", i) for i in range(1, n + 1)] + [
        Step("backward", i) for i in range(n, 0, -1)
    ]


@dataclasses.dataclass
class Snapshot:
    """The frozen state and its sweeps."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    trace: Any
    model: Any


class RneaStepper:
    """The step-through folder of the Recursion tab (one per tab)."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.k = 0
        self.snap: Snapshot | None = None
        self.h: dict[str, Any] = {}
        self.arrows = None
        self.labels: list = []

    # ---------------------------------------------------------------- state
    def freeze(self) -> None:
        """Take the tab's current state (and the simulation's τ) as the one to walk."""
        s = self.ctx
        model = s.run.model
        q, qd = np.array(s.state().q, float), np.array(s.state().qd, float)
        tick = s.run.tick
        tau = np.zeros(model.n)
        if tick is not None and tick.tau is not None and np.array_equal(tick.q, q):
            tau = np.array(tick.tau, float)
            if tick.tau_ext is not None:
                tau = tau - tick.tau_ext
        qdd = aba(model, q, qd, tau)
        self.snap = Snapshot(q, qd, qdd, rnea_trace(model, q, qd, qdd), model)
        self.k = min(self.k, 2 * model.n - 1)

    @property
    def step(self) -> Step:
        return steps(self.snap.model.n)[self.k]

    # ---------------------------------------------------------------- GUI
    def build(self, gui, lang: str) -> None:
        """The folder (inside the Recursion tab); the walk starts at the current state."""
        guard = self.ctx.guard
        with gui.add_folder(t("rnea_folder", lang)):
            gui.add_markdown(f"<small>{t('rnea_intro', lang)}</small>")
            self.h["prev"] = gui.add_button(t("rnea_prev", lang))
            self.h["next"] = gui.add_button(t("rnea_next", lang))
            self.h["restart"] = gui.add_button(t("rnea_restart", lang))
            self.h["prev"].on_click(guard(self.previous))
            self.h["next"].on_click(guard(self.next))
            self.h["restart"].on_click(guard(self.restart))
            self.h["where"] = gui.add_markdown("")
            self.h["values"] = gui.add_html("")
            self.h["equations"] = gui.add_html("")
        self.snap = None
        self.k = 0
        self.show(draw=False)

    def reset(self) -> None:
        """Forget the frozen state and take the arrows away (a lesson setup, a new run)."""
        self.snap, self.k = None, 0
        self.show(draw=False)

    def restart(self) -> None:
        self.k = 0
        self.freeze()
        self.show()

    def next(self) -> None:
        if self.snap is None or self.snap.model is not self.ctx.run.model:
            self.freeze()
        else:
            self.k = min(self.k + 1, 2 * self.snap.model.n - 1)
        self.show()

    def previous(self) -> None:
        if self.snap is None or self.snap.model is not self.ctx.run.model:
            self.freeze()
        else:
            self.k = max(self.k - 1, 0)
        self.show()

    def show(self, draw: bool = True) -> None:
        h, lang = self.h, self.ctx.lang
        if not h:
            return
        if self.snap is None:
            h["where"].content = t("rnea_waiting", lang)
            h["values"].content = ""
            h["equations"].content = self._equations_html(None)
            self.hide()
            return
        st, snap = self.step, self.snap
        n = snap.model.n
        h["where"].content = t(
            f"rnea_where_{st.sweep}", lang, i=st.link, n=n, k=self.k + 1, total=2 * n
        )
        h["values"].content = self._values_html()
        h["equations"].content = self._equations_html(st)
        h["prev"].disabled = self.k == 0
        h["next"].disabled = self.k == 2 * n - 1
        if draw:
            self.draw()

    def _values_html(self) -> str:
        snap, st, lang = self.snap, self.step, self.ctx.lang
        tr, i = snap.trace, self.step.link - 1
        rows = []

        def vec(x):
            return "(" + ", ".join(fmt(float(v)) for v in x) + ")"

        state = t(
            "rnea_state",
            lang,
            q=vec(snap.q),
            qd=vec(snap.qd),
            qdd=vec(snap.qdd),
        )
        if st.sweep == "forward":
            rows += [
                ("v", vec(tr.V[i, :3]), "m/s"),
                ("ω", vec(tr.V[i, 3:]), "rad/s"),
                ("v̇", vec(tr.alpha[i, :3]), "m/s²"),
                ("ω̇", vec(tr.alpha[i, 3:]), "rad/s²"),
            ]
        else:
            unit_tau = "N·m" if snap.model.joint_type[i] == REVOLUTE else "N"
            rows += [
                ("F", vec(tr.f[i, :3]), "N"),
                ("T", vec(tr.f[i, 3:]), "N·m"),
                ("τ", fmt(float(tr.tau[i])), unit_tau),
            ]
        body = "".join(
            f"<tr><td><b>{name}<sub>{st.link}</sub></b></td><td>{value}</td><td>{unit}</td></tr>"
            for name, value, unit in rows
        )
        where = t("rnea_axes", lang)
        return (
            f"<div class='dl-n'><small>{state}</small>"
            f"<table style='font-size:0.85em'>{body}</table><small>{where}</small></div>"
        )

    def _equations_html(self, st: Step | None) -> str:
        snap = self.snap
        used: set[str] = set()
        if st is not None:
            if st.sweep == "forward":
                prismatic = snap.model.joint_type[st.link - 1] != REVOLUTE
                used = {"omega", "alpha", "v_pri" if prismatic else "v_rev"}
            else:
                used = {"f", "tau"}
        lang = self.ctx.lang
        out = []
        for group, keys in (("rnea_forward", FORWARD), ("rnea_backward", BACKWARD)):
            out.append(f"<div><small><b>{t(group, lang)}</b></small></div>")
            for key in keys:
                style = (
                    "background:#fff3b0;border-left:3px solid #e0a800;padding:2px 4px"
                    if key in used
                    else "opacity:0.55;padding:2px 4px"
                )
                math = latex_to_mathml(EQUATIONS[key])
                mark = " data-current='1'" if key in used else ""
                out.append(f"<div style='{style}'{mark}>{math}</div>")
        out.append(f"<div><small>{t('rnea_gravity_note', lang)}</small></div>")
        return "".join(out)

    # ---------------------------------------------------------------- scene
    def parts(self) -> list[tuple[str, np.ndarray, np.ndarray, tuple[int, int, int]]]:
        """The current step's drawn parts: (name, value (3,), every link's (n, 3), colour)."""
        tr, st = self.snap.trace, self.step
        i = st.link - 1
        if st.sweep == "forward":
            kinds = (
                ("v", tr.V[:, :3], LINEAR_COLOUR),
                ("ω", tr.V[:, 3:], ANGULAR_COLOUR),
                ("v̇", tr.alpha[:, :3], LINEAR_ACCEL_COLOUR),
                ("ω̇", tr.alpha[:, 3:], ANGULAR_ACCEL_COLOUR),
            )
        else:
            kinds = (("F", tr.f[:, :3], FORCE_COLOUR), ("T", tr.f[:, 3:], MOMENT_COLOUR))
        return [(name, every[i], every, colour) for name, every, colour in kinds]

    def draw(self) -> None:
        """The current step's arrows at O_i (and their labels); a zero part is not drawn."""
        s = self.ctx
        if s.scene() is None or self.snap is None:
            return
        st = self.step
        origin = np.asarray(self.snap.trace.p[st.link - 1], float)
        L = s.scene().size
        points, colours, tips = [], [], []
        for name, x, every, colour in self.parts():
            size = float(np.linalg.norm(x))
            biggest = float(np.max(np.linalg.norm(every, axis=1)))
            if size <= 1e-9 * max(biggest, 1.0):
                continue
            tip = x / size * max(0.4 * L * size / biggest, 0.04 * L)
            points.append(np.array([np.zeros(3), tip]))
            colours.append(colour)
            tips.append((name, tip))
        self.hide()
        if not points:
            return
        scene = s.client.scene
        self.arrows = scene.add_arrows(
            "/lab_rnea/arrows",
            points=np.array(points),
            colors=np.array(colours, dtype=np.uint8),
            shaft_radius=0.015 * L,
            head_radius=0.035 * L,
            head_length=0.07 * L,
            position=origin,
        )
        for k, (name, tip) in enumerate(tips):
            self.labels.append(
                scene.add_label(f"/lab_rnea/label{k}", f"{name}{st.link}", position=origin + tip)
            )

    def hide_labels(self) -> None:
        for label in self.labels:
            label.remove()
        self.labels = []

    def hide(self) -> None:
        self.hide_labels()
        if self.arrows is not None:
            self.arrows.remove()
            self.arrows = None

    @property
    def arrow_origin(self) -> np.ndarray | None:
        """Where the arrows are drawn (tests), or None."""
        return None if self.arrows is None else np.asarray(self.arrows.position, float)
