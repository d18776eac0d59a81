"""Plain-value views of simulator results for the walker_sim topics (no ROS types here)."""

from __future__ import annotations

import dataclasses
import math
from typing import Iterable, Sequence

import numpy as np

from cpg_walker.common.names import CONTACT_NAMES
from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode, Model
from walker_sim.errors import CommandError
from walker_sim.params import SimParams
from walker_sim.simulator import JOINT_NAMES, SIDES, Event, JointCommands, WalkerState

__all__ = ['CONTACT_NAMES', 'SEGMENT_NAMES', 'EventRecord', 'Odometry', 'Wrench',
           'command_from_joint_state', 'contact_values', 'coordinates_from_topics',
           'event_records', 'foot_wrenches', 'ground_segment', 'joint_state_values',
           'leg_arrays', 'leg_to_sides', 'odometry_values', 'stick_segments']


# Line segments of the stick figure.  The rigid stance leg is one body, drawn as its thigh
# and shank (collinear), so that each side always has a thigh and a shank.
SEGMENT_NAMES = ('body', 'left_thigh', 'left_shank', 'left_foot', 'right_thigh',
                 'right_shank', 'right_foot')

# Leg-label slots (hip1, knee1, ankle1, hip2, knee2, ankle2) of JOINT_NAMES, per stance side.
_LEG_SLOTS = {'left': np.array([0, 1, 2, 3, 4, 5]), 'right': np.array([3, 4, 5, 0, 1, 2])}

_ZERO_RATES = np.zeros(8)
_HEEL_CONTACT = (Foot.HEEL, Foot.FLAT, Foot.HEEL_SLIDE, Foot.FLAT_SLIDE)
_TOE_CONTACT = (Foot.TOE, Foot.FLAT, Foot.TOE_SLIDE, Foot.FLAT_SLIDE)
_ON_GROUND = (Foot.HEEL, Foot.TOE, Foot.FLAT)

# Names of the numbers an event carries in Event.data, by kind (text goes to the message).
_EVENT_NUMBERS = {
    'heel_strike': ('heel_position', 'heel_velocity_x', 'heel_velocity_y'),
    'start': ('at_heel_strike',),
    'reset': ('at_heel_strike',),
}


def _check_side(stance_side: str) -> str:
    if stance_side not in SIDES:
        raise ValueError(f'stance_side must be one of {SIDES}, got {stance_side!r}')
    return stance_side


def leg_to_sides(values: Sequence[float], stance_side: str) -> np.ndarray:
    """Reorder six leg-label values (hip1..ankle2) into JOINT_NAMES order (left, right).

    The map swaps the two legs when the right leg is the stance leg; it is its own inverse,
    so it also takes JOINT_NAMES order to leg labels.
    """
    return np.asarray(values, dtype=np.float64)[_LEG_SLOTS[_check_side(stance_side)]]


def leg_arrays(sim: SimParams, commands: JointCommands, stance_side: str, mode: Mode):
    """Commands and joint damping in leg labels, as the simulator applies them.

    Args:
        sim: simulation settings (damping, N m s/rad).
        commands: equilibrium (rad) and stiffness (N m/rad) in JOINT_NAMES order.
        stance_side: side of leg 1.
        mode: contact state; an ankle is damped as 'in contact' while its foot is held.

    Returns:
        (equilibrium rad, stiffness N m/rad, damping N m s/rad), each (6,), hip1..ankle2.
    """
    eq = leg_to_sides(commands.equilibrium, stance_side)
    k = leg_to_sides(commands.stiffness, stance_side)
    c = np.array([sim.damping_hip, sim.damping_knee, 0.0, sim.damping_hip, sim.damping_knee,
                  0.0])
    for leg, slot in ((1, 2), (2, 5)):
        held = mode.foot(leg) in _ON_GROUND
        c[slot] = sim.damping_ankle_contact if held else sim.damping_ankle_air
    return eq, k, c


def joint_state_values(state: WalkerState, sim: SimParams, commands: JointCommands):
    """Clinical joint angles, rates and spring-damper torques in JOINT_NAMES order.

    Args:
        state: simulator state.
        sim: simulation settings (damping).
        commands: the commands held over the period that ended at `state`.

    Returns:
        (position rad, velocity rad/s, effort N m), each (6,); the stance knee is 0, 0, 0.
    """
    phi, phid = kn.joint_angles(state.q, state.qd)
    eq, k, c = leg_arrays(sim, commands, state.stance_side, state.mode)
    tau = kn.joint_torques(state.q, state.qd, eq, k, c)
    side = state.stance_side
    return leg_to_sides(phi, side), leg_to_sides(phid, side), leg_to_sides(tau, side)


