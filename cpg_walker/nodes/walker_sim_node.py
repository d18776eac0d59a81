"""walker_sim node: steps the walker in lockstep with its controller and publishes sim time.

The wiring only: walker_sim.pacing decides when the walker steps and what a fall does; this
node reads the commands of the controller it is paired with (cpg_walker.ros.pairing),
publishes through cpg_walker.nodes.walker_outputs and reports diagnostics.
"""

from __future__ import annotations

from pathlib import Path
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from cpg_walker.common.parameters import NodeParameterError, Param
from cpg_walker.common.share import data_file
from cpg_walker.nodes.walker_outputs import Outputs, PacerSink, stamp_of
from cpg_walker.ros import node_main
from cpg_walker.ros.info_subscription import destroy_info_subscriptions, InfoSubscription
from cpg_walker.ros.node_main import make_executor
from cpg_walker.ros.node_parameters import declare_checked
from cpg_walker.ros.pairing import gid_text, Pairing
from cpg_walker.ros.wire import JointStateReader, WireError
from walker_sim import messages as mg
from walker_sim.errors import CommandError, ParameterError, WalkerError
from walker_sim.initial_states import INITIAL_STATES
from walker_sim.pacing import hold_command, MODES, ON_FALL, Pacer, PacingSettings
from walker_sim.params import load_walker_config
from walker_sim.dynamics import Model
from walker_sim.simulator import Walker

__all__ = ['WalkerSim', 'default_params_file', 'main']

EXECUTORS = ('events', 'single_threaded')
POLL_PERIOD_S = 0.01         # wall s: lockstep timeouts, waiting, free running
UNTHROTTLED_REJECTIONS = 10  # then at most one log line per second
LINGER_S = 0.3               # wall s of spinning after the last step, to deliver it
#: Wall s, at most, that walker_sim waits at max_sim_time or after SIGINT/SIGTERM for its
#: readers to acknowledge every sample before it exits, so that a recorder running seconds
#: behind on a loaded machine still gets the end of the run. A reader that is up to date
#: acknowledges at once; a second signal ends the wait.
ACK_WAIT_S = 10.0
#: Wall s between looks at the graph for the publishers of joint_commands.
GRAPH_PERIOD_S = 0.25
LEVELS = {'ok': DiagnosticStatus.OK, 'warn': DiagnosticStatus.WARN,
          'error': DiagnosticStatus.ERROR}
PACING = tuple(field for field in PacingSettings.__dataclass_fields__)


