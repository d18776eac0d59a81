"""Helpers of the system tests: node command lines and an in-process observer of one walker."""

from __future__ import annotations

import math
from pathlib import Path
import sys
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from cpg_walker.ros.wire import JointStateReader, OdometryReader, stamp_from_cdr, WireError

REPO = Path(__file__).resolve().parents[1]
CPG_CONFIG = REPO / 'config' / 'cpg.yaml'
SUPERVISOR_CONFIG = REPO / 'config' / 'supervisor.yaml'
MODULES = {
    'walker_sim': 'cpg_walker.nodes.walker_sim_node',
    'cpg_controller': 'cpg_walker.nodes.cpg_controller_node',
    'gait_supervisor': 'cpg_walker.nodes.gait_supervisor_node',
    'scenario_player': 'cpg_walker.nodes.scenario_player_node',
    'bag_recorder': 'cpg_walker.nodes.bag_recorder_node',
    'bag_replay': 'cpg_walker.nodes.bag_replay_node',
}
STALE_TIMEOUT_S = 5.0   # wall s, cpg_controller's wait for a state's odom and contacts
#: Wall s cpg_controller waits for the supervisor's drive answering a heel strike: the 0.3 s
#: default can pass on the loaded test machine (seen: 0.8 s with two cores shared by five
#: busy processes; the run then differs from the in-process one). Below
#: WALKER_LOCKSTEP_TIMEOUT_S (so the controller answers before the walker holds its last
#: command) and STALE_TIMEOUT_S (so the state is not answered frozen first).
DRIVE_WAIT_S = 3.0
#: Wall s walker_sim waits for the command of a state before holding the last one (its
#: default is 1 s); the tests that time out on purpose set their own.
WALKER_LOCKSTEP_TIMEOUT_S = 4.0
#: Wall s cpg_controller waits for walker_sim's start event (repeated every 0.5 s while the
#: walker waits) before joining from the published state: on the loaded test machine the
#: 1 s default can pass, and a joined walk differs from a started one.
START_TIMEOUT_S = 5.0
RELIABLE = QoSProfile(depth=500, reliability=ReliabilityPolicy.RELIABLE)
#: gait_events: the hostile test sends ~1500 garbage events in its 1 s burst to the topic
#: the observer reads walker_sim's heel strikes from. Its single reader thread falls behind,
#: and a history of 500 dropped a real strike that came in the burst.
EVENTS = QoSProfile(depth=10_000, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def node_argv(name, namespace='', params=(), params_file=None):
    """Command line running one node of the package from the source tree.

    Args:
        name: executable name (a key of MODULES).
        namespace: '' or an absolute namespace such as '/w1'.
        params: (name, value) pairs; values are passed as written.
        params_file: optional YAML parameter file.

    Returns:
        argv list.
    """
    argv = [sys.executable, '-m', MODULES[name], '--ros-args']
    if namespace:
        argv += ['-r', f'__ns:={namespace}']
    if name not in ('walker_sim', 'cpg_controller'):   # these two are timed by stamps
        argv += ['-p', 'use_sim_time:=true']
    if name == 'walker_sim':
        argv += ['-p', f'lockstep_timeout:={WALKER_LOCKSTEP_TIMEOUT_S}']
    if name == 'cpg_controller':
        # Up to six nodes share two cores here: 0.5 s (the default) without odom can happen
        # under load alone, and a frozen answer changes the walk.
        argv += ['-p', f'config:={CPG_CONFIG}', '-p', f'stale_timeout:={STALE_TIMEOUT_S}',
                 '-p', f'drive_wait:={DRIVE_WAIT_S}', '-p', f'start_timeout:={START_TIMEOUT_S}']
    for key, value in params:
        argv += ['-p', f'{key}:={value}']
    if params_file is not None:
        argv += ['--params-file', str(params_file)]
    return argv


def spin_until_shutdown(executor, context):
    """Spin executor (in a thread of its own) until its context is shut down."""
    while context.ok():
        try:
            executor.spin_once(timeout_sec=0.05)
        except Exception:  # noqa: B902 - the context was shut down under the spin
            if context.ok():
                raise
            return


def wait_ended(processes, timeout_s=60.0):
    """Wait for processes that end by themselves, such as walker_sim at max_sim_time.

    walker_sim exits only once every reliable reader has acknowledged all its samples (or
    after 5 s): Fast DDS repairs a sample lost to a slow reader up to a heartbeat period
    later, so an observer that has the clock at the end may still lack an event before it.
    After this, and a moment for the observers' callbacks, they hold the whole walk.
    """
    deadline = time.monotonic() + timeout_s
    for process in processes:
        process.popen.wait(timeout=max(deadline - time.monotonic(), 0.1))
    time.sleep(0.5)


def ns_of(stamp):
    """Integer nanoseconds of a builtin_interfaces/Time."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def all_finite(values):
    """True when every number of an iterable is finite."""
    return all(math.isfinite(v) for v in values)


class Observer:
    """A node of its own context, spun in a thread, recording one walker's output.

    Attributes:
        strikes: (stamp ns, side) of every heel strike, in arrival order.
        events: (stamp ns, kind, side, values dict) of every gait event.
        diagnostics: {node status name: [values dict, ...]} in arrival order.
        non_finite: topic names and stamps of messages carrying a non-finite number.
        commands: count of joint_commands seen.
        last_sim_ns: sim time of the latest clock message, ns.
    """

    def __init__(self, namespace='', name='system_observer'):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = Node(name, namespace=namespace or '/', context=self.context)
        self.lock = threading.Lock()
        self.strikes, self.events, self.non_finite = [], [], []
        self.diagnostics, self.drives = {}, []
        self.commands, self.last_sim_ns, self.state_walls = 0, -1, []
        sub = self.node.create_subscription
        sub(DiagnosticArray, 'gait_events', self._on_events, EVENTS)
        sub(DiagnosticArray, 'diagnostics', self._on_diagnostics, RELIABLE)
        # The 500 Hz streams as bytes, read in place: several observers share the test
        # process, and a slow reader makes Fast DDS drop and later repair samples.
        self._readers = {'joint_states': JointStateReader(), 'joint_commands': JointStateReader(),
                         'odom': OdometryReader()}
        sub(JointState, 'joint_states', self._on_joint_states, RELIABLE, raw=True)
        sub(JointState, 'joint_commands', self._on_commands, RELIABLE, raw=True)
        sub(Odometry, 'odom', self._on_odom, RELIABLE, raw=True)
        sub(JointState, 'cpg/drive', self._on_drive, LATCHED)
        sub(Clock, 'clock', self._on_clock, RELIABLE, raw=True)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        spin_until_shutdown(self.executor, self.context)

    def _check(self, topic, stamp, values):
        if not all_finite(values):
            self.non_finite.append((topic, ns_of(stamp)))

    def _read(self, topic, data):
        """The values of a raw message (None, recorded as non-finite, if malformed)."""
        try:
            return self._readers[topic].read(data)
        except WireError:
            self.non_finite.append((topic, -1))
            return None

    def _on_events(self, msg):
        stamp = ns_of(msg.header.stamp)
        with self.lock:
            for status in msg.status:
                values = {kv.key: kv.value for kv in status.values}
                self.events.append((stamp, status.name, status.hardware_id, values))
                # walker_sim's own carry a time and a step index (garbage sent in tests not)
                if status.name == 'heel_strike' and {'time', 'step'} <= set(values):
                    self.strikes.append((stamp, status.hardware_id))

    def _on_diagnostics(self, msg):
        with self.lock:
            for status in msg.status:
                values = {kv.key: kv.value for kv in status.values}
                values['_stamp_ns'] = ns_of(msg.header.stamp)
                self.diagnostics.setdefault(status.name, []).append(values)

    def _check_values(self, topic, stamp_ns, values):
        if not all_finite(values):
            self.non_finite.append((topic, stamp_ns))

    def _on_joint_states(self, data):
        msg = self._read('joint_states', data)
        if msg is not None:
            self._check_values('joint_states', msg.stamp_ns,
                               [*msg.position, *msg.velocity, *msg.effort])

    def _on_clock(self, data):
        with self.lock:
            self.last_sim_ns = stamp_from_cdr(data)
            self.state_walls.append((time.monotonic(), self.last_sim_ns))

    def _on_commands(self, data):
        msg = self._read('joint_commands', data)
        if msg is None:
            return
        self._check_values('joint_commands', msg.stamp_ns, [*msg.position, *msg.effort])
        with self.lock:
            self.commands += 1

    def _on_odom(self, data):
        msg = self._read('odom', data)
        if msg is not None:
            self._check_values('odom', msg.stamp_ns, [*msg.pose, *msg.twist])

    def _on_drive(self, msg):
        self._check('cpg/drive', msg.header.stamp, list(msg.position))
        with self.lock:
            self.drives.append(list(msg.position))

    def publisher(self, msg_type, topic, depth=100):
        """A reliable publisher of this observer's node (relative topic name)."""
        return self.node.create_publisher(msg_type, topic, depth)

    def wait_for(self, condition, timeout_s, what):
        """Wait until condition() is true; AssertionError naming what after timeout_s."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            if time.monotonic() > deadline:
                raise AssertionError(f'timed out after {timeout_s} s waiting for {what}')
            time.sleep(0.02)

    def wait_for_sim_time(self, seconds, timeout_s):
        """Wait until joint_states reaches seconds of sim time."""
        target = int(round(seconds * 1e9))
        self.wait_for(lambda: self.last_sim_ns >= target, timeout_s,
                      f'sim time {seconds} s (last {self.last_sim_ns * 1e-9:.3f} s)')

    def latest_diagnostics(self, name):
        """The last diagnostics values dict of status name, or {}."""
        with self.lock:
            return dict(self.diagnostics.get(name, [{}])[-1])

    def wait_for_recorder_writers(self, topics, matched, timeout_s):
        """Wait until bag_recorder reports, in its second diagnostics after this call, at
        least one writer (matched=True) or none (False) on every one of topics (absolute
        names): discovery may match a new node's writers with the recorder seconds late."""
        with self.lock:
            seen = len(self.diagnostics.get('bag_recorder', []))

        def reported():
            with self.lock:
                fresh = self.diagnostics.get('bag_recorder', [])[seen + 1:]
            counts = [[int(values.get(f'writers {topic}', -1)) for topic in topics]
                      for values in fresh]
            return any(all((n >= 1) if matched else (n == 0) for n in row) for row in counts)

        how = 'matched with' if matched else 'without'
        self.wait_for(reported, timeout_s, f'bag_recorder {how} writers on {", ".join(topics)}')

    def strikes_until(self, seconds):
        """Heel strikes in (0, seconds] of sim time, sorted by stamp."""
        limit = int(round(seconds * 1e9))
        with self.lock:
            return sorted(s for s in self.strikes if 0 < s[0] <= limit)

    def close(self):
        """Stop spinning and destroy the node and its context."""
        rclpy.try_shutdown(context=self.context)
        self._thread.join(timeout=2.0)
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()


def topic_names(observer):
    """Every topic name the observer's node sees on the graph."""
    return {name for name, _ in observer.node.get_topic_names_and_types()}
