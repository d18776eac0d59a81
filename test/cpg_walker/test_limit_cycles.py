"""The gaits as limit cycles: a kick's decay as a multiplier, and the disturbances survived.

cpg_walker.loop.step_map.kick_decay against the step map's Jacobian on a smooth gait, and
cpg_walker/experiments/limit_cycles.py on the push-off set's gaits.
"""

import math

import numpy as np
import pytest

from cpg_walker.experiments import limit_cycles
from cpg_walker.loop.step_map import jacobian, kick_decay, settled, StepMapError


def _settled(name, drive):
    """A configuration's gait at a fixed drive, settled 60 s, at the section after a heel
    strike, and the loop's arguments."""
    args = limit_cycles._loop_args(name)
    result, base = settled(60.0, drive, **args)
    assert base is not None, result.reason
    return base, args


@pytest.mark.slow
@pytest.mark.parametrize('name, drive', [('', (0.48, 0.90)), ('pushoff', (0.50, 0.9875))])
def test_a_kick_dies_away_at_the_rate_of_the_largest_multiplier_of_the_jacobian(name, drive):
    # The flat-foot set's 0.46 m/s gait, and a push-off gait at 1.0 m/s whose feet slide.
    base, args = _settled(name, drive)
    decay = kick_decay(base, **args)
    largest = float(np.abs(jacobian(base, h=1e-6, **args)['multipliers'][0]))
    assert decay['fell'] == '' and len(decay['differences']) == 20
    # Two independent measures of one number: finite differences of the map at its fixed
    # point, and a walk's recovery from a kick of 1e-4.
    assert 0.2 < largest < 0.9
    assert decay['estimate'] == pytest.approx(largest, abs=0.15)
    # The differences shrink by orders of magnitude over the 20 steps.
    assert decay['differences'][-1] < 1e-3 * decay['differences'][0]


def test_kick_decay_rejects_a_kick_or_a_step_count_out_of_range():
    with pytest.raises(StepMapError, match='kick must be'):
        kick_decay(None, kick=0.0)
    with pytest.raises(StepMapError, match='steps >= 4'):
        kick_decay(None, steps=3)


@pytest.mark.slow
@pytest.mark.parametrize('drive', [(0.48, 0.875), (0.54, 1.1375)])
def test_the_push_off_gaits_survive_the_kicks_pushes_and_step_down_of_a_stable_gait(drive):
    r = limit_cycles.measure('pushoff', *drive, duration=60.0, kick_s=20.0)
    assert not r['fell'], r['reason']
    assert all(r['survived'].values()), r['survived']
    assert set(r['survived']) == {'rates x0.95', 'rates x1.05', 'push -5 N s',
                                  'push +5 N s', 'step-down 1 cm'}
    # The step-down lay in the walk's way: its heels went on striking beyond the edge.
    assert r['step_down_strikes_past_edge'] >= 10
    assert 0.85 < r['speed'] < 1.2
    # A contracting limit cycle: largest multiplier below 0.9.
    assert r['multiplier_estimate'] < 0.9
    assert r['froude_speed'] == pytest.approx(r['speed'] / math.sqrt(9.81 * 0.8))
