"""The push-off gaits of walker_sim.pushoff_gaits measured: steady numbers, how fast they
converge (the step-to-step multiplier), what they survive, how much friction they need, and
their joint angles against the human reference.

For each gait (default: all of GAITS), with friction FRICTION unless told:
- a 60 s walk from the stand-in gait: speed, period, step length, Froude, double-support and
  stance fractions (the bag analysis' step table on the recorded walk), heel-off lead,
  sliding per step, the largest |T|/N of a sticking foot with N > 50 N;
- the joint angles over the stride (the analysis' cycle curves) against the shipped human
  reference: Pearson r, RMS difference, ranges of motion;
- kicks: every rate x (1 +- 5 %) at 0.2 s after the 20th heel strike, +-5 N s at the upper
  body's centre of mass then, and a step-down of 0.5, 1 or 2 cm 10 cm before that heel
  strike's heel; survived = walking to 60 s;  the largest step-to-step
  multiplier from how the period's deviation decays after the small kick;
- friction coefficients 0.6 ... 1.2 and the paper's no-slip contacts: walks 30 s or falls.

Writes research/data/pushoff/<gait>.json and, with --figures, joint curves and sticks.
Numbers: research/notes/orbits.md, piece 7.  About 10 s per gait.
"""

import argparse
import dataclasses
import json
import math
from pathlib import Path
import subprocess

import numpy as np

from cpg_walker.analysis import curves, metrics
from cpg_walker.sweeps import basin
from cpg_walker.analysis.loading import GaitEvent, RunData
from walker_sim import contacts as ct
from walker_sim import messages
from walker_sim import pushoff_gaits as pg
from walker_sim.dynamics import Foot
from walker_sim.params import SimParams
from walker_sim.simulator import Walker
from walker_sim.standin import controller_for

OUT = Path(__file__).resolve().parents[1] / 'data' / 'pushoff'
STICKING = (Foot.HEEL, Foot.TOE, Foot.FLAT)
KICK_STRIKE, KICK_AFTER = 20, 0.2


class _Ledger(Walker):
    """The simulator, adding up the kinetic energy its events' impacts take (J)."""

    def __init__(self, *args):
        super().__init__(*args)
        self.impact_loss = 0.0

    def _handle(self, gi):
        before = self.model.kinetic_energy(self.q, self.qd)
        super()._handle(gi)
        self.impact_loss += before - self.model.kinetic_energy(self.q, self.qd)


def walk(program, duration, params, sim=SimParams(), kick=None):
    """Walk and record every control period; kick(w) is applied once at KICK_AFTER s after
    the KICK_STRIKE-th heel strike."""
    start = pg.start_state(params, sim)
    w, ctrl = _Ledger(params, sim, start), controller_for(program)
    ctrl.heel_strike(start.t)
    rec = {k: [] for k in ('t', 'joints', 'odom', 'contacts', 'swing')}
    events, strikes, kicked, ratio = [], 0, False, 0.0
    cmd = ctrl.commands(w.state)
    while not w.fallen and w.t < start.t + duration - 1e-12:
        cmd = ctrl.commands(w.state)
        res = w.step(cmd)
        events.extend(res.events)
        for e in res.events:
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
                strikes += 1
                rec.setdefault('loss_at_strike', []).append(w.impact_loss)
        s = res.state
        rec['t'].append(s.t)
        rec['joints'].append(messages.joint_state_values(s, sim, cmd)[0])
        o = messages.odometry_values(s.q, s.qd)
        rec['odom'].append((o.x, o.y, o.pitch, o.vx))
        rec['contacts'].append(messages.contact_values(s.mode, res.forces, s.stance_side)[0])
        if s.mode.foot2 == Foot.AIR:  # the swing foot's lowest point above the ground
            pts = w.model.points(s.q)
            rec['swing'].append((s.t, min(pts[ct.point_index(2, 'heel')][1],
                                          pts[ct.point_index(2, 'toe')][1])))
        for foot in (1, 2):
            if s.mode.foot(foot) in STICKING:
                n = ct.normal_force(res.forces, foot)
                if n > 50.0:
                    ratio = max(ratio, abs(ct.tangential_force(res.forces, foot)) / n)
        if kick and not kicked and strikes >= KICK_STRIKE and \
                w.t - ctrl.last_heel_strike >= KICK_AFTER:
            kick(w)
            kicked = True
    return w, events, rec, ratio


