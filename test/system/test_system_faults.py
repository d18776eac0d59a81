"""Faults: cpg_controller and gait_supervisor killed (SIGKILL) mid-walk and restarted, all
recorded by bag_recorder; the bag holds the gap as an event and never a non-finite number."""

import math
import os
import re
import signal
import time

import pytest
from rosbags.highlevel import AnyReader

from system_harness import node_argv, Observer, SUPERVISOR_CONFIG

MAX_SIM_S = 4.0
LOCKSTEP_TIMEOUT_S = 0.5   # above the controller's wait for a drive after a heel strike
DRIVE_WAIT = [('drive_wait', 0.3),   # below LOCKSTEP_TIMEOUT_S (the harness sets 0.8 s)
              ('start_timeout', 1.0)]   # the restarted one joins soon (the harness sets 5 s)
FLOAT_FIELDS = {
    'sensor_msgs/msg/JointState': lambda m: [*m.position, *m.velocity, *m.effort],
    'nav_msgs/msg/Odometry': lambda m: [m.pose.pose.position.x, m.pose.pose.position.y,
                                        m.pose.pose.orientation.z, m.pose.pose.orientation.w,
                                        m.twist.twist.linear.x, m.twist.twist.angular.z],
    'geometry_msgs/msg/WrenchStamped': lambda m: [m.wrench.force.x, m.wrench.force.y,
                                                  m.wrench.torque.z],
}


def bag_contents(path):
    """(gait event kinds with their times, topics holding non-finite numbers, counts,
    stamps ns of the joint_commands)."""
    events, bad, counts, commands = [], set(), {}, []
    with AnyReader([path]) as reader:
        for connection, _, raw in reader.messages():
            counts[connection.topic] = counts.get(connection.topic, 0) + 1
            if connection.topic.endswith('joint_commands'):
                header = reader.deserialize(raw, connection.msgtype).header
                commands.append(header.stamp.sec * 1_000_000_000 + header.stamp.nanosec)
            fields = FLOAT_FIELDS.get(connection.msgtype)
            if fields is None and not connection.topic.endswith('gait_events'):
                continue
            msg = reader.deserialize(raw, connection.msgtype)
            if connection.topic.endswith('gait_events'):
                events += [(s.name, msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)
                           for s in msg.status]
            elif not all(math.isfinite(v) for v in fields(msg)):
                bad.add(connection.topic)
    return events, bad, counts, commands


def kill(process):
    os.killpg(process.pgid, signal.SIGKILL)
    process.popen.wait(timeout=5.0)


