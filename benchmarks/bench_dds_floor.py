"""Benchmark: the floor under a lockstep control period, a bare rclpy ping-pong over DDS.

Two processes and nothing else: one publishes N JointState messages (6 joints) per round on N
topics, the other answers each complete round with one JointState, as walker_sim and
cpg_controller exchange a period's state and command. Both use the events executor, as the
nodes do. Prints the round-trip time (median, p99) and the pinging process's CPU per round
trip, with rclpy message objects and with raw CDR bytes (what the nodes publish).

    python benchmarks/bench_dds_floor.py [--rounds 3000]

A lockstep system cannot step faster than this floor plus its own work per period: with
2 ms periods, a real-time factor of 5 needs a whole period's round trip in 400 us.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

JOINTS = ['left_hip', 'left_knee', 'left_ankle', 'right_hip', 'right_knee', 'right_ankle']


def run(role, n_topics, raw, rounds):
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    rclpy.init()
    node = rclpy.create_node(f'dds_floor_{role}')
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    msg = JointState(name=JOINTS, position=[0.1] * 6, velocity=[0.2] * 6, effort=[0.3] * 6)
    payload = bytes(serialize_message(msg)) if raw else msg
    executor = EventsExecutor()
    executor.add_node(node)
    if role == 'echo':
        answer = node.create_publisher(JointState, 'pong', qos)
        taken = [0]

        def on_ping(_):
            taken[0] += 1
            if taken[0] % n_topics == 0:
                answer.publish(payload)
        for i in range(n_topics):
            node.create_subscription(JointState, f'ping{i}', on_ping, qos, raw=raw)
        try:
            while rclpy.ok():
                executor.spin_once(timeout_sec=0.1)
        except BaseException:  # noqa: B902 - stopped by the pinging process
            pass
        return
    pubs = [node.create_publisher(JointState, f'ping{i}', qos) for i in range(n_topics)]
    trips, sent = [], [0.0]

    def send():
        sent[0] = time.perf_counter()
        for pub in pubs:
            pub.publish(payload)

    def on_pong(_):
        trips.append(time.perf_counter() - sent[0])
        if len(trips) < rounds:
            send()
    node.create_subscription(JointState, 'pong', on_pong, qos, raw=raw)
    deadline = time.monotonic() + 60.0
    while (any(p.get_subscription_count() == 0 for p in pubs)
           or node.count_publishers('pong') == 0) and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.1)
    time.sleep(1.0)   # discovery settles
    cpu0 = time.process_time()
    send()
    while len(trips) < rounds and time.monotonic() < deadline + 120.0:
        executor.spin_once(timeout_sec=0.5)
    cpu = (time.process_time() - cpu0) / max(len(trips), 1)
    steady = sorted(trips[rounds // 10:])
    print(f'{n_topics} message(s) out, 1 back, {"raw bytes      " if raw else "message objects"}'
          f': round trip median {statistics.median(steady) * 1e6:5.0f} us, '
          f'p99 {steady[int(0.99 * len(steady))] * 1e6:5.0f} us; '
          f'CPU of the pinging process {cpu * 1e6:4.0f} us per round trip')
    sys.stdout.flush()
    os._exit(0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--rounds', type=int, default=3000)
    ap.add_argument('--role', choices=('ping', 'echo'), help=argparse.SUPPRESS)
    ap.add_argument('--topics', type=int, default=1, help=argparse.SUPPRESS)
    ap.add_argument('--raw', action='store_true', help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.role:
        run(args.role, args.topics, args.raw, args.rounds)
        return
    from cpg_walker.bringup.processes import child_environment
    env = child_environment(os.environ, {
        'ROS_DOMAIN_ID': str(os.getpid() % 90 + 10), 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
        'ROS_LOG_DIR': tempfile.mkdtemp(prefix='bench_dds_floor_')})
    for topics, raw in ((1, False), (1, True), (3, False), (3, True)):
        extra = ['--topics', str(topics), '--rounds', str(args.rounds)] + (['--raw'] if raw
                                                                           else [])
        echo = subprocess.Popen([sys.executable, __file__, '--role', 'echo', *extra], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            subprocess.run([sys.executable, __file__, '--role', 'ping', *extra], env=env,
                           check=True, timeout=300)
        finally:
            echo.terminate()
            echo.wait(timeout=10)


if __name__ == '__main__':
    main()
