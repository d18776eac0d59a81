"""Sweep tasks: what a point is, its stable key, and running one point safely."""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
import math
import time
from typing import Any, Mapping

import numpy as np

from cpg_walker.common.errors import CpgWalkerError

__all__ = ['SweepError', 'Task', 'canonical', 'execute', 'point_key', 'resolve']

#: Hex digits of a point's key (64 bits of SHA-256: collisions need ~4e9 points).
KEY_DIGITS = 16


class SweepError(CpgWalkerError):
    """A sweep cannot run as asked (bad grid, bad store, unreachable scheduler)."""


def canonical(value: Any) -> Any:
    """A JSON-able form of a task input that is the same for equal inputs.

    Floats are written with repr (exact round trip); frozen dataclasses (the parameter sets)
    become their type name and fields; tuples and arrays become lists; mapping keys are
    sorted by json.dumps.

    Raises:
        SweepError: a value of a type with no stable form (e.g. an arbitrary object).
    """
    if isinstance(value, bool) or value is None or isinstance(value, (int, str)):
        return value
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return repr(value) if not math.isfinite(value) else value
    if isinstance(value, np.integer):
        return int(value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {'__type__': f'{type(value).__module__}.{type(value).__qualname__}', **fields}
    if isinstance(value, Mapping):
        return {str(k): canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [canonical(v) for v in value]
    raise SweepError(f'task input of type {type(value).__name__} has no stable form')


def point_key(function: str, inputs: Mapping[str, Any]) -> str:
    """Stable hash (hex) of a task's function name and inputs, the same on every machine."""
    text = json.dumps({'function': function, 'inputs': canonical(inputs)}, sort_keys=True,
                      separators=(',', ':'))
    return hashlib.sha256(text.encode()).hexdigest()[:KEY_DIGITS]


@dataclasses.dataclass(frozen=True)
class Task:
    """One point of a sweep.

    Attributes:
        function: 'module:name' of a pure function returning a dict of scalars.
        inputs: its keyword arguments (scalars, tuples, frozen parameter dataclasses).
        key: stable hash of function and inputs (computed).
    """

    function: str
    inputs: Mapping[str, Any]
    key: str = dataclasses.field(init=False)

    def __post_init__(self) -> None:
        if ':' not in self.function:
            raise SweepError(f"task function {self.function!r} is not 'module:name'")
        object.__setattr__(self, 'key', point_key(self.function, self.inputs))

    def scalar_inputs(self) -> dict:
        """The inputs that fit in a CSV cell (numbers, strings, booleans)."""
        return {k: v for k, v in self.inputs.items()
                if isinstance(v, (bool, int, float, str, np.floating, np.integer))}


def resolve(function: str):
    """The callable named 'module:name'.

    Raises:
        SweepError: the module or the name does not exist.
    """
    module, _, name = function.partition(':')
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as err:
        raise SweepError(f'cannot find task function {function!r}: {err}') from None


def execute(task: Task) -> dict:
    """Run one point; never raises for an error of the point itself.

    Returns:
        dict: 'key', the scalar inputs, the function's record, 'error' ('' or
        'ExceptionType: message') and 'wall_s' (s of wall time on the worker).
    """
    start = time.perf_counter()
    record = {'key': task.key, **task.scalar_inputs()}
    try:
        out = resolve(task.function)(**task.inputs)
        if not isinstance(out, Mapping):
            raise SweepError(f'{task.function} returned {type(out).__name__}, not a dict')
        record.update(out)
        record['error'] = ''
    except Exception as err:  # noqa: BLE001 - a failed point is data, recorded with its error
        record['error'] = f'{type(err).__name__}: {err}'
    record['wall_s'] = time.perf_counter() - start
    return record
