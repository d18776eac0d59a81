"""cpg_walker.experiments: results table, transition metrics, analogues, the drive rate
limit."""

import math
from pathlib import Path

import numpy as np
import pytest


from cpg_walker.experiments import tables
from gait_supervisor.control_law import NeuralSignalController  # noqa: E402
from gait_supervisor.errors import ConfigError  # noqa: E402
from gait_supervisor.params import DriveLimits, SupervisorParams  # noqa: E402
from gait_supervisor.steps import StepMetrics  # noqa: E402


def synthetic_rows():
    steady = {'speed': 0.5412, 'step_frequency': 1.2031, 'step_length': 0.4498}
    ramp = {'speed': 0.5745, 'step_frequency': 1.2318, 'step_length': 0.4664,
            'rise_time': 2.46, 'overshoot': 0.031, 'steps_to_target': 11.0}
    return [
        {'experiment': 'steady_medium', 'paper': '0.83 m/s', 'target': (0.542, 1.2027),
         'dds': steady, 'in_process': steady, 'outcome': 'walks'},
        {'experiment': 'transition_method2', 'paper': '0.56→1.0 m/s',
         'target': (0.5919, 1.2563), 'clipped': True,
         'dds': None, 'in_process': ramp, 'outcome': 'clipped'},
    ]


def test_results_table_has_one_row_per_experiment_with_its_numbers():
    text = tables.results_table(synthetic_rows())
    lines = text.strip().splitlines()
    assert len(lines) == 4
    assert lines[2] == ('| steady_medium | 0.83 m/s | 0.542 m/s, 1.203 Hz | 0.541, 1.203, 0.450 '
                        '| 0.541, 1.203, 0.450 | — / — / — | walks |')
    assert lines[3] == ('| transition_method2 | 0.56→1.0 m/s | 0.592 m/s, 1.256 Hz (clipped) '
                        '| —, —, — | 0.575, 1.232, 0.466 | 2.5 / 3% / 11 | clipped |')


def test_results_block_is_replaced_between_the_markers_only():
    readme = f'# x\n\n## Results\n{tables.RESULTS_BEGIN}\nold\n{tables.RESULTS_END}\ntail\n'
    out = tables.replace_block(readme, 'new table\n')
    assert out == (f'# x\n\n## Results\n{tables.RESULTS_BEGIN}\nnew table\n'
                   f'{tables.RESULTS_END}\ntail\n')
    assert tables.replace_block(out, 'new table\n') == out
    with pytest.raises(ValueError, match='markers'):
        tables.replace_block('# no markers\n', 'x')


def test_each_configuration_has_its_own_block_and_the_other_is_kept():
    readme = (f'{tables.RESULTS_BEGIN}\nold\n{tables.RESULTS_END}\n'
              '<!-- pushoff-results:begin -->\nold push-off\n<!-- pushoff-results:end -->\n')
    out = tables.replace_block(readme, 'push-off table\n', 'pushoff-results')
    assert out == (f'{tables.RESULTS_BEGIN}\nold\n{tables.RESULTS_END}\n'
                   '<!-- pushoff-results:begin -->\npush-off table\n'
                   '<!-- pushoff-results:end -->\n')
    with pytest.raises(ValueError, match='pushoff-results'):
        tables.replace_block(f'{tables.RESULTS_BEGIN}\n{tables.RESULTS_END}\n', 'x',
                             'pushoff-results')


def test_the_push_off_configuration_names_files_that_load_and_a_readme_block():
    from cpg_walker.experiments.settings import CONFIGURATIONS, PAPER_SCENARIOS, ROOT
    from gait_supervisor.config import load_supervisor_params
    conf = CONFIGURATIONS['pushoff']
    assert conf.scenarios == PAPER_SCENARIOS and conf.out != CONFIGURATIONS[''].out
    assert conf.walker_params()[0].friction_coefficient == 0.8
    assert conf.cpg_params().hip.washout_gain == 0.0
    supervisor = load_supervisor_params(conf.supervisor)
    # its region lies at the push-off gaits' speeds, above the flat-foot gaits' 0.71 m/s
    assert min(v for v, _ in supervisor.reachable_region.vertices) > 0.75
    readme = (ROOT / 'README.md').read_text()
    assert tables.replace_block(readme, 'x\n', conf.marker) != readme


