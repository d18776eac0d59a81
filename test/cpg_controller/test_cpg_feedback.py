"""Sensory feedback, gating and heel-strike entrainment of the CPG, term by term."""

import numpy as np
import pytest

from cpg_controller.network import Cpg
from cpg_controller.params import CpgParams
from cpg_controller.signals import JOINT_NAMES, Sensors

J = {name: i for i, name in enumerate(JOINT_NAMES)}


def swinging(sensors, toe_height=0.1):
    """Left leg in stance, right foot in the air."""
    sensors.stance_leg = 'left'
    sensors.left.heel_contact = sensors.left.toe_contact = True
    sensors.right.heel_contact = sensors.right.toe_contact = False
    sensors.right.toe_height = toe_height
    return sensors


def settle(cpg, sensors, seconds=0.3, u_e=0.5, u_s=1.0):
    cmd = None
    for _ in range(int(seconds / 0.002)):
        cmd = cpg.step(sensors, u_e, u_s)
        sensors.heel_strike = False
    return cmd


def test_heel_strike_resets_the_hips_to_the_same_state_whatever_came_before():
    states = []
    for warm_up in (0.3, 1.1):
        cpg = Cpg()
        settle(cpg, Sensors(), warm_up)
        sensors = Sensors(heel_strike=True, heel_strike_leg='right', stance_leg='right')
        cpg.step(sensors, 0.5, 1.0)
        states.append(cpg.state.x[[0, 1, 6, 7, 12, 13, 18, 19]].copy())
    np.testing.assert_allclose(states[0], states[1], atol=1e-12)


def test_partial_reset_moves_the_hips_part_way():
    cpg = Cpg(CpgParams().with_values(hip={'reset_strength': 0.5}))
    settle(cpg, Sensors(), 0.4)
    before = cpg.state.x[[0, 1, 6, 7]].copy()
    full = Cpg()
    settle(full, Sensors(), 0.4)
    strike = dict(heel_strike=True, heel_strike_leg='right', stance_leg='right')
    cpg.step(Sensors(**strike), 0.5, 1.0, 1e-4)
    full.step(Sensors(**strike), 0.5, 1.0, 1e-4)
    target = full.state.x[[0, 1, 6, 7]]
    np.testing.assert_allclose(cpg.state.x[[0, 1, 6, 7]], 0.5 * (before + target), atol=2e-3)


def test_knee_extension_waits_for_both_the_delay_and_the_inter_leg_angle():
    p = CpgParams().knee
    cpg = Cpg()
    sensors = swinging(Sensors(heel_strike=True, heel_strike_leg='left'))
    sensors.right.thigh_angle = p.extension_inter_leg_angle + 0.1  # gate angle met at once
    sensors.time_since_heel_strike = 0.0
    cmd = settle(cpg, sensors, 0.1)
    assert cmd.equilibrium[J['right_knee']] == pytest.approx(0.7213639, abs=0.005)
    sensors.time_since_heel_strike = p.extension_delay + 0.01
    sensors.right.thigh_angle = p.extension_inter_leg_angle - 0.05  # now the angle holds it
    cmd = settle(cpg, sensors, 0.1)
    assert cmd.equilibrium[J['right_knee']] == pytest.approx(0.7213639, abs=0.005)
    sensors.right.thigh_angle = p.extension_inter_leg_angle + 0.05
    cmd = settle(cpg, sensors, 0.1)
    assert cmd.equilibrium[J['right_knee']] == 0.0
    sensors.right.thigh_angle = 0.0  # the gate is latched until the next heel strike
    assert settle(cpg, sensors, 0.1).equilibrium[J['right_knee']] == 0.0


def test_low_swing_toe_flexes_the_swing_knee_and_dorsiflexes_the_swing_ankle():
    p = CpgParams().with_values(knee={'clearance_gain': 10.0},
                                ankle={'clearance_gain': 10.0, 'output_gain': 0.3,
                                       'level_gain': 0.0})
    commands = {}
    for height in (0.1, 0.0):
        cpg = Cpg(p)
        sensors = swinging(Sensors(heel_strike=True, heel_strike_leg='left'), height)
        commands[height] = settle(cpg, sensors, 0.1)
    high, low = commands[0.1].equilibrium, commands[0.0].equilibrium
    # 10 /m x 0.03 m = 0.3 more knee-flexor input: x 2 (follower gain) x 1.5 rad = 0.9 rad,
    # clipped by the knee's 1.2 rad limit.
    assert low[J['right_knee']] == pytest.approx(min(1.2, high[J['right_knee']] + 0.9), abs=0.01)
    assert low[J['right_ankle']] > high[J['right_ankle']] + 0.02
    assert low[J['left_knee']] == high[J['left_knee']]  # stance leg untouched


def test_swing_ankle_holds_the_foot_at_the_level_angle():
    cpg = Cpg()
    sensors = swinging(Sensors())
    for shank in (-0.4, 0.0, 0.3):
        sensors.right.shank_angle = shank
        cmd = cpg.step(sensors, 0.5, 1.0)
        assert cmd.equilibrium[J['right_ankle']] == pytest.approx(
            np.clip(0.1550566 - shank, -0.3, 0.7))


