"""What the stance foot does around the swing knee strike, step by step (speed_envelope.md).

Runs one closed loop as research/scripts/speed_search.py does (same ramp, same base and --set) and
prints, for each of the last --steps steps: the time of the swing knee strike after heel
strike (s), the swing knee rate just before it (rad/s), the stance foot's load just after
it (N), the periods in which the stance heel was off the ground before the next heel
strike (the trigger of the heel-off burst), the largest stance heel height (mm), the stance
ankle's dorsiflexion (rad) and spring torque k (phi_eq - phi) (N m, negative =
plantarflexing) at the end of the step, the heel-off burst level then, and the walker's
events of the step.

    python research/scripts/stance_probe.py --base research/data/speed_search/v083_preG.json \
        [--set ankle.offset_stance=0.17] [--duration 20] [--ramp 16] [--steps 4]
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys

sys.path.insert(0, str(Path(__file__).resolve().parent))

import speed_search as ss  # noqa: E402
from cpg_controller.network import Cpg  # noqa: E402


def probe(candidate: dict, duration: float, ramp: int) -> tuple[list, ss.Outcome]:
    """Per-step records of the stance foot (see the module doc) and the run's outcome."""
    steps = []
    current = {}
    step_cpg, step_loop = Cpg.step, ss.ClosedLoop.step

    def cpg_step(self, sensors, u_e, u_s, dt=None):
        if sensors.heel_strike or not current:
            if current:
                steps.append(dict(current))
            current.clear()
            current.update(lock=None, heel_off=0, heel_max=0.0, events=[])
        cmd = step_cpg(self, sensors, u_e, u_s, dt)
        st = self.state.stance_leg
        stance, swing = sensors.legs()[st], sensors.legs()[1 - st]
        if (current['lock'] is None and current.get('knee', 1.0) > 1e-4
                and swing.knee_angle <= 1e-4 and sensors.time_since_heel_strike > 0.05):
            current['lock'] = (sensors.time_since_heel_strike, current.get('rate', 0.0),
                               stance.normal_force)
        current['knee'], current['rate'] = swing.knee_angle, swing.knee_rate
        if stance.toe_contact and not stance.heel_contact:
            current['heel_off'] += 1
        current['heel_max'] = max(current['heel_max'], stance.heel_height)
        ankle = 3 * st + 2
        current['ankle'] = stance.ankle_angle
        current['torque'] = cmd.stiffness[ankle] * (cmd.equilibrium[ankle]
                                                     - stance.ankle_angle)
        current['level'] = self.state.push_off_level
        return cmd

    def loop_step(self, u_e, u_s):
        walker_step = self.walker.step

        def collect(command):
            result = walker_step(command)
            if current:
                current['events'] += [f'{e.time:.3f} {e.kind} {e.side}' for e in result.events]
            return result
        self.walker.step = collect
        try:
            return step_loop(self, u_e, u_s)
        finally:
            self.walker.step = walker_step

    Cpg.step, ss.ClosedLoop.step = cpg_step, loop_step
    try:
        out = ss.evaluate(candidate, duration, ramp)
    finally:
        Cpg.step, ss.ClosedLoop.step = step_cpg, step_loop
    steps.append(dict(current))
    return steps, out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--base', help='speed_search result JSON whose set is applied first')
    ap.add_argument('--set', action='append', help='section.key=value[,...]')
    ap.add_argument('--duration', type=float, default=20.0)
    ap.add_argument('--ramp', type=int, default=16)
    ap.add_argument('--steps', type=int, default=4, help='last steps printed')
    args = ap.parse_args(argv)
    candidate = {**ss.load_base(args.base), **ss.parse_sets(args.set)}
    steps, out = probe(candidate, args.duration, args.ramp)
    print(out.summary())
    for s in steps[-args.steps:]:
        lock = s['lock']
        lock_text = (f'knee strike {lock[0]:.3f} s, rate {lock[1]:.2f} rad/s, load after '
                     f'{lock[2]:.0f} N' if lock else 'no knee strike')
        print(f'{lock_text}; heel off {s["heel_off"]} periods, heel max '
              f'{1e3 * s["heel_max"]:.2f} mm; end: ankle {s.get("ankle", 0.0):.3f} rad, '
              f'torque {s.get("torque", 0.0):.1f} N m, burst {s.get("level", 0.0):.3f}')
        for event in s['events']:
            print('    ' + event)


if __name__ == '__main__':
    main()
