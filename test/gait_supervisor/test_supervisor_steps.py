"""Step measurement from synthetic event streams with known answers."""

import math

import pytest

from gait_supervisor.errors import MeasurementError
from gait_supervisor.params import SupervisorParams
from gait_supervisor.steps import Foot, parse_foot, StepMeter

SAMPLE_PERIOD = 0.002   # s, the walker's control period


def synthetic_gait(periods, speed=0.5, double_support=0.3, start=1.0, sample=SAMPLE_PERIOD):
    """A walker with the hip moving at constant speed and alternating heel strikes.

    Step k lasts periods[k]; its first ``double_support`` share has both feet down, then the
    trailing foot swings and lands at the end of the step.

    Returns:
        (strikes, hip_samples, contact_samples): lists of (t, foot), (t, x) and
        (t, left, right); the first strike is the left foot's at ``start``.
    """
    strikes = [(start, Foot.LEFT)]
    for period in periods:
        strikes.append((strikes[-1][0] + period, Foot(1 - strikes[-1][1])))
    end = strikes[-1][0] + 0.05
    hip, contacts = [], []
    count = int(math.ceil((end - start + 0.05) / sample))
    for i in range(count + 1):
        t = start - 0.05 + i * sample
        hip.append((t, speed * t))
        contacts.append((t, *_contact_state(t, strikes, double_support)))
    return strikes, hip, contacts


def _contact_state(t, strikes, double_support):
    feet = [True, True]
    for k in range(len(strikes) - 1):
        t0, leader = strikes[k]
        t1 = strikes[k + 1][0]
        if t0 <= t < t1 and t >= t0 + double_support * (t1 - t0):
            feet[1 - leader] = False
    return feet


def feed(meter, strikes, hip, contacts):
    """Feed streams in time order, events interleaved; return every resolved outcome."""
    outcomes, pending = [], list(strikes)
    for (t, x), (tc, left, right) in zip(hip, contacts):
        while pending and pending[0][0] <= t:
            meter.add_heel_strike(*pending.pop(0))
        meter.add_hip_sample(t, x)
        meter.add_contacts(tc, left, right)
        outcomes += meter.poll()
    return outcomes


def steps_of(outcomes):
    return [outcome.step for outcome in outcomes if outcome.step is not None]


@pytest.fixture
def meter():
    return StepMeter(SupervisorParams())


def test_periodic_gait_gives_its_step_length_period_speed_and_froude(meter):
    strikes, hip, contacts = synthetic_gait([0.8] * 6, speed=0.5)
    steps = steps_of(feed(meter, strikes, hip, contacts))
    assert len(steps) == 6
    for index, step in enumerate(steps):
        assert step.index == index
        assert step.step_period == pytest.approx(0.8, abs=1e-9)
        assert step.step_frequency == pytest.approx(1.25, abs=1e-8)
        assert step.step_length == pytest.approx(0.4, abs=1e-9)
        assert step.speed == pytest.approx(0.5, abs=1e-8)
        assert step.froude == pytest.approx(0.5 / math.sqrt(9.81 * 0.8), abs=1e-8)
    assert [step.foot for step in steps] == [Foot.RIGHT, Foot.LEFT] * 3


def test_phase_fractions_match_the_contact_pattern(meter):
    strikes, hip, contacts = synthetic_gait([0.8] * 6, double_support=0.3)
    steps = steps_of(feed(meter, strikes, hip, contacts))
    # Zero-order hold of 2 ms samples: up to one sample period off at each of 2 transitions.
    for step in steps:
        assert step.double_support_fraction == pytest.approx(0.3, abs=2 * SAMPLE_PERIOD / 0.8)
    assert math.isnan(steps[0].stance_fraction)
    for step in steps[1:]:
        assert step.stance_fraction == pytest.approx(0.65, abs=2 * SAMPLE_PERIOD / 1.6)
        assert step.swing_fraction == pytest.approx(0.35, abs=2 * SAMPLE_PERIOD / 1.6)


def test_varying_steps_are_measured_one_by_one(meter):
    periods = [0.7, 0.9, 0.75, 1.1]
    strikes, hip, contacts = synthetic_gait(periods, speed=0.6)
    steps = steps_of(feed(meter, strikes, hip, contacts))
    assert [s.step_period for s in steps] == pytest.approx(periods, abs=1e-9)
    assert [s.step_length for s in steps] == pytest.approx([0.6 * p for p in periods],
                                                           abs=1e-9)


def test_heel_strike_between_samples_interpolates_the_hip_position(meter):
    strikes, hip, contacts = synthetic_gait([0.8013] * 3, speed=0.9, start=1.0007)
    steps = steps_of(feed(meter, strikes, hip, contacts))
    assert [s.step_length for s in steps] == pytest.approx([0.9 * 0.8013] * 3, abs=1e-9)


def test_duplicated_heel_strikes_are_ignored(meter):
    strikes, hip, contacts = synthetic_gait([0.8] * 4)
    doubled = sorted(strikes + [(strikes[2][0], strikes[2][1]),
                                (strikes[3][0] + 0.01, strikes[3][1])])
    steps = steps_of(feed(meter, doubled, hip, contacts))
    assert len(steps) == 4
    assert [s.step_period for s in steps] == pytest.approx([0.8] * 4, abs=1e-9)
    assert meter.counts['duplicate'] == 2


