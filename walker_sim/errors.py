"""Typed errors of the walker simulator core."""


class WalkerError(Exception):
    """Base class of every error raised by the walker_sim core."""


class ParameterError(WalkerError, ValueError):
    """A parameter is missing, of the wrong type or outside its allowed range."""


class CommandError(WalkerError, ValueError):
    """A joint command has the wrong shape, is not finite or is out of range."""


class StateError(WalkerError, ValueError):
    """A state is malformed (wrong length, not finite) or violates its constraints."""


class SimulationEnded(WalkerError):
    """The walker has fallen (or the run was stopped); reset before stepping again."""


class PhaseSpecError(WalkerError, ValueError):
    """A prescribed phase sequence is malformed (a guard that cannot fire in its phase, an
    unknown contact, consecutive phases that cannot follow each other)."""


class PhaseSequenceError(WalkerError):
    """A trajectory left its prescribed phase sequence: a phase-end map did not land in the
    next phase's contact set, an impact was not admissible, or a guard was never reached."""


class OrbitError(WalkerError):
    """A periodic-orbit problem is malformed, or its start is not a section state of the
    step map (walker_sim.orbits)."""
