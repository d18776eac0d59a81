"""The compiled CPG step and sensor assembly give the pure-Python reference's numbers."""

import math

import numpy as np
import pytest

from cpg_controller import fast_kernels as fk
from cpg_controller import reference as fb
from cpg_controller.assembly import CONTACT_NAMES, parse_contacts, parse_odometry
from cpg_controller.assembly import SensorAssembler
from cpg_controller.compiled import LEG_FIELDS, pack_sensors, unpack_sensors
from cpg_controller.errors import CpgInputError
from cpg_controller.network import Cpg
from cpg_controller.params import CpgParams
from cpg_controller.signals import JOINT_NAMES, LEGS, leg_index, Sensors, STANCE, SWING
from cpg_controller.signals import TRAILING
from cpg_walker.loop import closed_loop

TOL = 1e-12


def random_params(rng):
    """A random admissible parameter set with clearance, push-off and reflexes exercised."""
    push, heel_push = rng.random() < 0.7, rng.random() < 0.7
    return CpgParams().with_values(
        hip={'rate_to_neuron': rng.uniform(0.0, 0.5), 'washout_gain': rng.uniform(0.0, 4.0),
             'washout_reference_rate': 1.0 if rng.random() < 0.5 else rng.uniform(0.1, 0.9),
             'reset_strength': rng.uniform(0.3, 1.0), 'offset': rng.uniform(-0.1, 0.1),
             'rate_to_equilibrium': rng.uniform(0.0, 0.05),
             'swing_flexion': rng.uniform(0.0, 0.3) if rng.random() < 0.7 else 0.0},
        knee={'clearance_gain': rng.uniform(5.0, 30.0), 'hip_coupling': rng.uniform(-1, 1),
              'extension_rate_to_equilibrium': rng.uniform(0.0, 0.1),
              'extension_delay': rng.uniform(0.05, 0.3),
              'extension_inter_leg_angle': rng.uniform(-0.2, 0.5)},
        ankle={'clearance_gain': rng.uniform(0.0, 20.0), 'output_gain': rng.uniform(0.0, 0.3),
               'push_off_offset': -rng.uniform(0.05, 0.3) if push else 0.0,
               'push_off_stiffness': rng.uniform(0.0, 200.0),
               'push_off_height': rng.uniform(0.05, 0.2),
               'push_off_knee_angle': rng.uniform(0.05, 0.3),
               'heel_off_push_offset': -rng.uniform(0.05, 0.4) if heel_push else 0.0,
               'heel_off_push_stiffness': rng.uniform(0.0, 300.0),
               'heel_off_push_rise_tau': 0.0 if rng.random() < 0.3 else rng.uniform(0.005, 0.1),
               'heel_off_height': rng.uniform(0.0, 0.05),
               'dorsiflexion_stiffness': rng.uniform(0.0, 1000.0),
               'dorsiflexion_rate_stiffness': rng.uniform(0.0, 50.0),
               'drive_gain_stance': rng.uniform(-0.4, 0.4),
               'drive_gain_trailing': rng.uniform(-0.2, 0.2),
               'level_gain': rng.uniform(0.5, 1.0), 'rate_to_equilibrium': rng.uniform(0, 0.02),
               'touchdown_match_gain': rng.uniform(0.5, 1.0),
               'swing_match_gain': rng.uniform(0.0, 1.0) if rng.random() < 0.7 else 0.0,
               'swing_match_tau': rng.uniform(0.01, 0.3)},
        stiffness_units={'coactivation_hip': rng.uniform(0.0, 1.0),
                         'coactivation_knee': rng.uniform(0.0, 1.0),
                         'coactivation_ankle': rng.uniform(0.0, 1.0)})


