"""The closed loop's step-to-step map on a section just after heel strike, and its multipliers.

Section (DESIGN.md section 3): the loop's state at the end of the control period that holds a
heel strike, before the CPG has seen that strike. Its coordinates are the walker's
q without the hip's x (y_h, theta_1, theta_2, theta_b, theta_2s, theta_1f, theta_2f), all
eight rates q-dot (the trailing knee's rate among them), the CPG's 30 states and the stance
thigh rate it remembers for the washout: 46 numbers. The contact set, the stance side, the
sub-period time since the strike and the drive are held as they are at the base point.

One step swaps the legs, so the map compares the next section with this one mirrored: the
walker's coordinates are in leg labels already (leg 1 = stance) and only the CPG's left and
right halves swap. For a left-right symmetric gait the multipliers of that map are the
step-to-step Floquet multipliers (a flip shows as a negative one). The walker's own
projection onto its constraints removes the dependent coordinates, which gives the
structural zero multipliers; a heel-strike reset of the hip oscillators gives more.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from cpg_controller.errors import CpgError
from cpg_walker.loop.closed_loop import ClosedLoop, LoopState, rebased, run, stamp_ns
from walker_sim.dynamics import Model
from walker_sim.errors import WalkerError
from walker_sim.initial_states import _anchors
from walker_sim.params import WalkerParams

__all__ = ['SECTION_NAMES', 'StepMapError', 'jacobian', 'kick_decay', 'mirror', 'next_section',
           'rates_scaled', 'section_vector', 'settled', 'with_section']

_Q_NAMES = ('y_hip', 'theta_stance', 'theta_swing', 'theta_body', 'theta_swing_shank',
            'theta_stance_foot', 'theta_swing_foot')
_QD_NAMES = tuple(f'rate_{n}' for n in ('x_hip',) + _Q_NAMES)
_JOINTS = ('left_hip', 'left_knee', 'left_ankle', 'right_hip', 'right_knee', 'right_ankle')
_CPG_NAMES = (tuple(f'cpg_u_{j}_{k}' for j in _JOINTS for k in ('flexor', 'extensor'))
              + tuple(f'cpg_v_{j}_{k}' for j in _JOINTS for k in ('flexor', 'extensor'))
              + tuple(f'cpg_s_{j}' for j in _JOINTS))
SECTION_NAMES = (_Q_NAMES + _QD_NAMES + _CPG_NAMES
                 + ('cpg_last_stance_rate', 'time_since_heel_strike'))
N_WALKER = len(_Q_NAMES) + len(_QD_NAMES)  # 15

# The CPG's left/right swap: neurons 2 j + k (j = joint), then adaptation, then s units.
_NEURONS = np.r_[6:12, 0:6]
_MIRROR = np.r_[np.arange(N_WALKER), N_WALKER + _NEURONS, N_WALKER + 12 + _NEURONS,
                N_WALKER + 24 + np.r_[3:6, 0:3], len(SECTION_NAMES) - 2,
                len(SECTION_NAMES) - 1]


class StepMapError(Exception):
    """The map cannot be evaluated here (a fall, no heel strike in time, a core error)."""


def _strike_ns(state: LoopState) -> int:
    """Stamp (ns) of the heel strike a section state holds but the CPG has not yet seen."""
    if not state.pending:
        raise StepMapError('not a section state: no heel strike is pending')
    return max(ns for ns, _ in state.pending)


def section_vector(state: LoopState) -> np.ndarray:
    """The 47 section coordinates of a loop state (SECTION_NAMES order)."""
    w, c = state.walker, state.cpg
    since = (stamp_ns(w.t) - _strike_ns(state)) * 1e-9
    return np.concatenate((w.q[1:], w.qd, c.x, [c.last_stance_rate, since]))


def with_section(base: LoopState, z: np.ndarray,
                 params: WalkerParams | None = None) -> LoopState:
    """`base` with its section coordinates replaced by z.

    The hip's x is kept; the contact anchors move to where the new coordinates put the
    heels and toes (params: the walker's, for the ground's slope; defaults when None).
    """
    z = np.asarray(z, dtype=float)
    if z.shape != (len(SECTION_NAMES),) or not np.all(np.isfinite(z)):
        raise StepMapError(f'a section vector needs {len(SECTION_NAMES)} finite numbers, '
                           f'got shape {z.shape}')
    q = np.concatenate(([base.walker.q[0]], z[:7]))
    # The contact anchors (where each heel and toe sticks along the ground) are the step's
    # geometry, not free state: in double support their distance is the step length. Take
    # them from the new coordinates, so the walker's projection only has to put the contact
    # points back on the ground instead of dragging the legs to the base's foothold.
    mode = dataclasses.replace(base.walker.mode, anchors=_anchors(_model(params), q))
    walker = dataclasses.replace(base.walker, q=q, qd=z[7:N_WALKER].copy(), mode=mode)
    cpg = base.cpg.copy()
    cpg.x[:] = z[N_WALKER:N_WALKER + 30]
    cpg.last_stance_rate = float(z[-2])
    latest = _strike_ns(base)
    strike = stamp_ns(base.walker.t) - int(round(z[-1] * 1e9))
    pending = tuple((strike if ns == latest else ns, side) for ns, side in base.pending)
    return dataclasses.replace(base, walker=walker, cpg=cpg, pending=pending)


@functools.lru_cache(maxsize=8)
def _model(params: WalkerParams | None) -> Model:
    return Model(params if params is not None else WalkerParams())


def mirror(z: np.ndarray) -> np.ndarray:
    """Section coordinates with the CPG's left and right halves swapped."""
    return np.asarray(z)[_MIRROR]


