"""`cpg-walker sweep ...`: the gait map and the push basin as Dask sweeps.

    cpg-walker sweep gait-map --out DIR [--u-e 0.35 0.70 8] [--u-s 0.80 1.30 11]
        [--duration 40] [--start orbit|ramp] [--multipliers]
        [--workers N | --scheduler tcp://HOST:PORT] [--retry-failed]
    cpg-walker sweep basin --out DIR [--impulses ...] [--after-strike ...] [--strike 10]
    cpg-walker sweep scenarios --out DIR [NAME ...]

Parameters come from config/cpg.yaml and config/walker.yaml (the source tree's, or an
installed share/cpg_walker's) unless --cpg-config / --walker-config name others.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from cpg_walker.sweeps.core import SweepError

__all__ = ['register']


def _config(name: str, given: Path | None) -> Path:
    if given is not None:
        if not given.is_file():
            raise SweepError(f'{given}: no such config file')
        return given
    from cpg_walker.bringup.launcher import share_directories
    for directory in share_directories():
        if (directory / 'config' / name).is_file():
            return directory / 'config' / name
    raise SweepError(f'config/{name} not found; give it with --{name[:-5]}-config')


def _params(args):
    from cpg_controller.params import load_cpg_params
    from walker_sim.params import load_walker_config
    cpg_path = _config('cpg.yaml', args.cpg_config)
    walker_path = _config('walker.yaml', args.walker_config)
    walker, sim = load_walker_config(walker_path)
    return load_cpg_params(cpg_path), walker, sim, (cpg_path, walker_path)


def _axis(spec) -> list:
    import numpy as np
    first, last, n = spec
    if int(n) != n or n < 1:
        raise SweepError(f'a grid axis needs a whole number of points, got {n}')
    return [float(v) for v in np.round(np.linspace(first, last, int(n)), 6)]


def _run(args, name, module, tasks, session, configs) -> int:
    from cpg_walker.sweeps.runner import run_sweep
    from cpg_walker.sweeps.store import ResultStore
    with ResultStore(args.out, name, module.COLUMNS) as store:
        report = run_sweep(tasks, store, workers=args.workers, scheduler=args.scheduler,
                           retry_failed=args.retry_failed, session=session,
                           config_files=configs)
        rows = [row for key, row in store.rows().items() if key in {t.key for t in tasks}]
    figure = Path(args.out) / f'{name}.png'
    module.figure(figure, rows)
    print(f'{report.ran} points run, {report.skipped} already done, {report.failed} failed '
          f'now; {len(rows)} of {report.total} in the store; {report.wall_s:.1f} s')
    print(store.path)
    print(figure)
    return 0


def _gait_map(args) -> int:
    from cpg_walker.sweeps import gait_map
    cpg, walker, sim, configs = _params(args)
    u_e, u_s = _axis(args.u_e), _axis(args.u_s)
    tasks = gait_map.tasks(u_e, u_s, args.duration, args.start, args.multipliers, cpg,
                           walker, sim)
    session = {'grid': {'u_e': u_e, 'u_s': u_s}, 'duration_s': args.duration,
               'start': args.start, 'multipliers': args.multipliers}
    return _run(args, 'gait_map', gait_map, tasks, session, configs)


def _basin(args) -> int:
    from cpg_walker.sweeps import basin
    cpg, walker, sim, configs = _params(args)
    drive = tuple(args.drive) if args.drive else (cpg.drive.u_e_nominal,
                                                  cpg.drive.u_s_nominal)
    tasks = basin.tasks(args.impulses, args.after_strike, args.strike, args.duration, drive,
                        cpg, walker, sim)
    session = {'grid': {'impulse': args.impulses, 'after_strike': args.after_strike},
               'strike': args.strike, 'duration_s': args.duration, 'drive': drive}
    return _run(args, 'basin', basin, tasks, session, configs)


def _scenarios(args) -> int:
    from cpg_walker.bringup.launcher import load_scenario
    from cpg_walker.sweeps import scenarios
    from gait_supervisor.config import load_supervisor_params
    cpg, walker, sim, configs = _params(args)
    sup_path = _config('supervisor.yaml', args.supervisor_config)
    names = args.names or sorted(p.stem for p in (_config('cpg.yaml', None).parent /
                                                   'scenarios').glob('*.yaml'))
    loaded = [load_scenario(name) for name in names]
    tasks = scenarios.tasks([s for _, s in loaded], load_supervisor_params(sup_path), cpg,
                            walker, sim)
    session = {'scenarios': names}
    return _run(args, 'scenarios', scenarios, tasks, session,
                (*configs, sup_path, *(p for p, _ in loaded)))


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument('--out', type=Path, required=True,
                   help='directory of the results (CSV, provenance JSON, figure); a rerun '
                   'with the same --out resumes')
    p.add_argument('--workers', type=int, default=None,
                   help='LocalCluster worker processes (default: the CPU count; 0: no Dask, '
                   'one after the other in this process)')
    p.add_argument('--scheduler', default=None, metavar='tcp://HOST:PORT',
                   help='an existing Dask scheduler instead of a LocalCluster')
    p.add_argument('--retry-failed', action='store_true',
                   help='run again the points stored with an error')
    p.add_argument('--cpg-config', type=Path, default=None, help='default config/cpg.yaml')
    p.add_argument('--walker-config', type=Path, default=None,
                   help='default config/walker.yaml')


def register(subparsers) -> None:
    """Add `sweep gait-map`, `sweep basin` and `sweep scenarios`."""
    sweep = subparsers.add_parser('sweep', help='many closed-loop runs on Dask (resumable)')
    kinds = sweep.add_subparsers(dest='sweep', required=True, metavar='SWEEP')
    p = kinds.add_parser('gait-map', help='speed, cadence, stability over (u_e, u_s)')
    p.add_argument('--u-e', type=float, nargs=3, default=(0.35, 0.70, 8),
                   metavar=('FIRST', 'LAST', 'N'))
    p.add_argument('--u-s', type=float, nargs=3, default=(0.80, 1.30, 11),
                   metavar=('FIRST', 'LAST', 'N'))
    p.add_argument('--duration', type=float, default=40.0, help='sim s per point (40)')
    p.add_argument('--start', choices=('orbit', 'ramp'), default='orbit',
                   help='orbit state at the drive, or a ramp from the nominal drive')
    p.add_argument('--multipliers', action='store_true',
                   help='largest step-to-step multiplier of each stable point (slower)')
    _common(p)
    p.set_defaults(handler=_gait_map)

    p = kinds.add_parser('basin', help='survival of a push over (impulse, push time)')
    p.add_argument('--impulses', type=float, nargs='+',
                   default=[-8.0, -4.0, -3.0, -2.0, -1.0, 1.0, 2.0, 3.0, 4.0, 8.0],
                   help='N s at the upper body, forward positive')
    p.add_argument('--after-strike', type=float, nargs='+', default=[0.05, 0.2, 0.35],
                   help='s after the heel strike')
    p.add_argument('--strike', type=int, default=10, help='which heel strike (10)')
    p.add_argument('--duration', type=float, default=20.0, help='s walked after the push')
    p.add_argument('--drive', type=float, nargs=2, default=None, metavar=('U_E', 'U_S'),
                   help="default: the CPG config's nominal drive")
    _common(p)
    p.set_defaults(handler=_basin)

    p = kinds.add_parser('scenarios', help='the scenarios (paper experiments) in one process')
    p.add_argument('names', nargs='*', metavar='NAME',
                   help='scenario names or files (default: every config/scenarios/*.yaml)')
    p.add_argument('--supervisor-config', type=Path, default=None,
                   help='default config/supervisor.yaml')
    _common(p)
    p.set_defaults(handler=_scenarios)
