"""The phase sequences of the orbits walker_sim.orbits solves for: the stand-in programs' step
and the push-off steps (research/notes/orbits.md)."""

from __future__ import annotations

from typing import Optional

from walker_sim import phases as ph
from walker_sim.dynamics import Foot
from walker_sim.sections import AIR_SECTION, SECTION
from walker_sim.standin import PushOffParams

__all__ = ['standin_orbit_phases', 'PUSHOFF_SEED', 'pushoff_phases', 'pushoff_air_phases']


def standin_orbit_phases() -> ph.PhaseSequence:
    """The stand-in programs' step on their period-one orbit (zero-order hold reset at heel
    strike), from the section to the next heel strike, legs labelled as after the first:

    0. the stance toe comes down (foot strike) and rocks back at once (Drop toe1);
    1. knee locked until the trailing knee unlocks by itself;
    2. the trailing toe's force reaches zero while it would accelerate into the ground: it
       slides (TOE_SLIDE);
    3. the sliding toe leaves (toe off, ~7.5 ms later), the stance foot still on its heel;
    4. single support on the heel until the stance toe comes down (~0.6 ms later);
    5-7. as phases.standin_phases() 5-7: swing knee strike (the stance heel hops off),
       heel back down ~6.6 ms later, heel strike (relabel, knee release, knee strike).

    (The event-driven simulator on its absolute 2 ms grid swaps 3 and 4 on some steps:
    phases.standin_phases() is that order.)
    """
    base = ph.standin_phases()
    return ph.PhaseSequence(base[:3] + (
        ph.Phase(ph.Contacts(False, Foot.HEEL, Foot.TOE_SLIDE), ph.Guard.TOE2_UNLOAD),
        ph.Phase(ph.Contacts(False, Foot.HEEL, Foot.AIR), ph.Guard.TOE1_DOWN),
    ) + base[5:], SECTION)


# The stand-in programs with a mild late-stance ankle push (heel-off 0.756 s, heel strike
# 0.882 s from the stand-in orbit's section state; research/notes/orbits.md).
PUSHOFF_SEED = PushOffParams(push_time=0.72, push_ankle=-0.1, push_stiffness=300.0)


def pushoff_phases(end: Optional[ph.Contacts] = SECTION) -> ph.PhaseSequence:
    """A push-off step: the stand-in orbit's double support and swing (phases 0-6 of
    standin_orbit_phases: foot flat, trailing toe off, swing knee strike, which lifts the
    stance heel, heel back down), then

    7. (knee locked, FLAT, AIR) until the stance heel's force reaches zero (heel-off, the
       late-stance ankle push of PushOffParams);
    8. (knee locked, TOE, AIR), the stance foot on its toe, until the heel strike (then the
       trailing knee strikes).

    `end`: the contact set the heel strike must land in.  SECTION keeps the trailing toe on
    the ground through the heel strike; with the PUSHOFF_SEED programs the heel-strike
    impulse pulls on it and it leaves (end (knee locked, HEEL, AIR)).
    """
    base = standin_orbit_phases().phases
    return ph.PhaseSequence(base[:7] + (
        ph.Phase(ph.Contacts(True, Foot.FLAT, Foot.AIR), ph.Guard.HEEL1_UNLOAD),
        ph.Phase(ph.Contacts(True, Foot.TOE, Foot.AIR), ph.Guard.HEEL2_DOWN,
                 (ph.KneeStrike(),)),
    ), end)


def pushoff_air_phases() -> ph.PhaseSequence:
    """The push-off step from AIR_SECTION (the trailing toe left at the heel strike, the
    trailing leg swinging from the start), to the next such heel strike:

    0. (knee locked, HEEL, AIR) until the trailing knee unlocks (at once: its flexion
       command, with no ground reaction to hold it straight);
    1. (free, HEEL, AIR) until the stance toe comes down (foot flat);
    2. (free, FLAT, AIR) until the swing knee strikes, which lifts the stance heel;
    3. (locked, TOE, AIR) until the heel is back down;
    4. (locked, FLAT, AIR) until heel-off (the late-stance ankle push of PushOffParams);
    5. (locked, TOE, AIR) until the heel strike (then the trailing knee strikes), whose
       impulse lifts the trailing toe.

    From PUSHOFF_SEED's own end state this order is not walked: research/notes/orbits.md.
    """
    locked, free = True, False
    return ph.PhaseSequence((
        ph.Phase(ph.Contacts(locked, Foot.HEEL, Foot.AIR), ph.Guard.KNEE_UNLOCK),
        ph.Phase(ph.Contacts(free, Foot.HEEL, Foot.AIR), ph.Guard.TOE1_DOWN),
        ph.Phase(ph.Contacts(free, Foot.FLAT, Foot.AIR), ph.Guard.KNEE_STRIKE),
        ph.Phase(ph.Contacts(locked, Foot.TOE, Foot.AIR), ph.Guard.HEEL1_DOWN),
        ph.Phase(ph.Contacts(locked, Foot.FLAT, Foot.AIR), ph.Guard.HEEL1_UNLOAD),
        ph.Phase(ph.Contacts(locked, Foot.TOE, Foot.AIR), ph.Guard.HEEL2_DOWN,
                 (ph.KneeStrike(),)),
    ), AIR_SECTION)
