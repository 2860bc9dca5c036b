"""Long jobs run in a bounded pool of worker processes (``app.jobs``), never in the serving
process: limits per owner and for the pool, a timeout that kills, a lower priority; the API's
large batches and the lab's operation count go through it."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.dynamics import coriolis_matrix, gravity_vector, load_robot, mass_matrix
from app.jobs import BusyError, JobPool, JobTimeoutError, shared_pool
from app.web import create_app
from app.web.routers.dynamics import INLINE_NUMBERS

pytestmark = pytest.mark.slow  # process pools


def worker_facts() -> tuple[int, int]:
    return os.getpid(), os.getpriority(os.PRIO_PROCESS, 0)


@pytest.fixture(scope="module")
def pool():
    p = JobPool(workers=1, queue=2, per_owner=1)
    p.start()
    yield p
    p.shutdown()


def test_jobs_run_in_another_process_at_a_lower_priority(pool):
    pid, nice = pool.run("a", worker_facts)
    assert pid != os.getpid()
    assert nice >= os.getpriority(os.PRIO_PROCESS, 0) + 10 or nice == 19


def test_one_owner_one_job_and_a_bounded_queue(pool):
    first = pool.submit("a", time.sleep, 1.0)
    with pytest.raises(BusyError) as owner:
        pool.submit("a", time.sleep, 0.0)
    assert owner.value.reason == "owner"
    assert "cálculo longo" in owner.value.text("pt") and "long computation" in owner.value.text(
        "en"
    )
    second = pool.submit("b", time.sleep, 0.0)  # another owner still gets in: queue of 2
    with pytest.raises(BusyError) as full:
        pool.submit("c", time.sleep, 0.0)
    assert full.value.reason == "queue"
    first.result(timeout=30)
    second.result(timeout=30)
    deadline = time.time() + 10
    while pool.in_pool and time.time() < deadline:  # released by the futures' callbacks
        time.sleep(0.01)
    assert pool.run("c", worker_facts)[0] != os.getpid()  # room again


def test_a_job_past_its_timeout_is_killed_and_the_pool_goes_on(pool):
    pid_before, _ = pool.run("a", worker_facts)
    with pytest.raises(JobTimeoutError) as e:
        pool.run("a", time.sleep, 60.0, timeout=0.5)
    assert "0.5 s" in e.value.text("en") and "0,5 s" in e.value.text("pt")
    with pytest.raises(ProcessLookupError):
        for _ in range(50):
            os.kill(pid_before, 0)
            time.sleep(0.1)
    pid_after, _ = pool.run("a", worker_facts)
    assert pid_after != pid_before


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(), raise_server_exceptions=False) as c:
        yield c


def test_a_large_api_batch_is_computed_in_a_worker_with_the_engines_numbers(client):
    puma = load_robot("puma560")
    rng = np.random.default_rng(3)
    q, qd = rng.uniform(-1, 1, (300, puma.n)), rng.normal(size=(300, puma.n))
    assert 2 * q.size > INLINE_NUMBERS  # too large for the server's own threads
    done = shared_pool().done
    r = client.post("/api/robots/puma560/dynamics", json={"q": q.tolist(), "qd": qd.tolist()})
    assert r.status_code == 200, r.text
    assert shared_pool().done == done + 1  # it went through the pool
    out = r.json()
    assert out["batch"] == 300
    np.testing.assert_allclose(out["M"], mass_matrix(puma, q), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(
        out["C"]["slides"], coriolis_matrix(puma, q, qd, form="slides"), rtol=1e-12, atol=1e-12
    )
    np.testing.assert_allclose(out["G"], gravity_vector(puma, q), rtol=1e-12, atol=1e-12)


def test_a_large_invalid_batch_gets_the_same_422_from_the_worker(client):
    q = [[0.0] * 6] * 200 + [[0.0] * 5]
    r = client.post("/api/robots/puma560/dynamics", json={"q": q})
    assert r.status_code == 422 and "same length" in r.json()["detail"]
    r = client.post("/api/robots/puma560/dynamics", content=b"[" + b"0," * 1000 + b"]")
    assert r.status_code == 422 and "not valid JSON" in r.json()["detail"]


def test_a_second_large_request_of_the_same_client_gets_429(client):
    busy = shared_pool().submit(("address", "testclient"), time.sleep, 3.0)  # its first one
    try:
        q = np.zeros((300, 6)).tolist()
        r = client.post("/api/robots/puma560/dynamics", json={"q": q})
        assert r.status_code == 429
        assert "long computation" in r.json()["detail"] and r.headers["retry-after"] == "5"
        assert "cálculo longo" in r.json()["detail_pt"]
        small = client.post("/api/robots/puma560/dynamics", json={"q": [0.0] * 6})
        assert small.status_code == 200  # small requests are not queued
    finally:
        busy.result(timeout=30)
