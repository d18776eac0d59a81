"""Launch one walker (walker_sim, cpg_controller, gait_supervisor, scenario_player, recorder).

The same nodes and parameters as `cpg-walker run` (cpg_walker/bringup/launcher.py), for
a full ROS 2 install:
`ros2 launch cpg_walker cpg_walker.launch.py scenario:=steady_0.83 namespace:=w1`.
Arguments: scenario, walker_params_file, cpg_config, supervisor_config, record, bag_output,
namespace, on_fall, max_sim_time. walker_sim owns sim time; it publishes `clock` in the
namespace, so every sim-time node remaps the absolute /clock to the relative `clock`.
docs/system.md describes the arguments.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = 'cpg_walker'
ARGUMENTS = (
    ('scenario', 'transition_method2',
     'scenario file, or a name in share/cpg_walker/config/scenarios'),
    ('walker_params_file', '', "walker YAML for walker_sim ('' = config/walker.yaml)"),
    ('cpg_config', '', "CPG YAML for cpg_controller ('' = config/cpg.yaml)"),
    ('supervisor_config', '', "supervisor YAML ('' = config/supervisor.yaml)"),
    ('record', 'true', "'true': run bag_recorder; 'false': no bag"),
    ('bag_output', '', "new bag directory ('' = bag_<date>_<time> in the working directory)"),
    ('namespace', '', "namespace of every node and topic ('' = none), e.g. 'w1'"),
    ('on_fall', 'stop', "walker_sim after a fall: 'stop' or 'reset'"),
    ('max_sim_time', '0.0', 'sim s after which walker_sim stops (0.0 = unlimited)'),
)
#: Sim-time nodes follow the clock walker_sim publishes in their own namespace.
CLOCK_REMAP = [('/clock', 'clock')]


def _share_file(*parts):
    return os.path.join(get_package_share_directory(PACKAGE), *parts)


def _truthy(text):
    return text.strip().lower() in ('true', '1', 'yes', 'on')


def _nodes(context):
    """The node actions, once the arguments have values."""
    arg = {name: LaunchConfiguration(name).perform(context) for name, _, _ in ARGUMENTS}
    namespace = arg['namespace'].strip('/')
    sim_time = {'use_sim_time': True}

    def node(executable, parameters, remappings=CLOCK_REMAP):
        return Node(package=PACKAGE, executable=executable, name=executable,
                    namespace=namespace, parameters=[parameters], remappings=remappings,
                    output='screen')

    actions = []
    if _truthy(arg['record']):
        recorder = {**sim_time}
        if arg['bag_output']:
            recorder['output'] = arg['bag_output']
        actions.append(node('bag_recorder', recorder))
    actions.append(node('gait_supervisor', {
        **sim_time,
        'config': arg['supervisor_config'] or _share_file('config', 'supervisor.yaml')}))
    actions.append(node('scenario_player', {
        **sim_time, 'scenario': arg['scenario'], 'on_end': 'idle'}))
    actions.append(node('walker_sim', {
        'params_file': arg['walker_params_file'], 'mode': 'lockstep',
        'on_fall': arg['on_fall'], 'max_sim_time': float(arg['max_sim_time'])}, []))
    actions.append(node('cpg_controller', {   # timed by the stamps it answers: no clock
        'config': arg['cpg_config'] or _share_file('config', 'cpg.yaml')}, []))
    return actions


def generate_launch_description():
    """Declare the arguments, then start the five nodes (the recorder only with record)."""
    declared = [DeclareLaunchArgument(name, default_value=default, description=text)
                for name, default, text in ARGUMENTS]
    return LaunchDescription([*declared, OpaqueFunction(function=_nodes)])
