"""A cross-entropy search for the push-off set's swing-ankle program: walking and human-like.

The set's swing foot held level (ankle.level_gain 1) makes an ankle unlike a human's (r -0.27,
range 78 against 22 degrees; swing_ankle_probe.py). With level_gain 0 the swing ankle's
equilibrium is offset_swing relative to the shank, and a few walks found it walking with a
human-like ankle. This searches the knobs of KNOBS (level_gain held at 0) over DRIVES, each
walked SECONDS from walker_sim's 'orbit' start, for a set that walks all of them steadily
and whose joint curves come close to the shipped human reference.

Cost per drive (the mean over the drives is minimised):
- a fall: 3 + the fraction of the walk not made;
- unsteady (the speed's spread over the last ten steps above 0.01 m/s): that spread / 0.05,
  at most 1;
- with --length W: W per metre by which the mean step falls short of LENGTH_GOAL;
- human likeness of a walk: 2 max(0, 0.6 - r_ankle) + max(0, ROM_ankle / ROM_human - 1.3)
  + max(0, 0.8 - r_knee) + max(0, 0.9 - r_hip) (the human-likeness goals as hinges).

    python research/scripts/swing_ankle_search.py SEED GENERATIONS OUT.json [--from EARLIER.json]
        [--stance] [--match] [--stride] [--length W]
    python research/scripts/swing_ankle_search.py --write OUT.json [--out PATH]

--write: config/pushoff/cpg.yaml (or PATH) with OUT.json's best settings applied (the
shipped set: --write research/data/pushoff/swing_ankle_search_stride.json; every knob of the
search is set, so the result does not depend on which push-off set the file held before).

Two worker processes; about 100 s per generation. OUT.json keeps every generation's mean,
spread, best and its per-drive walks. research/notes/orbits.md, piece 12.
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

KNOBS = {   # name: (low, high, start)
    'ankle.offset_swing': (-0.05, 0.15, 0.05),
    'ankle.stiffness_swing': (60.0, 400.0, 150.0),
    'knee.flexion_drive': (0.45, 0.75, 0.6),
    'ankle.rate_to_equilibrium': (0.0, 0.03, 0.0),
    'ankle.offset_trailing': (-0.2, 0.0, -0.106),
    'hip.swing_flexion': (0.0, 0.15, 0.0),
}
STANCE_KNOBS = {   # --stance: the stance ankle too
    'ankle.dorsiflexion_stiffness': (0.0, 1500.0, 0.0),
    'ankle.offset_stance': (-0.05, 0.1, 0.028),
    'ankle.stiffness_stance': (150.0, 400.0, 226.5),
}
MATCH_KNOBS = {   # --match: the swing ankle's toe-off match (ankle.swing_match_*)
    'ankle.swing_match_gain': (0.0, 1.0, 0.8),
    'ankle.swing_match_tau': (0.02, 0.3, 0.1),
}
STRIDE_KNOBS = {   # --stride: the hip's amplitude and the knee's extension timing too
    'hip.output_gain': (1.0, 1.6, 1.1862),
    'knee.extension_delay': (0.03, 0.12, 0.0632),
}
for _flag, _more in (('--stance', STANCE_KNOBS), ('--match', MATCH_KNOBS),
                     ('--stride', STRIDE_KNOBS)):
    if _flag in sys.argv:
        sys.argv.remove(_flag)
        KNOBS.update(_more)
if '--from' in sys.argv:   # --from OUT.json: start at an earlier search's best
    _i = sys.argv.index('--from')
    _best = json.loads(Path(sys.argv[_i + 1]).read_text())['best']
    del sys.argv[_i:_i + 2]
    _start = dict(item.split('=') for item in _best['settings'])
    KNOBS = {k: (lo, hi, float(_start.get(k, x0))) for k, (lo, hi, x0) in KNOBS.items()}
FIXED = ('ankle.level_gain=0',)
DRIVES = [(0.45, 0.85), (0.475, 0.95), (0.46, 1.0), (0.475, 1.05), (0.5, 1.1), (0.49, 1.15)]
SECONDS = 20.0
LENGTH_GOAL, LENGTH_WEIGHT = 0.70, 0.0   # m, per m short of it; --length W sets the weight
if '--length' in sys.argv:
    _i = sys.argv.index('--length')
    LENGTH_WEIGHT = float(sys.argv[_i + 1])
    del sys.argv[_i:_i + 2]
POPULATION, ELITE = 12, 4


def settings(x):
    return list(FIXED) + [f'{k}={float(v)!r}' for k, v in zip(KNOBS, x)]


def judge(x, drive):
    """One walk's cost and its numbers."""
    from cpg_controller.params import load_cpg_params
    from walker_sim.params import load_walker_config
    cpg = probe.overridden(load_cpg_params(probe.CONFIG / 'cpg.yaml'), settings(x))
    walker, sim = load_walker_config(probe.CONFIG / 'walker.yaml')
    out = probe.walk(cpg, walker, sim, drive, SECONDS, detail=True)
    cmp, fell, speed, length, spread, reached = out
    if cmp is None:
        return 3.0 + (1.0 - reached / SECONDS), dict(fell=fell, t=reached)
    h = probe.human_cost(cmp)
    cost = min(1.0, spread / 0.05) * (spread > 0.01) + h + LENGTH_WEIGHT * max(
        0.0, LENGTH_GOAL - length)
    return cost, dict(speed=speed, length=length, spread=spread,
                      **{f'{j}_r': c['pearson_r'] for j, c in cmp.items()},
                      **{f'{j}_rom': c['rom_model_deg'] for j, c in cmp.items()})


