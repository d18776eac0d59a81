"""walker_sim.pacing: when the walker steps and what a fall does, on a clock the test moves."""

from pathlib import Path

import numpy as np
import pytest

from walker_sim.dynamics import Model
from walker_sim.errors import WalkerError
from walker_sim.pacing import (hold_command, Pacer, PacingSettings, REPUBLISH_PERIOD_S,
                               stamp_ns)
from walker_sim.params import load_walker_config
from walker_sim.simulator import JointCommands

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'walker.yaml'
PARAMS, SIM = load_walker_config(CONFIG)
PERIOD_NS = int(round(SIM.control_period * 1e9))


class Sink:
    """Records what the pacer publishes."""

    def __init__(self):
        self.states, self.events, self.lines, self.markers = [], [], [], 0

    def publish_state(self, state, forces, command):
        self.states.append((stamp_ns(state.t), state, command))

    def publish_markers(self, state):
        self.markers += 1

    def publish_events(self, events, step_before):
        self.events += [(event.kind, event.time) for event in events]

    def log(self, level, text):
        self.lines.append((level, text))


def make(**settings):
    clock = {'now': 50.0}
    sink = Sink()
    pacer = Pacer(PARAMS, SIM, PacingSettings(**settings), sink, clock=lambda: clock['now'])
    pacer.start()
    return pacer, sink, clock


def answer(pacer, command=None):
    """The controller's answer to the state published last."""
    return pacer.on_command(pacer.expected_ns, command or hold_command())


def test_lockstep_steps_once_per_answer_and_ignores_commands_for_other_states():
    pacer, sink, _ = make()
    assert pacer.phase == 'waiting' and [k for k, _ in sink.events] == ['start']
    for _ in range(5):
        assert answer(pacer)
    assert pacer.phase == 'running' and pacer.count.steps == 5
    stamps = [ns for ns, _, _ in sink.states]
    assert stamps == [k * PERIOD_NS for k in range(6)]   # the start, then one per step
    assert not pacer.on_command(pacer.expected_ns - PERIOD_NS, hold_command())
    assert pacer.count.stale == 1 and pacer.count.steps == 5


def test_the_command_taken_is_the_one_the_next_state_is_published_with():
    pacer, sink, _ = make()
    command = JointCommands(np.full(6, 0.1), np.full(6, 50.0))
    answer(pacer, command)
    assert sink.states[-1][2] is command and pacer.command is command


def test_waiting_repeats_the_start_until_the_first_command():
    pacer, sink, clock = make()
    for _ in range(3):
        clock['now'] += REPUBLISH_PERIOD_S
        pacer.poll()
    assert [k for k, _ in sink.events] == ['start'] * 4
    assert {ns for ns, _, _ in sink.states} == {0}
    assert pacer.count.steps == 0


def test_a_lockstep_timeout_holds_the_last_command_and_is_one_event_per_gap():
    pacer, sink, clock = make(lockstep_timeout=0.5)
    command = JointCommands(np.full(6, 0.05), np.full(6, 80.0))
    answer(pacer, command)
    for _ in range(3):   # three timeouts in a row: one gap
        clock['now'] += 0.51
        pacer.poll()
    assert pacer.count.timeouts == 3 and pacer.count.steps == 4
    assert [k for k, _ in sink.events].count('command_timeout') == 1
    assert all(c is command for _, _, c in sink.states[-3:])
    answer(pacer)   # commands again: the gap is over
    assert any('joint_commands again after' in text for _, text in sink.lines)
    clock['now'] += 0.51
    pacer.poll()
    assert [k for k, _ in sink.events].count('command_timeout') == 2


def fall(pacer, limit=5000):
    """Step with slack springs until the walker falls (it cannot stand without them)."""
    for _ in range(limit):
        if pacer.phase != 'running' and pacer.count.steps:
            return
        if pacer.count.falls:
            return
        answer(pacer)
    raise AssertionError('no fall with slack springs')


def test_a_fall_stops_the_walker_when_on_fall_is_stop():
    pacer, sink, _ = make(on_fall='stop')
    fall(pacer)
    assert pacer.phase == 'fallen' and pacer.count.falls == 1
    steps = pacer.count.steps
    assert not answer(pacer) and pacer.count.steps == steps
    assert any('fell' in text for level, text in sink.lines if level == 'error')


def test_a_fall_resets_the_walker_one_period_later_where_it_fell():
    pacer, sink, _ = make(on_fall='reset')
    fall(pacer)
    assert pacer.phase == 'running' and pacer.count.resets == 1
    kinds = [k for k, _ in sink.events]
    assert 'reset' in kinds
    reset_time = dict((k, t) for k, t in sink.events)['reset']
    ns, state, _ = sink.states[-1]
    fell_ns = sink.states[-2][0]   # the fallen state (a fall may end a period early)
    assert ns == stamp_ns(reset_time) == (fell_ns // PERIOD_NS + 1) * PERIOD_NS
    model = Model(PARAMS)
    assert model.along_ground(state.q[:2]) == pytest.approx(
        model.along_ground(sink.states[-2][1].q[:2]), abs=1e-5)
    assert answer(pacer)   # and it walks on from there


def test_max_sim_time_finishes_the_walk():
    pacer, sink, _ = make(max_sim_time=0.02)
    while not pacer.finished:
        answer(pacer)
    assert pacer.count.steps == 10 and pacer.walker.t == pytest.approx(0.02)
    assert not answer(pacer)
    assert any('max_sim_time' in text for _, text in sink.lines)


def test_free_mode_steps_at_the_real_time_factor_after_its_lockstep_start():
    pacer, sink, clock = make(mode='free', real_time_factor=2.0, free_start_lockstep=0.01)
    for _ in range(5):   # 0.01 s in lockstep
        assert answer(pacer)
    assert pacer.free() and pacer.count.steps == 5
    for _ in range(100):   # 0.1 s of wall time: 0.2 s of sim time
        clock['now'] += 0.001
        pacer.poll()
    assert pacer.walker.t == pytest.approx(0.01 + 0.2, abs=2 * SIM.control_period)
    pacer.update(real_time_factor=1.0)
    t0 = pacer.walker.t
    for _ in range(100):
        clock['now'] += 0.001
        pacer.poll()
    assert pacer.walker.t - t0 == pytest.approx(0.1, abs=2 * SIM.control_period)


def test_diagnostics_report_the_rate_and_reset_the_interval():
    pacer, _, clock = make()
    for _ in range(50):
        answer(pacer)
    clock['now'] += 0.5
    level, text, values = pacer.diagnostics(clock['now'])
    assert level == 'ok' and values['steps'] == 50 and values['state'] == 'running'
    assert float(values['real_time_factor']) == pytest.approx(0.1 / 0.5)
    assert 'x real time' in text


def test_bad_settings_are_refused():
    with pytest.raises(WalkerError, match='mode'):
        PacingSettings(mode='fast')
    with pytest.raises(WalkerError, match='on_fall'):
        PacingSettings(on_fall='bounce')