@pytest.mark.slow
def test_killed_nodes_restart_and_the_walk_resynchronises(start_process, ros_env, tmp_path):
    observer = Observer()
    bag = tmp_path / 'bag'
    recorder = start_process(node_argv('bag_recorder', params=[('output', bag)]))
    supervisor = start_process(node_argv('gait_supervisor',
                                         params=[('config', SUPERVISOR_CONFIG)]))
    walker = start_process(node_argv('walker_sim', params=[
        ('max_sim_time', MAX_SIM_S), ('lockstep_timeout', LOCKSTEP_TIMEOUT_S),
        ('on_fall', 'stop')]))
    recorder.wait_for_output('recording', 30.0)
    supervisor.wait_for_output('nominal drive', 30.0)
    walker.wait_for_output('waiting for the first', 30.0)
    time.sleep(1.0)
    controller = start_process(node_argv('cpg_controller', params=DRIVE_WAIT))
    try:
        observer.wait_for_sim_time(1.0, 60.0)
        kill(controller)
        # Let the observer take the states already in flight (on a loaded machine it lags the
        # walker by a few periods); walker_sim publishes no new one before its first timeout.
        time.sleep(0.4 * LOCKSTEP_TIMEOUT_S)
        killed_at, killed_wall = observer.last_sim_ns, time.monotonic()
        time.sleep(4 * LOCKSTEP_TIMEOUT_S)
        # walker_sim waited, then held the last command once per timeout and warned (its
        # diagnostics come at 1 Hz, so the count may need another period to show).
        observer.wait_for(lambda: int(observer.latest_diagnostics('walker_sim').get(
            'lockstep_timeouts', '0')) >= 2, 5.0, 'two lockstep timeouts in the diagnostics')
        gap_s = time.monotonic() - killed_wall
        assert observer.last_sim_ns - killed_at <= 8 * 2_000_000 * gap_s / LOCKSTEP_TIMEOUT_S
        assert 'holding the last command' in walker.output()
        restarted = start_process(node_argv('cpg_controller', params=DRIVE_WAIT))
        match = restarted.wait_for_output(r'joining the walk at [0-9.]+ s, stance leg (\w+)',
                                          30.0)
        assert match.group(1) in ('left', 'right')
        # The stance leg from the rigid knee walker_sim publishes; around a heel strike no
        # single knee is rigid (seen: joining at 1.738 s) and the controller says it guessed.
        assert re.search(r'stance leg \w+ \((rigid knee|default)\)', restarted.output())
        resumed = observer.last_sim_ns
        before = observer.latest_diagnostics('walker_sim')
        timeouts, commands = int(before['lockstep_timeouts']), int(before['commands_received'])
        # The walk goes on with the new controller: 0.2 s of it, or a fall (the restarted
        # controller starts its oscillators afresh mid-step, and the walker may not survive it:
        # seen once, 0.12 s after joining).
        observer.wait_for(lambda: observer.last_sim_ns > resumed + 200_000_000 or any(
            kind == 'fall' for _, kind, _, _ in observer.events), 30.0,
            'the walk after the restart')
        kill(supervisor)
        supervisor = start_process(node_argv('gait_supervisor',
                                             params=[('config', SUPERVISOR_CONFIG)]))
        supervisor.wait_for_output('nominal drive', 30.0)
        # The restarted supervisor publishes its drive again (latched: late joiners get it).
        observer.wait_for(lambda: len(observer.drives) >= 2, 10.0, 'the new drive')
        # The end: max_sim_time (walker_sim exits) or a fall (it stops stepping).
        observer.wait_for(lambda: walker.popen.poll() is not None or any(
            kind == 'fall' for _, kind, _, _ in observer.events), 60.0, 'the walk to end')
        time.sleep(1.5)   # the fall's diagnostics
        # Lockstep again after the restart: at most a few more timeouts (its start).
        final = observer.latest_diagnostics('walker_sim')
        assert int(final['lockstep_timeouts']) <= timeouts + 10
        early_fall = any(kind == 'fall' and t < resumed + 200_000_000
                         for t, kind, _, _ in observer.events)
        # Lockstep with the new controller: a command for every state it walked (at least
        # 0.2 s of them, or, after an early fall, a few).
        after_restart = int(final['commands_received']) - commands
        assert after_restart >= (10 if early_fall else 100), (before, final)
    finally:
        observer.close()
    kinds = [kind for _, kind, _, _ in observer.events]
    fell = 'fall' in kinds
    recorder.stop()
    events, bad, counts, command_stamps = bag_contents(bag)
    assert not bad, f'non-finite numbers on {bad}'
    assert not observer.non_finite
    names = [name for name, _ in events]
    assert names.count('command_timeout') == 1   # one gap in the commands: one event
    gap = [t for name, t in events if name == 'command_timeout'][0]
    assert abs(gap - killed_at * 1e-9) < 0.01
    assert ('fall' in names) == fell   # a fall, if any, is in the bag
    # The recorder subscribes volatile: it has what was published once it had matched each
    # publisher (a controller that starts fast may send its first commands before that).
    # From the first command of the restarted controller it holds, every one: a command for
    # each 2 ms state up to the last (the states of the gap have none), and the drives.
    assert counts['/cpg/drive'] >= 1
    stamps = sorted(set(command_stamps))
    restart = next(i for i in range(1, len(stamps))
                   if stamps[i] > killed_at and stamps[i] - stamps[i - 1] > 3_000_000)
    tail = stamps[restart:]
    # No command missing after that (the last state may be a fall's, inside its period).
    assert max(b - a for a, b in zip(tail, tail[1:])) <= 2_000_001
    # Most of the walk after the restart (the recorder matches the new controller within
    # a fraction of a second; after a fall within 1 s of sim time of the restart there is
    # too little walk to tell: seen, a fall 0.62 s after it on a loaded machine, with the
    # recorder holding the last 5 commands).
    short_walk = any(kind == 'fall' and t < resumed + 1_000_000_000
                     for t, kind, _, _ in observer.events)
    assert short_walk or len(tail) >= 0.5 * (tail[-1] - resumed) / 2e6, (len(tail), resumed,
                                                                         tail[-1])
