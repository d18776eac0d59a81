"""Time the analysis of a 10-minute bag (500 Hz joint_states, odom, foot_contacts, clock).

Usage: python benchmarks/bench_analysis.py [--minutes 10] [--cache DIR]
The synthetic bag is generated once into DIR (default: the system temp dir) and reused.
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

from cpg_walker.analysis.loading import load_run
from cpg_walker.analysis.report import analyze
from cpg_walker.analysis.synthetic import SyntheticGait, write_synthetic_bag


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--minutes', type=float, default=10.0)
    parser.add_argument('--cache', type=Path, default=Path(tempfile.gettempdir()))
    args = parser.parse_args()
    period = 0.8
    gait = SyntheticGait(n_steps=int(args.minutes * 60.0 / period), rate_hz=500.0,
                         step_period_s=period)
    bag = args.cache / f'cpg_walker_bench_{args.minutes:g}min'
    if not bag.exists():
        started = time.perf_counter()
        count = write_synthetic_bag(bag, gait)
        print(f'generated {count} messages in {time.perf_counter() - started:.1f} s: {bag}')
    started = time.perf_counter()
    run = load_run(bag, log=lambda line: print(line, file=sys.stderr))
    read_s = time.perf_counter() - started
    n_read = len(run.joint_t) + len(run.odom_t) + len(run.contact_t) + len(run.events)
    print(f'read+decode: {n_read} messages in {read_s:.2f} s ({n_read / read_s:,.0f} msg/s)')
    with tempfile.TemporaryDirectory() as tmp:
        started = time.perf_counter()
        analyze(bag, Path(tmp) / 'out', log=lambda line: print(line, file=sys.stderr))
        total = time.perf_counter() - started
    print(f'full analysis (read, metrics, curves, figures, report): {total:.2f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
