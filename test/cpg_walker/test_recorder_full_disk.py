"""bag_recorder on a disk that fills up: it says so (log, /diagnostics), keeps what reached
the disk recoverable and exits with status 1; no traceback."""

import subprocess
import sys
import time

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosbags.highlevel import AnyReader
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from cpg_walker.bags.recovery import recover
from cpg_walker.bags.io import is_complete

DISK = '2m'   # tmpfs size: filled in a few seconds by the samples below
POSITIONS = 500   # doubles per joint_states sample (4 kB)


@pytest.fixture
def small_disk(tmp_path):
    """A 2 MiB tmpfs at tmp_path/small, always unmounted (skipped where mounting fails)."""
    mount = tmp_path / 'small'
    mount.mkdir()
    done = subprocess.run(['mount', '-t', 'tmpfs', '-o', f'size={DISK}', 'tmpfs', str(mount)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f'cannot mount a tmpfs here: {done.stderr.strip() or done.returncode}')
    try:
        yield mount
    finally:
        subprocess.run(['umount', '-l', str(mount)], check=False)


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_a_full_disk_cuts_the_recording_cleanly(small_disk, start_process, ros_env, tmp_path,
                                                storage):
    rclpy.init()
    node = rclpy.create_node('filling_walker')
    try:
        qos = QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE)
        clock_pub = node.create_publisher(Clock, 'clock', qos)
        state_pub = node.create_publisher(JointState, 'joint_states', qos)
        received = []
        node.create_subscription(DiagnosticArray, 'diagnostics', received.append, 10)
        bag = small_disk / 'bag'
        recorder = start_process([sys.executable, '-m', 'cpg_walker.nodes.bag_recorder_node',
                                  '--ros-args', '-p', f'output:={bag}', '-p',
                                  f'storage:={storage}', '-p',
                                  "topics:=['clock', 'joint_states']"])
        recorder.wait_for_output('recording 2 topics', 60.0)
        deadline = time.monotonic() + 15.0
        while clock_pub.get_subscription_count() == 0 or \
                state_pub.get_subscription_count() == 0:
            assert time.monotonic() < deadline, recorder.output()
            rclpy.spin_once(node, timeout_sec=0.05)
        sent, deadline = [], time.monotonic() + 60.0
        while recorder.popen.poll() is None:
            assert time.monotonic() < deadline, recorder.output()
            stamp_ns = 10_000_000_000 + 2_000_000 * len(sent)
            clock = Clock()
            clock.clock.sec, clock.clock.nanosec = divmod(stamp_ns, 1_000_000_000)
            msg = JointState(name=[f'j{i}' for i in range(POSITIONS)],
                             position=[0.5] * POSITIONS)
            msg.header.stamp = clock.clock
            clock_pub.publish(clock)
            state_pub.publish(msg)
            sent.append(stamp_ns)
            rclpy.spin_once(node, timeout_sec=0.002)
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    output = recorder.output()
    assert recorder.popen.returncode == 1, output
    assert 'Traceback' not in output and 'FATAL' not in output, output
    assert output.count('recording cut at') == 1, output
    full = ('No space left on device', 'database or disk is full')   # OSError, sqlite3
    assert any(text in output for text in full), output
    cut = [s for m in received for s in m.status
           if s.name == 'bag_recorder' and s.level == DiagnosticStatus.ERROR]
    assert cut, 'no ERROR status of bag_recorder on /diagnostics'
    values = {kv.key: kv.value for kv in cut[-1].values}
    assert values['state'] == 'cut' and int(values['write_errors']) >= 1
    assert any(text in values['error'] for text in full)
    # What reached the disk is readable (sqlite3 could still close the bag), else
    # recoverable: the first samples, in order.
    if f'the bag {bag} was closed' in output:
        assert is_complete(bag)
        with AnyReader([bag]) as reader:
            stamps = [t for c, t, _ in reader.messages() if c.topic == '/joint_states']
    else:
        assert f'bag-recover {bag}' in output and not is_complete(bag)
        result = recover(bag, tmp_path / 'recovered')
        with AnyReader([result.path]) as reader:
            stamps = [t for c, t, _ in reader.messages() if c.topic == '/joint_states']
    assert len(stamps) > 10 and stamps == sent[:len(stamps)]


@pytest.mark.slow
def test_cpg_walker_run_says_the_recording_was_cut_and_where(start_process, tmp_path):
    mount = tmp_path / 'small'
    mount.mkdir()
    done = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=3m', 'tmpfs', str(mount)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f'cannot mount a tmpfs here: {done.stderr.strip() or done.returncode}')
    try:
        run = start_process([sys.executable, '-m', 'cpg_walker.cli', 'run', '--duration', '30',
                             '--output-dir', str(mount)])
        assert run.popen.wait(timeout=240) == 1, run.output()
        output = run.output()
        assert 'Traceback' not in output, output
        bag = next(mount.glob('*/bag'))
        assert ('error: the recording was cut (the walk was stopped): recording cut at '
                in output), output
        assert 'No space left on device' in output and f'bag-recover {bag}`' in output
        result = recover(bag, tmp_path / 'recovered')
        assert result.topic_counts['/joint_states'] > 100
    finally:
        subprocess.run(['umount', '-l', str(mount)], check=False)
