"""A replayed bag gives the supervisor's step measurement the same per-step metrics."""

import sys
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rosbags.highlevel import AnyReader
from sensor_msgs.msg import JointState

from cpg_walker.analysis.synthetic import SyntheticGait, write_synthetic_bag
from cpg_walker.ros import supervisor_messages as messages
from gait_supervisor.config import load_supervisor_params
from gait_supervisor.steps import parse_foot
from gait_supervisor.supervisor import GaitSupervisor

FIELDS = ('step_length', 'step_period', 'step_frequency', 'speed')


def metrics_from_bag(bag):
    """The supervisor core fed the bag's messages in time order (the live measurement)."""
    core = GaitSupervisor(load_supervisor_params('config/supervisor.yaml'))
    steps = []
    with AnyReader([bag]) as reader:
        conns = [c for c in reader.connections
                 if c.topic in ('/odom', '/foot_contacts', '/gait_events')]
        for conn, _, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == '/odom':
                core.add_hip_sample(*messages.hip_sample(msg))
            elif conn.topic == '/foot_contacts':
                core.add_contacts(*messages.foot_contacts(msg))
            else:
                for kind, foot, t in messages.gait_events(msg):
                    if kind == 'heel_strike':
                        core.add_heel_strike(t, parse_foot(foot))
            steps += [u.step for u in core.poll() if u.step is not None]
    return steps


@pytest.fixture
def listener(ros_env):
    rclpy.init()
    node = rclpy.create_node('replay_metrics_listener', namespace='/replay')
    received = []
    node.create_subscription(JointState, 'gait/step_metrics', received.append, 100)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    yield node, executor, received
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()


def test_replayed_bag_gives_the_supervisor_the_same_step_metrics(listener, start_process,
                                                                tmp_path):
    node, executor, received = listener
    bag = tmp_path / 'live'
    gait = SyntheticGait(n_steps=8, rate_hz=200.0, step_length_m=0.46, step_period_s=0.83)
    write_synthetic_bag(bag, gait)
    expected = metrics_from_bag(bag)
    assert len(expected) == gait.n_steps - 1
    start_process([sys.executable, '-m', 'cpg_walker.nodes.gait_supervisor_node',
                   '--ros-args', '-r', '__ns:=/replay', '-p', 'use_sim_time:=true'])
    deadline = time.monotonic() + 30.0
    while node.count_subscribers('/replay/gait_events') < 1 and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    replay = start_process([sys.executable, '-m', 'cpg_walker.nodes.bag_replay_node', '--ros-args',
                            '-r', '__ns:=/replay', '-p', f'bag:={bag}', '-p', 'rate:=1.0',
                            # a missed discovery announcement repeats after ~3 s
                            '-p', 'start_delay:=8.0',
                            '-p', 'topics:=[clock, odom, foot_contacts, gait_events]'])
    deadline = time.monotonic() + 60.0
    while len(received) < len(expected) and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    replay.popen.wait(timeout=30.0)
    assert len(received) == len(expected)
    for msg, step in zip(received, expected):
        values = dict(zip(msg.name, msg.position))
        for field in FIELDS:
            assert values[field] == pytest.approx(getattr(step, field), abs=1e-12), field
        assert values['step_length'] == pytest.approx(0.46, abs=1e-9)
        assert values['step_period'] == pytest.approx(0.83, abs=1e-9)
