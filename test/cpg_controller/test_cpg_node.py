"""The cpg_controller node against a fake walker: lockstep answers, freezing, bad drives."""

import math
from pathlib import Path
import sys
import time

import numpy as np
import pytest

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import Odometry
import rclpy
from sensor_msgs.msg import JointState

from cpg_controller.assembly import CONTACT_NAMES, parse_contacts
from cpg_controller.assembly import parse_odometry, SensorAssembler
from cpg_controller.network import Cpg
from cpg_controller.params import load_cpg_params
from cpg_controller.signals import JOINT_NAMES, UNIT_NAMES

DT_NS = 2_000_000
#: What the node with no config parameter runs: the package's config/cpg.yaml.
PACKAGE_CPG = load_cpg_params(Path(__file__).resolve().parents[2] / 'config' / 'cpg.yaml')


def joint_values(k):
    t = k * DT_NS * 1e-9
    hip = 0.2 * math.sin(2.0 * t)
    position = [hip, 0.0, -0.05, -hip, 0.3, 0.1]
    velocity = [0.4 * math.cos(2.0 * t), 0.0, 0.0, -0.4 * math.cos(2.0 * t), 0.0, 0.0]
    return position, velocity


CONTACT_FLAGS, CONTACT_FORCES = [1.0, 1.0, 0.0, 0.0], [300.0, 290.0, 0.0, 0.0]
PITCH = 0.02


def stamp(msg, ns):
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
    return msg


class FakeWalker:
    """Publishes what walker_sim publishes and collects what the controller answers."""

    def __init__(self):
        self.node = rclpy.create_node('fake_walker')
        pub = self.node.create_publisher
        self.joint_states = pub(JointState, 'joint_states', 10)
        self.odom = pub(Odometry, 'odom', 10)
        self.contacts = pub(JointState, 'foot_contacts', 10)
        self.events = pub(DiagnosticArray, 'gait_events', 10)
        self.drive = pub(JointState, 'cpg/drive', 10)
        self.commands, self.states, self.diagnostics = [], [], []
        sub = self.node.create_subscription
        sub(JointState, 'joint_commands', self.commands.append, 100)
        sub(JointState, 'cpg/state', self.states.append, 100)
        sub(DiagnosticArray, 'diagnostics', self.diagnostics.append, 10)

    def spin_until(self, condition, timeout_s=10.0):
        deadline = time.monotonic() + timeout_s
        while not condition():
            assert time.monotonic() < deadline, 'timed out waiting for the controller'
            rclpy.spin_once(self.node, timeout_sec=0.02)

    def wait_for_controller(self):
        self.spin_until(lambda: all(
            p.get_subscription_count() > 0 for p in
            (self.joint_states, self.odom, self.contacts, self.events, self.drive))
            and self.node.count_publishers('joint_commands') > 0, timeout_s=30.0)

    def send_drive(self, names, values):
        self.drive.publish(JointState(name=names, position=values))
        end = time.monotonic() + 0.3
        self.spin_until(lambda: time.monotonic() > end)

    def send_heel_strike(self, ns, side):
        msg = stamp(DiagnosticArray(), ns)
        msg.status = [DiagnosticStatus(name='heel_strike', hardware_id=side)]
        self.events.publish(msg)
        end = time.monotonic() + 0.2
        self.spin_until(lambda: time.monotonic() > end)

    def send_state(self, k, odom=True):
        ns = k * DT_NS
        position, velocity = joint_values(k)
        if odom:
            msg = stamp(Odometry(), ns)
            msg.pose.pose.position.x, msg.pose.pose.position.y = 0.001 * k, 0.78
            msg.pose.pose.orientation.z = math.sin(PITCH / 2.0)
            msg.pose.pose.orientation.w = math.cos(PITCH / 2.0)
            self.odom.publish(msg)
        self.contacts.publish(stamp(JointState(
            name=list(CONTACT_NAMES), position=CONTACT_FLAGS, effort=CONTACT_FORCES), ns))
        self.joint_states.publish(stamp(JointState(
            name=list(JOINT_NAMES), position=position, velocity=velocity), ns))
        count = len(self.commands)
        self.spin_until(lambda: len(self.commands) > count)
        return self.commands[-1]


