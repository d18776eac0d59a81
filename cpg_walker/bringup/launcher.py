"""cpg-walker run: every node of one walker in its own process, a bag, then its analysis."""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from cpg_walker.bringup.processes import NodeProcess, child_environment
from cpg_walker.bringup.settings import (
    BringupError,
    CONTROLLER,
    DEFAULT_SCENARIO,
    EXIT_CUT_SHORT,
    MAX_SIM_TIME_MARGIN_S,
    ON_FALL,
    RECORDER,
    SIMULATOR,
    STALL_TIMEOUT_S,
)
from cpg_walker.common.share import data_file, PackageDataError, share_directories

__all__ = ['BringupError', 'CONFIG_FILES', 'NodeSpec', 'command_line', 'config_directory',
           'node_specs', 'register', 'ros_environment']

@dataclass(frozen=True)
class NodeSpec:
    """One node of the run.

    Attributes:
        name: Node name and console script name.
        module: Module whose main(args) runs the node (used without an installed script).
        params: (name, value) parameter pairs passed with -p.
        sim_time: Whether the node runs on walker_sim's clock (use_sim_time:=true).
    """

    name: str
    module: str
    params: tuple[tuple[str, object], ...] = ()
    sim_time: bool = True


def load_scenario(name: str):
    """Find and validate a scenario by path or name; returns (path, Scenario).

    Raises:
        BringupError: Not found, or invalid (the message names file, key, value, range).
    """
    from gait_supervisor.errors import ConfigError
    from gait_supervisor.scenarios import load_scenario as load, resolve_scenario_path

    try:
        path = resolve_scenario_path(name, share_directories()).resolve()
        return path, load(path)
    except ConfigError as err:
        raise BringupError(str(err)) from None


#: The files a configuration directory may hold, and the node parameter each one sets.
CONFIG_FILES = {'walker.yaml': (SIMULATOR, 'params_file'), 'cpg.yaml': (CONTROLLER, 'config'),
                'supervisor.yaml': ('gait_supervisor', 'config')}


def config_directory(name: str) -> dict[str, Path]:
    """The configuration files of a directory, or of a directory of the package's config/
    (e.g. 'pushoff'), checked: {file name: path} for those of CONFIG_FILES it holds.

    Raises:
        BringupError: no such directory, none of the files in it, or an invalid file (the
            message names the file, the key, the value and the allowed range).
    """
    from cpg_controller.errors import CpgParamError
    from cpg_controller.params import load_cpg_params
    from gait_supervisor.config import load_supervisor_params
    from gait_supervisor.errors import ConfigError
    from walker_sim.errors import ParameterError
    from walker_sim.params import load_walker_config
    candidates = [Path(name)] + [d / 'config' / name for d in share_directories()]
    directory = next((d for d in candidates if d.is_dir()), None)
    if directory is None:
        raise BringupError(f'--configs {name}: no such directory, here or in the package\'s '
                           f'config/ ({", ".join(str(c) for c in candidates[1:])})')
    found = {f: (directory / f).resolve() for f in CONFIG_FILES if (directory / f).is_file()}
    if not found:
        raise BringupError(f'--configs {name}: {directory} holds none of '
                           f'{", ".join(CONFIG_FILES)}')
    loaders = {'walker.yaml': load_walker_config, 'cpg.yaml': load_cpg_params,
               'supervisor.yaml': load_supervisor_params}
    for file, path in found.items():
        try:
            loaders[file](path)
        except (CpgParamError, ConfigError, ParameterError) as err:
            raise BringupError(f'--configs {name}: {err}') from None
    return found


