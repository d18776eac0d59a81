"""The README's set-up commands, the Makefile targets behind them and CI agree."""

import os
from pathlib import Path
import shutil
import subprocess

from conftest import REPO_ROOT
from conftest import source_environment
import pytest

FUTURE_S = 3600.0

pytestmark = pytest.mark.skipif(shutil.which('make') is None, reason='make is not installed')


def dry_run(target, venv, *variables):
    """Return the commands `make -n target` would run with the venv at venv."""
    result = subprocess.run(
        ['make', '--no-print-directory', '-n', '-C', str(REPO_ROOT), target, f'VENV={venv}',
         'PYTHON=python3', *variables], env=source_environment(), capture_output=True,
        text=True, check=True, stdin=subprocess.DEVNULL)
    return result.stdout.splitlines()


def fake_venv(tmp_path, stamp_offset_s):
    """A venv directory whose interpreter exists and whose stamps are offset from now.

    Args:
        tmp_path: directory to create it in.
        stamp_offset_s: seconds added to the current time for both stamps' mtimes.

    Returns:
        Path of the venv.
    """
    venv = tmp_path / 'venv'
    (venv / 'bin').mkdir(parents=True)
    (venv / 'bin' / 'python').touch()
    for stamp in ('.cpg_walker-requirements.stamp', '.cpg_walker-install.stamp'):
        (venv / stamp).touch()
        when = os.path.getmtime(venv / stamp) + stamp_offset_s
        os.utime(venv / stamp, (when, when))
    return venv


def test_readme_starts_with_the_run_and_test_commands():
    first, second = (REPO_ROOT / 'README.md').read_text().splitlines()[:2]
    assert first.split('#')[0].split() == ['make', 'run']
    assert second.split('#')[0].split() == ['make', 'test']


def test_ci_runs_the_readme_test_command_strictly():
    script = REPO_ROOT / '.ci' / 'run'
    lines = [line.strip() for line in script.read_text().splitlines()]
    commands = [line for line in lines if line and not line.startswith('#')]
    assert lines[0] == '#!/usr/bin/env bash'
    assert 'set -euo pipefail' in commands
    assert commands[-1] == 'make test'
    assert os.access(script, os.X_OK)


def test_a_fresh_venv_gets_requirements_then_the_non_editable_package(tmp_path):
    venv = tmp_path / 'venv'
    commands = dry_run('test', venv)
    assert commands[0] == f'python3 -m venv {venv}'
    requirements = commands.index(
        f'{venv}/bin/python -m pip install --quiet -r requirements.txt -r requirements-dev.txt')
    package = commands.index(
        f'{venv}/bin/python -m pip install --quiet --no-deps --force-reinstall .')
    assert requirements < package
    assert commands[-1] == f'AMENT_PREFIX_PATH={venv} {venv}/bin/python -m pytest test -q '


def test_test_fast_deselects_the_slow_tests(tmp_path):
    venv = fake_venv(tmp_path, FUTURE_S)
    assert dry_run('test-fast', venv) == [
        f"AMENT_PREFIX_PATH={venv} {venv}/bin/python -m pytest test -q -m 'not slow' "]


def test_an_up_to_date_venv_is_not_touched(tmp_path):
    venv = fake_venv(tmp_path, FUTURE_S)
    assert dry_run('test', venv, 'PYTEST_ARGS=-x') == [
        f'AMENT_PREFIX_PATH={venv} {venv}/bin/python -m pytest test -q -x']


def test_changed_sources_reinstall_the_package_but_not_the_requirements(tmp_path):
    venv = fake_venv(tmp_path, FUTURE_S)
    install_stamp = venv / '.cpg_walker-install.stamp'
    os.utime(install_stamp, (0.0, 0.0))
    commands = dry_run('venv', venv)
    assert f'{venv}/bin/python -m pip install --quiet --no-deps --force-reinstall .' in commands
    assert not [command for command in commands if '-r requirements.txt' in command]
    assert commands[-1] == f'touch {install_stamp}'


def test_make_run_starts_the_cpg_walker_run_command(tmp_path):
    venv = fake_venv(tmp_path, FUTURE_S)
    command = ' '.join(dry_run('run', venv, 'ARGS=--help', 'AMENT_PREFIX_PATH='))
    assert command.split()[-3:] == [f'{venv}/bin/cpg-walker', 'run', '--help']
    assert command.startswith(f'AMENT_PREFIX_PATH={Path(venv)} ')
