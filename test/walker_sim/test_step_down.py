"""A step-down in walker_sim's ground: no-step identity, landing, crossing, face, walking."""

import dataclasses
import hashlib
import math
from pathlib import Path

import numpy as np
import pytest

from walker_cases import consistent, hold, lift_to
from walker_sim import contacts as ct
from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode, Model
from walker_sim.errors import ParameterError
from walker_sim.initial_states import shifted_along_ground
from walker_sim.params import SimParams, WalkerParams, load_walker_config
from walker_sim.simulator import Walker, WalkerState
from walker_sim.standin import StandInController, orbit_state

ROOT = Path(__file__).resolve().parents[2]

def _standin_run(params):
    """sha256 of (q, qd, forces) after every 2 ms period of 3 s of the stand-in gait from the
    orbit state, and the final q."""
    w = Walker(params, SimParams(control_period=0.002), orbit_state())
    ctrl = StandInController()
    digest = hashlib.sha256()
    for _ in range(1500):
        result = w.step(ctrl.commands(w.state))
        for e in result.events:
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
        for arr in (w.q, w.qd, result.forces):
            digest.update(arr.tobytes())
        assert not result.fallen
    return digest.hexdigest(), w.q.tolist()


@pytest.fixture(scope='module')
def flat_ground_run():
    """The stand-in walk on the default, flat ground, computed in this run.

    Compiled kernels are built for the host CPU, so bits may differ between two CPUs
    (docs/walker_sim.md, "Reproducibility"); comparisons stay inside one machine and run.
    """
    return _standin_run(WalkerParams())


def test_the_flat_ground_walk_repeats_bit_for_bit(flat_ground_run):
    assert _standin_run(WalkerParams()) == flat_ground_run


@pytest.mark.parametrize('params', [
    WalkerParams(step_x=0.8, step_height=0.0),
    WalkerParams(step_x=math.inf, step_height=0.05)], ids=['zero_height', 'no_edge'])
def test_without_a_step_the_orbit_trajectory_is_bit_identical_to_the_flat_ground(
        params, flat_ground_run):
    assert _standin_run(params) == flat_ground_run


def test_step_parameters_are_validated_and_read_from_yaml(tmp_path):
    assert WalkerParams().step_x == math.inf and WalkerParams().step_height == 0.0
    assert not WalkerParams().has_step and WalkerParams(step_x=1.0, step_height=0.01).has_step
    for bad in ({'step_height': 0.25}, {'step_height': -0.01}, {'step_x': math.nan},
                {'step_x': -math.inf}, {'step_height': math.nan}):
        with pytest.raises(ParameterError):
            WalkerParams(**bad)
    path = tmp_path / 'walker.yaml'
    path.write_text('walker:\n  step_x: .inf\n  step_height: 0.0\n')
    assert load_walker_config(path)[0].step_x == math.inf
    path.write_text('walker:\n  step_x: null\n  step_height: 0.03\n')
    assert load_walker_config(path)[0].step_x == math.inf
    path.write_text('walker:\n  step_x: 2.5\n  step_height: 0.03\n')
    assert load_walker_config(path)[0] == WalkerParams(step_x=2.5, step_height=0.03)
    path.write_text('walker:\n  step_x: 2.5\n  step_height: 0.3\n')
    with pytest.raises(ParameterError, match=r'walker.yaml.*step_height = 0.3 m .*0.0, 0.2'):
        load_walker_config(path)
    shipped, _ = load_walker_config(ROOT / 'config/walker.yaml')
    assert shipped == WalkerParams()


def test_heights_are_taken_above_the_ground_under_each_point():
    params = WalkerParams(step_x=0.1, step_height=0.04)
    model = Model(params)
    q = orbit_state().q
    s = [model.along_ground(p) for p in model.points(q)[kn.PT_HEEL1:kn.PT_TOE2 + 1]]
    flat = Model(WalkerParams()).heights(q)
    beyond = np.array(s) >= 0.1
    assert beyond.any() and not beyond.all()
    np.testing.assert_array_equal(model.heights(q), flat + 0.04 * beyond)


def _stand_commands(w, spread, toe_up):
    """Hips hold the legs spread, knee 2 pressed into its stop, stiff ankles keep each foot
    `toe_up` rad up while airborne and flat on the ground."""
    q = w.q
    target = [toe_up if w.mode.foot(f) == Foot.AIR else 0.0 for f in (1, 2)]
    eq = [-spread, 0.0, target[0] - q[kn.TH1], spread, -0.3, target[1] - q[kn.TH2S]]
    return hold(eq, [200.0, 0.0, 800.0, 200.0, 200.0, 800.0])


