"""The CPG's sensory feedback and output stage in plain Python: the reference (test oracle)
of the compiled product, fast_kernels.py, which tests compare with it (Cpg(reference=True)).

Roles, neuron inputs, commands.

Inputs to the twelve neurons (dimensionless; leg roles from signals.py):

- tonic c_j u_e into every neuron of joint j;
- hip and ankle derivative feedback: -r phi_dot into the flexor, +r phi_dot into the
  extensor (a joint moving fast in flexion is slowed), r = rate_to_neuron (s/rad);
- knee mode drives, scaled like the tonic input: flexion_drive c u_e into the knee flexor of
  the non-stance leg from heel strike until its extension gate opens; extension_drive c u_e
  into the knee extensor otherwise. The gate opens (and stays open until the next heel
  strike) once t >= extension_delay and theta_thigh,leg - theta_thigh,stance >
  extension_inter_leg_angle;
- foot clearance, swing role only (foot in the air): g_c max(0, h_ref - h_toe) into the knee
  flexor (until the gate opens) and, with its own gain, into the ankle dorsiflexor (flexor).

Outputs (rad for equilibria, N m/rad for stiffnesses), then clipped to the joint's range:

    hip:    phi_eq = offset + g (1 + eps) (y_f - y_e) - g_rate phi_dot_hip
            + a_sw for the non-stance leg from heel strike until its knee gate opens
    knee:   phi_eq = offset + g (y_f - y_e) + g_ext max(0, -phi_dot_knee)  (extension
            damping of k g_ext N m s/rad, softening the knee strike)
    ankle:  base = offset[role] + g (y_f - y_e) + z_touchdown (stance role only)
            swing role: base + lambda (delta_f - theta_shank - base) + z_swing
            phi_eq = base - g_rate phi_dot_ankle
            offset[role] = offset_role + drive_gain_role (u_e - u_e_nominal) for the stance
            and trailing roles (a descending drive of ankle push, research/notes/speed_envelope.md)
    k_j = kappa_j[role] u_s^q (1 + rho_j s_j)
          + stance ankle on the ground: K_phi max(0, phi_a) + K_rate max(0, phi_dot_a)
    push-off burst (push_off_active): stance ankle phi_eq + a_push, k + k_push
    heel-off burst (level r in [0, 1]): stance ankle phi_eq + a_h r, k + k_h r (k only
          with the foot on the ground)

a_sw = hip.swing_flexion (0 = off) is the hip flexors' burst of pre- and initial swing: the
trailing leg flexes at the hip as soon as the new stance heel lands, so that its toe leaves
the ground at once rather than grazing and sliding on it; it ends, as a step, when the knee
gate opens for the knee's extension in late swing, which starts the leg's retraction.

eps is the hip washout factor set at heel strike, z_touchdown the decaying offset that makes
the new stance ankle's equilibrium match the foot at touchdown (network.py).

z_swing (ankle.swing_match_gain, 0 = off) does the same for the swing ankle from the step in
which its foot leaves the ground: z = gain (phi_ankle - program) there, then two cascaded
lags of ankle.swing_match_tau take it to 0, so the swing ankle's equilibrium starts at the
angle the push-off left (plantarflexed) and rises to the swing program over about
2 tau: the dorsiflexors' gradual lift of the foot in initial swing, where a human ankle goes
from about -10 degrees at toe off to neutral by mid swing (Fukuchi et al. 2018, the
analysis' human reference), rather than jumping there at once.

The heel-off burst is triggered by the stance foot itself, not by the swing leg: its heel
is off the ground (heel contact flag off, heel at least heel_off_height high) while its toe
is on it. From the first period in which that holds until the next heel strike the burst's
target is m = 1 (latched), before it m = 0, and its level follows in first order,

    tau_h dr/dt = m - r,   advanced exactly over each step: r <- m + (r - m) exp(-dt / tau_h)

(tau_h = heel_off_push_rise_tau; 0 gives r = m, a step). Heel strike sets r = 0 and m = 0:
the leg goes over to the trailing program. r and the latch are CPG state (network.CpgState);
the commands read r as the last step left it, so Cpg.output does not advance it. With
a_h = k_h = 0 (the defaults) nothing of this runs.
"""

