"""Fit the CPG to a push-off program by teacher forcing: the program walks the walker (Coulomb
friction 0.8, from the stand-in gait) while the CPG, fed the same topics' values as in the
closed loop, computes its own commands; the cost is the RMS difference of the joint torques
k (phi_eq - phi) the two would apply at the walker's joint angles (the rigid stance knee and
a locked swing knee left out), after the first 0.5 s of a 5 s walk.  A cross-entropy search
over cpg_pushoff_probe's knobs (the drive fixed at the mapping's 0.5, 1.0) from the program
carried onto the built-in defaults (`cpg_pushoff_probe.mapped`).

    CPG_BASE=defaults python research/scripts/cpg_fit_pushoff.py GAIT SEED GENERATIONS OUT.json
    CPG_BASE=defaults python research/scripts/cpg_fit_pushoff.py --hybrid GAIT

--hybrid walks the program with one joint pair at a time (hips, knees, ankles, then all)
commanded by the mapped CPG instead, 30 s each: which of the CPG's units can take over.

Result (research/notes/orbits.md, piece 7, "A first probe of the CPG"): for pushoff-1.00 the
RMS torque difference goes 8.9 -> 4.8 N m in 20 generations (hip 6.5, ankle 5.3, knee 0.6),
and the fitted CPG falls at its first step in the closed loop.  Two worker processes.
"""

import json
from multiprocessing import Pool
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cpg_pushoff_probe as probe  # noqa: E402 - the knobs and the mapping live there

WARM_UP_PERIODS = 250


def torque_difference(x, gait, duration=5.0, per_joint=False):
    """RMS (N m) of the CPG's minus the program's joint torques along the program's walk."""
    from cpg_walker.loop.closed_loop import ClosedLoop, stamp_ns
    from walker_sim import kernels as kn
    from walker_sim import messages
    from walker_sim import pushoff_gaits as pg
    from walker_sim.standin import controller_for
    cpg, drive = probe.params_of(x)
    loop = ClosedLoop(start=pg.start_state(), drive=drive, cpg_params=cpg,
                      walker_params=pg.walker_params())
    program = controller_for(pg.gait(gait))
    program.heel_strike(loop.walker.t)
    rows = []
    for i in range(int(round(duration / loop.sim.control_period))):
        w = loop.walker
        mine, theirs = loop._control(), program.commands(w.state)
        phi = messages.leg_to_sides(kn.joint_angles(w.q, w.qd)[0], w.stance)
        d = (mine.stiffness * (mine.equilibrium - phi)
             - theirs.stiffness * (theirs.equilibrium - phi))
        stance_knee, swing_knee = (1, 4) if w.stance == 'left' else (4, 1)
        d[stance_knee] = 0.0
        if w.mode.knee_locked:
            d[swing_knee] = 0.0
        if i >= WARM_UP_PERIODS:
            rows.append(d)
        result = w.step(theirs)
        loop.command, loop.forces = theirs, result.forces
        for e in result.events:
            if e.kind == 'heel_strike':
                loop.assembler.add_heel_strike(stamp_ns(e.time), e.side)
                program.heel_strike(e.time)
        if w.fallen:
            return np.full(6, 1e6) if per_joint else 1e6
    rows = np.array(rows)
    return (np.sqrt(np.mean(rows ** 2, axis=0)) if per_joint
            else float(np.sqrt(np.mean(rows ** 2))))


def hybrid(gait, from_cpg, duration=30.0):
    """Walk the program with the joints `from_cpg` (JOINT_NAMES indices) commanded by the
    mapped CPG, fed the closed loop's topics; returns the ProgramWalk."""
    from cpg_walker.loop.closed_loop import ClosedLoop, stamp_ns
    from walker_sim import pushoff_gaits as pg
    from walker_sim.simulator import JointCommands
    from walker_sim.standin import controller_for
    cpg, drive = probe.params_of(np.array(probe.mapped(pg.gait(gait))))
    loop = ClosedLoop(start=pg.start_state(), drive=drive, cpg_params=cpg,
                      walker_params=pg.walker_params())
    program = controller_for(pg.gait(gait))
    program.heel_strike(loop.walker.t)
    events = []
    while loop.walker.t < duration and not loop.walker.fallen:
        w = loop.walker
        mine, theirs = loop._control(), program.commands(w.state)
        eq, k = theirs.equilibrium.copy(), theirs.stiffness.copy()
        for j in from_cpg:
            eq[j], k[j] = mine.equilibrium[j], mine.stiffness[j]
        command = JointCommands(eq, k)
        result = w.step(command)
        loop.command, loop.forces = command, result.forces
        events.extend(result.events)
        for e in result.events:
            if e.kind == 'heel_strike':
                loop.assembler.add_heel_strike(stamp_ns(e.time), e.side)
                program.heel_strike(e.time)
    return pg.ProgramWalk(pg.steps_of(events), loop.walker.fallen, loop.walker.t,
                          tuple(events))


def _cost(args):
    try:
        return torque_difference(*args)
    except Exception:  # noqa: BLE001 - a rejected candidate costs most
        return 1e7


def main():
    from walker_sim import pushoff_gaits as pg
    if sys.argv[1] == '--hybrid':
        for label, joints in (('program', ()), ('CPG hips', (0, 3)), ('CPG knees', (1, 4)),
                              ('CPG ankles', (2, 5)), ('CPG all', tuple(range(6)))):
            w = hybrid(sys.argv[2], joints)
            print(f'{label:10s}: {len(w.steps)} steps, fall {w.fall!r} at {w.end_time:.1f} s, '
                  f'{w.speed(6):.3f} m/s, period spread {w.period_spread(6):.4f} s')
        return
    gait, seed, generations, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    x0 = np.array(probe.mapped(pg.gait(gait)))
    lo = np.array([probe.KNOBS[k][0] for k in probe.NAMES])
    hi = np.array([probe.KNOBS[k][1] for k in probe.NAMES])
    fixed = [probe.NAMES.index('drive.u_e'), probe.NAMES.index('drive.u_s')]
    print('mapped: RMS torque difference per joint (N m)',
          np.round(torque_difference(x0, gait, per_joint=True), 2), flush=True)
    rng = np.random.default_rng(seed)
    mean, sigma = np.clip(x0, lo, hi), 0.05 * (hi - lo)
    sigma[fixed] = 0.0
    best = (np.inf, None)
    with Pool(2) as pool:
        for g in range(generations):
            t0 = time.time()
            xs = np.clip(mean + sigma * rng.standard_normal((32, len(mean))), lo, hi)
            xs[0] = mean if best[1] is None else best[1]
            costs = np.array(pool.map(_cost, [(x, gait) for x in xs]))
            order = np.argsort(costs, kind='stable')
            if costs[order[0]] < best[0]:
                best = (float(costs[order[0]]), xs[order[0]].copy())
            top = xs[order[:6]]
            mean = top.mean(axis=0)
            sigma = np.maximum(0.7 * sigma + 0.3 * top.std(axis=0), 0.003 * (hi - lo))
            sigma[fixed] = 0.0
            print(f'generation {g}: {time.time() - t0:.1f} s, best RMS {best[0]:.3f} N m',
                  flush=True)
            with open(out, 'w') as f:
                json.dump({'best': [float(v) for v in best[1]], 'rms_N_m': best[0],
                           'names': probe.NAMES, 'gait': gait, 'seed': seed}, f)
    print('fitted: RMS torque difference per joint (N m)',
          np.round(torque_difference(best[1], gait, per_joint=True), 2))


if __name__ == '__main__':
    main()
