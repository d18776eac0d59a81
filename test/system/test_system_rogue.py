"""A second controller and a second supervisor join a lockstep walk and change nothing.

The rogue answers every joint_states it sees with valid commands (stiffness 2000 N m/rad, the
clamp) stamped that state's time and the next five periods, so that whatever it lags, some of
them carry the stamp walker_sim awaits; and it publishes a drive far from the supervisor's,
stamped with the state it sees. walker_sim steps only on its paired controller and
cpg_controller applies only its paired supervisor: the walk equals the in-process run to
1e-9, and both nodes report the second publisher.
"""

import sys
import threading
import time

import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState

from cpg_walker.ros.wire import JointStateReader, JointStateWire
from system_harness import (DRIVE_WAIT_S, node_argv, RELIABLE, spin_until_shutdown,
                            STALE_TIMEOUT_S)
from test_system_reproducible import (assert_same_walk, CPG_CONFIG, in_process_run, Recorder,
                                      SIM_TIME_S, SUPERVISOR_CONFIG, WALKER_CONFIG)

JOINTS = ['left_hip', 'left_knee', 'left_ankle', 'right_hip', 'right_knee', 'right_ankle']
PERIOD_NS = 2_000_000
AHEAD = 6   # stamps answered per state seen: its own and the next five periods
ROGUE_FROM_NS = 300_000_000   # the rogue joins once the walk is 0.3 s old


class Rogue:
    """A second controller and supervisor in a context of their own, spun in a thread."""

    def __init__(self):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = Node('rogue_controller', context=self.context)
        self.commands = self.node.create_publisher(JointState, 'joint_commands', 1000)
        self.drive = self.node.create_publisher(JointState, 'cpg/drive', 10)
        self.wire = JointStateWire(JOINTS, (6, 0, 6))
        self.reader = JointStateReader()
        self.sent = 0
        self.diagnostics = {}
        self.events = []
        self.lock = threading.Lock()
        self.node.create_subscription(JointState, 'joint_states', self._on_state, RELIABLE,
                                      raw=True)
        self.node.create_subscription(DiagnosticArray, 'diagnostics', self._on_diag, RELIABLE)
        self.node.create_subscription(DiagnosticArray, 'gait_events', self._on_events,
                                      RELIABLE)
        self.active = False
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        spin_until_shutdown(self.executor, self.context)

    def _on_state(self, data):
        stamp = self.reader.read(data).stamp_ns
        if not self.active or stamp < ROGUE_FROM_NS:
            return
        for k in range(AHEAD):
            self.commands.publish(self.wire.encode(stamp + k * PERIOD_NS, [0.3] * 6, (),
                                                   [2000.0] * 6))
            self.sent += 1
        if stamp % (100 * PERIOD_NS) == 0:
            drive = JointState(name=['u_e', 'u_s'], position=[0.9, 0.9])
            drive.header.stamp.sec, drive.header.stamp.nanosec = divmod(stamp, 1_000_000_000)
            self.drive.publish(drive)

    def _on_diag(self, msg):
        with self.lock:
            for status in msg.status:
                self.diagnostics[status.name] = {kv.key: kv.value for kv in status.values}

    def _on_events(self, msg):
        with self.lock:
            self.events += [(status.name, status.message) for status in msg.status]

    def close(self):
        rclpy.try_shutdown(context=self.context)
        self.thread.join(timeout=2.0)
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()


def rogue_run(start_process):
    """Supervised lockstep walk with the rogue; (recording, rogue, walker and controller
    logs)."""
    rclpy.init()
    rec, rogue = Recorder(), Rogue()
    try:
        supervisor = start_process([sys.executable, '-m', 'cpg_walker.nodes.gait_supervisor_node',
                                    '--ros-args', '-p', f'config:={SUPERVISOR_CONFIG}'])
        supervisor.wait_for_output('nominal drive', 120.0)
        walker = start_process(node_argv('walker_sim', params=[('params_file', WALKER_CONFIG),
                                                             ('max_sim_time', SIM_TIME_S)]))
        deadline = time.monotonic() + 180.0
        while not (rec.joints and rec.odom) and time.monotonic() < deadline:
            rec.executor.spin_once(timeout_sec=0.05)
        assert rec.joints and rec.odom, walker.output()
        controller = start_process([sys.executable, '-m', 'cpg_walker.nodes.cpg_controller_node',
                                    '--ros-args', '-p', f'config:={CPG_CONFIG}',
                                    '-p', 'wait_for_drive:=true',
                                    '-p', f'drive_wait:={DRIVE_WAIT_S}',
                                    '-p', f'stale_timeout:={STALE_TIMEOUT_S}'])
        rogue.active = True
        deadline = time.monotonic() + 180.0
        while walker.popen.poll() is None and time.monotonic() < deadline:
            rec.executor.spin_once(timeout_sec=0.05)
        end = time.monotonic() + 2.0
        while time.monotonic() < end:  # drain what is in flight (and one diagnostics)
            rec.executor.spin_once(timeout_sec=0.05)
        assert walker.popen.returncode == 0, walker.output()
        logs = walker.output(), controller.output()
        controller.stop()
        supervisor.stop()
        return (rec.joints, rec.odom, sorted(rec.events)), rogue, logs
    finally:
        rogue.close()
        rec.close()
        rclpy.try_shutdown()


@pytest.mark.slow
def test_a_second_controller_and_supervisor_change_not_one_step(start_process):
    (joints, odom, events), rogue, (walker_log, controller_log) = rogue_run(start_process)
    assert rogue.sent > 1000   # it answered states of the walk, and many awaited stamps
    foreign = [e for e in events if e[1] == 'foreign_publisher']
    assert foreign, 'no foreign_publisher event on gait_events'
    walk = [e for e in events if e[1] != 'foreign_publisher']
    assert_same_walk(in_process_run(supervised=True), (joints, odom, walk))
    walker = rogue.diagnostics['walker_sim']
    assert int(walker['commands_foreign']) > 500 and walker['falls'] == '0'
    assert walker['command_publishers'] == '2'
    assert walker['paired_controller'] not in ('none', 'unknown')
    cpg = rogue.diagnostics['cpg_controller']
    assert int(cpg['foreign_drives']) >= 1 and cpg['drive_publishers'] == '2'
    assert cpg['u_e'] != '0.9'
    assert 'joint_commands from a second publisher (' in walker_log
    assert '2 publishers on joint_commands' in walker_log
    assert 'cpg/drive from a second publisher ignored' in controller_log
