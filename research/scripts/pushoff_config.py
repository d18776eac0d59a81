"""Write config/pushoff/cpg.yaml: the CPG push-off set searched at 1.00 m/s
(research/data/pushoff/cpg_pushoff_1.00.json, research/notes/orbits.md piece 7) with its
nominal drive set where the drive map (cpg_pushoff_drive_map.py, piece 8) walks the widest
range of speeds by u_s alone.

    python research/scripts/pushoff_config.py
"""

from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))

ROOT = Path(__file__).resolve().parents[2]
NOMINAL = (0.475, 1.0)   # u_e, u_s: the map's column walking 0.84-1.14 m/s by u_s
HEADER = """CPG parameters of the push-off gaits (written by research/scripts/pushoff_config.py;
every key below, with its unit, allowed range and origin). Use it with
config/pushoff/walker.yaml (Coulomb friction 0.8: the push-off gaits slide at toe-off).
The paper's twelve units and feedback with the built-in defaults' programs, the hip washout
off (washout_gain 0), and 19 constants found by a cross-entropy search for a toe-rocker
gait at 1.00 m/s (research/notes/orbits.md, piece 7): every step ends on the stance toe,
the CPG's push-off burst armed at the swing knee's lock. At u_e 0.475 the stiffness drive
u_s alone sets the speed, 0.84 m/s at u_s 0.85 to 1.14 m/s at 1.20 (step 0.70-0.76 m,
1.20-1.50 Hz; research/notes/orbits.md, piece 8). The gait is marginally stable: many
drives next to walking ones fall.""".strip()


def main():
    import json
    import os
    import numpy as np
    os.environ['CPG_BASE'] = 'programs'
    import cpg_pushoff_probe as probe
    from cpg_controller.params import cpg_yaml, load_cpg_params
    data = ROOT / 'research' / 'data' / 'pushoff' / 'cpg_pushoff_1.00.json'
    cpg, _ = probe.params_of(np.array(json.loads(data.read_text())['best']))
    cpg = cpg.with_values(drive={'u_e_nominal': NOMINAL[0], 'u_s_nominal': NOMINAL[1]})
    out = ROOT / 'config' / 'pushoff' / 'cpg.yaml'
    out.write_text(cpg_yaml(cpg, HEADER))
    assert load_cpg_params(out) == cpg
    print(f'wrote {out}')


if __name__ == '__main__':
    main()
