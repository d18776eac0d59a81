"""Typed errors of the CPG controller core."""


class CpgError(Exception):
    """Base class of every error raised by the cpg_controller core."""


class CpgParamError(CpgError, ValueError):
    """A parameter or configuration entry is missing, of the wrong type or out of range."""


class CpgInputError(CpgError, ValueError):
    """A step input (sensors, drive, time step) is not finite, malformed or out of range."""


class CpgSetupError(CpgError):
    """The configured network cannot be built (e.g. the hip units do not oscillate)."""
