"""Every text the app shows is data (``app/texts/<lang>/*.yaml``, read by :mod:`app.i18n`).

- the real folder loads: every key in pt and en, the same ``{placeholders}``, no empty text;
- a broken copy (a key missing in one language, a renamed placeholder, a key in two files) is
  refused with a message naming the key;
- changing a text in a copy of the data changes what the app shows, with no Python touched
  (``use_folder`` in this process; ``DINAMICA_TEXTS`` for a real server in a process of its own);
- every key the code asks for (``t("key", …)``, ``Text("key")``, known ``f"prefix_{code}"``
  families) exists.
"""

from __future__ import annotations

import ast
import contextlib
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest
import yaml
from fastapi.testclient import TestClient

from app import i18n
from app.i18n import LANGUAGES, TEXT, TextsError, placeholders, read_folder, t, use_folder

REPO = Path(__file__).resolve().parents[1]
APP = REPO / "app"


# ================================================================= the real data
def test_every_text_has_both_languages_and_the_same_fields():
    for key, entry in TEXT.items():
        assert set(entry) == set(LANGUAGES), key
        assert all(entry[lang].strip() for lang in LANGUAGES), key
        assert placeholders(entry["pt"]) == placeholders(entry["en"]), key


def test_the_real_folder_loads_with_the_texts_moved_out_of_python():
    texts = read_folder(APP / "texts")
    assert texts == TEXT  # what the app uses is that folder
    names = {p.name for p in (APP / "texts" / "pt").glob("*.yaml")}
    assert {"lab.yaml", "classroom.yaml", "web.yaml", "lessons.yaml"} <= names
    assert names == {p.name for p in (APP / "texts" / "en").glob("*.yaml")}
    for key in ("status_ready", "classroom_diverged", "start_tagline", "answer_empty"):
        assert key in texts, key


def test_every_text_file_is_packaged():
    pyproject = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    assert '"texts/*/*.yaml"' in pyproject
    assert not list((APP / "texts").glob("*/*/*.yaml")), "a subfolder needs its package-data line"


# ================================================================= broken copies are refused
@pytest.fixture
def texts_copy(tmp_path):
    """A copy of app/texts; the real folder is read again afterwards."""
    folder = tmp_path / "texts"
    shutil.copytree(APP / "texts", folder)
    try:
        yield folder
    finally:
        use_folder(i18n.TEXTS_DIR)


def _edit(path: Path, change) -> None:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    change(data)
    path.write_text(yaml.safe_dump(data, allow_unicode=True, sort_keys=False), encoding="utf-8")


def test_a_key_missing_in_portuguese_is_refused(texts_copy):
    _edit(texts_copy / "pt" / "web.yaml", lambda d: d.pop("start_tagline"))
    with pytest.raises(TextsError, match="'start_tagline'.*en text but no pt"):
        read_folder(texts_copy)


def test_a_key_missing_in_english_is_refused(texts_copy):
    _edit(texts_copy / "en" / "classroom.yaml", lambda d: d.pop("classroom_diverged"))
    with pytest.raises(TextsError, match="'classroom_diverged' has no en text"):
        read_folder(texts_copy)


def test_a_renamed_placeholder_is_refused(texts_copy):
    def rename(d):
        assert d["status_ready"] == "Pronto: {title}."
        d["status_ready"] = "Pronto: {titulo}."

    _edit(texts_copy / "pt" / "lab.yaml", rename)
    with pytest.raises(TextsError, match=r"'status_ready': placeholders differ.*titulo.*title"):
        read_folder(texts_copy)


def test_a_key_in_two_files_is_refused(texts_copy):
    for lang in LANGUAGES:  # in both languages, so that only the duplicate is wrong
        _edit(texts_copy / lang / "web.yaml", lambda d: d.update(status_ready="x {title}"))
    with pytest.raises(TextsError, match=r"web\.yaml: 'status_ready' is also in lab\.yaml"):
        read_folder(texts_copy)


def test_a_text_that_is_not_a_string_is_refused(texts_copy):
    _edit(texts_copy / "pt" / "lessons.yaml", lambda d: d.update(answer_empty=["a", "b"]))
    with pytest.raises(TextsError, match="'answer_empty' must be a text"):
        read_folder(texts_copy)


def test_a_refused_folder_leaves_the_texts_in_use(texts_copy):
    _edit(texts_copy / "pt" / "web.yaml", lambda d: d.pop("start_tagline"))
    before = dict(TEXT)
    with pytest.raises(TextsError):
        use_folder(texts_copy)
    assert TEXT == before


