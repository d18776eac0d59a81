"""gait_supervisor and scenario_player as processes, driven by fake publishers over DDS."""

import math
import re
from pathlib import Path
import sys
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from gait_supervisor.config import load_supervisor_params
from gait_supervisor.control_law import NeuralSignalController
from cpg_walker.ros.supervisor_messages import STEP_METRICS_NAMES
from gait_supervisor.steps import Foot, StepMeter
from test_supervisor_steps import synthetic_gait

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / 'config' / 'supervisor.yaml'
SAMPLE = 0.01   # s between fake samples (coarser than the walker's, to keep DDS unhurried)


def stamp(seconds):
    nanoseconds = int(round(seconds * 1e9))
    return Time(sec=nanoseconds // 10**9, nanosec=nanoseconds % 10**9)


class FakeWalker:
    """An in-process node playing walker_sim and a user, recording what comes back."""

    def __init__(self):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = Node('fake_walker', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        make = self.node.create_publisher
        self.clock = make(Clock, '/clock', 10)
        self.odom = make(Odometry, 'odom', 2000)
        self.contacts = make(JointState, 'foot_contacts', 2000)
        self.events = make(DiagnosticArray, 'gait_events', 2000)
        self.speed = make(Float64, 'gait/desired_speed', 10)
        self.received = {'drive': [], 'metrics': [], 'diagnostics': [], 'speed': [],
                         'frequency': []}
        latched = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self._listen(JointState, 'cpg/drive', 'drive', latched)
        self._listen(JointState, 'gait/step_metrics', 'metrics', 100)
        self._listen(DiagnosticArray, 'diagnostics', 'diagnostics', 10)
        self._listen(Float64, 'gait/desired_speed', 'speed', 100)
        self._listen(Float64, 'gait/desired_step_frequency', 'frequency', 100)

    def _listen(self, kind, topic, key, qos):
        self.node.create_subscription(kind, topic, self.received[key].append, qos)

    def spin_until(self, condition, timeout=15.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return True
            self.executor.spin_once(timeout_sec=0.02)
        return condition()

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def publish_sample(self, t, x, left, right):
        self.clock.publish(Clock(clock=stamp(t)))
        odom = Odometry()
        odom.header.stamp = stamp(t)
        odom.pose.pose.position.x = x
        self.odom.publish(odom)
        flags = [float(left), float(left), float(right), float(right)]
        contacts = JointState(name=['left_heel', 'left_toe', 'right_heel', 'right_toe'],
                              position=flags, velocity=[0.0] * 4, effort=[0.0] * 4)
        contacts.header.stamp = stamp(t)
        self.contacts.publish(contacts)

    def publish_heel_strike(self, t, foot):
        status = DiagnosticStatus(name='heel_strike', hardware_id=foot.name.lower(),
                                  message='heel strike',
                                  values=[KeyValue(key='time', value=repr(t))])
        array = DiagnosticArray(status=[status])
        array.header.stamp = stamp(t)
        self.events.publish(array)


@pytest.fixture
def walker(ros_env):
    fake = FakeWalker()
    yield fake
    fake.close()


def start_supervisor(start_process, walker):
    process = start_process([sys.executable, '-m', 'cpg_walker.nodes.gait_supervisor_node',
                             '--ros-args', '-p', f'config:={CONFIG}'])
    assert walker.spin_until(lambda: walker.received['drive'], timeout=60.0), \
        (process.popen.poll(), process.output())
    for publisher in (walker.odom, walker.contacts, walker.events, walker.speed):
        assert walker.spin_until(lambda p=publisher: p.get_subscription_count() > 0)
    return process


def diagnostic_values(walker):
    status = walker.received['diagnostics'][-1].status[0]
    return {item.key: item.value for item in status.values}


def test_nan_desired_speed_is_rejected_and_the_last_valid_one_kept(start_process, walker):
    process = start_supervisor(start_process, walker)
    walker.speed.publish(Float64(data=0.60))   # inside the shipped reachable region
    assert walker.spin_until(
        lambda: walker.received['diagnostics']
        and diagnostic_values(walker)['desired_speed'] == '0.6'), process.output()
    for bad in (math.nan, math.inf, -0.5, 50.0):
        walker.speed.publish(Float64(data=bad))
    assert walker.spin_until(
        lambda: diagnostic_values(walker)['rejected_targets'] == '4'), process.output()
    values = diagnostic_values(walker)
    assert values['desired_speed'] == '0.6'
    assert values['requested_speed'] == '0.6'
    assert walker.received['diagnostics'][-1].status[0].level == DiagnosticStatus.WARN
    log = process.output()
    assert 'desired speed nan m/s rejected' in log
    assert 'keeping 0.600 m/s' in log


def test_clock_jumps_are_logged_and_counted_and_change_nothing(start_process, walker):
    process = start_supervisor(start_process, walker)
    assert walker.spin_until(lambda: walker.clock.get_subscription_count() > 0)
    walker.speed.publish(Float64(data=0.60))
    for seconds in (0.5, 1.0, 1.0e6, 0.2):   # a far jump ahead, then one back
        walker.clock.publish(Clock(clock=stamp(seconds)))
        walker.spin_until(lambda: False, timeout=0.2)
    assert walker.spin_until(lambda: walker.received['diagnostics'] and int(
        diagnostic_values(walker).get('clock_jumps', 0)) >= 2), process.output()
    values = diagnostic_values(walker)
    assert values['desired_speed'] == '0.6' and values['rejected_inputs'] == '0'
    assert 'the sim clock (/clock) jumped by +999999.0' in process.output()
    assert process.popen.poll() is None


def publish_garbage(walker, t):
    """A malformed contact message, a NaN hip position and a heel strike of no foot."""
    walker.contacts.publish(JointState(name=['left_heel'], position=[1.0, 0.0]))
    odom = Odometry()
    odom.header.stamp = stamp(t)
    odom.pose.pose.position.x = math.nan
    walker.odom.publish(odom)
    status = DiagnosticStatus(name='heel_strike', hardware_id='middle',
                              values=[KeyValue(key='time', value=repr(t))])
    walker.events.publish(DiagnosticArray(status=[status]))


def test_heel_strike_stream_gives_the_expected_step_metrics(start_process, walker):
    process = start_supervisor(start_process, walker)
    periods = [0.8] * 5
    strikes, hip, contacts = synthetic_gait(periods, speed=0.5, double_support=0.3,
                                            start=1.0, sample=SAMPLE)
    pending = list(strikes)
    for i, ((t, x), (_, left, right)) in enumerate(zip(hip, contacts)):
        while pending and pending[0][0] <= t:
            walker.publish_heel_strike(*pending.pop(0))
        if i == len(hip) // 2:
            publish_garbage(walker, t)
        walker.publish_sample(t, x, left, right)
        walker.executor.spin_once(timeout_sec=0.001)
        time.sleep(0.002)   # paced: a loaded supervisor otherwise takes odom far ahead of contacts
    assert walker.spin_until(lambda: len(walker.received['metrics']) >= 5)
    assert walker.spin_until(lambda: len(walker.received['drive']) >= 1 + len(strikes))
    metrics = [dict(zip(m.name, m.position)) for m in walker.received['metrics']]
    # The first step has no stride yet: its stance and swing fractions are left out.
    assert list(walker.received['metrics'][0].name) == [
        n for n in STEP_METRICS_NAMES if n not in ('stance_fraction', 'swing_fraction')]
    assert list(walker.received['metrics'][-1].name) == list(STEP_METRICS_NAMES)
    assert all(math.isfinite(v) for m in walker.received['metrics'] for v in m.position)
    assert len(metrics) == 5
    assert [m['step_index'] for m in metrics] == [0, 1, 2, 3, 4]
    assert [m['foot'] for m in metrics] == [1, 0, 1, 0, 1]
    for m in metrics:
        assert m['step_length'] == pytest.approx(0.4, abs=1e-6)
        assert m['step_period'] == pytest.approx(0.8, abs=1e-6)
        assert m['step_frequency'] == pytest.approx(1.25, abs=1e-5)
        assert m['speed'] == pytest.approx(0.5, abs=1e-5)
        assert m['froude'] == pytest.approx(0.5 / math.sqrt(9.81 * 0.8), abs=1e-5)
        assert m['double_support_fraction'] == pytest.approx(0.3, abs=2 * SAMPLE / 0.8)
    assert 'stance_fraction' not in metrics[0]
    assert metrics[-1]['stance_fraction'] == pytest.approx(0.65, abs=2 * SAMPLE / 1.6)
    stamps = [m.header.stamp for m in walker.received['metrics']]
    assert [s.sec + s.nanosec * 1e-9 for s in stamps] == pytest.approx(
        [t for t, _ in strikes[1:]], abs=1e-6)
    expected = expected_drives(strikes, hip, contacts)
    drives = [value for d in walker.received['drive'][1:] for value in d.position]
    assert drives == pytest.approx([value for pair in expected for value in pair], abs=1e-9)
    during = [value for m in metrics for value in (m['u_e'], m['u_s'])]
    assert during == pytest.approx([value for pair in expected[:-1] for value in pair],
                                   abs=1e-9)
    assert expected[-1][0] > expected[0][0]   # 0.5 m/s is below the 0.56 m/s target
    log = process.output()
    assert 'foot_contacts: foot_contacts has 1 names but 2 positions' in log
    assert 'odom: hip sample' in log and 'is not finite' in log
    assert "heel_strike at" in log and "foot 'middle' is neither left nor right" in log


def test_refused_contacts_do_not_hold_heel_strikes_back_for_ever(start_process, walker):
    # Every foot_contacts sample after the first is stamped 6 s behind the hip (outside the
    # accepted window, so refused): after 5 s of wall time without a sample taken the steps
    # resolve, without their phase fractions.
    process = start_supervisor(start_process, walker)
    strikes, hip, contacts = synthetic_gait([0.8] * 4, speed=0.5, start=1.0, sample=SAMPLE)
    names = ['left_heel', 'left_toe', 'right_heel', 'right_toe']

    def publish(t, x, contacts_t):
        walker.clock.publish(Clock(clock=stamp(t)))
        odom = Odometry()
        odom.header.stamp, odom.pose.pose.position.x = stamp(t), x
        walker.odom.publish(odom)
        msg = JointState(name=names, position=[1.0] * 4, velocity=[0.0] * 4, effort=[0.0] * 4)
        msg.header.stamp = stamp(contacts_t)
        walker.contacts.publish(msg)
    pending = list(strikes)
    for i, (t, x) in enumerate(hip):
        while pending and pending[0][0] <= t:
            walker.publish_heel_strike(*pending.pop(0))
        publish(t, x, t if i == 0 else t - 6.0)
        walker.executor.spin_once(timeout_sec=0.001)
        time.sleep(0.001)
    t, x = hip[-1]
    deadline = time.monotonic() + 8.0
    while len(walker.received['metrics']) < 4 and time.monotonic() < deadline:
        t, x = t + SAMPLE, x + 0.5 * SAMPLE   # the hip goes on; the contacts stay refused
        publish(t, x, t - 6.0)
        walker.spin_until(lambda: False, timeout=0.05)
    assert len(walker.received['metrics']) == 4, process.output()
    metrics = [dict(zip(m.name, m.position)) for m in walker.received['metrics']]
    assert [m['step_length'] for m in metrics] == pytest.approx([0.4] * 4, abs=1e-6)
    assert not any('double_support_fraction' in m for m in metrics)
    assert 'foot_contacts stamped' in process.output()


def expected_drives(strikes, hip, contacts):
    """The drives the pure cores give for the same streams, one per heel strike."""
    params = load_supervisor_params(CONFIG)
    meter, controller = StepMeter(params), NeuralSignalController(params)
    for t, x in hip:
        meter.add_hip_sample(t, x)
    for t, left, right in contacts:
        meter.add_contacts(t, left, right)
    for t, foot in strikes:
        meter.add_heel_strike(t, Foot(foot))
    drive_values = []
    for outcome in meter.poll():
        drive = controller.update(outcome.step)
        drive_values.append((drive.u_e, drive.u_s))
    return drive_values


def test_scenario_player_publishes_targets_at_their_sim_times(start_process, walker):
    process = start_process([sys.executable, '-m', 'cpg_walker.nodes.scenario_player_node',
                             '--ros-args', '-p', 'scenario:=transition_method1',
                             '-p', 'on_end:=exit'])
    assert walker.spin_until(lambda: walker.clock.get_subscription_count() > 0)
    assert walker.spin_until(lambda: walker.node.count_publishers('gait/desired_speed') >= 2)
    assert walker.spin_until(lambda: walker.node.count_subscribers('/clock') >= 1)
    # Sim time creeps (0.01 s a call) until a target arrives: discovery can lag the graph,
    # and the first target may go out before the player has matched this subscription
    # (then its republication a second later is the first heard).
    sim = {'i': 0}

    def tick():
        walker.clock.publish(Clock(clock=stamp(0.01 * sim['i'])))
        sim['i'] += 1
        return bool(walker.received['speed'])
    assert walker.spin_until(tick, timeout=30.0)
    assert sim['i'] < 300
    heard = [(0.01 * (sim['i'] - 1), m.data) for m in walker.received['speed']]
    for i in range(sim['i'], 4101):
        t = 0.01 * i
        walker.clock.publish(Clock(clock=stamp(t)))
        walker.executor.spin_once(timeout_sec=0.0005)
        while len(heard) < len(walker.received['speed']):
            heard.append((t, walker.received['speed'][len(heard)].data))
        if process.popen.poll() is not None:
            break
    walker.spin_until(lambda: process.popen.poll() is not None, timeout=5.0)
    assert process.popen.returncode == 0, process.output()
    before = [t for t, speed in heard if speed == 0.56]
    after = [t for t, speed in heard if speed == 1.0]
    assert before and after and max(before) < 20.0 <= min(after)
    assert min(after) == pytest.approx(20.0, abs=0.1)
    assert 18 <= len(before) <= 21            # once a second of sim time, 0 to 19 s
    assert 18 <= len(after) <= 22             # 20 to 40 s
    assert set(m.data for m in walker.received['frequency']) == {1.06, 1.12}
    assert 'scenario ended' in process.output()


def test_scenario_player_logs_clock_jumps_and_restarts_its_timeline_after_one_back(
        start_process, walker):
    process = start_process([sys.executable, '-m', 'cpg_walker.nodes.scenario_player_node',
                             '--ros-args', '-p', 'scenario:=transition_method1'])
    assert walker.spin_until(lambda: walker.node.count_subscribers('/clock') >= 1)
    assert walker.spin_until(lambda: walker.node.count_publishers('gait/desired_speed') >= 2)
    # The first target may go out before the player has matched this subscription (volatile
    # topic); the clock advances slowly (0.01 s per call) until a republication is heard.
    sim = {'t': 0.0}

    def tick():
        walker.clock.publish(Clock(clock=stamp(sim['t'])))
        sim['t'] = round(sim['t'] + 0.01, 2)
        return bool(walker.received['speed'])
    assert walker.spin_until(tick, timeout=30.0)
    assert sim['t'] < 5.0                       # the scenario's first target lasts 20 s
    last = sim['t'] - 0.01
    # Far ahead (past the scenario's end: the last target), then back to its start.
    for seconds in (1.0e6, 1.0e6 + 0.05, 0.5, 0.55, 0.6):
        walker.clock.publish(Clock(clock=stamp(seconds)))
        walker.spin_until(lambda: False, timeout=0.6)   # jumps 1.2 s apart: both logged
    assert walker.spin_until(lambda: any(
        s.name == 'scenario_player' and {v.key: v.value for v in s.values}.get(
            'clock_jumps') == '2' for m in walker.received['diagnostics'] for s in m.status),
        timeout=10.0), process.output()
    log = process.output()
    # /clock is best-effort, depth 1 (rclpy's time source): the player's time before the
    # jump is one of the last few ticks.
    ahead = re.search(r'the sim clock \(/clock\) jumped by \+(\d+\.\d{6}) s', log)
    assert ahead and 1.0e6 - last - 0.1 < float(ahead.group(1)) <= 1.0e6, log
    assert 'jumped by -999999.5' in log
    speeds = [m.data for m in walker.received['speed']]
    assert speeds[0] == 0.56 and 1.0 in speeds   # the last target after the jump ahead
    assert speeds[-1] == 0.56   # the timeline restarted: its first target again
    assert process.popen.poll() is None


def test_scenario_player_refuses_a_bad_file_with_a_clear_error(start_process, tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: -1.0, '
                   'step_frequency: 1.0}\n')
    process = start_process([sys.executable, '-m', 'cpg_walker.nodes.scenario_player_node',
                             '--ros-args', '-p', f'scenario:={bad}'])
    process.popen.wait(timeout=20)
    assert process.popen.returncode == 1
    assert 'timeline[0].speed = -1.0 is outside the allowed range' in process.output()
