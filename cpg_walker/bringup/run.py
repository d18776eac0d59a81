"""The run itself: start the nodes, watch the walker, stop everything, analyse the bag."""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from cpg_walker.bringup import settings as cfg
from cpg_walker.ros.run_monitor import Progress, RunMonitor
from cpg_walker.bringup.processes import NodeProcess, stop_all
from cpg_walker.common.errors import CpgWalkerError

__all__ = ['Limits', 'Outcome', 'execute']

Say = Callable[[str], None]
_TICK_S = 0.05


@dataclass(frozen=True)
class Limits:
    """When the walking part ends.

    Attributes:
        duration: Sim seconds to run, s.
        wall_limit: Wall seconds the walking may take at most, s, counted from the walk's
            first step; None: no limit (a stalled sim time still ends the run).
        end_on_fall: End the run FALL_GRACE_S after the first fall (walker_sim on_fall
            'stop'); else walker_sim resets the walker and the run goes on.
    """

    duration: float
    wall_limit: float | None = None
    end_on_fall: bool = True


@dataclass(frozen=True)
class Outcome:
    """How the walking part ended.

    Attributes:
        reason: What ended it, for people ('the scenario ended', ...).
        error: Non-empty when the run failed (a node died, no sim time, ...).
        signum: The signal that interrupted the run, or None.
        cut_short: The wall-time limit ended the run before its sim time was done.
    """

    reason: str
    error: str = ''
    signum: int | None = None
    cut_short: bool = False


class _Signals:
    """SIGINT and SIGTERM only record themselves while the nodes run (restored on exit)."""

    def __init__(self) -> None:
        self.received: int | None = None
        self._previous: dict[int, object] = {}

    def _record(self, signum, _frame) -> None:
        self.received = self.received or signum

    def __enter__(self) -> '_Signals':
        for signum in (signal.SIGINT, signal.SIGTERM):
            self._previous[signum] = signal.signal(signum, self._record)
        return self

    def __exit__(self, *_exc) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)


def recording_cut(process: NodeProcess) -> str:
    """The recorder's own account of a recording cut by a write error (a full disk): when
    and where, and how to recover what reached the disk; '' when it did not say so."""
    for line in reversed(process.log_tail(40).splitlines()):
        if 'recording cut at' in line:
            return line[line.index('recording cut at'):]
    return ''


def _failure(process: NodeProcess) -> str:
    return (f'{process.name} ended with exit code {process.returncode()} while the run was '
            f'going on; its last lines ({process.log_path}):\n{process.log_tail()}')


def _wait_for_nodes(monitor: RunMonitor, started: Sequence[NodeProcess],
                    signals: _Signals, say: Say) -> Outcome | None:
    """Wait until the started nodes are on the graph, so they miss nothing of the walk."""
    deadline = time.monotonic() + cfg.DISCOVERY_TIMEOUT_S
    missing = {p.name for p in started}
    while missing:
        if signals.received:
            return Outcome('interrupted before the walker started', signum=signals.received)
        for process in started:
            if not process.running():
                return Outcome('a node did not start', error=_failure(process))
        if time.monotonic() > deadline:
            say(f'not seen after {cfg.DISCOVERY_TIMEOUT_S:g} s: {", ".join(sorted(missing))}; '
                'starting the last node anyway')
            return None
        time.sleep(_TICK_S)
        missing -= monitor.visible_nodes()
    # Nodes are listed before their endpoints are matched, and discovery can match a node's
    # writers with the recorder seconds later: the walk starts once the recorder has them.
    unrecorded = monitor.unrecorded(cfg.RECORDED_BEFORE_START)
    while unrecorded and cfg.RECORDER in {p.name for p in started}:
        if signals.received:
            return Outcome('interrupted before the walker started', signum=signals.received)
        if time.monotonic() > deadline:
            say(f'{cfg.RECORDER} not matched after {cfg.DISCOVERY_TIMEOUT_S:g} s with the '
                f'writers of {", ".join(unrecorded)}; starting the last node anyway (the bag '
                'may miss the start of the walk)')
            return None
        time.sleep(_TICK_S)
        unrecorded = monitor.unrecorded(cfg.RECORDED_BEFORE_START)
    time.sleep(0.5)   # the other nodes' endpoints
    return None


