"""Gait map of the closed loop over the drive (u_e, u_s): speed, step length, step frequency.

Each grid point walks `--duration` s of sim time at a fixed drive. Points are visited in
rings of grid distance from the nominal drive; each starts from the final state of an
already stable neighbour (continuation, the neighbour nearest in drive), and from the
stand-in orbit state when it has none or when the neighbour's state falls. A point is
stable when the walker did not fall and, over the last 10 steps, speed changed by less
than 0.02 m/s and step period by less than 0.02 s from step to step, and the mean speed
of the last 5 steps is within 0.01 m/s of the 5 before. Then the Jacobian of (V, f) with
respect to (u_e, u_s) at the nominal drive by central differences.

    python -m cpg_walker.experiments.gait_map [--workers 1] [--duration 40]
        [--out research/data/gait_map]

The continuation makes the points depend on each other; `cpg-walker sweep gait-map`
(cpg_walker.sweeps, docs/sweeps.md) walks each point on its own, on Dask, resumably.

Writes gait_map.csv, gait_map.json and gait_map.png into --out.
"""

import argparse
import csv
import json
import multiprocessing
from pathlib import Path
import time

import numpy as np


from cpg_walker.loop.closed_loop import rebased, run, steady_metrics  # noqa: E402
from cpg_walker.sweeps.gait_map import judge  # noqa: E402 (the criteria, shared)
from cpg_walker.sweeps.gait_map import MAX_DRIFT, MAX_PERIOD_CHANGE  # noqa: E402
from cpg_walker.sweeps.gait_map import MAX_SPEED_CHANGE, WINDOW  # noqa: E402
from cpg_walker.sweeps.store import git_state  # noqa: E402

NOMINAL = (0.5, 1.0)
FIELDS = ('u_e', 'u_s', 'start', 'fell', 'reason', 'sim_time', 'steps', 'speed',
          'step_length', 'step_period', 'step_frequency', 'speed_change', 'period_change',
          'drift', 'stable', 'retry')


