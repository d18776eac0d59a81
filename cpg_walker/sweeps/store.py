"""Sweep results as CSV, one row per point as it arrives, with a provenance sidecar."""

from __future__ import annotations

import csv
import datetime
import hashlib
import json
import math
import os
import platform
import subprocess
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from cpg_walker.sweeps.core import SweepError

__all__ = ['ResultStore', 'git_state', 'parse_cell', 'provenance']

ROOT = Path(__file__).resolve().parents[2]
#: Directories whose uncommitted changes would change the numbers.
CORE_PATHS = ('walker_sim', 'cpg_controller', 'gait_supervisor', 'cpg_walker/loop/closed_loop.py',
              'cpg_walker/loop/step_map.py', 'cpg_walker/sweeps', 'config')


def _git(*cmd: str) -> str:
    try:
        return subprocess.run(['git', *cmd], cwd=ROOT, capture_output=True, text=True,
                              check=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ''


def git_state(paths: Sequence[str] = CORE_PATHS) -> tuple[str, str]:
    """The checkout's HEAD commit and `git status --porcelain` of paths ('' without git)."""
    return _git('rev-parse', 'HEAD'), _git('status', '--porcelain', '--', *paths)


def _version(name: str) -> str:
    from importlib import metadata
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return 'not installed'


def file_sha256(path: str | Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def provenance(config_files: Iterable[str | Path] = ()) -> dict:
    """Where the numbers come from: commit, uncommitted core changes, versions, config hashes.

    Args:
        config_files: files whose content decides the results (their SHA-256 is recorded).
    """
    commit, changed = git_state()
    return {
        'git_commit': commit,
        'uncommitted_core_changes': changed,
        'package_version': _version('cpg_walker'),
        'versions': {name: _version(name) for name in ('numpy', 'numba', 'dask',
                                                       'distributed')},
        'python': platform.python_version(),
        'config_sha256': {str(p): file_sha256(p) for p in config_files},
    }


def format_cell(value) -> str:
    """A CSV cell that reads back to the same value (floats by repr)."""
    if value is None:
        return ''
    if isinstance(value, float):
        return repr(value)
    return str(value)


def parse_cell(text: str):
    """The value of a cell written by format_cell: bool, int, float or str ('' stays '')."""
    if text in ('True', 'False'):
        return text == 'True'
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


class ResultStore:
    """`<out>/<name>.csv` (a row per finished point) and `<out>/<name>.provenance.json`.

    A row is written and flushed as soon as its point finishes, so a sweep killed at any
    moment keeps every finished point; a torn last line is dropped on reopening. The key
    column (a stable hash of the point's inputs) tells which points are done.
    """

    def __init__(self, out: str | Path, name: str, columns: Sequence[str]) -> None:
        """Open (or create) the store.

        Args:
            out: directory (created if missing).
            name: file stem, e.g. 'gait_map'.
            columns: every column, 'key' first; rows may leave some empty.

        Raises:
            SweepError: an existing CSV has other columns (another sweep's results).
        """
        if not columns or columns[0] != 'key':
            raise SweepError("a result store's first column must be 'key'")
        self.dir = Path(out)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.name, self.columns = name, list(columns)
        self.path = self.dir / f'{name}.csv'
        self.sidecar = self.dir / f'{name}.provenance.json'
        self._rows: dict[str, dict] = {}
        if self.path.exists() and self.path.stat().st_size:
            self._load()
        else:
            with open(self.path, 'w', newline='') as f:
                csv.writer(f).writerow(self.columns)
        self._file = open(self.path, 'a', newline='')
        self._writer = csv.DictWriter(self._file, fieldnames=self.columns, restval='',
                                      extrasaction='ignore')

    def _load(self) -> None:
        data = self.path.read_bytes()
        if not data.endswith(b'\n'):  # a row torn by a kill: drop it, the point reruns
            with open(self.path, 'r+b') as f:
                f.truncate(data.rfind(b'\n') + 1)
        with open(self.path, newline='') as f:
            reader = csv.reader(f)
            header = next(reader, [])
            if header != self.columns:
                raise SweepError(f'{self.path} has columns {header}, this sweep writes '
                                 f'{self.columns}: use another --out')
            for cells in reader:
                if len(cells) == len(self.columns):
                    row = dict(zip(self.columns, cells))
                    self._rows[row['key']] = row

    def rows(self) -> dict[str, dict]:
        """The last row of every key, cells parsed (parse_cell)."""
        return {k: {c: parse_cell(v) for c, v in row.items()} for k, row in self._rows.items()}

    def done(self, retry_failed: bool = False) -> set[str]:
        """Keys of finished points (without the failed ones when retry_failed)."""
        return {k for k, row in self._rows.items() if not (retry_failed and row['error'])}

    def failed(self) -> dict[str, str]:
        """Key -> error of every point whose last row holds an error."""
        return {k: row['error'] for k, row in self._rows.items() if row['error']}

    def write(self, record: Mapping) -> None:
        """Append one point's record and flush it to the file."""
        row = {c: format_cell(record.get(c)) for c in self.columns}
        unknown = set(record) - set(self.columns)
        if unknown and not row['error']:
            row['error'] = f'record fields not in the store: {sorted(unknown)}'
        self._writer.writerow(row)
        self._file.flush()
        os.fsync(self._file.fileno())
        self._rows[row['key']] = row

    def record_session(self, info: Mapping) -> None:
        """Add a session (start time, scheduler, counts) to the sidecar, with provenance."""
        meta = json.loads(self.sidecar.read_text()) if self.sidecar.exists() else {}
        meta.setdefault('columns', self.columns)
        sessions = meta.setdefault('sessions', [])
        sessions.append({'started_utc': datetime.datetime.now(datetime.timezone.utc)
                         .isoformat(timespec='seconds'), **info})
        tmp = self.sidecar.with_suffix('.json.tmp')
        tmp.write_text(json.dumps(meta, indent=1, default=_json_default) + '\n')
        tmp.replace(self.sidecar)

    def close(self) -> None:
        """Close the CSV file."""
        self._file.close()

    def __enter__(self) -> 'ResultStore':
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _json_default(value):
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    return str(value)
