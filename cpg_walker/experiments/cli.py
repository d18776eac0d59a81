"""The paper's experiments as topic-driven runs: supervisor config, DDS runs, figures, table.

Subcommands (each reproducible; numbers land in data/experiments/):

    python -m cpg_walker.experiments gait-map [gait_map.py options]
        cpg_walker/experiments/gait_map.py with the CPG of config/cpg.yaml (gait_map.py walks
        the built-in defaults); writes into data/experiments/gait_map unless --out says otherwise.
    python -m cpg_walker.experiments configure [--map DIR]
        reachable region, drive limits and feed-forward grid of config/supervisor.yaml from
        a gait map; the analogue scenarios in config/scenarios/.
    python -m cpg_walker.experiments in-process [NAME...]
        each scenario through cpg_walker.loop.closed_loop with the supervisor, one process.
    python -m cpg_walker.experiments dds [NAME...]
        each scenario as `cpg-walker run NAME --output-dir runs/experiments` over DDS.
    python -m cpg_walker.experiments figures
        `cpg-walker figures` from the latest DDS bags (Figs. 3, 5-8).
    python -m cpg_walker.experiments table
        the README's results block from data/experiments/*.json.
"""

import argparse
import csv
import functools
import json
import math
from pathlib import Path
import subprocess
import sys
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[2]   # the checkout

from cpg_walker.experiments import tables  # noqa: E402

CPG_CONFIG = ROOT / 'config' / 'cpg.yaml'
SUPERVISOR_CONFIG = ROOT / 'config' / 'supervisor.yaml'
SCENARIOS = ROOT / 'config' / 'scenarios'
OUT = ROOT / 'data' / 'experiments'
RUNS = ROOT / 'runs' / 'experiments'
PAPER_SCENARIOS = ('steady_0.46', 'steady_0.83', 'steady_1.15', 'transition_method1',
                   'transition_method2', 'transition_method3')
ANALOGUES = ('steady_slow', 'steady_medium', 'steady_fast', 'transition_analogue_method1',
             'transition_analogue_method2', 'transition_analogue_method3')
ALL = PAPER_SCENARIOS + ANALOGUES


def cpg_params():
    """The CPG parameters the nodes use (config/cpg.yaml)."""
    from cpg_controller.params import load_cpg_params
    return load_cpg_params(CPG_CONFIG)


def gait_map(argv):
    """Run cpg_walker/experiments/gait_map.py's sweep with the CPG of config/cpg.yaml."""
    from cpg_walker.experiments import gait_map as gm
    from cpg_walker.loop import closed_loop

    gm.run = functools.partial(closed_loop.run, cpg_params=cpg_params())
    if '--out' not in argv:
        argv = [*argv, '--out', str(OUT / 'gait_map')]
    sys.argv = ['gait_map.py', *argv]
    gm.main()


def read_map(path):
    """Gait map CSV -> (u_e axis, u_s axis, {name: 2-D array [i_e, j_s]})."""
    rows = list(csv.DictReader(open(path)))
    u_e = sorted({float(r['u_e']) for r in rows})
    u_s = sorted({float(r['u_s']) for r in rows})
    grid = {k: np.full((len(u_e), len(u_s)), np.nan)
            for k in ('speed', 'step_frequency', 'step_length', 'stable')}
    for r in rows:
        i, j = u_e.index(float(r['u_e'])), u_s.index(float(r['u_s']))
        grid['stable'][i, j] = r['stable'] == 'True'
        for k in ('speed', 'step_frequency', 'step_length'):
            grid[k][i, j] = float(r[k]) if r['stable'] == 'True' else np.nan
    return np.array(u_e), np.array(u_s), grid



