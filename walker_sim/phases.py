"""A step as a prescribed sequence of contact phases, and an integrator that follows one.

The event-driven simulator (``walker_sim.simulator``) lets the dynamics choose the phase
sequence: whichever guard crosses zero first ends the phase.  Hybrid multiple shooting needs
the opposite: the sequence is prescribed and the trajectory is checked against it.  Here

* a ``Phase`` is a contact set held fixed (swing-knee lock, each foot's contact state), the
  one guard (a ``kernels`` guard index) whose zero crossing ends it, and what happens at its
  end: the event table's own action for that guard (``events.py``: knee strike, knee unlock,
  touchdown or heel strike, foot strike, unload or slide) followed by prescribed follow-ups
  (``KneeStrike``, ``Drop``: what the simulator's settle step does at the same instant);
* ``integrate`` follows a ``PhaseSequence`` with the simulator's own integrator: RK4 on the
  phase's constraint set at ``sim.dt`` (``kernels.rk4_step_from``, projection included), the
  guard located by the simulator's root finder to ``sim.event_time_tol`` and the commands of a
  spring program held for each control period from its start, as ``Walker.step`` holds them.
  Every other guard is watched but never acted on: its minimum along the phase is reported,
  so a caller sees a contact that unloads while it should hold, a heel or toe that goes
  below the ground, or a knee that would strike.

A phase-end map that does not land in the next phase's contact set (an impact that drops a
contact, a slide instead of a lift-off, a fall) raises ``PhaseSequenceError``.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from typing import Optional, Protocol, Union

import numpy as np
from numba import njit

from walker_sim import events
from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode
from walker_sim.errors import PhaseSequenceError, PhaseSpecError
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import Event, JointCommands, Walker, WalkerState

__all__ = ['Guard', 'Contacts', 'KneeStrike', 'Drop', 'Phase', 'PhaseSequence', 'Program',
           'PhaseResult', 'SequenceResult', 'integrate', 'active_guards', 'standin_phases',
           'sequence_from_events', 'STANDIN_STEP_END']


class Guard(enum.IntEnum):
    """The simulator's guards (``kernels.guards``): a phase ends where its guard goes below
    zero.  DOWN guards are a point's height above the ground (m, offset by the position
    guard offset), UNLOAD guards its normal force (N, offset by the force guard offset)."""

    KNEE_STRIKE = kn.G_KNEE_STRIKE  # swing knee flexion reaches 0
    KNEE_UNLOCK = kn.G_KNEE_UNLOCK  # the knee stop's force would pull
    HEEL1_DOWN = 2
    TOE1_DOWN = 3
    HEEL1_UNLOAD = 4
    TOE1_UNLOAD = 5
    HEEL2_DOWN = 6
    TOE2_DOWN = 7
    HEEL2_UNLOAD = 8
    TOE2_UNLOAD = 9
    HIP_LOW = kn.G_HIP_LOW  # watched only: a fall
    TILT = kn.G_TILT  # watched only: a fall
    CONE1 = kn.G_CONE1  # foot 1's force leaves its friction cone (finite friction only)
    CONE2 = kn.G_CONE2
    SLIDE1 = kn.G_SLIDE1  # foot 1's slide comes to rest (finite friction only)
    SLIDE2 = kn.G_SLIDE2


_FALL_GUARDS = (Guard.HIP_LOW, Guard.TILT)
_CONTACT_NAMES = ('knee', 'heel1', 'toe1', 'heel2', 'toe2')


@dataclasses.dataclass(frozen=True)
class Contacts:
    """The contact set of a phase: swing-knee lock and each foot's contact state.

    Anchors (where along the ground, m) are not part of it: they follow from the state at
    the event that made each contact.
    """

    knee_locked: bool
    foot1: Foot
    foot2: Foot

    @classmethod
    def of(cls, mode: Mode) -> 'Contacts':
        """The contact set of a simulator mode."""
        return cls(bool(mode.knee_locked), Foot(mode.foot1), Foot(mode.foot2))

    def __str__(self) -> str:
        knee = 'knee locked' if self.knee_locked else 'knee free'
        return f'({knee}, foot 1 {self.foot1.name}, foot 2 {self.foot2.name})'


_SLIDES = (Foot.HEEL_SLIDE, Foot.TOE_SLIDE, Foot.FLAT_SLIDE)
_FRICTION = dataclasses.replace(WalkerParams(), friction_coefficient=1.0).as_array()


def active_guards(contacts: Contacts, friction: bool = False) -> tuple[Guard, ...]:
    """The guards ``kernels.guards`` evaluates in a contact set (the others are inactive).

    With `friction`, also those of a finite friction coefficient: the cone guard of a
    sticking foot and the slide guard of a sliding one.
    """
    feet = (contacts.foot1, contacts.foot2)
    slides = [1 if friction and f in _SLIDES else 0 for f in feet]
    mode = np.array([int(contacts.knee_locked), int(feet[0]), int(feet[1])] + slides,
                    dtype=np.int64)
    P = _FRICTION if friction else WalkerParams().as_array()
    g = kn.guards(P, np.zeros(kn.NQ), np.zeros((kn.NPT, 2)), np.zeros(kn.NF_SIZE), mode,
                  np.zeros(5), np.zeros(2))
    return tuple(Guard(i) for i in range(kn.NG) if g[i] != kn.INACTIVE)


@dataclasses.dataclass(frozen=True)
class KneeStrike:
    """Follow-up: strike the swing knee at once (an inelastic impact into the knee lock), as
    the simulator's settle step does to a free knee found straight and extending."""

    def apply(self, w: Walker) -> None:
        """Apply to the scratch walker."""
        events.knee_strike(w)


