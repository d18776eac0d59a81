"""The nodes' ROS parameters: what each may hold, checked in one place (pure, no rclpy).

Every node declares its parameters from a tuple of Param (cpg_walker.ros.node_parameters does
the rclpy part) and reads them through check_all, so that a bad value stops the node at
start with one line naming the parameter, the value and what is allowed, and exit status 1.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Iterable, Mapping

from cpg_walker.common.errors import NodeParameterError

__all__ = ['NodeParameterError', 'Param', 'check_all']

KINDS = ('float', 'int', 'bool', 'str', 'str_list')


@dataclasses.dataclass(frozen=True)
class Param:
    """One node parameter and its allowed values.

    Attributes:
        name: the parameter's name.
        default: its value when not set (of the kind below).
        description: for `ros2 param describe`, with the unit.
        kind: 'float' (an int is taken as the same number), 'int', 'bool', 'str' or
            'str_list'.
        low, high: inclusive bounds of a number (None: unbounded); numbers are finite
            unless inf_ok.
        above: exclusive lower bound instead of low (a number that must be > above).
        choices: the allowed strings of a 'str'.
        nonempty: a 'str' must not be empty; the items of a 'str_list' must not be.
        unit: appended to numbers in messages ('s', ...).
        inf_ok: +inf is allowed (as 'no limit').
        read_only: whether it may change while the node runs.
    """

    name: str
    default: Any
    description: str
    kind: str = 'float'
    low: float | None = None
    high: float | None = None
    above: float | None = None
    choices: tuple[str, ...] | None = None
    nonempty: bool = False
    unit: str = ''
    inf_ok: bool = False
    read_only: bool = True

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f'Param {self.name}: kind {self.kind!r} is not one of {KINDS}')

    def allowed(self) -> str:
        """What the parameter may hold, for messages."""
        unit = f' {self.unit}' if self.unit else ''
        if self.kind in ('float', 'int'):
            number = 'an integer' if self.kind == 'int' else 'a number'
            low = f'> {self.above}' if self.above is not None else (
                f'>= {self.low}' if self.low is not None else '')
            high = f'<= {self.high}' if self.high is not None else ''
            bounds = ' and '.join(b for b in (low, high) if b)
            text = f'{number} {bounds}{unit}' if bounds else f'a finite {number[2:]}'
            return text + (' or .inf' if self.inf_ok else '')
        if self.kind == 'bool':
            return 'true or false'
        if self.kind == 'str':
            if self.choices:
                return 'one of ' + ', '.join(repr(c) for c in self.choices)
            return 'a non-empty string' if self.nonempty else 'a string'
        return ('a list of non-empty strings' if self.nonempty else 'a list of strings')

    def check(self, value: Any) -> Any:
        """The value, checked (a 'float' given as an int becomes a float).

        Raises:
            NodeParameterError: one line: the parameter, the value and what is allowed.
        """
        ok, value = self._checked(value)
        if not ok:
            raise NodeParameterError(f'parameter {self.name} = {value!r} is not allowed: it '
                                     f'must be {self.allowed()}')
        return value

    def _checked(self, value: Any) -> tuple[bool, Any]:
        if self.kind == 'bool':
            return isinstance(value, bool), value
        if self.kind == 'str':
            if not isinstance(value, str):
                return False, value
            if self.choices is not None:
                return value in self.choices, value
            return bool(value) or not self.nonempty, value
        if self.kind == 'str_list':
            if not isinstance(value, (list, tuple)) or not all(
                    isinstance(item, str) for item in value):
                return False, value
            return all(item for item in value) or not self.nonempty, list(value)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return False, value
        if self.kind == 'int':
            if isinstance(value, float):
                return False, value
        else:
            value = float(value)
        if self.inf_ok and value == math.inf:
            return True, value
        if isinstance(value, float) and not math.isfinite(value):
            return False, value
        if self.above is not None and not value > self.above:
            return False, value
        if self.low is not None and value < self.low:
            return False, value
        if self.high is not None and value > self.high:
            return False, value
        return True, value


def check_all(params: Iterable[Param], values: Mapping[str, Any]) -> dict[str, Any]:
    """Every parameter's value checked, by name (the first bad one raises).

    Raises:
        NodeParameterError: naming the parameter, its value and what is allowed.
    """
    return {p.name: p.check(values[p.name]) for p in params}
