"""CDR bytes of the 500 Hz messages, written and read without rclpy's message objects.

At every control period walker_sim publishes odom, foot_contacts, joint_states, /clock and two
wrenches, and cpg_controller answers with joint_commands and cpg/state. Built as rclpy message
objects, each costs ~10-45 us of Python per message to fill, convert and (on the reader's
side) rebuild (`benchmarks/bench_wire.py`); these encoders write the same bytes the middleware
puts on the wire (XCDR1, little endian, as Fast DDS serializes for ROS 2) into a prebuilt
buffer, and the decoders read the values of a raw subscription's bytes in place.

Layout rules (OMG XCDR1 with a 4-byte encapsulation header `00 01 00 00`): a primitive is
aligned to its size counted from the end of that header; a string is a uint32 length that
counts its terminating NUL, then the bytes and the NUL; a sequence is a uint32 count, then its
elements (an empty float64 sequence has no padding after its count: the wire bytes of
rmw_fastrtps, which rosbags reads strictly; rclpy's own serialize_message adds four).

Decoding is strict where it is fast: a message whose structure (frame id, names, counts)
equals the last one decoded on that topic is read at the known offsets; any other message is
parsed from scratch (`cpg_walker.analysis.cdr`), and bytes that do not parse as the type raise
WireError, so that a node can fall back to rclpy's deserializer or reject the message.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from dataclasses import dataclass

from cpg_walker.analysis.cdr import joint_state_layout, Layout, odometry_layout

__all__ = ['ClockWire', 'JointStateReader', 'JointStateWire', 'OdometryReader',
           'OdometryWire', 'WireError', 'WireJointState', 'WireOdometry', 'WrenchWire',
           'stamp_from_cdr']

HEADER = b'\x00\x01\x00\x00'   # CDR_LE encapsulation
_STAMP = struct.Struct('<iI')
_U32 = struct.Struct('<I')
_NS = 1_000_000_000


class WireError(ValueError):
    """Bytes that are not a well-formed little-endian CDR message of the expected type."""


def _align(size: int, alignment: int) -> int:
    """size (bytes after the encapsulation header) rounded up to alignment."""
    return (size + alignment - 1) // alignment * alignment


class _Writer:
    """Appends CDR fields to a body (the bytes after the encapsulation header)."""

    def __init__(self) -> None:
        self.body = bytearray()

    def pad(self, alignment: int) -> None:
        self.body += bytes(_align(len(self.body), alignment) - len(self.body))

    def u32(self, value: int) -> None:
        self.pad(4)
        self.body += _U32.pack(value)

    def string(self, text: str) -> None:
        data = text.encode() + b'\0'
        self.u32(len(data))
        self.body += data

    def doubles(self, count: int) -> int:
        """Room for count float64 (zeros); returns their offset in the whole message."""
        if count:
            self.pad(8)
        offset = len(HEADER) + len(self.body)
        self.body += bytes(8 * count)
        return offset

    def header(self, frame_id: str) -> None:
        self.body += bytes(8)   # stamp: int32 sec, uint32 nanosec
        self.string(frame_id)

    def message(self) -> bytearray:
        return bytearray(HEADER) + self.body


def _check_stamp(stamp_ns: int) -> tuple[int, int]:
    sec, nanosec = divmod(int(stamp_ns), _NS)
    if not 0 <= sec < 2 ** 31:
        raise WireError(f'stamp {stamp_ns} ns does not fit builtin_interfaces/Time')
    return sec, nanosec


class JointStateWire:
    """sensor_msgs/JointState of fixed names and array lengths, as CDR bytes.

    Attributes:
        names: the joint names, in message order.
        counts: (position, velocity, effort) lengths; 0 leaves a field empty.
    """

    def __init__(self, names: Sequence[str], counts: tuple[int, int, int],
                 frame_id: str = '') -> None:
        self.names = tuple(names)
        self.counts = tuple(int(c) for c in counts)
        w = _Writer()
        w.header(frame_id)
        w.u32(len(self.names))
        for name in self.names:
            w.string(name)
        self._fields = []
        for count in self.counts:
            w.u32(count)
            self._fields.append((w.doubles(count), struct.Struct(f'<{count}d'), count))
        self._buffer = w.message()

    def encode(self, stamp_ns: int, position: Sequence[float] = (),
               velocity: Sequence[float] = (), effort: Sequence[float] = ()) -> bytes:
        """The message stamped stamp_ns (integer ns) with these values.

        Raises:
            WireError: a field's length differs from its count, or the stamp is out of range.
        """
        buf = self._buffer
        _STAMP.pack_into(buf, 4, *_check_stamp(stamp_ns))
        for (offset, packer, count), values in zip(self._fields, (position, velocity, effort)):
            if len(values) != count:
                raise WireError(f'{len(values)} values for a field of {count}')
            if count:
                packer.pack_into(buf, offset, *values)
        return bytes(buf)


class OdometryWire:
    """nav_msgs/Odometry of a planar body, zero covariances, as CDR bytes."""

    def __init__(self, frame_id: str = 'world', child_frame_id: str = 'hip') -> None:
        w = _Writer()
        w.header(frame_id)
        w.string(child_frame_id)
        self._offset = w.doubles(7 + 36 + 6 + 36)
        self._twist = self._offset + 8 * (7 + 36)
        self._pose_packer, self._twist_packer = struct.Struct('<7d'), struct.Struct('<6d')
        self._buffer = w.message()

    def encode(self, stamp_ns: int, position: Sequence[float], orientation: Sequence[float],
               linear: Sequence[float], angular: Sequence[float]) -> bytes:
        """The message with pose (x, y, z), (qx, qy, qz, qw) and twist (vx, vy, vz),
        (wx, wy, wz); m, m/s, rad/s."""
        buf = self._buffer
        _STAMP.pack_into(buf, 4, *_check_stamp(stamp_ns))
        self._pose_packer.pack_into(buf, self._offset, *position, *orientation)
        self._twist_packer.pack_into(buf, self._twist, *linear, *angular)
        return bytes(buf)


class WrenchWire:
    """geometry_msgs/WrenchStamped as CDR bytes."""

    def __init__(self, frame_id: str = 'world') -> None:
        w = _Writer()
        w.header(frame_id)
        self._offset = w.doubles(6)
        self._packer = struct.Struct('<6d')
        self._buffer = w.message()

    def encode(self, stamp_ns: int, force: Sequence[float], torque: Sequence[float]) -> bytes:
        """The message with force (x, y, z) N and torque (x, y, z) N m."""
        buf = self._buffer
        _STAMP.pack_into(buf, 4, *_check_stamp(stamp_ns))
        self._packer.pack_into(buf, self._offset, *force, *torque)
        return bytes(buf)


class ClockWire:
    """rosgraph_msgs/Clock as CDR bytes."""

    @staticmethod
    def encode(stamp_ns: int) -> bytes:
        return HEADER + _STAMP.pack(*_check_stamp(stamp_ns))


@dataclass(frozen=True)
class WireJointState:
    """The values of one JointState: stamp (integer ns), names and the three arrays."""

    stamp_ns: int
    name: tuple[str, ...]
    position: tuple[float, ...]
    velocity: tuple[float, ...]
    effort: tuple[float, ...]


@dataclass(frozen=True)
class WireOdometry:
    """The values of one Odometry: stamp (integer ns), pose (x, y, z, qx, qy, qz, qw) and
    twist (vx, vy, vz, wx, wy, wz)."""

    stamp_ns: int
    pose: tuple[float, ...]
    twist: tuple[float, ...]


class _CachedLayout:
    """The layout of the last message read, reused while the structure stays the same."""

    def __init__(self, layout_of) -> None:
        self._layout_of = layout_of
        self._layout: Layout | None = None
        self._reference = b''
        self._unpackers: dict[str, tuple[int, struct.Struct]] = {}

    def layout(self, data: bytes) -> Layout:
        if len(data) < 12 or data[:2] != HEADER[:2]:
            raise WireError('not a little-endian CDR message')
        layout = self._layout
        if layout is not None and len(data) == layout.length and all(
                data[a:b] == self._reference[a:b] for a, b in layout.structural):
            return layout
        try:
            layout = self._layout_of(data)
        except (ValueError, struct.error, UnicodeDecodeError) as err:
            raise WireError(str(err)) from None
        self._layout, self._reference = layout, bytes(data)
        self._unpackers = {field: (offset, struct.Struct(f'<{count}d'))
                           for field, (offset, count) in layout.arrays.items()}
        return layout

    def values(self, data: bytes, field: str) -> tuple[float, ...]:
        offset, unpacker = self._unpackers[field]
        return unpacker.unpack_from(data, offset)


def stamp_from_cdr(data: bytes | memoryview) -> int | None:
    """The leading time stamp (header.stamp, or Clock.clock) of a little-endian CDR message.

    Returns:
        The stamp in integer nanoseconds, or None when the bytes are too short or big-endian.
    """
    if len(data) < 12 or data[1] != 1:
        return None
    sec, nanosec = _STAMP.unpack_from(data, 4)
    return sec * _NS + nanosec


class JointStateReader:
    """Reads sensor_msgs/JointState bytes (one reader per topic: it keeps that topic's layout)."""

    def __init__(self) -> None:
        self._cache = _CachedLayout(joint_state_layout)

    def read(self, data: bytes) -> WireJointState:
        """The message's values.

        Raises:
            WireError: the bytes are not a well-formed JointState.
        """
        layout = self._cache.layout(data)
        v = self._cache.values
        return WireJointState(stamp_from_cdr(data), layout.names, v(data, 'position'),
                              v(data, 'velocity'), v(data, 'effort'))


class OdometryReader:
    """Reads nav_msgs/Odometry bytes."""

    def __init__(self) -> None:
        self._cache = _CachedLayout(odometry_layout)

    def read(self, data: bytes) -> WireOdometry:
        """The message's values.

        Raises:
            WireError: the bytes are not a well-formed Odometry.
        """
        self._cache.layout(data)
        v = self._cache.values
        return WireOdometry(stamp_from_cdr(data), v(data, 'pose'), v(data, 'twist'))
