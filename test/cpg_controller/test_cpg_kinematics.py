"""Reconstruction of absolute segment angles and foot heights from joint angles and pitch."""

import math

import pytest

from cpg_controller.errors import CpgInputError
from cpg_controller.kinematics import leg_pose, pitch_from_quaternion

# A state on the stand-in gait's orbit just after heel strike (reference/stand-in-gait.md):
# hip at x = 0, y_h, leg angles theta_1, theta_2, body theta_b, feet theta_1f, theta_2f.
Y_H, TH1, TH2, THB, TH1F, TH2F = 0.778112, 0.261319, -0.234462, 0.013428, 0.105627, 0.0
QD_TH1, QD_THB = -0.442523, -1.118324


def clinical(theta_leg, theta_foot):
    """(hip flexion, knee flexion, ankle dorsiflexion) of a straight leg."""
    return (theta_leg - THB, 0.0, theta_foot - theta_leg)


def test_stand_in_orbit_state_puts_the_new_heel_and_the_old_toe_on_the_ground():
    rates = (QD_TH1 - QD_THB, 0.0, 0.0)
    lead = leg_pose(0.0, Y_H, THB, QD_THB, clinical(TH1, TH1F), rates)
    trail = leg_pose(0.0, Y_H, THB, QD_THB, clinical(TH2, TH2F), (0.0, 0.0, 0.0))
    assert lead.heel_height == pytest.approx(0.0, abs=2e-5)
    assert lead.heel_x == pytest.approx(0.156963, abs=2e-5)
    assert trail.toe_height == pytest.approx(0.0, abs=2e-5)
    assert trail.toe_x == pytest.approx(-0.035855, abs=2e-5)
    assert trail.heel_x == pytest.approx(-0.235855, abs=2e-5)
    assert lead.thigh_angle == pytest.approx(TH1) and lead.shank_angle == pytest.approx(TH1)
    assert lead.foot_angle == pytest.approx(TH1F)
    assert lead.thigh_rate == pytest.approx(QD_TH1)


def test_bent_knee_with_the_foot_following_the_shank_scuffs_and_a_level_foot_clears():
    # DESIGN.md section 3: knee bent 0.6 rad, toe -0.015 m following the shank, +0.070 level.
    # A vertical thigh under a hip at 0.8 m with the knee bent 0.6 rad:
    follow = leg_pose(0.0, 0.8, 0.0, 0.0, (0.0, 0.6, 0.0), (0.0, 0.0, 0.0))
    level = leg_pose(0.0, 0.8, 0.0, 0.0, (0.0, 0.6, 0.6), (0.0, 0.0, 0.0))
    ankle_height = 0.8 - 0.4 - 0.4 * math.cos(0.6)
    assert follow.toe_height == pytest.approx(ankle_height - 0.15 * math.sin(0.6))
    assert level.toe_height == pytest.approx(ankle_height)
    assert follow.shank_angle == pytest.approx(-0.6)  # the shank tips back


def test_slope_measures_heights_normal_to_the_ground():
    pose = leg_pose(1.0, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), slope=0.1)
    ankle_x, ankle_y = 1.0, -0.8
    assert pose.heel_height == pytest.approx(
        ankle_y * math.cos(0.1) + (ankle_x - 0.05) * math.sin(0.1))


def test_bad_inputs_are_rejected():
    with pytest.raises(CpgInputError, match='finite'):
        leg_pose(0.0, math.nan, 0.0, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    with pytest.raises(CpgInputError, match='3 values'):
        leg_pose(0.0, 0.8, 0.0, 0.0, (0.0, 0.0), (0.0, 0.0, 0.0))


def test_pitch_from_a_planar_quaternion():
    assert pitch_from_quaternion(math.sin(0.05), math.cos(0.05)) == pytest.approx(0.1)
    with pytest.raises(CpgInputError, match='unit rotation'):
        pitch_from_quaternion(0.5, 0.5)
