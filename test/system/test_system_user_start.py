"""The nodes started as a user starts them: console scripts, no parameters, a clean
environment, a folder outside the checkout; a speed change on the topics; Ctrl-C."""

import signal
import time

import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from conftest import ProcessGroup, VENV_BIN
from system_harness import Observer

pytestmark = pytest.mark.slow

NODES = ('walker_sim', 'cpg_controller', 'gait_supervisor')
TARGET_SPEED = 0.6   # m/s
TARGET_FREQUENCY = 1.2   # Hz
SPEED_TOL = 0.01
FREQUENCY_TOL = 0.02
SETTLED_STEPS = 4   # consecutive two-step means inside the tolerances
WALK_TIMEOUT_S = 300.0   # wall s for the walk to settle (lockstep runs ~2x real time)


def clean_environment(home, ros_env):
    """`env -i HOME=... PATH=...` plus this test run's ROS isolation, nothing else."""
    env = {'HOME': str(home), 'PATH': '/usr/local/bin:/usr/bin:/bin'}
    for key in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE'):
        env[key] = ros_env[key]
    return env


class StepMetrics:
    """gait/step_metrics as a list of {name: value} dicts, one per step."""

    def __init__(self, observer):
        self.steps = []
        observer.node.create_subscription(JointState, 'gait/step_metrics', self._on_step, 100)

    def _on_step(self, msg):
        self.steps.append(dict(zip(msg.name, msg.position)))

    def settled(self):
        """Whether the last SETTLED_STEPS two-step means are on target."""
        steps = list(self.steps)
        if len(steps) < SETTLED_STEPS + 1:
            return False
        for a, b in zip(steps[-SETTLED_STEPS - 1:-1], steps[-SETTLED_STEPS:]):
            speed = 0.5 * (a['speed'] + b['speed'])
            frequency = 0.5 * (a['step_frequency'] + b['step_frequency'])
            if abs(speed - TARGET_SPEED) > SPEED_TOL or \
                    abs(frequency - TARGET_FREQUENCY) > FREQUENCY_TOL:
                return False
        return True


def test_console_scripts_with_no_parameters_walk_follow_the_topics_and_stop_cleanly(
        ros_env, tmp_path):
    home = tmp_path / 'home'
    home.mkdir()
    outside = tmp_path / 'elsewhere'
    outside.mkdir()
    env = clean_environment(home, ros_env)
    started = {}
    observer = Observer()
    try:
        for name in NODES:
            script = VENV_BIN / name
            assert script.is_file(), f'{script} is not installed: run `make venv`'
            started[name] = ProcessGroup([script], env, tmp_path / f'{name}.log', cwd=outside)
        metrics = StepMetrics(observer)
        observer.wait_for(lambda: len(metrics.steps) >= 3, 180.0,
                          'three steps measured by the supervisor')
        before = metrics.steps[-1]['speed']
        assert abs(before - TARGET_SPEED) > 3 * SPEED_TOL   # the target asks for a change
        for topic, value in (('gait/desired_step_frequency', TARGET_FREQUENCY),
                             ('gait/desired_speed', TARGET_SPEED)):
            pub = observer.publisher(Float64, topic, 10)
            observer.wait_for(lambda: pub.get_subscription_count() > 0, 30.0,
                              f'the supervisor on {topic}')
            pub.publish(Float64(data=value))
        observer.wait_for(metrics.settled, WALK_TIMEOUT_S,
                          f'{TARGET_SPEED} m/s and {TARGET_FREQUENCY} Hz within '
                          f'{SPEED_TOL} m/s and {FREQUENCY_TOL} Hz (last steps: '
                          f'{metrics.steps[-6:]})')
        assert not [e for e in observer.events if e[1] == 'fall']
        walking_at = observer.last_sim_ns
        time.sleep(1.0)
        assert observer.last_sim_ns > walking_at   # still walking when interrupted
        for process in started.values():
            process._signal_group(signal.SIGINT)
        for name, process in started.items():
            code = process.popen.wait(timeout=20.0)
            output = process.output()
            assert code == 0, f'{name} exited {code}:\n{output}'
            assert 'Traceback' not in output and 'FATAL' not in output, output
    finally:
        observer.close()
        for process in started.values():
            process.stop()


def test_each_node_finds_the_package_config_from_its_install_prefix(ros_env, tmp_path):
    # Without AMENT_PREFIX_PATH and outside the checkout: the files under <prefix>/share.
    env = clean_environment(tmp_path, ros_env)
    share = VENV_BIN.parent / 'share' / 'cpg_walker'
    expected = {'walker_sim': share / 'config' / 'walker.yaml',
                'cpg_controller': share / 'config' / 'cpg.yaml',
                'gait_supervisor': share / 'config' / 'supervisor.yaml'}
    for name, path in expected.items():
        process = ProcessGroup([VENV_BIN / name], env, tmp_path / f'{name}.log', cwd=tmp_path)
        try:
            process.wait_for_output(rf'{path}', timeout_s=120.0)
        finally:
            assert process.stop() == 0, process.output()
