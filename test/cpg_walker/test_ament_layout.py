"""The package installs as a ROS 2 ament_python package: index marker, share files, shims.

pip (non-editable, into a temporary prefix) and colcon (with and without --symlink-install)
must all give the layout that `ros2 run` and ament_index_python rely on.
"""

import importlib.metadata
import os
from pathlib import Path
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree

from ament_index_python.packages import get_package_prefix
from ament_index_python.packages import get_package_share_directory
from ament_index_python.packages import get_packages_with_prefixes
from ament_index_python.resources import get_resource
from conftest import REPO_ROOT
from conftest import source_environment
from conftest import VENV_BIN
import pytest

PACKAGE = 'cpg_walker'
NODE_EXECUTABLES = {
    'walker_sim': 'cpg_walker.nodes.walker_sim_node:main',
    'cpg_controller': 'cpg_walker.nodes.cpg_controller_node:main',
    'gait_supervisor': 'cpg_walker.nodes.gait_supervisor_node:main',
    'scenario_player': 'cpg_walker.nodes.scenario_player_node:main',
    'bag_recorder': 'cpg_walker.nodes.bag_recorder_node:main',
    'bag_replay': 'cpg_walker.nodes.bag_replay_node:main',
}
CONSOLE_SCRIPTS = {**NODE_EXECUTABLES, 'cpg-walker': 'cpg_walker.cli:main'}
SHARE_GLOBS = ('config/*.yaml', 'config/scenarios/*.yaml', 'config/pushoff/*.yaml',
               'launch/*.launch.py', 'reference/*')
EXEC_DEPENDS = {
    'rclpy', 'std_msgs', 'sensor_msgs', 'geometry_msgs', 'nav_msgs', 'diagnostic_msgs',
    'visualization_msgs', 'rosgraph_msgs', 'python3-numpy', 'python3-scipy', 'python3-yaml',
    'python3-matplotlib',
}
TEST_DEPENDS = {'python3-pytest', 'ament_index_python'}
INSTALL_TIMEOUT_S = 300
# pip's console-script header when the interpreter path is too long for a #! line.
PIP_LONG_SHEBANG = "'''exec' "
UNCOPIED = ('.git', '.venv', 'build', 'install', 'log', 'runs', '__pycache__', '*.egg-info',
            '.pytest_cache')


def copy_source(target):
    """Copy the working tree (without VCS data, venvs and build output) to target."""
    shutil.copytree(REPO_ROOT, target, ignore=shutil.ignore_patterns(*UNCOPIED), symlinks=True)
    return target


def run_timed(argv, cwd, env):
    """Run a command to completion; fail the test with its output when it fails.

    Returns:
        Wall time in seconds.
    """
    started = time.monotonic()
    result = subprocess.run([str(arg) for arg in argv], cwd=cwd, env=env, capture_output=True,
                            text=True, timeout=INSTALL_TIMEOUT_S, stdin=subprocess.DEVNULL)
    elapsed = time.monotonic() - started
    assert result.returncode == 0, (
        f'{argv} failed with {result.returncode}:\n{result.stdout}\n{result.stderr}')
    return elapsed


def build_environment(tmp_path):
    """Environment for pip and colcon: this venv's bin first, no user-level colcon defaults."""
    env = source_environment()
    del env['PYTHONPATH']
    env['PATH'] = os.pathsep.join([str(VENV_BIN), env.get('PATH', '')])
    env['COLCON_HOME'] = str(tmp_path / 'colcon_home')
    env['PIP_NO_INPUT'] = '1'
    return env


def distribution_dirs(prefix):
    """Directories that hold the installed distribution metadata below an install prefix."""
    version = f'python{sys.version_info.major}.{sys.version_info.minor}'
    site = prefix / 'lib' / version / 'site-packages'
    links = sorted(site.glob('*.egg-link'))
    return [Path(link.read_text().splitlines()[0]) for link in links] + [site]


def installed_distribution(prefix):
    """Return the cpg_walker distribution installed below prefix."""
    found = [dist for dist in importlib.metadata.distributions(path=[
        str(directory) for directory in distribution_dirs(prefix)])
        if dist.metadata['Name'].replace('-', '_') == PACKAGE]
    assert len(found) == 1, f'expected one {PACKAGE} distribution below {prefix}, got {found}'
    return found[0]


def script_interpreter(script):
    """Return the interpreter a console script starts (plain or pip's long-path form)."""
    lines = script.read_text().splitlines()
    if lines[0] == '#!/bin/sh' and lines[1].startswith(PIP_LONG_SHEBANG):
        return Path(lines[1].split()[1])
    return Path(lines[0].removeprefix('#!').split()[0])


