"""Rebuild a complete rosbag2 bag from one whose writer was killed (MCAP or sqlite3)."""

from __future__ import annotations

import shutil
import sqlite3
import struct
import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.metadata import parse_qos
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from cpg_walker.bags.storage import check_output_path, find_storage_file
from cpg_walker.common.errors import (BagNotFoundError, EmptyBagError, ForeignBagError,
                                      RecoveryError)

if sys.version_info >= (3, 14):
    from compression import zstd
else:
    from backports import zstd

__all__ = ['RecoveryResult', 'recover', 'storage_messages']

_MAGIC = b'\x89MCAP0\r\n'
_OP_HEADER, _OP_FOOTER, _OP_SCHEMA, _OP_CHANNEL, _OP_MESSAGE, _OP_CHUNK = 1, 2, 3, 4, 5, 6
_OP_DATA_END = 0x0F
_U16, _U32, _U64 = struct.Struct('<H'), struct.Struct('<I'), struct.Struct('<Q')
_MSG_HEAD = struct.Struct('<HIQQ')


@dataclass
class RecoveryResult:
    """What recover() wrote.

    Attributes:
        path: The complete bag directory written.
        message_count: Messages recovered.
        topic_counts: Messages recovered per topic.
        end_ns: Latest recovered message time stamp (integer nanoseconds); 0 if none.
        dropped_bytes: Bytes at the end of the MCAP file that did not form a whole record.
        backup: Where the original bag was moved (in-place recovery), else None.
    """

    path: Path
    message_count: int = 0
    topic_counts: dict[str, int] = field(default_factory=dict)
    end_ns: int = 0
    dropped_bytes: int = 0
    backup: Path | None = None


class _BagBuilder:
    """Adds connections on demand and counts what is written."""

    def __init__(self, writer: Writer, result: RecoveryResult) -> None:
        self.writer = writer
        self.result = result
        self.typestore = get_typestore(Stores.ROS2_JAZZY)
        self.connections: dict[int, object] = {}

    def add(self, key: int, topic: str, msgtype: str, msgdef: str, qos: str) -> None:
        if key in self.connections:
            return
        if msgtype not in self.typestore.types:
            try:
                self.typestore.register(get_types_from_msg(msgdef, msgtype))
            except Exception as err:  # noqa: BLE001 - any parse failure means the same here
                raise RecoveryError(f'topic {topic!r}: cannot parse the definition of '
                                    f'{msgtype!r}: {err}') from err
        self.connections[key] = self.writer.add_connection(
            topic, msgtype, msgdef=msgdef, rihs01=self.typestore.hash_rihs01(msgtype),
            offered_qos_profiles=parse_qos(qos) if qos else [])
        self.result.topic_counts.setdefault(topic, 0)

    def write(self, key: int, stamp_ns: int, data: bytes) -> None:
        conn = self.connections.get(key)
        if conn is None:
            return
        self.writer.write(conn, stamp_ns, data)
        self.result.message_count += 1
        self.result.topic_counts[conn.topic] += 1
        self.result.end_ns = max(self.result.end_ns, stamp_ns)


def _string(buf: bytes, pos: int) -> tuple[str, int]:
    (size,) = _U32.unpack_from(buf, pos)
    return buf[pos + 4:pos + 4 + size].decode(), pos + 4 + size


def _qos_from_metadata(buf: bytes) -> str:
    pos = 0
    while pos < len(buf):
        key, pos = _string(buf, pos)
        value, pos = _string(buf, pos)
        if key == 'offered_qos_profiles':
            return value
    return ''


def _top_level_records(bio: BinaryIO, size: int) -> Iterator[tuple[int, bytes]]:
    """Yield (opcode, payload) of the whole records after the magic; stop at the first cut one."""
    pos = len(_MAGIC)
    while pos + 9 <= size:
        head = bio.read(9)
        (length,) = _U64.unpack_from(head, 1)
        if pos + 9 + length > size:
            return
        payload = bio.read(length)
        pos += 9 + length
        yield head[0], payload
        if head[0] in (_OP_FOOTER, _OP_DATA_END):
            return


