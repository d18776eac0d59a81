"""The push-off CPG set's swing ankle: holding the foot level against holding the ankle.

config/pushoff/cpg.yaml holds the swing foot level (ankle.level_gain 1): with the shank
swinging through 70 degrees the ankle then dorsiflexes to 50 degrees in early swing and
plantarflexes 20 degrees before the heel strike, where a human ankle stays within 0-5
degrees (the analysis' human comparison: ankle r -0.27, range 78 against 22 degrees).
level_gain 0 makes the swing ankle's equilibrium offset_swing (rad, relative to the shank)
at stiffness stiffness_swing. This walks the set with such overrides at a few drives and
prints, per walk, whether it walks, its speed and step length, and the joint curves
against the shipped human reference (Pearson r, ranges of motion).

    python research/scripts/swing_ankle_probe.py [--seconds S] [--drives U_E,U_S ...]
        [--set KEY=VALUE ...] [--substeps N] [--figure PNG]

KEY is a CPG field path (ankle.level_gain=0). Prints one line per drive.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / 'config' / 'pushoff'


def overridden(cpg, settings):
    """cpg with 'group.field=value' settings applied."""
    groups = {}
    for item in settings:
        key, value = item.split('=')
        group, field = key.split('.')
        groups.setdefault(group, {})[field] = float(value)
    for group, fields in groups.items():
        cpg = dataclasses.replace(cpg, **{group: dataclasses.replace(getattr(cpg, group),
                                                                     **fields)})
    return cpg


def human_cost(cmp) -> float:
    """The human-likeness goals as hinges: 2 max(0, 0.6 - r_ankle)
    + max(0, ROM_ankle / ROM_human - 1.3) + max(0, 0.8 - r_knee) + max(0, 0.9 - r_hip)."""
    return (2.0 * max(0.0, 0.6 - cmp['ankle']['pearson_r'])
            + max(0.0, cmp['ankle']['rom_model_deg'] / cmp['ankle']['rom_human_deg'] - 1.3)
            + max(0.0, 0.8 - cmp['knee']['pearson_r']) + max(0.0, 0.9 - cmp['hip']['pearson_r']))


def walk(cpg, walker, sim, drive, seconds, figure=None, detail=False, section=None):
    """(result of cpg_walker.analysis.curves.compare_with_human or None, fell, speed,
    step length) of a walk from 'orbit'; figure: a path for the human comparison's plot.
    detail: also the spread of the last ten steps' speeds (m/s) and the time reached (s).
    section: a list that gets the loop's state at the end of the first control period
    with a heel strike after the walk (a section state for the step map), if it walks."""
    from cpg_walker.analysis import curves
    from cpg_walker.analysis.loop_runs import walk_run_data
    from cpg_walker.loop.closed_loop import ClosedLoop
    from walker_sim.initial_states import initial_state
    loop = ClosedLoop(start=initial_state('orbit', walker), drive=drive, cpg_params=cpg,
                      walker_params=walker, sim=sim)
    run, events = walk_run_data(loop, seconds, 'probe')
    strikes = [(e.time, e.data[0]) for e in events if e.kind == 'heel_strike']
    if loop.walker.fallen or len(strikes) < 12:
        out = (None, loop.walker.fallen or 'too few steps', float('nan'), float('nan'))
        return out + (float('nan'), loop.walker.t) if detail else out
    t = np.array([s[0] for s in strikes[-11:]])
    x = np.array([s[1] for s in strikes[-11:]])
    step_speeds = np.diff(x) / np.diff(t)
    human = curves.load_human_reference()
    cycle = curves.cycle_curves(run)
    cmp = curves.compare_with_human(cycle, human)
    if figure is not None:
        from cpg_walker.analysis import figures
        figures.plot_human_comparison(cycle, human, f'{drive}', Path(figure))
    if section is not None:
        while not loop.walker.fallen and loop.walker.t < seconds + 3.0:
            if any(e.kind == 'heel_strike' for e in loop.step().events):
                section.append(loop.snapshot())
                break
    out = (cmp, None, (x[-1] - x[0]) / (t[-1] - t[0]), float(np.mean(np.diff(x))))
    return out + (float(np.ptp(step_speeds)), loop.walker.t) if detail else out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=30.0)
    parser.add_argument('--drives', nargs='*', default=['0.475,0.9', '0.475,1.0', '0.47,1.05'])
    parser.add_argument('--set', nargs='*', default=[])
    parser.add_argument('--substeps', type=int, default=1)
    parser.add_argument('--figure', help='PNG of the first walking drive against the human')
    args = parser.parse_args(argv)
    from cpg_controller.params import load_cpg_params
    from walker_sim.params import load_walker_config
    cpg = overridden(load_cpg_params(CONFIG / 'cpg.yaml'), args.set)
    walker, sim = load_walker_config(CONFIG / 'walker.yaml')
    sim = dataclasses.replace(sim, substeps=args.substeps)
    print('overrides:', ' '.join(args.set) or 'none')
    for item in args.drives:
        drive = tuple(float(v) for v in item.split(','))
        cmp, fell, speed, length = walk(cpg, walker, sim, drive, args.seconds, args.figure)
        if cmp is None:
            print(f'  {drive}: fell ({fell})')
            continue
        joints = ' '.join(f"{j} r {c['pearson_r']:+.2f} ROM {c['rom_model_deg']:.0f}/"
                          f"{c['rom_human_deg']:.0f}" for j, c in cmp.items())
        print(f'  {drive}: {speed:.3f} m/s, {length:.3f} m; {joints}')


if __name__ == '__main__':
    main()