def _job(args):
    x, drive = args
    return judge(np.asarray(x), drive)


def evaluate(pool, xs):
    return cross_entropy.evaluate_over(pool, _job, xs, DRIVES)


HEADER = """CPG parameters of the push-off gaits, written by research/scripts/swing_ankle_search.py
--write {source}:
the push-off set of research/notes/orbits.md, pieces 7 and 8 (the paper's twelve units
and feedback with the built-in defaults' programs, the hip washout off, the push-off burst
armed at the swing knee's lock), with its swing ankle held near neutral
against the shank from its toe-off angle (level_gain 0, offset_swing, swing_match_*), more
knee flexion and hip amplitude (piece 12: --write swing_ankle_search_stride.json), then its
stance and trailing ankle, hip stiffness and push-off offset re-tuned so that its gaits are
contracting limit cycles (piece 13: --write contraction_search_wide.json on top). Every key,
with its unit, allowed range, and the built-in value where it differs. Use with
config/pushoff/walker.yaml (Coulomb friction 0.8) and config/pushoff/supervisor.yaml
(`cpg-walker run --configs pushoff`). u_s sets the speed, through cadence at a nearly
constant step length; the gait map over (u_e, u_s) is data/experiments/gait_map_pushoff.
The set of piece 12 is test/data/pushoff_piece12_cpg.yaml, the one before it, with the
swing foot held level, test/data/pushoff_level_foot_cpg.yaml."""


def write(result: Path, out: Path) -> None:
    """Write a search result's best settings, applied to config/pushoff/cpg.yaml, to out."""
    from cpg_controller.params import cpg_yaml, load_cpg_params
    settings = json.loads(result.read_text())['best']['settings']
    cpg = probe.overridden(load_cpg_params(probe.CONFIG / 'cpg.yaml'), settings)
    source = result.resolve()
    root = probe.ROOT
    source = source.relative_to(root) if source.is_relative_to(root) else source
    out.write_text(cpg_yaml(cpg, HEADER.format(source=source)))
    assert load_cpg_params(out) == cpg
    print(f'wrote {out}')


def main(argv):
    if argv and argv[0] == '--write':
        result = Path(argv[1])
        write(result, Path(argv[3]) if argv[2:3] == ['--out'] else probe.CONFIG / 'cpg.yaml')
        return
    seed, generations, out = int(argv[0]), int(argv[1]), Path(argv[2])
    log = {'knobs': list(KNOBS), 'fixed': list(FIXED), 'drives': DRIVES,
           'seconds': SECONDS}
    with Pool(2) as pool:
        cross_entropy.search([v[0] for v in KNOBS.values()], [v[1] for v in KNOBS.values()],
                             [v[2] for v in KNOBS.values()], lambda xs: evaluate(pool, xs),
                             settings, seed, generations, out, log, POPULATION, ELITE)


if __name__ == '__main__':
    main(sys.argv[1:])