def node_specs(scenario: Path, duration_s: float, bag: Path,
               on_fall: str = 'stop', configs: Mapping[str, Path] | None = None
               ) -> list[NodeSpec]:
    """The nodes of a run, in start order.

    The recorder comes first and cpg_controller last: walker_sim in lockstep does not step
    before the controller's first command, so once the recorder is matched with the others'
    writers (cpg_walker.bringup.run waits for that) it misses nothing of the walk.
    `configs` ({file name: path}, config_directory) replaces the package's config files.
    """
    configs = dict(configs or {})
    try:
        configs.setdefault('cpg.yaml', data_file('config', 'cpg.yaml'))
    except PackageDataError as err:
        raise BringupError(str(err)) from None
    own: dict[str, tuple] = {}   # node -> its (parameter, file) pairs
    for file, path in configs.items():
        node, key = CONFIG_FILES[file]
        own[node] = own.get(node, ()) + ((key, str(path)),)
    cpg = list(own.get(CONTROLLER, ()))
    cpg.append(('wait_for_drive', True))   # the supervisor's first drive, before stepping
    return [
        NodeSpec(RECORDER, 'cpg_walker.nodes.bag_recorder_node', (('output', str(bag)),)),
        NodeSpec('gait_supervisor', 'cpg_walker.nodes.gait_supervisor_node',
                 own.get('gait_supervisor', ())),
        NodeSpec('scenario_player', 'cpg_walker.nodes.scenario_player_node',
                 (('scenario', str(scenario)), ('on_end', 'idle'))),
        NodeSpec(SIMULATOR, 'cpg_walker.nodes.walker_sim_node',
                 (('max_sim_time', duration_s + MAX_SIM_TIME_MARGIN_S), ('on_fall', on_fall))
                 + own.get(SIMULATOR, ()), sim_time=False),
        NodeSpec(CONTROLLER, 'cpg_walker.nodes.cpg_controller_node', tuple(cpg),
                 sim_time=False),   # timed by the stamps of the states it answers
    ]


def _ros_value(value: object) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return repr(value)   # always with a '.' or an exponent: a double, not an integer
    return str(value)


def command_line(spec: NodeSpec, bin_dir: Path) -> list[str]:
    """The argv of a node: the console script in bin_dir, else this interpreter on main."""
    script = bin_dir / spec.name
    if script.is_file() and os.access(script, os.X_OK):
        argv = [str(script)]
    else:
        argv = [sys.executable, '-c',
                f'import sys; from {spec.module} import main; sys.exit(main())']
    argv.append('--ros-args')
    params = ((('use_sim_time', True),) if spec.sim_time else ()) + spec.params
    for key, value in params:
        argv += ['-p', f'{key}:={_ros_value(value)}']
    return argv


