"""The phase integrator against the event-driven simulator, step by step: the stand-in
programs from the 'orbit' state at the 2 ms hold; each step is integrated as the prescribed
stand-in phase sequence from the control period holding its heel strike and compared event
by event, both as the hand-written stand-in list (phases.standin_phases) and as the sequence
read from the simulator's own events (phases.sequence_from_events): the numbers behind
test/walker_sim/test_phases.py, for more steps.  A '*' marks a settling drop.

    python research/scripts/phase_validation.py [--steps 6]
"""

import argparse
import copy
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from walker_sim import phases as ph  # noqa: E402
from walker_sim.errors import PhaseSequenceError  # noqa: E402
from walker_sim.params import SimParams, WalkerParams  # noqa: E402
from walker_sim.simulator import Walker  # noqa: E402
from walker_sim.standin import StandInController, orbit_state  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--steps', type=int, default=6)
    args = ap.parse_args()
    params, sim = WalkerParams(), SimParams()
    walker, ctrl = Walker(params, sim, orbit_state()), StandInController()
    events, starts = [], []
    while len(starts) < args.steps + 1:
        snapshot = (walker.state, copy.deepcopy(ctrl))
        result = walker.step(ctrl.commands(walker.state))
        events.extend(result.events)
        for e in result.events:
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
                starts.append(snapshot)
        if result.fallen:
            raise SystemExit('the simulator fell')
    strikes = [e for e in events if e.kind == 'heel_strike']
    seq = ph.PhaseSequence((ph.standin_phases()[-1],) + ph.standin_phases(),
                           ph.STANDIN_STEP_END)
    for k in range(args.steps):
        (start, program), end = starts[k], strikes[k + 1].time
        span = [e for e in events if start.t <= e.time <= end]
        v_sim = (strikes[k + 1].data[0] - strikes[k].data[0]) / (end - strikes[k].time)
        recorded = ph.sequence_from_events(span, start)
        print(f'step {k + 2}: {len(span)} events, {len(recorded.phases)} phases, '
              f'the stand-in list: {recorded == seq}; '
              + ' '.join(e.kind + ('*' if e.data and e.data[-1] == 'force would pull' else '')
                         for e in span[4:]))
        for name, sequence in (('stand-in list', seq), ('recorded', recorded)):
            try:
                res = ph.integrate(sequence, start, copy.deepcopy(program), params, sim)
            except PhaseSequenceError as err:
                print(f'  {name}: left the prescribed sequence: {err}')
                continue
            same = [(e.kind, e.side) for e in res.events] == [(e.kind, e.side) for e in span]
            dt = (max(abs(a.time - b.time) for a, b in zip(res.events, span)) if same
                  else None)
            viol = [(i, g.name) for i, p in enumerate(res.phases) for g, _, _ in p.violations()]
            print(f'  {name}: same events {same}, max |dt| {dt} s, speed {res.speed():.6f} '
                  f'vs {v_sim:.6f} m/s (rel {res.speed() / v_sim - 1:+.1e}), '
                  f'violations {viol}')

if __name__ == '__main__':
    main()
