"""Unilateral contact logic: impacts with impulse checks, contact drops and relabelling."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode, Model

IMPULSE_TOL = 1e-9  # N s: an impulse below -IMPULSE_TOL pulls
SPEED_TOL = 1e-9  # m/s: slower along the ground is at rest (a slide's direction, reversal)
ENTRY_TOL = 1e-6  # m/s: a free point at the ground moving into it faster than this after an
#                   impact breaks the impact's complementarity
HEEL_LOADED = (Foot.HEEL, Foot.FLAT, Foot.HEEL_SLIDE, Foot.FLAT_SLIDE)
TOE_LOADED = (Foot.TOE, Foot.FLAT, Foot.TOE_SLIDE, Foot.FLAT_SLIDE)
STICKING = (Foot.HEEL, Foot.TOE, Foot.FLAT)
SLIDING = (Foot.HEEL_SLIDE, Foot.TOE_SLIDE, Foot.FLAT_SLIDE)
SLIDE_OF = {Foot.HEEL: Foot.HEEL_SLIDE, Foot.TOE: Foot.TOE_SLIDE, Foot.FLAT: Foot.FLAT_SLIDE}
STICK_OF = {Foot.HEEL_SLIDE: Foot.HEEL, Foot.TOE_SLIDE: Foot.TOE, Foot.FLAT_SLIDE: Foot.FLAT}


@dataclasses.dataclass(frozen=True)
class ImpactResult:
    """Outcome of an inelastic impact into a constraint set."""

    qd: np.ndarray
    mode: Mode
    impulses: np.ndarray  # named impulses (kernels.NF_*), N s or N m s
    dropped: tuple[str, ...]  # contacts dropped because they would pull
    admissible: bool  # False when the contact being made pulls on its own
    # finite friction: what slides out of the impact and what slide it stopped ('heel1',
    # 'toe2', 'flat1': a flat foot on heel and toe, ...)
    slipped: tuple[str, ...] = ()
    stuck: tuple[str, ...] = ()
    reason: str = ''  # why it is not admissible
    # contacts made beyond those asked for (a simultaneous impact): heel or toe points at the
    # ground that the impact would otherwise have left moving into it
    made: tuple[str, ...] = ()


def heel_slot(foot: int) -> int:
    """Named-force slot of a foot's heel normal force (foot 1 or 2)."""
    return 1 + 4 * (foot - 1) + 1


def toe_slot(foot: int) -> int:
    """Named-force slot of a foot's toe normal force (foot 1 or 2)."""
    return 1 + 4 * (foot - 1) + 3


def with_foot(mode: Mode, foot: int, state: Foot, anchors: list[float] | None = None,
              slide: int = 0) -> Mode:
    """A copy of mode with one foot's contact state (and optionally anchors) replaced.

    `slide` is the new state's slide direction (+1 forward, -1 backward) for a foot sliding
    against finite friction, else 0.
    """
    new_anchors = tuple(anchors) if anchors is not None else mode.anchors
    slides = (slide, mode.slides[1]) if foot == 1 else (mode.slides[0], slide)
    if foot == 1:
        return dataclasses.replace(mode, foot1=state, anchors=new_anchors, slides=slides)
    return dataclasses.replace(mode, foot2=state, anchors=new_anchors, slides=slides)


def point_index(foot: int, point: str) -> int:
    """kernels.PT_* index of a foot's heel or toe."""
    return (kn.PT_HEEL1 if point == 'heel' else kn.PT_TOE1) + 2 * (foot - 1)


def sliding_point(state: Foot) -> str:
    """'heel' or 'toe': the point of a HEEL/HEEL_SLIDE or TOE/TOE_SLIDE foot (a flat foot
    moves along the ground with its heel)."""
    return 'toe' if state in (Foot.TOE, Foot.TOE_SLIDE) else 'heel'


