"""A CPG push-off set that walks over a region of drives, not at scattered points: a
cross-entropy search over the 19 CPG constants of cpg_pushoff_probe.KNOBS whose cost counts
the falls over a small drive grid (u_e 0.475 with u_s 0.85 ... 1.15, and u_e 0.45 / 0.50 at
u_s 1.0), each point walked DURATION s from the stand-in gait (closed loop, Coulomb friction
0.8), and adds, over the points that walk, their period spread and sliding and how far
their speeds fall short of spanning 0.83-1.15 m/s.

    python research/scripts/cpg_pushoff_robust.py SEED GENERATIONS OUT.json [START.json]
        [--wide]

--wide: the 3 x 3 grid u_e 0.45 / 0.475 / 0.50 by u_s 0.85 / 1.00 / 1.15 and (0.475, 1.075),
15 s walks (the second round, from the first round's best).
--gains: also the ankle drive gains (ankle.drive_gain_stance, drive_gain_trailing: u_e moves
the stance and trailing ankle offsets, as in config/cpg.yaml) as knobs, starting at
config/cpg.yaml's 0.424 / -0.168, over u_e 0.40 / 0.475 / 0.55 by u_s 0.85 / 1.00 / 1.15 and
(0.475, 1.075); the cost also asks for step lengths spanning 0.12 m (the third round).

Starts from the 1.00 m/s set (research/notes/orbits.md piece 7) or an earlier run's best.
Two worker processes.  Numbers: orbits.md, piece 8.
"""

import json
import os
from multiprocessing import Pool
from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
os.environ['CPG_BASE'] = 'programs'
import cpg_pushoff_probe as probe  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
GAINS = '--gains' in sys.argv
WIDE = '--wide' in sys.argv or GAINS
GAIN_START = {'ankle.drive_gain_stance': 0.424, 'ankle.drive_gain_trailing': -0.168}
LENGTH_SPAN = 0.12   # m, with --gains
if GAINS:
    sys.argv.remove('--gains')
    probe.add_knobs({'ankle.drive_gain_stance': (0.0, 0.8),
                     'ankle.drive_gain_trailing': (-0.5, 0.0)})
    DRIVES = [(u_e, u_s) for u_e in (0.40, 0.475, 0.55) for u_s in (0.85, 1.0, 1.15)]
    DRIVES.append((0.475, 1.075))
elif WIDE:
    sys.argv.remove('--wide')
    DRIVES = [(u_e, u_s) for u_e in (0.45, 0.475, 0.50) for u_s in (0.85, 1.0, 1.15)]
    DRIVES.append((0.475, 1.075))
else:
    DRIVES = [(0.475, u_s) for u_s in (0.85, 0.925, 1.0, 1.075, 1.15)] + [(0.45, 1.0),
                                                                         (0.50, 1.0)]
SPAN = (0.83, 1.15)
DURATION = 15.0 if WIDE else 12.0
CONSTANTS, LO, HI = probe.constant_box()
vector = probe.with_drive


def evaluate(args):
    z, k = args
    return probe.evaluate((vector(z, DRIVES[k]), 1.0, DURATION))


def cost(records):
    """Falls x 100, plus over the walks: spread / 0.5 ms + slide / 20 ms each, and the span's
    shortfall / 0.02 m/s at either end."""
    walked = [r for r in records if r.get('steps', 0) >= 8 and not r.get('fall')]
    c = 100.0 * (len(records) - len(walked))
    for r in walked:
        c += r['period_spread'] / 5e-4 + r['slide_ms'] / 20.0
    if walked:
        speeds = [r['speed'] for r in walked]
        c += (max(0.0, min(speeds) - SPAN[0]) + max(0.0, SPAN[1] - max(speeds))) / 0.02
        if GAINS:
            lengths = [r['step_length'] for r in walked]
            c += max(0.0, LENGTH_SPAN - (max(lengths) - min(lengths))) / 0.01
    return float(c)


def start():
    """START.json's best, else the 1.00 m/s set's constants (data/pushoff/cpg_pushoff_1.00.json,
    piece 7: the first round's start)."""
    if len(sys.argv) > 4:
        z = json.loads(Path(sys.argv[4]).read_text())['best']
        return np.array(z + [GAIN_START[n] for n in CONSTANTS[len(z):]])
    data = ROOT / 'research' / 'data' / 'pushoff' / 'cpg_pushoff_1.00.json'
    p, _ = probe.params_of(np.array(json.loads(data.read_text())['best']))
    return np.array([GAIN_START[n] if n in GAIN_START else
                     getattr(getattr(p, n.split('.')[0]), n.split('.')[1]) for n in CONSTANTS])


def main():
    seed, generations, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
    mean, sigma = np.clip(start(), LO, HI), 0.04 * (HI - LO)

    def report(g, best, records, costs, seconds):
        walks = ' '.join(f"{r['speed']:.2f}" if not r.get('fall') and r.get('steps', 0) >= 8
                         else 'x' for r in best[2])
        print(f'generation {g}: {seconds:.0f} s, best {best[0]:.1f}: {walks}; '
              f'generation median {np.median(costs):.0f}', flush=True)
        out.write_text(json.dumps({'best': [float(v) for v in best[1]], 'names': CONSTANTS,
                                   'drives': DRIVES, 'records': best[2], 'seed': seed,
                                   'cost': best[0]}, default=str, indent=1) + '\n')

    with Pool(2) as pool:
        score = probe.pooled_score(pool, evaluate, len(DRIVES), cost)
        probe.cross_entropy(score, mean, sigma, LO, HI, generations, 20, 5, seed, report)

if __name__ == '__main__':
    main()
