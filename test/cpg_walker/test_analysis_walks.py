"""A bag holding several walks (a walker restarted, or reset after a fall) is split into them,
each analysed on its own; a step of implausible period is never reported."""

import json

import numpy as np
import pytest

from cpg_walker import cli
from cpg_walker.analysis.loading import GaitEvent, load_run, load_walks
from cpg_walker.analysis.metrics import implausible_steps, step_table
from cpg_walker.analysis.report import analyze
from cpg_walker.analysis.synthetic import SyntheticGait, write_synthetic_bag
from cpg_walker.common.errors import AnalysisError

FIRST = SyntheticGait(step_length_m=0.5, step_period_s=0.8, n_steps=14, rate_hz=250.0)
#: The restarted walker walks faster, and its sim time starts again from the same time.
SECOND = SyntheticGait(step_length_m=0.6, step_period_s=0.6, n_steps=16, rate_hz=250.0)


@pytest.fixture(scope='module', params=['mcap', 'sqlite3'])
def restart_bag(request, tmp_path_factory):
    path = tmp_path_factory.mktemp('bags') / f'restart_{request.param}'
    write_synthetic_bag(path, (FIRST, SECOND), storage=request.param)
    return path


def test_the_walks_of_a_restart_are_separated_in_recorded_order(restart_bag):
    walks = load_walks(restart_bag)
    assert len(walks.runs) == 2 and 'sim time goes back 1 time(s)' in walks.how
    for run, gait in zip(walks.runs, (FIRST, SECOND)):
        steps = step_table(run)
        assert len(steps['step']) == gait.n_steps - 1
        assert np.allclose(steps['period_s'], gait.step_period_s, atol=1e-6)
        assert np.allclose(steps['step_length_m'], gait.step_length_m, atol=1e-6)
        assert np.all(np.diff(run.joint_t) > 0)


def test_the_whole_bag_as_one_run_gives_no_step_of_implausible_period(restart_bag):
    run = load_run(restart_bag)   # the two walks interleaved by stamp, as analyze read it
    steps = step_table(run)
    assert steps['period_s'].min() >= 0.1 and steps['frequency_hz'].max() <= 10.0
    assert implausible_steps(run) and min(implausible_steps(run)) < 0.1


def test_analyze_reports_each_walk_and_says_how_the_bag_was_split(restart_bag, tmp_path):
    out = analyze(restart_bag, tmp_path / 'out')
    report = (out / 'report.md').read_text()
    assert 'This bag holds 2 walks' in report and 'restarted' in report
    assert '[walk_1/report.md]' in report and '[walk_2/report.md]' in report
    for k, gait in ((1, FIRST), (2, SECOND)):
        walk = json.loads((out / f'walk_{k}' / 'summary.json').read_text())
        assert walk['walk'] == k and walk['walks'] == 2
        speed = walk['summary']['speed_m_s']['mean']
        assert speed == pytest.approx(gait.step_length_m / gait.step_period_s, rel=1e-6)
        assert 'sim time goes back' in (out / f'walk_{k}' / 'report.md').read_text()
    assert json.loads((out / 'summary.json').read_text())['analysed'] == [1, 2]


def test_one_walk_can_be_picked(restart_bag, tmp_path, capsys):
    assert cli.main(['analyze', str(restart_bag), '-o', str(tmp_path / 'two'),
                     '--walk', '2']) == 0
    summary = json.loads((tmp_path / 'two' / 'summary.json').read_text())
    assert summary['walk'] == 2 and summary['steps'] == SECOND.n_steps - 1
    assert 'Walk 2 of the 2' in (tmp_path / 'two' / 'report.md').read_text()
    assert cli.main(['analyze', str(restart_bag), '-o', str(tmp_path / 'x'),
                     '--walk', '3']) == 1
    assert '--walk 3: the bag holds 2 walk(s)' in capsys.readouterr().err
    assert not (tmp_path / 'x').exists()


def test_a_reset_splits_the_bag_at_its_time(tmp_path):
    gait = SyntheticGait(step_length_m=0.5, step_period_s=0.8, n_steps=24, rate_hz=250.0)
    write_synthetic_bag(tmp_path / 'b', gait)
    run = load_run(tmp_path / 'b')
    reset = float(gait.heel_strike_times[11]) + 0.3
    run.events.append(GaitEvent(reset, 'reset', 'left'))
    from cpg_walker.analysis.loading import _by_time
    first, second = _by_time(run, [reset])
    assert first.joint_t[-1] < reset <= second.joint_t[0]
    assert len(step_table(first)['step']) == 11 and len(step_table(second)['step']) == 11


def test_no_plausible_step_is_an_error(tmp_path):
    gait = SyntheticGait(step_period_s=0.05, n_steps=10, rate_hz=1000.0)
    write_synthetic_bag(tmp_path / 'b', gait)
    with pytest.raises(AnalysisError, match=r'none of the 9 steps has a period within'):
        step_table(load_run(tmp_path / 'b'))


def test_repeats_of_the_initial_state_are_one_walk(tmp_path):
    # walker_sim repeats its first state while it waits for a controller (same stamp).
    gait = SyntheticGait(step_length_m=0.5, step_period_s=0.8, n_steps=6, rate_hz=250.0)
    write_synthetic_bag(tmp_path / 'b', gait)
    from rosbags.highlevel import AnyReader
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import get_typestore, Stores
    store = get_typestore(Stores.ROS2_JAZZY)
    with AnyReader([tmp_path / 'b']) as reader:
        messages = [(c.topic, c.msgtype, t, bytes(r)) for c, t, r in reader.messages()]
    first = messages[0][2]
    with Writer(tmp_path / 'repeated', version=9) as writer:
        conns = {}
        for topic, msgtype, _, _ in messages:
            if topic not in conns:
                conns[topic] = writer.add_connection(topic, msgtype, typestore=store)
        starts = [m for m in messages if m[2] == first]
        for _ in range(3):
            for topic, _, stamp, raw in starts:
                writer.write(conns[topic], stamp, raw)
        for topic, _, stamp, raw in messages:
            writer.write(conns[topic], stamp, raw)
    walks = load_walks(tmp_path / 'repeated')
    assert len(walks.runs) == 1 and walks.how == ''
    assert len(step_table(walks.runs[0])['step']) == 5


def test_figures_of_a_restart_bag_use_the_last_walk_or_the_one_asked_for(restart_bag,
                                                                         tmp_path):
    from cpg_walker.analysis.report import make_figures
    lines = []
    paths = make_figures([restart_bag], tmp_path / 'last', log=lines.append)
    assert len(paths) == 4 and any('using the last one' in line for line in lines)
    assert len(make_figures([restart_bag], tmp_path / 'first', walk=1)) == 4
    with pytest.raises(AnalysisError, match='--walk 3: the bag holds 2 walk'):
        make_figures([restart_bag], tmp_path / 'none', walk=3)
    assert not (tmp_path / 'none').exists()
