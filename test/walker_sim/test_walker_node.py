"""walker_sim as a process, driven over DDS by the stand-in programs from this test."""

import math
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
import numpy as np
import pytest
import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from walker_sim import kernels as kn
from walker_sim import messages as mg
from walker_sim.dynamics import Foot, Mode
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import JOINT_NAMES, JointCommands, Walker, WalkerState
from walker_sim.standin import StandInController, orbit_state

PERIOD_NS = 2_000_000
NODE = [sys.executable, '-m', 'cpg_walker.nodes.walker_sim_node', '--ros-args']
QOS = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)


class StandInAnswer:
    """The stand-in programs fed only with what walker_sim publishes (state rebuilt)."""

    def __init__(self):
        self.controller = StandInController()
        self.stance = 'left'

    def on_event(self, kind, side, t):
        if kind == 'heel_strike':
            self.controller.heel_strike(t)
            self.stance = side

    def __call__(self, t, position, velocity, odom, flags):
        q, qd = mg.coordinates_from_topics(position, velocity, odom, self.stance)
        locked = (abs(q[kn.TH2] - q[kn.TH2S]) < 1e-9
                  and abs(qd[kn.TH2] - qd[kn.TH2S]) < 1e-6)
        swing = flags[2:] if self.stance == 'left' else flags[:2]
        foot2 = Foot.TOE if any(swing) else Foot.AIR
        state = WalkerState(t, q, qd, Mode(locked, Foot.FLAT, foot2), self.stance)
        return self.controller.commands(state)


def reference_run(duration_s):
    """The same controller and state reconstruction in one process: heel strikes, final x."""
    params, sim = WalkerParams(), SimParams()
    walker, answer = Walker(params, sim, orbit_state()), StandInAnswer()
    state, strikes = walker.state, []
    zero = JointCommands(np.zeros(6), np.zeros(6))
    forces = walker.forces()
    while state.t < duration_s - 1e-9:
        position, velocity, _ = mg.joint_state_values(state, sim, zero)
        odom = mg.odometry_values(state.q, state.qd)
        z, w = odom.quaternion_zw
        odom = mg.Odometry(odom.x, odom.y, odom.vx, odom.vy, 2.0 * math.atan2(z, w),
                           odom.pitch_rate)
        flags, _, _ = mg.contact_values(state.mode, forces, state.stance_side)
        t = int(round(state.t * 1e9)) * 1e-9
        result = walker.step(answer(t, position, velocity, odom, flags))
        for event in result.events:
            answer.on_event(event.kind, event.side, event.time)
            if event.kind == 'heel_strike':
                strikes.append((event.time, event.side))
        state, forces = result.state, result.forces
    return strikes, state.q[kn.XH]


