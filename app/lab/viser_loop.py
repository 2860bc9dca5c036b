"""A thread-safe hand-off of messages to viser's event loop.

viser 1.1.1's per-connection message buffer (``viser.infra._async_message_buffer.AsyncMessageBuffer``)
is written from any thread (the lab writes from the classroom's thread and from viser's callback
pool), and its ``push`` calls ``message_event.set()`` directly, besides scheduling the same call on
the loop with ``call_soon_threadsafe``. ``asyncio.Event.set`` walks the event's waiters, a deque
that only the loop's thread may touch; called from another thread while the loop adds or removes
a waiter it raises ``RuntimeError: deque mutated during iteration`` in the writing thread (seen in
an attack on loopback: one tab lost an update).

:func:`install` gives every buffer created from then on a :class:`LoopSafeEvent`: from another
thread ``set()`` only marks the event set (what viser reads synchronously) and leaves waking the
waiters to the loop, which viser's own ``call_soon_threadsafe(event.set)`` does right after; in
the loop's thread it wakes every waiter, as ``asyncio.Event`` does. Pinned to viser 1.1 (the
attribute names are checked; another version is left alone, with a warning).
"""

from __future__ import annotations

import asyncio
import dataclasses
import functools
import logging

log = logging.getLogger(__name__)


class LoopSafeEvent(asyncio.Event):
    """An :class:`asyncio.Event` whose ``set()`` may be called from any thread (see the module
    docstring): outside the loop it only marks the event; inside, it wakes the waiters even if
    another thread marked it already."""

    def set(self) -> None:
        try:
            asyncio.get_running_loop()
        except RuntimeError:  # not the loop's thread: never touch the waiters here
            self._value = True
            return
        self._value = True
        for waiter in self._waiters:
            if not waiter.done():
                waiter.set_result(True)


def install() -> bool:
    """Make viser's message buffers use :class:`LoopSafeEvent` (idempotent). False if this
    viser does not have the expected buffer (nothing changed)."""
    try:
        from viser.infra import _async_message_buffer as buffers
    except ImportError:
        log.warning("viser's message buffer not found: thread-safe hand-off not installed")
        return False
    cls = buffers.AsyncMessageBuffer
    if getattr(cls, "_dinamica_loop_safe", False):
        return True
    names = {f.name for f in dataclasses.fields(cls)}
    if not {"message_event", "flush_event"} <= names:
        log.warning("viser's message buffer changed: thread-safe hand-off not installed")
        return False
    original = cls.__init__

    @functools.wraps(original)
    def init(self, *args, **kwargs):
        original(self, *args, **kwargs)
        for name in ("message_event", "flush_event"):
            old = getattr(self, name)
            new = LoopSafeEvent()
            if old.is_set():
                new._value = True
            setattr(self, name, new)

    cls.__init__ = init
    cls._dinamica_loop_safe = True
    return True
