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
