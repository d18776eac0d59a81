"""The stand-in gait's spring programs, and a driver that runs the CPG phase-locked to them.

The stand-in (reference/stand-in-gait.md, a controller that walked the DESIGN.md model at
0.45 m/s) sets each spring from t, the time since the latest heel strike. Its swing hip
follows H(t) = A_h sin(-pi/2 + psi + pi t / T_s), the stance hip -H(t), the leg-2 knee
K_f until its extension gate, then 0. The default CPG parameters are chosen to reproduce
these programs; `run_phase_locked` feeds the CPG heel strikes at a fixed step period with
otherwise still sensors so its outputs can be compared with them.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from cpg_controller.network import Cpg
from cpg_controller.signals import JOINT_NAMES, LEGS, Sensors


@dataclasses.dataclass(frozen=True)
class StandInGait:
    """Program constants of the stand-in gait (SI units: rad, s)."""

    step_period: float = 0.8775
    hip_amplitude: float = 0.2156193
    hip_half_period: float = 0.5919631
    hip_phase: float = 0.2428820
    knee_flexion: float = 0.7213639
    knee_extension_delay: float = 0.1410496

    def swing_hip(self, t: np.ndarray) -> np.ndarray:
        """H(t) (rad) of the swing hip, t the time since heel strike (s)."""
        return self.hip_amplitude * np.sin(
            -math.pi / 2.0 + self.hip_phase + math.pi * t / self.hip_half_period)


@dataclasses.dataclass
class PhaseLockedRun:
    """Outputs of a phase-locked run, sampled after every control step.

    Attributes:
        time: s since the start.
        since_strike: s since the latest heel strike.
        stance: stance leg index per sample.
        equilibrium, stiffness: (N, 6) commands, JOINT_NAMES order.
    """

    time: np.ndarray
    since_strike: np.ndarray
    stance: np.ndarray
    equilibrium: np.ndarray
    stiffness: np.ndarray

    def joint(self, name: str) -> int:
        """Column of a joint."""
        return JOINT_NAMES.index(name)


def run_phase_locked(cpg: Cpg, steps: int, step_period: float = 0.8775,
                     u_e: float = 0.5, u_s: float = 1.0, dt: float = 0.002,
                     inter_leg_angle: float = 0.5) -> PhaseLockedRun:
    """Drive the CPG with heel strikes every step_period, alternating legs, feet on the ground.

    The leg that is not in stance swings (no contact) during the middle 60 % of each step and
    its thigh is inter_leg_angle (rad) ahead of the stance thigh from the middle of the step,
    so the knee gate opens at max(extension_delay, step_period / 2). All rates are zero.
    """
    sensors = Sensors()
    count = int(round(steps * step_period / dt))
    out = PhaseLockedRun(np.zeros(count), np.zeros(count), np.zeros(count, dtype=int),
                         np.zeros((count, 6)), np.zeros((count, 6)))
    stance, last_strike = 0, 0.0
    for i in range(count):
        t = (i + 1) * dt
        strike = t - last_strike >= step_period - 1e-9
        if strike:
            stance, last_strike = 1 - stance, last_strike + step_period
        since = max(0.0, t - last_strike)  # not -4e-16 from the sums' rounding
        sensors.heel_strike, sensors.heel_strike_leg = strike, LEGS[stance]
        sensors.stance_leg, sensors.time_since_heel_strike = LEGS[stance], since
        swing = sensors.legs()[1 - stance]
        airborne = 0.2 * step_period < since < 0.8 * step_period
        swing.heel_contact = swing.toe_contact = not airborne
        swing.toe_height = 0.05 if airborne else 0.0
        sensors.legs()[stance].heel_contact = sensors.legs()[stance].toe_contact = True
        swing.thigh_angle = inter_leg_angle if since > 0.5 * step_period else 0.0
        sensors.legs()[stance].thigh_angle = 0.0
        cmd = cpg.step(sensors, u_e, u_s, dt)
        out.time[i], out.since_strike[i], out.stance[i] = t, since, stance
        out.equilibrium[i], out.stiffness[i] = cmd.equilibrium, cmd.stiffness
    return out
