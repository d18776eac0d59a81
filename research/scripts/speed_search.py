"""Search CPG parameter sets for steady walking at target speeds
(research/notes/speed_envelope.md).

Every evaluation is one closed-loop run of walker_sim under the CPG in this process, from the
stand-in gait's orbit state (walker_sim.standin), through the message conversions the nodes
use. A candidate differs from a base set by a few 'section.key' values and its drive
(u_e, u_s); over the first `ramp` heel strikes the run moves linearly from the base set and
drive (config/cpg.yaml, u_e 0.5, u_s 1.0, which walk from that state) to the candidate, so
gaits far from the start are reached by continuation inside one run.

    python research/scripts/speed_search.py eval [--set hip.output_gain=0.95 ...] [--u-e 0.5]
        [--u-s 1.0] [--duration 60] [--ramp 8]
    python research/scripts/speed_search.py scan --key ankle.offset_stance --values 0.02,0.03,0.04
    python research/scripts/speed_search.py optimize --target 0.83 --keys hip.output_gain,u_e,...
        [--budget 40] [--start k=v,...] [--out research/data/speed_search/v083.json]

Options common to all: --base FILE (a JSON result file whose 'set' is applied first; --set
values go over it). Runs always ramp from the default set and drive.
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import json
from pathlib import Path
import sys
import time

import numpy as np
from scipy.optimize import minimize

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from cpg_controller.assembly import CONTACT_NAMES, parse_contacts  # noqa: E402
from cpg_controller.assembly import parse_odometry, SensorAssembler  # noqa: E402
from cpg_controller.errors import CpgError  # noqa: E402
from cpg_controller.network import Cpg  # noqa: E402
from cpg_controller.params import CpgParams, load_cpg_params  # noqa: E402
from cpg_controller.signals import JOINT_NAMES  # noqa: E402

CONFIG = ROOT / 'config' / 'cpg.yaml'
DRIVE_KEYS = ('u_e', 'u_s')
CONTROL_PERIOD = 0.002  # s, as config/cpg.yaml and the nodes


@dataclasses.dataclass
class Outcome:
    """Result of one closed-loop run.

    Attributes:
        fell: the walker fell (reason in `reason`).
        walked: simulated seconds before the end or the fall (s).
        strikes: (time s, hip x m) at every heel strike.
        speed, frequency, length: steady speed (m/s), step frequency (Hz), step length (m)
            over the last half of the steps after the ramp; NaN with fewer than 6 such steps.
        spread: peak-to-peak step length over that window (m), a periodicity measure.
    """

    fell: bool
    reason: str
    walked: float
    strikes: list
    speed: float = float('nan')
    frequency: float = float('nan')
    length: float = float('nan')
    spread: float = float('nan')

    def summary(self) -> str:
        """One line: fall, time walked, steady figures."""
        return (f'fell={self.fell} ({self.reason}) walked={self.walked:.2f}s '
                f'steps={len(self.strikes)} V={self.speed:.4f} m/s f={self.frequency:.4f} Hz '
                f'L={self.length:.4f} m spread={self.spread:.4f} m')


def split(values: dict) -> tuple[dict, dict]:
    """Split {'section.key' or 'u_e'/'u_s': value} into CPG sections and drive."""
    sections, drive = {}, {'u_e': 0.5, 'u_s': 1.0}
    for key, value in values.items():
        if key in DRIVE_KEYS:
            drive[key] = float(value)
            continue
        section, _, name = key.partition('.')
        if not name:
            raise ValueError(f'{key!r}: expected section.key, u_e or u_s')
        sections.setdefault(section, {})[name] = float(value)
    return sections, drive


def blend(base: dict, target: dict, frac: float) -> dict:
    """Linear interpolation of two value dicts over the union of keys (frac in [0, 1])."""
    ref = root_params()
    out = {}
    for key in set(base) | set(target):
        default = (0.5 if key == 'u_e' else 1.0) if key in DRIVE_KEYS else _default(ref, key)
        a, b = base.get(key, default), target.get(key, default)
        out[key] = a + frac * (b - a)
    return out


def _default(params: CpgParams, key: str) -> float:
    section, _, name = key.partition('.')
    return float(getattr(getattr(params, section), name))


_ROOT: list = []


def root_params() -> CpgParams:
    """config/cpg.yaml, loaded once."""
    if not _ROOT:
        _ROOT.append(load_cpg_params(CONFIG))
    return _ROOT[0]


class ClosedLoop:
    """walker_sim and the CPG stepped together, as benchmarks/bench_cpg.py's walk()."""

    def __init__(self, params: CpgParams) -> None:
        from walker_sim.params import SimParams, WalkerParams
        from walker_sim.simulator import JointCommands, Walker
        from walker_sim.standin import orbit_state
        self._commands = JointCommands
        self.sim = SimParams(control_period=CONTROL_PERIOD)
        self.walker = Walker(WalkerParams(), self.sim, orbit_state())
        side = self.walker.state.stance_side
        self.cpg = Cpg(params, stance_leg=side)
        self.assembler = SensorAssembler(stance_leg=side)
        self.assembler.last_strike_ns = 0  # the orbit state is just after a heel strike
        self.command = JointCommands(np.zeros(6), np.zeros(6))
        self.forces = self.walker.forces()
        self.periods = 0
        self.strikes: list = []

    def step(self, u_e: float, u_s: float) -> bool:
        """One control period; True at a heel strike. Raises nothing: falls are flagged."""
        from walker_sim import messages
        state = self.walker.state
        ns = int(round(state.t * 1e9))
        position, velocity, _ = messages.joint_state_values(state, self.sim, self.command)
        flags, _, normal = messages.contact_values(state.mode, self.forces, state.stance_side)
        odom = messages.odometry_values(state.q, state.qd)
        sensors = self.assembler.build(
            ns, JOINT_NAMES, position, velocity,
            parse_odometry(ns, odom.x, odom.y, *odom.quaternion_zw, odom.pitch_rate),
            parse_contacts(ns, CONTACT_NAMES, flags, normal))
        if self.periods:
            cmd = self.cpg.step(sensors, u_e, u_s)
        else:
            cmd = self.cpg.output(sensors, u_s)
        self.command = self._commands(cmd.equilibrium, cmd.stiffness)
        result = self.walker.step(self.command)
        self.periods += 1
        self.forces = result.forces
        struck = False
        for event in result.events:
            if event.kind == 'heel_strike':
                self.assembler.add_heel_strike(int(round(event.time * 1e9)), event.side)
                self.strikes.append((event.time, float(self.walker.q[0])))
                struck = True
        return struck

    def snapshot(self) -> 'ClosedLoop':
        """An independent copy of the whole loop (for continuation)."""
        return copy.deepcopy(self)


