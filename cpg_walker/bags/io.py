"""Crash-safe rosbag2 writing, checks on bag paths, and opening bags for reading."""

from __future__ import annotations

import os
import sqlite3
import time
from collections.abc import Callable, Iterable
from pathlib import Path

from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
from rosbags.typesys import Stores, get_typestore

from cpg_walker.common.errors import (
    BagPathError,
    BagWriteError,
    EmptyBagError,
)
from cpg_walker.bags.storage import check_output_path, find_storage_file, is_complete
from cpg_walker.bags.storage import metadata_problem
from cpg_walker.bags.recovery import recover
from cpg_walker.ros.wire import stamp_from_cdr  # noqa: F401 - part of this module's API

__all__ = [
    'FLUSH_PERIOD_S',
    'STORAGES',
    'TOPIC_TYPES',
    'BagRecorder',
    'check_output_path',
    'find_storage_file',
    'is_complete',
    'open_for_reading',
    'stamp_from_cdr',
]

#: Topics of the README's topic table (relative names) and their message types.
TOPIC_TYPES: dict[str, str] = {
    'clock': 'rosgraph_msgs/msg/Clock',
    'joint_states': 'sensor_msgs/msg/JointState',
    'odom': 'nav_msgs/msg/Odometry',
    'foot_contacts': 'sensor_msgs/msg/JointState',
    'left_foot/wrench': 'geometry_msgs/msg/WrenchStamped',
    'right_foot/wrench': 'geometry_msgs/msg/WrenchStamped',
    'gait_events': 'diagnostic_msgs/msg/DiagnosticArray',
    'markers': 'visualization_msgs/msg/MarkerArray',
    'joint_commands': 'sensor_msgs/msg/JointState',
    'cpg/state': 'sensor_msgs/msg/JointState',
    'cpg/drive': 'sensor_msgs/msg/JointState',
    'gait/desired_speed': 'std_msgs/msg/Float64',
    'gait/desired_step_frequency': 'std_msgs/msg/Float64',
    'gait/step_metrics': 'sensor_msgs/msg/JointState',
    'diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
}

#: Types whose first serialized field is a builtin_interfaces/Time (directly or in a Header).
STAMP_FIRST_TYPES = frozenset({
    'rosgraph_msgs/msg/Clock',
    'sensor_msgs/msg/JointState',
    'nav_msgs/msg/Odometry',
    'geometry_msgs/msg/WrenchStamped',
    'diagnostic_msgs/msg/DiagnosticArray',
    'std_msgs/msg/Header',
})

STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}

#: Wall-clock period (s) between flushes of the bag to disk; at most this much is lost on a kill.
FLUSH_PERIOD_S = 0.5