@dataclasses.dataclass(frozen=True)
class Drop:
    """Follow-up: remove a contact whose force pulls right after an event, as the simulator's
    settle step does ('knee', 'heel1', 'toe1', 'heel2' or 'toe2'); a heel or toe that would
    then accelerate into the ground slides instead (``events._drop``)."""

    contact: str

    def __post_init__(self) -> None:
        if self.contact not in _CONTACT_NAMES:
            raise PhaseSpecError(f'Drop: contact {self.contact!r} is not one of '
                                 f'{_CONTACT_NAMES}')

    def apply(self, w: Walker) -> None:
        """Apply to the scratch walker (the same calls as ``events.settle``)."""
        if self.contact == 'knee':
            w.mode = dataclasses.replace(w.mode, knee_locked=False)
            events._report_drop(w, 'knee', 'force would pull')
        else:
            events._drop(w, self.contact, 'force would pull')
        events._project(w)


FollowUp = Union[KneeStrike, Drop]


@dataclasses.dataclass(frozen=True)
class Phase:
    """One contact phase: the contact set held, the guard that ends it, the follow-ups.

    At the guard's zero crossing the event table's action for that guard in this contact set
    is applied (``events.act``: ``events.handle`` without its settle step), then `then` in order.

    Attributes:
        contacts: the contact set held during the phase.
        guard: the guard whose crossing ends the phase (not HIP_LOW or TILT, which are
            falls); it must be active in `contacts`.
        then: follow-ups applied at the same instant after the guard's action.
        max_duration: the phase fails (PhaseSequenceError) if its guard has not crossed
            after this long, s.
    """

    contacts: Contacts
    guard: Guard
    then: tuple[FollowUp, ...] = ()
    max_duration: float = 1.2

    def __post_init__(self) -> None:
        if self.guard in _FALL_GUARDS:
            raise PhaseSpecError(f'{self.guard.name} is a fall, not the end of a phase')
        if self.guard not in active_guards(self.contacts, friction=True):
            raise PhaseSpecError(f'guard {self.guard.name} cannot fire in {self.contacts}')
        for f in self.then:
            if not isinstance(f, (KneeStrike, Drop)):
                raise PhaseSpecError(f'follow-up {f!r} is not a KneeStrike or a Drop')
        if not self.max_duration > 0.0:
            raise PhaseSpecError(f'max_duration must be > 0 s, got {self.max_duration}')


@dataclasses.dataclass(frozen=True)
class PhaseSequence:
    """Phases in order; `end` (optional) is the contact set the last phase's end map must
    land in (e.g. the first phase's contact set of the next step)."""

    phases: tuple[Phase, ...]
    end: Optional[Contacts] = None

    def __post_init__(self) -> None:
        if not self.phases:
            raise PhaseSpecError('a phase sequence needs at least one phase')
        for p in self.phases:
            if not isinstance(p, Phase):
                raise PhaseSpecError(f'{p!r} is not a Phase')


