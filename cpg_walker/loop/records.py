"""What a closed-loop run carries and gives: the loop's state between periods (LoopState,
rebased), a run's record (RunResult, steady_metrics) and the stamp conversions the nodes use.

cpg_walker.loop.closed_loop re-exports every name here.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Optional

import numpy as np

from cpg_controller.network import CpgState
from walker_sim.params import WalkerParams
from walker_sim.simulator import JointCommands, WalkerState

__all__ = ['LoopState', 'NS', 'RunResult', 'rebased', 'result_of', 'stamp_ns', 'stamp_seconds',
           'steady_metrics']

NS = 1_000_000_000


def stamp_ns(t: float) -> int:
    """Integer nanoseconds of a sim time (s), rounded as walker_sim stamps its messages."""
    return int(round(t * 1e9))


def stamp_seconds(ns: int) -> float:
    """Float seconds of a stamp, as the supervisor converts builtin_interfaces/Time."""
    return ns // NS + (ns % NS) * 1e-9


@dataclasses.dataclass(frozen=True)
class LoopState:
    """Everything the loop carries between control periods (for resuming a run).

    Attributes:
        walker: the simulator's state at the end of the last period.
        cpg: the CPG's state (a copy).
        forces: named contact forces at `walker` (kernels.NF_*), N.
        command: the command held over the last period.
        last_strike_ns: stamp of the CPG's latest consumed heel strike, ns (or None).
        pending: heel strikes (stamp ns, side) not yet seen by the CPG.
        last_ns: stamp of the CPG's last step, ns (None before its first answer).
        drive: (u_e, u_s) for the next CPG step (-).
    """

    walker: WalkerState
    cpg: CpgState
    forces: np.ndarray
    command: JointCommands
    last_strike_ns: Optional[int]
    pending: tuple
    last_ns: Optional[int]
    drive: tuple


def rebased(state: LoopState, params: WalkerParams | None = None,
            drive=None) -> LoopState:
    """The same loop state moved to sim time 0 and to stance heel 1 at 0 along the ground.

    Time moves by the whole nanoseconds of the walker's time, so every stamp difference the
    CPG sees is kept; the walker moves along the ground line (anchors included).

    Args:
        state: a LoopState.
        params: walker parameters (the slope), defaults when None.
        drive: a new (u_e, u_s) to continue with, or None to keep the state's.
    """
    from walker_sim.initial_states import shifted_along_ground
    params = params if params is not None else WalkerParams()
    offset = stamp_ns(state.walker.t)
    w = shifted_along_ground(state.walker, params, -state.walker.mode.anchors[0])
    w = dataclasses.replace(w, t=state.walker.t - offset * 1e-9)
    shift = (lambda ns: None if ns is None else ns - offset)  # noqa: E731
    return dataclasses.replace(
        state, walker=w, last_strike_ns=shift(state.last_strike_ns),
        pending=tuple((ns - offset, side) for ns, side in state.pending),
        last_ns=shift(state.last_ns), drive=state.drive if drive is None else tuple(drive))


@dataclasses.dataclass
class RunResult:
    """A closed-loop run: per-step metrics, the sampled trajectory, events and the outcome.

    Attributes:
        strike_time: heel-strike times, s.
        strike_side: 'left' / 'right' per heel strike.
        strike_hip_x: hip x at each heel strike, m (linear between the two period ends
            around it, as the supervisor measures it).
        strike_heel_x: the striking heel's position along the ground, m.
        step_length, step_period, step_frequency, speed: per step (heel strike i to
            i + 1), m, s, Hz, m/s; the first strike of a run starts the first step.
        step_drive: (u_e, u_s) in effect at the end of each step.
        t, q, qd: trajectory sampled every `record_every` periods, s, (n, 8), (n, 8).
        events: (time s, kind, side) of every event.
        fell: True when the walker fell (or a core failed); reason says why.
        snapshots: LoopState at the end of each period containing a heel strike.
        final: LoopState at the end of the run.
    """

    strike_time: np.ndarray
    strike_side: list
    strike_hip_x: np.ndarray
    strike_heel_x: np.ndarray
    step_drive: np.ndarray
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    events: list
    fell: bool
    reason: str
    snapshots: list
    final: LoopState

    @property
    def step_period(self) -> np.ndarray:
        """s per step."""
        return np.diff(self.strike_time)

    @property
    def step_length(self) -> np.ndarray:
        """m of hip travel per step."""
        return np.diff(self.strike_hip_x)

    @property
    def step_frequency(self) -> np.ndarray:
        """Hz per step."""
        return 1.0 / self.step_period

    @property
    def speed(self) -> np.ndarray:
        """m/s per step."""
        return self.step_length / self.step_period


def result_of(strikes, t, q, qd, events, reason, snapshots, final) -> RunResult:
    cols = list(zip(*strikes)) if strikes else [(), (), (), (), ()]
    return RunResult(
        strike_time=np.array(cols[0], dtype=float), strike_side=list(cols[1]),
        strike_hip_x=np.array(cols[2], dtype=float),
        strike_heel_x=np.array(cols[3], dtype=float),
        step_drive=np.array(cols[4], dtype=float).reshape(-1, 2)[1:],
        t=t, q=q, qd=qd, events=events, fell=bool(reason), reason=reason,
        snapshots=snapshots, final=final)


def steady_metrics(result: RunResult, steps: int = 10) -> dict:
    """Means over the last `steps` steps and how much they still change.

    Returns:
        dict with 'speed' m/s, 'step_length' m, 'step_period' s, 'step_frequency' Hz
        (frequency = 1 / mean period), 'speed_change' (largest |V(n) - V(n-1)| m/s over
        them), 'period_change' (largest |T(n) - T(n-1)| s), 'steps' (steps walked); NaN
        values when fewer than steps + 1 steps were walked.
    """
    period, length = result.step_period, result.step_length
    out = {'steps': len(period)}
    if len(period) < steps + 1:
        nan = math.nan
        out.update(speed=nan, step_length=nan, step_period=nan, step_frequency=nan,
                   speed_change=nan, period_change=nan)
        return out
    p, L = period[-steps:], length[-steps:]
    v = L / p
    out.update(speed=float(L.sum() / p.sum()), step_length=float(L.mean()),
               step_period=float(p.mean()), step_frequency=float(1.0 / p.mean()),
               speed_change=float(np.max(np.abs(np.diff(v)))),
               period_change=float(np.max(np.abs(np.diff(p)))))
    return out
