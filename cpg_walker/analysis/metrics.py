"""Per-step gait metrics from heel strikes, hip travel, contacts and joint angles."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cpg_walker.analysis.kinematics import SIDES, Geometry, heel_x
from cpg_walker.analysis.loading import RunData
from cpg_walker.common.errors import AnalysisError

__all__ = [
    'GRAVITY_M_S2',
    'LEG_LENGTH_M',
    'STEP_COLUMNS',
    'ContactSeries',
    'contact_series',
    'heel_strikes',
    'step_table',
    'steady_summary',
]

GRAVITY_M_S2 = 9.81
#: Leg length l of V / sqrt(g l) (m), as in the paper.
LEG_LENGTH_M = 0.8
#: Step periods (s) a walker can have; a step outside them is not reported (two walks
#: mixed up, a repeated event, a gap in the recording).
MIN_STEP_PERIOD_S = 0.1
MAX_STEP_PERIOD_S = 5.0

#: Columns of the per-step table, in CSV order, with their meaning.
STEP_COLUMNS = {
    'step': 'step index (1 = between the first two heel strikes)',
    'time_s': 'sim time of the heel strike that ends the step (s)',
    'foot': 'foot of that heel strike (0 left, 1 right)',
    'step_length_m': 'hip travel in x between the two heel strikes (m)',
    'heel_to_heel_m': 'heel x of the striking foot minus heel x of the other foot at the '
                      'strike, from joint angles and odom (m)',
    'period_s': 'time between the two heel strikes (s)',
    'frequency_hz': '1 / period (steps per second)',
    'speed_m_s': 'step length / period (m/s)',
    'froude': 'speed / sqrt(g l), l = 0.8 m',
    'double_support_fraction': 'fraction of the step with both feet in contact',
    'single_support_fraction': 'fraction of the step with exactly one foot in contact',
    'stance_fraction': "fraction in contact of the striking foot's stride that ends here",
    'swing_fraction': '1 - stance_fraction',
    'hip_rom_deg': "hip range of motion of the striking foot's side over that stride (deg)",
    'knee_rom_deg': 'knee range of motion over that stride (deg)',
    'ankle_rom_deg': 'ankle range of motion over that stride (deg)',
}


@dataclass(frozen=True)
class ContactSeries:
    """Sample-and-hold contact state of each foot: value i holds from t[i] to t[i + 1]."""

    t: np.ndarray
    left: np.ndarray
    right: np.ndarray

    def fraction(self, state: np.ndarray, start: np.ndarray, stop: np.ndarray) -> np.ndarray:
        """Fraction of each interval [start, stop) (s) in which state is true."""
        held = np.diff(self.t) * state[:-1]
        integral = np.concatenate([[0.0], np.cumsum(held)])
        return (np.interp(stop, self.t, integral) - np.interp(start, self.t, integral)) / (
            stop - start)


def heel_strikes(run: RunData) -> tuple[np.ndarray, np.ndarray]:
    """Heel strike times (s) and feet (0 left, 1 right) in time order.

    Raises:
        AnalysisError: Fewer than two heel strikes, or a foot that is not left or right.
    """
    strikes = [(e.time_s, e.foot) for e in run.events if e.kind == 'heel_strike']
    bad = sorted({foot for _, foot in strikes if foot not in SIDES})
    if bad:
        raise AnalysisError(f'gait_events: heel_strike with hardware_id {bad}, '
                            f'expected left or right')
    if len(strikes) < 2:
        raise AnalysisError(f'bag {run.bag!r}: {len(strikes)} heel strikes on gait_events, '
                            f'at least 2 are needed for one step')
    times = np.array([t for t, _ in strikes])
    feet = np.array([SIDES.index(foot) for _, foot in strikes])
    return times, feet


def contact_series(run: RunData) -> ContactSeries | None:
    """Contacts from foot_contacts, else from heel_strike / toe_off events, else None."""
    if run.contacts is not None:
        c = run.contacts
        return ContactSeries(run.contact_t, c[:, 0] | c[:, 1], c[:, 2] | c[:, 3])
    changes = [(e.time_s, e.foot, e.kind == 'heel_strike') for e in run.events
               if e.kind in ('heel_strike', 'toe_off') and e.foot in SIDES]
    if not any(kind == 'toe_off' for kind in (e.kind for e in run.events)):
        return None
    t = np.array(sorted({time for time, _, _ in changes}))
    state = {side: np.zeros(len(t), dtype=bool) for side in SIDES}
    for time, foot, down in sorted(changes):
        state[foot][t >= time] = down
    return ContactSeries(t, state['left'], state['right'])


def _strides(times: np.ndarray, feet: np.ndarray) -> np.ndarray:
    """For each heel strike, the time of the previous strike of the same foot (NaN if none)."""
    start = np.full(len(times), np.nan)
    last = {0: np.nan, 1: np.nan}
    for i, foot in enumerate(feet):
        start[i], last[foot] = last[foot], times[i]
    return start


def _rom_deg(run: RunData, start: np.ndarray, stop: np.ndarray, feet: np.ndarray, joint: int):
    out = np.full(len(stop), np.nan)
    first = np.searchsorted(run.joint_t, np.nan_to_num(start, nan=np.inf), side='left')
    last = np.searchsorted(run.joint_t, stop, side='right')
    for i in np.flatnonzero(last > first):
        out[i] = np.degrees(np.ptp(run.joints[first[i]:last[i], 3 * feet[i] + joint]))
    return out


def _heel_to_heel(run: RunData, times: np.ndarray, feet: np.ndarray) -> np.ndarray:
    joints = np.column_stack([np.interp(times, run.joint_t, run.joints[:, j]) for j in range(6)])
    hip = np.column_stack([np.interp(times, run.odom_t, run.hip_xy[:, k]) for k in range(2)])
    pitch = np.interp(times, run.odom_t, run.pitch)
    heels = np.column_stack([heel_x(hip, pitch, joints, side, Geometry()) for side in SIDES])
    rows = np.arange(len(times))
    return heels[rows, feet] - heels[rows, 1 - feet]


def step_table(run: RunData, leg_length_m: float = LEG_LENGTH_M) -> dict[str, np.ndarray]:
    """One row per step (heel strike to next heel strike); columns as STEP_COLUMNS.

    Raises:
        AnalysisError: Fewer than two heel strikes, or heel strikes out of the odom time range.
    """
    with np.errstate(divide='ignore', invalid='ignore'):   # implausible ones are left out
        return _step_table(run, leg_length_m)


def _step_table(run: RunData, leg_length_m: float) -> dict[str, np.ndarray]:
    times, feet = heel_strikes(run)
    if times[0] < run.odom_t[0] or times[-1] > run.odom_t[-1]:
        raise AnalysisError(f'heel strikes span {times[0]:.3f}..{times[-1]:.3f} s but odom only '
                            f'{run.odom_t[0]:.3f}..{run.odom_t[-1]:.3f} s')
    hip_x = np.interp(times, run.odom_t, run.hip_xy[:, 0])
    start, stop = times[:-1], times[1:]
    period = stop - start
    length = np.diff(hip_x)
    speed = length / period
    rows = {'step': np.arange(1, len(times)), 'time_s': stop, 'foot': feet[1:],
            'step_length_m': length, 'heel_to_heel_m': _heel_to_heel(run, stop, feet[1:]),
            'period_s': period, 'frequency_hz': 1.0 / period, 'speed_m_s': speed,
            'froude': speed / np.sqrt(GRAVITY_M_S2 * leg_length_m)}
    stride_start = _strides(times, feet)[1:]
    contacts = contact_series(run)
    nan = np.full(len(stop), np.nan)
    if contacts is None:
        rows.update(double_support_fraction=nan, single_support_fraction=nan,
                    stance_fraction=nan, swing_fraction=nan)
    else:
        both = contacts.left & contacts.right
        rows['double_support_fraction'] = contacts.fraction(both, start, stop)
        rows['single_support_fraction'] = contacts.fraction(contacts.left ^ contacts.right,
                                                            start, stop)
        stance = nan.copy()
        for foot, state in enumerate((contacts.left, contacts.right)):
            mine = (feet[1:] == foot) & np.isfinite(stride_start)
            stance[mine] = contacts.fraction(state, stride_start[mine], stop[mine])
        rows['stance_fraction'], rows['swing_fraction'] = stance, 1.0 - stance
    for joint, name in enumerate(('hip', 'knee', 'ankle')):
        rows[f'{name}_rom_deg'] = _rom_deg(run, stride_start, stop, feet[1:], joint)
    keep = plausible_periods(period)
    if not keep.any():
        raise AnalysisError(f'bag {run.bag!r}: none of the {len(period)} steps has a period '
                            f'within [{MIN_STEP_PERIOD_S}, {MAX_STEP_PERIOD_S}] s')
    table = {name: rows[name][keep] for name in STEP_COLUMNS}
    table['step'] = np.arange(1, int(keep.sum()) + 1)
    return table


def plausible_periods(period: np.ndarray) -> np.ndarray:
    """Which step periods (s) a walker can have: within [MIN_STEP_PERIOD_S,
    MAX_STEP_PERIOD_S]. Shorter ones come from two walks mixed up or repeated events, longer
    ones from a gap in the recording; neither is reported as a step."""
    return (period >= MIN_STEP_PERIOD_S) & (period <= MAX_STEP_PERIOD_S)


def implausible_steps(run: RunData) -> list[float]:
    """Periods (s) of the heel strike pairs step_table leaves out (plausible_periods)."""
    times, _ = heel_strikes(run)
    period = np.diff(times)
    return period[~plausible_periods(period)].tolist()


def steady_summary(steps: dict[str, np.ndarray], last_n: int = 10) -> dict[str, tuple]:
    """Mean and sample SD of each numeric column over the last last_n steps.

    Returns:
        Column -> (mean, sd, number of finite values used).

    Raises:
        AnalysisError: last_n < 1.
    """
    if last_n < 1:
        raise AnalysisError(f'steady steps must be >= 1, got {last_n}')
    out = {}
    for name, column in steps.items():
        if name in ('step', 'time_s', 'foot'):
            continue
        tail = column[-last_n:]
        tail = tail[np.isfinite(tail)]
        sd = float(np.std(tail, ddof=1)) if len(tail) > 1 else float('nan')
        out[name] = (float(np.mean(tail)) if len(tail) else float('nan'), sd, len(tail))
    return out