class Program(Protocol):
    """Spring commands as the controller interface the simulator's drivers use: commands for
    the control period starting at a state, and a reset at each heel strike (so programs of
    the time since heel strike, like ``standin.StandInController``, fit)."""

    def commands(self, state: WalkerState) -> JointCommands:
        """Commands held for the control period that starts at `state`."""

    def heel_strike(self, t: float) -> None:
        """A heel strike happened at sim time t (s); told after its control period."""


@dataclasses.dataclass(frozen=True)
class PhaseResult:
    """One integrated phase.

    Attributes:
        phase: the prescribed phase.
        start, end: sim times of its start and of its guard's crossing, s.
        q_end, qd_end: the state at the crossing, before the end map (m, rad; m/s, rad/s).
        state: the state after the end map (the next phase's start).
        events: the simulator events the end map emitted, in order.
        guard_min: the smallest value of each guard (index Guard) over the phase, taken at
            its start, at every RK4 step and at its end; kernels.INACTIVE where the guard is
            inactive.  m for DOWN guards and KNEE_STRIKE (rad), N for UNLOAD and KNEE_UNLOCK.
        guard_min_time: where each minimum was taken, s.
        lowest: lowest heel or toe height above the ground seen in the phase, m.
        trace_t, trace_g: sim times (s) and guard values at every evaluated RK4 step (only
            when integrate(..., trace=True); empty otherwise).
    """

    phase: Phase
    start: float
    end: float
    q_end: np.ndarray
    qd_end: np.ndarray
    state: WalkerState
    events: tuple[Event, ...]
    guard_min: np.ndarray
    guard_min_time: np.ndarray
    lowest: float
    trace_t: np.ndarray
    trace_g: np.ndarray

    def violations(self) -> list[tuple[Guard, float, float]]:
        """(guard, minimum, time in s) of every guard other than the phase's own that went
        below zero: the event-driven simulator would have left the sequence there."""
        return [(Guard(i), float(self.guard_min[i]), float(self.guard_min_time[i]))
                for i in range(kn.NG)
                if i != self.phase.guard and self.guard_min[i] < 0.0]


@dataclasses.dataclass(frozen=True)
class SequenceResult:
    """All phases of one integration; `state` is the state after the last end map.

    `held` and `period_end` (s) are the commands of the control period still open at the
    end and where it ends (None when the last end map fell on a period's end): pass them to
    integrate() to continue from `state` exactly as the simulator would.
    """

    phases: tuple[PhaseResult, ...]
    state: WalkerState
    held: Optional[JointCommands] = None
    period_end: Optional[float] = None

    @property
    def events(self) -> tuple[Event, ...]:
        """Every event the end maps emitted, in order."""
        return tuple(e for p in self.phases for e in p.events)

    def heel_strikes(self) -> list[tuple[float, float]]:
        """(sim time s, new stance heel's position along the ground m) of each heel strike."""
        return [(e.time, float(e.data[0])) for e in self.events if e.kind == 'heel_strike']

    def speed(self) -> float:
        """Average speed between the first and the last heel strike, m/s (heel to heel)."""
        hs = self.heel_strikes()
        if len(hs) < 2:
            raise PhaseSpecError(f'speed needs two heel strikes, the sequence had {len(hs)}')
        return (hs[-1][1] - hs[0][1]) / (hs[-1][0] - hs[0][0])


@njit(cache=True)
def _advance_to(P, a, q, qd, nsteps, h, eq, k, c, mode, anchors, offsets, tol, target):
    """kernels.advance with one guard acted on: up to nsteps RK4 steps of size h, stopping
    where guard `target` crosses zero (located as the simulator locates it); every guard is
    recorded at each accepted step.

    Returns (q, qd, time advanced, crossed, lowest heel/toe height, times of the recorded
    guard rows relative to the start, the guard rows (n, NG)).
    """
    g0, _, low, acc0 = kn.guards_at(P, a, q, qd, eq, k, c, mode, anchors, offsets)
    rec_t = np.zeros(nsteps + 1)
    rec_g = np.empty((nsteps + 1, kn.NG))
    rec_g[0] = g0
    if g0[target] < 0.0:
        return q, qd, 0.0, True, low, rec_t[:1], rec_g[:1]
    elapsed = 0.0
    for i in range(nsteps):
        q1, qd1 = kn.rk4_step_from(P, a, q, qd, acc0, h, eq, k, c, mode, anchors)
        g1, _, low1, acc1 = kn.guards_at(P, a, q1, qd1, eq, k, c, mode, anchors, offsets)
        if g1[target] < 0.0:
            tau = kn._locate(P, a, q, qd, h, eq, k, c, mode, anchors, offsets, target,
                             g0[target], g1[target], tol)
            qe, qde = kn.rk4_step_from(P, a, q, qd, acc0, tau, eq, k, c, mode, anchors)
            ge, _, lowe, _ = kn.guards_at(P, a, qe, qde, eq, k, c, mode, anchors, offsets)
            rec_t[i + 1] = elapsed + tau
            rec_g[i + 1] = ge
            return qe, qde, elapsed + tau, True, min(low, lowe), rec_t[:i + 2], rec_g[:i + 2]
        q, qd, g0, acc0 = q1, qd1, g1, acc1
        low = min(low, low1)
        elapsed += h
        rec_t[i + 1] = elapsed
        rec_g[i + 1] = g1
    return q, qd, elapsed, False, low, rec_t, rec_g


