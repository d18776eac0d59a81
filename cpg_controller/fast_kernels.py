"""Compiled per-period arithmetic of the CPG controller on flat float arrays (numba, cached).

The same equations as kinematics.leg_pose, assembly.SensorAssembler, reference.py and
network.Cpg (which stay the reference, pure Python), in the same order of operations, on
three flat arrays whose layouts are the named offsets below:

- packed sensors (N_SENSORS): per leg LEG_SIZE values at LEG_BASE[leg] + S_* (the fields of
  signals.LegSensors, contact flags 1.0 / 0.0), then the step's stance leg, time since heel
  strike (s), heel-strike flag and heel-strike leg;
- raw topic values (N_RAW): joint_states position (rad) and velocity (rad/s) in JOINT_NAMES
  order, odom hip x, y (m), pitch (rad) and pitch rate (rad/s), foot_contacts flags and
  normal forces (N) in CONTACT_NAMES order, then the leg geometry (m) and slope (rad);
- controller memory (N_MEMORY): the non-array part of network.CpgState;
- constants (N_CONSTANTS): network.NetworkConstants and the parameters the step reads.

Kernels return a status (OK or one of the BAD_* / DIVERGED codes) instead of raising, and
change nothing when the status is not OK (DIVERGED: as the reference, the heel-strike and
gate updates stay and the network state is restored). The layouts live in this file because
numba bakes global constants into its on-disk cache, which is refreshed when this file
changes.

The RK4 is kernels.rk4_substeps with the system matrix S = [A | B] in compressed rows
(sparse_rows): it skips the products with S's zeros (about nine in ten) and keeps the order
of the others, so every sum, hence every result, is the dense kernel's.
"""

import math

from numba import njit
from walker_sim import kernel_cache  # noqa: F401 (numba's cache keyed by all kernel sources)
import numpy as np



def _offsets(*sizes):
    """Start index of each of consecutive blocks of the given sizes, then the total."""
    starts, total = [], 0
    for size in sizes:
        starts.append(total)
        total += size
    return (*starts, total)


OK, BAD_JOINTS, BAD_ODOM, BAD_CONTACTS, BAD_SENSORS, BAD_LEG, BAD_TIME, DIVERGED = range(8)

# Packed sensors: one leg's fields (signals.LegSensors order), two legs, then the step's.
(S_HIP_ANGLE, S_KNEE_ANGLE, S_ANKLE_ANGLE, S_HIP_RATE, S_KNEE_RATE, S_ANKLE_RATE,
 S_THIGH_ANGLE, S_SHANK_ANGLE, S_THIGH_RATE, S_HEEL_CONTACT, S_TOE_CONTACT,
 S_NORMAL_FORCE, S_HEEL_HEIGHT, S_TOE_HEIGHT, LEG_SIZE) = _offsets(*[1] * 14)
LEG_BASE = (0, LEG_SIZE)
S_STANCE_LEG, S_TIME_SINCE_STRIKE, S_HEEL_STRIKE, S_HEEL_STRIKE_LEG, N_SENSORS = range(
    2 * LEG_SIZE, 2 * LEG_SIZE + 5)

# Raw topic values.
(R_POSITION, R_VELOCITY, R_HIP_X, R_HIP_Y, R_PITCH, R_PITCH_RATE, R_FLAGS, R_FORCES,
 R_THIGH, R_SHANK, R_HEEL, R_TOE, R_SLOPE, N_RAW) = _offsets(6, 6, 1, 1, 1, 1, 4, 4,
                                                           1, 1, 1, 1, 1)

# Controller memory: stance leg, knee gates, touchdown lags (leg, lag), washout, heel-off
# burst (latch 1.0 / 0.0, level), swing role at the previous step (per leg, 1.0 / 0.0) and
# the swing ankle's toe-off match lags (leg, lag).
(M_STANCE_LEG, M_KNEE_EXTENDING, M_TOUCHDOWN, M_HIP_FACTOR, M_LAST_STANCE_RATE,
 M_PUSH_LATCHED, M_PUSH_LEVEL, M_SWINGING, M_SWING_MATCH, N_MEMORY) = _offsets(
    1, 2, 4, 1, 1, 1, 1, 2, 4)

