"""Absolute segment angles and foot heights from clinical joint angles and the body pitch.

Conventions of DESIGN.md section 2: the body pitch theta_b is measured from the upward
vertical, thigh and shank angles from the downward vertical, the foot from the horizontal,
all counter-clockwise positive (x forward, y up). With the clinical joint angles

    theta_thigh = theta_b + phi_hip,   theta_shank = theta_thigh - phi_knee,
    theta_foot = theta_shank + phi_ankle,

the knee is at hip + l_t (sin theta_thigh, -cos theta_thigh), the ankle l_s further along the
shank, the heel at ankle - d_h (cos theta_foot, sin theta_foot) and the toe at
ankle + d_t (cos theta_foot, sin theta_foot). Heights are signed distances to the ground line
through the world origin, inclined by -slope (slope > 0 goes downhill forward).
"""

from __future__ import annotations

import dataclasses
import math

from cpg_controller.errors import CpgInputError


@dataclasses.dataclass(frozen=True)
class LegGeometry:
    """Segment lengths of one leg (m): DESIGN.md section 2 defaults."""

    thigh: float = 0.4
    shank: float = 0.4
    heel: float = 0.05  # ankle to heel along the sole
    toe: float = 0.15  # ankle to toe along the sole

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not math.isfinite(value) or not 0.0 <= value <= 2.0:
                raise CpgInputError(f'LegGeometry.{f.name} = {value!r} m is outside [0, 2]')


@dataclasses.dataclass(frozen=True)
class LegPose:
    """Reconstructed absolute state of one leg.

    Attributes:
        thigh_angle, shank_angle: rad from the downward vertical.
        foot_angle: rad from the horizontal.
        thigh_rate, shank_rate: rad/s.
        heel_x, toe_x: m, world x.
        heel_height, toe_height: m above the ground.
    """

    thigh_angle: float
    shank_angle: float
    foot_angle: float
    thigh_rate: float
    shank_rate: float
    heel_x: float
    toe_x: float
    heel_height: float
    toe_height: float


def leg_pose(hip_x: float, hip_y: float, body_pitch: float, body_pitch_rate: float,
             joint_angles: tuple[float, float, float], joint_rates: tuple[float, float, float],
             geometry: LegGeometry = LegGeometry(), slope: float = 0.0) -> LegPose:
    """Reconstruct one leg from the hip position, body pitch and its clinical joint angles.

    Args:
        hip_x, hip_y: hip position in the world (m).
        body_pitch: upper-body angle from the upward vertical (rad, CCW = leaning back).
        body_pitch_rate: its rate (rad/s).
        joint_angles: (hip flexion, knee flexion, ankle dorsiflexion) (rad).
        joint_rates: their rates (rad/s).
        geometry: segment lengths.
        slope: ground inclination (rad, positive downhill).

    Returns:
        The leg's pose.

    Raises:
        CpgInputError: a value is not finite.
    """
    values = (hip_x, hip_y, body_pitch, body_pitch_rate, *joint_angles, *joint_rates, slope)
    if len(joint_angles) != 3 or len(joint_rates) != 3:
        raise CpgInputError('joint_angles and joint_rates need 3 values (hip, knee, ankle)')
    if not math.isfinite(math.fsum(values)):  # one NaN or infinity makes the sum so
        raise CpgInputError(f'leg_pose inputs must be finite, got {values}')
    hip, knee, ankle = joint_angles
    thigh = body_pitch + hip
    shank = thigh - knee
    foot = shank + ankle
    ankle_x = hip_x + geometry.thigh * math.sin(thigh) + geometry.shank * math.sin(shank)
    ankle_y = hip_y - geometry.thigh * math.cos(thigh) - geometry.shank * math.cos(shank)
    cos_f, sin_f = math.cos(foot), math.sin(foot)
    heel_x, heel_y = ankle_x - geometry.heel * cos_f, ankle_y - geometry.heel * sin_f
    toe_x, toe_y = ankle_x + geometry.toe * cos_f, ankle_y + geometry.toe * sin_f
    thigh_rate = body_pitch_rate + joint_rates[0]
    return LegPose(
        thigh_angle=thigh, shank_angle=shank, foot_angle=foot, thigh_rate=thigh_rate,
        shank_rate=thigh_rate - joint_rates[1], heel_x=heel_x, toe_x=toe_x,
        heel_height=_height(heel_x, heel_y, slope), toe_height=_height(toe_x, toe_y, slope))


def _height(x: float, y: float, slope: float) -> float:
    """Signed distance (m) of (x, y) above the ground line y = -x tan(slope)."""
    return y * math.cos(slope) + x * math.sin(slope)


def pitch_from_quaternion(z: float, w: float) -> float:
    """Rotation about z (rad) of a planar orientation quaternion (0, 0, z, w).

    Raises:
        CpgInputError: not finite, or not close to unit norm.
    """
    norm = math.hypot(z, w)
    if not (math.isfinite(norm) and abs(norm - 1.0) < 1e-3):
        raise CpgInputError(f'orientation quaternion (z, w) = ({z!r}, {w!r}) is not a unit '
                            'rotation about z')
    return 2.0 * math.atan2(z, w)
