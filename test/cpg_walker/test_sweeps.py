"""Sweeps on Dask: equal to the serial loop point for point, resumable, failures recorded."""

import hashlib
import json
import math
from pathlib import Path
import subprocess
import sys

import pytest

from conftest import source_environment

from cpg_controller.params import CpgParams
from cpg_walker import cli
from cpg_walker.sweeps import ResultStore, Task, run_serial, run_sweep
from cpg_walker.sweeps import basin, gait_map
from cpg_walker.sweeps.core import SweepError


def same(a, b):
    """Equal values, NaN equal to NaN, a float equal to its CSV text read back."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def test_a_point_key_is_a_hash_of_canonical_inputs():
    task = Task('m:f', {'b': 'x', 'a': 1.5, 't': (1, 2)})
    text = '{"function":"m:f","inputs":{"a":1.5,"b":"x","t":[1,2]}}'
    assert task.key == hashlib.sha256(text.encode()).hexdigest()[:16]
    assert Task('m:f', {'a': 1.5, 'b': 'x', 't': [1, 2]}).key == task.key
    assert Task('m:f', {'a': math.nextafter(1.5, 2.0), 'b': 'x', 't': (1, 2)}).key != task.key
    stiff = CpgParams().with_values(hip={'stiffness': CpgParams().hip.stiffness + 1.0})
    assert Task('m:f', {'cpg': CpgParams()}).key == Task('m:f', {'cpg': CpgParams()}).key
    assert Task('m:f', {'cpg': CpgParams()}).key != Task('m:f', {'cpg': stiff}).key
    with pytest.raises(SweepError):
        Task('m:f', {'x': object()})


def in_fresh_interpreter(body, tmp_path):
    """Run body(tmp_path) of this module in a child interpreter. A Dask cluster leaves
    threads and its event loop running in the process that made it; in the pytest process
    they slowed the system tests that came after them enough to fail them."""
    here = Path(__file__).parent   # this module, and the suite's helpers one folder up
    code = (f'import sys, pathlib; sys.path[:0] = [{str(here)!r}, {str(here.parent)!r}]; '
            f'import test_sweeps; test_sweeps.{body.__name__}(pathlib.Path({str(tmp_path)!r}))')
    result = subprocess.run([sys.executable, '-c', code], env=source_environment(),
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_cluster_gives_the_serial_results_point_for_point(tmp_path):
    in_fresh_interpreter(cluster_gives_the_serial_results, tmp_path)


def cluster_gives_the_serial_results(tmp_path):
    tasks = gait_map.tasks([0.45, 0.5], [0.95, 1.05], duration=3.0)
    serial = run_serial(tasks)
    assert all(not r['error'] and r['distance'] > 0.5 for r in serial)
    assert len({r['distance'] for r in serial}) == 4   # the drive matters
    with ResultStore(tmp_path, 'gait_map', gait_map.COLUMNS) as store:
        report = run_sweep(tasks, store, workers=2, processes=False)
        rows = store.rows()
    assert (report.ran, report.failed, report.skipped) == (4, 0, 0)
    for want in serial:
        got = rows[want['key']]
        for field in gait_map.OUTPUTS + ('u_e', 'u_s', 'duration'):
            assert same(got[field], want[field]), (field, got[field], want[field])
    # The in-memory records too, before any CSV round trip.
    by_key = {r['key']: r for r in report.records}
    assert all(same(by_key[w['key']]['distance'], w['distance']) for w in serial)


def test_an_interrupted_sweep_resumes_with_only_the_rest(tmp_path):
    in_fresh_interpreter(interrupted_sweep_resumes, tmp_path)


def interrupted_sweep_resumes(tmp_path):
    tasks = gait_map.tasks([0.45, 0.5, 0.55], [1.0], duration=0.4)

    def stop_after_two(record, report):
        if report.ran == 2:
            raise KeyboardInterrupt

    with ResultStore(tmp_path, 'gait_map', gait_map.COLUMNS) as store:
        with pytest.raises(KeyboardInterrupt):
            run_sweep(tasks, store, workers=1, processes=False, on_record=stop_after_two)
        first = set(store.rows())
    assert len(first) == 2
    with open(tmp_path / 'gait_map.csv', 'a') as f:
        f.write('deadbeefdeadbeef,0.6,1.0')   # a row torn by a kill
    with ResultStore(tmp_path, 'gait_map', gait_map.COLUMNS) as store:
        report = run_sweep(tasks, store, workers=1, processes=False)
        rows = store.rows()
    assert (report.skipped, report.ran) == (2, 1)
    assert {r['key'] for r in report.records} == {t.key for t in tasks} - first
    lines = (tmp_path / 'gait_map.csv').read_text().splitlines()
    assert len(lines) == 4 and 'deadbeef' not in ''.join(lines)
    assert set(rows) == {t.key for t in tasks}
    sessions = json.loads((tmp_path / 'gait_map.provenance.json').read_text())['sessions']
    assert [s['to_run'] for s in sessions] == [3, 1]


def test_a_failing_point_is_recorded_with_its_error_and_not_rerun(tmp_path):
    tasks = gait_map.tasks([-1.0, 0.5], [1.0], duration=0.2)
    with ResultStore(tmp_path, 'gait_map', gait_map.COLUMNS) as store:
        report = run_sweep(tasks, store, workers=0)
        assert (report.ran, report.failed) == (2, 1)
        bad = store.rows()[tasks[0].key]
        assert bad['error'].startswith('CpgInputError') and bad['u_e'] == -1.0
        assert not store.rows()[tasks[1].key]['error']
        assert run_sweep(tasks, store, workers=0).ran == 0
        again = run_sweep(tasks, store, workers=0, retry_failed=True)
        assert (again.ran, again.failed) == (1, 1)
        assert list(store.failed()) == [tasks[0].key]


def test_a_store_of_another_sweep_is_refused(tmp_path):
    ResultStore(tmp_path, 'x', gait_map.COLUMNS).close()
    with pytest.raises(SweepError):
        ResultStore(tmp_path, 'x', basin.COLUMNS)


def test_the_basin_point_pushes_after_the_chosen_strike():
    calm, hard = (basin.push_point(p, 0.1, 2, 0.5, 0.5, 1.0) for p in (0.0, 40.0))
    assert calm['survived'] and calm['strikes_after'] >= 0 and calm['pushed_at'] > 0.5
    assert not hard['survived'] and hard['fell_at'] > hard['pushed_at']


def test_the_command_line_writes_csv_provenance_and_figure(tmp_path, capsys):
    argv = ['sweep', 'gait-map', '--u-e', '0.45', '0.5', '2', '--u-s', '1', '1', '1',
            '--duration', '0.3', '--workers', '0', '--out', str(tmp_path)]
    assert cli.main(argv) == 0
    assert '2 points run' in capsys.readouterr().out
    meta = json.loads((tmp_path / 'gait_map.provenance.json').read_text())
    prov = meta['sessions'][0]['provenance']
    assert len(prov['git_commit']) == 40 and len(prov['config_sha256']) == 2
    assert (tmp_path / 'gait_map.png').stat().st_size > 1000
    assert cli.main(argv) == 0
    assert '0 points run, 2 already done' in capsys.readouterr().out


def test_the_sweep_modules_do_not_import_rclpy():
    import subprocess
    import sys
    probe = ('import sys, cpg_walker.sweeps.cli, cpg_walker.sweeps.gait_map, '
             'cpg_walker.sweeps.basin, cpg_walker.sweeps.runner, cpg_walker.sweeps.pushoff; '
             "print(sorted(m for m in sys.modules if m.split('.')[0] == 'rclpy'))")
    from conftest import source_environment
    out = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                         env=source_environment(), timeout=120, check=True).stdout
    assert out.strip() == '[]'


def test_a_scenario_point_reports_the_clipped_target_it_chased(tmp_path):
    from gait_supervisor.config import load_supervisor_params
    from gait_supervisor.scenarios import Scenario, Waypoint
    from cpg_walker.sweeps import scenarios
    from conftest import REPO_ROOT
    supervisor = load_supervisor_params(REPO_ROOT / 'config' / 'supervisor.yaml')
    fast = Scenario('too_fast', 'beyond the walker', 2.0, (Waypoint(0.0, 1.5, 1.2),))
    tasks = scenarios.tasks([fast], supervisor)
    with ResultStore(tmp_path, 'scenarios', scenarios.COLUMNS) as store:
        report = run_sweep(tasks, store, workers=0)
    (record,) = report.records
    assert not record['error'] and record['name'] == 'too_fast'
    assert record['clipped'] and record['target_speed'] < 1.0
    assert record['sim_time'] == pytest.approx(2.0) and not record['fell']


def test_the_gait_map_point_gives_a_multiplier_only_for_a_stable_gait():
    stable = gait_map.gait_map_point(0.45, 1.0, 16.0, multipliers=True)
    assert stable['stable'] and not stable['multiplier_note']
    assert 0.0 < stable['largest_multiplier'] < 10.0
    short = gait_map.gait_map_point(0.45, 1.0, 1.0, multipliers=True)
    assert not short['stable'] and math.isnan(short['largest_multiplier'])
    assert short['multiplier_note'] == 'not a stable gait'
    with pytest.raises(SweepError):
        gait_map.gait_map_point(0.45, 1.0, 1.0, start='nowhere')


def test_the_integration_check_walks_the_point_again_with_other_substeps(monkeypatch):
    from cpg_walker.loop import closed_loop
    seen, real_run = [], closed_loop.run

    def recording_run(duration, **kwargs):
        seen.append(kwargs['sim'].substeps if kwargs.get('sim') else 1)
        return real_run(duration, **kwargs)

    monkeypatch.setattr(closed_loop, 'run', recording_run)
    checked = gait_map.gait_map_point(0.45, 1.0, 16.0, check_substeps=2)
    assert seen == [1, 2]
    assert checked['stable'] and checked['check_stable'] and checked['robust']
    # another integration of the same gait: close, but not the same number
    assert 0.0 < abs(checked['check_speed'] - checked['speed']) < gait_map.MAX_CHECK_SPEED_DIFF
    plain = gait_map.gait_map_point(0.45, 1.0, 16.0)
    assert plain['robust'] == '' and plain['check_stable'] == ''
    assert math.isnan(plain['check_speed']) and plain['speed'] == checked['speed']
    # a point without the check keeps its key; a check is another point
    old = Task(gait_map.FUNCTION, dict(u_e=0.45, u_s=1.0, duration=12.0, start='orbit',
                                       multipliers=False, cpg=None, walker=None, sim=None))
    (without,) = gait_map.tasks([0.45], [1.0], 12.0)
    (with_check,) = gait_map.tasks([0.45], [1.0], 12.0, check_substeps=2)
    assert without.key == old.key != with_check.key
    for bad in (-1, 1.5, True, 100):
        with pytest.raises(SweepError):
            gait_map.gait_map_point(0.45, 1.0, 1.0, check_substeps=bad)
        with pytest.raises(SweepError):
            gait_map.tasks([0.45], [1.0], 1.0, check_substeps=bad)
