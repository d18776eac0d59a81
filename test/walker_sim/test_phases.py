"""The phase integrator (walker_sim.phases) against the event-driven simulator.

The simulator walks the stand-in programs from the 'orbit' initial state at its default
2 ms zero-order hold; its events are the reference.  The same step, written as a prescribed
phase sequence, is integrated from the same start state with the same programs.
"""

import copy

import pytest

from walker_sim import kernels as kn
from walker_sim import phases as ph
from walker_sim.dynamics import Foot
from walker_sim.errors import PhaseSequenceError, PhaseSpecError
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import Event, Walker
from walker_sim.standin import StandInController, orbit_state

PARAMS, SIM = WalkerParams(), SimParams()  # control period 2 ms, one RK4 step per period
TIME_TOL = 1e-4  # s, phase ends against the simulator's event times
SPEED_TOL = 1e-3  # relative


def _simulate(heel_strikes):
    """Walk the stand-in programs until `heel_strikes` heel strikes; returns the events and,
    per heel strike, the state and a copy of the controller at the start of its period."""
    walker, ctrl = Walker(PARAMS, SIM, orbit_state()), StandInController()
    events, starts = [], []
    while len(starts) < heel_strikes:
        snapshot = (walker.state, copy.deepcopy(ctrl))
        result = walker.step(ctrl.commands(walker.state))
        assert not result.fallen, result.events
        events.extend(result.events)
        for e in result.events:
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
                starts.append(snapshot)
    return events, starts


@pytest.fixture(scope='module')
def simulated():
    return _simulate(6)


def _first_step():
    """Step 1 from the orbit state (t = 0, a period start): the trailing knee strikes at
    once, its stop pulls and lets go, and it strikes again ~3.6 ms later."""
    free = ph.Contacts(False, Foot.HEEL, Foot.TOE)
    return (ph.Phase(free, ph.Guard.KNEE_STRIKE, (ph.Drop('knee'),)),
            ph.Phase(free, ph.Guard.KNEE_STRIKE)) + ph.standin_phases()


def _case(simulated, which):
    """(start state, program, hand-written phases, the simulator's events over the step).

    Step 1 starts at the orbit state (t = 0), step n > 1 at the start of the control period
    holding heel strike n - 1, so its sequence begins with the tail of the swing."""
    events, starts = simulated
    strikes = [e for e in events if e.kind == 'heel_strike']
    n = int(which.split()[-1])
    if n == 1:
        start, program, phases = orbit_state(), StandInController(), _first_step()
    else:
        start, program = starts[n - 2]
        program = copy.deepcopy(program)  # integrate() uses it as a controller in the loop
        phases = (ph.standin_phases()[-1],) + ph.standin_phases()
    span = [e for e in events if start.t <= e.time <= strikes[n - 1].time]
    return start, program, phases, span


def _check_against_the_simulator(res, sim_events):
    got = res.events
    assert [(e.kind, e.side) for e in got] == [(e.kind, e.side) for e in sim_events]
    for mine, theirs in zip(got, sim_events):
        assert abs(mine.time - theirs.time) < TIME_TOL, (mine, theirs)
        # Same integrator, grid, hold and root finder: the same crossing, well inside the
        # root finder's own tolerance.
        assert abs(mine.time - theirs.time) < SIM.event_time_tol, (mine, theirs)
    for p in res.phases:  # each phase ends at its first event, and nothing else fired
        assert p.events and p.events[0].time == p.end
        assert p.violations() == [], (p.phase, p.violations())
        assert p.lowest > -SIM.penetration_limit
    sim_hs = [(e.time, e.data[0]) for e in sim_events if e.kind == 'heel_strike']
    hs = res.heel_strikes()
    assert len(hs) == len(sim_hs) >= 1
    if len(hs) >= 2:
        v_sim = (sim_hs[-1][1] - sim_hs[0][1]) / (sim_hs[-1][0] - sim_hs[0][0])
        assert abs(res.speed() / v_sim - 1.0) < SPEED_TOL
        assert 0.40 < v_sim < 0.50  # the stand-in gait's speed, m/s


@pytest.mark.parametrize('which', ['step 1', 'step 2'])
def test_the_prescribed_step_reproduces_the_simulators_events_and_speed(simulated, which):
    """The hand-written stand-in step (phases.standin_phases) against the simulator."""
    start, program, phases, sim_events = _case(simulated, which)
    res = ph.integrate(ph.PhaseSequence(phases, ph.STANDIN_STEP_END), start, program,
                       PARAMS, SIM)
    _check_against_the_simulator(res, sim_events)


@pytest.mark.parametrize('which', ['step 1', 'step 2', 'step 3', 'step 5', 'step 6'])
def test_the_sequence_read_from_the_simulators_events_reproduces_them(simulated, which):
    """Whatever order the packed events of a step come in, the recorded phase sequence
    integrates back to the same events; for steps 1 and 2 it is the hand-written one.  (At
    the 2 ms hold the end of double support varies from step to step: in step 3 the sliding
    toe leaves at the stance foot strike's instant, in step 6 it leaves ~0.4 ms before it,
    in step 5 ~1 ms before it, touching down again 0.1 ms after it and leaving at once.)"""
    start, program, phases, sim_events = _case(simulated, which)
    seq = ph.sequence_from_events(sim_events, start)
    if which in ('step 1', 'step 2'):
        assert seq == ph.PhaseSequence(phases, ph.STANDIN_STEP_END)
    _check_against_the_simulator(ph.integrate(seq, start, program, PARAMS, SIM), sim_events)


