"""How many walks of config/pushoff survive 30 s over a small grid of drives, integrations
and starts, for variants of the set: 15 drives (u_e 0.45 / 0.475 / 0.50 by u_s 0.85 /
0.925 / 1.0 / 1.075 / 1.15) x 1, 2 and 3 RK4 steps per control period x two starts
(walker_sim's 'orbit' and the stand-in gait), 90 walks per variant (about 25 s on two
cores).

    python research/scripts/pushoff_robustness_check.py '{"shipped": {},
        "swing flexion 0.2": {"hip": {"swing_flexion": 0.2}},
        "heel-off release": {"sim": {"knee_release": "heel_off"}}}'

A variant is CPG sections to change ({"hip": {...}, "ankle": {...}}) and optionally "sim"
(SimParams fields). Printed per variant: falls within the first 3 steps (the start's) and
later (the gait's), walks per number of RK4 steps, the drives that walk in all six cases,
the fall reasons, and the speed range of the walks (research/notes/orbits.md, piece 10).
"""

from __future__ import annotations

import collections
import dataclasses
import json
from multiprocessing import Pool
from pathlib import Path
import sys

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DRIVES = [(u_e, u_s) for u_e in (0.45, 0.475, 0.50) for u_s in (0.85, 0.925, 1.0, 1.075, 1.15)]
SUBSTEPS = (1, 2, 3)
STARTS = ('orbit', 'standin')
EARLY = 3   # a fall within this many steps is the start's


def walk(args):
    """(walked 30 s, steps, speed over the last 10 steps m/s, fall reason) of one walk."""
    variant, drive, substeps, start = args
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import run
    from walker_sim import pushoff_gaits as pg
    from walker_sim.initial_states import initial_state
    from walker_sim.params import load_walker_config
    cpg = load_cpg_params(ROOT / 'config' / 'pushoff' / 'cpg.yaml')
    walker, sim = load_walker_config(ROOT / 'config' / 'pushoff' / 'walker.yaml')
    changes = {k: v for k, v in variant.items() if k != 'sim'}
    if changes:
        cpg = cpg.with_values(**changes)
    sim = dataclasses.replace(sim, substeps=substeps, **variant.get('sim', {}))
    state = initial_state('orbit', walker) if start == 'orbit' else pg.start_state()
    try:
        r = run(30.0, record_every=0, start=state, drive=drive, cpg_params=cpg,
                walker_params=walker, sim=sim)
    except Exception as err:  # noqa: BLE001 - a rejected variant is a fall
        return False, 0, float('nan'), type(err).__name__
    periods = r.step_period
    speed = (float(np.sum(r.step_length[-10:]) / np.sum(periods[-10:]))
             if len(periods) > 10 else float('nan'))
    return not r.fell, len(periods), speed, r.reason.split(':')[0][:40]


def main(variants):
    with Pool(2) as pool:
        for name, variant in variants.items():
            tasks = [(variant, d, s, st) for d in DRIVES for s in SUBSTEPS for st in STARTS]
            results = pool.map(walk, tasks)
            walked = sum(r[0] for r in results)
            early = sum(1 for r in results if not r[0] and r[1] < EARLY)
            per_substeps = {s: sum(r[0] for t, r in zip(tasks, results) if t[2] == s)
                            for s in SUBSTEPS}
            every_case = sum(all(r[0] for t, r in zip(tasks, results) if t[1] == d)
                             for d in DRIVES)
            speeds = [r[2] for r in results if r[0]]
            reasons = collections.Counter(r[3] for r in results if not r[0]).most_common()
            span = f'{min(speeds):.3f}-{max(speeds):.3f} m/s' if speeds else '-'
            print(f'{name}: {walked}/{len(tasks)} walk (falls: {early} at the start, '
                  f'{len(tasks) - walked - early} later); per RK4 steps {per_substeps}; '
                  f'drives walking in all six cases {every_case}/{len(DRIVES)}; {span}; '
                  f'falls {reasons}', flush=True)


if __name__ == '__main__':
    main(json.loads(sys.argv[1]) if len(sys.argv) > 1 else {'shipped': {}})