def contact_values(mode: Mode, forces: np.ndarray, stance_side: str):
    """Contact flags and forces of heels and toes in CONTACT_NAMES order.

    Args:
        mode: contact state (foot 1 is on `stance_side`).
        forces: named contact forces (kernels.NF_*), N.
        stance_side: side of leg 1.

    Returns:
        (in contact 1.0/0.0, tangential force N forward along the ground, normal force N
        pushing), each (4,).
    """
    flags, tangential, normal = np.zeros(4), np.zeros(4), np.zeros(4)
    first = 0 if _check_side(stance_side) == 'left' else 2
    for foot in (1, 2):
        state, base = mode.foot(foot), 1 + 4 * (foot - 1)
        slot = first if foot == 1 else 2 - first
        for offset, touching in ((0, state in _HEEL_CONTACT), (1, state in _TOE_CONTACT)):
            flags[slot + offset] = 1.0 if touching else 0.0
            tangential[slot + offset] = forces[base + 2 * offset]
            normal[slot + offset] = forces[base + 2 * offset + 1]
    return flags, tangential, normal


@dataclasses.dataclass(frozen=True)
class Wrench:
    """Ground reaction on one foot in the world frame: N (x forward, y up), N m about the ankle."""

    force_x: float
    force_y: float
    torque_z: float


def foot_wrenches(model: Model, q: np.ndarray, forces: np.ndarray,
                  stance_side: str) -> dict[str, Wrench]:
    """Total ground reaction force on each foot and its moment about that foot's ankle.

    Args:
        model: the walker model (geometry and slope).
        q: generalized coordinates.
        forces: named contact forces (kernels.NF_*), N, along and normal to the ground.
        stance_side: side of leg 1.

    Returns:
        {'left': Wrench, 'right': Wrench}.
    """
    # Plain floats: for a dozen numbers this is several times faster than numpy.
    g = model.params.slope
    cg, sg = math.cos(g), math.sin(g)
    pts = kn.kinematics(model.arms, np.asarray(q, dtype=np.float64), _ZERO_RATES)[0].tolist()
    nf = np.asarray(forces, dtype=np.float64).tolist()
    out = {}
    for foot, ankle in ((1, kn.PT_ANKLE1), (2, kn.PT_ANKLE2)):
        base, heel = 1 + 4 * (foot - 1), kn.PT_HEEL1 + 2 * (foot - 1)
        fx_total = fy_total = torque = 0.0
        for offset, point in ((0, heel), (1, heel + 1)):
            tangential, normal = nf[base + 2 * offset], nf[base + 2 * offset + 1]
            fx = tangential * cg + normal * sg
            fy = normal * cg - tangential * sg
            fx_total += fx
            fy_total += fy
            torque += ((pts[point][0] - pts[ankle][0]) * fy
                       - (pts[point][1] - pts[ankle][1]) * fx)
        side = stance_side if foot == 1 else SIDES[1 - SIDES.index(stance_side)]
        out[side] = Wrench(fx_total, fy_total, torque)
    return out


@dataclasses.dataclass(frozen=True)
class Odometry:
    """Hip position (m) and velocity (m/s), upper-body pitch (rad, CCW = leaning back)."""

    x: float
    y: float
    vx: float
    vy: float
    pitch: float
    pitch_rate: float

    @property
    def quaternion_zw(self) -> tuple[float, float]:
        """(z, w) of the rotation by `pitch` about the world z axis."""
        return math.sin(0.5 * self.pitch), math.cos(0.5 * self.pitch)


def odometry_values(q: np.ndarray, qd: np.ndarray) -> Odometry:
    """Hip and upper-body pose and rates from generalized coordinates and rates."""
    return Odometry(float(q[kn.XH]), float(q[kn.YH]), float(qd[kn.XH]), float(qd[kn.YH]),
                    float(q[kn.THB]), float(qd[kn.THB]))


def coordinates_from_topics(position: Sequence[float], velocity: Sequence[float],
                            odom: Odometry, stance_side: str) -> tuple[np.ndarray, np.ndarray]:
    """Generalized coordinates and rates rebuilt from joint_states and odom values.

    Inverts joint_state_values and odometry_values: the body pitch anchors the absolute
    angles, then each joint angle adds the next body (hip -> leg, knee -> shank,
    ankle -> foot).

    Args:
        position: joint angles, rad, JOINT_NAMES order.
        velocity: joint rates, rad/s, JOINT_NAMES order.
        odom: hip position (m), velocity (m/s), body pitch (rad) and pitch rate (rad/s).
        stance_side: side of leg 1 (the last heel strike's side).

    Returns:
        (q, qd), each (8,), in the simulator's coordinates.
    """
    out = []
    for values, hip, pitch in ((position, (odom.x, odom.y), odom.pitch),
                               (velocity, (odom.vx, odom.vy), odom.pitch_rate)):
        phi = leg_to_sides(values, stance_side)
        th1, th2 = phi[0] + pitch, phi[3] + pitch
        th2s = th2 - phi[4]
        out.append(np.array([hip[0], hip[1], th1, th2, pitch, th2s, phi[2] + th1,
                             phi[5] + th2s]))
    return out[0], out[1]


