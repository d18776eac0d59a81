"""The paper's steady speeds as limit cycles of the closed loop: walked long, then disturbed.

For each gait of GAITS (a configuration of cpg_walker.experiments.settings, a fixed drive
(u_e, u_s) and the paper's speed it stands for), in one process (walker_sim and the CPG,
the configuration's cpg.yaml and walker.yaml):

1. Walk `duration` s (120) from the stand-in gait's orbit state at the drive, as the gait
   map's 'orbit' start. The means of the last 10 steps: speed, step length, step
   frequency, V / sqrt(g l) (l = 0.8 m, the leg), and how much they still change.
2. At the section after the last heel strike (the base), in `kick_s` s walks (30) from it:
   - every walker rate scaled by 0.95 and by 1.05;
   - a horizontal push of -5 and +5 N s at the upper body's centre of mass, PUSH_AFTER_S
     after the heel strike (cpg_walker.sweeps.basin.push_walker);
   - a 1 cm step-down, its edge STEP_EDGE_M before where the next heel strikes on level
     ground (the foot swinging over it);
   survived: no fall.
3. The largest step-to-step multiplier's size, from how a kick of every rate by 1e-4
   dies away over 20 steps (cpg_walker.loop.step_map.kick_decay). It asks nothing of the
   step map's smoothness; where the map is smooth it agrees with the largest multiplier of
   the map's Jacobian by central differences (step_map.jacobian, used by three_gaits.py;
   test/cpg_walker/test_limit_cycles.py).
4. The 120 s walk again with two RK4 steps per control period: the change of the speed.

    python -m cpg_walker.experiments.limit_cycles [--configs pushoff ...] [--duration 120]
        [--out data/experiments/limit_cycles.json]

Prints a markdown table (docs/experiments.md, "The gaits as limit cycles").
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
from pathlib import Path
import time

import numpy as np

from cpg_walker.experiments.settings import CONFIGURATIONS, OUT

LEG_LENGTH_M, G = 0.8, 9.81
RATE_KICKS = (0.95, 1.05)
PUSHES_NS = (-5.0, 5.0)            # N s at the upper body, forward positive
PUSH_AFTER_S = 0.2                 # s after the base's heel strike
STEP_DOWN_M, STEP_EDGE_M = 0.01, 0.10
WINDOW = 10                        # steps of the steady means
#: (configuration, u_e, u_s, the paper's speed it stands for, m/s). The drives are robust
#: points of each configuration's gait map near the paper's speeds
#: (data/experiments/gait_map/ and gait_map_pushoff/, docs/experiments.md §2 and §7); the
#: push-off set's slowest steady gait is 0.87 m/s, and its row for 0.83 m/s is that gait.
GAITS = (('', 0.48, 0.90, 0.46),
         ('pushoff', 0.48, 0.875, 0.83),
         ('pushoff', 0.50, 0.9875, 1.0),
         ('pushoff', 0.54, 1.1375, 1.15))


def _loop_args(name: str) -> dict:
    """ClosedLoop's parameter arguments of a configuration ('' = config/)."""
    config = CONFIGURATIONS[name]
    walker, sim = config.walker_params()
    return dict(cpg_params=config.cpg_params(), walker_params=walker, sim=sim)


def _pushed(base, impulse: float, loop_args: dict):
    """The loop state PUSH_AFTER_S after the base with the push applied."""
    from cpg_walker.loop.closed_loop import ClosedLoop
    from cpg_walker.sweeps.basin import push_walker
    loop = ClosedLoop(start=base, **loop_args)
    while loop.walker.t < base.walker.t + PUSH_AFTER_S:
        if loop.step().fallen:
            return None
    push_walker(loop.walker, impulse)
    return loop.snapshot()


def _survives(start, duration: float, loop_args: dict) -> bool:
    from cpg_walker.loop.closed_loop import run
    return start is not None and not run(duration, record_every=0, start=start,
                                         **loop_args).fell


