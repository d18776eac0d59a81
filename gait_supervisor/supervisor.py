"""The gait supervisor without ROS: step measurement feeding the neural signal controller."""

from dataclasses import dataclass

import math

from gait_supervisor.control_law import NeuralSignalController
from gait_supervisor.errors import TargetError
from gait_supervisor.steps import StepMeter

DISCARD_REASONS = ('duplicate', 'out_of_order', 'missing_event', 'implausible_period',
                   'implausible_length', 'no_hip_data', 'dropped')


@dataclass(frozen=True)
class HeelStrikeUpdate:
    """What the supervisor produced at one heel strike.

    Attributes:
        time: Sim time of the heel strike, s.
        foot: The striking Foot.
        step: StepMetrics of the step it ended, or None (see note).
        note: 'step' or the reason there is no step (StrikeOutcome.note).
        drive_during_step: The Drive in effect over that step, or None.
        drive: The new Drive to send to the CPG.
    """

    time: float
    foot: object
    step: object
    note: str
    drive_during_step: object
    drive: object


class GaitSupervisor:
    """Per heel strike: measure the step, update (u_e, u_s) towards the desired gait."""

    def __init__(self, params):
        """Build from validated SupervisorParams."""
        self.params = params
        self.meter = StepMeter(params)
        self.controller = NeuralSignalController(params)
        self.falls = 0
        self.rejected_targets = 0
        self.last_update = None

    @property
    def drive(self):
        """The Drive currently in effect."""
        return self.controller.drive

    def set_desired_speed(self, speed):
        """Request a speed (m/s); returns a TargetUpdate, raises TargetError (counted)."""
        return self._count_rejection(self.controller.set_desired_speed, speed)

    def set_desired_step_frequency(self, frequency):
        """Request a step frequency (Hz); returns a TargetUpdate, raises TargetError."""
        return self._count_rejection(self.controller.set_desired_step_frequency, frequency)

    def _count_rejection(self, setter, value):
        try:
            return setter(value)
        except TargetError:
            self.rejected_targets += 1
            raise

    def health(self):
        """Problems (list of text, empty when healthy) and key values for diagnostics."""
        controller, drive = self.controller, self.controller.drive
        problems = [text for flag, text in (
            (controller.clipped, 'target clipped to the reachable region'),
            (drive.saturated_e or drive.saturated_s, 'drive saturated'),
            (self.falls > 0, f'{self.falls} fall(s)'),
            (self.rejected_targets > 0, f'{self.rejected_targets} target(s) rejected'))
            if flag]
        step = self.last_update.step if self.last_update is not None else None
        values = {
            'desired_speed': controller.target.speed,
            'desired_step_frequency': controller.target.step_frequency,
            'requested_speed': controller.requested.speed,
            'requested_step_frequency': controller.requested.step_frequency,
            'u_e': drive.u_e, 'u_s': drive.u_s,
            'steps': self.meter.counts['step'], 'falls': self.falls,
            'rejected_targets': self.rejected_targets,
            'last_speed': step.speed if step else math.nan,
            'last_step_frequency': step.step_frequency if step else math.nan,
        }
        values.update({f'discarded_{key}': self.meter.counts[key] for key in DISCARD_REASONS})
        return problems, values

    def add_hip_sample(self, time, hip_x):
        """Hip forward position hip_x (m) at sim time (s); raises MeasurementError."""
        self.meter.add_hip_sample(time, hip_x)

    def add_contacts(self, time, left, right):
        """Whether each foot touches the ground at sim time (s)."""
        self.meter.add_contacts(time, left, right)

    def add_samples(self, times, hip_x, left, right):
        """Hip positions (m) at sim times (s) with the same contacts all along (see
        StepMeter.add_samples); raises MeasurementError."""
        self.meter.add_samples(times, hip_x, left, right)

    @property
    def waiting(self):
        """Whether a heel strike waits for the hip or contact data that resolve it."""
        return self.meter.waiting

    def add_heel_strike(self, time, foot):
        """Queue a heel strike; True unless ignored as a duplicate or out of order."""
        return self.meter.add_heel_strike(time, foot)

    def fall(self):
        """The walker fell: drop the step in progress and hold the drive."""
        self.falls += 1
        self.meter.fall()

    def reset(self):
        """The walker was reset: forget the measurements and return to the nominal drive."""
        self.meter.reset()
        return self.controller.reset()

    def poll(self, contacts_lost=None):
        """Resolve waiting heel strikes and update the drive once for each.

        Args:
            contacts_lost: see StepMeter.poll.

        Returns:
            A list of HeelStrikeUpdate, oldest first.
        """
        updates = []
        for outcome in self.meter.poll(contacts_lost):
            during = self.controller.drive if outcome.step is not None else None
            drive = self.controller.update(outcome.step)
            update = HeelStrikeUpdate(outcome.strike.time, outcome.strike.foot, outcome.step,
                                      outcome.note, during, drive)
            updates.append(update)
            self.last_update = update
        return updates