def test_transition_metrics_of_a_first_order_rise():
    # 0.49 m/s until 20 s, then 0.49 + 0.09 (1 - 0.6^k) at the k-th step after it.
    period = 0.84
    time = period * np.arange(1, 48)
    k = np.maximum(0, np.floor((time - 20.0) / period) + 1)
    speed = 0.49 + 0.09 * (1 - 0.6 ** k) * (time > 20.0)
    m = tables.transition_metrics(time, speed, 0.58, tolerance=0.01)
    assert m['initial'] == pytest.approx(0.49)
    assert m['final'] == pytest.approx(0.58, abs=1e-4)
    assert m['overshoot'] == pytest.approx(0.0, abs=1e-3)
    # Stride means, 1 - 0.8 * 0.6^(k-1) of the change, pass 10 % at k = 1 and 90 % at
    # k = 6 (5 periods), and stay within 0.01 m/s of the target from k = 5 on.
    assert m['rise_time'] == pytest.approx(5 * period, abs=1e-9)
    assert m['steps_to_target'] == 4


def test_transition_that_never_settles_has_no_steps_to_target():
    time = 0.84 * np.arange(1, 48)
    speed = np.where(time > 20.0, 0.6 + 0.03 * (-1) ** np.arange(47), 0.49)
    assert math.isnan(tables.transition_metrics(time, speed, 0.55)['steps_to_target'])


def test_frequency_shares_match_the_papers_targets():
    shares = [tables.frequency_share(m) for m in (1, 2, 3)]
    assert shares == pytest.approx([0.0950, 0.2140, 0.2981], abs=1e-4)
    for m, share in zip((1, 2, 3), shares):
        assert 1.06 * (1.0 / 0.56) ** share == pytest.approx(tables.PAPER_END_FREQUENCY[m])


def test_transition_analogue_keeps_the_shares_inside_the_region():
    square = [(0.5, 1.1), (0.6, 1.1), (0.6, 1.3), (0.5, 1.3)]
    out = tables.transition_analogue(square)
    (v0, f0), ends = out['start'], out['end']
    assert ends[1][0] / v0 > 1.15          # nearly the whole 0.5-0.6 m/s span is used
    for m, (v1, f1) in ends.items():
        assert math.log(f1 / f0) / math.log(v1 / v0) == pytest.approx(
            tables.frequency_share(m), rel=1e-9)
        assert tables.inside([(v1, f1)], square)[0]
    assert ends[1][1] < ends[2][1] < ends[3][1]
    fixed = tables.transition_analogue(square, start_speed=0.52)
    assert fixed['start'][0] == 0.52 and fixed['end'][1][0] / 0.52 > 1.1


def test_region_helpers_on_a_gait_map_grid():
    stable = np.array([[1, 1, 0, 0], [1, 1, 1, 0], [1, 1, 1, 0], [0, 0, 0, 1]], bool)
    component = tables.stable_component(stable)
    assert not component[3, 3] and component[:3, :2].all()
    assert tables.largest_rectangle(component) == (0, 2, 0, 1)
    assert tables.rectangle_boundary((0, 2, 0, 1)) == [(0, 0), (1, 0), (2, 0), (2, 1),
                                                        (1, 1), (0, 1)]
    # Row by row (j): the longest run in i of each; up the high ends, down the low ends.
    assert tables.row_interval_boundary(component) == [(2, 0), (2, 1), (2, 2), (1, 2),
                                                       (0, 1), (0, 0)]
    assert tables.frequency_span([(0.5, 1.1), (0.6, 1.1), (0.6, 1.3), (0.5, 1.3)],
                                 0.55) == pytest.approx((1.1, 1.3))


def step(n, speed, frequency):
    period = 1.0 / frequency
    return StepMetrics(index=n, foot=None, t_start=n * period, t_end=(n + 1) * period,
                       step_length=speed * period, step_period=period,
                       step_frequency=frequency, speed=speed, froude=0.0,
                       double_support_fraction=0.3, stance_fraction=math.nan,
                       swing_fraction=math.nan)


def limited_controller(max_change):
    params = SupervisorParams(drive_limits=DriveLimits(u_e_max_change=max_change[0],
                                                       u_s_max_change=max_change[1]))
    return NeuralSignalController(params)


def test_drive_moves_at_most_the_rate_limit_per_heel_strike_and_does_not_wind_up():
    controller = limited_controller((0.01, 0.02))
    start = controller.drive
    drives = [controller.update(step(n, 0.3, 0.9)) for n in range(3)]   # far too slow
    assert [d.u_e - start.u_e for d in drives] == pytest.approx([0.01, 0.02, 0.03])
    assert [d.u_s - start.u_s for d in drives] == pytest.approx([0.02, 0.04, 0.06])
    # On target only the derivative term acts (-0.1 * 0.26 = -0.026 in u_e): the drive
    # goes down one limit step. A wound-up correction (0.3 * 0.26 per step) would push up.
    held = controller.update(step(3, 0.56, 0.9))
    assert held.u_e == pytest.approx(drives[-1].u_e - 0.01, abs=1e-12)


def test_without_a_rate_limit_the_law_is_unchanged():
    limited, free = limited_controller((10.0, 10.0)), NeuralSignalController(SupervisorParams())
    for n, (v, f) in enumerate([(0.3, 0.9), (0.5, 1.0), (0.7, 1.3)]):
        assert limited.update(step(n, v, f)) == free.update(step(n, v, f))


