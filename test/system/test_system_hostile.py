"""Garbage on every topic the nodes subscribe to, while a walker walks in lockstep.

Two walkers run side by side: /ref undisturbed, /hostile fed garbage (single messages, then
a ~10 kHz burst for ~1 s) on joint_commands, joint_states, odom, foot_contacts, gait_events,
cpg/drive, gait/desired_speed and gait/desired_step_frequency. A gait_supervisor measures the
/hostile walker (its drive goes to /sup/cpg/drive, so that the two walks may be compared).
"""

import math
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
import pytest
from sensor_msgs.msg import JointState
from rclpy.serialization import serialize_message
from std_msgs.msg import Float64

from system_harness import node_argv, Observer, SUPERVISOR_CONFIG, wait_ended

SIM_TIME_S = 3.0
BURST_RATE_HZ = 10_000.0
BURST_S = 1.0
#: Wall s walker_sim waits for a command. The burst takes the controller, sharing two cores
#: with five other processes, up to ~3 s behind; the default 1 s would hold commands.
LOCKSTEP_TIMEOUT_S = 10.0
JOINTS = ['left_hip', 'left_knee', 'left_ankle', 'right_hip', 'right_knee', 'right_ankle']
CONTACTS = ['left_heel', 'left_toe', 'right_heel', 'right_toe']
NAN, INF = math.nan, math.inf
#: Stamp (sim s) of malformed messages: ahead of the walker during the burst (which starts at
#: 0.5 s) by less than a second, so that they are refused for their content, not their stamp.
AHEAD_S = 1.200001