def tangential_velocity(model: Model, q: np.ndarray, qd: np.ndarray, foot: int,
                        point: str) -> float:
    """Velocity of a heel or toe along the ground (m/s, + forward)."""
    v = model.point_velocities(q, qd)[point_index(foot, point)]
    g = model.params.slope
    return float(v[0] * np.cos(g) - v[1] * np.sin(g))


def tangential_force(values: np.ndarray, foot: int) -> float:
    """The ground's tangential force (or impulse) on a foot from named values (N, + forward)."""
    b = 1 + 4 * (foot - 1)
    return float(values[b] + values[b + 2])


def normal_force(values: np.ndarray, foot: int) -> float:
    """The ground's normal force (or impulse) on a foot from named values (N)."""
    b = 1 + 4 * (foot - 1)
    return float(values[b + 1] + values[b + 3])


def direction_of(speed: float, force: float) -> int:
    """Slide direction: the sign of the speed along the ground, or where it is ~0 the way
    the tangential force cannot hold (against the force)."""
    if abs(speed) > SPEED_TOL:
        return 1 if speed > 0.0 else -1
    return -1 if force > 0.0 else 1


def stuck_mode(model: Model, q: np.ndarray, mode: Mode, foot: int) -> Mode:
    """A sliding foot sticking where it is: its tangential anchor at its point's place."""
    state = mode.foot(foot)
    point = sliding_point(state)
    anchors = list(mode.anchors)
    anchors[2 * (foot - 1) + (0 if point == 'heel' else 1)] = model.along_ground(
        model.points(q)[point_index(foot, point)])
    return with_foot(mode, foot, STICK_OF[state], anchors)


def drop_unilateral(model: Model, q: np.ndarray, mode: Mode, which: str) -> Mode:
    """Remove one unilateral constraint: 'knee', or '<heel|toe><1|2>' of a foot."""
    if which == 'knee':
        return dataclasses.replace(mode, knee_locked=False)
    point, foot = which[:-1], int(which[-1])
    state = mode.foot(foot)
    if state == Foot.FLAT_SLIDE:  # the other point slides on, the same way
        rest = Foot.TOE_SLIDE if point == 'heel' else Foot.HEEL_SLIDE
        return with_foot(mode, foot, rest, slide=mode.slide(foot))
    if state == Foot.FLAT:
        if point == 'heel':  # heel unloads: stand on the toe where it is
            anchors = list(mode.anchors)
            toe = model.points(q)[kn.PT_TOE1 + 2 * (foot - 1)]
            anchors[2 * (foot - 1) + 1] = model.along_ground(toe)
            return with_foot(mode, foot, Foot.TOE, anchors)
        return with_foot(mode, foot, Foot.HEEL)
    return with_foot(mode, foot, Foot.AIR)


def normal_acceleration(model: Model, q, qd, eq, k, c, mode: Mode, foot: int, point: str):
    """Normal acceleration (m/s^2, away from the ground) of a heel or toe in a mode."""
    qdd, _ = model.accelerations(q, qd, eq, k, c, mode)
    pt = (kn.PT_HEEL1 if point == 'heel' else kn.PT_TOE1) + 2 * (foot - 1)
    _, jac, conv = kn.kinematics(model.arms, q, qd)
    acc = qdd[:2] + kn.matvec(np.ascontiguousarray(jac[pt]), qdd[2:]) + conv[pt]
    g = model.params.slope
    return float(acc[0] * np.sin(g) + acc[1] * np.cos(g))


def unilateral_values(mode: Mode, nf: np.ndarray, protected: tuple[str, ...] = (),
                      knee: bool = True):
    """(name, value) of every active unilateral force or impulse not in `protected`."""
    out = []
    if knee and mode.knee_locked and 'knee' not in protected:
        out.append(('knee', nf[kn.NF_KNEE]))
    for foot in (1, 2):
        state = mode.foot(foot)
        if state in HEEL_LOADED and f'heel{foot}' not in protected:
            out.append((f'heel{foot}', nf[heel_slot(foot)]))
        if state in TOE_LOADED and f'toe{foot}' not in protected:
            out.append((f'toe{foot}', nf[toe_slot(foot)]))
    return out


