"""Per-neuron and per-joint constants of the CPG network, built once from CpgParams."""

from __future__ import annotations

import numpy as np

from cpg_controller.params import CpgParams
from cpg_controller.signals import ANKLE, FLEXOR, HIP, KNEE, neuron

N_NEURONS, N_JOINTS = 12, 6
U, S = slice(0, 12), slice(24, 30)


class NetworkConstants:
    """Per-neuron and per-joint arrays built once from CpgParams (units as there)."""

    def __init__(self, p: CpgParams) -> None:
        per_type = (p.hip, p.knee, p.ankle)
        joint = [per_type[j % 3] for j in range(N_JOINTS)]
        twice = lambda name: np.repeat([getattr(t, name) for t in joint], 2)  # noqa: E731
        self.tau_rise, self.tau_adapt = twice('tau_rise'), twice('tau_adapt')
        self.beta, self.tonic = twice('adaptation'), twice('tonic_weight')
        self.output_gain = np.array([t.output_gain for t in joint])
        self.offset = np.array([0.0 if j % 3 == ANKLE else joint[j].offset
                                for j in range(N_JOINTS)])
        self.equilibrium_min = np.array([t.equilibrium_min for t in joint])
        self.equilibrium_max = np.array([t.equilibrium_max for t in joint])
        self.stiffness_min = np.array([t.stiffness_min for t in joint])
        self.stiffness_max = np.array([t.stiffness_max for t in joint])
        su = p.stiffness_units
        self.modulation_list = [su.modulation_hip, su.modulation_knee, su.modulation_ankle] * 2
        self.output_gain_list = self.output_gain.tolist()
        self.equilibrium_min_list = self.equilibrium_min.tolist()
        self.equilibrium_max_list = self.equilibrium_max.tolist()
        self.stiffness_min_list = self.stiffness_min.tolist()
        self.stiffness_max_list = self.stiffness_max.tolist()
        self.offset_list = self.offset.tolist()
        self.coactivation = np.tile(
            [su.coactivation_hip, su.coactivation_knee, su.coactivation_ankle], 2)
        self.tau_s = su.time_constant
        self.coupling_e = self._e_coupling(p)
        self.coupling_s = self._s_coupling(p)
        h, k, a, d = p.hip, p.knee, p.ankle, p.drive
        self.hip_rate_to_neuron, self.hip_rate_to_equilibrium = (h.rate_to_neuron,
                                                                 h.rate_to_equilibrium)
        self.ankle_rate_to_neuron, self.ankle_rate_to_equilibrium = (a.rate_to_neuron,
                                                                     a.rate_to_equilibrium)
        self.knee_flexion_drive = k.flexion_drive * k.tonic_weight
        self.knee_extension_drive = k.extension_drive * k.tonic_weight
        self.knee_extension_delay, self.knee_extension_angle = (k.extension_delay,
                                                                k.extension_inter_leg_angle)
        self.knee_extension_rate = k.extension_rate_to_equilibrium
        self.hip_swing_flexion = h.swing_flexion
        self.knee_clearance_gain, self.ankle_clearance_gain = k.clearance_gain, a.clearance_gain
        self.clearance_reference = k.clearance_reference
        self._ankle_offset_nominal = (a.offset_stance, a.offset_trailing, a.offset_swing)
        self._ankle_drive_gain = (a.drive_gain_stance, a.drive_gain_trailing, 0.0)
        self._u_e_nominal = d.u_e_nominal
        self.set_drive(d.u_e_nominal)
        self.ankle_stiffness = (a.stiffness_stance, a.stiffness_trailing, a.stiffness_swing)
        self.hip_stiffness, self.knee_stiffness = h.stiffness, k.stiffness
        self.level_gain, self.level_angle = a.level_gain, a.level_angle
        self.dorsiflexion_stiffness = a.dorsiflexion_stiffness
        self.push_off = (a.push_off_offset, a.push_off_stiffness, a.push_off_height,
                         a.push_off_knee_angle)
        self.heel_off_push = (a.heel_off_push_offset, a.heel_off_push_stiffness,
                              a.heel_off_push_rise_tau, a.heel_off_height)
        self.dorsiflexion_rate_stiffness = a.dorsiflexion_rate_stiffness
        self.stiffness_exponent, self.rhythm_exponent = (d.stiffness_exponent,
                                                         d.rhythm_exponent)

    def set_drive(self, u_e: float) -> None:
        """Set the drive-dependent ankle offsets (rad) for the equilibrium drive u_e (-)."""
        self.drive_u_e = u_e
        self.ankle_offset = tuple(o + g * (u_e - self._u_e_nominal) for o, g in
                                  zip(self._ankle_offset_nominal, self._ankle_drive_gain))

    @staticmethod
    def _e_coupling(p: CpgParams) -> np.ndarray:
        c = np.zeros((N_NEURONS, N_NEURONS))
        per_type = (p.hip, p.knee, p.ankle)
        for leg in (0, 1):
            for joint in (HIP, KNEE, ANKLE):
                f = neuron(leg, joint, FLEXOR)
                c[f, f + 1] = c[f + 1, f] = -per_type[joint].mutual_inhibition
            for kind in (0, 1):
                hip = neuron(leg, HIP, kind)
                c[neuron(leg, KNEE, kind), hip] = p.knee.hip_coupling
                c[neuron(leg, ANKLE, kind), hip] = p.ankle.hip_coupling
                c[hip, neuron(1 - leg, HIP, kind)] = -p.hip.left_right_inhibition
        return c

    @staticmethod
    def _s_coupling(p: CpgParams) -> np.ndarray:
        su = p.stiffness_units
        c = np.zeros((N_JOINTS, N_JOINTS))
        for leg in (0, 1):
            c[3 * leg + HIP, 3 * (1 - leg) + HIP] = su.hip_left_right
            c[3 * leg + KNEE, 3 * leg + HIP] = su.hip_to_knee
            c[3 * leg + ANKLE, 3 * leg + HIP] = su.hip_to_ankle
        return c

    def linear_system(self, u_e: float, u_s: float) -> tuple[np.ndarray, np.ndarray]:
        """Matrices A (30 x 30), B (30 x 12) with dx/dt = A x + B y + b, y = max(0, u)."""
        rate = u_s ** self.rhythm_exponent
        inv_r, inv_a = rate / self.tau_rise, rate / self.tau_adapt
        a = np.zeros((30, 30))
        b = np.zeros((30, N_NEURONS))
        idx = np.arange(N_NEURONS)
        a[idx, idx] = -inv_r
        a[idx, 12 + idx] = -self.beta * inv_r
        a[12 + idx, 12 + idx] = -inv_a
        b[U] = self.coupling_e * inv_r[:, None]
        b[12 + idx, idx] = inv_a
        a[S, S] = (self.coupling_s - np.eye(N_JOINTS)) / self.tau_s
        for j in range(N_JOINTS):
            b[24 + j, 2 * j:2 * j + 2] = self.coactivation[j] / (self.tau_s * u_e)
        return a, b