def default_params_file() -> Path:
    """The package's config/walker.yaml (cpg_walker.common.share: source tree, ament,
    prefix)."""
    return data_file('config', 'walker.yaml')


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
    """ROS wrapper of walker_sim.pacing.Pacer (the README's topic table,
    docs/walker_sim_node.md)."""

    def destroy_node(self) -> None:
        """Destroy the publisher-GID subscriptions first (Node.destroy_node skips them)."""
        destroy_info_subscriptions(self)
        super().destroy_node()

    def __init__(self) -> None:
        super().__init__('walker_sim')
        self.settings = self._settings()
        path = Path(self.settings['params_file'] or default_params_file())
        self.params, self.sim = load_walker_config(path)
        pacing = PacingSettings(**{name: self.settings[name] for name in PACING})
        self.out = Outputs(self, Model(self.params))
        self.pacer = Pacer(self.params, self.sim, pacing, PacerSink(self, self.out, self.sim))
        # Compile the kernels now (numba, cached after the first run), not on the first step.
        Walker(self.params, self.sim, self.pacer.walker.state).step(hold_command())
        self._reported_end = False
        # Lockstep answers every state, in order; free mode runs with the newest command
        # only, so a queue of one keeps a busy walker from working through stale ones
        # (and best effort: a lost command is replaced by the next, not repaired late).
        lockstep = pacing.mode == 'lockstep'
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
        self.pacer.start()
        self.get_logger().info(
            f"{pacing.mode} mode, initial state {pacing.initial_state!r}, parameters from "
            f'{path}; waiting for the first joint_commands')

    @property
    def walker(self):
        return self.pacer.walker

    @property
    def finished(self) -> bool:
        """True once max_sim_time is reached."""
        return self.pacer.finished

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
        self.settings.update((k, v) for k, v in checked.items() if k in self.settings)
        changes = {k: v for k, v in checked.items() if k in PACING}
        if changes and hasattr(self, 'pacer'):
            self.pacer.update(**changes)
        return SetParametersResult(successful=True)

    def _poll_period(self) -> float:
        if self.settings['mode'] == 'lockstep':
            return POLL_PERIOD_S
        return min(POLL_PERIOD_S, max(0.001, self.sim.control_period
                                      / self.settings['real_time_factor']))

    def command_publishers(self) -> list[str]:
        """GIDs (hex) of the publishers of joint_commands on the graph now."""
        return [gid_text(info.endpoint_gid)
                for info in self.get_publishers_info_by_topic(self._commands_topic)]

    def _announce_foreign(self, text: str) -> None:
        """A `foreign_publisher` event on gait_events (recorded); value = publishers seen."""
        count = len(self.command_publishers())
        self.pacer.event('foreign_publisher', (f'{text}; its commands are ignored',
                                               float(count)))

    def _check_publishers(self, now: float) -> None:
        """Report new publishers of joint_commands; give the pairing up when the paired
        controller left the graph or stayed silent past lockstep_timeout while running."""
        if now - self._graph_at < GRAPH_PERIOD_S:
            return
        self._graph_at = now
        publishers = self.command_publishers()
        if self.pairing.new_on_graph(publishers):
            nodes = ', '.join(sorted({f'{i.node_namespace.rstrip("/")}/{i.node_name}'
                                      for i in self.get_publishers_info_by_topic(
                                          self._commands_topic)}))
            self.get_logger().warning(
                f'{len(publishers)} publishers on joint_commands ({nodes}): walker_sim steps '
                f'only on the one it is paired with ({self.pairing.gid or "none yet"})')
            self._announce_foreign(f'{len(publishers)} publishers on joint_commands')
        running = self.pacer.phase == 'running'
        timeout = self.settings['lockstep_timeout'] if running else 1e9
        reason = self.pairing.check(now, timeout, publishers)
        if reason is not None:
            self.get_logger().warning(f'pairing with the controller given up ({reason}); the '
                                      'next accepted command pairs again')

    def _on_command(self, data: bytes, info: dict) -> None:
        gid, now = info['publisher_gid'].hex(), time.monotonic()
        if not self.pairing.own(gid, now):
            self.pacer.throttled('warning', 'foreign', (
                f'joint_commands from a second publisher ({gid}) ignored: walker_sim steps '
                f'only on the controller it is paired with ({self.pairing.gid}); '
                f'{self.pairing.foreign} ignored so far'))
            if self.pairing.new_sender(gid):
                self._announce_foreign(f'publisher {gid} sent joint_commands')
            return
        try:
            msg = self._command_reader.read(data)
            command = mg.command_from_joint_state(msg.name, msg.position, msg.effort, self.sim)
        except (CommandError, WireError) as err:
            count = self.pacer.count
            count.rejected += 1
            text = f'joint_commands rejected (keeping the last valid command): {err}'
            if count.rejected <= UNTHROTTLED_REJECTIONS:
                self.get_logger().error(text)
            else:
                self.pacer.throttled('error', 'rejected', text)
            return
        if self.pacer.on_command(msg.stamp_ns, command) and self.pairing.pair(gid, now):
            self.get_logger().info(f'paired with the controller publishing joint_commands as '
                                   f'{gid}')
        self._report_end()

    def _poll(self) -> None:
        self._check_publishers(time.monotonic())
        self.pacer.poll()
        self._report_end()

    def _report_end(self) -> None:
        """Diagnostics at once when max_sim_time is reached (the last ones recorded)."""
        if self.pacer.finished and not self._reported_end:
            self._reported_end = True
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        pacer, now = self.pacer, time.monotonic()
        level, text, values = pacer.diagnostics(now)
        values.update({'command_publishers': len(self.command_publishers()),
                       'commands_foreign': self.pairing.foreign,
                       'paired_controller': self.pairing.gid or 'none'})
        msg = DiagnosticArray()
        msg.header.stamp = stamp_of(pacer.walker.t)
        msg.status.append(DiagnosticStatus(
            level=LEVELS[level], name='walker_sim', hardware_id='walker', message=text,
            values=[KeyValue(key=k, value=str(v)) for k, v in values.items()]))
        self.out.diag_pub.publish(msg)


def _spin(node: WalkerSim) -> None:
    """Step until SIGINT/SIGTERM or max_sim_time, then let the readers take the last states."""
    executor = make_executor(node.settings['executor'])
    executor.add_node(node)
    try:
        while node_main.running() and not node.finished:
            executor.spin_once(timeout_sec=0.1)
        if rclpy.ok():
            late = node.out.wait_acknowledged(ACK_WAIT_S)
            if late:
                node.get_logger().warning(f'ending with samples not acknowledged within '
                                          f'{ACK_WAIT_S:g} s by every reader of {late}')
        deadline = time.monotonic() + LINGER_S
        while node_main.running() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
    finally:
        executor.shutdown()


def main(args=None) -> int:
    """Run walker_sim until SIGINT/SIGTERM or max_sim_time; 1 on invalid parameters."""
    return node_main.run_node('walker_sim', WalkerSim, (WalkerError, ParameterException),
                              spin=_spin, args=args)


if __name__ == '__main__':
    raise SystemExit(main())
