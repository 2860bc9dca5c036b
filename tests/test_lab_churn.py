"""Tabs that connect and leave at once cost (almost) nothing; messages reach viser's loop from
any thread safely."""

from __future__ import annotations

import asyncio
import threading
import time

import msgspec.msgpack
import pytest
import viser
from conftest import CAMERA, wait_for
from websockets.sync.client import connect

from app.lab.server import create_lab
from app.lab.viser_loop import LoopSafeEvent
from app.lab.viser_loop import install as install_loop_safe

pytestmark = [
    pytest.mark.slow,  # a real viser server on a socket
    pytest.mark.skipif(
        not viser.__version__.startswith("1.1."), reason="speaks viser 1.1's protocol"
    ),
]


def test_tabs_that_leave_at_once_are_never_built_and_leave_nothing():
    lab = create_lab("127.0.0.1", 0, simulate=False)
    try:
        url = f"ws://127.0.0.1:{lab.port}"
        for _ in range(60):  # a burst: connect, say hello, close
            with connect(url, subprotocols=["viser-v1.1.1"], max_size=None) as ws:
                ws.send(msgspec.msgpack.encode(CAMERA))
        wait_for(lambda: not lab.tabs, 120, "every session freed")
        wait_for(lambda: not lab._builds, 120, "the build queue drained")
        assert lab.builds_skipped > 0  # tabs gone before their turn cost a queue entry only
        wait_for(
            lambda: len(lab.classroom) == 0, 60, "no arm left behind (a build in progress ends)"
        )
        # A tab that stays is built as usual after the burst.
        with connect(url, subprotocols=["viser-v1.1.1"], max_size=None) as ws:
            ws.send(msgspec.msgpack.encode(CAMERA))
            (cid,) = wait_for(lambda: list(lab.tabs), 60, "the staying tab's session")
            session = lab.tabs[cid]
            wait_for(lambda: session.matrices is not None, 60, "its panel built")
        wait_for(lambda: not lab.tabs, 60, "its session freed")
    finally:
        lab.stop()


def test_a_tab_whose_disconnect_ran_before_it_was_listed_is_freed(monkeypatch):
    """viser runs a client's connect and disconnect callbacks on its thread pool: a tab that
    closes while its connect callback is still making it (here made slow on purpose, as a
    loaded machine makes it) has its disconnect run first; it must not stay listed."""
    import app.lab.server as lab_server

    made = threading.Event()

    class SlowTab(lab_server.Tab):
        def __init__(self, *args, **kwargs):
            time.sleep(0.5)  # the browser has closed by now and viser's disconnect has run
            super().__init__(*args, **kwargs)
            made.set()

    monkeypatch.setattr(lab_server, "Tab", SlowTab)
    lab = create_lab("127.0.0.1", 0, simulate=False)
    try:
        with connect(
            f"ws://127.0.0.1:{lab.port}", subprotocols=["viser-v1.1.1"], max_size=None
        ) as ws:
            ws.send(msgspec.msgpack.encode(CAMERA))
            time.sleep(0.1)  # the camera message arrived: the connect callback is running
        assert made.wait(20), "the tab was never made"
        wait_for(lambda: not lab.tabs, 20, "the tab freed")
    finally:
        lab.stop()


def test_a_loop_safe_event_wakes_its_waiter_and_takes_sets_from_other_threads():
    loop = asyncio.new_event_loop()
    errors: list[BaseException] = []
    woken = []
    stop = threading.Event()

    async def waiter(event: LoopSafeEvent):
        while not stop.is_set():
            try:
                await asyncio.wait_for(event.wait(), 0.05)
                woken.append(1)
            except TimeoutError:
                pass
            event.clear()

    event = LoopSafeEvent()
    thread = threading.Thread(target=loop.run_until_complete, args=(waiter(event),))
    thread.start()

    def hammer():
        try:
            for _ in range(20_000):
                event.set()  # what viser's push does from the lab's threads
                loop.call_soon_threadsafe(event.set)
        except BaseException as e:  # noqa: BLE001 (the race raised RuntimeError here)
            errors.append(e)

    threads = [threading.Thread(target=hammer) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    time.sleep(0.2)
    stop.set()
    thread.join(timeout=10)
    loop.close()
    assert errors == []
    assert len(woken) > 0


def test_viser_buffers_get_the_loop_safe_event():
    from viser.infra._async_message_buffer import AsyncMessageBuffer

    assert install_loop_safe()
    loop = asyncio.new_event_loop()
    try:
        buffer = AsyncMessageBuffer(loop, persistent_messages=False)
        assert isinstance(buffer.message_event, LoopSafeEvent)
        assert isinstance(buffer.flush_event, LoopSafeEvent)
    finally:
        loop.close()
