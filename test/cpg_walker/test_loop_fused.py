"""The fused quiet periods (cpg_walker.loop.fused) leave the loop exactly as ClosedLoop.step
does, period for period, to the last bit."""

from pathlib import Path

import numpy as np
import pytest

from cpg_controller.params import load_cpg_params
from cpg_walker.loop import closed_loop, fused
from cpg_walker.loop.closed_loop import ClosedLoop
from gait_supervisor.config import load_supervisor_params
from gait_supervisor.scenarios import load_scenario
from gait_supervisor.steps import StepMeter
from gait_supervisor.supervisor import GaitSupervisor
from walker_sim.params import load_walker_config

ROOT = Path(__file__).resolve().parents[2]


def _configured(directory='config', scenario=None):
    params, sim = load_walker_config(ROOT / directory / 'walker.yaml')
    args = dict(walker_params=params, sim=sim,
                cpg_params=load_cpg_params(ROOT / directory / 'cpg.yaml'))
    if scenario is not None:
        args['supervisor'] = GaitSupervisor(load_supervisor_params(
            ROOT / directory / 'supervisor.yaml'))
        args['scenario'] = load_scenario(ROOT / 'config/scenarios' / f'{scenario}.yaml')
    return args


def _both(monkeypatch, duration, make_args):
    fast = closed_loop.run(duration, keep_snapshots=True, **make_args())
    with monkeypatch.context() as m:
        m.setattr(closed_loop, 'fused_equivalent', lambda loop: False)
        slow = closed_loop.run(duration, keep_snapshots=True, **make_args())
    return fast, slow


def _assert_same_run(fast, slow):
    assert np.array_equal(fast.t, slow.t)
    assert np.array_equal(fast.q, slow.q) and np.array_equal(fast.qd, slow.qd)
    assert fast.events == slow.events and fast.reason == slow.reason
    assert np.array_equal(fast.strike_time, slow.strike_time)
    assert np.array_equal(fast.strike_hip_x, slow.strike_hip_x)
    assert np.array_equal(fast.step_drive, slow.step_drive)
    for a, b in zip([*fast.snapshots, fast.final], [*slow.snapshots, slow.final]):
        _assert_same_state(a, b)
    assert len(fast.snapshots) == len(slow.snapshots)


def _assert_same_state(a, b):
    assert a.walker.t == b.walker.t and a.walker.mode == b.walker.mode
    assert np.array_equal(a.walker.q, b.walker.q) and np.array_equal(a.walker.qd, b.walker.qd)
    assert (a.walker.swing_started, a.walker.foot2_was_down) == (
        b.walker.swing_started, b.walker.foot2_was_down)
    assert np.array_equal(a.cpg.x, b.cpg.x)
    assert a.cpg.knee_extending == b.cpg.knee_extending
    assert (a.cpg.touchdown, a.cpg.hip_factor, a.cpg.push_off_level) == (
        b.cpg.touchdown, b.cpg.hip_factor, b.cpg.push_off_level)
    assert np.array_equal(a.forces, b.forces)
    assert np.array_equal(a.command.equilibrium, b.command.equilibrium)
    assert np.array_equal(a.command.stiffness, b.command.stiffness)
    assert (a.last_ns, a.last_strike_ns, a.pending, a.drive) == (
        b.last_ns, b.last_strike_ns, b.pending, b.drive)


def test_a_walk_at_fixed_drive_is_bit_identical_with_and_without_fusing(monkeypatch):
    fast, slow = _both(monkeypatch, 12.0, _configured)
    assert not fast.fell and len(fast.strike_time) >= 12
    _assert_same_run(fast, slow)


def test_a_supervised_transition_is_bit_identical_with_and_without_fusing(monkeypatch):
    """The scenario's ticks and the supervisor's samples of the fused periods arrive as in
    step(): the drive changes at the same strikes to the same values."""
    fast, slow = _both(monkeypatch, 20.0,
                       lambda: _configured(scenario='transition_analogue_method2'))
    assert not fast.fell
    assert len(set(map(tuple, fast.step_drive))) > 5   # the drive did move
    _assert_same_run(fast, slow)


def test_the_push_off_gait_is_bit_identical_with_and_without_fusing(monkeypatch):
    """Toe rocker, heel off, toe off, touchdowns and the swing start's clearance."""
    fast, slow = _both(monkeypatch, 10.0, lambda: _configured('config/pushoff'))
    kinds = {kind for _, kind, _ in fast.events}
    assert {'heel_off', 'toe_off', 'heel_strike'} <= kinds
    _assert_same_run(fast, slow)