def stamp(seconds):
    ns = int(round(seconds * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def joint_state(names, position=(), velocity=(), effort=(), seconds=AHEAD_S):
    msg = JointState(name=list(names), position=list(position), velocity=list(velocity),
                     effort=list(effort))
    msg.header.stamp = stamp(seconds)
    return msg


def odometry(x=0.0, qz=0.0, qw=1.0, rate=0.0, seconds=AHEAD_S):
    msg = Odometry()
    msg.header.stamp = stamp(seconds)
    msg.pose.pose.position.x, msg.twist.twist.angular.z = x, rate
    msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = qz, qw
    return msg


def event(kind, side, seconds=AHEAD_S, values=()):
    msg = DiagnosticArray()
    msg.header.stamp = stamp(seconds)
    msg.status = [DiagnosticStatus(name=kind, hardware_id=side, values=[
        KeyValue(key=k, value=v) for k, v in values])]
    return msg


def garbage():
    """(topic, message type, messages) of everything that must be refused."""
    six = [0.1] * 6
    states = [joint_state([], seconds=0.0), joint_state(JOINTS, [NAN] + six[1:], six),
              joint_state(JOINTS, six, [INF] * 6), joint_state(JOINTS[:5], six[:5], six[:5]),
              joint_state(['a', 'b', 'c', 'd', 'e', 'f'], six, six),
              joint_state(JOINTS, [1e300] * 6, [1e300] * 6, seconds=0.0),
              joint_state(JOINTS, six, six, seconds=1e6)]
    commands = [joint_state([], seconds=0.0), joint_state(JOINTS, [NAN] * 6, effort=six),
                joint_state(JOINTS, six, effort=[-INF] * 6),
                joint_state(JOINTS, six, effort=[-1.0] * 6),
                joint_state(JOINTS[:5], six[:5], effort=six[:5]),
                joint_state(JOINTS, [1e300] * 6, effort=[1e300] * 6, seconds=1e6)]
    contacts = [joint_state([], seconds=0.0), joint_state(CONTACTS, [NAN] * 4, effort=[1.0] * 4),
                joint_state(CONTACTS[:3], [1.0] * 3, effort=[1.0] * 3),
                joint_state(CONTACTS, [1.0] * 4, effort=[INF] * 4),
                joint_state(CONTACTS, [1.0] * 4, effort=[1e300] * 4, seconds=0.0)]
    drives = [joint_state([], seconds=0.0), joint_state(['u_e', 'u_s'], [NAN, 1.0]),
              joint_state(['u_e', 'u_s'], [0.5, -1.0]), joint_state(['u_e', 'u_s'], [1e300, 1.0]),
              joint_state(['u_e'], [0.6]), joint_state(['u_e', 'speed'], [0.5, 1.0])]
    odoms = [odometry(seconds=0.0), odometry(x=NAN), odometry(qz=INF), odometry(x=1e300),
             odometry(qw=0.0), odometry(seconds=1e6)]
    events = [DiagnosticArray(), event('heel_strike', 'middle'),
              event('heel_strike', 'left', values=[('time', 'nan')]),
              event('heel_strike', 'right', seconds=1e6), event('fall', 'left', seconds=1e6),
              event('reset', ''), event('reset', 'left', seconds=1e6)]
    speeds = [Float64(data=v) for v in (NAN, INF, -INF, -1.0, 1e300)]
    frequencies = [Float64(data=v) for v in (NAN, -2.0, 0.0, 1e300)]
    return [('joint_states', JointState, states), ('joint_commands', JointState, commands),
            ('foot_contacts', JointState, contacts), ('cpg/drive', JointState, drives),
            ('odom', Odometry, odoms), ('gait_events', DiagnosticArray, events),
            ('gait/desired_speed', Float64, speeds),
            ('gait/desired_step_frequency', Float64, frequencies)]


def send_burst(pairs, rate_hz, duration_s):
    """Publish the pairs round robin at rate_hz for duration_s; returns (count, seconds)."""
    start, count = time.perf_counter(), 0
    while True:
        elapsed = time.perf_counter() - start
        if elapsed >= duration_s:
            return count, elapsed
        due = int(elapsed * rate_hz) + 1
        while count < due:
            publisher, msg = pairs[count % len(pairs)]
            publisher.publish(msg)
            count += 1
        time.sleep(0.0005)


def diag_int(observer, name, key):
    return int(observer.latest_diagnostics(name).get(key, '-1'))


@pytest.fixture
def hostile_run(start_process, ros_env):
    """Both walkers to SIM_TIME_S, the garbage sent at 0.5 s of /hostile sim time."""
    ref, hostile = Observer('/ref', 'ref_observer'), Observer('/hostile', 'hostile_observer')
    sup = Observer('/sup', 'sup_observer')
    processes = {}
    for ns in ('/ref', '/hostile'):
        processes[ns + '/walker_sim'] = start_process(node_argv(
            'walker_sim', ns, params=[('max_sim_time', SIM_TIME_S),
                                      ('lockstep_timeout', LOCKSTEP_TIMEOUT_S)]))
    processes['supervisor'] = start_process(node_argv(
        'gait_supervisor', '/hostile', params=[('config', SUPERVISOR_CONFIG)]) + [
        '-r', '/clock:=clock', '-r', 'cpg/drive:=/sup/cpg/drive', '-r',
        'diagnostics:=/sup/diagnostics', '-r', 'gait/step_metrics:=/sup/step_metrics'])
    publishers = [(hostile.publisher(kind, topic, 1000), messages)
                  for topic, kind, messages in garbage()]
    # Each walker repeats a start event while it waits for its controller: once an observer
    # has one, it is subscribed to that walker's gait events and misses no heel strike.
    for observer in (ref, hostile):
        observer.wait_for(lambda o=observer: any(e[1] == 'start' for e in o.events), 120.0,
                          'the walker waiting for its controller')
    for ns in ('/ref', '/hostile'):
        processes[ns + '/cpg_controller'] = start_process(node_argv('cpg_controller', ns))
    try:
        hostile.wait_for(lambda: all(p.get_subscription_count() > 0 for p, _ in publishers),
                         30.0, 'every subscription of the nodes')
        hostile.wait_for_sim_time(0.5, 60.0)
        singles = [(p, m) for p, messages in publishers for m in messages]
        for publisher, msg in singles:
            publisher.publish(msg)
        before = (hostile.last_sim_ns, time.monotonic())
        # Serialized once: the burst publishes bytes, fast enough for 10 kHz from Python.
        sent = send_burst([(p, serialize_message(m)) for p, m in singles], BURST_RATE_HZ,
                          BURST_S)
        after = (hostile.last_sim_ns, time.monotonic())
        for observer in (ref, hostile):
            observer.wait_for_sim_time(SIM_TIME_S, 120.0)
        wait_ended([processes['/ref/walker_sim'], processes['/hostile/walker_sim']])
        time.sleep(1.2)   # one more diagnostics period
        yield {'ref': ref, 'hostile': hostile, 'sup': sup, 'processes': processes,
               'sent': sent, 'singles': len(singles), 'during': (before, after)}
    finally:
        for observer in (ref, hostile, sup):
            observer.close()


@pytest.mark.slow
def test_garbage_on_every_topic_is_refused_counted_and_changes_nothing(hostile_run):
    ref, hostile, sup = hostile_run['ref'], hostile_run['hostile'], hostile_run['sup']
    count, seconds = hostile_run['sent']
    # ~10 kHz asked; the test process shares two loaded cores, so at least half of it.
    assert count / seconds > 0.5 * BURST_RATE_HZ and seconds >= BURST_S
    reference = ref.strikes_until(SIM_TIME_S)   # 0.85, 1.69 and 2.53 s in one process
    assert len(reference) >= 3, (
        [(e[0], e[1]) for e in ref.events if e[1] not in ('start', 'slip')][:30],
        ref.latest_diagnostics('cpg_controller'), ref.latest_diagnostics('walker_sim'))
    # The same heel strikes (sides, and times to 0.1 ms), and the walker stepped through the
    # burst. Mostly they agree to the nanosecond; in about one run in six on two loaded
    # cores the first strike in the burst moved by 0.44 us (cause not found, docs/system.md).
    strikes = hostile.strikes_until(SIM_TIME_S)
    # A strike missing here was once the observer's, not the walker's: its queue overflowed
    # with the burst's garbage events. The message says how many of those it received.
    garbage_events = sum(1 for e in hostile.events if e[1] != 'start' and 'step' not in e[3])
    assert [side for _, side in strikes] == [side for _, side in reference], (
        strikes, reference, f'{garbage_events} garbage events received')
    assert max(abs(a - b) for (a, _), (b, _) in zip(strikes, reference)) <= 100_000   # ns
    (sim0, wall0), (sim1, wall1) = hostile_run['during']
    # On two shared cores the controller falls behind in the burst (measured: 4 ms of sim
    # time in its 1 s, against ~1 s undisturbed), but the lockstep never stopped.
    assert sim1 > sim0, 'lockstep stopped in the burst'
    walker_events = {kind for _, kind, _, values in hostile.events if 'step' in values}
    assert not walker_events & {'fall', 'command_timeout', 'reset'}
    walker = hostile.latest_diagnostics('walker_sim')
    assert walker['lockstep_timeouts'] == '0' and walker['falls'] == '0'
    # Every node counted what it refused (diagnostics), and the undisturbed one nothing.
    # walker_sim steps only on its paired controller: every command of the test's publisher
    # is refused as another publisher's, before its content is looked at.
    assert int(walker['commands_foreign']) >= 6 and walker['command_publishers'] == '2'
    assert diag_int(ref, 'walker_sim', 'commands_rejected') == 0
    assert diag_int(ref, 'walker_sim', 'commands_foreign') == 0
    cpg, cpg_ref = (o.latest_diagnostics('cpg_controller') for o in (hostile, ref))
    assert int(cpg['rejected_drive']) >= 6 and int(cpg['rejected_input']) >= 20
    assert cpg_ref['rejected_drive'] == '0' and cpg_ref['rejected_input'] == '0'
    assert (cpg['u_e'], cpg['u_s']) == (cpg_ref['u_e'], cpg_ref['u_s'])   # drive kept
    assert cpg['steps'] == cpg_ref['steps']
    supervisor = sup.latest_diagnostics('gait_supervisor')
    assert int(supervisor['rejected_targets']) >= 9
    assert int(supervisor['rejected_inputs']) >= 10
    assert supervisor['falls'] == '0'
    assert len(sup.diagnostics['gait_supervisor']) >= 3   # 1 Hz through the burst
    # And each logged a clear error.
    logs = {name: p.output() for name, p in hostile_run['processes'].items()}
    assert 'joint_commands from a second publisher' in logs['/hostile/walker_sim']
    assert 'joint_commands from a second publisher' not in logs['/ref/walker_sim']
    for text in ('cpg/drive rejected', 'joint_states ignored', 'odom ignored',
                 'foot_contacts ignored', 'gait_events entry ignored'):
        assert text in logs['/hostile/cpg_controller'], text
    for text in ('rejected: allowed', 'stamped', 'ignored'):
        assert text in logs['supervisor'], text
