"""Step measurement on the simulated walker's reference gait, in one process."""

import numpy as np
import pytest

from gait_supervisor.params import SupervisorParams
from gait_supervisor.steps import Foot, parse_foot, StepMeter
from walker_sim import kernels
from walker_sim.dynamics import Foot as Contact
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import Walker
from walker_sim.standin import orbit_state, StandInController

CONTROL_PERIOD = 0.0005   # s; the reference gait was found with a fine hold of the programs
DURATION = 8.0            # s of sim time, 9 heel strikes

# The reference gait (/work/shared/reference/stand-in-gait.md).
REFERENCE = {'speed': 0.4475, 'step_length': 0.393, 'step_period': 0.8775,
             'double_support_fraction': 0.35}


def walk_reference_gait():
    """Walk the stand-in gait, feeding a StepMeter as the supervisor node would be fed.

    Returns:
        (steps, heel x at each heel strike in m).
    """
    sim = SimParams(control_period=CONTROL_PERIOD, substeps=1)
    walker = Walker(WalkerParams(), sim, orbit_state())
    programs = StandInController()
    meter = StepMeter(SupervisorParams())
    steps, heels = [], []
    for _ in range(int(round(DURATION / CONTROL_PERIOD))):
        result = walker.step(programs.commands(walker.state))
        assert not result.fallen, walker.fallen
        for event in result.events:
            if event.kind == 'heel_strike':
                programs.heel_strike(event.time)
                meter.add_heel_strike(event.time, parse_foot(event.side))
                heels.append(event.data[0])
        meter.add_hip_sample(walker.t, walker.q[kernels.XH])
        meter.add_contacts(walker.t, *sides_on_ground(walker))
        steps += [outcome.step for outcome in meter.poll() if outcome.step is not None]
    return steps, heels


def sides_on_ground(walker):
    stance = walker.mode.foot(1) != Contact.AIR
    other = walker.mode.foot(2) != Contact.AIR
    return (stance, other) if walker.stance == 'left' else (other, stance)


@pytest.fixture(scope='module')
def reference_walk():
    return walk_reference_gait()


def test_reference_gait_measures_as_published(reference_walk):
    steps, _ = reference_walk
    assert len(steps) == 8
    assert [step.foot for step in steps] == [Foot.LEFT, Foot.RIGHT] * 4
    for step in steps:
        assert step.speed == pytest.approx(REFERENCE['speed'], abs=0.006)
        assert step.step_length == pytest.approx(REFERENCE['step_length'], abs=0.005)
        assert step.step_period == pytest.approx(REFERENCE['step_period'], abs=0.003)
        assert step.double_support_fraction == pytest.approx(
            REFERENCE['double_support_fraction'], abs=0.01)


def test_hip_travel_equals_the_distance_between_footfalls(reference_walk):
    steps, heels = reference_walk
    footfalls = np.diff(heels)
    assert [step.step_length for step in steps] == pytest.approx(list(footfalls), abs=1e-3)


def test_stance_fraction_follows_from_double_support_on_a_symmetric_gait(reference_walk):
    steps, _ = reference_walk
    for previous, step in zip(steps, steps[1:]):
        # The landing foot stood through the previous step and this one's double support.
        on_ground = previous.step_period + step.double_support_fraction * step.step_period
        expected = on_ground / (previous.step_period + step.step_period)
        assert step.stance_fraction == pytest.approx(expected, abs=0.005)
        assert step.swing_fraction == pytest.approx(1.0 - expected, abs=0.005)