def test_dropped_beyond_the_edge_the_walker_stands_on_the_lower_level():
    drop = 0.03
    params = WalkerParams(step_x=0.5, step_height=drop)
    spread, toe_up = 0.1, 0.003
    q = np.zeros(8)
    q[kn.TH1], q[kn.TH2], q[kn.TH2S] = -spread, spread, spread
    q, _ = consistent(q, np.zeros(8))
    q[kn.TH1F] = q[kn.TH2F] = toe_up
    q = lift_to(q, kn.PT_HEEL1, 0.02 - drop)  # 2 cm above the lower level
    start = shifted_along_ground(WalkerState(0.0, q, np.zeros(8), Mode(True, Foot.AIR,
                                                                       Foot.AIR)), params, 1.0)
    w = Walker(params, SimParams(), start)
    np.testing.assert_allclose(w.model.heights(w.q)[[0, 2]], 0.02, atol=1e-12)
    kinds = []
    for _ in range(int(5.2 / w.sim.control_period)):
        result = w.step(_stand_commands(w, spread, toe_up))
        kinds += [e.kind for e in result.events]
        assert not result.fallen, kinds
    assert kinds == ['touchdown', 'touchdown', 'foot_strike', 'foot_strike']
    assert w.mode.foot1 == Foot.FLAT and w.mode.foot2 == Foot.FLAT
    assert min(w.mode.anchors) > 0.5  # every contact is beyond the edge
    points = w.model.points(w.q)[kn.PT_HEEL1:kn.PT_TOE2 + 1]
    np.testing.assert_allclose(points[:, 1], -drop, atol=1e-9)  # world y on level ground
    np.testing.assert_allclose(w.model.heights(w.q), 0.0, atol=1e-9)
    normals = w.forces()[[ct.heel_slot(1), ct.toe_slot(1), ct.heel_slot(2), ct.toe_slot(2)]]
    weight = params.total_mass * params.gravity
    assert np.all(normals > 0.0)
    assert abs(normals.sum() - weight) < 1e-6 * weight
    assert np.max(np.abs(w.qd)) < 1e-9
    assert w.min_clearance > -1e-6


def _swing_state(stance_heel_y, swing_rate=1.0):
    """Single support on a flat foot (free knee, 0.15 rad flexed) with the swing foot ahead
    of the stance foot, 2-4 cm up and moving at `swing_rate` rad/s; the stance heel at world
    height stance_heel_y (level ground)."""
    q = np.array([0.0, 0.0, -0.1, 0.3, 0.0, 0.15, 0.0, 0.0])
    qd = np.array([0.0, 0.0, 0.5, swing_rate, 0.0, swing_rate, 0.0, swing_rate])
    q, qd = consistent(q, qd, knee_locked=False)
    q = lift_to(q, kn.PT_HEEL1, stance_heel_y)
    return q, qd


UNDAMPED = SimParams(damping_hip=0.0, damping_knee=0.0, damping_ankle_contact=0.0,
                     damping_ankle_air=0.0)
SPRINGS = (np.array([0.1, 0.0, 0.0, -0.1, 0.4, 0.1]),
           np.array([60.0, 0.0, 400.0, 60.0, 5.0, 10.0]))


def _flat_stance_walker(params, q, qd):
    model = Model(params)
    pts = model.points(q)
    anchors = (model.along_ground(pts[kn.PT_HEEL1]), model.along_ground(pts[kn.PT_TOE1]),
               0.0, 0.0)
    return Walker(params, UNDAMPED, WalkerState(0.0, q, qd, Mode(False, Foot.FLAT, Foot.AIR,
                                                                 anchors), 'left', 3, True))


def _passive(params, q, qd, periods):
    w = _flat_stance_walker(params, q, qd)
    eq, k = SPRINGS
    rows = []
    for _ in range(periods):
        result = w.step(hold(eq, k))
        assert not result.events, result.events
        energy = (w.model.kinetic_energy(w.q, w.qd) + w.model.potential_energy(w.q)
                  + w.model.spring_energy(w.q, eq, k))
        along = [w.model.along_ground(p) for p in w.model.points(w.q)[kn.PT_HEEL1:]][:4]
        rows.append((w.q.copy(), w.model.heights(w.q), np.array(along), energy))
    return w, rows


