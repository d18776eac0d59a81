"""One CPG push-off set for three speeds: a cross-entropy search over the 19 CPG constants
of cpg_pushoff_probe.KNOBS, one u_e and one u_s per target speed, each candidate walked
DURATION s at each of its three drives (closed loop, Coulomb friction 0.8, from the stand-in
gait) and scored as the push-off search scores a walk (cpg_walker.sweeps.pushoff.score)
against that drive's target; a candidate's cost is the sum of the three.

    python research/scripts/cpg_pushoff_one_set.py SEED GENERATIONS OUT.json [START.json]

Starts from the 1.00 m/s set (research/data/pushoff/cpg_pushoff_1.00.json) at u_e 0.475 and
u_s 0.85 / 1.00 / 1.20 (the drive map's column, research/notes/orbits.md piece 8), or from
an earlier run's best.  Two worker processes.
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

DATA = Path(__file__).resolve().parents[1] / 'data' / 'pushoff'
TARGETS = (0.83, 1.00, 1.15)
DURATION = 15.0
CONSTANTS = [n for n in probe.NAMES if not n.startswith('drive.')]
NAMES = CONSTANTS + ['drive.u_e'] + [f'drive.u_s@{v:.2f}' for v in TARGETS]
LO = np.array([probe.KNOBS[n][0] for n in CONSTANTS] + [0.3] + [0.7] * len(TARGETS))
HI = np.array([probe.KNOBS[n][1] for n in CONSTANTS] + [0.7] + [1.5] * len(TARGETS))


def probe_vector(z, k):
    """The probe's vector (its NAMES' order) of candidate z at its k-th drive."""
    values = dict(zip(CONSTANTS, z[:len(CONSTANTS)]))
    values['drive.u_e'], values['drive.u_s'] = z[len(CONSTANTS)], z[len(CONSTANTS) + 1 + k]
    return np.array([values[n] for n in probe.NAMES])


def evaluate(args):
    z, k = args
    return probe.evaluate((probe_vector(z, k), TARGETS[k], DURATION))


def start():
    if len(sys.argv) > 4:
        return np.array(json.loads(Path(sys.argv[4]).read_text())['best'])
    x = json.loads((DATA / 'cpg_pushoff_1.00.json').read_text())['best']
    constants = [x[probe.NAMES.index(n)] for n in CONSTANTS]
    return np.array(constants + [0.475, 0.85, 1.00, 1.20])


def main():
    seed, generations, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
    mean, sigma = np.clip(start(), LO, HI), 0.04 * (HI - LO)

    def report(g, best, records, costs, seconds):
        feasible = sum(all(r.get('feasible') for r in rs) for rs in records)
        walks = '; '.join(f"{r.get('speed', float('nan')):.3f} m/s "
                          f"{1e3 * r.get('period_spread', float('nan')):.1f} ms "
                          f"{r.get('fall') or 'ok'}" for r in best[2])
        print(f'generation {g}: {seconds:.0f} s, {feasible} feasible, best '
              f'{best[0]:.1f}: {walks}', flush=True)
        out.write_text(json.dumps({'best': [float(v) for v in best[1]], 'names': NAMES,
                                   'records': best[2], 'targets': TARGETS, 'seed': seed,
                                   'cost': best[0]}, default=str, indent=1) + '\n')

    with Pool(2) as pool:
        score = probe.pooled_score(pool, evaluate, len(TARGETS),
                                   lambda rs: sum(r['cost'] for r in rs))
        probe.cross_entropy(score, mean, sigma, LO, HI, generations, 24, 6, seed, report)

if __name__ == '__main__':
    main()
