"""The event table of DESIGN.md section 3: what each guard crossing does to the walker."""

from __future__ import annotations

import dataclasses

import numpy as np

from walker_sim import contacts as ct
from walker_sim import kernels as kn
from walker_sim.dynamics import Foot

_SETTLE_ROUNDS = 12


def handle(w, gi: int) -> None:
    """Apply the event of guard `gi` to walker `w`, then settle the new phase."""
    try:
        _handle(w, gi)
    except np.linalg.LinAlgError:
        w._fall('singular constraint set (redundant contacts)')


def _handle(w, gi: int) -> None:
    act(w, gi)
    if not w.fallen:
        settle(w)


def act(w, gi: int) -> None:
    """The event table's action for guard `gi` alone, without settling the new phase (the
    phase integrator, walker_sim.phases, prescribes what settling does)."""
    if gi == kn.G_KNEE_STRIKE:
        knee_strike(w)
    elif gi == kn.G_KNEE_UNLOCK:
        w.mode = dataclasses.replace(w.mode, knee_locked=False)
        w._emit('knee_unlock', 2)
    elif gi == kn.G_HIP_LOW:
        w._fall(f'hip height {w.q[kn.YH]:.3f} m below {w.sim.fall_hip_height} m')
    elif gi == kn.G_TILT:
        w._fall(f'upper body tilt {w.q[kn.THB]:.3f} rad beyond {w.sim.fall_body_tilt} rad')
    elif gi in (kn.G_CONE1, kn.G_CONE2):
        slip(w, 1 + gi - kn.G_CONE1)
    elif gi in (kn.G_SLIDE1, kn.G_SLIDE2):
        slide_ends(w, 1 + gi - kn.G_SLIDE1)
    else:
        foot, which = 1 + (gi - 2) // 4, (gi - 2) % 4
        state = w.mode.foot(foot)
        if which in (0, 1) and state == Foot.AIR:
            touchdown(w, foot, 'heel' if which == 0 else 'toe')
        elif which in (0, 1):
            foot_strike(w, foot)
        else:
            _unload(w, foot, 'heel' if which == 2 else 'toe')


def _apply_impact(w, mode, making, what: str, leg: int, res=None) -> bool:
    """Impact into mode; report dropped contacts, slips and sticks; a fall when it is not
    admissible (a pulling new contact, or with friction no consistent slip). res: that
    impact's ImpactResult when already computed."""
    if res is None:
        res = ct.impact_into(w.model, w.q, w.qd, mode, making, _band(w))
    if not res.admissible:
        w._fall(f'{what} not admissible: {res.reason}')
        return False
    before = w.mode
    w.qd, w.mode = res.qd, res.mode
    _report_made(w, before, res.made)
    w._impact_drops += tuple(n for n in res.dropped if n != 'knee')
    for name in res.slipped:
        w._emit('slip', int(name[-1]), name[:-1], 'at impact')
    for name in res.stuck:
        w._emit('stick', int(name[-1]), name[:-1], 'at impact')
    for name in res.dropped:
        _report_drop(w, name, 'at impact')
    _project(w)
    return True


def _band(w) -> float:
    """How near the ground (m) a heel or toe counts as at it: the contact guards' band."""
    return 2.0 * w.sim.position_guard_offset


def _report_made(w, before, made) -> None:
    """Events for the contacts a simultaneous impact made beyond those asked for: a
    touchdown, or a foot strike where its foot is then on both points."""
    on = {f: [before.foot(f) in ct.HEEL_LOADED, before.foot(f) in ct.TOE_LOADED]
          for f in (1, 2)}
    for name in made:
        foot, point = int(name[-1]), name[:-1]
        if any(on[foot]):
            w._emit('foot_strike', foot, 'at impact')
        else:
            w._emit('touchdown', foot, point, 'at impact')
        on[foot][0 if point == 'heel' else 1] = True


