"""Python side of the compiled CPG step: packing constants, sensors and state for fast_kernels.

network.Cpg keeps its state in a CpgState (the named form) and hands the compiled kernels
flat arrays: the constants are packed once per parameter set (and patched when the drive
changes), the non-array part of the state is copied into a small memory array before a
kernel call and back after it, and the state's x is integrated in place.
"""

from __future__ import annotations

import numpy as np

from cpg_controller import fast_kernels as fk
from cpg_controller.errors import CpgInputError
from cpg_controller.signals import JointCommands, LEGS, LegSensors, Sensors

LEG_FIELDS = LegSensors.__slots__
_LEG_SLOTS = tuple(range(fk.LEG_SIZE))
assert len(LEG_FIELDS) == fk.LEG_SIZE and LEG_FIELDS[fk.S_HEEL_CONTACT] == 'heel_contact'
assert LEG_FIELDS[fk.S_TOE_HEIGHT] == 'toe_height'
SENSOR_ERRORS = {
    fk.BAD_SENSORS: 'packed sensors have non-finite values',
    fk.BAD_LEG: 'packed sensors: a stance or heel-strike leg is not 0 (left) or 1 (right)',
    fk.BAD_TIME: 'packed sensors: the time since heel strike is negative',
}


def pack_constants(c, p, cycle) -> np.ndarray:
    """Constants array (fast_kernels K_* layout) of NetworkConstants c and CpgParams p.

    Args:
        c: network.NetworkConstants.
        p: the CpgParams c was built from.
        cycle: the hip pair's HipCycle (its state at the reset phase is stored).

    Returns:
        (N_CONSTANTS,) array; K_INV_TAU_R and K_MAX_SUBSTEP are set by set_system.
    """
    k = np.zeros(fk.N_CONSTANTS)
    blocks = ((fk.K_TONIC, c.tonic), (fk.K_OUTPUT_GAIN, c.output_gain),
              (fk.K_OFFSET, c.offset), (fk.K_EQ_MIN, c.equilibrium_min),
              (fk.K_EQ_MAX, c.equilibrium_max), (fk.K_STIFF_MIN, c.stiffness_min),
              (fk.K_STIFF_MAX, c.stiffness_max), (fk.K_MODULATION, c.modulation_list),
              (fk.K_ANKLE_OFFSET, c.ankle_offset), (fk.K_ANKLE_STIFFNESS, c.ankle_stiffness),
              (fk.K_RESET_CYCLE, cycle.state_at(p.hip.reset_phase)))
    for start, values in blocks:
        k[start:start + len(values)] = values
    scalars = {
        fk.K_HIP_RATE_TO_NEURON: c.hip_rate_to_neuron,
        fk.K_ANKLE_RATE_TO_NEURON: c.ankle_rate_to_neuron,
        fk.K_KNEE_FLEXION_DRIVE: c.knee_flexion_drive,
        fk.K_KNEE_EXTENSION_DRIVE: c.knee_extension_drive,
        fk.K_CLEARANCE_REFERENCE: c.clearance_reference,
        fk.K_KNEE_CLEARANCE_GAIN: c.knee_clearance_gain,
        fk.K_ANKLE_CLEARANCE_GAIN: c.ankle_clearance_gain,
        fk.K_KNEE_EXTENSION_DELAY: c.knee_extension_delay,
        fk.K_KNEE_EXTENSION_ANGLE: c.knee_extension_angle,
        fk.K_KNEE_EXTENSION_RATE: c.knee_extension_rate,
        fk.K_HIP_RATE_TO_EQ: c.hip_rate_to_equilibrium,
        fk.K_HIP_SWING_FLEXION: c.hip_swing_flexion,
        fk.K_ANKLE_RATE_TO_EQ: c.ankle_rate_to_equilibrium,
        fk.K_LEVEL_GAIN: c.level_gain, fk.K_LEVEL_ANGLE: c.level_angle,
        fk.K_HIP_STIFFNESS: c.hip_stiffness, fk.K_KNEE_STIFFNESS: c.knee_stiffness,
        fk.K_DORSIFLEXION_STIFFNESS: c.dorsiflexion_stiffness,
        fk.K_DORSIFLEXION_RATE_STIFFNESS: c.dorsiflexion_rate_stiffness,
        fk.K_PUSH_OFFSET: c.push_off[0], fk.K_PUSH_STIFFNESS: c.push_off[1],
        fk.K_PUSH_HEIGHT: c.push_off[2], fk.K_PUSH_KNEE: c.push_off[3],
        fk.K_HEEL_PUSH_OFFSET: c.heel_off_push[0], fk.K_HEEL_PUSH_STIFFNESS: c.heel_off_push[1],
        fk.K_HEEL_PUSH_TAU: c.heel_off_push[2], fk.K_HEEL_OFF_HEIGHT: c.heel_off_push[3],
        fk.K_STIFFNESS_EXPONENT: c.stiffness_exponent,
        fk.K_TOUCHDOWN_TAU: p.ankle.touchdown_match_tau,
        fk.K_TOUCHDOWN_GAIN: p.ankle.touchdown_match_gain,
        fk.K_SWING_MATCH_GAIN: p.ankle.swing_match_gain,
        fk.K_SWING_MATCH_TAU: p.ankle.swing_match_tau,
        fk.K_RESET_STRENGTH: p.hip.reset_strength, fk.K_HIP_TONIC: p.hip.tonic_weight,
        fk.K_WASHOUT_GAIN: p.hip.washout_gain,
        fk.K_WASHOUT_REFERENCE_RATE: p.hip.washout_reference_rate,
    }
    for index, value in scalars.items():
        k[index] = value
    return k


