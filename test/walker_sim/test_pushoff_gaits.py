"""The push-off gaits (walker_sim.pushoff_gaits): real walks of the event-driven simulator
with Coulomb friction, each step ending on the stance toe, at the paper's speeds."""

import math

import numpy as np
import pytest

from walker_sim import pushoff_gaits as pg
from walker_sim.errors import OrbitError
from walker_sim.simulator import Event

# name -> (speed m/s, step length m) of its period-one cycle at FRICTION
NAMED = {'pushoff-0.83': (0.832, 0.636), 'pushoff-0.86': (0.858, 0.649),
         'pushoff-1.00': (1.000, 0.778), 'pushoff-1.15': (1.150, 0.807)}


def _check_walk(walk, speed, length, settle=3):
    assert walk.fall is None
    steps = walk.steps[settle:]
    # every step after the first few ends on the stance toe, with the heel up >= 80 ms
    leads = [s.heel_off_lead for s in steps]
    assert min(leads) > 0.08, leads
    last = walk.last(6)
    assert walk.speed(6) == pytest.approx(speed, rel=0.01)
    assert np.mean([s.length for s in last]) == pytest.approx(length, rel=0.01)
    # feet slide for less than 6 % of each step (the trailing toe before its toe-off, the
    # contacts of an impact for about a millisecond)
    assert max(s.slide_time / s.period for s in last) < 0.06


def test_the_one_metre_per_second_gait_walks_on_its_toe_rocker():
    walk = pg.walk_program(pg.gait('pushoff-1.00'), 12.0)
    assert len(walk.steps) >= 14
    _check_walk(walk, *NAMED['pushoff-1.00'])
    # the paper's steps at 1.0 m/s are 0.79-0.89 m; the gait makes >= 0.75 m
    assert min(s.length for s in walk.last(6)) >= 0.75
    # the swing foot stays above the ground in mid-swing (its clearance is sampled)
    assert all(0.0 < s.clearance < 0.1 for s in walk.last(6))
    # its events: heel strike, stance foot flat (the trailing toe, driven into the ground
    # by that impact, stays down), trailing toe off, swing knee lock, which lifts the
    # stance heel, then the next heel strike, in that order each step
    strikes = [e for e in walk.events if e.kind == 'heel_strike']
    a, b = strikes[-3], strikes[-2]
    inside = [e for e in walk.events if a.time < e.time < b.time]
    order = [next(e.time for e in inside if e.kind == kind and e.side == side)
             for kind, side in (('foot_strike', a.side), ('toe_off', b.side),
                                ('knee_strike', b.side), ('heel_off', a.side))]
    assert order == sorted(order)


def test_with_the_papers_no_slip_contacts_the_trailing_toe_cannot_touch_down():
    """Why the gaits need a finite friction coefficient: the trailing toe, lifted by the
    first heel strike's impulse, touches down sliding backward, and stopping it without
    slip would take a pulling impulse."""
    walk = pg.walk_program(pg.gait('pushoff-1.00'), 2.0, pg.walker_params(friction=math.inf))
    assert walk.fall == 'touchdown not admissible: the new contact would pull'
    assert walk.end_time < 1.0


def test_too_much_friction_at_the_toe_off_is_reported_as_an_inconsistency():
    walk = pg.walk_program(pg.gait('pushoff-1.00'), 1.0, pg.walker_params(friction=1.5))
    assert walk.fall.startswith('no consistent contact for toe2 (Painleve)')
    assert 'mu = 1.5' in walk.fall


def test_steps_are_read_from_heel_strikes_and_slides_counted_in_their_step():
    ev = [Event(0.0, 'heel_strike', 'left', (0.0,)),
          Event(0.001, 'slip', 'left', ('heel', 'at impact')),
          Event(0.003, 'stick', 'left', ('heel',)),
          Event(0.05, 'slip', 'right', ('toe', 'friction cone')),
          Event(0.06, 'slip', 'right', ('toe', 'force reached zero')),
          Event(0.07, 'toe_off', 'right', ()),
          Event(0.5, 'heel_off', 'left', ()),
          Event(0.7, 'heel_strike', 'right', (0.6,)),
          Event(0.8, 'heel_strike', 'left', (1.1,)),
          Event(0.85, 'slip', 'left', ('heel', 'at impact'))]  # still sliding at the end
    steps = pg.steps_of(ev)
    assert len(steps) == 2
    first, second = steps
    assert (first.start, first.period, first.length) == (0.0, 0.7, 0.6)
    assert first.heel_off_lead == pytest.approx(0.2) and first.pushoff
    assert first.slide_time == pytest.approx(0.002 + 0.02)
    assert math.isnan(first.clearance)  # no swing samples given
    assert second.heel_off_lead == 0.0 and not second.pushoff
    assert second.slide_time == 0.0


def test_bad_names_and_durations_are_refused():
    with pytest.raises(OrbitError, match='pushoff-1.00'):
        pg.gait('pushoff-9')
    with pytest.raises(OrbitError, match='duration'):
        pg.walk_program(pg.gait('pushoff-1.00'), 0.0)
    with pytest.raises(OrbitError, match='duration'):
        pg.walk_program(pg.gait('pushoff-1.00'), float('nan'))


@pytest.mark.parametrize('name', sorted(NAMED))
def test_each_gait_is_a_period_one_limit_cycle_over_sixty_seconds(name):
    walk = pg.walk_program(pg.gait(name), 60.0)
    assert len(walk.steps) >= 75
    _check_walk(walk, *NAMED[name])
    # converged from the stand-in gait's 0.43 m/s to one cycle: the last 20 periods agree
    # to 10 us, the step lengths to 10 um
    assert walk.period_spread(20) < 1e-5
    assert max(abs(s.length - walk.steps[-1].length) for s in walk.last(20)) < 1e-5
