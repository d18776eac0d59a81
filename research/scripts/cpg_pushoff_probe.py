"""A first probe of the CPG walking push-off steps: a cross-entropy search over 19 CPG
parameters and the drive (u_e, u_s), each candidate walked 15 s in the in-process closed loop
(cpg_walker.loop.closed_loop) with Coulomb friction 0.8 from the stand-in gait, scored as the
push-off program search scores its walks (cpg_walker.sweeps.pushoff.score).

    python research/scripts/cpg_pushoff_probe.py TARGET SEED GENERATIONS OUT.json \
        [DURATION] [START.json | GAIT]

START.json: an earlier probe's best; GAIT: a push-off gait (walker_sim.pushoff_gaits) carried
onto the CPG by `mapped`, to run with CPG_BASE=defaults (the built-in defaults, which
reproduce the stand-in's programs, as the base the knobs replace).

The CPG's push-off burst (ankle.push_off_offset, armed when the swing heel is below
push_off_height with the swing knee within push_off_knee_angle of straight) is the push.
hip.tau_adapt is kept at 3 hip.tau_rise.  Starts from config/cpg.yaml with a weak burst.
Results (research/notes/orbits.md, piece 7): from config/cpg.yaml, push-off steps at
0.39-0.53 m/s for 15 s, not periodic; with CPG_BASE=programs from a carried push-off gait,
CPG push-off gaits at 0.85 and 1.00 m/s ("The CPG walks push-off gaits").  Two worker
processes (multiprocessing).
"""
import json
import sys
import time

from multiprocessing import Pool
from pathlib import Path

import numpy as np

KNOBS = {
    'hip.output_gain': (0.6, 1.6), 'hip.tau_rise': (0.10, 0.20), 'hip.reset_phase': (0.0, 0.5),
    'hip.stiffness': (100, 400), 'hip.rate_to_equilibrium': (0.0, 0.12),
    'knee.flexion_drive': (0.3, 0.7), 'knee.extension_delay': (0.05, 0.3),
    'knee.extension_inter_leg_angle': (0.2, 0.6), 'knee.stiffness': (10, 40),
    'ankle.offset_stance': (-0.1, 0.1), 'ankle.offset_trailing': (-0.3, 0.1),
    'ankle.stiffness_stance': (150, 400), 'ankle.stiffness_trailing': (50, 300),
    'ankle.stiffness_swing': (10, 50), 'ankle.level_angle': (0.0, 0.3),
    'ankle.push_off_offset': (-0.4, 0.0), 'ankle.push_off_stiffness': (0, 400),
    'ankle.push_off_height': (0.02, 0.15), 'ankle.push_off_knee_angle': (0.005, 0.1),
    'drive.u_e': (0.3, 1.0), 'drive.u_s': (0.8, 1.6),
}
NAMES = list(KNOBS)


def add_knobs(extra):
    """More knobs ({'section.key': (low, high)}) for every vector of this module (before
    any is made: params_of and evaluate read NAMES)."""
    KNOBS.update(extra)
    NAMES.extend(k for k in extra if k not in NAMES)
FRICTION = 0.8
_BASE = []


def base():
    """The parameters the knobs replace (loaded once per process): config/cpg.yaml, or with
    CPG_BASE=defaults the built-in defaults (the stand-in programs' reproduction), or with
    CPG_BASE=programs those defaults without the hip washout (hip.washout_gain 0), which
    the spring programs do not have."""
    if not _BASE:
        import os

        from cpg_controller.params import CpgParams, load_cpg_params
        which = os.environ.get('CPG_BASE', 'config')
        if which == 'defaults':
            _BASE.append(CpgParams())
        elif which == 'programs':  # the defaults without the hip washout the programs lack
            _BASE.append(CpgParams().with_values(hip={'washout_gain': 0.0}))
        else:
            _BASE.append(load_cpg_params(Path(__file__).resolve().parents[2] / 'config'
                                         / 'cpg.yaml'))
    return _BASE[0]


def mapped(program, trigger_height=0.15, trigger_knee=0.01):
    """A push-off program carried onto the CPG (cpg_controller.standin.params_from_program,
    the push as the burst armed at the swing knee's lock) as a vector in NAMES' order, at
    the drive (0.5, 1.0) the mapping assumes."""
    from cpg_controller.standin import params_from_program
    carried = params_from_program(program, push_height=trigger_height,
                                  push_knee_angle=trigger_knee)
    drive = {'u_e': 0.5, 'u_s': 1.0}
    return [drive[k.split('.')[1]] if k.startswith('drive.') else
            getattr(getattr(carried, k.split('.')[0]), k.split('.')[1]) for k in NAMES]


def constant_box():
    """(names, low, high) of the knobs that are not the drive (NAMES' order)."""
    names = [n for n in NAMES if not n.startswith('drive.')]
    return (names, np.array([KNOBS[n][0] for n in names]),
            np.array([KNOBS[n][1] for n in names]))


def with_drive(z, drive):
    """A vector in NAMES' order of constants z (constant_box's order) at drive (u_e, u_s)."""
    values = dict(zip(constant_box()[0], z))
    values['drive.u_e'], values['drive.u_s'] = drive
    return np.array([values[n] for n in NAMES])


def params_of(x):
    """(CpgParams, drive) of a vector in NAMES' order."""
    sections = {}
    for name, value in zip(NAMES, x):
        section, key = name.split('.')
        if section != 'drive':
            sections.setdefault(section, {})[key] = float(value)
    sections['hip']['tau_adapt'] = 3.0 * sections['hip']['tau_rise']
    drive = (float(x[NAMES.index('drive.u_e')]), float(x[NAMES.index('drive.u_s')]))
    return base().with_values(**sections), drive


