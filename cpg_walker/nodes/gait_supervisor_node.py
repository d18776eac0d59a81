"""gait_supervisor node: measures each step and drives the CPG towards the desired gait."""

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from cpg_walker.ros.node_main import ClockJumps, run_node
from cpg_walker.ros.node_parameters import declare_checked
from cpg_walker.common.parameters import NodeParameterError, Param
from cpg_walker.common.share import data_file, PackageDataError
from cpg_walker.ros.wire import JointStateReader, OdometryReader, WireError
from cpg_walker.ros import supervisor_messages as messages
from gait_supervisor.config import load_supervisor_params
from gait_supervisor.errors import ConfigError, SupervisorError, TargetError
from gait_supervisor.steps import parse_foot
from gait_supervisor.supervisor import GaitSupervisor

SENSOR_DEPTH = 2000   # messages: 4 s of 2 ms samples, so a supervisor that falls behind loses none
#: Sim s a sample or event may lie behind / ahead of the newest hip sample; others are
#: rejected (a stamp of 0 in an empty message, a garbage stamp far ahead). Generous, because
#: topics arrive with their own delays: under load, or in a replay, a heel strike can arrive
#: a few hundred ms of sim time before the odom samples that lead up to it.
STAMP_BEHIND_S = 5.0
STAMP_AHEAD_S = 5.0
SAMPLE_AHEAD_S = 1.0   # a hip sample may lie this far ahead of the newest one
FIRST_SAMPLE_S = 1.0   # the first hip sample, and anything before it: this near the clock
CLOCK_JUMP_S = 1.0   # s: a forward jump of /clock larger than this is logged
#: Wall s without a foot_contacts sample taken after which the stream counts as stopped and
#: heel strikes resolve without it. Longer than Fast DDS takes to repair a lost sample (a
#: reliable reader holds every later one until then), so that a repair is waited for.
CONTACTS_SILENCE_S = 5.0
DRIVE_DEPTH = 10   # drives kept by the cpg/drive writer
EVENT_SIDES = ('left', 'right')   # of fall and reset (heel strikes: the core checks)


def default_config_path():
    """The package's config/supervisor.yaml (cpg_walker.common.share: source tree, ament,
    prefix)."""
    try:
        return data_file('config', 'supervisor.yaml')
    except PackageDataError as error:
        raise ConfigError(f'{error}; or set the config parameter') from None


#: The node's parameters (cpg_walker.common.parameters checks them all at start).
PARAMS = (
    Param('config', '', "supervisor YAML file ('' = config/supervisor.yaml of the package)",
          kind='str'),
)


