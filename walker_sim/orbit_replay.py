"""The judge of an orbit: the event-driven simulator over one step from a section state, with
the stand-in programs reset at the heel strike (walker_sim.orbits)."""

from __future__ import annotations

import dataclasses
from typing import Optional

import numpy as np

from walker_sim import kernels as kn
from walker_sim import phases as ph
from walker_sim.errors import OrbitError
from walker_sim.initial_states import shifted_along_ground
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import Event, Walker, WalkerState
from walker_sim.standin import StandInParams, controller_for, orbit_state

__all__ = ['Replay', 'replay', 'seed_from_simulator', 'sequence_of']


class _Recorder(Walker):
    """The event-driven simulator, noting its state right after its first heel strike (the
    event table's handler with its settle step: the state the next period continues from)."""

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.after_heel_strike: Optional[WalkerState] = None
        self.events_to_heel_strike: tuple[Event, ...] = ()
        self.events: list[Event] = []

    def _handle(self, gi: int) -> None:
        first = len(self._pending)
        super()._handle(gi)
        if self.after_heel_strike is None and any(
                e.kind == 'heel_strike' for e in self._pending[first:]):
            self.after_heel_strike = self.state
            self.events_to_heel_strike = tuple(self.events + self._pending)


@dataclasses.dataclass(frozen=True)
class Replay:
    """The event-driven simulator over one step from a section state.

    Attributes:
        start: the section state it started from.
        end: its state right after the next heel strike (None if it fell before).
        events: its events up to and including that heel strike's instant.
        periodicity: max |end - start| over the full state after the shift (inf if it fell).
        speed: mean speed over the step, m/s (nan if it fell).
        fall: the fall reason, or None.
    """

    start: WalkerState
    end: Optional[WalkerState]
    events: tuple[Event, ...]
    periodicity: float
    speed: float
    fall: Optional[str]

    def sequence(self) -> ph.PhaseSequence:
        """The phase sequence the simulator went through (phases.sequence_from_events)."""
        return ph.sequence_from_events(self.events, self.start)


def replay(start: WalkerState, program: StandInParams = StandInParams(),
           params: WalkerParams = WalkerParams(), sim: SimParams = SimParams(),
           max_time: float = 2.0) -> Replay:
    """Walk the event-driven simulator from a section state (t = 0, the programs' clock at
    0) to its next heel strike, with the stand-in programs of constants `program`."""
    w, ctrl = _Recorder(params, sim, start), controller_for(program)
    ctrl.heel_strike(start.t)
    while w.after_heel_strike is None and not w.fallen and w.t - start.t < max_time:
        res = w.step(ctrl.commands(w.state))
        w.events.extend(res.events)
        for e in res.events:
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
    end = w.after_heel_strike
    if end is None:
        return Replay(start, None, tuple(w.events), np.inf, np.nan,
                      w.fallen or f'no heel strike within {max_time} s')
    hs = next(e for e in w.events_to_heel_strike if e.kind == 'heel_strike')
    dq = end.q - start.q
    dq[kn.XH] = 0.0
    per = float(max(np.max(np.abs(dq)), np.max(np.abs(end.qd - start.qd))))
    speed = float((end.q[kn.XH] - start.q[kn.XH]) / (hs.time - start.t))
    events = tuple(e for e in w.events_to_heel_strike if e.time <= hs.time)
    return Replay(start, end, events, per, speed, None)


def _at_origin(state: WalkerState, params: WalkerParams) -> WalkerState:
    """A section state moved to t = 0, hip at x = 0, left stance, step 0."""
    shift = -state.q[kn.XH] / np.cos(params.slope)
    s = shifted_along_ground(state, params, shift)
    return WalkerState(0.0, s.q, s.qd, s.mode, 'left', 0, False, s.foot2_was_down)


def seed_from_simulator(steps: int = 4, program: StandInParams = StandInParams(),
                        params: WalkerParams = WalkerParams(),
                        sim: SimParams = SimParams()) -> WalkerState:
    """A section state near the stand-in orbit: walk the simulator from the 'orbit' state
    for `steps` steps (each restarted at its heel strike with the grid reset, as the step map
    does), and return the last one moved to the origin."""
    state = orbit_state()
    r = replay(state, program, params, sim)
    for _ in range(steps):
        if r.end is None:
            raise OrbitError(f'the seed walk fell: {r.fall}')
        state = _at_origin(r.end, params)
        r = replay(state, program, params, sim)
    return state


def sequence_of(start: WalkerState, program: StandInParams = StandInParams(),
                params: WalkerParams = WalkerParams(),
                sim: SimParams = SimParams()) -> ph.PhaseSequence:
    """The phase sequence the simulator walks over one step from a section state."""
    r = replay(start, program, params, sim)
    if r.end is None:
        raise OrbitError(f'the simulator fell over the step: {r.fall}')
    seq = r.sequence()
    if seq.end != seq.phases[0].contacts:
        raise OrbitError(f'the step ends in {seq.end}, not in {seq.phases[0].contacts} where '
                         'it started')
    return seq
