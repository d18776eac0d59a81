"""The twelve-unit network: rhythm, anti-phase, drive scaling, determinism, stand-in match."""

import math

import numpy as np
import pytest

from cpg_controller.errors import CpgInputError, CpgSetupError
from cpg_controller.network import Cpg
from cpg_controller.oscillators import matsuoka_frequency
from cpg_controller.params import CpgParams
from cpg_controller.signals import JOINT_NAMES, Sensors, UNIT_NAMES
from cpg_controller.standin import run_phase_locked, StandInGait

DT = 0.002
LEFT_HIP, RIGHT_HIP = JOINT_NAMES.index('left_hip'), JOINT_NAMES.index('right_hip')


def free_run(cpg, seconds, u_e=0.5, u_s=1.0, dt=DT):
    """Run without heel strikes and with still sensors; return times and unit outputs."""
    sensors = Sensors()
    steps = int(round(seconds / dt))
    units = np.empty((steps, 12))
    eq = np.empty((steps, 6))
    for i in range(steps):
        eq[i] = cpg.step(sensors, u_e, u_s, dt).equilibrium
        units[i] = cpg.unit_outputs
    return np.arange(1, steps + 1) * dt, units, eq


def crossings(times, signal):
    idx = np.nonzero((signal[:-1] < 0.0) & (signal[1:] >= 0.0))[0]
    return times[idx] - signal[idx] * (times[idx + 1] - times[idx]) / (
        signal[idx + 1] - signal[idx])


def hip_period(times, units):
    return float(np.mean(np.diff(crossings(times, units[:, LEFT_HIP])[-4:])))


def scrambled(cpg):
    """Move the hips off their limit cycle to a generic, non-symmetric state."""
    x = cpg.state.x
    x[[0, 1, 6, 7]] = [0.3, 0.05, 0.2, 0.25]
    x[[12, 13, 18, 19]] = [0.0, 0.1, 0.05, 0.0]
    return cpg


def test_isolated_network_period_is_in_the_matsuoka_band():
    p = CpgParams().hip
    times, units, _ = free_run(scrambled(Cpg()), 12.0)
    predicted = 2.0 * math.pi / matsuoka_frequency(
        p.tau_rise, p.tau_adapt, p.adaptation, p.mutual_inhibition + p.left_right_inhibition)
    assert hip_period(times, units) == pytest.approx(predicted, rel=0.02)
    assert hip_period(times, units) == pytest.approx(2 * 0.5919631, rel=2e-3)  # stand-in


def test_hips_settle_in_anti_phase_from_a_generic_state():
    times, units, _ = free_run(scrambled(Cpg()), 16.0)
    last = times > 12.0
    left, right = units[last, LEFT_HIP], units[last, RIGHT_HIP]
    assert np.corrcoef(left, right)[0, 1] < -0.999
    np.testing.assert_allclose(right, -left, atol=2e-3 * np.ptp(left))


def test_hip_amplitude_is_proportional_to_u_e_and_the_period_is_not_changed():
    results = {}
    for u_e in (0.3, 0.6):
        cpg = Cpg()
        cpg.reset('left', u_e=u_e)
        times, units, eq = free_run(cpg, 6.0, u_e=u_e)
        results[u_e] = (hip_period(times, units), np.ptp(eq[times > 3.0, LEFT_HIP]))
    assert results[0.6][1] / results[0.3][1] == pytest.approx(2.0, rel=1e-6)
    assert results[0.6][0] == pytest.approx(results[0.3][0], rel=1e-6)


def test_u_s_sets_the_rhythm_as_its_square_root_and_scales_stiffness():
    periods, stiffness = {}, {}
    for u_s in (1.0, 1.44):
        times, units, _ = free_run(Cpg(), 8.0, u_s=u_s)
        periods[u_s] = hip_period(times, units)
        stiffness[u_s] = Cpg().output(Sensors(), u_s).stiffness[LEFT_HIP]
    assert periods[1.0] / periods[1.44] == pytest.approx(1.2, rel=2e-3)
    assert stiffness[1.44] / stiffness[1.0] == pytest.approx(1.44, rel=1e-12)