class _Run:
    """The scratch walker, the program and the control-period clock of one integration."""

    def __init__(self, start: WalkerState, program: Program, params: WalkerParams,
                 sim: SimParams, held: Optional[JointCommands],
                 period_end: Optional[float]) -> None:
        self.w = Walker(params, sim, start)  # projects the start state onto its mode
        self.program, self.sim = program, sim
        self.t_end: Optional[float] = None  # end of the open control period
        self.cmd: Optional[JointCommands] = None
        if (held is None) != (period_end is None):
            raise PhaseSpecError('held commands and period_end go together')
        if held is not None:
            if not start.t < period_end <= start.t + sim.control_period + 1e-12:
                raise PhaseSpecError(f'period_end {period_end} s is not within one control '
                                     f'period after the start at {start.t} s')
            self.cmd, self.t_end = held, float(period_end)
            self.w._cmd = held

    def open_period(self) -> None:
        """Commands for the period starting now, held to its end (as Walker.step)."""
        w = self.w
        self.cmd = self.program.commands(w.state)
        w._cmd, w._pending = self.cmd, []
        self.t_end = w.t + self.sim.control_period

    def close_period(self) -> None:
        """Walker.step's end-of-period bookkeeping, then the driver's heel-strike resets."""
        w = self.w
        if w.mode.foot2 != Foot.AIR:
            w._foot2_was_down = True
        elif not w.fallen and not w.swing_started and w._foot2_was_down:
            heights = w.model.heights(w.q)
            w.swing_started = bool(min(heights[2], heights[3]) > self.sim.swing_clearance)
        self.tell_heel_strikes()
        self.t_end = None

    def tell_heel_strikes(self) -> None:
        """The driver's resets: the program hears of the period's heel strikes."""
        for e in self.w._pending:
            if e.kind == 'heel_strike':
                self.program.heel_strike(e.time)
        self.w._pending = []

    def phase(self, index: int, phase: Phase, trace: bool):
        """Integrate to the phase's guard; returns the pieces of a PhaseResult."""
        w, sim = self.w, self.sim
        start = w.t
        gmin = np.full(kn.NG, kn.INACTIVE)
        gmin_t = np.full(kn.NG, start)
        lowest = np.inf
        ts, gs = [], []
        while True:
            if self.t_end is None:
                self.open_period()
            rem = self.t_end - w.t
            if rem <= 1e-12:
                self.close_period()
                continue
            n = max(1, math.ceil(rem / sim.dt - 1e-9))
            eq, k, c = w._leg_arrays(self.cmd)
            m, anchors = w.mode.arrays()
            try:
                q, qd, dt, crossed, low, rt, rg = _advance_to(
                    w.model.P, w.model.arms, w.q, w.qd, n, rem / n, eq, k, c, m, anchors,
                    w._offsets, sim.event_time_tol, int(phase.guard))
            except np.linalg.LinAlgError:
                raise PhaseSequenceError(
                    f'phase {index} {phase.contacts}: singular constraint set at '
                    f't = {w.t:.6f} s') from None
            rt = rt + w.t
            col_min, col_arg = rg.min(axis=0), rg.argmin(axis=0)
            lower = col_min < gmin
            gmin = np.where(lower, col_min, gmin)
            gmin_t = np.where(lower, rt[col_arg], gmin_t)
            lowest = min(lowest, low)
            if trace:
                ts.append(rt)
                gs.append(rg)
            w.q, w.qd = q, qd
            if crossed:
                w.t = w.t + dt
                break
            w.t = self.t_end
            self.close_period()
            if w.t - start > phase.max_duration:
                raise PhaseSequenceError(
                    f'phase {index} {phase.contacts}: guard {phase.guard.name} not reached '
                    f'within {phase.max_duration} s (from t = {start:.6f} s)')
        return (start, w.t, w.q.copy(), w.qd.copy(), gmin, gmin_t, float(lowest),
                np.concatenate(ts) if ts else np.zeros(0),
                np.concatenate(gs) if gs else np.zeros((0, kn.NG)))

    def end_map(self, index: int, phase: Phase, expected: Optional[Contacts]):
        """The guard's event-table action, then the follow-ups; returns the emitted events."""
        w = self.w
        first = len(w._pending)
        events.act(w, int(phase.guard))
        for f in phase.then:
            if w.fallen:
                break
            f.apply(w)
        emitted = tuple(w._pending[first:])
        if w.fallen:
            raise PhaseSequenceError(
                f'phase {index} {phase.contacts} end ({phase.guard.name}) at '
                f't = {w.t:.6f} s: {w.fallen}')
        got = Contacts.of(w.mode)
        if expected is not None and got != expected:
            kinds = ', '.join(e.kind for e in emitted)
            raise PhaseSequenceError(
                f'phase {index} {phase.contacts} end ({phase.guard.name}) at '
                f't = {w.t:.6f} s landed in {got}, not {expected} (events: {kinds})')
        return emitted


