"""The browser lab (viser): each tab its own robot, state, edits, panels and language.

    >>> from app.lab.server import create_lab
    >>> lab = create_lab("127.0.0.1", 0)      # any free port; lab.url is the address
    >>> lab.stop()

Layout (imports flow one way: server → tab → {actions, state, run, views}):

- :mod:`app.lab.state` — :class:`~app.lab.state.TabState`: a tab's whole state as data (robot,
  edits, θ, θ̇, settings, panels, language, lesson progress), JSON in and out; no viser;
- :mod:`app.lab.actions` — everything a student can do, as pure functions ``state -> state``
  (``apply_setup`` for a lesson's setup); no viser;
- :mod:`app.lab.run` — a tab's run: its :class:`~app.classroom.Arm` in the lab's classroom,
  simulated time, start pose, the plots' trace (:mod:`app.lab.trace`);
- :mod:`app.lab.tab` — :class:`~app.lab.tab.Tab`: one ``TabState``, its lock, ``dispatch``, its
  run; after each change or tick it asks the views to show the new state;
- :mod:`app.lab.views` — one module per panel (header, scene, joints, simulation, matrices,
  plots, lesson, inertia editor, the Recursion tab's folders), each with its own handles;
- :mod:`app.lab.server` — :class:`~app.lab.server.Lab`: one ``viser.ViserServer``, offline, a
  tab per browser tab (:attr:`Lab.tabs`), robots loaded once and shared, the classroom;
- :mod:`app.lab.scene` (drawing on ``client.scene``), :mod:`app.lab.panels` (the live matrices
  and their HTML), :mod:`app.lab.sim_settings` (settings → the arm), :mod:`app.lab.guard`
  (what a browser sends, checked), :mod:`app.lab.viser_loop`;
- :mod:`app.i18n` — every text in pt-BR and English, read from ``app/texts/``.

Tabs own no thread and have no ``step``: the lab's one :class:`~app.classroom.Classroom`
(:attr:`Lab.classroom`) advances every running tab's arm, all arms of one robot in one engine
call, and hands each tab its values (:meth:`~app.lab.tab.Tab.on_tick`); a result computed before
the student's latest change of state is dropped (the arm's ``revision``).
"""
