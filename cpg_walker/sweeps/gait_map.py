"""The gait map as a sweep: one closed-loop walk per drive (u_e, u_s), each on its own.

Every point is a pure function of its inputs (drive, duration, start, parameter sets), so
points run in any order on any worker. Start 'orbit' walks from the stand-in orbit state at
the point's drive; 'ramp' walks RAMP_S s at the nominal drive and then moves the drive to
the point in legs of at most MOVE (LEG_S s each) before the measured `duration` s, a
continuation of its own that needs no neighbour's result
(cpg_walker/experiments/gait_map.py continues from neighbours instead, ring by ring, and
so is serial).

With check_substeps N the point is walked a second time, the same way but with N RK4 steps
per control period instead of the sim's: 'robust' says whether it is stable both times
with speeds within MAX_CHECK_SPEED_DIFF. A gait whose class changes with an integration
error of a part in 1e8 sits on a grazing contact (research/notes/orbits.md, piece 9); its
'stable' alone does not mean much.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Optional, Sequence

import numpy as np

from cpg_controller.params import CpgParams
from cpg_walker.sweeps.core import SweepError, Task
from walker_sim.params import SimParams, WalkerParams

__all__ = ['COLUMNS', 'FUNCTION', 'figure', 'gait_map_point', 'judge', 'tasks']

WINDOW = 10                 # steps judged at the end of a run
MAX_SPEED_CHANGE = 0.02     # m/s, largest |V(n) - V(n-1)| over the window
MAX_PERIOD_CHANGE = 0.02    # s, largest |T(n) - T(n-1)| over the window
MAX_DRIFT = 0.01            # m/s, mean of the last 5 steps minus the 5 before
MAX_CHECK_SPEED_DIFF = 0.005   # m/s, speeds of the two integrations ('robust')
RAMP_S, LEG_S, MOVE = 20.0, 10.0, 0.05   # s, s, drive units per leg ('ramp' start)
FUNCTION = 'cpg_walker.sweeps.gait_map:gait_map_point'
OUTPUTS = ('fell', 'reason', 'sim_time', 'distance', 'steps', 'speed', 'step_length',
           'step_period', 'step_frequency', 'speed_change', 'period_change', 'drift', 'stable',
           'largest_multiplier', 'multiplier_note', 'check_stable', 'check_speed', 'robust')
COLUMNS = ('key', 'u_e', 'u_s', 'duration', 'start', 'multipliers', 'check_substeps',
           *OUTPUTS, 'error', 'wall_s')


def judge(result) -> dict:
    """Steady metrics of a closed-loop RunResult and whether it counts as stable.

    Stable: no fall, and over the last WINDOW steps speed changed by less than
    MAX_SPEED_CHANGE m/s and step period by less than MAX_PERIOD_CHANGE s from step to
    step, and the mean speed of the last 5 steps is within MAX_DRIFT m/s of the 5 before.
    'distance' is the hip's travel over the run (m).
    """
    from cpg_walker.loop.closed_loop import steady_metrics
    m = steady_metrics(result, WINDOW)
    v = result.speed
    m['drift'] = float(v[-5:].mean() - v[-10:-5].mean()) if len(v) >= 10 else math.nan
    m['stable'] = bool(not result.fell and m['speed_change'] < MAX_SPEED_CHANGE
                       and m['period_change'] < MAX_PERIOD_CHANGE
                       and abs(m['drift']) < MAX_DRIFT)
    m.update(fell=result.fell, reason=result.reason, sim_time=float(result.final.walker.t),
             distance=float(result.final.walker.q[0] - result.q[0, 0]))
    return m


def _ramped(u_e, u_s, duration, loop_args, keep):
    """Walk RAMP_S s at the nominal drive, move to (u_e, u_s) in legs, walk `duration` s."""
    from cpg_walker.loop.closed_loop import rebased, run
    drive = (loop_args['cpg_params'] or CpgParams()).drive
    origin = (drive.u_e_nominal, drive.u_s_nominal)
    legs = math.ceil(max(abs(u_e - origin[0]), abs(u_s - origin[1])) / MOVE - 1e-9)
    result = run(RAMP_S, record_every=0, drive=origin, **loop_args)
    for k in range(1, legs + 1):
        if result.fell:
            return result
        step = [o + (d - o) * k / legs for d, o in zip((u_e, u_s), origin)]
        result = run(LEG_S, record_every=0, start=rebased(result.final, drive=step),
                     **loop_args)
    if result.fell:
        return result
    return run(duration, record_every=0, keep_snapshots=keep,
               start=rebased(result.final, drive=(u_e, u_s)), **loop_args)


def gait_map_point(u_e: float, u_s: float, duration: float, start: str = 'orbit',
                   multipliers: bool = False, cpg: Optional[CpgParams] = None,
                   walker: Optional[WalkerParams] = None,
                   sim: Optional[SimParams] = None, check_substeps: int = 0) -> dict:
    """Walk the closed loop at drive (u_e, u_s) and judge the gait.

    Args:
        u_e, u_s: the drive (-).
        duration: s of sim time measured at the drive.
        start: 'orbit' or 'ramp' (module docstring).
        multipliers: also the largest step-to-step multiplier of a stable gait
            (cpg_walker.loop.step_map.jacobian, h = 1e-6; about 47 x 2 extra steps).
        cpg, walker, sim: parameter sets (None: the built-in defaults).
        check_substeps: RK4 steps per control period of a second walk (0: none).

    Returns:
        dict of OUTPUTS: judge()'s metrics (m/s, m, s, Hz), 'largest_multiplier' (-, NaN
        when not computed), 'multiplier_note' (why not, or ''), and of the second walk
        'check_stable', 'check_speed' (m/s) and 'robust' ('' and NaN without one, as a CSV
        cell reads back).

    Raises:
        SweepError: unknown start or a bad check_substeps. CpgError, WalkerError: a bad
            drive or parameter.
    """
    from cpg_walker.loop.closed_loop import rebased
    if start not in ('orbit', 'ramp'):
        raise SweepError(f"start must be 'orbit' or 'ramp', not {start!r}")
    _check_substeps_value(check_substeps)
    loop_args = dict(cpg_params=cpg, walker_params=walker, sim=sim)
    result = _walk(u_e, u_s, duration, start, loop_args, multipliers)
    m = judge(result)
    m.update(largest_multiplier=math.nan, multiplier_note='', check_stable='',
             check_speed=math.nan, robust='')
    if check_substeps:
        other = dataclasses.replace(sim or SimParams(), substeps=check_substeps)
        check = judge(_walk(u_e, u_s, duration, start, dict(loop_args, sim=other), False))
        m.update(check_stable=check['stable'], check_speed=check['speed'],
                 robust=bool(m['stable'] and check['stable'] and abs(
                     m['speed'] - check['speed']) <= MAX_CHECK_SPEED_DIFF))
    if multipliers:
        if not m['stable'] or not result.snapshots:
            m['multiplier_note'] = 'not a stable gait'
        else:
            from cpg_walker.loop.step_map import StepMapError, jacobian
            try:
                out = jacobian(rebased(result.snapshots[-1]), h=1e-6, **loop_args)
                m['largest_multiplier'] = float(np.abs(out['multipliers'][0]))
            except StepMapError as err:
                m['multiplier_note'] = f'StepMapError: {err}'
    return {k: m[k] for k in OUTPUTS}


def _check_substeps_value(value) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 64:
        raise SweepError(f'check_substeps must be an integer in [0, 64], got {value!r}')


def _walk(u_e, u_s, duration, start, loop_args, keep):
    from cpg_walker.loop.closed_loop import run
    if start == 'orbit':
        return run(duration, record_every=0, keep_snapshots=keep, drive=(u_e, u_s),
                   **loop_args)
    return _ramped(u_e, u_s, duration, loop_args, keep)


def tasks(u_e: Sequence[float], u_s: Sequence[float], duration: float, start: str = 'orbit',
          multipliers: bool = False, cpg: Optional[CpgParams] = None,
          walker: Optional[WalkerParams] = None, sim: Optional[SimParams] = None,
          check_substeps: int = 0) -> list:
    """One Task per grid point, u_s varying fastest (check_substeps: gait_map_point's; a
    point without a check keeps the key it had before the check existed)."""
    if not len(u_e) or not len(u_s):
        raise SweepError('the grid is empty')
    if duration <= 0:
        raise SweepError(f'duration must be > 0 s, got {duration!r}')
    _check_substeps_value(check_substeps)
    check = {'check_substeps': check_substeps} if check_substeps else {}
    return [Task(FUNCTION, dict(u_e=float(a), u_s=float(b), duration=float(duration),
                                start=start, multipliers=bool(multipliers), cpg=cpg,
                                walker=walker, sim=sim, **check))
            for a in u_e for b in u_s]


def _grid(rows, field):
    u_e = sorted({r['u_e'] for r in rows})
    u_s = sorted({r['u_s'] for r in rows})
    grid = np.full((len(u_s), len(u_e)), np.nan)
    for r in rows:
        value = r.get(field)
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            grid[u_s.index(r['u_s']), u_e.index(r['u_e'])] = value
    return np.array(u_e), np.array(u_s), grid


def figure(path, rows: Sequence[dict]) -> None:
    """Speed, step frequency and the largest multiplier (or stability) over (u_e, u_s)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rows = [r for r in rows if isinstance(r.get('u_e'), float) and
            isinstance(r.get('u_s'), float)]
    if not rows:
        return
    have_mult = any(isinstance(r.get('largest_multiplier'), float) and
                    math.isfinite(r['largest_multiplier']) for r in rows)
    panels = [('speed', 'speed V (m/s), walking points'),
              ('step_frequency', 'step frequency f (Hz)'),
              ('largest_multiplier', 'largest step-to-step |multiplier|') if have_mult
              else ('stable', 'stable (1) / not (0)')]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    for ax, (field, title) in zip(axes, panels):
        if field == 'stable':
            plain = [dict(r, stable=float(r.get('stable') is True)) for r in rows]
            u_e, u_s, grid = _grid(plain, 'stable')
        else:
            u_e, u_s, grid = _grid([r if r.get('fell') is False else dict(r, **{field: None})
                                    for r in rows], field)
        de = (u_e[1] - u_e[0]) / 2 if len(u_e) > 1 else 0.025
        ds = (u_s[1] - u_s[0]) / 2 if len(u_s) > 1 else 0.025
        image = ax.imshow(grid, origin='lower', aspect='auto', cmap='viridis',
                          extent=(u_e[0] - de, u_e[-1] + de, u_s[0] - ds, u_s[-1] + ds))
        fig.colorbar(image, ax=ax)
        for r in rows:
            if r.get('error'):
                ax.plot(r['u_e'], r['u_s'], 'ks', mfc='none', ms=9)
            elif r.get('fell') is True:
                ax.plot(r['u_e'], r['u_s'], 'rx', ms=8)
            elif r.get('stable') is False:
                ax.plot(r['u_e'], r['u_s'], 'k+', ms=8)
            elif r.get('robust') is False:
                ax.plot(r['u_e'], r['u_s'], 'wo', mfc='none', ms=7)
        ax.set(title=title, xlabel='u_e (-)', ylabel='u_s (-)')
    checked = any(isinstance(r.get('robust'), bool) for r in rows)
    fig.suptitle('gait map sweep: x = fell, + = walks but unsteady, square = failed point'
                 + (', circle = stable but not with the check integration' if checked else ''))
    fig.savefig(path, dpi=90)
    plt.close(fig)
