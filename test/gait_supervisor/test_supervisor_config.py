"""Loading config/supervisor.yaml: the shipped file, and clear errors for bad ones."""

import csv
from pathlib import Path

import pytest
import yaml

from gait_supervisor.config import load_supervisor_params
from gait_supervisor.control_law import NeuralSignalController
from gait_supervisor.errors import ConfigError
from gait_supervisor.scenarios import load_scenario
from gait_supervisor.targets import RegionClipper

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / 'config' / 'supervisor.yaml'
SCENARIOS = REPO / 'config' / 'scenarios'
GAIT_MAP = REPO / 'data' / 'experiments' / 'gait_map' / 'gait_map.csv'


def test_shipped_config_loads_with_the_checked_gains():
    # The starting point's G_pe 0.3 overshoots and falls in closed loop with the one-set
    # CPG; 0.15 settles (docs/experiments.md). The other three are the starting point's.
    params = load_supervisor_params(CONFIG)
    gains = params.gains
    assert (gains.speed_p, gains.speed_d, gains.frequency_p, gains.frequency_d) == (
        0.15, 0.1, 0.8, 0.2)
    start = params.initial_target
    controller = NeuralSignalController(params)
    assert not controller.clipped   # the initial target is a reachable gait
    assert (controller.target.speed, controller.target.step_frequency) == (
        start.speed, start.step_frequency)


def _gait_map():
    rows = list(csv.DictReader(open(GAIT_MAP)))
    return {(float(r['u_e']), float(r['u_s'])): r for r in rows}


def test_shipped_drive_region_holds_only_stable_gait_map_points():
    # `python -m cpg_walker.experiments configure` writes it from data/experiments/gait_map.
    params = load_supervisor_params(CONFIG)
    limits, region = params.drive_limits, RegionClipper(params.drive_region.vertices)
    points = _gait_map()
    inside = [r for (u_e, u_s), r in points.items() if region.contains(u_e, u_s)]
    assert len(inside) >= 6
    assert all(r['stable'] == 'True' for r in inside)
    for u_e, u_s in params.drive_region.vertices:   # its corners are map points
        assert points[(u_e, u_s)]['stable'] == 'True'
        assert limits.u_e_min <= u_e <= limits.u_e_max
        assert limits.u_s_min <= u_s <= limits.u_s_max
    assert 0.0 < limits.u_e_max_change <= 0.02 and 0.0 < limits.u_s_max_change <= 0.04


def test_shipped_region_vertices_are_measured_gaits():
    measured = [(float(r['speed']), float(r['step_frequency']))
                for r in _gait_map().values() if r['stable'] == 'True']
    for v, f in load_supervisor_params(CONFIG).reachable_region.vertices:
        assert min(abs(v - a) + abs(f - b) for a, b in measured) < 2e-4


@pytest.mark.parametrize('name', ['steady_slow', 'steady_medium', 'steady_fast',
                                  'transition_analogue_method1', 'transition_analogue_method2',
                                  'transition_analogue_method3'])
def test_shipped_region_contains_every_analogue_scenario_target(name):
    controller = NeuralSignalController(load_supervisor_params(CONFIG))
    for waypoint in load_scenario(SCENARIOS / f'{name}.yaml').waypoints:
        controller.set_desired_step_frequency(waypoint.step_frequency)
        assert not controller.set_desired_speed(waypoint.speed).clipped


@pytest.mark.parametrize('speed, frequency', [
    (0.46, 0.96), (0.83, 1.29), (1.15, 1.52), (0.56, 1.06), (1.0, 1.12), (1.0, 1.20),
    (1.0, 1.26)])
def test_the_papers_targets_are_clipped_into_the_measured_region(speed, frequency):
    params = load_supervisor_params(CONFIG)
    controller = NeuralSignalController(params)
    controller.set_desired_step_frequency(frequency)
    update = controller.set_desired_speed(speed)
    assert update.clipped
    speeds = [v for v, _ in params.reachable_region.vertices]
    assert min(speeds) - 1e-9 <= update.applied.speed <= max(speeds) + 1e-9


def test_the_papers_slowest_gait_keeps_its_speed_and_moves_its_step_frequency():
    # 0.46 m/s is inside the region's speeds; 0.96 Hz is below what the walker takes there.
    controller = NeuralSignalController(load_supervisor_params(CONFIG))
    controller.set_desired_step_frequency(0.96)
    update = controller.set_desired_speed(0.46)
    assert update.clipped and update.applied.speed == 0.46
    assert 1.0 < update.applied.step_frequency < 1.2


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
    ({'drive_region': {'vertices': [[0.3, 0.8], [0.4, 0.8]]}},
     r'drive_region\.vertices = .* needs at least 3 points'),
    ({'drive_region': {'vertices': 'square'}}, r'drive_region\.vertices = .* must be a list'),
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