def test_stance_ankle_stiffens_in_dorsiflexion_only_on_the_ground():
    p = CpgParams().with_values(ankle={'dorsiflexion_stiffness': 1000.0,
                                       'dorsiflexion_rate_stiffness': 50.0})
    cpg = Cpg(p)
    sensors = swinging(Sensors())
    base = cpg.output(sensors, 1.0).stiffness[J['left_ankle']]
    sensors.left.ankle_angle, sensors.left.ankle_rate = 0.1, 0.4
    assert cpg.output(sensors, 1.0).stiffness[J['left_ankle']] == pytest.approx(
        base + 1000.0 * 0.1 + 50.0 * 0.4)
    sensors.left.ankle_angle, sensors.left.ankle_rate = -0.1, -0.4  # plantarflexed
    assert cpg.output(sensors, 1.0).stiffness[J['left_ankle']] == pytest.approx(base)
    sensors.left.ankle_angle = 0.1
    sensors.left.heel_contact = sensors.left.toe_contact = False
    assert cpg.output(sensors, 1.0).stiffness[J['left_ankle']] == pytest.approx(base)


def test_hip_rate_feedback_slows_a_fast_flexing_hip():
    cpg = Cpg(CpgParams().with_values(hip={'rate_to_neuron': 0.5}))
    still, moving = Sensors(), Sensors()
    moving.left.hip_rate = 2.0
    start = cpg.state.copy()
    cmd_still = cpg.step(still, 0.5, 1.0)
    cpg.state = start
    cmd_moving = cpg.step(moving, 0.5, 1.0)
    drop = cmd_still.equilibrium[J['left_hip']] - cmd_moving.equilibrium[J['left_hip']]
    direct = 0.0203612 * 2.0  # the output-level derivative term
    assert drop > direct + 1e-4  # the neuron-level term adds to it


def test_stance_ankle_matches_the_foot_at_touchdown_then_relaxes():
    cpg = Cpg()
    sensors = swinging(Sensors(heel_strike=True, heel_strike_leg='left'))
    sensors.left.ankle_angle = -0.155
    first = cpg.step(sensors, 0.5, 1.0).equilibrium[J['left_ankle']]
    sensors.heel_strike = False
    later = settle(cpg, sensors, 0.3).equilibrium[J['left_ankle']]
    assert first == pytest.approx(-0.155, abs=0.003)
    assert later == pytest.approx(0.0212156, abs=2e-3)


def test_hip_stiffnesses_rise_together_through_co_activation_and_coupling():
    p = CpgParams().with_values(stiffness_units={'coactivation_hip': 1.0})
    cpg, sensors = Cpg(p), Sensors()
    k = np.array([cpg.step(sensors, 0.5, 1.0).stiffness for _ in range(1500)])[500:]
    # co-activation y_f + y_e is the same for anti-phase hips, so they co-vary exactly
    assert np.corrcoef(k[:, J['left_hip']], k[:, J['right_hip']])[0, 1] > 0.999
    assert np.ptp(k[:, J['left_hip']]) > 1.0  # N m/rad
    assert np.corrcoef(k[:, J['left_hip']], k[:, J['left_knee']])[0, 1] > 0.8


@pytest.mark.parametrize('coupling', [0.0, 0.5])
def test_raising_one_hip_stiffness_raises_the_other_by_the_coupling(coupling):
    p = CpgParams().with_values(stiffness_units={'hip_left_right': coupling})
    cpg, sensors = Cpg(p), Sensors()
    cpg.state.stiffness_activation[J['left_hip']] = 1.0
    for _ in range(25):  # one time constant
        cmd = cpg.step(sensors, 0.5, 1.0)
    right = cpg.state.stiffness_activation[J['right_hip']]
    if coupling == 0.0:
        assert right == 0.0 and cmd.stiffness[J['right_hip']] == pytest.approx(195.83)
    else:
        assert right > 0.1 and cmd.stiffness[J['right_hip']] > 195.83 + 5.0
    assert cpg.state.stiffness_activation[J['left_knee']] > 0.2  # ipsilateral, +1


def test_washout_shrinks_the_hip_amplitude_after_a_faster_stance_leg():
    cpg = Cpg(CpgParams().with_values(hip={'washout_gain': 1.0}))
    for leg, rate in (('left', -0.40), ('right', -0.50)):
        sensors = Sensors(heel_strike=True, heel_strike_leg=leg, stance_leg=leg)
        sensors.legs()[('left', 'right').index(leg)].thigh_rate = rate
        cpg.step(sensors, 0.5, 1.0)
    assert cpg.state.hip_factor == pytest.approx(1.1)  # 1 - 1.0 (-0.5 - -0.4)


def test_washout_with_a_running_mean_reference_acts_on_the_deviation_from_it():
    cpg = Cpg(CpgParams().with_values(hip={'washout_gain': 1.0,
                                           'washout_reference_rate': 0.25}))
    for leg, rate in (('left', -0.40), ('right', -0.60), ('left', -0.60)):
        sensors = Sensors(heel_strike=True, heel_strike_leg=leg, stance_leg=leg)
        sensors.legs()[('left', 'right').index(leg)].thigh_rate = rate
        cpg.step(sensors, 0.5, 1.0)
    # reference -0.4, then -0.4 + 0.25 (-0.2) = -0.45: the third step's deviation is -0.15
    assert cpg.state.last_stance_rate == pytest.approx(-0.4875)
    assert cpg.state.hip_factor == pytest.approx(1.15)


def test_without_ipsilateral_coupling_the_knee_stiffness_stays_constant():
    p = CpgParams().with_values(stiffness_units={
        'coactivation_hip': 1.0, 'coactivation_knee': 0.0, 'hip_to_knee': 0.0})
    cpg, sensors = Cpg(p), Sensors()
    k = np.array([cpg.step(sensors, 0.5, 1.0).stiffness for _ in range(500)])
    assert np.ptp(k[:, J['left_knee']]) == 0.0
    assert np.ptp(k[:, J['left_hip']]) > 1.0  # N m/rad
