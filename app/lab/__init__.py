"""The browser lab (viser): each tab its own robot, state, edits, panels and language.

    >>> from app.lab import create_lab
    >>> lab = create_lab("127.0.0.1", 0)      # any free port; lab.url is the address
    >>> lab.stop()

Layout:

- :mod:`app.lab.server` — :class:`Lab`: one ``viser.ViserServer``, offline (viser's bundled
  environment map, no share button, the share tunnel refused server-side), a :class:`Session` per tab in
  :attr:`Lab.sessions` (keyed by viser's client id, created on connect, freed on disconnect),
  robots loaded once and shared;
- :mod:`app.lab.session` — :class:`Session`: the tab's model (immutable, edits make a new one),
  θ, θ̇, language, and its panel on ``client.gui``;
- :mod:`app.lab.scene` — :class:`~app.lab.scene.RobotScene`: the tab's arm, link frames, CoM
  and inertia ellipsoids on ``client.scene``; the camera;
- :mod:`app.lab.panels` — the live matrices (M, eigenvalues, κ, C, G, N), the torque split
  and their HTML;
- :mod:`app.i18n` — every text in pt-BR and English, read from `app/texts/`;
- :mod:`app.lab.simulation` — :class:`~app.lab.simulation.Simulation`: the tab's simulation
  folder, live plots and torque split, and its :class:`~app.classroom.Arm` in the lab's
  classroom (how inputs behave while it runs is documented there); :mod:`app.lab.sim_settings`
  (the choices, as pure functions of the model) and :mod:`app.lab.trace` (the plots' samples).

**The central stepper.** Sessions own no thread and have no ``step``. The lab's one
:class:`~app.classroom.Classroom` (:attr:`Lab.classroom`, started and stopped with the lab)
advances every running tab's arm, all arms of one robot in one engine call, and hands each tab
its :class:`~app.dynamics.panels.LabValues` (``Simulation.on_tick``); a result computed before
the student's latest change of state is dropped (the arm's ``revision``).

A second way in, for an outside stepper (kept for headless use)::

    for batch in lab.batches():                # one SessionBatch per robot in use
        q, qd = advance(batch.model, batch.q, batch.qd, dt)   # (P, n) rows, stacked model
        lab.write_back(batch, q, qd)           # each session redraws its own tab

``write_back`` hands row k to ``batch.sessions[k].apply_state(q[k], qd[k], version)``, which
drops a row that is stale because the student moved a slider or edited a link since the
snapshot (the session's ``version`` moved on), and gives the row to the session's arm.
"""

from .server import Lab, LoadedRobot, SessionBatch, create_lab
from .session import Session, SessionState

__all__ = ["Lab", "LoadedRobot", "Session", "SessionBatch", "SessionState", "create_lab"]
