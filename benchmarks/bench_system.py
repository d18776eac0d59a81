"""Benchmark: the three-process lockstep system over DDS against the same walk in one process.

Starts gait_supervisor, walker_sim (lockstep, stopping at --sim-time) and cpg_controller as
separate processes on an isolated ROS domain, and prints the real-time factor, the control
cycle time (wall time between consecutive joint_states, which holds one simulator step, one
controller step and the DDS round trip; median and p99), and the CPU time of each node; then
the same walk through the pure cores (cpg_walker.loop.closed_loop) for comparison.

    python benchmarks/bench_system.py [--sim-time 20] [--profile DIR] [--no-supervisor]

--no-supervisor runs walker_sim and cpg_controller alone (the nominal drive): what the
supervisor's 500 Hz subscriptions cost the two on two cores.

--profile runs each node under cProfile and writes DIR/<node>.prof (slower: for finding where
a period's time goes, e.g. `python -m pstats DIR/cpg_controller.prof`, not for the numbers).
"""

import argparse
import os
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from cpg_walker.bringup.processes import child_environment  # noqa: E402
from cpg_walker.ros.wire import stamp_from_cdr  # noqa: E402


PROFILE_DIR = None   # set by --profile


def start(module, params, env):
    argv = [sys.executable, '-m', module, '--ros-args']
    if PROFILE_DIR is not None:
        out = Path(PROFILE_DIR) / (module.split('.')[-1].removesuffix('_node') + '.prof')
        argv[1:1] = ['-m', 'cProfile', '-o', str(out)]
    for key, value in params:
        argv += ['-p', f'{key}:={value}']
    return subprocess.Popen(argv, env=env, cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)


def reap(process, block):
    """CPU time (user + system, s) of a child that has ended, else None (when not blocking)."""
    pid, _, usage = os.wait4(process.pid, 0 if block else os.WNOHANG)
    return None if pid == 0 else usage.ru_utime + usage.ru_stime


def proc_cpu(process):
    """CPU time (user + system, s) of a running child so far (Linux /proc), else 0."""
    try:
        fields = Path(f'/proc/{process.pid}/stat').read_text().rsplit(')', 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def cpu_seconds(process):
    """Stop a child with SIGINT and return its CPU time (s)."""
    os.killpg(process.pid, signal.SIGINT)
    return reap(process, block=True)


def dds_run(sim_time, env, supervisor=True):
    import rclpy
    from sensor_msgs.msg import JointState
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    sup = start('cpg_walker.nodes.gait_supervisor_node', [('config', 'config/supervisor.yaml')],
                env) if supervisor else None
    walker = start('cpg_walker.nodes.walker_sim_node', [('params_file', 'config/walker.yaml'),
                                                  ('max_sim_time', sim_time)], env)
    rclpy.init()
    node = rclpy.create_node('bench_system_listener')
    arrivals = []
    node.create_subscription(JointState, 'joint_states',
                             lambda data: arrivals.append((time.perf_counter(),
                                                           stamp_from_cdr(data))),
                             QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE),
                             raw=True)   # bytes: the listener costs the nodes little CPU
    deadline = time.monotonic() + 180.0
    while not arrivals and time.monotonic() < deadline:   # walker_sim is up and waiting
        rclpy.spin_once(node, timeout_sec=0.05)
    arrivals.clear()
    cpg = start('cpg_walker.nodes.cpg_controller_node',
                [('config', 'config/cpg.yaml'), ('wait_for_drive', str(supervisor).lower())],
                env)
    walker_cpu, started_cpu = None, None
    children = {'walker_sim': walker, 'cpg_controller': cpg, 'gait_supervisor': sup}
    while walker_cpu is None and time.monotonic() < deadline + 600.0:
        rclpy.spin_once(node, timeout_sec=0.01)
        if started_cpu is None and arrivals and arrivals[-1][1] != arrivals[0][1]:
            # the walk has begun: the CPU spent so far (imports, compiling) is not the walk's
            started_cpu = {name: proc_cpu(p) for name, p in children.items() if p}
        walker_cpu = reap(walker, block=False)
    node.destroy_node()
    rclpy.try_shutdown()
    # walker_sim repeats its initial state every 0.5 s until the controller answers: time
    # the walk from the last repeat on.
    first = max(i for i, (_, stamp) in enumerate(arrivals) if stamp == arrivals[0][1])
    arrivals = [wall for wall, _ in arrivals[first:]]
    cpu = {'walker_sim': walker_cpu, 'cpg_controller': cpu_seconds(cpg),
           **({'gait_supervisor': cpu_seconds(sup)} if supervisor else {})}
    cpu = {name: seconds - (started_cpu or {}).get(name, 0.0) for name, seconds in cpu.items()}
    return np.array(arrivals), cpu


