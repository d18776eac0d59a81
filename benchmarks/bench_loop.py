"""Benchmark: the in-process closed loop (walker + CPG [+ supervisor]) at a 2 ms period.

Runs cpg_walker.loop.closed_loop.run for --sim-time s of sim time with the project's config
(config/walker.yaml, config/cpg.yaml), at the nominal fixed drive and with the gait
supervisor (config/supervisor.yaml) in the loop, --repeats times each, and prints the
real-time factor (sim s per wall s) and the wall time per control period with the 1-minute
load average; best and spread. Each run alternates with the same walk period by period
(ClosedLoop.step for every period, the loop before its fused quiet periods,
cpg_walker.loop.fused), so that the ratio of the two is measured under the same load.
--profile prints the cProfile top entries of one run.

With mujoco installed (requirements-bench.txt), each supervised run also alternates with
benchmarks/planar_walker.xml, a planar seven-link walker of this project's own (hip slider
x/y, body pitch, hips, knees, ankles; position-servo joints), stepped at dt 2 ms with one
Python write of the six joint targets per step for the same sim time; it prints the MuJoCo
real-time factor and the ratio run for run.

    python benchmarks/bench_loop.py [--sim-time 20] [--repeats 3] [--profile]
"""

import argparse
import cProfile
import gc
import math
import os
import pstats
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from cpg_controller.params import load_cpg_params  # noqa: E402
from cpg_walker.loop import closed_loop  # noqa: E402
from cpg_walker.loop.closed_loop import run  # noqa: E402
from gait_supervisor.config import load_supervisor_params  # noqa: E402
from gait_supervisor.supervisor import GaitSupervisor  # noqa: E402
from walker_sim.params import load_walker_config  # noqa: E402


def load() -> str:
    return f'load {os.getloadavg()[0]:.2f}'


def loop_args(supervised: bool) -> dict:
    params, sim = load_walker_config(ROOT / 'config/walker.yaml')
    args = dict(walker_params=params, sim=sim,
                cpg_params=load_cpg_params(ROOT / 'config/cpg.yaml'))
    if supervised:
        args['supervisor'] = GaitSupervisor(load_supervisor_params(
            ROOT / 'config/supervisor.yaml'))
    return args


def timed(sim_time: float, supervised: bool, period_by_period: bool = False):
    """(sim s walked, wall s, control periods) of one run."""
    args = loop_args(supervised)
    fused = closed_loop.fused_equivalent
    if period_by_period:
        closed_loop.fused_equivalent = lambda loop: False
    try:
        gc.collect()   # every run starts from a collected heap
        t0 = time.perf_counter()
        result = run(sim_time, record_every=0, **args)
        wall = time.perf_counter() - t0
    finally:
        closed_loop.fused_equivalent = fused
    if result.fell:
        raise SystemExit(f'the benchmark walk fell: {result.reason}')
    walked = float(result.final.walker.t)
    return walked, wall, int(round(walked / args['sim'].control_period))


def mujoco_rtf(sim_time: float) -> float | None:
    """Real-time factor of the planar MJCF walker with a Python control write per step."""
    try:
        import mujoco
    except ImportError:
        return None
    model = mujoco.MjModel.from_xml_path(str(ROOT / 'benchmarks' / 'planar_walker.xml'))
    model.opt.timestep = 0.002
    data = mujoco.MjData(model)
    steps = int(round(sim_time / model.opt.timestep))
    gc.collect()
    t0 = time.perf_counter()
    for k in range(steps):
        phase = 2.0 * math.pi * 1.1 * data.time
        data.ctrl[:] = (0.3 * math.sin(phase), 0.4 * max(0.0, math.sin(phase)), 0.0,
                        -0.3 * math.sin(phase), 0.4 * max(0.0, -math.sin(phase)), 0.0)
        mujoco.mj_step(model, data)
    return data.time / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--sim-time', type=float, default=20.0, help='sim s per run')
    ap.add_argument('--repeats', type=int, default=3)
    ap.add_argument('--profile', action='store_true', help='cProfile one supervised run')
    args = ap.parse_args()
    timed(3.0, True)  # load every compiled kernel (events included) before timing
    have_mujoco = mujoco_rtf(0.2) is not None
    for supervised in (False, True):
        label = 'with supervisor' if supervised else 'fixed drive    '
        rtfs, olds, mjs = [], [], []
        for _ in range(args.repeats):   # the others alternating, under the same load
            walked, wall, periods = timed(args.sim_time, supervised)
            rtfs.append(walked / wall)
            print(f'closed loop {label}: {walked:.1f} s sim in {wall:.3f} s wall, real-time '
                  f'factor {rtfs[-1]:.1f}, {wall / periods * 1e6:.1f} us per 2 ms period '
                  f'({load()})', flush=True)
            walked, wall, periods = timed(args.sim_time, supervised, period_by_period=True)
            olds.append(walked / wall)
            print(f'  the same period by period (before): real-time factor '
                  f'{olds[-1]:.1f}, {wall / periods * 1e6:.1f} us per period', flush=True)
            if supervised and have_mujoco:
                mjs.append(mujoco_rtf(args.sim_time))
                print(f'  mujoco planar walker (benchmarks/planar_walker.xml), dt 2 ms, a '
                      f'Python control write per step: real-time factor {mjs[-1]:.1f}, '
                      f'ratio {rtfs[-1] / mjs[-1]:.2f} ({load()})', flush=True)
        ratios = ', '.join(f'{a / b:.2f}' for a, b in zip(rtfs, olds))
        print(f'closed loop {label}: real-time factor best {max(rtfs):.1f}, worst '
              f'{min(rtfs):.1f} over {args.repeats} runs (period by period: best '
              f'{max(olds):.1f}, worst {min(olds):.1f}; speedup per pair {ratios})')
        if mjs:
            pairs = ', '.join(f'{a / b:.2f}' for a, b in zip(rtfs, mjs))
            print(f'mujoco planar walker: real-time factor best {max(mjs):.1f}, worst '
                  f'{min(mjs):.1f}; the supervised loop against it run for run: {pairs} '
                  f'(best against best {max(rtfs) / max(mjs):.2f})')
    if not have_mujoco:
        print('mujoco not installed (pip install -r requirements-bench.txt): no comparison')
    if args.profile:
        profile = cProfile.Profile()
        profile.runcall(run, args.sim_time / 2, record_every=0, **loop_args(True))
        pstats.Stats(profile).sort_stats('tottime').print_stats(25)


if __name__ == '__main__':
    main()
