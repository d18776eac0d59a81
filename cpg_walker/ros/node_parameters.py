"""Declare and read a node's parameters from cpg_walker.common.parameters specs (the rclpy part).

Parameters are declared with dynamic typing, so that a value of the wrong type reaches the
check (and its one-line message) instead of failing inside rclpy with a traceback.
"""

from __future__ import annotations

from typing import Iterable

from rcl_interfaces.msg import ParameterDescriptor

from cpg_walker.common.parameters import check_all, Param

__all__ = ['declare_checked']


def declare_checked(node, params: Iterable[Param]) -> dict:
    """Declare every parameter on node and return their checked values, by name.

    Raises:
        NodeParameterError: a value is not allowed (the message names it).
    """
    params = tuple(params)
    for p in params:
        node.declare_parameter(p.name, p.default, ParameterDescriptor(
            description=f'{p.description} ({p.allowed()})', read_only=p.read_only,
            dynamic_typing=True))
    return check_all(params, {p.name: node.get_parameter(p.name).value for p in params})
