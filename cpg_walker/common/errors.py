"""Typed exceptions of the cpg_walker package (bags, analysis, command line)."""

__all__ = [
    'AnalysisError',
    'BagError',
    'BagExistsError',
    'BagNotFoundError',
    'BagPathError',
    'BagReadError',
    'BagWriteError',
    'CpgWalkerError',
    'EmptyBagError',
    'ForeignBagError',
    'MissingTopicError',
    'NodeParameterError',
    'RecoveryError',
    'ReferenceDataError',
    'TruncatedBagError',
]


class CpgWalkerError(Exception):
    """Base class of every error raised by cpg_walker."""


class NodeParameterError(CpgWalkerError, ValueError):
    """A node parameter holds a value it does not allow (named in the message)."""


class BagError(CpgWalkerError):
    """A rosbag2 bag cannot be written or read as asked."""


class BagExistsError(BagError):
    """The output bag directory exists already; bags are never overwritten."""


class BagPathError(BagError):
    """The output path cannot be written (missing parent, no permission, not a directory)."""


class BagWriteError(BagError):
    """Writing to an open bag failed (a full disk, an I/O error): the recording is cut."""


class BagNotFoundError(BagError):
    """The bag path does not exist."""


class ForeignBagError(BagError):
    """The path exists but holds no rosbag2 bag (no metadata.yaml, no .mcap or .db3 file)."""


class BagReadError(BagError):
    """The bag exists but its contents cannot be read."""


class TruncatedBagError(BagReadError):
    """The bag's storage file ends early (no MCAP footer or no metadata.yaml)."""


class EmptyBagError(BagReadError):
    """The bag holds no messages."""


class RecoveryError(BagError):
    """A truncated bag could not be rebuilt."""


class AnalysisError(CpgWalkerError):
    """A run cannot be analysed (too few steps, inconsistent data)."""


class MissingTopicError(AnalysisError):
    """The bag lacks a topic the analysis needs."""


class ReferenceDataError(AnalysisError):
    """The human reference file is missing, malformed or inconsistent."""
