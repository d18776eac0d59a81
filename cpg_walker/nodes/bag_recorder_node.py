"""bag_recorder: records the walker's topics, bytes unchanged, into a crash-safe rosbag2 bag."""

from __future__ import annotations

import importlib
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.task import Future
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosbags.rosbag2 import WriterError

from cpg_walker.bags.io import (
    FLUSH_PERIOD_S,
    STAMP_FIRST_TYPES,
    TOPIC_TYPES,
    BagRecorder,
    stamp_from_cdr,
)
from cpg_walker.common.errors import BagWriteError, CpgWalkerError
from cpg_walker.ros.node_main import ClockJumps, make_executor, run_node, running
from cpg_walker.ros.node_parameters import declare_checked
from cpg_walker.common.parameters import NodeParameterError, Param

__all__ = ['BagRecorderNode', 'main', 'message_class']

#: Wall s the recorder stays up after a write error, publishing diagnostics that say so,
#: before it exits with status 1.
CUT_LINGER_S = 2.0
#: Wall s: after SIGINT/SIGTERM the recorder takes what its subscriptions still hold until
#: nothing has come for DRAIN_QUIET_S, at most DRAIN_MAX_S (within the bringup's stop).
DRAIN_QUIET_S, DRAIN_MAX_S = 0.3, 3.0


def message_class(msgtype: str):
    """The rclpy message class of 'pkg/msg/Name'."""
    package, _, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{package}.msg'), name)


#: The node's parameters (cpg_walker.common.parameters checks them all at start).
PARAMS = (
    Param('topics', list(TOPIC_TYPES), 'relative topic names to record (types from the '
          "README's topic table, others discovered on the graph)", kind='str_list',
          nonempty=True),
    Param('output', '', "new bag directory (default 'bag_<date>_<time>'); never overwritten",
          kind='str'),
    Param('storage', 'mcap', "'mcap' or 'sqlite3'", kind='str', choices=('mcap', 'sqlite3')),
    Param('queue_depth', 2000, 'reliable KEEP_LAST depth per subscription (messages)',
          kind='int', low=1, high=1_000_000),
)


