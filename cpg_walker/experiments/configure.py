"""`python -m cpg_walker.experiments configure`: config/supervisor.yaml (reachable region,
drive limits, feed-forward grid) and the analogue scenarios, from a gait map."""

import csv
import json
import math
from pathlib import Path

import numpy as np

from cpg_walker.experiments import tables
from cpg_walker.experiments.settings import OUT, ROOT, SCENARIOS, SUPERVISOR_CONFIG


def read_map(path):
    """Gait map CSV -> (u_e axis, u_s axis, {name: 2-D array [i_e, j_s]}).

    'stable' is the map's 'robust' where the map was walked with the integration check
    (`sweep gait-map --check-substeps`: stable with both integrations), else its 'stable'.
    """
    rows = list(csv.DictReader(open(path)))
    u_e = sorted({float(r['u_e']) for r in rows})
    u_s = sorted({float(r['u_s']) for r in rows})
    grid = {k: np.full((len(u_e), len(u_s)), np.nan)
            for k in ('speed', 'step_frequency', 'step_length', 'stable')}
    for r in rows:
        i, j = u_e.index(float(r['u_e'])), u_s.index(float(r['u_s']))
        checked = r.get('robust') in ('True', 'False')
        ok = r['robust' if checked else 'stable'] == 'True'
        grid['stable'][i, j] = ok
        for k in ('speed', 'step_frequency', 'step_length'):
            grid[k][i, j] = float(r[k]) if ok else np.nan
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


def supervisor_yaml(region, table, gains, washout, rates, initial, source,
                    cpg_label='config/cpg.yaml'):
    """The text of config/supervisor.yaml (every number from the gait map in `source`)."""
    verts = '\n'.join(f'    - [{v:.4f}, {f:.4f}]' for v, f in region['vertices'])
    drive = '\n'.join(f'    - [{a:.4f}, {b:.4f}]' for a, b in region['drive_vertices'])
    (e0, e1), (s0, s1) = region['u_e'], region['u_s']
    return f"""# Gait supervisor (neural signal controller, DESIGN.md section 5).
# Every value is validated at load; an error names this file, the key, the value and the
# allowed range. Absent keys keep the defaults of gait_supervisor/params.py.
# Region, drive limits and feed-forward are written by `python -m cpg_walker.experiments configure`
# from the gait map {source} ({cpg_label}); docs/experiments.md.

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
    """Write config/supervisor.yaml and the analogue scenarios from a gait map (or, with
    args.supervisor_out and args.initial, only that supervisor file)."""
    u_e, u_s, grid = read_map(Path(args.map) / 'gait_map.csv')
    region = region_from_map(u_e, u_s, grid)
    table = feed_forward(region)
    out, initial = args.supervisor_out, args.initial
    if not (out and initial):
        scenarios, trans = analogue_scenarios(region)
    gains = tuple(float(g) for g in args.gains.split(','))
    washout = (args.washout > 0, args.washout, 0.0)
    source = Path(args.map).resolve()   # named in the YAML: relative to the checkout if in it
    source = source.relative_to(ROOT) if source.is_relative_to(ROOT) else source
    rates = tuple(float(r) for r in args.max_change.split(','))
    if initial:
        medium = tuple(float(v) for v in initial.split(','))
    else:
        medium = scenario_start(scenarios['steady_medium'])
    text = supervisor_yaml(region, table, gains, washout, rates, medium, source,
                           args.cpg_label)
    if out:   # another configuration: its supervisor file only
        Path(out).write_text(text)
        print(json.dumps({'map': str(source), 'supervisor': str(out),
                          'drive_box': {'u_e': region['u_e'], 'u_s': region['u_s']},
                          'vertices': region['vertices']}, indent=1))
        return 0
    SUPERVISOR_CONFIG.write_text(text)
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
