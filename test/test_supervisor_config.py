"""Loading config/supervisor.yaml: the shipped file, and clear errors for bad ones."""

from pathlib import Path

import pytest
import yaml

from gait_supervisor.config import load_supervisor_params
from gait_supervisor.control_law import NeuralSignalController
from gait_supervisor.errors import ConfigError

CONFIG = Path(__file__).resolve().parents[1] / 'config' / 'supervisor.yaml'


def test_shipped_config_loads_with_the_starting_point_gains():
    params = load_supervisor_params(CONFIG)
    gains = params.gains
    assert (gains.speed_p, gains.speed_d, gains.frequency_p, gains.frequency_d) == (
        0.3, 0.1, 0.8, 0.2)
    limits = params.drive_limits
    assert (limits.u_e_min, limits.u_e_max, limits.u_s_min, limits.u_s_max) == (
        0.2, 1.0, 0.5, 2.5)
    table = params.feed_forward
    assert (len(table.speeds), len(table.step_frequencies)) == (11, 9)
    assert (params.initial_target.speed, params.initial_target.step_frequency) == (0.56, 1.06)


@pytest.mark.parametrize('speed, frequency', [
    (0.46, 0.96), (0.83, 1.29), (1.15, 1.52), (0.56, 1.06), (1.0, 1.12), (1.0, 1.20),
    (1.0, 1.26)])
def test_shipped_region_contains_every_shipped_scenario_target(speed, frequency):
    controller = NeuralSignalController(load_supervisor_params(CONFIG))
    controller.set_desired_step_frequency(frequency)
    assert not controller.set_desired_speed(speed).clipped


def test_shipped_region_clips_steps_longer_than_0_95_m():
    controller = NeuralSignalController(load_supervisor_params(CONFIG))
    update = controller.set_desired_speed(1.2)   # at 1.06 Hz: a 1.13 m step
    assert update.clipped
    applied = update.applied
    assert applied.speed / applied.step_frequency == pytest.approx(0.95, abs=1e-5)


def write(tmp_path, data):
    path = tmp_path / 'supervisor.yaml'
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return path


@pytest.mark.parametrize('data, message', [
    ({'gains': {'speed_p': -1.0}},
     r'gains\.speed_p = -1\.0 is outside the allowed range \[0\.0, 10\.0\] per m/s'),
    ({'gains': {'speed_p': 'high'}}, r"gains\.speed_p = 'high' is not a number"),
    ({'gains': {'speed_gain': 1.0}}, r"gains has unknown key\(s\) \['speed_gain'\]"),
    ({'drive_limits': {'u_e_min': 1.5}}, r'u_e_min = 1\.5 must be below u_e_max = 1\.0'),
    ({'washout': {'enabled': 'yes'}}, r"washout\.enabled = 'yes' is not a boolean"),
    ({'leg_length': 0.0}, r'leg_length = 0\.0 is outside the allowed range \[0\.1, 3\.0\] m'),
    ({'reachable_region': {'vertices': [[0.3, 0.8], [1.3, 0.8]]}},
     r'reachable_region\.vertices = .* needs at least 3 points'),
    ({'reachable_region': {'vertices': [[0.3, 0.8], [1.3, 'x'], [1.0, 1.0]]}},
     r"reachable_region\.vertices\[1\]\[1\] = 'x' is not a number"),
    ({'feed_forward': {'speeds': [0.3, 0.2], 'step_frequencies': [1.0, 1.2],
                       'u_e': [[0.5, 0.5], [0.5, 0.5]], 'u_s': [[1, 1], [1, 1]]}},
     r'feed_forward\.speeds = \(0\.3, 0\.2\) must be strictly increasing'),
    ({'feed_forward': {'speeds': [0.3, 0.4], 'step_frequencies': [1.0, 1.2],
                       'u_e': [[0.5, 0.5]], 'u_s': [[1, 1], [1, 1]]}},
     r'feed_forward\.u_e must have 2 rows'),
    ({'feed_forward': {'speeds': [0.3, 0.4], 'step_frequencies': [1.0, 1.2],
                       'u_e': [[0.5, None], [0.5, 0.5]], 'u_s': [[1, 1], [1, 1]]}},
     r'feed_forward\.u_e\[0\]\[1\] = nan is outside'),
    ({'initial_target': {'speed': 5.0}},
     r'initial_target\.speed = 5\.0 is outside the allowed range \[0\.0, 3\.0\] m/s'),
    ({'extra': 1}, r"top level has unknown key\(s\) \['extra'\]"),
])
def test_bad_values_name_the_file_key_value_and_range(tmp_path, data, message):
    path = write(tmp_path, data)
    with pytest.raises(ConfigError, match=message) as caught:
        load_supervisor_params(path)
    assert str(caught.value).startswith(str(path))


def test_truncated_or_missing_files_are_clear_errors(tmp_path):
    truncated = write(tmp_path, 'gains:\n  speed_p: [0.3,\n')
    with pytest.raises(ConfigError, match='not valid YAML'):
        load_supervisor_params(truncated)
    with pytest.raises(ConfigError, match='cannot read'):
        load_supervisor_params(tmp_path / 'absent.yaml')
    with pytest.raises(ConfigError, match='expected a mapping'):
        load_supervisor_params(write(tmp_path, '- 1\n- 2\n'))