def transport_floor(env, rounds: int = 2000):
    """Median round trip (us) of benchmarks/bench_dds_floor.py's bare ping-pong with the
    lockstep's message pattern, on the same isolated domain; None if it did not finish."""
    script = str(ROOT / 'benchmarks' / 'bench_dds_floor.py')
    extra = ['--topics', '3', '--raw', '--rounds', str(rounds)]
    echo = subprocess.Popen([sys.executable, script, '--role', 'echo', *extra], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        out = subprocess.run([sys.executable, script, '--role', 'ping', *extra], env=env,
                             capture_output=True, text=True, timeout=300).stdout
    except subprocess.TimeoutExpired:
        return None
    finally:
        echo.terminate()
        echo.wait(timeout=10)
    match = re.search(r'round trip median\s+(\d+) us', out)
    return float(match.group(1)) if match else None


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--sim-time', type=float, default=20.0, help='s of sim time')
    ap.add_argument('--profile', metavar='DIR', help='write a cProfile file per node here')
    ap.add_argument('--no-supervisor', action='store_true',
                    help='walker_sim and cpg_controller only (the nominal drive)')
    args = ap.parse_args()
    global PROFILE_DIR
    if args.profile:
        PROFILE_DIR = Path(args.profile).resolve()
        PROFILE_DIR.mkdir(parents=True, exist_ok=True)
    env = child_environment(os.environ, {
        'ROS_DOMAIN_ID': str(os.getpid() % 90 + 10), 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
        'ROS_LOG_DIR': tempfile.mkdtemp(prefix='bench_system_'), 'PYTHONPATH': str(ROOT)})
    os.environ.update({k: env[k] for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE',
                                           'ROS_LOG_DIR')})
    arrivals, cpu = dds_run(args.sim_time, env, supervisor=not args.no_supervisor)
    cycle = np.diff(arrivals)
    wall = arrivals[-1] - arrivals[0]
    sim = (len(arrivals) - 1) * 0.002
    print(f'{len(cpu)} processes over DDS, lockstep: {len(arrivals)} states in {wall:.2f} s '
          f'wall (from the first step on)')
    print(f'  real-time factor     {sim / wall:8.2f}')
    print(f'  control cycle        median {np.median(cycle) * 1e3:.2f} ms, '
          f'p99 {np.percentile(cycle, 99) * 1e3:.2f} ms')
    slow = cycle > 2 * np.median(cycle)
    print(f'  cycle percentiles    p75 {np.percentile(cycle, 75) * 1e3:.2f}, p90 '
          f'{np.percentile(cycle, 90) * 1e3:.2f}, p95 {np.percentile(cycle, 95) * 1e3:.2f} ms; '
          f'{slow.mean() * 100:.1f} % of cycles over twice the median take '
          f'{cycle[slow].sum() / cycle.sum() * 100:.0f} % of the wall time')
    for name, seconds in cpu.items():
        print(f'  CPU {name:16s} {seconds:6.2f} s ({seconds / wall * 100:5.1f} % of wall, '
              f'{seconds / (len(arrivals) - 1) * 1e6:4.0f} us per period)')
    floor = transport_floor(env)
    if floor is not None:
        print(f'  transport floor      {floor:.0f} us per round trip (bench_dds_floor.py: 3 '
              f'JointState out, 1 back, raw bytes, median); the median cycle is '
              f'{np.median(cycle) * 1e6 / floor:.1f} times it; the floor alone would allow a '
              f'real-time factor of {2000.0 / floor:.1f}')
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import run
    from gait_supervisor.config import load_supervisor_params
    from gait_supervisor.supervisor import GaitSupervisor
    from walker_sim.params import load_walker_config
    params, sim_params = load_walker_config(ROOT / 'config/walker.yaml')
    run(3.0, walker_params=params, sim=sim_params)  # load the compiled kernels before timing
    t0 = time.perf_counter()
    result = run(args.sim_time, walker_params=params, sim=sim_params,
                 cpg_params=load_cpg_params(ROOT / 'config/cpg.yaml'),
                 supervisor=GaitSupervisor(load_supervisor_params(ROOT /
                                                                  'config/supervisor.yaml')))
    in_process = time.perf_counter() - t0
    print(f'the same walk in one process: {result.t[-1]:.2f} s sim in {in_process:.2f} s wall, '
          f'real-time factor {result.t[-1] / in_process:.1f}')
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f'peak memory of this process  {peak:.0f} MiB')


if __name__ == '__main__':
    main()