def _check(processes: Sequence[NodeProcess], progress: Progress, started: float,
           limits: Limits, signals: _Signals,
           visible: Callable[[], set[str]]) -> Outcome | None:
    now, sim = time.monotonic(), progress.sim_time
    if signals.received:
        return Outcome(f'interrupted by signal {signals.received}', signum=signals.received)
    for process in processes:
        if process.running():
            continue
        cut = recording_cut(process) if process.name == cfg.RECORDER else ''
        if cut:
            return Outcome('the recording was cut', error=f'the recording was cut (the walk '
                                                         f'was stopped): {cut}')
        if process.name != cfg.SIMULATOR or (progress.fall_time is None
                                              and process.returncode() != 0):
            return Outcome('a node failed', error=_failure(process))
        return Outcome('walker_sim stopped' + (' after the fall' if progress.fall_time
                                                is not None else ''))
    if sim is not None and sim >= limits.duration:
        return Outcome(f'{limits.duration:g} s of sim time done')
    if limits.end_on_fall and progress.fall_time is not None and \
            now - progress.fall_wall >= cfg.FALL_GRACE_S:
        return Outcome('the walker fell')
    walking = progress.walking_wall
    if walking is None:
        # Nodes may take long to start on a loaded machine (imports, compiled kernels):
        # sim time is not expected to move before every one of them is up.
        if now - started > cfg.START_TIMEOUT_S:
            names = [p.name for p in processes]
            return Outcome('the walk did not start',
                           error=_not_started(progress, names, visible()))
        return None
    if now - progress.clock_wall > cfg.STALL_TIMEOUT_S:
        return Outcome('sim time stalled', error=f'sim time has stayed at {sim:.3f} s for '
                                                 f'{cfg.STALL_TIMEOUT_S:g} s')
    if limits.wall_limit is not None and now - walking >= limits.wall_limit:
        return Outcome(f'the wall-time limit of {limits.wall_limit:g} s ended the run at '
                       f'{sim:.3f} s of {limits.duration:g} s sim time', cut_short=True)
    return None


def _not_started(progress: Progress, names: Sequence[str], visible: set[str]) -> str:
    """Why the walk has not started, naming the nodes that are not up."""
    missing = [name for name in names if name not in visible]
    waited = f'{cfg.START_TIMEOUT_S:g} s after the last node was started'
    if missing:
        return (f'not up {waited}: {", ".join(missing)} (not on the graph; see their logs)')
    if progress.sim_time is None:
        return f'no odom from {cfg.SIMULATOR} {waited}, although every node is on the graph'
    return (f'{cfg.SIMULATOR} is still at its initial state {waited}: it had no command from '
            f'{cfg.CONTROLLER}, although every node is on the graph')


def _progress_line(progress: Progress, started: float) -> str:
    sim = progress.sim_time or 0.0
    wall = max(time.monotonic() - started, 1e-9)
    target = progress.desired_speed
    return (f't = {sim:6.2f} s sim | {progress.heel_strikes:3d} steps | last step '
            f'{_fmt(progress.step_speed, ".3f")} m/s (target {_fmt(target, ".2f")}) | '
            f'x {progress.distance:6.2f} m | {sim / wall:.2f}x real time')


def _walk(processes: Sequence[NodeProcess], env: Mapping[str, str], monitor: RunMonitor,
          limits: Limits, signals: _Signals, say: Say) -> Outcome:
    *others, last = processes
    for process in others:
        process.start(env)
        say(f'started {process.name} (pid {process.pid})')
    waited = _wait_for_nodes(monitor, others, signals, say)
    if waited is not None:
        return waited
    last.start(env)
    say(f'started {last.name} (pid {last.pid})')
    started = next_line = time.monotonic()
    while True:
        outcome = _check(processes, monitor.progress, started, limits, signals,
                         monitor.visible_nodes)
        if outcome is not None:
            return outcome
        if time.monotonic() >= next_line:
            next_line += cfg.PROGRESS_PERIOD_S
            if monitor.progress.sim_time is not None:
                say(_progress_line(monitor.progress, started))
        time.sleep(_TICK_S)