class BagRecorderNode(Node):
    """Subscribes raw to each configured topic and writes what arrives into one bag.

    Bag time stamps are sim time: the message's own stamp (header.stamp, or clock.clock) for
    the stamped types of the README's topic table, else the node's sim clock at reception.
    """

    def __init__(self) -> None:
        super().__init__('bag_recorder',
                         parameter_overrides=[Parameter('use_sim_time', value=True)])
        settings = declare_checked(self, PARAMS)
        output = settings['output'] or time.strftime('bag_%Y%m%d_%H%M%S')
        self.recorder = BagRecorder(output, settings['storage'])
        self._qos = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                               history=HistoryPolicy.KEEP_LAST, depth=settings['queue_depth'],
                               durability=DurabilityPolicy.VOLATILE)
        self._pending: dict[str, str] = {}
        self._topic_readers: dict[str, object] = {}
        for name in settings['topics']:
            try:
                topic = self.resolve_topic_name(name)
            except (ValueError, RuntimeError) as err:   # rclpy's invalid-name errors
                raise NodeParameterError(f'parameter topics: {name!r} is not a topic name: '
                                         f'{err}') from None
            if name in TOPIC_TYPES:
                self._subscribe(topic, TOPIC_TYPES[name])
            else:
                self._pending[topic] = name
        # Messages without a stamp are stamped with /clock at reception.
        self.clock_jumps = ClockJumps(self, 'unstamped messages are stamped with it')
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(FLUSH_PERIOD_S / 2.0, self._tick, clock=wall)
        self.write_errors = 0
        self.cut = ''   # why and where the recording was cut, '' while it records
        self.exit_code = 0
        self.stopped = Future()
        self._diag_pub = self.create_publisher(DiagnosticArray, 'diagnostics', 10)
        self._diag_mark = (time.monotonic(), 0)
        self.create_timer(1.0, self._publish_diagnostics, clock=wall)
        self.get_logger().info(f'recording {len(self.recorder.topics)} topics into '
                               f'{self.recorder.path} ({self.recorder.storage})')

    def _subscribe(self, topic: str, msgtype: str) -> None:
        self.recorder.add_topic(topic, msgtype)
        stamped = msgtype in STAMP_FIRST_TYPES

        def on_message(data: bytes) -> None:
            stamp = stamp_from_cdr(data) if stamped else None
            if stamp is None:
                stamp = max(self.get_clock().now().nanoseconds, 0)
            if self.cut:
                return
            try:
                self.recorder.write(topic, stamp, data)
            except BagWriteError as err:
                self._cut(err)
            except WriterError as err:
                self.write_errors += 1
                self.get_logger().error(f'{topic}: cannot write to the bag: {err}',
                                        throttle_duration_sec=5.0)

        self._topic_readers[topic] = self.create_subscription(
            message_class(msgtype), topic, on_message, self._qos, raw=True)

    def _tick(self) -> None:
        if self._pending:
            for topic, types in self.get_topic_names_and_types():
                if topic in self._pending and types:
                    del self._pending[topic]
                    self._subscribe(topic, types[0])
                    self.get_logger().info(f'recording {topic} ({types[0]})')
        if self.cut:
            return
        try:
            self.recorder.flush()
        except BagWriteError as err:
            self._cut(err)

    def _cut(self, err: BagWriteError) -> None:
        """A write failed (full disk): stop recording, keep what is on disk recoverable,
        say so in the log and on /diagnostics, and exit with status 1 soon after."""
        self.write_errors += 1
        sim = max(self.get_clock().now().nanoseconds, 0) * 1e-9
        closed = self.recorder.abandon()
        path = self.recorder.path
        kept = (f'the bag {path} was closed' if closed else
                f'what reached the disk is in {path} (rebuild it with `cpg-walker '
                f'bag-recover {path}`; analyze and bag_replay do so themselves)')
        self.cut = (f'recording cut at {sim:.3f} s sim time after '
                    f'{self.recorder.message_count} messages: {err}; {kept}')
        self.get_logger().error(self.cut)
        self.exit_code = 1
        self._publish_diagnostics()
        self._cut_timer = self.create_timer(CUT_LINGER_S, self._end, clock=Clock(
            clock_type=ClockType.STEADY_TIME))

    def _end(self) -> None:
        self._cut_timer.cancel()
        if not self.stopped.done():
            self.stopped.set_result(self.exit_code)

    def _publish_diagnostics(self) -> None:
        """Health at 1 Hz wall time: messages written (and their rate), topics, errors."""
        now, count = time.monotonic(), self.recorder.message_count
        rate = (count - self._diag_mark[1]) / max(now - self._diag_mark[0], 1e-9)
        self._diag_mark = (now, count)
        values = {'bag': str(self.recorder.path), 'messages': count,
                  'messages_per_s': f'{rate:.1f}', 'topics': len(self.recorder.topics),
                  'topics_not_seen_yet': len(self._pending), 'write_errors': self.write_errors,
                  'clock_jumps': self.clock_jumps.count,
                  'state': 'cut' if self.cut else 'recording'}
        # Writers each subscription is matched with: a node that appears on the graph is
        # recorded only from the moment its writers match (discovery can take seconds).
        for topic, subscription in self._topic_readers.items():
            values[f'writers {topic}'] = subscription.get_publisher_count()
        if self.cut:
            values['error'] = self.cut
        level = DiagnosticStatus.ERROR if self.cut else (
            DiagnosticStatus.WARN if self.write_errors else DiagnosticStatus.OK)
        status = DiagnosticStatus(
            name='bag_recorder', hardware_id='bag_recorder', level=level,
            message=self.cut or ('write errors' if self.write_errors else 'recording'),
            values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self._diag_pub.publish(msg)

    def destroy_node(self) -> None:
        """Close the bag (summary, footer, metadata.yaml), then the node."""
        if not self.cut:
            try:
                self.recorder.close()
                self.get_logger().info(f'wrote {self.recorder.message_count} messages to '
                                       f'{self.recorder.path}')
            except (OSError, WriterError) as err:
                self.exit_code = 1
                self.recorder.abandon()
                self.get_logger().error(f'cannot close the bag {self.recorder.path}: {err}; '
                                        f'`cpg-walker bag-recover {self.recorder.path}` '
                                        'rebuilds what reached the disk')
        super().destroy_node()


def _spin_and_drain(node: BagRecorderNode) -> None:
    """Spin until SIGINT/SIGTERM or a cut; after a signal, go on taking what the
    subscriptions still hold (a recorder that lags, on a loaded machine, is seconds behind
    the walker) until nothing has arrived for DRAIN_QUIET_S, at most DRAIN_MAX_S."""
    executor = make_executor('events')
    executor.add_node(node)
    try:
        while running() and not node.stopped.done():
            executor.spin_once(timeout_sec=0.1)
        if node.stopped.done() or node.cut or not rclpy.ok():
            return
        deadline, count = time.monotonic() + DRAIN_MAX_S, node.recorder.message_count
        quiet_since = time.monotonic()
        while time.monotonic() - quiet_since < DRAIN_QUIET_S and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
            if node.recorder.message_count != count:
                count, quiet_since = node.recorder.message_count, time.monotonic()
    finally:
        executor.shutdown()


def main(args=None) -> int:
    """Run bag_recorder until SIGINT or SIGTERM; 1 on an unusable output or after the
    recording was cut by a write error (a full disk)."""
    made = []

    def factory() -> BagRecorderNode:
        made.append(BagRecorderNode())
        return made[0]

    code = run_node('bag_recorder', factory, (CpgWalkerError,), spin=_spin_and_drain,
                    args=args)
    return code or (made[0].exit_code if made else 0)


if __name__ == '__main__':
    raise SystemExit(main())
