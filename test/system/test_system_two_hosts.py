"""walker_sim and cpg_controller on two hosts (network namespaces joined by a veth pair).

The walk over the veth link, with Fast DDS restricted to UDP (so no shared memory between the
two "hosts"), is the same lockstep walk as in one process: the same heel strikes to the
nanosecond.
"""

import os
import shutil
import subprocess
import sys
import time

import pytest
from rosbags.highlevel import AnyReader

from cpg_controller.params import load_cpg_params
from cpg_walker.loop.closed_loop import run
from walker_sim.params import load_walker_config

SIM_TIME_S = 3.0


def _ip(*args):
    return subprocess.run(['ip', *args], capture_output=True, text=True, timeout=10)


@pytest.fixture
def two_hosts():
    """Two network namespaces with 10.200.x.1 and .2/30 on a veth pair; always removed."""
    if shutil.which('ip') is None:
        pytest.skip('iproute2 (ip) is not installed on this machine')
    tag = f'{os.getpid() % 10000}'
    a, b = f'cwa{tag}', f'cwb{tag}'
    probe = _ip('netns', 'add', a)
    if probe.returncode != 0:
        pytest.skip(f'cannot create network namespaces here: {probe.stderr.strip()}')
    try:
        subnet = 200 + os.getpid() % 50
        steps = [('netns', 'add', b),
                 ('link', 'add', f'va{tag}', 'type', 'veth', 'peer', 'name', f'vb{tag}'),
                 ('link', 'set', f'va{tag}', 'netns', a),
                 ('link', 'set', f'vb{tag}', 'netns', b),
                 ('-n', a, 'addr', 'add', f'10.{subnet}.0.1/30', 'dev', f'va{tag}'),
                 ('-n', b, 'addr', 'add', f'10.{subnet}.0.2/30', 'dev', f'vb{tag}'),
                 ('-n', a, 'link', 'set', f'va{tag}', 'up'), ('-n', a, 'link', 'set', 'lo', 'up'),
                 ('-n', b, 'link', 'set', f'vb{tag}', 'up'), ('-n', b, 'link', 'set', 'lo', 'up')]
        for step in steps:
            done = _ip(*step)
            assert done.returncode == 0, (step, done.stderr)
        yield a, b, f'10.{subnet}.0.1', f'10.{subnet}.0.2'
    finally:
        _ip('netns', 'del', a)
        _ip('netns', 'del', b)


@pytest.mark.slow
def test_walker_and_controller_on_two_hosts_walk_as_in_one_process(two_hosts, start_process,
                                                                   ros_env, tmp_path):
    a, b, address_a, address_b = two_hosts
    env = dict(ros_env, ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET',
               FASTDDS_BUILTIN_TRANSPORTS='UDPv4')
    bag = tmp_path / 'bag'
    py = [sys.executable, '-m']

    def on(host, argv):
        return start_process(['ip', 'netns', 'exec', host, *argv], env=env)

    recorder = on(a, py + ['cpg_walker.nodes.bag_recorder_node', '--ros-args', '-p',
                           f'output:={bag}', '-p', 'topics:=[gait_events, joint_states]'])
    walker = on(a, py + ['cpg_walker.nodes.walker_sim_node', '--ros-args', '-p',
                         'params_file:=config/walker.yaml', '-p', f'max_sim_time:={SIM_TIME_S}'])
    walker.wait_for_output('waiting for the first', 120.0)
    time.sleep(2.0)   # the recorder finds walker_sim before the walk starts
    on(b, py + ['cpg_walker.nodes.cpg_controller_node', '--ros-args', '-p',
                'config:=config/cpg.yaml'])
    walker.popen.wait(timeout=240.0)
    assert walker.popen.returncode == 0, walker.output()
    time.sleep(1.0)
    recorder.stop()
    strikes, states = [], 0
    with AnyReader([bag]) as reader:
        for conn, stamp, raw in reader.messages():
            if conn.topic == '/joint_states':
                states += 1
                continue
            msg = reader.deserialize(raw, conn.msgtype)
            ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
            strikes += [(ns, s.hardware_id) for s in msg.status if s.name == 'heel_strike']
    params, sim = load_walker_config('config/walker.yaml')
    cpg = load_cpg_params('config/cpg.yaml')
    reference = run(SIM_TIME_S, walker_params=params, sim=sim, cpg_params=cpg,
                    drive=(cpg.drive.u_e_nominal, cpg.drive.u_s_nominal))
    expected = [(int(round(t * 1e9)), side) for t, kind, side in reference.events
                if kind == 'heel_strike']
    assert len(expected) >= 2
    assert strikes == expected   # to the nanosecond, across the veth link
    assert states >= SIM_TIME_S / sim.control_period   # every state crossed the link
