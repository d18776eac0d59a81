"""The twelve-unit CPG: named state, heel-strike entrainment and the fixed-step integrator.

State (30 numbers, see CpgState): for each of the six joints (JOINT_NAMES order) a
half-centre E unit of two neurons (flexor, extensor) with membrane u and adaptation v
(oscillators.py), and one S unit s_j:

    tau_r,j / r  du/dt = -u - beta v + C_e y + input        (y = max(0, u))
    tau_a,j / r  dv/dt = -v + y                             (r = u_s ** rhythm_exponent)
    tau_s        ds/dt = -s + sigma_j (y_f + y_e)_j / u_e + C_s s

C_e holds the flexor-extensor inhibition -w_fe inside each unit, the left-right hip
inhibition -w_lr (flexor to flexor, extensor to extensor: anti-phase hips) and the
ipsilateral hip -> knee and hip -> ankle excitation (flexor to flexor, extensor to
extensor). C_s holds the positive hip left-right coupling and the ipsilateral hip -> knee,
hip -> ankle couplings, so stiffnesses of a limb rise and fall in proportion. S units are
driven by co-activation (y_f + y_e), which is in phase for anti-phase hips. Inputs and
outputs: feedback.py.

u_e multiplies every tonic and programmed drive, so with feedback off the E states, and so
the equilibrium amplitudes, scale with u_e exactly (the equations are positively
homogeneous). u_s multiplies stiffness levels (u_s ** stiffness_exponent) and shortens every
E time constant by u_s ** rhythm_exponent, so the rhythm scales with it; with the exponent
0.5 the CPG's frequency follows a spring-mass leg's sqrt(k).

Entrainment at heel strike (Taga-style phase reset): the hip pair's state moves by a
fraction reset_strength towards its isolated limit cycle at phase reset_phase for the new
swing leg (the stance hip gets the mirrored half); the knee gates close; the new stance
ankle's equilibrium offset is set so that it matches the sensed ankle angle, then decays
through two cascaded lags (S-shaped, like the stand-in's smoothstep); and the hip washout
factor becomes 1 - washout_gain (w_k - r_k), w the stance thigh's rate just after impact and
r its remembered reference, which then moves a fraction a = washout_reference_rate towards
w_k: with a = 1, r_k = w_{k-1} (a step-to-step difference, a discrete derivative); with
a < 1, r is a running mean of w and the term acts on the deviation of this step's rate from
it (proportional, without the one-step delay). Either way it is zero on a periodic gait.

Integration: classical RK4 at the control period with inputs held over the step (zero-order
hold, as the simulator holds the commands). Measured on the hip pair at 2 ms against a 0.2 ms
reference, explicit Euler lengthens the period by 1.2e-3 (relative) and RK4 by 1e-4; more to
the point, the knee follower has dt / tau up to 0.4, where Euler's step response is off by
tens of percent and RK4's by well under one, and RK4 stays stable to |lambda| dt = 2.78.
The network is piecewise linear, so one right-hand side is one small matrix product
(kernels.py, compiled); steps longer than 2 / (largest |eigenvalue|) are split into equal RK4 sub-steps.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from cpg_controller import feedback as fb
from cpg_controller.errors import CpgInputError, CpgSetupError
from cpg_controller.kernels import new_work, rk4_substeps
from cpg_controller.oscillators import hip_cycle, HipCycle
from cpg_controller.params import CpgParams
from cpg_controller.signals import ANKLE, FLEXOR, HIP, JointCommands, KNEE, LEFT, leg_index
from cpg_controller.signals import Sensors, STANCE, UNIT_NAMES

N_NEURONS, N_JOINTS = 12, 6
U, V, S = slice(0, 12), slice(12, 24), slice(24, 30)
HIP_PAIR = np.array([fb.neuron(leg, HIP, kind) for leg in (0, 1) for kind in (0, 1)])


@functools.lru_cache(maxsize=32)
def _cached_cycle(tau_rise, tau_adapt, adaptation, inhibition, left_right) -> HipCycle:
    return hip_cycle(tau_rise, tau_adapt, adaptation, inhibition, left_right)


@dataclasses.dataclass
class CpgState:
    """Everything the CPG remembers between steps.

    Attributes:
        x: flat [u (12), v (12), s (6)]; neuron 2 j + k is joint j's flexor (k = 0) or
            extensor (k = 1); use the named views below.
        stance_leg: index of the leg of the latest heel strike (0 left, 1 right).
        knee_extending: per leg, whether its knee-extension gate is open.
        touchdown: per leg, the two cascaded touchdown-offset lags (rad).
        hip_factor: hip amplitude factor 1 + eps from the washout.
        last_stance_rate: the washout's reference stance thigh rate (rad/s): the rate just
            after the previous heel strike, or their running mean; NaN before the first.
    """

    x: np.ndarray
    stance_leg: int = LEFT
    knee_extending: list = dataclasses.field(default_factory=lambda: [True, True])
    touchdown: list = dataclasses.field(default_factory=lambda: [[0.0, 0.0], [0.0, 0.0]])
    hip_factor: float = 1.0
    last_stance_rate: float = math.nan

    @property
    def membrane(self) -> np.ndarray:
        """u, shape (6 joints, 2 neurons), a view."""
        return self.x[U].reshape(N_JOINTS, 2)

    @property
    def adaptation(self) -> np.ndarray:
        """v, shape (6 joints, 2 neurons), a view."""
        return self.x[V].reshape(N_JOINTS, 2)

    @property
    def stiffness_activation(self) -> np.ndarray:
        """s, shape (6,), a view."""
        return self.x[S]

    def copy(self) -> 'CpgState':
        """An independent copy."""
        return dataclasses.replace(self, x=self.x.copy(),
                                   touchdown=[list(lag) for lag in self.touchdown],
                                   knee_extending=list(self.knee_extending))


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
                f = fb.neuron(leg, joint, FLEXOR)
                c[f, f + 1] = c[f + 1, f] = -per_type[joint].mutual_inhibition
            for kind in (0, 1):
                hip = fb.neuron(leg, HIP, kind)
                c[fb.neuron(leg, KNEE, kind), hip] = p.knee.hip_coupling
                c[fb.neuron(leg, ANKLE, kind), hip] = p.ankle.hip_coupling
                c[hip, fb.neuron(1 - leg, HIP, kind)] = -p.hip.left_right_inhibition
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


class Cpg:
    """Twelve coupled unit oscillators producing joint equilibria and stiffnesses."""

    def __init__(self, params: CpgParams | None = None, stance_leg: str = 'left') -> None:
        """Build the network and put it on its limit cycle.

        Args:
            params: the parameters (defaults: CpgParams()).
            stance_leg: leg assumed in stance before the first heel strike.

        Raises:
            CpgSetupError: the hip units do not oscillate.
        """
        self.params = params if params is not None else CpgParams()
        h = self.params.hip
        self.cycle = _cached_cycle(h.tau_rise, h.tau_adapt, h.adaptation,
                                   h.mutual_inhibition, h.left_right_inhibition)
        self.constants = NetworkConstants(self.params)
        self._drive_key = None
        self._inputs = np.zeros(N_NEURONS)
        self._b = np.zeros(30)
        self._saved = np.zeros(30)
        self._work = new_work(30, N_NEURONS)
        self.reset(stance_leg)

    def set_params(self, params: CpgParams) -> None:
        """Replace the parameters and keep the state (for continuation in a running walk).

        Args:
            params: the new parameters.

        Raises:
            CpgSetupError: params is not a CpgParams or its hip units do not oscillate; the
                controller is then unchanged.
        """
        if not isinstance(params, CpgParams):
            raise CpgSetupError(f'params must be a CpgParams, got {type(params).__name__}')
        h = params.hip
        cycle = _cached_cycle(h.tau_rise, h.tau_adapt, h.adaptation, h.mutual_inhibition,
                              h.left_right_inhibition)
        self.params, self.cycle = params, cycle
        self.constants = NetworkConstants(params)
        self._drive_key = None

    def reset(self, stance_leg: str = 'left', u_e: float | None = None) -> None:
        """Put the hips on the limit cycle at the reset phase, everything else at rest."""
        u_e = self.params.drive.u_e_nominal if u_e is None else u_e
        self.state = CpgState(x=np.zeros(30), stance_leg=leg_index(stance_leg))
        self.state.knee_extending[1 - self.state.stance_leg] = False  # as after heel strike
        self.state.x[fb.neuron(0, KNEE, 0):N_NEURONS:2] += 1e-3  # break the symmetry
        self._reset_hips(1.0, u_e)
        self.unit_outputs = [0.0] * 12

    def _reset_hips(self, strength: float, u_e: float) -> None:
        cycle = self.cycle.state_at(self.params.hip.reset_phase) * (
            self.params.hip.tonic_weight * u_e)
        # The cycle's left hip is the swing hip; the stance hip gets its exact mirror
        # (flexor and extensor swapped), the anti-phase solution.
        swing, stance = cycle[[0, 1, 4, 5]], cycle[[1, 0, 5, 4]]
        pair = (stance, swing) if self.state.stance_leg == LEFT else (swing, stance)
        target = np.array([pair[0][0], pair[0][1], pair[1][0], pair[1][1],
                           pair[0][2], pair[0][3], pair[1][2], pair[1][3]])
        x = self.state.x
        for src, dst in enumerate(np.concatenate((HIP_PAIR, 12 + HIP_PAIR))):
            x[dst] += strength * (target[src] - x[dst])

    def check_drive(self, u_e: float, u_s: float) -> None:
        """Raise CpgInputError unless u_e and u_s are numbers within their ranges."""
        d = self.params.drive
        for name, value, low, high in (('u_e', u_e, d.u_e_min, d.u_e_max),
                                       ('u_s', u_s, d.u_s_min, d.u_s_max)):
            if not isinstance(value, (int, float)) or not low <= value <= high:
                raise CpgInputError(f'{name} = {value!r} is outside [{low}, {high}]')

    def _check_drive(self, u_e: float, u_s: float, dt: float) -> None:
        t = self.params.timing
        self.check_drive(u_e, u_s)
        if not isinstance(dt, (int, float)) or not 0.0 < dt <= t.max_step:
            raise CpgInputError(f'dt = {dt!r} s is outside (0, {t.max_step}]')

    def step(self, sensors: Sensors, u_e: float, u_s: float,
             dt: float | None = None) -> JointCommands:
        """Advance the network by dt with this step's sensors held, and command the joints.

        Args:
            sensors: sensed state at the end of the step (see signals.Sensors).
            u_e: equilibrium drive (-), within the configured range.
            u_s: stiffness and rhythm drive (-), within the configured range.
            dt: step (s); the configured control period when None.

        Returns:
            Equilibria (rad) and stiffnesses (N m/rad) of the six joints.

        Raises:
            CpgInputError: a bad input; the state is then unchanged.
        """
        dt = self.params.timing.control_period if dt is None else dt
        self._check_drive(u_e, u_s, dt)
        sensors.check()
        st = self.state
        if u_e != self.constants.drive_u_e:
            self.constants.set_drive(u_e)
        if sensors.heel_strike:
            self._on_heel_strike(sensors, u_e)
        st.stance_leg = leg_index(sensors.stance_leg)
        roles = fb.leg_roles(sensors, st.stance_leg)
        fb.update_knee_gates(self.constants, sensors, st.stance_leg, st.knee_extending)
        inputs = fb.neuron_inputs(self.constants, sensors, roles, st.knee_extending, u_e,
                                  self._inputs)
        self._integrate(inputs, u_e, u_s, dt)
        tau = self.params.ankle.touchdown_match_tau
        decay = math.exp(-dt / tau)
        for lag in st.touchdown:  # exact solution of two cascaded lags over dt
            lag[1] = decay * (lag[1] + lag[0] * dt / tau)
            lag[0] *= decay
        return self._commands(sensors, roles, u_s)

    def output(self, sensors: Sensors, u_s: float) -> JointCommands:
        """Commands of the current state for these sensors, without advancing time."""
        sensors.check()
        roles = fb.leg_roles(sensors, leg_index(sensors.stance_leg))
        return self._commands(sensors, roles, u_s)

    def _commands(self, sensors: Sensors, roles, u_s: float) -> JointCommands:
        st, c = self.state, self.constants
        y = np.maximum(st.x[U], 0.0)
        unit = (y[0::2] - y[1::2]).tolist()
        activation = st.x[S].tolist()
        eq = fb.equilibria(c, unit, sensors, roles, st.touchdown, st.hip_factor)
        k = fb.stiffnesses(c, activation, sensors, roles, u_s)
        self.unit_outputs = unit + activation
        return JointCommands(equilibrium=eq, stiffness=k)

    def _integrate(self, inputs: np.ndarray, u_e: float, u_s: float, dt: float) -> None:
        key = (u_e, u_s)
        if key != self._drive_key:
            a, bmat = self.constants.linear_system(u_e, u_s)
            self._system = np.hstack((a, bmat))
            # RK4 is stable on the negative real axis up to |lambda| h = 2.78; keep h below
            # 2 / rho for both extreme active sets (all neurons silent, all active).
            active = a.copy()
            active[:, U] += bmat
            rho = max(np.max(np.abs(np.linalg.eigvals(m))) for m in (a, active))
            self._max_substep = 2.0 / rho
            self._inv_tau_r = u_s ** self.constants.rhythm_exponent / self.constants.tau_rise
            self._drive_key = key
        b = self._b
        np.multiply(inputs, self._inv_tau_r, out=b[U])
        x = self.state.x
        substeps = max(1, math.ceil(dt / self._max_substep))
        saved = self._saved
        saved[:] = x
        rk4_substeps(self._system, b, x, dt / substeps, substeps, self._work)
        if not math.isfinite(float(x.sum())):
            x[:] = saved
            raise CpgSetupError(f'the network state diverged over dt = {dt} s; state kept')

    def _on_heel_strike(self, sensors: Sensors, u_e: float) -> None:
        st, p = self.state, self.params
        leg = leg_index(sensors.heel_strike_leg)
        st.stance_leg = leg
        self._reset_hips(p.hip.reset_strength, u_e)
        st.knee_extending[:] = [True, True]
        st.knee_extending[1 - leg] = False
        data = sensors.legs()[leg]
        y = np.maximum(st.x[U], 0.0)
        ankle = 3 * leg + ANKLE
        base = (self.constants.output_gain[ankle] * (y[2 * ankle] - y[2 * ankle + 1])
                + self.constants.ankle_offset[STANCE])
        offset = p.ankle.touchdown_match_gain * float(data.ankle_angle - base)
        st.touchdown = [[0.0, 0.0], [0.0, 0.0]]
        st.touchdown[leg] = [offset, offset]
        rate = data.thigh_rate
        if math.isfinite(st.last_stance_rate):
            eps = -p.hip.washout_gain * (rate - st.last_stance_rate)
            st.hip_factor = 1.0 + min(0.5, max(-0.5, eps))
            a = p.hip.washout_reference_rate
            st.last_stance_rate = rate if a == 1.0 else st.last_stance_rate + a * (
                rate - st.last_stance_rate)
        else:
            st.last_stance_rate = rate

    def unit_output_dict(self) -> dict[str, float]:
        """The twelve unit outputs of the last command, by UNIT_NAMES (dimensionless)."""
        return dict(zip(UNIT_NAMES, self.unit_outputs))