def walk_point(task):
    """Walk one grid point; task = (u_e, u_s, start LoopState or None, duration s).

    Returns:
        (metrics of the run that counts, its final LoopState or None if it fell). When the
        neighbour's state falls the point is walked again from the orbit state; if that
        falls too the continuation attempt is reported and the retry noted.
    """
    u_e, u_s, start, duration = task
    tries = [('neighbour', start), ('orbit', None)] if start is not None else [
        ('orbit', None)]
    attempts = []
    for label, state in tries:
        loop_start = rebased(state, drive=(u_e, u_s)) if state is not None else None
        result = run(duration, record_every=0, start=loop_start, drive=(u_e, u_s))
        m = judge(result)
        m.update(u_e=u_e, u_s=u_s, start=label, retry='')
        attempts.append((m, None if result.fell else result.final))
        if not result.fell:
            break
    m, final = attempts[-1] if not attempts[-1][0]['fell'] else attempts[0]
    if len(attempts) == 2:
        other = attempts[1][0] if m is attempts[0][0] else attempts[0][0]
        m['retry'] = (f"{other['start']}: " + (f"fell at {other['sim_time']:.2f} s, "
                                               f"{other['reason']}" if other['fell']
                                               else 'walked'))
    return m, final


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
            # Prefer a stable neighbour, then one that at least kept walking.
            near = [(not results[(a, b)]['stable'],
                     abs(u_e[a] - u_e[i]) + abs(u_s[b] - u_s[j]), (a, b))
                    for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1))
                    if (a, b) in finals]
            start = finals[min(near)[2]] if near else None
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
    """d(V, f, L)/d(u_e, u_s) at NOMINAL by central differences of steady means.

    Returns:
        (3 x 2 array [[dV/du_e, dV/du_s], [df/du_e, df/du_s], [dL/du_e, dL/du_s]] in
        m/s, Hz and m per unit drive, the four runs' metrics).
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
            pair.append(np.array([m['speed'], m['step_frequency'], m['step_length']]))
        cols.append((pair[0] - pair[1]) / (2.0 * h))
    return np.column_stack(cols), runs


def _pair_measures(jac, scale):
    """Condition numbers and column angles of a 2 x 2 Jacobian, raw and as elasticities."""
    rel = jac / np.asarray(scale)[:, None] * np.array(NOMINAL)

    def angle(a, b):
        return float(np.degrees(np.arccos(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))))

    return {'value': jac.tolist(), 'elasticities': rel.tolist(),
            'condition_number': float(np.linalg.cond(jac)),
            'condition_number_relative': float(np.linalg.cond(rel)),
            'angle_between_input_effects_deg': angle(jac[:, 0], jac[:, 1]),
            'angle_between_input_effects_relative_deg': angle(rel[:, 0], rel[:, 1]),
            'angle_between_gradients_deg': angle(jac[0], jac[1])}


def independence(jac, nominal):
    """How separately u_e and u_s act on (V, f) and on (L, f) at the nominal gait.

    Elasticities (d ln y / d ln u) take the nominal gait's V, f, L, so that neither units
    nor scales decide the answer. The angle between input effects is that between the
    columns (what u_e and what u_s do to the outputs): 90 degrees is fully independent.
    """
    v, f, length = nominal['speed'], nominal['step_frequency'], nominal['step_length']
    return {'speed_frequency': _pair_measures(jac[:2], (v, f)),
            'length_frequency': _pair_measures(jac[[2, 1]], (length, f))}


def write_csv(path, u_e, u_s, results):
    with open(path, 'w', newline='') as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        for i in range(len(u_e)):
            for j in range(len(u_s)):
                m = results[(i, j)]
                writer.writerow({k: (f'{m[k]:.6g}' if isinstance(m[k], float) else m[k])
                                 for k in FIELDS})


def read_csv(path):
    """(u_e, u_s, results) back from a gait_map.csv."""
    with open(path, newline='') as f:
        rows = list(csv.DictReader(f))
    u_e = np.array(sorted({float(r['u_e']) for r in rows}))
    u_s = np.array(sorted({float(r['u_s']) for r in rows}))
    results = {}
    for r in rows:
        m = {k: (v == 'True' if v in ('True', 'False') else v) for k, v in r.items()}
        for k in ('speed', 'step_length', 'step_frequency'):
            m[k] = float(r[k])
        key = (int(np.argmin(np.abs(u_e - float(r['u_e'])))),
               int(np.argmin(np.abs(u_s - float(r['u_s'])))))
        results[key] = m
    return u_e, u_s, results


def outline(ax, stable, u_e, u_s):
    """Draw the cell edges between stable and other grid points (stable[j, i])."""
    de, ds = (u_e[1] - u_e[0]) / 2, (u_s[1] - u_s[0]) / 2
    rows, cols = stable.shape
    inside = lambda j, i: 0 <= j < rows and 0 <= i < cols and stable[j, i]  # noqa: E731
    for j in range(rows):
        for i in range(cols):
            if not stable[j, i]:
                continue
            x, y = u_e[i], u_s[j]
            for dj, di, xs, ys in ((0, -1, (x - de, x - de), (y - ds, y + ds)),
                                   (0, 1, (x + de, x + de), (y - ds, y + ds)),
                                   (-1, 0, (x - de, x + de), (y - ds, y - ds)),
                                   (1, 0, (x - de, x + de), (y + ds, y + ds))):
                if not inside(j + dj, i + di):
                    ax.plot(xs, ys, 'k-', lw=1.5)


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
        outline(ax, stable, u_e, u_s)
        ax.plot(*NOMINAL, 'w*', ms=10)
        ax.set(title=titles[key], xlabel='u_e (-)', ylabel='u_s (-)')
    fig.suptitle('closed-loop gait map: black line = edge of the stable region, '
                 'x = fell, + = walks but unsteady, * = nominal drive')
    fig.savefig(path, dpi=90)


def provenance():
    """The commit the numbers come from, and whether the cores differ from it."""
    commit, changed = git_state(('walker_sim', 'cpg_controller', 'gait_supervisor',
                                 'cpg_walker/loop/closed_loop.py', 'cpg_walker/loop/step_map.py',
                                 'config'))
    return {'commit': commit, 'uncommitted_core_changes': changed}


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
    ap.add_argument('--out', default='research/data/gait_map')
    ap.add_argument('--plot-only', action='store_true',
                    help='redraw gait_map.png from the gait_map.csv in --out')
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.plot_only:
        figure(out / 'gait_map.png', *read_csv(out / 'gait_map.csv'))
        return
    u_e = np.round(np.linspace(args.u_e[0], args.u_e[1], int(args.u_e[2])), 6)
    u_s = np.round(np.linspace(args.u_s[0], args.u_s[1], int(args.u_s[2])), 6)
    prov = provenance()  # the code as imported, before the long run
    wall = time.perf_counter()
    results, finals = sweep(u_e, u_s, args.duration, args.workers)
    i0 = int(np.argmin(np.abs(u_e - NOMINAL[0])))
    j0 = int(np.argmin(np.abs(u_s - NOMINAL[1])))
    nominal = results[(i0, j0)]
    summary = {'provenance': prov,
               'grid': {'u_e': u_e.tolist(), 'u_s': u_s.tolist()},
               'duration_s': args.duration,
               'criteria': {'window_steps': WINDOW, 'max_speed_change': MAX_SPEED_CHANGE,
                            'max_period_change': MAX_PERIOD_CHANGE, 'max_drift': MAX_DRIFT},
               'nominal': nominal, 'stable_points': int(sum(m['stable']
                                                            for m in results.values())),
               'points': len(results)}
    if nominal['stable']:  # a Jacobian needs a steady gait to difference
        jac, runs = jacobian(finals[(i0, j0)], args.step, args.duration)
        half, _ = jacobian(finals[(i0, j0)], args.step / 2, args.duration)
        summary['jacobian'] = {'step': args.step, 'rows': ['V m/s', 'f Hz', 'L m'],
                               'columns': ['u_e', 'u_s'], 'value': jac.tolist(),
                               'value_half_step': half.tolist(), 'runs': runs}
        if np.all(np.isfinite(jac)):
            summary['jacobian'].update(independence(jac, nominal))
        else:  # a differenced run fell: no measures, but keep the map
            summary['jacobian']['note'] = 'a run behind a difference fell (NaN entries)'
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
