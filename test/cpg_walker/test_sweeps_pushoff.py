"""The push-off gait search (cpg_walker.sweeps.pushoff): scoring, a search that resumes from
its store to the same programs, and the command line's refusals."""

import json
import math

import pytest

from cpg_walker import cli
from cpg_walker.sweeps import ResultStore, run_sweep
from cpg_walker.sweeps import pushoff
from cpg_walker.sweeps.core import SweepError
from walker_sim import pushoff_gaits as pg


def _walk(periods, lengths, leads, slides=None, fall=None, clearance=0.02):
    t, steps = 0.0, []
    for i, (p, length, h) in enumerate(zip(periods, lengths, leads)):
        steps.append(pg.StepRecord(t, p, length, h, slides[i] if slides else 0.0, clearance))
        t += p
    return pg.ProgramWalk(tuple(steps), fall, t, ())


def test_a_feasible_walk_costs_its_speed_error_sliding_period_spread_and_low_clearance():
    n = 12
    walk = _walk([0.75] * n, [0.75] * n, [0.15] * n, [0.02] * n)
    rec = pushoff.score(walk, target_speed=0.98)
    assert rec['feasible'] and rec['speed'] == pytest.approx(1.0)
    assert rec['period_spread'] == 0.0 and rec['slide_ms'] == pytest.approx(20.0)
    assert rec['cost'] == pytest.approx(0.02 / 0.01 + 0.02 / 0.010)
    # a swing foot that passes 6 mm above the ground pays for the 4 mm it lacks
    low = pushoff.score(_walk([0.75] * n, [0.75] * n, [0.15] * n, [0.02] * n, clearance=0.006),
                        target_speed=0.98)
    assert low['clearance'] == 0.006
    assert low['cost'] - rec['cost'] == pytest.approx(0.004 / 0.001)


def test_falls_flat_foot_steps_and_short_walks_are_infeasible_and_ranked_by_steps():
    n = 12
    flat = pushoff.score(_walk([0.75] * n, [0.7] * n, [0.15] * (n - 1) + [0.0]), 1.0)
    fell = pushoff.score(_walk([0.75] * n, [0.7] * n, [0.15] * n, fall='bent-knee landing'),
                         1.0)
    short = pushoff.score(_walk([0.75] * 4, [0.7] * 4, [0.15] * 4), 1.0)
    assert not (flat['feasible'] or fell['feasible'] or short['feasible'])
    assert flat['cost'] == 1e4 - 10 * n - (n - 1)
    assert short['cost'] > fell['cost'] and min(flat['cost'], fell['cost']) > 1e3


def test_the_search_resumes_from_its_store_to_the_same_programs(tmp_path):
    settings = pushoff.SearchSettings(target_speed=1.0, duration=2.5, population=4, elite=2,
                                      generations=2, seed=3)
    start = pg.gait('pushoff-1.00')

    def search():
        ran = []
        with ResultStore(tmp_path, 'pushoff', pushoff.COLUMNS) as store:
            def run(tasks):
                ran.append(run_sweep(tasks, store, workers=0).ran)
                rows = store.rows()
                return {t.key: rows[t.key] for t in tasks}
            return pushoff.search(start, settings, run, log=lambda line: None), ran

    first, ran = search()
    assert ran == [4, 4]
    again, ran = search()
    assert ran == [0, 0]
    assert again.best == first.best and again.history == first.history
    # the start program itself is the first point of the first generation
    rows = list(csv_rows(tmp_path))
    assert math.isclose(rows[0]['hip_amplitude'], start.hip_amplitude)


def csv_rows(path):
    with ResultStore(path, 'pushoff', pushoff.COLUMNS) as store:
        return sorted(store.rows().values(), key=lambda r: (r['generation'], r['member']))


def test_bad_search_settings_are_refused():
    with pytest.raises(SweepError, match='elite'):
        pushoff.SearchSettings(target_speed=1.0, population=4, elite=4)
    with pytest.raises(SweepError, match='speed'):
        pushoff.tasks([pg.gait('pushoff-1.00')], -1.0, 0.8, 10.0)
    with pytest.raises(SweepError, match='19'):
        pushoff.program_of([0.1, 0.2])


@pytest.mark.parametrize('extra, message', [
    (['--from', 'pushoff-7'], "--from 'pushoff-7': not a push-off gait (pushoff-0.83"),
    (['--friction', '-1'], 'friction_coefficient'),
])
def test_the_command_line_refuses_an_unknown_start_and_a_bad_friction(tmp_path, capsys,
                                                                      extra, message):
    argv = ['sweep', 'pushoff', '--target', '1.0', '--workers', '0', '--generations', '1',
            '--out', str(tmp_path), *extra]
    assert cli.main(argv) == 1
    assert message in capsys.readouterr().err
    assert not (tmp_path / 'pushoff.csv').exists()


def test_the_command_line_writes_the_best_program_and_continues_from_it(tmp_path, capsys):
    first, second = tmp_path / 'first', tmp_path / 'second'
    argv = ['sweep', 'pushoff', '--target', '1.0', '--workers', '0', '--generations', '1',
            '--population', '3', '--elite', '2', '--duration', '2']
    assert cli.main(argv + ['--out', str(first)]) == 0
    best = json.loads((first / 'best.json').read_text())
    assert set(best['program']) == set(pushoff.KNOBS)
    assert best['record']['generation'] == 0
    assert (first / 'pushoff.png').stat().st_size > 1000
    # a search started from that result: its first point is the best program, as walked
    assert cli.main(argv + ['--out', str(second), '--from', str(first / 'best.json')]) == 0
    start = csv_rows(second)[0]
    assert all(start[k] == best['program'][k] for k in pushoff.KNOBS)


_ALL_BUT_ONE_NAN = json.dumps({'program': {k: (math.nan if k == 'push_ankle' else 0.1)
                                             for k in pushoff.KNOBS}})


@pytest.mark.parametrize('text, message', [
    ('{"program": {"hip_amplitude": 0.2}}', 'KeyError'), ('not json', 'JSONDecodeError'),
    (_ALL_BUT_ONE_NAN, 'not finite')])
def test_a_start_file_that_is_not_a_search_result_is_refused(tmp_path, text, message):
    path = tmp_path / 'best.json'
    path.write_text(text)
    with pytest.raises(SweepError, match=message):
        pushoff.start_program(str(path))
