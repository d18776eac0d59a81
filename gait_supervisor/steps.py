"""Step measurement from heel strikes, the hip's forward position and foot contacts."""

from collections import Counter, deque
from dataclasses import dataclass
import enum
import math

import numpy as np

from gait_supervisor.errors import MeasurementError

HIP_BUFFER = 5000          # samples kept (10 s at the 2 ms control period)
PENDING_LIMIT = 8          # heel strikes waiting for hip data before the oldest is dropped
TIME_EPS = 1e-9            # s, two times closer than this are equal


class Foot(enum.IntEnum):
    """A foot, numbered as on gait/step_metrics."""

    LEFT = 0
    RIGHT = 1


def parse_foot(name):
    """Foot from the hardware_id of a gait event ('left' or 'right').

    Raises:
        MeasurementError: The name is neither.
    """
    try:
        return Foot[str(name).strip().upper()]
    except KeyError:
        raise MeasurementError(f'foot {name!r} is neither left nor right') from None


@dataclass(frozen=True)
class StepMetrics:
    """One step, heel strike of one foot to heel strike of the other.

    Attributes:
        index: Count of measured steps since start or the last reset.
        foot: The foot whose heel strike ends the step (a left step lands the left foot).
        t_start: Sim time of the heel strike starting the step, s.
        t_end: Sim time of the heel strike ending the step, s.
        step_length: Forward hip travel over the step, m (the step length on a periodic gait).
        step_period: t_end - t_start, s.
        step_frequency: 1 / step_period, Hz.
        speed: step_length / step_period, m/s.
        froude: speed / sqrt(g l), dimensionless.
        double_support_fraction: Share of the step with both feet on the ground.
        stance_fraction: Share of the landing foot's stride (its previous heel strike to
            this one) that it spent on the ground; NaN without the previous step.
        swing_fraction: 1 - stance_fraction.
    """

    index: int
    foot: Foot
    t_start: float
    t_end: float
    step_length: float
    step_period: float
    step_frequency: float
    speed: float
    froude: float
    double_support_fraction: float
    stance_fraction: float
    swing_fraction: float


@dataclass(frozen=True)
class HeelStrike:
    """A heel strike located in time and space (time s, hip_x m)."""

    time: float
    foot: Foot
    hip_x: float


@dataclass(frozen=True)
class StrikeOutcome:
    """What a resolved heel strike gave.

    Attributes:
        strike: The heel strike.
        step: The step it ends, or None.
        note: 'step', or why there is no step: 'first', 'missing_event',
            'implausible_period', 'implausible_length', 'no_hip_data'.
    """

    strike: HeelStrike
    step: object
    note: str


class ContactHistory:
    """Both feet's contact state over time, stored as transitions (zero-order hold)."""

    def __init__(self):
        """Start empty."""
        self._changes = []
        self.last_time = -math.inf

    def add(self, time, left, right):
        """Record the contact state (bools, any heel or toe contact) sampled at time s."""
        state = (bool(left), bool(right))
        if not self._changes or self._changes[-1][1] != state:
            self._changes.append((time, state))
        self.last_time = time

    def seen(self):
        """True once any sample arrived."""
        return bool(self._changes)

    def prune(self, before):
        """Forget transitions not needed to know the state from time ``before`` on, s."""
        while len(self._changes) > 1 and self._changes[1][0] <= before:
            self._changes.pop(0)

    def duration(self, start, end, predicate):
        """Time in [start, end] (s) during which predicate(left, right) holds, or NaN.

        NaN when the samples do not cover the interval (up to 1 % of it may be missing at
        the end, where the last sample's state is held).
        """
        if not self._changes or self._changes[0][0] > start + TIME_EPS:
            return math.nan
        if self.last_time < end - TIME_EPS and end - self.last_time > 0.01 * (end - start):
            return math.nan
        total = 0.0
        for i, (time, state) in enumerate(self._changes):
            until = self._changes[i + 1][0] if i + 1 < len(self._changes) else end
            low, high = max(time, start), min(until, end)
            if high > low and predicate(*state):
                total += high - low
        return total