def region_from_map(u_e, u_s, grid):
    """Drive region, its bounding box, the reachable polygon and the stable points of a
    gait map.

    The drive region is the polygon around the largest connected stable set taken row by
    row (for each u_s the longest run of stable u_e; tables.row_interval_boundary): every
    grid point inside it walked stably. The reachable region is the polygon of the measured
    (V, f) at its vertices, counter-clockwise.
    """
    stable = tables.stable_component(grid['stable'] > 0.5)
    cells = tables.row_interval_boundary(stable)
    drive = [(float(u_e[i]), float(u_s[j])) for i, j in cells]
    ring = [(float(grid['speed'][c]), float(grid['step_frequency'][c])) for c in cells]
    if tables.signed_area(ring) < 0:
        ring, drive = ring[::-1], drive[::-1]
    points = [(float(u_e[i]), float(u_s[j]), float(grid['speed'][i, j]),
               float(grid['step_frequency'][i, j]))
              for i in range(len(u_e)) for j in range(len(u_s)) if stable[i, j]]
    return {'u_e': (min(a for a, _ in drive), max(a for a, _ in drive)),
            'u_s': (min(b for _, b in drive), max(b for _, b in drive)),
            'drive_vertices': drive, 'vertices': ring, 'points': points}


def feed_forward(region, speed_step=0.005, frequency_step=0.01):
    """(V, f) grid -> (u_e, u_s) by linear interpolation over the stable measured points.

    Cells outside the convex hull of the measured (V, f) are null (the supervisor takes
    the nearest measured cell there).
    """
    from scipy.interpolate import LinearNDInterpolator
    pts = np.array(region['points'])
    ring = np.array(region['vertices'])
    speeds = np.round(np.arange(math.floor(ring[:, 0].min() / speed_step) * speed_step,
                                ring[:, 0].max() + speed_step, speed_step), 4)
    freqs = np.round(np.arange(math.floor(ring[:, 1].min() / frequency_step)
                               * frequency_step, ring[:, 1].max() + frequency_step,
                               frequency_step), 4)
    vv, ff = np.meshgrid(speeds, freqs, indexing='ij')
    out = {'speeds': speeds.tolist(), 'step_frequencies': freqs.tolist()}
    for k, name in ((0, 'u_e'), (1, 'u_s')):
        value = LinearNDInterpolator(pts[:, 2:], pts[:, k])(vv, ff)
        out[name] = [[None if not np.isfinite(x) else round(float(x), 4) for x in row]
                     for row in value]
    return out



def _rows(grid):
    return '\n'.join('    - [' + ', '.join('null' if x is None else f'{x:.3f}' for x in row)
                     + ']' for row in grid)


def _flow(values, fmt, indent):
    """A YAML flow list wrapped to lines of at most 99 characters."""
    items, lines, line = [format(v, fmt) for v in values], [], '['
    for k, item in enumerate(items):
        piece = item + (', ' if k < len(items) - 1 else ']')
        if len(line) + len(piece) + indent > 99:
            lines.append(line.rstrip())
            line = ' ' * indent
        line += piece
    return '\n'.join(lines + [line])


