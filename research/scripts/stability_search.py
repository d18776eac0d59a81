"""Search the CPG's parameters for a stable limit cycle: the largest step-to-step multiplier.

An evaluation takes a candidate (a few `group.field=value` changes over the CPG of
config/cpg.yaml, and optionally u_e / u_s), walks the closed loop from the stand-in orbit
state with it for --settle s (scripts/floquet.converge), takes the section after the last
heel strike and the Jacobian of the mirrored step map there (cpg_walker.loop.step_map, central
differences, h = 1e-6), and reports the speed, step frequency and step length over the last
10 steps, the step-period range there, and the largest multiplier modulus rho. rho < 1 is
an asymptotically stable period-1 gait.

    python research/scripts/stability_search.py eval --set hip.washout_gain=2,u_e=0.5
    python research/scripts/stability_search.py scan --key hip.washout_gain --values 0,1,2,3,4
    python research/scripts/stability_search.py optimize --keys K1,K2 [--set START] [--target V]
        [--budget 40] [--drives U1,U2] [--out research/data/stability/NAME.json]

`optimize` is scipy's Nelder-Mead on steps of 20 % of each start value (0.1 where it is 0),
cost rho + 10 (s^-1) x the step-period range over the last 10 steps (a gait that has
not settled) + 5 |V - V_target| (without --target, no speed term), 10 + the unwalked fraction for a
fall; with --kicks F1,F2, + 1 for each kick (every walker rate at the section scaled by F)
that falls within 10 s; with --drives, the worst of that cost (without the speed term) over
those u_e. Runs are deterministic: the same command gives the same digits. --legs N continues
over N legs (floquet.converge); --from-config starts those legs from config/cpg.yaml instead of the
defaults.
"""

import argparse
import dataclasses
import json
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from cpg_controller.errors import CpgParamError  # noqa: E402
from cpg_controller.params import load_cpg_params  # noqa: E402
from cpg_walker.loop.step_map import jacobian, StepMapError  # noqa: E402
import floquet  # noqa: E402

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'cpg.yaml'


def parse_set(text: str) -> dict:
    """'a.b=1,c.d=2' -> {'a.b': 1.0, 'c.d': 2.0}."""
    out = {}
    for item in filter(None, (text or '').split(',')):
        key, value = item.split('=')
        out[key.strip()] = float(value)
    return out


def with_values(params, values: dict):
    """CPG parameters with `group.field` values replaced (u_e / u_s are not parameters)."""
    for key, value in values.items():
        if key in ('u_e', 'u_s'):
            continue
        group, field = key.split('.')
        params = dataclasses.replace(params, **{group: dataclasses.replace(
            getattr(params, group), **{field: float(value)})})
    return params


def evaluate(values: dict, settle: float = 40.0, config: Path = CONFIG, legs: int = 0,
             origin=None, kicks=(), from_config: bool = False) -> dict:
    """Walk a candidate and measure its gait and its largest multiplier.

    from_config: the legs of the continuation start from `config`'s parameters instead of
    the defaults (for sets far from the defaults that config's gait reaches, e.g. those of
    research/scripts/speed_search.py, which ramps from config/cpg.yaml).
    """
    wall = time.perf_counter()
    try:
        params = with_values(load_cpg_params(config), values)
    except CpgParamError as err:  # outside a parameter's range: not a candidate
        return {'set': values, 'fell': True, 'reason': str(err), 'walked': -1.0,
                'wall_s': 0.0}
    drive = (values.get('u_e', floquet.NOMINAL[0]), values.get('u_s', floquet.NOMINAL[1]))
    out = {'set': values, 'fell': False, 'reason': ''}
    floquet.SETTLE_S = settle
    try:
        start = load_cpg_params(config) if from_config else None
        base, walk = floquet.converge(drive, {'cpg_params': params}, legs, origin, start)
    except (RuntimeError, IndexError) as err:
        out.update(fell=True, reason=str(err))
        out['wall_s'] = time.perf_counter() - wall
        return out
    if walk.fell:
        out.update(fell=True, reason=walk.reason, walked=float(walk.final.walker.t))
        out['wall_s'] = time.perf_counter() - wall
        return out
    period = walk.step_period[-10:]
    out.update(speed=float(walk.speed[-10:].mean()), step_frequency=float(1 / period.mean()),
               step_length=float(walk.step_length[-10:].mean()),
               step_period_range=float(np.ptp(period)))
    try:
        jac = jacobian(base, h=1e-6, cpg_params=params)
    except StepMapError as err:
        out.update(rho=float('nan'), reason=f'map: {err}')
    else:
        m = jac['multipliers']
        out.update(rho=float(np.abs(m[0])),
                   multipliers=[[float(x.real), float(x.imag)] for x in m[:4]],
                   residual=jac['residual'])
    if kicks:
        out['kick_falls'] = kick_falls(base, params, kicks)
    out['wall_s'] = time.perf_counter() - wall
    return out


def kick_falls(base, params, factors, seconds=10.0) -> list:
    """The kick factors (every walker rate at the section scaled) after which it falls."""
    from cpg_walker.loop.closed_loop import run
    from cpg_walker.loop.step_map import section_vector, with_section
    fell = []
    for factor in factors:
        z = section_vector(base)
        z[7:15] *= factor
        if run(seconds, record_every=0, start=with_section(base, z), cpg_params=params).fell:
            fell.append(factor)
    return fell


