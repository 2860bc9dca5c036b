"""The signing key of students' tokens and teachers' sessions is kept (app.server.app_secret):
in the data folder (a file only its owner reads) or given by ``DINAMICA_SECRET``, so that a
restart of the server signs nobody out; and a teacher's cookie made before a restart still
opens their pages after it (a real server, twice, on one data folder)."""

from __future__ import annotations

import re
import stat

import httpx
import pytest

from app.server import SECRET_ENV, SECRET_FILE, app_secret, start


def test_the_key_is_made_once_in_the_data_folder_readable_by_its_owner_only(tmp_path, monkeypatch):
    monkeypatch.delenv(SECRET_ENV, raising=False)
    first = app_secret(tmp_path / "data")
    path = tmp_path / "data" / SECRET_FILE
    assert len(first) == 32 and path.read_text().strip() == first.hex()
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
    assert app_secret(tmp_path / "data") == first  # read back, not drawn again
    assert app_secret(None) is None  # no folder: a key per process
    path.write_text("00ff\n")
    with pytest.raises(ValueError, match="damaged"):
        app_secret(tmp_path / "data")


def test_the_environment_gives_the_key_instead(tmp_path, monkeypatch):
    monkeypatch.setenv(SECRET_ENV, "a shared key of the department")
    assert app_secret(tmp_path) == b"a shared key of the department"
    assert not (tmp_path / SECRET_FILE).exists()
    monkeypatch.setenv(SECRET_ENV, "short")
    with pytest.raises(ValueError, match="16"):
        app_secret(tmp_path)


@pytest.mark.slow  # two real servers on sockets
def test_a_teacher_stays_signed_in_across_a_restart(tmp_path, monkeypatch):
    monkeypatch.delenv(SECRET_ENV, raising=False)
    servers = start("127.0.0.1", 0, data_dir=tmp_path)
    try:
        store = servers.lab.store
        store.add_teacher("ana@escola.br", "a senha da professora")
        klass = store.create_class("Turma do reinício", teacher_id=store.teachers()[0].id)
        with httpx.Client(base_url=servers.url, follow_redirects=True, timeout=30) as web:
            r = web.post(
                "/teacher/signin",
                data={"email": "ana@escola.br", "password": "a senha da professora"},
            )
            assert r.status_code == 200 and klass.code in r.text
            cookie = web.cookies["dinamica_teacher"]
    finally:
        servers.stop()
    servers = start("127.0.0.1", 0, data_dir=tmp_path)
    try:
        with httpx.Client(base_url=servers.url, timeout=30) as web:
            web.cookies.set("dinamica_teacher", cookie)
            r = web.get(f"/teacher/classes/{klass.code}")
            assert r.status_code == 200, r.text
            assert re.search(rf">\s*{klass.code}\s*<", r.text)
    finally:
        servers.stop()