# Constants: per-neuron (12), per-joint (6), per-role (3) blocks, the hip cycle, scalars.
(K_TONIC, K_INV_TAU_R, K_OUTPUT_GAIN, K_OFFSET, K_EQ_MIN, K_EQ_MAX, K_STIFF_MIN,
 K_STIFF_MAX, K_MODULATION, K_ANKLE_OFFSET, K_ANKLE_STIFFNESS, K_RESET_CYCLE,
 K_HIP_RATE_TO_NEURON, K_ANKLE_RATE_TO_NEURON, K_KNEE_FLEXION_DRIVE, K_KNEE_EXTENSION_DRIVE,
 K_CLEARANCE_REFERENCE, K_KNEE_CLEARANCE_GAIN, K_ANKLE_CLEARANCE_GAIN, K_KNEE_EXTENSION_DELAY,
 K_KNEE_EXTENSION_ANGLE, K_KNEE_EXTENSION_RATE, K_HIP_RATE_TO_EQ, K_ANKLE_RATE_TO_EQ,
 K_LEVEL_GAIN, K_LEVEL_ANGLE, K_HIP_STIFFNESS, K_KNEE_STIFFNESS, K_DORSIFLEXION_STIFFNESS,
 K_DORSIFLEXION_RATE_STIFFNESS, K_PUSH_OFFSET, K_PUSH_STIFFNESS, K_PUSH_HEIGHT, K_PUSH_KNEE,
 K_HEEL_PUSH_OFFSET, K_HEEL_PUSH_STIFFNESS, K_HEEL_PUSH_TAU, K_HEEL_OFF_HEIGHT,
 K_STIFFNESS_EXPONENT, K_TOUCHDOWN_TAU, K_TOUCHDOWN_GAIN, K_RESET_STRENGTH, K_HIP_TONIC,
 K_WASHOUT_GAIN, K_WASHOUT_REFERENCE_RATE, K_MAX_SUBSTEP, K_HIP_SWING_FLEXION,
 K_SWING_MATCH_GAIN, K_SWING_MATCH_TAU,
 N_CONSTANTS) = _offsets(12, 12, 6, 6, 6, 6, 6, 6, 6, 3, 3, 8, *[1] * 37)

# Command block written by cpg_commands: equilibria, stiffnesses, unit outputs, S states.
C_EQUILIBRIUM, C_STIFFNESS, C_UNIT, C_ACTIVATION, N_COMMANDS = _offsets(6, 6, 6, 6)
STANCE, TRAILING, SWING = 0, 1, 2