def steady(strikes: list, skip: int) -> tuple[float, float, float, float]:
    """(speed m/s, frequency Hz, length m, spread m) over the last half after `skip` steps."""
    s = np.array(strikes[skip:])
    if len(s) < 6:
        return (float('nan'),) * 4
    late = s[len(s) // 2:]
    period, length = np.diff(late[:, 0]), np.diff(late[:, 1])
    return (float(length.mean() / period.mean()), float(1.0 / period.mean()),
            float(length.mean()), float(np.ptp(length)))


def evaluate(candidate: dict, duration: float, ramp: int = 8, base: dict | None = None,
             loop: ClosedLoop | None = None, root: CpgParams | None = None) -> Outcome:
    """Walk `duration` s moving from `base` to `candidate` over the first `ramp` strikes.

    Args:
        candidate: {'section.key' | 'u_e' | 'u_s': value}, over `root` (config/cpg.yaml).
        duration: simulated seconds (s).
        ramp: heel strikes over which the values move from base to candidate (0: at once).
        base: the values at the start ({} = root with u_e 0.5, u_s 1.0).
        loop: continue this loop (not copied) instead of starting from the orbit state.
        root: parameters the values apply to.
    """
    root = root if root is not None else root_params()
    base = base or {}
    try:
        values = blend(base, candidate, 0.0 if ramp else 1.0)
        sections, drive = split(values)
        params = root.with_values(**sections)
    except (CpgError, ValueError) as err:
        return Outcome(True, f'bad candidate: {err}', 0.0, [])
    loop = loop if loop is not None else ClosedLoop(params)
    loop.cpg.set_params(params)
    start_strikes, t0 = len(loop.strikes), loop.walker.t
    periods = int(round(duration / CONTROL_PERIOD))
    reason = 'none'
    for _ in range(periods):
        try:
            struck = loop.step(drive['u_e'], drive['u_s'])
        except CpgError as err:
            reason = f'cpg error: {err}'
            break
        if loop.walker.fallen:
            reason = loop.walker.fallen
            break
        done = len(loop.strikes) - start_strikes
        if struck and ramp and done <= ramp:
            sections, drive = split(blend(base, candidate, done / ramp))
            loop.cpg.set_params(root.with_values(**sections))
    strikes = loop.strikes[start_strikes:]
    out = Outcome(reason != 'none', reason, loop.walker.t - t0, strikes)
    if not out.fell:
        out.speed, out.frequency, out.length, out.spread = steady(strikes, ramp)
    return out


def cost(out: Outcome, target: float, duration: float, freq_target: float | None = None) -> float:
    """|V - V_target| (m/s), plus |f - f_target| / 2 (Hz) if given, plus penalties.

    A fall costs 1 + the fraction of the run not walked; an irregular gait adds its step
    length spread (m) beyond 1 cm.
    """
    if out.fell or not np.isfinite(out.speed):
        return 1.0 + (1.0 - out.walked / duration)
    value = abs(out.speed - target) + max(0.0, out.spread - 0.01)
    if freq_target is not None:
        value += 0.5 * abs(out.frequency - freq_target)
    return float(value)


def parse_sets(items: list[str]) -> dict:
    """['a.b=1.0', 'u_e=0.5'] -> {'a.b': 1.0, 'u_e': 0.5}."""
    out = {}
    for item in items or []:
        for part in item.split(','):
            key, _, value = part.partition('=')
            out[key.strip()] = float(value)
    return out


def load_base(path: str | None) -> dict:
    """The 'set' of a result file (its candidate values), or {}."""
    if not path:
        return {}
    return dict(json.loads(Path(path).read_text())['set'])


def optimize(target: float, keys: list[str], start: dict, args) -> dict:
    """Nelder-Mead over `keys` from `start`; returns the best result record."""
    x0 = np.array([start[k] for k in keys])
    scale = np.array([max(abs(v) * 0.08, 0.01) for v in x0])
    record = {'cost': np.inf}
    history = []

    def objective(z):
        cand = {**start, **dict(zip(keys, (x0 + z * scale).tolist()))}
        t0 = time.perf_counter()
        out = evaluate(cand, args.duration, args.ramp)
        c = cost(out, target, args.duration, args.freq)
        history.append({'set': cand, 'cost': c, 'summary': out.summary()})
        print(f'{len(history):3d} cost {c:.4f} {time.perf_counter() - t0:.1f}s '
              f'{out.summary()}', flush=True)
        if c < record['cost']:
            record.update(cost=c, set=cand, summary=out.summary(), speed=out.speed,
                          frequency=out.frequency, length=out.length)
        return c

    simplex = np.vstack([np.zeros(len(keys)), np.eye(len(keys))])
    minimize(objective, np.zeros(len(keys)), method='Nelder-Mead',
             options={'maxfev': args.budget, 'initial_simplex': simplex, 'xatol': 0.05,
                      'fatol': 0.002})
    record['history'] = history
    return record


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('command', choices=('eval', 'scan', 'optimize'))
    ap.add_argument('--set', action='append', help='section.key=value[,...]')
    ap.add_argument('--duration', type=float, default=20.0, help='simulated s')
    ap.add_argument('--ramp', type=int, default=8, help='heel strikes of ramp')
    ap.add_argument('--base', help='result JSON whose set the candidate starts from')
    ap.add_argument('--key', help='scan: the key')
    ap.add_argument('--values', help='scan: comma-separated values')
    ap.add_argument('--target', type=float, help='optimize: target speed (m/s)')
    ap.add_argument('--freq', type=float, help='optimize: target step frequency (Hz)')
    ap.add_argument('--keys', help='optimize: comma-separated keys')
    ap.add_argument('--budget', type=int, default=40, help='optimize: evaluations')
    ap.add_argument('--out', help='write the result as JSON')
    args = ap.parse_args(argv)
    args.base_values = load_base(args.base)
    cand = {**args.base_values, **parse_sets(args.set)}
    if args.command == 'eval':
        out = evaluate(cand, args.duration, args.ramp)
        print(out.summary())
        result = {'set': cand, 'summary': out.summary(), 'speed': out.speed,
                  'frequency': out.frequency, 'length': out.length, 'fell': out.fell,
                  'duration': args.duration}
    elif args.command == 'scan':
        result = {'key': args.key, 'rows': []}
        for value in (float(v) for v in args.values.split(',')):
            out = evaluate({**cand, args.key: value}, args.duration, args.ramp)
            print(f'{args.key}={value:.6g}: {out.summary()}', flush=True)
            result['rows'].append({'value': value, 'summary': out.summary(),
                                   'speed': out.speed, 'fell': out.fell})
    else:
        keys = args.keys.split(',')
        start = {k: cand.get(k, _start_value(k)) for k in keys} | cand
        result = optimize(args.target, keys, start, args)
        print('best', result['cost'], result.get('summary'))
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(result, indent=1, default=float) + '\n')


def _start_value(key: str) -> float:
    if key in DRIVE_KEYS:
        return 0.5 if key == 'u_e' else 1.0
    return _default(root_params(), key)


if __name__ == '__main__':
    main()
