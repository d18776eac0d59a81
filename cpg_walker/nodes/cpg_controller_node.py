"""cpg_controller node: runs the CPG core once per joint_states, in lockstep with walker_sim.

The wiring only: the messages are read here and handed to cpg_controller.lockstep, which
decides when each state is answered; the answers are published here. Only the drives of
the supervisor this node is paired with count (cpg_walker.ros.pairing).
"""

from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry as OdometryMsg
import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from cpg_controller.errors import CpgError, CpgParamError
from cpg_controller.lockstep import DRIVE_WAIT_S, GaitEvent, LockstepSettings, LockstepSync
from cpg_controller.lockstep import POLL_S
from cpg_controller.network import Cpg
from cpg_controller.params import load_cpg_params
from cpg_controller.signals import JOINT_NAMES, Sensors, UNIT_NAMES
from cpg_walker.common.parameters import NodeParameterError, Param
from cpg_walker.common.share import data_file, PackageDataError
from cpg_walker.ros.info_subscription import destroy_info_subscriptions, InfoSubscription
from cpg_walker.ros.node_main import log_at, run_node
from cpg_walker.ros.node_parameters import declare_checked
from cpg_walker.ros.pairing import gid_text, Pairing
from cpg_walker.ros.wire import JointStateReader, JointStateWire, OdometryReader, WireError

#: Subscription depth (messages): deep enough that a burst of garbage does not push the
#: walker's own messages out of the queue before they are taken.
DEPTH = 5000
#: Heel strikes without a drive from the paired supervisor (it answers each one) after which
#: the pairing is given up, so that a restarted supervisor is paired again (a killed one
#: stays on the graph until its DDS lease runs out).
UNANSWERED_STRIKES = 3
GRAPH_PERIOD_S = 0.25   # wall s between looks at the graph for publishers of cpg/drive


def default_config_path():
    """The package's config/cpg.yaml (cpg_walker.common.share: source tree, ament, prefix)."""
    try:
        return data_file('config', 'cpg.yaml')
    except PackageDataError as error:
        raise CpgParamError(f'{error}; or set the config parameter') from None


def stamp_ns(header) -> int:
    """Integer nanoseconds of a message header's stamp."""
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


#: The node's parameters (cpg_walker.common.parameters checks them all at start).
PARAMS = (
    Param('config', '', "CPG YAML file ('' = config/cpg.yaml of the package)",
          kind='str'),
    Param('stale_timeout', 0.5, 'wall s to wait for the odom and foot_contacts of a '
          'joint_states stamp before answering it with the held command', above=0.0,
          high=3600.0, unit='s'),
    Param('start_timeout', 1.0, 'wall s to wait for a start event before resynchronising '
          'from the published state (a controller restarted mid-walk)', above=0.0,
          high=3600.0, unit='s'),
    Param('wait_for_drive', True, 'let the first step wait (at most 3 s) for a drive on '
          'cpg/drive even before a supervisor is discovered (false: start at once with the '
          'nominal drive when no supervisor is on the graph)', kind='bool'),
    Param('drive_wait', DRIVE_WAIT_S, 'wall s a state holding a heel strike waits for the '
          'drive answering it (lockstep); 0 never waits (free-running)', low=0.0, high=10.0,
          unit='s'),
    Param('latest_only', False, 'read joint_states, odom and foot_contacts with a queue of '
          'one, so that a controller that falls behind answers the newest state and skips '
          'the older ones (free-running); lockstep needs every state', kind='bool'),
)