def random_sensors(rng):
    """Sensors that visit every role, heel strikes, the knee gate and the push-off test."""
    sensors = Sensors()
    for leg in sensors.legs():
        for name in ('hip_angle', 'ankle_angle', 'thigh_angle', 'shank_angle'):
            setattr(leg, name, rng.uniform(-0.8, 0.8))
        leg.knee_angle = rng.uniform(0.0, 0.4) if rng.random() < 0.5 else rng.uniform(0, 1.2)
        for name in ('hip_rate', 'knee_rate', 'ankle_rate', 'thigh_rate'):
            setattr(leg, name, rng.uniform(-5.0, 5.0))
        leg.heel_contact, leg.toe_contact = bool(rng.random() < 0.4), bool(rng.random() < 0.4)
        leg.normal_force = rng.uniform(0.0, 1200.0)
        leg.toe_height, leg.heel_height = rng.uniform(-0.01, 0.1), rng.uniform(-0.01, 0.3)
    sensors.stance_leg = LEGS[rng.integers(2)]
    sensors.time_since_heel_strike = rng.uniform(0.0, 0.6)
    sensors.heel_strike = bool(rng.random() < 0.1)
    sensors.heel_strike_leg = sensors.stance_leg
    return sensors


def state_vector(cpg):
    st = cpg.state
    return np.concatenate((st.x, [st.stance_leg, *st.knee_extending, *st.touchdown[0],
                                  *st.touchdown[1], st.hip_factor, st.last_stance_rate,
                                  st.push_off_latched, st.push_off_level, *st.swinging,
                                  *st.swing_match[0], *st.swing_match[1]]))


def assert_same(cmd, ref_cmd, cpg, ref):
    np.testing.assert_allclose(cmd.equilibrium, ref_cmd.equilibrium, rtol=0, atol=TOL)
    np.testing.assert_allclose(cmd.stiffness, ref_cmd.stiffness, rtol=0, atol=TOL)
    np.testing.assert_allclose(cpg.unit_outputs, ref.unit_outputs, rtol=0, atol=TOL)
    np.testing.assert_allclose(state_vector(cpg), state_vector(ref), rtol=0, atol=TOL)


def test_compiled_step_matches_the_reference_at_random_states_and_parameters():
    rng = np.random.default_rng(11)
    seen = {'roles': set(), 'strikes': 0, 'gate_opened': 0, 'push': {True: 0, False: 0},
            'clearance': 0, 'heel_off': 0, 'rising': 0, 'swing_starts': 0}
    for _ in range(30):
        p = random_params(rng)
        ref, fast, packed = (Cpg(p, reference=True), Cpg(p), Cpg(p))
        buffer = np.zeros(fk.N_SENSORS)
        for _ in range(120):
            sensors = random_sensors(rng)
            u_e, u_s, dt = rng.uniform(0.2, 1.0), rng.uniform(0.5, 2.5), rng.uniform(1e-4, 0.02)
            gates, swinging = list(ref.state.knee_extending), list(ref.state.swinging)
            if rng.random() < 0.1:
                ref_cmd = ref.output(sensors, u_s)
                cmd, cmd_packed = fast.output(sensors, u_s), packed.output_packed(
                    pack_sensors(sensors, buffer), u_s)
            else:
                ref_cmd = ref.step(sensors, u_e, u_s, dt)
                cmd = fast.step(sensors, u_e, u_s, dt)
                cmd_packed = packed.step_packed(pack_sensors(sensors, buffer), u_e, u_s, dt)
            assert_same(cmd, ref_cmd, fast, ref)
            assert_same(cmd_packed, ref_cmd, packed, ref)
            roles = fb.leg_roles(sensors, leg_index(sensors.stance_leg))
            seen['roles'].update(roles)
            seen['strikes'] += sensors.heel_strike
            seen['gate_opened'] += sum(ref.state.knee_extending) > sum(gates)
            seen['push'][fb.push_off_active(ref.constants, sensors, roles)] += 1
            seen['heel_off'] += ref.state.push_off_level == 1.0
            seen['swing_starts'] += sum(ref.state.swinging) > sum(swinging) and any(
                abs(lag[1]) > 1e-3 for lag in ref.state.swing_match)
            seen['rising'] += 0.0 < ref.state.push_off_level < 1.0
            seen['clearance'] += SWING in roles and min(
                leg.toe_height for leg in sensors.legs()) < p.knee.clearance_reference
    assert seen['roles'] == {STANCE, TRAILING, SWING}
    assert seen['strikes'] > 100 and seen['gate_opened'] > 50 and seen['clearance'] > 100
    assert seen['push'][True] > 50 and seen['push'][False] > 500
    assert seen['heel_off'] > 100 and seen['rising'] > 100 and seen['swing_starts'] > 100