def strikes_of(events):
    return [e for e in events if e.kind == 'heel_strike']


def run_data(name, events, rec):
    odom = np.array(rec['odom'])
    return RunData(name, np.array(rec['t']), np.array(rec['joints']), np.array(rec['t']),
                   odom[:, :2], odom[:, 2], odom[:, 3], np.array(rec['t']),
                   np.array(rec['contacts']) > 0.5,
                   [GaitEvent(e.time, e.kind, e.side) for e in events],
                   (np.zeros(0), np.zeros(0)), (np.zeros(0), np.zeros(0)))


def scale_rates(factor):
    def kick(w):
        w.qd = w.model.impact(w.q, w.qd * factor, w.mode)[0]
    return kick


def body_push(impulse):
    def kick(w):
        basin.push_walker(w, impulse)
    return kick


def decay_multiplier(periods, first, upper=1e-4):
    """|multiplier| from the period's deviation from its final value after a kick: the
    slope of log deviation over the steps where it lies in (1e-9, upper) s."""
    p = np.asarray(periods[first:])
    d = np.abs(p - p[-1])
    k = np.flatnonzero((d > 1e-9) & (d < upper))
    if len(k) < 4:
        return math.nan
    slope = np.polyfit(k, np.log(d[k]), 1)[0]
    return float(math.exp(slope))


