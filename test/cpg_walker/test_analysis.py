"""Analysis of synthetic gaits with known metrics, decoding, human comparison, CLI and errors."""

import shutil

import numpy as np
import pytest
from rosbags.highlevel import AnyReader

from cpg_walker import cli
from cpg_walker.analysis.cdr import decode_batch, joint_state_layout, odometry_layout
from cpg_walker.analysis.curves import (
    PERCENT,
    CycleCurves,
    compare_with_human,
    cycle_curves,
    load_human_reference,
)
from cpg_walker.analysis.kinematics import stick_points
from cpg_walker.analysis.loading import load_run
from cpg_walker.analysis.metrics import step_table, steady_summary
from cpg_walker.analysis.report import analyze, make_figures
from cpg_walker.analysis.synthetic import SyntheticGait, write_synthetic_bag
from cpg_walker.common.errors import BagExistsError, MissingTopicError

GAIT = SyntheticGait(step_length_m=0.5, step_period_s=0.8, n_steps=14, rate_hz=250.0,
                     double_support_fraction=0.2)


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    path = tmp_path_factory.mktemp('bags') / 'steady'
    write_synthetic_bag(path, GAIT)
    return path


@pytest.fixture(scope='module')
def run(bag):
    return load_run(bag)


def test_fast_decoding_equals_the_rosbags_deserializer(bag):
    with AnyReader([bag]) as reader:
        for topic, layout_of in (('/joint_states', joint_state_layout),
                                 ('/odom', odometry_layout)):
            conn = next(c for c in reader.connections if c.topic == topic)
            raws = [bytes(r) for _, _, r in reader.messages(connections=[conn])][:50]
            _, (index,), (fields,) = decode_batch(raws, layout_of)
            msgs = [reader.deserialize(r, conn.msgtype) for r in raws]
            stamps = [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in msgs]
            assert list(fields['stamp']) == stamps
            if topic == '/odom':
                assert fields['pose'][:, 0].tolist() == [m.pose.pose.position.x for m in msgs]
                assert fields['twist'][:, 0].tolist() == [m.twist.twist.linear.x for m in msgs]
            else:
                assert np.array_equal(fields['position'], np.array([m.position for m in msgs]))


def test_steps_of_a_synthetic_gait_have_its_exact_metrics(run):
    steps = step_table(run)
    assert steps['step'].tolist() == list(range(1, 14))
    assert steps['foot'].tolist() == [1, 0] * 6 + [1]
    np.testing.assert_allclose(steps['time_s'], 1.0 + 0.8 * np.arange(1, 14), atol=1e-12)
    np.testing.assert_allclose(steps['step_length_m'], 0.5, atol=1e-12)
    np.testing.assert_allclose(steps['period_s'], 0.8, atol=1e-12)
    np.testing.assert_allclose(steps['speed_m_s'], 0.625, atol=1e-12)
    np.testing.assert_allclose(steps['froude'], 0.625 / np.sqrt(9.81 * 0.8), atol=1e-12)
    np.testing.assert_allclose(steps['double_support_fraction'], 0.2, atol=1e-9)
    assert np.isnan(steps['stance_fraction'][0])
    np.testing.assert_allclose(steps['stance_fraction'][1:], 0.6, atol=1e-9)
    np.testing.assert_allclose(steps['hip_rom_deg'][1:], np.degrees(0.6), rtol=1e-4)
    np.testing.assert_allclose(steps['knee_rom_deg'][1:], np.degrees(0.5), rtol=1e-4)
    np.testing.assert_allclose(steps['ankle_rom_deg'][1:], np.degrees(0.3), rtol=1e-4)
    # at a strike: thighs at 0.3 + 0.05 and -0.3 + 0.05 rad, knees straight, feet along shanks
    heel = 0.8 * (np.sin(0.35) - np.sin(-0.25)) - 0.05 * (np.cos(0.35) - np.cos(-0.25))
    np.testing.assert_allclose(steps['heel_to_heel_m'], heel, atol=1e-9)


def test_toe_off_events_give_the_same_fractions_without_foot_contacts(tmp_path):
    write_synthetic_bag(tmp_path / 'b', GAIT, with_contacts=False)
    steps = step_table(load_run(tmp_path / 'b'))
    np.testing.assert_allclose(steps['double_support_fraction'][1:], 0.2, atol=1e-9)
    np.testing.assert_allclose(steps['stance_fraction'][1:], 0.6, atol=1e-9)


def test_steady_summary_uses_the_last_n_steps(run):
    steps = step_table(run)
    steps['speed_m_s'] = np.arange(13.0)
    mean, sd, n = steady_summary(steps, last_n=4)['speed_m_s']
    assert (mean, n) == (10.5, 4)
    assert sd == pytest.approx(np.std([9, 10, 11, 12], ddof=1))


def test_cycle_curves_follow_the_known_joint_programs(run):
    curves = cycle_curves(run, last_n_steps=10)
    assert curves.n_strides == 10
    np.testing.assert_allclose(curves.mean['hip'], np.degrees(0.3 * np.cos(np.pi * PERCENT / 50)),
                               atol=1e-6)
    np.testing.assert_allclose(curves.sd['hip'], 0.0, atol=1e-9)


def test_human_comparison_of_the_human_curve_itself_is_perfect():
    human = load_human_reference()
    assert human.percent.tolist() == list(range(0, 101, 2))
    shifted = {j: np.interp(PERCENT, human.percent, human.mean[j]) for j in human.mean}
    same = compare_with_human(CycleCurves(shifted, shifted, 3), human)
    assert same['knee']['pearson_r'] == pytest.approx(1.0)
    assert same['knee']['rms_difference_deg'] == pytest.approx(0.0, abs=1e-12)
    plus5 = {j: v + 5.0 for j, v in shifted.items()}
    moved = compare_with_human(CycleCurves(plus5, plus5, 3), human)
    assert moved['hip']['rms_difference_deg'] == pytest.approx(5.0)
    assert moved['ankle']['rom_model_deg'] == pytest.approx(moved['ankle']['rom_human_deg'])
    assert same['hip']['rom_human_deg'] == pytest.approx(34.4 + 7.9)


