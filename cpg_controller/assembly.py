"""Build the CPG's Sensors from the simulator's topics (plain values, no ROS types).

joint_states gives clinical angles and rates only; the absolute thigh and shank angles and the
heel and toe heights come from odom (hip position, body pitch) through kinematics.leg_pose.
foot_contacts gives the contact flags and normal forces, gait_events the heel strikes. A step
is built only from an odom and a foot_contacts message with the joint_states message's stamp
(integer nanoseconds), so a run does not depend on the order in which topics arrive.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from cpg_controller.errors import CpgInputError
from cpg_controller.kinematics import leg_pose, LegGeometry, pitch_from_quaternion
from cpg_controller.signals import JOINT_NAMES, leg_index, LEGS, LegSensors, Sensors

CONTACT_NAMES = ('left_heel', 'left_toe', 'right_heel', 'right_toe')
DRIVE_NAMES = ('u_e', 'u_s')


def _finite(values: Sequence[float], what: str) -> list[float]:
    values = [float(v) for v in values]
    if not math.isfinite(math.fsum(values)):  # one NaN or infinity makes the sum so
        raise CpgInputError(f'{what} has non-finite values: {values}')
    return values


def by_name(names: Sequence[str], values: Sequence[float], wanted: Sequence[str],
            what: str) -> list[float]:
    """Values of the wanted names, in the wanted order.

    Raises:
        CpgInputError: lengths differ, a name is missing or repeated, or a value not finite.
    """
    names = list(names)
    if names == list(wanted) and len(values) == len(names):
        return _finite(values, what)
    if len(values) != len(names):
        raise CpgInputError(f'{what}: {len(names)} names but {len(values)} values')
    if len(set(names)) != len(names):
        raise CpgInputError(f'{what}: repeated names {names}')
    missing = [n for n in wanted if n not in names]
    if missing:
        raise CpgInputError(f'{what}: missing {missing}; got {names}')
    return _finite([values[names.index(n)] for n in wanted], what)


def parse_drive(names: Sequence[str], values: Sequence[float]) -> tuple[float, float]:
    """(u_e, u_s) from a cpg/drive message; exactly the two names, finite values.

    Raises:
        CpgInputError: other or extra names, wrong lengths, non-finite values.
    """
    if sorted(names) != sorted(DRIVE_NAMES):
        raise CpgInputError(f'cpg/drive needs exactly the names {list(DRIVE_NAMES)}, '
                            f'got {list(names)}')
    u_e, u_s = by_name(names, values, DRIVE_NAMES, 'cpg/drive')
    return u_e, u_s


@dataclasses.dataclass
class Odometry:
    """Hip position (m), body pitch (rad, from the upward vertical) and its rate (rad/s)."""

    stamp: int
    hip_x: float
    hip_y: float
    pitch: float
    pitch_rate: float


@dataclasses.dataclass
class Contacts:
    """Per foot (left, right): heel and toe flags and total normal force (N)."""

    stamp: int
    heel: tuple[bool, bool]
    toe: tuple[bool, bool]
    normal_force: tuple[float, float]


def parse_odometry(stamp: int, x: float, y: float, qz: float, qw: float,
                   pitch_rate: float) -> Odometry:
    """Odometry from odom's pose (planar quaternion) and twist.angular.z.

    Raises:
        CpgInputError: non-finite values or a non-unit quaternion.
    """
    x, y, pitch_rate = _finite((x, y, pitch_rate), 'odom')
    return Odometry(stamp, x, y, pitch_from_quaternion(qz, qw), pitch_rate)


def parse_contacts(stamp: int, names: Sequence[str], flags: Sequence[float],
                   forces: Sequence[float]) -> Contacts:
    """Contacts from foot_contacts (position = flags, effort = normal forces).

    Raises:
        CpgInputError: names missing, lengths wrong or values not finite.
    """
    state = by_name(names, flags, CONTACT_NAMES, 'foot_contacts.position')
    load = by_name(names, forces, CONTACT_NAMES, 'foot_contacts.effort')
    on = [v > 0.5 for v in state]
    return Contacts(stamp, (on[0], on[2]), (on[1], on[3]),
                    (load[0] + load[1], load[2] + load[3]))


class SensorAssembler:
    """Keeps the heel-strike history and turns one step's messages into Sensors."""

    def __init__(self, geometry: LegGeometry = LegGeometry(), stance_leg: str = 'left',
                 slope: float = 0.0) -> None:
        self.geometry, self.slope = geometry, slope
        self.stance_leg = leg_index(stance_leg)
        self.last_strike_ns: int | None = None
        self._pending: list[tuple[int, int]] = []  # (stamp ns, leg) of unseen heel strikes

    def add_heel_strike(self, stamp: int, side: str) -> None:
        """Record a heel strike (gait_events) of 'left' or 'right' at stamp (ns)."""
        self._pending.append((int(stamp), leg_index(side)))

    def build(self, stamp: int, names: Sequence[str], position: Sequence[float],
              velocity: Sequence[float], odom: Odometry, contacts: Contacts) -> Sensors:
        """Sensors for the joint_states message at stamp (ns).

        Heel strikes stamped at or before this step are consumed here; the latest sets the
        stance leg and the time since heel strike.

        Raises:
            CpgInputError: bad joint_states, or odom / contacts of another stamp.
        """
        angles = by_name(names, position, JOINT_NAMES, 'joint_states.position')
        rates = by_name(names, velocity, JOINT_NAMES, 'joint_states.velocity')
        for what, other in (('odom', odom.stamp), ('foot_contacts', contacts.stamp)):
            if other != stamp:
                raise CpgInputError(f'{what} stamp {other} ns does not match joint_states '
                                    f'{stamp} ns')
        sensors = Sensors(left=LegSensors(), right=LegSensors())
        due = [event for event in self._pending if event[0] <= stamp]
        self._pending = [event for event in self._pending if event[0] > stamp]
        if due:
            self.last_strike_ns, self.stance_leg = max(due)
            sensors.heel_strike, sensors.heel_strike_leg = True, LEGS[self.stance_leg]
        sensors.stance_leg = LEGS[self.stance_leg]
        if self.last_strike_ns is not None:
            sensors.time_since_heel_strike = max(0.0, (stamp - self.last_strike_ns) * 1e-9)
        for leg, data in enumerate(sensors.legs()):
            self._fill_leg(data, leg, angles, rates, odom, contacts)
        return sensors

    def _fill_leg(self, data: LegSensors, leg: int, angles, rates, odom: Odometry,
                  contacts: Contacts) -> None:
        joint = slice(3 * leg, 3 * leg + 3)
        data.hip_angle, data.knee_angle, data.ankle_angle = angles[joint]
        data.hip_rate, data.knee_rate, data.ankle_rate = rates[joint]
        pose = leg_pose(odom.hip_x, odom.hip_y, odom.pitch, odom.pitch_rate,
                        tuple(angles[joint]), tuple(rates[joint]), self.geometry, self.slope)
        data.thigh_angle, data.shank_angle = pose.thigh_angle, pose.shank_angle
        data.thigh_rate = pose.thigh_rate
        data.heel_height, data.toe_height = pose.heel_height, pose.toe_height
        data.heel_contact, data.toe_contact = contacts.heel[leg], contacts.toe[leg]
        data.normal_force = contacts.normal_force[leg]