def measure(name, program, friction, figures):
    params = pg.walker_params(friction=friction)
    w, events, rec, ratio = walk(program, 60.0, params)
    steps = pg.steps_of(events)
    last = steps[-20:]
    run = run_data(name, events, rec)
    table = metrics.step_table(run)
    summary = metrics.steady_summary(table, last_n=20)
    cyc = curves.cycle_curves(run, last_n_steps=20)
    human = curves.load_human_reference()
    swing = np.array(rec['swing'])
    clear = []
    for a, b in zip(strikes_of(events)[-21:], strikes_of(events)[-20:]):
        t = swing[(swing[:, 0] > a.time) & (swing[:, 0] < b.time)]
        if len(t) > 4:  # the middle half of the swing foot's time in the air
            n = len(t)
            clear.append(t[n // 4: 3 * n // 4, 1].min())
    loss = np.diff(rec['loss_at_strike'])[-20:]
    out = {
        'gait': name,
        'impact_loss_J_per_step': float(np.mean(loss)),
        'mid_swing_clearance_m': float(min(clear)) if clear else math.nan,
        'heel_velocity_at_strike_m_s': list(strikes_of(events)[-1].data[1:]),
        'friction': friction, 'fall': w.fallen, 'steps': len(steps),
        'speed_m_s': sum(s.length for s in last) / sum(s.period for s in last),
        'period_s': last[-1].period, 'step_length_m': last[-1].length,
        'period_spread_s': max(s.period for s in last) - min(s.period for s in last),
        'heel_off_lead_s': last[-1].heel_off_lead,
        'slide_ms_per_step': 1e3 * float(np.mean([s.slide_time for s in last])),
        'largest_stick_ratio_N_over_50': ratio,
        'analysis_steady': {k: [float(v) for v in vals] for k, vals in summary.items()},
        'human_froude': curves.human_froude(human),
        'human': curves.compare_with_human(cyc, human),
    }
    kicks = {}
    for label, kick in (('rates +5%', scale_rates(1.05)), ('rates -5%', scale_rates(0.95)),
                        ('rates +0.1%', scale_rates(1.001)),
                        ('push +5 N s', body_push(5.0)), ('push -5 N s', body_push(-5.0))):
        kw, kev, _, _ = walk(program, 60.0, params, kick=kick)
        ks = pg.steps_of(kev)
        kicks[label] = {'survived': kw.fallen is None, 'fall': kw.fallen,
                        'steps': len(ks)}
        if label == 'rates +0.1%' and kw.fallen is None:
            out['largest_multiplier_estimate'] = decay_multiplier(
                [s.period for s in ks], KICK_STRIKE)
    strikes = [e for e in events if e.kind == 'heel_strike']
    for drop in (0.005, 0.01, 0.02):
        ground = dataclasses.replace(params, step_x=strikes[KICK_STRIKE].data[0] - 0.10,
                                     step_height=drop)
        dw = pg.walk_program(program, 60.0, ground)
        kicks[f'step-down {100 * drop:g} cm'] = {'survived': dw.fall is None, 'fall': dw.fall,
                                                 'steps': len(dw.steps)}
    out['kicks'] = kicks
    out['friction_sweep'] = {}
    for mu in (0.6, 0.7, 0.9, 1.0, 1.2, math.inf):
        fw = pg.walk_program(program, 30.0, pg.walker_params(friction=mu))
        out['friction_sweep'][repr(mu)] = {
            'fall': fw.fall, 'end_s': fw.end_time, 'steps': len(fw.steps),
            'speed_m_s': fw.speed(10) if fw.steps else math.nan}
    if figures:
        from cpg_walker.analysis import figures as fg
        OUT.mkdir(parents=True, exist_ok=True)
        fg.plot_human_comparison(cyc, human, name, OUT / f'{name}_human.png')
        window = fg.stick_window(run)
        fg.plot_sticks([(name, run, window)], OUT / f'{name}_sticks.png')
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('gaits', nargs='*', default=list(pg.GAITS))
    parser.add_argument('--friction', type=float, default=pg.FRICTION)
    parser.add_argument('--figures', action='store_true')
    parser.add_argument('--program', type=Path, default=None,
                        help="a search's best.json to measure instead (constants rounded to "
                        '5 decimals, as GAITS holds them), named by the first gait name')
    args = parser.parse_args()
    commit = subprocess.run(['git', 'rev-parse', 'HEAD'], capture_output=True, text=True,
                            cwd=Path(__file__).parent).stdout.strip()
    OUT.mkdir(parents=True, exist_ok=True)
    if not args.program:
        programs = {name: pg.gait(name) for name in args.gaits}
    else:
        constants = json.loads(args.program.read_text())['program']
        programs = {args.gaits[0]: dataclasses.replace(
            pg.gait('pushoff-1.00'), **{k: round(v, 5) for k, v in constants.items()})}
    for name, program in programs.items():
        out = measure(name, program, args.friction, args.figures)
        out['commit'] = commit
        (OUT / f'{name}.json').write_text(json.dumps(out, indent=1, default=str) + '\n')
        h = out['human']
        print(f"{name}: {out['speed_m_s']:.4f} m/s, {out['period_s']:.4f} s, "
              f"{out['step_length_m']:.4f} m, lead {out['heel_off_lead_s']:.3f} s, "
              f"slide {out['slide_ms_per_step']:.1f} ms/step, impacts "
              f"{out['impact_loss_J_per_step']:.2f} J/step, |T|/N max "
              f"{out['largest_stick_ratio_N_over_50']:.3f}, multiplier "
              f"{out.get('largest_multiplier_estimate', math.nan):.3f}, mid-swing clearance "
              f"{100 * out['mid_swing_clearance_m']:.1f} cm, heel at strike "
              f"{out['heel_velocity_at_strike_m_s']}")
        print('  human r: ' + ', '.join(f"{j} {v['pearson_r']:.2f} (ROM {v['rom_model_deg']:.0f}"
                                        f" vs {v['rom_human_deg']:.0f} deg)"
                                        for j, v in h.items()))
        print('  kicks: ' + ', '.join(f"{k} {'ok' if v['survived'] else v['fall']}"
                                      for k, v in out['kicks'].items()))
        print('  friction: ' + ', '.join(
            f"{k} {'ok' if v['fall'] is None else 'falls at %.2f s' % v['end_s']}"
            for k, v in out['friction_sweep'].items()))
        print('  analysis: ' + ', '.join(f'{k} {v[0]:.3f}' for k, v in
                                         out['analysis_steady'].items()))


if __name__ == '__main__':
    main()
