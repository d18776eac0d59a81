"""The basin of the gait as a sweep: a push on the upper body over (impulse, push time).

Each point walks the closed loop from the stand-in orbit state at a fixed drive to the
`after_strike` s after its `strike`-th heel strike, applies a horizontal impulse at the
upper body's centre of mass (dq = M^-1 J_b' P, then the inelastic projection onto the
contacts, as research/scripts/robustness.py), and walks `duration` s more. Survived: no fall.
"""

from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from cpg_controller.params import CpgParams
from cpg_walker.sweeps.core import SweepError, Task
from walker_sim.params import SimParams, WalkerParams

__all__ = ['COLUMNS', 'FUNCTION', 'figure', 'push', 'push_point', 'push_walker', 'tasks']

FUNCTION = 'cpg_walker.sweeps.basin:push_point'
OUTPUTS = ('survived', 'reason', 'fell_at', 'pushed_at', 'strikes_after')
COLUMNS = ('key', 'impulse', 'after_strike', 'strike', 'duration', 'u_e', 'u_s', *OUTPUTS,
           'error', 'wall_s')


def push(loop, impulse: float) -> None:
    """Apply a horizontal impulse (N s, forward positive) at the upper body's CoM."""
    push_walker(loop.walker, impulse)


def push_walker(w, impulse: float) -> None:
    """push() on a walker_sim Walker itself."""
    from walker_sim import kernels as kn
    _, jac, _ = kn.kinematics(w.model.arms, w.q, w.qd)
    j_body = np.zeros(8)
    j_body[kn.XH] = 1.0
    j_body[2:] = jac[kn.PT_BODY, 0]
    dqd = np.linalg.solve(w.model.mass_matrix(w.q), j_body * impulse)
    qd, _ = w.model.impact(w.q, w.qd + dqd, w.mode)
    w.qd = qd


def push_point(impulse: float, after_strike: float, strike: int, duration: float,
               u_e: float, u_s: float, cpg: Optional[CpgParams] = None,
               walker: Optional[WalkerParams] = None, sim: Optional[SimParams] = None) -> dict:
    """Push the walking gait once and see whether it keeps walking.

    Args:
        impulse: N s at the upper body's CoM, forward positive.
        after_strike: s after the `strike`-th heel strike (counted from the start).
        strike: which heel strike (1 = the first after the start).
        duration: s walked after the push.
        u_e, u_s: the fixed drive (-).
        cpg, walker, sim: parameter sets (None: the built-in defaults).

    Returns:
        dict: 'survived', 'reason' (why it fell, or ''), 'fell_at' (s of sim time or NaN),
        'pushed_at' (s, NaN when it fell before), 'strikes_after' (heel strikes after the
        push).
    """
    from cpg_walker.loop.closed_loop import ClosedLoop
    loop = ClosedLoop(drive=(u_e, u_s), cpg_params=cpg, walker_params=walker, sim=sim)
    out = {'survived': False, 'reason': '', 'fell_at': float('nan'),
           'pushed_at': float('nan'), 'strikes_after': 0}
    strikes, last = 0, None
    limit = 3.0 * strike + 5.0   # s: a walk that has not struck by then is not walking
    while strikes < strike or loop.walker.t < last + after_strike:
        result = loop.step()
        if result.fallen or loop.walker.t > limit:
            out.update(reason=f'before the push: {loop.walker.fallen or "no heel strikes"}',
                       fell_at=loop.walker.t)
            return out
        if strikes < strike:
            for event in result.events:
                if event.kind == 'heel_strike':
                    strikes, last = strikes + 1, event.time
    push(loop, impulse)
    out['pushed_at'] = loop.walker.t
    remaining = int(round(duration / loop.sim.control_period))
    while remaining > 0:
        remaining -= loop.step_quiet(remaining - 1).count   # quiet: no strike, no fall
        result = loop.step()
        remaining -= 1
        out['strikes_after'] += sum(e.kind == 'heel_strike' for e in result.events)
        if result.fallen:
            out.update(reason=loop.walker.fallen, fell_at=loop.walker.t)
            return out
    out['survived'] = True
    return out


def tasks(impulses: Sequence[float], after_strike: Sequence[float], strike: int,
          duration: float, drive: tuple, cpg: Optional[CpgParams] = None,
          walker: Optional[WalkerParams] = None, sim: Optional[SimParams] = None) -> list:
    """One Task per (impulse, push time), push time varying fastest."""
    if not len(impulses) or not len(after_strike):
        raise SweepError('the grid is empty')
    if strike < 1 or duration <= 0:
        raise SweepError(f'need strike >= 1 and duration > 0, got {strike}, {duration}')
    return [Task(FUNCTION, dict(impulse=float(p), after_strike=float(a), strike=int(strike),
                                duration=float(duration), u_e=float(drive[0]),
                                u_s=float(drive[1]), cpg=cpg, walker=walker, sim=sim))
            for p in impulses for a in after_strike]


def figure(path, rows: Sequence[dict]) -> None:
    """Survived (green) / fell (red) over impulse and push time."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rows = [r for r in rows if isinstance(r.get('impulse'), float)]
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(6.5, 4.2), constrained_layout=True)
    for r in rows:
        style = ('ks' if r.get('error') else 'go' if r.get('survived') is True else 'rx')
        ax.plot(r['after_strike'], r['impulse'], style, ms=8, mfc='none')
    ax.axhline(0.0, color='0.7', lw=0.8)
    ax.set(xlabel='push time after the heel strike (s)', ylabel='impulse (N s, forward +)',
           title='basin sweep: o survived, x fell, square failed point')
    fig.savefig(path, dpi=90)
    plt.close(fig)
