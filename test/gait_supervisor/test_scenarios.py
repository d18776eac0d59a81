"""Scenario files: the shipped ones, validation errors, and playback timing."""

import math
from pathlib import Path

import pytest

from gait_supervisor.errors import ScenarioError
from gait_supervisor.scenarios import load_scenario, resolve_scenario_path, ScenarioPlayer

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / 'config' / 'scenarios'


@pytest.mark.parametrize('name, speed, frequency', [
    ('steady_0.46', 0.46, 0.96), ('steady_0.83', 0.83, 1.29), ('steady_1.15', 1.15, 1.52)])
def test_steady_scenarios_hold_one_target_from_a_constant_walk_ratio(name, speed, frequency):
    scenario = load_scenario(SCENARIOS / f'{name}.yaml')
    assert len(scenario.waypoints) == 1
    waypoint = scenario.waypoints[0]
    assert (waypoint.time, waypoint.speed, waypoint.step_frequency) == (0.0, speed, frequency)
    walk_ratio = 0.56 / 1.06 ** 2   # m s, the paper's transition start point
    assert frequency == pytest.approx(math.sqrt(speed / walk_ratio), abs=0.005)


@pytest.mark.parametrize('method, frequency', [(1, 1.12), (2, 1.20), (3, 1.26)])
def test_transition_scenarios_switch_and_leave_at_least_15_steps(method, frequency):
    scenario = load_scenario(SCENARIOS / f'transition_method{method}.yaml')
    start, switch = scenario.waypoints
    assert (start.time, start.speed, start.step_frequency) == (0.0, 0.56, 1.06)
    assert (switch.speed, switch.step_frequency) == (1.0, frequency)
    assert (scenario.end_time - switch.time) * start.step_frequency >= 15


def write(tmp_path, text):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    return path


@pytest.mark.parametrize('text, message', [
    ('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: -0.2, step_frequency: 1.0}\n',
     r'timeline\[0\]\.speed = -0\.2 is outside the allowed range \[0\.0, 3\.0\] m/s'),
    ('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: .nan, step_frequency: 1.0}\n',
     r'timeline\[0\]\.speed = nan is outside'),
    ('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: 0.5, step_frequency: 0}\n',
     r'timeline\[0\]\.step_frequency = 0 is not allowed'),
    ('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: 0.5, step_frequency: 1.0}\n'
     '  - {time: 0.0, speed: 0.6, step_frequency: 1.0}\n',
     r'timeline\[1\]\.time = 0\.0 must be later than timeline\[0\]\.time = 0\.0'),
    ('end_time: 1.0\ntimeline:\n  - {time: 5.0, speed: 0.5, step_frequency: 1.0}\n',
     r'end_time = 1\.0 is outside the allowed range \[5\.0, 1000000\.0\] s'),
    ('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: 0.5}\n',
     r"timeline\[0\] is missing key\(s\) \['step_frequency'\]"),
    ('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: 0.5, step_frequency: 1.0, x: 1}\n',
     r"timeline\[0\] has unknown key\(s\) \['x'\]"),
    ('end_time: 10.0\ntimeline: []\n', r'timeline = \[\] must be a non-empty list'),
    ('timeline:\n  - {time: 0.0, speed: 0.5, step_frequency: 1.0}\n',
     r"missing key 'end_time'"),
    ('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: 0.5, step_frequency: [1.0,\n',
     'not valid YAML'),
])
def test_bad_scenarios_name_the_file_key_value_and_range(tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError, match=message) as caught:
        load_scenario(path)
    assert str(caught.value).startswith(str(path))


def test_scenario_names_resolve_in_the_share_directory(tmp_path):
    folder = tmp_path / 'share' / 'config' / 'scenarios'
    folder.mkdir(parents=True)
    (folder / 'walk.yaml').write_text('x')
    shares = [tmp_path / 'elsewhere', tmp_path / 'share']
    assert resolve_scenario_path('walk', shares) == folder / 'walk.yaml'
    assert resolve_scenario_path('walk.yaml', shares) == folder / 'walk.yaml'
    direct = SCENARIOS / 'steady_0.46.yaml'
    assert resolve_scenario_path(str(direct)) == direct
    with pytest.raises(ScenarioError, match="scenario 'absent' not found"):
        resolve_scenario_path('absent', shares)


def play(player, times):
    return [(t, w.speed) for t in times if (w := player.tick(t)) is not None]


def test_player_publishes_at_waypoint_times_and_republishes_every_second():
    player = ScenarioPlayer(load_scenario(SCENARIOS / 'transition_method2.yaml'))
    times = [round(0.01 * i, 2) for i in range(2201)]
    published = play(player, times)
    assert published[0] == (0.0, 0.56)
    assert [t for t, _ in published][:3] == [0.0, 1.0, 2.0]
    assert (20.0, 1.0) in published
    assert all(speed == 0.56 for t, speed in published if t < 20.0)
    assert all(speed == 1.0 for t, speed in published if t >= 20.0)
    assert len(published) == 23          # 0, 1, ..., 22 s
    assert player.current.speed == 1.0
    assert not player.finished(39.99) and player.finished(40.0)


def test_player_restarts_when_sim_time_runs_backward():
    player = ScenarioPlayer(load_scenario(SCENARIOS / 'transition_method1.yaml'))
    assert player.tick(25.0).speed == 1.0
    assert player.tick(0.5).speed == 0.56
    assert player.restarts == 1
