"""Lockstep over DDS equals the same walk in one process, and two DDS runs equal each other."""

import sys
import time

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from cpg_controller.params import load_cpg_params
from cpg_walker.loop.closed_loop import run
from gait_supervisor.config import load_supervisor_params
from gait_supervisor.supervisor import GaitSupervisor
from walker_sim import kernels as kn
from walker_sim.messages import leg_to_sides
from walker_sim.params import load_walker_config
from system_harness import DRIVE_WAIT_S, node_argv, STALE_TIMEOUT_S

SIM_TIME_S = 4.0
CPG_CONFIG = 'config/cpg.yaml'
SUPERVISOR_CONFIG = 'config/supervisor.yaml'
WALKER_CONFIG = 'config/walker.yaml'
#: The push-off gaits' configuration (`cpg-walker run --configs pushoff`): Coulomb friction.
PUSHOFF = {'cpg_config': 'config/pushoff/cpg.yaml', 'walker_config': 'config/pushoff/walker.yaml'}


class Recorder:
    """Joint states, odometry and gait events of one walker, keyed by stamp (ns)."""

    def __init__(self):
        self.node = rclpy.create_node('reproducibility_recorder')
        qos = QoSProfile(depth=5000, reliability=ReliabilityPolicy.RELIABLE)
        self.joints, self.odom, self.events = {}, {}, []
        self.node.create_subscription(JointState, 'joint_states', self._joints, qos)
        self.node.create_subscription(Odometry, 'odom', self._odom, qos)
        self.node.create_subscription(DiagnosticArray, 'gait_events', self._events, qos)
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)

    @staticmethod
    def _ns(header):
        return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec

    def _joints(self, msg):
        self.joints[self._ns(msg.header)] = (np.array(msg.position), np.array(msg.velocity))

    def _odom(self, msg):
        p, v = msg.pose.pose, msg.twist.twist
        self.odom[self._ns(msg.header)] = np.array([p.position.x, p.position.y,
                                                    v.linear.x, v.linear.y])

    def _events(self, msg):
        for status in msg.status:
            if status.name not in ('start',):
                self.events.append((self._ns(msg.header), status.name, status.hardware_id))

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()


def dds_run(start_process, supervised=False, walker_last=False, cpg_config=CPG_CONFIG,
            walker_config=WALKER_CONFIG):
    """walker_sim and cpg_controller (and gait_supervisor) as processes in lockstep; returns
    the recording. walker_last: the controller is up before walker_sim starts (else it starts
    once the walker waits for it)."""
    rclpy.init()
    rec = Recorder()
    try:
        supervisor = None
        if supervised:
            supervisor = start_process([sys.executable, '-m',
                                        'cpg_walker.nodes.gait_supervisor_node', '--ros-args',
                                        '-p', f'config:={SUPERVISOR_CONFIG}'])
            supervisor.wait_for_output('nominal drive', 120.0)
        # The harness's waits: the defaults (0.3 s for a drive, 0.5 s for odom) can pass on
        # a loaded machine, and a step taken without them changes the walk.
        controller_argv = [sys.executable, '-m', 'cpg_walker.nodes.cpg_controller_node',
                           '--ros-args', '-p', f'config:={cpg_config}',
                           '-p', f'wait_for_drive:={str(supervised).lower()}',
                           '-p', f'drive_wait:={DRIVE_WAIT_S}',
                           '-p', f'stale_timeout:={STALE_TIMEOUT_S}']
        if walker_last:
            controller = start_process(controller_argv)
            controller.wait_for_output('cpg_controller ready', 120.0)
        walker = start_process(node_argv('walker_sim', params=[('params_file', walker_config),
                                                             ('max_sim_time', SIM_TIME_S)]))
        # The walker repeats its initial state while it waits for a first command: once
        # that has arrived here, nothing of the walk can be missed.
        deadline = time.monotonic() + 180.0
        while not (walker_last or (rec.joints and rec.odom)) and time.monotonic() < deadline:
            rec.executor.spin_once(timeout_sec=0.05)
        assert walker_last or (rec.joints and rec.odom), walker.output()
        if not walker_last:
            controller = start_process(controller_argv)
        deadline = time.monotonic() + 180.0
        while walker.popen.poll() is None and time.monotonic() < deadline:
            rec.executor.spin_once(timeout_sec=0.05)
        end = time.monotonic() + 2.0
        while time.monotonic() < end:  # drain what is in flight
            rec.executor.spin_once(timeout_sec=0.05)
        assert walker.popen.returncode == 0, walker.output()
        controller.stop()  # so that the next run has exactly one controller
        if supervisor is not None:
            supervisor.stop()
        return rec.joints, rec.odom, sorted(rec.events)
    finally:
        rec.close()
        rclpy.try_shutdown()


