"""The teacher's room (issue 14): accounts and sessions (``session.py``), who may do what
(``access.py``), what a teacher does to a class (``actions.py``), the pages (``pages.py``,
``templates/``), the same as JSON under ``/api/teacher`` (``api.py``); ``room.py`` installs it
all on the app. A solution at a student's parameters: ``solutions.py``.

Nothing is imported here, so that a module may use one part (the students' router uses
``solutions``) without loading the rest.
"""
