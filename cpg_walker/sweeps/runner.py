"""Running a sweep's points on Dask distributed (or in this process) into a ResultStore."""

from __future__ import annotations

import dataclasses
import logging
import math
import os
import sys
import time
from typing import Callable, Optional, Sequence

from cpg_walker.sweeps.core import SweepError, Task, execute
from cpg_walker.sweeps.store import ResultStore, provenance

__all__ = ['Progress', 'SweepReport', 'run_serial', 'run_sweep']


@dataclasses.dataclass
class SweepReport:
    """What one call of run_sweep did.

    Attributes:
        total: distinct points in the sweep.
        skipped: points already in the store (not run again).
        ran: points run and written now.
        failed: of those, points whose record holds an error.
        wall_s: s of wall time of this call (cluster start included).
        records: the records written now, in arrival order.
    """

    total: int
    skipped: int
    ran: int = 0
    failed: int = 0
    wall_s: float = 0.0
    records: list = dataclasses.field(default_factory=list)


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return '?'
    seconds = int(round(seconds))
    return f'{seconds // 3600}h{seconds // 60 % 60:02d}m' if seconds >= 3600 else \
        f'{seconds // 60}m{seconds % 60:02d}s'


class Progress:
    """A progress line per finished point: done/total, failures, rate and ETA (stderr)."""

    def __init__(self, name: str, total: int, skipped: int, stream=None) -> None:
        self.name, self.total, self.skipped = name, total, skipped
        self.stream = stream if stream is not None else sys.stderr
        self.start = time.perf_counter()
        self.ran = self.failed = 0

    def restart(self) -> None:
        """Time the rate from now (e.g. once the cluster is up)."""
        self.start = time.perf_counter()

    def line(self) -> str:
        """The current progress line."""
        elapsed = time.perf_counter() - self.start
        left = self.total - self.skipped - self.ran
        eta = elapsed / self.ran * left if self.ran else math.inf
        resumed = f', {self.skipped} from before' if self.skipped else ''
        return (f'{self.name}: {self.skipped + self.ran}/{self.total} points '
                f'({self.failed} failed{resumed}), elapsed {_duration(elapsed)}, '
                f'ETA {_duration(eta) if left else "0m00s"}')

    def update(self, record: dict) -> None:
        """Count one finished point and print the line."""
        self.ran += 1
        self.failed += bool(record.get('error'))
        print(self.line(), file=self.stream, flush=True)


def run_serial(tasks: Sequence[Task]) -> list[dict]:
    """Every task's record, one after the other in this process (the reference run)."""
    return [execute(task) for task in tasks]


def _client(workers: Optional[int], scheduler: Optional[str], processes: bool):
    """(client, cluster or None): an existing scheduler, or a LocalCluster on this machine."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as err:  # pragma: no cover - dask is a runtime dependency
        raise SweepError(f'sweeps need dask[distributed]: {err}') from None
    if scheduler:
        try:
            return Client(scheduler, timeout='20s'), None
        except (OSError, TimeoutError) as err:
            raise SweepError(f'cannot reach the scheduler {scheduler}: {err}') from None
    import dask
    with dask.config.set(WORKER_CONFIG):
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                               processes=processes, dashboard_address=':0',
                               silence_logs=logging.ERROR)
    return Client(cluster), cluster


# A worker's event loop wakes up for its statistical profiler every 10 ms, its tick every
# 20 ms and its memory monitor every 100 ms by default, and each wake-up takes the GIL from
# the task: a 1-worker cluster walked the benchmark's points 10 % slower than a plain
# process (benchmarks/bench_sweep.py, 1.846 against 1.669 s); without the profiler and with
# slower ticks, as fast. Workers of an existing cluster (--scheduler) keep their own config.
WORKER_CONFIG = {'distributed.worker.profile.enabled': False,
                 'distributed.admin.tick.interval': '200ms',
                 'distributed.worker.memory.monitor-interval': '1s',
                 'distributed.admin.system-monitor.interval': '2s'}


def run_sweep(tasks: Sequence[Task], store: ResultStore, *, workers: Optional[int] = None,
              scheduler: Optional[str] = None, processes: bool = True,
              retry_failed: bool = False, session: Optional[dict] = None,
              config_files: Sequence = (), stream=None,
              on_record: Optional[Callable[[dict, SweepReport], None]] = None) -> SweepReport:
    """Run the points of `tasks` not yet in `store` and write each record as it arrives.

    Args:
        tasks: the sweep's points (a repeated key runs once).
        store: where records go; its finished keys are skipped (resume).
        workers: LocalCluster worker processes (default: the CPU count); 0 runs the points
            in this process, without Dask.
        scheduler: 'tcp://HOST:PORT' of a running Dask scheduler (then workers is unused).
        processes: LocalCluster workers as processes (False: threads in this process).
        retry_failed: run again the points whose stored record holds an error.
        session: extra facts for the provenance sidecar (e.g. the grid).
        config_files: files whose hashes the sidecar records.
        stream: where progress lines go (default stderr).
        on_record: called after each record is written (e.g. to stop the sweep).

    Returns:
        A SweepReport. On KeyboardInterrupt the finished records stay written, the cluster
        is closed and the interrupt propagates.

    Raises:
        SweepError: no scheduler at `scheduler`.
    """
    wall = time.perf_counter()
    unique = list({t.key: t for t in tasks}.values())
    done = store.done(retry_failed)
    todo = [t for t in unique if t.key not in done]
    report = SweepReport(total=len(unique), skipped=len(unique) - len(todo))
    mode = 'serial' if workers == 0 and not scheduler else (scheduler or 'LocalCluster')
    store.record_session({'points': len(unique), 'to_run': len(todo), 'cluster': mode,
                          'workers': workers, **(session or {}),
                          'provenance': provenance(config_files)})
    progress = Progress(store.name, report.total, report.skipped, stream)

    def finish(record: dict) -> None:
        store.write(record)
        report.ran += 1
        report.failed += bool(record.get('error'))
        report.records.append(record)
        progress.update(record)
        if on_record is not None:
            on_record(record, report)

    if not todo:
        print(progress.line(), file=progress.stream, flush=True)
    elif mode == 'serial':
        for task in todo:
            finish(execute(task))
    else:
        _distributed(todo, store.name, workers, scheduler, processes, finish,
                     progress.restart)
    report.wall_s = time.perf_counter() - wall
    return report


def _distributed(todo, name, workers, scheduler, processes, finish, ready) -> None:
    from dask.distributed import as_completed

    client, cluster = _client(workers, scheduler, processes)
    ready()
    futures = []
    try:
        by_future = {}
        for task in todo:
            future = client.submit(execute, task, key=f'{name}-{task.key}', pure=False)
            by_future[future.key] = task
            futures.append(future)
        for future in as_completed(futures):
            try:
                record = future.result()
            except Exception as err:  # noqa: BLE001 - e.g. a worker died running it
                task = by_future[future.key]
                record = {'key': task.key, **task.scalar_inputs(),
                          'error': f'{type(err).__name__}: {err}'}
            future.release()
            finish(record)
    finally:
        for future in futures:
            future.cancel()
        client.close()
        if cluster is not None:
            cluster.close()
