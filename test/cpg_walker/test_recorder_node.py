"""bag_recorder as a process: exact recording, kill -9 safety, refusal of an existing output."""

import os
import signal
import sys
import time

import pytest
import rclpy
import rclpy.executors
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosbags.highlevel import AnyReader
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from cpg_walker.bags.recovery import recover
from cpg_walker.bags.io import is_complete

NAMES = ['left_hip', 'left_knee', 'left_ankle', 'right_hip', 'right_knee', 'right_ankle']


@pytest.fixture
def publisher_node(ros_env):
    rclpy.init()
    node = rclpy.create_node('synthetic_walker')
    qos = QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE)
    pubs = (node.create_publisher(Clock, 'clock', qos),
            node.create_publisher(JointState, 'joint_states', qos))
    yield node, pubs
    node.destroy_node()
    rclpy.try_shutdown()


def start_recorder(start_process, output, storage='mcap'):
    return start_process([sys.executable, '-m', 'cpg_walker.nodes.bag_recorder_node', '--ros-args',
                          '-p', f'output:={output}', '-p', f'storage:={storage}',
                          '-p', "topics:=['clock', 'joint_states']"])


def wait_for_subscribers(node, pubs, timeout_s=15.0):
    deadline = time.monotonic() + timeout_s
    while any(p.get_subscription_count() == 0 for p in pubs):
        assert time.monotonic() < deadline, 'the recorder never subscribed'
        rclpy.spin_once(node, timeout_sec=0.05)


def publish(pubs, i):
    """Publish sample i at sim time 10 s + 2 ms i; velocity stays empty on purpose."""
    stamp_ns = 10_000_000_000 + 2_000_000 * i
    clock = Clock()
    clock.clock.sec, clock.clock.nanosec = divmod(stamp_ns, 1_000_000_000)
    msg = JointState(name=NAMES, position=[0.001 * i] * 6, effort=[1.0] * 6)
    msg.header.stamp = clock.clock
    pubs[0].publish(clock)
    pubs[1].publish(msg)
    return stamp_ns


def read_bag(path):
    with AnyReader([path]) as reader:
        out = {}
        for conn, stamp, raw in reader.messages():
            out.setdefault(conn.topic, []).append((stamp, reader.deserialize(raw, conn.msgtype)))
        return out


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_recorder_stores_every_message_stamped_with_sim_time(
        publisher_node, start_process, tmp_path, storage):
    node, pubs = publisher_node
    recorder = start_recorder(start_process, tmp_path / 'bag', storage)
    recorder.wait_for_output('recording 2 topics')
    wait_for_subscribers(node, pubs)
    stamps = []
    for i in range(600):
        stamps.append(publish(pubs, i))
        time.sleep(0.002)
    time.sleep(1.0)
    assert recorder.stop() == 0, recorder.output()
    assert is_complete(tmp_path / 'bag')
    bag = read_bag(tmp_path / 'bag')
    assert [t for t, _ in bag['/joint_states']] == stamps
    assert [t for t, _ in bag['/clock']] == stamps
    assert [len(m.velocity) for _, m in bag['/joint_states']] == [0] * 600
    assert bag['/joint_states'][599][1].position.tolist() == [0.599] * 6


def test_recorder_reports_its_health_and_clock_jumps_on_diagnostics(
        publisher_node, start_process, tmp_path):
    node, pubs = publisher_node
    received = []
    node.create_subscription(DiagnosticArray, 'diagnostics', received.append, 10)
    recorder = start_recorder(start_process, tmp_path / 'bag')
    recorder.wait_for_output('recording 2 topics')
    wait_for_subscribers(node, pubs)
    for i in range(200):
        publish(pubs, i)
        time.sleep(0.002)
    jump = Clock()
    jump.clock.sec = 1_000_000   # far ahead, then back with the next sample
    pubs[0].publish(jump)
    time.sleep(0.3)
    publish(pubs, 200)

    def values():
        for msg in reversed(received):
            for status in msg.status:
                if status.name == 'bag_recorder':
                    return {kv.key: kv.value for kv in status.values}, status.level
        return {}, None
    deadline = time.monotonic() + 10.0
    while values()[0].get('clock_jumps') != '2' or int(values()[0]['messages']) < 403:
        assert time.monotonic() < deadline, (values(), recorder.output())
        rclpy.spin_once(node, timeout_sec=0.05)
    health, level = values()
    assert level == DiagnosticStatus.OK and health['write_errors'] == '0'
    assert health['topics'] == '2' and health['bag'] == str(tmp_path / 'bag')
    assert 'the sim clock (/clock) jumped by +999989.6' in recorder.output()
    assert recorder.stop() == 0


def test_recorder_reports_the_writers_it_is_matched_with_and_the_bringup_waits_for_them(
        publisher_node, start_process, tmp_path):
    """'writers <topic>' counts the matched writers; the bringup's monitor reads it to start
    the walk only once the recorder has the walker's writers."""
    from cpg_walker.ros.run_monitor import RunMonitor
    node, pubs = publisher_node
    monitor = RunMonitor()
    executor = rclpy.executors.SingleThreadedExecutor()
    for each in (node, monitor):
        executor.add_node(each)
    assert monitor.unrecorded(('clock', 'joint_states')) == ['clock', 'joint_states']
    recorder = start_recorder(start_process, tmp_path / 'bag')

    def wait_until(condition, what):
        deadline = time.monotonic() + 20.0
        while not condition():
            assert time.monotonic() < deadline, (what, recorder.output())
            executor.spin_once(timeout_sec=0.05)
    wait_until(lambda: monitor.unrecorded(('clock', 'joint_states')) == [], 'both matched')
    node.destroy_publisher(pubs[1])
    wait_until(lambda: monitor.unrecorded(('clock', 'joint_states')) == ['joint_states'],
               'joint_states unmatched once its writer is gone')
    assert recorder.stop() == 0
    executor.shutdown()
    monitor.destroy_node()


def test_recorder_killed_with_sigkill_leaves_a_recoverable_bag(
        publisher_node, start_process, tmp_path):
    node, pubs = publisher_node
    recorder = start_recorder(start_process, tmp_path / 'bag')
    recorder.wait_for_output('recording 2 topics')
    wait_for_subscribers(node, pubs)
    sent, start = [], time.monotonic()
    while time.monotonic() - start < 3.0:
        sent.append((time.monotonic(), publish(pubs, len(sent))))
        time.sleep(0.002)
    os.killpg(recorder.pgid, signal.SIGKILL)
    killed_at = time.monotonic()
    assert recorder.popen.wait(timeout=5) == -signal.SIGKILL
    assert not is_complete(tmp_path / 'bag')
    result = recover(tmp_path / 'bag')
    bag = read_bag(result.path)
    recorded = {t for t, _ in bag['/joint_states']}
    old = [stamp for wall, stamp in sent if wall < killed_at - 1.0]
    assert len(old) > 500
    assert set(old) <= recorded
    assert result.topic_counts['/joint_states'] == len(recorded)


def test_recorder_refuses_an_existing_output(start_process, tmp_path):
    (tmp_path / 'bag').mkdir()
    recorder = start_recorder(start_process, tmp_path / 'bag')
    assert recorder.popen.wait(timeout=20) == 1
    assert f"output '{tmp_path}/bag' exists already; bags are never overwritten" in (
        recorder.output())
    assert list((tmp_path / 'bag').iterdir()) == []
