"""Read the topics a walking analysis needs from a rosbag2 bag into named arrays."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader, AnyReaderError

from cpg_walker.analysis.cdr import decode_batch, joint_state_layout, odometry_layout
from cpg_walker.analysis.kinematics import FOOT_POINT_NAMES, JOINT_NAMES
from cpg_walker.common.errors import AnalysisError, BagReadError, EmptyBagError, MissingTopicError

__all__ = ['GaitEvent', 'RunData', 'Walks', 'load_run', 'load_walks', 'resolve_topic']

REQUIRED = {'joint_states': 'sensor_msgs/msg/JointState', 'odom': 'nav_msgs/msg/Odometry',
            'gait_events': 'diagnostic_msgs/msg/DiagnosticArray'}
OPTIONAL = {'foot_contacts': 'sensor_msgs/msg/JointState',
            'gait/desired_speed': 'std_msgs/msg/Float64',
            'gait/desired_step_frequency': 'std_msgs/msg/Float64'}


@dataclass(frozen=True)
class GaitEvent:
    """One status of gait_events: time (s, sim), kind ('heel_strike', ...), foot."""

    time_s: float
    kind: str
    foot: str


@dataclass
class RunData:
    """The signals of one run, each with its own sim-time axis (s).

    Attributes:
        bag: Bag path as given.
        joint_t, joints: joint_states stamps and positions (n, 6), rad, JOINT_NAMES order.
        odom_t, hip_xy, pitch, hip_vx: hip position (n, 2) m, body pitch rad, hip speed m/s.
        contact_t, contacts: foot_contacts stamps and (n, 4) bool, FOOT_POINT_NAMES order;
            None when the bag has no foot_contacts.
        events: gait_events statuses in time order.
        desired_speed, desired_frequency: (t s, value) arrays of the user's set points
            (stamped with the bag time); empty arrays when absent.
        walk, walks: which walk of the bag this is (1-based) and how many it holds.
    """

    bag: str
    joint_t: np.ndarray
    joints: np.ndarray
    odom_t: np.ndarray
    hip_xy: np.ndarray
    pitch: np.ndarray
    hip_vx: np.ndarray
    contact_t: np.ndarray | None
    contacts: np.ndarray | None
    events: list[GaitEvent]
    desired_speed: tuple[np.ndarray, np.ndarray]
    desired_frequency: tuple[np.ndarray, np.ndarray]
    walk: int = 1
    walks: int = 1


def resolve_topic(topics: list[str], name: str, namespace: str | None = None) -> str | None:
    """Find the bag topic for a relative name ('/name' or '<ns>/name').

    Raises:
        AnalysisError: Several namespaces hold the topic and none was chosen.
    """
    if namespace is not None:
        wanted = f'{namespace.rstrip("/")}/{name}'
        return wanted if wanted in topics else None
    found = sorted(t for t in topics if t == f'/{name}' or t.endswith(f'/{name}'))
    if f'/{name}' in found or len(found) <= 1:
        return f'/{name}' if f'/{name}' in found else (found[0] if found else None)
    raise AnalysisError(f'topic {name!r} is in several namespaces {found}; choose one')


def _ordered(layout_names: tuple[str, ...], wanted: tuple[str, ...], topic: str) -> list[int]:
    missing = [n for n in wanted if n not in layout_names]
    if missing:
        raise MissingTopicError(f'topic {topic!r} lacks the names {missing}')
    return [layout_names.index(n) for n in wanted]


def _joint_arrays(raws: list[bytes], wanted: tuple[str, ...], topic: str):
    try:
        layouts, indices, fields = decode_batch(raws, joint_state_layout)
    except ValueError as err:
        raise BagReadError(f'topic {topic!r}: malformed sensor_msgs/JointState: {err}') from err
    stamps = np.empty(len(raws), dtype=np.int64)
    values = np.empty((len(raws), len(wanted)))
    for layout, index, field in zip(layouts, indices, fields, strict=True):
        stamps[index] = field['stamp']
        values[index] = field['position'][:, _ordered(layout.names, wanted, topic)]
    order = np.argsort(stamps, kind='stable')
    return stamps[order] * 1e-9, values[order]


def _odom_arrays(raws: list[bytes], topic: str):
    try:
        _, indices, fields = decode_batch(raws, odometry_layout)
    except ValueError as err:
        raise BagReadError(f'topic {topic!r}: malformed nav_msgs/Odometry: {err}') from err
    stamps = np.empty(len(raws), dtype=np.int64)
    pose, twist = np.empty((len(raws), 7)), np.empty((len(raws), 6))
    for index, field in zip(indices, fields, strict=True):
        stamps[index], pose[index], twist[index] = field['stamp'], field['pose'], field['twist']
    order = np.argsort(stamps, kind='stable')
    pose, twist = pose[order], twist[order]
    # planar body pitch about z from the quaternion (x = y = 0)
    pitch = 2.0 * np.arctan2(pose[:, 5], pose[:, 6])
    return stamps[order] * 1e-9, pose[:, :2], pitch, twist[:, 0]


def _read_raw(reader, conns: dict[str, object], log: Callable[[str], None]) -> dict:
    raws: dict[str, list] = {name: [] for name in conns}
    stamps: dict[str, list] = {name: [] for name in conns}
    by_id = {conn.id: name for name, conn in conns.items()}
    total = sum(conn.msgcount for conn in conns.values())
    started = last = time.monotonic()
    for done, (conn, stamp, raw) in enumerate(reader.messages(connections=conns.values()), 1):
        name = by_id[conn.id]
        raws[name].append(raw)
        stamps[name].append(stamp)
        if done % 65536 == 0 and time.monotonic() - last > 1.0:
            last = time.monotonic()
            log(f'read {done}/{total} messages ({100.0 * done / max(total, 1):.0f} %, '
                f'{last - started:.1f} s)')
    return {'raw': raws, 'stamp': stamps}


@contextlib.contextmanager
def _reading(bag):
    """An open AnyReader of bag; its errors (an unreadable bag) as BagReadError."""
    reader = AnyReader([Path(bag)])
    try:
        reader.open()
    except AnyReaderError as err:
        raise BagReadError(f'bag {str(bag)!r} cannot be read: {err}') from None
    try:
        yield reader
    finally:
        reader.close()


def _check_finite(topic: str, t: np.ndarray, values: np.ndarray) -> None:
    bad = ~np.isfinite(values.reshape(len(t), -1)).all(axis=1)
    if bad.any():
        raise BagReadError(f'topic {topic!r}: {int(bad.sum())} messages hold NaN or infinite '
                           f'values, the first at t = {t[np.argmax(bad)]:.6f} s')


def _events(reader, conn, raws) -> list[GaitEvent]:
    events = []
    for raw in raws:
        msg = reader.deserialize(raw, conn.msgtype)
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        events.extend(GaitEvent(stamp, s.name, s.hardware_id) for s in msg.status)
    return sorted(events, key=lambda e: e.time_s)


def _scalars(reader, conn, raws, stamps) -> tuple[np.ndarray, np.ndarray]:
    if conn is None:
        return np.empty(0), np.empty(0)
    values = [reader.deserialize(raw, conn.msgtype).data for raw in raws]
    return np.asarray(stamps, dtype=np.int64) * 1e-9, np.asarray(values, dtype=float)


def _build(bag, reader, conns: dict, data: dict, walk: int = 0, walks: int = 1) -> RunData:
    """RunData from the raw messages of each needed topic (any order; sorted by stamp)."""
    raw = data['raw']
    joint_t, joints = _joint_arrays(raw['joint_states'], JOINT_NAMES, 'joint_states')
    odom_t, hip_xy, pitch, hip_vx = _odom_arrays(raw['odom'], 'odom')
    _check_finite('joint_states', joint_t, joints)
    _check_finite('odom', odom_t, np.column_stack([hip_xy, pitch]))
    contact_t = contacts = None
    if raw.get('foot_contacts'):
        contact_t, values = _joint_arrays(raw['foot_contacts'], FOOT_POINT_NAMES,
                                          'foot_contacts')
        contacts = values > 0.5
    return RunData(
        bag=str(bag), joint_t=joint_t, joints=joints, odom_t=odom_t, hip_xy=hip_xy,
        pitch=pitch, hip_vx=hip_vx, contact_t=contact_t, contacts=contacts,
        events=_events(reader, conns['gait_events'], raw['gait_events']),
        desired_speed=_scalars(reader, conns.get('gait/desired_speed'),
                               raw.get('gait/desired_speed', []),
                               data['stamp'].get('gait/desired_speed', [])),
        desired_frequency=_scalars(reader, conns.get('gait/desired_step_frequency'),
                                   raw.get('gait/desired_step_frequency', []),
                                   data['stamp'].get('gait/desired_step_frequency', [])),
        walk=walk, walks=walks)


def _open(reader, bag, namespace):
    """The connections of the needed topics, checked."""
    if reader.message_count == 0:
        raise EmptyBagError(f'bag {str(bag)!r} holds no messages')
    by_topic = {c.topic: c for c in reader.connections}
    conns, missing = {}, []
    for name, msgtype in {**REQUIRED, **OPTIONAL}.items():
        topic = resolve_topic(list(by_topic), name, namespace)
        if topic is not None and by_topic[topic].msgtype != msgtype:
            raise BagReadError(f'topic {topic!r} has type {by_topic[topic].msgtype!r}, '
                               f'expected {msgtype!r}')
        if topic is not None and by_topic[topic].msgcount > 0:
            conns[name] = by_topic[topic]
        elif name in REQUIRED:
            missing.append(name)
    if missing:
        raise MissingTopicError(
            f'bag {str(bag)!r} lacks the topics {missing} (or they hold no messages)')
    return conns


def load_run(
    bag: Path | str, namespace: str | None = None, log: Callable[[str], None] = lambda _: None,
) -> RunData:
    """Read joint_states, odom, gait_events (and foot_contacts, set points when present) of
    the whole bag as one run (load_walks splits a bag that holds several walks).

    Args:
        bag: A complete bag directory (see bags.open_for_reading).
        namespace: Namespace of the walker's topics when the bag holds several.
        log: Progress sink (one line per call).

    Raises:
        EmptyBagError, MissingTopicError, BagReadError: As their names say.
    """
    with _reading(bag) as reader:
        conns = _open(reader, bag, namespace)
        return _build(bag, reader, conns, _read_raw(reader, conns, log))


@dataclass
class Walks:
    """The walks of one bag, each a RunData, and how the bag was split.

    Attributes:
        runs: one RunData per walk, in the order they were recorded.
        how: '' for a bag of one walk, else a sentence saying where it was split.
    """

    runs: list[RunData]
    how: str = ''


def _segments(stamps: list[int]) -> list[int]:
    """Indices (in arrival order) where a topic's stamps go back: a new walk starts."""
    return [i for i in range(1, len(stamps)) if stamps[i] < stamps[i - 1]]