def integrate(sequence: PhaseSequence, start: WalkerState, program: Program,
              params: WalkerParams = WalkerParams(), sim: SimParams = SimParams(),
              trace: bool = False, held: Optional[JointCommands] = None,
              period_end: Optional[float] = None) -> SequenceResult:
    """Follow a prescribed phase sequence from `start` under a spring program.

    Args:
        sequence: the phases; the first one's contact set must be the start state's.
        start: the start state (projected onto its mode's constraints, as a Walker does
            with a new state); the start of a control period unless `held` is given.  A
            start in the air before the swing has cleared the ground loses the simulator's
            note that the foot was down (WalkerState does not carry it): start such
            segments after swing_started.
        program: commands for each control period (held for sim.control_period), told of
            each heel strike after the period it happened in, as the simulator's drivers do.
            It is used, and its internal state changed, as a controller in the loop is.
        params, sim: the walker and the simulator settings (sim.dt, sim.event_time_tol, the
            guard offsets and the joint damping are the simulator's).
        trace: keep every guard at every RK4 step (PhaseResult.trace_t, trace_g).
        held, period_end: start inside a control period, holding these commands until
            period_end (s), as SequenceResult.held and period_end give them.

    Returns:
        One PhaseResult per phase and the state after the last end map.

    Raises:
        PhaseSpecError: the start state is not in the first phase's contact set.
        PhaseSequenceError: an end map left the sequence (see the module docstring), or a
            phase's guard was not reached within its max_duration.
    """
    run = _Run(start, program, params, sim, held, period_end)
    first = sequence.phases[0].contacts
    if Contacts.of(run.w.mode) != first:
        raise PhaseSpecError(f'the start state is in {Contacts.of(run.w.mode)}, the first '
                             f'phase in {first}')
    out = []
    phases = sequence.phases
    for i, phase in enumerate(phases):
        (t0, t1, q_end, qd_end, gmin, gmin_t, lowest, trace_t,
         trace_g) = run.phase(i, phase, trace)
        expected = phases[i + 1].contacts if i + 1 < len(phases) else sequence.end
        emitted = run.end_map(i, phase, expected)
        out.append(PhaseResult(phase, t0, t1, q_end, qd_end, run.w.state, emitted, gmin,
                               gmin_t, lowest, trace_t, trace_g))
    if run.t_end is not None and run.t_end - run.w.t <= 1e-12:
        run.close_period()
    elif run.t_end is not None:
        # The period stays open for a continuation; the program is told of its heel strikes
        # now (it is asked for commands only at the next period's start, so it cannot tell).
        run.tell_heel_strikes()
    return SequenceResult(tuple(out), run.w.state,
                          run.cmd if run.t_end is not None else None, run.t_end)