def stick_segments(model: Model, q: np.ndarray, stance_side: str) -> np.ndarray:
    """End points of the stick figure's segments (SEGMENT_NAMES order), m, world frame.

    Returns:
        (7, 2, 2): segment, start/end, x/y.
    """
    p = model.points(q)
    hip = q[kn.XH:kn.YH + 1]
    l_body, l_thigh = model.params.l_body, model.params.l_thigh
    head = hip + l_body * np.array([-math.sin(q[kn.THB]), math.cos(q[kn.THB])])
    knee1 = hip + l_thigh * np.array([math.sin(q[kn.TH1]), -math.cos(q[kn.TH1])])
    leg1 = ((hip, knee1), (knee1, p[kn.PT_ANKLE1]), (p[kn.PT_HEEL1], p[kn.PT_TOE1]))
    leg2 = ((hip, p[kn.PT_KNEE2]), (p[kn.PT_KNEE2], p[kn.PT_ANKLE2]),
            (p[kn.PT_HEEL2], p[kn.PT_TOE2]))
    left, right = (leg1, leg2) if _check_side(stance_side) == 'left' else (leg2, leg1)
    return np.array(((hip, head),) + left + right, dtype=np.float64)


def ground_segment(slope: float, x_center: float, half_length: float) -> np.ndarray:
    """End points (2, 2) of the ground line through the origin around x_center, m."""
    xs = np.array([x_center - half_length, x_center + half_length])
    return np.stack([xs, -math.tan(slope) * xs], axis=1)


def command_from_joint_state(names: Sequence[str], position: Sequence[float],
                             effort: Sequence[float], sim: SimParams) -> JointCommands:
    """Checked commands from a joint_commands message's fields, reordered by name.

    Args:
        names: the six JOINT_NAMES in any order.
        position: spring equilibrium per name, rad (clinical).
        effort: stiffness per name, N m/rad.
        sim: simulation settings (clamping ranges).

    Raises:
        CommandError: wrong names or lengths, non-finite values or negative stiffness.
    """
    names = list(names)
    if len(names) != 6 or sorted(names) != sorted(JOINT_NAMES):
        raise CommandError(f'names must be the six joints {list(JOINT_NAMES)} in any order, '
                           f'got {names}')
    if len(position) != 6 or len(effort) != 6:
        raise CommandError(f'position and effort need 6 values each, got {len(position)} '
                           f'and {len(effort)}')
    order = [names.index(name) for name in JOINT_NAMES]
    eq = np.asarray(position, dtype=np.float64)[order]
    k = np.asarray(effort, dtype=np.float64)[order]
    return JointCommands.checked(eq, k, sim)


@dataclasses.dataclass(frozen=True)
class EventRecord:
    """One event as published: kind, side, text and (key, decimal string) pairs."""

    time: float
    kind: str
    side: str
    message: str
    values: tuple[tuple[str, str], ...]


def _record(event: Event, step: int) -> EventRecord:
    numbers = [x for x in event.data if isinstance(x, (int, float)) and not isinstance(x, bool)]
    text = [str(x) for x in event.data if isinstance(x, str)]
    keys = _EVENT_NUMBERS.get(event.kind, ())
    values = [('time', repr(float(event.time))), ('step', str(step))]
    for i, number in enumerate(numbers):
        key = keys[i] if i < len(keys) else f'value_{i}'
        values.append((key, repr(float(number))))
    message = f'{event.side} {event.kind.replace("_", " ")}'
    if text:
        message += ': ' + '; '.join(text)
    return EventRecord(float(event.time), event.kind, event.side, message, tuple(values))


def event_records(events: Iterable[Event], step_before: int) -> list[list[EventRecord]]:
    """Events grouped by exact time (one gait_events message each), with their step index.

    Args:
        events: events of one control period, in the order they happened.
        step_before: step index before the first of them; each heel strike adds one.

    Returns:
        Groups of records with equal times, in time order.
    """
    groups: list[list[EventRecord]] = []
    step = step_before
    for event in events:
        if event.kind == 'heel_strike':
            step += 1
        record = _record(event, step)
        if groups and groups[-1][0].time == record.time:
            groups[-1].append(record)
        else:
            groups.append([record])
    return groups
