"""cpg_walker.ros.info_subscription: each sample with its publisher's GID, under both executors."""

import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
import rclpy.serialization
from std_msgs.msg import Float64

from cpg_walker.ros.info_subscription import destroy_info_subscriptions, InfoSubscription
from cpg_walker.ros.pairing import gid_text


@pytest.mark.parametrize('kind', ['events', 'single_threaded'])
@pytest.mark.parametrize('raw', [True, False])
def test_every_sample_comes_with_the_gid_the_graph_gives_its_publisher(ros_env, kind, raw):
    context = rclpy.Context()
    rclpy.init(context=context)
    nodes = []
    try:
        node = rclpy.create_node('info_reader', context=context)
        other = rclpy.create_node('info_writer', context=context)
        nodes += [node, other]
        got = []
        InfoSubscription(node, Float64, 'numbers', 100, lambda m, i: got.append((m, i)),
                         raw=raw)
        first = node.create_publisher(Float64, 'numbers', 100)
        second = other.create_publisher(Float64, 'numbers', 100)
        executor = EventsExecutor(context=context) if kind == 'events' else \
            SingleThreadedExecutor(context=context)
        executor.add_node(node)
        deadline = time.monotonic() + 10.0
        while first.get_subscription_count() == 0 or second.get_subscription_count() == 0:
            assert time.monotonic() < deadline
            executor.spin_once(timeout_sec=0.05)
        for i in range(50):
            first.publish(Float64(data=float(i)))
            second.publish(Float64(data=-float(i)))
        deadline = time.monotonic() + 10.0
        while len(got) < 100:
            assert time.monotonic() < deadline, len(got)
            executor.spin_once(timeout_sec=0.05)
        graph = {info.node_name: gid_text(info.endpoint_gid)
                 for info in node.get_publishers_info_by_topic('/numbers')}
        by_gid = {}
        for message, info in got:
            value = message if not raw else rclpy.serialization.deserialize_message(
                message, Float64)
            by_gid.setdefault(info['publisher_gid'].hex(), []).append(value.data)
        assert by_gid[graph['info_reader']] == [float(i) for i in range(50)]
        assert by_gid[graph['info_writer']] == [-float(i) for i in range(50)]
        assert [i['publication_sequence_number'] for m, i in got
                if i['publisher_gid'].hex() == graph['info_writer']] == list(range(1, 51))
        executor.shutdown()
    finally:
        # Destroyed, not only shut down: a participant left to expire stays on the graph of
        # the later tests of this process (the namespaces test lists every topic name).
        for made in nodes:
            destroy_info_subscriptions(made)
            made.destroy_node()
        rclpy.try_shutdown(context=context)
