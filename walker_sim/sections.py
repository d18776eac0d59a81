"""Poincare sections of the step map: contact sets just after a heel strike, and a state's
independent coordinates on them (walker_sim.orbits solves for fixed points in these)."""

from __future__ import annotations

import dataclasses
from typing import Optional

import numpy as np

from walker_sim import kernels as kn
from walker_sim import phases as ph
from walker_sim.dynamics import Foot, Mode, Model
from walker_sim.errors import OrbitError
from walker_sim.params import WalkerParams
from walker_sim.simulator import WalkerState
from walker_sim.standin import orbit_state

__all__ = ['SECTION', 'AIR_SECTION', 'SECTIONS', 'Section', 'section_of', 'Z_NAMES',
           'section_state', 'section_coords']

SECTION = ph.Contacts(True, Foot.HEEL, Foot.TOE)  # just after a heel strike
AIR_SECTION = ph.Contacts(True, Foot.HEEL, Foot.AIR)  # ... when the trailing toe left at it
Z_NAMES = ('th1', 'th2', 'th1f', 'th1d', 'th2d')


@dataclasses.dataclass(frozen=True)
class Section:
    """A Poincare section just after a heel strike and its chart.

    Attributes:
        contacts: the contact set (the trailing knee locked, the new stance foot on its heel).
        names: the independent coordinates z (positions, then velocities; rad, rad/s).
        zq, dq: independent and dependent positions (kernels indices; x_h is put at 0).
        zv, dv: independent and dependent velocities.
    """

    contacts: ph.Contacts
    names: tuple[str, ...]
    zq: tuple[int, ...]
    dq: tuple[int, ...]
    zv: tuple[int, ...]
    dv: tuple[int, ...]


# The trailing foot on its toe: heel 1 and toe 2 pinned, 3 + 2 independent coordinates.
_HEEL_TOE = Section(SECTION, Z_NAMES, (kn.TH1, kn.TH2, kn.TH1F),
                    (kn.YH, kn.THB, kn.TH2S, kn.TH2F), (kn.TH1, kn.TH2),
                    (kn.XH, kn.YH, kn.THB, kn.TH2S, kn.TH1F, kn.TH2F))
# The trailing foot in the air (its toe left at the heel strike): heel 1 pinned, the trailing
# foot free, 4 + 4 independent coordinates.
_HEEL_AIR = Section(AIR_SECTION, ('th1', 'th2', 'th1f', 'th2f', 'th1d', 'th2d', 'th1fd',
                                  'th2fd'),
                    (kn.TH1, kn.TH2, kn.TH1F, kn.TH2F), (kn.YH, kn.THB, kn.TH2S),
                    (kn.TH1, kn.TH2, kn.TH1F, kn.TH2F), (kn.XH, kn.YH, kn.THB, kn.TH2S))
SECTIONS = {s.contacts: s for s in (_HEEL_TOE, _HEEL_AIR)}


def section_of(contacts: ph.Contacts) -> Section:
    """The section chart of a contact set (SECTION or AIR_SECTION)."""
    if contacts not in SECTIONS:
        raise OrbitError(f'{contacts} is not a section (known: '
                         f'{", ".join(str(c) for c in SECTIONS)})')
    return SECTIONS[contacts]


def _anchored(model: Model, q: np.ndarray, contacts: ph.Contacts) -> Mode:
    """The section mode with its contacts anchored where they are at q."""
    pts = model.points(q)
    toe2 = model.along_ground(pts[kn.PT_TOE2]) if contacts.foot2 != Foot.AIR else 0.0
    return Mode(contacts.knee_locked, contacts.foot1, contacts.foot2,
                (model.along_ground(pts[kn.PT_HEEL1]), 0.0, 0.0, toe2))


def section_state(z: np.ndarray, params: WalkerParams = WalkerParams(),
                  guess: Optional[np.ndarray] = None, t: float = 0.0,
                  stance_side: str = 'left', section: ph.Contacts = SECTION) -> WalkerState:
    """The state of independent coordinates z on a section (its Section.names: rad, rad/s).

    The dependent positions (hip height, body angle, swing shank and, on SECTION, the swing
    foot) are solved by Gauss-Newton on the mode's constraints from `guess` (a q near the
    answer, default the reference orbit's), the dependent velocities from Phi qd = 0.  On
    AIR_SECTION the state notes that the airborne trailing foot was on the ground (as the
    simulator's heel strike does), so its next landing is a heel strike, not a touchdown.

    Raises:
        OrbitError: the constraints cannot be met near the guess, or z has the wrong size.
    """
    sec = section_of(section)
    model = Model(params)
    z = np.asarray(z, dtype=float)
    nq = len(sec.zq)
    if z.shape != (nq + len(sec.zv),):
        raise OrbitError(f'z must have {nq + len(sec.zv)} entries {sec.names}, got {z.shape}')
    q = np.array(orbit_state().q if guess is None else guess, dtype=float)
    q[kn.XH] = 0.0
    q[list(sec.zq)] = z[:nq]
    for _ in range(30):
        mode = _anchored(model, q, section)
        xi = model.residual(q, mode)
        if np.max(np.abs(xi)) < 1e-14:
            break
        phi = model.constraint_jacobian(q, mode)
        q[list(sec.dq)] -= np.linalg.lstsq(phi[:, list(sec.dq)], xi, rcond=None)[0]
    mode = _anchored(model, q, section)
    if np.max(np.abs(model.residual(q, mode))) > 1e-12:
        raise OrbitError(f'no section state at z = {z.tolist()}: constraint residual '
                         f'{np.max(np.abs(model.residual(q, mode))):.2e}')
    phi = model.constraint_jacobian(q, mode)
    qd = np.zeros(kn.NQ)
    qd[list(sec.zv)] = z[nq:]
    rhs = -phi[:, list(sec.zv)] @ z[nq:]
    sol, *_ = np.linalg.lstsq(phi[:, list(sec.dv)], rhs, rcond=None)
    qd[list(sec.dv)] = sol
    if np.max(np.abs(phi @ qd)) > 1e-10:
        raise OrbitError(f'the section velocities at z = {z.tolist()} do not meet Phi qd = 0')
    return WalkerState(float(t), q, qd, mode, stance_side, 0, False,
                       section.foot2 == Foot.AIR)


def section_coords(state: WalkerState, section: ph.Contacts = SECTION) -> np.ndarray:
    """Independent coordinates (Section.names) of a state in the section's contact set."""
    sec = section_of(section)
    if ph.Contacts.of(state.mode) != section:
        raise OrbitError(f'state in {ph.Contacts.of(state.mode)}, not the section {section}')
    return np.concatenate([state.q[list(sec.zq)], state.qd[list(sec.zv)]])
