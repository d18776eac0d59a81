"""walker_sim node: steps the walker in lockstep with its controller and publishes sim time."""

from __future__ import annotations

import dataclasses
import gc
import math
from pathlib import Path
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import numpy as np
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from cpg_walker.ros import node_main
from cpg_walker.ros.info_subscription import destroy_info_subscriptions, InfoSubscription
from cpg_walker.ros.node_main import make_executor
from cpg_walker.ros.node_parameters import declare_checked
from cpg_walker.common.parameters import NodeParameterError, Param
from cpg_walker.ros.pairing import gid_text, Pairing
from cpg_walker.common.share import data_file
from cpg_walker.ros.wire import JointStateReader, WireError
from walker_sim import messages as mg
from walker_sim.errors import CommandError, ParameterError, WalkerError
from walker_sim.initial_states import INITIAL_STATES, initial_state, shifted_along_ground
from walker_sim.initial_states import starts_at_heel_strike
from cpg_walker.nodes.walker_outputs import Outputs, stamp_of
from walker_sim.params import load_walker_config
from walker_sim.simulator import Event, JointCommands, Walker

__all__ = ['WalkerSim', 'default_params_file', 'main']

MODES = ('lockstep', 'free')
ON_FALL = ('stop', 'reset')
EXECUTORS = ('events', 'single_threaded')
REPUBLISH_PERIOD_S = 0.5     # wall s between repeats of the first state while waiting
POLL_PERIOD_S = 0.01         # wall s: lockstep timeouts, waiting, free running
MARKER_PERIOD_S = 1.0 / 30.0  # sim s
#: Free mode: periods stepped in one wall tick at most. Behind by more, the walker drops
#: the lost wall time (its real-time factor dips) rather than catching up in a burst, in
#: which no command could arrive and every step would run on an older one.
MAX_FREE_STEPS_PER_TICK = 2
UNTHROTTLED_REJECTIONS = 10  # then at most one log line per second
LINGER_S = 0.3               # wall s of spinning after the last step, to deliver it
#: Wall s, at most, that walker_sim waits at max_sim_time for its readers to acknowledge
#: every sample before it exits (a slow recorder still gets the end of the run).
ACK_WAIT_S = 5.0
#: Wall s between looks at the graph for the publishers of joint_commands.
GRAPH_PERIOD_S = 0.25


def default_params_file() -> Path:
    """The package's config/walker.yaml (cpg_walker.common.share: source tree, ament, prefix)."""
    return data_file('config', 'walker.yaml')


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


#: The node's parameters (cpg_walker.common.parameters checks them all at start).
PARAMS = (
    Param('params_file', '', "walker YAML (sections walker:, simulation:); '' = the "
          "package's config/walker.yaml", kind='str'),
    Param('mode', 'lockstep', "'lockstep': advance when the command for the published step "
          "arrives; 'free': advance at real_time_factor with the latest command", kind='str',
          choices=MODES),
    Param('real_time_factor', 1.0, 'free mode: sim seconds per wall second', low=0.01,
          high=100.0, read_only=False),
    Param('free_start_lockstep', 0.2, 'free mode: sim s stepped in lockstep after the start '
          'and after each reset, before running free (the CPG start transient needs every '
          'command on time)', low=0.0, high=60.0, unit='s'),
    Param('lockstep_timeout', 1.0, 'lockstep: wall s to wait for a command before holding '
          'the last one', low=0.001, high=3600.0, unit='s', read_only=False),
    Param('max_sim_time', 0.0, 'sim s after which the node stops stepping and exits '
          '(0 = unlimited)', low=0.0, unit='s'),
    Param('on_fall', 'stop', "'stop': stop stepping, keep publishing diagnostics; 'reset': "
          'start again', kind='str', choices=ON_FALL),
    Param('initial_state', 'orbit', f'one of {INITIAL_STATES}', kind='str',
          choices=tuple(INITIAL_STATES)),
    Param('executor', 'events', "'events' (rclpy.experimental.EventsExecutor, about 4x "
          "faster lockstep round trips) or 'single_threaded'", kind='str', choices=EXECUTORS),
)
PARAM_BY_NAME = {p.name: p for p in PARAMS}