def _ns(stamp):
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class Driver(Node):
    """Answers joint_states with commands stamped like the state they answer.

    answer(t, position, velocity, odom, flags) returns JointCommands; `tamper` maps the index
    of a state to (bad messages sent first, whether the good command follows).
    """

    def __init__(self, answer, tamper=None, full_state=True):
        super().__init__('walker_test_driver')
        self.answer, self.tamper, self.full_state = answer, tamper or {}, full_state
        self.odoms, self.flags, self.pending = {}, {}, {}
        self.stamps, self.clock_ns, self.events, self.diagnostics = [], [], [], []
        self.hip_x, self.markers, self.deferred = {}, [], 0
        self.answered, self.first_answer_wall, self.last_state_wall = set(), None, None
        self.pub = self.create_publisher(JointState, 'joint_commands', QOS)
        # Created before joint_states: in one wait their callbacks run first.
        self.create_subscription(DiagnosticArray, 'gait_events', self._on_events, QOS)
        if full_state:
            self.create_subscription(Odometry, 'odom', self._on_odom, QOS)
            self.create_subscription(JointState, 'foot_contacts', self._on_contacts, QOS)
        self.create_subscription(JointState, 'joint_states', self._on_joints, QOS)
        self.create_subscription(Clock, 'clock', lambda m: self.clock_ns.append(_ns(m.clock)),
                                 QOS)
        self.create_subscription(DiagnosticArray, 'diagnostics', self._on_diagnostics, QOS)
        self.create_subscription(MarkerArray, 'markers', self.markers.append, QOS)

    def _on_events(self, msg):
        stamp = _ns(msg.header.stamp)
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            self.events.append((stamp, status.name, status.hardware_id, values))
            if isinstance(self.answer, StandInAnswer):
                self.answer.on_event(status.name, status.hardware_id, float(values['time']))
        for pending in sorted(self.pending):
            self._try(pending)

    def _on_odom(self, msg):
        p, v = msg.pose.pose, msg.twist.twist
        pitch = 2.0 * math.atan2(p.orientation.z, p.orientation.w)
        self.odoms[_ns(msg.header.stamp)] = mg.Odometry(
            p.position.x, p.position.y, v.linear.x, v.linear.y, pitch, v.angular.z)
        self._try(_ns(msg.header.stamp))

    def _on_contacts(self, msg):
        self.flags[_ns(msg.header.stamp)] = list(msg.position)
        self._try(_ns(msg.header.stamp))

    def _on_joints(self, msg):
        stamp = _ns(msg.header.stamp)
        self.stamps.append(stamp)
        self.last_state_wall = time.monotonic()
        self.pending[stamp] = msg
        self._try(stamp)

    def _on_diagnostics(self, msg):
        self.diagnostics.append({kv.key: kv.value for kv in msg.status[0].values})

    def _try(self, stamp):
        if stamp not in self.pending or (self.full_state and (
                stamp not in self.odoms or stamp not in self.flags)):
            return
        if self._heel_strike_not_seen_yet(stamp):
            return  # gait_events and joint_states are separate topics: wait for the event
        msg = self.pending.pop(stamp)
        if stamp in self.answered:
            return  # the first state is repeated until answered
        odom = self.odoms.pop(stamp, None)
        if odom is not None:
            self.hip_x[stamp] = odom.x
        cmd = self.answer(stamp * 1e-9, msg.position, msg.velocity, odom,
                          self.flags.pop(stamp, None))
        bad, send_good = self.tamper.get(len(self.answered), ((), True))
        for names, position, effort in bad:
            out = JointState(name=list(names), position=position, effort=effort)
            out.header.stamp = msg.header.stamp
            self.pub.publish(out)
        if send_good:
            out = JointState(name=list(JOINT_NAMES), position=cmd.equilibrium.tolist(),
                             effort=cmd.stiffness.tolist())
            out.header.stamp = msg.header.stamp
            self.pub.publish(out)
        self.answered.add(stamp)
        if self.first_answer_wall is None:
            self.first_answer_wall = time.monotonic()

    def _heel_strike_not_seen_yet(self, stamp):
        """The stance knee is published as exactly 0 rad, 0 rad/s: a new side there means a
        heel strike in the period ending at `stamp`, whose event must be applied first."""
        if not isinstance(self.answer, StandInAnswer):
            return False
        msg = self.pending[stamp]
        rigid = [msg.position[i] == 0.0 and msg.velocity[i] == 0.0 for i in (1, 4)]
        if rigid[0] == rigid[1]:
            return False
        side = 'left' if rigid[0] else 'right'
        if side == self.answer.stance:
            return False
        self.deferred += 1
        return True

    def kinds(self, kind):
        return [e for e in self.events if e[1] == kind]


@pytest.fixture
def driver_factory(ros_env):
    rclpy.init()
    made = []

    def make(*args, **kwargs):
        node = Driver(*args, **kwargs)
        executor = EventsExecutor()
        executor.add_node(node)
        made.append((node, executor))
        return node, executor

    yield make
    for node, executor in made:
        executor.shutdown()
        node.destroy_node()
    rclpy.try_shutdown()


def spin_until(executor, done, timeout_s):
    deadline = time.monotonic() + timeout_s
    while not done():
        assert time.monotonic() < deadline, 'timed out'
        executor.spin_once(timeout_sec=0.05)


def start_walker(start_process, *params):
    argv = list(NODE)
    for param in params:
        argv += ['-p', param]
    return start_process(argv)


