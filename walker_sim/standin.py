"""The stand-in spring programs of the reference level-ground gait (a verification controller).

These are not the CPG: they are simple programs of the time since the last heel strike, reset
at every heel strike, that a prototype of this model walked with at 0.4475 m/s (see
``docs/walker_sim.md``, "The reference gait").  The project uses them to check the simulator
against an independent implementation and as a benchmark load.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode
from walker_sim.simulator import JointCommands, WalkerState


@dataclasses.dataclass(frozen=True)
class StandInParams:
    """Program constants (rad, s, N m/rad) of the reference gait."""

    hip_amplitude: float = 0.2156193
    hip_half_period: float = 0.5919631
    hip_phase: float = 0.2428820
    hip_rate_gain: float = 0.0203612  # rad per rad/s
    hip_stiffness: float = 195.83
    knee_flexion: float = 0.7213639
    knee_extend_after: float = 0.1410496
    knee_extend_angle: float = 0.3921589  # inter-leg angle theta_2 - theta_1
    knee_stiffness: float = 21.461
    ankle_touchdown: float = -0.1549854
    ankle_mid: float = 0.0212156
    ankle_flat_time: float = 0.1135243
    ankle_push_time: float = 0.2877826
    ankle_push_ramp: float = 0.05
    stance_ankle_stiffness: float = 244.585
    trailing_ankle: float = -0.0613977
    trailing_ankle_stiffness: float = 143.2335
    swing_foot_pitch: float = 0.1550566
    swing_ankle_stiffness: float = 23.3515


# The state on the reference orbit just after a heel strike (hip at x = 0).
ORBIT_Q = np.array([0.0, 0.778112, 0.261319, -0.234462, 0.013428, -0.234462, 0.105627, 0.0])
ORBIT_QD = np.array([0.360834, -0.086187, -0.442523, -1.794125, -1.118324, 0.866664,
                     -3.572895, 0.0])
ORBIT_MODE = Mode(False, Foot.HEEL, Foot.TOE, (0.156963, 0.0, 0.0, -0.035855))


def orbit_state() -> WalkerState:
    """The reference orbit state: foot 1 on its heel, foot 2 on its toe, knee 2 free."""
    return WalkerState(0.0, ORBIT_Q.copy(), ORBIT_QD.copy(), ORBIT_MODE, 'left', 0, False)


def smoothstep(x: float) -> float:
    """3x^2 - 2x^3 on x clipped to [0, 1]."""
    x = min(1.0, max(0.0, x))
    return x * x * (3.0 - 2.0 * x)


class StandInController:
    """Spring programs reset at heel strike, in stance/swing labels, mapped to left/right."""

    def __init__(self, params: StandInParams = StandInParams()) -> None:
        self.p = params
        self.last_heel_strike = 0.0
        self.knee_extending = False

    def heel_strike(self, t: float) -> None:
        """Reset the programs (call at each heel strike)."""
        self.last_heel_strike = t
        self.knee_extending = False

    def commands(self, state: WalkerState) -> JointCommands:
        """Commands for the next control period from the current state."""
        p, q, qd = self.p, state.q, state.qd
        t = state.t - self.last_heel_strike
        hip = p.hip_amplitude * math.sin(-0.5 * math.pi + p.hip_phase
                                         + math.pi * t / p.hip_half_period)
        if (not self.knee_extending and t >= p.knee_extend_after
                and q[kn.TH2] - q[kn.TH1] > p.knee_extend_angle):
            self.knee_extending = True
        e0 = p.ankle_touchdown + (p.ankle_mid - p.ankle_touchdown) * smoothstep(
            t / p.ankle_flat_time)
        if state.mode.foot2 != Foot.AIR:
            trailing, trailing_k = p.trailing_ankle, p.trailing_ankle_stiffness
        else:
            trailing = min(0.7, max(-0.3, p.swing_foot_pitch - q[kn.TH2S]))
            trailing_k = p.swing_ankle_stiffness
        stance = [-hip - p.hip_rate_gain * (qd[kn.TH1] - qd[kn.THB]), 0.0,
                  e0 * (1.0 - smoothstep((t - p.ankle_push_time) / p.ankle_push_ramp))]
        swing = [hip - p.hip_rate_gain * (qd[kn.TH2] - qd[kn.THB]),
                 0.0 if self.knee_extending else p.knee_flexion, trailing]
        k_stance = [p.hip_stiffness, 0.0, p.stance_ankle_stiffness]
        k_swing = [p.hip_stiffness, 0.0 if state.mode.knee_locked else p.knee_stiffness,
                   trailing_k]
        if state.stance_side == 'right':
            return JointCommands(np.array(swing + stance), np.array(k_swing + k_stance))
        return JointCommands(np.array(stance + swing), np.array(k_stance + k_swing))


@dataclasses.dataclass(frozen=True)
class PushOffParams(StandInParams):
    """The stand-in programs plus a stance-ankle push in late stance (rad, s, N m/rad).

    From `push_time` after the heel strike the stance ankle's equilibrium ramps (smoothstep
    over `push_ramp`) from the stand-in value to `push_ankle` (negative: plantarflexion,
    which lifts the heel once the torque exceeds the weight's moment about the toe) and its
    stiffness from `stance_ankle_stiffness` to `push_stiffness`.  Meant to start after the
    swing knee's lock, so the stance foot goes onto its toe (heel-off) before the next heel
    strike.  With `push_time` beyond the step, the programs are the stand-in's.
    """

    push_time: float = 0.66
    push_ramp: float = 0.04
    push_ankle: float = -0.35
    push_stiffness: float = 600.0


class PushOffController(StandInController):
    """StandInController with the late-stance ankle push of PushOffParams."""

    def __init__(self, params: PushOffParams = PushOffParams()) -> None:
        super().__init__(params)

    def commands(self, state: WalkerState) -> JointCommands:
        """The stand-in commands, the stance ankle blended towards the push program."""
        cmd = super().commands(state)
        p = self.p
        s = smoothstep((state.t - self.last_heel_strike - p.push_time) / p.push_ramp)
        if s == 0.0:
            return cmd
        j = 2 if state.stance_side == 'left' else 5  # the stance ankle
        eq, k = cmd.equilibrium.copy(), cmd.stiffness.copy()
        eq[j] = eq[j] + (p.push_ankle - eq[j]) * s
        k[j] = k[j] + (p.push_stiffness - k[j]) * s
        return JointCommands(eq, k)


def controller_for(params: StandInParams) -> StandInController:
    """A fresh program for the constants: PushOffController for PushOffParams."""
    if isinstance(params, PushOffParams):
        return PushOffController(params)
    return StandInController(params)
