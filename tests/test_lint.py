"""The code stays lint-clean (ruff, configured in pyproject.toml to allow the lecture's names)."""

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow  # it starts a process (ruff)
def test_ruff_check_is_clean():
    if shutil.which("ruff") is None:
        try:
            import ruff  # noqa: F401
        except ImportError:
            pytest.skip("ruff not installed: pip install -e '.[test]'")
    result = subprocess.run(
        [sys.executable, "-m", "ruff", "check", "app", "tests", "bench"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_no_test_module_imports_another():
    """What test modules share lives in tests/conftest.py, not in another test module."""
    tests = ROOT / "tests"
    modules = {path.stem for path in tests.glob("test_*.py")}
    found = []
    for path in sorted(tests.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top in modules or name.startswith("tests.test_"):
                    found.append(f"{path.name}:{node.lineno} imports {name}")
    assert not found, (
        "test modules import test modules (move the shared parts to conftest):\n" + "\n".join(found)
    )