def supervisor_yaml(region, table, gains, washout, rates, initial, source):
    """The text of config/supervisor.yaml (every number from the gait map in `source`)."""
    verts = '\n'.join(f'    - [{v:.4f}, {f:.4f}]' for v, f in region['vertices'])
    drive = '\n'.join(f'    - [{a:.4f}, {b:.4f}]' for a, b in region['drive_vertices'])
    (e0, e1), (s0, s1) = region['u_e'], region['u_s']
    return f"""# Gait supervisor (neural signal controller, DESIGN.md section 5).
# Every value is validated at load; an error names this file, the key, the value and the
# allowed range. Absent keys keep the defaults of gait_supervisor/params.py.
# Region, drive limits and feed-forward are written by `python -m cpg_walker.experiments configure`
# from the gait map {source} (config/cpg.yaml); docs/experiments.md.

leg_length: 0.8          # m, l in V/sqrt(g l); paper section 3.1
gravity: 9.81            # m/s^2

initial_target:          # chased until the first message on gait/desired_*
  speed: {initial[0]:<15.4f}# m/s, steady_medium: mid-envelope (docs/experiments.md)
  step_frequency: {initial[1]:<7.4f}# Hz

target_limits:           # requests above these are rejected as absurd (not clipped)
  max_speed: 3.0         # m/s
  max_step_frequency: 4.0  # Hz

gains:                   # discrete PD per heel strike; checked in-process, docs/experiments.md
  speed_p: {gains[0]:<14}# G_pe, u_e per m/s of speed error
  speed_d: {gains[1]:<14}# G_de, u_e per m/s of step-to-step speed change
  frequency_p: {gains[2]:<10}# G_ps, u_s per Hz of step frequency error
  frequency_d: {gains[3]:<10}# G_ds, u_s per Hz of step-to-step frequency change

drive_limits:            # the box around the drive region below
  u_e_min: {e0}
  u_e_max: {e1}
  u_s_min: {s0}
  u_s_max: {s1}
  u_e_max_change: {rates[0]}   # per heel strike: a ramp, not a jump (docs/experiments.md)
  u_s_max_change: {rates[1]}

washout:                 # zero on a periodic gait, damps left/right alternation (DESIGN.md 3)
  enabled: {str(washout[0]).lower()}
  speed_gain: {washout[1]:<11}# u_e per m/s of V(n) - V(n-1), added for one step only
  frequency_gain: {washout[2]:<7}# u_s per Hz of f(n) - f(n-1)

step_limits:             # measured steps outside these are discarded, not used
  min_step_period: 0.2   # s; a second heel strike sooner than this is a duplicate
  max_step_period: 3.0   # s
  max_step_length: 1.5   # m
  contact_timeout: 2.0   # s of sim time the hip may run ahead of foot_contacts before these
                         # count as stale (phase fractions then left out), in one process;
                         # the node judges by 5 s of wall time without a contacts message

# The drive is kept inside this polygon [u_e, u_s] (counter-clockwise): around the stable
# gaits of the map taken row by row (for each u_s the longest run of stable u_e), so that
# every map point inside it walked stably.
drive_region:
  vertices:
{drive}

# Desired (speed, step frequency) outside this polygon are clipped into it with a warning
# (a reachable speed is kept and the step frequency moved; beyond the reachable speeds, the
# nearest boundary point). Vertices [speed m/s, step frequency Hz], counter-clockwise: the
# measured gaits at the drive region's vertices.
reachable_region:
  vertices:
{verts}

# Nominal drive over a grid of desired gaits (rows: speeds m/s, columns: step frequencies Hz),
# the gait map inverted by linear interpolation over its stable points; null = outside
# their convex hull (the nearest measured cell is used there).
feed_forward:
  interpolation: scattered
  speeds: {_flow(table['speeds'], '.3f', 11)}
  step_frequencies: {_flow(table['step_frequencies'], '.2f', 21)}
  u_e:
{_rows(table['u_e'])}
  u_s:
{_rows(table['u_s'])}
"""


def scenario_yaml(name, description, timeline, end_time, comment):
    """The text of a scenario file."""
    lines = [f'# {line}' for line in comment] + [
        f'name: {name}', f'description: {description}',
        f'end_time: {end_time:.1f}        # s, sim time', 'timeline:']
    lines += [f'  - {{time: {t:.1f}, speed: {v:.4f}, step_frequency: {f:.4f}}}'
              + ('   # s, m/s, Hz' if k == 0 else '') for k, (t, v, f) in enumerate(timeline)]
    return '\n'.join(lines) + '\n'


