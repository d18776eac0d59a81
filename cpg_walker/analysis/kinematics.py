"""Walker geometry: absolute segment angles and stick points from clinical joint angles."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cpg_walker.common.names import CONTACT_NAMES, JOINT_NAMES, SIDES

__all__ = [
    'FOOT_POINT_NAMES',
    'JOINT_NAMES',
    'Geometry',
    'heel_x',
    'stick_points',
]

#: Contact point order on foot_contacts (the README's topic table).
FOOT_POINT_NAMES = CONTACT_NAMES


@dataclass(frozen=True)
class Geometry:
    """Segment lengths (m) of the walker (DESIGN.md section 2, 60 kg, leg 0.8 m).

    Attributes:
        thigh_m: Hip to knee.
        shank_m: Knee to ankle.
        body_m: Hip to the top of the upper body.
        heel_m: Ankle to heel along the sole.
        toe_m: Ankle to toe along the sole.
    """

    thigh_m: float = 0.4
    shank_m: float = 0.4
    body_m: float = 0.5
    heel_m: float = 0.05
    toe_m: float = 0.15

    @property
    def leg_m(self) -> float:
        """Leg length hip to ankle (m)."""
        return self.thigh_m + self.shank_m


def segment_angles(joints: np.ndarray, pitch: np.ndarray) -> dict[str, np.ndarray]:
    """Absolute segment angles (rad, CCW positive) from clinical joint angles and body pitch.

    Inverts phi_h = th_thigh - th_body, phi_k = th_thigh - th_shank, phi_a = th_foot - th_shank
    (legs from the downward vertical, body from the upward vertical, feet from the horizontal).

    Args:
        joints: (n, 6) joint angles (rad), JOINT_NAMES order.
        pitch: (n,) upper-body pitch (rad, positive = leaning back).

    Returns:
        Arrays 'body', '<side>_thigh', '<side>_shank', '<side>_foot', each of shape (n,).
    """
    out = {'body': pitch}
    for index, side in enumerate(SIDES):
        hip, knee, ankle = (joints[:, 3 * index + j] for j in range(3))
        thigh = hip + pitch
        shank = thigh - knee
        out[f'{side}_thigh'], out[f'{side}_shank'], out[f'{side}_foot'] = (
            thigh, shank, ankle + shank)
    return out


def _down(length: float, angle: np.ndarray) -> np.ndarray:
    return length * np.stack([np.sin(angle), -np.cos(angle)], axis=-1)


def stick_points(
    hip_xy: np.ndarray, pitch: np.ndarray, joints: np.ndarray, geometry: Geometry = Geometry(),
) -> dict[str, np.ndarray]:
    """World positions (m) of the walker's joints and foot ends.

    Args:
        hip_xy: (n, 2) hip position (m).
        pitch: (n,) body pitch (rad).
        joints: (n, 6) joint angles (rad).
        geometry: Segment lengths.

    Returns:
        (n, 2) arrays 'hip', 'head' (top of the body), and per side '<side>_knee',
        '<side>_ankle', '<side>_heel', '<side>_toe'.
    """
    angles = segment_angles(joints, pitch)
    body = angles['body']
    points = {'hip': hip_xy,
              'head': hip_xy + geometry.body_m * np.stack([-np.sin(body), np.cos(body)], -1)}
    for side in SIDES:
        knee = hip_xy + _down(geometry.thigh_m, angles[f'{side}_thigh'])
        ankle = knee + _down(geometry.shank_m, angles[f'{side}_shank'])
        foot = angles[f'{side}_foot']
        along = np.stack([np.cos(foot), np.sin(foot)], axis=-1)
        points[f'{side}_knee'], points[f'{side}_ankle'] = knee, ankle
        points[f'{side}_heel'] = ankle - geometry.heel_m * along
        points[f'{side}_toe'] = ankle + geometry.toe_m * along
    return points


#: The seven segments as (from, to) point names.
STICKS = (('hip', 'head'),
          ('hip', 'left_knee'), ('left_knee', 'left_ankle'), ('left_heel', 'left_toe'),
          ('hip', 'right_knee'), ('right_knee', 'right_ankle'), ('right_heel', 'right_toe'))


def heel_x(
    hip_xy: np.ndarray, pitch: np.ndarray, joints: np.ndarray, side: str,
    geometry: Geometry = Geometry(),
) -> np.ndarray:
    """Heel x (m) of one foot ('left' or 'right')."""
    return stick_points(hip_xy, pitch, joints, geometry)[f'{side}_heel'][:, 0]