class StepMeter:
    """Turns streams of heel strikes, hip positions and foot contacts into StepMetrics.

    Robust to duplicated heel strikes (a second one within ``min_step_period`` is ignored),
    a missing one (two strikes of the same foot give no step), out-of-order events, a fall
    (the step in progress is dropped) and sim time running backward (a reset).
    """

    def __init__(self, params):
        """Build from SupervisorParams (leg length, gravity, step limits)."""
        self._limits = params.step_limits
        self._froude_scale = math.sqrt(params.gravity * params.leg_length)
        self.counts = Counter()
        self._hip = deque(maxlen=HIP_BUFFER)
        self._contacts = ContactHistory()
        self._pending = deque()
        self._last_event = None
        self._last_strike = None
        self._last_step = None
        self._index = 0

    def reset(self):
        """Forget everything measured (a walker reset); counts are kept."""
        self._hip.clear()
        self._contacts = ContactHistory()
        self.fall()
        self._index = 0

    def fall(self):
        """Drop the step in progress and any waiting heel strike (the walker fell)."""
        self._pending.clear()
        self._last_event = self._last_strike = self._last_step = None

    def add_hip_sample(self, time, hip_x):
        """Record the hip's forward position hip_x (m) at sim time ``time`` (s).

        Raises:
            MeasurementError: A value is not finite (nothing is recorded).
        """
        if not (math.isfinite(time) and math.isfinite(hip_x)):
            raise MeasurementError(f'hip sample (t={time!r}, x={hip_x!r}) is not finite')
        if self._hip and time < self._hip[-1][0] - TIME_EPS:
            self.counts['time_reset'] += 1
            self.reset()
        self._hip.append((float(time), float(hip_x)))

    def add_contacts(self, time, left, right):
        """Record whether each foot touches the ground (any heel or toe contact) at time s."""
        if not math.isfinite(time):
            raise MeasurementError(f'contact sample time {time!r} is not finite')
        self._contacts.add(float(time), left, right)

    def add_samples(self, times, hip_x, left, right):
        """add_hip_sample(t, x) then add_contacts(t, left, right) for each sample, in order,
        of a run of samples with the same contacts (times s, hip_x m, sequences).

        Raises:
            MeasurementError: as the single-sample methods, at the first bad sample (the
                ones before it are recorded).
        """
        times = np.asarray(times, dtype=float).reshape(-1)
        hip_x = np.asarray(hip_x, dtype=float).reshape(-1)
        if not len(times):
            return
        if (len(hip_x) == len(times) and np.isfinite(times).all()
                and np.isfinite(hip_x).all() and (np.diff(times) >= 0.0).all()
                and not (self._hip and times[0] < self._hip[-1][0] - TIME_EPS)):
            self._hip.extend(zip(times.tolist(), hip_x.tolist()))
            self._contacts.add(float(times[0]), left, right)
            self._contacts.last_time = float(times[-1])
            return
        for time, x in zip(times.tolist(), hip_x.tolist()):
            self.add_hip_sample(time, x)
            self.add_contacts(time, left, right)

    @property
    def waiting(self):
        """Whether a queued heel strike is not resolved yet."""
        return bool(self._pending)

    def add_heel_strike(self, time, foot):
        """Queue a heel strike of ``foot`` at sim time ``time`` (s).

        Returns:
            True if queued, False if ignored as a duplicate or out of order.
        """
        if not math.isfinite(time):
            raise MeasurementError(f'heel strike time {time!r} is not finite')
        if self._last_event is not None:
            gap = time - self._last_event
            if gap < -TIME_EPS:
                self.counts['out_of_order'] += 1
                return False
            if gap < self._limits.min_step_period:
                self.counts['duplicate'] += 1
                return False
        self._last_event = float(time)
        self._pending.append((float(time), Foot(foot)))
        while len(self._pending) > PENDING_LIMIT:
            self._pending.popleft()
            self.counts['dropped'] += 1
        return True

    def poll(self, contacts_lost=None):
        """Resolve every queued heel strike whose hip and contact data have arrived.

        Args:
            contacts_lost: whether the foot_contacts stream has stopped, as the caller
                judges it (a node: by wall time since the last message); a strike then
                resolves without waiting for contacts past it (its phase fractions are
                NaN). None: judged here, stale once the hip runs more than
                step_limits.contact_timeout s of sim time ahead of the contacts.

        Returns:
            A list of StrikeOutcome, oldest first.
        """
        outcomes = []
        while self._pending and self._ready(self._pending[0][0], contacts_lost):
            time, foot = self._pending.popleft()
            outcome = self._resolve(HeelStrike(time, foot, self._hip_x_at(time)))
            self.counts[outcome.note] += 1
            outcomes.append(outcome)
        return outcomes

    def _ready(self, time, contacts_lost):
        if not self._hip or self._hip[-1][0] < time - TIME_EPS:
            return False
        contacts = self._contacts
        if contacts_lost is None:
            stale = self._hip[-1][0] - contacts.last_time > self._limits.contact_timeout
        else:
            stale = contacts_lost
        return not contacts.seen() or stale or contacts.last_time >= time - TIME_EPS

    def _hip_x_at(self, time):
        later = None
        for sample in reversed(self._hip):
            if sample[0] <= time + TIME_EPS:
                if later is None or later[0] - sample[0] < TIME_EPS:
                    return sample[1]
                weight = (time - sample[0]) / (later[0] - sample[0])
                return sample[1] + weight * (later[1] - sample[1])
            later = sample
        return math.nan

    def _resolve(self, strike):
        previous, self._last_strike = self._last_strike, strike
        note = self._reject_reason(previous, strike)
        step = self._measure(previous, strike) if note == 'step' else None
        self._last_step = step
        # Keep the contacts the next step needs: from this step's start (the landing foot's
        # stride), else from this heel strike.
        self._contacts.prune(step.t_start if step is not None else strike.time)
        if step is not None:
            self._index += 1
        return StrikeOutcome(strike, step, note)

    def _reject_reason(self, previous, strike):
        if not math.isfinite(strike.hip_x):
            return 'no_hip_data'
        if previous is None:
            return 'first'
        if previous.foot == strike.foot:
            return 'missing_event'
        period = strike.time - previous.time
        if not self._limits.min_step_period <= period <= self._limits.max_step_period:
            return 'implausible_period'
        length = strike.hip_x - previous.hip_x
        if not 0.0 < length <= self._limits.max_step_length:
            return 'implausible_length'
        return 'step'

    def _measure(self, start, end):
        period = end.time - start.time
        length = end.hip_x - start.hip_x
        speed = length / period
        both = self._contacts.duration(start.time, end.time, lambda left, right: left and right)
        stance = self._stance_fraction(start, end)
        return StepMetrics(
            index=self._index, foot=end.foot, t_start=start.time, t_end=end.time,
            step_length=length, step_period=period, step_frequency=1.0 / period,
            speed=speed, froude=speed / self._froude_scale,
            double_support_fraction=both / period, stance_fraction=stance,
            swing_fraction=1.0 - stance)

    def _stance_fraction(self, start, end):
        last = self._last_step
        if last is None or abs(last.t_end - start.time) > TIME_EPS:
            return math.nan
        stride_start = last.t_start
        if end.foot == Foot.LEFT:
            on_ground = self._contacts.duration(stride_start, end.time, lambda lf, rf: lf)
        else:
            on_ground = self._contacts.duration(stride_start, end.time, lambda lf, rf: rf)
        return on_ground / (end.time - stride_start)