def analogue_scenarios(region):
    """{name: text} of the six analogue scenarios, and the numbers behind them."""
    ring = region['vertices']
    # Start at the paper's 0.56 m/s where the region reaches it (its step frequency moved
    # into the region), else wherever the largest speed ratio fits.
    v_start = tables.PAPER_START[0]
    reachable = tables.frequency_span(ring, v_start) is not None and all(
        np.isfinite(tables.frequency_span(ring, v_start)))
    trans = tables.transition_analogue(ring, start_speed=v_start if reachable else None)
    (v0, f0), out = trans['start'], {}
    for m, (v1, f1) in trans['end'].items():
        share = tables.frequency_share(m)
        comment = [
            f'Nearest reachable analogue of the paper\'s method-{m} transition (section 3.2).',
            f'Paper: 0.56 -> 1.0 m/s, 1.06 -> {tables.PAPER_END_FREQUENCY[m]} Hz: step '
            f'frequency carries {share:.1%} of ln(V1/V0).',
            f'Here the same share over the largest speed ratio from {v0:.2f} m/s whose four',
            'targets lie in the reachable region of config/supervisor.yaml',
            '(`python -m cpg_walker.experiments configure`).']
        desc = (f'{v0:.3f} m/s at {f0:.3f} Hz, at 20 s to {v1:.3f} m/s at {f1:.3f} Hz '
                f'(paper method {m}, scaled)')
        out[f'transition_analogue_method{m}'] = scenario_yaml(
            f'transition_analogue_method{m}', desc,
            [(0.0, v0, f0), (tables.SWITCH_TIME, v1, f1)], tables.END_TIME, comment)
    v_lo = min(v for v, _ in ring)
    v_hi = max(v for v, _ in ring)
    lo, hi = tables.PAPER_STEADY[0], tables.PAPER_STEADY[-1]
    margin = 0.05 * (v_hi - v_lo)
    for label, paper in zip(('slow', 'medium', 'fast'), tables.PAPER_STEADY):
        v = v_lo + margin + (paper - lo) / (hi - lo) * (v_hi - v_lo - 2 * margin)
        f = float(np.mean(tables.frequency_span(ring, v)))
        comment = [f'Nearest reachable analogue of the paper\'s steady {paper} m/s (section 3.1):',
                   'the paper\'s 0.46-1.15 m/s mapped linearly onto the reachable speeds',
                   f'({v_lo:.3f}-{v_hi:.3f} m/s, 5 % margins), at the middle of the reachable',
                   'step frequencies at that speed (config/supervisor.yaml).']
        out[f'steady_{label}'] = scenario_yaml(
            f'steady_{label}', f'Steady walking at {v:.3f} m/s and {f:.3f} Hz for 30 s '
            f'(analogue of {paper} m/s).', [(0.0, v, f)], 30.0, comment)
    return out, trans


def scenario_start(text):
    """(speed, frequency) of the first waypoint of a scenario's YAML text."""
    import yaml
    first = yaml.safe_load(text)['timeline'][0]
    return first['speed'], first['step_frequency']


def configure(args):
    """Write config/supervisor.yaml and the analogue scenarios from a gait map."""
    u_e, u_s, grid = read_map(Path(args.map) / 'gait_map.csv')
    region = region_from_map(u_e, u_s, grid)
    table = feed_forward(region)
    scenarios, trans = analogue_scenarios(region)
    gains = tuple(float(g) for g in args.gains.split(','))
    washout = (args.washout > 0, args.washout, 0.0)
    source = Path(args.map).resolve().relative_to(ROOT)
    rates = tuple(float(r) for r in args.max_change.split(','))
    medium = scenario_start(scenarios['steady_medium'])
    SUPERVISOR_CONFIG.write_text(supervisor_yaml(region, table, gains, washout, rates,
                                                 medium, source))
    for name, text in scenarios.items():
        (SCENARIOS / f'{name}.yaml').write_text(text)
    summary = {'map': str(source), 'drive_box': {'u_e': region['u_e'], 'u_s': region['u_s']},
               'drive_region': region['drive_vertices'],
               'vertices': region['vertices'], 'transition_analogue': {
                   'start': trans['start'], 'end': {str(k): v for k, v in trans['end'].items()},
                   'speed_ratio': trans['end'][1][0] / trans['start'][0]}}
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / 'configuration.json').write_text(json.dumps(summary, indent=1) + '\n')
    print(json.dumps(summary, indent=1))
    return 0