def summary(r: dict) -> str:
    if r['fell']:
        return f"fell ({r['reason'][:60]})"
    return (f"V {r['speed']:.4f} m/s f {r['step_frequency']:.3f} Hz L {r['step_length']:.3f} m "
            f"T-range {r['step_period_range'] * 1e3:.1f} ms rho {r.get('rho', float('nan')):.3f}"
            f"{' kick falls ' + str(r['kick_falls']) if r.get('kick_falls') else ''}"
            f" {r['multipliers'][0] if 'multipliers' in r else ''}")


def cost(r: dict, target: float | None, duration: float) -> float:
    if r['fell']:
        return 10.0 + max(0.0, 1.0 - r.get('walked', 0.0) / duration)
    rho = r['rho'] if np.isfinite(r.get('rho', np.nan)) else 5.0
    return (rho + len(r.get('kick_falls', ())) + 10.0 * r['step_period_range']
            + (5.0 * abs(r['speed'] - target) if target is not None else 0.0))


def optimize(keys, start: dict, target, budget: int, settle: float, out_path, drives=(),
             kicks=(), legs=0, from_config=False):
    from scipy.optimize import minimize
    x0 = np.array([start.get(k, _default(k)) for k in keys])
    scale = np.where(x0 != 0.0, 0.2 * np.abs(x0), 0.1)
    history = []

    def f(xs):
        values = {**start, **dict(zip(keys, (x0 + xs * scale).tolist()))}
        if drives:  # the worst of several drives (u_e values), no speed target
            runs = [evaluate({**values, 'u_e': u}, settle, legs=legs, kicks=kicks,
                             from_config=from_config) for u in drives]
            costs = [cost(one, None, settle) for one in runs]
            r = dict(runs[int(np.argmax(costs))], per_drive=[
                {k: one.get(k) for k in ('speed', 'rho', 'step_period_range', 'fell')}
                for one in runs])
            c = max(costs)
        else:
            r = evaluate(values, settle, legs=legs, kicks=kicks, from_config=from_config)
            c = cost(r, target, settle)
        history.append({**r, 'cost': c})
        print(f'[{len(history)}] cost {c:.4f} {summary(r)} '
              f'{ {k: round(values[k], 5) for k in keys} }', flush=True)
        if out_path:
            best = min(history, key=lambda h: h['cost'])
            Path(out_path).parent.mkdir(parents=True, exist_ok=True)
            Path(out_path).write_text(json.dumps(
                {'keys': keys, 'start': start, 'target': target, 'settle': settle,
                 'provenance': floquet.provenance(), 'best': best, 'history': history},
                indent=1) + '\n')
        return c

    minimize(f, np.zeros(len(keys)), method='Nelder-Mead',
             options={'maxfev': budget, 'initial_simplex': _simplex(len(keys))})
    return min(history, key=lambda h: h['cost'])


def _simplex(n):
    return np.vstack([np.zeros(n), np.eye(n)])


def _default(key):
    if key in ('u_e', 'u_s'):
        return dict(zip(('u_e', 'u_s'), floquet.NOMINAL))[key]
    group, field = key.split('.')
    return getattr(getattr(load_cpg_params(CONFIG), group), field)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('mode', choices=('eval', 'scan', 'optimize'))
    ap.add_argument('--set', default='', help='group.field=value,... (and u_e, u_s)')
    ap.add_argument('--key')
    ap.add_argument('--values', help='comma-separated values for scan')
    ap.add_argument('--keys', help='comma-separated keys for optimize')
    ap.add_argument('--target', type=float, help='speed to hold while optimizing (m/s)')
    ap.add_argument('--budget', type=int, default=40)
    ap.add_argument('--drives', help='optimize: u_e values whose worst cost is minimised')
    ap.add_argument('--kicks', help='optimize: rate factors (e.g. 0.95,1.05) applied at the '
                    'section; +1 in the cost for each that falls within 10 s')
    ap.add_argument('--settle', type=float, default=40.0, help='s walked before the map')
    ap.add_argument('--legs', type=int, default=0,
                    help='continuation legs from the nominal gait (floquet.converge)')
    ap.add_argument('--from-config', action='store_true',
                    help='the continuation starts from config/cpg.yaml, not the defaults')
    ap.add_argument('--origin', type=lambda t: tuple(float(v) for v in t.split(',')),
                    help='scan: u_e,u_s the set walks from the start; the drive moves from there')
    ap.add_argument('--out')
    args = ap.parse_args()
    start = parse_set(args.set)
    if args.mode == 'eval':
        r = evaluate(start, args.settle, legs=args.legs, from_config=args.from_config)
        print(summary(r))
        if args.out:
            Path(args.out).write_text(json.dumps(r, indent=1) + '\n')
    elif args.mode == 'scan':
        rows = []
        for value in (float(v) for v in args.values.split(',')):
            r = evaluate({**start, args.key: value}, args.settle, legs=args.legs,
                         origin=args.origin, from_config=args.from_config)
            rows.append(r)
            print(f'{args.key}={value:g}: {summary(r)}', flush=True)
        if args.out:
            Path(args.out).write_text(json.dumps(rows, indent=1) + '\n')
    else:
        drives = [float(v) for v in args.drives.split(',')] if args.drives else ()
        kicks = [float(v) for v in args.kicks.split(',')] if args.kicks else ()
        best = optimize(args.keys.split(','), start, args.target, args.budget, args.settle,
                        args.out, drives, kicks, args.legs, args.from_config)
        print('best:', summary(best), best['set'])


if __name__ == '__main__':
    main()