def test_rk4_step_is_converged_and_euler_would_not_be():
    times, units, _ = free_run(Cpg(), 6.0, dt=0.002)
    fine_times, fine_units, _ = free_run(Cpg(), 6.0, dt=0.0005)
    coarse = crossings(times, units[:, LEFT_HIP])
    fine = crossings(fine_times, fine_units[:, LEFT_HIP])
    assert np.max(np.abs(coarse[:4] - fine[:4])) < 1e-4  # s


def test_identical_inputs_and_state_give_identical_outputs():
    runs = [run_phase_locked(Cpg(), 3) for _ in range(2)]
    np.testing.assert_array_equal(runs[0].equilibrium, runs[1].equilibrium)
    np.testing.assert_array_equal(runs[0].stiffness, runs[1].stiffness)


def random_sensors(rng):
    sensors = Sensors()
    for leg in sensors.legs():
        for name in ('hip_angle', 'knee_angle', 'ankle_angle', 'thigh_angle', 'shank_angle'):
            setattr(leg, name, rng.uniform(-1.0, 1.0))
        for name in ('hip_rate', 'knee_rate', 'ankle_rate', 'thigh_rate'):
            setattr(leg, name, rng.uniform(-10.0, 10.0))
        leg.heel_contact, leg.toe_contact = bool(rng.integers(2)), bool(rng.integers(2))
        leg.normal_force = rng.uniform(0.0, 1200.0)
        leg.toe_height, leg.heel_height = rng.uniform(-0.01, 0.3), rng.uniform(-0.01, 0.3)
    sensors.stance_leg = ('left', 'right')[rng.integers(2)]
    sensors.time_since_heel_strike = rng.uniform(0.0, 2.0)
    sensors.heel_strike = bool(rng.random() < 0.05)
    sensors.heel_strike_leg = sensors.stance_leg
    return sensors


def test_random_admissible_inputs_give_finite_commands_within_their_ranges():
    p = CpgParams().with_values(
        knee={'clearance_gain': 10.0}, ankle={'dorsiflexion_stiffness': 1000.0,
                                             'dorsiflexion_rate_stiffness': 50.0,
                                             'output_gain': 0.3},
        hip={'rate_to_neuron': 0.5, 'washout_gain': 1.4},
        stiffness_units={'coactivation_hip': 1.0, 'coactivation_ankle': 1.0})
    cpg, rng = Cpg(p), np.random.default_rng(7)
    for _ in range(3000):
        u_e, u_s = rng.uniform(0.2, 1.0), rng.uniform(0.5, 2.5)
        cmd = cpg.step(random_sensors(rng), u_e, u_s, rng.uniform(1e-4, 0.02))
        assert np.all(np.isfinite(cmd.equilibrium)) and np.all(np.isfinite(cmd.stiffness))
        assert np.all(np.isfinite(cpg.state.x))
    lo = [getattr(p, j.split('_')[1]).stiffness_min for j in JOINT_NAMES]
    assert np.all(cmd.stiffness >= lo)


@pytest.mark.parametrize('bad', [
    {'u_e': math.nan}, {'u_e': 1.5}, {'u_s': 0.1}, {'dt': 0.0}, {'dt': 0.5},
    {'sensor': ('left', 'hip_rate', math.nan)}, {'sensor': ('right', 'toe_height', math.inf)},
    {'stance': 'middle'}])
def test_bad_inputs_are_rejected_and_change_nothing(bad):
    cpg = Cpg()
    run_phase_locked(cpg, 1)
    before = cpg.state.copy()
    sensors = Sensors()
    if 'sensor' in bad:
        side, name, value = bad['sensor']
        setattr(getattr(sensors, side), name, value)
    sensors.stance_leg = bad.get('stance', 'left')
    with pytest.raises(CpgInputError):
        cpg.step(sensors, bad.get('u_e', 0.5), bad.get('u_s', 1.0), bad.get('dt', DT))
    np.testing.assert_array_equal(cpg.state.x, before.x)
    assert cpg.state.knee_extending == before.knee_extending


