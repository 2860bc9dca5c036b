"""The Joints folder: a slider per θᵢ, an input per θ̇ᵢ, the robot's poses.

Inputs are read as a whole (all sliders at once), so a value lost in viser's 50 ms throttle only
delays, never corrupts, the state. The inputs whose value differs from what they showed are the
student's (the latest values win); the other joints keep θ, θ̇ (which may have moved on in a
running simulation, or lie outside a slider's range). While the simulation runs, the inputs
follow θ and θ̇, except those the student touched in the last :data:`HOLD_SECONDS` (a dragged
slider does not jump back under the pointer).
"""

from __future__ import annotations

import functools
import time

import numpy as np

from app.i18n import t
from app.lab import actions
from app.lab.sim_settings import slider_values
from app.lab.state import info, joint_limits

from .context import Context, Q

HOLD_SECONDS = 0.3


class JointsView:
    """θ sliders, θ̇ inputs, Home, the robot's poses and θ̇ = 0."""

    def __init__(self, ctx: Context):
        self.ctx = ctx
        self.sliders: list = []
        self.velocities: list = []
        self.home = self.zero_velocity = None
        self.poses: dict = {}
        self.syncing = False
        self.shown_q = np.zeros(0)  # what the inputs show
        self.shown_qd = np.zeros(0)
        self.held_q = np.zeros(0)  # until when each input is the student's (monotonic s)
        self.held_qd = np.zeros(0)

    def _slider_values(self, state) -> np.ndarray:
        model = state.model()
        return slider_values(np.array(state.q), *joint_limits(model), self.ctx.run.wrap)

    def build(self, gui) -> None:
        ctx, state = self.ctx, self.ctx.state()
        lang, model = state.lang, state.model()
        poses = info(state.robot).poses
        lower, upper = joint_limits(model)
        n = model.n
        self.shown_q, self.shown_qd = self._slider_values(state), np.array(state.qd, dtype=float)
        if self.held_q.shape != (n,):
            self.held_q, self.held_qd = np.zeros(n), np.zeros(n)
        self.sliders, self.velocities, self.poses = [], [], {}
        with gui.add_folder(t("folder_joints", lang)):
            for i, joint in enumerate(model.joint_names):
                unit = "rad" if model.joint_type[i] == "revolute" else "m"
                slider = gui.add_slider(
                    t("theta_label", lang, i=i + 1, joint=joint, unit=unit),
                    min=float(np.floor(lower[i] * 1e6) / 1e6),
                    max=float(np.ceil(upper[i] * 1e6) / 1e6),
                    step=0.001,
                    initial_value=float(self.shown_q[i]),
                    hint=t(
                        "theta_hint",
                        lang,
                        joint=joint,
                        lower=f"{lower[i]:.4g}",
                        upper=f"{upper[i]:.4g}",
                        unit=unit,
                    ),
                )
                slider.on_update(ctx.guard(self._on_joints))
                self.sliders.append(slider)
            for i, joint in enumerate(model.joint_names):
                unit = "rad" if model.joint_type[i] == "revolute" else "m"
                number = gui.add_number(
                    t("theta_dot_label", lang, i=i + 1, joint=joint, unit=unit),
                    float(state.qd[i]),
                    step=0.01,
                    hint=t("theta_dot_hint", lang, joint=joint),
                )
                number.on_update(ctx.guard(self._on_joints))
                self.velocities.append(number)
            self.home = gui.add_button(t("home", lang))
            self.home.on_click(ctx.guard(functools.partial(ctx.dispatch, actions.go_pose, None)))
            for name in poses:
                button = gui.add_button(t("pose", lang, name=name))
                button.on_click(ctx.guard(functools.partial(ctx.dispatch, actions.go_pose, name)))
                self.poses[name] = button
            self.zero_velocity = gui.add_button(t("zero_velocity", lang))
            self.zero_velocity.on_click(
                ctx.guard(functools.partial(ctx.dispatch, actions.zero_velocity))
            )

    def show(self, state, changed) -> None:
        if Q in changed:
            self.sync(state)

    def sync(self, state, respect_holds: bool = False) -> None:
        """Show θ, θ̇ in the inputs; their callbacks (run here, synchronously) are ignored.

        θ outside a slider's range shows wrapped (unbounded revolute joints) or clamped; with
        ``respect_holds`` (a running simulation's tick) the inputs the student touched in the
        last :data:`HOLD_SECONDS` are left alone.
        """
        if len(self.sliders) != state.n:
            return
        shown_q, shown_qd = self._slider_values(state), np.array(state.qd, dtype=float)
        if respect_holds:
            now = time.monotonic()
            shown_q = np.where(self.held_q > now, self.shown_q, shown_q)
            shown_qd = np.where(self.held_qd > now, self.shown_qd, shown_qd)
        self.syncing = True
        try:  # only the inputs whose value changes are sent
            for handles, values in ((self.sliders, shown_q), (self.velocities, shown_qd)):
                for handle, v in zip(handles, values.tolist(), strict=False):
                    if handle.value != v:
                        handle.value = v
        finally:
            self.syncing = False
        self.shown_q, self.shown_qd = shown_q, shown_qd

    def _on_joints(self) -> None:
        if self.syncing:
            return
        state = self.ctx.state()
        q_in = np.array([float(s.value) for s in self.sliders])
        qd_in = np.array([float(v.value) for v in self.velocities])
        if q_in.shape != (state.n,) or qd_in.shape != (state.n,):
            return  # a callback of a panel being rebuilt
        if self.shown_q.shape != q_in.shape:
            self.shown_q, self.shown_qd = self._slider_values(state), np.array(state.qd)
        held_q = q_in != self.shown_q
        held_qd = (qd_in != self.shown_qd) & ~(np.isnan(qd_in) & np.isnan(self.shown_qd))
        if not held_q.any() and not held_qd.any():
            return
        now = time.monotonic()
        self.held_q = np.where(held_q, now + HOLD_SECONDS, self.held_q)
        self.held_qd = np.where(held_qd, now + HOLD_SECONDS, self.held_qd)
        self.shown_q, self.shown_qd = q_in, qd_in
        try:  # a state the engine refuses (NaN, inf) changes nothing
            self.ctx.dispatch(actions.move_joints, q_in, qd_in, held_q, held_qd)
        except ValueError:
            self.sync(self.ctx.state())
            raise