# ================================================================= a changed text is shown
NEW_TAGLINE = "Laboratório de dinâmica (texto mudado num arquivo de dados)"
NEW_READY = "Tudo pronto, {title}!"


def _reword(folder: Path) -> None:
    _edit(folder / "pt" / "web.yaml", lambda d: d.update(start_tagline=NEW_TAGLINE))
    _edit(folder / "pt" / "lab.yaml", lambda d: d.update(status_ready=NEW_READY))
    _edit(folder / "pt" / "lessons.yaml", lambda d: d.update(answer_empty="nada foi digitado"))
    _edit(folder / "pt" / "classroom.yaml", lambda d: d.update(classroom_diverged="Divergiu!"))


def test_changing_a_portuguese_text_changes_what_the_app_shows(texts_copy):
    from app.classroom import DIVERGED
    from app.lessons.exercises import AnswerError, parse_answer
    from app.web import Settings, create_app

    english = t("status_ready", "en", title="2R")
    _reword(texts_copy)
    use_folder(texts_copy)
    assert t("status_ready", "pt", title="2R") == "Tudo pronto, 2R!"
    assert t("status_ready", "en", title="2R") == english  # only the Portuguese text changed
    assert DIVERGED["pt"] == "Divergiu!"
    with pytest.raises(AnswerError) as refused:
        parse_answer("  ")
    assert refused.value.say("pt") == "nada foi digitado"
    with TestClient(create_app(Settings(robots=("planar_2r",)))) as client:
        page = client.get("/")
        assert page.status_code == 200 and NEW_TAGLINE in page.text
        assert NEW_TAGLINE not in client.get("/", params={"lang": "en"}).text
    use_folder(i18n.TEXTS_DIR)
    with TestClient(create_app(Settings(robots=("planar_2r",)))) as client:
        assert NEW_TAGLINE not in client.get("/").text
        assert t("start_tagline", "pt") in client.get("/").text


