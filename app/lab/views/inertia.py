"""The inertia editor: a link's mass, centre of mass and inertia (kept, from a solid — box,
cylinder, sphere, rod, turned by roll, pitch, yaw — or typed as a tensor), reset per link or all;
and the model's warnings (what the robot's files said)."""

from __future__ import annotations

from typing import Any

import numpy as np

from app.i18n import t
from app.lab import actions
from app.lab.guard import escape_markdown
from app.lab.panels import link_info_html
from app.lab.state import SHAPES

from .context import LANG, MODEL, Context, error_text


def shape_defaults(mass: float, I_c: np.ndarray) -> dict[str, Any]:
    """Box, cylinder and sphere sizes that roughly reproduce I_c's diagonal (editor defaults)."""
    m = max(float(mass), 1e-9)
    d = np.clip(np.diag(np.asarray(I_c, dtype=float)), 1e-12, None)
    s = d.sum()
    box = np.sqrt(np.clip(6.0 * (s - 2.0 * d) / m, 1e-6, None))  # l_x² = 6(I_y + I_z − I_x)/m
    r = float(np.sqrt(2.0 * d[2] / m))
    h2 = 12.0 * 0.5 * (d[0] + d[1]) / m - 3.0 * r**2
    return {
        "box": tuple(float(x) for x in box),
        "radius": max(r, 1e-3),
        "height": float(np.sqrt(max(h2, 1e-6))),
        "sphere": float(np.sqrt(2.5 * s / 3.0 / m)),
        "rod": float(np.sqrt(12.0 * max(d[0], d[1]) / m)),  # I = m l²/12 about x, y
    }


def _rounded(x: float, digits: int = 9) -> float:
    return float(np.round(float(x), digits))


