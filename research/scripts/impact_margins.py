"""How close the push-off gaits' impacts are to a change of contact branch.

Every impact of a closed-loop walk (walker_sim.contacts.impact_into) is logged with its
complementarity margins: the smallest normal impulse of the unilateral contacts it keeps
(N s; near 0: the contact almost left) and, for every contact it drops, that point's normal
velocity just after the impact (m/s; negative: the point moves into the ground; the impact,
solved over all the contacts at the ground, keeps such a point, and '+toe2' among the
contacts made names it). A walk whose impacts keep margins of order 1e-3 does not change its
contact sequence under a change of 1e-8; margins of order 1e-6 do (research/notes/orbits.md,
pieces 10 and 11).

    python research/scripts/impact_margins.py [U_E U_S] [SUBSTEPS] [SECONDS] [--flat-foot]

Default: config/pushoff at (0.475, 1.0), one RK4 step per period, 30 s from 'orbit';
--flat-foot: config/ (the flat-foot gait) at (0.5, 1.0) unless a drive is given. Prints
each impact of the last two steps and, over the last ten, each kind's smallest margins.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
import sys


ROOT = Path(__file__).resolve().parents[2]


@dataclasses.dataclass
class Impact:
    """One impact: when (s), what made it, the contacts made ('+name': made beyond those
    asked, by the simultaneous impact), the normal impulses of the
    unilateral contacts kept (N s, the knee stop's in N m s), and the normal velocity just
    after it (m/s) of each point it dropped. Legs as the walker numbers them (1 = stance)."""

    t: float
    what: str
    making: tuple
    kept: dict
    dropped: dict


def main(argv):
    flat = '--flat-foot' in argv
    argv = [a for a in argv if a != '--flat-foot']
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import run
    from walker_sim import contacts as ct
    from walker_sim import events
    from walker_sim.initial_states import initial_state
    from walker_sim.params import load_walker_config
    drive = ((float(argv[0]), float(argv[1])) if len(argv) >= 2 else
             (0.5, 1.0) if flat else (0.475, 1.0))
    substeps = int(argv[2]) if len(argv) >= 3 else 1
    seconds = float(argv[3]) if len(argv) >= 4 else 30.0
    configs = ROOT / 'config' if flat else ROOT / 'config' / 'pushoff'
    cpg = load_cpg_params(configs / 'cpg.yaml')
    walker, sim = load_walker_config(configs / 'walker.yaml')
    sim = dataclasses.replace(sim, substeps=substeps)
    log, real_apply = [], events._apply_impact

    def apply(w, mode, making, what, leg, res=None):
        if res is None:
            res = ct.impact_into(w.model, w.q, w.qd, mode, making, events._band(w))
        if res.admissible:
            kept = {name: float(v) for name, v in ct.unilateral_values(
                res.mode, res.impulses, making)}
            velocities = w.model.point_velocities(w.q, res.qd)
            dropped = {name: float(velocities[ct.point_index(int(name[-1]), name[:-1])][1])
                       for name in res.dropped}
            made = tuple(making) + tuple(f'+{n}' for n in res.made)
            log.append(Impact(w.t, what.split(' (')[0], made, kept, dropped))
        return real_apply(w, mode, making, what, leg, res)

    events._apply_impact = apply
    try:
        result = run(seconds, record_every=0, start=initial_state('orbit', walker),
                     drive=drive, cpg_params=cpg, walker_params=walker, sim=sim)
    finally:
        events._apply_impact = real_apply
    print(f'{drive}, {substeps} RK4 step(s) per period: '
          f"{'fell: ' + result.reason if result.fell else 'walks'}, "
          f'{len(result.strike_time)} heel strikes, {len(log)} impacts')
    times = result.strike_time
    if len(times) < 12:
        return result, log
    for a, b in zip(times[-3:-1], times[-2:]):
        print(f'step from {a:.4f} s:')
        for imp in log:
            if a - 1e-9 <= imp.t < b - 1e-9:
                kept = ' '.join(f'{n} {v:.2e}' for n, v in imp.kept.items())
                dropped = ' '.join(f'{n} {v:+.2e}' for n, v in imp.dropped.items())
                print(f'  {1e3 * (imp.t - a):7.2f} ms {imp.what:<12} making '
                      f"{','.join(imp.making):<10} kept [{kept}] dropped [{dropped}]")
    print('over the last ten steps, per impact kind: the smallest kept impulse and the '
          'dropped normal velocity nearest zero')
    last = [imp for imp in log if imp.t >= times[-11] - 1e-9]
    for what in sorted({imp.what for imp in last}):
        group = [imp for imp in last if imp.what == what]
        kept = [v for imp in group for v in imp.kept.values()]
        dropped = [v for imp in group for v in imp.dropped.values()]
        print(f'  {what:<12} {len(group):3d} impacts, kept impulse >= '
              f"{min(kept) if kept else float('nan'):.2e}, dropped velocity nearest 0: "
              f"{min(dropped, key=abs) if dropped else float('nan'):+.2e}")
    return result, log


if __name__ == '__main__':
    main(sys.argv[1:])
