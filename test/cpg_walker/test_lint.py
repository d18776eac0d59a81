"""The whole tree passes the linter (ruff, pinned in requirements-dev.txt; rules in ruff.toml)."""

import subprocess

from conftest import REPO_ROOT, VENV_BIN


def test_the_tree_passes_ruff():
    ruff = VENV_BIN / 'ruff'
    assert ruff.is_file(), f'{ruff} missing: run `make venv` (requirements-dev.txt pins ruff)'
    result = subprocess.run([str(ruff), 'check', '--no-cache', '--output-format', 'concise',
                             str(REPO_ROOT)], capture_output=True, text=True, cwd=REPO_ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