def next_section(start: LoopState, max_time: float = 1.5, **loop_args) -> LoopState:
    """Run from `start` to the end of the next control period that holds a heel strike.

    Raises:
        StepMapError: the walker fell, a core failed, or no heel strike within max_time s.
    """
    try:
        loop = ClosedLoop(start, **loop_args)
        t_end = loop.walker.t + max_time
        period = loop.sim.control_period
        while loop.walker.t < t_end:
            # quiet periods hold no heel strike; the last two before t_end go one by one
            loop.step_quiet(math.ceil((t_end - loop.walker.t) / period) - 2)
            result = loop.step()
            if result.fallen:
                raise StepMapError(f'fell: {loop.walker.fallen}')
            if any(e.kind == 'heel_strike' for e in result.events):
                return loop.snapshot()
    except (CpgError, WalkerError) as err:
        raise StepMapError(f'{type(err).__name__}: {err}') from None
    raise StepMapError(f'no heel strike within {max_time} s')


def _image(base: LoopState, z: np.ndarray, **loop_args) -> tuple[np.ndarray, float]:
    nxt = next_section(with_section(base, z, loop_args.get('walker_params')), **loop_args)
    return mirror(section_vector(nxt)), nxt.walker.t


def _column(base, z0, i, step, shrink, **loop_args):
    """Central difference of coordinate i; on a fall, retry with step / 4 up to `shrink`."""
    for _ in range(shrink + 1):
        dz = np.zeros(len(z0))
        dz[i] = step
        try:
            plus, t_plus = _image(base, z0 + dz, **loop_args)
            minus, t_minus = _image(base, z0 - dz, **loop_args)
            return (plus - minus) / (2.0 * step), step, (t_plus, t_minus)
        except StepMapError:
            if shrink == 0:
                raise
            step /= 4.0
    raise StepMapError(f'{SECTION_NAMES[i]}: every step down to {step * 4:.3g} falls')


def jacobian(base: LoopState, h=1e-6, shrink: int = 0, **loop_args) -> dict:
    """Central-difference Jacobian of the mirrored step map at `base`, and its multipliers.

    Args:
        base: a section state (a LoopState just after a heel strike).
        h: perturbation of every coordinate (rad, m, rad/s, m/s or CPG units), or one
            per coordinate (SECTION_NAMES order).
        shrink: how many times a column whose perturbed step falls is retried with a
            quarter of its step (0: a fall raises StepMapError).
        **loop_args: ClosedLoop arguments other than start (e.g. cpg_params).

    Returns:
        dict: 'jacobian' (46 x 46), 'multipliers' (eigenvalues by decreasing modulus),
        'residual' (|P(z) - z|_inf of the base point, a measure of how periodic it is),
        'shifted_columns' (coordinates whose perturbed step ended in another control
        period than the base's: their column crosses a sampling instant), 'steps' (the
        steps used, after any shrinking).
    """
    z0 = section_vector(base)
    image0, t0 = _image(base, z0, **loop_args)
    n = len(z0)
    steps = np.broadcast_to(np.asarray(h, dtype=float), (n,))
    if not np.all(steps > 0.0):
        raise StepMapError(f'difference steps must be > 0, got {h!r}')
    jac = np.empty((n, n))
    shifted, used = [], np.empty(n)
    for i in range(n):
        jac[:, i], used[i], times = _column(base, z0, i, steps[i], shrink, **loop_args)
        if not all(math.isclose(t, t0, abs_tol=1e-9) for t in times):
            shifted.append(SECTION_NAMES[i])
    eig = np.linalg.eigvals(jac)
    order = np.argsort(-np.abs(eig))
    return {'jacobian': jac, 'multipliers': eig[order],
            'residual': float(np.max(np.abs(image0 - z0))), 'shifted_columns': shifted,
            'steps': used,
            'step_time': t0 - base.walker.t}


