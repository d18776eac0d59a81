"""Physics of the walker core: invariants, impacts, contacts, and the reference gait."""

import numpy as np
import pytest

from walker_cases import (MODEL, PARAMS, angular_momentum, consistent, hold, lift_to,
                          random_free_state, run_standin)
from walker_sim import contacts as ct
from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode
from walker_sim.errors import StateError
from walker_sim.params import SimParams
from walker_sim.simulator import Walker, WalkerState

RNG_SEED = 20261212


def test_kinematic_jacobian_and_convective_term_match_finite_differences():
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(50):
        q, qd = random_free_state(rng, knee_locked=False)
        pos, jac, conv = kn.kinematics(MODEL.arms, q, qd)
        eps = 1e-6
        for j in range(6):
            dq = np.zeros(8)
            dq[2 + j] = eps
            fd = (kn.kinematics(MODEL.arms, q + dq, qd)[0]
                  - kn.kinematics(MODEL.arms, q - dq, qd)[0]) / (2 * eps)
            assert np.max(np.abs(fd - jac[:, :, j])) < 1e-8
        # d/dt (J qd) at fixed qd is the convective acceleration
        v = lambda x: MODEL.point_velocities(x, qd)  # noqa: E731
        fd = (v(q + eps * qd) - v(q - eps * qd)) / (2 * eps)
        assert np.max(np.abs(fd - conv)) < 1e-7


def test_mass_matrix_is_symmetric_positive_definite_at_random_states():
    rng = np.random.default_rng(RNG_SEED + 1)
    for _ in range(100):
        q, _ = random_free_state(rng)
        M = MODEL.mass_matrix(q)
        assert np.max(np.abs(M - M.T)) == 0.0
        assert np.linalg.eigvalsh(M).min() > 1e-4


def _energy(q, qd, eq, k):
    return (MODEL.kinetic_energy(q, qd) + MODEL.potential_energy(q)
            + MODEL.spring_energy(q, eq, k))


@pytest.mark.parametrize('knee_locked,stance', [(False, Foot.FLAT), (True, Foot.HEEL)])
def test_energy_is_conserved_in_single_support_without_damping(knee_locked, stance):
    q = np.array([0.0, 0.0, -0.05, 0.25, 0.0, 0.05, 0.0, 0.2])
    qd = np.array([0.0, 0.0, 0.3, -0.8, 0.0, 1.5, 0.0, -1.0])
    q, qd = consistent(q, qd, knee_locked)
    q = lift_to(q, kn.PT_HEEL1, 0.0)
    heel = MODEL.along_ground(MODEL.points(q)[kn.PT_HEEL1])
    if stance == Foot.FLAT:
        q[kn.TH1F] = 0.0
    mode = Mode(knee_locked, stance, Foot.AIR, (heel, 0.0, 0.0, 0.0))
    m, anchors = mode.arrays()
    q, qd = kn.project(MODEL.P, MODEL.arms, q, qd, m, anchors)
    eq = np.array([0.1, 0.0, 0.05, -0.1, 0.4, 0.1])
    k = np.array([120.0, 0.0, 300.0, 120.0, 15.0, 20.0])
    c = np.zeros(6)
    e0 = _energy(q, qd, eq, k)
    worst_e, worst_xi = 0.0, 0.0
    for _ in range(2000):  # 2 s at 1 ms
        q, qd = kn.rk4_step(MODEL.P, MODEL.arms, q, qd, 1e-3, eq, k, c, m, anchors)
        worst_e = max(worst_e, abs(_energy(q, qd, eq, k) - e0))
        xi = MODEL.residual(q, mode)
        vel = MODEL.constraint_jacobian(q, mode) @ qd
        worst_xi = max(worst_xi, np.max(np.abs(xi)), np.max(np.abs(vel)))
    assert worst_e / abs(e0) < 1e-6
    assert worst_xi < 1e-8


def _check_impact(q, qd, mode, making, about=None):
    res = ct.impact_into(MODEL, q, qd, mode, making)
    assert res.admissible
    ke0, ke1 = MODEL.kinetic_energy(q, qd), MODEL.kinetic_energy(q, res.qd)
    assert ke1 <= ke0 + 1e-12
    phi = MODEL.constraint_jacobian(q, res.mode)
    assert np.max(np.abs(phi @ res.qd)) < 1e-10
    for name, value in ct.unilateral_values(res.mode, res.impulses, knee=False):
        assert value >= -ct.IMPULSE_TOL, name
    if about is not None:
        l0 = angular_momentum(MODEL, q, qd, about)
        l1 = angular_momentum(MODEL, q, res.qd, about)
        assert abs(l1 - l0) < 1e-10 * max(1.0, abs(l0))
    return res, ke0, ke1


