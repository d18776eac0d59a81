"""Floquet multipliers of the closed loop's step-to-step map at a few drives, and how a
small difference between two walks grows.

For each drive (u_e, u_s): walk 40 s from the stand-in orbit state at the nominal drive,
move the drive there in steps of at most 0.05 (20 s each), walk 40 s more, and take the
section state after the last heel strike (cpg_walker.loop.step_map). Then:

- the Jacobian of the mirrored step map by central differences at two step sizes, and its
  eigenvalues (the multipliers; |m| < 1e-6 counted as structural zeros);
- the largest Lyapunov exponent per step (two walks 1e-7 apart in section coordinates,
  renormalised after every step, Benettin's method), which on a periodic orbit is the log
  of the largest |multiplier| and on an irregular gait is what replaces it;
- a finite difference along the dominant eigenvector (size 1e-3) followed for 20 steps:
  how far the two walks' section states and step periods drift apart;
- kicks: every walker rate at the section scaled by 0.95, 0.97, 1.03, 1.05, and the steps
  until the speed is back inside the band the unkicked walk wanders in.

    python research/scripts/floquet.py [--drives 0.5,1.0 0.4,0.9 0.45,1.05]
        [--control-period 0.002]
        [--set ankle.touchdown_match_gain=0 ...] [--base research/data/speed_search/v046.json]
        [--legs N] [--secant] [--out research/data/gait_map/floquet.json]

--base takes a speed_search result's CPG set and drive; the continuation then moves the CPG
parameters from the defaults along with the drive, over --legs legs (20 s each).
"""

import argparse
import dataclasses
import json
import math
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from cpg_controller.params import CpgParams  # noqa: E402
from cpg_walker.experiments.gait_map import provenance  # noqa: E402
from cpg_walker.loop.closed_loop import rebased, run  # noqa: E402
from cpg_walker.loop.step_map import jacobian, mirror, next_section, SECTION_NAMES  # noqa: E402
from cpg_walker.loop.step_map import section_vector, with_section  # noqa: E402
from walker_sim.params import SimParams  # noqa: E402

NOMINAL = (0.5, 1.0)
MOVE = 0.05          # largest drive change per continuation leg
LEG_S, SETTLE_S = 20.0, 40.0


def blend_params(start: CpgParams, end: CpgParams, f: float) -> CpgParams:
    """Every numeric CPG parameter f of the way from `start` to `end` (0 <= f <= 1)."""
    groups = {}
    for group in dataclasses.fields(start):
        a, b = getattr(start, group.name), getattr(end, group.name)
        changes = {}
        for field in dataclasses.fields(a):
            x, y = getattr(a, field.name), getattr(b, field.name)
            if x != y and isinstance(x, float) and isinstance(y, float):
                changes[field.name] = x + (y - x) * f
        groups[group.name] = dataclasses.replace(a, **changes) if changes else a
    return dataclasses.replace(start, **groups)


def converge(drive, loop_args, legs=0, origin=None, start_params=None):
    """Section state on the gait at `drive` by continuation from the nominal drive.

    The drive moves in legs of at most MOVE (or `legs` legs, if more); loop_args'
    cpg_params move with it from the defaults (the nominal gait; `start_params` instead
    when given, e.g. config/cpg.yaml), so a parameter set far from them is reached
    gradually too. With `origin` (a drive), the walk starts there with the target
    parameters already set and only the drive moves.
    """
    if origin is not None:
        return _drive_continuation(tuple(origin), tuple(drive), loop_args, legs)
    target = loop_args['cpg_params']
    start = CpgParams() if start_params is None else start_params
    default = dataclasses.replace(start, timing=target.timing)
    legs = max(legs, 1, math.ceil(max(abs(d - n) for d, n in zip(drive, NOMINAL)) / MOVE - 1e-9))
    if legs == 1:  # one leg: walk the target from the start
        result = run(SETTLE_S, record_every=0, keep_snapshots=True,
                     **dict(loop_args, drive=tuple(drive)))
        if result.fell:
            raise RuntimeError(f'the walk at {drive} fell: {result.reason}')
        return rebased(result.snapshots[-1]), result
    result = run(SETTLE_S, record_every=0, **dict(loop_args, cpg_params=default))
    state = result.final
    for k in range(1, legs + 1):
        step = [n + (d - n) * k / legs for d, n in zip(drive, NOMINAL)]
        last = k == legs
        args = dict(loop_args, cpg_params=blend_params(default, target, k / legs))
        result = run(SETTLE_S if last else LEG_S, record_every=0, keep_snapshots=last,
                     **dict(args, start=rebased(state, drive=step)))
        if result.fell:
            raise RuntimeError(f'the walk fell on the way to {drive}: {result.reason}')
        state = result.final
    return rebased(result.snapshots[-1]), result