def supervisor_params():
    """config/supervisor.yaml, validated."""
    from gait_supervisor.config import load_supervisor_params
    return load_supervisor_params(SUPERVISOR_CONFIG)


def scenario(name):
    """(path, Scenario) of a scenario name in config/scenarios/."""
    from gait_supervisor.scenarios import load_scenario
    path = SCENARIOS / f'{name}.yaml'
    return path, load_scenario(path)


def chased(params, waypoint):
    """The (speed, frequency) the supervisor chases for a waypoint, and whether clipped."""
    from gait_supervisor.targets import RegionClipper, Target
    target, clipped = RegionClipper(params.reachable_region.vertices).clip(
        Target(waypoint.speed, waypoint.step_frequency))
    return (target.speed, target.step_frequency), clipped


def evaluate(name, step_time, step_length, step_period, fell, reason):
    """Metrics of one run (steady or transition) from its per-step series."""
    params = supervisor_params()
    waypoints = scenario(name)[1].waypoints
    target, clipped = chased(params, waypoints[-1])
    out = {'scenario': name, 'fell': bool(fell), 'reason': reason, 'steps': len(step_time),
           'requested': (waypoints[-1].speed, waypoints[-1].step_frequency),
           'target': target, 'clipped': clipped,
           **tables.steady(step_time, step_length, step_period)}
    out['speed_error'] = out['speed'] - target[0]
    out['frequency_error'] = out['step_frequency'] - target[1]
    if len(waypoints) > 1:
        speed = np.asarray(step_length) / np.asarray(step_period)
        out.update(tables.transition_metrics(step_time, speed, target[0],
                                             waypoints[-1].time))
        before = np.asarray(step_time) <= waypoints[-1].time
        out['initial_step_length'] = float(np.mean(np.asarray(step_length)[before][-5:]))
    out['series'] = {'time': [round(float(x), 4) for x in step_time],
                     'step_length': [round(float(x), 5) for x in step_length],
                     'step_period': [round(float(x), 5) for x in step_period]}
    return out


def in_process_run(name):
    """One scenario through closed_loop with the supervisor; returns its metrics."""
    from cpg_walker.loop.closed_loop import run
    from gait_supervisor.supervisor import GaitSupervisor
    wall = time.perf_counter()
    result = run(None, record_every=0, cpg_params=cpg_params(),
                 supervisor=GaitSupervisor(supervisor_params()), scenario=scenario(name)[1])
    out = evaluate(name, result.strike_time[1:], result.step_length, result.step_period,
                   result.fell, result.reason)
    out['drive'] = [[round(float(a), 4), round(float(b), 4)] for a, b in result.step_drive]
    out['wall_s'] = time.perf_counter() - wall
    return out


def _save(kind, out):
    folder = OUT / kind
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{out['scenario']}.json").write_text(json.dumps(out, indent=1) + '\n')


def _report(kind, out):
    keys = ('speed', 'step_frequency', 'step_length', 'speed_change', 'rise_time',
            'overshoot', 'steps_to_target')
    text = ' '.join(f'{k} {out[k]:.4f}' for k in keys if k in out)
    print(f"{kind} {out['scenario']}: {'FELL ' + out['reason'] if out['fell'] else ''} "
          f"target {out['target'][0]:.3f} m/s {out['target'][1]:.3f} Hz "
          f"(clipped {out['clipped']}): {text}", flush=True)


def in_process(args):
    """All (or the named) scenarios in one process each after the other."""
    for name in args.names:
        out = in_process_run(name)
        _save('in_process', out)
        _report('in-process', out)
    return 0


def _latest_run(name):
    runs = sorted(RUNS.glob(f'*_{name}'), key=lambda p: p.stat().st_mtime)
    return runs[-1] if runs else None


