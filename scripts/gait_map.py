"""Gait map of the closed loop over the drive (u_e, u_s): speed, step length, step frequency.

Each grid point walks `--duration` s of sim time at a fixed drive. Points are visited in
rings of grid distance from the nominal drive; each starts from the final state of an
already stable neighbour (continuation, the neighbour nearest in drive), and from the
stand-in orbit state when it has none or when the neighbour's state falls. A point is
stable when the walker did not fall and, over the last 10 steps, speed changed by less
than 0.02 m/s and step period by less than 0.02 s from step to step, and the mean speed
of the last 5 steps is within 0.01 m/s of the 5 before. Then the Jacobian of (V, f) with
respect to (u_e, u_s) at the nominal drive by central differences.

    python scripts/gait_map.py [--workers 1] [--duration 40] [--out data/gait_map]

Writes gait_map.csv, gait_map.json and gait_map.png into --out.
"""

import argparse
import csv
import json
import math
import multiprocessing
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from cpg_walker.closed_loop import rebased, run, steady_metrics  # noqa: E402

NOMINAL = (0.5, 1.0)
WINDOW = 10                 # steps judged at the end of a run
MAX_SPEED_CHANGE = 0.02     # m/s, largest |V(n) - V(n-1)| over the window
MAX_PERIOD_CHANGE = 0.02    # s, largest |T(n) - T(n-1)| over the window
MAX_DRIFT = 0.01            # m/s, mean of the last 5 steps minus the 5 before
FIELDS = ('u_e', 'u_s', 'start', 'fell', 'reason', 'sim_time', 'steps', 'speed',
          'step_length', 'step_period', 'step_frequency', 'speed_change', 'period_change',
          'drift', 'stable')


def judge(result):
    """Steady metrics of a run and whether it counts as stable (see the module docstring)."""
    m = steady_metrics(result, WINDOW)
    v = result.speed
    m['drift'] = float(v[-5:].mean() - v[-10:-5].mean()) if len(v) >= 10 else math.nan
    m['stable'] = bool(not result.fell and m['speed_change'] < MAX_SPEED_CHANGE
                       and m['period_change'] < MAX_PERIOD_CHANGE
                       and abs(m['drift']) < MAX_DRIFT)
    m.update(fell=result.fell, reason=result.reason, sim_time=float(result.final.walker.t))
    return m


def walk_point(task):
    """Walk one grid point; task = (u_e, u_s, start LoopState or None, duration s)."""
    u_e, u_s, start, duration = task
    tries = [('neighbour', start), ('orbit', None)] if start is not None else [
        ('orbit', None)]
    for label, state in tries:
        loop_start = rebased(state, drive=(u_e, u_s)) if state is not None else None
        result = run(duration, record_every=0, start=loop_start, drive=(u_e, u_s))
        m = judge(result)
        if not result.fell or label == 'orbit':
            break
    m.update(u_e=u_e, u_s=u_s, start=label)
    return m, (result.final if m['stable'] else None)


def rings(u_e, u_s, nominal):
    """Grid indices grouped by Manhattan distance from the grid point nearest nominal."""
    i0 = int(np.argmin(np.abs(u_e - nominal[0])))
    j0 = int(np.argmin(np.abs(u_s - nominal[1])))
    cells = [(i, j) for i in range(len(u_e)) for j in range(len(u_s))]
    far = max(abs(i - i0) + abs(j - j0) for i, j in cells)
    return [[c for c in cells if abs(c[0] - i0) + abs(c[1] - j0) == d] for d in range(far + 1)]


