"""Three steady gaits of the shipped CPG set, one (u_e, u_s) setting each, walked 60 s.

For each setting: walk `--duration` s of sim time (walker_sim and the CPG in one process,
config/cpg.yaml, the drive fixed) from the stand-in gait's orbit state, the only start this
CPG walks from (it does not initiate gait from standing, research/notes/gait_map.md). Then
report the
steps walked, whether any fall or scuff happened, the means of the last 10 steps (speed,
step length, step frequency, V/sqrt(g l) with l = 0.8 m the leg length), the largest
|V(n) - V(n-1)| over them (how close to period-1 the gait has settled), the largest
step-to-step multiplier at the section after the last heel strike (cpg_walker.loop.step_map,
central differences, h = 1e-6) and which of the kicks (every walker rate at that section
scaled by 0.95 and 1.05) fall within 10 s.

    python -m cpg_walker.experiments.three_gaits [--duration 60]
        [--out data/experiments/three_gaits.json]

The settings span the stable part of the gait map (docs/experiments.md §2): the slowest
point that reaches the paper's 0.46 m/s, the nominal one, and the fastest point whose largest
multiplier is below 1 (u_e 0.64, u_s 1.15 walks at 0.709 m/s with a multiplier of 1.016).
"""

import argparse
import json
import math
from pathlib import Path
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[2]   # the checkout

from cpg_controller.params import load_cpg_params  # noqa: E402
from cpg_walker.loop.closed_loop import rebased, run, steady_metrics  # noqa: E402
from cpg_walker.loop.step_map import jacobian, rates_scaled  # noqa: E402

SETTINGS = ((0.48, 0.90), (0.54, 1.00), (0.62, 1.15))
LEG_LENGTH_M = 0.8
G = 9.81
KICKS = (0.95, 1.05)


def measure(drive, duration: float = 60.0, kick_s: float = 10.0) -> dict:
    """Walk one setting and measure its gait, stability and kicks (see the module doc)."""
    wall = time.perf_counter()
    params = load_cpg_params(ROOT / 'config' / 'cpg.yaml')
    result = run(duration, record_every=0, keep_snapshots=True, drive=tuple(drive),
                 cpg_params=params)
    kinds = {kind for _, kind, _ in result.events}
    out = {'u_e': drive[0], 'u_s': drive[1], 'duration_s': duration,
           'walked_s': float(result.final.walker.t), 'fell': result.fell,
           'reason': result.reason, 'scuffs': sum(k == 'scuff' for _, k, _ in result.events),
           'heel_strikes': len(result.strike_time), 'steps': len(result.step_period),
           'falls_or_scuffs': sorted(kinds & {'fall', 'scuff', 'bent_knee_landing'})}
    if result.fell:
        out['wall_s'] = time.perf_counter() - wall
        return out
    steady = steady_metrics(result)
    out.update(speed=steady['speed'], step_length=steady['step_length'],
               step_frequency=steady['step_frequency'],
               froude_speed=steady['speed'] / math.sqrt(G * LEG_LENGTH_M),
               speed_change=steady['speed_change'], period_change=steady['period_change'])
    base = rebased(result.snapshots[-1])
    jac = jacobian(base, h=1e-6, cpg_params=params)
    multipliers = jac['multipliers']
    out.update(largest_multiplier=float(np.abs(multipliers[0])),
               multipliers=[[float(m.real), float(m.imag)] for m in multipliers[:4]],
               map_residual=float(jac['residual']))
    falls = []
    for factor in KICKS:
        if run(kick_s, record_every=0, start=rates_scaled(base, factor),
               cpg_params=params).fell:
            falls.append(factor)
    out.update(kicks=list(KICKS), kick_falls=falls, wall_s=time.perf_counter() - wall)
    return out


def row(r: dict) -> str:
    if r['fell']:
        return f"| {r['u_e']}, {r['u_s']} | fell at {r['walked_s']:.2f} s: {r['reason']} |"
    kicks = 'all survived' if not r['kick_falls'] else f"fell: {r['kick_falls']}"
    return (f"| {r['u_e']:.2f}, {r['u_s']:.2f} | {r['steps']} | {r['speed']:.4f} | "
            f"{r['step_length']:.3f} | {r['step_frequency']:.3f} | {r['froude_speed']:.3f} | "
            f"{r['speed_change'] * 1e3:.2f} | {r['largest_multiplier']:.3f} | {kicks} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=60.0, help='s of sim time per setting')
    ap.add_argument('--out', type=Path, default=ROOT / 'data/experiments/three_gaits.json')
    args = ap.parse_args()
    results = [measure(drive, args.duration) for drive in SETTINGS]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=1) + '\n')
    print('| u_e, u_s | steps | V (m/s) | L (m) | f (Hz) | V/sqrt(g l) | max dV (mm/s) '
          '| largest multiplier | kicks x0.95, x1.05 |')
    print('| --- | --- | --- | --- | --- | --- | --- | --- | --- |')
    for r in results:
        print(row(r))
    print(f'written to {args.out}')


if __name__ == '__main__':
    main()