def impact_into(model: Model, q: np.ndarray, qd: np.ndarray, mode: Mode,
                making: tuple[str, ...], band: float | None = None) -> ImpactResult:
    """Fully inelastic impact (eq. 13) into `mode`, dropping old contacts that would pull;
    with `band` (m) also complementary in the points it leaves free.

    Without `band` the impact is the event table's sequential resolution
    (``sequential_impact``).  With it, a heel or toe within `band` of the ground that the
    impact leaves free must not move into the ground (faster than ENTRY_TOL): where the
    sequential resolution leaves one doing so (a dropped contact), the impact is solved
    simultaneously over the contact sets of the points at the ground
    (``simultaneous_impact``); when no set is consistent the sequential outcome is kept.
    """
    res = sequential_impact(model, q, qd, mode, making)
    if band is None or not res.admissible or not entering(model, q, res.qd, res.mode, band):
        return res
    return simultaneous_impact(model, q, qd, mode, making, band) or res


def entering(model: Model, q: np.ndarray, qd: np.ndarray, mode: Mode,
             band: float) -> list[str]:
    """Names of the heel and toe points free in `mode`, within `band` (m) of the ground and
    moving into it faster than ENTRY_TOL."""
    heights = model.heights(q)
    v = model.point_velocities(q, qd)
    g = model.params.slope
    out = []
    for foot in (1, 2):
        state = mode.foot(foot)
        for point, loaded in (('heel', HEEL_LOADED), ('toe', TOE_LOADED)):
            i = point_index(foot, point)
            if state in loaded or heights[i - kn.PT_HEEL1] > band:
                continue
            if v[i, 0] * np.sin(g) + v[i, 1] * np.cos(g) < -ENTRY_TOL:
                out.append(f'{point}{foot}')
    return out


def simultaneous_impact(model: Model, q: np.ndarray, qd: np.ndarray, mode: Mode,
                        making: tuple[str, ...], band: float) -> ImpactResult | None:
    """The inelastic impact solved over every contact set of the heel and toe points at the
    ground (within `band`, or in contact), the knee lock as in `mode`.

    A set's outcome is consistent when every contact in it keeps a normal impulse >= 0
    (with the friction cone logic of ``sequential_impact``), the contacts in `making` among
    them, and no point left free at the ground moves into it: the complementarity conditions
    of a simultaneous inelastic impact.  Of the consistent outcomes the one that loses the
    least kinetic energy is returned; for an inelastic impact that loss is
    1/2 dqd' M dqd (Carnot), the impulse's own energy, so with a unique solution (the
    frictionless case, a P-matrix problem) it is that solution.  None when no set is
    consistent.
    """
    heights = model.heights(q)
    points = [f'{p}{f}' for f in (1, 2) for p in ('heel', 'toe')
              if heights[point_index(f, p) - kn.PT_HEEL1] <= band or _loaded(mode, f'{p}{f}')]
    asked = {n for n in making if n != 'knee'}
    mass = model.mass_matrix(q)
    best = None
    for chosen in itertools.product((False, True), repeat=len(points)):
        names = {n for n, c in zip(points, chosen) if c}
        if not asked <= names:
            continue
        trial = _with_contacts(model, q, mode, names)
        if not model.constraints_independent(q, trial):
            continue
        extra = tuple(sorted(names - asked))
        try:
            res = sequential_impact(model, q, qd, trial, tuple(making) + extra)
        except np.linalg.LinAlgError:
            continue
        if not res.admissible or entering(model, q, res.qd, res.mode, band):
            continue
        dq = res.qd - qd
        loss = 0.5 * float(dq @ mass @ dq)
        if best is None or loss < best[0]:
            best = (loss, res, names)
    if best is None:
        return None
    _, res, names = best
    dropped = tuple(n for n in points if _loaded(mode, n) and n not in names)
    made = tuple(n for n in points if n in names and not _loaded(mode, n) and n not in asked)
    return dataclasses.replace(res, dropped=dropped, made=made)