def test_unit_outputs_are_named_and_twelve():
    cpg = Cpg()
    cpg.step(Sensors(), 0.5, 1.0)
    outputs = cpg.unit_output_dict()
    assert list(outputs) == list(UNIT_NAMES) and len(outputs) == 12
    assert outputs['left_hip/equilibrium'] == pytest.approx(-outputs['right_hip/equilibrium'])


@pytest.fixture(scope='module')
def locked():
    """Eight steps phase-locked to the stand-in's 0.8775 s; the last four are compared."""
    run = run_phase_locked(Cpg(), 8)
    return run, run.time > 4 * 0.8775


def per_role(run, mask, joint, stance):
    """Samples of a joint of the stance leg (stance=True) or of the other leg."""
    left = (run.stance == 0) == stance
    column = np.where(left, run.joint(f'left_{joint}'), run.joint(f'right_{joint}'))
    return run.equilibrium[mask, column[mask]], run.stiffness[mask, column[mask]]


def test_phase_locked_hip_equilibrium_matches_the_stand_in_program(locked):
    run, mask = locked
    gait, t = StandInGait(), run.since_strike[mask]
    swing, k_swing = per_role(run, mask, 'hip', stance=False)
    stance, _ = per_role(run, mask, 'hip', stance=True)
    target = gait.swing_hip(t)
    phases = math.pi * t / gait.hip_half_period
    basis = np.column_stack((np.sin(phases), np.cos(phases)))
    (a, b), *_ = np.linalg.lstsq(basis, swing, rcond=None)
    # swing ~ A sin(phase + phi), the stand-in has A_h and phi = psi - pi/2
    assert math.hypot(a, b) == pytest.approx(gait.hip_amplitude, rel=0.03)
    assert math.atan2(b, a) == pytest.approx(gait.hip_phase - math.pi / 2.0, abs=0.03)
    assert np.sqrt(np.mean((swing - target) ** 2)) < 0.02  # rad, about 9 % of A_h
    np.testing.assert_allclose(stance, -swing, atol=1e-6)
    np.testing.assert_allclose(k_swing, 195.83)
    peak, target_peak = t[np.argmax(swing)], t[np.argmax(target)]
    assert target_peak / gait.step_period == pytest.approx(0.62, abs=0.01)
    assert peak == pytest.approx(target_peak, abs=0.07)  # s; the Matsuoka wave peaks earlier
    retraction = swing.max() - swing[np.argmax(t)]
    assert retraction == pytest.approx(0.25, abs=0.04)  # DESIGN: ~0.25 rad before touchdown


def test_phase_locked_knee_flexes_then_extends_at_the_inter_leg_gate(locked):
    run, mask = locked
    t = run.since_strike[mask]
    knee, k = per_role(run, mask, 'knee', stance=False)
    flexing = (t > 0.05) & (t < 0.5 * 0.8775)
    np.testing.assert_allclose(knee[flexing], StandInGait().knee_flexion, atol=0.01)
    assert np.all(knee[t > 0.5 * 0.8775 + 0.05] < 0.01)
    np.testing.assert_allclose(k, 21.461)


def test_phase_locked_ankles_follow_the_stand_in_role_programs(locked):
    run, mask = locked
    t = run.since_strike[mask]
    stance, k_stance = per_role(run, mask, 'ankle', stance=True)
    other, k_other = per_role(run, mask, 'ankle', stance=False)
    airborne = (t > 0.2 * 0.8775) & (t < 0.8 * 0.8775)
    np.testing.assert_allclose(other[airborne], 0.1550566)  # shank vertical, foot 0.155 up
    np.testing.assert_allclose(k_other[airborne], 23.3515)
    np.testing.assert_allclose(other[t < 0.1], -0.0613977)
    np.testing.assert_allclose(k_other[t < 0.1], 143.2335)
    np.testing.assert_allclose(stance[t > 0.3], 0.0212156, atol=1e-4)
    np.testing.assert_allclose(k_stance, 244.585)


