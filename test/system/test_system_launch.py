"""launch/cpg_walker.launch.py: compiles, and starts what the bringup starts, as it names them.

launch and launch_ros are not installable here, so the file runs against small stand-ins
of the four names it uses, which record what the file asks for.
"""

import ast
import importlib.util
from pathlib import Path
import sys
import types

import pytest

REPO = Path(__file__).resolve().parents[2]
LAUNCH_FILE = REPO / 'launch' / 'cpg_walker.launch.py'


def literal_assignment(path, name):
    """The literal value assigned to a module-level name in a Python file."""
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == name for t in node.targets):
            return ast.literal_eval(node.value)
    raise AssertionError(f'{name} is not assigned in {path}')


def declared_parameters(module_path):
    """Names of the parameters a node file declares, with declare_parameter('<name>', ...) or
    as Param('<name>', ...) of cpg_walker.common.parameters."""
    names = set()
    for node in ast.walk(ast.parse(module_path.read_text())):
        if not (isinstance(node, ast.Call) and node.args
                and isinstance(node.args[0], ast.Constant)):
            continue
        if (isinstance(node.func, ast.Attribute) and node.func.attr == 'declare_parameter') \
                or (isinstance(node.func, ast.Name) and node.func.id == 'Param'):
            names.add(node.args[0].value)
    return names | {'use_sim_time'}


class Recorded:
    """Stand-in of a launch action: keeps its keyword arguments."""

    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


class Configuration:
    """Stand-in of LaunchConfiguration: performs to the value given in the context."""

    def __init__(self, name):
        self.name = name

    def perform(self, context):
        return context[self.name]


@pytest.fixture
def launch_module(monkeypatch):
    launch = types.ModuleType('launch')
    launch.LaunchDescription = lambda actions: list(actions)
    actions = types.ModuleType('launch.actions')
    actions.DeclareLaunchArgument = Recorded
    actions.OpaqueFunction = Recorded
    substitutions = types.ModuleType('launch.substitutions')
    substitutions.LaunchConfiguration = Configuration
    launch_ros = types.ModuleType('launch_ros')
    ros_actions = types.ModuleType('launch_ros.actions')
    ros_actions.Node = Recorded
    for name, module in (('launch', launch), ('launch.actions', actions),
                         ('launch.substitutions', substitutions), ('launch_ros', launch_ros),
                         ('launch_ros.actions', ros_actions)):
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location('cpg_walker_launch', LAUNCH_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(module, 'get_package_share_directory', lambda package: str(REPO))
    return module


def run_launch(module, **overrides):
    """The Node stand-ins the file starts for the given argument values (defaults else)."""
    declared = module.generate_launch_description()
    arguments = {a.args[0]: a.kwargs['default_value'] for a in declared
                 if isinstance(a, Recorded) and 'default_value' in a.kwargs}
    unknown = set(overrides) - set(arguments)
    assert not unknown, f'unknown arguments {unknown}'
    opaque = [a for a in declared if 'function' in a.kwargs]
    assert len(opaque) == 1
    return opaque[0].kwargs['function']({**arguments, **overrides}), arguments


def test_launch_file_compiles():
    compile(LAUNCH_FILE.read_text(), str(LAUNCH_FILE), 'exec')


def test_launch_file_declares_the_arguments_of_the_task(launch_module):
    _, arguments = run_launch(launch_module)
    assert {'scenario', 'walker_params_file', 'cpg_config', 'supervisor_config', 'record',
            'namespace'} <= set(arguments)
    assert arguments['scenario'] == 'transition_method2'
    assert arguments['record'] == 'true'


def test_launch_file_starts_the_bringup_nodes_by_existing_executables(launch_module):
    executables = literal_assignment(REPO / 'setup.py', 'NODE_EXECUTABLES')
    nodes, _ = run_launch(launch_module)
    started = [n.kwargs['executable'] for n in nodes]
    assert started == ['bag_recorder', 'gait_supervisor', 'scenario_player', 'walker_sim',
                       'cpg_controller']
    assert all(n.kwargs['package'] == 'cpg_walker' for n in nodes)
    assert set(started) <= set(executables)
    assert all((REPO / 'shims' / name).is_file() for name in started)


def test_every_parameter_the_launch_file_passes_is_declared_by_its_node(launch_module):
    executables = literal_assignment(REPO / 'setup.py', 'NODE_EXECUTABLES')
    nodes, _ = run_launch(launch_module, bag_output='/tmp/bag', namespace='/w1')
    for node in nodes:
        target = executables[node.kwargs['executable']].split(':')[0]
        source = REPO / (target.replace('.', '/') + '.py')
        passed = {key for params in node.kwargs['parameters'] for key in params}
        assert passed <= declared_parameters(source), (node.kwargs['executable'], passed)
        assert passed, node.kwargs['executable']


def test_namespace_record_and_files_reach_the_nodes(launch_module):
    nodes, _ = run_launch(launch_module, namespace='/w2', record='false',
                          cpg_config='/x/cpg.yaml', walker_params_file='/x/walker.yaml',
                          scenario='steady_0.83')
    by_name = {n.kwargs['executable']: n.kwargs for n in nodes}
    assert 'bag_recorder' not in by_name
    assert {n['namespace'] for n in by_name.values()} == {'w2'}
    assert by_name['cpg_controller']['parameters'][0]['config'] == '/x/cpg.yaml'
    assert by_name['walker_sim']['parameters'][0]['params_file'] == '/x/walker.yaml'
    assert by_name['scenario_player']['parameters'][0]['scenario'] == 'steady_0.83'
    assert by_name['walker_sim']['parameters'][0]['mode'] == 'lockstep'
    for name in ('walker_sim', 'cpg_controller'):   # timed by stamps, not by /clock
        assert 'use_sim_time' not in by_name[name]['parameters'][0]
    for name in ('gait_supervisor', 'scenario_player'):
        assert by_name[name]['parameters'][0]['use_sim_time'] is True
        assert ('/clock', 'clock') in by_name[name]['remappings']


def test_default_files_are_the_installed_configs(launch_module):
    nodes, _ = run_launch(launch_module)
    by_name = {n.kwargs['executable']: n.kwargs['parameters'][0] for n in nodes}
    assert Path(by_name['cpg_controller']['config']) == REPO / 'config' / 'cpg.yaml'
    assert Path(by_name['gait_supervisor']['config']) == REPO / 'config' / 'supervisor.yaml'
    assert 'output' not in by_name['bag_recorder']
