"""Basin of the CPG gait: pushes on the upper body and scaled initial speeds.

The walker and CPG cores in one process (cpg_walker.loop.closed_loop), default config. A push is a
horizontal impulse P (N s, forward positive) at the upper body's centre of mass at mid-stance
of the 10th step, applied as dq = M^-1 J_b' P and then made consistent with the contacts (an
inelastic projection). A run counts as survived when it walks 20 s after the disturbance. The
initial-speed test scales every velocity of the start state by a factor.

The step-down test (--step-down) puts a step-down of each height into the ground at a few
edge positions inside the swing of step 10 (distances before the heel strike that ends step
10 on level ground; a negative distance puts the edge ahead of it, so the heel lands on the
upper level with the forefoot over the edge) and reports the largest height survived, i.e.
still walking `duration` s after that heel strike's level-ground time.

    python research/scripts/robustness.py [--duration 20] [--set group.field=value,...]
    python research/scripts/robustness.py --step-down [--set ankle.offset_stance=0,...]

The same push over a grid of impulses and push times, on Dask and resumable:
`cpg-walker sweep basin` (cpg_walker.sweeps.basin, docs/sweeps.md).
"""

import argparse
import dataclasses
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from cpg_controller.params import load_cpg_params  # noqa: E402
from cpg_walker.loop.closed_loop import ClosedLoop, run  # noqa: E402
from cpg_walker.sweeps.basin import push  # noqa: E402 (shared with the sweep)
from walker_sim.params import load_walker_config  # noqa: E402
from walker_sim.standin import orbit_state  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


STEP_HEIGHTS = (0.0025, 0.005, 0.01, 0.02, 0.03, 0.04, 0.05)  # m
EDGE_BEFORE_LANDING = (0.2, 0.1, 0.02, -0.05)  # m before step 10's level-ground heel strike
CPG_OVERRIDES: dict = {}


def parse_overrides(items):
    """{'group': {'field': value}} from 'group.field=value[,group.field=value...]' strings.

    Raises:
        SystemExit: a malformed item (argparse-style message).
    """
    out: dict = {}
    for item in ','.join(items).split(','):
        if not item.strip():
            continue
        key, sep, value = item.partition('=')
        group, dot, field = key.strip().partition('.')
        try:
            number = float(value)
        except ValueError:
            number = None
        if not (sep and dot and group and field) or number is None:
            raise SystemExit(f'--set: {item!r} is not group.field=number')
        out.setdefault(group, {})[field] = number
    return out


def cpg_params():
    """CPG parameters of config/cpg.yaml with the --set overrides."""
    return load_cpg_params(ROOT / 'config/cpg.yaml').with_values(**CPG_OVERRIDES)


def loop_args(walker_params=None):
    """ClosedLoop arguments: default config (or `walker_params`), nominal drive."""
    params, sim = load_walker_config(ROOT / 'config/walker.yaml')
    cpg = cpg_params()
    return dict(walker_params=walker_params or params, sim=sim, cpg_params=cpg,
                drive=(cpg.drive.u_e_nominal, cpg.drive.u_s_nominal))


def make_loop(start=None):
    return ClosedLoop(start=start, **loop_args())


def walk(loop, seconds):
    """Step the loop; returns (survived, reason)."""
    for _ in range(int(round(seconds / loop.sim.control_period))):
        result = loop.step()
        if result.fallen:
            return False, loop.walker.fallen
    return True, ''


def pushed(impulse, duration):
    """Whether the gait survives a push at mid-stance of step 10."""
    loop = make_loop()
    strikes, last = 0, None
    while strikes < 10:
        result = loop.step()
        if result.fallen:
            return False, 'fell before the push'
        for e in result.events:
            if e.kind == 'heel_strike':
                strikes, last = strikes + 1, e.time
    half = 0.42 * 0.5   # about half a step period (s)
    while loop.walker.t < last + half:
        loop.step()
    push(loop, impulse)
    return walk(loop, duration)