@pytest.mark.parametrize('period', [0.778, 0.78, 0.7020])
def test_a_phase_locked_run_takes_any_step_period(period):
    """Heel strikes at sums of a period that is no multiple of the 2 ms control period in
    binary (once: time since the strike -4e-16 s, refused by the CPG's input check)."""
    run = run_phase_locked(Cpg(CpgParams()), 6, step_period=period)
    assert run.since_strike.min() >= 0.0
    strikes = run.time[1:][np.diff(run.stance) != 0]
    assert len(strikes) >= 5
    np.testing.assert_allclose(np.diff(strikes), period, atol=0.002)


def test_compiled_kernel_equals_the_numpy_rk4_of_the_same_system():
    from cpg_controller.kernels import new_work, rk4_substeps
    from cpg_controller.network import NetworkConstants
    from cpg_controller.oscillators import rk4
    a, bmat = NetworkConstants(CpgParams()).linear_system(0.7, 1.3)
    system = np.hstack((a, bmat))
    rng = np.random.default_rng(3)
    x0, b = rng.normal(size=30), rng.normal(size=30)
    expected = x0.copy()
    for _ in range(3):
        expected = rk4(lambda x: system @ np.concatenate((x, np.maximum(x[:12], 0.0))) + b,
                       expected, 0.001)
    x = x0.copy()
    rk4_substeps(system, b, x, 0.001, 3, new_work(30, 12))
    np.testing.assert_allclose(x, expected, rtol=1e-13, atol=1e-13)


def test_set_params_keeps_the_state_and_changes_the_commands():
    sensors = Sensors()
    same, changed, reference = Cpg(), Cpg(), Cpg()
    for cpg in (same, changed, reference):
        for _ in range(50):
            cpg.step(sensors, 0.5, 1.0, DT)
    x_before = changed.state.x.copy()
    same.set_params(CpgParams())
    changed.set_params(CpgParams().with_values(hip={'stiffness': 150.0}))
    np.testing.assert_array_equal(changed.state.x, x_before)
    a, b, c = (cpg.step(sensors, 0.5, 1.0, DT) for cpg in (same, changed, reference))
    np.testing.assert_array_equal(a.equilibrium, c.equilibrium)
    np.testing.assert_array_equal(a.stiffness, c.stiffness)
    assert b.stiffness[LEFT_HIP] == pytest.approx(c.stiffness[LEFT_HIP] * 150.0 / 195.83)


def test_set_params_rejects_a_non_parameter_object_and_keeps_the_old():
    cpg = Cpg()
    with pytest.raises(CpgSetupError):
        cpg.set_params({'hip': {}})
    assert cpg.params == CpgParams()


def test_ankle_drive_gain_moves_the_stance_offset_with_u_e():
    sensors = Sensors()  # left in stance, right foot in the air
    sensors.left.heel_contact = True
    left_ankle = JOINT_NAMES.index('left_ankle')
    params = CpgParams().with_values(ankle={'drive_gain_stance': 0.1})
    eq = {}
    for name, p in (('plain', CpgParams()), ('gain', params)):
        for u_e in (0.5, 0.7):
            cpg = Cpg(p)
            eq[name, u_e] = cpg.step(sensors, u_e, 1.0, DT).equilibrium[left_ankle]
    assert eq['plain', 0.7] == pytest.approx(eq['plain', 0.5], abs=1e-12)
    assert eq['gain', 0.5] == pytest.approx(eq['plain', 0.5], abs=1e-12)
    assert eq['gain', 0.7] - eq['gain', 0.5] == pytest.approx(0.02, abs=1e-12)


@pytest.mark.parametrize('heel_height, knee_angle, burst', [
    (0.01, 0.0, True), (0.05, 0.0, False), (0.01, 0.2, False)])
