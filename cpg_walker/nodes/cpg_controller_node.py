"""cpg_controller node: runs the CPG core once per joint_states, in lockstep with walker_sim."""

from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry as OdometryMsg
import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from cpg_controller.assembly import by_name, parse_contacts, parse_drive, parse_odometry
from cpg_controller.assembly import SensorAssembler
from cpg_controller.errors import CpgError, CpgInputError, CpgParamError
from cpg_controller.network import Cpg
from cpg_controller.params import load_cpg_params
from cpg_controller.signals import JOINT_NAMES, LEGS, Sensors, UNIT_NAMES
from cpg_walker.ros.info_subscription import destroy_info_subscriptions, InfoSubscription
from cpg_walker.ros.node_main import run_node
from cpg_walker.ros.node_parameters import declare_checked
from cpg_walker.common.parameters import NodeParameterError, Param
from cpg_walker.ros.pairing import gid_text, Pairing
from cpg_walker.common.share import data_file, PackageDataError
from cpg_walker.ros.wire import JointStateReader, JointStateWire, OdometryReader, WireError


#: Sim s a state, sensor or heel strike may lie ahead of the last step (further: rejected).
PLAUSIBLE_AHEAD_NS = 1_000_000_000
#: Sim s a heel strike may lie behind the last step (a late event; older: rejected).
LATE_STRIKE_NS = 50_000_000
BUFFERED = 20   # stamps of odom and foot_contacts kept while their joint_states is awaited
KNEES = ('left_knee', 'right_knee')
#: Subscription depth (messages): deep enough that a burst of garbage does not push the
#: walker's own messages out of the queue before they are taken.
DEPTH = 5000
LOG_PERIOD_S = 1.0   # wall s between log lines of one kind of problem
POLL_S = 0.05   # wall s between checks for states that wait too long
#: Heel strikes without a drive from the paired supervisor (it answers each one) after which
#: the pairing is given up, so that a restarted supervisor is paired again (a killed one
#: stays on the graph until its DDS lease runs out).
UNANSWERED_STRIKES = 3
GRAPH_PERIOD_S = 0.25   # wall s between looks at the graph for publishers of cpg/drive
DRIVE_WAIT_S = 0.3   # wall s a state waits for the drive answering its heel strike
FIRST_DRIVE_WAIT_S = 3.0   # wall s the first state waits for a (latched) drive
DRIVES_KEPT = 64   # drives kept by stamp
#: Wall s after which a repeat of the state just answered is answered again: walker_sim
#: repeats its initial state every 0.5 s while it waits, so a repeat that late means the
#: first answer was lost (published before walker_sim's reader was matched).
REANSWER_S = 0.25


def default_config_path():
    """The package's config/cpg.yaml (cpg_walker.common.share: source tree, ament, prefix)."""
    try:
        return data_file('config', 'cpg.yaml')
    except PackageDataError as error:
        raise CpgParamError(f'{error}; or set the config parameter') from None


