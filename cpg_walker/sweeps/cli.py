"""`cpg-walker sweep ...`: the gait map and the push basin as Dask sweeps.

    cpg-walker sweep gait-map --out DIR [--u-e 0.35 0.70 8] [--u-s 0.80 1.30 11]
        [--duration 40] [--start orbit|ramp] [--multipliers] [--check-substeps 2]
        [--workers N | --scheduler tcp://HOST:PORT] [--retry-failed]
    cpg-walker sweep basin --out DIR [--impulses ...] [--after-strike ...] [--strike 10]
    cpg-walker sweep scenarios --out DIR [NAME ...]
    cpg-walker sweep pushoff --out DIR --target 1.0 [--from pushoff-0.86|best.json]
        [--friction 0.8] [--generations 25] [--population 48] [--elite 8] [--seed 0]
        [--duration 15]

Parameters come from config/cpg.yaml and config/walker.yaml (the source tree's, or an
installed share/cpg_walker's) unless --cpg-config / --walker-config name others.
"""

from __future__ import annotations

import argparse
import dataclasses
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
                           walker, sim, args.check_substeps)
    session = {'grid': {'u_e': u_e, 'u_s': u_s}, 'duration_s': args.duration,
               'start': args.start, 'multipliers': args.multipliers,
               'check_substeps': args.check_substeps}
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


def _pushoff(args) -> int:
    import json

    from cpg_walker.sweeps import pushoff
    from cpg_walker.sweeps.runner import _client, run_sweep
    from cpg_walker.sweeps.store import ResultStore
    from walker_sim import pushoff_gaits
    from walker_sim.errors import ParameterError
    from walker_sim.params import load_walker_config
    walker_path = _config('walker.yaml', args.walker_config)
    walker, sim = load_walker_config(walker_path)
    start = pushoff.start_program(args.start)
    try:
        pushoff_gaits.walker_params(walker, args.friction)
    except ParameterError as err:
        raise SweepError(str(err)) from None
    settings = pushoff.SearchSettings(
        target_speed=args.target, friction=args.friction, duration=args.duration,
        population=args.population, elite=args.elite, generations=args.generations,
        seed=args.seed)
    session = {'search': dataclasses.asdict(settings), 'from': args.start}
    client = cluster = None
    scheduler = args.scheduler
    if args.workers != 0 and not scheduler:  # one LocalCluster for every generation
        client, cluster = _client(args.workers, None, True)
        scheduler = cluster.scheduler_address
    try:
        with ResultStore(args.out, 'pushoff', pushoff.COLUMNS) as store:
            def run(tasks):
                run_sweep(tasks, store, workers=args.workers, scheduler=scheduler,
                          retry_failed=args.retry_failed, session=session,
                          config_files=(walker_path,))
                rows = store.rows()
                return {t.key: rows[t.key] for t in tasks if t.key in rows}
            result = pushoff.search(start, settings, run, walker=walker, sim=sim)
            rows = list(store.rows().values())
    finally:
        if client is not None:
            client.close()
            cluster.close()
    figure = Path(args.out) / 'pushoff.png'
    pushoff.figure(figure, rows)
    best = Path(args.out) / 'best.json'
    best.write_text(json.dumps({'program': {k: getattr(result.best, k) for k in pushoff.KNOBS},
                                'record': result.record, 'search': session}, indent=1,
                               default=str) + '\n')
    print(f'best: {result.record}')
    print(best)
    print(figure)
    return 0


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
    """Add `sweep gait-map`, `sweep basin`, `sweep scenarios` and `sweep pushoff`."""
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
    p.add_argument('--check-substeps', type=int, default=0, metavar='N',
                   help="walk each point again with N RK4 steps per control period; "
                        "'robust': stable both times, speeds within 5 mm/s (0: no check)")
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

    p = kinds.add_parser('pushoff', help='search push-off programs for a target speed')
    p.add_argument('--target', type=float, required=True, help='target speed, m/s')
    p.add_argument('--from', dest='start', default='pushoff-0.86',
                   help='the first mean: a gait of walker_sim.pushoff_gaits, or the best.json '
                   'of an earlier search (to continue in speed from it)')
    p.add_argument('--friction', type=float, default=0.8, help='friction coefficient (0.8)')
    p.add_argument('--generations', type=int, default=25)
    p.add_argument('--population', type=int, default=48)
    p.add_argument('--elite', type=int, default=8)
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--duration', type=float, default=15.0, help='sim s per walk (15)')
    _common(p)
    p.set_defaults(handler=_pushoff)