def sweep(u_e, u_s, duration, workers):
    """The whole map; returns {(i, j): metrics dict}."""
    results, finals = {}, {}
    pool = multiprocessing.get_context('fork').Pool(workers) if workers > 1 else None
    for ring in rings(u_e, u_s, NOMINAL):
        tasks = []
        for i, j in ring:
            near = [(abs(u_e[a] - u_e[i]) + abs(u_s[b] - u_s[j]), (a, b))
                    for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1))
                    if (a, b) in finals]
            start = finals[min(near)[1]] if near else None
            tasks.append((float(u_e[i]), float(u_s[j]), start, duration))
        outs = pool.map(walk_point, tasks) if pool else [walk_point(t) for t in tasks]
        for cell, (m, final) in zip(ring, outs):
            results[cell] = m
            if final is not None:
                finals[cell] = final
            print(f"u_e {m['u_e']:.3f} u_s {m['u_s']:.3f} ({m['start']}): "
                  f"{'stable' if m['stable'] else 'FELL' if m['fell'] else 'unsteady'} "
                  f"V {m['speed']:.4f} L {m['step_length']:.4f} f {m['step_frequency']:.4f}",
                  flush=True)
    if pool:
        pool.close()
    return results, finals


def jacobian(start, h, duration, steps=30):
    """d(V, f)/d(u_e, u_s) at NOMINAL by central differences of steady means.

    Returns:
        (2 x 2 list [[dV/du_e, dV/du_s], [df/du_e, df/du_s]], the four runs' metrics).
    """
    cols, runs = [], []
    for axis in (0, 1):
        pair = []
        for sign in (1.0, -1.0):
            drive = list(NOMINAL)
            drive[axis] += sign * h
            result = run(duration, record_every=0, start=rebased(start, drive=drive))
            m = steady_metrics(result, steps)
            m.update(u_e=drive[0], u_s=drive[1], fell=result.fell)
            runs.append(m)
            pair.append(np.array([m['speed'], m['step_frequency']]))
        cols.append((pair[0] - pair[1]) / (2.0 * h))
    return np.column_stack(cols), runs


def independence(jac, speed, frequency):
    """Condition numbers and angles that say how separately u_e and u_s act on (V, f).

    The relative versions use elasticities (d ln V / d ln u etc.) at the nominal gait
    (speed m/s, frequency Hz), so that neither units nor scales decide the answer.
    """
    scaled = jac / np.array([[speed], [frequency]]) * np.array(NOMINAL)
    cos_cols = (jac[:, 0] @ jac[:, 1]) / (np.linalg.norm(jac[:, 0]) * np.linalg.norm(jac[:, 1]))
    cos_scaled = (scaled[:, 0] @ scaled[:, 1]) / (np.linalg.norm(scaled[:, 0])
                                                   * np.linalg.norm(scaled[:, 1]))
    cos_rows = (jac[0] @ jac[1]) / (np.linalg.norm(jac[0]) * np.linalg.norm(jac[1]))
    return {
        'condition_number': float(np.linalg.cond(jac)),
        'condition_number_relative': float(np.linalg.cond(scaled)),
        'elasticities': scaled.tolist(),
        'angle_between_input_effects_deg': float(np.degrees(np.arccos(cos_cols))),
        'angle_between_input_effects_relative_deg': float(np.degrees(np.arccos(cos_scaled))),
        'angle_between_gradients_deg': float(np.degrees(np.arccos(cos_rows))),
    }


def write_csv(path, u_e, u_s, results):
    with open(path, 'w', newline='') as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        for i in range(len(u_e)):
            for j in range(len(u_s)):
                m = results[(i, j)]
                writer.writerow({k: (f'{m[k]:.6g}' if isinstance(m[k], float) else m[k])
                                 for k in FIELDS})