def in_process_run(supervised=False, cpg_config=CPG_CONFIG, walker_config=WALKER_CONFIG):
    """The same walk through the pure cores (cpg_walker.loop.closed_loop)."""
    params, sim = load_walker_config(walker_config)
    cpg = load_cpg_params(cpg_config)
    supervisor = None
    if supervised:
        supervisor = GaitSupervisor(load_supervisor_params(SUPERVISOR_CONFIG))
    result = run(SIM_TIME_S, walker_params=params, sim=sim, cpg_params=cpg,
                 drive=(cpg.drive.u_e_nominal, cpg.drive.u_s_nominal),
                 supervisor=supervisor)
    assert not result.fell, result.reason
    return result


def stance_sides(result):
    """Stance side of every recorded sample: the side of the last heel strike before it."""
    strikes = [(t, side) for t, kind, side in result.events if kind == 'heel_strike']
    sides, i, side = [], 0, 'left'
    for t in result.t:
        while i < len(strikes) and strikes[i][0] <= t + 1e-12:
            side = strikes[i][1]
            i += 1
        sides.append(side)
    return sides


def assert_same_walk(reference, recording, from_first_recorded=False):
    """Every joint state and hip state of the in-process run within 1e-9 of the DDS run,
    and the same events at the same times; from_first_recorded: from the first joint state
    the recording holds on both topics (its subscriptions may have matched after the walk
    began, each at its own moment)."""
    joints, odom, events = recording
    start = max(min(joints), min(odom)) if from_first_recorded else 0
    # The recorder's subscriptions can match walker_sim a little after the walk began when
    # the walker starts last (seen: 0.586 s of sim time with the machine busy); from 1.5 s on
    # three heel strikes remain to compare.
    assert start <= 1_500_000_000, f'recorded only from {start * 1e-9} s'
    expected = sorted((int(round(t * 1e9)), kind, side) for t, kind, side in reference.events
                      if int(round(t * 1e9)) >= start)
    events = [e for e in events if e[0] >= start]
    strikes = [e for e in expected if e[1] == 'heel_strike']
    assert [e for e in events if e[1] == 'heel_strike'] == strikes
    assert len(reference.t) == int(round(SIM_TIME_S / 0.002)) + 1
    worst = 0.0
    for t, q, qd, side in zip(reference.t, reference.q, reference.qd, stance_sides(reference)):
        ns = int(round(t * 1e9))
        if ns < start:
            continue
        assert ns in joints and ns in odom, f'no joint_states/odom stamped {t} s'
        phi, phid = kn.joint_angles(q, qd)
        position, velocity = joints[ns]
        worst = max(worst, np.max(np.abs(position - leg_to_sides(phi, side))),
                    np.max(np.abs(velocity - leg_to_sides(phid, side))),
                    np.max(np.abs(odom[ns] - np.array([q[0], q[1], qd[0], qd[1]]))))
    assert worst < 1e-9
    assert [e for e in events if e[1] != 'command_timeout'] == expected
    assert sum(kind == 'heel_strike' for _, kind, _ in expected) >= 3


def assert_identical(a, b):
    """Two DDS recordings, bit for bit."""
    assert a[2] == b[2]
    assert set(a[0]) == set(b[0])
    assert all(np.array_equal(a[0][k][0], b[0][k][0]) for k in a[0])
    assert all(np.array_equal(a[1][k], b[1][k]) for k in a[1])


@pytest.mark.slow
def test_lockstep_over_dds_equals_the_in_process_run_and_repeats(start_process):
    runs = [dds_run(start_process) for _ in range(2)]
    assert_same_walk(in_process_run(), runs[0])
    assert_identical(runs[0], runs[1])


@pytest.mark.slow
def test_the_push_off_configuration_over_dds_equals_its_in_process_run(start_process):
    """config/pushoff: Coulomb friction, so the walk has slides (events of their own) and
    the CPG pushes off from the stance toe; the nodes compute the same walk as one process."""
    reference = in_process_run(**PUSHOFF)
    kinds = {kind for _, kind, _ in reference.events}
    assert {'heel_strike', 'heel_off'} <= kinds and any('slip' in k or 'slide' in k
                                                         for k in kinds), kinds
    assert_same_walk(reference, dds_run(start_process, **PUSHOFF))


@pytest.mark.slow
def test_three_processes_with_the_supervisor_equal_the_in_process_run(start_process):
    """The supervisor changes the drive at every heel strike; the controller applies each
    drive by its stamp, so the walk does not depend on when the drive arrives."""
    reference = in_process_run(supervised=True)
    drives = {tuple(d) for d in reference.step_drive}
    assert len(drives) >= 2, 'the supervisor never changed the drive'
    runs = [dds_run(start_process, supervised=True) for _ in range(2)]
    assert_same_walk(reference, runs[0])
    assert_identical(runs[0], runs[1])


@pytest.mark.slow
def test_the_same_walk_when_the_controller_and_supervisor_start_before_the_walker(
        start_process):
    """Start order: gait_supervisor, cpg_controller, then walker_sim (the other tests start
    the controller once the walker waits for it)."""
    assert_same_walk(in_process_run(supervised=True),
                     dds_run(start_process, supervised=True, walker_last=True),
                     from_first_recorded=True)
