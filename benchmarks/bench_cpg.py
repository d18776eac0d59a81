"""Benchmark: cost of one CPG step, alone and in closed loop with the walker simulator.

Prints microseconds per Cpg.step with still sensors (compiled Sensors API, packed sensors
and the pure-Python reference), then walks the simulator from the stand-in gait's orbit
state under the default CPG (config/cpg.yaml defaults, u_e 0.5, u_s 1.0) through the same
message conversions the closed loop uses, and prints the steps walked, speed, step length
and frequency, and microseconds per control period spent in the CPG (sensor assembly
included) and in the simulator. --path picks the CPG side: 'packed' (SensorAssembler.pack
and Cpg.step_packed, as cpg_walker.loop.closed_loop), 'objects' (parse_odometry,
parse_contacts, build and step, as the node) or 'reference' (objects, pure Python).

    python benchmarks/bench_cpg.py [--duration 20] [--u-e 0.5] [--u-s 1.0] [--path packed]
"""

import argparse
from pathlib import Path
import sys
import time
import timeit

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from cpg_controller.assembly import CONTACT_NAMES, parse_contacts  # noqa: E402
from cpg_controller.assembly import parse_odometry, SensorAssembler  # noqa: E402
from cpg_controller.compiled import pack_sensors  # noqa: E402
from cpg_controller.fast_kernels import N_SENSORS  # noqa: E402
from cpg_controller.network import Cpg  # noqa: E402
from cpg_controller.signals import JOINT_NAMES, Sensors  # noqa: E402


def step_cost(repeats=5, number=2000, reference=False, packed=False):
    """Best-of-repeats microseconds per Cpg.step (or step_packed) with still sensors."""
    cpg, sensors = Cpg(reference=reference), Sensors()
    step = cpg.step
    if packed:
        sensors, step = pack_sensors(sensors, np.zeros(N_SENSORS)), cpg.step_packed
    step(sensors, 0.5, 1.0)
    runs = timeit.repeat(lambda: step(sensors, 0.5, 1.0), number=number, repeat=repeats)
    return min(runs) / number * 1e6


def walk(duration, u_e=0.5, u_s=1.0, cpg=None, path='packed'):
    """Walk walker_sim under the CPG from the stand-in orbit state.

    Args:
        duration: simulated seconds.
        u_e, u_s: the fixed drive (-).
        cpg: a Cpg to use (a new one when None).
        path: 'packed', 'objects' or 'reference' (see the module docstring).

    Returns:
        dict with 'strikes' [(time s, hip x m)], 'fell' (bool), 'cpg_s' and 'sim_s' (wall
        seconds spent in each) and 'periods' (control periods run).
    """
    from walker_sim import messages
    from walker_sim.params import SimParams, WalkerParams
    from walker_sim.simulator import JointCommands, Walker
    from walker_sim.standin import orbit_state

    sim = SimParams(control_period=0.002)
    walker = Walker(WalkerParams(), sim, orbit_state())
    side = walker.state.stance_side
    reference, objects = path == 'reference', path != 'packed'
    cpg = cpg if cpg is not None else Cpg(stance_leg=side, reference=reference)
    assembler = SensorAssembler(stance_leg=side, reference=reference)
    assembler.last_strike_ns = 0  # the orbit state is just after a heel strike
    command, forces = JointCommands(np.zeros(6), np.zeros(6)), walker.forces()
    out = {'strikes': [], 'fell': False, 'cpg_s': 0.0, 'sim_s': 0.0, 'periods': 0}
    for k in range(int(round(duration / sim.control_period))):
        state = walker.state
        ns = int(round(state.t * 1e9))
        position, velocity, _ = messages.joint_state_values(state, sim, command)
        flags, _, normal = messages.contact_values(state.mode, forces, state.stance_side)
        odom = messages.odometry_values(state.q, state.qd)
        t0 = time.perf_counter()
        if objects:
            sensors = assembler.build(
                ns, JOINT_NAMES, position, velocity,
                parse_odometry(ns, odom.x, odom.y, *odom.quaternion_zw, odom.pitch_rate),
                parse_contacts(ns, CONTACT_NAMES, flags, normal))
            cmd = cpg.step(sensors, u_e, u_s) if k else cpg.output(sensors, u_s)
        else:
            sensors = assembler.pack(ns, JOINT_NAMES, position, velocity,
                                     (odom.x, odom.y, *odom.quaternion_zw, odom.pitch_rate),
                                     CONTACT_NAMES, flags, normal)
            cmd = cpg.step_packed(sensors, u_e, u_s) if k else cpg.output_packed(sensors, u_s)
        t1 = time.perf_counter()
        command = JointCommands(cmd.equilibrium, cmd.stiffness)
        result = walker.step(command)
        out['sim_s'] += time.perf_counter() - t1
        out['cpg_s'] += t1 - t0
        out['periods'] += 1
        forces = result.forces
        for event in result.events:
            if event.kind == 'heel_strike':
                assembler.add_heel_strike(int(round(event.time * 1e9)), event.side)
                out['strikes'].append((event.time, float(walker.q[0])))
        if result.fallen:
            out['fell'] = True
            break
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=20.0, help='simulated seconds')
    ap.add_argument('--u-e', type=float, default=0.5)
    ap.add_argument('--u-s', type=float, default=1.0)
    ap.add_argument('--path', choices=('packed', 'objects', 'reference'), default='packed')
    args = ap.parse_args()
    print(f'Cpg.step alone: {step_cost():.1f} us (Sensors), '
          f'{step_cost(packed=True):.1f} us (packed), '
          f'{step_cost(reference=True):.1f} us (reference)')
    walk(0.1, path=args.path)  # load the compiled kernels before timing
    run = walk(args.duration, args.u_e, args.u_s, path=args.path)
    strikes = np.array(run['strikes'])
    n = run['periods']
    print(f'closed loop: {len(strikes)} heel strikes in {n * 0.002:.2f} s, '
          f'fell: {run["fell"]}')
    if len(strikes) > 6:
        late = strikes[len(strikes) // 2:]
        period = np.diff(late[:, 0]).mean()
        length = np.diff(late[:, 1]).mean()
        print(f'second half: step period {period:.4f} s ({1.0 / period:.3f} Hz), step length '
              f'{length:.4f} m, speed {length / period:.4f} m/s')
    print(f'per control period ({args.path}): CPG with sensor assembly '
          f'{run["cpg_s"] / n * 1e6:.1f} us, '
          f'simulator {run["sim_s"] / n * 1e6:.1f} us')


if __name__ == '__main__':
    main()