def figure(path, u_e, u_s, results):
    """Three maps (V, L, f) with unstable points marked."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    shape = (len(u_s), len(u_e))
    grid = {k: np.full(shape, np.nan) for k in ('speed', 'step_length', 'step_frequency')}
    stable = np.zeros(shape, bool)
    for (i, j), m in results.items():
        stable[j, i] = m['stable']
        for k in grid:
            grid[k][j, i] = m[k] if m['stable'] else np.nan
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    titles = {'speed': 'speed V (m/s)', 'step_length': 'step length L (m)',
              'step_frequency': 'step frequency f (Hz)'}
    de, ds = (u_e[1] - u_e[0]) / 2, (u_s[1] - u_s[0]) / 2
    extent = (u_e[0] - de, u_e[-1] + de, u_s[0] - ds, u_s[-1] + ds)
    for ax, key in zip(axes, grid):
        image = ax.imshow(grid[key], origin='lower', extent=extent, aspect='auto',
                          cmap='viridis')
        fig.colorbar(image, ax=ax)
        for (i, j), m in results.items():
            if not m['stable']:
                ax.plot(u_e[i], u_s[j], 'rx' if m['fell'] else 'k+', ms=8)
        ax.contour(u_e, u_s, stable.astype(float), levels=[0.5], colors='w', linewidths=1.5)
        ax.plot(*NOMINAL, 'w*', ms=10)
        ax.set(title=titles[key], xlabel='u_e (-)', ylabel='u_s (-)')
    fig.suptitle('closed-loop gait map: white line = edge of the stable region, '
                 'x = fell, + = walks but unsteady, * = nominal drive')
    fig.savefig(path, dpi=90)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--workers', type=int, default=1,
                    help='processes (2 only when the machine is otherwise idle)')
    ap.add_argument('--duration', type=float, default=40.0, help='sim s per point')
    ap.add_argument('--u-e', type=float, nargs=3, default=(0.35, 0.70, 8),
                    metavar=('FIRST', 'LAST', 'N'))
    ap.add_argument('--u-s', type=float, nargs=3, default=(0.80, 1.30, 11),
                    metavar=('FIRST', 'LAST', 'N'))
    ap.add_argument('--step', type=float, default=0.02, help='central-difference step')
    ap.add_argument('--out', default='data/gait_map')
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    u_e = np.round(np.linspace(args.u_e[0], args.u_e[1], int(args.u_e[2])), 6)
    u_s = np.round(np.linspace(args.u_s[0], args.u_s[1], int(args.u_s[2])), 6)
    wall = time.perf_counter()
    results, finals = sweep(u_e, u_s, args.duration, args.workers)
    i0 = int(np.argmin(np.abs(u_e - NOMINAL[0])))
    j0 = int(np.argmin(np.abs(u_s - NOMINAL[1])))
    nominal = results[(i0, j0)]
    summary = {'grid': {'u_e': u_e.tolist(), 'u_s': u_s.tolist()},
               'duration_s': args.duration,
               'criteria': {'window_steps': WINDOW, 'max_speed_change': MAX_SPEED_CHANGE,
                            'max_period_change': MAX_PERIOD_CHANGE, 'max_drift': MAX_DRIFT},
               'nominal': nominal, 'stable_points': int(sum(m['stable']
                                                            for m in results.values())),
               'points': len(results)}
    if (i0, j0) in finals:
        jac, runs = jacobian(finals[(i0, j0)], args.step, args.duration)
        half, _ = jacobian(finals[(i0, j0)], args.step / 2, args.duration)
        summary['jacobian'] = {'step': args.step, 'rows': ['V m/s', 'f Hz'],
                               'columns': ['u_e', 'u_s'], 'value': jac.tolist(),
                               'value_half_step': half.tolist(), 'runs': runs,
                               **independence(jac, nominal['speed'],
                                               nominal['step_frequency'])}
    summary['wall_s'] = time.perf_counter() - wall
    write_csv(out / 'gait_map.csv', u_e, u_s, results)
    (out / 'gait_map.json').write_text(json.dumps(summary, indent=1, default=float) + '\n')
    figure(out / 'gait_map.png', u_e, u_s, results)
    print(json.dumps({k: summary[k] for k in ('stable_points', 'points', 'wall_s')}))
    if 'jacobian' in summary:
        print(json.dumps({k: v for k, v in summary['jacobian'].items() if k != 'runs'},
                         indent=1))


if __name__ == '__main__':
    main()