def standin_phases() -> tuple[Phase, ...]:
    """The stand-in gait's step as the simulator walks it (2 ms zero-order hold), heel
    strike to heel strike, legs labelled after the first heel strike (leg 1 = stance):

    0. knee locked, stance heel, trailing toe: the stance toe comes down (foot strike) and
       at once rocks back (its force pulls: Drop toe1);
    1. the same contacts until the trailing knee unlocks by itself;
    2. knee free: the trailing toe's force reaches zero while it would accelerate into the
       ground, so it slides (TOE_SLIDE);
    3. the sliding trailing toe (~4 ms) until the stance toe comes down flat;
    4. stance foot flat, trailing toe sliding (~2 ms) until its force reaches zero (toe off);
    5. single support, stance foot flat, until the swing knee strikes; the strike's impulse
       pulls on the stance heel, which leaves (heel off at impact);
    6. knee locked, stance foot on its toe (~6 ms hop) until the heel comes back down;
    7. stance foot flat until the swing heel strikes: relabel, trailing knee released, the
       impact lifts the new trailing heel (heel off at impact), and the free trailing knee,
       straight and extending, strikes at once (KneeStrike).
    """
    locked_heel_toe = Contacts(True, Foot.HEEL, Foot.TOE)
    return (
        Phase(locked_heel_toe, Guard.TOE1_DOWN, (Drop('toe1'),)),
        Phase(locked_heel_toe, Guard.KNEE_UNLOCK),
        Phase(Contacts(False, Foot.HEEL, Foot.TOE), Guard.TOE2_UNLOAD),
        Phase(Contacts(False, Foot.HEEL, Foot.TOE_SLIDE), Guard.TOE1_DOWN),
        Phase(Contacts(False, Foot.FLAT, Foot.TOE_SLIDE), Guard.TOE2_UNLOAD),
        Phase(Contacts(False, Foot.FLAT, Foot.AIR), Guard.KNEE_STRIKE),
        Phase(Contacts(True, Foot.TOE, Foot.AIR), Guard.HEEL1_DOWN),
        Phase(Contacts(True, Foot.FLAT, Foot.AIR), Guard.HEEL2_DOWN, (KneeStrike(),)),
    )


STANDIN_STEP_END = Contacts(True, Foot.HEEL, Foot.TOE)


_WOULD_PULL, _AT_IMPACT = 'force would pull', 'at impact'
_CONE = 'friction cone'
_FRICTION_SLIPS = (_CONE, 'slide reversed')
_UNLOADED_POINT = {'heel_off': 'heel', 'rock_back': 'toe', 'toe_off': 'toe', 'lift_off': 'heel'}
_AFTER_UNLOAD = {'heel_off': Foot.TOE, 'rock_back': Foot.HEEL, 'toe_off': Foot.AIR,
                 'lift_off': Foot.AIR}
_ENDS_A_RUN = ('scuff', 'bent_knee_landing', 'fall')


def _foot_guard(leg: int, point: str, down: bool) -> Guard:
    return Guard(2 + 4 * (leg - 1) + (0 if down else 2) + (0 if point == 'heel' else 1))


def _impact_drops_last(events):
    """The events with each run of 'at impact' drops moved after the event that follows
    them: an impact reports the contacts it dropped before its own event (a knee strike, a
    foot strike), so the drops belong after it."""
    held: list[Event] = []
    for e in events:
        if e.data and e.data[-1] == _AT_IMPACT:
            held.append(e)
            continue
        yield e
        yield from held
        held = []
    yield from held