def _by_time(run: RunData, bounds: list[float]) -> list[RunData]:
    """Split a run at the sim times bounds (each walk from one bound to the next)."""
    edges = [-np.inf, *bounds, np.inf]
    walks = []
    for k in range(len(edges) - 1):
        lo, hi = edges[k], edges[k + 1]

        def cut(t, *arrays, lo=lo, hi=hi):
            keep = (t >= lo) & (t < hi)
            return [t[keep]] + [a[keep] for a in arrays]

        joint_t, joints = cut(run.joint_t, run.joints)
        odom_t, hip_xy, pitch, hip_vx = cut(run.odom_t, run.hip_xy, run.pitch, run.hip_vx)
        contact_t = contacts = None
        if run.contact_t is not None:
            contact_t, contacts = cut(run.contact_t, run.contacts)
        walks.append(RunData(
            bag=run.bag, joint_t=joint_t, joints=joints, odom_t=odom_t, hip_xy=hip_xy,
            pitch=pitch, hip_vx=hip_vx, contact_t=contact_t, contacts=contacts,
            events=[e for e in run.events if lo <= e.time_s < hi],
            desired_speed=tuple(cut(*run.desired_speed)),
            desired_frequency=tuple(cut(*run.desired_frequency)),
            walk=k + 1, walks=len(edges) - 1))
    return [w for w in walks if len(w.joint_t)]