def _chunk_records(payload: bytes) -> Iterator[tuple[int, bytes]]:
    """Yield the records inside one MCAP chunk record."""
    (uncompressed_size,) = _U64.unpack_from(payload, 16)
    compression, pos = _string(payload, 28)
    (compressed_size,) = _U64.unpack_from(payload, pos)
    data = payload[pos + 8:pos + 8 + compressed_size]
    if compression == 'zstd':
        data = zstd.decompress(data)
    elif compression:
        raise RecoveryError(f'unsupported MCAP chunk compression {compression!r}')
    if len(data) != uncompressed_size:
        raise RecoveryError(f'MCAP chunk holds {len(data)} bytes, expected {uncompressed_size}')
    pos = 0
    while pos + 9 <= len(data):
        (length,) = _U64.unpack_from(data, pos + 1)
        yield data[pos], data[pos + 9:pos + 9 + length]
        pos += 9 + length


def _handle_record(op: int, rec: bytes, builder: _BagBuilder, schemas: dict) -> None:
    if op == _OP_SCHEMA:
        (key,) = _U16.unpack_from(rec, 0)
        name, pos = _string(rec, 2)
        _, pos = _string(rec, pos)
        data, _ = _string(rec, pos)
        schemas[key] = (name, data)
    elif op == _OP_CHANNEL:
        key, schema_id = struct.unpack_from('<HH', rec, 0)
        topic, pos = _string(rec, 4)
        _, pos = _string(rec, pos)
        (meta_len,) = _U32.unpack_from(rec, pos)
        if schema_id not in schemas:
            raise RecoveryError(f'MCAP channel {topic!r} refers to unknown schema {schema_id}')
        name, msgdef = schemas[schema_id]
        builder.add(key, topic, name, msgdef, _qos_from_metadata(rec[pos + 4:pos + 4 + meta_len]))
    elif op == _OP_MESSAGE:
        key, _, log_time, _ = _MSG_HEAD.unpack_from(rec, 0)
        builder.write(key, log_time, rec[_MSG_HEAD.size:])
    elif op == _OP_CHUNK:
        for inner_op, inner in _chunk_records(rec):
            _handle_record(inner_op, inner, builder, schemas)


def _recover_mcap(file: Path, builder: _BagBuilder) -> None:
    size = file.stat().st_size
    with file.open('rb') as bio:
        if size and bio.read(len(_MAGIC)) != _MAGIC:
            raise RecoveryError(f'{str(file)!r} is not an MCAP file (bad magic)')
        schemas: dict[int, tuple[str, str]] = {}
        consumed = len(_MAGIC) if size else 0
        for op, rec in _top_level_records(bio, size):
            consumed += 9 + len(rec)
            _handle_record(op, rec, builder, schemas)
            if op in (_OP_FOOTER, _OP_DATA_END):
                consumed = size
        if hasattr(builder, 'result'):
            builder.result.dropped_bytes = size - consumed


def _recover_sqlite(file: Path, builder: _BagBuilder) -> None:
    try:
        conn = sqlite3.connect(f'file:{file}', uri=True)
        try:
            defs = {row[0]: row[1] for row in conn.execute(
                'SELECT topic_type, encoded_message_definition FROM message_definitions')}
            for key, name, msgtype, qos in conn.execute(
                    'SELECT id, name, type, offered_qos_profiles FROM topics ORDER BY id'):
                builder.add(key, name, msgtype, defs.get(msgtype, ''), qos)
            for key, stamp, data in conn.execute(
                    'SELECT topic_id, timestamp, data FROM messages ORDER BY id'):
                builder.write(key, stamp, bytes(data))
        finally:
            conn.close()
    except sqlite3.DatabaseError as err:
        raise RecoveryError(f'{str(file)!r}: cannot read the sqlite3 database: {err}') from err


