"""Named inputs and outputs of the CPG: sensors per leg, joint commands, unit names.

Angles follow DESIGN.md section 2: clinical joint angles (hip flexion, knee flexion, ankle
dorsiflexion positive, rad); absolute thigh and shank angles from the downward vertical,
counter-clockwise positive (rad), so a positive angle puts the distal end ahead of the
proximal one. Heights are above the ground (m), forces in N.
"""

from __future__ import annotations

import dataclasses
import math
import operator

import numpy as np

from cpg_controller.errors import CpgInputError
from cpg_walker.common.names import JOINT_NAMES, SIDES

LEGS = SIDES
UNIT_NAMES = tuple(f'{name}/{kind}' for kind in ('equilibrium', 'stiffness')
                   for name in JOINT_NAMES)
LEFT, RIGHT = 0, 1
HIP, KNEE, ANKLE = 0, 1, 2
FLEXOR, EXTENSOR = 0, 1
# Leg roles: the leg of the latest heel strike; the other leg with its foot on the ground;
# the other leg with its foot in the air.
STANCE, TRAILING, SWING = 0, 1, 2
ROLE_NAMES = ('stance', 'trailing', 'swing')


def joint_index(leg: int, joint: int) -> int:
    """Index of a joint in JOINT_NAMES order (left hip, knee, ankle, right hip, ...)."""
    return 3 * leg + joint


def leg_index(name: str) -> int:
    """Leg index of 'left' or 'right'.

    Raises:
        CpgInputError: any other name.
    """
    try:
        return LEGS.index(name)
    except ValueError:
        raise CpgInputError(f'leg must be one of {LEGS}, got {name!r}') from None


@dataclasses.dataclass(slots=True)
class LegSensors:
    """What the CPG senses of one leg; the simulator side may refill it in place."""

    hip_angle: float = 0.0  # rad, flexion
    knee_angle: float = 0.0  # rad, flexion
    ankle_angle: float = 0.0  # rad, dorsiflexion
    hip_rate: float = 0.0  # rad/s
    knee_rate: float = 0.0  # rad/s
    ankle_rate: float = 0.0  # rad/s
    thigh_angle: float = 0.0  # rad, absolute, from the downward vertical
    shank_angle: float = 0.0  # rad, absolute, from the downward vertical
    thigh_rate: float = 0.0  # rad/s, absolute
    heel_contact: bool = False
    toe_contact: bool = False
    normal_force: float = 0.0  # N, total on the foot, pushing positive
    heel_height: float = 0.0  # m above the ground
    toe_height: float = 0.0  # m above the ground

    @property
    def in_contact(self) -> bool:
        """True when the heel or the toe touches the ground."""
        return bool(self.heel_contact or self.toe_contact)


_FLOAT_FIELDS = tuple(f.name for f in dataclasses.fields(LegSensors)
                      if f.name not in ('heel_contact', 'toe_contact'))
_get_floats = operator.attrgetter(*_FLOAT_FIELDS)


@dataclasses.dataclass(slots=True)
class Sensors:
    """All sensed state for one control step.

    Attributes:
        left, right: per-leg sensors.
        stance_leg: 'left' or 'right', the leg of the latest heel strike.
        time_since_heel_strike: s since the latest heel strike (>= 0).
        heel_strike: True on the one step in which a heel strike happened.
        heel_strike_leg: the leg that struck ('left'/'right'); read only with heel_strike.
    """

    left: LegSensors = dataclasses.field(default_factory=LegSensors)
    right: LegSensors = dataclasses.field(default_factory=LegSensors)
    stance_leg: str = 'left'
    time_since_heel_strike: float = 0.0
    heel_strike: bool = False
    heel_strike_leg: str = 'left'

    def legs(self) -> tuple[LegSensors, LegSensors]:
        """(left, right), indexable by LEFT and RIGHT."""
        return self.left, self.right

    def check(self) -> None:
        """Validate every field.

        Raises:
            CpgInputError: a value is not finite, a leg name is unknown or a time negative.
        """
        try:
            # Summing is the fast path: one NaN or infinity makes the sum non-finite.
            total = math.fsum(_get_floats(self.left)) + math.fsum(_get_floats(self.right))
        except TypeError:
            total = math.nan
        if not math.isfinite(total):
            for side, leg in zip(LEGS, self.legs()):
                for name, value in zip(_FLOAT_FIELDS, _get_floats(leg)):
                    if not isinstance(value, (int, float)) or not math.isfinite(value):
                        raise CpgInputError(f'sensors.{side}.{name} = {value!r} is not finite')
            raise CpgInputError('sensors: values too large to be physical')
        leg_index(self.stance_leg)
        if self.heel_strike:
            leg_index(self.heel_strike_leg)
        t = self.time_since_heel_strike
        if not isinstance(t, (int, float)) or not math.isfinite(t) or t < 0.0:
            raise CpgInputError(f'sensors.time_since_heel_strike = {t!r} s must be >= 0')


@dataclasses.dataclass(frozen=True)
class JointCommands:
    """Spring equilibrium (rad, clinical) and stiffness (N m/rad), order JOINT_NAMES."""

    equilibrium: np.ndarray
    stiffness: np.ndarray

    def as_dict(self) -> dict[str, tuple[float, float]]:
        """{joint name: (equilibrium rad, stiffness N m/rad)}."""
        return {name: (float(e), float(k))
                for name, e, k in zip(JOINT_NAMES, self.equilibrium, self.stiffness)}


def neuron(leg: int, joint: int, kind: int) -> int:
    """Index of a neuron in the network's 12 (two per joint, JOINT_NAMES order)."""
    return 2 * (3 * leg + joint) + kind


def leg_roles(sensors: Sensors, stance: int) -> tuple[int, int]:
    """Roles (STANCE, TRAILING or SWING) of (left, right) given the stance leg index."""
    roles = []
    for leg, data in enumerate(sensors.legs()):
        if leg == stance:
            roles.append(STANCE)
        else:
            roles.append(TRAILING if data.in_contact else SWING)
    return roles[LEFT], roles[RIGHT]
