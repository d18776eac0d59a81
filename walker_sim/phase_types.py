"""The pieces of a prescribed phase sequence: guards, contact sets, follow-ups, phases and
their results (walker_sim.phases integrates them)."""

from __future__ import annotations

import dataclasses
import enum
from typing import Optional, Protocol, Union

import numpy as np

from walker_sim import events
from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode
from walker_sim.errors import PhaseSpecError
from walker_sim.params import WalkerParams
from walker_sim.simulator import Event, JointCommands, Walker, WalkerState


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


SLIDING_FEET = (Foot.HEEL_SLIDE, Foot.TOE_SLIDE, Foot.FLAT_SLIDE)
_FRICTION = dataclasses.replace(WalkerParams(), friction_coefficient=1.0).as_array()


def active_guards(contacts: Contacts, friction: bool = False) -> tuple[Guard, ...]:
    """The guards ``kernels.guards`` evaluates in a contact set (the others are inactive).

    With `friction`, also those of a finite friction coefficient: the cone guard of a
    sticking foot and the slide guard of a sliding one.
    """
    feet = (contacts.foot1, contacts.foot2)
    slides = [1 if friction and f in SLIDING_FEET else 0 for f in feet]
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


@dataclasses.dataclass(frozen=True)
class Touchdown:
    """Follow-up: a heel or toe that an impact of this instant dropped and left moving into
    the ground touches down again at once, as the simulator's settle step does ('heel1',
    'toe1', 'heel2' or 'toe2'; ``events.settle``)."""

    contact: str

    def __post_init__(self) -> None:
        if self.contact not in _CONTACT_NAMES or self.contact == 'knee':
            raise PhaseSpecError(f'Touchdown: contact {self.contact!r} is not a heel or toe '
                                 f'of {_CONTACT_NAMES}')

    def apply(self, w: Walker) -> None:
        """Apply to the scratch walker (the same call as ``events.settle``)."""
        events.retouch(w, self.contact)


FollowUp = Union[KneeStrike, Drop, Touchdown]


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
            if not isinstance(f, (KneeStrike, Drop, Touchdown)):
                raise PhaseSpecError(f'follow-up {f!r} is not a KneeStrike, a Drop or a '
                                     'Touchdown')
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
