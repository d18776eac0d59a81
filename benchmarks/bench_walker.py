"""Benchmark: 60 s of simulated walking, one control period at a time, in one process.

Prints wall time, real-time factor, right-hand-side evaluations per second, events per second
and peak memory.  The load is the reference gait's stand-in spring programs (a controller in
the loop that reads the state and writes commands every control period).

    python benchmarks/bench_walker.py [--duration 60] [--control-period 0.002]
"""

import argparse
import resource
import sys
import time
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from walker_sim import kernels as kn  # noqa: E402
from walker_sim.params import SimParams, WalkerParams  # noqa: E402
from walker_sim.simulator import Walker  # noqa: E402
from walker_sim.standin import StandInController, orbit_state  # noqa: E402


def rhs_cost(walker, repeats=20000):
    """Seconds per compiled right-hand side (the KKT solve of eq. 9)."""
    eq, k, c = walker._leg_arrays(walker._cmd)
    m, anchors = walker.mode.arrays()
    P, arms, q, qd = walker.model.P, walker.model.arms, walker.q, walker.qd
    kn.accelerations(P, arms, q, qd, eq, k, c, m, anchors)
    t0 = time.perf_counter()
    for _ in range(repeats):
        kn.accelerations(P, arms, q, qd, eq, k, c, m, anchors)
    return (time.perf_counter() - t0) / repeats


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=60.0, help='simulated seconds')
    ap.add_argument('--control-period', type=float, default=0.002, help='s')
    args = ap.parse_args()
    sim = SimParams(control_period=args.control_period)
    walker = Walker(WalkerParams(), sim, orbit_state())
    ctrl = StandInController()
    walker.step(ctrl.commands(walker.state))  # compile / load the kernels before timing
    walker = Walker(WalkerParams(), sim, orbit_state())
    n_steps = int(round(args.duration / sim.control_period))
    events = strikes = 0
    t0 = time.perf_counter()
    for _ in range(n_steps):
        result = walker.step(ctrl.commands(walker.state))
        for e in result.events:
            events += 1
            if e.kind == 'heel_strike':
                strikes += 1
                ctrl.heel_strike(e.time)
        if result.fallen:
            break
    wall = time.perf_counter() - t0
    per_rhs = rhs_cost(walker)
    rk4 = n_steps * sim.substeps
    # Each RK4 step costs 3 new stages plus one at its end (guards' contact forces, reused
    # as the next step's first stage).
    rhs = 4 * rk4
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f'simulated time       {walker.t:9.2f} s ({strikes} heel strikes, '
          f'fallen: {walker.fallen or "no"})')
    print(f'wall time            {wall:9.2f} s')
    print(f'real-time factor     {walker.t / wall:9.1f}')
    print(f'control steps/s      {n_steps / wall:9.0f} (period {sim.control_period * 1e3:g} ms, '
          f'{sim.substeps} RK4 substeps)')
    print(f'RHS evaluations/s    {rhs / wall:9.0f} (4 per RK4 step, event location extra)')
    print(f'one RHS from Python  {per_rhs * 1e6:9.2f} us (call overhead included)')
    print(f'events/s (sim time)  {events / max(walker.t, 1e-9):9.1f}')
    print(f'peak memory (RSS)    {peak:9.1f} MiB')
    print(f'lowest heel/toe      {walker.min_clearance:9.2e} m')


if __name__ == '__main__':
    main()
