"""Typed exceptions of the gait supervisor."""


class SupervisorError(Exception):
    """Base class of every error raised by the gait supervisor's cores."""


class ConfigError(SupervisorError):
    """A parameter or configuration file holds a missing, malformed or out-of-range value."""


class ScenarioError(ConfigError):
    """A scenario file is missing, malformed or holds an out-of-range value."""


class TargetError(SupervisorError):
    """A desired speed or step frequency is not finite, negative or absurdly large."""


class MeasurementError(SupervisorError):
    """A sensor sample (hip position, foot contacts, gait event) cannot be used."""