def dds_run(name, wall_limit):
    """`cpg-walker run NAME` over DDS; metrics from its analysis/steps.csv."""
    exe = Path(sys.executable).parent / 'cpg-walker'
    wall = time.perf_counter()
    proc = subprocess.run([str(exe), 'run', name, '--output-dir', str(RUNS), '--wall-limit',
                           str(wall_limit)], capture_output=True, text=True, cwd=ROOT)
    run_dir = _latest_run(name)
    steps = run_dir / 'analysis' / 'steps.csv' if run_dir else None
    fell = [ln for ln in (proc.stdout + proc.stderr).splitlines() if 'fell' in ln]
    if steps is None or not steps.is_file():
        out = evaluate(name, [], [], [], True, fell[0] if fell else 'no analysis')
    else:
        rows = list(csv.DictReader(open(steps)))
        col = (lambda k: [float(r[k]) for r in rows])  # noqa: E731
        out = evaluate(name, col('time_s'), col('step_length_m'), col('period_s'),
                       bool(fell), fell[0] if fell else '')
    out.update(run=str(run_dir.relative_to(ROOT)) if run_dir else '', exit=proc.returncode,
               wall_s=time.perf_counter() - wall,
               stdout_tail=(proc.stdout + proc.stderr).splitlines()[-6:])
    return out


def dds(args):
    """All (or the named) scenarios over DDS, one after the other."""
    RUNS.mkdir(parents=True, exist_ok=True)
    for name in args.names:
        out = dds_run(name, args.wall_limit)
        _save('dds', out)
        _report('dds', out)
    return 0



FIGURE_SETS = (   # (bags, {figure file of cpg-walker figures: name in data/experiments})
    (('steady_slow', 'steady_medium', 'steady_fast'),
     {'joint_curves.png': 'fig3_joint_curves.png'}),
    (('steady_medium',), {'sticks.png': 'fig5_sticks_steady_medium.png'}),
    (('transition_analogue_method1', 'transition_analogue_method2',
      'transition_analogue_method3'),
     {'speed_step_length.png': 'fig6_speed_step_length.png',
      'hip_over_time.png': 'fig8_hip_transitions.png'}),
    (('transition_analogue_method2',), {'sticks.png': 'fig7_sticks_transition_method2.png'}),
    (('transition_method1', 'transition_method2', 'transition_method3'),
     {'speed_step_length.png': 'fig6_paper_targets_speed_step_length.png'}),
)


def figures(args):
    """`cpg-walker figures` on the latest DDS bag of each scenario of each figure set."""
    import shutil
    import tempfile
    exe = Path(sys.executable).parent / 'cpg-walker'
    OUT.mkdir(parents=True, exist_ok=True)
    for names, files in FIGURE_SETS:
        bags = [_latest_run(n) for n in names]
        if any(b is None or not (b / 'bag').is_dir() for b in bags):
            print(f'skipped {names}: no bag for every run', flush=True)
            continue
        with tempfile.TemporaryDirectory() as tmp:
            out, links = Path(tmp) / 'figures', []
            for name, run_dir in zip(names, bags):   # the figures label a bag by its name
                links.append(Path(tmp) / name)
                links[-1].symlink_to(run_dir / 'bag', target_is_directory=True)
            proc = subprocess.run([str(exe), 'figures', *map(str, links), '-o', str(out)],
                                  capture_output=True, text=True)
            if proc.returncode != 0:
                print(f'figures of {names} failed: {proc.stderr.strip()[-400:]}', flush=True)
                continue
            for source, target in files.items():
                shutil.copyfile(out / source, OUT / target)
                print(OUT / target, flush=True)
    return 0


PAPER = {
    'steady_0.46': '0.46 m/s (Fr 0.16)', 'steady_0.83': '0.83 m/s (Fr 0.30)',
    'steady_1.15': '1.15 m/s (Fr 0.41)',
    'transition_method1': '0.56→1.0 m/s, 1.06→1.12 Hz, L 0.53→0.89 m',
    'transition_method2': '0.56→1.0 m/s, 1.06→1.20 Hz, L 0.53→0.83 m',
    'transition_method3': '0.56→1.0 m/s, 1.06→1.26 Hz, L 0.53→0.79 m',
    'steady_slow': 'analogue of 0.46 m/s', 'steady_medium': 'analogue of 0.83 m/s',
    'steady_fast': 'analogue of 1.15 m/s',
    'transition_analogue_method1': 'analogue of method 1 (f ×1.057, L ×1.69)',
    'transition_analogue_method2': 'analogue of method 2 (f ×1.132, L ×1.58)',
    'transition_analogue_method3': 'analogue of method 3 (f ×1.189, L ×1.50)',
}