def test_walks_in_lockstep_like_the_same_run_in_one_process(start_process, driver_factory):
    node = start_walker(start_process, 'max_sim_time:=5.0')
    driver, executor = driver_factory(StandInAnswer())
    spin_until(executor, lambda: node.popen.poll() is not None, 120.0)
    deadline = time.monotonic() + 1.0
    while time.monotonic() < deadline:  # collect what is still in flight
        executor.spin_once(timeout_sec=0.05)
    assert node.stop() == 0, node.output()
    stamps = sorted(set(driver.stamps))
    assert stamps[0] == 0 and stamps[-1] == 5_000_000_000
    assert set(np.diff(stamps)) == {PERIOD_NS}  # one state per control period, none lost
    assert sorted(set(driver.clock_ns)) == stamps
    assert np.all(np.diff(driver.clock_ns) >= 0)
    final = driver.diagnostics[-1]
    assert final['state'] == 'finished' and final['steps'] == '2500'
    # The answer to the last state may be counted by a diagnostics message after the stop.
    assert final['commands_received'] in ('2500', '2501')
    assert final['commands_stale'] == '0'
    assert final['lockstep_timeouts'] == '0' and final['commands_rejected'] == '0'
    strikes = [(int(v['step']), float(v['time']), side)
               for _, _, side, v in driver.kinds('heel_strike')]
    assert len(strikes) >= 5
    assert [s[0] for s in strikes] == list(range(1, len(strikes) + 1))
    assert [s[2] for s in strikes] == ['right', 'left'] * (len(strikes) // 2) + [
        'right'] * (len(strikes) % 2)
    assert driver.kinds('fall') == []
    assert driver.hip_x[stamps[-2]] > 1.8  # about 0.45 m/s
    assert 'holding the last command' not in node.output()
    # Deterministic: the run over DDS is the run in one process, to the bit.
    expected, x_end = reference_run(5.0)
    assert [(t, side) for _, t, side in strikes] == expected
    assert len(driver.markers) == pytest.approx(5.0 * 30, abs=3)
    wall = driver.last_state_wall - driver.first_answer_wall
    print(f'lockstep with the stand-in driver: {5.0 / wall:.1f}x real time')


def test_bad_commands_are_rejected_and_the_walk_continues(start_process, driver_factory):
    node = start_walker(start_process, 'max_sim_time:=1.2', 'lockstep_timeout:=0.3')
    five = (JOINT_NAMES[:5], [0.0] * 5, [10.0] * 5)
    nan = (JOINT_NAMES, [0.0, math.nan, 0.0, 0.0, 0.0, 0.0], [10.0] * 6)
    negative = (JOINT_NAMES, [0.0] * 6, [10.0, -1.0, 10.0, 10.0, 10.0, 10.0])
    tamper = {50: ((five,), True), 100: ((nan,), True), 150: ((negative,), False)}
    driver, executor = driver_factory(StandInAnswer(), tamper)
    spin_until(executor, lambda: node.popen.poll() is not None, 120.0)
    output = node.output()
    assert node.stop() == 0, output
    assert output.count('joint_commands rejected') == 3
    assert 'six joints' in output
    assert 'non-finite' in output and 'stiffness must be >= 0' in output
    assert output.count('holding the last command') == 1
    final = driver.diagnostics[-1]
    assert final['commands_rejected'] == '3' and final['lockstep_timeouts'] == '1'
    stamps = sorted(set(driver.stamps))
    assert set(np.diff(stamps)) == {PERIOD_NS} and stamps[-1] == 1_200_000_000
    assert driver.kinds('fall') == []
    strikes = [float(v['time']) for _, _, _, v in driver.kinds('heel_strike')]
    assert len(strikes) == 1 and 0.8 < strikes[0] < 0.95  # the reference's first step
    # Holding the last valid command for one period changes the gait only slightly.
    expected, _ = reference_run(1.2)
    assert strikes[0] == pytest.approx(expected[0][0], abs=0.005)


def test_waits_for_the_first_command_and_repeats_the_first_state(start_process,
                                                                 driver_factory):
    node = start_walker(start_process)
    driver, executor = driver_factory(lambda *a: None, {i: ((), False) for i in range(100)},
                                      full_state=False)
    spin_until(executor, lambda: len(driver.stamps) >= 3, 30.0)
    assert set(driver.stamps) == {0} and set(driver.clock_ns) == {0}
    spin_until(executor, lambda: len(driver.diagnostics) >= 1, 5.0)
    assert driver.diagnostics[-1]['state'] == 'waiting'
    assert driver.diagnostics[-1]['steps'] == '0'
    node.wait_for_output('waiting for the first joint_commands')


def test_free_mode_runs_at_the_real_time_factor(start_process, driver_factory):
    # The stand-in gait needs commands within one period, so stand still for this one.
    node = start_walker(start_process, 'mode:=free', 'real_time_factor:=0.5',
                        'initial_state:=standing')
    hold = JointCommands(np.array([0.05, 0.0, -0.05, -0.05, 0.0, 0.05]), np.full(6, 300.0))
    driver, executor = driver_factory(lambda *a: hold, full_state=False)
    spin_until(executor, lambda: driver.first_answer_wall is not None, 30.0)
    spin_until(executor, lambda: bool(driver.clock_ns) and max(driver.clock_ns) > 0, 5.0)
    start_wall, start_ns = time.monotonic(), max(driver.clock_ns)
    spin_until(executor, lambda: time.monotonic() - start_wall > 2.0, 10.0)
    sim_s = (max(driver.clock_ns) - start_ns) * 1e-9
    assert sim_s / (time.monotonic() - start_wall) == pytest.approx(0.5, rel=0.2)
    assert driver.kinds('fall') == [] and node.popen.poll() is None
    stamps = sorted(set(driver.stamps))
    assert set(np.diff(stamps)) == {PERIOD_NS}
    # The age of the command of every step: 0 through the lockstep start (0.2 s, 100
    # steps), and counted for every step since.
    spin_until(executor, lambda: 'command_age_histogram' in driver.diagnostics[-1], 5.0)
    last = driver.diagnostics[-1]
    ages = dict(pair.split(':') for pair in last['command_age_histogram'].split())
    assert int(ages['0']) >= 100
    assert sum(map(int, ages.values())) <= int(last['steps'])
    assert int(last['command_age_max_periods']) >= 0


