"""Where the package's own data (config, scenarios, the human reference) is found.

One rule for every node and the command line, so that each finds the same files however it
was started:

1. the source checkout this module belongs to (a `git clone`, imported from the tree):
   its own `config/` and `reference/`, so that edits count without a reinstall;
2. the ament index, when `AMENT_PREFIX_PATH` is set and holds the package (a ROS install,
   a colcon workspace, or a venv that a user put on the path);
3. the install prefix of this module (`<prefix>/lib/pythonX.Y/site-packages/cpg_walker`
   → `<prefix>/share/cpg_walker`): a pip install, found with no environment at all;
4. `sys.prefix/share/cpg_walker`.

Nothing here imports rclpy.
"""

from __future__ import annotations

import os
from pathlib import Path
import sys

__all__ = ['PACKAGE', 'PackageDataError', 'data_file', 'share_directories', 'share_directory']

PACKAGE = 'cpg_walker'
_SITE_FOLDERS = ('site-packages', 'dist-packages')


class PackageDataError(FileNotFoundError):
    """A file of the package's own data is in none of the places it is looked for."""


def _source_tree() -> Path | None:
    root = Path(__file__).resolve().parents[2]   # cpg_walker/common/share.py -> the checkout
    if (root / 'package.xml').is_file() and (root / 'setup.py').is_file():
        return root
    return None


def _ament_share() -> Path | None:
    if not os.environ.get('AMENT_PREFIX_PATH'):
        return None
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory(PACKAGE))
    except (ImportError, LookupError, ValueError, OSError):
        return None


def _install_prefix_share() -> Path | None:
    # Not resolved: a symlinked install (colcon --symlink-install) keeps its own prefix.
    here = Path(os.path.abspath(__file__))
    for parent in here.parents:
        if parent.name in _SITE_FOLDERS and len(parent.parents) >= 3:
            return parent.parents[2] / 'share' / PACKAGE
    return None


def share_directories() -> list[Path]:
    """Existing directories laid out like share/cpg_walker, in the order they are searched."""
    candidates = [_source_tree(), _ament_share(), _install_prefix_share(),
                  Path(sys.prefix) / 'share' / PACKAGE]
    found: list[Path] = []
    for candidate in candidates:
        if candidate is not None and candidate.is_dir() and candidate not in found:
            found.append(candidate)
    return found


def share_directory() -> Path:
    """The first of share_directories().

    Raises:
        PackageDataError: the package's data is installed nowhere this module can see.
    """
    found = share_directories()
    if not found:
        raise PackageDataError(
            f'the {PACKAGE} package data (config/, reference/) was not found: not in a source '
            f'checkout, not on AMENT_PREFIX_PATH, not under {_install_prefix_share()} or '
            f'{Path(sys.prefix) / "share" / PACKAGE}; reinstall the package (pip install .)')
    return found[0]


def data_file(*parts: str) -> Path:
    """The package's file share/cpg_walker/<parts...>, from the first directory holding it.

    Args:
        *parts: path components below the share directory, e.g. ('config', 'cpg.yaml').

    Raises:
        PackageDataError: no searched directory holds the file; the message lists them.
    """
    searched = share_directories()
    for directory in searched:
        path = directory.joinpath(*parts)
        if path.is_file():
            return path
    where = ', '.join(str(d) for d in searched) or 'no share directory found'
    raise PackageDataError(f'{PACKAGE} data file {"/".join(parts)} not found (searched: '
                           f'{where}); reinstall the package (pip install .)')
