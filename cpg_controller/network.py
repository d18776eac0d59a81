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
outputs: reference.py.

u_e multiplies every tonic and programmed drive, so with feedback off the E states, and so
the equilibrium amplitudes, scale with u_e exactly (the equations are positively
homogeneous). u_s multiplies stiffness levels (u_s ** stiffness_exponent) and shortens every
E time constant by u_s ** rhythm_exponent, so the rhythm scales with it; with the exponent
0.5 the CPG's frequency follows a spring-mass leg's sqrt(k).

Entrainment at heel strike (Taga-style phase reset): the hip pair's state moves by a
fraction reset_strength towards its isolated limit cycle at phase reset_phase for the new
swing leg (the stance hip gets the mirrored half); the knee gates close; the new stance
ankle's equilibrium offset is set so that it matches the sensed ankle angle, then decays
through two cascaded lags (S-shaped, like the stand-in's smoothstep); the heel-off push-off
burst's latch and level return to 0 (reference.py); and the hip washout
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
(kernels.py, compiled); steps longer than 2 / (largest |eigenvalue|) are split into equal
RK4 sub-steps.

Two code paths give the same numbers (test_cpg_fast_path.py): by default a step is one call
of fast_kernels.cpg_step on flat arrays (packed sensors, constants, memory; compiled.py packs
them); Cpg(reference=True) runs the pure-Python step below (reference.py, _on_heel_strike,
_integrate), which defines the equations. step_packed and output_packed take packed sensors
(SensorAssembler.pack) and skip the Sensors objects.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from cpg_controller import fast_kernels as fk
from cpg_controller import reference as fb
from cpg_controller.compiled import check_packed_shape, CompiledCore, pack_constants
from cpg_controller.compiled import pack_sensors, raise_for_status
from cpg_controller.constants import NetworkConstants
from cpg_controller.errors import CpgInputError, CpgSetupError
from cpg_controller.kernels import new_work, rk4_substeps
from cpg_controller.oscillators import hip_cycle, HipCycle
from cpg_controller.params import CpgParams
from cpg_controller.signals import ANKLE, HIP, JointCommands, KNEE, LEFT, leg_index
from cpg_controller.signals import leg_roles, neuron, Sensors, STANCE, SWING, UNIT_NAMES

N_NEURONS, N_JOINTS = 12, 6
U, V, S = slice(0, 12), slice(12, 24), slice(24, 30)
HIP_PAIR = np.array([neuron(leg, HIP, kind) for leg in (0, 1) for kind in (0, 1)])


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
        push_off_latched: whether the stance heel has come off since the latest heel strike
            (the heel-off burst's trigger, reference.py).
        push_off_level: the heel-off burst's level r (0 to 1, first-order towards the latch).
        swinging: per leg, whether it was in the swing role at the previous step.
        swing_match: per leg, the two cascaded lags of the swing ankle's toe-off match (rad).
    """

    x: np.ndarray
    stance_leg: int = LEFT
    knee_extending: list = dataclasses.field(default_factory=lambda: [True, True])
    touchdown: list = dataclasses.field(default_factory=lambda: [[0.0, 0.0], [0.0, 0.0]])
    hip_factor: float = 1.0
    last_stance_rate: float = math.nan
    push_off_latched: bool = False
    push_off_level: float = 0.0
    swinging: list = dataclasses.field(default_factory=lambda: [False, False])
    swing_match: list = dataclasses.field(default_factory=lambda: [[0.0, 0.0], [0.0, 0.0]])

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
                                   knee_extending=list(self.knee_extending),
                                   swinging=list(self.swinging),
                                   swing_match=[list(lag) for lag in self.swing_match])


class Cpg:
    """Twelve coupled unit oscillators producing joint equilibria and stiffnesses."""

    def __init__(self, params: CpgParams | None = None, stance_leg: str = 'left',
                 reference: bool = False) -> None:
        """Build the network and put it on its limit cycle.

        Args:
            params: the parameters (defaults: CpgParams()).
            stance_leg: leg assumed in stance before the first heel strike.
            reference: step with the pure-Python reference code instead of the compiled
                kernels (fast_kernels.py); both give the same commands and states.

        Raises:
            CpgSetupError: the hip units do not oscillate.
        """
        self.params = params if params is not None else CpgParams()
        h = self.params.hip
        self.cycle = _cached_cycle(h.tau_rise, h.tau_adapt, h.adaptation,
                                   h.mutual_inhibition, h.left_right_inhibition)
        self.reference = reference
        self._core = CompiledCore()
        self._set_constants()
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
        self._set_constants()

    def _set_constants(self) -> None:
        self.constants = NetworkConstants(self.params)
        self._core.constants = pack_constants(self.constants, self.params, self.cycle)
        self._packed_u_e = self.constants.drive_u_e
        self._drive_key = None

    def reset(self, stance_leg: str = 'left', u_e: float | None = None) -> None:
        """Put the hips on the limit cycle at the reset phase, everything else at rest."""
        u_e = self.params.drive.u_e_nominal if u_e is None else u_e
        self.state = CpgState(x=np.zeros(30), stance_leg=leg_index(stance_leg))
        self.state.knee_extending[1 - self.state.stance_leg] = False  # as after heel strike
        self.state.x[neuron(0, KNEE, 0):N_NEURONS:2] += 1e-3  # break the symmetry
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
        d, max_step = self.params.drive, self.params.timing.max_step
        if (type(u_e) is float and type(u_s) is float and type(dt) is float
                and d.u_e_min <= u_e <= d.u_e_max and d.u_s_min <= u_s <= d.u_s_max
                and 0.0 < dt <= max_step):
            return  # the common case, checked without building tuples
        self.check_drive(u_e, u_s)
        if not isinstance(dt, (int, float)) or not 0.0 < dt <= max_step:
            raise CpgInputError(f'dt = {dt!r} s is outside (0, {max_step}]')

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
        if self.reference:
            return self._step_reference(sensors, u_e, u_s, dt)
        dt = self.params.timing.control_period if dt is None else dt
        self._check_drive(u_e, u_s, dt)
        sensors.check()
        return self._step_compiled(pack_sensors(sensors, self._core.sensors), u_e, u_s, dt)

    def step_packed(self, sensors: np.ndarray, u_e: float, u_s: float,
                    dt: float | None = None) -> JointCommands:
        """Cpg.step for packed sensors (fast_kernels layout, e.g. SensorAssembler.pack).

        Raises:
            CpgInputError: a bad input; the state is then unchanged.
        """
        dt = self.params.timing.control_period if dt is None else dt
        self._check_drive(u_e, u_s, dt)
        check_packed_shape(sensors)
        return self._step_compiled(sensors, u_e, u_s, dt)

    def kernel_arrays(self, u_e: float, u_s: float) -> tuple:
        """The arrays of fast_kernels.cpg_step at drive (u_e, u_s), for a compiled caller
        that steps the network itself (cpg_walker.loop.fused); call kernel_done after.

        Returns:
            (constants, sparse index, sparse values, b, x, memory, work, saved, out), as
            step_packed passes them; x is the state's own array, memory holds its other part.

        Raises:
            CpgInputError: u_e or u_s outside its range; nothing changes then.
        """
        self.check_drive(u_e, u_s)
        if u_e != self.constants.drive_u_e:
            self.constants.set_drive(u_e)
        self._sync_drive()
        self._update_system(u_e, u_s)
        core = self._core
        core.load(self.state)
        return (core.constants, self._sparse_index, self._sparse_values, core.b,
                self.state.x, core.memory, self._work, core.saved, core.out)

    def kernel_done(self) -> None:
        """Take back the memory array a compiled caller of kernel_arrays has stepped."""
        self._core.store(self.state)
        self._unit_list = None

    def _step_compiled(self, packed: np.ndarray, u_e: float, u_s: float,
                       dt: float) -> JointCommands:
        core, st, previous = self._core, self.state, self.constants.drive_u_e
        if u_e != previous:
            self.constants.set_drive(u_e)
        self._sync_drive()
        self._update_system(u_e, u_s)
        core.load(st)
        status = fk.cpg_step(core.constants, self._sparse_index, self._sparse_values, core.b,
                             st.x, core.memory, packed, u_e, u_s, dt, self._work, core.saved,
                             core.out)
        if status not in (fk.OK, fk.DIVERGED):
            self.constants.set_drive(previous)  # bad sensors: nothing changes
            self._sync_drive()
            raise_for_status(status, packed)
        core.store(st)
        if status == fk.DIVERGED:
            raise CpgSetupError(f'the network state diverged over dt = {dt} s; state kept')
        self._unit_list = None
        return core.commands()

    def _sync_drive(self) -> None:
        if self._packed_u_e != self.constants.drive_u_e:
            self._core.constants[fk.K_ANKLE_OFFSET:fk.K_ANKLE_OFFSET + 3] = (
                self.constants.ankle_offset)
            self._packed_u_e = self.constants.drive_u_e

    def _step_reference(self, sensors: Sensors, u_e: float, u_s: float,
                        dt: float | None) -> JointCommands:
        dt = self.params.timing.control_period if dt is None else dt
        self._check_drive(u_e, u_s, dt)
        sensors.check()
        st = self.state
        if u_e != self.constants.drive_u_e:
            self.constants.set_drive(u_e)
        if sensors.heel_strike:
            self._on_heel_strike(sensors, u_e)
        st.stance_leg = leg_index(sensors.stance_leg)
        roles = leg_roles(sensors, st.stance_leg)
        self._on_swing_start(sensors, roles)
        fb.update_knee_gates(self.constants, sensors, st.stance_leg, st.knee_extending)
        inputs = fb.neuron_inputs(self.constants, sensors, roles, st.knee_extending, u_e,
                                  self._inputs)
        self._integrate(inputs, u_e, u_s, dt)
        for lags, tau in ((st.touchdown, self.params.ankle.touchdown_match_tau),
                          (st.swing_match, self.params.ankle.swing_match_tau)):
            decay = math.exp(-dt / tau)
            for lag in lags:  # exact solution of two cascaded lags over dt
                lag[1] = decay * (lag[1] + lag[0] * dt / tau)
                lag[0] *= decay
        fb.update_heel_off_push(self.constants, sensors, st.stance_leg, st, dt)
        return self._commands(sensors, roles, u_s)

    def output(self, sensors: Sensors, u_s: float) -> JointCommands:
        """Commands of the current state for these sensors, without advancing time."""
        sensors.check()
        if self.reference:
            roles = leg_roles(sensors, leg_index(sensors.stance_leg))
            return self._commands(sensors, roles, u_s)
        return self._output_compiled(pack_sensors(sensors, self._core.sensors), u_s)

    def output_packed(self, sensors: np.ndarray, u_s: float) -> JointCommands:
        """Cpg.output for packed sensors (fast_kernels layout).

        Raises:
            CpgInputError: bad sensors or u_s outside its range.
        """
        d = self.params.drive
        if not isinstance(u_s, (int, float)) or not d.u_s_min <= u_s <= d.u_s_max:
            raise CpgInputError(f'u_s = {u_s!r} is outside [{d.u_s_min}, {d.u_s_max}]')
        check_packed_shape(sensors)
        return self._output_compiled(sensors, u_s)

    def _output_compiled(self, packed: np.ndarray, u_s: float) -> JointCommands:
        core = self._core
        self._sync_drive()
        core.load(self.state)
        raise_for_status(fk.cpg_commands(core.constants, self.state.x, core.memory, packed,
                                         u_s, core.out), packed)
        self._unit_list = None
        return core.commands()

    @property
    def unit_outputs(self) -> list[float]:
        """The twelve unit outputs of the last command (E units, then S states; -)."""
        return self._core.unit_outputs() if self._unit_list is None else self._unit_list

    @unit_outputs.setter
    def unit_outputs(self, values) -> None:
        self._unit_list = list(values)

    def _commands(self, sensors: Sensors, roles, u_s: float) -> JointCommands:
        st, c = self.state, self.constants
        unit = self._unit_list_of_state()
        activation = st.x[S].tolist()
        eq = fb.equilibria(c, unit, sensors, roles, st.touchdown, st.hip_factor,
                           st.push_off_level, st.knee_extending, st.swing_match)
        k = fb.stiffnesses(c, activation, sensors, roles, u_s, st.push_off_level)
        self.unit_outputs = unit + activation
        return JointCommands(equilibrium=eq, stiffness=k)

    def _unit_list_of_state(self) -> list[float]:
        """The six E-unit outputs y_f - y_e of the current state (a list of floats)."""
        y = np.maximum(self.state.x[U], 0.0)
        return (y[0::2] - y[1::2]).tolist()

    def _update_system(self, u_e: float, u_s: float) -> None:
        key = (u_e, u_s)
        if key != self._drive_key:
            a, bmat = self.constants.linear_system(u_e, u_s)
            self._system = np.hstack((a, bmat))
            self._sparse_index, self._sparse_values = fk.sparse_rows(self._system)
            # RK4 is stable on the negative real axis up to |lambda| h = 2.78; keep h below
            # 2 / rho for both extreme active sets (all neurons silent, all active).
            active = a.copy()
            active[:, U] += bmat
            rho = max(np.max(np.abs(np.linalg.eigvals(m))) for m in (a, active))
            self._max_substep = 2.0 / rho
            self._inv_tau_r = u_s ** self.constants.rhythm_exponent / self.constants.tau_rise
            self._drive_key = key
            k = self._core.constants
            k[fk.K_INV_TAU_R:fk.K_INV_TAU_R + N_NEURONS] = self._inv_tau_r
            k[fk.K_MAX_SUBSTEP] = self._max_substep

    def _integrate(self, inputs: np.ndarray, u_e: float, u_s: float, dt: float) -> None:
        self._update_system(u_e, u_s)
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

    def _on_swing_start(self, sensors: Sensors, roles) -> None:
        """A leg entering the swing role (its foot left the ground): its swing ankle's
        toe-off match starts at gain (ankle angle - swing program)."""
        st, gain = self.state, self.params.ankle.swing_match_gain
        unit = self._unit_list_of_state()
        for leg, data in enumerate(sensors.legs()):
            swinging = roles[leg] == SWING
            if swinging and not st.swinging[leg]:
                base = fb.swing_base(self.constants, unit, data, leg)
                offset = gain * float(data.ankle_angle - base)
                st.swing_match[leg] = [offset, offset]
            st.swinging[leg] = swinging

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
        st.push_off_latched, st.push_off_level = False, 0.0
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