@pytest.fixture
def walker(start_process, ros_env):
    controller = start_process([sys.executable, '-m', 'cpg_walker.nodes.cpg_controller_node',
                                '--ros-args', '-p', 'stale_timeout:=0.3',
                                # no supervisor here: do not wait for one
                                '-p', 'wait_for_drive:=false'])
    rclpy.init()
    fake = FakeWalker()
    try:
        fake.wait_for_controller()
        yield fake, controller
    finally:
        fake.node.destroy_node()
        rclpy.try_shutdown()


class CoreReplay:
    """The same steps run through the core in this process."""

    def __init__(self):
        self.cpg, self.assembler = Cpg(PACKAGE_CPG), SensorAssembler()
        drive = PACKAGE_CPG.drive
        self.last_ns, self.u_e, self.u_s = None, drive.u_e_nominal, drive.u_s_nominal

    def step(self, k):
        ns = k * DT_NS
        position, velocity = joint_values(k)
        odom = parse_odometry(ns, 0.001 * k, 0.78, math.sin(PITCH / 2.0),
                              math.cos(PITCH / 2.0), 0.0)
        contacts = parse_contacts(ns, CONTACT_NAMES, CONTACT_FLAGS, CONTACT_FORCES)
        sensors = self.assembler.build(ns, JOINT_NAMES, position, velocity, odom, contacts)
        if self.last_ns is None:
            cmd = self.cpg.output(sensors, self.u_s)
        else:
            cmd = self.cpg.step(sensors, self.u_e, self.u_s, (ns - self.last_ns) * 1e-9)
        self.last_ns = ns
        return cmd


def test_node_answers_each_joint_states_with_its_stamp_and_the_cores_numbers(walker):
    fake, _ = walker
    core = CoreReplay()
    for k in range(60):
        if k == 20:
            fake.send_heel_strike(k * DT_NS - 500_000, 'right')
            core.assembler.add_heel_strike(k * DT_NS - 500_000, 'right')
        if k == 40:
            fake.send_drive(['u_s', 'u_e'], [1.2, 0.6])
            core.u_e, core.u_s = 0.6, 1.2
        answer = fake.send_state(k)
        expected = core.step(k)
        assert answer.header.stamp.sec * 10**9 + answer.header.stamp.nanosec == k * DT_NS
        assert list(answer.name) == list(JOINT_NAMES)
        np.testing.assert_array_equal(answer.position, expected.equilibrium)
        np.testing.assert_array_equal(answer.effort, expected.stiffness)
    fake.spin_until(lambda: len(fake.states) == 60)
    assert list(fake.states[-1].name) == list(UNIT_NAMES)
    np.testing.assert_array_equal(fake.states[-1].position, core.cpg.unit_outputs)
    # the heel strike reset the hips: right is now stance, so right hip flexed
    assert fake.commands[21].position[3] > 0.1 > -0.1 > fake.commands[21].position[0]


def test_missing_odom_freezes_the_oscillators_and_bad_drives_are_ignored(walker):
    fake, _ = walker
    core = CoreReplay()
    for k in range(10):
        answer = fake.send_state(k)
        core.step(k)
    held = list(answer.position), list(answer.effort)
    frozen = fake.send_state(10, odom=False)  # answered after the 0.3 s stale timeout
    assert list(frozen.position) == held[0] and list(frozen.effort) == held[1]
    for names, values in ((['u_e', 'u_s'], [math.nan, 1.0]), (['u_e', 'u_s'], [0.5, 9.0]),
                          (['u_e'], [0.6]), (['u_e', 'speed'], [0.6, 1.0]),
                          (['u_e', 'u_s'], [0.6])):
        fake.send_drive(names, values)
    for k in range(11, 20):  # no integration happened over the frozen step
        answer = fake.send_state(k)
        expected = core.step(k)
        np.testing.assert_array_equal(answer.position, expected.equilibrium)
    fake.spin_until(lambda: any(
        s.level == DiagnosticStatus.WARN and int(dict(
            (v.key, v.value) for v in s.values)['rejected_drive']) == 5
        for d in fake.diagnostics for s in d.status), timeout_s=5.0)
    values = {v.key: v.value for v in fake.diagnostics[-1].status[0].values}
    assert values['frozen'] == '1' and values['u_e'] == '0.5' and values['u_s'] == '1.0'
