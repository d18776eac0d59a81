"""The push-off step on the section with the trailing foot in the air (orbits.AIR_SECTION).

Builds the seed (the push-off step of PUSHOFF_SEED from the stand-in orbit's section, ended
at its heel strike, whose impulse lifts the trailing toe), integrates pushoff_air_phases()
from there, the stand-in order from there (no heel-off), and tries one least-squares solve
with the push and trailing-ankle knobs.  Numbers: research/notes/orbits.md, piece 4.
"""

import dataclasses

import numpy as np

from walker_sim import kernels as kn
from walker_sim import orbit_replay
from walker_sim import orbits as ob
from walker_sim import phases as ph
from walker_sim.errors import OrbitError, PhaseSequenceError
from walker_sim.params import WalkerParams
from walker_sim.standin import controller_for


def main() -> None:
    seed = ob.seed_from_simulator(steps=2)
    orbit, _ = ob.find_orbit(ob.OrbitProblem(ob.sequence_of(seed)), ob.section_coords(seed),
                             multipliers=False)
    res = ph.integrate(ob.pushoff_phases(end=None), orbit.outcome.start,
                       controller_for(ob.PUSHOFF_SEED))
    s0 = orbit_replay._at_origin(res.state, WalkerParams())
    z0 = ob.section_coords(s0, ob.AIR_SECTION)
    back = ob.section_state(z0, section=ob.AIR_SECTION)
    print('seed z', dict(zip(ob.section_of(ob.AIR_SECTION).names, np.round(z0, 5))))
    print(f'chart round trip: q {np.max(np.abs(back.q - s0.q)):.1e}, '
          f'qd {np.max(np.abs(back.qd - s0.qd)):.1e}')
    rp = ob.replay(s0, ob.PUSHOFF_SEED)
    print('replay:', rp.fall, [(f'{e.time:.4f}', e.kind, e.data) for e in rp.events])

    seq = ob.pushoff_air_phases()
    flat = ph.PhaseSequence(seq.phases[:4] + (ph.Phase(
        ph.Contacts(True, ph.Foot.FLAT, ph.Foot.AIR), ph.Guard.HEEL2_DOWN,
        (ph.KneeStrike(),)),), None)
    for name, s in (('push-off order', seq), ('no heel-off', flat)):
        try:
            r = ph.integrate(s, s0, controller_for(ob.PUSHOFF_SEED))
        except PhaseSequenceError as err:
            print(name, 'raises:', err)
            continue
        hs = r.heel_strikes()[0][0]
        print(name, 'phase ends', [f'{p.end:.4f}' for p in r.phases], 'end in',
              ph.Contacts.of(r.state.mode), f'hip travel {r.state.q[kn.XH]:.4f} m',
              f'speed {r.state.q[kn.XH] / hs:.4f} m/s', 'violations',
              [(i, g.name, round(v, 3), round(t, 4)) for i, p in enumerate(r.phases)
               for g, v, t in p.violations()])
    for pt in (0.45, 0.5, 0.55, 0.6):
        for pa, pk in ((-0.1, 300.0), (-0.15, 300.0), (-0.2, 400.0)):
            prog = dataclasses.replace(ob.PUSHOFF_SEED, push_time=pt, push_ankle=pa,
                                       push_stiffness=pk)
            try:
                ph.integrate(seq, s0, controller_for(prog))
                print(pt, pa, pk, 'integrates')
            except PhaseSequenceError as err:
                print(pt, pa, pk, str(err)[:110])

    knobs = ('push_time', 'push_ankle', 'push_stiffness', 'trailing_ankle_stiffness')
    problem = ob.OrbitProblem(seq, knobs=knobs, base=ob.PUSHOFF_SEED)
    x0 = np.concatenate([z0, [getattr(ob.PUSHOFF_SEED, k) for k in knobs]])
    try:
        sol = ob.solve(problem, x0, multipliers=False)
        print('solve: residual', sol.residual, 'speed', sol.outcome.speed, sol.message)
    except OrbitError as err:
        print('solve:', err)


if __name__ == '__main__':
    main()
