"""Random search for passive walking down a slope: constant spring commands, no controller.

Every trial draws a slope, constant equilibria and stiffnesses for the six joints, and a
perturbation of the reference orbit state (scaled velocities), then lets the walker run with
those commands held for up to `--duration` s and counts heel strikes. Prints the best trials
and a histogram of how the runs ended.

    python research/scripts/passive_slope_search.py --trials 300 --seed 1
"""

import argparse
import collections
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from walker_sim.params import SimParams, WalkerParams  # noqa: E402
from walker_sim.simulator import JointCommands, Walker, WalkerState  # noqa: E402
from walker_sim.standin import orbit_state  # noqa: E402


def onto_slope(state, slope):
    """The same posture and motion relative to a ground inclined by -slope (rotated rigidly
    by -slope about the origin; anchors along the ground are unchanged)."""
    c, s = np.cos(-slope), np.sin(-slope)
    q, qd = state.q.copy(), state.qd.copy()
    q[0], q[1] = c * q[0] - s * q[1], s * q[0] + c * q[1]
    qd[0], qd[1] = c * qd[0] - s * qd[1], s * qd[0] + c * qd[1]
    q[2:] -= slope
    return WalkerState(state.t, q, qd, state.mode, state.stance_side)


def trial(rng, duration):
    """One random passive trial: (heel strikes, how it ended, the drawn settings)."""
    slope = rng.uniform(0.01, 0.10)
    hip_k = rng.uniform(20.0, 250.0)
    knee_k, knee_eq = rng.uniform(0.0, 30.0), rng.uniform(0.0, 0.8)
    ankle_k, ankle_eq = rng.uniform(5.0, 400.0), rng.uniform(-0.2, 0.4)
    hip_eq = rng.uniform(-0.2, 0.2)
    eq = np.array([-hip_eq, 0.0, ankle_eq, hip_eq, knee_eq, ankle_eq])
    k = np.array([hip_k, 0.0, ankle_k, hip_k, knee_k, ankle_k])
    cmd = JointCommands(np.concatenate([eq[:3], eq[3:]]), np.concatenate([k[:3], k[3:]]))
    base = orbit_state()
    qd = base.qd * rng.uniform(0.6, 1.4)
    state = onto_slope(WalkerState(0.0, base.q, qd, base.mode, base.stance_side), slope)
    try:
        walker = Walker(WalkerParams(slope=slope), SimParams(), state)
    except Exception as err:  # an initial state the constraints reject
        return 0, f'rejected: {type(err).__name__}', (slope, hip_k, knee_k, ankle_k)
    strikes = 0
    for _ in range(int(duration / walker.sim.control_period)):
        result = walker.step(cmd)
        strikes += sum(e.kind == 'heel_strike' for e in result.events)
        if result.fallen:
            return strikes, walker.fallen.split(':')[0][:40], (slope, hip_k, knee_k, ankle_k)
    return strikes, 'still walking', (slope, hip_k, knee_k, ankle_k)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--trials', type=int, default=300)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--duration', type=float, default=10.0, help='s of sim time per trial')
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    results = [trial(rng, args.duration) for _ in range(args.trials)]
    ends = collections.Counter(end.split(' -')[0].split(' 0')[0] for _, end, _ in results)
    steps = collections.Counter(min(s, 5) for s, _, _ in results)
    print(f'{args.trials} trials, seed {args.seed}, {args.duration} s each')
    print('heel strikes (5 = five or more):', dict(sorted(steps.items())))
    print('how they ended:', dict(ends.most_common()))
    for s, end, (slope, hip_k, knee_k, ankle_k) in sorted(results, key=lambda r: -r[0])[:5]:
        print(f'  {s:3d} strikes, {end}: slope {slope:.3f} rad, hip k {hip_k:.0f}, '
              f'knee k {knee_k:.1f}, ankle k {ankle_k:.0f}')


if __name__ == '__main__':
    main()