class BagRecorder:
    """A rosbag2 writer (version 9) that keeps everything older than FLUSH_PERIOD_S on disk.

    rosbags' MCAP writer holds the current chunk (up to 1 MiB) in memory and writes the summary
    only at close; a killed writer leaves a file with nothing in it. This class closes the chunk,
    flushes and fsyncs at least every flush_period_s of wall time (sqlite3: commits), so a
    killed recording loses at most that much; bags.recover rebuilds the rest of the bag.
    """

    def __init__(
        self,
        path: Path | str,
        storage: str = 'mcap',
        flush_period_s: float = FLUSH_PERIOD_S,
        monotonic: Callable[[], float] = time.monotonic,
    ) -> None:
        """Create the bag directory and its storage file.

        Args:
            path: New bag directory.
            storage: 'mcap' (default) or 'sqlite3'.
            flush_period_s: Longest wall time (s) between flushes; > 0.
            monotonic: Wall clock in seconds (injectable for tests).

        Raises:
            BagExistsError: path exists.
            BagPathError: path cannot be created, or storage or flush_period_s is invalid.
        """
        if storage not in STORAGES:
            raise BagPathError(f'storage {storage!r} is not one of {sorted(STORAGES)}')
        if not flush_period_s > 0.0:
            raise BagPathError(f'flush_period_s must be > 0 s, got {flush_period_s!r}')
        self.path = check_output_path(path)
        self.storage = storage
        self._typestore = get_typestore(Stores.ROS2_JAZZY)
        self._writer = Writer(self.path, version=9, storage_plugin=STORAGES[storage])
        try:
            self._writer.open()
        except (WriterError, OSError) as err:
            raise BagPathError(f'output {str(self.path)!r}: {err}') from err
        self._connections: dict[str, object] = {}
        self._flush_period_s = flush_period_s
        self._monotonic = monotonic
        self._last_flush = monotonic()
        self.message_count = 0
        self.abandoned = False
        self.flush()

    @property
    def topics(self) -> dict[str, str]:
        """Topics added so far and their types."""
        return {name: conn.msgtype for name, conn in self._connections.items()}

    def add_topic(self, topic: str, msgtype: str, qos_profiles: Iterable = ()) -> None:
        """Add a topic (fully qualified name) with a standard message type.

        Raises:
            BagPathError: The type is unknown to the ROS 2 Jazzy type store.
        """
        if topic in self._connections:
            return
        if msgtype not in self._typestore.types:
            raise BagPathError(f'topic {topic!r}: message type {msgtype!r} is not a standard type')
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=self._typestore, offered_qos_profiles=list(qos_profiles))

    def write(self, topic: str, stamp_ns: int, data: bytes | memoryview) -> None:
        """Write serialized bytes unchanged, stamped stamp_ns (integer nanoseconds).

        Raises:
            BagWriteError: the storage could not be written (full disk, I/O error).
        """
        try:
            self._writer.write(self._connections[topic], int(stamp_ns), data)
        except (OSError, sqlite3.Error) as err:
            raise self._write_error(err) from err
        self.message_count += 1
        if self._monotonic() - self._last_flush >= self._flush_period_s:
            self.flush()

    def _write_error(self, err: Exception) -> BagWriteError:
        text = getattr(err, 'strerror', None) or str(err) or type(err).__name__
        return BagWriteError(f'cannot write to {str(self.path)!r}: {text}')

    def flush(self) -> None:
        """Put every message written so far on disk (MCAP: close the chunk, flush, fsync).

        Raises:
            BagWriteError: the storage could not be written (full disk, I/O error).
        """
        try:
            self._flush()
        except (OSError, sqlite3.Error) as err:
            raise self._write_error(err) from err

    def _flush(self) -> None:
        storage = self._writer.storage
        if storage is None:
            return
        if self.storage == 'mcap':
            # rosbags keeps the pending chunk in memory; closing it early is the only way to
            # get its messages into the file before close().
            if storage.chunk.bio.tell():
                storage.close_chunk()
            storage.bio.flush()
            os.fsync(storage.bio.fileno())
        else:
            storage.conn.commit()
        self._last_flush = self._monotonic()

    def close(self) -> None:
        """Write the summary, footer and metadata.yaml (nothing after abandon)."""
        if self._writer.storage is not None and not self.abandoned:
            self._writer.close()

    def abandon(self) -> bool:
        """After a write error: close the bag if that still works, else leave the storage
        file as it is (what reached the disk, up to the last whole record, is what
        `cpg-walker bag-recover` rebuilds) and remove a metadata.yaml that may be partial.

        Returns:
            Whether the bag could still be closed properly.
        """
        if self.abandoned:
            return False
        self.abandoned = True
        try:
            if self._writer.storage is not None:
                self._writer.close()
            return True
        except (OSError, sqlite3.Error, WriterError, ValueError):
            try:
                (self.path / 'metadata.yaml').unlink(missing_ok=True)
            except OSError:
                pass
            return False


def open_for_reading(path: Path | str, workdir: Path, log: Callable[[str], None]) -> Path:
    """Return a readable bag directory for path, recovering a truncated bag into workdir.

    The original bag is never modified.

    Raises:
        BagNotFoundError, ForeignBagError: See is_complete.
        RecoveryError: A truncated bag could not be rebuilt.
        EmptyBagError: The bag (or what could be recovered of it) holds no messages.
    """
    path = Path(path)
    if is_complete(path):
        problem = metadata_problem(path)
        if not problem:
            return path
        log(f'bag {str(path)!r}: its metadata.yaml is unreadable ({problem}); reading the '
            'storage file itself, into a temporary copy (`cpg-walker bag-recover` does the '
            'same)')
    else:
        log(f'bag {str(path)!r} was not closed properly; recovering it into a temporary copy')
    result = recover(path, workdir / f'{path.name}_recovered')
    if result.message_count == 0:
        raise EmptyBagError(f'bag {str(path)!r} holds no messages (nothing could be recovered)')
    log(f'recovered {result.message_count} messages up to t = {result.end_ns * 1e-9:.3f} s '
        f'({result.dropped_bytes} trailing bytes dropped)')
    return result.path
