"""The paper's experiments as topic-driven runs: supervisor config, DDS runs, figures, table.

Subcommands (each reproducible; numbers land in data/experiments/):

    python -m cpg_walker.experiments gait-map [gait_map.py options]
        cpg_walker/experiments/gait_map.py with the CPG of config/cpg.yaml (gait_map.py walks
        the built-in defaults); writes into data/experiments/gait_map unless --out says otherwise.
    python -m cpg_walker.experiments configure [--map DIR] [--gains ...]
            [--supervisor-out FILE --initial V,F --cpg-label FILE]
        reachable region, drive limits and feed-forward grid of config/supervisor.yaml from
        a gait map; the analogue scenarios in config/scenarios/ (with --supervisor-out
        and --initial: that supervisor file only, e.g. config/pushoff/supervisor.yaml).
    python -m cpg_walker.experiments in-process [NAME...] [--configs pushoff]
        each scenario through cpg_walker.loop.closed_loop with the supervisor, one process.
    python -m cpg_walker.experiments dds [NAME...] [--configs pushoff]
        each scenario as `cpg-walker run NAME --output-dir runs/experiments` over DDS.
    python -m cpg_walker.experiments figures [--configs pushoff]
        `cpg-walker figures` from the latest DDS bags (Figs. 3, 5-8).
    python -m cpg_walker.experiments table [--configs pushoff]
        the README's results block from data/experiments/*.json.

--configs pushoff: the push-off gaits' files (config/pushoff/), the paper's six scenarios,
results in data/experiments/pushoff/ and the README's pushoff-results block.
"""

import argparse
import functools
import sys

from cpg_walker.experiments.configure import configure
from cpg_walker.experiments.results import table
from cpg_walker.experiments.runs import dds, figures, in_process
from cpg_walker.experiments.settings import CONFIGURATIONS, cpg_params, OUT


def gait_map(argv):
    """Run cpg_walker/experiments/gait_map.py's sweep with the CPG of config/cpg.yaml."""
    from cpg_walker.experiments import gait_map as gm
    from cpg_walker.loop import closed_loop

    gm.run = functools.partial(closed_loop.run, cpg_params=cpg_params())
    if '--out' not in argv:
        argv = [*argv, '--out', str(OUT / 'gait_map')]
    sys.argv = ['gait_map.py', *argv]
    gm.main()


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
    p.add_argument('--supervisor-out', default=None,
                   help='where the supervisor YAML goes (default config/supervisor.yaml); '
                        'given, the analogue scenarios are not written')
    p.add_argument('--cpg-label', default='config/cpg.yaml',
                   help="the CPG file the map was made with, named in the YAML's header")
    p.add_argument('--initial', default=None, metavar='V,F',
                   help='initial target speed (m/s) and step frequency (Hz); default the '
                        "steady_medium analogue's")
    configs = dict(choices=sorted(CONFIGURATIONS), default='',
                   help="'pushoff': config/pushoff/ and data/experiments/pushoff/ (default: "
                        "the package's config/ and data/experiments/)")
    p = sub.add_parser('in-process', help='scenarios through closed_loop, one process')
    p.add_argument('names', nargs='*', help='default: every scenario of the configuration')
    p.add_argument('--configs', **configs)
    p = sub.add_parser('dds', help='scenarios as cpg-walker run over DDS')
    p.add_argument('names', nargs='*', help='default: every scenario of the configuration')
    p.add_argument('--wall-limit', type=float, default=150.0)
    p.add_argument('--configs', **configs)
    p = sub.add_parser('figures', help='cpg-walker figures from the latest DDS bags')
    p.add_argument('--configs', **configs)
    p = sub.add_parser('table', help='README results block and data/experiments/results.json')
    p.add_argument('--configs', **configs)
    args = ap.parse_args(argv)
    return {'configure': configure, 'in-process': in_process, 'dds': dds,
            'figures': figures, 'table': table}[args.command](args)


if __name__ == '__main__':
    sys.exit(main())