def shipped_files(directory, pattern):
    """Regular files matching pattern below directory, without hidden ones (like glob.glob)."""
    return {path.name for path in directory.glob(pattern)
            if path.is_file() and not path.name.startswith('.')}


def package_xml_version(source):
    return ElementTree.parse(source / 'package.xml').getroot().findtext('version')


def check_index(prefix, monkeypatch):
    """ament_index_python finds the package at prefix, as `ros2 run` would."""
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix))
    assert Path(get_package_prefix(PACKAGE)) == prefix
    assert Path(get_package_share_directory(PACKAGE)) == prefix / 'share' / PACKAGE
    content, resource_prefix = get_resource('packages', PACKAGE)
    assert (content, Path(resource_prefix)) == ('', prefix)
    assert Path(get_packages_with_prefixes()[PACKAGE]) == prefix


def check_share_files(prefix, source):
    """package.xml and every config, scenario, launch and reference file are under share/.

    Args:
        prefix: install prefix.
        source: the copy of the source tree that was installed.
    """
    share = prefix / 'share' / PACKAGE
    assert (share / 'package.xml').read_bytes() == (source / 'package.xml').read_bytes()
    for pattern in SHARE_GLOBS:
        expected = shipped_files(source, pattern)
        installed = shipped_files(share, pattern)
        assert installed == expected, pattern
        for name in expected:
            relative = Path(pattern).parent / name
            assert (share / relative).read_bytes() == (source / relative).read_bytes()


def check_executables(prefix):
    """One executable shim per node in lib/cpg_walker, exec'ing its console script in bin."""
    lib = prefix / 'lib' / PACKAGE
    assert {path.name for path in lib.iterdir()} == set(NODE_EXECUTABLES)
    for name in NODE_EXECUTABLES:
        shim = lib / name
        assert shim.is_file() and os.access(shim, os.X_OK), shim
        lines = shim.read_text().splitlines()
        assert lines[0] == '#!/bin/sh'
        assert lines[-1] == f'exec "$(dirname "$0")/../../bin/{name}" "$@"'
    for name in CONSOLE_SCRIPTS:
        script = prefix / 'bin' / name
        assert script.is_file() and os.access(script, os.X_OK), script
        assert script_interpreter(script).parent == VENV_BIN, script
    entry_points = installed_distribution(prefix).entry_points.select(group='console_scripts')
    assert {point.name: point.value for point in entry_points} == CONSOLE_SCRIPTS


def check_layout(prefix, source, monkeypatch):
    check_index(prefix, monkeypatch)
    check_share_files(prefix, source)
    check_executables(prefix)
    assert installed_distribution(prefix).version == package_xml_version(source)


@pytest.fixture(scope='module')
def pip_prefix(tmp_path_factory):
    """A real non-editable pip install of a copy of the source into a temporary prefix.

    Returns:
        (install prefix, the copy of the source that was installed).
    """
    work = tmp_path_factory.mktemp('pip')
    source = copy_source(work / 'source')
    prefix = work / 'prefix'
    installed_before = _installed_here()
    # --ignore-installed: without it pip uninstalls the copy in this venv (the one `make run`
    # uses) before installing into the other prefix.
    elapsed = run_timed([sys.executable, '-m', 'pip', 'install', '--quiet', '--no-deps',
                         '--ignore-installed', '--prefix', prefix, source], cwd=work,
                        env=build_environment(work))
    print(f'pip install --prefix took {elapsed:.1f} s')
    assert _installed_here() == installed_before, 'the install into a prefix touched this venv'
    return prefix, source


def _installed_here():
    """The console script of this interpreter's own install of the package, if any."""
    script = Path(sys.executable).parent / 'cpg-walker'
    return script.is_file()


def test_package_xml_declares_an_ament_python_package():
    root = ElementTree.parse(REPO_ROOT / 'package.xml').getroot()
    assert root.get('format') == '3'
    assert root.findtext('name') == PACKAGE
    assert root.findtext('version') == '0.1.0'
    assert root.findtext('license') == 'Apache-2.0'
    assert root.findtext('export/build_type') == 'ament_python'
    assert [node.text for node in root.iter('buildtool_depend')] == ['ament_python']
    assert {node.text for node in root.iter('exec_depend')} == EXEC_DEPENDS
    assert {node.text for node in root.iter('test_depend')} == TEST_DEPENDS
    assert root.find('maintainer').get('email')


def test_every_node_has_an_executable_shim_in_the_source_tree():
    shims = REPO_ROOT / 'shims'
    assert {path.name for path in shims.iterdir()} == set(NODE_EXECUTABLES)
    for name in NODE_EXECUTABLES:
        assert os.access(shims / name, os.X_OK), name


