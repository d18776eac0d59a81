"""The stand-in gait's spring programs, and a driver that runs the CPG phase-locked to them.

The stand-in (reference/stand-in-gait.md, a controller that walked the DESIGN.md model at
0.45 m/s) sets each spring from t, the time since the latest heel strike. Its swing hip
follows H(t) = A_h sin(-pi/2 + psi + pi t / T_s), the stance hip -H(t), the leg-2 knee
K_f until its extension gate, then 0. The default CPG parameters are chosen to reproduce
these programs; `run_phase_locked` feeds the CPG heel strikes at a fixed step period with
otherwise still sensors so its outputs can be compared with them. `params_from_program`
carries the constants of another program of the same form (e.g. a push-off gait's,
walker_sim.pushoff_gaits) onto the CPG the same way.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from cpg_controller.network import Cpg
from cpg_controller.params import CpgParams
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


#: The stand-in's program constants the defaults were built from (walker_sim.standin).
_STANDIN_PROGRAM = {'hip_amplitude': 0.2156193, 'hip_half_period': 0.5919631,
                    'knee_flexion': 0.7213639}


def params_from_program(program, base: CpgParams | None = None,
                        push_height: float = 0.15, push_knee_angle: float = 0.01) -> CpgParams:
    """CPG parameters whose outputs follow a spring program of the stand-in's form.

    `program` has the fields of walker_sim.standin.StandInParams (and, for a push, those of
    PushOffParams: push_ankle, push_stiffness).  As the built-in defaults reproduce the
    stand-in's programs at u_e = 0.5, u_s = 1: the hip's output gain and time constants are
    scaled by the program's amplitude and half period over the stand-in's, the knee's flexion
    drive by its flexion (the extension drive only has to take the knee to its 0 floor);
    phases, gates, offsets and stiffnesses carry over as they are.  The hip
    washout is off (the programs have no step-to-step feedback; with the defaults' washout a
    push-off gait's larger hip swing is amplified further).  A push becomes the push-off
    burst, armed once the swing knee is within `push_knee_angle` rad of straight with its
    heel below `push_height` m (the programs push from about the swing knee's lock): the
    stance ankle's equilibrium goes to push_ankle and its stiffness to at least
    push_stiffness, until the heel strike.

    Raises:
        CpgParamError: a carried value outside the CPG's ranges.
    """
    d = CpgParams() if base is None else base
    ref = _STANDIN_PROGRAM
    hip_scale = program.hip_half_period / ref['hip_half_period']
    knee_scale = program.knee_flexion / ref['knee_flexion']
    ankle = {'offset_stance': program.ankle_mid, 'offset_trailing': program.trailing_ankle,
             'stiffness_stance': program.stance_ankle_stiffness,
             'stiffness_trailing': program.trailing_ankle_stiffness,
             'stiffness_swing': program.swing_ankle_stiffness,
             'level_angle': program.swing_foot_pitch}
    if hasattr(program, 'push_ankle'):
        ankle.update(push_off_offset=min(0.0, program.push_ankle - program.ankle_mid),
                     push_off_stiffness=max(0.0, program.push_stiffness
                                            - program.stance_ankle_stiffness),
                     push_off_height=push_height, push_off_knee_angle=push_knee_angle)
    return d.with_values(
        hip={'output_gain': d.hip.output_gain * program.hip_amplitude / ref['hip_amplitude'],
             'tau_rise': d.hip.tau_rise * hip_scale, 'tau_adapt': d.hip.tau_adapt * hip_scale,
             'reset_phase': program.hip_phase, 'stiffness': program.hip_stiffness,
             'rate_to_equilibrium': program.hip_rate_gain, 'washout_gain': 0.0},
        knee={'flexion_drive': d.knee.flexion_drive * knee_scale,
              'extension_delay': program.knee_extend_after,
              'extension_inter_leg_angle': program.knee_extend_angle,
              'stiffness': program.knee_stiffness},
        ankle=ankle)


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
