"""Vectorised decoding of the few CDR fields the analysis needs (JointState, Odometry)."""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ['Layout', 'decode_batch', 'joint_state_layout', 'odometry_layout']

_U32 = struct.Struct('<I')


@dataclass(frozen=True)
class Layout:
    """Byte layout of one serialized message.

    Attributes:
        length: Total length in bytes, encapsulation header included.
        structural: (start, stop) byte ranges that fix the layout (string lengths and contents,
            sequence counts); two messages of equal length and equal structural bytes share it.
        arrays: Field name -> (byte offset, number of float64 values).
        names: JointState names (empty for other types).
    """

    length: int
    structural: tuple[tuple[int, int], ...]
    arrays: dict[str, tuple[int, int]]
    names: tuple[str, ...] = ()


def _align(pos: int, size: int) -> int:
    """Align a byte offset (counted from the start of the buffer) to size in CDR terms."""
    rel = pos - 4
    return 4 + (rel + size - 1) // size * size


def _string(data: bytes, pos: int) -> tuple[str, int]:
    pos = _align(pos, 4)
    (size,) = _U32.unpack_from(data, pos)
    if size == 0 or pos + 4 + size > len(data):
        raise ValueError(f'bad CDR string at byte {pos}')
    return data[pos + 4:pos + 3 + size].decode(), pos + 4 + size


def _doubles(data: bytes, pos: int, count: int) -> tuple[int, int]:
    start = _align(pos, 8) if count else pos
    end = start + 8 * count
    if end > len(data):
        raise ValueError(f'CDR float64 array at byte {start} runs past the end')
    return start, end


def _check_little_endian(data: bytes) -> None:
    if len(data) < 12 or data[0] != 0 or data[1] != 1:
        raise ValueError('not a little-endian CDR message')


def joint_state_layout(data: bytes) -> Layout:
    """Layout of a serialized sensor_msgs/JointState.

    Raises:
        ValueError: The bytes are not a well-formed little-endian JointState.
    """
    _check_little_endian(data)
    _, pos = _string(data, 12)
    pos = _align(pos, 4)
    (n_names,) = _U32.unpack_from(data, pos)
    pos += 4
    names = []
    for _ in range(n_names):
        name, pos = _string(data, pos)
        names.append(name)
    structural = [(12, pos)]
    arrays = {}
    for field in ('position', 'velocity', 'effort'):
        pos = _align(pos, 4)
        (count,) = _U32.unpack_from(data, pos)
        structural.append((pos, pos + 4))
        start, pos = _doubles(data, pos + 4, count)
        arrays[field] = (start, count)
    if pos != len(data):
        raise ValueError(f'JointState of {len(data)} bytes ends at byte {pos}')
    return Layout(len(data), tuple(structural), arrays, tuple(names))


def odometry_layout(data: bytes) -> Layout:
    """Layout of a serialized nav_msgs/Odometry: 'pose' (x y z qx qy qz qw), 'twist' (6).

    Raises:
        ValueError: The bytes are not a well-formed little-endian Odometry.
    """
    _check_little_endian(data)
    _, pos = _string(data, 12)
    _, pos = _string(data, pos)
    start, end = _doubles(data, pos, 85)
    if end != len(data):
        raise ValueError(f'Odometry of {len(data)} bytes ends at byte {end}')
    return Layout(len(data), ((12, pos),), {'pose': (start, 7), 'twist': (start + 43 * 8, 6)})


def _gather(rows: np.ndarray, layout: Layout) -> dict[str, np.ndarray]:
    sec = rows[:, 4:8].copy().view('<i4')[:, 0].astype(np.int64)
    nanosec = rows[:, 8:12].copy().view('<u4')[:, 0].astype(np.int64)
    out = {'stamp': sec * 1_000_000_000 + nanosec}
    for name, (offset, count) in layout.arrays.items():
        out[name] = rows[:, offset:offset + 8 * count].copy().view('<f8')
    return out


def decode_batch(
    messages: Sequence[bytes],
    layout_of: Callable[[bytes], Layout],
    max_layouts: int = 16,
) -> tuple[list[Layout], list[np.ndarray], list[dict[str, np.ndarray]]]:
    """Decode many messages of one type by grouping those that share a byte layout.

    Args:
        messages: Serialized messages.
        layout_of: joint_state_layout or odometry_layout.
        max_layouts: Distinct layouts accepted before giving up.

    Returns:
        For each layout found: the layout, the indices of its messages in input order, and the
        decoded fields ('stamp' in integer nanoseconds, each array as (n, count) float64).

    Raises:
        ValueError: A message is malformed, or there are more than max_layouts layouts.
    """
    lengths = np.fromiter((len(m) for m in messages), dtype=np.int64, count=len(messages))
    pending = np.ones(len(messages), dtype=bool)
    layouts, indices, fields = [], [], []
    while pending.any():
        if len(layouts) == max_layouts:
            raise ValueError(f'more than {max_layouts} message layouts on one topic')
        first = int(np.argmax(pending))
        layout = layout_of(messages[first])
        same = np.flatnonzero(pending & (lengths == layout.length))
        rows = np.frombuffer(b''.join([messages[i] for i in same]), dtype=np.uint8)
        rows = rows.reshape(len(same), layout.length)
        match = np.ones(len(same), dtype=bool)
        for start, stop in layout.structural:
            match &= (rows[:, start:stop] == rows[0, start:stop]).all(axis=1)
        pending[same[match]] = False
        layouts.append(layout)
        indices.append(same[match])
        fields.append(_gather(rows[match], layout))
    return layouts, indices, fields
