"""walker_sim's publishers: one state per control period, events, markers; stamps."""

from __future__ import annotations

import math
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, WrenchStamped
from nav_msgs.msg import Odometry
import numpy as np
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from cpg_walker.ros.node_main import log_at
from cpg_walker.ros.wire import ClockWire, JointStateWire, OdometryWire, WrenchWire
from walker_sim import messages as mg
from walker_sim.simulator import JOINT_NAMES

__all__ = ['ERROR_EVENTS', 'Outputs', 'WARN_EVENTS', 'ground_polyline', 'nanoseconds',
           'stamp_of']

ERROR_EVENTS = ('fall', 'scuff', 'bent_knee_landing')
ACK_SLICE_S = 0.2   # wall s: wait_acknowledged looks at the signals this often
WARN_EVENTS = ('reset', 'command_timeout', 'foreign_publisher')
SIDE_COLOURS = {'body': (0.5, 0.5, 0.5), 'left': (0.1, 0.3, 0.9), 'right': (0.9, 0.2, 0.1)}


def ground_polyline(params, x_center: float, half_length: float) -> np.ndarray:
    """Six points (m, world) of three LINE_LIST segments: the ground around x_center, cut at
    a step-down's edge into the upper line, the vertical face and the lower line (the three
    collapse onto the level line without a step).

    Args:
        params: WalkerParams (slope, step_x, step_height).
        x_center: world x the drawing is centred on, m.
        half_length: half the drawn length along x, m.
    """
    g = params.slope
    ends = mg.ground_segment(g, x_center, half_length)
    s0, s1 = (float(x * math.cos(g) - y * math.sin(g)) for x, y in ends)
    edge = min(max(params.step_x, s0), s1) if params.has_step else s1
    drop = params.step_height if params.has_step else 0.0
    tangent, normal = np.array([math.cos(g), -math.sin(g)]), np.array([math.sin(g), math.cos(g)])
    upper = [s0 * tangent, edge * tangent]
    lower = [edge * tangent - drop * normal, s1 * tangent - drop * normal]
    if edge >= s1:
        lower = [s1 * tangent, s1 * tangent]
    return np.array([*upper, upper[1], lower[0], *lower])


