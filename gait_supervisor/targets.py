"""Desired gait targets: validation of requests and clipping to the reachable region."""

from dataclasses import dataclass
import math

from gait_supervisor.errors import TargetError


@dataclass(frozen=True)
class Target:
    """A desired gait.

    Attributes:
        speed: Desired forward speed, m/s.
        step_frequency: Desired step frequency, Hz (steps per second).
    """

    speed: float
    step_frequency: float


@dataclass(frozen=True)
class TargetUpdate:
    """Outcome of a new request.

    Attributes:
        requested: The pair as requested (after validation).
        applied: The pair the controller will chase (inside the reachable region).
        clipped: True when ``applied`` differs from ``requested``.
    """

    requested: Target
    applied: Target
    clipped: bool


def validate_desired(name, value, maximum, unit, allow_zero=True):
    """Check a requested speed or step frequency.

    Args:
        name: 'desired speed' or 'desired step frequency' (for the message).
        value: The requested value.
        maximum: Largest sensible value; above it the request is absurd.
        unit: Unit of the value.
        allow_zero: Whether 0 is an acceptable request.

    Returns:
        The value as a float.

    Raises:
        TargetError: The value is not a finite number in range.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TargetError(f'{name} {value!r} is not a number')
    value = float(value)
    low_ok = value >= 0.0 if allow_zero else value > 0.0
    if not math.isfinite(value) or not low_ok or value > maximum:
        low = '[0' if allow_zero else '(0'
        raise TargetError(f'{name} {value!r} {unit} rejected: allowed {low}, {maximum}] {unit}')
    return value


class RegionClipper:
    """Clips (speed, step frequency) pairs into a polygon, keeping the speed if it can.

    A point outside whose speed the polygon reaches at some step frequency keeps its speed
    and has its frequency moved into the polygon's band at that speed (the walker walks at
    the speed asked for, at the nearest cadence it can); a point beyond the polygon's speeds
    is moved to the nearest point of the boundary, distance measured in (m/s, Hz) as they
    are.
    """

    def __init__(self, vertices):
        """Build from the polygon's vertices, a sequence of (speed m/s, frequency Hz)."""
        self._vertices = tuple((float(v), float(f)) for v, f in vertices)

    def contains(self, speed, frequency):
        """True when the point lies inside the polygon or on its boundary."""
        if self._boundary_distance(speed, frequency)[0] < 1e-12:
            return True
        inside = False
        for (x0, y0), (x1, y1) in self._edges():
            if (y0 > frequency) != (y1 > frequency):
                x_cross = x0 + (frequency - y0) * (x1 - x0) / (y1 - y0)
                if speed < x_cross:
                    inside = not inside
        return inside

    def clip(self, target):
        """Return the target itself when reachable, else the nearest boundary point.

        Args:
            target: The requested Target.

        Returns:
            (Target, clipped flag).
        """
        if self.contains(target.speed, target.step_frequency):
            return target, False
        band = self.frequency_band(target.speed)
        if band is not None:
            frequency = min(max(target.step_frequency, band[0]), band[1])
            if self.contains(target.speed, frequency):
                return Target(target.speed, frequency), True
        _, point = self._boundary_distance(target.speed, target.step_frequency)
        return Target(point[0], point[1]), True

    def project(self, x, y):
        """(x, y) itself when inside the polygon, else the nearest boundary point."""
        if self.contains(x, y):
            return x, y
        return self._boundary_distance(x, y)[1]

    def frequency_band(self, speed):
        """(lowest, highest) step frequency (Hz) of the polygon at this speed (m/s), or None
        when the polygon does not reach the speed."""
        hits = []
        for (x0, y0), (x1, y1) in self._edges():
            if min(x0, x1) <= speed <= max(x0, x1):
                if x1 == x0:
                    hits += [y0, y1]
                else:
                    hits.append(y0 + (speed - x0) * (y1 - y0) / (x1 - x0))
        return (min(hits), max(hits)) if hits else None

    def _edges(self):
        count = len(self._vertices)
        return [(self._vertices[i], self._vertices[(i + 1) % count]) for i in range(count)]

    def _boundary_distance(self, speed, frequency):
        best = (math.inf, None)
        for (x0, y0), (x1, y1) in self._edges():
            dx, dy = x1 - x0, y1 - y0
            t = ((speed - x0) * dx + (frequency - y0) * dy) / (dx * dx + dy * dy or 1.0)
            t = min(1.0, max(0.0, t))
            px, py = x0 + t * dx, y0 + t * dy
            dist = math.hypot(speed - px, frequency - py)
            if dist < best[0]:
                best = (dist, (px, py))
        return best
