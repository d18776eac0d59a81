"""Write config/pushoff/cpg.yaml: a CPG push-off set with its nominal drive (what
cpg_controller walks without a supervisor) inside the stable part of its gait map
(data/experiments/gait_map_pushoff, research/notes/orbits.md piece 8).

    python research/scripts/pushoff_config.py [BEST.json] [--out PATH]

BEST.json: a cpg_pushoff_robust.py or cpg_pushoff_clean.py result (its 19 constants);
without it the set searched at 1.00 m/s (research/data/pushoff/cpg_pushoff_1.00.json,
piece 7). --out: write PATH instead of config/pushoff/cpg.yaml.
"""

from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))

ROOT = Path(__file__).resolve().parents[2]
NOMINAL = (0.475, 1.0)   # u_e, u_s: the drives the region search walked lie around it
HEADER = """CPG parameters of the push-off gaits, written by research/scripts/pushoff_config.py
from {source}:
every key, with its unit, allowed range, and the built-in value where it
differs. Use with config/pushoff/walker.yaml (Coulomb friction 0.8: the trailing toe slides
before it leaves) and config/pushoff/supervisor.yaml (`cpg-walker run --configs pushoff`).
The paper's twelve units and feedback with the built-in defaults' programs, the hip washout
off, and 19 constants found by cross-entropy searches (research/notes/orbits.md, pieces 7
and 8): every step ends on the stance toe, the CPG's push-off burst armed at the swing
knee's lock. u_s sets the speed, through cadence at a nearly constant step length; the gait
map over (u_e, u_s) is data/experiments/gait_map_pushoff.""".strip()


def main():
    import json
    import os
    import numpy as np
    os.environ['CPG_BASE'] = 'programs'
    import cpg_pushoff_probe as probe
    from cpg_controller.params import cpg_yaml, load_cpg_params
    out = ROOT / 'config' / 'pushoff' / 'cpg.yaml'
    if '--out' in sys.argv:
        at = sys.argv.index('--out')
        out = Path(sys.argv[at + 1]).resolve()
        del sys.argv[at:at + 2]
    if len(sys.argv) > 1:
        import cpg_pushoff_robust as robust
        z = np.array(json.loads(Path(sys.argv[1]).read_text())['best'])
        cpg, _ = probe.params_of(robust.vector(z, NOMINAL))
        source = Path(sys.argv[1]).resolve()
        source = source.relative_to(ROOT) if source.is_relative_to(ROOT) else source
    else:
        data = ROOT / 'research' / 'data' / 'pushoff' / 'cpg_pushoff_1.00.json'
        cpg, _ = probe.params_of(np.array(json.loads(data.read_text())['best']))
        source = data.relative_to(ROOT)
    cpg = cpg.with_values(drive={'u_e_nominal': NOMINAL[0], 'u_s_nominal': NOMINAL[1]})
    out.write_text(cpg_yaml(cpg, HEADER.format(source=source)))
    assert load_cpg_params(out) == cpg
    print(f'wrote {out}')


if __name__ == '__main__':
    main()