def evaluate(args):
    """The push-off score of one candidate's walk (cpg_walker.sweeps.pushoff.score)."""
    from cpg_walker.loop.closed_loop import ClosedLoop
    from cpg_walker.sweeps import pushoff
    from walker_sim import pushoff_gaits as pg
    from walker_sim.dynamics import Foot
    x, target, duration = args
    try:
        cpg, drive = params_of(x)
        loop = ClosedLoop(start=pg.start_state(), drive=drive, cpg_params=cpg,
                          walker_params=pg.walker_params(friction=FRICTION))
    except Exception as err:  # noqa: BLE001 - a rejected candidate scores worst
        return {'cost': 3e4, 'error': str(err)}
    events, swing, fall = [], [], None
    try:
        for _ in range(int(round(duration / loop.sim.control_period))):
            events.extend(loop.step().events)
            w = loop.walker
            if w.fallen:
                fall = w.fallen
                break
            if w.mode.foot2 == Foot.AIR:
                swing.append((w.t, float(np.min(w.model.heights(w.q)[[2, 3]]))))
    except Exception as err:  # noqa: BLE001 - a core's refusal ends the walk
        fall = f'{type(err).__name__}: {err}'
    steps = pg.steps_of(events, np.array(swing).reshape(-1, 2))
    return pushoff.score(pg.ProgramWalk(steps, fall, loop.walker.t, ()), target)


def start_vector():
    """config/cpg.yaml's values, drive (0.6, 1.2) and a weak burst armed near touchdown."""
    b, x = base(), []
    for name in NAMES:
        section, key = name.split('.')
        x.append({'u_e': 0.6, 'u_s': 1.2}[key] if section == 'drive'
                 else getattr(getattr(b, section), key))
    x[NAMES.index('ankle.push_off_offset')] = -0.12
    x[NAMES.index('ankle.push_off_stiffness')] = 100.0
    x[NAMES.index('ankle.push_off_height')] = 0.1
    return x


def cross_entropy(score, mean, sigma, lo, hi, generations, population, elite, seed, report):
    """Minimise over the box [lo, hi] by the cross-entropy method: each generation draws
    `population` points around the mean (the first: the mean, later the best so far),
    score(points) -> (costs, records), the mean moves to the `elite` best and sigma towards
    their spread; report(generation, best, records, costs, seconds) after each.  Returns
    best = (cost, point, record)."""
    rng = np.random.default_rng(seed)
    best = (np.inf, None, None)
    for g in range(generations):
        xs = np.clip(mean + sigma * rng.standard_normal((population, len(mean))), lo, hi)
        xs[0] = mean if best[1] is None else best[1]
        t0 = time.time()
        costs, records = score(xs)
        order = np.argsort(costs, kind='stable')
        if costs[order[0]] < best[0]:
            best = (float(costs[order[0]]), xs[order[0]].copy(), records[order[0]])
        top = xs[order[:elite]]
        mean = top.mean(axis=0)
        sigma = np.maximum(0.7 * sigma + 0.3 * top.std(axis=0), 0.005 * (hi - lo))
        report(g, best, records, costs, time.time() - t0)
    return best


def pooled_score(pool, evaluate, n, combine):
    """score(points) for cross_entropy: each point evaluated at its n cases
    (evaluate((point, k)) on the pool), combine(its n records) its cost."""
    def score(points):
        flat = pool.map(evaluate, [(z, k) for z in points for k in range(n)], chunksize=1)
        records = [flat[i * n:(i + 1) * n] for i in range(len(points))]
        return np.array([combine(rs) for rs in records]), records
    return score


def main():
    target, seed, generations, out = (float(sys.argv[1]), int(sys.argv[2]),
                                      int(sys.argv[3]), sys.argv[4])
    duration = float(sys.argv[5]) if len(sys.argv) > 5 else 15.0
    if len(sys.argv) > 6 and sys.argv[6].endswith('.json'):
        x0 = json.load(open(sys.argv[6]))['best']
    elif len(sys.argv) > 6:  # a gait of walker_sim.pushoff_gaits, carried onto the CPG
        from walker_sim import pushoff_gaits as pg
        x0 = mapped(pg.gait(sys.argv[6]))
    else:
        x0 = start_vector()
    lo = np.array([KNOBS[k][0] for k in NAMES])
    hi = np.array([KNOBS[k][1] for k in NAMES])
    mean, sigma = np.clip(np.array(x0, float), lo, hi), 0.08 * (hi - lo)

    def report(g, best, records, costs, seconds):
        r = best[2]
        print(f"generation {g}: {seconds:.1f} s, "
              f"{sum(bool(x.get('feasible')) for x in records)} feasible, best cost "
              f"{best[0]:.2f}: {r.get('steps')} steps, {r.get('pushoff_steps')} push-off, "
              f"{r.get('speed', float('nan')):.3f} m/s, fall {r.get('fall')!r}", flush=True)
        with open(out, 'w') as f:
            json.dump({'best': [float(v) for v in best[1]], 'record': best[2],
                       'names': NAMES, 'target': target, 'seed': seed}, f, default=str)

    with Pool(2) as pool:
        def score(xs):
            records = pool.map(evaluate, [(x, target, duration) for x in xs], chunksize=2)
            return np.array([r['cost'] for r in records]), records
        cross_entropy(score, mean, sigma, lo, hi, generations, 48, 8, seed, report)

if __name__ == '__main__':
    main()
