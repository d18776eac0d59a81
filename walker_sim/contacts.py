"""Unilateral contact logic: impacts with impulse checks, contact drops and relabelling."""

from __future__ import annotations

import dataclasses

import numpy as np

from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode, Model

IMPULSE_TOL = 1e-9  # N s: an impulse below -IMPULSE_TOL pulls
HEEL_LOADED = (Foot.HEEL, Foot.FLAT, Foot.HEEL_SLIDE)
TOE_LOADED = (Foot.TOE, Foot.FLAT, Foot.TOE_SLIDE)


@dataclasses.dataclass(frozen=True)
class ImpactResult:
    """Outcome of an inelastic impact into a constraint set."""

    qd: np.ndarray
    mode: Mode
    impulses: np.ndarray  # named impulses (kernels.NF_*), N s or N m s
    dropped: tuple[str, ...]  # contacts dropped because they would pull
    admissible: bool  # False when the contact being made pulls on its own


def heel_slot(foot: int) -> int:
    """Named-force slot of a foot's heel normal force (foot 1 or 2)."""
    return 1 + 4 * (foot - 1) + 1


def toe_slot(foot: int) -> int:
    """Named-force slot of a foot's toe normal force (foot 1 or 2)."""
    return 1 + 4 * (foot - 1) + 3


def with_foot(mode: Mode, foot: int, state: Foot, anchors: list[float] | None = None) -> Mode:
    """A copy of mode with one foot's contact state (and optionally anchors) replaced."""
    new_anchors = tuple(anchors) if anchors is not None else mode.anchors
    if foot == 1:
        return dataclasses.replace(mode, foot1=state, anchors=new_anchors)
    return dataclasses.replace(mode, foot2=state, anchors=new_anchors)


def drop_unilateral(model: Model, q: np.ndarray, mode: Mode, which: str) -> Mode:
    """Remove one unilateral constraint: 'knee', or '<heel|toe><1|2>' of a foot."""
    if which == 'knee':
        return dataclasses.replace(mode, knee_locked=False)
    point, foot = which[:-1], int(which[-1])
    state = mode.foot(foot)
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
                making: tuple[str, ...]) -> ImpactResult:
    """Fully inelastic impact (eq. 13) into `mode`, dropping old contacts that would pull.

    `making` names the constraints being made ('heel1', 'toe1', 'knee', ...): they are never
    dropped; when one of them pulls on its own the impact is not admissible.  Only ground
    contacts are dropped for pulling impulses: the knee stop takes the impact and unlocks
    afterwards if its continuous force pulls (the event table's knee unlock).
    """
    dropped: list[str] = []
    while True:
        qd_plus, imp = model.impact(q, qd, mode)
        pulling = [(v, n) for n, v in unilateral_values(mode, imp, making, knee=False)
                   if v < -IMPULSE_TOL]
        if not pulling:
            break
        _, worst = min(pulling)
        mode = drop_unilateral(model, q, mode, worst)
        dropped.append(worst)
    made = [v for n, v in unilateral_values(mode, imp) if n in making]
    admissible = all(v >= -IMPULSE_TOL for v in made)
    return ImpactResult(qd_plus, mode, imp, tuple(dropped), admissible)


def relabel(q: np.ndarray, qd: np.ndarray, mode: Mode) -> tuple[np.ndarray, np.ndarray, Mode]:
    """Swap legs at heel strike: the striking leg becomes leg 1 (stance, rigid).

    The old stance leg becomes leg 2 with its knee straight (theta_2s = theta_2), so a
    composite stance leg makes relabelling change neither kinetic nor potential energy.
    """
    perm = np.array([kn.XH, kn.YH, kn.TH2, kn.TH1, kn.THB, kn.TH1, kn.TH2F, kn.TH1F])
    h1, t1, h2, t2 = mode.anchors
    new_mode = Mode(True, mode.foot2, mode.foot1, (h2, t2, h1, t1))
    return q[perm].copy(), qd[perm].copy(), new_mode