def _report_drop(w, name: str, when: str) -> None:
    if name == 'knee':
        w._emit('knee_unlock', 2, when)
        return
    foot = int(name[-1])
    state = w.mode.foot(foot)
    kind = {Foot.TOE: 'heel_off', Foot.HEEL: 'rock_back', Foot.TOE_SLIDE: 'heel_off',
            Foot.HEEL_SLIDE: 'rock_back'}.get(state, 'lift_off')
    if state == Foot.AIR and name.startswith('toe'):
        kind = 'toe_off'
    w._emit(kind, foot, when)
    _after_unload(w, foot, state)


def _project(w) -> None:
    if not w.model.constraints_independent(w.q, w.mode):
        w._fall('singular constraint set (redundant contacts)')
        return
    m, anchors = w.mode.arrays()
    w.q, w.qd = kn.project(w.model.P, w.model.arms, w.q, w.qd, m, anchors)


def _ground_s(w, pt: int) -> float:
    return w.model.along_ground(w.model.points(w.q)[pt])


def knee_strike(w) -> None:
    """Swing knee reaches full extension while extending: lock it (impact)."""
    mode = dataclasses.replace(w.mode, knee_locked=True)
    if _apply_impact(w, mode, ('knee',), 'knee strike', 2):
        w._emit('knee_strike', 2)


AGAIN = 'moving down after an impact'   # why a touchdown is made in settle()


def touchdown(w, foot: int, point: str, why: str | None = None) -> None:
    """An airborne foot's heel or toe reaches the ground (why: appended to the event's
    data when given)."""
    if foot == 2 and w.mode.foot1 != Foot.AIR and w.swing_started:
        if point == 'toe' or w.q[kn.TH2] <= w.q[kn.TH1]:
            w._emit('scuff', 2, f'{point} touched the ground before the leg was ahead')
            w._fall('scuff')
            return
        heel_strike(w)
        return
    mode = _anchored(w, w.mode, foot, point, Foot.HEEL if point == 'heel' else Foot.TOE)
    making = (f'{point}{foot}',)
    other = 3 - foot
    if mode.foot(other) == Foot.AIR and _falling_onto(w, other, 'heel'):
        mode = _anchored(w, mode, other, 'heel', Foot.HEEL)
        making += (f'heel{other}',)
    if _apply_impact(w, mode, making, 'touchdown', foot):
        for name in making:
            w._emit('touchdown', int(name[-1]), name[:-1], *((why,) if why else ()))


def _slot(foot: int, point: str) -> int:
    """Index of a foot's heel or toe in Mode.anchors and Model.heights."""
    return 2 * (foot - 1) + (0 if point == 'heel' else 1)


def _anchored(w, mode, foot: int, point: str, state: Foot):
    """mode with the foot in `state` and the point's anchor where it is on the ground."""
    anchors = list(mode.anchors)
    anchors[_slot(foot, point)] = _ground_s(w, ct.point_index(foot, point))
    return ct.with_foot(mode, foot, state, anchors)


def retouch(w, name: str) -> None:
    """Touch down again heel or toe `name`, dropped by an impact of this instant and left
    moving into the ground (where no simultaneous impact was consistent)."""
    w._impact_drops = tuple(n for n in w._impact_drops if n != name)
    touchdown(w, int(name[-1]), name[:-1], AGAIN)


def _landing_point(w):
    """The name of a contact an impact of this event dropped whose foot is in the air with
    that point at the ground moving into it, or None."""
    for name in w._impact_drops:
        foot, point = int(name[-1]), name[:-1]
        if w.mode.foot(foot) == Foot.AIR and _falling_onto(w, foot, point):
            return name
    return None


def _falling_onto(w, foot: int, point: str) -> bool:
    """Whether a point of an airborne foot is at the ground (within the guard) moving down."""
    height = w.model.heights(w.q)[_slot(foot, point)]
    v = w.model.point_velocities(w.q, w.qd)[ct.point_index(foot, point)]
    g = w.params.slope
    return height <= _band(w) and v[0] * np.sin(g) + v[1] * np.cos(
        g) < 0.0


