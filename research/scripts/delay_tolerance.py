"""How much command delay the CPG gait tolerates: the walker and CPG cores in one process,
with each command reaching the simulator `d` control periods after the state it answers
(what free-running over a slow network does), for increasing d.

    python research/scripts/delay_tolerance.py [--duration 20] [--max-delay 10]
"""

import argparse
import collections
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from cpg_controller.params import load_cpg_params  # noqa: E402
from cpg_walker.loop.closed_loop import ClosedLoop, stamp_ns  # noqa: E402
from walker_sim.params import load_walker_config  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def walk_with_delay(delay, duration):
    """(sim seconds walked, heel strikes, how it ended) with commands `delay` periods late."""
    params, sim = load_walker_config(ROOT / 'config/walker.yaml')
    cpg = load_cpg_params(ROOT / 'config/cpg.yaml')
    loop = ClosedLoop(walker_params=params, sim=sim, cpg_params=cpg,
                      drive=(cpg.drive.u_e_nominal, cpg.drive.u_s_nominal))
    queue = collections.deque()
    strikes = 0
    for _ in range(int(round(duration / sim.control_period))):
        queue.append(loop._control(loop.walker.state))
        command = queue.popleft() if len(queue) > delay else queue[0]
        result = loop.walker.step(command)
        loop.command, loop.forces = command, result.forces
        for event in result.events:
            if event.kind == 'heel_strike':
                strikes += 1
                loop.assembler.add_heel_strike(stamp_ns(event.time), event.side)
        if result.fallen:
            return loop.walker.t, strikes, loop.walker.fallen
    return loop.walker.t, strikes, 'walked to the end'


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=20.0, help='s of sim time')
    ap.add_argument('--max-delay', type=int, default=10, help='control periods')
    args = ap.parse_args()
    for delay in range(args.max_delay + 1):
        t, strikes, end = walk_with_delay(delay, args.duration)
        print(f'delay {delay:2d} periods ({delay * 2:2d} ms): {t:6.2f} s, {strikes:3d} heel '
              f'strikes, {end}', flush=True)


if __name__ == '__main__':
    main()
