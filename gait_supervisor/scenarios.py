"""Scenarios: timelines of desired speed and step frequency in sim time, and their playback."""

from dataclasses import dataclass
import math
from pathlib import Path

from gait_supervisor.config import check_keys, read_yaml_mapping
from gait_supervisor.errors import ConfigError, ScenarioError
from gait_supervisor.params import check_number

MAX_TIME = 1.0e6           # s
MAX_SPEED = 3.0            # m/s, as the supervisor's default target_limits
MAX_STEP_FREQUENCY = 4.0   # Hz
SCENARIO_KEYS = ('name', 'description', 'end_time', 'timeline')
ENTRY_KEYS = ('time', 'speed', 'step_frequency')


@dataclass(frozen=True)
class Waypoint:
    """From ``time`` (sim s) on, the desired gait is ``speed`` (m/s), ``step_frequency`` (Hz)."""

    time: float
    speed: float
    step_frequency: float


@dataclass(frozen=True)
class Scenario:
    """A validated timeline.

    Attributes:
        name: Short name (the file's stem unless given).
        description: One line for humans.
        end_time: Sim time at which the scenario ends, s.
        waypoints: Tuple of Waypoint, strictly increasing in time.
    """

    name: str
    description: str
    end_time: float
    waypoints: tuple

    def index_at(self, time):
        """Index of the waypoint in force at sim time (s), or -1 before the first one."""
        index = -1
        for i, waypoint in enumerate(self.waypoints):
            if waypoint.time <= time:
                index = i
        return index


def load_scenario(path):
    """Load and validate a scenario file.

    Raises:
        ScenarioError: Naming the file, the key (e.g. ``timeline[2].speed``), the value and
            the allowed range.
    """
    path = Path(path)
    try:
        data = read_yaml_mapping(path)
        return _build(path, data)
    except ScenarioError:
        raise
    except ConfigError as error:
        text = str(error)
        raise ScenarioError(text if text.startswith(str(path)) else f'{path}: {text}') from None


def _build(path, data):
    check_keys('top level', data, SCENARIO_KEYS)
    for key in ('end_time', 'timeline'):
        if key not in data:
            raise ConfigError(f'missing key {key!r}')
    timeline = data['timeline']
    if not isinstance(timeline, list) or not timeline:
        raise ConfigError(f'timeline = {timeline!r} must be a non-empty list of entries')
    waypoints = tuple(_waypoint(i, entry) for i, entry in enumerate(timeline))
    for i in range(1, len(waypoints)):
        if waypoints[i].time <= waypoints[i - 1].time:
            raise ConfigError(f'timeline[{i}].time = {waypoints[i].time} must be later than '
                              f'timeline[{i - 1}].time = {waypoints[i - 1].time}')
    end_time = check_number('end_time', data['end_time'], waypoints[-1].time, MAX_TIME, 's')
    name = data.get('name', path.stem)
    description = data.get('description', '')
    for key, value in (('name', name), ('description', description)):
        if not isinstance(value, str):
            raise ConfigError(f'{key} = {value!r} must be a string')
    return Scenario(name, description, end_time, waypoints)


def _waypoint(index, entry):
    where = f'timeline[{index}]'
    check_keys(where, entry, ENTRY_KEYS)
    missing = [key for key in ENTRY_KEYS if key not in entry]
    if missing:
        raise ConfigError(f'{where} is missing key(s) {missing}')
    time = check_number(f'{where}.time', entry['time'], 0.0, MAX_TIME, 's')
    speed = check_number(f'{where}.speed', entry['speed'], 0.0, MAX_SPEED, 'm/s')
    frequency = check_number(f'{where}.step_frequency', entry['step_frequency'], 0.0,
                             MAX_STEP_FREQUENCY, 'Hz')
    if frequency == 0.0:
        raise ConfigError(f'{where}.step_frequency = 0 is not allowed; allowed range '
                          f'(0, {MAX_STEP_FREQUENCY}] Hz')
    return Waypoint(time, speed, frequency)


def resolve_scenario_path(scenario, share_directories=()):
    """Turn a path or a scenario name into a file path.

    Args:
        scenario: A path to a YAML file, or a name (with or without '.yaml') of a file in
            ``<share directory>/config/scenarios``.
        share_directories: Directories laid out like the package's share directory, tried
            in order.

    Returns:
        The Path of an existing file.

    Raises:
        ScenarioError: Nothing matches; the message lists where it looked.
    """
    given = Path(scenario).expanduser()
    candidates = [given]
    if given.parent == Path('.'):
        for share in share_directories:
            folder = Path(share) / 'config' / 'scenarios'
            candidates += [folder / given.name, folder / f'{given.name}.yaml']
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    looked = ', '.join(str(c) for c in candidates)
    raise ScenarioError(f'scenario {scenario!r} not found (looked at: {looked})')


class ScenarioPlayer:
    """Decides, from sim time alone, when to publish which target.

    A waypoint is published when its time is reached; the target in force is published
    again every ``republish_period`` s of sim time so late joiners get it. Sim time going
    backward (a walker reset) restarts the timeline.
    """

    def __init__(self, scenario, republish_period=1.0):
        """Build from a Scenario and the republish period (s, > 0)."""
        check_number('republish_period', republish_period, 1e-3, 3600.0, 's')
        self.scenario = scenario
        self._period = float(republish_period)
        self._index = -1
        self._last_publish = -math.inf
        self._last_time = -math.inf
        self.restarts = 0

    def tick(self, time):
        """Advance to sim time (s).

        Returns:
            The Waypoint to publish now, or None.
        """
        if time < self._last_time:
            self.restarts += 1
            self._index, self._last_publish = -1, -math.inf
        self._last_time = time
        index = self.scenario.index_at(time)
        if index < 0:
            return None
        if index != self._index or time - self._last_publish >= self._period:
            self._index, self._last_publish = index, time
            return self.scenario.waypoints[index]
        return None

    @property
    def current(self):
        """The Waypoint last published, or None before the first."""
        return self.scenario.waypoints[self._index] if self._index >= 0 else None

    def finished(self, time):
        """True once sim time (s) has reached the scenario's end_time."""
        return time >= self.scenario.end_time