def heel_strike(w) -> None:
    """Swing heel lands ahead: relabel the legs, release the trailing knee, impact."""
    knee = w.q[kn.TH2] - w.q[kn.TH2S]
    if not w.mode.knee_locked:
        if knee > w.sim.bent_knee_landing:
            w._emit('bent_knee_landing', 2, f'knee flexion {knee:.4f} rad at heel strike')
            w._fall('bent-knee landing')
            return
        knee_strike(w)
        if w.fallen:
            return
    v_heel = w.model.point_velocities(w.q, w.qd)[kn.PT_HEEL2]
    heel_s = _ground_s(w, kn.PT_HEEL2)
    q, qd, mode = ct.relabel(w.q, w.qd, w.mode)
    w.q, w.qd = q, qd
    w.stance = 'right' if w.stance == 'left' else 'left'
    w.step_index += 1
    w.swing_started = False
    w._foot2_was_down = True  # the old stance foot
    anchors = list(mode.anchors)
    anchors[0] = heel_s
    mode = ct.with_foot(mode, 1, Foot.HEEL, anchors)
    release = w.sim.knee_release == 'heel_strike'
    if release:
        mode = dataclasses.replace(mode, knee_locked=False)
    w._emit('heel_strike', 1, heel_s, float(v_heel[0]), float(v_heel[1]))
    if release:
        w._emit('knee_release', 2, 'at heel strike')
    _apply_impact(w, mode, ('heel1',), 'heel strike (heel moving forward?)', 1)


def foot_strike(w, foot: int) -> None:
    """A foot on its heel (or toe) comes down flat: impact."""
    state = w.mode.foot(foot)
    anchors = list(w.mode.anchors)
    if state in (Foot.TOE, Foot.TOE_SLIDE):
        anchors[2 * (foot - 1)] = _ground_s(w, kn.PT_HEEL1 + 2 * (foot - 1))
        making = (f'heel{foot}',)
    else:
        if state == Foot.HEEL_SLIDE:
            anchors[2 * (foot - 1)] = _ground_s(w, kn.PT_HEEL1 + 2 * (foot - 1))
        making = (f'toe{foot}',)
    if state != Foot.TOE:  # the toe's anchor names the level its normal row holds it on
        anchors[2 * (foot - 1) + 1] = _ground_s(w, kn.PT_TOE1 + 2 * (foot - 1))
    mode = ct.with_foot(w.mode, foot, Foot.FLAT, anchors)
    other = 3 - foot
    if mode.foot(other) == Foot.HEEL and _falling_onto(w, other, 'toe'):
        mode = ct.with_foot(mode, other, Foot.FLAT)  # both feet come down flat at once
        making += (f'toe{other}',)
    if _apply_impact(w, mode, making, 'foot strike', foot):
        for name in making:
            w._emit('foot_strike', int(name[-1]))


def _unload(w, foot: int, point: str) -> None:
    """A unilateral contact force of a foot reached zero: heel off, rock back or lift off."""
    _drop(w, f'{point}{foot}', 'force reached zero')


def _drop(w, name: str, when: str) -> None:
    """Remove a pulling contact.  A point that would then accelerate into the ground keeps
    its normal contact and slides (its tangential force had no normal force to stand on)."""
    foot, point = int(name[-1]), name[:-1]
    old = w.mode.foot(foot)
    new = ct.drop_unilateral(w.model, w.q, w.mode, name)
    # A point whose normal force reached zero keeps a normal-only contact while it would
    # accelerate into the ground once free (its friction mu N is ~0 there): the state a
    # sticking point, or one sliding against friction, passes through before it leaves.
    keeps = old in (Foot.HEEL, Foot.TOE) or (
        old in (Foot.HEEL_SLIDE, Foot.TOE_SLIDE) and w.mode.slide(foot) != 0)
    if new.foot(foot) == Foot.AIR and keeps:
        eq, k, c = w._leg_arrays(w._cmd, new)
        if ct.normal_acceleration(w.model, w.q, w.qd, eq, k, c, new, foot, point) < 0.0:
            slide = Foot.HEEL_SLIDE if point == 'heel' else Foot.TOE_SLIDE
            w.mode = ct.with_foot(w.mode, foot, slide)
            w._emit('slip', foot, point, when)
            return
    w.mode = new
    _report_drop(w, name, when)