def ros_environment(environ: Mapping[str, str], pid: int, log_dir: Path) -> dict[str, str]:
    """Variables the run adds to the environment (a user's own settings win).

    ROS_DOMAIN_ID from the pid, discovery on this host only, a log directory when there is
    no HOME/ROS_HOME/ROS_LOG_DIR, this prefix at the end of AMENT_PREFIX_PATH when installed
    there.
    """
    extra = {'PYTHONUNBUFFERED': '1'}
    if not environ.get('ROS_DOMAIN_ID'):
        extra['ROS_DOMAIN_ID'] = str(pid % 100 + 1)
    if not environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE'):
        extra['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    if not any(environ.get(k) for k in ('HOME', 'ROS_HOME', 'ROS_LOG_DIR')):
        extra['ROS_LOG_DIR'] = str(log_dir)
    marker = Path(sys.prefix) / 'share' / 'ament_index' / 'resource_index' / 'packages'
    prefixes = [p for p in environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    if (marker / 'cpg_walker').is_file() and sys.prefix not in prefixes:
        extra['AMENT_PREFIX_PATH'] = os.pathsep.join([*prefixes, sys.prefix])
    return extra


def new_run_directory(root: Path, scenario_name: str) -> Path:
    """Create root/<date>_<time>_<scenario> (with a suffix if that exists already)."""
    stem = f'{time.strftime("%Y%m%d_%H%M%S")}_{scenario_name}'
    try:
        root.mkdir(parents=True, exist_ok=True)
        for attempt in range(1, 100):
            path = root / (stem if attempt == 1 else f'{stem}_{attempt}')
            try:
                path.mkdir()
                return path
            except FileExistsError:
                continue
    except OSError as err:
        raise BringupError(f'cannot create a run directory in {str(root)!r}: {err}') from None
    raise BringupError(f'{str(root)!r} holds 99 runs named {stem!r} already')


def _say(line: str) -> None:
    """Print a progress line; a closed stdout (the reader went away) must not end the run
    before its nodes are stopped, so the line is then dropped."""
    try:
        print(line, flush=True)
    except (BrokenPipeError, ValueError):
        pass


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number') from None
    if not (math.isfinite(value) and 0.0 < value <= 1.0e6):
        raise argparse.ArgumentTypeError(f'{text!r} is not in (0, 1e6]')
    return value


def _handler(args: argparse.Namespace) -> int:
    from cpg_walker.bringup.run import execute, Limits

    path, scenario = load_scenario(args.scenario)
    configs = config_directory(args.configs) if args.configs else {}
    duration = args.duration if args.duration is not None else scenario.end_time
    run_dir = new_run_directory(args.output_dir.absolute(), scenario.name)
    logs = run_dir / 'logs'
    logs.mkdir()
    extra = ros_environment(os.environ, os.getpid(), logs / 'ros')
    os.environ.update(extra)   # the bringup's own listener joins the same domain
    env = child_environment(os.environ, extra)
    bin_dir = Path(sys.executable).parent
    processes = [NodeProcess(s.name, command_line(s, bin_dir), logs / f'{s.name}.log')
                 for s in node_specs(path, duration, run_dir / 'bag', args.on_fall, configs)]
    if configs:
        _say('configuration: ' + ', '.join(str(p) for p in configs.values()))
    _say(f'run {run_dir}: scenario {scenario.name} ({path}), {duration:g} s sim time, '
         f'ROS_DOMAIN_ID={os.environ["ROS_DOMAIN_ID"]}; node logs in {logs}')
    limits = Limits(duration, args.wall_limit, args.on_fall == 'stop')
    return execute(processes, env, run_dir, limits, args.steady_steps, _say)


def register(subparsers) -> None:
    """Add the run subcommand."""
    p = subparsers.add_parser(
        'run', help='start the walker, its controller, supervisor, scenario and recorder',
        description='Start walker_sim, cpg_controller, gait_supervisor, scenario_player and '
                    'bag_recorder as separate processes, play the scenario until its end '
                    '(or a fall), stop them all and analyse the bag.')
    p.add_argument('scenario', nargs='?', default=DEFAULT_SCENARIO,
                   help='scenario file, or a name in config/scenarios '
                        f'(default {DEFAULT_SCENARIO})')
    p.add_argument('--duration', type=_positive, default=None, metavar='S',
                   help="sim seconds to run (default: the scenario's end_time)")
    p.add_argument('--wall-limit', type=_positive, default=None, metavar='S',
                   help='end the run after this many wall seconds of walking (from its first '
                        'step), whatever the sim time; the run then exits with code '
                        f'{EXIT_CUT_SHORT} (default: no limit; a sim time that stops for '
                        f'{STALL_TIMEOUT_S:g} s ends the run)')
    p.add_argument('--on-fall', choices=ON_FALL, default='stop',
                   help="'stop': end the run shortly after a fall (default); 'reset': "
                        'walker_sim starts the walker again and the run goes on')
    p.add_argument('--output-dir', type=Path, default=Path('runs'), metavar='DIR',
                   help='where the run directory <date>_<time>_<scenario> is made '
                        '(default runs)')
    p.add_argument('--configs', default=None, metavar='DIR',
                   help="a directory holding any of walker.yaml, cpg.yaml, supervisor.yaml, "
                        "or the name of one in the package's config/ (e.g. 'pushoff'), "
                        "whose files replace the package's config/ ones")
    p.add_argument('--steady-steps', type=int, default=10, metavar='N',
                   help='steps at the end that the analysis counts as steady (default 10)')
    p.set_defaults(handler=_handler)