def scaled_start(factor, duration):
    base = orbit_state()
    start = dataclasses.replace(base, qd=base.qd * factor)
    return walk(make_loop(start), duration)


def step_down(height, edge, base, duration):
    """Resume the level walk at the start of step 10 over a ground with a step-down.

    Args:
        height: step height, m.
        edge: edge position along the ground, m.
        base: the level-ground run (snapshots at every heel strike).
        duration: s to walk after step 10's level-ground heel strike.

    Returns:
        (survived, reason, where the first heel strike after the start landed relative to
        the edge in m, or None, number of heel strikes after the start).
    """
    params, _ = load_walker_config(ROOT / 'config/walker.yaml')
    stepped = dataclasses.replace(params, step_x=float(edge), step_height=float(height))
    start = base.snapshots[9]
    seconds = base.strike_time[10] + duration - start.walker.t
    result = run(seconds, record_every=0, start=start, **loop_args(stepped))
    landed = result.strike_heel_x[0] - edge if len(result.strike_heel_x) else None
    return not result.fell, result.reason, landed, len(result.strike_time)


def step_down_table(duration, heights, distances):
    """Print survival over step heights x edge positions; returns the largest heights."""
    base = run(9.7, record_every=0, keep_snapshots=True, **loop_args())
    if base.fell or len(base.snapshots) < 11:
        raise SystemExit(f'the level walk did not reach step 11: {base.reason}')
    landing, stance_toe = base.strike_heel_x[10], base.strike_heel_x[9] + 0.2
    print(f'step 10 on level ground: stance heel at {base.strike_heel_x[9]:.4f} m, '
          f'heel strike at {landing:.4f} m, {base.strike_time[10]:.3f} s', flush=True)
    edges = [landing - d for d in distances]
    print('height (cm) | ' + ' | '.join(
        f'edge {e:.3f} m ({d * 100:+.0f} cm)' for e, d in zip(edges, distances)))
    largest = {d: 0.0 for d in distances}
    alive = {d: True for d in distances}
    for h in heights:
        cells = []
        for d, e in zip(distances, edges):
            if e <= stance_toe:
                raise SystemExit(f'edge {e:.3f} m is under the stance foot')
            ok, why, landed, strikes = step_down(h, e, base, duration)
            where = 'n/a' if landed is None else f'{landed * 100:+.1f} cm'
            cells.append(f'walks (heel {where})' if ok else
                         f'falls after {strikes} strikes: {why} (heel {where})')
            if ok and alive[d]:
                largest[d] = h
            alive[d] = alive[d] and ok
        print(f'{h * 100:g} | ' + ' | '.join(cells), flush=True)
    for d in distances:
        print(f'edge {d * 100:+.0f} cm before the level heel strike: largest step-down '
              f'survived (all lower ones too) {largest[d] * 100:g} cm')
    print(f'largest survived at every edge position: {min(largest.values()) * 100:g} cm')
    return largest


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=20.0, help='s walked after')
    ap.add_argument('--set', action='append', default=[], metavar='GROUP.FIELD=VALUE,...',
                    help='CPG parameter overrides, e.g. ankle.offset_stance=0')
    ap.add_argument('--step-down', action='store_true',
                    help='the step-down table instead of pushes and start speeds')
    args = ap.parse_args()
    CPG_OVERRIDES.update(parse_overrides(args.set))
    cpg_params()  # report bad overrides before any run
    if args.step_down:
        step_down_table(args.duration, STEP_HEIGHTS, EDGE_BEFORE_LANDING)
        return
    for impulse in (-12.0, -8.0, -4.0, -2.0, 2.0, 4.0, 8.0, 12.0, 16.0):
        ok, why = pushed(impulse, args.duration)
        print(f'push {impulse:+6.1f} N s at mid-stance: {"survived" if ok else "fell: " + why}',
              flush=True)
    for factor in (0.6, 0.7, 0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.3, 1.4):
        ok, why = scaled_start(factor, args.duration)
        print(f'start velocities x{factor:.2f}: {"walks" if ok else "fell: " + why}', flush=True)


if __name__ == '__main__':
    main()