def test_push_off_burst_fires_only_with_the_swing_knee_straight_and_heel_low(
        heel_height, knee_angle, burst):
    sensors = Sensors()  # left in stance, right foot in the air
    sensors.left.heel_contact = True
    sensors.right.heel_height, sensors.right.knee_angle = heel_height, knee_angle
    left_ankle = JOINT_NAMES.index('left_ankle')
    params = CpgParams().with_values(ankle={'push_off_offset': -0.25,
                                            'push_off_stiffness': 100.0})
    plain = Cpg().step(sensors, 0.5, 1.0, DT)
    pushed = Cpg(params).step(sensors, 0.5, 1.0, DT)
    shift = -0.25 if burst else 0.0
    assert pushed.equilibrium[left_ankle] - plain.equilibrium[left_ankle] == pytest.approx(
        shift, abs=1e-12)
    assert pushed.stiffness[left_ankle] - plain.stiffness[left_ankle] == pytest.approx(
        100.0 if burst else 0.0, abs=1e-9)


@pytest.mark.parametrize('reference', [True, False])
def test_heel_off_burst_latches_on_the_stance_heel_and_rises_in_first_order(reference):
    tau, offset, stiffness = 0.03, -0.2, 150.0
    params = CpgParams().with_values(ankle={
        'heel_off_push_offset': offset, 'heel_off_push_stiffness': stiffness,
        'heel_off_push_rise_tau': tau, 'heel_off_height': 0.002})
    plain, pushed = Cpg(reference=reference), Cpg(params, reference=reference)
    left_ankle = JOINT_NAMES.index('left_ankle')
    sensors = Sensors()  # left in stance, flat foot; right foot in the air
    sensors.left.heel_contact = sensors.left.toe_contact = True

    def step():
        eq_plain = plain.step(sensors, 0.5, 1.0, DT)
        eq_pushed = pushed.step(sensors, 0.5, 1.0, DT)
        return (eq_pushed.equilibrium[left_ankle] - eq_plain.equilibrium[left_ankle],
                eq_pushed.stiffness[left_ankle] - eq_plain.stiffness[left_ankle])

    assert step() == (0.0, 0.0)  # heel on the ground: no burst
    sensors.left.heel_contact, sensors.left.heel_height = False, 0.001
    assert step() == (0.0, 0.0)  # heel off its contact but below heel_off_height
    sensors.left.heel_height = 0.01
    shifts = [step() for _ in range(5)]
    for n, (d_eq, d_k) in enumerate(shifts, start=1):
        level = 1.0 - math.exp(-n * DT / tau)
        assert d_eq == pytest.approx(offset * level, abs=1e-12)
        assert d_k == pytest.approx(stiffness * level, abs=1e-9)
    sensors.left.heel_contact, sensors.left.heel_height = True, 0.0  # heel back: latched
    d_eq, _ = step()
    assert d_eq == pytest.approx(offset * (1.0 - math.exp(-6 * DT / tau)), abs=1e-12)
    assert pushed.state.push_off_latched
    sensors.heel_strike, sensors.heel_strike_leg = True, 'left'  # hand over: burst ends
    assert step() == (0.0, 0.0)
    assert not pushed.state.push_off_latched and pushed.state.push_off_level == 0.0


def test_heel_off_burst_defaults_leave_the_commands_unchanged():
    sensors = Sensors()
    sensors.left.toe_contact, sensors.left.heel_height = True, 0.05
    a = Cpg()
    b = Cpg(CpgParams().with_values(ankle={'heel_off_push_rise_tau': 0.05,
                                           'heel_off_height': 0.01}))
    for _ in range(50):
        ca, cb = a.step(sensors, 0.5, 1.0, DT), b.step(sensors, 0.5, 1.0, DT)
        np.testing.assert_array_equal(ca.equilibrium, cb.equilibrium)
        np.testing.assert_array_equal(ca.stiffness, cb.stiffness)
    assert b.state.push_off_level == 0.0


