"""What a tab's page shows: the lab does not build or send live panels nobody can see.

A tab's left panel has four tabs (matrices, plots, recursion, lesson) and folders that close;
only one of those tabs is on screen, and of the plots only those scrolled into view. The page
tells the server what it shows (``seen.js``, sent to the page as viser's
``RunJavascriptMessage``): the marked elements (``data-dl-see="name"``, :data:`MARKED`) and the
plots by their titles, as the value of a hidden text input of the tab, whenever that set
changes. The server treats the value as untrusted: at most :data:`MAX_NAMES` lines, names it
does not know are dropped, anything malformed means "unknown" (everything counts as shown).

Until a page has said anything (a page without the script, a test driving the tab from Python)
everything counts as shown: the beacon can only spare work, never hide a number.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from importlib import resources

from viser import _messages

SCRIPT = resources.files("app.lab").joinpath("seen.js").read_text(encoding="utf-8")

MARKED = ("matrices", "split")
"""The marked panels (``data-dl-see``): the matrices table, the torque split."""

VERSION = "v1"
"""The first line of a report (another first line: the report is ignored)."""

MAX_NAMES = 64
"""At most this many names are read from one report."""

TITLE = "title:"


def marker(name: str) -> str:
    """The attribute that marks an HTML panel as :data:`MARKED` ``name``."""
    if name not in MARKED:
        raise ValueError(f"not a marked panel: {name!r}")
    return f'data-dl-see="{name}"'


def parse(value: object, titles: dict[str, str]) -> frozenset[str] | None:
    """The names a page reports shown (``titles``: plot title → plot name), or None when the
    report is not one (then everything counts as shown)."""
    if not isinstance(value, str):
        return None
    lines = value.split("\n", MAX_NAMES + 1)
    if not lines or lines[0] != VERSION:
        return None
    names = set()
    for line in lines[1 : MAX_NAMES + 1]:
        if line in MARKED:
            names.add(line)
        elif line.startswith(TITLE) and line[len(TITLE) :] in titles:
            names.add(titles[line[len(TITLE) :]])
    return frozenset(names)


class Seen:
    """One tab's view of what its page shows.

    Args:
        on_shown: called with the names that have just come into view (on viser's thread;
            the tab shows them then, as they are now).
    """

    def __init__(self, on_shown: Callable[[frozenset[str]], None]):
        self._on_shown = on_shown
        self._lock = threading.Lock()
        self.names: frozenset[str] | None = None  # None: not known, everything counts as shown
        self.titles: dict[str, str] = {}  # plot title (as the page shows it) → plot name

    def shows(self, name: str) -> bool:
        """Whether the page shows ``name`` (True until it has said what it shows)."""
        names = self.names
        return names is None or name in names

    def install(self, client, gui, titles: dict[str, str]) -> None:
        """Add the hidden input to ``gui`` (a tab's freshly reset panel) and send the page the
        script that reports into it; ``titles`` maps the plots' titles to their names. What
        was known of the page is forgotten: its panel is new."""
        with self._lock:
            self.names, self.titles = None, dict(titles)
        box = gui.add_text("seen", initial_value="", visible=False)
        box.on_update(lambda _event: self.take(box.value))
        source = SCRIPT.replace("__UUID__", box._impl.uuid)
        client._websock_connection.queue_message(_messages.RunJavascriptMessage(source=source))

    def take(self, value: object) -> None:
        """Read a report; tell ``on_shown`` what came into view."""
        with self._lock:
            names = parse(value, self.titles)
            if names is None:
                return
            before, self.names = self.names, names
        new = names if before is None else names - before
        if new and before is not None:
            self._on_shown(new)
