"""Frozen, validated parameters of the gait supervisor (units, bounds and origin per field)."""

import dataclasses
from dataclasses import dataclass, field
import math

from gait_supervisor.errors import ConfigError

STARTING_POINT = '/work/shared/reference/cpg-starting-point.md'


def _number(default, unit, low, high, origin):
    """Declare a numeric field with its unit, closed bounds [low, high] and origin."""
    return field(default=default,
                 metadata={'unit': unit, 'bounds': (low, high), 'origin': origin})


def _flag(default, origin):
    """Declare a boolean field with its origin."""
    return field(default=default, metadata={'kind': bool, 'origin': origin})


def check_number(key, value, low, high, unit=''):
    """Check that a value is a finite number in [low, high].

    Args:
        key: Name of the value, used in the error message.
        value: The value to check.
        low: Smallest allowed value.
        high: Largest allowed value.
        unit: Unit of the value, used in the error message.

    Returns:
        The value as a float.

    Raises:
        ConfigError: The value is not a number, not finite or out of range.
    """
    allowed = f'allowed range [{low}, {high}] {unit}'.rstrip()
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f'{key} = {value!r} is not a number; {allowed}')
    if not math.isfinite(value) or not low <= value <= high:
        raise ConfigError(f'{key} = {value!r} is outside the {allowed}')
    return float(value)


def validate_fields(obj):
    """Check every declared numeric and boolean field of a parameter dataclass.

    Raises:
        ConfigError: A field is of the wrong type or out of its bounds.
    """
    for item in dataclasses.fields(obj):
        value = getattr(obj, item.name)
        if 'bounds' in item.metadata:
            low, high = item.metadata['bounds']
            check_number(item.name, value, low, high, item.metadata['unit'])
        elif item.metadata.get('kind') is bool and not isinstance(value, bool):
            raise ConfigError(f'{item.name} = {value!r} is not a boolean (true or false)')


@dataclass(frozen=True)
class PdGains:
    """Discrete PD gains of the per-step law (DESIGN.md §5)."""

    speed_p: float = _number(0.3, 'per m/s', 0.0, 10.0, f'G_pe, {STARTING_POINT}')
    speed_d: float = _number(0.1, 'per m/s', 0.0, 10.0, f'G_de, {STARTING_POINT}')
    frequency_p: float = _number(0.8, 'per Hz', 0.0, 10.0, f'G_ps, {STARTING_POINT}')
    frequency_d: float = _number(0.2, 'per Hz', 0.0, 10.0, f'G_ds, {STARTING_POINT}')

    def __post_init__(self):
        validate_fields(self)


@dataclass(frozen=True)
class DriveLimits:
    """Saturation of the drive signals u_e and u_s (dimensionless), and the largest change
    of each from one heel strike to the next (10 = no limit)."""

    u_e_min: float = _number(0.2, '', 0.0, 10.0, STARTING_POINT)
    u_e_max: float = _number(1.0, '', 0.0, 10.0, STARTING_POINT)
    u_s_min: float = _number(0.5, '', 0.0, 10.0, STARTING_POINT)
    u_s_max: float = _number(2.5, '', 0.0, 10.0, STARTING_POINT)
    u_e_max_change: float = _number(10.0, 'per step', 0.0, 10.0,
                                    'docs/experiments.md: a jump of 0.04 falls')
    u_s_max_change: float = _number(10.0, 'per step', 0.0, 10.0,
                                    'docs/experiments.md: a jump of 0.07 falls')

    def __post_init__(self):
        validate_fields(self)
        if self.u_e_min >= self.u_e_max:
            raise ConfigError(f'u_e_min = {self.u_e_min} must be below u_e_max = {self.u_e_max}')
        if self.u_s_min >= self.u_s_max:
            raise ConfigError(f'u_s_min = {self.u_s_min} must be below u_s_max = {self.u_s_max}')