def test_shims_are_committed_with_the_executable_bit():
    if not (REPO_ROOT / '.git').exists() or shutil.which('git') is None:
        pytest.skip('not a git checkout')
    listing = subprocess.run(['git', 'ls-files', '-s', 'shims'], cwd=REPO_ROOT, check=True,
                             capture_output=True, text=True).stdout.splitlines()
    modes = {line.split('\t')[1].removeprefix('shims/'): line.split()[0] for line in listing}
    assert modes == {name: '100755' for name in NODE_EXECUTABLES}


def test_a_shim_passes_its_arguments_unchanged_to_the_console_script(tmp_path, source_env):
    for directory in ('bin', f'lib/{PACKAGE}', f'build/{PACKAGE}', 'linked/bin',
                      f'linked/lib/{PACKAGE}'):
        (tmp_path / directory).mkdir(parents=True)
    for name in NODE_EXECUTABLES:
        for bin_dir in (tmp_path / 'bin', tmp_path / 'linked' / 'bin'):
            fake = bin_dir / name
            fake.write_text('#!/bin/sh\nprintf "%s|" "$0" "$@"\n')
            fake.chmod(0o755)
        shim = tmp_path / 'lib' / PACKAGE / name
        shutil.copy2(REPO_ROOT / 'shims' / name, shim)
        # colcon --symlink-install links the shim in lib/ to a copy in its build directory.
        built = tmp_path / 'build' / PACKAGE / name
        shutil.copy2(REPO_ROOT / 'shims' / name, built)
        linked = tmp_path / 'linked' / 'lib' / PACKAGE / name
        linked.symlink_to(built)
        for command in (shim, linked):
            result = subprocess.run([command, '--ros-args', '-p', 'a b:=1', ''], env=source_env,
                                    capture_output=True, text=True, check=True)
            called, *args = result.stdout.split('|')
            assert Path(called).resolve() == (command.parent.parent.parent / 'bin' / name)
            assert args == ['--ros-args', '-p', 'a b:=1', '', '']


def test_requirements_pin_the_versions_installed_here():
    pins = {}
    for file in ('requirements.txt', 'requirements-dev.txt'):
        for line in (REPO_ROOT / file).read_text().splitlines():
            line = line.split('#')[0].strip()
            if line and not line.startswith('-r'):
                name, version = line.split('==')
                pins[name.split('[')[0]] = version
    assert {'ros-jazzy-rclpy', 'ros-jazzy-common-interfaces', 'rosbags', 'numpy', 'scipy',
            'numba', 'matplotlib', 'PyYAML', 'pytest', 'ruff'} <= set(pins)
    for name, version in pins.items():
        assert importlib.metadata.version(name) == version, name


def test_pip_install_gives_the_ament_layout(pip_prefix, monkeypatch):
    prefix, source = pip_prefix
    check_layout(prefix, source, monkeypatch)


def test_pip_install_puts_no_console_script_in_the_shim_directory(pip_prefix):
    prefix, _ = pip_prefix
    assert not (prefix / 'lib' / PACKAGE / 'cpg-walker').exists()
    assert sorted(os.listdir(prefix / 'bin')) == sorted(CONSOLE_SCRIPTS)


@pytest.mark.slow
@pytest.mark.parametrize('symlink_install', [False, True], ids=['copy', 'symlink'])
def test_colcon_build_gives_the_ament_layout(symlink_install, tmp_path, monkeypatch):
    source = copy_source(tmp_path / 'src' / PACKAGE)
    argv = [VENV_BIN / 'colcon', 'build', '--base-paths', 'src',
            '--event-handlers', 'console_direct-', 'summary-']
    if symlink_install:
        argv.append('--symlink-install')
    elapsed = run_timed(argv, cwd=tmp_path, env=build_environment(tmp_path))
    print(f'colcon build (symlink_install={symlink_install}) took {elapsed:.1f} s')
    prefix = tmp_path / 'install' / PACKAGE
    check_layout(prefix, source, monkeypatch)
    if symlink_install:
        assert (prefix / 'share' / PACKAGE / 'package.xml').is_symlink()


def test_pip_install_works_when_no_data_file_glob_matches(tmp_path, monkeypatch):
    source = copy_source(tmp_path / 'source')
    for pattern in SHARE_GLOBS:
        for path in source.glob(pattern):
            if path.is_file():
                path.unlink()
    prefix = tmp_path / 'prefix'
    run_timed([sys.executable, '-m', 'pip', 'install', '--quiet', '--no-deps',
               '--ignore-installed', '--prefix', prefix, source], cwd=tmp_path,
              env=build_environment(tmp_path))
    check_layout(prefix, source, monkeypatch)
    assert not (prefix / 'share' / PACKAGE / 'launch').exists()
    assert not (prefix / 'share' / PACKAGE / 'config').exists()
