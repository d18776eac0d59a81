"""cpg_controller.lockstep: when a state is answered, on a wall clock the test moves."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from cpg_controller.assembly import CONTACT_NAMES, parse_contacts, parse_odometry
from cpg_controller.assembly import SensorAssembler
from cpg_controller.lockstep import (FIRST_DRIVE_WAIT_S, GaitEvent, LockstepSettings,
                                     LockstepSync, REANSWER_S)
from cpg_controller.network import Cpg
from cpg_controller.params import load_cpg_params
from cpg_controller.signals import JOINT_NAMES

DT_NS = 2_000_000
PARAMS = load_cpg_params(Path(__file__).resolve().parents[2] / 'config' / 'cpg.yaml')
STANCE_LEFT = [1.0, 1.0, 0.0, 0.0]   # left heel and toe down, right foot in the air
BOTH_DOWN = [1.0, 1.0, 1.0, 0.0]   # the right heel has landed
FORCES = [300.0, 290.0, 0.0, 0.0]
PITCH = 0.02


@dataclasses.dataclass
class Sample:
    """A joint_states message as plain values (what the node's wire reader gives)."""

    stamp_ns: int
    name: tuple
    position: tuple
    velocity: tuple
    effort: tuple


def joints(k):
    t = k * DT_NS * 1e-9
    hip = 0.2 * math.sin(2.0 * t)
    position = (hip, 0.0, -0.05, -hip, 0.3, 0.1)
    velocity = (0.4 * math.cos(2.0 * t), 0.0, 0.0, -0.4 * math.cos(2.0 * t), 0.0, 0.0)
    # Efforts not zero: no knee reads as the rigid stance knee (walker_sim's marker).
    return Sample(k * DT_NS, JOINT_NAMES, position, velocity, (1.0,) * 6)


def pose(k):
    return (0.001 * k, 0.78, 0.0, 0.0, 0.0, math.sin(PITCH / 2.0), math.cos(PITCH / 2.0))


class Harness:
    """A LockstepSync on a clock the test moves; records answers and log lines."""

    def __init__(self, **settings):
        self.now = 100.0
        self.answers, self.lines = [], []
        self.supervisor = False
        self.sync = LockstepSync(
            Cpg(PARAMS), LockstepSettings(**settings),
            answer=lambda ns, commands, units: self.answers.append((ns, commands, units)),
            log=lambda level, text: self.lines.append((level, text)),
            clock=lambda: self.now, supervisor_expected=lambda: self.supervisor)

    def start(self, stamp=0, side='left'):
        self.sync.on_events([GaitEvent('start', side, stamp)])

    def sensors(self, k, flags=STANCE_LEFT):
        self.sync.on_odom(k * DT_NS, pose(k), (0.0,) * 6)
        self.sync.on_contacts(k * DT_NS, CONTACT_NAMES, flags, FORCES)

    def state(self, k, flags=STANCE_LEFT, sensors_first=True):
        if sensors_first:
            self.sensors(k, flags)
        self.sync.on_joint_states(joints(k))
        if not sensors_first:
            self.sensors(k, flags)

    def wait(self, seconds):
        """Let wall time pass, polling as the node's timer does."""
        end = self.now + seconds
        while self.now < end:
            self.now = min(end, self.now + 0.05)
            self.sync.poll()


class Replay:
    """The same steps through the core alone."""

    def __init__(self):
        self.cpg, self.assembler, self.last = Cpg(PARAMS), SensorAssembler(), None

    def step(self, k, flags=STANCE_LEFT, u=(PARAMS.drive.u_e_nominal,
                                            PARAMS.drive.u_s_nominal)):
        ns, sample = k * DT_NS, joints(k)
        p = pose(k)
        odom = parse_odometry(ns, p[0], p[1], p[5], p[6], 0.0)
        contacts = parse_contacts(ns, CONTACT_NAMES, flags, FORCES)
        sensors = self.assembler.build(ns, sample.name, sample.position, sample.velocity,
                                       odom, contacts)
        if self.last is None:
            out = self.cpg.output(sensors, u[1])
        else:
            out = self.cpg.step(sensors, u[0], u[1], (ns - self.last) * 1e-9)
        self.last = ns
        return out


def test_each_state_is_answered_once_complete_in_any_arrival_order_with_the_cores_numbers():
    h, replay = Harness(wait_for_drive=False), Replay()
    h.start()
    for k in range(12):
        h.state(k, sensors_first=k % 2 == 0)
        ns, commands, units = h.answers[-1]
        expected = replay.step(k)
        assert ns == k * DT_NS and units is not None
        np.testing.assert_array_equal(commands.equilibrium, expected.equilibrium)
        np.testing.assert_array_equal(commands.stiffness, expected.stiffness)
    assert len(h.answers) == 12 and h.sync.counts['steps'] == 12


def test_a_state_without_its_odom_is_answered_frozen_after_the_stale_timeout():
    h = Harness(wait_for_drive=False, stale_timeout=0.3)
    h.start()
    for k in range(3):
        h.state(k)
    held = h.answers[-1][1]
    h.sync.on_contacts(3 * DT_NS, CONTACT_NAMES, STANCE_LEFT, FORCES)
    h.sync.on_joint_states(joints(3))
    h.wait(0.25)
    assert len(h.answers) == 3   # still waiting for odom
    h.wait(0.2)
    ns, commands, units = h.answers[-1]
    assert ns == 3 * DT_NS and units is None and commands is held
    assert h.sync.counts['frozen'] == 1
    assert any('oscillators frozen' in text for _, text in h.lines)


def test_a_landing_waits_for_its_heel_strike_event_then_steps_with_it():
    h, replay = Harness(wait_for_drive=False), Replay()
    h.start()
    for k in range(3):
        h.state(k)
        replay.step(k)
    h.state(3, flags=BOTH_DOWN)   # the contacts show the right heel landed
    assert len(h.answers) == 3 and h.sync.counts['strike_waits'] >= 1
    h.sync.on_events([GaitEvent('heel_strike', 'right', 3 * DT_NS - 500_000,
                                {'time': repr((3 * DT_NS - 500_000) * 1e-9)})])
    replay.assembler.add_heel_strike(3 * DT_NS - 500_000, 'right')
    assert len(h.answers) == 4
    np.testing.assert_array_equal(h.answers[-1][1].equilibrium,
                                  replay.step(3, flags=BOTH_DOWN).equilibrium)


def test_a_landing_that_is_a_touchdown_steps_without_a_heel_strike():
    """With finite friction a foot can land without a heel strike (a swing foot that
    scuffs back down): its touchdown event explains the landing, the step goes on at once
    and the CPG sees no heel strike, as in one process."""
    h, replay = Harness(wait_for_drive=False, stale_timeout=5.0), Replay()
    h.start()
    for k in range(3):
        h.state(k)
        replay.step(k)
    h.state(3, flags=BOTH_DOWN)
    assert len(h.answers) == 3   # waiting: a heel strike, or is it a touchdown?
    h.sync.on_events([GaitEvent('touchdown', 'right', 3 * DT_NS - 500_000, {})])
    assert len(h.answers) == 4 and h.sync.counts['strike_timeouts'] == 0
    np.testing.assert_array_equal(h.answers[-1][1].equilibrium,
                                  replay.step(3, flags=BOTH_DOWN).equilibrium)
    h.sync.on_events([GaitEvent('touchdown', 'middle', 4 * DT_NS, {})])
    assert h.sync.counts['rejected_input'] == 1


def test_a_heel_strike_waits_for_the_drive_answering_it_then_times_out():
    h = Harness(drive_wait=0.3)
    h.start()
    h.sync.on_drive(0, ['u_e', 'u_s'], [0.5, 1.0])   # the answer to the start
    for k in range(3):
        h.state(k)
    strike = 3 * DT_NS - 500_000
    h.sync.on_events([GaitEvent('heel_strike', 'right', strike)])
    h.state(3, flags=BOTH_DOWN)
    assert len(h.answers) == 3 and h.sync.counts['drive_waits'] >= 1
    h.sync.on_drive(strike, ['u_s', 'u_e'], [1.1, 0.55])   # the supervisor's answer
    assert len(h.answers) == 4 and h.sync.drive_at(3 * DT_NS) == (0.55, 1.1)
    h.sync.on_events([GaitEvent('heel_strike', 'left', 4 * DT_NS)])
    h.state(4)
    assert len(h.answers) == 4
    h.wait(0.4)   # no answer to this strike: step with the last drive
    assert len(h.answers) == 5 and h.sync.counts['drive_timeouts'] == 1


def test_the_first_step_waits_for_the_answer_to_the_start_event():
    h = Harness(stale_timeout=10.0)
    h.sync.on_drive(0, ['u_e', 'u_s'], [0.5, 1.0])   # latched before the walk
    h.start(stamp=40 * DT_NS)
    h.state(40)
    h.wait(1.0)
    assert not h.answers   # the supervisor has not answered the start yet
    h.sync.on_drive(40 * DT_NS, ['u_e', 'u_s'], [0.5, 1.0])
    assert [ns for ns, _, _ in h.answers] == [40 * DT_NS]


def test_without_an_answer_to_the_start_the_first_step_goes_after_a_while_warned_once():
    h = Harness(stale_timeout=10.0)
    h.sync.on_drive(0, ['u_e', 'u_s'], [0.5, 1.0])
    h.start(stamp=40 * DT_NS)
    h.state(40)
    h.wait(FIRST_DRIVE_WAIT_S - 0.1)
    assert not h.answers
    h.wait(0.2)
    assert len(h.answers) == 1
    warnings = [text for level, text in h.lines if 'answering the start' in text]
    assert len(warnings) == 1
    free = Harness(drive_wait=0.0)   # free-running never waits for it
    free.sync.on_drive(0, ['u_e', 'u_s'], [0.5, 1.0])
    free.start(stamp=40 * DT_NS)
    free.state(40)
    assert len(free.answers) == 1


def test_no_drive_yet_the_first_step_waits_only_when_a_supervisor_is_expected():
    h = Harness(wait_for_drive=False)
    h.start()
    h.state(0)
    assert len(h.answers) == 1
    h = Harness(wait_for_drive=False, stale_timeout=10.0)
    h.supervisor = True   # a latched cpg/drive publisher is on the graph
    h.start()
    h.state(0)
    h.wait(1.0)
    assert not h.answers
    h.wait(FIRST_DRIVE_WAIT_S)
    assert len(h.answers) == 1
    assert any('no cpg/drive within' in text for _, text in h.lines)


@pytest.mark.parametrize('names, values', [(['u_e', 'u_s'], [math.nan, 1.0]),
                                           (['u_e', 'u_s'], [0.5, 9.0]),
                                           (['u_e'], [0.6]), (['u_e', 'speed'], [0.6, 1.0])])
def test_a_bad_drive_is_refused_and_the_last_valid_one_kept(names, values):
    h = Harness()
    assert h.sync.on_drive(0, ['u_e', 'u_s'], [0.55, 1.05])
    assert not h.sync.on_drive(DT_NS, names, values)
    assert (h.sync.u_e, h.sync.u_s) == (0.55, 1.05) and list(h.sync.drives) == [0]
    assert h.sync.counts['rejected_drive'] == 1
    assert h.sync.last_problem.startswith('cpg/drive rejected')


def test_a_flood_of_one_problem_is_logged_once_a_second():
    h = Harness()
    for _ in range(50):
        h.sync.on_drive(0, ['u_e', 'u_s'], [math.nan, 1.0])
    assert h.sync.counts['rejected_drive'] == 50
    assert len([line for line in h.lines if line[0] == 'error']) == 1
    h.now += 1.0
    h.sync.on_drive(0, ['u_e', 'u_s'], [math.nan, 1.0])
    assert len([line for line in h.lines if line[0] == 'error']) == 2


def test_a_state_far_from_the_walk_is_refused_and_a_repeat_answered_again_later():
    h = Harness(wait_for_drive=False)
    h.start()
    h.state(0)
    h.state(1)
    h.sync.on_joint_states(joints(1 + 10**6))   # 2000 s ahead
    assert h.sync.counts['rejected_input'] == 1 and len(h.answers) == 2
    h.sync.on_joint_states(joints(1))   # at once: a repeat crossing the answer
    assert len(h.answers) == 2
    h.now += REANSWER_S + 0.01
    h.sync.on_joint_states(joints(1))   # later: the answer was lost, send it again
    assert len(h.answers) == 3 and h.answers[-1][2] is None
    assert h.sync.counts['reanswers'] == 1


def test_latest_only_skips_the_states_the_walker_has_moved_past():
    h = Harness(wait_for_drive=False, latest_only=True)
    h.start()
    h.state(0)
    h.sync.on_joint_states(joints(1))   # its sensors never come
    h.state(2)
    assert [ns for ns, _, _ in h.answers] == [0, 2 * DT_NS]
    assert h.sync.counts['skipped'] == 1


def test_without_a_start_event_the_walk_is_joined_from_the_rigid_knee():
    h = Harness(wait_for_drive=False, start_timeout=1.0)
    sample = joints(500)
    right_knee = JOINT_NAMES.index('right_knee')
    rigid = [tuple(0.0 if i == right_knee else v for i, v in enumerate(values))
             for values in (sample.position, sample.velocity, (1.0,) * 6)]
    sample = Sample(sample.stamp_ns, sample.name, *rigid)
    h.sensors(500, flags=[0.0, 0.0, 1.0, 1.0])
    h.sync.on_joint_states(sample)
    h.sync.events_matched()
    h.wait(0.5)
    assert not h.answers
    h.wait(0.6)
    assert len(h.answers) == 1 and h.sync.counts['resyncs'] == 1
    assert h.sync.stance == 'right'
    assert any('rigid knee' in text for _, text in h.lines)


def test_a_guessed_stance_leg_is_settled_by_the_first_rigid_knee():
    h = Harness(wait_for_drive=False, start_timeout=1.0)
    h.sensors(500, flags=[0.0, 0.0, 1.0, 1.0])
    h.sync.on_joint_states(joints(500))   # no knee reads rigid: the stance leg is guessed
    h.sync.events_matched()
    h.wait(1.1)
    assert h.sync.counts['resyncs'] == 1 and h.sync.stance == 'left'
    assert any('(default)' in text for _, text in h.lines)
    sample = joints(501)
    right_knee = JOINT_NAMES.index('right_knee')
    rigid = [tuple(0.0 if i == right_knee else v for i, v in enumerate(values))
             for values in (sample.position, sample.velocity, (1.0,) * 6)]
    h.sensors(501, flags=[0.0, 0.0, 1.0, 1.0])
    h.sync.on_joint_states(Sample(sample.stamp_ns, sample.name, *rigid))
    assert h.answers[-1][0] == 501 * DT_NS   # answered at once, not left waiting
    assert h.sync.stance == 'right'
    assert any('the guess was wrong' in text for _, text in h.lines)


def test_a_drive_latched_before_the_start_is_not_its_answer():
    """The supervisor's drive latched at its own start is stamped 0, as is walker_sim's first
    start: only a drive that comes after the start event answers it."""
    h = Harness(stale_timeout=10.0)
    h.sync.on_drive(0, ['u_e', 'u_s'], [0.5, 1.0])   # latched before the walker started
    h.start(stamp=0)
    h.state(0)
    h.wait(1.0)
    assert not h.answers
    h.sync.on_drive(0, ['u_e', 'u_s'], [0.5, 1.0])   # the supervisor's answer
    assert [ns for ns, _, _ in h.answers] == [0]
