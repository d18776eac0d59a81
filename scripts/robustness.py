"""Basin of the CPG gait: pushes on the upper body and scaled initial speeds.

The walker and CPG cores in one process (cpg_walker.closed_loop), default config. A push is a
horizontal impulse P (N s, forward positive) at the upper body's centre of mass at mid-stance
of the 10th step, applied as dq = M^-1 J_b' P and then made consistent with the contacts (an
inelastic projection). A run counts as survived when it walks 20 s after the disturbance. The
initial-speed test scales every velocity of the start state by a factor.

    python scripts/robustness.py [--duration 20]
"""

import argparse
import dataclasses
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from cpg_controller.params import load_cpg_params  # noqa: E402
from cpg_walker.closed_loop import ClosedLoop  # noqa: E402
from walker_sim import kernels as kn  # noqa: E402
from walker_sim.params import load_walker_config  # noqa: E402
from walker_sim.standin import orbit_state  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def make_loop(start=None):
    params, sim = load_walker_config(ROOT / 'config/walker.yaml')
    cpg = load_cpg_params(ROOT / 'config/cpg.yaml')
    return ClosedLoop(start=start, walker_params=params, sim=sim, cpg_params=cpg,
                      drive=(cpg.drive.u_e_nominal, cpg.drive.u_s_nominal))


def walk(loop, seconds):
    """Step the loop; returns (survived, reason)."""
    for _ in range(int(round(seconds / loop.sim.control_period))):
        result = loop.step()
        if result.fallen:
            return False, loop.walker.fallen
    return True, ''


def push(loop, impulse):
    """Apply a horizontal impulse (N s) at the upper body's CoM."""
    w = loop.walker
    _, jac, _ = kn.kinematics(w.model.arms, w.q, w.qd)
    j_body = np.zeros(8)
    j_body[kn.XH] = 1.0
    j_body[2:] = jac[kn.PT_BODY, 0]
    dqd = np.linalg.solve(w.model.mass_matrix(w.q), j_body * impulse)
    qd, _ = w.model.impact(w.q, w.qd + dqd, w.mode)
    w.qd = qd


def pushed(impulse, duration):
    """Whether the gait survives a push at mid-stance of step 10."""
    loop = make_loop()
    strikes, last = 0, None
    while strikes < 10:
        result = loop.step()
        if result.fallen:
            return False, 'fell before the push'
        for e in result.events:
            if e.kind == 'heel_strike':
                strikes, last = strikes + 1, e.time
    half = 0.42 * 0.5   # about half a step period (s)
    while loop.walker.t < last + half:
        loop.step()
    push(loop, impulse)
    return walk(loop, duration)


def scaled_start(factor, duration):
    base = orbit_state()
    start = dataclasses.replace(base, qd=base.qd * factor)
    return walk(make_loop(start), duration)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=20.0, help='s walked after')
    args = ap.parse_args()
    for impulse in (-12.0, -8.0, -4.0, -2.0, 2.0, 4.0, 8.0, 12.0, 16.0):
        ok, why = pushed(impulse, args.duration)
        print(f'push {impulse:+6.1f} N s at mid-stance: {"survived" if ok else "fell: " + why}',
              flush=True)
    for factor in (0.6, 0.7, 0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.3, 1.4):
        ok, why = scaled_start(factor, args.duration)
        print(f'start velocities x{factor:.2f}: {"walks" if ok else "fell: " + why}', flush=True)


if __name__ == '__main__':
    main()
