"""Period-one orbits of the step map (walker_sim.orbits) on the stand-in programs.

The step map runs from the section just after a heel strike to the next one, with the 2 ms
zero-order hold reset at each heel strike; its fixed point is solved over a prescribed
phase sequence and judged by the event-driven simulator started at the solution.
"""

import dataclasses

import numpy as np
import pytest

from walker_sim import orbits as ob
from walker_sim import phases as ph
from walker_sim.dynamics import Foot
from walker_sim.errors import OrbitError, PhaseSequenceError
from walker_sim.standin import controller_for, orbit_state

PERTURBATION = np.array([2e-3, -1e-3, 1.5e-3, 1e-2, -1e-2])  # rad, rad/s


@pytest.fixture(scope='module')
def seed():
    """A section state near the orbit: two steps of the simulator from the 'orbit' state."""
    return ob.seed_from_simulator(steps=2)


@pytest.fixture(scope='module')
def solved(seed):
    problem = ob.OrbitProblem(ob.standin_orbit_phases())
    return ob.solve(problem, ob.section_coords(seed) + PERTURBATION)


def test_the_section_chart_round_trips(seed):
    z = ob.section_coords(seed)
    state = ob.section_state(z, guess=seed.q)
    assert np.max(np.abs(state.q - seed.q)) < 1e-12
    assert np.max(np.abs(state.qd - seed.qd)) < 1e-10
    assert state.mode.anchors[0] == pytest.approx(seed.mode.anchors[0], abs=1e-12)
    assert state.mode.anchors[3] == pytest.approx(seed.mode.anchors[3], abs=1e-12)


def test_the_solver_converges_to_the_stand_in_orbit_from_a_perturbed_start(solved):
    assert solved.residual < 1e-8
    assert solved.periodicity < 1e-8  # the full state, not only the coordinates solved for
    assert solved.outcome.violations() == []  # no watched guard crossed: the sequence holds
    assert 0.45 < solved.outcome.speed < 0.46  # m/s
    assert 0.85 < solved.outcome.duration < 0.90  # s
    # The open-loop orbit is stable: every multiplier inside the unit circle.
    assert len(solved.multipliers) == len(ob.Z_NAMES)
    assert np.max(np.abs(solved.multipliers)) < 1.0


def test_the_event_driven_simulator_replays_the_orbit_as_periodic(solved):
    rp = ob.replay(solved.outcome.start, solved.program)
    assert rp.fall is None
    assert rp.periodicity < 1e-6
    assert rp.sequence() == solved.problem.sequence
    assert rp.speed == pytest.approx(solved.outcome.speed, rel=1e-9)
    assert rp.end.stance_side != rp.start.stance_side  # the legs swapped labels


def test_find_orbit_switches_to_the_sequence_the_simulator_walks(seed):
    """The seed's own step has toe off just after the stance foot strike; at the fixed point
    of that order the trailing toe's force crosses zero first, so the simulator walks the
    other order, and the second solve over it is the orbit."""
    seq = ob.sequence_of(seed)
    problem = ob.OrbitProblem(seq)
    sol, rp = ob.find_orbit(problem, ob.section_coords(seed), multipliers=False)
    assert sol.problem.sequence == ob.standin_orbit_phases()
    assert sol.residual < 1e-8 and rp.periodicity < 1e-6


def test_a_speed_row_with_a_knob_moves_the_orbit(solved):
    """One knob and a speed row: a square system whose solution has the asked speed."""
    problem = ob.OrbitProblem(ob.standin_orbit_phases(), knobs=('hip_amplitude',),
                              v_target=solved.outcome.speed + 0.005)
    x0 = np.append(solved.z, solved.program.hip_amplitude)
    sol = ob.solve(problem, x0, multipliers=False)
    assert sol.residual < 1e-8
    assert sol.outcome.speed == pytest.approx(problem.v_target, abs=1e-9)
    assert sol.knobs['hip_amplitude'] != pytest.approx(solved.program.hip_amplitude)


def test_malformed_problems_are_refused(seed):
    with pytest.raises(OrbitError, match='knob'):
        ob.OrbitProblem(ob.standin_orbit_phases(), knobs=('hip_amplitudo',))
    with pytest.raises(OrbitError, match='section'):
        ob.section_coords(orbit_state())  # knee free: not the section


def test_margin_rows_are_met_at_the_stand_in_orbit(solved):
    """Every contact that must hold carries >= 5 N, no heel or toe dips below the ground."""
    problem = dataclasses.replace(solved.problem, margins=ob.Margins())
    rows = ob.margin_table(problem, ob.step(problem, solved.z, trace=True))
    assert len(rows) == len(ob._margin_slots(problem.sequence))
    assert all(r.penalty == 0.0 and r.smallest >= r.limit for r in rows)


def test_a_solve_with_margin_rows_keeps_them(solved):
    problem = ob.OrbitProblem(ob.standin_orbit_phases(), knobs=('trailing_ankle_stiffness',),
                              v_target=solved.outcome.speed + 0.005, margins=ob.Margins())
    x0 = np.append(solved.z, solved.program.trailing_ankle_stiffness)
    sol = ob.solve(problem, x0, multipliers=False)
    assert sol.residual < 1e-8
    assert all(r.smallest >= r.limit for r in ob.margin_table(problem, sol.outcome))


@pytest.mark.slow
def test_the_constrained_solve_keeps_margins_at_its_solution(solved):
    problem = ob.OrbitProblem(ob.standin_orbit_phases(),
                              knobs=('trailing_ankle_stiffness', 'hip_amplitude'),
                              v_target=solved.outcome.speed + 0.01, margins=ob.Margins())
    x0 = np.concatenate([solved.z, [solved.program.trailing_ankle_stiffness,
                                    solved.program.hip_amplitude]])
    sol = ob.solve_constrained(problem, x0)
    assert sol.residual < 1e-8
    assert all(r.smallest >= r.limit - 1e-9 for r in ob.margin_table(problem, sol.outcome))


def test_the_push_off_phase_list_integrates_from_its_seed(solved):
    """The push-off order (heel-off in late stance, the stance foot on its toe at the heel
    strike) from the stand-in orbit's section state with the seed's ankle push; the
    heel-strike impulse then pulls on the trailing toe, so the step ends off the section."""
    seq = ob.pushoff_phases(end=None)
    res = ph.integrate(seq, solved.outcome.start, controller_for(ob.PUSHOFF_SEED))
    heel_off, heel_strike = res.phases[7].end, res.heel_strikes()[0][0]
    assert heel_strike - heel_off > 0.04  # s: on the toe for more than 40 ms
    assert all(p.violations() == [] for p in res.phases)
    assert ph.Contacts.of(res.state.mode) == ph.Contacts(True, Foot.HEEL, Foot.AIR)
    with pytest.raises(PhaseSequenceError, match='toe_off'):
        ph.integrate(ob.pushoff_phases(), solved.outcome.start,
                     controller_for(ob.PUSHOFF_SEED))