def test_single_contact_heel_strike_conserves_angular_momentum_about_the_heel():
    rng = np.random.default_rng(RNG_SEED + 2)
    checked = 0
    for _ in range(3000):
        q, qd = random_free_state(rng)
        q = lift_to(q, kn.PT_HEEL1, 0.0)
        heel = MODEL.points(q)[kn.PT_HEEL1]
        vel = MODEL.point_velocities(q, qd)[kn.PT_HEEL1]
        if vel[1] >= 0.0 or vel[0] >= 0.0 or MODEL.heights(q).min() < -1e-12:
            continue  # only heels moving down and back land
        mode = Mode(True, Foot.HEEL, Foot.AIR, (heel[0], 0.0, 0.0, 0.0))
        res = ct.impact_into(MODEL, q, qd, mode, ('heel1',))
        if not res.admissible:
            continue
        _, ke0, ke1 = _check_impact(q, qd, mode, ('heel1',), about=heel)
        assert ke1 < ke0
        checked += 1
    assert checked >= 20


def test_knee_strike_conserves_angular_momentum_about_the_stance_heel():
    rng = np.random.default_rng(RNG_SEED + 3)
    checked = 0
    for _ in range(100):
        q, qd = random_free_state(rng, knee_locked=False)
        q[kn.TH2S] = q[kn.TH2]  # straight, and extending:
        qd[kn.TH2S] = qd[kn.TH2] + rng.uniform(0.5, 3.0)
        q = lift_to(q, kn.PT_HEEL1, 0.0)
        heel = MODEL.points(q)[kn.PT_HEEL1]
        pre = Mode(False, Foot.HEEL, Foot.AIR, (heel[0], 0.0, 0.0, 0.0))
        qd, _ = MODEL.impact(q, qd, pre)  # consistent with the heel contact
        if qd[kn.TH2] - qd[kn.TH2S] >= 0.0:
            continue  # no longer extending
        post = Mode(True, Foot.HEEL, Foot.AIR, (heel[0], 0.0, 0.0, 0.0))
        res, _, _ = _check_impact(q, qd, post, ('knee', ), about=heel)
        assert res.impulses[kn.NF_KNEE] > 0.0
        checked += 1
    assert checked >= 20


def test_relabelling_at_heel_strike_changes_no_energy():
    rng = np.random.default_rng(RNG_SEED + 4)
    for _ in range(50):
        q, qd = random_free_state(rng, knee_locked=True)
        q2, qd2, _ = ct.relabel(q, qd, Mode(True, Foot.FLAT, Foot.HEEL))
        assert abs(MODEL.kinetic_energy(q2, qd2) - MODEL.kinetic_energy(q, qd)) < 1e-10
        assert abs(MODEL.potential_energy(q2) - MODEL.potential_energy(q)) < 1e-10


