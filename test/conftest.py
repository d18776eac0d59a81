"""Shared fixtures: an isolated ROS environment and processes that are always stopped."""

import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent

# The ROS wheels' bootstrapper re-executes a venv's interpreter once with these set; a child
# that inherits them skips that step and may load another venv's libraries, so children get
# them removed and bootstrap themselves.
BOOTSTRAP_VARIABLES = ('_ROS_WHEELS_BOOTSTRAP_COMPLETE', 'LD_LIBRARY_PATH')

STOP_TIMEOUT_S = 12.0   # s: walker_sim may wait 10 s for a lagging reader


def domain_id_for(pid):
    """Return the ROS_DOMAIN_ID of the test run in process pid.

    Args:
        pid: process id of the pytest process.

    Returns:
        An id in 1..100; 0, the default, is left to interactive use.
    """
    return pid % 100 + 1


def source_environment():
    """Return a copy of os.environ for child processes that import the source tree first."""
    env = {key: value for key, value in os.environ.items() if key not in BOOTSTRAP_VARIABLES}
    inherited = env.get('PYTHONPATH')
    env['PYTHONPATH'] = os.pathsep.join(filter(None, [str(REPO_ROOT), inherited]))
    env['PYTHONUNBUFFERED'] = '1'
    return env


def is_alive(pid):
    """Tell whether process pid exists and is not a zombie."""
    try:
        with open(f'/proc/{pid}/stat', encoding='ascii') as stat:
            state = stat.read().rsplit(')', 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return False
    return state not in ('Z', 'X')


class ProcessGroup:
    """A command started in a process group of its own, stopped together with that group.

    Output (stdout and stderr together) goes to a log file that tests can read while the
    process runs.
    """

    def __init__(self, argv, env, log_path, cwd=None):
        """Start argv.

        Args:
            argv: command and arguments.
            env: complete environment of the child.
            log_path: file receiving the child's stdout and stderr.
            cwd: working directory of the child; the current one when None.
        """
        self.argv = [str(arg) for arg in argv]
        self.log_path = Path(log_path)
        self._log = open(self.log_path, 'wb')
        self.popen = subprocess.Popen(
            self.argv, env=env, cwd=cwd, stdin=subprocess.DEVNULL, stdout=self._log,
            stderr=subprocess.STDOUT, start_new_session=True)
        self.pgid = self.popen.pid

    @property
    def pid(self):
        """Process id of the started command (also its process group id)."""
        return self.popen.pid

    def output(self):
        """Return everything the process has written so far, decoded as UTF-8."""
        return self.log_path.read_bytes().decode('utf-8', errors='replace')

    def wait_for_output(self, pattern, timeout_s=10.0):
        """Wait until the output matches a regular expression.

        Args:
            pattern: regular expression searched in the output.
            timeout_s: longest wait in seconds.

        Returns:
            The match object.

        Raises:
            AssertionError: the process ended, or the timeout passed, before a match.
        """
        deadline = time.monotonic() + timeout_s
        while True:
            match = re.search(pattern, self.output())
            if match:
                return match
            if self.popen.poll() is not None or time.monotonic() > deadline:
                raise AssertionError(
                    f'no output matching {pattern!r} from {self.argv} (exit code '
                    f'{self.popen.returncode}); output so far:\n{self.output()}')
            time.sleep(0.05)

    def _signal_group(self, signum):
        try:
            os.killpg(self.pgid, signum)
        except (ProcessLookupError, PermissionError):
            pass

    def stop(self, timeout_s=STOP_TIMEOUT_S):
        """Interrupt the group, kill it if it does not end in time, then kill any leftovers.

        Args:
            timeout_s: seconds allowed after SIGINT before SIGKILL.

        Returns:
            The exit code of the started command (negative: the signal that ended it).
        """
        if self.popen.poll() is None:
            self._signal_group(signal.SIGINT)
            try:
                self.popen.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                pass
        self._signal_group(signal.SIGKILL)
        returncode = self.popen.wait()
        self._log.close()
        return returncode


@pytest.fixture(scope='session')
def source_env():
    """Environment for child processes: this venv, the source tree first on PYTHONPATH."""
    return source_environment()


@pytest.fixture(scope='session')
def ros_env(tmp_path_factory):
    """Environment for ROS processes of this test run, also applied to this process.

    One ROS_DOMAIN_ID per test run, derived from the pid, discovery on this host only and a
    temporary ROS_LOG_DIR; os.environ gets the same values for nodes created in-process, and is
    restored at the end of the run.

    Returns:
        A complete environment dict for child processes.
    """
    isolation = {
        'ROS_DOMAIN_ID': str(domain_id_for(os.getpid())),
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
        'ROS_LOG_DIR': str(tmp_path_factory.mktemp('ros_log')),
    }
    with pytest.MonkeyPatch.context() as patch:
        for key, value in isolation.items():
            patch.setenv(key, value)
        yield {**source_environment(), **isolation}


@pytest.fixture
def start_process(ros_env, tmp_path):
    """Start commands in their own process groups; every group is stopped at teardown.

    Call as start_process(argv, env=None, cwd=None); env defaults to ros_env.

    Returns:
        A function returning the ProcessGroup it started.
    """
    started = []

    def start(argv, env=None, cwd=None):
        log_path = tmp_path / f'process_{len(started)}_{Path(str(argv[0])).name}.log'
        process = ProcessGroup(argv, ros_env if env is None else env, log_path, cwd=cwd)
        started.append(process)
        return process

    yield start
    for process in reversed(started):
        process.stop()


@pytest.fixture
def start_console_script(start_process):
    """Start one of the project's console scripts from this venv's bin directory.

    Call as start_console_script(name, *args, env=None); the script imports the source tree
    first (PYTHONPATH), so edits count without reinstalling.

    Returns:
        A function returning the ProcessGroup it started.
    """

    def start(name, *args, env=None):
        script = VENV_BIN / name
        if not (script.is_file() and os.access(script, os.X_OK)):
            pytest.fail(f'console script {name!r} is not installed in {VENV_BIN}; '
                        'run `make venv` to install the package')
        return start_process([script, *args], env=env)

    return start
