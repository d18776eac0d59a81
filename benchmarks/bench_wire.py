"""Benchmark: one control period's messages as rclpy message objects and as cpg_walker.ros.wire.

For each 500 Hz message, microseconds to fill and serialize it (what a publish converts)
and to deserialize it (what a subscription rebuilds), with rclpy's message classes and with
the prebuilt CDR encoders and in-place readers the nodes use.

    python benchmarks/bench_wire.py [--repeat 20000]
"""

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from nav_msgs.msg import Odometry  # noqa: E402
from rclpy.serialization import deserialize_message, serialize_message  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from cpg_walker.ros.wire import (JointStateReader, JointStateWire, OdometryReader,  # noqa: E402
                             OdometryWire)

JOINTS = ['left_hip', 'left_knee', 'left_ankle', 'right_hip', 'right_knee', 'right_ankle']


def per_call(fn, repeat):
    fn()
    start = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - start) / repeat * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--repeat', type=int, default=20000)
    n = ap.parse_args().repeat
    values = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6]

    def joint_msg():
        msg = JointState(name=list(JOINTS))
        msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345678
        msg.position, msg.velocity, msg.effort = list(values), list(values), list(values)
        return serialize_message(msg)

    def odom_msg():
        msg = Odometry(child_frame_id='hip')
        msg.header.frame_id = 'world'
        msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345678
        p, o = msg.pose.pose.position, msg.pose.pose.orientation
        p.x, p.y, o.z, o.w = 1.0, 0.8, 0.1, 0.99
        msg.twist.twist.linear.x, msg.twist.twist.angular.z = 0.6, -0.2
        return serialize_message(msg)

    joint_wire, odom_wire = JointStateWire(JOINTS, (6, 6, 6)), OdometryWire()
    joint_bytes, odom_bytes = joint_msg(), odom_msg()
    joint_reader, odom_reader = JointStateReader(), OdometryReader()
    rows = [
        ('JointState (6 joints) fill + serialize', per_call(joint_msg, n),
         per_call(lambda: joint_wire.encode(12_000_345_678, values, values, values), n)),
        ('JointState deserialize', per_call(lambda: deserialize_message(joint_bytes,
                                                                        JointState), n),
         per_call(lambda: joint_reader.read(joint_bytes), n)),
        ('Odometry fill + serialize', per_call(odom_msg, n),
         per_call(lambda: odom_wire.encode(12_000_345_678, (1.0, 0.8, 0.0),
                                           (0.0, 0.0, 0.1, 0.99), (0.6, 0.0, 0.0),
                                           (0.0, 0.0, -0.2)), n)),
        ('Odometry deserialize', per_call(lambda: deserialize_message(odom_bytes, Odometry),
                                          n),
         per_call(lambda: odom_reader.read(odom_bytes), n)),
    ]
    print(f'{"us per message":40s} {"rclpy":>8s} {"wire":>8s}')
    for name, ros, wire in rows:
        print(f'{name:40s} {ros:8.1f} {wire:8.1f}')


if __name__ == '__main__':
    main()
