"""Conversions from simulator results to topic values, and the named initial states."""

import dataclasses
import math

import numpy as np
import pytest

from walker_sim import kernels as kn
from walker_sim import messages as mg
from walker_sim.dynamics import Foot, Mode
from walker_sim.errors import CommandError, ParameterError
from walker_sim.initial_states import (
    DROP_HEIGHT,
    initial_state,
    shifted_along_ground,
    standing_state,
)
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import JOINT_NAMES, Event, JointCommands, Walker
from walker_sim.standin import StandInController, orbit_state

SIM = SimParams()
PARAMS = WalkerParams()
TOTAL_WEIGHT = PARAMS.total_mass * PARAMS.gravity
# The orbit state projected onto its constraints (the stored numbers are rounded).
ORBIT = Walker(PARAMS, SIM, orbit_state()).state


def _walk_until_heel_strike(max_steps=800):
    """Step the reference gait; return (result before, result with the heel strike, walker)."""
    walker = Walker(PARAMS, SIM, orbit_state())
    controller = StandInController()
    before = None
    for _ in range(max_steps):
        state = walker.state
        result = walker.step(controller.commands(state))
        if any(e.kind == 'heel_strike' for e in result.events):
            return before, result, walker, controller
        before = result
    raise AssertionError('no heel strike in the reference gait')


def test_joint_positions_are_the_clinical_angles_of_the_orbit_state():
    state = ORBIT
    cmd = JointCommands(np.zeros(6), np.zeros(6))
    position, velocity, effort = mg.joint_state_values(state, SIM, cmd)
    q, qd = state.q, state.qd
    assert position[0] == pytest.approx(q[kn.TH1] - q[kn.THB])  # left hip = leg 1
    assert position[1] == 0.0  # the stance knee is rigid
    assert position[2] == pytest.approx(q[kn.TH1F] - q[kn.TH1])
    assert position[3] == pytest.approx(q[kn.TH2] - q[kn.THB])
    assert position[4] == pytest.approx(q[kn.TH2] - q[kn.TH2S])
    assert position[5] == pytest.approx(q[kn.TH2F] - q[kn.TH2S])
    assert velocity[3] == pytest.approx(qd[kn.TH2] - qd[kn.THB])
    # The bisecting body makes the hip angles opposite.
    assert position[0] == pytest.approx(-position[3], abs=1e-12)
    # Zero stiffness: only damping acts; the hip torque is -c phidot.
    assert effort[3] == pytest.approx(-SIM.damping_hip * velocity[3])


def test_joint_effort_is_the_spring_damper_torque():
    state = ORBIT
    eq = np.array([0.1, 0.2, -0.1, -0.3, 0.5, 0.05])
    k = np.array([100.0, 50.0, 200.0, 120.0, 20.0, 30.0])
    position, velocity, effort = mg.joint_state_values(state, SIM, JointCommands(eq, k))
    _, _, c = mg.leg_arrays(SIM, JointCommands(eq, k), 'left', state.mode)
    expected = k * (eq - position) - c * velocity
    expected[1] = 0.0
    np.testing.assert_allclose(effort, expected, rtol=1e-12, atol=1e-12)
    # Ankle damping follows contact: foot 1 on its heel, foot 2 on its toe.
    assert c[2] == SIM.damping_ankle_contact and c[5] == SIM.damping_ankle_contact


@pytest.mark.parametrize('side', ['left', 'right'])
@pytest.mark.parametrize('feet', [(Foot.HEEL, Foot.TOE), (Foot.FLAT, Foot.AIR),
                                  (Foot.HEEL_SLIDE, Foot.TOE_SLIDE)])
def test_leg_arrays_match_what_the_simulator_applies(side, feet):
    rng = np.random.default_rng(3)
    cmd = JointCommands(rng.uniform(-1, 1, 6), rng.uniform(0, 300, 6))
    state = orbit_state()
    walker = Walker(PARAMS, SIM, state)
    walker.stance = side
    mode = Mode(False, feet[0], feet[1], state.mode.anchors)
    ours = mg.leg_arrays(SIM, cmd, side, mode)
    theirs = walker._leg_arrays(cmd, mode)
    for a, b in zip(ours, theirs):
        np.testing.assert_array_equal(a, b)


