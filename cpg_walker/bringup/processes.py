"""The node processes of a run: started in process groups of their own, stopped together."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

__all__ = ['BOOTSTRAP_VARIABLES', 'NodeProcess', 'child_environment', 'stop_all']

#: Set by the ROS wheels' bootstrapper when a venv's interpreter re-executes itself; a child
#: that inherits them skips its own bootstrap and may load another venv's libraries.
BOOTSTRAP_VARIABLES = ('_ROS_WHEELS_BOOTSTRAP_COMPLETE', 'LD_LIBRARY_PATH')

_POLL_S = 0.05


def child_environment(base: Mapping[str, str], extra: Mapping[str, str]) -> dict[str, str]:
    """Environment of a node process: base without the bootstrap variables, plus extra."""
    env = {k: v for k, v in base.items() if k not in BOOTSTRAP_VARIABLES}
    env.update(extra)
    return env


@dataclass
class NodeProcess:
    """One node executable running in its own session (so its own process group).

    Attributes:
        name: Node name, used in messages.
        argv: Command line.
        log_path: File receiving the process's stdout and stderr.
        popen: The running process, None before start().
    """

    name: str
    argv: Sequence[str]
    log_path: Path
    popen: subprocess.Popen | None = None

    def start(self, env: Mapping[str, str]) -> None:
        """Start the process with the complete environment env."""
        with open(self.log_path, 'ab') as log:
            self.popen = subprocess.Popen(
                [str(a) for a in self.argv], env=dict(env), stdin=subprocess.DEVNULL,
                stdout=log, stderr=subprocess.STDOUT, start_new_session=True)

    @property
    def pid(self) -> int | None:
        """Process id (also the process group id), None before start()."""
        return None if self.popen is None else self.popen.pid

    def returncode(self) -> int | None:
        """Exit code once ended (negative: the ending signal), else None."""
        return None if self.popen is None else self.popen.poll()

    def running(self) -> bool:
        """True while the started process has not ended."""
        return self.popen is not None and self.popen.poll() is None

    def signal_group(self, signum: int) -> None:
        """Send signum to the whole process group; a group that is gone is ignored."""
        if self.popen is None:
            return
        try:
            os.killpg(self.popen.pid, signum)
        except (ProcessLookupError, PermissionError):
            pass

    def log_tail(self, lines: int = 8) -> str:
        """The last lines the process wrote, for error messages."""
        try:
            text = self.log_path.read_text(encoding='utf-8', errors='replace')
        except OSError:
            return ''
        return '\n'.join(text.rstrip().splitlines()[-lines:])


def _wait(processes: Sequence[NodeProcess], timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while any(p.running() for p in processes) and time.monotonic() < deadline:
        time.sleep(_POLL_S)


def stop_all(processes: Sequence[NodeProcess], timeout_s: float = 5.0,
             last: Sequence[str] = (), drain_s: float = 0.0) -> tuple[dict[str, int], list[str]]:
    """Interrupt every process group, then kill what is still there after timeout_s.

    Args:
        processes: The started processes.
        timeout_s: Wall seconds each stage may take after SIGINT before SIGKILL.
        last: Names of processes interrupted only once the others have ended (the bag
            recorder, so that it writes what the others sent last).
        drain_s: Wall seconds between the end of the others and interrupting the last ones,
            for them to take what is still queued.

    Returns:
        Exit code of each process by name (negative: the signal that ended it), and the
        names of those that had to be killed.
    """
    stages = [[p for p in processes if p.name not in last],
              [p for p in processes if p.name in last]]
    for index, stage in enumerate(stages):
        if index and stage and drain_s > 0.0:
            time.sleep(drain_s)
        for process in stage:
            if process.running():
                process.signal_group(signal.SIGINT)
        _wait(stage, timeout_s)
    killed = [p.name for p in processes if p.running()]
    for process in processes:
        if process.name in killed:
            process.signal_group(signal.SIGKILL)
    codes = {p.name: p.popen.wait() for p in processes if p.popen is not None}
    return codes, killed
