"""The CPG carried from a push-off program (cpg_controller.standin.params_from_program) in the
closed loop: real walking on the toe rocker at the paper's fastest speed."""

import dataclasses

import numpy as np
import pytest

from cpg_controller.params import CpgParams
from cpg_controller.standin import params_from_program
from cpg_walker.loop.closed_loop import ClosedLoop
from walker_sim import pushoff_gaits as pg
from walker_sim.standin import StandInParams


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
