"""Benchmark: sweep throughput on Dask distributed, 1 against 2 workers, and the per-task cost.

1. Speedup: the same gait-map points (closed-loop walks of --duration s from the orbit state,
   each at its own drive) on a warm LocalCluster of 1 and of 2 worker processes (one
   thread each), the two alternating; the time from submitting the points to the last
   result. Cluster start-up is timed separately.
2. Overhead: --trivial tasks that do nothing (`builtins:dict`) through the same path, on 1
   worker: wall time per task with the client alone, and through run_sweep with its CSV
   store (a row written and fsync'ed per point) and progress line.

3. Ceiling: the same points run one after another in a plain process (no dask), alone and
   as two such processes side by side: what two cores give two processes on this machine,
   the bound on the speedup of 1.

Every number is printed with the 1-minute load average when it was taken; --repeats runs
give the best and the spread.

    python benchmarks/bench_sweep.py [--points 8] [--duration 20] [--trivial 500] [--repeats 3]
"""

import argparse
import io
import logging
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from cpg_walker.sweeps import ResultStore, Task, execute, run_sweep  # noqa: E402
from cpg_walker.sweeps import gait_map  # noqa: E402


def load() -> str:
    return f'load {os.getloadavg()[0]:.2f}'


def timed_points(client, tasks) -> float:
    """(s from submitting `tasks` to having every result, sim s walked in all)."""
    t0 = time.perf_counter()
    futures = client.map(execute, tasks, pure=False)
    records = client.gather(futures)
    wall = time.perf_counter() - t0
    bad = [r['error'] for r in records if r['error']]
    if bad:
        raise SystemExit(f'a benchmark point failed: {bad[0]}')
    return wall, sum(r['sim_time'] for r in records)


def benchmark_tasks(points: int, duration: float) -> list:
    """The gait-map points of the speedup runs: drives inside the built-in defaults' stable
    region (research/notes/gait_map.md), so that every point walks the whole duration and
    the points cost alike."""
    half = (points + 1) // 2
    u_e = [round(0.40 + 0.10 * k / max(1, half - 1), 6) for k in range(half)]
    return gait_map.tasks(u_e, [0.95, 1.05], duration)[:points]


CEILING_SCRIPT = """
import sys, time
sys.path.insert(0, sys.argv[3])
from bench_sweep import benchmark_tasks
from cpg_walker.sweeps import execute, gait_map
tasks = benchmark_tasks(int(sys.argv[1]), float(sys.argv[2]))
execute(gait_map.tasks([0.5], [1.0], 0.1)[0])
t0 = time.perf_counter()
for task in tasks:
    execute(task)
print(time.perf_counter() - t0)
"""


def ceiling(points: int, duration: float) -> tuple[float, float]:
    """(s for the points in one plain process alone, mean s in each of two run side by side):
    what two cores give two processes here, with no scheduler at all."""
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1]))
    cmd = [sys.executable, '-c', CEILING_SCRIPT, str(points), str(duration),
           str(Path(__file__).resolve().parent)]
    alone = float(subprocess.run(cmd, env=env, capture_output=True, text=True,
                                 check=True).stdout)
    both = [subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, text=True)
            for _ in range(2)]
    side = [float(p.communicate()[0]) for p in both]
    return alone, sum(side) / 2


def spread(values) -> str:
    return f'best {min(values):.3f}, worst {max(values):.3f}'


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--points', type=int, default=8, help='gait-map points per run')
    ap.add_argument('--duration', type=float, default=20.0, help='sim s per point')
    ap.add_argument('--trivial', type=int, default=500, help='empty tasks for the overhead')
    ap.add_argument('--repeats', type=int, default=3)
    args = ap.parse_args()
    import dask
    from dask.distributed import Client, LocalCluster

    from cpg_walker.sweeps.runner import WORKER_CONFIG

    tasks = benchmark_tasks(args.points, args.duration)
    walls = {1: [], 2: []}
    clusters, clients = {}, {}
    try:
        for workers in (1, 2):
            t0 = time.perf_counter()
            with dask.config.set(WORKER_CONFIG):   # as run_sweep's own clusters
                clusters[workers] = LocalCluster(n_workers=workers, threads_per_worker=1,
                                                 processes=True, dashboard_address=':0',
                                                 silence_logs=logging.ERROR)
            client = clients[workers] = Client(clusters[workers])
            print(f'{workers} worker(s): cluster start {time.perf_counter() - t0:.2f} s')
            # Warm every worker: imports and the numba cache, as a long sweep amortises.
            timed_points(client, gait_map.tasks([0.5] * workers, [1.0], 0.1)[:1] * workers)
        # Alternate 1 and 2 workers, so that both see the same load from other jobs (the
        # idle cluster's workers only wait).
        for r in range(args.repeats):
            for workers in (1, 2):
                wall, sim = timed_points(clients[workers], tasks)
                walls[workers].append(wall)
                print(f'{workers} worker(s): {len(tasks)} points, {sim:.1f} s sim walked in '
                      f'{wall:.3f} s wall (sim/wall {sim / wall:.1f}; {load()})', flush=True)
        for workers in (1, 2):
            print(f'{workers} worker(s): {spread(walls[workers])}')
        trivial = [Task('builtins:dict', {'i': i}) for i in range(args.trivial)]
        per = []
        for _ in range(args.repeats):
            t1 = time.perf_counter()
            clients[1].gather(clients[1].map(execute, trivial, pure=False))
            per.append((time.perf_counter() - t1) / args.trivial * 1e6)
        print(f'scheduler overhead, client.map of {args.trivial} empty tasks on 1 worker: '
              f'{min(per):.0f} us per task (worst {max(per):.0f}; {load()})')
    finally:
        # Newest first: each cluster restores the log level it found when it closes.
        for workers in sorted(clients, reverse=True):
            clients[workers].close()
            clusters[workers].close()
    speedups = [walls[1][k] / walls[2][k] for k in range(args.repeats)]
    per_repeat = ', '.join(f'{s:.2f}' for s in speedups)
    print(f'speedup 1 -> 2 workers (best time against best time): '
          f'{min(walls[1]) / min(walls[2]):.2f}x; per repeat {per_repeat} ({load()})')
    alone, side = ceiling(args.points, args.duration)
    print(f'ceiling without dask: the same {args.points} points in one plain process '
          f'{alone:.3f} s, in each of two side by side {side:.3f} s: two processes give '
          f'{2 * alone / side:.2f}x ({load()})')
    # The whole layer: run_sweep with its store and progress, one worker, empty tasks.
    with tempfile.TemporaryDirectory() as out:
        per = []
        for r in range(args.repeats):
            trivial = [Task('builtins:dict', {'i': i, 'r': r}) for i in range(args.trivial)]
            with ResultStore(out, f'trivial{r}', ('key', 'i', 'r', 'error', 'wall_s')) as st:
                report = run_sweep(trivial, st, workers=1, stream=io.StringIO())
            per.append(report.wall_s / args.trivial * 1e6)
        print(f'run_sweep with CSV store, {args.trivial} empty tasks on a new 1-worker '
              f'LocalCluster (start included): {min(per):.0f} us per task (worst '
              f'{max(per):.0f}; {load()})')


if __name__ == '__main__':
    main()