def settled(duration: float, drive, **loop_args):
    """Walk `duration` s at a fixed drive from the loop's start; (RunResult, the section
    state after its last heel strike moved to t = 0 and heel 1 at 0 (rebased), or None when
    it fell or struck no heel)."""
    result = run(duration, record_every=0, keep_snapshots=True, drive=drive, **loop_args)
    if result.fell or not result.snapshots:
        return result, None
    return result, rebased(result.snapshots[-1], loop_args.get('walker_params'))


def rates_scaled(base: LoopState, factor: float,
                 params: WalkerParams | None = None) -> LoopState:
    """`base` with every one of the eight walker rates scaled by `factor` (a kick)."""
    z = section_vector(base)
    z[len(_Q_NAMES):N_WALKER] *= factor
    return with_section(base, z, params)


#: kick_decay's defaults: the relative kick of every walker rate, the steps compared, and
#: the floor below which a difference is rounding.
DECAY_KICK, DECAY_STEPS, DECAY_FLOOR = 1e-4, 20, 1e-13


def kick_decay(base: LoopState, kick: float = DECAY_KICK, steps: int = DECAY_STEPS,
               **loop_args) -> dict:
    """The largest step-to-step multiplier's size, from how a small kick dies away.

    Two walks from the section state `base`: as it is, and with every walker rate scaled
    by 1 + kick. Step by step, d_n is the larger of the relative differences of their step
    periods and step lengths (heel strike n to n + 1, both measured at the strikes
    themselves, so a shift of the strike inside its control period does not count as a
    difference of state). A stable period-one gait has d_n ~ |lambda_max|^n; the estimate
    is exp of the least-squares slope of log d_n over `steps` steps (d_n below
    DECAY_FLOOR clipped there). Unlike jacobian() it asks nothing of the map's
    smoothness (a contact event that comes or goes with the kick, a strike that crosses a
    sampling instant), and a kicked walk that does not settle back (a cycle that is not
    contracting, or a neighbouring one) shows as an estimate near or above 1.

    Args:
        base: a section state (a LoopState just after a heel strike).
        kick: relative kick of the eight walker rates.
        steps: steps compared.
        **loop_args: ClosedLoop arguments other than start (walker_params among them).

    Returns:
        dict: 'estimate' (exp of the slope; NaN when either walk fell), 'differences'
        (d_n), 'fell' (which walk fell first: '', 'base' or 'kicked').

    Raises:
        StepMapError: kick or steps out of range.
    """
    if not 0.0 < kick < 0.5 or steps < 4:
        raise StepMapError(f'kick must be in (0, 0.5) and steps >= 4, got {kick!r}, {steps!r}')
    kicked = rates_scaled(base, 1.0 + kick, loop_args.get('walker_params'))
    # Long enough for `steps` steps at the slowest cadence the walker shows (0.7 Hz).
    duration = (steps + 2) / 0.7
    walks = []
    for name, start in (('base', base), ('kicked', kicked)):
        walk = run(duration, record_every=0, start=start, **loop_args)
        walks.append(walk)
        if len(walk.step_period) < steps:
            return {'estimate': math.nan, 'differences': [], 'fell': name}
    (a, b) = walks
    period, length = a.step_period[:steps], a.step_length[:steps]
    d = np.maximum(np.abs(b.step_period[:steps] - period) / period.mean(),
                   np.abs(b.step_length[:steps] - length) / length.mean())
    slope = np.polyfit(np.arange(steps), np.log(np.maximum(d, DECAY_FLOOR)), 1)[0]
    return {'estimate': float(math.exp(slope)), 'differences': [float(x) for x in d],
            'fell': ''}
