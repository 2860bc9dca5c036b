"""The tab's 3-D scene and its "View" folder: the arm, its frames and inertia ellipsoids, the
solids the editor made, the end-effector force and the end effector's inertia ellipsoid."""

from __future__ import annotations

import logging

import numpy as np

from app.dynamics import frame_pose
from app.dynamics.operational import operational_space
from app.i18n import t
from app.lab import actions
from app.lab.scene import RobotScene, set_camera

from .context import MODEL, PANELS, PLAYING, SETTINGS, Context, Q, error_text

log = logging.getLogger(__name__)


class SceneView:
    """The scene (:class:`~app.lab.scene.RobotScene`) and the View folder's toggles."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.scene: RobotScene | None = None
        self.show_frames = self.show_inertia = self.show_ee = self.ee_info = None

    # ---------------------------------------------------------------- the scene
    def build_scene(self, reset_camera: bool) -> None:
        ctx, state = self.ctx, self.ctx.state()
        self.remove()
        loaded = ctx.robot(state.robot)
        model, q = state.model(), np.array(state.q)
        options = {
            "show_frames": state.panels.show_frames,
            "show_inertia": state.panels.show_inertia,
        }
        try:
            self.scene = RobotScene(ctx.client, model, q, loaded.visuals, **options)
        except Exception:
            if loaded.visuals is None:
                raise
            # URDF visuals that viser cannot show: draw the arm from the model instead.
            log.exception("lab: URDF visuals of %s failed; drawing the arm", state.robot)
            ctx.client.scene.remove_by_name(RobotScene.ROOT)
            self.scene = RobotScene(ctx.client, model, q, None, **options)
        if state.edits:
            self.scene.show_solids(model, state.solids())
        if reset_camera:
            try:
                set_camera(ctx.client, model, loaded.info.view, q)
            except (ValueError, AssertionError):  # camera not reported yet by this client
                log.debug("lab: camera not set")

    def remove(self) -> None:
        if self.scene is not None:
            self.scene.remove()
            self.scene = None

    # ---------------------------------------------------------------- the View folder
    def build(self, gui) -> None:
        ctx, state = self.ctx, self.ctx.state()
        lang, p = state.lang, state.panels
        with gui.add_folder(t("folder_view", lang)):
            self.show_frames = gui.add_checkbox(
                t("show_frames", lang), p.show_frames, hint=t("show_frames_hint", lang)
            )
            self.show_inertia = gui.add_checkbox(
                t("show_inertia", lang), p.show_inertia, hint=t("show_inertia_hint", lang)
            )
            self.show_ee = gui.add_checkbox(
                t("show_ee", lang), p.show_ee, hint=t("show_ee_hint", lang)
            )
            for handle in (self.show_frames, self.show_inertia, self.show_ee):
                handle.on_update(ctx.guard(self._on_toggles))
            self.ee_info = gui.add_markdown("")
        self.show_ee_ellipsoid(state)

    def _on_toggles(self) -> None:
        self.ctx.dispatch(
            actions.set_panels,
            show_frames=bool(self.show_frames.value),
            show_inertia=bool(self.show_inertia.value),
            show_ee=bool(self.show_ee.value),
        )

    def show(self, state, changed) -> None:
        if self.scene is None:
            return
        if PANELS in changed:
            p = state.panels
            for handle, value in (
                (self.show_frames, p.show_frames),
                (self.show_inertia, p.show_inertia),
                (self.show_ee, p.show_ee),
            ):
                if handle is not None and handle.value != value:
                    handle.value = value
            self.scene.show(frames=p.show_frames, inertia=p.show_inertia)
        model = state.model()
        if MODEL in changed:
            self.scene.update_inertia(model)
            self.scene.show_solids(model, state.solids())
        if Q in changed or MODEL in changed:
            self.scene.update_pose(model, np.array(state.q))
        if Q in changed or MODEL in changed or SETTINGS in changed or PANELS in changed:
            self.show_force(state)
        if PANELS in changed or Q in changed or MODEL in changed or PLAYING in changed:
            self.show_ee_ellipsoid(state)

    # ---------------------------------------------------------------- parts (also per tick)
    def show_pose(self, state) -> None:
        """The arm at the state's θ (only the visible layers are moved)."""
        if self.scene is not None:
            self.scene.update_pose(state.model(), np.array(state.q), visible_only=True)

    def show_force(self, state) -> None:
        if self.scene is None:
            return
        s = state.settings
        force = np.asarray(s.force, float) if s.force_on else None
        self.scene.show_force(state.model(), np.array(state.q), force)

    def show_ee_ellipsoid(self, state) -> None:
        """Draw (or hide) the end-effector inertia ellipsoid at the current θ (lesson 15)."""
        if self.scene is None or self.ee_info is None:
            return
        if not state.panels.show_ee:
            self.scene.show_ee_ellipsoid(None, None, None)
            self.ee_info.content = ""
            return
        model, lang, q = self.ctx.run.model, state.lang, np.array(state.q)
        task = "full" if model.n == 6 else "planar"
        rows = 6 if task == "full" else 3
        if model.n != rows:
            self.scene.show_ee_ellipsoid(None, None, None)
            self.ee_info.content = t("ee_not_square", lang, m=rows, n=model.n)
            return
        try:
            ops = operational_space(model, q, np.zeros(model.n), task)
        except ValueError as e:
            self.scene.show_ee_ellipsoid(None, None, None)
            self.ee_info.content = t("ee_unavailable", lang, reason=error_text(e, lang))
            return
        ell = ops.ellipsoid
        axes = np.asarray(ell.axes_world, dtype=float)
        semi = np.sqrt(np.asarray(ell.effective_mass, dtype=float))
        # Drawn at 0.3 robot sizes for the largest semi-axis; a planar task's normal thin.
        size = (
            0.3 * self.scene.size / max(float(np.max(semi[np.isfinite(semi)], initial=1e-9)), 1e-9)
        )
        semi_drawn = np.minimum(semi * size, 3 * self.scene.size)
        if axes.shape[1] == 2:
            normal = np.cross(axes[:, 0], axes[:, 1])
            axes = np.column_stack([axes, normal])
            semi_drawn = np.append(semi_drawn, 0.01 * self.scene.size)
        if np.linalg.det(axes) < 0:
            axes[:, -1] *= -1
        self.scene.show_ee_ellipsoid(frame_pose(model, q)[:3, 3], semi_drawn, axes)
        masses = ", ".join(f"{m:.4g}" for m in ell.effective_mass)
        cond = f"{ops.cond:.3g}"
        text = t("ee_masses", lang, masses=masses, cond=cond)
        if ops.near_singular:
            text += "\n\n" + t("ee_singular", lang, cond=cond)
        self.ee_info.content = text