from __future__ import annotations

import math

import numpy as np

from cpg_controller.signals import ANKLE, FLEXOR, HIP, KNEE, STANCE, SWING
from cpg_controller.signals import leg_roles, neuron, Sensors, TRAILING  # noqa: F401


def update_knee_gates(c, sensors: Sensors, stance: int, extending: list[bool]) -> None:
    """Open the knee-extension gate of the non-stance leg when its conditions hold.

    Args:
        c: network constants (network.NetworkConstants).
        sensors: this step's sensors.
        stance: stance leg index.
        extending: per-leg gate flags, updated in place.
    """
    other = 1 - stance
    if extending[other]:
        return
    legs = sensors.legs()
    inter_leg = legs[other].thigh_angle - legs[stance].thigh_angle
    if (sensors.time_since_heel_strike >= c.knee_extension_delay
            and inter_leg > c.knee_extension_angle):
        extending[other] = True


def neuron_inputs(c, sensors: Sensors, roles, extending, u_e: float,
                  out: np.ndarray) -> np.ndarray:
    """Fill `out` (12) with every neuron's input for this step (held over the step)."""
    np.multiply(c.tonic, u_e, out=out)
    for leg, data in enumerate(sensors.legs()):
        hip_f, ankle_f = neuron(leg, HIP, FLEXOR), neuron(leg, ANKLE, FLEXOR)
        out[hip_f] -= c.hip_rate_to_neuron * data.hip_rate
        out[hip_f + 1] += c.hip_rate_to_neuron * data.hip_rate
        out[ankle_f] -= c.ankle_rate_to_neuron * data.ankle_rate
        out[ankle_f + 1] += c.ankle_rate_to_neuron * data.ankle_rate
        knee_f = neuron(leg, KNEE, FLEXOR)
        flexing = roles[leg] != STANCE and not extending[leg]
        if flexing:
            out[knee_f] += c.knee_flexion_drive * u_e
        else:
            out[knee_f + 1] += c.knee_extension_drive * u_e
        if roles[leg] == SWING:
            shortfall = max(0.0, c.clearance_reference - data.toe_height)
            if flexing:
                out[knee_f] += c.knee_clearance_gain * shortfall
            out[ankle_f] += c.ankle_clearance_gain * shortfall
    return out


def push_off_active(c, sensors: Sensors, roles) -> bool:
    """True while the swing knee is straight and the swing heel near the ground.

    The event-triggered push-off burst: the stance ankle then plantarflexes by
    push_off_offset (rad) with push_off_stiffness (N m/rad) added, until heel strike hands
    the leg to the trailing program. Off when push_off_offset is 0.
    """
    offset, _, height, knee = c.push_off
    if offset == 0.0 or SWING not in roles:
        return False
    data = sensors.legs()[roles.index(SWING)]
    return data.knee_angle <= knee and data.heel_height < height


def heel_off(c, data) -> bool:
    """True when a foot's heel is off the ground (flag off, heel_off_height high), toe on."""
    return (data.toe_contact and not data.heel_contact
            and data.heel_height >= c.heel_off_push[3])


def update_heel_off_push(c, sensors: Sensors, stance: int, state, dt: float) -> None:
    """Latch the heel-off trigger of the stance leg and advance the burst level over dt.

    Args:
        c: network constants.
        sensors: this step's sensors.
        stance: stance leg index.
        state: the CPG state (push_off_latched and push_off_level updated in place).
        dt: step (s).
    """
    offset, stiffness, tau, _ = c.heel_off_push
    if offset == 0.0 and stiffness == 0.0:
        return
    if heel_off(c, sensors.legs()[stance]):
        state.push_off_latched = True
    target = 1.0 if state.push_off_latched else 0.0
    if tau > 0.0:
        state.push_off_level = target + (state.push_off_level - target) * math.exp(-dt / tau)
    else:
        state.push_off_level = target