def load_walks(
    bag: Path | str, namespace: str | None = None, log: Callable[[str], None] = lambda _: None,
) -> Walks:
    """The walks a bag holds, each as its own RunData.

    A bag holds several walks when the walker restarted while it was recorded: its sim time
    then goes back, and the bag (sorted by stamp) interleaves the walks. They are separated
    in the order the recorder wrote the messages (each topic's stamps go back where a walk
    starts). A walker that fell and reset (a `reset` event; sim time goes on) is split at
    each reset.

    Raises:
        EmptyBagError, MissingTopicError, BagReadError: As their names say.
        RecoveryError: The storage file cannot be read in its written order.
    """
    from cpg_walker.bags.recovery import storage_messages
    from cpg_walker.bags.io import find_storage_file

    with _reading(bag) as reader:
        conns = _open(reader, bag, namespace)
        data = _read_raw(reader, conns, log)
        joint_stamps = np.sort(np.asarray(data['stamp']['joint_states'], dtype=np.int64))
        # walker_sim repeats its initial state while it waits for a controller: repeats of
        # one stamp are one walk; a second walk repeats the stamps of the first it overlaps.
        repeated = np.unique(joint_stamps[1:][np.diff(joint_stamps) == 0])
        if len(repeated) < 2:
            run = _build(bag, reader, conns, data)
            resets = sorted({e.time_s for e in run.events if e.kind == 'reset'})
            if not resets:
                return Walks([run])
            walks = _by_time(run, resets)
            for k, walk in enumerate(walks, 1):
                walk.walk, walk.walks = k, len(walks)
            return Walks(walks, f'the walker fell and was reset {len(resets)} time(s) (a '
                                f'`reset` event at {", ".join(f"{t:.3f}" for t in resets)} s '
                                f'sim time): {len(walks)} walks, split at the resets')
        # Sim time went back: the walks interleave by stamp; take them in written order.
        log('the bag holds several walks (sim time goes back); splitting them')
        names = {conn.topic: name for name, conn in conns.items()}
        file = find_storage_file(Path(bag))
        per_topic: dict[str, list] = {name: [] for name in conns}
        for topic, stamp, raw in storage_messages(file, set(names)):
            per_topic[names[topic]].append((stamp, raw))
        cuts = {name: _segments([s for s, _ in items]) for name, items in per_topic.items()}
        count = len(cuts['joint_states']) + 1
        if count == 1:   # repeated stamps, but never going back: one walk
            return Walks([_build(bag, reader, conns, data)])
        walks, dropped = [], []
        for k in range(count):
            part = {'raw': {}, 'stamp': {}}
            for name, items in per_topic.items():
                if len(cuts[name]) + 1 != count:
                    if name in REQUIRED:
                        raise AnalysisError(
                            f'bag {str(bag)!r}: joint_states hold {count} walks (sim time '
                            f'goes back {count - 1} time(s)) but {name} {len(cuts[name]) + 1}')
                    dropped.append(name)
                    continue
                edges = [0, *cuts[name], len(items)]
                chunk = items[edges[k]:edges[k + 1]]
                part['raw'][name] = [raw for _, raw in chunk]
                part['stamp'][name] = [stamp for stamp, _ in chunk]
            walks.append(_build(bag, reader, conns, part, k + 1, count))
        starts = ', '.join(f'{w.joint_t[0]:.3f}..{w.joint_t[-1]:.3f} s' for w in walks)
        how = (f'sim time goes back {count - 1} time(s) (the walker restarted while the bag '
               f'was recorded): {count} walks, separated in the order they were recorded '
               f'({starts} sim time)')
        if dropped:
            how += f'; {", ".join(sorted(set(dropped)))} left out (not split like the rest)'
        return Walks(walks, how)
