"""Tests of the shared fixtures: ROS isolation and process groups that are always stopped."""

import os
from pathlib import Path
import sys
import time

from conftest import domain_id_for
from conftest import is_alive
from conftest import ProcessGroup
from conftest import REPO_ROOT

SPAWN_GRANDCHILD = '''
import subprocess, sys, time
child = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])
print('grandchild', child.pid, flush=True)
time.sleep(60)
'''

RCLPY_DOMAIN_PROBE = '''
import rclpy
rclpy.init()
node = rclpy.create_node('fixture_probe')
node.get_logger().info('probe up')
print('domain', node.context.get_domain_id(), flush=True)
node.destroy_node()
rclpy.shutdown()
'''


def test_domain_id_is_derived_from_the_pid_and_stays_in_1_to_100():
    assert domain_id_for(0) == 1
    assert domain_id_for(99) == 100
    assert domain_id_for(100) == 1
    assert {domain_id_for(pid) for pid in range(1000, 1400)} == set(range(1, 101))


def test_ros_env_isolates_this_run_and_puts_the_source_tree_first(ros_env):
    assert ros_env['ROS_DOMAIN_ID'] == str(domain_id_for(os.getpid()))
    assert ros_env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert Path(ros_env['ROS_LOG_DIR']).is_dir()
    for key in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_LOG_DIR'):
        assert os.environ[key] == ros_env[key]
    assert ros_env['PYTHONPATH'].split(os.pathsep)[0] == str(REPO_ROOT)
    assert '_ROS_WHEELS_BOOTSTRAP_COMPLETE' not in ros_env
    assert 'LD_LIBRARY_PATH' not in ros_env


def test_a_node_started_with_ros_env_uses_its_domain_and_log_dir(start_process, ros_env):
    probe = start_process([sys.executable, '-c', RCLPY_DOMAIN_PROBE])
    match = probe.wait_for_output(r'domain (\d+)', timeout_s=30.0)
    assert int(match.group(1)) == int(ros_env['ROS_DOMAIN_ID'])
    assert probe.popen.wait(timeout=30.0) == 0
    logs = list(Path(ros_env['ROS_LOG_DIR']).glob(f'*_{probe.pid}_*.log'))
    assert len(logs) == 1
    assert 'probe up' in logs[0].read_text()


def test_stopping_a_group_ends_the_process_and_its_children(source_env, tmp_path):
    group = ProcessGroup([sys.executable, '-c', SPAWN_GRANDCHILD], source_env,
                         tmp_path / 'spawn.log')
    grandchild = int(group.wait_for_output(r'grandchild (\d+)', timeout_s=30.0).group(1))
    assert is_alive(group.pid) and is_alive(grandchild)
    returncode = group.stop(timeout_s=5.0)
    assert returncode != 0
    deadline = time.monotonic() + 5.0
    while is_alive(grandchild) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not is_alive(grandchild)
    assert not is_alive(group.pid)


def test_a_process_that_ignores_sigint_is_killed(source_env, tmp_path):
    stubborn = ('import signal, time; signal.signal(signal.SIGINT, signal.SIG_IGN); '
                "print('ready', flush=True); time.sleep(60)")
    group = ProcessGroup([sys.executable, '-c', stubborn], source_env, tmp_path / 'stub.log')
    group.wait_for_output('ready', timeout_s=30.0)
    started = time.monotonic()
    assert group.stop(timeout_s=0.5) == -9
    assert time.monotonic() - started < 5.0