def test_reading_a_fall_from_the_events_is_refused():
    fall = Event(0.1, 'fall', 'left', ('scuff',))
    with pytest.raises(PhaseSpecError, match='fall'):
        ph.sequence_from_events([fall], orbit_state())


def test_the_packed_events_of_the_stand_in_step_are_milliseconds_apart(simulated):
    """The slide, the heel hop and the rock back are real phases of a few ms (or none)."""
    start, program, phases, _ = _case(simulated, 'step 2')
    res = ph.integrate(ph.PhaseSequence(phases, ph.STANDIN_STEP_END), start, program,
                       PARAMS, SIM)
    durations = [p.end - p.start for p in res.phases[1:]]  # phases of standin_phases()
    slide, slide_flat, hop = durations[3], durations[4], durations[6]
    assert 1e-3 < slide < 10e-3 and 0.1e-3 < slide_flat < 10e-3 and 2e-3 < hop < 10e-3
    assert 0.7 < sum(durations) < 1.0  # one step, s


def test_a_skipped_unload_shows_as_a_violation_where_the_simulator_had_its_event(simulated):
    """Prescribe the trailing toe to hold until the stance toe comes down: its force guard
    crosses zero inside the phase, within one RK4 step of the simulator's slip event."""
    start, program, phases, sim_events = _case(simulated, 'step 2')
    wrong = phases[:3] + (ph.Phase(phases[3].contacts, ph.Guard.TOE1_DOWN),)
    res = ph.integrate(ph.PhaseSequence(wrong), start, program, PARAMS, SIM, trace=True)
    last = res.phases[-1]
    assert [g for g, _, _ in last.violations()] == [ph.Guard.TOE2_UNLOAD]
    slip = next(e.time for e in sim_events if e.kind == 'slip')
    crossed = last.trace_t[last.trace_g[:, ph.Guard.TOE2_UNLOAD] < 0.0][0]
    assert 0.0 < crossed - slip <= SIM.dt + 1e-12
    assert all(p.violations() == [] for p in res.phases[:-1])


def test_an_end_map_that_leaves_the_sequence_raises(simulated):
    """The swing knee strike's impulse lifts the stance heel: prescribing the stance foot to
    stay flat through it is a sequence the dynamics does not follow."""
    start, program, phases, _ = _case(simulated, 'step 2')
    seq = ph.PhaseSequence(phases[:7], end=ph.Contacts(True, Foot.FLAT, Foot.AIR))
    with pytest.raises(PhaseSequenceError, match='heel_off'):
        ph.integrate(seq, start, program, PARAMS, SIM)


def test_malformed_sequences_are_refused():
    heel_toe = ph.Contacts(False, Foot.HEEL, Foot.TOE)
    with pytest.raises(PhaseSpecError, match='cannot fire'):
        ph.Phase(ph.Contacts(False, Foot.FLAT, Foot.AIR), ph.Guard.HEEL1_DOWN)
    with pytest.raises(PhaseSpecError, match='fall'):
        ph.Phase(heel_toe, ph.Guard.HIP_LOW)
    with pytest.raises(PhaseSpecError):
        ph.Drop('ankle1')
    with pytest.raises(PhaseSpecError):
        ph.PhaseSequence(())
    seq = ph.PhaseSequence((ph.Phase(ph.Contacts(True, Foot.FLAT, Foot.AIR),
                                     ph.Guard.HEEL2_DOWN),))
    with pytest.raises(PhaseSpecError, match='start state'):
        ph.integrate(seq, orbit_state(), StandInController(), PARAMS, SIM)


def test_active_guards_follow_the_kernels_guard_table():
    """A flat foot can only unload; an airborne one can only come down; a free knee can
    only strike, a locked one only unlock."""
    g = ph.active_guards(ph.Contacts(False, Foot.FLAT, Foot.AIR))
    assert ph.Guard.HEEL1_UNLOAD in g and ph.Guard.TOE1_UNLOAD in g
    assert ph.Guard.HEEL1_DOWN not in g and ph.Guard.HEEL2_DOWN in g
    assert ph.Guard.KNEE_STRIKE in g and ph.Guard.KNEE_UNLOCK not in g
    assert ph.Guard.KNEE_UNLOCK in ph.active_guards(ph.Contacts(True, Foot.TOE, Foot.AIR))
    assert kn.G_HIP_LOW in g and kn.G_TILT in g


@pytest.mark.parametrize('split', [3, 7])
def test_a_step_integrated_in_two_segments_is_the_same_step(simulated, split):
    """Multiple shooting's building block: stop after a phase (inside a control period) and
    continue from the result's state with its held commands: the same events, bit for bit."""
    start, program, phases, _ = _case(simulated, 'step 2')
    whole = ph.integrate(ph.PhaseSequence(phases, ph.STANDIN_STEP_END), start,
                         copy.deepcopy(program), PARAMS, SIM)
    first = ph.integrate(ph.PhaseSequence(phases[:split], phases[split].contacts), start,
                         program, PARAMS, SIM)
    assert first.held is not None and first.state.t < first.period_end
    second = ph.integrate(ph.PhaseSequence(phases[split:], ph.STANDIN_STEP_END), first.state,
                          program, PARAMS, SIM, held=first.held, period_end=first.period_end)
    assert first.events + second.events == whole.events
    assert (second.state.q == whole.state.q).all() and (second.state.qd == whole.state.qd).all()
