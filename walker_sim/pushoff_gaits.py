"""Push-off gaits: open-loop spring programs whose steps end on the stance toe.

Each step of these gaits goes heel strike -> trailing toe-off -> (stance foot flat) ->
swing-knee lock, which lifts the stance heel -> on the stance toe until the next heel strike:
the toe rocker that the flat-foot gaits of the stand-in programs lack (the stance foot of
those stays flat until the other heel strikes, which caps their speed near 0.7 m/s; see
docs/walker_sim.md, "Push-off gaits").  The programs are PushOffParams (the stand-in's
programs of the time since the heel strike, reset at each heel strike, plus a stance-ankle
push), found by the cross-entropy search of `cpg-walker sweep pushoff` over their 19
constants, each a stable period-one limit cycle of the event-driven simulator with Coulomb
friction (friction_coefficient = 0.8).

Nothing here imports ROS.  `walk_program` walks a program and `StepRecord`s describe what it
did; the constants in GAITS are the gaits found, by name.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Optional, Sequence

import numpy as np

from walker_sim import orbit_replay
from walker_sim.dynamics import Foot
from walker_sim.errors import OrbitError
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import Event, Walker, WalkerState
from walker_sim.standin import PushOffParams, controller_for

__all__ = ['FRICTION', 'GAITS', 'ProgramWalk', 'StepRecord', 'gait', 'start_state',
           'steps_of', 'walk_program', 'walker_params']

#: The friction coefficient the gaits were found and verified with (a shoe on a dry floor
#: is 0.6-1.0; the paper's no-slip contacts make the trailing toe's touchdown just after a
#: heel strike inadmissible, research/notes/orbits.md pieces 5-7).
FRICTION = 0.8

GAITS: dict[str, PushOffParams] = {
    # 0.832 m/s, 0.764 s per step, 0.636 m steps (Froude 0.30)
    'pushoff-0.83': PushOffParams(
        hip_amplitude=0.24555, hip_half_period=0.59968, hip_phase=0.14609,
        hip_stiffness=199.43736, knee_flexion=0.83906, knee_extend_after=0.05,
        knee_extend_angle=0.39547, knee_stiffness=22.99654, ankle_touchdown=-0.20901,
        ankle_mid=0.01038, stance_ankle_stiffness=197.89892, trailing_ankle=-0.08402,
        trailing_ankle_stiffness=202.42951, swing_foot_pitch=0.17914,
        swing_ankle_stiffness=30.60557, push_time=0.64822, push_ramp=0.04529,
        push_ankle=-0.10976, push_stiffness=207.20315),
    # 0.858 m/s, 0.756 s per step, 0.649 m steps (Froude 0.31)
    'pushoff-0.86': PushOffParams(
        hip_amplitude=0.22108, hip_half_period=0.59461, hip_phase=0.21379,
        hip_stiffness=159.28345, knee_flexion=0.82959, knee_extend_after=0.10516,
        knee_extend_angle=0.37488, knee_stiffness=24.05572, ankle_touchdown=-0.21206,
        ankle_mid=0.01629, stance_ankle_stiffness=220.67084, trailing_ankle=-0.11029,
        trailing_ankle_stiffness=188.62702, swing_foot_pitch=0.16622,
        swing_ankle_stiffness=28.42521, push_time=0.61744, push_ramp=0.03838,
        push_ankle=-0.1234, push_stiffness=201.74534),
    # 1.000 m/s, 0.778 s per step, 0.778 m steps (Froude 0.36)
    'pushoff-1.00': PushOffParams(
        hip_amplitude=0.28237, hip_half_period=0.60139, hip_phase=0.20418,
        hip_stiffness=170.98278, knee_flexion=0.82422, knee_extend_after=0.09717,
        knee_extend_angle=0.38343, knee_stiffness=19.41993, ankle_touchdown=-0.1996,
        ankle_mid=0.02918, stance_ankle_stiffness=233.98429, trailing_ankle=-0.10009,
        trailing_ankle_stiffness=236.51457, swing_foot_pitch=0.11613,
        swing_ankle_stiffness=24.43597, push_time=0.58206, push_ramp=0.04408,
        push_ankle=-0.11255, push_stiffness=209.20605),
    # 1.150 m/s, 0.702 s per step, 0.807 m steps (Froude 0.41)
    'pushoff-1.15': PushOffParams(
        hip_amplitude=0.29338, hip_half_period=0.56172, hip_phase=0.25497,
        hip_stiffness=215.07343, knee_flexion=0.77614, knee_extend_after=0.17563,
        knee_extend_angle=0.44892, knee_stiffness=25.62615, ankle_touchdown=-0.20715,
        ankle_mid=0.0383, stance_ankle_stiffness=187.80725, trailing_ankle=-0.12047,
        trailing_ankle_stiffness=227.10656, swing_foot_pitch=0.14258,
        swing_ankle_stiffness=25.66537, push_time=0.54707, push_ramp=0.04938,
        push_ankle=-0.10108, push_stiffness=212.75024),
}


def gait(name: str) -> PushOffParams:
    """The program of a gait in GAITS.

    Raises:
        OrbitError: no gait of that name (the message lists the names).
    """
    try:
        return GAITS[name]
    except KeyError:
        raise OrbitError(f'no push-off gait {name!r}; known: {", ".join(GAITS)}') from None


def walker_params(base: WalkerParams = WalkerParams(),
                  friction: float = FRICTION) -> WalkerParams:
    """The walker's parameters with the gaits' friction coefficient."""
    return dataclasses.replace(base, friction_coefficient=friction)


def start_state(params: WalkerParams = WalkerParams(), sim: SimParams = SimParams()
                ) -> WalkerState:
    """Where the walks start: just after a heel strike of the stand-in programs' flat-foot
    gait (0.43 m/s, two steps from the 'orbit' state, at the origin), walked with the
    paper's no-slip contacts (the stand-in gait's own model; `params`' friction is not
    used)."""
    return _start(dataclasses.replace(params, friction_coefficient=math.inf), sim)


@functools.lru_cache(maxsize=8)
def _start(params: WalkerParams, sim: SimParams) -> WalkerState:
    """start_state's walk, once per parameter set (a Walker copies the state it starts
    from, so the cached one is never changed)."""
    return orbit_replay.seed_from_simulator(steps=2, params=params, sim=sim)


@dataclasses.dataclass(frozen=True)
class StepRecord:
    """One step, heel strike to heel strike.

    Attributes:
        start: time of the heel strike that began it (s).
        period: time to the next heel strike (s).
        length: distance between the two striking heels (m).
        heel_off_lead: time from the stance heel's last heel-off to the next heel strike (s;
            0 when the stance heel stayed down: a flat-foot step).
        slide_time: time feet spent sliding over the step (s, summed over the two feet).
        clearance: the swing foot's lowest heel or toe height above the ground over the
            middle half of its control periods in the air (m; nan when not sampled).
    """

    start: float
    period: float
    length: float
    heel_off_lead: float
    slide_time: float
    clearance: float = math.nan

    @property
    def pushoff(self) -> bool:
        """The stance heel left the ground before the heel strike that ended the step."""
        return self.heel_off_lead > 0.0


@dataclasses.dataclass(frozen=True)
class ProgramWalk:
    """What a program did in the event-driven simulator.

    Attributes:
        steps: the steps completed, in order.
        fall: why it fell, or None.
        end_time: sim time it stopped at (s).
        events: every event of the walk.
    """

    steps: tuple[StepRecord, ...]
    fall: Optional[str]
    end_time: float
    events: tuple[Event, ...]

    def last(self, n: int) -> tuple[StepRecord, ...]:
        """The last n steps (fewer if it made fewer)."""
        return self.steps[-n:] if n > 0 else ()

    def speed(self, n: int = 8) -> float:
        """Mean speed over the last n steps (m/s; nan with no step)."""
        last = self.last(n)
        if not last:
            return math.nan
        return sum(s.length for s in last) / sum(s.period for s in last)

    def period_spread(self, n: int = 8) -> float:
        """Largest minus smallest period of the last n steps (s; 0 on a period-one cycle)."""
        last = self.last(n)
        if len(last) < 2:
            return math.inf
        periods = [s.period for s in last]
        return max(periods) - min(periods)


_SLIDE_ENDS = ('stick', 'toe_off', 'lift_off')


def _slide_times(events: Sequence[Event], n_strikes: int) -> list[float]:
    """Time spent sliding in each step between consecutive heel strikes.  A slide runs from
    a foot's slip to its stick or its leaving the ground and counts in the step it began
    in; one still running at the end of the events is left out."""
    out = [0.0] * max(0, n_strikes - 1)
    sliding: dict[str, tuple[int, float]] = {}
    k = -1
    for e in events:
        if e.kind == 'heel_strike':
            k += 1
        elif e.kind == 'slip':
            sliding.setdefault(e.side, (k, e.time))
        elif e.kind in _SLIDE_ENDS and e.side in sliding:
            step, since = sliding.pop(e.side)
            if 0 <= step < len(out):
                out[step] += e.time - since
    return out


def _clearances(swing: np.ndarray, strikes: Sequence[Event]) -> list[float]:
    """Per step, the least swing-foot height over the middle half of its airborne samples
    (rows of `swing`: time s, height m)."""
    out = []
    for a, b in zip(strikes, strikes[1:]):
        h = swing[(swing[:, 0] > a.time) & (swing[:, 0] < b.time), 1] if len(swing) else ()
        n = len(h)
        out.append(float(np.min(h[n // 4: n - n // 4])) if n >= 4 else math.nan)
    return out


def steps_of(events: Sequence[Event], swing: Optional[np.ndarray] = None
             ) -> tuple[StepRecord, ...]:
    """The steps between the heel strikes of a walk's events (the strike's data: the heel's
    x, m); the stance leg of a step is the side of the heel strike that began it.  `swing`:
    (time s, swing-foot height m) samples for the clearance."""
    strikes = [e for e in events if e.kind == 'heel_strike']
    slides = _slide_times(events, len(strikes))
    clear = _clearances(np.zeros((0, 2)) if swing is None else swing, strikes)
    steps = []
    for i, (a, b) in enumerate(zip(strikes, strikes[1:])):
        offs = [e.time for e in events
                if e.kind == 'heel_off' and e.side == a.side and a.time < e.time < b.time]
        steps.append(StepRecord(a.time, b.time - a.time, b.data[0] - a.data[0],
                                b.time - offs[-1] if offs else 0.0, slides[i], clear[i]))
    return tuple(steps)


def walk_program(program: PushOffParams, duration: float,
                 params: Optional[WalkerParams] = None, sim: SimParams = SimParams(),
                 start: Optional[WalkerState] = None) -> ProgramWalk:
    """Walk a program in the event-driven simulator for `duration` s of sim time.

    Args:
        program: the spring programs (reset at each heel strike).
        duration: sim time to walk (s, > 0).
        params: the walker (default: WalkerParams() with friction FRICTION).
        sim: simulator settings.
        start: the start state (default: start_state()), its clock the programs' zero.

    Raises:
        OrbitError: duration not > 0.
    """
    if not duration > 0.0:
        raise OrbitError(f'duration must be > 0 s, got {duration!r}')
    params = walker_params() if params is None else params
    start = start_state(params, sim) if start is None else start
    w, ctrl = Walker(params, sim, start), controller_for(program)
    ctrl.heel_strike(start.t)
    events: list[Event] = []
    swing: list[tuple[float, float]] = []
    feet = [2, 3]  # heel 2 and toe 2 in Model.heights
    end = start.t + duration
    while not w.fallen and w.t < end - 1e-12:
        res = w.step(ctrl.commands(w.state))
        events.extend(res.events)
        for e in res.events:
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
        if w.mode.foot2 == Foot.AIR:
            swing.append((w.t, float(np.min(w.model.heights(w.q)[feet]))))
    return ProgramWalk(steps_of(events, np.array(swing).reshape(-1, 2)), w.fallen or None,
                       float(w.t), tuple(events))
