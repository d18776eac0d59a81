"""The CPG carried from a push-off program (cpg_controller.standin.params_from_program) in the
closed loop: real walking on the toe rocker at the paper's fastest speed."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from cpg_controller.params import CpgParams
from cpg_controller.standin import params_from_program
from cpg_walker.loop.closed_loop import ClosedLoop
from walker_sim import pushoff_gaits as pg
from walker_sim.standin import StandInParams

#: The push-off set with its swing foot held level: its walks hit the impact cases below.
LEVEL_FOOT = Path(__file__).resolve().parents[1] / 'data' / 'pushoff_level_foot_cpg.yaml'


def _walk(cpg, duration):
    loop = ClosedLoop(start=pg.start_state(), drive=(0.5, 1.0), cpg_params=cpg,
                      walker_params=pg.walker_params())
    events = []
    while loop.walker.t < duration and not loop.walker.fallen:
        events.extend(loop.step().events)
    return pg.ProgramWalk(pg.steps_of(events), loop.walker.fallen, loop.walker.t, ())


def test_the_stand_in_program_carries_onto_the_built_in_defaults():
    """The defaults are the stand-in's programs carried onto the CPG: the mapping gives them
    back, apart from the hip washout it turns off."""
    carried, defaults = params_from_program(StandInParams()), CpgParams()
    for section in ('knee', 'ankle'):
        assert getattr(carried, section) == getattr(defaults, section)
    assert carried.hip == dataclasses.replace(defaults.hip, washout_gain=0.0)


def test_the_cpg_walks_the_fastest_push_off_gait_on_its_toe_rocker():
    walk = _walk(params_from_program(pg.gait('pushoff-1.15')), 20.0)
    assert walk.fall is None and len(walk.steps) >= 25
    # every step after the first few ends on the stance toe, 0.15 s or more before the strike
    assert min(s.heel_off_lead for s in walk.steps[3:]) > 0.15
    assert walk.speed(6) == pytest.approx(1.15, rel=0.02)  # the paper's fastest, Froude 0.41
    assert np.mean([s.length for s in walk.last(6)]) > 0.78


def test_with_the_defaults_hip_washout_the_carried_cpg_falls():
    """Why the mapping turns the washout off: the programs have no step-to-step feedback,
    and the defaults' washout (3 s/rad) enlarges the push-off gait's hip swing until a foot
    lands wrong."""
    carried = params_from_program(pg.gait('pushoff-1.15'))
    with_washout = carried.with_values(hip={'washout_gain': CpgParams().hip.washout_gain})
    walk = _walk(with_washout, 20.0)
    assert walk.fall is not None and walk.end_time < 10.0


def test_the_shipped_push_off_configuration_walks_from_the_nodes_start():
    """config/pushoff (CPG and walker files, as `cpg-walker run --configs pushoff` gives
    them to the nodes) walks on its toe rocker from walker_sim's 'orbit' start at the
    file's nominal drive: 1.04 m/s with 0.78 m steps (the paper's 0.79-0.89 m at 1.0 m/s
    not quite reached), the stance heel off more than 0.1 s before each heel strike."""
    from cpg_controller.params import load_cpg_params
    from walker_sim.initial_states import initial_state
    from walker_sim.params import load_walker_config
    config = Path(__file__).resolve().parents[2] / 'config' / 'pushoff'
    cpg = load_cpg_params(config / 'cpg.yaml')
    walker, sim = load_walker_config(config / 'walker.yaml')
    assert walker.friction_coefficient == 0.8
    loop = ClosedLoop(start=initial_state('orbit', walker), cpg_params=cpg,
                      walker_params=walker, sim=sim,
                      drive=(cpg.drive.u_e_nominal, cpg.drive.u_s_nominal))
    events = []
    while loop.walker.t < 20.0 and not loop.walker.fallen:
        events.extend(loop.step().events)
    walk = pg.ProgramWalk(pg.steps_of(events), loop.walker.fallen, loop.walker.t, ())
    assert walk.fall is None and len(walk.steps) >= 25
    assert min(s.heel_off_lead for s in walk.last(10)) > 0.1
    assert walk.speed(10) == pytest.approx(1.04, abs=0.03)
    assert np.mean([s.length for s in walk.last(10)]) > 0.75


def test_a_toe_that_dips_into_the_ground_within_one_step_is_located():
    """At 0.732 s of this walk the trailing toe leaves at the stance foot's foot strike and
    comes down again within microseconds, inside one 2 ms integration step whose end finds
    it above the ground: the touchdown must still be made (before, the step's next event
    found the toe 2.9 um deep, a 'ground penetration' fall; then the touchdown was located
    1.8 us after the strike; then the strike's impact dropped the toe moving down and it
    touched down again in the same instant; now the impact, solved over all the contacts
    at the ground, keeps it), and no heel or toe may go deeper than the penetration
    limit."""
    from cpg_controller.params import load_cpg_params
    cpg = load_cpg_params(LEVEL_FOOT)
    loop = ClosedLoop(start=pg.start_state(), drive=(0.46, 1.125), cpg_params=cpg,
                      walker_params=pg.walker_params())
    events = []
    while loop.walker.t < 0.75 and not loop.walker.fallen:
        events += loop.step().events
    strike = [e.time for e in events if e.kind == 'foot_strike' and 0.73199 < e.time < 0.7321]
    assert strike, [(e.time, e.kind) for e in events]
    here = [e for e in events if e.time == strike[0]]
    off = sum(e.kind == 'toe_off' for e in here) - sum(e.kind == 'touchdown' for e in here)
    assert off == 0, [(e.kind, e.side, e.data) for e in here]  # the trailing toe stays down
    assert 'penetration' not in (loop.walker.fallen or '')
    assert loop.walker.min_clearance > -loop.walker.sim.penetration_limit


def test_no_impact_leaves_a_point_at_the_ground_moving_into_it(monkeypatch):
    """With two RK4 steps per control period, at 9.63 s of this walk the stance foot's foot
    strike, resolved one contact at a time, dropped the trailing toe 2e-8 m above the
    ground and moving into it at 3.5 cm/s: its contact guard started inside its band and
    did not see the crossing (the toe passed micrometres into the ground unnoticed, the
    trailing leg swung 70 ms early and the walker fell at its next step). The impact, solved
    over all the contacts at the ground, keeps the toe; no touchdown has to make it again.
    After every event no airborne heel or toe may be left at the ground moving into it
    (a force that reached zero leaves it moving at rounding speed, 1e-11 m/s)."""
    from cpg_controller.params import load_cpg_params
    from walker_sim import contacts as ct
    from walker_sim import events as ev
    from walker_sim.dynamics import Foot
    from walker_sim.initial_states import initial_state
    from walker_sim.params import load_walker_config
    config = Path(__file__).resolve().parents[2] / 'config' / 'pushoff'
    cpg = load_cpg_params(LEVEL_FOOT)
    walker, sim = load_walker_config(config / 'walker.yaml')
    sim = dataclasses.replace(sim, substeps=2)
    left_moving_in, real_handle = [], ev.handle

    def checked_handle(w, gi):
        real_handle(w, gi)
        if w.fallen:
            return
        for foot in (1, 2):
            if w.mode.foot(foot) != Foot.AIR:
                continue
            for point in ('heel', 'toe'):
                pt = ct.point_index(foot, point)
                v_down = w.model.point_velocities(w.q, w.qd)[pt][1]   # level ground
                if ev._falling_onto(w, foot, point) and v_down < -1e-6:   # not rounding
                    left_moving_in.append((w.t, foot, point, v_down))

    monkeypatch.setattr(ev, 'handle', checked_handle)
    loop = ClosedLoop(start=initial_state('orbit', walker), drive=(0.475, 1.0),
                      cpg_params=cpg, walker_params=walker, sim=sim)
    events = []
    while loop.walker.t < 12.0 and not loop.walker.fallen:
        events += loop.step().events
    assert not loop.walker.fallen, loop.walker.fallen
    assert not left_moving_in, left_moving_in[:3]
    assert not [e for e in events if e.kind == 'touchdown' and e.data[-1] == ev.AGAIN]
    strike = next(e.time for e in events if e.kind == 'foot_strike' and 9.62 < e.time < 9.64)
    assert not [e for e in events if e.time == strike and e.kind == 'toe_off']
    assert loop.walker.min_clearance > -loop.walker.sim.penetration_limit


def test_a_foot_rocking_onto_its_other_point_makes_both_in_one_impact():
    """With eight RK4 steps per control period, 28 s into this walk the stance foot, on its
    heel, brings its toe down; resolved one contact at a time, the impact drops the heel
    moving into the ground at 1.5 mm/s. Touched down alone the heel dropped the toe again,
    which came down 10 us later, and so on, until the chatter cap called it a fall. The
    impact, solved over all the contacts at the ground, keeps both (the foot lands flat): no
    foot strike follows a touchdown of the same foot within 0.1 ms."""
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import run
    from walker_sim.initial_states import initial_state
    from walker_sim.params import load_walker_config
    config = Path(__file__).resolve().parents[2] / 'config' / 'pushoff'
    cpg = load_cpg_params(LEVEL_FOOT)
    walker, sim = load_walker_config(config / 'walker.yaml')
    result = run(30.0, record_every=0, start=initial_state('orbit', walker),
                 drive=(0.475, 1.0), cpg_params=cpg, walker_params=walker,
                 sim=dataclasses.replace(sim, substeps=8))
    assert not result.fell, result.reason
    touchdowns = [(t, side) for t, kind, side in result.events if kind == 'touchdown']
    strikes = [(t, side) for t, kind, side in result.events if kind == 'foot_strike']
    rocking = [(t, s) for t, s in touchdowns
               if any(side == s and 0.0 < u - t < 1e-4 for u, side in strikes)]
    assert not rocking, rocking[:4]


def test_the_shipped_push_off_gait_moves_its_joints_like_a_human_at_1_1_metres_per_second():
    """config/pushoff at (0.5, 1.1) (about 1.09 m/s, Froude 0.39), its joint curves over the
    stride against the shipped human reference (the analysis' comparison): the swing ankle
    held near neutral from its toe-off angle (ankle.level_gain 0, swing_match) gives an ankle
    like a human's, r >= 0.6 and a range within 30 % of the human 22 degrees; knee r >= 0.8,
    hip r >= 0.9. (With the swing foot held level the ankle's r was -0.3, its range 79
    degrees. At 1.03 m/s the range is 31 degrees, 37 % over.)"""
    from cpg_controller.params import load_cpg_params
    from cpg_walker.analysis import curves
    from cpg_walker.analysis.loop_runs import walk_run_data
    from walker_sim.initial_states import initial_state
    from walker_sim.params import load_walker_config
    config = Path(__file__).resolve().parents[2] / 'config' / 'pushoff'
    walker, sim = load_walker_config(config / 'walker.yaml')
    loop = ClosedLoop(start=initial_state('orbit', walker), drive=(0.5, 1.1),
                      cpg_params=load_cpg_params(config / 'cpg.yaml'), walker_params=walker,
                      sim=sim)
    run, _ = walk_run_data(loop, 20.0, 'pushoff')
    assert not loop.walker.fallen
    human = curves.load_human_reference()
    got = curves.compare_with_human(curves.cycle_curves(run), human)
    assert got['ankle']['pearson_r'] >= 0.6, got
    assert abs(got['ankle']['rom_model_deg'] / got['ankle']['rom_human_deg'] - 1.0) <= 0.3, got
    assert got['knee']['pearson_r'] >= 0.8 and got['hip']['pearson_r'] >= 0.9, got
