"""Phase sequences written by hand (the stand-in step) and read from the simulator's events."""

from __future__ import annotations



from walker_sim import kernels as kn
from walker_sim.dynamics import Foot
from walker_sim.errors import PhaseSpecError
from walker_sim.simulator import Event, WalkerState
from walker_sim.phase_types import (
    Contacts, Drop, Guard, KneeStrike, Phase, PhaseSequence, SLIDING_FEET, Touchdown,
)
from walker_sim.events import AGAIN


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
        elif e.kind == 'touchdown' and why == AGAIN:
            if cur is None:
                raise PhaseSpecError(f'touchdown ({why}) at t = {e.time:.6f} s follows no '
                                     'event')
            cur[3].append(Touchdown(f'{e.data[0]}{leg}'))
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
            if feet[leg - 1] in SLIDING_FEET:  # a sliding foot's other point slides on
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