def measure(name: str, u_e: float, u_s: float, duration: float = 120.0,
            kick_s: float = 30.0) -> dict:
    """One gait of GAITS walked, disturbed and checked (the module's doc)."""
    from cpg_walker.loop.closed_loop import run, steady_metrics
    from cpg_walker.loop.step_map import kick_decay, rates_scaled, settled
    wall = time.perf_counter()
    args = _loop_args(name)
    result, base = settled(duration, (u_e, u_s), **args)
    out = {'configuration': name or 'default', 'u_e': u_e, 'u_s': u_s,
           'duration_s': duration, 'walked_s': float(result.final.walker.t),
           'fell': result.fell, 'reason': result.reason, 'steps': len(result.step_period)}
    if result.fell or len(result.step_period) < WINDOW + 1:
        return dict(out, wall_s=time.perf_counter() - wall)
    steady = steady_metrics(result, WINDOW)
    out.update({k: steady[k] for k in ('speed', 'step_length', 'step_frequency',
                                       'speed_change', 'period_change')})
    out['froude_speed'] = steady['speed'] / math.sqrt(G * LEG_LENGTH_M)
    params = args['walker_params']

    decay = kick_decay(base, **args)
    out.update(multiplier_estimate=decay['estimate'], kick_differences=decay['differences'])

    survived = {}
    for factor in RATE_KICKS:
        survived[f'rates x{factor:g}'] = _survives(rates_scaled(base, factor, params), kick_s,
                                                   args)
    for impulse in PUSHES_NS:
        survived[f'push {impulse:+g} N s'] = _survives(_pushed(base, impulse, args), kick_s,
                                                       args)
    plain = run(5.0, record_every=0, start=base, **args)
    edge = float(plain.strike_heel_x[0]) - STEP_EDGE_M if len(plain.strike_heel_x) else 0.0
    lower = dict(args, walker_params=dataclasses.replace(params, step_x=edge,
                                                         step_height=STEP_DOWN_M))
    down = run(kick_s, record_every=0, start=base, **lower)
    survived[f'step-down {100 * STEP_DOWN_M:g} cm'] = not down.fell
    # Where the step-down walk's heels struck, against the edge (m along the ground).
    out.update(step_edge_m=edge, step_down_strikes_past_edge=int(np.sum(
        down.strike_heel_x > edge)))
    out['survived'] = survived

    sim2 = dataclasses.replace(args['sim'], substeps=2 * args['sim'].substeps)
    other = run(duration, record_every=0, drive=(u_e, u_s), **dict(args, sim=sim2))
    out['substeps_2_speed'] = (math.nan if other.fell
                               else steady_metrics(other, WINDOW)['speed'])
    out['wall_s'] = time.perf_counter() - wall
    return out


def row(paper: float, r: dict) -> str:
    head = f"| {paper:.2f} | {r['configuration']} | {r['u_e']:.3f}, {r['u_s']:.4g} |"
    if r['fell'] or 'speed' not in r:
        return f"{head} fell at {r['walked_s']:.2f} s: {r['reason']} |"
    falls = [k for k, ok in r['survived'].items() if not ok]
    within = abs(r['speed'] - paper) <= 0.02 * paper
    return (f"{head} {r['speed']:.3f}{'' if within else ' (not ±2 %)'} | "
            f"{r['froude_speed']:.3f} | {r['step_length']:.3f} | {r['step_frequency']:.3f} | "
            f"{r['speed_change'] * 1e3:.2f} | {r['multiplier_estimate']:.2f} | "
            f"{'all' if not falls else 'falls: ' + ', '.join(falls)} | "
            f"{abs(r['substeps_2_speed'] - r['speed']) * 1e3:.3f} |")


HEADER = ('| paper V (m/s) | configuration | u_e, u_s | V (m/s) | V/sqrt(g l) | L (m) | f (Hz) '
          '| max dV (mm/s) | multiplier (kick decay) | survived: rates ×0.95/×1.05, push ±5 N s, '
          '1 cm step-down | dV, 2 RK4 steps (mm/s) |\n'
          '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |')


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--configs', nargs='*', default=None,
                    help="configurations to measure ('default', 'pushoff'; all of GAITS)")
    ap.add_argument('--duration', type=float, default=120.0, help='sim s of the long walk')
    ap.add_argument('--out', type=Path, default=OUT / 'limit_cycles.json')
    args = ap.parse_args(argv)
    wanted = None if args.configs is None else {'' if c == 'default' else c
                                                for c in args.configs}
    unknown = (wanted or set()) - set(CONFIGURATIONS)
    if unknown:
        ap.error(f'unknown configurations: {sorted(unknown)}')
    gaits = [g for g in GAITS if wanted is None or g[0] in wanted]
    results = []
    print(HEADER)
    for name, u_e, u_s, paper in gaits:
        r = dict(measure(name, u_e, u_s, args.duration), paper_speed=paper)
        results.append(r)
        print(row(paper, r), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=1) + '\n')
    print(f'written to {args.out}')


if __name__ == '__main__':
    main()
