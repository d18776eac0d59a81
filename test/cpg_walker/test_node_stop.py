"""SIGINT and SIGTERM as a stop request: raised while a node is built, a flag once it spins."""

import signal
import subprocess
import sys
import textwrap
import time

import pytest

from cpg_walker.ros.node_main import StopRequest


def test_a_signal_while_the_node_is_built_abandons_the_start():
    stop = StopRequest()
    with pytest.raises(KeyboardInterrupt):
        stop(signal.SIGINT, None)
    assert stop.requested


def test_the_first_signal_while_spinning_only_asks_to_stop_and_a_second_raises():
    stop = StopRequest()
    stop.spinning = True
    stop(signal.SIGTERM, None)
    assert stop.requested
    with pytest.raises(KeyboardInterrupt):
        stop(signal.SIGINT, None)



def test_a_node_that_does_not_stop_in_time_prints_its_stacks_and_exits_1(ros_env):
    program = textwrap.dedent('''
        import os, signal, sys, time
        from rclpy.node import Node
        import cpg_walker.ros.node_main as node_main

        node_main.STOP.grace_s = 1.0

        class Stuck(Node):
            def __init__(self):
                super().__init__('stuck')
                self.create_timer(0.01, self.tick)

            def tick(self):
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(60.0)   # a callback that never returns

        sys.exit(node_main.run_node('stuck', Stuck, ()))
    ''')
    started = time.monotonic()
    result = subprocess.run([sys.executable, '-c', program], env=ros_env, capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 1
    assert time.monotonic() - started < 30.0
    assert 'did not stop within 1 s of the signal' in result.stderr
    assert 'in tick' in result.stderr   # the stuck callback's frame is in the dump


class _Writer:
    """A publisher whose readers acknowledge after `acked_after` wall s (never: None)."""

    def __init__(self, name, acked_after):
        self.topic_name, self.acked_after = name, acked_after
        self.started, self.calls, self.longest = time.monotonic(), 0, 0.0

    def wait_for_all_acked(self, timeout):
        self.calls += 1
        budget = timeout.nanoseconds * 1e-9
        self.longest = max(self.longest, budget)
        if self.acked_after is not None:
            left = self.acked_after - (time.monotonic() - self.started)
            if left <= budget:
                time.sleep(max(left, 0.0))
                return True
        time.sleep(budget)
        return False


def _outputs(writers):
    from types import SimpleNamespace
    event, odom, contact, joint, clock, left, right = writers
    return SimpleNamespace(event_pub=event, odom_pub=odom, contact_pub=contact,
                           joint_pub=joint, clock_pub=clock,
                           wrench_pubs={'left': left, 'right': right})


def test_walker_sim_waits_for_a_reader_seconds_behind_in_slices_and_names_the_late_ones():
    from cpg_walker.nodes.walker_outputs import ACK_SLICE_S, Outputs
    # A recorder 1.5 s behind on the joint states and one never acknowledging /clock.
    writers = [_Writer(f'/t{i}', 0.0) for i in range(7)]
    writers[3], writers[4] = _Writer('/joint_states', 1.5), _Writer('/clock', None)
    started = time.monotonic()
    late = Outputs.wait_acknowledged(_outputs(writers), 3.0)
    waited = time.monotonic() - started
    assert late == ['/clock']
    assert 2.9 <= waited < 3.0 + 2 * ACK_SLICE_S
    # The wait went in slices, so a signal's handler ran at least every ACK_SLICE_S; a
    # writer once acknowledged is not asked again.
    assert max(w.longest for w in writers) <= ACK_SLICE_S + 1e-9
    assert writers[4].calls >= 3.0 / (2 * ACK_SLICE_S) - 1
    assert writers[0].calls == 1 and writers[3].calls >= 1.5 / (2 * ACK_SLICE_S) - 1

    # Readers all up to date: no wait at all.
    started = time.monotonic()
    assert Outputs.wait_acknowledged(_outputs([_Writer(f'/t{i}', 0.0) for i in range(7)]),
                                     10.0) == []
    assert time.monotonic() - started < 0.1