class InertiaView:
    """The inertia editor folder and the model's warnings."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.link_index = 0  # the link the editor shows
        self.shape_code = "keep"
        self.link = self.mass = self.com = self.shape = self.box = self.radius = None
        self.height = self.length = self.rpy = self.tensor_diag = self.tensor_products = None
        self.apply = self.reset_link = self.reset_all = self.status = self.link_info = None
        self.warnings = None

    def reset(self) -> None:
        """A new robot: the editor starts at link 1, shape "keep"."""
        self.link_index, self.shape_code = 0, "keep"

    def build(self, gui) -> None:
        ctx, state = self.ctx, self.ctx.state()
        lang, model, guard = state.lang, state.model(), ctx.guard
        self.link_index = min(self.link_index, model.n - 1)
        with gui.add_folder(t("folder_inertia", lang)):
            self.link = gui.add_dropdown(
                t("link", lang),
                list(model.link_names),
                initial_value=model.link_names[self.link_index],
            )
            self.link.on_update(guard(self._on_link))
            self.mass = gui.add_number(t("mass", lang), 1.0, step=0.001)
            self.com = gui.add_vector3(
                t("com", lang), (0.0, 0.0, 0.0), step=0.0001, hint=t("com_hint", lang)
            )
            self.shape = gui.add_dropdown(
                t("shape", lang),
                [t(f"shape_{s}", lang) for s in SHAPES],
                initial_value=t(f"shape_{self.shape_code}", lang),
                hint=t("shape_hint", lang),
            )
            self.shape.on_update(guard(self._on_shape))
            self.box = gui.add_vector3(
                t("box_size", lang), (0.1, 0.1, 0.1), step=0.001, hint=t("box_size_hint", lang)
            )
            self.radius = gui.add_number(t("radius", lang), 0.05, step=0.001)
            self.height = gui.add_number(t("height", lang), 0.1, step=0.001)
            self.length = gui.add_number(t("rod_length", lang), 0.3, step=0.001)
            self.rpy = gui.add_vector3(
                t("shape_rpy", lang), (0.0, 0.0, 0.0), step=1.0, hint=t("shape_rpy_hint", lang)
            )
            self.tensor_diag = gui.add_vector3(
                t("tensor_diag", lang), (0.0, 0.0, 0.0), step=1e-6, hint=t("tensor_hint", lang)
            )
            self.tensor_products = gui.add_vector3(
                t("tensor_products", lang), (0.0, 0.0, 0.0), step=1e-6, hint=t("tensor_hint", lang)
            )
            self.apply = gui.add_button(t("apply", lang))
            self.apply.on_click(guard(self._on_apply))
            self.status = gui.add_markdown(ctx.notes.editor)
            self.reset_link = gui.add_button(t("reset_link", lang))
            self.reset_link.on_click(guard(self._on_reset_link))
            self.reset_all = gui.add_button(t("reset_all", lang))
            self.reset_all.on_click(guard(self._on_reset_all))
            self.link_info = gui.add_html("")
        self.fill(state)
        loaded = ctx.robot(state.robot)
        notes = [*model.warnings, *filter(None, [loaded.visuals_note])]
        self.warnings = None
        if notes:
            with gui.add_folder(t("model_warnings", lang), expand_by_default=False):
                # Names in these notes come from the robot's files: shown literally.
                self.warnings = gui.add_markdown(
                    "\n".join(f"- {escape_markdown(w)}" for w in notes)
                )

    def fill(self, state) -> None:
        """Show the editor's link's current values (and its info panel)."""
        if self.mass is None:
            return
        model, i = state.model(), self.link_index
        m = float(model.mass[i])
        I_c = np.asarray(model.inertia[i], dtype=float)
        self.mass.value = _rounded(m)
        self.com.value = tuple(_rounded(x) for x in model.com[i])
        self.tensor_diag.value = tuple(_rounded(x, 12) for x in np.diag(I_c))
        self.tensor_products.value = tuple(
            _rounded(x, 12) for x in (I_c[0, 1], I_c[0, 2], I_c[1, 2])
        )
        sizes = shape_defaults(m, I_c)
        self.box.value = tuple(_rounded(x, 6) for x in sizes["box"])
        key = "sphere" if self.shape_code == "sphere" else "radius"
        self.radius.value = _rounded(sizes[key], 6)
        self.height.value = _rounded(sizes["height"], 6)
        self.length.value = _rounded(sizes["rod"], 6)
        edit = state.edit(i)
        drawn = None if edit is None else edit.solid
        self.rpy.value = (0.0, 0.0, 0.0) if drawn is None else drawn.rpy
        self._show_shape_inputs()
        self.link_info.content = link_info_html(model, i, state.lang)

    def _show_shape_inputs(self) -> None:
        s = self.shape_code
        self.box.visible = s == "box"
        self.radius.visible = s in ("cylinder", "sphere")
        self.height.visible = s == "cylinder"
        self.length.visible = s == "rod"
        self.rpy.visible = s in ("box", "cylinder", "rod")
        self.tensor_diag.visible = s == "tensor"
        self.tensor_products.visible = s == "tensor"

    def _note(self, text: str) -> None:
        self.ctx.notes.editor = text
        if self.status is not None:
            self.status.content = text

    def show(self, state, changed) -> None:
        if MODEL in changed or LANG in changed:
            self.fill(state)

    # ---------------------------------------------------------------- callbacks
    def _on_link(self) -> None:
        model = self.ctx.state().model()
        self.link_index = model.link_names.index(self.link.value)
        self._note("")
        self.fill(self.ctx.state())

    def _on_shape(self) -> None:
        lang = self.ctx.lang
        self.shape_code = next(s for s in SHAPES if t(f"shape_{s}", lang) == self.shape.value)
        self._show_shape_inputs()  # the values typed so far stay

    def _sizes(self) -> tuple:
        s = self.shape_code
        if s == "box":
            return tuple(float(x) for x in self.box.value)
        if s == "cylinder":
            return (float(self.radius.value), float(self.height.value))
        if s == "rod":
            return (float(self.length.value),)
        if s == "sphere":
            return (float(self.radius.value),)
        return ()

    def _on_apply(self) -> None:
        """Apply the editor's values to the link; refuse what no body can have."""
        state, i = self.ctx.state(), self.link_index
        link = state.model().link_names[i]
        try:
            self.ctx.dispatch(
                actions.edit_link,
                i,
                mass=float(self.mass.value),
                com=[float(x) for x in self.com.value],
                shape=self.shape_code,
                sizes=self._sizes(),
                rpy=tuple(float(x) for x in self.rpy.value),
                tensor=(*self.tensor_diag.value, *self.tensor_products.value),
            )
        except ValueError as e:  # InertiaError from the engine: keep the previous values
            self._note(t("refused", self.ctx.lang, reason=error_text(e, self.ctx.lang)))
            self.fill(self.ctx.state())
            return
        self._note(t("edit_ok", self.ctx.lang, link=link))

    def _on_reset_link(self) -> None:
        i = self.link_index
        self.ctx.dispatch(actions.reset_link, i)
        self._note(t("reset_link_ok", self.ctx.lang, link=self.ctx.state().model().link_names[i]))

    def _on_reset_all(self) -> None:
        self.ctx.dispatch(actions.reset_all)
        self._note(t("reset_all_ok", self.ctx.lang))
