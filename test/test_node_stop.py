"""SIGINT and SIGTERM as a stop request: raised while a node is built, a flag once it spins."""

import signal

import pytest

from cpg_walker.node_main import StopRequest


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

