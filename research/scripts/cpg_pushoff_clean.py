"""A CPG push-off set whose gaits are period-one cycles: a cross-entropy search over the 19
CPG constants of cpg_pushoff_probe.KNOBS, like cpg_pushoff_robust.py --wide (the 3 x 3 drive
grid u_e 0.45 / 0.475 / 0.50 by u_s 0.85 / 1.00 / 1.15 and (0.475, 1.075), from the stand-in
gait, Coulomb friction 0.8), but with walks of DURATION s judged over their last JUDGED s,
long enough to see a cycle of many steps, and a cost that counts a stance heel landing again
after its heel off. Each drive is walked twice: from the stand-in gait with one RK4 step
per control period, and from walker_sim's 'orbit' start with two.

Why: the shipped set's walks are not period-one. At (0.475, 1.0) from the 'orbit' start one
step in 13 is 81 ms long, the stance heel coming down again after its heel off; a 12-15 s
judging window sees such a cycle or not by chance. With two RK4 steps per period instead of
one, the same walk falls at its 13th step (research/notes/orbits.md, piece 9).

    python research/scripts/cpg_pushoff_clean.py SEED GENERATIONS OUT.json [START.json]
    python research/scripts/cpg_pushoff_clean.py --check SET.json
    python research/scripts/cpg_pushoff_clean.py SEED GENERATIONS OUT.json [START.json] --random
    ... [--swing-flexion] [--bounces]

--swing-flexion: hip.swing_flexion (the non-stance hip's flexion from heel strike to its
knee gate, cpg_controller/reference.py) as a knob too, in (0, 0.4) rad.

--bounces: the cost also counts bounces (see bounces()) per step x BOUNCE_WEIGHT, so that
the search looks for gaits whose contacts are made and broken decisively.

--random: new drives every generation (RANDOM_DRIVES drawn from REGION, each with a random
start and 1 or 2 RK4 steps per period), so that the set is chosen for the region and not for
a fixed handful of drives; the result is the search's mean.

--check prints, per drive, speed / period spread (ms) / re-landings per step (or x and the
steps made before a fall) from the stand-in gait and from the 'orbit' start, each with 1, 2
and 4 RK4 steps per control period.

START.json: an earlier search's best (cpg_pushoff_robust.py's or this script's); default
data/pushoff/cpg_pushoff_robust.json (the shipped set). Two worker processes.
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
DRIVES = [(u_e, u_s) for u_e in (0.45, 0.475, 0.50) for u_s in (0.85, 1.0, 1.15)]
DRIVES.append((0.475, 1.075))
SPAN = (0.83, 1.15)       # m/s the walks' speeds should span
DURATION = 36.0           # s walked per drive
JUDGED = 16.0             # s at the end over which a walk is judged
SWING_FLEXION = {'hip.swing_flexion': (0.0, 0.4)}   # --swing-flexion: one knob more
SWING_FLEXION_START = 0.2   # rad, where a start without the knob begins it
if '--swing-flexion' in sys.argv:
    sys.argv.remove('--swing-flexion')
    probe.add_knobs(SWING_FLEXION)
CONSTANTS, LO, HI = probe.constant_box()
vector = probe.with_drive


def walk_record(cpg, drive, case=0, duration=DURATION, judged=JUDGED, substeps=None):
    """What one walk did over its last `judged` s: steps, speed, step length, period spread
    (max - min, s), re-landings (stance heel offs after the first, per step), sliding (ms
    per step), and its fall ('' if none). case 0: from the stand-in gait, one RK4 step per
    control period; case 1: from walker_sim's 'orbit' start, two RK4 steps per period (the
    same gait must not hang on the start or on the integration error); substeps: RK4 steps
    per period instead of the case's."""
    from cpg_walker.loop.closed_loop import run
    from walker_sim import pushoff_gaits as pg
    from walker_sim.initial_states import initial_state
    from walker_sim.params import SimParams
    from walker_sim.simulator import Event
    walker = pg.walker_params(friction=probe.FRICTION)
    start = pg.start_state() if case == 0 else initial_state('orbit', walker)
    try:
        result = run(duration, record_every=0, start=start, drive=drive, cpg_params=cpg,
                     walker_params=walker,
                     sim=SimParams(substeps=substeps or 1 + case))
    except Exception as err:  # noqa: BLE001 - a rejected candidate is a fall
        return {'fall': f'{type(err).__name__}: {err}', 'steps': 0}
    times = result.strike_time
    record = {'fall': result.reason if result.fell else '', 'steps': max(0, len(times) - 1)}
    keep = np.flatnonzero(times >= times[-1] - judged) if len(times) else []
    if result.fell or len(keep) < 6:
        return record
    first, last = keep[0], keep[-1]
    periods = np.diff(times[first:last + 1])
    hip = result.strike_hip_x[first:last + 1]
    sides = result.strike_side
    offs = 0
    for t, kind, side in result.events:
        if kind == 'heel_off' and times[first] <= t < times[last]:
            offs += side == sides[int(np.searchsorted(times, t, side='right')) - 1]
    n_bounces = bounces(result.events, times[first], times[last])
    strikes = iter(result.strike_heel_x)
    events = [Event(t, kind, side, (next(strikes),) if kind == 'heel_strike' else ())
              for t, kind, side in result.events]
    slide = sum(s.slide_time for s in pg.steps_of(events)[first:last])
    n = len(periods)
    record.update(speed=float((hip[-1] - hip[0]) / (times[last] - times[first])),
                  step_length=float(np.mean(np.diff(hip))), period=float(np.mean(periods)),
                  period_spread=float(np.ptp(periods)), relandings=float(max(0.0, offs - n) / n),
                  slide_ms=1e3 * slide / n, judged_steps=n, bounces=n_bounces / n)
    return record