def test_a_swing_heel_crossing_the_edge_sees_the_lower_ground_without_an_impact():
    drop = 0.05
    q, qd = _swing_state(0.0)
    flat_model = Model(WalkerParams())
    s0 = [flat_model.along_ground(p) for p in flat_model.points(q)[kn.PT_HEEL1:]][:4]
    edge = s0[2] + 0.01  # 1 cm ahead of the swing heel
    assert max(s0[:2]) < edge < s0[3]  # stance foot on the upper level, swing toe beyond
    w, stepped = _passive(WalkerParams(step_x=edge, step_height=drop), q, qd, 50)
    _, flat = _passive(WalkerParams(), q, qd, 50)
    assert stepped[0][2][2] < edge <= stepped[-1][2][2]  # the heel crosses inside the window
    for (q_s, h_s, along, _), (q_f, h_f, _, _) in zip(stepped, flat):
        np.testing.assert_array_equal(q_s, q_f)  # in the air the step changes no dynamics
        np.testing.assert_allclose(h_s - h_f, drop * (along >= edge), atol=1e-15)
    energies = np.array([row[3] for row in stepped])
    assert np.max(np.abs(energies - energies[0])) < 1e-6 * abs(energies[0])
    assert w.min_clearance > -1e-6


def test_a_foot_moving_back_through_the_vertical_face_is_a_named_fall():
    # Early swing, the swing foot behind the stance foot, 2.5-8 cm above the stance level
    # and moving backward; both on the lower level, 15 cm below the upper one, whose edge
    # lies 3 mm behind the swing heel.
    drop = 0.15
    q = np.array([0.0, 0.0, 0.05, -0.25, 0.0, -0.6, 0.0, 0.1])
    qd = np.array([0.0, 0.0, 0.0, -1.5, 0.0, -1.5, 0.0, -1.5])
    q, qd = consistent(q, qd, knee_locked=False)
    q = lift_to(q, kn.PT_HEEL1, -drop)
    model = Model(WalkerParams())
    s0 = [model.along_ground(p) for p in model.points(q)[kn.PT_HEEL1:]][:4]
    edge = s0[2] - 0.003
    assert edge < min(s0[:2])
    assert model.heights(q)[2] < 0.0  # below the upper level
    w = _flat_stance_walker(WalkerParams(step_x=edge, step_height=drop), q, qd)
    assert w.model.heights(w.q)[2] > 0.02
    eq, k = SPRINGS
    for _ in range(20):
        if w.step(hold(eq, k)).fallen:
            break
    assert w.fallen is not None and 'right heel went through the vertical face' in w.fallen
    assert w.t < 0.02


def test_a_flat_contact_on_the_lower_level_is_held_at_its_anchors_level():
    params = WalkerParams(step_x=-1.0, step_height=0.07)
    q = np.zeros(8)
    q[kn.TH1], q[kn.TH2], q[kn.TH2S] = -0.1, 0.1, 0.1
    q, _ = consistent(q, np.zeros(8))
    q = lift_to(q, kn.PT_HEEL1, -0.07)
    model = Model(params)
    pts = model.points(q)
    mode = Mode(True, Foot.FLAT, Foot.AIR, (model.along_ground(pts[kn.PT_HEEL1]),
                                            model.along_ground(pts[kn.PT_TOE1]), 0.0, 0.0))
    np.testing.assert_allclose(model.residual(q, mode)[-3:], 0.0, atol=1e-15)
    flat_mode = dataclasses.replace(mode, anchors=(-2.0, -2.0, 0.0, 0.0))  # upper level
    np.testing.assert_allclose(model.residual(q, flat_mode)[-1], -0.07, atol=1e-15)


def _cpg_run(walker_params, duration):
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import run
    _, sim = load_walker_config(ROOT / 'config/walker.yaml')
    cpg = load_cpg_params(ROOT / 'config/cpg.yaml')
    return run(duration, record_every=0, walker_params=walker_params, sim=sim, cpg_params=cpg,
               drive=(cpg.drive.u_e_nominal, cpg.drive.u_s_nominal))


def test_the_cpg_gait_walks_off_a_step_down_and_keeps_walking_20_s():
    # 2.5 mm: the largest of research/scripts/robustness.py --step-down's heights that this gait
    # survives (5 mm falls at a bent-knee landing three steps later; docs/walker_sim.md).
    height = 0.0025
    flat = _cpg_run(WalkerParams(), 9.6)
    assert not flat.fell and len(flat.strike_time) >= 11
    landing = flat.strike_heel_x[10]  # end of step 10
    edge = landing - 0.1  # inside step 10's swing, beyond the stance toe
    assert edge > flat.strike_heel_x[9] + 0.2
    duration = flat.strike_time[10] + 20.0
    result = _cpg_run(WalkerParams(step_x=edge, step_height=height), duration)
    assert not result.fell, result.reason
    np.testing.assert_array_equal(result.strike_heel_x[:10], flat.strike_heel_x[:10])
    assert result.strike_heel_x[10] > edge
    assert len(result.strike_time) - 11 >= 20  # steps walked on the lower level
