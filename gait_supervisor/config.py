"""Loading and validating the supervisor's YAML configuration (config/supervisor.yaml)."""

import dataclasses
import math
from pathlib import Path

from cpg_walker.common.yaml_config import ConfigFileError, read_yaml
from gait_supervisor.errors import ConfigError
from gait_supervisor.params import DriveLimits, DriveRegion, FeedForwardTable, InitialTarget
from gait_supervisor.params import PdGains
from gait_supervisor.params import ReachableRegion, StepLimits, SupervisorParams
from gait_supervisor.params import TargetLimits, WashoutParams

FLAT_SECTIONS = {
    'gains': PdGains,
    'drive_limits': DriveLimits,
    'washout': WashoutParams,
    'step_limits': StepLimits,
    'target_limits': TargetLimits,
    'initial_target': InitialTarget,
}
TOP_LEVEL = ('leg_length', 'gravity', 'reachable_region', 'drive_region', 'feed_forward',
             *FLAT_SECTIONS)


def read_yaml_mapping(path):
    """Read a YAML file that must hold a mapping.

    Raises:
        ConfigError: The file is missing, unreadable, not YAML or not a mapping.
    """
    path = Path(path)
    try:
        data = read_yaml(path)
    except ConfigFileError as error:
        raise ConfigError(str(error)) from None
    if not isinstance(data, dict):
        raise ConfigError(f'{path}: expected a mapping of keys, found {type(data).__name__}')
    return data


def check_keys(where, mapping, allowed):
    """Raise ConfigError naming ``where`` when the mapping has a key not in ``allowed``."""
    if not isinstance(mapping, dict):
        raise ConfigError(f'{where} = {mapping!r} must be a mapping')
    unknown = sorted(set(map(str, mapping)) - set(allowed))
    if unknown:
        raise ConfigError(f'{where} has unknown key(s) {unknown}; allowed: {sorted(allowed)}')


def load_supervisor_params(path):
    """Load SupervisorParams from a YAML file; absent keys keep their defaults.

    Args:
        path: File path.

    Returns:
        Validated SupervisorParams.

    Raises:
        ConfigError: With the file, the key, the bad value and the allowed range.
    """
    data = read_yaml_mapping(path)
    try:
        check_keys('top level', data, TOP_LEVEL)
        sections = {name: _section(name, cls, data.get(name, {}))
                    for name, cls in FLAT_SECTIONS.items()}
        if 'reachable_region' in data:
            sections['reachable_region'] = _region(
                data['reachable_region'], 'reachable_region', ReachableRegion,
                '[speed m/s, step frequency Hz]')
        if 'drive_region' in data:
            sections['drive_region'] = _region(data['drive_region'], 'drive_region',
                                               DriveRegion, '[u_e, u_s]')
        if 'feed_forward' in data:
            sections['feed_forward'] = _table(data['feed_forward'])
        for key in ('leg_length', 'gravity'):
            if key in data:
                sections[key] = data[key]
        return SupervisorParams(**sections)
    except ConfigError as error:
        raise ConfigError(f'{path}: {error}') from error


def _section(name, cls, mapping):
    allowed = [item.name for item in dataclasses.fields(cls)]
    check_keys(name, mapping, allowed)
    try:
        return cls(**mapping)
    except ConfigError as error:
        raise ConfigError(f'{name}.{error}') from error


def _region(mapping, name, cls, pair):
    check_keys(name, mapping, ('vertices',))
    vertices = mapping.get('vertices')
    if not isinstance(vertices, list):
        raise ConfigError(f'{name}.vertices = {vertices!r} must be a list of {pair} pairs')
    pairs = tuple(tuple(v) if isinstance(v, list) else (v,) for v in vertices)
    try:
        return cls(vertices=pairs)
    except ConfigError as error:
        raise ConfigError(f'{name}.{error}') from error


def _table(mapping):
    keys = [item.name for item in dataclasses.fields(FeedForwardTable)]
    check_keys('feed_forward', mapping, keys)
    missing = [key for key in keys if key != 'interpolation' and key not in mapping]
    if missing:
        raise ConfigError(f'feed_forward is missing key(s) {missing}')
    fields = {'interpolation': mapping.get('interpolation', 'bilinear')}
    for key in ('speeds', 'step_frequencies'):
        fields[key] = _as_tuple(f'feed_forward.{key}', mapping[key])
    for key in ('u_e', 'u_s'):
        rows = _as_tuple(f'feed_forward.{key}', mapping[key])
        fields[key] = tuple(_as_tuple(f'feed_forward.{key}[{i}]', row, null_is_nan=True)
                            for i, row in enumerate(rows))
    try:
        return FeedForwardTable(**fields)
    except ConfigError as error:
        raise ConfigError(f'feed_forward.{error}') from error


def _as_tuple(key, value, null_is_nan=False):
    if not isinstance(value, list):
        raise ConfigError(f'{key} = {value!r} must be a list')
    if null_is_nan:
        return tuple(math.nan if item is None else item for item in value)
    return tuple(value)
