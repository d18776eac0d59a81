"""Continuation in speed of the stand-in programs' period-one orbit (walker_sim.orbits).

Finds the orbit from a simulator seed (find_orbit), prints its residual, periodicity,
replay check and step-map multipliers, then steps the speed target by --dv with one or more
program knobs free (a speed row; with more than one knob the system is underdetermined and
least_squares takes a small step from the previous point) over the orbit's phase sequence,
printing each point and why the family stops.

    python research/scripts/orbit_continuation.py [--knobs hip_amplitude] [--dv 0.01]
        [--points 20] [--margins [--min-force 5] [--min-height 0]]

With --margins the contact-force and clearance limits (orbits.Margins) are penalty rows of
every solve of the family (the first orbit is found without them), and a point that cannot
meet them reports the binding one.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from walker_sim import orbits as ob  # noqa: E402


def describe(sol, knobs):
    out = sol.outcome
    lam = np.max(np.abs(sol.multipliers)) if len(sol.multipliers) else float('nan')
    rows = ob.smallest_margins(out, n=200)
    heights = [r for r in rows if 'UNLOAD' not in r[1].name][:2]
    forces = [r for r in rows if 'UNLOAD' in r[1].name][:2]
    margins = ', '.join(f'{g.name}@{i} {v:.3g}' for i, g, v in heights + forces)
    vals = ' '.join(f'{k}={sol.knobs[k]:.6g}' for k in knobs)
    return (f'v {out.speed:.4f} m/s, T {out.duration:.4f} s, L {out.length:.4f} m, {vals}, '
            f'res {sol.residual:.1e}, nfev {sol.nfev}, |lambda|max {lam:.3f}; '
            f'smallest margins (m or rad, then N): {margins}')


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--knobs', default='hip_amplitude', help='comma-separated StandInParams')
    ap.add_argument('--dv', type=float, default=0.01, help='speed increment, m/s')
    ap.add_argument('--points', type=int, default=20)
    ap.add_argument('--multipliers', action='store_true', help='at every point (slower)')
    ap.add_argument('--margins', action='store_true', help='keep the limits as penalty rows')
    ap.add_argument('--min-force', type=float, default=5.0, help='N, with --margins')
    ap.add_argument('--slsqp', action='store_true',
                    help='with --margins: SLSQP, margins as inequalities')
    ap.add_argument('--min-height', type=float, default=0.0, help='m, with --margins')
    args = ap.parse_args()
    knobs = tuple(args.knobs.split(','))
    t0 = time.perf_counter()
    seed = ob.seed_from_simulator(steps=2)
    sol, rp = ob.find_orbit(ob.OrbitProblem(ob.sequence_of(seed)), ob.section_coords(seed))
    print(f'orbit: {describe(sol, ())}')
    print(f'  z = {np.array2string(sol.z, precision=6)}; periodicity {sol.periodicity:.1e}; '
          f'replay periodicity {rp.periodicity:.1e}, same sequence '
          f'{rp.sequence() == sol.problem.sequence}, replay speed {rp.speed:.6f} m/s')
    print(f'  multipliers {np.array2string(sol.multipliers, precision=4)}')
    print(f'  stand-in sequence: {sol.problem.sequence == ob.standin_orbit_phases()}; '
          f'{time.perf_counter() - t0:.1f} s')
    margins = (ob.Margins(min_force=args.min_force, min_height=args.min_height)
               if args.margins else None)
    problem = ob.OrbitProblem(sol.problem.sequence, knobs=knobs, margins=margins)
    x0 = np.concatenate([sol.z, [getattr(problem.base, k) for k in knobs]])
    first = ob.solve(problem, x0, multipliers=False)

    def log(pt):
        s = pt.solution
        head = f'v* {pt.v_target:.4f}: ' + ('ok' if pt.replay_ok else 'STOP')
        print(head + (f'  {describe(s, knobs)}' if s is not None else '')
              + (f'\n    {pt.note}' if pt.note else ''), flush=True)

    pts = ob.continue_in_speed(first, dv=args.dv, max_points=args.points, log=log,
                               multipliers=args.multipliers, constrained=args.slsqp)
    good = [p for p in pts if p.replay_ok]
    last = good[-1].solution if good else first
    if good and not args.multipliers:
        last = ob.solve(last.problem, last.x)  # the multipliers at the last accepted point
    print(f'last accepted: {describe(last, knobs)}')
    if margins is not None:
        rows = sorted(ob.margin_table(last.problem, last.outcome),
                      key=lambda r: r.smallest - r.limit)[:3]
        print('  closest margins: ' + ', '.join(
            f'phase {r.phase} {r.guard.name} {r.smallest:.4g} (limit {r.limit:.4g})'
            for r in rows))
    print(f'  multipliers {np.array2string(last.multipliers, precision=4)}')
    print(f'{time.perf_counter() - t0:.1f} s')


if __name__ == '__main__':
    main()
