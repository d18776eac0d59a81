"""Neural signal controller: per-step PD law on (speed, step frequency) -> (u_e, u_s)."""

from dataclasses import dataclass

import numpy as np

from gait_supervisor.feedforward import FeedForwardMap
from gait_supervisor.targets import RegionClipper, Target, TargetUpdate, validate_desired

CONTIGUITY_EPS = 1e-9   # s


@dataclass(frozen=True)
class Drive:
    """Drive signals for the CPG (dimensionless).

    Attributes:
        u_e: Equilibrium drive (tonic input to the equilibrium units).
        u_s: Stiffness drive (scale of the joint stiffnesses).
        saturated_e: u_e was held at a limit.
        saturated_s: u_s was held at a limit.
    """

    u_e: float
    u_s: float
    saturated_e: bool = False
    saturated_s: bool = False


class NeuralSignalController:
    """DESIGN.md §5 law with feed-forward, saturation, anti-windup and optional washout.

    At each heel strike ending step n with speed V(n) and step frequency f(n):

        c_e(n+1) = c_e(n) + G_pe (V* - V(n)) + G_de (V(n-1) - V(n))
        c_s(n+1) = c_s(n) + G_ps (f* - f(n)) + G_ds (f(n-1) - f(n))
        u = sat(u_ff(V*, f*) + c + w),  w = washout gains * (x(n) - x(n-1))

    u_ff + c also moves at most drive_limits.u_*_max_change from the drive in effect, per
    heel strike (a ramp instead of a jump when the target changes).

    c is the accumulated correction to the feed-forward u_ff, kept so that u_ff + c stays
    inside the limits (no wind-up); w is not accumulated. Derivative and washout terms
    need the previous step to be contiguous with this one.
    """

    def __init__(self, params):
        """Build from SupervisorParams; the target starts at params.initial_target."""
        self._params = params
        self._feed_forward = FeedForwardMap(params.feed_forward)
        self._clipper = RegionClipper(params.reachable_region.vertices)
        region = params.drive_region.vertices
        self._drive_region = RegionClipper(region) if region else None
        start = params.initial_target
        self._requested = Target(start.speed, start.step_frequency)
        self._applied, self._clipped = self._clipper.clip(self._requested)
        self._correction = np.zeros(2)
        self._last_step = None
        self._drive = self._compose(np.zeros(2))

    @property
    def target(self):
        """The Target being chased (inside the reachable region)."""
        return self._applied

    @property
    def requested(self):
        """The last valid requested Target (possibly outside the region)."""
        return self._requested

    @property
    def clipped(self):
        """True when the requested target had to be clipped to the region."""
        return self._clipped

    @property
    def drive(self):
        """The current Drive."""
        return self._drive

    def set_desired_speed(self, speed):
        """Request a speed (m/s); returns a TargetUpdate, raises TargetError when invalid."""
        limit = self._params.target_limits.max_speed
        value = validate_desired('desired speed', speed, limit, 'm/s')
        return self._request(Target(value, self._requested.step_frequency))

    def set_desired_step_frequency(self, frequency):
        """Request a step frequency (Hz); returns a TargetUpdate, raises TargetError."""
        limit = self._params.target_limits.max_step_frequency
        value = validate_desired('desired step frequency', frequency, limit, 'Hz',
                                 allow_zero=False)
        return self._request(Target(self._requested.speed, value))

    def _request(self, requested):
        self._requested = requested
        self._applied, self._clipped = self._clipper.clip(requested)
        return TargetUpdate(requested, self._applied, self._clipped)

    def nominal(self):
        """Feed-forward drive (u_e, u_s) for the current target, before saturation."""
        return self._feed_forward(self._applied.speed, self._applied.step_frequency)

    def reset(self):
        """Drop the accumulated correction and step history; drive becomes the nominal one."""
        self._correction = np.zeros(2)
        self._last_step = None
        self._drive = None   # a restarted walker takes the nominal drive at once
        self._drive = self._compose(np.zeros(2))
        return self._drive

    def update(self, step):
        """Apply the law at a heel strike.

        Args:
            step: StepMetrics of the step just ended, or None when the heel strike ended no
                measurable step (the drive is then recomputed for the current target only).

        Returns:
            The new Drive.
        """
        if step is None:
            self._last_step = None
            self._drive = self._compose(np.zeros(2))
            return self._drive
        previous = self._last_step
        if previous is not None and abs(previous.t_end - step.t_start) > CONTIGUITY_EPS:
            previous = None
        measured = np.array([step.speed, step.step_frequency])
        change = np.zeros(2) if previous is None else measured - np.array(
            [previous.speed, previous.step_frequency])
        self._correction += self._pd_increment(measured, change)
        self._last_step = step
        self._drive = self._compose(self._washout(change))
        return self._drive

    def _pd_increment(self, measured, change):
        gains = self._params.gains
        error = np.array([self._applied.speed, self._applied.step_frequency]) - measured
        proportional = np.array([gains.speed_p, gains.frequency_p]) * error
        derivative = -np.array([gains.speed_d, gains.frequency_d]) * change
        return proportional + derivative

    def _washout(self, change):
        washout = self._params.washout
        if not washout.enabled:
            return np.zeros(2)
        return np.array([washout.speed_gain, washout.frequency_gain]) * change

    def _rate_limited(self, drive):
        """`drive` moved at most the per-step limits away from the drive now in effect."""
        previous = getattr(self, '_drive', None)
        if previous is None:
            return drive
        limits = self._params.drive_limits
        step = np.array([limits.u_e_max_change, limits.u_s_max_change])
        now = np.array([previous.u_e, previous.u_s])
        return np.clip(drive, now - step, now + step)

    def _confine(self, drive):
        """The drive inside the box of drive_limits and, if one is set, the drive region
        (a point outside it moves to the nearest point of its boundary)."""
        limits = self._params.drive_limits
        low = np.array([limits.u_e_min, limits.u_s_min])
        high = np.array([limits.u_e_max, limits.u_s_max])
        boxed = np.clip(drive, low, high)
        if self._drive_region is None:
            return boxed
        return np.array(self._drive_region.project(float(boxed[0]), float(boxed[1])))

    def _compose(self, washout):
        nominal = np.array(self.nominal())
        wanted = nominal + self._correction
        inside = self._confine(wanted)
        held = self._rate_limited(inside)
        self._correction = held - nominal
        raw = held + washout
        command = self._confine(raw)
        # A channel is saturated when a limit moved it (the correction is then held there:
        # no wind-up), whether on the way in or after the washout.
        saturated = (np.abs(command - raw) > 1e-12) | (np.abs(inside - wanted) > 1e-12)
        return Drive(float(command[0]), float(command[1]),
                     bool(saturated[0]), bool(saturated[1]))
