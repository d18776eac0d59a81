"""A cross-entropy search for a push-off set whose gaits are contracting limit cycles.

The shipped push-off set walks 0.81-1.09 m/s and survives the kicks, pushes and the 1 cm
step-down of cpg_walker/experiments/limit_cycles.py, but below u_s 1.05 a kick of 1e-4
does not die away (cpg_walker.loop.step_map.kick_decay: 0.9-1.2 per step;
research/data/pushoff/kick_decay_map_shipped.json). A one-at-a-time probe
(research/notes/orbits.md, piece 13) found the stance ankle's stiffness and offset and the
hip's stiffness moving it. This searches KNOBS over DRIVES, each walked SECONDS from the
'orbit' start (swing_ankle_probe.walk: the human comparison) and then kicked at the next
section (kick_decay over DECAY_STEPS steps).

Cost per drive (the mean over the drives is minimised):
- a fall: 3 + the fraction of the walk not made;
- DECAY_WEIGHT x max(0, estimate - DECAY_GOAL) (a kicked walk that falls: 1);
- unsteady (the speed's spread over the last ten steps above 0.01 m/s): that spread /
  0.05, at most 1;
- LENGTH_WEIGHT per metre by which the mean step falls short of LENGTH_GOAL;
- the human-likeness goals as hinges (swing_ankle_probe.human_cost).

    python research/scripts/contraction_search.py SEED GENERATIONS OUT.json
        [--wide | --span | --slow] [--from EARLIER.json]
    python research/scripts/swing_ankle_search.py --write OUT.json [--out PATH]

(the second writes config/pushoff/cpg.yaml from OUT.json's best settings.) Two worker
processes.
"""

from __future__ import annotations

import json
from multiprocessing import Pool
from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cross_entropy  # noqa: E402
import swing_ankle_probe as probe  # noqa: E402

KNOBS = {   # name: (low, high, start = the shipped set)
    'ankle.stiffness_stance': (140.0, 260.0, 226.45781360956846),
    'ankle.offset_stance': (-0.02, 0.08, 0.02797698007613638),
    'hip.stiffness': (120.0, 200.0, 172.2522564343088),
    'ankle.push_off_offset': (-0.15, 0.0, -0.07305751089334052),
    'hip.rate_to_equilibrium': (0.005, 0.03, 0.01516127910292199),
    'ankle.stiffness_trailing': (180.0, 280.0, 220.0359374092119),
}
DRIVES = [(0.45, 0.85), (0.47, 0.9), (0.46, 0.95), (0.48, 1.0), (0.47, 1.05), (0.5, 1.1)]
SECONDS, DECAY_STEPS = 20.0, 12
#: --wide: the second round, with both ends of the region and longer walks (the first
#: round's best walks 30 s at u_s 1.1-1.3 but scuffs there within 60 s).
WIDE_DRIVES = [(0.46, 0.8)] + DRIVES + [(0.49, 1.2)]
WIDE_SECONDS, WIDE_DECAY_STEPS = 30.0, 16
#: --span: the third round, from the slowest drives (where the second round's best limps)
#: to u_e 0.55-0.56, where it walks 1.15 m/s.
SPAN_DRIVES = [(0.45, 0.82), (0.46, 0.86), (0.47, 0.9), (0.46, 0.95), (0.48, 1.0),
               (0.5, 1.1), (0.55, 1.2), (0.56, 1.28)]
DECAY_GOAL, DECAY_WEIGHT = 0.8, 3.0
LENGTH_GOAL, LENGTH_WEIGHT = 0.70, 5.0
#: --slow: the fourth round, for the slow end (the second round's best limps below u_s
#: 0.875): slow drives, four more knobs, and SLOW_CAP_WEIGHT per m/s by which the walk at
#: the slowest drive is faster than SLOW_CAP (0.83 m/s must be reachable).
SLOW_DRIVES = [(0.46, 0.8), (0.45, 0.83), (0.47, 0.86), (0.46, 0.9), (0.48, 1.0), (0.52, 1.15)]
SLOW_KNOBS = {
    'hip.output_gain': (1.2, 1.5, 1.3572208934547412),
    'hip.reset_phase': (0.1, 0.35, 0.2196939268624915),
    'knee.flexion_drive': (0.6, 0.85, 0.7290843972217275),
    'ankle.offset_trailing': (-0.2, -0.06, -0.13062879141313696),
}
SLOW_CAP, SLOW_CAP_WEIGHT = 0.84, 0.0
POPULATION, ELITE = 12, 4


