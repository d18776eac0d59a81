"""The bringup's own listener: sim time, steps, speed and falls of a running walker.

Sim time and distance come from odom (stamped with sim time every control period), so that
one high-rate subscription serves both.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from cpg_walker.ros.wire import OdometryReader, WireError
from cpg_walker.ros.supervisor_messages import ns_to_seconds

__all__ = ['Progress', 'RunMonitor']

# odom comes every control period: keep only the newest, never block the sender.
_LATEST = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
_EVENTS_DEPTH = 100


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


@dataclass
class Progress:
    """What the run has done so far (sim time unless said otherwise).

    Attributes:
        sim_time: Stamp of the latest odom, s; None before the first.
        clock_wall: time.monotonic() when sim time last advanced, s.
        walking_wall: time.monotonic() when sim time first advanced (the walk began: every
            node is up), s; None before.
        heel_strikes: heel_strike events seen.
        steps_measured: gait/step_metrics messages seen.
        step_speed: Speed of the latest measured step, m/s (NaN before one).
        desired_speed: Latest gait/desired_speed, m/s (NaN before one).
        hip_start, hip_end: (t s, hip x m) of the first and latest odom; None before one.
        falls: fall events seen (more than one when walker_sim resets after a fall).
        fall_time: Sim time of the first fall event, s; None when no fall.
        fall_steps: heel_strike events seen before the first fall.
        fall_text: Its message.
        fall_wall: time.monotonic() when the fall event arrived, s.
    """

    sim_time: float | None = None
    clock_wall: float = 0.0
    walking_wall: float | None = None
    heel_strikes: int = 0
    steps_measured: int = 0
    step_speed: float = math.nan
    desired_speed: float = math.nan
    hip_start: tuple[float, float] | None = None
    hip_end: tuple[float, float] | None = None
    falls: int = 0
    fall_time: float | None = None
    fall_steps: int = 0
    fall_text: str = ''
    fall_wall: float = 0.0

    @property
    def distance(self) -> float:
        """Forward hip travel between the first and latest odom, m (0 before two)."""
        if self.hip_start is None or self.hip_end is None:
            return 0.0
        return self.hip_end[1] - self.hip_start[1]

    @property
    def mean_speed(self) -> float:
        """distance over the odom time span, m/s (NaN for a span of zero)."""
        if self.hip_start is None or self.hip_end is None:
            return math.nan
        span = self.hip_end[0] - self.hip_start[0]
        return self.distance / span if span > 0.0 else math.nan


class RunMonitor(Node):
    """Subscribes to odom, gait_events, gait/step_metrics, gait/desired_speed and the
    recorder's diagnostics."""

    def __init__(self, **node_options) -> None:
        """Create the node; node_options go to rclpy's Node (e.g. context)."""
        super().__init__('bringup_monitor', **node_options)
        self.progress = Progress()
        # 500 Hz: as bytes, read in place (an rclpy Odometry object costs ~60 us to build)
        self._odom_reader = OdometryReader()
        self.create_subscription(Odometry, 'odom', self._on_odom, _LATEST, raw=True)
        self.create_subscription(DiagnosticArray, 'gait_events', self._on_events,
                                 _EVENTS_DEPTH)
        self.create_subscription(JointState, 'gait/step_metrics', self._on_step, _EVENTS_DEPTH)
        self.create_subscription(Float64, 'gait/desired_speed', self._on_desired, 10)
        self._recorder_writers: dict[str, int] = {}
        self.create_subscription(DiagnosticArray, 'diagnostics', self._on_diagnostics, 50)

    def _on_odom(self, data: bytes) -> None:
        try:
            message = self._odom_reader.read(data)
        except WireError:
            return
        sample = (ns_to_seconds(message.stamp_ns), message.pose[0])
        if not all(math.isfinite(v) for v in sample):
            return
        if self.progress.hip_start is None:
            self.progress.hip_start = sample
        if self.progress.sim_time is None or sample[0] != self.progress.sim_time:
            self.progress.clock_wall = time.monotonic()
            if self.progress.sim_time is not None and self.progress.walking_wall is None:
                self.progress.walking_wall = self.progress.clock_wall
        self.progress.sim_time = sample[0]
        self.progress.hip_end = sample

    def _on_events(self, message: DiagnosticArray) -> None:
        for status in message.status:
            if status.name == 'heel_strike':
                self.progress.heel_strikes += 1
            elif status.name == 'fall':
                self.progress.falls += 1
            if status.name == 'fall' and self.progress.fall_time is None:
                values = {item.key: item.value for item in status.values}
                try:
                    self.progress.fall_time = float(values['time'])
                except (KeyError, ValueError):
                    self.progress.fall_time = _seconds(message.header.stamp)
                self.progress.fall_text = status.message
                self.progress.fall_steps = self.progress.heel_strikes
                self.progress.fall_wall = time.monotonic()

    def _on_step(self, message: JointState) -> None:
        values = dict(zip(message.name, message.position))
        speed = values.get('speed', math.nan)
        self.progress.steps_measured += 1
        if math.isfinite(speed):
            self.progress.step_speed = speed

    def _on_desired(self, message: Float64) -> None:
        if math.isfinite(message.data):
            self.progress.desired_speed = message.data

    def _on_diagnostics(self, message: DiagnosticArray) -> None:
        for status in message.status:
            if status.name != 'bag_recorder':
                continue
            writers = {}
            for item in status.values:
                if item.key.startswith('writers '):
                    try:
                        writers[item.key[len('writers '):]] = int(item.value)
                    except ValueError:
                        pass
            self._recorder_writers = writers

    def unrecorded(self, topics: tuple[str, ...]) -> list[str]:
        """Those of topics (relative names) whose writers bag_recorder, in its latest report,
        is not matched with yet (all of them before its first report)."""
        writers = self._recorder_writers
        return [topic for topic in topics
                if writers.get(self.resolve_topic_name(topic), 0) < 1]

    def visible_nodes(self) -> set[str]:
        """Names of the nodes this one has discovered."""
        return set(self.get_node_names())