def test_reference_gait_is_reproduced_by_its_spring_programs():
    """The stand-in programs from the reference orbit state walk the reference gait."""
    impacts = []
    original = ct.impact_into

    def spy(model, q, qd, mode, making, *band):
        res = original(model, q, qd, mode, making, *band)
        impacts.append((model.kinetic_energy(q, qd), model.kinetic_energy(q, res.qd),
                        model.constraint_jacobian(q, res.mode) @ res.qd,
                        ct.unilateral_values(res.mode, res.impulses, knee=False)))
        return res

    ct.impact_into = spy
    try:
        walker, strikes, events = run_standin(control_period=0.0005, duration=20.5)
    finally:
        ct.impact_into = original
    assert not walker.fallen
    assert len(strikes) >= 21
    period = np.diff(strikes[:, 0])[-10:]
    length = np.diff(strikes[:, 1])[-10:]
    speed = length.sum() / period.sum()
    assert abs(speed / 0.4475 - 1) < 0.02
    assert abs(length.mean() / 0.393 - 1) < 0.02
    assert abs(period.mean() / 0.8775 - 1) < 0.02
    assert walker.min_clearance > -1e-6
    for ke0, ke1, vel, impulses in impacts:
        assert ke1 <= ke0 + 1e-12
        assert np.max(np.abs(vel)) < 1e-9
        assert all(v >= -ct.IMPULSE_TOL for _, v in impulses)
    # The event sequence of one step of the reference (times since heel strike, s).
    last = strikes[-2, 0]
    step = [(round(e.time - last, 3), e.kind) for e in events
            if last <= e.time < strikes[-1, 0] and e.kind in (
                'heel_strike', 'knee_strike', 'foot_strike', 'knee_unlock', 'slip')]
    kinds = [k for _, k in step]
    # The trailing toe's no-slip contact unloads at the reference's toe-off time (0.305 s);
    # under a 0.5 ms command hold it then slides for ~2 ms before it leaves ('slip').
    assert kinds == ['heel_strike', 'knee_strike', 'foot_strike', 'knee_unlock', 'slip',
                     'foot_strike', 'knee_strike', 'foot_strike']
    reference = [0.0, 0.0, 0.028, 0.118, 0.305, 0.310, 0.656, 0.662]
    assert np.max(np.abs(np.array([t for t, _ in step]) - reference)) < 0.006


def _swing_state(th1, th2, th2s, point, height, qd):
    """Stance foot flat on the ground, swing foot pitched so `point` is at `height`."""
    q = np.array([0.0, 0.0, th1, th2, 0.0, th2s, 0.0, 0.0])
    qd = np.array(qd, float)
    leg = PARAMS.leg_length  # hip velocity of a stance leg turning about its fixed ankle
    qd[kn.XH] = -leg * np.cos(th1) * qd[kn.TH1]
    qd[kn.YH] = -leg * np.sin(th1) * qd[kn.TH1]
    q, qd = consistent(q, qd, knee_locked=th2 == th2s)
    q = lift_to(q, kn.PT_HEEL1, 0.0)
    ankle = MODEL.points(q)[kn.PT_ANKLE2, 1]
    if point == 'heel':
        q[kn.TH2F] = np.arcsin((ankle - height) / PARAMS.foot_heel)
    else:
        q[kn.TH2F] = np.arcsin((height - ankle) / PARAMS.foot_toe)
    heel = MODEL.along_ground(MODEL.points(q)[kn.PT_HEEL1])
    mode = Mode(th2 == th2s, Foot.FLAT, Foot.AIR, (heel, 0.0, 0.0, 0.0))
    return _walker(q, qd, mode)


def _walker(q, qd, mode, swing_started=True, **sim):
    m, anchors = mode.arrays()
    q, qd = kn.project(MODEL.P, MODEL.arms, q, qd, m, anchors)
    return Walker(PARAMS, SimParams(**sim), WalkerState(0.0, q, qd, mode, 'left', 0,
                                                        swing_started))


def _run(w, cmd, duration):
    kinds = []
    for _ in range(int(duration / w.sim.control_period)):
        r = w.step(cmd)
        kinds += [(e.kind, e.data) for e in r.events]
        if r.fallen:
            break
    return kinds


# Knee 2 pressed into its stop (-0.1 rad) so the lock holds; stiff ankles holding the
# feet 0.05 rad toe-up, so the heels land first.
STIFF = hold([0.0, 0.0, 0.05, 0.0, -0.1, 0.05], [200.0, 0.0, 800.0, 200.0, 20.0, 800.0])


def _standing_commands(w, spread, toe_up):
    """Hips hold the legs spread, knee 2 pressed into its stop (60 N m), stiff ankles keep
    each foot at `toe_up` rad while in the air and flat on the ground (state feedback)."""
    q = w.q
    target = [toe_up if w.mode.foot(f) == Foot.AIR else 0.0 for f in (1, 2)]
    eq = [-spread, 0.0, target[0] - q[kn.TH1], spread, -0.3, target[1] - q[kn.TH2S]]
    return hold(eq, [200.0, 0.0, 800.0, 200.0, 200.0, 800.0])