class WalkerSim(Node):
    """ROS wrapper of walker_sim.simulator.Walker (docs/topics.md, docs/walker_sim_node.md)."""

    def destroy_node(self) -> None:
        """Destroy the publisher-GID subscriptions first (Node.destroy_node skips them)."""
        destroy_info_subscriptions(self)
        super().destroy_node()

    def __init__(self) -> None:
        super().__init__('walker_sim')
        self.settings = self._settings()
        path = Path(self.settings['params_file'] or default_params_file())
        self.params, self.sim = load_walker_config(path)
        self.walker = Walker(self.params, self.sim,
                             initial_state(self.settings['initial_state'], self.params))
        # Compile the kernels now (numba, cached after the first run), not on the first step.
        Walker(self.params, self.sim, self.walker.state).step(self.command_hold())
        self.out = Outputs(self, self.walker.model)
        self.command = JointCommands(np.zeros(6), np.zeros(6))
        self.count = Counters()
        self.phase = 'waiting'  # waiting, running, fallen, finished
        self._published_at = self._last_log = time.monotonic()
        self._expected_ns = -1
        self._timed_out_at = None   # wall s of the first timeout of a gap in the commands
        self._next_marker = 0.0
        self._free_origin = (0.0, 0.0)
        self._command_ns = None   # free mode: stamp of the state the held command answers
        # Free mode: sim s from which the walker runs free (lockstep before, see parameter).
        self._free_from = self.walker.t + self.settings['free_start_lockstep']
        self._diag_mark = (time.monotonic(), 0.0, 0)
        # Lockstep answers every state, in order; free mode runs with the newest command
        # only, so a queue of one keeps a busy walker from working through stale ones.
        # (and best effort: a lost command is replaced by the next, not repaired late).
        lockstep = self.settings['mode'] == 'lockstep'
        # Raw bytes, read in place (cpg_walker.ros.wire): no message object per period.
        self._command_reader = JointStateReader()
        # With each sample's publisher GID: walker_sim steps only on the controller it is
        # paired with (cpg_walker.ros.pairing).
        self.pairing = Pairing('joint_commands')
        self._graph_at = 0.0
        self._commands_topic = self.resolve_topic_name('joint_commands')
        InfoSubscription(self, JointState, 'joint_commands', QoSProfile(
            depth=1000 if lockstep else 1, reliability=ReliabilityPolicy.RELIABLE if lockstep
            else ReliabilityPolicy.BEST_EFFORT), self._on_command, raw=True)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(self._poll_period(), self._poll, clock=steady)
        self.create_timer(1.0, self._publish_diagnostics, clock=steady)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._publish_start()
        self.get_logger().info(
            f"{self.settings['mode']} mode, initial state {self.settings['initial_state']!r}, "
            f'parameters from {path}; waiting for the first joint_commands')

    def _settings(self) -> dict:
        """The node parameters, declared and checked; ParameterError names the bad one."""
        try:
            return declare_checked(self, PARAMS)
        except NodeParameterError as err:
            raise ParameterError(str(err)) from None

    def _on_set_parameters(self, params) -> SetParametersResult:
        checked = {}
        for param in params:
            if param.name in PARAM_BY_NAME:
                try:
                    checked[param.name] = PARAM_BY_NAME[param.name].check(param.value)
                except NodeParameterError as err:
                    return SetParametersResult(successful=False, reason=str(err))
        for name, value in checked.items():
            if name in self.settings:
                self.settings[name] = value
                if name == 'real_time_factor':
                    self._free_origin = (time.monotonic(), self.walker.t)
        return SetParametersResult(successful=True)

    def _poll_period(self) -> float:
        if self.settings['mode'] == 'lockstep':
            return POLL_PERIOD_S
        return min(POLL_PERIOD_S, max(0.001, self.sim.control_period
                                      / self.settings['real_time_factor']))

    @property
    def finished(self) -> bool:
        """True once max_sim_time is reached."""
        return self.phase == 'finished'

    def _publish(self, state, forces) -> None:
        self.out.publish_state(state, forces, self.sim, self.command)
        if state.t >= self._next_marker - 1e-9:
            self.out.publish_markers(state)
            self._next_marker = max(self._next_marker + MARKER_PERIOD_S, state.t)
        self._expected_ns = self.out.last_ns
        self._published_at = time.monotonic()

    def command_publishers(self) -> list[str]:
        """GIDs (hex) of the publishers of joint_commands on the graph now."""
        return [gid_text(info.endpoint_gid)
                for info in self.get_publishers_info_by_topic(self._commands_topic)]

    def _foreign_command(self, gid: str) -> None:
        """A command from a publisher other than the paired controller: counted, reported."""
        self.get_logger().warning(
            f'joint_commands from a second publisher ({gid}) ignored: walker_sim steps only on '
            f'the controller it is paired with ({self.pairing.gid}); '
            f'{self.pairing.foreign} ignored so far', throttle_duration_sec=1.0)
        if self.pairing.new_sender(gid):
            self._announce_foreign(f'publisher {gid} sent joint_commands')

    def _announce_foreign(self, text: str) -> None:
        """A `foreign_publisher` event on gait_events (recorded); value = publishers seen."""
        state = self.walker.state
        count = len(self.command_publishers())
        self.out.publish_events([Event(state.t, 'foreign_publisher', state.stance_side, (
            f'{text}; its commands are ignored', float(count)))], state.step_index)

    def _check_publishers(self, now: float) -> None:
        """Report new publishers of joint_commands; give the pairing up when the paired
        controller left the graph or stayed silent past lockstep_timeout while running."""
        if now - self._graph_at < GRAPH_PERIOD_S:
            return
        self._graph_at = now
        publishers = self.command_publishers()
        fresh = self.pairing.new_on_graph(publishers)
        if fresh:
            nodes = ', '.join(sorted({f'{i.node_namespace.rstrip("/")}/{i.node_name}'
                                      for i in self.get_publishers_info_by_topic(
                                          self._commands_topic)}))
            self.get_logger().warning(
                f'{len(publishers)} publishers on joint_commands ({nodes}): walker_sim steps '
                f'only on the one it is paired with ({self.pairing.gid or "none yet"})')
            self._announce_foreign(f'{len(publishers)} publishers on joint_commands')
        timeout = self.settings['lockstep_timeout'] if self.phase == 'running' else 1e9
        reason = self.pairing.check(now, timeout, publishers)
        if reason is not None:
            self.get_logger().warning(f'pairing with the controller given up ({reason}); the '
                                      'next accepted command pairs again')

    def _on_command(self, data: bytes, info: dict) -> None:
        gid, now = info['publisher_gid'].hex(), time.monotonic()
        if not self.pairing.own(gid, now):
            self._foreign_command(gid)
            return
        try:
            msg = self._command_reader.read(data)
            command = mg.command_from_joint_state(msg.name, msg.position, msg.effort, self.sim)
        except (CommandError, WireError) as err:
            self.count.rejected += 1
            text = f'joint_commands rejected (keeping the last valid command): {err}'
            if self.count.rejected <= UNTHROTTLED_REJECTIONS:
                self.get_logger().error(text)
            else:
                self.get_logger().error(text, throttle_duration_sec=1.0)
            return
        self.count.commands += 1
        if self._free():
            self._pair(gid, now)
            self.command = command
            self._command_ns = msg.stamp_ns
            if self.phase == 'waiting':
                self.phase = 'running'
                self._free_origin = (time.monotonic(), self.walker.t)
            return
        if self.phase not in ('waiting', 'running'):
            return
        if msg.stamp_ns != self._expected_ns:
            self.count.stale += 1   # not the awaited answer: neither held nor stepped
            return
        self._pair(gid, now)
        self.command = command
        self._command_ns = self._expected_ns
        self.phase = 'running'
        if self._timed_out_at is not None:
            self.get_logger().info(
                f'joint_commands again after {time.monotonic() - self._timed_out_at:.2f} s '
                f'wall without them (at {self.walker.t:.4f} s sim time)')
            self._timed_out_at = None
        self._advance()

    def _pair(self, gid: str, now: float) -> None:
        if self.pairing.pair(gid, now):
            self.get_logger().info(f'paired with the controller publishing joint_commands as '
                                   f'{gid}')

    def _free(self) -> bool:
        """Whether the walker runs free now (free mode, past its lockstep start)."""
        return self.settings['mode'] == 'free' and self.walker.t >= self._free_from - 1e-9

    def _advance(self) -> None:
        """One control period with the held command; publish events, then the state."""
        self.count.wait_s += time.monotonic() - self._published_at
        step_before = self.walker.step_index
        was_free = self._free()
        if self.settings['mode'] == 'free' and self._command_ns is not None:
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
        self.out.publish_events(result.events, step_before)
        self._publish(result.state, result.forces)
        if not was_free and self._free():   # the lockstep start is over: the clock runs
            self._free_origin = (time.monotonic(), self.walker.t)
        if result.fallen:
            self._fallen(self.walker.fallen)
        elif 0.0 < self.settings['max_sim_time'] <= result.state.t + 1e-9:
            self.phase = 'finished'
            self.get_logger().info(f'max_sim_time {self.settings["max_sim_time"]} s reached '
                                   f'after {self.count.steps} steps; stopping')
            self._publish_diagnostics()

    def _failed(self, reason: str) -> None:
        """The core failed: report it as a fall at the last valid state, which is kept."""
        self.get_logger().error(f'{reason}; keeping the last valid state')
        state = self.walker.state
        self.out.publish_events([Event(state.t, 'fall', state.stance_side, (reason,))],
                                state.step_index)
        self._fallen(reason)

    def _fallen(self, reason: str) -> None:
        self.count.falls += 1
        if self.settings['on_fall'] == 'stop':
            self.phase = 'fallen'
            self.get_logger().error(f'the walker fell at t = {self.walker.t:.4f} s ({reason}); '
                                    'stopped')
            return
        old = self.walker.state
        period = self.sim.control_period
        t = (math.floor(old.t / period + 1e-6) + 1) * period
        fresh = initial_state(self.settings['initial_state'], self.params, t,
                              old.step_index + 1)
        model = self.walker.model
        distance = model.along_ground(old.q[:2]) - model.along_ground(fresh.q[:2])
        self.walker = Walker(self.params, self.sim, shifted_along_ground(fresh, self.params,
                                                                         distance))
        self.count.resets += 1
        self._free_from = t + self.settings['free_start_lockstep']
        self.get_logger().warning(f'the walker fell at t = {old.t:.4f} s ({reason}); reset '
                                  f'at t = {t:.4f} s')
        state = self.walker.state
        at_strike = float(starts_at_heel_strike(self.settings['initial_state']))
        self.out.publish_events([Event(t, 'reset', state.stance_side, (reason, at_strike))],
                                state.step_index)
        self._publish(state, self.walker.forces())
        if self._free():
            self._free_origin = (time.monotonic(), t)

    @staticmethod
    def command_hold() -> JointCommands:
        """All springs slack: the command before any controller has answered."""
        return JointCommands(np.zeros(6), np.zeros(6))

    def _publish_start(self) -> None:
        """The initial state, preceded by a `start` event (repeated while waiting, so a
        controller that starts late still learns the stance side and the step clock)."""
        state = self.walker.state
        at_strike = float(starts_at_heel_strike(self.settings['initial_state']))
        self.out.publish_events([Event(state.t, 'start', state.stance_side, (at_strike,))],
                                state.step_index)
        self._publish(state, self.walker.forces())

    def _poll(self) -> None:
        now = time.monotonic()
        self._check_publishers(now)
        if self.phase == 'waiting':
            if now - self._published_at >= REPUBLISH_PERIOD_S:
                self._publish_start()
            if now - self._last_log >= 5.0:
                self._last_log = now
                self.get_logger().info(f'waiting for the first joint_commands (stamped '
                                       f'{self._expected_ns * 1e-9:.3f} s in lockstep)')
        elif self.phase == 'running' and not self._free():
            if now - self._published_at > self.settings['lockstep_timeout']:
                self.count.timeouts += 1
                if self._timed_out_at is None:
                    self._announce_timeout(now)
                self.get_logger().warning(
                    f'no joint_commands stamped {self._expected_ns * 1e-9:.4f} s within '
                    f"{self.settings['lockstep_timeout']} s; holding the last command",
                    throttle_duration_sec=1.0)
                self._advance()
        elif self.phase == 'running':
            self._run_free(now)

    def _announce_timeout(self, now: float) -> None:
        """First timeout of a gap in the commands: a `command_timeout` event (recorded)."""
        self._timed_out_at = now
        state, timeout = self.walker.state, self.settings['lockstep_timeout']
        self.out.publish_events([Event(state.t, 'command_timeout', state.stance_side, (
            f'no joint_commands within {timeout} s; holding the last command', timeout))],
            state.step_index)

    def _run_free(self, now: float) -> None:
        wall0, sim0 = self._free_origin
        target = sim0 + self.settings['real_time_factor'] * (now - wall0)
        due = int((target - self.walker.t) / self.sim.control_period + 1e-9)
        if due > MAX_FREE_STEPS_PER_TICK:  # behind: step the most, drop the rest
            due = MAX_FREE_STEPS_PER_TICK
            self._free_origin = (now, self.walker.t + due * self.sim.control_period)
        for _ in range(due):
            if self.phase != 'running':
                break
            self._published_at = now
            self._advance()

    def _publish_diagnostics(self) -> None:
        now, c = time.monotonic(), self.count
        wall0, sim0, steps0 = self._diag_mark
        elapsed = max(now - wall0, 1e-9)
        rate = (self.walker.t - sim0) / elapsed
        self._diag_mark = (now, self.walker.t, c.steps)
        level = {'fallen': DiagnosticStatus.ERROR, 'waiting': DiagnosticStatus.WARN}.get(
            self.phase, DiagnosticStatus.OK)
        values = {
            'mode': self.settings['mode'], 'state': self.phase,
            'sim_time': f'{self.walker.t:.6f}', 'steps': c.steps,
            'real_time_factor': f'{rate:.3f}',
            'step_rate_hz': f'{(c.steps - steps0) / elapsed:.1f}',
            'lockstep_wait_fraction': f'{min(c.wait_s / elapsed, 1.0):.3f}',
            'lockstep_timeouts': c.timeouts, 'commands_received': c.commands,
            'commands_rejected': c.rejected, 'commands_stale': c.stale, 'falls': c.falls,
            'resets': c.resets, 'step_index': self.walker.step_index,
            'command_publishers': len(self.command_publishers()),
            'commands_foreign': self.pairing.foreign,
            'paired_controller': self.pairing.gid or 'none',
        }
        if self.settings['mode'] == 'free':
            values['command_age_max_periods'] = c.lag_max
            values['command_age_histogram'] = ' '.join(
                f'{age}:{count}' for age, count in sorted(c.lag_hist.items()))
            c.lag_max = 0
        c.wait_s = 0.0
        msg = DiagnosticArray()
        msg.header.stamp = stamp_of(self.walker.t)
        msg.status.append(DiagnosticStatus(
            level=level, name='walker_sim', hardware_id='walker',
            message=f'{self.phase}, {rate:.2f}x real time',
            values=[KeyValue(key=k, value=str(v)) for k, v in values.items()]))
        self.out.diag_pub.publish(msg)


def main(args=None) -> int:
    """Run walker_sim until SIGINT/SIGTERM or max_sim_time; 1 on invalid parameters."""
    node_main.init(args=args)
    try:
        node = WalkerSim()
    except (WalkerError, ParameterException) as err:
        rclpy.logging.get_logger('walker_sim').fatal(f'cannot start: {err}')
        rclpy.try_shutdown()
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        rclpy.try_shutdown()
        return 0
    node_main.spinning()
    executor = make_executor(node.settings['executor'])
    executor.add_node(node)
    gc.collect()
    gc.freeze()   # as cpg_walker.ros.node_main: no full collections over the startup objects
    try:
        while node_main.running() and not node.finished:
            executor.spin_once(timeout_sec=0.1)
        if node_main.running():
            late = node.out.wait_acknowledged(ACK_WAIT_S)
            if late:
                node.get_logger().warning(f'ending with samples not acknowledged within '
                                          f'{ACK_WAIT_S} s by every reader of {late}')
        deadline = time.monotonic() + LINGER_S
        while node_main.running() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