def test_a_reset_takes_the_nominal_drive_at_once():
    controller = limited_controller((0.01, 0.02))
    for n in range(5):
        controller.update(step(n, 0.3, 0.9))
    assert controller.drive.u_e == pytest.approx(0.55)
    drive = controller.reset()
    assert (drive.u_e, drive.u_s) == pytest.approx((0.5, 1.0))


@pytest.mark.parametrize('value', [-0.01, 10.5, math.nan])
def test_bad_rate_limits_are_config_errors(value):
    with pytest.raises(ConfigError, match='u_e_max_change'):
        DriveLimits(u_e_max_change=value)


@pytest.mark.slow
def test_a_short_transition_analogue_in_process_reaches_its_target(tmp_path):
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import run
    from gait_supervisor.config import load_supervisor_params
    from gait_supervisor.scenarios import load_scenario
    from gait_supervisor.supervisor import GaitSupervisor

    repo = Path(__file__).resolve().parents[2]
    shipped = load_scenario(repo / 'config' / 'scenarios' / 'transition_analogue_method2.yaml')
    start, end = shipped.waypoints
    path = tmp_path / 'short.yaml'
    path.write_text(
        'end_time: 26.0\ntimeline:\n'
        f'  - {{time: 0.0, speed: {start.speed}, step_frequency: {start.step_frequency}}}\n'
        f'  - {{time: 10.0, speed: {end.speed}, step_frequency: {end.step_frequency}}}\n')
    supervisor = GaitSupervisor(load_supervisor_params(repo / 'config' / 'supervisor.yaml'))
    result = run(None, record_every=0, supervisor=supervisor, scenario=load_scenario(path),
                 cpg_params=load_cpg_params(repo / 'config' / 'cpg.yaml'))
    assert not result.fell, result.reason
    time, speed = result.strike_time[1:], result.speed
    final = tables.steady(time, result.step_length, result.step_period)
    assert final['speed'] == pytest.approx(end.speed, abs=0.01)             # m/s
    assert final['step_frequency'] == pytest.approx(end.step_frequency, abs=0.02)   # Hz
    before = speed[(time > 6.0) & (time <= 10.0)].mean()
    assert before == pytest.approx(start.speed, abs=0.015)
    # the change itself, not a drift: most of the requested change, made after the switch
    assert final['speed'] - before > 0.8 * (end.speed - start.speed)


def test_a_map_walked_with_the_integration_check_gives_its_robust_points(tmp_path):
    from cpg_walker.experiments.configure import read_map
    head = 'u_e,u_s,stable,speed,step_frequency,step_length'
    rows = ['0.4,1.0,True,0.8,1.2,0.66', '0.4,1.1,True,0.9,1.3,0.69',
            '0.5,1.0,False,0.85,1.25,0.68', '0.5,1.1,True,0.95,1.35,0.70']
    plain, checked = tmp_path / 'plain.csv', tmp_path / 'checked.csv'
    plain.write_text('\n'.join([head, *rows]) + '\n')
    robust = ['True', 'False', 'False', 'True']
    checked.write_text('\n'.join([head + ',robust',
                                  *(f'{r},{b}' for r, b in zip(rows, robust))]) + '\n')
    u_e, u_s, grid = read_map(plain)
    assert grid['stable'].tolist() == [[1.0, 1.0], [0.0, 1.0]]
    _, _, grid = read_map(checked)
    assert grid['stable'].tolist() == [[1.0, 0.0], [0.0, 1.0]]
    assert np.isnan(grid['speed'][0, 1]) and grid['speed'][1, 1] == 0.95


def test_configure_takes_a_map_outside_the_checkout_and_names_it_in_the_supervisor_file(
        tmp_path, capsys):
    import argparse
    import shutil
    from cpg_walker.experiments.configure import configure
    from cpg_walker.experiments.settings import ROOT
    from gait_supervisor.config import load_supervisor_params
    shutil.copytree(ROOT / 'data/experiments/gait_map_pushoff', tmp_path / 'map')
    out = tmp_path / 'supervisor.yaml'
    configure(argparse.Namespace(map=str(tmp_path / 'map'), gains='0.1,0,0.8,0.2',
                                 washout=0.0, max_change='0.01,0.01', supervisor_out=str(out),
                                 cpg_label='config/pushoff/cpg.yaml', initial='0.95,1.30'))
    text = out.read_text()
    assert str(tmp_path / 'map') in text
    # The file it wrote is the shipped one but for the map's name.
    shipped = (ROOT / 'config/pushoff/supervisor.yaml').read_text()
    assert text.replace(str(tmp_path / 'map'), 'data/experiments/gait_map_pushoff') == shipped
    load_supervisor_params(out)