def _drive_continuation(origin, drive, loop_args, legs):
    """Walk the target parameters at `origin`, then move the drive to `drive` in legs."""
    legs = max(legs, 1, math.ceil(max(abs(d - o) for d, o in zip(drive, origin)) / MOVE - 1e-9))
    result = run(LEG_S, record_every=0, **dict(loop_args, drive=origin))
    for k in range(1, legs + 1):
        if result.fell:
            raise RuntimeError(f'the walk fell on the way to {drive}: {result.reason}')
        step = [o + (d - o) * k / legs for d, o in zip(drive, origin)]
        last = k == legs
        result = run(SETTLE_S if last else LEG_S, record_every=0, keep_snapshots=last,
                     **dict(loop_args, start=rebased(result.final, drive=step)))
    if result.fell:
        raise RuntimeError(f'the walk fell on the way to {drive}: {result.reason}')
    return rebased(result.snapshots[-1]), result


def lyapunov(base, loop_args, steps=30, d0=1e-7, seed=1):
    """Per-step growth factors of a 1e-7 difference, renormalised each step (Benettin)."""
    rng = np.random.default_rng(seed)
    ref = base
    direction = rng.standard_normal(len(section_vector(base)))
    growth = []
    for _ in range(steps):
        z = section_vector(ref)
        other = with_section(ref, z + d0 * direction / np.linalg.norm(direction))
        ref, other = next_section(ref, **loop_args), next_section(other, **loop_args)
        diff = section_vector(other) - section_vector(ref)
        growth.append(float(np.linalg.norm(diff) / d0))
        direction = diff
    return growth


def strike_time(state):
    """Sim time (s) of the heel strike a section state has just seen."""
    return max(ns for ns, _ in state.pending) * 1e-9 if state.pending else state.walker.t


def divergence(base, vector, loop_args, size=1e-3, steps=20):
    """Two walks `size` apart along `vector`: max |dz| and |dT| (s) after each step."""
    a = base
    b = with_section(base, section_vector(base) + size * vector / np.max(np.abs(vector)))
    out = []
    for _ in range(steps):
        ta, tb = strike_time(a), strike_time(b)
        a, b = next_section(a, **loop_args), next_section(b, **loop_args)
        out.append((float(np.max(np.abs(section_vector(a) - section_vector(b)))),
                    float(abs((strike_time(a) - ta) - (strike_time(b) - tb)))))
    return out


def kicks(base, loop_args, factors=(0.95, 0.97, 1.03, 1.05), duration=16.0):
    """Scale every walker rate at the section by a factor and watch the speed come back.

    Returns:
        dict: the unkicked walk's per-step speeds' mean and largest deviation (the band the
        gait wanders in, m/s), and per factor whether it fell, its per-step speed minus
        that mean, and the first step from which it stays inside the band.
    """
    ref = run(duration, record_every=0, start=base, **loop_args).speed
    mean, band = float(ref.mean()), float(np.max(np.abs(ref - ref.mean())))
    out = {'mean_speed': mean, 'band': band, 'kicks': []}
    for factor in factors:
        z = section_vector(base)
        z[7:15] *= factor
        result = run(duration, record_every=0, start=with_section(base, z), **loop_args)
        dev = result.speed - mean
        outside = np.nonzero(np.abs(dev) > band)[0]
        back = int(outside[-1] + 1) if len(outside) else 0
        out['kicks'].append({'factor': factor, 'fell': result.fell, 'reason': result.reason,
                             'speed_deviation': dev.tolist(),
                             'inside_band_from_step': None if result.fell else back})
    return out


def spread(walk):
    """Per-coordinate standard deviation of the last 10 same-side sections of a walk."""
    snaps = walk.snapshots[-20:]
    z = [section_vector(s) if i % 2 == 0 else mirror(section_vector(s))
         for i, s in enumerate(reversed(snaps))]
    return np.maximum(np.std(z, axis=0), 1e-6)


def dominant(jac, count=6):
    """The largest components of the dominant eigenvector (max-abs 1), by name."""
    w, v = np.linalg.eig(jac)
    vec = np.real(v[:, np.argmax(np.abs(w))])
    vec = vec / vec[np.argmax(np.abs(vec))]
    order = np.argsort(-np.abs(vec))[:count]
    return vec, {SECTION_NAMES[i]: float(vec[i]) for i in order}


