"""The shared `main` of the project's nodes: start, spin, stop cleanly, exit 1 on bad setup."""

from __future__ import annotations

from typing import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node


def run_node(name: str, factory: Callable[[], Node], startup_errors: tuple,
             spin: Callable[[Node], None] = rclpy.spin, args=None) -> int:
    """Run one node as the ROS 2 Jazzy examples do.

    Args:
        name: the node's name, for the log line of a failed start.
        factory: builds the node (after rclpy.init).
        startup_errors: exception types that mean a bad parameter or configuration: logged
            as fatal, exit code 1.
        spin: how to run the node once built (rclpy.spin by default).
        args: command-line arguments for rclpy.init.

    Returns:
        The exit code: 0 after SIGINT/SIGTERM or a normal end, 1 when the node could not start.
    """
    rclpy.init(args=args)
    try:
        node = factory()
    except startup_errors as err:
        rclpy.logging.get_logger(name).fatal(f'cannot start: {err}')
        rclpy.try_shutdown()
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        rclpy.try_shutdown()
        return 0
    try:
        spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