def test_dropped_walker_lands_on_its_heels_and_stands_on_flat_feet():
    # Legs spread +-0.1 rad (with parallel legs two flat feet and a locked knee are a
    # redundant contact set), toes 3 mrad up so that the heels land first.
    spread, toe_up = 0.1, 0.003
    q = np.zeros(8)
    q[kn.TH1], q[kn.TH2], q[kn.TH2S] = -spread, spread, spread
    q, _ = consistent(q, np.zeros(8))
    q[kn.TH1F] = q[kn.TH2F] = toe_up
    q = lift_to(q, kn.PT_HEEL1, 0.02)
    w = _walker(q, np.zeros(8), Mode(True, Foot.AIR, Foot.AIR), swing_started=False)
    events = []
    for _ in range(int(5.2 / w.sim.control_period)):
        result = w.step(_standing_commands(w, spread, toe_up))
        events += [(e.kind, e.data) for e in result.events]
        assert not result.fallen, events
    assert events == [('touchdown', ('heel',)), ('touchdown', ('heel',)), ('foot_strike', ()),
                      ('foot_strike', ())]
    assert w.mode.foot1 == Foot.FLAT and w.mode.foot2 == Foot.FLAT and w.mode.knee_locked
    f = w.forces()
    normals = f[[ct.heel_slot(1), ct.toe_slot(1), ct.heel_slot(2), ct.toe_slot(2)]]
    assert np.all(normals > 0.0)  # centre of pressure strictly inside both feet
    weight = PARAMS.total_mass * PARAMS.gravity
    assert abs(normals.sum() - weight) < 1e-6 * weight
    assert np.max(np.abs(w.qd)) < 1e-9
    assert w.min_clearance > -1e-6


def test_heel_strike_with_the_heel_moving_forward_is_not_accepted():
    w = _swing_state(-0.25, 0.28, 0.28, 'heel', 0.002, [0, 0, -2.5, 0, 0, 0, 0, 0])
    v = MODEL.point_velocities(w.q, w.qd)[kn.PT_HEEL2]
    assert v[0] > 0.5 and v[1] < 0.0 and MODEL.heights(w.q)[2:].min() > 0.0
    kinds = _run(w, hold([0.0] * 6, [0.0] * 6), 0.05)
    assert kinds[-1][0] == 'fall'
    assert 'not admissible' in kinds[-1][1][0]


def test_bent_knee_landing_is_reported_as_a_fall():
    w = _swing_state(-0.2, 0.45, 0.15, 'heel', 0.001, [0, 0, -0.5, 0, 0, 0, 0, 2.0])
    assert MODEL.heights(w.q)[2:].min() > 0.0
    kinds = [k for k, _ in _run(w, hold([0.0, 0, 0, 0.0, 0.3, 0.0], [0, 0, 0, 0, 0, 0]), 0.05)]
    assert kinds[-2:] == ['bent_knee_landing', 'fall']


def test_mid_swing_toe_scuff_is_reported():
    w = _swing_state(0.1, -0.15, -0.3, 'toe', 0.001, [0, 0, 0, 0, 0, 0, 0, -2.0])
    assert MODEL.heights(w.q)[2:].min() > 0.0
    kinds = [k for k, _ in _run(w, hold([0.0] * 6, [0.0] * 6), 0.05)]
    assert kinds[-2:] == ['scuff', 'fall']


def test_ground_penetration_beyond_the_limit_is_reported_as_a_fall():
    q = np.zeros(8)
    q = lift_to(q, kn.PT_HEEL1, 0.01)
    # Guards that fire 5 mm below ground let the heel sink past the 1 um limit.
    w = _walker(q, np.zeros(8), Mode(True, Foot.AIR, Foot.AIR), swing_started=False,
                position_guard_offset=5e-6, penetration_limit=1e-6)
    kinds = _run(w, STIFF, 0.2)
    assert kinds[-1][0] == 'fall' and 'penetration' in kinds[-1][1][0]
    assert w.min_clearance < -1e-6


def test_redundant_contacts_are_an_error_not_a_crash():
    """Both feet flat under parallel legs with knee 2 locked fix the hip twice."""
    q = lift_to(np.zeros(8), kn.PT_HEEL1, 0.0)
    heel = MODEL.along_ground(MODEL.points(q)[kn.PT_HEEL1])
    mode = Mode(True, Foot.FLAT, Foot.FLAT, (heel, 0.0, heel, 0.0))
    with pytest.raises(StateError, match='singular'):
        Walker(PARAMS, SimParams(), WalkerState(0.0, q, np.zeros(8), mode))
