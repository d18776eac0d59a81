"""`python -m cpg_walker.experiments table`: the README's results block and
data/experiments/results.json from the saved runs."""

import json

from cpg_walker.experiments import tables
from cpg_walker.experiments.settings import CONFIGURATIONS, ROOT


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


def _load(kind, name, conf=CONFIGURATIONS['']):
    path = conf.out / kind / f'{name}.json'
    return json.loads(path.read_text()) if path.is_file() else None


def _outcome(m):
    if m is None:
        return 'not run'
    return f"fell ({m['reason'][:60]})" if m['fell'] else 'walks'


def comparison(kind, conf=CONFIGURATIONS['']):
    """Facts about the three transitions (the analogues with the package's config/, else
    the paper's own) of one kind of run (or None)."""
    stem = 'transition_method' if conf.name else 'transition_analogue_method'
    runs = [_load(kind, f'{stem}{m}', conf) for m in (1, 2, 3)]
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
    """README results block, data/experiments/results.json from the saved runs (of the
    configuration args.configs: its block and its results folder)."""
    conf = CONFIGURATIONS[args.configs]
    rows, results = [], {}
    for name in conf.scenarios:
        dds_m, proc_m = _load('dds', name, conf), _load('in_process', name, conf)
        main_m = dds_m or proc_m
        rows.append({'experiment': name, 'paper': PAPER[name],
                     'target': main_m['target'] if main_m else None,
                     'dds': dds_m if dds_m and not dds_m['fell'] else None,
                     'in_process': proc_m if proc_m and not proc_m['fell'] else None,
                     'clipped': bool(main_m and main_m['clipped']),
                     'outcome': f'DDS {_outcome(dds_m)}, in-process {_outcome(proc_m)}'})
        results[name] = {k: {key: v for key, v in m.items() if key != 'series'}
                         if m else None for k, m in (('dds', dds_m), ('in_process', proc_m))}
    facts = {kind: comparison(kind, conf) for kind in ('dds', 'in_process')}
    block = tables.results_table(rows) + '\n' + tables.comparison_text(facts)
    (conf.out / 'results.json').write_text(json.dumps({'runs': results, 'transitions': facts},
                                                 indent=1) + '\n')
    readme = ROOT / 'README.md'
    readme.write_text(tables.replace_block(readme.read_text(), block, conf.marker))
    print(block)
    return 0