def random_raw(rng):
    position, velocity = rng.uniform(-0.8, 0.8, 6), rng.uniform(-5.0, 5.0, 6)
    pitch = rng.uniform(-0.3, 0.3)
    odom = (rng.uniform(-5.0, 5.0), rng.uniform(0.6, 0.9), math.sin(0.5 * pitch),
            math.cos(0.5 * pitch), rng.uniform(-2.0, 2.0))
    flags = (rng.random(4) < 0.5).astype(float)
    forces = rng.uniform(0.0, 600.0, 4)
    return position, velocity, odom, flags, forces


def sensor_values(sensors):
    values = [getattr(leg, name) for leg in sensors.legs() for name in LEG_FIELDS]
    return values, (sensors.stance_leg, sensors.time_since_heel_strike, sensors.heel_strike,
                    sensors.heel_strike_leg if sensors.heel_strike else None)


@pytest.mark.parametrize('slope', [0.0, 0.05])
def test_compiled_assembly_matches_the_reference(slope):
    rng = np.random.default_rng(5)
    ref = SensorAssembler(stance_leg='right', slope=slope, reference=True)
    fast = SensorAssembler(stance_leg='right', slope=slope)
    packer = SensorAssembler(stance_leg='right', slope=slope)
    order = rng.permutation(6)
    names = [JOINT_NAMES[i] for i in order]
    for k in range(200):
        stamp = 2_000_000 * k
        if rng.random() < 0.1:
            side = LEGS[rng.integers(2)]
            for assembler in (ref, fast, packer):
                assembler.add_heel_strike(stamp - 500_000, side)
        position, velocity, odom, flags, forces = random_raw(rng)
        objects = (parse_odometry(stamp, *odom), parse_contacts(stamp, CONTACT_NAMES, flags,
                                                                forces))
        expected = ref.build(stamp, names, position[order], velocity[order], *objects)
        built = fast.build(stamp, names, position[order], velocity[order], *objects)
        packed = packer.pack(stamp, JOINT_NAMES, position, velocity, odom, CONTACT_NAMES,
                             flags, forces)
        want_values, want_step = sensor_values(expected)
        for sensors in (built, unpack_sensors(packed)):
            values, step = sensor_values(sensors)
            np.testing.assert_allclose(values, want_values, rtol=0, atol=TOL)
            assert step == want_step


def test_pack_rejects_bad_values_and_consumes_nothing():
    assembler = SensorAssembler()
    assembler.add_heel_strike(1000, 'right')
    position, velocity, odom, flags, forces = random_raw(np.random.default_rng(2))
    good = assembler.pack(0, JOINT_NAMES, position, velocity, odom, CONTACT_NAMES, flags,
                          forces).copy()
    nan_at = lambda a, i: np.where(np.arange(len(a)) == i, math.nan, a)  # noqa: E731
    bad_cases = [
        (JOINT_NAMES, nan_at(position, 2), velocity, odom, flags, forces, 'joint_states'),
        (JOINT_NAMES, position, velocity[:5], odom, flags, forces, 'velocity'),
        (JOINT_NAMES[:5], position[:5], velocity[:5], odom, flags, forces, 'missing'),
        (JOINT_NAMES, position, velocity, (math.inf, *odom[1:]), flags, forces, 'odom'),
        (JOINT_NAMES, position, velocity, (*odom[:2], 0.5, 0.5, odom[4]), flags, forces,
         'quaternion'),
        (JOINT_NAMES, position, velocity, odom, flags, nan_at(forces, 1), 'foot_contacts'),
        (JOINT_NAMES, position, ['a'] * 6, odom, flags, forces, 'numbers'),
    ]
    for names, pos, vel, pose, fl, fo, match in bad_cases:
        with pytest.raises(CpgInputError, match=match):
            assembler.pack(2000, names, pos, vel, pose, CONTACT_NAMES, fl, fo)
        assert assembler._pending == [(1000, 1)] and assembler.last_strike_ns is None
        np.testing.assert_array_equal(assembler._packed, good)


