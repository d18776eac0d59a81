"""`python -m cpg_walker.experiments in-process | dds | figures`: the scenarios in one process
or over DDS, their metrics, and the paper's figures from the DDS bags."""

import csv
import json
from pathlib import Path
import subprocess
import sys
import time

import numpy as np

from cpg_walker.experiments import tables
from cpg_walker.experiments.settings import CONFIGURATIONS, ROOT, SCENARIOS

DEFAULT = CONFIGURATIONS['']


def supervisor_params(conf=DEFAULT):
    """The configuration's supervisor file (config/supervisor.yaml), validated."""
    from gait_supervisor.config import load_supervisor_params
    return load_supervisor_params(conf.supervisor)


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


def evaluate(name, step_time, step_length, step_period, fell, reason, conf=DEFAULT):
    """Metrics of one run (steady or transition) from its per-step series."""
    params = supervisor_params(conf)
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


def in_process_run(name, conf=DEFAULT):
    """One scenario through closed_loop with the supervisor; returns its metrics."""
    from cpg_walker.loop.closed_loop import run
    from gait_supervisor.supervisor import GaitSupervisor
    wall = time.perf_counter()
    walker, sim = conf.walker_params()
    result = run(None, record_every=0, cpg_params=conf.cpg_params(), walker_params=walker,
                 sim=sim, supervisor=GaitSupervisor(supervisor_params(conf)),
                 scenario=scenario(name)[1])
    out = evaluate(name, result.strike_time[1:], result.step_length, result.step_period,
                   result.fell, result.reason, conf)
    out['drive'] = [[round(float(a), 4), round(float(b), 4)] for a, b in result.step_drive]
    out['wall_s'] = time.perf_counter() - wall
    return out


def _save(kind, out, conf=DEFAULT):
    folder = conf.out / kind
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
    conf = CONFIGURATIONS[args.configs]
    for name in args.names or conf.scenarios:
        out = in_process_run(name, conf)
        _save('in_process', out, conf)
        _report('in-process', out)
    return 0


def _latest_run(name, conf=DEFAULT):
    runs = sorted(conf.runs.glob(f'*_{name}'), key=lambda p: p.stat().st_mtime)
    return runs[-1] if runs else None


def dds_run(name, wall_limit, conf=DEFAULT):
    """`cpg-walker run NAME [--configs DIR]` over DDS; metrics from its analysis/steps.csv."""
    exe = Path(sys.executable).parent / 'cpg-walker'
    wall = time.perf_counter()
    configs = ['--configs', str(conf.cpg.parent)] if conf.name else []
    proc = subprocess.run([str(exe), 'run', name, '--output-dir', str(conf.runs),
                           '--wall-limit', str(wall_limit), *configs],
                          capture_output=True, text=True, cwd=ROOT)
    run_dir = _latest_run(name, conf)
    steps = run_dir / 'analysis' / 'steps.csv' if run_dir else None
    fell = [ln for ln in (proc.stdout + proc.stderr).splitlines() if 'fell' in ln]
    if steps is None or not steps.is_file():
        out = evaluate(name, [], [], [], True, fell[0] if fell else 'no analysis', conf=conf)
    else:
        rows = list(csv.DictReader(open(steps)))
        col = (lambda k: [float(r[k]) for r in rows])  # noqa: E731
        out = evaluate(name, col('time_s'), col('step_length_m'), col('period_s'),
                       bool(fell), fell[0] if fell else '', conf)
    out.update(run=str(run_dir.relative_to(ROOT)) if run_dir else '', exit=proc.returncode,
               wall_s=time.perf_counter() - wall,
               stdout_tail=(proc.stdout + proc.stderr).splitlines()[-6:])
    return out


def dds(args):
    """All (or the named) scenarios over DDS, one after the other."""
    conf = CONFIGURATIONS[args.configs]
    conf.runs.mkdir(parents=True, exist_ok=True)
    for name in args.names or conf.scenarios:
        out = dds_run(name, args.wall_limit, conf)
        _save('dds', out, conf)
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


#: The push-off configuration's figures: its runs of the paper's own scenarios.
PUSHOFF_FIGURE_SETS = (
    (('steady_0.83', 'steady_1.15'), {'joint_curves.png': 'fig3_joint_curves.png'}),
    (('steady_0.83',), {'sticks.png': 'fig5_sticks_steady_0.83.png'}),
    (('transition_method1', 'transition_method2', 'transition_method3'),
     {'speed_step_length.png': 'fig6_speed_step_length.png',
      'hip_over_time.png': 'fig8_hip_transitions.png'}),
    (('transition_method2',), {'sticks.png': 'fig7_sticks_transition_method2.png'}),
)


def figures(args):
    """`cpg-walker figures` on the latest DDS bag of each scenario of each figure set."""
    import shutil
    import tempfile
    conf = CONFIGURATIONS[args.configs]
    sets = PUSHOFF_FIGURE_SETS if conf.name == 'pushoff' else FIGURE_SETS
    exe = Path(sys.executable).parent / 'cpg-walker'
    conf.out.mkdir(parents=True, exist_ok=True)
    for names, files in sets:
        bags = [_latest_run(n, conf) for n in names]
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
                shutil.copyfile(out / source, conf.out / target)
                print(conf.out / target, flush=True)
    return 0