SERVER = """
import sys, threading
import uvicorn
from app.web import Settings, create_app

port = int(sys.argv[1])
app = create_app(Settings(robots=("planar_2r",)))
server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning"))

def stop_when_the_test_lets_go():  # stdin closes when the test is done (or dies)
    sys.stdin.read()
    server.should_exit = True

threading.Thread(target=stop_when_the_test_lets_go, daemon=True).start()
deadline = threading.Timer(60.0, lambda: setattr(server, "should_exit", True))
deadline.daemon = True
deadline.start()  # and in any case after a minute
server.run()
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_server_started_with_DINAMICA_TEXTS_shows_the_changed_text(texts_copy):
    _reword(texts_copy)
    port = _free_port()
    env = {**os.environ, "DINAMICA_TEXTS": str(texts_copy), "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen(
        [sys.executable, "-c", SERVER, str(port)],
        cwd=REPO,
        env=env,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        page = None
        deadline = time.monotonic() + 60
        while page is None and time.monotonic() < deadline:
            assert proc.poll() is None, proc.communicate()
            with contextlib.suppress(httpx.HTTPError):
                page = httpx.get(f"http://127.0.0.1:{port}/", timeout=2)
            time.sleep(0.05)
        assert page is not None, "the server never answered"
        assert page.status_code == 200 and NEW_TAGLINE in page.text
        assert page.headers["content-language"] == "pt-BR"
        english = httpx.get(f"http://127.0.0.1:{port}/?lang=en", timeout=5).text
        assert NEW_TAGLINE not in english and t("start_tagline", "en") in english
        proc.stdin.close()  # the server stops by itself
        assert proc.wait(timeout=15) == 0
        assert "Traceback" not in proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert NEW_TAGLINE not in t("start_tagline", "pt")  # this process kept the real texts


# ================================================================= the keys the code asks for
CALLS = {"t", "Text", "both", "say", "_word"}
"""Functions whose first argument is a text's key (``say`` and ``_word``: the start page's);
``i18n.t(…)`` too."""
OPEN_PREFIXES = ("engine.",)
"""Families whose codes this test does not list (the engine's errors: ``engine.<code>``, checked
with the engine): a prefix starting with one of these needs only some key that starts with it."""


def _constant(name: str) -> tuple:
    """The value of a module-level ``NAME = (…)`` literal somewhere in app/ (wherever the lab
    keeps it: engineers move these)."""
    for path in sorted(APP.rglob("*.py")):
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.Assign) and any(
                isinstance(target, ast.Name) and target.id == name for target in node.targets
            ):
                with contextlib.suppress(ValueError):
                    return tuple(ast.literal_eval(node.value))
    raise AssertionError(f"no literal {name} = (...) in app/")


def _answer_codes() -> tuple[str, ...]:
    tree = ast.parse((APP / "lessons" / "exercises.py").read_text(encoding="utf-8"))
    return tuple(
        sorted(
            {
                node.args[0].value
                for node in ast.walk(tree)
                if isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id == "AnswerError"
                and node.args
                and isinstance(node.args[0], ast.Constant)
            }
        )
    )


KINDS = ("revolute", "mixed")  # app/lab/panels.py _units, app/lab/analysis.py _kind
COSTS = ("rnea_mul", "rnea_add", "lagrange_mul", "lagrange_add")  # app/lab/analysis.py


def _prefixes() -> dict[str, tuple[str, ...]]:
    """Each ``f"prefix{code}"`` family of keys and its codes (from the app where it names them)."""
    from app.web.routers.inertia import ABOUT

    return {
        "controller_": _constant("CONTROLLERS"),
        "form_": _constant("C_FORMS"),
        "shape_": _constant("SHAPES"),
        "drift_correction_": _constant("DRIFT_CORRECTIONS"),
        "load_": _constant("LOADS"),
        "units_M_": KINDS,
        "units_C_": KINDS,
        "units_torque_": KINDS,
        "unit_M_": KINDS,
        "unit_tau_": KINDS,
        "unit_qdd_": KINDS,
        "rnea_where_": ("forward", "backward"),
        "id_": ("M", "Cqd", "G", "JT"),  # the spatial-operator identities (analysis.py pairs)
        "uses_": ("G", "JT_v", "J_x", "Jdot_x"),  # app/lab/uses_panel.py
        "cost_row_": COSTS,
        "what_": COSTS,
        "jobs_busy_": ("owner", "queue"),  # app/jobs.py BusyError reasons
        "answer_": _answer_codes(),
        "inertia_about_": tuple(ABOUT),
        "start_view_": ("planar", "spatial"),  # a robot.yaml's view (app/dynamics/library.py)
        "start_kind_": ("arm", "free_body"),  # and its kind
    }


def _keys_asked_for() -> tuple[set[tuple[str, str]], set[tuple[str, str]]]:
    """({(key, where)}, {(prefix, where)}) of every key literal and key prefix in app/."""
    keys, prefixes = set(), set()

    def visit(arg: ast.expr, where: str) -> None:
        if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
            keys.add((arg.value, where))
        elif isinstance(arg, ast.IfExp):
            visit(arg.body, where)
            visit(arg.orelse, where)
        elif isinstance(arg, ast.JoinedStr) and arg.values:
            first = arg.values[0]
            if isinstance(first, ast.Constant):
                prefixes.add((first.value, where))
        elif isinstance(arg, ast.BinOp) and isinstance(arg.op, ast.Add):
            if isinstance(arg.left, ast.Constant) and isinstance(arg.left.value, str):
                prefixes.add((arg.left.value, where))

    for path in sorted(APP.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call) or not node.args:
                continue
            func = node.func
            if (isinstance(func, ast.Name) and func.id in CALLS) or (
                isinstance(func, ast.Attribute)
                and func.attr == "t"
                and isinstance(func.value, ast.Name)
                and func.value.id == "i18n"
            ):
                visit(node.args[0], f"{path.relative_to(REPO)}:{node.lineno}")
    return keys, prefixes


def test_every_key_the_code_asks_for_exists():
    keys, prefixes = _keys_asked_for()
    assert len({key for key, _ in keys}) > 200  # the scan sees the lab's texts too
    missing = sorted(f"{key!r} ({where})" for key, where in keys if key not in TEXT)
    assert not missing, "keys with no text: " + ", ".join(missing)
    known = _prefixes()
    open_ = {(prefix, where) for prefix, where in prefixes if prefix.startswith(OPEN_PREFIXES)}
    for prefix, where in sorted(open_):
        assert any(key.startswith(prefix) for key in TEXT), f"no key {prefix}… ({where})"
    unknown = sorted(
        f"{prefix!r} ({where})" for prefix, where in prefixes - open_ if prefix not in known
    )
    assert not unknown, (
        "keys built from a prefix this test does not know (add its codes to _prefixes): "
        + ", ".join(unknown)
    )
    used = {prefix for prefix, _ in prefixes}
    for prefix, codes in known.items():
        assert codes, prefix
        absent = [prefix + code for code in codes if prefix + code not in TEXT]
        assert not absent, f"{prefix}…: no text for {absent}"
        assert prefix in used, f"the prefix {prefix!r} is no longer used: drop it from _prefixes"
