"""The piece-3 push-off step walked on with Coulomb friction (finite mu) instead of the
paper's unlimited friction: what the touchdown that had no no-slip solution does now, and
how far the walk goes.

Walks the event-driven simulator from the stand-in orbit's section with PUSHOFF_SEED (the
programs reset at each heel strike, as the step map does) at each friction coefficient,
prints the events around the first heel strike, every slip and stick, the steps walked and
the largest tangential-to-normal force ratio of each foot while it sticks.

Numbers: research/notes/orbits.md, piece 6.  Takes ~10 s per coefficient.
"""

import argparse
import dataclasses

import numpy as np

from walker_sim import contacts as ct
from walker_sim import orbit_replay
from walker_sim import orbits as ob
from walker_sim.dynamics import Foot
from walker_sim.params import SimParams, WalkerParams
from walker_sim.standin import controller_for

STICKING = (Foot.HEEL, Foot.TOE, Foot.FLAT)


def start_state():
    seed = ob.seed_from_simulator(steps=2)
    orbit, _ = ob.find_orbit(ob.OrbitProblem(ob.sequence_of(seed)), ob.section_coords(seed),
                             multipliers=False)
    return orbit.outcome.start


def walk(start, params, until, knobs=ob.PUSHOFF_SEED):
    """Simulator from `start`; returns the walker, its events and the worst stick ratios."""
    w = orbit_replay._Recorder(params, SimParams(), start)
    ctrl = controller_for(knobs)
    ctrl.heel_strike(start.t)
    ratio = {1: (0.0, 0.0), 2: (0.0, 0.0)}  # per leg label: (ratio, time) with N > 50 N
    while not w.fallen and w.t < until:
        res = w.step(ctrl.commands(w.state))
        w.events.extend(res.events)
        for e in res.events:
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
        for foot in (1, 2):
            if w.mode.foot(foot) in STICKING:
                n = ct.normal_force(res.forces, foot)
                t = ct.tangential_force(res.forces, foot)
                if n > 50.0 and abs(t) / n > ratio[foot][0]:
                    ratio[foot] = (abs(t) / n, w.t)
    return w, ratio


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--mu', type=float, nargs='+', default=[0.6, 0.8, 1.0])
    parser.add_argument('--until', type=float, default=6.0, help='sim time, s')
    args = parser.parse_args()
    start = start_state()
    for mu in args.mu:
        params = dataclasses.replace(WalkerParams(), friction_coefficient=mu)
        w, ratio = walk(start, params, args.until)
        strikes = [e for e in w.events if e.kind == 'heel_strike']
        print(f'\nmu = {mu}: {len(strikes)} heel strikes, '
              f'{"fall " + repr(w.fallen) if w.fallen else "no fall"} at t = {w.t:.4f} s')
        for e in w.events:
            if e.kind in ('slip', 'stick') or (strikes and abs(e.time - strikes[0].time) < 0.03):
                print(f'  {e.time:9.6f} {e.kind:12s} {e.side:5s} {e.data}')
        if len(strikes) >= 2:
            times = np.array([e.time for e in strikes])
            xs = np.array([e.data[0] for e in strikes])
            print('  steps (s):', np.round(np.diff(times), 4).tolist())
            print('  step lengths (m):', np.round(np.diff(xs), 4).tolist())
        print('  worst |T|/N while sticking (N > 50 N): ' + ', '.join(
            f'leg {f} {r:.3f} at {t:.4f} s' for f, (r, t) in ratio.items()))


if __name__ == '__main__':
    main()
