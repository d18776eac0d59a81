"""The CPG's push-off gaits measured: the closed loop (walker + CPG at a fixed drive, Coulomb
friction 0.8) with each of the three CPG sets of research/notes/orbits.md, "The CPG walks
push-off gaits": 60 s from the stand-in gait, then kicks at 0.2 s after the 20th heel strike
(every rate x 1.05 / 0.95, +-5 N s at the upper body's centre of mass, and a 0.1 % kick whose
decay gives an estimate of the largest step-to-step multiplier) and step-downs of 0.5 and
1 cm 10 cm before that heel strike's heel; survived = walking to 60 s.

    python research/scripts/cpg_pushoff_gaits.py [--shipped]

--shipped: config/pushoff/cpg.yaml instead, at three drives of its gait map (piece 8).
About 15 s per set.  Numbers: research/notes/orbits.md, piece 7.
"""

import dataclasses
import json
import os
from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from pushoff_gaits import body_push, decay_multiplier, scale_rates  # noqa: E402

DATA = Path(__file__).resolve().parents[1] / 'data' / 'pushoff'
KICK_STRIKE, KICK_AFTER = 20, 0.2


def cpg_sets():
    """name -> (CpgParams, drive) of the three sets."""
    os.environ['CPG_BASE'] = 'programs'
    import cpg_pushoff_probe as probe
    from cpg_controller.standin import params_from_program
    from walker_sim import pushoff_gaits as pg
    out = {'cpg 1.15 (carried)': (params_from_program(pg.gait('pushoff-1.15')), (0.5, 1.0))}
    for name in ('1.00', '0.85'):
        x = np.array(json.loads((DATA / f'cpg_pushoff_{name}.json').read_text())['best'])
        out[f'cpg {name} (searched)'] = probe.params_of(x)
    return out


def walk(cpg, drive, params, kick=None, duration=60.0):
    """The closed loop's steps; kick(walker) once KICK_AFTER s after the KICK_STRIKE-th
    heel strike."""
    from cpg_walker.loop.closed_loop import ClosedLoop
    from walker_sim import pushoff_gaits as pg
    loop = ClosedLoop(start=pg.start_state(), drive=drive, cpg_params=cpg, walker_params=params)
    events, strikes, kicked, last = [], 0, False, None
    while loop.walker.t < duration and not loop.walker.fallen:
        result = loop.step()
        events.extend(result.events)
        for e in result.events:
            if e.kind == 'heel_strike':
                strikes, last = strikes + 1, e.time
        if kick and not kicked and strikes >= KICK_STRIKE and loop.walker.t - last >= KICK_AFTER:
            kick(loop.walker)
            kicked = True
    return pg.ProgramWalk(pg.steps_of(events), loop.walker.fallen, loop.walker.t,
                          tuple(events))


def shipped_sets():
    """name -> (CpgParams, drive) of config/pushoff/cpg.yaml at three drives of its map."""
    from cpg_controller.params import load_cpg_params
    cpg = load_cpg_params(Path(__file__).resolve().parents[2] / 'config' / 'pushoff'
                          / 'cpg.yaml')
    return {f'config/pushoff at {d}': (cpg, d) for d in ((0.47, 0.825), (0.46, 0.95),
                                                         (0.475, 1.0), (0.46, 1.125))}


def main():
    from walker_sim import pushoff_gaits as pg
    params = pg.walker_params()
    out = {}
    shipped = '--shipped' in sys.argv
    for name, (cpg, drive) in (shipped_sets() if shipped else cpg_sets()).items():
        base = walk(cpg, drive, params)
        last = base.last(20)
        rec = {'speed': base.speed(20), 'period_spread_s': base.period_spread(20),
               'steps': len(base.steps), 'fall': base.fall}
        strikes = [e.data[0] for e in base.events if e.kind == 'heel_strike']
        if len(strikes) <= KICK_STRIKE:
            out[name] = rec
            print(f'{name}: fell after {len(strikes)} heel strikes: {base.fall}')
            continue
        strike_x = strikes[KICK_STRIKE]
        small = walk(cpg, drive, params, scale_rates(1.001))
        rec['multiplier_estimate'] = decay_multiplier([s.period for s in small.steps],
                                                      KICK_STRIKE, upper=1e-3)
        for label, kick in (('rates +5%', scale_rates(1.05)), ('rates -5%', scale_rates(0.95)),
                            ('push +5 N s', body_push(5.0)), ('push -5 N s', body_push(-5.0))):
            rec[label] = walk(cpg, drive, params, kick).fall or 'ok'
        for drop in (0.005, 0.01):
            ground = dataclasses.replace(params, step_x=strike_x - 0.10, step_height=drop)
            rec[f'step-down {100 * drop:g} cm'] = walk(cpg, drive, ground).fall or 'ok'
        out[name] = rec
        kicks = ', '.join(f'{k} {v}' for k, v in rec.items()
                          if k.startswith(('rates', 'push', 'step')))
        print(f"{name}: {rec['speed']:.4f} m/s over the last {len(last)} steps, period spread "
              f"{1e3 * rec['period_spread_s']:.2f} ms, multiplier "
              f"~{rec['multiplier_estimate']:.2f}; {kicks}")
    name = 'cpg_pushoff_shipped_measured.json' if shipped else 'cpg_pushoff_measured.json'
    (DATA / name).write_text(json.dumps(out, indent=1, default=str) + '\n')


if __name__ == '__main__':
    main()
