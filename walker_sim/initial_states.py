"""Named initial states of the walker: on the reference orbit, standing, dropped from above."""

from __future__ import annotations

import dataclasses

import numpy as np

from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode, Model
from walker_sim.errors import ParameterError
from walker_sim.params import WalkerParams
from walker_sim.simulator import WalkerState
from walker_sim.standin import orbit_state

__all__ = ['INITIAL_STATES', 'DROP_HEIGHT', 'STANDING_HALF_ANGLE', 'drop_state',
           'initial_state', 'shifted_along_ground', 'standing_state']

# Half the inter-leg angle of the standing pose, rad.  With both legs exactly vertical the hip
# is at its highest over each foot, so the rows 'heel on the ground' and 'toe on the ground'
# of a flat foot become parallel and the constraint Jacobian loses rank (the KKT solve of
# eq. 9 is singular).  A 0.05 rad stance (feet 8 cm apart, hip 1 mm lower) keeps it regular.
STANDING_HALF_ANGLE = 0.05

# Height of the soles above the ground at the start of the drop pose, m.
DROP_HEIGHT = 0.02

INITIAL_STATES = ('orbit', 'standing', 'drop')


def _standing_q(params: WalkerParams, lift: float) -> np.ndarray:
    """Legs straight and symmetric about the vertical, feet parallel to the ground.

    Args:
        params: body parameters (the slope sets the feet's angle).
        lift: normal distance of the lowest heel or toe above the ground, m.

    Returns:
        q (8,): hip, angles in rad, positions in m.
    """
    d, g = STANDING_HALF_ANGLE, params.slope
    q = np.array([0.0, 0.0, d, -d, 0.0, -d, -g, -g])
    lowest = float(np.min(Model(params).heights(q)))
    # Moving the hip straight up by dy raises every point's normal distance by dy cos(g).
    q[kn.YH] = (lift - lowest) / np.cos(g)
    return q


def _anchors(model: Model, q: np.ndarray) -> tuple[float, float, float, float]:
    """Positions along the ground (m) of heel 1, toe 1, heel 2, toe 2 at q."""
    pts = model.points(q)
    return tuple(model.along_ground(pts[i])
                 for i in (kn.PT_HEEL1, kn.PT_TOE1, kn.PT_HEEL2, kn.PT_TOE2))


def standing_state(params: WalkerParams, t: float = 0.0) -> WalkerState:
    """Both feet flat under the hip, legs straight, knee 2 locked, at rest.

    Args:
        params: body parameters.
        t: sim time of the state, s.

    Returns:
        A state with the left leg as leg 1 (stance), slightly ahead of the right.
    """
    q = _standing_q(params, 0.0)
    mode = Mode(True, Foot.FLAT, Foot.FLAT, _anchors(Model(params), q))
    return WalkerState(float(t), q, np.zeros(8), mode, 'left', 0, False)


def drop_state(params: WalkerParams, t: float = 0.0) -> WalkerState:
    """The standing pose DROP_HEIGHT above the ground, at rest, both feet in the air."""
    q = _standing_q(params, DROP_HEIGHT)
    mode = Mode(True, Foot.AIR, Foot.AIR, _anchors(Model(params), q))
    return WalkerState(float(t), q, np.zeros(8), mode, 'left', 0, False)


def shifted_along_ground(state: WalkerState, params: WalkerParams,
                         distance: float) -> WalkerState:
    """The same state moved `distance` m along the ground line (anchors included)."""
    g = params.slope
    q = state.q.copy()
    q[kn.XH] += distance * np.cos(g)
    q[kn.YH] -= distance * np.sin(g)
    # Everything else of the mode (the slide directions with them) and of the state is kept.
    mode = dataclasses.replace(state.mode,
                               anchors=tuple(a + distance for a in state.mode.anchors))
    return dataclasses.replace(state, q=q, qd=state.qd.copy(), mode=mode)


def starts_at_heel_strike(name: str) -> bool:
    """Whether an initial state is the instant just after a heel strike (the orbit state),
    so a controller starts its step clock there."""
    return name == 'orbit'


def initial_state(name: str, params: WalkerParams, t: float = 0.0,
                  step_index: int = 0) -> WalkerState:
    """One of INITIAL_STATES at sim time t (s).

    Raises:
        ParameterError: the name is not one of INITIAL_STATES.
    """
    if name == 'orbit':
        base = orbit_state()
    elif name == 'standing':
        base = standing_state(params)
    elif name == 'drop':
        base = drop_state(params)
    else:
        raise ParameterError(f'initial_state = {name!r} is not one of {INITIAL_STATES}')
    return WalkerState(float(t), base.q, base.qd, base.mode, base.stance_side,
                       int(step_index), base.swing_started)