def slip(w, foot: int) -> None:
    """A sticking foot's ground force left its friction cone (|T| > mu N): the foot slides,
    against the tangential force it could not hold (a flat foot on heel and toe)."""
    state = w.mode.foot(foot)
    point = ct.sliding_point(state)
    speed = ct.tangential_velocity(w.model, w.q, w.qd, foot, point)
    direction = ct.direction_of(speed, ct.tangential_force(w.forces(), foot))
    w.mode = ct.with_foot(w.mode, foot, ct.SLIDE_OF[state], slide=direction)
    w._emit('slip', foot, ct.slide_name(state), 'friction cone')


def slide_ends(w, foot: int) -> None:
    """A sliding foot's speed along the ground reached zero: it sticks where it is if the
    sticking force lies in the friction cone, else it slides back the other way."""
    state = w.mode.foot(foot)
    stuck = ct.stuck_mode(w.model, w.q, w.mode, foot)
    eq, k, c = w._leg_arrays(w._cmd, stuck)
    forces = w.model.accelerations(w.q, w.qd, eq, k, c, stuck)[1]
    tangential, normal = ct.tangential_force(forces, foot), ct.normal_force(forces, foot)
    name = ct.slide_name(state)
    if abs(tangential) <= w.params.friction_coefficient * normal:
        w.mode = stuck
        _project(w)
        w._emit('stick', foot, name)
        return
    direction = ct.direction_of(0.0, tangential)
    if direction == w.mode.slide(foot):
        # The slide stopped against its own direction, and the force it cannot hold would
        # push it on the same way: no contact mode is consistent (Painleve's inconsistency;
        # seen near a toe-off with mu >= 1.5, where N -> 0 while |T| / N grows).
        w._fall(f'no consistent contact for {name}{foot} (Painleve): sticking needs '
                f'|T|/N = {abs(tangential) / max(normal, 1e-300):.4g} > mu = '
                f'{w.params.friction_coefficient:g} and its slide '
                f'{"forward" if direction > 0 else "backward"} decelerates to rest')
        return
    w.mode = ct.with_foot(w.mode, foot, state, slide=direction)
    w._emit('slip', foot, name, 'slide reversed')


def _after_unload(w, foot: int, new_state: Foot) -> None:
    """Knee release, swing start and flight checks after a foot lost (part of) its contact."""
    if foot == 2:
        if w.mode.knee_locked and w.sim.knee_release == 'heel_off' and new_state in (
                Foot.TOE, Foot.AIR):
            w.mode = dataclasses.replace(w.mode, knee_locked=False)
            w._emit('knee_release', 2, 'at heel off' if new_state == Foot.TOE else 'at toe off')
    if new_state == Foot.AIR and w.mode.foot1 == Foot.AIR and w.mode.foot2 == Foot.AIR:
        w._fall('both feet left the ground')


def settle(w) -> None:
    """After an event: strike an extending free knee, touch down again a point that an
    impact dropped and left moving into the ground, drop contacts whose force pulls.

    The touchdown: a contact dropped by an impact leaves its point within the contact
    guard's band (a few 1e-8 m above the ground); when the impact leaves it moving down, its
    guard starts beyond its threshold and would not see the crossing, and the point would
    pass micrometres into the ground unnoticed, or not, by chance of rounding.
    """
    try:
        _settle(w)
    finally:
        w._impact_drops = ()


def _settle(w) -> None:
    for _ in range(_SETTLE_ROUNDS):
        if w.fallen:
            return
        knee = w.q[kn.TH2] - w.q[kn.TH2S]
        knee_rate = w.qd[kn.TH2] - w.qd[kn.TH2S]
        if not w.mode.knee_locked and knee <= w.sim.position_guard_offset and knee_rate < 0:
            knee_strike(w)
            continue
        landing = _landing_point(w)
        if landing is not None:
            retouch(w, landing)
            continue
        pulling = [(v, n) for n, v in ct.unilateral_values(w.mode, w.forces())
                   if v < -w.sim.force_guard_offset]
        if not pulling:
            return
        _, worst = min(pulling)
        if worst == 'knee':
            w.mode = dataclasses.replace(w.mode, knee_locked=False)
            _report_drop(w, worst, 'force would pull')
        else:
            _drop(w, worst, 'force would pull')
        _project(w)
    w._fall('contact state did not settle')