def sequence_from_events(events, start: WalkerState) -> PhaseSequence:
    """The phase sequence the event-driven simulator went through, read from its events.

    Args:
        events: the simulator's events (``StepResult.events``) from `start` on, in order,
            ending with a complete event (all events of its instant included).
        start: the state the events start from (its mode and stance side).

    Each event that a guard's crossing causes ends a phase; events at the same instant that
    settling caused ('force would pull' drops, the knee strike right after an event) become
    the phase's follow-ups, and those an impact caused ('at impact') are part of its end map.
    The contact sets are tracked through the events' meanings (the event table of
    docs/walker_sim.md); ``integrate`` then checks each of them against the dynamics.

    Raises:
        PhaseSpecError: a scuff, a fall, a bent-knee landing, or a settling event with no
            event before it at its instant.
    """
    knee, feet, stance = bool(start.mode.knee_locked), [start.mode.foot1,
                                                         start.mode.foot2], start.stance_side
    rows: list[list] = []  # [time, contacts, guard, follow-ups]
    for e in _impact_drops_last(events):
        if e.kind in _ENDS_A_RUN:
            raise PhaseSpecError(f'{e.kind} at t = {e.time:.6f} s ends the sequence')
        leg = 1 if e.side == stance else 2
        cur = rows[-1] if rows and rows[-1][0] == e.time else None
        why = e.data[-1] if e.data else None
        here = Contacts(knee, Foot(feet[0]), Foot(feet[1]))
        if why == _WOULD_PULL:
            if cur is None:
                raise PhaseSpecError(f'{e.kind} ({why}) at t = {e.time:.6f} s follows no '
                                     'event')
            point = e.data[0] if e.kind == 'slip' else _UNLOADED_POINT.get(e.kind)
            cur[3].append(Drop('knee' if e.kind == 'knee_unlock' else f'{point}{leg}'))
        elif why == _AT_IMPACT or e.kind == 'knee_release':
            pass
        elif e.kind == 'heel_strike':
            if cur is not None and cur[2] == Guard.KNEE_STRIKE and not cur[3]:
                cur[2] = Guard.HEEL2_DOWN  # heel_strike struck the straight knee first
            else:
                rows.append([e.time, here, Guard.HEEL2_DOWN, []])
        elif e.kind == 'knee_strike' and cur is not None:
            cur[3].append(KneeStrike())
        elif e.kind == 'touchdown' and cur is not None and not cur[3]:
            pass  # the other foot's heel, made in the same impact
        elif e.kind == 'knee_strike':
            rows.append([e.time, here, Guard.KNEE_STRIKE, []])
        elif e.kind == 'knee_unlock':
            rows.append([e.time, here, Guard.KNEE_UNLOCK, []])
        elif e.kind == 'foot_strike':
            on_heel = feet[leg - 1] in (Foot.HEEL, Foot.HEEL_SLIDE)
            rows.append([e.time, here, _foot_guard(leg, 'toe' if on_heel else 'heel', True),
                         []])
        elif e.kind == 'touchdown':
            rows.append([e.time, here, _foot_guard(leg, e.data[0], True), []])
        elif e.kind == 'slip' and why in _FRICTION_SLIPS:
            rows.append([e.time, here, Guard(kn.G_CONE1 + leg - 1 if why == _CONE
                                             else kn.G_SLIDE1 + leg - 1), []])
        elif e.kind == 'slip':
            rows.append([e.time, here, _foot_guard(leg, e.data[0], False), []])
        elif e.kind == 'stick':
            rows.append([e.time, here, Guard(kn.G_SLIDE1 + leg - 1), []])
        elif e.kind in _UNLOADED_POINT:
            rows.append([e.time, here, _foot_guard(leg, _UNLOADED_POINT[e.kind], False), []])
        else:
            raise PhaseSpecError(f'event {e.kind!r} at t = {e.time:.6f} s is not a phase end')
        # What the event did to the contact set.
        if e.kind == 'heel_strike':
            feet, knee, stance = [Foot.HEEL, feet[0]], True, e.side
        elif e.kind == 'knee_strike':
            knee = True
        elif e.kind in ('knee_unlock', 'knee_release'):
            knee = False
        elif e.kind == 'foot_strike':
            feet[leg - 1] = Foot.FLAT
        elif e.kind in _AFTER_UNLOAD:
            after = _AFTER_UNLOAD[e.kind]
            if feet[leg - 1] in _SLIDES:  # a sliding foot's other point slides on
                after = {Foot.TOE: Foot.TOE_SLIDE, Foot.HEEL: Foot.HEEL_SLIDE}.get(after, after)
            feet[leg - 1] = after
        elif e.kind == 'slip':
            feet[leg - 1] = {'heel': Foot.HEEL_SLIDE, 'toe': Foot.TOE_SLIDE,
                             'flat': Foot.FLAT_SLIDE}[e.data[0]]
        elif e.kind == 'stick':
            feet[leg - 1] = {'heel': Foot.HEEL, 'toe': Foot.TOE, 'flat': Foot.FLAT}[e.data[0]]
        elif e.kind == 'touchdown':
            feet[leg - 1] = Foot.HEEL if e.data[0] == 'heel' else Foot.TOE
    if not rows:
        raise PhaseSpecError('no events, no phases')
    phases = tuple(Phase(c, g, tuple(then)) for _, c, g, then in rows)
    return PhaseSequence(phases, Contacts(knee, Foot(feet[0]), Foot(feet[1])))