def test_standing_straight_puts_the_heels_below_and_behind_the_hip():
    points = stick_points(np.array([[1.0, 0.8]]), np.zeros(1), np.zeros((1, 6)))
    np.testing.assert_allclose(points['left_heel'], [[0.95, 0.0]], atol=1e-12)
    np.testing.assert_allclose(points['right_toe'], [[1.15, 0.0]], atol=1e-12)
    np.testing.assert_allclose(points['head'], [[1.0, 1.3]], atol=1e-12)


def test_analyze_writes_every_output_and_a_report(bag, tmp_path):
    out = analyze(bag, tmp_path / 'out', last_n=10)
    names = sorted(p.name for p in out.iterdir())
    assert names == ['columns.md', 'curves.csv', 'human_comparison.csv', 'human_comparison.png',
                     'joint_curves.png', 'report.md', 'speed_step_length.png', 'steps.csv',
                     'sticks.png', 'summary.json']
    assert len((out / 'steps.csv').read_text().splitlines()) == 14
    assert len((out / 'curves.csv').read_text().splitlines()) == 102
    assert '| speed_m_s | 0.625 |' in (out / 'report.md').read_text()
    with pytest.raises(BagExistsError, match='exists already'):
        analyze(bag, out)


def test_analyze_recovers_a_bag_without_metadata(bag, tmp_path):
    shutil.copytree(bag, tmp_path / 'cut')
    (tmp_path / 'cut' / 'metadata.yaml').unlink()
    lines = []
    out = analyze(tmp_path / 'cut', tmp_path / 'out', log=lines.append)
    assert (out / 'steps.csv').read_text().count('\n') == 14
    assert any('was not closed properly' in line for line in lines)
    assert not (tmp_path / 'cut' / 'metadata.yaml').exists()


def test_missing_topics_are_named_and_nothing_is_written(tmp_path):
    write_synthetic_bag(tmp_path / 'b', GAIT, with_events=False)
    with pytest.raises(MissingTopicError, match=r"lacks the topics \['gait_events'\]"):
        analyze(tmp_path / 'b', tmp_path / 'out')
    assert sorted(p.name for p in tmp_path.iterdir()) == ['b']


def test_cli_reports_errors_with_exit_status_1(tmp_path, capsys):
    assert cli.main(['analyze', str(tmp_path / 'nothing'), '-o', str(tmp_path / 'o')]) == 1
    err = capsys.readouterr().err
    assert err == f"cpg-walker analyze: error: bag '{tmp_path}/nothing' does not exist\n"


def test_figures_of_several_bags(bag, tmp_path):
    fast = SyntheticGait(step_length_m=0.6, step_period_s=0.6, n_steps=14, rate_hz=250.0)
    write_synthetic_bag(tmp_path / 'fast', fast)
    paths = make_figures([bag, tmp_path / 'fast'], tmp_path / 'figs')
    assert [p.name for p in paths] == ['hip_over_time.png', 'joint_curves.png',
                                       'speed_step_length.png', 'sticks.png']
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_a_malformed_human_reference_is_refused(tmp_path):
    from cpg_walker.common.errors import ReferenceDataError
    bad = tmp_path / 'ref.json'
    bad.write_text('{"percent": [0, 50, 100], "speed_m_s": 1.26, "source": "x", '
                   '"hip": {"mean": [1, 2], "sd": [1, 1, 1]}, '
                   '"knee": {"mean": [1, 2, 3], "sd": [1, 1, 1]}, '
                   '"ankle": {"mean": [1, 2, 3], "sd": [1, 1, 1]}}')
    with pytest.raises(ReferenceDataError, match='hip.mean has 2 values .* expected 3'):
        load_human_reference(bad)


@pytest.mark.parametrize('text', ['rosbag2_bagfile_information:\n  version: [9\n  x: {\n',
                                  'not a mapping\n', 'rosbag2_bagfile_information:\n  x: 1\n',
                                  ''])
def test_an_unreadable_metadata_yaml_is_said_and_the_storage_file_read(bag, tmp_path, text):
    shutil.copytree(bag, tmp_path / 'bad')
    (tmp_path / 'bad' / 'metadata.yaml').write_text(text)
    lines = []
    out = analyze(tmp_path / 'bad', tmp_path / 'out', log=lines.append)
    assert any('its metadata.yaml is unreadable' in line for line in lines), lines
    good = analyze(bag, tmp_path / 'good')
    assert (out / 'steps.csv').read_text() == (good / 'steps.csv').read_text()
    assert (tmp_path / 'bad' / 'metadata.yaml').read_text() == text   # left as it was


def test_an_unreadable_metadata_yaml_and_storage_file_is_an_error(bag, tmp_path, capsys):
    shutil.copytree(bag, tmp_path / 'bad')
    (tmp_path / 'bad' / 'metadata.yaml').write_text('garbage: [\n')
    storage = next((tmp_path / 'bad').glob('*.mcap'))
    storage.write_bytes(b'not an mcap file at all')
    assert cli.main(['analyze', str(tmp_path / 'bad'), '-o', str(tmp_path / 'o')]) == 1
    err = capsys.readouterr().err
    assert 'is not an MCAP file' in err and 'Traceback' not in err
    assert not (tmp_path / 'o').exists()
