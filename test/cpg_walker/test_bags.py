"""Bag writing, crash safety after kill -9, recovery, and opening bags for reading."""

import os
import shutil
import signal
import subprocess
import sys
import textwrap

import pytest
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from cpg_walker.bags.recovery import recover
from cpg_walker.bags.io import BagRecorder, check_output_path, is_complete, open_for_reading
from cpg_walker.bags.io import stamp_from_cdr
from cpg_walker.common.errors import (
    BagExistsError,
    BagNotFoundError,
    BagPathError,
    EmptyBagError,
    ForeignBagError,
)

STORE = get_typestore(Stores.ROS2_JAZZY)
CLOCK = 'rosgraph_msgs/msg/Clock'


def clock_bytes(stamp_ns):
    time = STORE.types['builtin_interfaces/msg/Time'](
        sec=stamp_ns // 1_000_000_000, nanosec=stamp_ns % 1_000_000_000)
    return bytes(STORE.serialize_cdr(STORE.types[CLOCK](clock=time), CLOCK))


def read_all(path):
    with AnyReader([path]) as reader:
        return [(c.topic, t, bytes(raw)) for c, t, raw in reader.messages()]


def test_stamp_from_cdr_reads_the_leading_time():
    assert stamp_from_cdr(clock_bytes(12_345_678_901)) == 12_345_678_901
    assert stamp_from_cdr(b'\x00\x01\x00\x00') is None


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_recorder_writes_bytes_and_stamps_unchanged(tmp_path, storage):
    recorder = BagRecorder(tmp_path / 'bag', storage=storage)
    recorder.add_topic('/clock', CLOCK)
    sent = [clock_bytes(1_000_000 * i + 7) for i in range(300)]
    for i, data in enumerate(sent):
        recorder.write('/clock', 1_000_000 * i + 7, data)
    recorder.close()
    assert is_complete(tmp_path / 'bag')
    got = read_all(tmp_path / 'bag')
    assert [t for _, t, _ in got] == [1_000_000 * i + 7 for i in range(300)]
    assert [d for _, _, d in got] == sent
    assert {topic for topic, _, _ in got} == {'/clock'}


def test_recorder_flushes_by_wall_clock(tmp_path):
    now = [0.0]
    recorder = BagRecorder(tmp_path / 'bag', flush_period_s=0.5, monotonic=lambda: now[0])
    recorder.add_topic('/clock', CLOCK)
    recorder.write('/clock', 1, clock_bytes(1))
    size_before = (tmp_path / 'bag' / 'bag.mcap').stat().st_size
    now[0] = 0.6
    recorder.write('/clock', 2, clock_bytes(2))
    assert (tmp_path / 'bag' / 'bag.mcap').stat().st_size > size_before
    recorder.close()


def test_output_checks_name_the_problem(tmp_path):
    (tmp_path / 'taken').mkdir()
    with pytest.raises(BagExistsError, match='exists already; bags are never overwritten'):
        check_output_path(tmp_path / 'taken')
    with pytest.raises(BagPathError, match='parent directory .* does not exist'):
        check_output_path(tmp_path / 'missing' / 'bag')
    (tmp_path / 'file').write_text('x')
    with pytest.raises(BagPathError, match='is not a directory'):
        check_output_path(tmp_path / 'file' / 'bag')
    with pytest.raises(BagPathError, match="storage 'zip' is not one of"):
        BagRecorder(tmp_path / 'new', storage='zip')
    assert not (tmp_path / 'new').exists()


KILLED_WRITER = textwrap.dedent('''
    import os, sys, time
    from test_bags import clock_bytes
    from cpg_walker.bags.io import BagRecorder
    recorder = BagRecorder(sys.argv[1], storage=sys.argv[2])
    recorder.add_topic('/clock', 'rosgraph_msgs/msg/Clock')
    start = time.monotonic()
    i = 0
    while time.monotonic() - start < 2.5:
        # stamp = wall time since start, so the test knows when each message was written
        recorder.write('/clock', int((time.monotonic() - start) * 1e9), clock_bytes(i))
        i += 1
        time.sleep(0.002)
    print(i, int((time.monotonic() - start) * 1e9), flush=True)
    os.kill(os.getpid(), signal.SIGKILL)
''').replace('import os, sys, time', 'import os, signal, sys, time')


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_killed_writer_keeps_everything_older_than_one_second(tmp_path, storage, source_env):
    env = {**source_env, 'PYTHONPATH': os.pathsep.join(
        [os.path.dirname(__file__), os.path.dirname(os.path.dirname(__file__)),
         source_env['PYTHONPATH']])}
    done = subprocess.run([sys.executable, '-c', KILLED_WRITER, str(tmp_path / 'bag'), storage],
                          env=env, capture_output=True, text=True, timeout=30)
    assert done.returncode == -signal.SIGKILL, done.stderr
    written, killed_at_ns = map(int, done.stdout.split())
    assert not is_complete(tmp_path / 'bag')
    result = recover(tmp_path / 'bag')
    stamps = [t for _, t, _ in read_all(result.path)]
    # a contiguous prefix of what was written, reaching to within 1 s of the kill
    assert stamps == sorted(stamps)
    assert result.message_count == len(stamps) <= written
    assert max(stamps) >= killed_at_ns - 1_000_000_000
    assert read_all(result.path)[5][2] == clock_bytes(5)


def test_recovery_of_a_cut_mcap_keeps_whole_chunks(tmp_path):
    recorder = BagRecorder(tmp_path / 'bag')
    recorder.add_topic('/clock', CLOCK)
    file = tmp_path / 'bag' / 'bag.mcap'
    for i in range(100):
        recorder.write('/clock', i, clock_bytes(i))
        if i in (39, 79):
            recorder.flush()
            third_chunk = file.stat().st_size
    recorder.close()
    data = file.read_bytes()
    # cut inside the third chunk: the first two chunks (80 messages) survive
    file.write_bytes(data[:third_chunk + 100])
    (tmp_path / 'bag' / 'metadata.yaml').unlink()
    result = recover(tmp_path / 'bag', in_place=True)
    assert result.message_count == 80
    assert result.dropped_bytes == 100
    assert result.backup == tmp_path / 'bag.bak'
    assert [t for _, t, _ in read_all(tmp_path / 'bag')] == list(range(80))
    assert (tmp_path / 'bag.bak' / 'bag.mcap').stat().st_size == third_chunk + 100


def test_open_for_reading_errors_name_the_path(tmp_path):
    with pytest.raises(BagNotFoundError, match=f"bag '{tmp_path}/nope' does not exist"):
        open_for_reading(tmp_path / 'nope', tmp_path, print)
    (tmp_path / 'foreign').mkdir()
    (tmp_path / 'foreign' / 'notes.txt').write_text('hello')
    with pytest.raises(ForeignBagError, match='is not a rosbag2 bag: it has no .mcap or .db3'):
        open_for_reading(tmp_path / 'foreign', tmp_path, print)
    recorder = BagRecorder(tmp_path / 'empty')
    recorder.add_topic('/clock', CLOCK)
    os.sync()
    shutil.copytree(tmp_path / 'empty', tmp_path / 'killed_empty')
    recorder.close()
    with pytest.raises(EmptyBagError, match='holds no messages'):
        open_for_reading(tmp_path / 'killed_empty', tmp_path, print)
