"""How far the drive alone moves each CPG push-off set: a grid over (u_e, u_s) per set.

Each point: the closed loop (walker + CPG, Coulomb friction 0.8) walks WARM_S s from the
stand-in gait at the set's own drive, moves the drive linearly to the point's over RAMP_S s,
then walks MEASURE_S s; the last 20 steps give speed, step length, period, period spread,
push-off share (steps whose stance heel is up >= 20 ms before the heel strike) and sliding.
The three sets are those of cpg_pushoff_gaits.cpg_sets (research/notes/orbits.md, piece 7).

    python research/scripts/cpg_pushoff_drive_map.py [--sets NAME ...] [--u-e FIRST LAST N]
        [--u-s FIRST LAST N] [--ramp S] [--out OUT.json]

NAME: a key of cpg_sets ('1.15', '1.00', '0.85'); default all three, on the coarse grid below.

Two worker processes; about 2 s of wall time per point.  Numbers: research/notes/orbits.md,
piece 8.
"""

import json
from multiprocessing import Pool
from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

DATA = Path(__file__).resolve().parents[1] / 'data' / 'pushoff'
WARM_S, RAMP_S, MEASURE_S = 8.0, 4.0, 20.0
U_E = (0.35, 0.40, 0.45, 0.50, 0.55, 0.60, 0.65, 0.70)
U_S = (0.80, 0.90, 1.00, 1.10, 1.20, 1.30)

LEAD_S = 0.020


def walk_point(args):
    """One point's record (a failure to build or step is a fall with its reason)."""
    name, drive, ramp_s = args
    from cpg_pushoff_gaits import cpg_sets
    from cpg_walker.loop.closed_loop import ClosedLoop
    from walker_sim import pushoff_gaits as pg
    cpg, own = cpg_sets()[name]
    rec = {'set': name, 'u_e': drive[0], 'u_s': drive[1]}
    events, fall = [], None
    try:
        loop = ClosedLoop(start=pg.start_state(), drive=own, cpg_params=cpg,
                          walker_params=pg.walker_params())
        dt = loop.sim.control_period
        for k in range(int(round((WARM_S + ramp_s + MEASURE_S) / dt))):
            t = k * dt
            if WARM_S <= t <= WARM_S + ramp_s:
                a = (t - WARM_S) / ramp_s
                loop.drive = tuple(float(o + a * (d - o)) for o, d in zip(own, drive))
            result = loop.step()
            if t >= WARM_S + ramp_s:
                events.extend(result.events)
            if loop.walker.fallen:
                fall = loop.walker.fallen
                break
    except Exception as err:  # noqa: BLE001 - a core's refusal ends the walk
        fall = f'{type(err).__name__}: {err}'
    steps = pg.steps_of(events)[1:]
    last = steps[-20:]
    rec['fall'] = fall
    rec['steps'] = len(steps)
    if len(last) >= 10:
        rec.update(
            speed=float(sum(s.length for s in last) / sum(s.period for s in last)),
            step_length=float(np.mean([s.length for s in last])),
            period=float(np.mean([s.period for s in last])),
            period_spread=float(np.ptp([s.period for s in last])),
            pushoff_share=float(np.mean([s.heel_off_lead >= LEAD_S for s in last])),
            slide_ms=float(1e3 * np.mean([s.slide_time for s in last])))
    return rec


def main():
    import argparse
    from cpg_pushoff_gaits import cpg_sets
    p = argparse.ArgumentParser()
    p.add_argument('--sets', nargs='+', default=None)
    p.add_argument('--u-e', nargs=3, type=float, default=None)
    p.add_argument('--u-s', nargs=3, type=float, default=None)
    p.add_argument('--ramp', type=float, default=RAMP_S, help='s from own drive to the point')
    p.add_argument('--out', type=Path, default=DATA / 'cpg_pushoff_drive_map.json')
    args = p.parse_args()
    names = [n for n in cpg_sets() if args.sets is None or n.split()[1] in args.sets]
    grid = [d if g is None else np.round(np.linspace(g[0], g[1], int(g[2])), 4).tolist()
            for g, d in ((args.u_e, U_E), (args.u_s, U_S))]
    points = [(name, (u_e, u_s), args.ramp)
              for name in names for u_e in grid[0] for u_s in grid[1]]
    out = args.out
    with Pool(2) as pool:
        records = pool.map(walk_point, points, chunksize=1)
    out.write_text(json.dumps(records, indent=1) + '\n')
    for name in names:
        rows = [r for r in records if r['set'] == name]
        walked = [r for r in rows if not r['fall'] and 'speed' in r]
        print(f'{name}: {len(walked)} of {len(rows)} points walk')
        for r in walked:
            print(f"  u_e {r['u_e']:.2f} u_s {r['u_s']:.2f}: {r['speed']:.3f} m/s, "
                  f"{r['step_length']:.3f} m, {1 / r['period']:.3f} Hz, spread "
                  f"{1e3 * r['period_spread']:.1f} ms, push-off {r['pushoff_share']:.2f}, "
                  f"slide {r['slide_ms']:.0f} ms")


if __name__ == '__main__':
    main()