def _loaded(mode: Mode, name: str) -> bool:
    """Whether heel or toe `name` ('heel1', 'toe2', ...) is in contact in mode."""
    return mode.foot(int(name[-1])) in (HEEL_LOADED if name[:-1] == 'heel' else TOE_LOADED)


_STATE_OF = {(False, False): Foot.AIR, (True, False): Foot.HEEL, (False, True): Foot.TOE,
             (True, True): Foot.FLAT}


def _with_contacts(model: Model, q: np.ndarray, mode: Mode, names: set) -> Mode:
    """mode with exactly the heel and toe contacts in `names`.  A foot whose points change
    is anchored where its points are; a foot sliding against friction slides on, the same
    way, on the points it keeps."""
    for foot in (1, 2):
        on = (f'heel{foot}' in names, f'toe{foot}' in names)
        if on == (_loaded(mode, f'heel{foot}'), _loaded(mode, f'toe{foot}')):
            continue
        state, slide = _STATE_OF[on], mode.slide(foot)
        if slide != 0 and state != Foot.AIR:
            state = SLIDE_OF[state]
        anchors = list(mode.anchors)
        pts = model.points(q)
        for point in ('heel', 'toe'):
            anchors[2 * (foot - 1) + (0 if point == 'heel' else 1)] = model.along_ground(
                pts[point_index(foot, point)])
        mode = with_foot(mode, foot, state, anchors, slide if state in SLIDING else 0)
    return mode


def sequential_impact(model: Model, q: np.ndarray, qd: np.ndarray, mode: Mode,
                      making: tuple[str, ...]) -> ImpactResult:
    """Fully inelastic impact (eq. 13) into `mode`, dropping old contacts that would pull
    (the event table's sequential resolution).

    `making` names the constraints being made ('heel1', 'toe1', 'knee', ...): they are never
    dropped; when one of them pulls on its own the impact is not admissible.  Only ground
    contacts are dropped for pulling impulses: the knee stop takes the impact and unlocks
    afterwards if its continuous force pulls (the event table's knee unlock).

    With a finite friction coefficient mu (Coulomb's law during the impact), a foot whose
    no-slip impulse lies outside its friction cone, or a contact being made whose no-slip
    impulse would pull, slides instead: in the direction it moves along the ground before
    the impact (or, at rest, against the impulse it cannot hold), its impulse along
    n - mu s t.  A slide that the impact would reverse sticks instead.  A foot that would
    go back to a state the impact ruled out slides the other way; when sticking and both
    slides are ruled out the impact is not admissible.
    """
    finite = model.params.has_friction_limit
    dropped: list[str] = []
    tried: dict[int, set] = {}  # per foot, the (sticking, slide direction) states tried
    changed: dict[str, list[str]] = {'slip': [], 'stick': []}

    def result(admissible: bool, reason: str = '') -> ImpactResult:
        # Only what the impact ends in is reported: a contact that slipped and was then
        # dropped, say, left the ground.
        def ended(name: str, states: tuple) -> bool:
            return name not in dropped and mode.foot(int(name[-1])) in states
        return ImpactResult(qd_plus, mode, imp, tuple(dropped), admissible,
                            tuple(n for n in changed['slip'] if ended(n, SLIDING)),
                            tuple(n for n in changed['stick'] if ended(n, STICKING)), reason)

    for _ in range(16):
        qd_plus, imp = model.impact(q, qd, mode)
        pulling = [(v, n) for n, v in unilateral_values(mode, imp, making, knee=False)
                   if v < -IMPULSE_TOL]
        if pulling:
            _, worst = min(pulling)
            mode = drop_unilateral(model, q, mode, worst)
            dropped.append(worst)
            continue
        change = _friction_change(model, q, qd, qd_plus, mode, imp, making) if finite else None
        if change is None:
            break
        foot, new_mode, kind = change
        f = int(foot[-1])
        seen = tried.setdefault(f, {_friction_state(mode, f)})
        if _friction_state(new_mode, f) in seen:
            # Back to a state this impact already ruled out: the one left is sliding the
            # other way (the impulse on the other edge of the cone).
            state = new_mode.foot(f) if new_mode.foot(f) in SLIDING else SLIDE_OF[
                new_mode.foot(f)]
            direction = -(new_mode.slide(f) or mode.slide(f))
            new_mode, kind = with_foot(mode, f, state, slide=direction), 'slip'
            if _friction_state(new_mode, f) in seen:
                return result(False, f'foot {foot}: no sticking or sliding impulse obeys '
                              "Coulomb's law")
        seen.add(_friction_state(new_mode, f))
        changed[kind].append(foot)
        mode = new_mode
    else:
        return result(False, 'the contact set did not settle')
    made = [v for n, v in unilateral_values(mode, imp) if n in making]
    if all(v >= -IMPULSE_TOL for v in made):
        return result(True)
    return result(False, 'the new contact would pull')