def test_a_fall_stops_stepping_and_diagnostics_go_on(start_process, driver_factory):
    node = start_walker(start_process)
    limp = JointCommands(np.zeros(6), np.zeros(6))
    driver, executor = driver_factory(lambda *a: limp, full_state=False)
    spin_until(executor, lambda: driver.kinds('fall'), 60.0)
    fall_stamp = driver.kinds('fall')[0][0]
    spin_until(executor, lambda: len(driver.diagnostics) >= 2, 5.0)
    spin_until(executor, lambda: driver.diagnostics[-1]['state'] == 'fallen', 5.0)
    assert driver.diagnostics[-1]['falls'] == '1'
    assert max(driver.clock_ns) <= fall_stamp + PERIOD_NS
    assert node.popen.poll() is None


def test_a_fall_with_on_fall_reset_starts_again_where_it_fell(start_process, driver_factory):
    node = start_walker(start_process, 'on_fall:=reset', 'max_sim_time:=1.5')
    limp = JointCommands(np.zeros(6), np.zeros(6))
    driver, executor = driver_factory(lambda *a: limp)
    spin_until(executor, lambda: node.popen.poll() is not None, 60.0)
    assert node.stop() == 0
    falls, resets = driver.kinds('fall'), driver.kinds('reset')
    assert len(falls) >= 1 and len(resets) == len(falls)
    fall_ns, reset_ns = falls[0][0], resets[0][0]
    assert reset_ns % PERIOD_NS == 0 and 0 < reset_ns - fall_ns <= PERIOD_NS
    assert int(resets[0][3]['step']) == int(falls[0][3]['step']) + 1
    after = min(s for s in driver.hip_x if s >= reset_ns)
    before = max(s for s in driver.hip_x if s < reset_ns)
    assert driver.hip_x[after] == pytest.approx(driver.hip_x[before], abs=1e-6)
    assert np.all(np.diff(driver.clock_ns) >= 0)


def test_invalid_params_file_stops_the_node_with_the_key_and_range(start_process, tmp_path):
    bad = tmp_path / 'walker.yaml'
    bad.write_text('walker:\n  l_thigh: 3.0\n')
    node = start_walker(start_process, f'params_file:={bad}')
    assert node.popen.wait(timeout=60) == 1
    output = node.output()
    assert str(bad) in output and 'l_thigh = 3.0' in output and '[0.05, 1.0]' in output


@pytest.mark.slow
def test_lockstep_rate_with_a_fast_fake_controller(start_process, driver_factory):
    """Replays precomputed commands: measures the node's own cost per control period."""
    params, sim = WalkerParams(), SimParams()
    walker, controller = Walker(params, sim, orbit_state()), StandInController()
    commands = {}
    while walker.t < 10.0 - 1e-9:
        state = walker.state
        commands[int(round(state.t * 1e9))] = controller.commands(state)
        for event in walker.step(commands[int(round(state.t * 1e9))]).events:
            if event.kind == 'heel_strike':
                controller.heel_strike(event.time)
    node = start_walker(start_process, 'max_sim_time:=10.0')
    last = commands[max(commands)]
    driver, executor = driver_factory(lambda t, *a: commands.get(int(round(t * 1e9)), last),
                                      full_state=False)
    spin_until(executor, lambda: node.popen.poll() is not None, 200.0)
    assert node.stop() == 0
    assert driver.kinds('fall') == []
    rate = 10.0 / (driver.last_state_wall - driver.first_answer_wall)
    print(f'lockstep with a replaying controller: {rate:.1f}x real time')
    # Liveness, not speed (benchmarks/ measure that): answered at once, the node must run
    # faster than real time; a node that waited on a timeout per period would run at 0.002x.
    assert rate > 1.0