def analyse(drive, loop_args, h, secant=False, legs=0):
    wall = time.perf_counter()
    base, walk = converge(drive, loop_args, legs)
    period = walk.step_period[-10:]
    point = {'u_e': drive[0], 'u_s': drive[1], 'speed': float(walk.speed[-10:].mean()),
             'step_period': float(period.mean()), 'step_period_range': float(np.ptp(period)),
             'largest_period_change': float(np.max(np.abs(np.diff(period))))}
    steps = [('h', h), ('h10', 10 * h)] + ([('secant', spread(walk))] if secant else [])
    for label, step in steps:
        out = jacobian(base, h=step, shrink=5 if label == 'secant' else 0, **loop_args)
        m = out['multipliers']
        point[label] = {'step': out['steps'].tolist(), 'residual': out['residual'],
                        'shifted_columns': out['shifted_columns'],
                        'structural_zeros': int(np.sum(np.abs(m) < 1e-6)),
                        'multipliers': [[float(x.real), float(x.imag)] for x in m[:8]],
                        'largest_modulus': float(np.abs(m[0]))}
        if label == 'h':
            vector, point['dominant_eigenvector'] = dominant(out['jacobian'])
    growth = lyapunov(base, loop_args)
    point['lyapunov_growth'] = growth
    point['lyapunov_per_step'] = float(np.mean(np.log(growth)))
    point['divergence_1e-3'] = divergence(base, vector, loop_args)
    point['kicks'] = kicks(base, loop_args)
    point['wall_s'] = time.perf_counter() - wall
    return point


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--drives', nargs='+', default=['0.5,1.0', '0.4,0.9', '0.45,1.05'],
                    help='u_e,u_s pairs')
    ap.add_argument('--h', type=float, default=1e-6, help='central-difference step')
    ap.add_argument('--control-period', type=float, default=0.002,
                    help='s, walker and CPG alike (one RK4 substep below 2 ms)')
    ap.add_argument('--set', nargs='*', default=[], metavar='GROUP.FIELD=VALUE',
                    help='CPG parameter overrides, e.g. ankle.touchdown_match_gain=0')
    ap.add_argument('--secant', action='store_true',
                    help='also difference with steps the size of the gait\'s own spread')
    ap.add_argument('--base', help='a speed_search JSON whose "set" (CPG keys, u_e, u_s) '
                    'applies before --set; its u_e/u_s replace --drives')
    ap.add_argument('--legs', type=int, default=0,
                    help='continuation legs from the nominal gait (at least one per 0.05 '
                    'of drive)')
    ap.add_argument('--out', default='research/data/gait_map/floquet.json')
    args = ap.parse_args()
    cp = args.control_period
    params = CpgParams()
    params = dataclasses.replace(params, timing=dataclasses.replace(params.timing,
                                                                     control_period=cp))
    items = list(args.set)
    if args.base:
        chosen = json.loads(Path(args.base).read_text())['set']
        drive = [chosen.pop('u_e', NOMINAL[0]), chosen.pop('u_s', NOMINAL[1])]
        args.drives = [f'{drive[0]!r},{drive[1]!r}']
        items = [f'{k}={v!r}' for k, v in chosen.items()] + items
    for item in items:
        key, value = item.split('=')
        group, field = key.split('.')
        params = dataclasses.replace(params, **{group: dataclasses.replace(
            getattr(params, group), **{field: float(value)})})
    loop_args = {'cpg_params': params}
    if cp != 0.002:
        loop_args['sim'] = SimParams(control_period=cp, substeps=1)
    points = []
    prov = provenance()
    for text in args.drives:
        drive = tuple(float(v) for v in text.split(','))
        point = analyse(drive, loop_args, args.h, args.secant, args.legs)
        points.append(point)
        print(f"u_e {drive[0]} u_s {drive[1]}: V {point['speed']:.4f} m/s, |m|max "
              f"{point['h']['largest_modulus']:.4f} (h) {point['h10']['largest_modulus']:.4f}"
              f" (10 h), multipliers {point['h']['multipliers'][:4]}, Lyapunov/step "
              f"{point['lyapunov_per_step']:.3f} (x{math.exp(point['lyapunov_per_step']):.3f})",
              flush=True)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({'provenance': prov, 'control_period': cp,
                               'base': args.base, 'cpg_overrides': items,
                               'points': points}, indent=1) + '\n')


if __name__ == '__main__':
    main()