def swing_base(c, unit_out: list, data, leg: int) -> float:
    """The swing ankle's program before its toe-off match and rate term (rad)."""
    ankle = 3 * leg + ANKLE
    base = c.output_gain_list[ankle] * unit_out[ankle] + c.offset_list[ankle] + c.ankle_offset[
        SWING]
    return base + c.level_gain * (c.level_angle - data.shank_angle - base)


def equilibria(c, unit_out: list, sensors: Sensors, roles, touchdown: list,
               hip_factor: float, heel_push: float = 0.0,
               extending: tuple = (True, True), swing_match=None) -> np.ndarray:
    """Joint equilibria (6, rad) from the E-unit outputs (6, a list of floats).

    heel_push is the heel-off burst level r (0 to 1); extending the knee gates (per leg);
    swing_match the toe-off match's two lags per leg (rad; None: none).
    """
    out = [g * y + o for g, y, o in zip(c.output_gain_list, unit_out, c.offset_list)]
    push = push_off_active(c, sensors, roles)
    for leg, data in enumerate(sensors.legs()):
        hip, ankle = 3 * leg + HIP, 3 * leg + ANKLE
        if data.knee_rate < 0.0:
            out[3 * leg + KNEE] -= c.knee_extension_rate * data.knee_rate
        out[hip] += ((hip_factor - 1.0) * c.output_gain_list[hip] * unit_out[hip]
                     - c.hip_rate_to_equilibrium * data.hip_rate)
        role = roles[leg]
        if role != STANCE and not extending[leg]:
            out[hip] += c.hip_swing_flexion
        base = out[ankle] + c.ankle_offset[role]
        if role == STANCE:
            base += touchdown[leg][1]
            if push:
                base += c.push_off[0]
            if heel_push != 0.0:
                base += c.heel_off_push[0] * heel_push
        elif role == SWING:
            base = swing_base(c, unit_out, data, leg)
            if swing_match is not None:
                base += swing_match[leg][1]
        out[ankle] = base - c.ankle_rate_to_equilibrium * data.ankle_rate
    return np.array([min(max(v, lo), hi) for v, lo, hi in
                     zip(out, c.equilibrium_min_list, c.equilibrium_max_list)])


def stiffnesses(c, activation: list, sensors: Sensors, roles, u_s: float,
                heel_push: float = 0.0) -> np.ndarray:
    """Joint stiffnesses (6, N m/rad) from the S-unit states (6, a list of floats)."""
    level = u_s ** c.stiffness_exponent
    out = [1.0 + rho * s for rho, s in zip(c.modulation_list, activation)]
    push = push_off_active(c, sensors, roles)
    for leg, data in enumerate(sensors.legs()):
        role = roles[leg]
        ankle = 3 * leg + ANKLE
        out[3 * leg + HIP] *= c.hip_stiffness * level
        out[3 * leg + KNEE] *= c.knee_stiffness * level
        out[ankle] *= c.ankle_stiffness[role] * level
        if role == STANCE and data.in_contact:
            out[ankle] += (c.dorsiflexion_stiffness * max(0.0, data.ankle_angle)
                           + c.dorsiflexion_rate_stiffness * max(0.0, data.ankle_rate))
            if push:
                out[ankle] += c.push_off[1]
            if heel_push != 0.0:
                out[ankle] += c.heel_off_push[1] * heel_push
    return np.array([min(max(v, lo), hi) for v, lo, hi in
                     zip(out, c.stiffness_min_list, c.stiffness_max_list)])


__all__ = ['neuron', 'leg_roles', 'push_off_active', 'heel_off', 'update_heel_off_push',
           'update_knee_gates', 'neuron_inputs', 'swing_base', 'equilibria', 'stiffnesses',
           'TRAILING']