def _run_nodes(processes: Sequence[NodeProcess], env: Mapping[str, str], limits: Limits,
               say: Say) -> tuple[Outcome, Progress]:
    context = rclpy.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    executor = SingleThreadedExecutor(context=context)
    monitor = RunMonitor(context=context)
    executor.add_node(monitor)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    try:
        with _Signals() as signals:
            try:
                outcome = _walk(processes, env, monitor, limits, signals, say)
            finally:
                try:
                    say('stopping the nodes')
                finally:   # whatever saying it does, the nodes are stopped
                    _, killed = stop_all(processes, cfg.STOP_TIMEOUT_S,
                                         last=(cfg.RECORDER,), drain_s=cfg.DRAIN_S)
    finally:
        executor.shutdown(timeout_sec=1.0)
        monitor.destroy_node()
        rclpy.try_shutdown(context=context)
        spinner.join(timeout=1.0)
    if killed:
        say(f'killed after {cfg.STOP_TIMEOUT_S:g} s without ending: {", ".join(killed)}')
    return outcome, monitor.progress


def _analyse(bag: Path, out: Path, steady_steps: int, say: Say) -> str:
    """Analyse the bag into out; returns '' or the typed error that stopped the analysis."""
    from cpg_walker.analysis.report import analyze

    say(f'analysing {bag}')
    try:
        analyze(bag, out, steady_steps, None, lambda line: say(f'  analysis: {line}'))
    except CpgWalkerError as err:
        return f'{type(err).__name__}: {err}'
    except OSError as err:   # a full disk, for one
        return f'cannot write the analysis into {out}: {err.strerror or err}'
    return ''


def _fmt(value: float, spec: str) -> str:
    return format(value, spec) if math.isfinite(value) else 'n/a'


def _summary(progress: Progress) -> str:
    fell = 'did not fall'
    if progress.fall_time is not None:
        times = f'{progress.falls} times, first ' if progress.falls > 1 else ''
        fell = f'fell {times}at t = {progress.fall_time:.3f} s'
    return (f'summary: {progress.heel_strikes} steps, distance '
            f'{_fmt(progress.distance, ".3f")} m, mean speed '
            f'{_fmt(progress.mean_speed, ".3f")} m/s, {fell}')


def execute(processes: Sequence[NodeProcess], env: Mapping[str, str], run_dir: Path,
            limits: Limits, steady_steps: int, say: Say) -> int:
    """Run the nodes (started in the order of processes), then analyse the bag.

    Returns:
        0 when the run worked (also when the walker fell or the analysis had too little to
        work with), 1 when it failed, 3 when the wall-time limit cut it short (the bag and
        its analysis are kept), 130/143 when SIGINT/SIGTERM interrupted it.

    Raises:
        BringupError: A node failed, sim time never came or stalled, or no bag was written.
    """
    outcome, progress = _run_nodes(processes, env, limits, say)
    say(f'run ended: {outcome.reason}')
    if outcome.error:
        raise cfg.BringupError(f'{outcome.error}\nnode logs: {run_dir / "logs"}')
    bag = run_dir / 'bag'
    if not bag.is_dir():
        raise cfg.BringupError(f'no bag was written at {bag}; see '
                               f'{run_dir / "logs" / (cfg.RECORDER + ".log")}')
    analysis = run_dir / 'analysis'
    problem = _analyse(bag, analysis, steady_steps, say)
    if progress.fall_time is not None:
        say(f'the walker fell at t={progress.fall_time:.3f} s after {progress.fall_steps} '
            f'steps ({progress.fall_text}); analysis: {problem or "done"}')
    elif problem:
        say(f'analysis: {problem}')
    say(_summary(progress))
    if outcome.cut_short:
        say(f'RUN CUT SHORT: {outcome.reason}; the scenario did not finish (exit code '
            f'{cfg.EXIT_CUT_SHORT}); raise --wall-limit or leave it out')
    say(f'bag: {bag}')
    if not problem:
        say(f'report: {analysis / "report.md"}')
        say('figures: ' + ', '.join(str(p) for p in sorted(analysis.glob('*.png'))))
    if outcome.signum:
        return cfg.EXIT_ON_SIGNAL.get(outcome.signum, 1)
    return cfg.EXIT_CUT_SHORT if outcome.cut_short else 0
