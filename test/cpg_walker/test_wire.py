"""The hand-written CDR encoders and readers against two independent serializers: rosbags'
(strict, pure Python: byte for byte, its alignment padding is zero as ours) and rclpy's (the
middleware's own type support: message for message, as its padding bytes are left undefined)."""

import math
import struct

from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import get_typestore, Stores
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from cpg_walker.ros.wire import (ClockWire, JointStateReader, JointStateWire, OdometryReader,
                             OdometryWire, WireError, WrenchWire)

RNG = np.random.default_rng(20261212)
STORE = get_typestore(Stores.ROS2_JAZZY)


def random_stamp():
    return int(RNG.integers(0, 2 ** 31 - 1)) * 1_000_000_000 + int(RNG.integers(0, 10 ** 9))


def random_values(n):
    return [float(v) for v in RNG.normal(0.0, 10.0, n)]


def random_names(n):
    # lengths 1-12 so that the strings need every amount of alignment padding
    return [''.join(chr(97 + int(c)) for c in RNG.integers(0, 26, int(RNG.integers(1, 13))))
            for _ in range(n)]


def ros_joint_state(stamp_ns, names, position, velocity, effort, frame_id=''):
    msg = JointState(name=list(names), position=list(position), velocity=list(velocity),
                     effort=list(effort))
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    msg.header.frame_id = frame_id
    return msg


def rosbags_joint_state(stamp_ns, names, position, velocity, effort, frame_id=''):
    types = STORE.types
    sec, nanosec = divmod(stamp_ns, 1_000_000_000)
    header = types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec), frame_id=frame_id)
    msg = types['sensor_msgs/msg/JointState'](
        header=header, name=list(names), position=np.array(position, dtype=np.float64),
        velocity=np.array(velocity, dtype=np.float64), effort=np.array(effort, dtype=np.float64))
    return bytes(STORE.serialize_cdr(msg, 'sensor_msgs/msg/JointState'))


@pytest.mark.parametrize('trial', range(20))
def test_joint_state_bytes_equal_rclpys_for_random_names_lengths_and_values(trial):
    names = random_names(int(RNG.integers(1, 9)))
    counts = tuple(int(c) for c in RNG.integers(1, 14, 3))
    frame = random_names(1)[0] if trial % 2 else ''
    wire = JointStateWire(names, counts, frame_id=frame)
    for _ in range(3):   # the buffer is reused: earlier values must not leak
        stamp, values = random_stamp(), [random_values(c) for c in counts]
        data = wire.encode(stamp, *values)
        assert data == rosbags_joint_state(stamp, names, *values, frame)
        reference = ros_joint_state(stamp, names, *values, frame)
        assert deserialize_message(data, JointState) == reference
        assert len(data) == len(serialize_message(reference))


@pytest.mark.parametrize('counts', [(6, 0, 6), (0, 0, 0), (12, 0, 12), (4, 4, 0)])
def test_empty_arrays_give_the_wire_bytes_that_both_deserializers_read(counts):
    # rclpy's serialize_message pads an empty float64[] with 4 bytes; the wire (and rosbags)
    # does not: compare with rosbags, and read back with both.
    names = ['left_hip', 'left_knee', 'left_ankle', 'right_hip', 'right_knee', 'right_ankle']
    stamp, values = random_stamp(), [random_values(c) for c in counts]
    data = JointStateWire(names, counts).encode(stamp, *values)
    assert data == rosbags_joint_state(stamp, names, *values)
    back = deserialize_message(data, JointState)
    assert [list(back.position), list(back.velocity), list(back.effort)] == values
    strict = STORE.deserialize_cdr(data, 'sensor_msgs/msg/JointState')
    assert [list(strict.position), list(strict.velocity), list(strict.effort)] == values
    assert strict.header.stamp.sec * 1_000_000_000 + strict.header.stamp.nanosec == stamp


