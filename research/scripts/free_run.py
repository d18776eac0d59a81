"""Free-running walk over DDS: walker_sim at a real-time factor, the controller seeing real delays.

Starts gait_supervisor, walker_sim (mode free, --rtf, stopping at --sim-time, on_fall stop)
and cpg_controller as separate processes on an isolated ROS domain, and listens to
gait_events and walker_sim's diagnostics only (a listener on the 500 Hz topics would take
the CPU the nodes need). walker_sim advances on its own clock with the latest command it
has; each command is stamped with the sim time of the state it answers, so walker_sim
counts, for every step, the age of the command it runs with (in control periods) and
reports the histogram in its diagnostics. Prints whether it walked, the steps and speed,
and the command age (median, p99, max, in ms and control periods); compare with the largest
delay the gait tolerates (research/scripts/delay_tolerance.py).

    python research/scripts/free_run.py [--sim-time 30] [--rtf 1.0] [--drive-wait 0]

cpg_controller runs with drive_wait 0 (a heel strike's state does not wait for the
supervisor's drive, the setting for free-running; lockstep's default is 0.3 s) and
latest_only (when it falls behind it answers the newest state and skips the others).
"""

import argparse
import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from cpg_walker.bringup.processes import child_environment  # noqa: E402

PERIOD_S = 0.002


def start(module, params, env):
    argv = [sys.executable, '-m', module, '--ros-args']
    for key, value in params:
        argv += ['-p', f'{key}:={value}']
    return subprocess.Popen(argv, env=env, cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)


def stop(process):
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGINT)
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def seconds(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


def listen(sim_time, rtf, env, drive_wait=0.0):
    """Run the three nodes; returns (command ages s, heel strikes [(t, heel m)], falls,
    wall s)."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    procs = [start('cpg_walker.nodes.gait_supervisor_node',
                   [('config', 'config/supervisor.yaml')], env)]
    rclpy.init()
    node = rclpy.create_node('free_run_listener')
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    seen = {'ages': {}, 'strikes': [], 'falls': [], 'first': None}

    def on_diagnostics(msg):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if status.name == 'walker_sim' and 'command_age_histogram' in values:
                pairs = [item.split(':') for item in values['command_age_histogram'].split()]
                seen['ages'] = {int(age): int(count) for age, count in pairs}
                if seen['ages'] and seen['first'] is None:
                    seen['first'] = time.monotonic()

    def on_events(msg):
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if status.name == 'heel_strike':
                seen['strikes'].append((float(values['time']),
                                        float(values['heel_position'])))
            elif status.name == 'fall':
                seen['falls'].append((seconds(msg.header.stamp), status.message))

    node.create_subscription(DiagnosticArray, 'diagnostics', on_diagnostics, qos)
    node.create_subscription(DiagnosticArray, 'gait_events', on_events, qos)
    try:
        procs.append(start('cpg_walker.nodes.walker_sim_node', [
            ('params_file', 'config/walker.yaml'), ('mode', 'free'),
            ('real_time_factor', rtf), ('max_sim_time', sim_time), ('on_fall', 'stop')], env))
        procs.append(start('cpg_walker.nodes.cpg_controller_node', [
            ('config', 'config/cpg.yaml'), ('wait_for_drive', 'true'),
            ('drive_wait', drive_wait), ('latest_only', 'true')], env))
        deadline = time.monotonic() + 180.0 + sim_time / rtf * 2
        while (procs[1].poll() is None and not seen['falls']
               and time.monotonic() < deadline):
            rclpy.spin_once(node, timeout_sec=0.01)
        end = time.monotonic()
        linger = time.monotonic() + 1.5   # walker_sim's next diagnostics (1 Hz)
        while time.monotonic() < linger:
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        for p in reversed(procs):
            stop(p)
        node.destroy_node()
        rclpy.try_shutdown()
    wall = end - seen['first'] if seen['first'] else float('nan')
    ages = np.repeat(list(seen['ages']), list(seen['ages'].values())) * PERIOD_S
    return ages, seen['strikes'], seen['falls'], wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--sim-time', type=float, default=30.0, help='s of sim time')
    ap.add_argument('--rtf', type=float, default=1.0, help='walker_sim real-time factor')
    ap.add_argument('--drive-wait', type=float, default=0.0,
                    help="cpg_controller's drive_wait (wall s; 0: never wait for a drive)")
    args = ap.parse_args()
    env = child_environment(os.environ, {
        'ROS_DOMAIN_ID': str(os.getpid() % 90 + 110), 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
        'ROS_LOG_DIR': tempfile.mkdtemp(prefix='free_run_'), 'PYTHONPATH': str(ROOT)})
    os.environ.update({k: env[k] for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE',
                                           'ROS_LOG_DIR')})
    lags, strikes, falls, wall = listen(args.sim_time, args.rtf, env, args.drive_wait)
    print(f'free-running at real-time factor {args.rtf}: {len(strikes)} heel strikes, '
          f'falls: {falls or "none"}')
    if len(strikes) > 6:
        late = np.array(strikes[len(strikes) // 2:])
        period, length = np.diff(late[:, 0]).mean(), np.diff(late[:, 1]).mean()
        print(f'  second half: step {length:.4f} m, {1 / period:.3f} Hz, '
              f'{length / period:.4f} m/s')
    if len(lags):
        ms = lags * 1e3
        print(f'  command age (sim ms): median {np.median(ms):.2f}, p99 '
              f'{np.percentile(ms, 99):.2f}, max {ms.max():.2f}; in control periods: median '
              f'{np.median(lags) / PERIOD_S:.1f}, p99 {np.percentile(lags, 99) / PERIOD_S:.1f}'
              f', max {lags.max() / PERIOD_S:.1f} ({len(lags)} steps, {wall:.1f} s wall)')


if __name__ == '__main__':
    main()
