"""The shared `main` of the project's nodes: start, spin, stop cleanly, exit 1 on bad setup."""

from __future__ import annotations

import faulthandler
import gc
import os
import signal
import sys
import threading
from typing import Callable

import rclpy
import rclpy.executors
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions


class StopRequest:
    """SIGINT and SIGTERM as a request to stop, honoured between callbacks.

    rclpy's own handler shuts the context down at once, so that a callback running at that
    moment (a 500 Hz publish) fails with "publisher's context is invalid". Instead: while a
    node is being built, a signal raises KeyboardInterrupt (the start is abandoned); once it
    spins, the first signal only sets `requested`, the spin loop ends after the callback it
    is in, and the node is destroyed before the context; a second signal raises. A stop
    that takes longer than grace_s prints every thread's stack and ends the process with
    exit code 1, so that Ctrl-C always ends a node and a hang says where it was.
    """

    def __init__(self, grace_s: float | None = None) -> None:
        """grace_s: wall s a stop may take before the process is ended; None: no limit."""
        self.requested = False
        self.spinning = False
        self.grace_s = grace_s

    def __call__(self, signum, frame) -> None:
        first = not self.requested
        self.requested = True
        if first and self.spinning and self.grace_s is not None:
            watchdog = threading.Timer(self.grace_s, _stop_overdue, args=(self.grace_s,))
            watchdog.daemon = True
            watchdog.start()
        if not self.spinning or not first:
            raise KeyboardInterrupt


#: Wall s a node may take to stop after SIGINT/SIGTERM (the recorder's drain included).
STOP_GRACE_S = 15.0
STOP = StopRequest(STOP_GRACE_S)


def _stop_overdue(grace_s: float) -> None:
    sys.stderr.write(f'[ERROR] node did not stop within {grace_s:g} s of the signal; '
                     'the stacks of its threads follow\n')
    faulthandler.dump_traceback(file=sys.stderr, all_threads=True)
    sys.stderr.flush()
    os._exit(1)




def init(args=None) -> None:
    """rclpy.init with this module's SIGINT/SIGTERM handling (StopRequest) instead of rclpy's."""
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, STOP)


def spinning() -> None:
    """Mark the node as built: from now on a signal ends the spin loop between callbacks."""
    STOP.spinning = True


def running() -> bool:
    """Whether a spin loop should go on: the context is valid and no stop was requested."""
    return rclpy.ok() and not STOP.requested


class ClockJumps:
    """Logs (at most once a second) and counts jumps of a node's sim clock (/clock): any
    jump back, and forward jumps larger than min_forward_s.

    A use_sim_time node follows the one /clock publisher, walker_sim; a jump back means a
    restarted walker or a stray publisher, a large one ahead a stray publisher. What the
    node does with its time is its own; this makes the jump visible (log, diagnostics).

    Attributes:
        count: jumps seen so far.
    """

    def __init__(self, node: Node, consequence: str, min_forward_s: float = 1.0) -> None:
        """Watch node's clock; consequence is the log's second half (what the jump does)."""
        from rclpy.clock import JumpThreshold
        from rclpy.duration import Duration
        self.count = 0
        self._node, self._consequence = node, consequence
        self._handle = node.get_clock().create_jump_callback(
            JumpThreshold(min_forward=Duration(nanoseconds=int(min_forward_s * 1e9)),
                          min_backward=Duration(nanoseconds=-1), on_clock_change=False),
            post_callback=self._on_jump)

    def _on_jump(self, jump) -> None:
        before = self._node.get_clock().now().nanoseconds - jump.delta.nanoseconds
        if before == 0:
            return   # the first /clock message: sim time was not set yet
        self.count += 1
        self._node.get_logger().warning(
            f'the sim clock (/clock) jumped by {jump.delta.nanoseconds * 1e-9:+.6f} s; '
            f'{self._consequence}', throttle_duration_sec=1.0)


def make_executor(kind: str = 'events'):
    """The executor that spins a node: 'events' (rclpy's C++ event queue, a fraction of the
    Python wait-set loop's cost per callback; the classic one where it is missing) or
    'single_threaded' (the classic Python wait-set loop)."""
    if kind == 'events':
        try:
            from rclpy.experimental import EventsExecutor
            return EventsExecutor()
        except ImportError:
            pass
    return rclpy.executors.SingleThreadedExecutor()


def spin_events(node: Node, until=None) -> None:
    """Spin one node on the events executor until shutdown, or until the future `until`
    is done."""
    executor = make_executor('events')
    executor.add_node(node)
    try:
        while running() and not (until is not None and until.done()):
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.shutdown()


def run_node(name: str, factory: Callable[[], Node], startup_errors: tuple,
             spin: Callable[[Node], None] = spin_events, args=None) -> int:
    """Run one node as the ROS 2 Jazzy examples do.

    Args:
        name: the node's name, for the log line of a failed start.
        factory: builds the node (after rclpy.init).
        startup_errors: exception types that mean a bad parameter or configuration: logged
            as fatal, exit code 1.
        spin: how to run the node once built (until running() turns false).
        args: command-line arguments for rclpy.init.

    Returns:
        The exit code: 0 after SIGINT/SIGTERM or a normal end, 1 when the node could not start.
    """
    init(args=args)
    try:
        node = factory()
    except startup_errors as err:
        rclpy.logging.get_logger(name).fatal(f'cannot start: {err}')
        rclpy.try_shutdown()
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        rclpy.try_shutdown()
        return 0
    # Everything built so far (modules, compiled kernels, the node) lives as long as the
    # process: keep it out of the garbage collector's scans, whose full passes over it
    # otherwise stall a 500 Hz node for tens of milliseconds now and then.
    spinning()
    gc.collect()
    gc.freeze()
    try:
        spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def log_at(node: Node, level: str, text: str) -> None:
    """Log text at level ('error', 'warning' or 'info') with the node's logger, one call site
    per severity (rclpy refuses a call site whose severity changes between calls)."""
    logger = node.get_logger()
    if level == 'error':
        logger.error(text)
    elif level == 'warning':
        logger.warning(text)
    else:
        logger.info(text)
