"""A bag directory on disk: where a new one may go, its storage file, whether it was closed."""

from __future__ import annotations

import os
from pathlib import Path

from rosbags.rosbag2 import Reader, ReaderError

from cpg_walker.common.errors import (
    BagExistsError,
    BagNotFoundError,
    BagPathError,
    ForeignBagError,
)

_MCAP_MAGIC = b'\x89MCAP0\r\n'


def check_output_path(path: Path | str) -> Path:
    """Check that a new bag directory can be created at path, without creating it.

    Args:
        path: Bag directory to be created.

    Returns:
        The path as an absolute Path.

    Raises:
        BagExistsError: Something exists at path already.
        BagPathError: The parent directory is missing, not a directory, or not writable.
    """
    path = Path(path).expanduser().absolute()
    if path.exists() or path.is_symlink():
        raise BagExistsError(f'output {str(path)!r} exists already; bags are never overwritten')
    parent = path.parent
    if parent.exists() and not parent.is_dir():
        raise BagPathError(f'output {str(path)!r}: {str(parent)!r} is not a directory')
    if not parent.is_dir():
        raise BagPathError(
            f'output {str(path)!r}: parent directory {str(parent)!r} does not exist')
    if not os.access(parent, os.W_OK | os.X_OK):
        raise BagPathError(
            f'output {str(path)!r}: parent directory {str(parent)!r} is not writable')
    return path


def find_storage_file(path: Path) -> Path | None:
    """Return the single .mcap or .db3 file of a bag directory, or None."""
    files = sorted([*path.glob('*.mcap'), *path.glob('*.db3')])
    return files[0] if files else None


def _mcap_has_footer(file: Path) -> bool:
    size = file.stat().st_size
    if size < 8 + 37:
        return False
    with file.open('rb') as bio:
        bio.seek(-8, os.SEEK_END)
        return bio.read(8) == _MCAP_MAGIC


def is_complete(path: Path | str) -> bool:
    """Whether a bag directory was closed properly (metadata.yaml and, for MCAP, a footer).

    Raises:
        BagNotFoundError: path does not exist.
        ForeignBagError: path holds no .mcap or .db3 file.
    """
    path = Path(path)
    if not path.exists():
        raise BagNotFoundError(f'bag {str(path)!r} does not exist')
    if not path.is_dir():
        raise ForeignBagError(f'bag {str(path)!r} is not a rosbag2 bag directory')
    file = find_storage_file(path)
    if file is None:
        raise ForeignBagError(
            f'bag {str(path)!r} is not a rosbag2 bag: it has no .mcap or .db3 file')
    if not (path / 'metadata.yaml').is_file():
        return False
    return file.suffix != '.mcap' or _mcap_has_footer(file)


def metadata_problem(path: Path | str) -> str:
    """Why rosbags cannot open a bag whose metadata.yaml exists ('' when it can): a
    metadata.yaml that is not YAML, lacks keys or names files that are not there."""
    reader = Reader(Path(path))
    try:
        reader.open()
    except (ReaderError, OSError, KeyError, TypeError, ValueError) as err:
        return ' '.join(str(err).split()) or type(err).__name__
    reader.close()
    return ''