@dataclass(frozen=True)
class WashoutParams:
    """Step-to-step washout: zero on a periodic gait, damps left/right alternation.

    The term added to the drive (not accumulated) is gain * (x(n) - x(n-1)) for x = speed
    (into u_e) and x = step frequency (into u_s). A positive speed gain counters a flip
    (period-2) instability when more u_e gives a faster step (DESIGN.md §3).
    """

    enabled: bool = _flag(False, 'DESIGN.md §3 (optional)')
    speed_gain: float = _number(0.3, 'per m/s', -10.0, 10.0, 'DESIGN.md §3, 0.3 on A_h')
    frequency_gain: float = _number(0.0, 'per Hz', -10.0, 10.0, 'off until measured')

    def __post_init__(self):
        validate_fields(self)


@dataclass(frozen=True)
class StepLimits:
    """Plausibility limits of a measured step; steps outside them are discarded."""

    min_step_period: float = _number(0.2, 's', 0.01, 10.0, 'well below any human step')
    max_step_period: float = _number(3.0, 's', 0.1, 60.0, 'a stalled walker')
    max_step_length: float = _number(1.5, 'm', 0.1, 10.0, 'about twice the leg length')
    contact_timeout: float = _number(0.5, 's', 0.01, 10.0, 'foot_contacts deemed stale')

    def __post_init__(self):
        validate_fields(self)
        if self.min_step_period >= self.max_step_period:
            raise ConfigError(f'min_step_period = {self.min_step_period} must be below '
                              f'max_step_period = {self.max_step_period}')


@dataclass(frozen=True)
class TargetLimits:
    """Desired values above these are absurd and rejected (not clipped)."""

    max_speed: float = _number(3.0, 'm/s', 0.1, 20.0, 'beyond any walking speed')
    max_step_frequency: float = _number(4.0, 'Hz', 0.1, 20.0, 'beyond any walking cadence')

    def __post_init__(self):
        validate_fields(self)


@dataclass(frozen=True)
class InitialTarget:
    """Desired gait before any message arrives."""

    speed: float = _number(0.56, 'm/s', 0.0, 20.0, 'paper §3.2, transition start')
    step_frequency: float = _number(1.06, 'Hz', 0.01, 20.0, 'paper §3.2, transition start')

    def __post_init__(self):
        validate_fields(self)


def _default_vertices():
    return ((0.3, 0.8), (1.3, 0.8), (1.3, 1.6), (0.3, 1.6))


@dataclass(frozen=True)
class ReachableRegion:
    """Polygon in (speed m/s, step frequency Hz) that the walker can reach."""

    vertices: tuple = field(default_factory=_default_vertices,
                            metadata={'unit': '(m/s, Hz)', 'origin': 'config'})

    def __post_init__(self):
        check_polygon(self.vertices, '(speed, frequency)', 20.0, ('m/s', 'Hz'), 1e-9)


@dataclass(frozen=True)
class DriveRegion:
    """Optional polygon in (u_e, u_s) the drive is kept inside, within drive_limits' box:
    the stable region of the gait map where it is not a rectangle. Empty: the box only."""

    vertices: tuple = field(default=(), metadata={'unit': '(-, -)', 'origin': 'config'})

    def __post_init__(self):
        if self.vertices:
            check_polygon(self.vertices, '(u_e, u_s)', 10.0, ('', ''), 1e-12)


def check_polygon(vertices, pair, high, units, min_area):
    """Raise ConfigError unless vertices are at least 3 pairs of numbers in [0, high]
    enclosing at least min_area."""
    if len(vertices) < 3:
        raise ConfigError(f'vertices = {vertices!r} needs at least 3 points')
    for i, vertex in enumerate(vertices):
        if len(vertex) != 2:
            raise ConfigError(f'vertices[{i}] = {vertex!r} is not a {pair} pair')
        for k, unit in enumerate(units):
            check_number(f'vertices[{i}][{k}]', vertex[k], 0.0, high, unit)
    if abs(polygon_area(vertices)) < min_area:
        raise ConfigError(f'vertices = {vertices!r} enclose no area')


def polygon_area(vertices):
    """Signed area of a polygon (positive when counter-clockwise), in m/s * Hz."""
    total = 0.0
    for i, (x0, y0) in enumerate(vertices):
        x1, y1 = vertices[(i + 1) % len(vertices)]
        total += x0 * y1 - x1 * y0
    return 0.5 * total


def _flat_grid(value):
    return ((value, value), (value, value))


