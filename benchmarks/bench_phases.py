"""Benchmark: one step of phase integration, and a central-difference Jacobian of the step map.

The step is the stand-in gait's (walker_sim.phases.standin_phases) at the simulator's default
2 ms zero-order hold, started at the control period that holds a heel strike (the swing's tail
first), as in test/walker_sim/test_phases.py.  The step map takes the start state (q, qdot, 16
numbers; each perturbed start is projected onto its constraints) to the state after the next
heel strike.  Prints the wall time of one integration (median of --repeats), of the
event-driven simulator over the same span, and of the Jacobian (2 x 16 integrations).

    python benchmarks/bench_phases.py [--repeats 20] [--eps 1e-6] [--compare-eps 1e-5]
"""

import argparse
import copy
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from walker_sim import phases as ph  # noqa: E402
from walker_sim.params import SimParams, WalkerParams  # noqa: E402
from walker_sim.simulator import Walker, WalkerState  # noqa: E402
from walker_sim.standin import StandInController, orbit_state  # noqa: E402


def start_of_step(params, sim):
    """The state and a controller copy at the start of the period holding heel strike 1."""
    walker, ctrl = Walker(params, sim, orbit_state()), StandInController()
    while True:
        snapshot = (walker.state, copy.deepcopy(ctrl))
        result = walker.step(ctrl.commands(walker.state))
        for e in result.events:
            if e.kind == 'heel_strike':
                return snapshot
        if result.fallen:
            raise RuntimeError('the stand-in walk fell before its first heel strike')


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--repeats', type=int, default=20, help='timed integrations of one step')
    ap.add_argument('--eps', type=float, default=1e-6, help='central-difference step')
    ap.add_argument('--compare-eps', type=float, default=None,
                    help='also build the Jacobian with this step and print the largest '
                         'difference (a check that the map is smooth there)')
    args = ap.parse_args()
    params, sim = WalkerParams(), SimParams()
    start, program = start_of_step(params, sim)
    seq = ph.PhaseSequence((ph.standin_phases()[-1],) + ph.standin_phases(),
                           ph.STANDIN_STEP_END)

    def step_map(x):
        s = WalkerState(start.t, x[:8], x[8:], start.mode, start.stance_side,
                        start.step_index, start.swing_started)
        res = ph.integrate(seq, s, copy.deepcopy(program), params, sim)
        return np.concatenate([res.state.q, res.state.qd]), res

    x0 = np.concatenate([start.q, start.qd])
    _, res = step_map(x0)  # compiles (or loads the cached kernels)
    walls = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        step_map(x0)
        walls.append(time.perf_counter() - t0)
    span = res.phases[-1].end - res.phases[0].start
    print(f'one step: {len(res.phases)} phases, {span:.4f} s simulated, '
          f'{np.median(walls) * 1e3:.2f} ms wall (median of {args.repeats}, '
          f'min {min(walls) * 1e3:.2f} ms); speed {res.speed():.5f} m/s')
    def jacobian(eps):
        jac = np.empty((16, 16))
        for j in range(16):
            e = np.zeros(16)
            e[j] = eps
            jac[:, j] = (step_map(x0 + e)[0] - step_map(x0 - e)[0]) / (2.0 * eps)
        return jac

    sim_walls = []
    for _ in range(args.repeats):  # the event-driven simulator over the same span
        walker, ctrl = Walker(params, sim, start), copy.deepcopy(program)
        t0 = time.perf_counter()
        while walker.t < res.phases[-1].end:
            result = walker.step(ctrl.commands(walker.state))
            for e in result.events:
                if e.kind == 'heel_strike':
                    ctrl.heel_strike(e.time)
        sim_walls.append(time.perf_counter() - t0)
    print(f'the event-driven simulator over the same span: {np.median(sim_walls) * 1e3:.2f} ms '
          'wall (median)')

    t0 = time.perf_counter()
    jac = jacobian(args.eps)
    wall = time.perf_counter() - t0
    print(f'Jacobian of the step map (16 x 16, central differences, eps {args.eps:g}): '
          f'{wall:.3f} s wall ({2 * 16} integrations); finite: {bool(np.isfinite(jac).all())}')
    if args.compare_eps:
        other = jacobian(args.compare_eps)
        print(f'largest |J(eps {args.eps:g}) - J(eps {args.compare_eps:g})|: '
              f'{np.abs(jac - other).max():.3g} (largest |J| {np.abs(jac).max():.3g})')


if __name__ == '__main__':
    main()
