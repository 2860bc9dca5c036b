# The classroom's notices (app/classroom.py): each student's simulation.
# Key: text; {fields} the same as in Portuguese (tests/test_texts.py checks it).
classroom_diverged: 'The simulation diverged (infinite values or a runaway speed): paused and returned
  to its last good state.'
classroom_engine_error: 'The dynamics engine refused this step ({reason}): paused and returned to its
  last good state.'
classroom_engine_restarted: The dynamics engine stopped answering and was restarted; the simulation goes
  on from where it was.