def test_odometry_wrench_and_clock_bytes_equal_rclpys():
    odom_wire, wrench_wire = OdometryWire('world', 'hip'), WrenchWire('world')
    for _ in range(10):
        stamp = random_stamp()
        sec, nanosec = divmod(stamp, 1_000_000_000)
        x, y, z, qx, qy, qz, qw, vx, vy, vz, wx, wy, wz = random_values(13)
        msg = Odometry(child_frame_id='hip')
        msg.header.frame_id = 'world'
        msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
        p, o = msg.pose.pose.position, msg.pose.pose.orientation
        p.x, p.y, p.z, o.x, o.y, o.z, o.w = x, y, z, qx, qy, qz, qw
        lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
        lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = vx, vy, vz, wx, wy, wz
        data = odom_wire.encode(stamp, (x, y, z), (qx, qy, qz, qw), (vx, vy, vz), (wx, wy, wz))
        assert deserialize_message(data, Odometry) == msg
        assert data == bytes(STORE.serialize_cdr(STORE.deserialize_cdr(
            bytes(serialize_message(msg)), 'nav_msgs/msg/Odometry'), 'nav_msgs/msg/Odometry'))
        wrench = WrenchStamped()
        wrench.header.frame_id = 'world'
        wrench.header.stamp.sec, wrench.header.stamp.nanosec = sec, nanosec
        f, t = wrench.wrench.force, wrench.wrench.torque
        f.x, f.y, f.z, t.x, t.y, t.z = x, y, z, wx, wy, wz
        data = wrench_wire.encode(stamp, (x, y, z), (wx, wy, wz))
        assert deserialize_message(data, WrenchStamped) == wrench
        assert len(data) == len(serialize_message(wrench))
        clock = Clock()
        clock.clock.sec, clock.clock.nanosec = sec, nanosec
        assert ClockWire.encode(stamp) == bytes(serialize_message(clock))


def test_reader_values_equal_rclpys_deserializer_across_changing_layouts():
    reader = JointStateReader()
    for trial in range(40):
        # runs of one layout, then another: the cached layout must follow
        if trial % 5 == 0:
            names = random_names(int(RNG.integers(0, 9)))
            counts = [int(c) for c in RNG.integers(0, 10, 3)]
        stamp, values = random_stamp(), [random_values(c) for c in counts]
        data = rosbags_joint_state(stamp, names, *values)
        got = reader.read(data)
        ref = deserialize_message(data, JointState)
        assert got.stamp_ns == ref.header.stamp.sec * 1_000_000_000 + ref.header.stamp.nanosec
        assert list(got.name) == list(ref.name)
        assert [list(got.position), list(got.velocity), list(got.effort)] == [
            list(ref.position), list(ref.velocity), list(ref.effort)]


def test_same_length_other_names_are_not_read_with_the_cached_layout():
    reader = JointStateReader()
    a = JointStateWire(['left_hip', 'right_hip'], (2, 2, 2)).encode(5, [1, 2], [3, 4], [5, 6])
    b = JointStateWire(['right_hip', 'left_hip'], (2, 2, 2)).encode(6, [7, 8], [9, 10],
                                                                     [11, 12])
    assert len(a) == len(b)
    assert reader.read(a).name == ('left_hip', 'right_hip')
    got = reader.read(b)
    assert (got.name, got.position, got.stamp_ns) == (('right_hip', 'left_hip'), (7.0, 8.0), 6)


def test_odometry_reader_and_non_finite_values_pass_through_unchanged():
    reader, wire = OdometryReader(), OdometryWire()
    stamp = random_stamp()
    data = wire.encode(stamp, (1.0, math.nan, 0.0), (0.0, 0.0, 0.5, math.inf), (2.0, 0.0, 0.0),
                       (0.0, 0.0, -3.0))
    got = reader.read(data)
    assert got.stamp_ns == stamp and got.twist == (2.0, 0.0, 0.0, 0.0, 0.0, -3.0)
    assert got.pose[0] == 1.0 and math.isnan(got.pose[1]) and got.pose[6] == math.inf
    ref = deserialize_message(data, Odometry)
    assert ref.pose.pose.orientation.z == 0.5 and ref.twist.twist.angular.z == -3.0


def test_malformed_bytes_raise_wire_error():
    reader = JointStateReader()
    good = JointStateWire(['a', 'b'], (2, 0, 2)).encode(1, [1, 2], [], [3, 4])
    reader.read(good)
    for bad in (good[:-3], good[:10], b'\x01\x00\x00\x00' + good[4:], good + b'\0' * 8,
                good[:12] + struct.pack('<I', 10 ** 6) + good[16:]):
        with pytest.raises(WireError):
            reader.read(bad)
    with pytest.raises(WireError):
        OdometryReader().read(good)
    with pytest.raises(WireError):
        JointStateWire(['a'], (1, 0, 1)).encode(1, [1.0, 2.0], [], [1.0])
    with pytest.raises(WireError):
        ClockWire.encode(-1)
