"""The cpg-walker command line: analyze, figures, bag-recover (and subcommands of other modules).

A module adds subcommands by defining ``register(subparsers)``, which calls
``subparsers.add_parser(...)`` and sets ``handler=<function(args) -> int>`` with
``set_defaults``; list the module in COMMAND_MODULES. Handlers raise CpgWalkerError subclasses
for errors the user can fix; main prints them and returns 1.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path

from cpg_walker.common.errors import CpgWalkerError

__all__ = ['COMMAND_MODULES', 'build_parser', 'main', 'register']

#: Modules whose register(subparsers) adds subcommands, in help order.
COMMAND_MODULES = (
    'cpg_walker.cli',
    'cpg_walker.bringup.launcher',
    'cpg_walker.sweeps.cli',
)


def _log(line: str) -> None:
    print(f'cpg-walker: {line}', file=sys.stderr, flush=True)


def _analyze(args: argparse.Namespace) -> int:
    from cpg_walker.analysis.report import analyze

    out = args.output or Path(f'{Path(args.bag).absolute()}_analysis')
    result = analyze(args.bag, out, args.steady_steps, args.namespace, _log, args.walk)
    print(result / 'report.md')
    return 0


def _figures(args: argparse.Namespace) -> int:
    from cpg_walker.analysis.report import make_figures

    for path in make_figures(args.bags, args.output, args.steady_steps, args.namespace,
                             args.stick_interval_ms, _log, args.walk):
        print(path)
    return 0


def _recover(args: argparse.Namespace) -> int:
    from cpg_walker.bags.recovery import recover

    if args.in_place and args.output:
        raise CpgWalkerError('bag-recover: give either -o OUT or --in-place, not both')
    result = recover(args.bag, args.output, in_place=args.in_place)
    counts = ', '.join(f'{t}: {n}' for t, n in sorted(result.topic_counts.items()))
    _log(f'recovered {result.message_count} messages ({counts}); last stamp '
         f'{result.end_ns * 1e-9:.3f} s; {result.dropped_bytes} trailing bytes dropped')
    if result.backup is not None:
        _log(f'original kept as {result.backup}')
    print(result.path)
    return 0


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--steady-steps', type=int, default=10, metavar='N',
                        help='steps at the end that count as steady walking (default 10)')
    parser.add_argument('--namespace', default=None,
                        help="namespace of the walker's topics when a bag holds several")
    parser.add_argument('--walk', type=int, default=None, metavar='N',
                        help='the walk to use (1 = first) of a bag that holds several (the '
                             'walker restarted or was reset); analyze: default every walk, '
                             'each on its own; figures: default the last')


def register(subparsers) -> None:
    """Add analyze, figures and bag-recover."""
    p = subparsers.add_parser('analyze', help='metrics, curves, figures and report of one bag')
    p.add_argument('bag', help='rosbag2 bag directory')
    p.add_argument('-o', '--output', type=Path, default=None,
                   help='new output directory (default BAG_analysis)')
    _common(p)
    p.set_defaults(handler=_analyze)

    p = subparsers.add_parser('figures', help='figures comparing several bags')
    p.add_argument('bags', nargs='+', help='rosbag2 bag directories')
    p.add_argument('-o', '--output', type=Path, required=True, help='new output directory')
    p.add_argument('--stick-interval-ms', type=float, default=40.0,
                   help='time between drawn stick figures (ms, default 40)')
    _common(p)
    p.set_defaults(handler=_figures)

    p = subparsers.add_parser('bag-recover', help='rebuild a bag whose recorder was killed')
    p.add_argument('bag', help='rosbag2 bag directory')
    p.add_argument('-o', '--output', type=Path, default=None,
                   help='new bag directory (default BAG_recovered)')
    p.add_argument('--in-place', action='store_true',
                   help='write the rebuilt bag at BAG and keep the original as BAG.bak')
    p.set_defaults(handler=_recover)


def build_parser() -> argparse.ArgumentParser:
    """The full parser with the subcommands of every module in COMMAND_MODULES."""
    parser = argparse.ArgumentParser(
        prog='cpg-walker', description='Run, record and analyse the CPG-driven walker.')
    subparsers = parser.add_subparsers(dest='command', required=True, metavar='COMMAND')
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of cpg-walker; returns the exit status (0 ok, 1 error, 2 usage)."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except CpgWalkerError as err:
        print(f'cpg-walker {args.command}: error: {err}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == '__main__':
    sys.exit(main())
