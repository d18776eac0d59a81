"""bag_replay: publishes a bag's messages, bytes unchanged, in sim-time order with clock."""

from __future__ import annotations

import tempfile
import threading
import time
from pathlib import Path

from builtin_interfaces.msg import Time
import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rosbags.highlevel import AnyReader
from rosgraph_msgs.msg import Clock

from cpg_walker.ros import node_main
from cpg_walker.nodes.bag_recorder_node import message_class
from cpg_walker.bags.io import open_for_reading
from cpg_walker.common.errors import CpgWalkerError
from cpg_walker.ros.node_parameters import declare_checked
from cpg_walker.common.parameters import Param

__all__ = ['BagReplayNode', 'main']


#: The node's parameters (cpg_walker.common.parameters checks them all at start).
PARAMS = (
    Param('bag', '', 'bag directory', kind='str', nonempty=True),
    Param('rate', 1.0, 'playback speed relative to sim time; <= 0 plays as fast as possible',
          low=-1e6, high=1e6),
    Param('start_delay', 1.0, 'wall time to wait before playing, so subscribers connect',
          low=0.0, high=3600.0, unit='s'),
    Param('queue_depth', 2000, 'reliable KEEP_LAST depth per publisher (messages)', kind='int',
          low=1, high=1_000_000),
    Param('topics', [''], 'relative names of the topics to replay; empty: every topic',
          kind='str_list'),
)


class BagReplayNode(Node):
    """Replays one bag at a chosen rate; publishes clock from the bag (or from its stamps)."""

    def __init__(self) -> None:
        super().__init__('bag_replay')
        settings = declare_checked(self, PARAMS)
        bag = settings['bag']
        self._rate = settings['rate']
        self._delay = settings['start_delay']
        self._workdir = tempfile.TemporaryDirectory()
        path = open_for_reading(bag, Path(self._workdir.name), self.get_logger().info)
        self._reader = AnyReader([path])
        self._reader.open()
        qos = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                         depth=settings['queue_depth'],
                         durability=DurabilityPolicy.VOLATILE)
        self._topic_publishers = {}
        wanted = {t.strip('/') for t in settings['topics'] if t.strip('/')}
        for conn in self._reader.connections:
            if wanted and conn.topic.strip('/') not in wanted:
                continue
            try:
                cls = message_class(conn.msgtype)
            except (ImportError, AttributeError, ValueError):
                self.get_logger().warning(f'skipping {conn.topic}: no class for {conn.msgtype}')
                continue
            self._topic_publishers[conn.id] = self.create_publisher(
                cls, conn.topic.lstrip('/'), qos)
        self._has_clock = any(c.topic.rstrip('/').endswith('clock') and
                              c.msgtype == 'rosgraph_msgs/msg/Clock'
                              for c in self._reader.connections if c.id in self._topic_publishers)
        self._clock_pub = None if self._has_clock else self.create_publisher(Clock, 'clock', qos)
        self.published = 0
        self.done = threading.Event()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._play, daemon=True)
        self._thread.start()

    def _publish_clock(self, stamp_ns: int) -> None:
        time_msg = Time(sec=stamp_ns // 1_000_000_000, nanosec=stamp_ns % 1_000_000_000)
        self._clock_pub.publish(serialize_message(Clock(clock=time_msg)))

    def _play(self) -> None:
        try:
            if self._stop.wait(self._delay):
                return
            start_wall, start_bag, last_clock = time.monotonic(), None, None
            conns = [c for c in self._reader.connections if c.id in self._topic_publishers]
            for conn, stamp, raw in self._reader.messages(connections=conns):
                if self._stop.is_set():
                    return
                start_bag = stamp if start_bag is None else start_bag
                if self._rate > 0.0:
                    delay = start_wall + (stamp - start_bag) * 1e-9 / self._rate - time.monotonic()
                    if delay > 0.0:
                        time.sleep(delay)
                if self._clock_pub is not None and stamp != last_clock:
                    self._publish_clock(stamp)
                    last_clock = stamp
                self._topic_publishers[conn.id].publish(bytes(raw))
                self.published += 1
        finally:
            self.done.set()

    def destroy_node(self) -> None:
        """Stop playing, close the bag, then the node."""
        self._stop.set()
        self._thread.join(timeout=2.0)
        self._reader.close()
        self._workdir.cleanup()
        super().destroy_node()


def _spin(node: BagReplayNode) -> None:
    """Play until the bag is done (or SIGINT/SIGTERM), then give reliable subscribers time
    to take the last messages before the node goes."""
    while node_main.running() and not node.done.is_set():
        rclpy.spin_once(node, timeout_sec=0.1)
    linger_end = time.monotonic() + 1.0
    while node_main.running() and time.monotonic() < linger_end:
        rclpy.spin_once(node, timeout_sec=0.1)
    node.get_logger().info(f'published {node.published} messages')


def main(args=None) -> int:
    """Replay the bag once, then exit (or stop early on SIGINT or SIGTERM)."""
    return node_main.run_node('bag_replay', BagReplayNode, (CpgWalkerError,), spin=_spin,
                              args=args)


if __name__ == '__main__':
    raise SystemExit(main())
