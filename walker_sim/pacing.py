"""walker_sim's pacing, as pure logic: when the walker steps, and what a fall does.

Lockstep: each published state waits for the command stamped with it; the walker steps on
its arrival, or holds the last command after lockstep_timeout wall s. Free: the walker steps
at real_time_factor with the newest command (after a short lockstep start). A fall stops the
walker or resets it to its initial state one period later, moved along the ground to where
it fell. The walker waits in 'waiting' (repeating its start) until the first command.

Pacer takes commands as values and a wall clock, and publishes through a Sink;
cpg_walker.nodes.walker_sim_node is its ROS wiring (pairing, parameters, diagnostics).
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from typing import Protocol

import numpy as np

from walker_sim.errors import WalkerError
from walker_sim.initial_states import initial_state, shifted_along_ground
from walker_sim.initial_states import starts_at_heel_strike
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import Event, JointCommands, Walker, WalkerState

MODES = ('lockstep', 'free')
ON_FALL = ('stop', 'reset')
PHASES = ('waiting', 'running', 'fallen', 'finished')
REPUBLISH_PERIOD_S = 0.5     # wall s between repeats of the first state while waiting
WAITING_LOG_PERIOD_S = 5.0   # wall s between 'waiting for the first joint_commands' lines
MARKER_PERIOD_S = 1.0 / 30.0  # sim s
#: Free mode: periods stepped in one wall tick at most. Behind by more, the walker drops
#: the lost wall time (its real-time factor dips) rather than catching up in a burst, in
#: which no command could arrive and every step would run on an older one.
MAX_FREE_STEPS_PER_TICK = 2
LOG_PERIOD_S = 1.0   # wall s between throttled log lines of one kind


@dataclasses.dataclass(frozen=True)
class PacingSettings:
    """The node parameters that pace the walk (docs/walker_sim_node.md)."""

    mode: str = 'lockstep'
    real_time_factor: float = 1.0   # free mode: sim s per wall s
    free_start_lockstep: float = 0.2   # sim s in lockstep after a start or reset (free mode)
    lockstep_timeout: float = 1.0   # wall s to wait for a command before holding the last
    max_sim_time: float = 0.0   # sim s, then 'finished' (0: unlimited)
    on_fall: str = 'stop'
    initial_state: str = 'orbit'

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise WalkerError(f'mode {self.mode!r} is not one of {MODES}')
        if self.on_fall not in ON_FALL:
            raise WalkerError(f'on_fall {self.on_fall!r} is not one of {ON_FALL}')


@dataclasses.dataclass
class Counters:
    """What the diagnostics report (totals since start, wait time per interval)."""

    steps: int = 0
    commands: int = 0
    rejected: int = 0
    stale: int = 0
    timeouts: int = 0
    falls: int = 0
    resets: int = 0
    wait_s: float = 0.0
    #: Free mode: the age of the command each step ran with (its state's stamp behind the
    #: step's start), in control periods: the largest of the interval, and all since start.
    lag_max: int = 0
    lag_hist: dict = dataclasses.field(default_factory=dict)


class Sink(Protocol):
    """Where the pacer's output goes (the node's publishers)."""

    def publish_state(self, state: WalkerState, forces: np.ndarray,
                      command: JointCommands) -> None: ...

    def publish_markers(self, state: WalkerState) -> None: ...

    def publish_events(self, events: Sequence[Event], step_before: int) -> None: ...

    def log(self, level: str, text: str) -> None: ...


def stamp_ns(t: float) -> int:
    """The stamp (integer ns) of sim time t, as every message of the state carries it."""
    return int(round(t * 1e9))


def hold_command() -> JointCommands:
    """All springs slack: the command before any controller has answered."""
    return JointCommands(np.zeros(6), np.zeros(6))


class Pacer:
    """The walker, its held command and its phase; steps it on commands and on time.

    Attributes:
        walker: the simulator core (replaced at a reset).
        phase: one of PHASES.
        count: Counters.
        expected_ns: stamp of the state published last (the command lockstep waits for).
    """

    def __init__(self, params: WalkerParams, sim: SimParams, settings: PacingSettings,
                 sink: Sink, clock: Callable[[], float] = time.monotonic) -> None:
        self.params, self.sim, self.settings = params, sim, settings
        self._sink, self._clock = sink, clock
        self.walker = Walker(params, sim, initial_state(settings.initial_state, params))
        self.command = hold_command()
        self.count = Counters()
        self.phase = 'waiting'
        now = clock()
        self.published_at = self._waiting_logged = now
        self.expected_ns = -1
        self.timed_out_at: float | None = None   # wall s of the first timeout of a gap
        self._next_marker = 0.0
        self._free_origin = (0.0, 0.0)   # (wall s, sim s) the free clock runs from
        self._command_ns: int | None = None   # stamp of the state the held command answers
        # Free mode: sim s from which the walker runs free (lockstep before).
        self._free_from = self.walker.t + settings.free_start_lockstep
        self._logged: dict[str, float] = {}
        self._diag_mark = (now, self.walker.t, 0)   # (wall s, sim s, steps) of the last

    # -- settings and queries -------------------------------------------------------------

    def update(self, **changes) -> None:
        """Change settings while running (real_time_factor, lockstep_timeout)."""
        self.settings = dataclasses.replace(self.settings, **changes)
        if 'real_time_factor' in changes:
            self._free_origin = (self._clock(), self.walker.t)

    @property
    def finished(self) -> bool:
        return self.phase == 'finished'

    def free(self) -> bool:
        """Whether the walker runs free now (free mode, past its lockstep start)."""
        return self.settings.mode == 'free' and self.walker.t >= self._free_from - 1e-9

    def throttled(self, level: str, kind: str, text: str) -> None:
        """Log text at most once a LOG_PERIOD_S per kind."""
        now = self._clock()
        if now - self._logged.get(kind, -LOG_PERIOD_S) >= LOG_PERIOD_S:
            self._logged[kind] = now
            self._sink.log(level, text)

    def event(self, kind: str, values: tuple) -> None:
        """Publish one event at the current state (command_timeout, foreign_publisher...)."""
        state = self.walker.state
        self._sink.publish_events([Event(state.t, kind, state.stance_side, values)],
                                  state.step_index)

    def diagnostics(self, now: float) -> tuple[str, str, dict]:
        """(level 'ok'/'warn'/'error', message, values) for the diagnostics: rates over
        the interval since the last call (whose interval counters it resets), totals."""
        c, t = self.count, self.walker.t
        wall0, sim0, steps0 = self._diag_mark
        elapsed = max(now - wall0, 1e-9)
        rate = (t - sim0) / elapsed
        self._diag_mark = (now, t, c.steps)
        level = {'fallen': 'error', 'waiting': 'warn'}.get(self.phase, 'ok')
        values = {
            'mode': self.settings.mode, 'state': self.phase, 'sim_time': f'{t:.6f}',
            'steps': c.steps, 'real_time_factor': f'{rate:.3f}',
            'step_rate_hz': f'{(c.steps - steps0) / elapsed:.1f}',
            'lockstep_wait_fraction': f'{min(c.wait_s / elapsed, 1.0):.3f}',
            'lockstep_timeouts': c.timeouts, 'commands_received': c.commands,
            'commands_rejected': c.rejected, 'commands_stale': c.stale, 'falls': c.falls,
            'resets': c.resets, 'step_index': self.walker.step_index,
        }
        if self.settings.mode == 'free':
            values['command_age_max_periods'] = c.lag_max
            values['command_age_histogram'] = ' '.join(
                f'{age}:{count}' for age, count in sorted(c.lag_hist.items()))
            c.lag_max = 0
        c.wait_s = 0.0
        return level, f'{self.phase}, {rate:.2f}x real time', values

    # -- inputs ---------------------------------------------------------------------------

    def start(self) -> None:
        """The initial state, preceded by a `start` event (repeated while waiting, so a
        controller that starts late still learns the stance side and the step clock)."""
        at_strike = float(starts_at_heel_strike(self.settings.initial_state))
        self.event('start', (at_strike,))
        self._publish(self.walker.state, self.walker.forces())

    def on_command(self, stamp: int, command: JointCommands) -> bool:
        """A valid command of the paired controller (stamp: the state it answers).

        Returns:
            Whether it was taken (free: always while waiting or running; lockstep: when it
            answers the state published last, then the walker steps).
        """
        self.count.commands += 1
        if self.free():
            self.command, self._command_ns = command, stamp
            if self.phase == 'waiting':
                self.phase = 'running'
                self._free_origin = (self._clock(), self.walker.t)
            return True
        if self.phase not in ('waiting', 'running'):
            return False
        if stamp != self.expected_ns:
            self.count.stale += 1   # not the awaited answer: neither held nor stepped
            return False
        self.command, self._command_ns = command, self.expected_ns
        self.phase = 'running'
        if self.timed_out_at is not None:
            self._sink.log('info', f'joint_commands again after '
                                   f'{self._clock() - self.timed_out_at:.2f} s wall without '
                                   f'them (at {self.walker.t:.4f} s sim time)')
            self.timed_out_at = None
        self.advance()
        return True

    def poll(self) -> None:
        """Every few ms of wall time: repeat the start while waiting, hold the last command
        after a lockstep timeout, or step the free clock."""
        now = self._clock()
        if self.phase == 'waiting':
            if now - self.published_at >= REPUBLISH_PERIOD_S:
                self.start()
            if now - self._waiting_logged >= WAITING_LOG_PERIOD_S:
                self._waiting_logged = now
                self._sink.log('info', f'waiting for the first joint_commands (stamped '
                                       f'{self.expected_ns * 1e-9:.3f} s in lockstep)')
        elif self.phase == 'running' and not self.free():
            timeout = self.settings.lockstep_timeout
            if now - self.published_at > timeout:
                self.count.timeouts += 1
                if self.timed_out_at is None:
                    self.timed_out_at = now   # the first timeout of a gap: an event
                    self.event('command_timeout', (f'no joint_commands within {timeout} s; '
                                                   'holding the last command', timeout))
                self.throttled('warning', 'timeout', f'no joint_commands stamped '
                               f'{self.expected_ns * 1e-9:.4f} s within {timeout} s; holding '
                               'the last command')
                self.advance()
        elif self.phase == 'running':
            self._run_free(now)

    # -- stepping -------------------------------------------------------------------------

    def _publish(self, state: WalkerState, forces: np.ndarray) -> None:
        self._sink.publish_state(state, forces, self.command)
        if state.t >= self._next_marker - 1e-9:
            self._sink.publish_markers(state)
            self._next_marker = max(self._next_marker + MARKER_PERIOD_S, state.t)
        self.expected_ns = stamp_ns(state.t)
        self.published_at = self._clock()

    def advance(self) -> None:
        """One control period with the held command; publish events, then the state."""
        self.count.wait_s += self._clock() - self.published_at
        step_before = self.walker.step_index
        was_free = self.free()
        if self.settings.mode == 'free' and self._command_ns is not None:
            lag = round((self.walker.t * 1e9 - self._command_ns)
                        / (self.sim.control_period * 1e9))
            self.count.lag_max = max(self.count.lag_max, lag)
            self.count.lag_hist[lag] = self.count.lag_hist.get(lag, 0) + 1
        try:
            result = self.walker.step(self.command)
            # A sum is finite only when every term is.
            total = float(np.sum(result.state.q) + np.sum(result.state.qd)
                          + np.sum(result.forces))
            if not math.isfinite(total):
                raise WalkerError(f'non-finite state at t = {result.state.t} s')
        except (WalkerError, np.linalg.LinAlgError, FloatingPointError) as err:
            self._failed(f'simulation error: {err}')
            return
        self.count.steps += 1
        self._sink.publish_events(result.events, step_before)
        self._publish(result.state, result.forces)
        if not was_free and self.free():   # the lockstep start is over: the clock runs
            self._free_origin = (self._clock(), self.walker.t)
        if result.fallen:
            self._fallen(self.walker.fallen)
        elif 0.0 < self.settings.max_sim_time <= result.state.t + 1e-9:
            self.phase = 'finished'
            self._sink.log('info', f'max_sim_time {self.settings.max_sim_time} s reached '
                                   f'after {self.count.steps} steps; stopping')

    def _failed(self, reason: str) -> None:
        """The core failed: report it as a fall at the last valid state, which is kept."""
        self._sink.log('error', f'{reason}; keeping the last valid state')
        self.event('fall', (reason,))
        self._fallen(reason)

    def _fallen(self, reason: str) -> None:
        self.count.falls += 1
        if self.settings.on_fall == 'stop':
            self.phase = 'fallen'
            self._sink.log('error', f'the walker fell at t = {self.walker.t:.4f} s '
                                    f'({reason}); stopped')
            return
        old = self.walker.state
        period = self.sim.control_period
        t = (math.floor(old.t / period + 1e-6) + 1) * period
        fresh = initial_state(self.settings.initial_state, self.params, t, old.step_index + 1)
        model = self.walker.model
        distance = model.along_ground(old.q[:2]) - model.along_ground(fresh.q[:2])
        self.walker = Walker(self.params, self.sim,
                             shifted_along_ground(fresh, self.params, distance))
        self.count.resets += 1
        self._free_from = t + self.settings.free_start_lockstep
        self._sink.log('warning', f'the walker fell at t = {old.t:.4f} s ({reason}); reset '
                                  f'at t = {t:.4f} s')
        at_strike = float(starts_at_heel_strike(self.settings.initial_state))
        self.event('reset', (reason, at_strike))
        self._publish(self.walker.state, self.walker.forces())
        if self.free():
            self._free_origin = (self._clock(), t)

    def _run_free(self, now: float) -> None:
        wall0, sim0 = self._free_origin
        target = sim0 + self.settings.real_time_factor * (now - wall0)
        due = int((target - self.walker.t) / self.sim.control_period + 1e-9)
        if due > MAX_FREE_STEPS_PER_TICK:  # behind: step the most, drop the rest
            due = MAX_FREE_STEPS_PER_TICK
            self._free_origin = (now, self.walker.t + due * self.sim.control_period)
        for _ in range(due):
            if self.phase != 'running':
                break
            self.published_at = now
            self.advance()