def stamp_of(t: float) -> Time:
    """builtin_interfaces/Time of a sim time t >= 0 (s), rounded to the nanosecond."""
    ns = int(round(t * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def nanoseconds(stamp: Time) -> int:
    """Integer nanoseconds of a builtin_interfaces/Time."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class Outputs:
    """Publishers and their prebuilt messages; fill and publish one state per call."""

    def __init__(self, node: Node, model) -> None:
        # A reliable KEEP_LAST writer drops a sample once `depth` newer ones are queued, even
        # if a slow reader (the recorder, the supervisor) has not taken it: 2 s of periods.
        state_qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                               history=HistoryPolicy.KEEP_LAST)
        self.model = model
        self.clock_pub = node.create_publisher(ClockMsg, 'clock', state_qos)
        self.joint_pub = node.create_publisher(JointState, 'joint_states', state_qos)
        self.odom_pub = node.create_publisher(Odometry, 'odom', state_qos)
        self.contact_pub = node.create_publisher(JointState, 'foot_contacts', state_qos)
        self.wrench_pubs = {side: node.create_publisher(WrenchStamped, f'{side}_foot/wrench',
                                                        state_qos) for side in ('left', 'right')}
        self.event_pub = node.create_publisher(DiagnosticArray, 'gait_events', 100)
        self.marker_pub = node.create_publisher(MarkerArray, 'markers', 10)
        self.diag_pub = node.create_publisher(DiagnosticArray, 'diagnostics', 10)
        self.last_ns = 0   # stamp of the last state published, ns
        # The 500 Hz messages go out as prebuilt CDR bytes (cpg_walker.ros.wire): the same bytes
        # as rclpy's messages, without building and converting message objects each period.
        self.joints = JointStateWire(JOINT_NAMES, (6, 6, 6))
        self.contacts = JointStateWire(mg.CONTACT_NAMES, (4, 4, 4))
        self.odom = OdometryWire(frame_id='world', child_frame_id='hip')
        self.wrench = WrenchWire(frame_id='world')
        self.markers = self._build_markers()

    def wait_acknowledged(self, timeout_s: float) -> list[str]:
        """Block until every reliable reader has acknowledged every state and event sample
        (a reader that lags, such as a recorder, would otherwise lose the last ones when the
        process exits), at most timeout_s wall s in all.

        The wait goes in slices of ACK_SLICE_S, so that a signal's handler runs between
        them (node_main: a second SIGINT ends the process).

        Returns:
            The topics with samples still unacknowledged.
        """
        deadline = time.monotonic() + timeout_s
        pending = [self.event_pub, self.odom_pub, self.contact_pub, self.joint_pub,
                   self.clock_pub, *self.wrench_pubs.values()]
        while pending:
            left = deadline - time.monotonic()
            slice_ns = int(max(min(left, ACK_SLICE_S), 0.0) * 1e9)
            pending = [pub for pub in pending
                       if not pub.wait_for_all_acked(Duration(nanoseconds=slice_ns))]
            if left <= ACK_SLICE_S:
                break
        return [pub.topic_name for pub in pending]

    @staticmethod
    def _build_markers() -> MarkerArray:
        figure, ground = Marker(ns='walker', id=0), Marker(ns='ground', id=1)
        for marker in (figure, ground):
            marker.header.frame_id = 'world'
            marker.type, marker.action = Marker.LINE_LIST, Marker.ADD
            marker.pose.orientation.w = 1.0
            marker.color = ColorRGBA(r=0.5, g=0.5, b=0.5, a=1.0)
        figure.scale.x, ground.scale.x = 0.02, 0.005
        figure.points = [Point() for _ in range(2 * len(mg.SEGMENT_NAMES))]
        colours = [SIDE_COLOURS[name.split('_')[0]] for name in mg.SEGMENT_NAMES]
        figure.colors = [ColorRGBA(r=r, g=g, b=b, a=1.0) for r, g, b in colours for _ in '12']
        ground.points = [Point() for _ in range(6)]  # upper line, step face, lower line
        return MarkerArray(markers=[figure, ground])

    def publish_state(self, state, forces, sim, command) -> None:
        """Publish one control period's state (stamps = state.t).

        The controller's inputs first, joint_states last of them (odom, foot_contacts,
        joint_states), so that it can start on the step while /clock and the foot wrenches,
        which no controller waits for, are still being published.
        """
        ns = nanoseconds(stamp_of(state.t))
        odom = mg.odometry_values(state.q, state.qd)
        self.odom_pub.publish(self.odom.encode(
            ns, (odom.x, odom.y, 0.0), (0.0, 0.0, *odom.quaternion_zw), (odom.vx, odom.vy, 0.0),
            (0.0, 0.0, odom.pitch_rate)))
        flags, tangential, normal = mg.contact_values(state.mode, forces, state.stance_side)
        self.contact_pub.publish(self.contacts.encode(ns, flags.tolist(), tangential.tolist(),
                                                      normal.tolist()))
        position, velocity, effort = mg.joint_state_values(state, sim, command)
        self.joint_pub.publish(self.joints.encode(ns, position.tolist(), velocity.tolist(),
                                                  effort.tolist()))
        self.last_ns = ns
        self.clock_pub.publish(ClockWire.encode(ns))
        for side, wrench in mg.foot_wrenches(self.model, state.q, forces,
                                             state.stance_side).items():
            self.wrench_pubs[side].publish(self.wrench.encode(
                ns, (wrench.force_x, wrench.force_y, 0.0), (0.0, 0.0, wrench.torque_z)))

    def publish_markers(self, state) -> None:
        """Stick figure and a ground line 4 m long under the hip."""
        figure, ground = self.markers.markers
        stamp = stamp_of(state.t)
        ends = mg.stick_segments(self.model, state.q, state.stance_side).reshape(-1, 2)
        for point, (x, y) in zip(figure.points, ends.tolist()):
            point.x, point.y = x, y
        line = ground_polyline(self.model.params, float(state.q[0]), 2.0).tolist()
        for point, (x, y) in zip(ground.points, line):
            point.x, point.y = x, y
        figure.header.stamp = ground.header.stamp = stamp
        self.marker_pub.publish(self.markers)

    def publish_events(self, events, step_before: int) -> None:
        """One gait_events message per distinct event time (header.stamp = that time)."""
        for group in mg.event_records(events, step_before):
            msg = DiagnosticArray()
            msg.header.stamp = stamp_of(group[0].time)
            for record in group:
                level = DiagnosticStatus.ERROR if record.kind in ERROR_EVENTS else (
                    DiagnosticStatus.WARN if record.kind in WARN_EVENTS else DiagnosticStatus.OK)
                msg.status.append(DiagnosticStatus(
                    level=level, name=record.kind, hardware_id=record.side,
                    message=record.message,
                    values=[KeyValue(key=k, value=v) for k, v in record.values]))
            self.event_pub.publish(msg)


class PacerSink:
    """walker_sim.pacing's Sink: a node's Outputs and logger."""

    def __init__(self, node: Node, outputs: Outputs, sim) -> None:
        self._node, self._out, self._sim = node, outputs, sim

    def publish_state(self, state, forces, command) -> None:
        self._out.publish_state(state, forces, self._sim, command)

    def publish_markers(self, state) -> None:
        self._out.publish_markers(state)

    def publish_events(self, events, step_before: int) -> None:
        self._out.publish_events(events, step_before)

    def log(self, level: str, text: str) -> None:
        log_at(self._node, level, text)