def test_a_missing_heel_strike_gives_no_step_and_measurement_resumes(meter):
    strikes, hip, contacts = synthetic_gait([0.8] * 6)
    del strikes[3]
    outcomes = feed(meter, strikes, hip, contacts)
    notes = [outcome.note for outcome in outcomes]
    assert notes == ['first', 'step', 'step', 'missing_event', 'step', 'step']
    assert [s.step_period for s in steps_of(outcomes)] == pytest.approx([0.8] * 4, abs=1e-9)
    assert [s.index for s in steps_of(outcomes)] == [0, 1, 2, 3]


def test_a_fall_drops_the_step_in_progress(meter):
    strikes, hip, contacts = synthetic_gait([0.8] * 4)
    fall_time = strikes[2][0] + 0.4
    outcomes, pending = [], list(strikes)
    for (t, x), (_, left, right) in zip(hip, contacts):
        while pending and pending[0][0] <= t:
            meter.add_heel_strike(*pending.pop(0))
        if abs(t - fall_time) < SAMPLE_PERIOD / 2:
            meter.fall()
        meter.add_hip_sample(t, x)
        meter.add_contacts(t, left, right)
        outcomes += meter.poll()
    assert [o.note for o in outcomes] == ['first', 'step', 'step', 'first', 'step']


def test_hip_moving_backward_is_not_a_step(meter):
    strikes, hip, contacts = synthetic_gait([0.8] * 2, speed=-0.3)
    outcomes = feed(meter, strikes, hip, contacts)
    assert [o.note for o in outcomes] == ['first', 'implausible_length', 'implausible_length']


def test_a_stalled_walker_gives_no_step(meter):
    strikes, hip, contacts = synthetic_gait([3.5, 0.8])
    outcomes = feed(meter, strikes, hip, contacts)
    assert [o.note for o in outcomes] == ['first', 'implausible_period', 'step']


def test_heel_strike_waits_for_the_hip_sample_after_it(meter):
    meter.add_hip_sample(0.0, 0.0)
    meter.add_contacts(0.0, True, True)
    meter.add_heel_strike(0.001, Foot.LEFT)
    assert meter.poll() == []
    meter.add_hip_sample(0.002, 0.001)
    meter.add_contacts(0.002, True, True)
    outcome, = meter.poll()
    assert outcome.strike.hip_x == pytest.approx(0.0005)


def test_non_finite_hip_sample_is_rejected_and_changes_nothing(meter):
    meter.add_hip_sample(0.0, 0.0)
    with pytest.raises(MeasurementError, match='not finite'):
        meter.add_hip_sample(0.002, math.nan)
    meter.add_heel_strike(0.001, Foot.LEFT)
    assert meter.poll() == []


def test_sim_time_running_backward_resets_the_meter(meter):
    strikes, hip, contacts = synthetic_gait([0.8] * 2, start=5.0)
    feed(meter, strikes, hip, contacts)
    strikes, hip, contacts = synthetic_gait([0.8] * 2, start=0.5)
    outcomes = feed(meter, strikes, hip, contacts)
    assert [o.note for o in outcomes] == ['first', 'step', 'step']
    assert meter.counts['time_reset'] == 1


def test_foot_names_parse_and_bad_names_raise():
    assert parse_foot('left') is Foot.LEFT
    assert parse_foot(' Right ') is Foot.RIGHT
    with pytest.raises(MeasurementError, match="'middle'"):
        parse_foot('middle')


def test_told_the_contacts_are_still_coming_a_strike_waits_for_them_however_far_behind(meter):
    # The hip stream runs 3 s of sim time ahead of foot_contacts (a sample in repair holds
    # the reliable stream back): past contact_timeout, which alone would give up on them.
    strikes, hip, contacts = synthetic_gait([0.8] * 4, double_support=0.3)
    meter.add_contacts(*contacts[0])
    for t, foot in strikes:
        meter.add_heel_strike(t, foot)
    for t, x in hip:
        meter.add_hip_sample(t, x)
    assert hip[-1][0] - contacts[0][0] > 2 * SupervisorParams().step_limits.contact_timeout
    assert meter.poll(contacts_lost=False) == []
    outcomes = []
    for tc, left, right in contacts[1:]:
        meter.add_contacts(tc, left, right)
        outcomes += meter.poll(contacts_lost=False)
    steps = steps_of(outcomes)
    assert len(steps) == 4
    for step in steps:
        assert step.double_support_fraction == pytest.approx(0.3, abs=2 * SAMPLE_PERIOD / 0.8)


def test_told_the_contacts_stopped_strikes_resolve_without_their_phase_fractions(meter):
    strikes, hip, contacts = synthetic_gait([0.8] * 3)
    meter.add_contacts(*contacts[0])   # one message, then the stream stops
    for t, foot in strikes:
        meter.add_heel_strike(t, foot)
    for t, x in hip:
        meter.add_hip_sample(t, x)
    assert meter.poll(contacts_lost=False) == []
    steps = steps_of(meter.poll(contacts_lost=True))
    assert [s.step_length for s in steps] == pytest.approx([0.4] * 3)
    assert all(math.isnan(s.double_support_fraction) for s in steps)