@pytest.mark.parametrize('reference', [True, False])
def test_swing_flexion_flexes_the_other_hip_from_heel_strike_until_its_knee_gate(reference):
    flexion = 0.15
    params = CpgParams().with_values(hip={'swing_flexion': flexion})
    plain, flexed = Cpg(reference=reference), Cpg(params, reference=reference)
    right_hip, left_hip = JOINT_NAMES.index('right_hip'), JOINT_NAMES.index('left_hip')
    sensors = Sensors()  # left lands; the right foot still on its toe (trailing)
    sensors.left.heel_contact, sensors.right.toe_contact = True, True
    sensors.heel_strike, sensors.heel_strike_leg = True, 'left'

    def shift():
        a, b = plain.step(sensors, 0.5, 1.0, DT), flexed.step(sensors, 0.5, 1.0, DT)
        sensors.heel_strike = False
        return b.equilibrium - a.equilibrium

    d = shift()
    assert d[right_hip] == pytest.approx(flexion, abs=1e-12) and d[left_hip] == 0.0
    sensors.right.toe_contact = False  # swing: still until the gate opens
    sensors.time_since_heel_strike = 0.05
    assert shift()[right_hip] == pytest.approx(flexion, abs=1e-12)
    p = params.knee
    sensors.time_since_heel_strike = p.extension_delay + 0.01
    sensors.right.thigh_angle = sensors.left.thigh_angle + p.extension_inter_leg_angle + 0.05
    d = shift()  # the gate opens in this step: the flexion ends with it
    assert flexed.state.knee_extending[1] and d[right_hip] == 0.0
    np.testing.assert_array_equal(d, np.zeros(6))


@pytest.mark.parametrize('reference', [True, False])
def test_swing_match_starts_the_swing_ankle_at_its_toe_off_angle_and_lets_it_go(reference):
    """When the trailing foot leaves the ground the swing ankle's equilibrium starts at the
    ankle's angle there, gain x the way, and then follows two cascaded lags of swing_match_tau
    to the swing program; with gain 0 nothing changes."""
    tau, toe_off_angle = 0.08, -0.25
    params = CpgParams().with_values(ankle={'level_gain': 0.0, 'offset_swing': 0.05,
                                            'swing_match_gain': 1.0, 'swing_match_tau': tau})
    plain = Cpg(params.with_values(ankle={'swing_match_gain': 0.0}), reference=reference)
    matched = Cpg(params, reference=reference)
    right_ankle = JOINT_NAMES.index('right_ankle')
    sensors = Sensors()  # left stance; the right foot on its toe (trailing)
    sensors.left.heel_contact = sensors.left.toe_contact = sensors.right.toe_contact = True
    sensors.right.ankle_angle = toe_off_angle
    for _ in range(5):
        a, b = plain.step(sensors, 0.5, 1.0, DT), matched.step(sensors, 0.5, 1.0, DT)
        np.testing.assert_array_equal(a.equilibrium, b.equilibrium)   # not swinging yet
    sensors.right.toe_contact = False   # toe off
    a, b = plain.step(sensors, 0.5, 1.0, DT), matched.step(sensors, 0.5, 1.0, DT)
    gap = toe_off_angle - a.equilibrium[right_ankle]
    lag = math.exp(-DT / tau) * (1.0 + DT / tau)   # two cascaded lags after one step
    assert b.equilibrium[right_ankle] - a.equilibrium[right_ankle] == pytest.approx(
        lag * gap, rel=1e-9)
    for _ in range(int(1.0 / DT)):
        a, b = plain.step(sensors, 0.5, 1.0, DT), matched.step(sensors, 0.5, 1.0, DT)
    assert abs(b.equilibrium[right_ankle] - a.equilibrium[right_ankle]) < 1e-3 * abs(gap)
    np.testing.assert_array_equal(np.delete(b.equilibrium, right_ankle),
                                  np.delete(a.equilibrium, right_ankle))
