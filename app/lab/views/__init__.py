"""The views of a lab tab: each draws one part of the panel (or the scene) from the tab's
:class:`~app.lab.state.TabState` and turns the student's inputs into actions.

A view gets the GUI it draws on and a :class:`~app.lab.views.context.Context` (the state, the
language, ``dispatch``), never the tab; it keeps its own handles; no view imports another view,
the tab or the server. Dropdowns hold codes: their labels come from the texts
(:mod:`app.i18n`) and are turned back into codes at once.

- :mod:`.header` — title, language, robot, status line, the scene's layers;
- :mod:`.scene` — the 3-D arm (:class:`~app.lab.scene.RobotScene`), force arrow, end-effector
  ellipsoid, camera;
- :mod:`.joints` — θ sliders, θ̇ inputs, poses;
- :mod:`.simulation` — the simulation and physics folders;
- :mod:`.matrices` — M, C, G, N and the torque split;
- :mod:`.plots` — the live plots and the energy drift;
- :mod:`.recursion` — the Recursion tab (RNEA steps, closed chain, uses, analyses);
- :mod:`.lesson` — the lesson tab;
- :mod:`.inertia` — the inertia editor and the model's warnings.
"""