def pack_sensors(sensors: Sensors, out: np.ndarray) -> np.ndarray:
    """Fill out (N_SENSORS) from checked Sensors; returns out."""
    out[0:fk.LEG_SIZE] = [getattr(sensors.left, name) for name in LEG_FIELDS]
    out[fk.LEG_SIZE:2 * fk.LEG_SIZE] = [getattr(sensors.right, name) for name in LEG_FIELDS]
    out[fk.S_STANCE_LEG] = LEGS.index(sensors.stance_leg)
    out[fk.S_TIME_SINCE_STRIKE] = sensors.time_since_heel_strike
    out[fk.S_HEEL_STRIKE] = 1.0 if sensors.heel_strike else 0.0
    out[fk.S_HEEL_STRIKE_LEG] = (LEGS.index(sensors.heel_strike_leg) if sensors.heel_strike
                                 else 0.0)
    return out


def unpack_sensors(packed: np.ndarray) -> Sensors:
    """Sensors of packed sensors (the inverse of pack_sensors)."""
    values = packed.tolist()
    legs = []
    for base in fk.LEG_BASE:
        leg = values[base:base + fk.LEG_SIZE]
        leg[fk.S_HEEL_CONTACT] = leg[fk.S_HEEL_CONTACT] > 0.5
        leg[fk.S_TOE_CONTACT] = leg[fk.S_TOE_CONTACT] > 0.5
        legs.append(LegSensors(*leg))
    strike = values[fk.S_HEEL_STRIKE] > 0.5
    return Sensors(left=legs[0], right=legs[1], stance_leg=LEGS[int(values[fk.S_STANCE_LEG])],
                   time_since_heel_strike=values[fk.S_TIME_SINCE_STRIKE], heel_strike=strike,
                   heel_strike_leg=LEGS[int(values[fk.S_HEEL_STRIKE_LEG])])


def check_packed_shape(packed) -> None:
    """Raise CpgInputError unless packed is a float64 array of shape (N_SENSORS,).

    The values are checked by the kernels (check_sensors), see raise_for_status.
    """
    if (not isinstance(packed, np.ndarray) or packed.shape != (fk.N_SENSORS,)
            or packed.dtype != np.float64):
        raise CpgInputError(f'packed sensors must be a float64 array of shape '
                            f'({fk.N_SENSORS},), got {packed!r}')


def raise_for_status(status: int, packed: np.ndarray) -> None:
    """Raise CpgInputError for a check_sensors code of a kernel (nothing when OK)."""
    if status in SENSOR_ERRORS:
        raise CpgInputError(f'{SENSOR_ERRORS[status]}: {packed.tolist()}')


class CompiledCore:
    """Scratch arrays and state transfer for the compiled step of one Cpg."""

    def __init__(self) -> None:
        self.constants = np.zeros(fk.N_CONSTANTS)
        self.memory = np.zeros(fk.N_MEMORY)
        self.b = np.zeros(30)
        self.saved = np.zeros(30)
        self.out = np.zeros(fk.N_COMMANDS)
        self.sensors = np.zeros(fk.N_SENSORS)

    def load(self, state) -> None:
        """Copy a CpgState's non-array part into the memory array."""
        ext, td, sw = state.knee_extending, state.touchdown, state.swing_match
        self.memory[:] = (state.stance_leg, ext[0], ext[1], td[0][0], td[0][1], td[1][0],
                          td[1][1], state.hip_factor, state.last_stance_rate,
                          state.push_off_latched, state.push_off_level, state.swinging[0],
                          state.swinging[1], sw[0][0], sw[0][1], sw[1][0], sw[1][1])

    def store(self, state) -> None:
        """Copy the memory array back into a CpgState (lists kept, updated in place)."""
        (stance, left_gate, right_gate, left_0, left_1, right_0, right_1, state.hip_factor,
         state.last_stance_rate, latched, state.push_off_level, left_swinging,
         right_swinging, sw_left_0, sw_left_1, sw_right_0, sw_right_1) = self.memory.tolist()
        state.stance_leg = int(stance)
        state.swinging[:] = (left_swinging != 0.0, right_swinging != 0.0)
        state.swing_match = [[sw_left_0, sw_left_1], [sw_right_0, sw_right_1]]
        state.push_off_latched = latched != 0.0
        state.knee_extending[:] = (left_gate != 0.0, right_gate != 0.0)
        state.touchdown = [[left_0, left_1], [right_0, right_1]]

    def commands(self) -> JointCommands:
        """JointCommands (copies) of the last kernel output."""
        out = self.out[fk.C_EQUILIBRIUM:fk.C_STIFFNESS + 6].copy()
        return JointCommands(equilibrium=out[:6], stiffness=out[6:])

    def unit_outputs(self) -> list[float]:
        """The twelve unit outputs (E units, then S states) of the last kernel output."""
        return self.out[fk.C_UNIT:fk.C_ACTIVATION + 6].tolist()