class CpgController(Node):
    """Subscribes to the walker's state, publishes joint_commands, cpg/state, diagnostics."""

    def destroy_node(self) -> None:
        """Destroy the publisher-GID subscriptions first (Node.destroy_node skips them)."""
        destroy_info_subscriptions(self)
        super().destroy_node()

    def __init__(self) -> None:
        # No use_sim_time: every step is timed by the stamp of the state it answers, and
        # the diagnostics carry the sim time of the last step; /clock is not needed.
        super().__init__('cpg_controller')
        try:
            settings = declare_checked(self, PARAMS)
        except NodeParameterError as err:
            raise CpgParamError(str(err)) from None
        path = settings['config'] or default_config_path()
        params = load_cpg_params(path)
        # Compile the kernels now (numba, cached after the first run), not on the first step.
        Cpg(params).step(Sensors(), params.drive.u_e_nominal, params.drive.u_s_nominal)
        self.sync = LockstepSync(
            Cpg(params), LockstepSettings(**{name: settings[name] for name in (
                'stale_timeout', 'start_timeout', 'wait_for_drive', 'drive_wait',
                'latest_only')}),
            answer=self.publish, log=self.log, supervisor_expected=self.latched_drive_expected)
        # Deep writer histories: a slow reader (the recorder) loses no sample (2 s of them).
        self.pub_commands = self.create_publisher(JointState, 'joint_commands', 1000)
        self.pub_state = self.create_publisher(JointState, 'cpg/state', 1000)
        self.pub_diag = self.create_publisher(DiagnosticArray, 'diagnostics', 10)
        self.command_wire = JointStateWire(JOINT_NAMES, (6, 0, 6))
        self.state_wire = JointStateWire(UNIT_NAMES, (len(UNIT_NAMES), 0, 12))
        # Events and drives first: of the messages ready in one wait, their callbacks run
        # before the state's, so a heel strike is known to the step it belongs to.
        self.events_sub = self.create_subscription(DiagnosticArray, 'gait_events',
                                                   self.on_events, DEPTH)
        # Two readers of cpg/drive: a volatile one that matches any publisher (a person's
        # `ros2 topic pub` too), and a transient-local one that also receives the drive the
        # supervisor latched before this node started. Drives are kept by stamp, so a drive
        # received by both counts once. Both with each sample's publisher GID.
        self.drive_pairing = Pairing('cpg/drive')
        self.graph_wall = 0.0
        for qos in (10, QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                   durability=DurabilityPolicy.TRANSIENT_LOCAL)):
            InfoSubscription(self, JointState, 'cpg/drive', qos, self.on_drive)
        # Free-running: the newest sample only, best effort (a lost sample is replaced 2 ms
        # later by the next, where a reliable reader would wait for its repair).
        state_qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT) \
            if settings['latest_only'] else DEPTH
        # The walker's state as raw bytes, read in place (cpg_walker.ros.wire), and the
        # commands written as bytes: no message objects built per period.
        self.readers = {'joint_states': JointStateReader(), 'foot_contacts': JointStateReader(),
                        'odom': OdometryReader()}
        for kind, topic, callback in ((JointState, 'joint_states', self.on_joint_states),
                                      (JointState, 'foot_contacts', self.on_contacts),
                                      (OdometryMsg, 'odom', self.on_odom)):
            self.create_subscription(kind, topic, callback, state_qos, raw=True)
        wall = rclpy.clock.Clock(clock_type=rclpy.clock.ClockType.STEADY_TIME)
        self.create_timer(1.0, self.publish_diagnostics, clock=wall)
        self.create_timer(POLL_S, self.check_stale, clock=wall)
        self.get_logger().info(f'cpg_controller ready (config {path})')

    def log(self, level: str, text: str) -> None:
        log_at(self, level, text)

    def read(self, topic: str, data: bytes):
        """The values of a raw message of topic, or None (logged, counted) if malformed."""
        try:
            return self.readers[topic].read(data)
        except WireError as err:
            self.sync.problem('rejected_input', f'{topic} ignored: {err}')
            return None

    def on_events(self, msg: DiagnosticArray) -> None:
        stamp = stamp_ns(msg.header)
        self.sync.on_events([GaitEvent(status.name, status.hardware_id, stamp,
                                       {kv.key: kv.value for kv in status.values})
                             for status in msg.status])

    def on_odom(self, data: bytes) -> None:
        msg = self.read('odom', data)
        if msg is None:
            self.sync.sensor_seen()
        else:
            self.sync.on_odom(msg.stamp_ns, msg.pose, msg.twist)

    def on_contacts(self, data: bytes) -> None:
        msg = self.read('foot_contacts', data)
        if msg is None:
            self.sync.sensor_seen()
        else:
            self.sync.on_contacts(msg.stamp_ns, msg.name, msg.position, msg.effort)

    def on_joint_states(self, data: bytes) -> None:
        msg = self.read('joint_states', data)
        if msg is not None:
            self.sync.on_joint_states(msg)

    def on_drive(self, msg: JointState, info: dict | None = None) -> None:
        gid = info['publisher_gid'].hex() if info else ''
        now, pairing = time.monotonic(), self.drive_pairing
        if gid and not pairing.own(gid, now):
            if pairing.new_sender(gid):
                self.get_logger().warning(f'cpg/drive from a second publisher {gid}: ignored, '
                                          f'paired with {pairing.gid}')
            self.sync.problem('foreign_drives', 'cpg/drive from a second publisher ignored '
                              '(cpg_controller applies only the supervisor it is paired with)')
            return
        if self.sync.on_drive(stamp_ns(msg.header), msg.name, msg.position) and gid and \
                pairing.pair(gid, now):
            self.get_logger().info(f'paired with the supervisor publishing cpg/drive as {gid}')

    def drive_publishers(self) -> list[str]:
        """GIDs (hex) of the publishers of cpg/drive on the graph now."""
        return [gid_text(info.endpoint_gid) for info in self.get_publishers_info_by_topic(
            self.resolve_topic_name('cpg/drive'))]

    def latched_drive_expected(self) -> bool:
        """Whether a publisher that latches cpg/drive (the supervisor) is on the graph."""
        topic = self.resolve_topic_name('cpg/drive')
        return any(info.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                   for info in self.get_publishers_info_by_topic(topic))

    def check_drive_publishers(self, now: float) -> None:
        """Report new publishers of cpg/drive; give a pairing up when its supervisor left
        the graph or left UNANSWERED_STRIKES heel strikes unanswered."""
        if now - self.graph_wall < GRAPH_PERIOD_S:
            return
        self.graph_wall = now
        publishers = self.drive_publishers()
        fresh = self.drive_pairing.new_on_graph(publishers)
        reason = self.drive_pairing.check(now, float('inf'), publishers)
        unanswered = self.sync.strikes_without_drive
        if reason is None and self.drive_pairing.paired and unanswered > UNANSWERED_STRIKES:
            reason = f'no drive for the last {unanswered} heel strikes'
            self.drive_pairing.drop()
        if reason is not None:
            self.get_logger().warning(f'pairing with the supervisor given up ({reason}); '
                                      'the next valid drive pairs again')
        if fresh:
            self.get_logger().warning(
                f'{len(publishers)} publishers on cpg/drive: cpg_controller applies only the '
                'drive of the supervisor it is paired with')

    def check_stale(self) -> None:
        self.check_drive_publishers(time.monotonic())
        if self.events_sub.get_publisher_count() > 0:
            self.sync.events_matched()
        self.sync.poll()

    def publish(self, ns: int, commands, unit_outputs) -> None:
        """joint_commands (and, after a step, cpg/state) stamped ns, the state answered."""
        equilibrium = commands.equilibrium.tolist()
        stiffness = commands.stiffness.tolist()
        self.pub_commands.publish(self.command_wire.encode(ns, equilibrium, (), stiffness))
        if unit_outputs is not None:
            self.pub_state.publish(self.state_wire.encode(ns, list(unit_outputs), (),
                                                          equilibrium + stiffness))

    def publish_diagnostics(self) -> None:
        sync = self.sync
        status = DiagnosticStatus(name='cpg_controller', hardware_id='cpg')
        status.level = DiagnosticStatus.OK if not sync.last_problem else DiagnosticStatus.WARN
        status.message = sync.last_problem or 'running'
        status.values = [KeyValue(key=k, value=str(v)) for k, v in sync.counts.items()]
        status.values += [KeyValue(key='drive_publishers',
                                   value=str(len(self.drive_publishers()))),
                          KeyValue(key='u_e', value=repr(sync.u_e)),
                          KeyValue(key='u_s', value=repr(sync.u_s))]
        sync.last_problem = ''
        msg = DiagnosticArray(status=[status])
        ns = sync.last_ns or 0   # sim time of the last step
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        self.pub_diag.publish(msg)


def main(args=None) -> int:
    """Run the cpg_controller node until interrupted; exit 1 on a bad configuration."""
    return run_node('cpg_controller', CpgController, (CpgError,), args=args)


if __name__ == '__main__':
    raise SystemExit(main())