BOUNCE_WINDOW = 0.005   # s: a foot that touches down this soon after it left bounced


def bounces(events, t0, t1):
    """Grazing contacts in [t0, t1): a foot touching down within BOUNCE_WINDOW after it
    left (in the impact cascade of a heel strike or a foot strike, most often the trailing
    toe), and a foot rocking back onto its heel right after its toe came down. Each is a
    contact whose velocity after an impact is near zero, where a change of 1e-8 picks
    another branch (research/notes/orbits.md, piece 9)."""
    left, count = {}, 0
    for t, kind, side in events:
        if not t0 <= t < t1:
            continue
        if kind in ('toe_off', 'lift_off'):
            left[side] = t
        elif kind == 'touchdown' and side in left and t - left[side] <= BOUNCE_WINDOW:
            count += 1
        elif kind == 'rock_back':
            count += 1
    return count


CASES = [(k, case) for case in (0, 1) for k in range(len(DRIVES))]


def evaluate(args):
    z, i = args
    k, case = CASES[i]
    cpg, drive = probe.params_of(vector(z, DRIVES[k]))
    return walk_record(cpg, drive, case)


WALK_CAP = 60.0   # a walk costs at most this much, a fall 100: walking always scores better


def cost(records):
    """Falls x 100, plus over the walks: spread / 0.5 ms + re-landings per step x 20 +
    slide / 20 ms, each walk's at most WALK_CAP (only with --random, whose runs are later than
    the fixed-drive round's), and the speed span's shortfall / 0.02 m/s at either end."""
    walked = [r for r in records if not r.get('fall') and 'speed' in r]
    c = 100.0 * (len(records) - len(walked))
    for r in walked:
        one = r['period_spread'] / 5e-4 + 20.0 * r['relandings'] + r['slide_ms'] / 20.0
        one += BOUNCE_WEIGHT * r['bounces']
        c += min(one, WALK_CAP) if CAPPED else one
    if walked:
        speeds = [r['speed'] for r in walked]
        c += (max(0.0, min(speeds) - SPAN[0]) + max(0.0, SPAN[1] - max(speeds))) / 0.02
    return float(c)


def check(path, substeps=(1, 2, 4)):
    """Print each drive's walks from both starts at each number of RK4 steps per period."""
    z = start(path)
    for drive in DRIVES:
        cpg, _ = probe.params_of(vector(z, drive))
        cells = []
        for case in (0, 1):
            for n in substeps:
                r = walk_record(cpg, drive, case, substeps=n)
                cells.append(f"{r['speed']:.3f}/{1e3 * r['period_spread']:.0f}"
                             f"/{r['relandings']:.1f}" if 'speed' in r else
                             f"x{r['steps']}")
        print(drive, ' '.join(cells), flush=True)