def _friction_state(mode: Mode, foot: int) -> tuple[bool, int]:
    """(sticking, slide direction) of a foot: what an impact with friction chooses."""
    return mode.foot(foot) in STICKING, mode.slide(foot)


def slide_name(state: Foot) -> str:
    """What slips or sticks: 'heel', 'toe' or 'flat' (a flat foot on heel and toe)."""
    return 'flat' if state in (Foot.FLAT, Foot.FLAT_SLIDE) else sliding_point(state)


def _friction_change(model, q, qd, qd_plus, mode, imp, making):
    """The contact whose impulse breaks Coulomb's law worst, as (name of the foot's point,
    new mode, 'slip' or 'stick'), or None when every contact obeys it."""
    mu = model.params.friction_coefficient
    worst = None
    for foot in (1, 2):
        state = mode.foot(foot)
        n_imp, t_imp = normal_force(imp, foot), tangential_force(imp, foot)
        point = sliding_point(state)
        if state in STICKING:
            excess = abs(t_imp) - mu * n_imp
            if any(m in making for m in (f'heel{foot}', f'toe{foot}')) and min(
                    v for n, v in unilateral_values(mode, imp) if n[-1] == str(foot)
                    and n != 'knee') < -IMPULSE_TOL:
                excess = max(excess, 1.0)  # a pulling new contact: try it sliding
            if excess > IMPULSE_TOL and (worst is None or excess > worst[0]):
                speed = tangential_velocity(model, q, qd, foot, point)
                new = with_foot(mode, foot, SLIDE_OF[state],
                                slide=direction_of(speed, t_imp))
                worst = (excess, f'{slide_name(state)}{foot}', new, 'slip')
        elif state in SLIDING and mode.slide(foot) != 0:
            after = tangential_velocity(model, q, qd_plus, foot, point)
            if mode.slide(foot) * after < -SPEED_TOL:
                return f'{slide_name(state)}{foot}', stuck_mode(model, q, mode, foot), 'stick'
    return None if worst is None else worst[1:]


def relabel(q: np.ndarray, qd: np.ndarray, mode: Mode) -> tuple[np.ndarray, np.ndarray, Mode]:
    """Swap legs at heel strike: the striking leg becomes leg 1 (stance, rigid).

    The old stance leg becomes leg 2 with its knee straight (theta_2s = theta_2), so a
    composite stance leg makes relabelling change neither kinetic nor potential energy.
    """
    perm = np.array([kn.XH, kn.YH, kn.TH2, kn.TH1, kn.THB, kn.TH1, kn.TH2F, kn.TH1F])
    h1, t1, h2, t2 = mode.anchors
    new_mode = Mode(True, mode.foot2, mode.foot1, (h2, t2, h1, t1),
                    (mode.slides[1], mode.slides[0]))
    return q[perm].copy(), qd[perm].copy(), new_mode