def test_left_right_mapping_follows_the_legs_across_a_heel_strike():
    before, after, _, _ = _walk_until_heel_strike()
    assert before.state.stance_side == 'left' and after.state.stance_side == 'right'
    cmd = JointCommands(np.zeros(6), np.zeros(6))
    p0, _, _ = mg.joint_state_values(before.state, SIM, cmd)
    p1, _, _ = mg.joint_state_values(after.state, SIM, cmd)
    # Within one 2 ms period a physical joint moves little although the labels swap.
    hips = [JOINT_NAMES.index('left_hip'), JOINT_NAMES.index('right_hip')]
    assert np.max(np.abs(p1[hips] - p0[hips])) < 0.02
    raw0, _ = kn.joint_angles(before.state.q, before.state.qd)
    raw1, _ = kn.joint_angles(after.state.q, after.state.qd)
    assert abs(raw1[0] - raw0[0]) > 0.3  # hip 1 was the trailing leg, now the leading one
    # The new stance knee (right) is rigid; the left knee is the released trailing knee.
    assert p1[JOINT_NAMES.index('right_knee')] == 0.0
    assert p0[JOINT_NAMES.index('left_knee')] == 0.0


def test_contact_flags_follow_the_stance_side():
    mode = orbit_state().mode  # foot 1 on its heel, foot 2 on its toe
    forces = np.arange(kn.NF_SIZE, dtype=float)
    flags, tangential, normal = mg.contact_values(mode, forces, 'left')
    np.testing.assert_array_equal(flags, [1.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(tangential, [1.0, 3.0, 5.0, 7.0])
    np.testing.assert_array_equal(normal, [2.0, 4.0, 6.0, 8.0])
    flags, tangential, normal = mg.contact_values(mode, forces, 'right')
    np.testing.assert_array_equal(flags, [0.0, 1.0, 1.0, 0.0])
    np.testing.assert_array_equal(normal, [6.0, 8.0, 2.0, 4.0])
    slide = Mode(False, Foot.HEEL_SLIDE, Foot.FLAT)
    flags, _, _ = mg.contact_values(slide, forces, 'left')
    np.testing.assert_array_equal(flags, [1.0, 0.0, 1.0, 1.0])


def test_foot_wrenches_sum_to_the_total_normal_force():
    walker = Walker(PARAMS, SIM, standing_state(PARAMS))
    forces = walker.forces()
    _, _, normal = mg.contact_values(walker.mode, forces, 'left')
    wrenches = mg.foot_wrenches(walker.model, walker.q, forces, 'left')
    total_y = wrenches['left'].force_y + wrenches['right'].force_y
    assert total_y == pytest.approx(np.sum(normal), rel=1e-12)
    # Standing still: the ground carries the whole weight and no net horizontal force.
    assert total_y == pytest.approx(TOTAL_WEIGHT, rel=1e-9)
    assert wrenches['left'].force_x + wrenches['right'].force_x == pytest.approx(0.0, abs=1e-9)
    # Flat feet on level ground: the moment about the ankle is d_t N_toe - d_h N_heel.
    heel, toe = normal[0], normal[1]
    expected = PARAMS.foot_toe * toe - PARAMS.foot_heel * heel
    assert wrenches['left'].torque_z == pytest.approx(expected, rel=1e-9)


def test_foot_wrenches_on_the_stance_side_after_a_heel_strike():
    _, after, walker, _ = _walk_until_heel_strike()
    forces = after.forces
    wrenches = mg.foot_wrenches(walker.model, after.state.q, forces, 'right')
    # Foot 1 (the new stance foot) is the right foot: its normal forces are slots 2 and 4.
    assert wrenches['right'].force_y == pytest.approx(forces[2] + forces[4], rel=1e-12)
    assert wrenches['left'].force_y == pytest.approx(forces[6] + forces[8], rel=1e-12)
    assert wrenches['right'].force_y > 0.0


def test_stick_figure_has_seven_segments_of_the_body_lengths():
    state = orbit_state()
    segments = mg.stick_segments(Walker(PARAMS, SIM, state).model, state.q, 'left')
    assert segments.shape == (len(mg.SEGMENT_NAMES), 2, 2) == (7, 2, 2)
    lengths = dict(zip(mg.SEGMENT_NAMES, np.linalg.norm(segments[:, 1] - segments[:, 0],
                                                        axis=1)))
    assert lengths['body'] == pytest.approx(PARAMS.l_body)
    for side in ('left', 'right'):
        assert lengths[f'{side}_thigh'] == pytest.approx(PARAMS.l_thigh)
        assert lengths[f'{side}_shank'] == pytest.approx(PARAMS.l_shank)
        assert lengths[f'{side}_foot'] == pytest.approx(PARAMS.foot_heel + PARAMS.foot_toe)
    # The left leg is the stance leg: its heel is on the ground, ahead of the hip.
    assert segments[3, 0, 1] == pytest.approx(0.0, abs=1e-6)
    assert segments[3, 0, 0] > state.q[kn.XH]
    ground = mg.ground_segment(0.1, 1.0, 2.0)
    np.testing.assert_allclose(ground, [[-1.0, math.tan(0.1)], [3.0, -3.0 * math.tan(0.1)]])


def test_odometry_quaternion_encodes_the_body_pitch():
    state = orbit_state()
    odom = mg.odometry_values(state.q, state.qd)
    z, w = odom.quaternion_zw
    assert 2.0 * math.atan2(z, w) == pytest.approx(state.q[kn.THB])
    assert odom.x == state.q[kn.XH] and odom.vy == state.qd[kn.YH]


@pytest.mark.parametrize('side', ['left', 'right'])
def test_coordinates_are_rebuilt_from_joint_states_and_odometry(side):
    rng = np.random.default_rng(11)
    q, qd = rng.uniform(-0.5, 0.5, 8), rng.uniform(-2.0, 2.0, 8)
    q[kn.THB] = 0.5 * (q[kn.TH1] + q[kn.TH2])
    state = dataclasses.replace(ORBIT, q=q, qd=qd, stance_side=side)
    position, velocity, _ = mg.joint_state_values(
        state, SIM, JointCommands(np.zeros(6), np.zeros(6)))
    q2, qd2 = mg.coordinates_from_topics(position, velocity, mg.odometry_values(q, qd), side)
    np.testing.assert_allclose(q2, q, atol=1e-15)
    np.testing.assert_allclose(qd2, qd, atol=1e-14)


def test_commands_are_reordered_by_name():
    names = ['right_ankle', 'left_hip', 'right_knee', 'left_knee', 'right_hip', 'left_ankle']
    position = [0.6, 0.1, 0.5, 0.2, 0.4, 0.3]
    effort = [60.0, 10.0, 50.0, 20.0, 40.0, 30.0]
    cmd = mg.command_from_joint_state(names, position, effort, SIM)
    np.testing.assert_array_equal(cmd.equilibrium, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    np.testing.assert_array_equal(cmd.stiffness, [10.0, 20.0, 30.0, 40.0, 50.0, 60.0])
    clamped = mg.command_from_joint_state(JOINT_NAMES, [9.0] * 6, [1e9] * 6, SIM)
    assert clamped.equilibrium[0] == SIM.max_equilibrium
    assert clamped.stiffness[0] == SIM.max_stiffness


@pytest.mark.parametrize('names, position, effort, match', [
    (JOINT_NAMES[:5], [0.0] * 5, [1.0] * 5, 'six joints'),
    (JOINT_NAMES, [0.0] * 5, [1.0] * 6, '6 values'),
    (JOINT_NAMES, [0.0] * 6, [], '6 values'),
    (JOINT_NAMES[:5] + ('left_hip',), [0.0] * 6, [1.0] * 6, 'six joints'),
    (JOINT_NAMES[:5] + ('neck',), [0.0] * 6, [1.0] * 6, 'six joints'),
    (JOINT_NAMES, [0.0, math.nan, 0, 0, 0, 0], [1.0] * 6, 'non-finite'),
    (JOINT_NAMES, [0.0] * 6, [1.0, 1.0, math.inf, 1, 1, 1], 'non-finite'),
    (JOINT_NAMES, [0.0] * 6, [1.0, 1.0, -2.0, 1, 1, 1], '>= 0'),
])
def test_bad_commands_are_rejected(names, position, effort, match):
    with pytest.raises(CommandError, match=match):
        mg.command_from_joint_state(names, position, effort, SIM)


def test_events_are_grouped_by_time_and_carry_the_step_index():
    events = [Event(0.5, 'foot_strike', 'left'),
              Event(0.7, 'heel_strike', 'right', (0.4, -0.1, -0.2)),
              Event(0.7, 'knee_release', 'left', ('at heel strike',)),
              Event(0.8, 'fall', 'right', ('scuff',))]
    groups = mg.event_records(events, step_before=4)
    assert [len(g) for g in groups] == [1, 2, 1]
    first, (strike, release), (fall,) = groups[0][0], groups[1], groups[2]
    assert dict(first.values)['step'] == '4'
    assert dict(strike.values) == {'time': '0.7', 'step': '5', 'heel_position': '0.4',
                                   'heel_velocity_x': '-0.1', 'heel_velocity_y': '-0.2'}
    assert dict(release.values)['step'] == '5' and release.message.endswith('at heel strike')
    assert fall.kind == 'fall' and fall.side == 'right' and 'scuff' in fall.message


def test_standing_state_carries_the_weight_on_flat_feet():
    state = standing_state(PARAMS, t=2.5)
    walker = Walker(PARAMS, SIM, state)
    np.testing.assert_allclose(walker.model.heights(walker.q), 0.0, atol=1e-12)
    np.testing.assert_allclose(walker.q, state.q, atol=1e-12)  # already on its constraints
    _, _, normal = mg.contact_values(walker.mode, walker.forces(), 'left')
    assert np.sum(normal) == pytest.approx(TOTAL_WEIGHT, rel=1e-9)
    assert walker.t == 2.5 and walker.mode.knee_locked


def test_drop_state_starts_in_the_air_and_lands():
    state = initial_state('drop', PARAMS)
    walker = Walker(PARAMS, SIM, state)
    np.testing.assert_allclose(np.min(walker.model.heights(walker.q)), DROP_HEIGHT, atol=1e-12)
    zero = JointCommands(np.zeros(6), np.zeros(6))
    pose, _, _ = mg.joint_state_values(walker.state, SIM, zero)
    hold = JointCommands.checked(pose, np.full(6, 300.0), SIM)
    kinds, landed = [], None
    for _ in range(40):
        result = walker.step(hold)
        kinds += [e.kind for e in result.events]
        if landed is None and 'touchdown' in kinds:
            landed = result.state.t
    # Free fall from 2 cm takes sqrt(2 h / g) = 64 ms.
    assert landed == pytest.approx(math.sqrt(2.0 * DROP_HEIGHT / PARAMS.gravity), abs=0.002)
    assert walker.mode.foot1 == Foot.FLAT and walker.mode.foot2 != Foot.AIR
    assert not walker.fallen


def test_unknown_initial_state_is_a_parameter_error():
    with pytest.raises(ParameterError, match="'crouch' is not one of"):
        initial_state('crouch', PARAMS)


def test_shifted_state_moves_hip_and_anchors_along_the_ground():
    state = ORBIT
    moved = shifted_along_ground(state, PARAMS, 1.5)
    assert moved.q[kn.XH] == pytest.approx(state.q[kn.XH] + 1.5)
    assert moved.mode.anchors[0] == pytest.approx(state.mode.anchors[0] + 1.5)
    walker = Walker(PARAMS, SIM, moved)
    np.testing.assert_allclose(walker.q, moved.q, atol=1e-9)