def stamp_ns(header) -> int:
    """Integer nanoseconds of a message header's stamp."""
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def published_stance(msg) -> str | None:
    """The stance leg walker_sim reports: the one knee published exactly 0, 0, 0 (rigid).

    Returns:
        'left' or 'right', or None when the message cannot tell (both or neither knee
        exactly zero, or no efforts).
    """
    names = list(msg.name)
    if not (len(names) == len(msg.position) == len(msg.velocity) == len(msg.effort)):
        return None
    rigid = [leg for leg, knee in zip(LEGS, KNEES) if knee in names and all(
        values[names.index(knee)] == 0.0 for values in (msg.position, msg.velocity,
                                                         msg.effort))]
    return rigid[0] if len(rigid) == 1 else None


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
        self.wait_for_drive = settings['wait_for_drive']
        self.latest_only = settings['latest_only']
        self.drive_wait = settings['drive_wait']
        path = settings['config'] or default_config_path()
        params = load_cpg_params(path)
        self.cpg = Cpg(params)
        # Compile the kernels now (numba, cached after the first run), not on the first step.
        Cpg(params).step(Sensors(), params.drive.u_e_nominal, params.drive.u_s_nominal)
        self.u_e, self.u_s = params.drive.u_e_nominal, params.drive.u_s_nominal
        self.assembler = SensorAssembler()
        self.stale_timeout = settings['stale_timeout']
        self.start_timeout = settings['start_timeout']
        self.odom, self.contacts, self.pending = {}, {}, {}
        self.commands = self.last_ns = self.first_state_wall = None
        self.sensor_wall = 0.0   # wall s of the last odom or foot_contacts, valid or not
        self.started = False   # a start or reset event, or a resynchronisation, was seen
        self.strike_sides: list[tuple[int, str]] = []   # (stamp ns, leg) of known strikes
        self.stance = 'left'
        self.counts = {'steps': 0, 'frozen': 0, 'rejected_drive': 0, 'rejected_input': 0,
                       'clamped_dt': 0, 'strike_waits': 0, 'resyncs': 0, 'drive_waits': 0,
                       'drive_timeouts': 0, 'duplicates': 0, 'skipped': 0,
                       'strike_timeouts': 0, 'reanswers': 0, 'foreign_drives': 0}
        self.answered_wall = 0.0   # wall s of the last answer
        self.prev_contacts = None   # foot_contacts of the last state answered
        self.drives: dict[int, tuple[float, float]] = {}   # stamp ns -> (u_e, u_s)
        self.warned_no_drive = False
        # The start (or reset) event's stamp, and the wall s it was first heard.
        self.start_ns: int | None = None
        self.start_wall = 0.0
        self.warned_no_start_answer = False
        self.last_problem = ''
        self.logged: dict[str, float] = {}   # wall s each kind of problem was last logged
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
        # Wall s at which gait_events first had a publisher: until then no start event can
        # have come, whatever the states say (topics are matched one by one in discovery).
        self.events_matched_wall = None
        # Two readers of cpg/drive: a volatile one that matches any publisher (a person's
        # `ros2 topic pub` too), and a transient-local one that also receives the drive the
        # supervisor latched before this node started. Drives are kept by stamp, so a drive
        # received by both counts once.
        # Both with each sample's publisher GID: only the drives of the supervisor this node
        # is paired with count; another's are refused and reported (cpg_walker.ros.pairing).
        self.drive_pairing = Pairing('cpg/drive')
        self.strikes_without_drive = 0
        self.graph_wall = 0.0
        for qos in (10, QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                   durability=DurabilityPolicy.TRANSIENT_LOCAL)):
            InfoSubscription(self, JointState, 'cpg/drive', qos, self.on_drive)
        # Free-running: the newest sample only, best effort (a lost sample is replaced 2 ms
        # later by the next, where a reliable reader would wait for its repair).
        state_qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT) \
            if self.latest_only else DEPTH
        # The walker's state as raw bytes, read in place (cpg_walker.ros.wire), and the commands
        # written as bytes: no message objects built per period.
        self.readers = {'joint_states': JointStateReader(), 'foot_contacts': JointStateReader(),
                        'odom': OdometryReader()}
        self.create_subscription(JointState, 'joint_states', self.on_joint_states, state_qos,
                                 raw=True)
        self.create_subscription(JointState, 'foot_contacts', self.on_contacts, state_qos,
                                 raw=True)
        self.create_subscription(OdometryMsg, 'odom', self.on_odom, state_qos, raw=True)
        wall = rclpy.clock.Clock(clock_type=rclpy.clock.ClockType.STEADY_TIME)
        self.create_timer(1.0, self.publish_diagnostics, clock=wall)
        self.create_timer(POLL_S, self.check_stale, clock=wall)
        self.get_logger().info(f'cpg_controller ready (config {path})')

    def problem(self, counter: str, message: str) -> None:
        self.counts[counter] += 1
        self.last_problem = message
        # At most one line a second per kind of problem (the text before ':', digits aside),
        # so that a flood of one kind does not hide another.
        kind = message.split(':', 1)[0].rstrip('0123456789. ')
        now = time.monotonic()
        if now - self.logged.get(kind, -LOG_PERIOD_S) >= LOG_PERIOD_S:
            self.logged[kind] = now
            self.get_logger().error(message)

    def on_drive(self, msg: JointState, info: dict | None = None) -> None:
        gid = info['publisher_gid'].hex() if info else ''
        now, pairing = time.monotonic(), self.drive_pairing
        if gid and not pairing.own(gid, now):
            if pairing.new_sender(gid):
                self.get_logger().warning(f'cpg/drive from a second publisher {gid}: ignored, '
                                          f'paired with {pairing.gid}')
            self.problem('foreign_drives', 'cpg/drive from a second publisher ignored '
                         '(cpg_controller applies only the supervisor it is paired with)')
            return
        try:
            u_e, u_s = parse_drive(msg.name, msg.position)
            self.cpg.check_drive(u_e, u_s)
        except CpgError as err:
            self.problem('rejected_drive', f'cpg/drive rejected, keeping u_e={self.u_e}, '
                         f'u_s={self.u_s}: {err}')
            return
        self.strikes_without_drive = 0
        if gid and pairing.pair(gid, now):
            self.get_logger().info(f'paired with the supervisor publishing cpg/drive as {gid}')
        self.u_e, self.u_s = u_e, u_s
        self.drives[stamp_ns(msg.header)] = (u_e, u_s)
        for old in sorted(self.drives)[:-DRIVES_KEPT]:
            del self.drives[old]
        self.try_step()

    def drive_publishers(self) -> list[str]:
        """GIDs (hex) of the publishers of cpg/drive on the graph now."""
        return [gid_text(info.endpoint_gid) for info in self.get_publishers_info_by_topic(
            self.resolve_topic_name('cpg/drive'))]

    def check_drive_publishers(self, now: float) -> None:
        """Report new publishers of cpg/drive; give a pairing up when its supervisor left
        the graph or sent nothing for DRIVE_SILENCE_S."""
        if now - self.graph_wall < GRAPH_PERIOD_S:
            return
        self.graph_wall = now
        publishers = self.drive_publishers()
        fresh = self.drive_pairing.new_on_graph(publishers)
        reason = self.drive_pairing.check(now, float('inf'), publishers)
        if reason is None and self.drive_pairing.paired and \
                self.strikes_without_drive > UNANSWERED_STRIKES:
            reason = f'no drive for the last {self.strikes_without_drive} heel strikes'
            self.drive_pairing.drop()
        if reason is not None:
            self.get_logger().warning(f'pairing with the supervisor given up ({reason}); '
                                      'the next valid drive pairs again')
        if fresh:
            self.get_logger().warning(
                f'{len(publishers)} publishers on cpg/drive: cpg_controller applies only the '
                'drive of the supervisor it is paired with')

    def drive_at(self, ns: int) -> tuple[float, float]:
        """The drive for the step answering state ns: the newest one stamped at or before
        ns (a drive is stamped with the heel strike it answers), else the newest one."""
        due = [stamp for stamp in self.drives if stamp <= ns]
        if not due:
            return self.u_e, self.u_s
        return self.drives[max(due)]

    def latched_drive_expected(self) -> bool:
        """Whether a publisher that latches cpg/drive (the supervisor) is on the graph."""
        topic = self.resolve_topic_name('cpg/drive')
        return any(info.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                   for info in self.get_publishers_info_by_topic(topic))

    def awaiting_drive(self, ns: int, received: float) -> bool:
        """Whether state ns should wait for the drive of a heel strike inside its period
        (only once a supervisor has been heard from, and at most drive_wait s)."""
        if not self.drives:
            # A supervisor (a transient-local publisher) has a latched drive for us that may
            # still be on its way: the first step waits for it, at most FIRST_DRIVE_WAIT_S.
            if not (self.wait_for_drive or self.latched_drive_expected()):
                return False
            if time.monotonic() - self.first_state_wall < FIRST_DRIVE_WAIT_S:
                return True
            if not self.warned_no_drive:
                self.warned_no_drive = True
                self.get_logger().warning(f'no cpg/drive within {FIRST_DRIVE_WAIT_S} s of the '
                                          f'first state: starting with the nominal drive '
                                          f'u_e={self.u_e}, u_s={self.u_s}')
            return False
        if self.last_ns is None:
            return self.awaiting_start_answer()
        strikes = [t for t, _ in self.strike_sides if self.last_ns < t <= ns]
        if not strikes or max(strikes) in self.drives:
            return False
        if time.monotonic() - received < self.drive_wait:
            return True
        if self.drive_wait == 0.0:
            return False
        self.problem('drive_timeouts', f'no cpg/drive stamped {max(strikes) * 1e-9:.4f} s '
                     f'(the heel strike) within {self.drive_wait} s; stepping with the last')
        return False

    def awaiting_start_answer(self) -> bool:
        """Whether the first step should wait for the supervisor's answer to the start
        event (a drive stamped at it): the supervisor sends it once it has heard the start
        and the walker's odom and foot_contacts, so a walk started after it misses nothing
        there. At most FIRST_DRIVE_WAIT_S (a drive publisher that does not answer starts:
        a person's `ros2 topic pub`); never free-running (drive_wait 0) or when joining a
        walk in progress (no start event)."""
        if self.start_ns is None or self.drive_wait == 0.0 or self.start_ns in self.drives:
            return False
        if time.monotonic() - self.start_wall < FIRST_DRIVE_WAIT_S:
            return True
        if not self.warned_no_start_answer:
            self.warned_no_start_answer = True
            self.get_logger().warning(f'no cpg/drive answering the start event at '
                                      f'{self.start_ns * 1e-9:.4f} s within '
                                      f'{FIRST_DRIVE_WAIT_S} s: stepping with the last drive')
        return False

    def plausible(self, ns: int, what: str, behind: int = 0) -> bool:
        """Whether a stamp can belong to the walk (ahead of the last step by at most
        PLAUSIBLE_AHEAD_NS, behind it by at most `behind`); counts and logs it if not."""
        if self.last_ns is None or self.last_ns - behind < ns <= \
                self.last_ns + PLAUSIBLE_AHEAD_NS:
            return True
        if ns == self.last_ns and not behind:
            # The state just answered, again: walker_sim repeats its initial state while it
            # waits, and a repeat may cross the first answer. Nothing wrong with it.
            self.counts['duplicates'] += 1
            return False
        self.problem('rejected_input', f'{what} ignored: stamped {ns * 1e-9:.6f} s, the last '
                     f'step was at {self.last_ns * 1e-9:.6f} s')
        return False

    def on_events(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            try:
                if status.name == 'heel_strike':
                    self.on_heel_strike(stamp_ns(msg.header), status)
                elif status.name in ('start', 'reset'):
                    self.on_start(status, stamp_ns(msg.header))
            except CpgError as err:
                self.problem('rejected_input', f'gait_events entry ignored: {err}')
        self.try_step()

    def on_heel_strike(self, stamp: int, status) -> None:
        """A heel strike as walker_sim reports it: a leg, a `time` value (if any) equal to
        the stamp, at most one CPG max_step ahead of the last step (its state comes next)."""
        side = status.hardware_id
        if side not in LEGS:
            raise CpgInputError(f'heel_strike hardware_id {side!r} is not one of {LEGS}')
        text = {kv.key: kv.value for kv in status.values}.get('time')
        if text is None:
            text = repr(stamp * 1e-9)   # no time value: the stamp alone
        try:
            consistent = int(round(float(text) * 1e9)) == stamp
        except (ValueError, OverflowError):
            consistent = False
        if not consistent:
            raise CpgInputError(f'heel_strike time {text!r} s does not match its stamp '
                                f'{stamp * 1e-9:.9f} s')
        ahead = int(self.cpg.params.timing.max_step * 1e9)
        if self.last_ns is not None and stamp > self.last_ns + ahead:
            raise CpgInputError(f'heel_strike at {stamp * 1e-9:.6f} s is more than '
                                f'{ahead * 1e-9} s after the last step')
        if self.plausible(stamp, 'heel_strike', behind=LATE_STRIKE_NS):
            self.assembler.add_heel_strike(stamp, side)
            self.strikes_without_drive += 1
            self.strike_sides.append((stamp, side))

    def on_start(self, status, stamp: int) -> None:
        """The walker (re)starts: reset the oscillators for its stance side and, when its
        initial state is just after a heel strike, start the step clock there."""
        if status.hardware_id not in LEGS:
            raise CpgInputError(f'{status.name} hardware_id {status.hardware_id!r} is not '
                                f'one of {LEGS}')
        values = {kv.key: kv.value for kv in status.values}
        at_strike = values.get('at_heel_strike', '0.0') not in ('0', '0.0')
        restarted = self.last_ns is not None and stamp < self.last_ns
        if status.name == 'reset' and not self.plausible(stamp, 'reset'):
            return
        if status.name == 'reset' or self.last_ns is None or restarted:
            self.restart(status.hardware_id)
        if stamp != self.start_ns:
            self.start_ns, self.start_wall = stamp, time.monotonic()
        self.started = True
        if at_strike and self.assembler.last_strike_ns is None:
            self.assembler.last_strike_ns = stamp

    def restart(self, side: str) -> None:
        """Oscillators reset for stance leg side; no step taken, no heel strike known."""
        self.cpg.reset(side)  # nominal drive: the reset must not depend on message order
        self.assembler = SensorAssembler(stance_leg=side)
        self.stance, self.strike_sides = side, []
        self.last_ns = None
        self.prev_contacts = None

    def read(self, topic: str, data: bytes):
        """The values of a raw message of topic, or None (logged, counted) if malformed."""
        try:
            return self.readers[topic].read(data)
        except WireError as err:
            self.problem('rejected_input', f'{topic} ignored: {err}')
            return None

    def on_odom(self, data: bytes) -> None:
        self.sensor_wall = time.monotonic()
        msg = self.read('odom', data)
        if msg is None:
            return
        ns, pose = msg.stamp_ns, msg.pose
        if not self.plausible(ns, 'odom'):
            return
        try:
            odom = parse_odometry(ns, pose[0], pose[1], pose[5], pose[6], msg.twist[5])
        except CpgError as err:
            self.problem('rejected_input', f'odom ignored: {err}')
            return
        self.keep(self.odom, ns, odom)
        self.try_step()

    def on_contacts(self, data: bytes) -> None:
        self.sensor_wall = time.monotonic()
        msg = self.read('foot_contacts', data)
        if msg is None:
            return
        ns = msg.stamp_ns
        if not self.plausible(ns, 'foot_contacts'):
            return
        try:
            contacts = parse_contacts(ns, msg.name, msg.position, msg.effort)
        except CpgError as err:
            self.problem('rejected_input', f'foot_contacts ignored: {err}')
            return
        self.keep(self.contacts, ns, contacts)
        self.try_step()

    @staticmethod
    def keep(buffer: dict, ns: int, value) -> None:
        buffer[ns] = value
        for old in sorted(buffer)[:-BUFFERED]:
            del buffer[old]

    def on_joint_states(self, data: bytes) -> None:
        msg = self.read('joint_states', data)
        if msg is None:
            return
        ns = msg.stamp_ns
        if ns == self.last_ns and self.commands is not None and \
                time.monotonic() - self.answered_wall > REANSWER_S:
            self.answered_wall = time.monotonic()
            self.counts['reanswers'] += 1
            self.publish(ns, frozen=True)   # the same command; no oscillator step
            return
        if not self.plausible(ns, 'joint_states'):
            return
        try:
            by_name(msg.name, msg.position, JOINT_NAMES, 'joint_states.position')
            by_name(msg.name, msg.velocity, JOINT_NAMES, 'joint_states.velocity')
        except CpgError as err:
            self.problem('rejected_input', f'joint_states ignored: {err}')
            return
        for older in [k for k in self.pending if k < ns]:
            if self.latest_only:
                del self.pending[older]   # the walker has moved on: answer the newest
                self.counts['skipped'] += 1
            else:
                self.answer_frozen(older, 'a newer joint_states arrived first')
        self.pending[ns] = (msg, time.monotonic())
        if self.first_state_wall is None:
            self.first_state_wall = time.monotonic()
        self.try_step()

    def check_stale(self) -> None:
        self.check_drive_publishers(time.monotonic())
        self.try_step()   # states that waited for a drive go on after DRIVE_WAIT_S
        now = time.monotonic()
        if self.events_matched_wall is None and self.events_sub.get_publisher_count() > 0:
            self.events_matched_wall = now
        if not self.started and self.pending and self.start_event_overdue(now):
            self.resynchronise(self.pending[max(self.pending)][0])
        if not self.started:
            return   # nothing to hold yet: the state waits for the start or the resync
        if now - self.sensor_wall < POLL_S:
            return   # sensor messages are still coming in: the awaited ones may be queued
        for ns, (_, received) in sorted(self.pending.items()):
            if now - received > self.stale_timeout:
                self.answer_frozen(ns, f'no odom/foot_contacts/heel strike with its stamp '
                                       f'within {self.stale_timeout} s')

    def start_event_overdue(self, now: float) -> bool:
        """Whether a start event should have come by now: start_timeout after the first
        state and after gait_events was matched (or 10 x start_timeout after the first state
        if it never is)."""
        if now - self.first_state_wall > 10.0 * self.start_timeout:
            return True
        return (self.events_matched_wall is not None
                and now - max(self.first_state_wall, self.events_matched_wall)
                > self.start_timeout)

    def resynchronise(self, msg: JointState) -> None:
        """No start event came: join a walk in progress, stance leg from the rigid knee;
        the step clock starts at the next heel strike seen."""
        side = published_stance(msg)
        if side is not None:
            self.restart(side)
        self.started = True
        self.counts['resyncs'] += 1
        self.get_logger().warning(
            f'no start event within {self.start_timeout} s: joining the walk at '
            f'{msg.stamp_ns * 1e-9:.4f} s, stance leg {side or self.stance} '
            f"({'rigid knee' if side else 'default'}); step clock from the next heel strike")
        self.try_step()

    def expected_stance(self, ns: int) -> str:
        due = [strike for strike in self.strike_sides if strike[0] <= ns]
        return max(due)[1] if due else self.stance

    def try_step(self) -> None:
        if not self.started:
            return
        for ns in sorted(self.pending):
            if ns not in self.odom or ns not in self.contacts:
                continue
            msg = self.pending[ns][0]
            side = published_stance(msg)
            if side is not None and side != self.expected_stance(ns):
                self.counts['strike_waits'] += 1   # its heel_strike event is on its way
                continue
            if self.awaiting_strike(ns, self.pending[ns][1]):
                self.counts['strike_waits'] += 1   # its heel_strike event is on its way
                continue
            if self.awaiting_drive(ns, self.pending[ns][1]):
                self.counts['drive_waits'] += 1   # the supervisor answers the heel strike
                continue
            del self.pending[ns]
            self.step_at(ns, msg)

    def awaiting_strike(self, ns: int, received: float) -> bool:
        """Whether state ns shows a heel strike (a foot that was in the air at the last
        state now has its heel down) whose gait_events message has not arrived yet; waits
        at most stale_timeout (not at all with latest_only, where waiting only adds delay)."""
        before, now = self.prev_contacts, self.contacts[ns]
        if before is None or self.latest_only or self.last_ns is None:
            return False
        landed = [leg for i, leg in enumerate(LEGS)
                  if now.heel[i] and not (before.heel[i] or before.toe[i])]
        if not landed or all(any(self.last_ns < t <= ns and side == leg
                                 for t, side in self.strike_sides) for leg in landed):
            return False
        if time.monotonic() - received < self.stale_timeout:
            return True
        self.problem('strike_timeouts', f'foot_contacts at {ns * 1e-9:.4f} s show a heel '
                     f'landing but no heel_strike event came within {self.stale_timeout} s')
        return False

    def step_at(self, ns: int, msg: JointState) -> None:
        odom, contacts = self.odom.pop(ns), self.contacts.pop(ns)
        try:
            sensors = self.assembler.build(ns, msg.name, msg.position, msg.velocity,
                                           odom, contacts)
            u_e, u_s = self.drive_at(ns)
            if self.last_ns is None:
                self.commands = self.cpg.output(sensors, u_s)
            else:
                self.commands = self.cpg.step(sensors, u_e, u_s, self.step_dt(ns))
        except CpgError as err:
            self.problem('rejected_input', f'step at {ns} ns frozen: {err}')
            self.publish(ns, frozen=True)
            return
        self.stance = sensors.stance_leg
        self.strike_sides = [s for s in self.strike_sides if s[0] > ns]
        self.last_ns = ns
        self.prev_contacts = contacts
        for old in [k for k in (*self.odom, *self.contacts) if k <= ns]:
            self.odom.pop(old, None)
            self.contacts.pop(old, None)
        self.counts['steps'] += 1
        self.publish(ns)
        self.answered_wall = time.monotonic()

    def step_dt(self, ns: int) -> float:
        dt = (ns - self.last_ns) * 1e-9
        max_step = self.cpg.params.timing.max_step
        if dt > max_step:
            self.counts['clamped_dt'] += 1
            self.get_logger().warning(f'dt {dt:.4f} s clamped to {max_step} s',
                                      throttle_duration_sec=1.0)
            return max_step
        return dt  # dt <= 0 raises CpgInputError in the core: the step is frozen

    def answer_frozen(self, ns: int, why: str) -> None:
        msg, _ = self.pending.pop(ns)
        self.counts['frozen'] += 1
        self.last_problem = f'frozen: {why}'
        self.get_logger().warning(f'oscillators frozen: {why}', throttle_duration_sec=1.0)
        self.publish(ns, frozen=True)

    def publish(self, ns: int, frozen: bool = False) -> None:
        """joint_commands (and, after a step, cpg/state) stamped ns, the state answered."""
        if self.commands is None:
            return  # nothing valid to hold yet
        equilibrium = self.commands.equilibrium.tolist()
        stiffness = self.commands.stiffness.tolist()
        self.pub_commands.publish(self.command_wire.encode(ns, equilibrium, (), stiffness))
        if frozen:
            return
        self.pub_state.publish(self.state_wire.encode(ns, list(self.cpg.unit_outputs), (),
                                                      equilibrium + stiffness))

    def publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name='cpg_controller', hardware_id='cpg')
        status.level = DiagnosticStatus.OK if not self.last_problem else DiagnosticStatus.WARN
        status.message = self.last_problem or 'running'
        status.values = [KeyValue(key=k, value=str(v)) for k, v in self.counts.items()]
        status.values += [KeyValue(key='drive_publishers',
                                   value=str(len(self.drive_publishers()))),
                          KeyValue(key='u_e', value=repr(self.u_e)),
                          KeyValue(key='u_s', value=repr(self.u_s))]
        self.last_problem = ''
        msg = DiagnosticArray(status=[status])
        ns = self.last_ns or 0   # sim time of the last step
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        self.pub_diag.publish(msg)


def main(args=None) -> int:
    """Run the cpg_controller node until interrupted; exit 1 on a bad configuration."""
    return run_node('cpg_controller', CpgController, (CpgError,), args=args)


if __name__ == '__main__':
    raise SystemExit(main())