class _Collector:
    """The builder interface of _recover_mcap/_recover_sqlite, keeping what it is given."""

    def __init__(self, topics: set[str] | None) -> None:
        self.topics = topics
        self.names: dict[int, str] = {}
        self.messages: list[tuple[str, int, bytes]] = []

    def add(self, key: int, topic: str, msgtype: str, msgdef: str, qos: str) -> None:
        if self.topics is None or topic in self.topics:
            self.names[key] = topic

    def write(self, key: int, stamp_ns: int, data: bytes) -> None:
        topic = self.names.get(key)
        if topic is not None:
            self.messages.append((topic, stamp_ns, data))


def storage_messages(file: Path | str, topics: set[str] | None = None
                     ) -> list[tuple[str, int, bytes]]:
    """(topic, stamp ns, CDR bytes) of every message of a storage file in the order it was
    written (the recorder's order of arrival; a reader sorts by stamp instead), up to the
    first cut record.

    Args:
        file: The bag's .mcap or .db3 file.
        topics: Only these topics (None: all).

    Raises:
        RecoveryError: The file cannot be parsed.
    """
    file = Path(file)
    collector = _Collector(topics)
    (_recover_mcap if file.suffix == '.mcap' else _recover_sqlite)(file, collector)
    return collector.messages


def _backup_path(path: Path) -> Path:
    candidate = path.with_name(f'{path.name}.bak')
    index = 1
    while candidate.exists():
        candidate = path.with_name(f'{path.name}.bak{index}')
        index += 1
    return candidate


def recover(
    src: Path | str, dst: Path | str | None = None, in_place: bool = False,
) -> RecoveryResult:
    """Read a bag's storage file sequentially up to its truncation and write a complete bag.

    Args:
        src: Bag directory (with a .mcap or .db3 file; metadata.yaml may be missing).
        dst: New bag directory; default '<src>_recovered'. Ignored when in_place.
        in_place: Write the complete bag at src and keep the original as '<src>.bak'.

    Returns:
        What was written.

    Raises:
        BagNotFoundError, ForeignBagError: src is missing or holds no storage file.
        BagExistsError: dst exists.
        RecoveryError: The storage file cannot be parsed.
        EmptyBagError: It holds no message (a zero-byte file, say); nothing is written.
    """
    src = Path(src).absolute()
    if not src.is_dir():
        raise BagNotFoundError(f'bag {str(src)!r} does not exist')
    file = find_storage_file(src)
    if file is None:
        raise ForeignBagError(
            f'bag {str(src)!r} is not a rosbag2 bag: it has no .mcap or .db3 file')
    if file.stat().st_size == 0:
        raise EmptyBagError(f'bag {str(src)!r} holds no messages: nothing to recover from '
                            f'{file.name} (0 bytes)')
    if in_place:
        final = src
    else:
        final = check_output_path(dst or src.with_name(f'{src.name}_recovered'))
    work = check_output_path(final.with_name(f'.{final.name}.recovering'))
    plugin = StoragePlugin.MCAP if file.suffix == '.mcap' else StoragePlugin.SQLITE3
    result = RecoveryResult(path=final)
    try:
        with Writer(work, version=9, storage_plugin=plugin) as writer:
            builder = _BagBuilder(writer, result)
            (_recover_mcap if plugin == StoragePlugin.MCAP else _recover_sqlite)(file, builder)
        if result.message_count == 0:
            size = file.stat().st_size
            raise EmptyBagError(f'bag {str(src)!r} holds no messages: nothing to recover from '
                                f'{file.name} ({size} bytes)')
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    _rename_storage(work, final.name)
    if in_place:
        result.backup = _backup_path(src)
        src.rename(result.backup)
    work.rename(final)
    return result


def _rename_storage(work: Path, name: str) -> None:
    """Name the storage file after the final directory, as rosbag2 does, and fix metadata.yaml."""
    file = find_storage_file(work)
    assert file is not None
    target = work / f'{name}{file.suffix}'
    file.rename(target)
    meta = work / 'metadata.yaml'
    meta.write_text(meta.read_text().replace(file.name, target.name))
