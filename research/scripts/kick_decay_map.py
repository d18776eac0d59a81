"""The kick-decay multiplier (cpg_walker.loop.step_map.kick_decay) over a grid of drives.

Each drive: `--settle` s from the stand-in orbit state at the drive (the gait map's
'orbit' start), then kick_decay at the section after the last heel strike. Prints one line
per drive and writes a JSON list.

    python research/scripts/kick_decay_map.py OUT.json [--cpg config/pushoff/cpg.yaml]
        [--walker config/pushoff/walker.yaml] [--u-e 0.44 0.50 4] [--u-s 0.85 1.2 8]
        [--settle 60] [--set group.field=value,...] [--workers 2]
"""

import argparse
import json
from multiprocessing import Pool
from pathlib import Path
import sys

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))


def point(job):
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import steady_metrics
    from cpg_walker.loop.step_map import kick_decay, settled
    from walker_sim.params import load_walker_config
    cpg_path, walker_path, overrides, settle, (u_e, u_s) = job
    walker, sim = load_walker_config(walker_path)
    args = dict(cpg_params=load_cpg_params(cpg_path).with_values(**overrides),
                walker_params=walker, sim=sim)
    out = {'u_e': u_e, 'u_s': u_s}
    walk, base = settled(settle, (u_e, u_s), **args)
    if base is None or len(walk.step_period) < 11:
        return dict(out, fell=walk.reason or 'too few steps')
    m = steady_metrics(walk, 10)
    out.update(fell='', speed=m['speed'], step_length=m['step_length'],
               step_frequency=m['step_frequency'], speed_change=m['speed_change'])
    decay = kick_decay(base, **args)
    return dict(out, estimate=decay['estimate'], decay_fell=decay['fell'],
                differences=decay['differences'])


def main():
    from robustness import parse_overrides
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('out', type=Path)
    ap.add_argument('--cpg', type=Path, default=ROOT / 'config/pushoff/cpg.yaml')
    ap.add_argument('--walker', type=Path, default=ROOT / 'config/pushoff/walker.yaml')
    ap.add_argument('--u-e', nargs=3, type=float, default=(0.44, 0.50, 4))
    ap.add_argument('--u-s', nargs=3, type=float, default=(0.85, 1.2, 8))
    ap.add_argument('--settle', type=float, default=60.0)
    ap.add_argument('--set', nargs='*', default=[])
    ap.add_argument('--workers', type=int, default=2)
    a = ap.parse_args()
    overrides = parse_overrides(a.set)
    grid = [(round(float(e), 6), round(float(s), 6))
            for e in np.linspace(a.u_e[0], a.u_e[1], int(a.u_e[2]))
            for s in np.linspace(a.u_s[0], a.u_s[1], int(a.u_s[2]))]
    jobs = [(a.cpg, a.walker, overrides, a.settle, d) for d in grid]
    with Pool(a.workers) as pool:
        rows = []
        for r in pool.imap(point, jobs):
            rows.append(r)
            if r['fell']:
                print(f"{r['u_e']:.3f} {r['u_s']:.4f} fell: {r['fell']}", flush=True)
            else:
                print(f"{r['u_e']:.3f} {r['u_s']:.4f} V {r['speed']:.3f} "
                      f"dV {1e3 * r['speed_change']:.2f} mm/s decay {r['estimate']:.2f}",
                      flush=True)
    a.out.write_text(json.dumps(rows, indent=1) + '\n')
    walking = [r for r in rows if not r['fell']]
    good = [r for r in walking if r['estimate'] < 0.9]
    print(f'{len(walking)} of {len(rows)} walk; {len(good)} with a decay below 0.9')


if __name__ == '__main__':
    main()