def test_a_fall_is_the_same_fall_with_and_without_fusing(monkeypatch):
    def falling():
        args = _configured()
        args['drive'] = (0.9, 1.0)
        return args
    fast, slow = _both(monkeypatch, 20.0, falling)
    assert fast.fell and fast.reason
    _assert_same_run(fast, slow)


def test_a_span_stops_before_the_first_period_with_an_event():
    loop, probe = ClosedLoop(), ClosedLoop()
    probe.step(), loop.step()    # the CPG's first answer goes through step()
    periods = 0
    while not probe.step().events:
        periods += 1
    span = loop.step_quiet(1000)
    assert span.count == periods and span.reason == fused.EVENT
    # the event's period is handed over half done: its CPG step and the integration to
    # the event are made, step() finishes it
    assert loop.handoff is not None and loop.step_quiet(10).count == 0
    with pytest.raises(RuntimeError, match='half done'):
        loop.snapshot()
    result = loop.step()
    assert result.events and loop.handoff is None
    _assert_same_state(loop.snapshot(), probe.snapshot())


def test_a_waiting_heel_strike_keeps_the_period_out_of_the_fused_path():
    loop = ClosedLoop()
    loop.step()
    loop.assembler.add_heel_strike(closed_loop.stamp_ns(loop.walker.t) + 10, 'right')
    span = loop.step_quiet(10)
    assert span.count == 0 and span.reason == fused.NOT_QUIET
    fresh = ClosedLoop()
    assert fresh.step_quiet(10).count == 0     # before the CPG's first answer


def test_samples_in_bulk_equal_samples_one_by_one():
    params = load_supervisor_params(ROOT / 'config/supervisor.yaml')
    bulk, single = StepMeter(params), StepMeter(params)
    times, xs = np.arange(10) * 0.002 + 1.0, np.linspace(0.3, 0.4, 10)
    for meter in (bulk, single):
        meter.add_hip_sample(0.998, 0.29)
        meter.add_contacts(0.998, True, False)
    bulk.add_samples(times, xs, True, True)
    for t, x in zip(times, xs):
        single.add_hip_sample(t, x)
        single.add_contacts(t, True, True)
    assert list(bulk._hip) == list(single._hip)
    assert bulk._contacts._changes == single._contacts._changes
    assert bulk._contacts.last_time == single._contacts.last_time
    # time running backward resets the meter, sample by sample as add_hip_sample does
    bulk.add_samples([0.5, 0.502], [0.1, 0.2], False, True)
    for t, x in ((0.5, 0.1), (0.502, 0.2)):
        single.add_hip_sample(t, x)
        single.add_contacts(t, False, True)
    assert list(bulk._hip) == list(single._hip) == [(0.5, 0.1), (0.502, 0.2)]
    assert bulk.counts == single.counts and bulk.counts['time_reset'] == 1
    with pytest.raises(Exception, match='not finite'):
        bulk.add_samples([0.6, 0.602], [0.1, float('nan')], False, True)
    assert list(bulk._hip)[-1] == (0.6, 0.1)     # the good sample before the bad one


def test_the_trajectory_is_sampled_alike_with_and_without_fusing(monkeypatch):
    fast = closed_loop.run(3.0, record_every=7, **_configured())
    with monkeypatch.context() as m:
        m.setattr(closed_loop, 'fused_equivalent', lambda loop: False)
        slow = closed_loop.run(3.0, record_every=7, **_configured())
    assert len(fast.t) == 1500 // 7 + 1
    assert np.array_equal(fast.t, slow.t) and np.array_equal(fast.q, slow.q)
    assert np.array_equal(fast.qd, slow.qd)


def test_the_step_map_and_the_push_grid_are_unchanged_by_fusing(monkeypatch):
    from cpg_walker.loop.step_map import next_section
    from cpg_walker.sweeps import basin
    start = closed_loop.run(3.0).final
    fast = next_section(start)
    pushed = basin.push_point(-3.0, 0.1, 2, 1.0, 0.5, 1.0)
    with monkeypatch.context() as m:
        m.setattr(ClosedLoop, 'step_quiet', lambda self, n: fused.run_quiet(self, 0))
        slow = next_section(start)
        pushed_slow = basin.push_point(-3.0, 0.1, 2, 1.0, 0.5, 1.0)
    assert fast.walker.t > start.walker.t
    _assert_same_state(fast, slow)
    assert repr(pushed) == repr(pushed_slow)   # NaN where it did not fall
    assert pushed['survived'] and pushed['strikes_after'] >= 1
