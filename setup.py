"""Install the cpg_walker ament_python package with pip or colcon."""

from glob import glob
import os

from setuptools import find_packages
from setuptools import setup

PACKAGE_NAME = 'cpg_walker'
PYTHON_PACKAGES = ('walker_sim', 'cpg_controller', 'gait_supervisor', 'cpg_walker')

# Executables that `ros2 run cpg_walker <name>` starts, each with a shim in shims/.
NODE_EXECUTABLES = {
    'walker_sim': 'cpg_walker.nodes.walker_sim_node:main',
    'cpg_controller': 'cpg_walker.nodes.cpg_controller_node:main',
    'gait_supervisor': 'cpg_walker.nodes.gait_supervisor_node:main',
    'scenario_player': 'cpg_walker.nodes.scenario_player_node:main',
    'bag_recorder': 'cpg_walker.nodes.bag_recorder_node:main',
    'bag_replay': 'cpg_walker.nodes.bag_replay_node:main',
}
# The user command line lives in bin/ only; it is not a node.
USER_EXECUTABLES = {
    'cpg-walker': 'cpg_walker.cli:main',
}

HERE = os.path.dirname(os.path.abspath(__file__))


def files_matching(pattern):
    """Return the regular files matching a glob relative to this directory, sorted.

    Args:
        pattern: glob pattern relative to the directory of this file.

    Returns:
        Relative paths; an empty list when nothing matches yet.
    """
    return sorted(
        os.path.relpath(path, HERE)
        for path in glob(os.path.join(HERE, pattern))
        if os.path.isfile(path)
    )


def data_files():
    """Map install directories (relative to the prefix) to the files installed there.

    pip ignores setup.cfg's install_scripts, so the node executables reach
    lib/<package>/ as shims that exec the console scripts in bin/.

    Returns:
        The data_files list, without entries whose glob matched nothing.
    """
    share = os.path.join('share', PACKAGE_NAME)
    entries = [
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE_NAME]),
        (share, ['package.xml']),
        (os.path.join(share, 'config'), files_matching('config/*.yaml')),
        (os.path.join(share, 'config', 'scenarios'), files_matching('config/scenarios/*.yaml')),
        (os.path.join(share, 'config', 'pushoff'), files_matching('config/pushoff/*.yaml')),
        (os.path.join(share, 'launch'), files_matching('launch/*.launch.py')),
        (os.path.join(share, 'reference'), files_matching('reference/*')),
        (os.path.join('lib', PACKAGE_NAME), ['shims/' + name for name in NODE_EXECUTABLES]),
    ]
    return [(target, files) for target, files in entries if files]


def console_scripts():
    """Return the console_scripts entry points of every executable."""
    executables = {**NODE_EXECUTABLES, **USER_EXECUTABLES}
    return [f'{name} = {target}' for name, target in executables.items()]


setup(
    name=PACKAGE_NAME,
    version='0.1.0',
    packages=find_packages(
        where=HERE,
        include=[name for package in PYTHON_PACKAGES for name in (package, package + '.*')],
    ),
    data_files=data_files(),
    zip_safe=False,
    maintainer='cpg_walker maintainers',
    maintainer_email='maintainers@cpg-walker.invalid',
    description='CPG-driven seven-link bipedal walker with adaptable joint stiffness, on ROS 2',
    license='Apache-2.0',
    python_requires='>=3.11',
    entry_points={'console_scripts': console_scripts()},
)