INTERPOLATIONS = ('bilinear', 'scattered')


@dataclass(frozen=True)
class FeedForwardTable:
    """Nominal drive over a grid of desired (speed, step frequency).

    Rows follow ``speeds`` and columns follow ``step_frequencies``. ``bilinear`` needs every
    cell; ``scattered`` accepts NaN for unmeasured cells (linear on the measured points,
    nearest outside their hull).
    """

    speeds: tuple = (0.3, 1.3)
    step_frequencies: tuple = (0.8, 1.6)
    u_e: tuple = field(default_factory=lambda: _flat_grid(0.5))
    u_s: tuple = field(default_factory=lambda: _flat_grid(1.0))
    interpolation: str = 'bilinear'

    def __post_init__(self):
        if self.interpolation not in INTERPOLATIONS:
            raise ConfigError(f'interpolation = {self.interpolation!r} is not one of '
                              f'{INTERPOLATIONS}')
        _check_axis('speeds', self.speeds, 'm/s')
        _check_axis('step_frequencies', self.step_frequencies, 'Hz')
        for name in ('u_e', 'u_s'):
            self._check_grid(name, getattr(self, name))

    def _check_grid(self, name, grid):
        shape = (len(self.speeds), len(self.step_frequencies))
        if len(grid) != shape[0] or any(len(row) != shape[1] for row in grid):
            raise ConfigError(f'{name} must have {shape[0]} rows (speeds) of {shape[1]} '
                              f'values (step frequencies)')
        finite = 0
        for i, row in enumerate(grid):
            for j, value in enumerate(row):
                if self.interpolation == 'scattered' and _is_nan(value):
                    continue
                check_number(f'{name}[{i}][{j}]', value, 0.0, 10.0)
                finite += 1
        if finite < 3:
            raise ConfigError(f'{name} has {finite} measured values; at least 3 are needed')


def _is_nan(value):
    return isinstance(value, float) and math.isnan(value)


def _check_axis(key, axis, unit):
    if len(axis) < 2:
        raise ConfigError(f'{key} = {axis!r} needs at least 2 values')
    for i, value in enumerate(axis):
        check_number(f'{key}[{i}]', value, 0.0, 20.0, unit)
    if any(b <= a for a, b in zip(axis, axis[1:])):
        raise ConfigError(f'{key} = {axis!r} must be strictly increasing')


@dataclass(frozen=True)
class SupervisorParams:
    """Everything the gait supervisor needs, validated at construction."""

    leg_length: float = _number(0.8, 'm', 0.1, 3.0, 'paper §3.1 (Froude number)')
    gravity: float = _number(9.81, 'm/s^2', 1.0, 30.0, 'standard gravity')
    gains: PdGains = field(default_factory=PdGains)
    drive_limits: DriveLimits = field(default_factory=DriveLimits)
    washout: WashoutParams = field(default_factory=WashoutParams)
    step_limits: StepLimits = field(default_factory=StepLimits)
    target_limits: TargetLimits = field(default_factory=TargetLimits)
    initial_target: InitialTarget = field(default_factory=InitialTarget)
    reachable_region: ReachableRegion = field(default_factory=ReachableRegion)
    drive_region: DriveRegion = field(default_factory=DriveRegion)
    feed_forward: FeedForwardTable = field(default_factory=FeedForwardTable)

    def __post_init__(self):
        validate_fields(self)
        limits, start = self.target_limits, self.initial_target
        check_number('initial_target.speed', start.speed, 0.0, limits.max_speed, 'm/s')
        check_number('initial_target.step_frequency', start.step_frequency, 0.01,
                     limits.max_step_frequency, 'Hz')
        box = self.drive_limits
        for i, (u_e, u_s) in enumerate(self.drive_region.vertices):
            if not (box.u_e_min - 1e-9 <= u_e <= box.u_e_max + 1e-9
                    and box.u_s_min - 1e-9 <= u_s <= box.u_s_max + 1e-9):
                raise ConfigError(f'drive_region.vertices[{i}] = ({u_e}, {u_s}) lies outside '
                                  f'drive_limits (u_e {box.u_e_min}-{box.u_e_max}, u_s '
                                  f'{box.u_s_min}-{box.u_s_max})')