class GaitSupervisorNode(Node):
    """ROS wrapper of GaitSupervisor (the README's topic table, docs/supervisor.md)."""

    def __init__(self):
        super().__init__('gait_supervisor',
                         parameter_overrides=[Parameter('use_sim_time', value=True)])
        try:
            settings = declare_checked(self, PARAMS)
        except NodeParameterError as err:
            raise ConfigError(str(err)) from None
        path = settings['config'] or default_config_path()
        self.core = GaitSupervisor(load_supervisor_params(path))
        self._logged_target = None
        self.rejected = 0   # malformed samples and events, or stamped outside the window
        self._newest = None   # sim s of the newest accepted hip sample
        # Sim s of a start event not yet answered: the drive stamped at it goes out once
        # odom and foot_contacts have come after it, so that the controller's first step
        # (which waits for that answer) tells the walk starts with all three matched here.
        self._start_pending = None
        self._since_start = set()   # of 'odom', 'foot_contacts': arrived since the start
        # Reliable, kept (a late controller gets the newest), and deep enough that drives
        # answering strikes resolved together are all delivered (KEEP_LAST drops unacked).
        latched = QoSProfile(depth=DRIVE_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self._drive_pub = self.create_publisher(JointState, 'cpg/drive', latched)
        self._metrics_pub = self.create_publisher(JointState, 'gait/step_metrics', 50)
        self._diag_pub = self.create_publisher(DiagnosticArray, 'diagnostics', 10)
        self.create_subscription(Float64, 'gait/desired_speed', self._on_speed, 10)
        self.create_subscription(Float64, 'gait/desired_step_frequency', self._on_frequency,
                                 10)
        self.create_subscription(DiagnosticArray, 'gait_events', self._on_events, 50)
        # 500 Hz streams as raw bytes, read in place (cpg_walker.ros.wire).
        self._odom_reader, self._contacts_reader = OdometryReader(), JointStateReader()
        self._contacts_wall = None   # wall s of the last foot_contacts sample taken
        self.create_subscription(Odometry, 'odom', self._on_odom, SENSOR_DEPTH, raw=True)
        self.create_subscription(JointState, 'foot_contacts', self._on_contacts, SENSOR_DEPTH,
                                 raw=True)
        self.create_timer(1.0, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        # /clock is walker_sim's: a jump back (a restarted walker, or a stray publisher) or
        # of more than CLOCK_JUMP_S ahead is logged and counted; the steps are measured on
        # the stamps of the walker's own messages, so it changes no measurement.
        self.clock_jumps = ClockJumps(self, "the steps are measured on the stamps of the "
                                      "walker's messages", CLOCK_JUMP_S)
        self._publish_drive(self.get_clock().now().nanoseconds * 1e-9)
        self.get_logger().info(f'config {path}; nominal drive u_e={self.core.drive.u_e:.3f} '
                               f'u_s={self.core.drive.u_s:.3f}')

    def _on_speed(self, message):
        self._set_target(self.core.set_desired_speed, message.data)

    def _on_frequency(self, message):
        self._set_target(self.core.set_desired_step_frequency, message.data)

    def _set_target(self, setter, value):
        try:
            update = setter(value)
        except TargetError as error:
            target = self.core.controller.target
            self.get_logger().error(f'{error}; keeping {target.speed:.3f} m/s, '
                                    f'{target.step_frequency:.3f} Hz')
            return
        if update == self._logged_target:
            return   # a republished target: nothing new to say
        self._logged_target = update
        applied = update.applied
        text = f'target {applied.speed:.3f} m/s, {applied.step_frequency:.3f} Hz'
        if update.clipped:
            self.get_logger().warning(
                f'requested {update.requested.speed:.3f} m/s, '
                f'{update.requested.step_frequency:.3f} Hz is outside the reachable region; '
                f'clipped to {text}')
        else:
            self.get_logger().info(text)

    def _in_window(self, seconds, what, ahead=STAMP_AHEAD_S):
        """Whether a stamp (s) lies near the newest hip sample (before the first one: near
        the sim clock); logs and counts it if not."""
        newest = self._newest
        if newest is None:
            newest, ahead = self.get_clock().now().nanoseconds * 1e-9, FIRST_SAMPLE_S
        if newest - STAMP_BEHIND_S <= seconds <= newest + ahead:
            return True
        self.rejected += 1
        self.get_logger().error(f'{what} stamped {seconds:.6f} s ignored: the newest hip '
                                f'sample is at {newest:.6f} s (allowed -{STAMP_BEHIND_S} s '
                                f'to +{ahead} s)', throttle_duration_sec=5.0)
        return False

    def _on_events(self, message):
        if any(status.name == 'start' for status in message.status):
            self._newest = None   # a walker (re)started: its time begins again
            self._start_pending = messages.to_seconds(message.header.stamp)
            self._since_start = set()
        try:
            events = messages.gait_events(message)
        except SupervisorError as error:
            self.rejected += 1
            self.get_logger().error(f'gait_events: {error}', throttle_duration_sec=5.0)
            return
        for kind, foot, seconds in events:
            if kind in ('fall', 'reset') and foot not in EVENT_SIDES:
                self.rejected += 1
                self.get_logger().error(f'gait_events {kind} ignored: hardware_id {foot!r} '
                                        f'is not one of {EVENT_SIDES}',
                                        throttle_duration_sec=5.0)
                continue
            if not self._in_window(seconds, f'gait_events {kind}'):
                continue
            try:
                self._handle_event(kind, foot, seconds)
            except SupervisorError as error:
                self.get_logger().error(f'gait_events: {kind} at {seconds:.3f} s ignored: '
                                        f'{error}', throttle_duration_sec=5.0)
        self._poll()

    def _handle_event(self, kind, foot, seconds):
        if kind == 'heel_strike':
            self.core.add_heel_strike(seconds, parse_foot(foot))
        elif kind == 'fall':
            self.core.fall()
            self.get_logger().warning(f'fall at {seconds:.3f} s: holding the drive')
        elif kind == 'reset':
            self.core.reset()
            self._publish_drive(seconds)
            self.get_logger().info(f'walker reset at {seconds:.3f} s: nominal drive')

    def _on_odom(self, data):
        try:
            message = self._odom_reader.read(data)
            sample = (messages.ns_to_seconds(message.stamp_ns), message.pose[0])
            if not self._in_window(sample[0], 'odom', SAMPLE_AHEAD_S):
                return
            self.core.add_hip_sample(*sample)
            self._newest = max(sample[0], self._newest or sample[0])
            self._since_start.add('odom')
        except (SupervisorError, WireError) as error:
            self.rejected += 1
            self.get_logger().error(f'odom: {error}', throttle_duration_sec=5.0)
            return
        self._poll()

    def _on_contacts(self, data):
        try:
            message = self._contacts_reader.read(data)
            sample = messages.contact_sample(messages.ns_to_seconds(message.stamp_ns),
                                             message.name, message.position)
            if self._in_window(sample[0], 'foot_contacts'):
                self.core.add_contacts(*sample)
                # Only a sample the measurement took counts as contacts still coming:
                # refused ones (malformed, or stamped outside the hip's window) do not.
                self._contacts_wall = time.monotonic()
                self._since_start.add('foot_contacts')
        except (SupervisorError, WireError) as error:
            self.rejected += 1
            self.get_logger().error(f'foot_contacts: {error}', throttle_duration_sec=5.0)
            return
        # A heel strike resolves once both the hip and the contacts past it have arrived,
        # whichever of the two comes last: the drive then does not depend on arrival order.
        self._poll()

    def _poll(self):
        lost = (self._contacts_wall is not None
                and time.monotonic() - self._contacts_wall > CONTACTS_SILENCE_S)
        for update in self.core.poll(contacts_lost=lost):
            if update.step is not None:
                self._metrics_pub.publish(
                    messages.step_metrics_message(update.step, update.drive_during_step))
            self._publish_drive(update.time)
        if self._start_pending is not None and len(self._since_start) == 2:
            self._publish_drive(self._start_pending)   # the answer to the start event
            self._start_pending = None

    def _publish_drive(self, seconds):
        self._drive_pub.publish(messages.drive_message(self.core.drive, max(seconds, 0.0)))

    def _publish_diagnostics(self):
        self._diag_pub.publish(self.diagnostics(self.get_clock().now().to_msg()))

    def diagnostics(self, stamp):
        """The node's health as a DiagnosticArray stamped ``stamp``."""
        problems, values = self.core.health()
        values = {**values, 'rejected_inputs': self.rejected,
                  'clock_jumps': self.clock_jumps.count}
        level = DiagnosticStatus.WARN if problems else DiagnosticStatus.OK
        status = messages.status_message(
            'gait_supervisor', level, '; '.join(problems) or 'ok', values)
        array = DiagnosticArray(status=[status])
        array.header.stamp = stamp
        return array


def main(args=None) -> int:
    """Run gait_supervisor until SIGINT or SIGTERM; 1 on a bad configuration."""
    return run_node('gait_supervisor', GaitSupervisorNode, (ConfigError,), args=args)


if __name__ == '__main__':
    raise SystemExit(main())