def _load(kind, name):
    path = OUT / kind / f'{name}.json'
    return json.loads(path.read_text()) if path.is_file() else None


def _outcome(m):
    if m is None:
        return 'not run'
    return f"fell ({m['reason'][:60]})" if m['fell'] else 'walks'


def comparison(kind):
    """Facts about the three transition analogues of one kind of run (or None)."""
    runs = [_load(kind, f'transition_analogue_method{m}') for m in (1, 2, 3)]
    if any(r is None or r['fell'] for r in runs):
        return None
    lengths = [r['step_length'] for r in runs]
    rises = [r['rise_time'] for r in runs]
    return {'final_step_lengths': lengths, 'initial_step_lengths':
            [r['initial_step_length'] for r in runs],
            'order_1_gt_2_gt_3': bool(lengths[0] > lengths[1] > lengths[2]),
            'rise_times': rises,
            'method_1_rises_fastest': bool(rises[0] < min(rises[1:]))}


def table(args):
    """README results block, data/experiments/results.json from the saved runs."""
    rows, results = [], {}
    for name in ALL:
        dds_m, proc_m = _load('dds', name), _load('in_process', name)
        main_m = dds_m or proc_m
        rows.append({'experiment': name, 'paper': PAPER[name],
                     'target': main_m['target'] if main_m else None,
                     'dds': dds_m if dds_m and not dds_m['fell'] else None,
                     'in_process': proc_m if proc_m and not proc_m['fell'] else None,
                     'clipped': bool(main_m and main_m['clipped']),
                     'outcome': f'DDS {_outcome(dds_m)}, in-process {_outcome(proc_m)}'})
        results[name] = {k: {key: v for key, v in m.items() if key != 'series'}
                         if m else None for k, m in (('dds', dds_m), ('in_process', proc_m))}
    facts = {kind: comparison(kind) for kind in ('dds', 'in_process')}
    block = tables.results_table(rows) + '\n' + tables.comparison_text(facts)
    (OUT / 'results.json').write_text(json.dumps({'runs': results, 'transitions': facts},
                                                 indent=1) + '\n')
    readme = ROOT / 'README.md'
    readme.write_text(tables.replace_block(readme.read_text(), block))
    print(block)
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == 'gait-map':
        return gait_map(argv[1:])
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest='command', required=True)
    p = sub.add_parser('configure', help='supervisor.yaml and analogue scenarios from a map')
    p.add_argument('--map', default=str(OUT / 'gait_map'))
    p.add_argument('--gains', default='0.15,0.1,0.8,0.2', help='G_pe,G_de,G_ps,G_ds')
    p.add_argument('--washout', type=float, default=0.0, help='speed washout gain (0 = off)')
    p.add_argument('--max-change', default='0.01,0.01',
                   help='largest u_e,u_s change per heel strike')
    p = sub.add_parser('in-process', help='scenarios through closed_loop, one process')
    p.add_argument('names', nargs='*', default=list(ALL))
    p = sub.add_parser('dds', help='scenarios as cpg-walker run over DDS')
    p.add_argument('names', nargs='*', default=list(ALL))
    p.add_argument('--wall-limit', type=float, default=150.0)
    sub.add_parser('figures', help='cpg-walker figures from the latest DDS bags')
    sub.add_parser('table', help='README results block and data/experiments/results.json')
    args = ap.parse_args(argv)
    return {'configure': configure, 'in-process': in_process, 'dds': dds,
            'figures': figures, 'table': table}[args.command](args)


if __name__ == '__main__':
    sys.exit(main())
