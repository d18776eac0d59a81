"""bag_replay as a process: every message republished unchanged, in order, with clock."""

import sys
import time

import pytest
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosbags.highlevel import AnyReader
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from cpg_walker.analysis.synthetic import SyntheticGait, write_synthetic_bag

GAIT = SyntheticGait(n_steps=3, rate_hz=100.0)
#: Wall s bag_replay waits before playing. Discovery between two processes usually takes well
#: under a second, but a participant announcement that is missed is repeated only after
#: ~3 s: with a 3 s delay, about one run in eight lost every message (all published before
#: the listener was matched).
START_DELAY_S = 8.0


@pytest.fixture
def listener(ros_env):
    rclpy.init()
    node = rclpy.create_node('replay_listener')
    got = {'joint_states': [], 'clock': []}
    qos = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE)
    node.create_subscription(JointState, 'joint_states', got['joint_states'].append, qos,
                             raw=True)
    node.create_subscription(Clock, 'clock', got['clock'].append, qos, raw=True)
    yield node, got
    node.destroy_node()
    rclpy.try_shutdown()


def bag_bytes(path, topic):
    with AnyReader([path]) as reader:
        conns = [c for c in reader.connections if c.topic == topic]
        return [bytes(raw) for _, _, raw in reader.messages(connections=conns)]


@pytest.mark.parametrize('rate', [0.0, 2.0])
def test_replay_republishes_every_message_unchanged(listener, start_process, tmp_path, rate):
    node, got = listener
    write_synthetic_bag(tmp_path / 'bag', GAIT)
    expected = bag_bytes(tmp_path / 'bag', '/joint_states')
    clocks = bag_bytes(tmp_path / 'bag', '/clock')
    assert len(expected) == len(clocks) == 260
    started = time.monotonic()
    replay = start_process([sys.executable, '-m', 'cpg_walker.nodes.bag_replay_node', '--ros-args',
                            '-p', f'bag:={tmp_path / "bag"}', '-p', f'rate:={rate}',
                            '-p', f'start_delay:={START_DELAY_S}'])
    deadline = time.monotonic() + 30.0
    while (len(got['joint_states']) < len(expected) or len(got['clock']) < len(clocks)) and (
            time.monotonic() < deadline):
        rclpy.spin_once(node, timeout_sec=0.05)
    elapsed = time.monotonic() - started
    assert replay.stop() in (0, -2), replay.output()
    assert got['joint_states'] == expected, replay.output()
    assert got['clock'] == clocks, replay.output()
    if rate == 2.0:
        # 2.6 s of sim time at twice real time, after the start delay
        assert elapsed > START_DELAY_S + 1.2
