"""Build the CPG's Sensors from the simulator's topics (plain values, no ROS types).

joint_states gives clinical angles and rates only; the absolute thigh and shank angles and the
heel and toe heights come from odom (hip position, body pitch) through kinematics.leg_pose.
foot_contacts gives the contact flags and normal forces, gait_events the heel strikes. A step
is built only from an odom and a foot_contacts message with the joint_states message's stamp
(integer nanoseconds), so a run does not depend on the order in which topics arrive.
SensorAssembler.pack is the fast path: the raw values of one stamp straight to packed sensors
(fast_kernels layout) for Cpg.step_packed; build computes the same values with the same
compiled kernel, or with kinematics.leg_pose when the assembler is built with reference=True.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

from cpg_controller import fast_kernels as fk
from cpg_controller.compiled import unpack_sensors
from cpg_controller.errors import CpgInputError
from cpg_controller.kinematics import leg_pose, LegGeometry, pitch_from_quaternion
from cpg_controller.signals import JOINT_NAMES, leg_index, LEGS, LegSensors, Sensors
from cpg_walker.common.names import CONTACT_NAMES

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


def _ordered(names: Sequence[str], values: Sequence[float], wanted: Sequence[str],
             what: str) -> Sequence[float]:
    """values when names are exactly the wanted ones in order, else by_name (checked)."""
    if (names is wanted or tuple(names) == wanted) and len(values) == len(wanted):
        return values
    return by_name(names, values, wanted, what)


_RAW_GROUPS = {
    fk.BAD_JOINTS: ('joint_states', fk.R_POSITION, fk.R_HIP_X),
    fk.BAD_ODOM: ('odom', fk.R_HIP_X, fk.R_FLAGS),
    fk.BAD_CONTACTS: ('foot_contacts', fk.R_FLAGS, fk.R_THIGH),
}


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
                 slope: float = 0.0, reference: bool = False) -> None:
        """Start with no heel strike seen.

        Args:
            geometry: segment lengths (m).
            stance_leg: stance leg until the first heel strike.
            slope: ground inclination (rad, positive downhill).
            reference: build with kinematics.leg_pose (pure Python) instead of the compiled
                kernel; both give the same sensors.
        """
        self.geometry, self.slope = geometry, slope
        self.stance_leg = leg_index(stance_leg)
        self.last_strike_ns: int | None = None
        self._pending: list[tuple[int, int]] = []  # (stamp ns, leg) of unseen heel strikes
        self.reference = reference
        self._raw = np.zeros(fk.N_RAW)
        self._raw[fk.R_THIGH:fk.R_SLOPE + 1] = (geometry.thigh, geometry.shank, geometry.heel,
                                                geometry.toe, slope)
        self._packed = np.zeros(fk.N_SENSORS)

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
        if self.reference:
            return self._build_reference(stamp, angles, rates, odom, contacts)
        raw = self._raw
        raw[fk.R_POSITION:fk.R_POSITION + 6] = angles
        raw[fk.R_VELOCITY:fk.R_VELOCITY + 6] = rates
        raw[fk.R_HIP_X:fk.R_PITCH_RATE + 1] = (odom.hip_x, odom.hip_y, odom.pitch,
                                               odom.pitch_rate)
        # Contacts holds each foot's total force; the kernel adds heel and toe, so 0 + total.
        raw[fk.R_FLAGS:fk.R_FORCES + 4] = (
            contacts.heel[0], contacts.toe[0], contacts.heel[1], contacts.toe[1],
            contacts.normal_force[0], 0.0, contacts.normal_force[1], 0.0)
        return unpack_sensors(self._assemble(stamp))

    def pack(self, stamp: int, names: Sequence[str], position: Sequence[float],
             velocity: Sequence[float], odom: Sequence[float], contact_names: Sequence[str],
             flags: Sequence[float], forces: Sequence[float]) -> np.ndarray:
        """Packed sensors (fast_kernels layout) from one stamp's raw topic values.

        The same checks and values as parse_odometry, parse_contacts and build, without the
        intermediate objects, for Cpg.step_packed and Cpg.output_packed.

        Args:
            stamp: the stamp of all three messages (ns).
            names, position, velocity: joint_states (rad, rad/s).
            odom: (x m, y m, orientation z, orientation w, angular z rad/s) of odom.
            contact_names, flags, forces: foot_contacts name, position (1 = in contact) and
                effort (normal force, N).

        Returns:
            The assembler's packed-sensor array, overwritten by its next pack or build.

        Raises:
            CpgInputError: missing names, wrong lengths, non-numbers, non-finite values or a
                non-unit quaternion; nothing is consumed then.
        """
        raw = self._raw
        try:
            if not (names is JOINT_NAMES and len(position) == 6 and len(velocity) == 6):
                position = _ordered(names, position, JOINT_NAMES, 'joint_states.position')
                velocity = _ordered(names, velocity, JOINT_NAMES, 'joint_states.velocity')
            if not (contact_names is CONTACT_NAMES and len(flags) == 4 and len(forces) == 4):
                flags = _ordered(contact_names, flags, CONTACT_NAMES, 'foot_contacts.position')
                forces = _ordered(contact_names, forces, CONTACT_NAMES, 'foot_contacts.effort')
            raw[fk.R_POSITION:fk.R_POSITION + 6] = position
            raw[fk.R_VELOCITY:fk.R_VELOCITY + 6] = velocity
            raw[fk.R_FLAGS:fk.R_FLAGS + 4] = flags
            raw[fk.R_FORCES:fk.R_FORCES + 4] = forces
            x, y, qz, qw, pitch_rate = odom
            raw[fk.R_HIP_X], raw[fk.R_HIP_Y], raw[fk.R_PITCH_RATE] = x, y, pitch_rate
            raw[fk.R_PITCH] = pitch_from_quaternion(qz, qw)
        except CpgInputError:
            raise
        except (TypeError, ValueError) as err:
            raise CpgInputError(f'sensor values must be numbers of the right count: {err}'
                                ) from None
        return self._assemble(stamp)

    @property
    def raw(self) -> np.ndarray:
        """The raw topic values (fast_kernels R_* layout) that pack_raw assembles.

        A caller that has the topic values as numbers fills this array in place (joint
        angles rad and rates rad/s in JOINT_NAMES order, hip x, y m, pitch rad, pitch rate
        rad/s, CONTACT_NAMES flags and normal forces N) and then calls pack_raw; the
        geometry slots (R_THIGH ...) must be left alone.
        """
        return self._raw

    @property
    def packed(self) -> np.ndarray:
        """The packed-sensor array that pack, pack_raw and build overwrite."""
        return self._packed

    @property
    def waiting(self) -> bool:
        """Whether a heel strike added by add_heel_strike is not consumed yet."""
        return bool(self._pending)

    def pack_raw(self, stamp: int) -> np.ndarray:
        """Packed sensors of the values in `raw` at stamp (ns), as pack after its parsing.

        Raises:
            CpgInputError: a non-finite value; nothing is consumed then.
        """
        return self._assemble(stamp)

    def _assemble(self, stamp: int) -> np.ndarray:
        """Packed sensors of the raw values; heel strikes are consumed only on success."""
        due = [event for event in self._pending if event[0] <= stamp] if self._pending else ()
        last, stance = max(due) if due else (self.last_strike_ns, self.stance_leg)
        since = 0.0 if last is None else max(0.0, (stamp - last) * 1e-9)
        status = fk.assemble(self._raw, self._packed, stance, since, bool(due))
        if status != fk.OK:
            what, first, stop = _RAW_GROUPS[status]
            raise CpgInputError(f'{what} has non-finite values: '
                                f'{self._raw[first:stop].tolist()}')
        if due:
            self._pending = [event for event in self._pending if event[0] > stamp]
            self.last_strike_ns, self.stance_leg = last, stance
        return self._packed

    def _build_reference(self, stamp: int, angles: list[float], rates: list[float],
                         odom: Odometry, contacts: Contacts) -> Sensors:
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