REGION = ((0.44, 0.51), (0.80, 1.15))   # the drive region --random draws from
RANDOM_DRIVES = 16                      # drives per generation with --random
CAPPED = '--random' in sys.argv
BOUNCE_WEIGHT = 10.0 if '--bounces' in sys.argv else 0.0   # per bounce per step
if '--bounces' in sys.argv:
    sys.argv.remove('--bounces')


def random_cases(rng):
    """RANDOM_DRIVES drives drawn uniformly from REGION, each with a random start (0: the
    stand-in gait, 1: 'orbit') and 1 or 2 RK4 steps per period."""
    (e0, e1), (s0, s1) = REGION
    return [((float(rng.uniform(e0, e1)), float(rng.uniform(s0, s1))), int(rng.integers(2)),
             int(rng.integers(1, 3))) for _ in range(RANDOM_DRIVES)]


def evaluate_random(args):
    z, (drive, case, substeps) = args
    cpg, _ = probe.params_of(vector(z, drive))
    return walk_record(cpg, drive, case, substeps=substeps)


def search_random(seed, generations, out, mean):
    """Cross-entropy over the constants with new random drives every generation, the same
    for every candidate of it; the mean is the result (a best-so-far would be the one that
    drew the easiest drives)."""
    rng = np.random.default_rng(seed)
    sigma, population, elite = 0.03 * (HI - LO), 20, 5
    with Pool(2) as pool:
        for g in range(generations):
            cases = random_cases(rng)
            xs = np.clip(mean + sigma * rng.standard_normal((population, len(mean))), LO, HI)
            xs[0] = mean
            flat = pool.map(evaluate_random, [(z, c) for z in xs for c in cases], chunksize=1)
            records = [flat[i * len(cases):(i + 1) * len(cases)] for i in range(population)]
            costs = np.array([cost(r) for r in records])
            walked = [sum(1 for r in rs if not r.get('fall') and 'speed' in r) for rs in records]
            print(f'generation {g}: mean walks {walked[0]}/{len(cases)} (cost {costs[0]:.0f}), '
                  f'best {walked[int(np.argmin(costs))]}/{len(cases)} (cost {costs.min():.0f}),'
                  f' median cost {np.median(costs):.0f}', flush=True)
            top = xs[np.argsort(costs, kind='stable')[:elite]]
            mean = top.mean(axis=0)
            sigma = np.maximum(0.7 * sigma + 0.3 * top.std(axis=0), 0.005 * (HI - LO))
            out.write_text(json.dumps({'best': [float(v) for v in mean], 'names': CONSTANTS,
                                       'generation': g, 'seed': seed, 'random': True,
                                       'last_cases': cases, 'last_records': records[0]},
                                      default=str, indent=1) + '\n')


def start(path):
    """The constants of an earlier result; a knob it lacks (--swing-flexion) starts at
    SWING_FLEXION_START."""
    z = json.loads(Path(path).read_text())['best'][:len(CONSTANTS)]
    z += [SWING_FLEXION_START] * (len(CONSTANTS) - len(z))
    return np.array(z, float)


def main():
    if sys.argv[1] == '--check':
        check(sys.argv[2])
        return
    random = '--random' in sys.argv
    if random:
        sys.argv.remove('--random')
    seed, generations, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
    path = (sys.argv[4] if len(sys.argv) > 4 else
            ROOT / 'research' / 'data' / 'pushoff' / 'cpg_pushoff_robust.json')
    mean, sigma = np.clip(start(path), LO, HI), 0.03 * (HI - LO)
    if random:
        search_random(seed, generations, out, mean)
        return

    def report(g, best, records, costs, seconds):
        walks = ' '.join(f"{r['speed']:.2f}/{1e3 * r['period_spread']:.0f}"
                         if 'speed' in r and not r.get('fall') else 'x' for r in best[2])
        print(f'generation {g}: {seconds:.0f} s, best {best[0]:.1f}: {walks}; '
              f'generation median {np.median(costs):.0f}', flush=True)
        out.write_text(json.dumps({'best': [float(v) for v in best[1]], 'names': CONSTANTS,
                                   'drives': DRIVES, 'records': best[2], 'seed': seed,
                                   'cost': best[0], 'duration': DURATION, 'judged': JUDGED},
                                  default=str, indent=1) + '\n')

    with Pool(2) as pool:
        score = probe.pooled_score(pool, evaluate, len(CASES), cost)
        probe.cross_entropy(score, mean, sigma, LO, HI, generations, 20, 5, seed, report)


if __name__ == '__main__':
    main()