def settings(x):
    return [f'{k}={float(v)!r}' for k, v in zip(KNOBS, x)]


def judge(x, drive):
    """One drive's cost and its numbers."""
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.step_map import kick_decay, StepMapError
    from walker_sim.params import load_walker_config
    cpg = probe.overridden(load_cpg_params(probe.CONFIG / 'cpg.yaml'), settings(x))
    walker, sim = load_walker_config(probe.CONFIG / 'walker.yaml')
    section = []
    cmp, fell, speed, length, spread, reached = probe.walk(cpg, walker, sim, drive, SECONDS,
                                                          detail=True, section=section)
    if cmp is None or not section:
        return 3.0 + (1.0 - reached / SECONDS), dict(fell=fell or 'no section', t=reached)
    try:
        decay = kick_decay(section[0], steps=DECAY_STEPS, cpg_params=cpg,
                           walker_params=walker, sim=sim)['estimate']
    except StepMapError:
        decay = float('nan')
    decay_cost = 1.0 if not np.isfinite(decay) else max(0.0, decay - DECAY_GOAL)
    cost = (DECAY_WEIGHT * decay_cost + min(1.0, spread / 0.05) * (spread > 0.01)
            + LENGTH_WEIGHT * max(0.0, LENGTH_GOAL - length) + probe.human_cost(cmp))
    if drive == min(DRIVES, key=lambda d: d[1]):
        cost += SLOW_CAP_WEIGHT * max(0.0, speed - SLOW_CAP)
    return cost, dict(speed=speed, length=length, spread=spread, decay=decay,
                      **{f'{j}_r': c['pearson_r'] for j, c in cmp.items()},
                      **{f'{j}_rom': c['rom_model_deg'] for j, c in cmp.items()})


def _job(args):
    x, drive = args
    return judge(np.asarray(x), drive)


def evaluate(pool, xs):
    return cross_entropy.evaluate_over(pool, _job, xs, DRIVES)


def main(argv):
    global DRIVES, SECONDS, DECAY_STEPS, SLOW_CAP_WEIGHT
    if '--wide' in argv:
        argv.remove('--wide')
        DRIVES, SECONDS, DECAY_STEPS = WIDE_DRIVES, WIDE_SECONDS, WIDE_DECAY_STEPS
    if '--span' in argv:
        argv.remove('--span')
        DRIVES, SECONDS, DECAY_STEPS = SPAN_DRIVES, WIDE_SECONDS, WIDE_DECAY_STEPS
    if '--slow' in argv:
        argv.remove('--slow')
        DRIVES, SECONDS, DECAY_STEPS = SLOW_DRIVES, WIDE_SECONDS, WIDE_DECAY_STEPS
        KNOBS.update(SLOW_KNOBS)
        SLOW_CAP_WEIGHT = 20.0
    start = [v[2] for v in KNOBS.values()]
    if '--from' in argv:   # --from EARLIER.json: start at an earlier search's best
        i = argv.index('--from')
        earlier = dict(item.split('=') for item in
                       json.loads(Path(argv[i + 1]).read_text())['best']['settings'])
        del argv[i:i + 2]
        start = [float(earlier.get(k, x0)) for k, x0 in zip(KNOBS, start)]
    seed, generations, out = int(argv[0]), int(argv[1]), Path(argv[2])
    log = {'knobs': list(KNOBS), 'drives': DRIVES, 'seconds': SECONDS,
           'decay_steps': DECAY_STEPS}
    with Pool(2) as pool:
        cross_entropy.search([v[0] for v in KNOBS.values()], [v[1] for v in KNOBS.values()],
                             start, lambda xs: evaluate(pool, xs),
                             settings, seed, generations, out, log, POPULATION, ELITE)


if __name__ == '__main__':
    main(sys.argv[1:])
