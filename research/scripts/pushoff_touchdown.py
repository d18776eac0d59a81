"""Why the piece-3 push-off step falls 4 us after its heel strike, and what a sliding
touchdown would change (a what-if: not the simulator's rule).

1. Walks the event-driven simulator from the stand-in orbit's section with PUSHOFF_SEED and
   catches the impact that is not admissible (the trailing toe coming back to the ground).
2. Solves that impact into every subset of the contacts (no-slip rows) and into a
   normal-only (frictionless) toe contact, and prints impulses and post-impact velocities.
3. Walks on with a touchdown that is made normal-only when its no-slip impact pulls, with
   the programs reset at each heel strike and with the commands held, printing the toe's
   normal force while it slides.

Numbers: research/notes/orbits.md, piece 5.  Takes ~20 s.
"""

import itertools

import numpy as np

from walker_sim import contacts as ct
from walker_sim import events as ev
from walker_sim import kernels as kn
from walker_sim import orbit_replay
from walker_sim import orbits as ob
from walker_sim.dynamics import Foot
from walker_sim.params import SimParams, WalkerParams
from walker_sim.standin import controller_for

SLIDING = {Foot.HEEL: Foot.HEEL_SLIDE, Foot.TOE: Foot.TOE_SLIDE}
_apply = ev._apply_impact


def start_state():
    seed = ob.seed_from_simulator(steps=2)
    orbit, _ = ob.find_orbit(ob.OrbitProblem(ob.sequence_of(seed)), ob.section_coords(seed),
                             multipliers=False)
    return orbit.outcome.start


def walk(start, until, reset=True, slide=False, watch=None):
    """Simulator from start with PUSHOFF_SEED; returns (walker, inadmissible impacts)."""
    caught = []

    def apply(w, mode, making, what, leg):
        res = ct.impact_into(w.model, w.q, w.qd, mode, making)
        if not res.admissible:
            caught.append((w.t, w.q.copy(), w.qd.copy(), mode, making, what))
            if slide and what == 'touchdown' and len(making) == 1:
                foot = int(making[0][-1])
                sliding = ct.with_foot(mode, foot, SLIDING[mode.foot(foot)])
                if ct.impact_into(w.model, w.q, w.qd, sliding, making).admissible:
                    w._emit('slip', foot, 'touchdown made normal-only (what-if)')
                    return _apply(w, sliding, making, what, leg)
        return _apply(w, mode, making, what, leg)

    ev._apply_impact = apply
    try:
        w = orbit_replay._Recorder(WalkerParams(), SimParams(), start)
        ctrl = controller_for(ob.PUSHOFF_SEED)
        ctrl.heel_strike(start.t)
        cmd = ctrl.commands(w.state)
        while not w.fallen and w.t < until:
            if reset or not any(e.kind == 'heel_strike' for e in w.events):
                cmd = ctrl.commands(w.state)
            res = w.step(cmd)
            w.events.extend(res.events)
            for e in res.events:
                if e.kind == 'heel_strike':
                    ctrl.heel_strike(e.time)
            if watch is not None:
                watch(w, res)
    finally:
        ev._apply_impact = _apply
    return w, caught


def main() -> None:
    start = start_state()
    w, caught = walk(start, 1.0)
    print('as simulated: fall', repr(w.fallen), f'at {w.t:.6f} s')
    for e in w.events[-6:]:
        print(f'  {e.time:.7f} {e.kind} {e.data}')
    t, q, qd, mode, making, what = caught[0]
    model = w.model
    v = model.point_velocities(q, qd)
    print(f'{what} at {t:.7f} s, making {making}, contacts {mode}')
    print('  toe2 velocity (x, y) m/s', np.round(v[kn.PT_TOE2], 4),
          ' heights (heel1, toe1, heel2, toe2) m', np.round(model.heights(q), 7))
    names = [n for n, _ in ct.unilateral_values(mode, np.zeros(kn.NF_SIZE), knee=False)]
    for r in range(len(names)):
        for drop in itertools.combinations([n for n in names if n not in making], r):
            m = mode
            for d in drop:
                m = ct.drop_unilateral(model, q, m, d)
            qd_plus, imp = model.impact(q, qd, m)
            after = model.point_velocities(q, qd_plus)
            print(f'  no-slip, dropping {drop}: impulses',
                  {n: round(float(x), 4) for n, x in ct.unilateral_values(m, imp)},
                  ' toe2 vy after', round(float(after[kn.PT_TOE2][1]), 4))
    sliding = ct.with_foot(mode, 2, SLIDING[mode.foot2])
    qd_plus, imp = model.impact(q, qd, sliding)
    ke = lambda qdot: 0.5 * qdot @ model.mass_matrix(q) @ qdot  # noqa: E731
    print('  normal-only toe: impulses',
          {n: round(float(x), 4) for n, x in ct.unilateral_values(sliding, imp)},
          f' kinetic energy {ke(qd):.4f} -> {ke(qd_plus):.4f} J')

    for reset in (True, False):
        forces = []

        def watch(w, res):
            if w.mode.foot2 in (Foot.TOE_SLIDE, Foot.HEEL_SLIDE) and len(forces) < 25:
                forces.append((round(w.t, 3), round(float(res.forces[ct.toe_slot(2)]), 1)))
        w, _ = walk(start, 8.0 if reset else 0.95, reset=reset, slide=True, watch=watch)
        strikes = [e.time for e in w.events if e.kind == 'heel_strike']
        label = 'programs reset at heel strikes' if reset else 'commands held after it'
        print(f'with the what-if ({label}): heel strikes {np.round(strikes, 4).tolist()}, '
              f'fall {w.fallen!r} at {w.t:.4f} s')
        print('  toe2 normal force while sliding (t s, N):', forces[:12])
        print('  events after the slide:',
              [(round(e.time, 4), e.kind) for e in w.events if 0.8819 < e.time < 0.92][:12])


if __name__ == '__main__':
    main()