def sparse_rows(system: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Compressed rows of a matrix: (row starts (n + 1) then column indices, values)."""
    rows, cols = np.nonzero(system)
    starts = np.searchsorted(rows, np.arange(system.shape[0] + 1))
    return np.concatenate((starts, cols)).astype(np.int64), system[rows, cols].copy()


@njit(cache=True)
def _sparse_rhs(index, values, b, x, z, out):
    n = x.shape[0]
    for i in range(n):
        z[i] = x[i]
    for i in range(z.shape[0] - n):
        z[n + i] = x[i] if x[i] > 0.0 else 0.0
    for r in range(n):
        acc = b[r]
        for e in range(index[r], index[r + 1]):
            acc += values[e] * z[index[n + 1 + e]]
        out[r] = acc


@njit(cache=True)
def rk4_sparse(index, values, b, x, h, substeps, work):
    """kernels.rk4_substeps with S as sparse_rows(S): x advanced in place, same sums."""
    n = x.shape[0]
    k1, k2, k3, k4, trial = work[0, :n], work[1, :n], work[2, :n], work[3, :n], work[4, :n]
    z = work[5]
    for _ in range(substeps):
        _sparse_rhs(index, values, b, x, z, k1)
        for i in range(n):
            trial[i] = x[i] + 0.5 * h * k1[i]
        _sparse_rhs(index, values, b, trial, z, k2)
        for i in range(n):
            trial[i] = x[i] + 0.5 * h * k2[i]
        _sparse_rhs(index, values, b, trial, z, k3)
        for i in range(n):
            trial[i] = x[i] + h * k3[i]
        _sparse_rhs(index, values, b, trial, z, k4)
        for i in range(n):
            x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])


@njit(cache=True)
def _all_finite(values, start, stop):
    for i in range(start, stop):
        if not math.isfinite(values[i]):
            return False
    return True


@njit(cache=True)
def _height(x, y, slope):
    return y * math.cos(slope) + x * math.sin(slope)


@njit(cache=True)
def _fill_leg(raw, leg, out):
    """One leg's packed sensors from raw values (kinematics.leg_pose, assembly._fill_leg)."""
    base, j = LEG_BASE[leg], 3 * leg
    hip, knee, ankle = raw[R_POSITION + j], raw[R_POSITION + j + 1], raw[R_POSITION + j + 2]
    thigh = raw[R_PITCH] + hip
    shank = thigh - knee
    foot = shank + ankle
    ankle_x = raw[R_HIP_X] + raw[R_THIGH] * math.sin(thigh) + raw[R_SHANK] * math.sin(shank)
    ankle_y = raw[R_HIP_Y] - raw[R_THIGH] * math.cos(thigh) - raw[R_SHANK] * math.cos(shank)
    cos_f, sin_f = math.cos(foot), math.sin(foot)
    heel_x, heel_y = ankle_x - raw[R_HEEL] * cos_f, ankle_y - raw[R_HEEL] * sin_f
    toe_x, toe_y = ankle_x + raw[R_TOE] * cos_f, ankle_y + raw[R_TOE] * sin_f
    out[base + S_HIP_ANGLE], out[base + S_KNEE_ANGLE], out[base + S_ANKLE_ANGLE] = (
        hip, knee, ankle)
    for k in range(3):
        out[base + S_HIP_RATE + k] = raw[R_VELOCITY + j + k]
    out[base + S_THIGH_ANGLE], out[base + S_SHANK_ANGLE] = thigh, shank
    out[base + S_THIGH_RATE] = raw[R_PITCH_RATE] + raw[R_VELOCITY + j]
    out[base + S_HEEL_CONTACT] = 1.0 if raw[R_FLAGS + 2 * leg] > 0.5 else 0.0
    out[base + S_TOE_CONTACT] = 1.0 if raw[R_FLAGS + 2 * leg + 1] > 0.5 else 0.0
    out[base + S_NORMAL_FORCE] = raw[R_FORCES + 2 * leg] + raw[R_FORCES + 2 * leg + 1]
    out[base + S_HEEL_HEIGHT] = _height(heel_x, heel_y, raw[R_SLOPE])
    out[base + S_TOE_HEIGHT] = _height(toe_x, toe_y, raw[R_SLOPE])


@njit(cache=True)
def assemble(raw, out, stance, since, strike):
    """Packed sensors from raw topic values; status OK or BAD_* (out unchanged then).

    Args:
        raw: raw topic values (R_* layout).
        out: packed sensors to fill (N_SENSORS).
        stance: stance leg (0 left, 1 right), the heel strike's leg when strike.
        since: time since the latest heel strike (s).
        strike: whether a heel strike is consumed in this step.
    """
    if not _all_finite(raw, R_POSITION, R_HIP_X):
        return BAD_JOINTS
    if not _all_finite(raw, R_HIP_X, R_FLAGS):
        return BAD_ODOM
    if not _all_finite(raw, R_FLAGS, R_THIGH):
        return BAD_CONTACTS
    _fill_leg(raw, 0, out)
    _fill_leg(raw, 1, out)
    out[S_STANCE_LEG], out[S_TIME_SINCE_STRIKE] = stance, since
    out[S_HEEL_STRIKE] = 1.0 if strike else 0.0
    out[S_HEEL_STRIKE_LEG] = stance if strike else 0.0
    return OK


@njit(cache=True)
def check_sensors(sensors):
    """Status of packed sensors: finite, legs 0 or 1, time since heel strike >= 0."""
    if not _all_finite(sensors, 0, N_SENSORS):
        return BAD_SENSORS
    for slot in (S_STANCE_LEG, S_HEEL_STRIKE_LEG):
        if sensors[slot] != 0.0 and sensors[slot] != 1.0:
            return BAD_LEG
    if sensors[S_TIME_SINCE_STRIKE] < 0.0:
        return BAD_TIME
    return OK


@njit(cache=True)
def _roles(sensors, stance, roles):
    for leg in range(2):
        base = LEG_BASE[leg]
        if leg == stance:
            roles[leg] = STANCE
        elif sensors[base + S_HEEL_CONTACT] > 0.5 or sensors[base + S_TOE_CONTACT] > 0.5:
            roles[leg] = TRAILING
        else:
            roles[leg] = SWING


@njit(cache=True)
def _reset_hips(k, x, stance, strength, u_e):
    """Network._reset_hips: move the hip pair towards the cycle at the reset phase."""
    scale = k[K_HIP_TONIC] * u_e
    c = np.empty(8)
    for i in range(8):
        c[i] = k[K_RESET_CYCLE + i] * scale
    # swing = c[0, 1, 4, 5], stance = its mirror c[1, 0, 5, 4]; neurons 0, 1 left, 6, 7 right
    if stance == 0:
        target = (c[1], c[0], c[0], c[1], c[5], c[4], c[4], c[5])
    else:
        target = (c[0], c[1], c[1], c[0], c[4], c[5], c[5], c[4])
    dst = (0, 1, 6, 7, 12, 13, 18, 19)
    for i in range(8):
        x[dst[i]] += strength * (target[i] - x[dst[i]])


@njit(cache=True)
def _on_heel_strike(k, x, mem, sensors, u_e):
    """Network._on_heel_strike on packed arrays."""
    leg = int(sensors[S_HEEL_STRIKE_LEG])
    mem[M_STANCE_LEG] = leg
    _reset_hips(k, x, leg, k[K_RESET_STRENGTH], u_e)
    mem[M_KNEE_EXTENDING + leg], mem[M_KNEE_EXTENDING + 1 - leg] = 1.0, 0.0
    ankle = 3 * leg + 2
    y_f, y_e = max(x[2 * ankle], 0.0), max(x[2 * ankle + 1], 0.0)
    base = k[K_OUTPUT_GAIN + ankle] * (y_f - y_e) + k[K_ANKLE_OFFSET + STANCE]
    offset = k[K_TOUCHDOWN_GAIN] * (sensors[LEG_BASE[leg] + S_ANKLE_ANGLE] - base)
    for i in range(4):
        mem[M_TOUCHDOWN + i] = 0.0
    mem[M_TOUCHDOWN + 2 * leg], mem[M_TOUCHDOWN + 2 * leg + 1] = offset, offset
    mem[M_PUSH_LATCHED], mem[M_PUSH_LEVEL] = 0.0, 0.0
    rate, last = sensors[LEG_BASE[leg] + S_THIGH_RATE], mem[M_LAST_STANCE_RATE]
    if math.isfinite(last):
        eps = -k[K_WASHOUT_GAIN] * (rate - last)
        mem[M_HIP_FACTOR] = 1.0 + min(0.5, max(-0.5, eps))
        a = k[K_WASHOUT_REFERENCE_RATE]
        mem[M_LAST_STANCE_RATE] = rate if a == 1.0 else last + a * (rate - last)
    else:
        mem[M_LAST_STANCE_RATE] = rate


@njit(cache=True)
def _swing_base(k, x, sensors, leg):
    """feedback.swing_base: the swing ankle's program before its match and rate term."""
    ankle = 3 * leg + 2
    y = max(x[2 * ankle], 0.0) - max(x[2 * ankle + 1], 0.0)
    base = k[K_OUTPUT_GAIN + ankle] * y + k[K_OFFSET + ankle] + k[K_ANKLE_OFFSET + SWING]
    return base + k[K_LEVEL_GAIN] * (k[K_LEVEL_ANGLE] - sensors[LEG_BASE[leg] + S_SHANK_ANGLE]
                                     - base)


@njit(cache=True)
def _on_swing_start(k, x, mem, sensors, roles):
    """Network._on_swing_start: a leg entering the swing role starts its toe-off match."""
    for leg in range(2):
        swinging = roles[leg] == SWING
        if swinging and mem[M_SWINGING + leg] == 0.0:
            base = _swing_base(k, x, sensors, leg)
            offset = k[K_SWING_MATCH_GAIN] * (sensors[LEG_BASE[leg] + S_ANKLE_ANGLE] - base)
            mem[M_SWING_MATCH + 2 * leg], mem[M_SWING_MATCH + 2 * leg + 1] = offset, offset
        mem[M_SWINGING + leg] = 1.0 if swinging else 0.0


@njit(cache=True)
def _update_knee_gate(k, mem, sensors, stance):
    other = 1 - stance
    if mem[M_KNEE_EXTENDING + other] != 0.0:
        return
    inter_leg = (sensors[LEG_BASE[other] + S_THIGH_ANGLE]
                 - sensors[LEG_BASE[stance] + S_THIGH_ANGLE])
    if (sensors[S_TIME_SINCE_STRIKE] >= k[K_KNEE_EXTENSION_DELAY]
            and inter_leg > k[K_KNEE_EXTENSION_ANGLE]):
        mem[M_KNEE_EXTENDING + other] = 1.0


@njit(cache=True)
def _neuron_inputs(k, mem, sensors, roles, u_e, b):
    """feedback.neuron_inputs times 1 / tau_r into b[:12] (the held RK4 input)."""
    inputs = np.empty(12)
    for i in range(12):
        inputs[i] = k[K_TONIC + i] * u_e
    for leg in range(2):
        base, hip_f, knee_f, ankle_f = LEG_BASE[leg], 6 * leg, 6 * leg + 2, 6 * leg + 4
        hip_rate, ankle_rate = sensors[base + S_HIP_RATE], sensors[base + S_ANKLE_RATE]
        inputs[hip_f] -= k[K_HIP_RATE_TO_NEURON] * hip_rate
        inputs[hip_f + 1] += k[K_HIP_RATE_TO_NEURON] * hip_rate
        inputs[ankle_f] -= k[K_ANKLE_RATE_TO_NEURON] * ankle_rate
        inputs[ankle_f + 1] += k[K_ANKLE_RATE_TO_NEURON] * ankle_rate
        flexing = roles[leg] != STANCE and mem[M_KNEE_EXTENDING + leg] == 0.0
        if flexing:
            inputs[knee_f] += k[K_KNEE_FLEXION_DRIVE] * u_e
        else:
            inputs[knee_f + 1] += k[K_KNEE_EXTENSION_DRIVE] * u_e
        if roles[leg] == SWING:
            shortfall = max(0.0, k[K_CLEARANCE_REFERENCE] - sensors[base + S_TOE_HEIGHT])
            if flexing:
                inputs[knee_f] += k[K_KNEE_CLEARANCE_GAIN] * shortfall
            inputs[ankle_f] += k[K_ANKLE_CLEARANCE_GAIN] * shortfall
    for i in range(12):
        b[i] = inputs[i] * k[K_INV_TAU_R + i]


@njit(cache=True)
def _push_off(k, sensors, roles):
    """feedback.push_off_active."""
    if k[K_PUSH_OFFSET] == 0.0:
        return False
    for leg in range(2):
        if roles[leg] == SWING:
            base = LEG_BASE[leg]
            return (sensors[base + S_KNEE_ANGLE] <= k[K_PUSH_KNEE]
                    and sensors[base + S_HEEL_HEIGHT] < k[K_PUSH_HEIGHT])
    return False


@njit(cache=True)
def _update_heel_off_push(k, mem, sensors, stance, dt):
    """feedback.update_heel_off_push (with feedback.heel_off)."""
    if k[K_HEEL_PUSH_OFFSET] == 0.0 and k[K_HEEL_PUSH_STIFFNESS] == 0.0:
        return
    base = LEG_BASE[stance]
    if (sensors[base + S_TOE_CONTACT] > 0.5 and not sensors[base + S_HEEL_CONTACT] > 0.5
            and sensors[base + S_HEEL_HEIGHT] >= k[K_HEEL_OFF_HEIGHT]):
        mem[M_PUSH_LATCHED] = 1.0
    target = 1.0 if mem[M_PUSH_LATCHED] != 0.0 else 0.0
    tau = k[K_HEEL_PUSH_TAU]
    if tau > 0.0:
        mem[M_PUSH_LEVEL] = target + (mem[M_PUSH_LEVEL] - target) * math.exp(-dt / tau)
    else:
        mem[M_PUSH_LEVEL] = target


@njit(cache=True)
def _equilibria(k, x, mem, sensors, roles, push, out):
    """feedback.equilibria into out[C_EQUILIBRIUM:], the unit outputs into out[C_UNIT:]."""
    e = out[C_EQUILIBRIUM:C_EQUILIBRIUM + 6]
    for j in range(6):
        y = max(x[2 * j], 0.0) - max(x[2 * j + 1], 0.0)
        out[C_UNIT + j] = y
        e[j] = k[K_OUTPUT_GAIN + j] * y + k[K_OFFSET + j]
    hip_factor = mem[M_HIP_FACTOR]
    for leg in range(2):
        base, hip, knee, ankle = LEG_BASE[leg], 3 * leg, 3 * leg + 1, 3 * leg + 2
        if sensors[base + S_KNEE_RATE] < 0.0:
            e[knee] -= k[K_KNEE_EXTENSION_RATE] * sensors[base + S_KNEE_RATE]
        e[hip] += ((hip_factor - 1.0) * k[K_OUTPUT_GAIN + hip] * out[C_UNIT + hip]
                     - k[K_HIP_RATE_TO_EQ] * sensors[base + S_HIP_RATE])
        role = roles[leg]
        if role != STANCE and mem[M_KNEE_EXTENDING + leg] == 0.0:
            e[hip] += k[K_HIP_SWING_FLEXION]
        value = e[ankle] + k[K_ANKLE_OFFSET + role]
        if role == STANCE:
            value += mem[M_TOUCHDOWN + 2 * leg + 1]
            if push:
                value += k[K_PUSH_OFFSET]
            if mem[M_PUSH_LEVEL] != 0.0:
                value += k[K_HEEL_PUSH_OFFSET] * mem[M_PUSH_LEVEL]
        elif role == SWING:
            value = _swing_base(k, x, sensors, leg) + mem[M_SWING_MATCH + 2 * leg + 1]
        e[ankle] = value - k[K_ANKLE_RATE_TO_EQ] * sensors[base + S_ANKLE_RATE]
    for j in range(6):
        e[j] = min(max(e[j], k[K_EQ_MIN + j]), k[K_EQ_MAX + j])


@njit(cache=True)
def _stiffnesses(k, x, mem, sensors, roles, push, u_s, out):
    """feedback.stiffnesses into out[C_STIFFNESS:], the S states into out[C_ACTIVATION:]."""
    level = u_s ** k[K_STIFFNESS_EXPONENT]
    s = out[C_STIFFNESS:C_STIFFNESS + 6]
    for j in range(6):
        out[C_ACTIVATION + j] = x[24 + j]
        s[j] = 1.0 + k[K_MODULATION + j] * x[24 + j]
    for leg in range(2):
        base, ankle, role = LEG_BASE[leg], 3 * leg + 2, roles[leg]
        s[3 * leg] *= k[K_HIP_STIFFNESS] * level
        s[3 * leg + 1] *= k[K_KNEE_STIFFNESS] * level
        s[ankle] *= k[K_ANKLE_STIFFNESS + role] * level
        on_ground = (sensors[base + S_HEEL_CONTACT] > 0.5
                     or sensors[base + S_TOE_CONTACT] > 0.5)
        if role == STANCE and on_ground:
            s[ankle] += (k[K_DORSIFLEXION_STIFFNESS] * max(0.0, sensors[base + S_ANKLE_ANGLE])
                         + k[K_DORSIFLEXION_RATE_STIFFNESS]
                         * max(0.0, sensors[base + S_ANKLE_RATE]))
            if push:
                s[ankle] += k[K_PUSH_STIFFNESS]
            if mem[M_PUSH_LEVEL] != 0.0:
                s[ankle] += k[K_HEEL_PUSH_STIFFNESS] * mem[M_PUSH_LEVEL]
    for j in range(6):
        s[j] = min(max(s[j], k[K_STIFF_MIN + j]), k[K_STIFF_MAX + j])


@njit(cache=True)
def cpg_commands(k, x, mem, sensors, u_s, out):
    """Cpg.output on packed arrays: commands of the state for these sensors (no step).

    Returns:
        OK, or a check_sensors code (out unchanged then).
    """
    status = check_sensors(sensors)
    if status != OK:
        return status
    roles = np.empty(2, np.int64)
    _roles(sensors, int(sensors[S_STANCE_LEG]), roles)
    push = _push_off(k, sensors, roles)
    _equilibria(k, x, mem, sensors, roles, push, out)
    _stiffnesses(k, x, mem, sensors, roles, push, u_s, out)
    return OK


@njit(cache=True)
def cpg_step(k, index, values, b, x, mem, sensors, u_e, u_s, dt, work, saved, out):
    """Cpg.step on packed arrays; status OK, a check_sensors code or DIVERGED.

    index, values: the system matrix as sparse_rows; b is the held input (30, its S rows
    zero), work rk4_sparse's scratch, saved a (30,) scratch; x and mem are updated in place
    and out receives the commands.
    """
    status = check_sensors(sensors)
    if status != OK:
        return status
    if sensors[S_HEEL_STRIKE] > 0.5:
        _on_heel_strike(k, x, mem, sensors, u_e)
    stance = int(sensors[S_STANCE_LEG])
    mem[M_STANCE_LEG] = stance
    roles = np.empty(2, np.int64)
    _roles(sensors, stance, roles)
    _on_swing_start(k, x, mem, sensors, roles)
    _update_knee_gate(k, mem, sensors, stance)
    _neuron_inputs(k, mem, sensors, roles, u_e, b)
    substeps = max(1, math.ceil(dt / k[K_MAX_SUBSTEP]))
    saved[:] = x
    rk4_sparse(index, values, b, x, dt / substeps, substeps, work)
    if not math.isfinite(np.sum(x)):
        x[:] = saved
        return DIVERGED
    for start, tau in ((M_TOUCHDOWN, k[K_TOUCHDOWN_TAU]), (M_SWING_MATCH, k[K_SWING_MATCH_TAU])):
        decay = math.exp(-dt / tau)
        for leg in range(2):  # exact solution of two cascaded lags over dt
            lag = start + 2 * leg
            mem[lag + 1] = decay * (mem[lag + 1] + mem[lag] * dt / tau)
            mem[lag] *= decay
    _update_heel_off_push(k, mem, sensors, stance, dt)
    return cpg_commands(k, x, mem, sensors, u_s, out)