@pytest.mark.parametrize('slot, value, match', [
    (fk.LEG_BASE[1] + fk.S_HIP_RATE, math.nan, 'non-finite'),
    (fk.S_STANCE_LEG, 2.0, 'leg'), (fk.S_HEEL_STRIKE_LEG, 0.5, 'leg'),
    (fk.S_TIME_SINCE_STRIKE, -0.1, 'negative')])
def test_step_packed_rejects_bad_sensors_and_changes_nothing(slot, value, match):
    cpg = Cpg()
    packed = pack_sensors(Sensors(), np.zeros(fk.N_SENSORS))
    cpg.step_packed(packed, 0.5, 1.0)
    before, units = state_vector(cpg), cpg.unit_outputs
    offsets = cpg.constants.ankle_offset
    packed[slot] = value
    with pytest.raises(CpgInputError, match=match):
        cpg.step_packed(packed, 0.9, 1.0)
    with pytest.raises(CpgInputError, match=match):
        cpg.output_packed(packed, 1.0)
    np.testing.assert_array_equal(state_vector(cpg), before)
    assert cpg.unit_outputs == units and cpg.constants.ankle_offset == offsets
    with pytest.raises(CpgInputError, match='shape'):
        cpg.step_packed(packed[:-1].copy(), 0.5, 1.0)
    with pytest.raises(CpgInputError, match='u_s'):
        cpg.output_packed(pack_sensors(Sensors(), np.zeros(fk.N_SENSORS)), 9.0)


class ReferenceLoop(closed_loop.ClosedLoop):
    """The closed loop through Sensors objects and the pure-Python CPG and assembly."""

    def __init__(self, **args):
        super().__init__(**args)
        self.cpg.reference = self.assembler.reference = True

    def _control(self):
        state = self.walker.state
        ns = closed_loop.stamp_ns(state.t)
        m = closed_loop.messages
        position, velocity, _ = m.joint_state_values(state, self.sim, self.command)
        flags, _, normal = m.contact_values(state.mode, self.forces, state.stance_side)
        odom = m.odometry_values(state.q, state.qd)
        sensors = self.assembler.build(
            ns, JOINT_NAMES, position, velocity,
            parse_odometry(ns, odom.x, odom.y, *odom.quaternion_zw, odom.pitch_rate),
            parse_contacts(ns, CONTACT_NAMES, flags, normal))
        if self.last_ns is None:
            cmd = self.cpg.output(sensors, self.drive[1])
        else:
            dt = min((ns - self.last_ns) * 1e-9, self.cpg.params.timing.max_step)
            cmd = self.cpg.step(sensors, self.drive[0], self.drive[1], dt)
        self.last_ns = ns
        return m.command_from_joint_state(JOINT_NAMES, cmd.equilibrium.tolist(),
                                          cmd.stiffness.tolist(), self.sim)


def test_ten_second_walk_has_the_reference_heel_strike_times(monkeypatch):
    fast = closed_loop.run(10.0, record_every=0)
    monkeypatch.setattr(closed_loop, 'ClosedLoop', ReferenceLoop)
    ref = closed_loop.run(10.0, record_every=0)
    assert not fast.fell and not ref.fell and len(ref.strike_time) >= 10
    assert fast.strike_side == ref.strike_side
    np.testing.assert_allclose(fast.strike_time, ref.strike_time, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.final.cpg.x, ref.final.cpg.x, rtol=0, atol=1e-9)
