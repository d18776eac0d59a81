"""Matsuoka half-centre units: equations, analytic relations and the hip pair's limit cycle.

One equilibrium (E) unit is a Matsuoka (1985) half-centre of two neurons, flexor f and
extensor e, each with a membrane state u and an adaptation (fatigue) state v:

    tau_r du_k/dt = -u_k - beta v_k - w_fe y_k' + sum_l c_kl y_l + s_k
    tau_a dv_k/dt = -v_k + y_k,          y_k = max(0, u_k)

with k' the other neuron of the pair, s_k its input (tonic c u_e plus drives and sensory
feedback, dimensionless) and c_kl the couplings from other units (negative = inhibitory).
The unit's output is y_f - y_e. Units: tau_r, tau_a in s; everything else dimensionless.

Two relations of Matsuoka (2011, Biol. Cybern. 104:297) are used to check the network.
With the rectifier replaced by its describing function (gain K on the first harmonic) the
antisymmetric mode x = u_f - u_e obeys tau_r x' = -(1 - a K) x - b z, tau_a z' = -z + K x
(a = w_fe, b = beta), whose purely imaginary roots give

    K = (tau_r + tau_a) / (tau_a a),
    omega = (1 / tau_a) sqrt((tau_r + tau_a) b / (tau_r a) - 1)        (rad/s),

so oscillation needs 1 + tau_r / tau_a < a < 1 + b, the frequency does not depend on the
input and (the system being positively homogeneous) the amplitude is proportional to it.
For the two hips with left-right inhibition w_lr (flexor to flexor, extensor to extensor),
the anti-phase solution has y_f,right = y_e,left at all times, so each hip is exactly one
half-centre with a = w_fe + w_lr.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.optimize import brentq

from cpg_controller.errors import CpgSetupError

# Neuron order inside the hip pair: left flexor, left extensor, right flexor, right extensor.
HIP_PAIR_NEURONS = ('left_flexor', 'left_extensor', 'right_flexor', 'right_extensor')
CYCLE_DT = 0.002  # s, the default control period: the cycle is sampled as it will be run
WARM_UP_CYCLES = 6
MAX_CYCLE_TIME = 60.0  # s, at most this long is searched for a limit cycle


def oscillates(tau_rise: float, tau_adapt: float, adaptation: float,
               inhibition: float) -> bool:
    """Tell whether a half-centre satisfies Matsuoka's oscillation condition.

    Args:
        tau_rise: membrane time constant tau_r (s).
        tau_adapt: adaptation time constant tau_a (s).
        adaptation: adaptation gain beta (-).
        inhibition: total mutual inhibition a (-), w_fe (+ w_lr for the hip pair).

    Returns:
        True when 1 + tau_r / tau_a < a < 1 + beta.
    """
    return 1.0 + tau_rise / tau_adapt < inhibition < 1.0 + adaptation


def matsuoka_frequency(tau_rise: float, tau_adapt: float, adaptation: float,
                       inhibition: float) -> float:
    """Angular frequency (rad/s) of a half-centre by Matsuoka's (2011) approximation.

    Args: as for `oscillates`.

    Raises:
        CpgSetupError: the parameters do not give an oscillation.
    """
    if not oscillates(tau_rise, tau_adapt, adaptation, inhibition):
        raise CpgSetupError(
            f'half-centre does not oscillate: need 1 + tau_r/tau_a = '
            f'{1.0 + tau_rise / tau_adapt:.4g} < a = {inhibition:.4g} < 1 + beta = '
            f'{1.0 + adaptation:.4g}')
    ratio = (tau_rise + tau_adapt) * adaptation / (tau_rise * inhibition)
    return math.sqrt(ratio - 1.0) / tau_adapt


def describing_function_amplitude(tau_rise: float, tau_adapt: float, adaptation: float,
                                  inhibition: float, tonic: float) -> tuple[float, float]:
    """First-harmonic amplitudes of u and of y_f - y_e by the describing function.

    For u = u0 + A sin(theta) the rectifier's first-harmonic gain is
    K = 1/2 + (alpha + sin(alpha) cos(alpha)) / pi with sin(alpha) = u0 / A, and its mean is
    A (sin(alpha) (pi + 2 alpha) + 2 cos(alpha)) / (2 pi). K is fixed by the frequency
    condition; the mean balance u0 = s - (a + b) mean(y) then fixes A.

    Args:
        tau_rise, tau_adapt, adaptation, inhibition: as for `oscillates`.
        tonic: constant input s (-), > 0.

    Returns:
        (A, 2 K A): amplitude of each membrane state and of the output's first harmonic.

    Raises:
        CpgSetupError: the parameters do not give an oscillation.
    """
    matsuoka_frequency(tau_rise, tau_adapt, adaptation, inhibition)
    gain = (tau_rise + tau_adapt) / (tau_adapt * inhibition)
    alpha = brentq(
        lambda al: 0.5 + (al + math.sin(al) * math.cos(al)) / math.pi - gain,
        -math.pi / 2.0, math.pi / 2.0)
    mean_per_amplitude = (math.sin(alpha) * (math.pi + 2.0 * alpha)
                          + 2.0 * math.cos(alpha)) / (2.0 * math.pi)
    amplitude = tonic / (math.sin(alpha) + (inhibition + adaptation) * mean_per_amplitude)
    return amplitude, 2.0 * gain * amplitude


def half_centre_rhs(state: np.ndarray, coupling: np.ndarray, tau_rise: np.ndarray,
                    tau_adapt: np.ndarray, adaptation: np.ndarray,
                    drive: np.ndarray) -> np.ndarray:
    """Time derivative of n Matsuoka neurons, state = [u (n), v (n)].

    Args:
        state: membrane and adaptation states (-), shape (2n,).
        coupling: n x n weights on the outputs y (mutual inhibition included, negative).
        tau_rise, tau_adapt: per-neuron time constants (s), shape (n,).
        adaptation: per-neuron beta (-), shape (n,).
        drive: per-neuron input s (-), shape (n,).

    Returns:
        d state / dt (1/s), shape (2n,).
    """
    n = drive.shape[0]
    u, v = state[:n], state[n:]
    y = np.maximum(u, 0.0)
    du = (-u - adaptation * v + coupling @ y + drive) / tau_rise
    dv = (-v + y) / tau_adapt
    return np.concatenate((du, dv))


def rk4(rhs, state: np.ndarray, dt: float) -> np.ndarray:
    """One classical Runge-Kutta step of dx/dt = rhs(x) over dt (s)."""
    k1 = rhs(state)
    k2 = rhs(state + 0.5 * dt * k1)
    k3 = rhs(state + 0.5 * dt * k2)
    k4 = rhs(state + dt * k3)
    return state + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def hip_pair_coupling(inhibition: float, left_right: float) -> np.ndarray:
    """Output weights of the hip pair (order HIP_PAIR_NEURONS): w_fe within, w_lr across."""
    return -np.array([
        [0.0, inhibition, left_right, 0.0],
        [inhibition, 0.0, 0.0, left_right],
        [left_right, 0.0, 0.0, inhibition],
        [0.0, left_right, inhibition, 0.0],
    ])


@dataclasses.dataclass(frozen=True)
class HipCycle:
    """The isolated hip pair's limit cycle at unit tonic input and u_s = 1.

    Attributes:
        period: oscillation period (s).
        amplitude: first-harmonic amplitude of the left hip's y_f - y_e (-) per unit tonic.
        samples: states [u (4), v (4)] over one period, shape (N, 8), sampled every
            period / N, the first at left-hip phase 0 (see `state_at`).
    """

    period: float
    amplitude: float
    samples: np.ndarray

    def state_at(self, phase: float) -> np.ndarray:
        """Hip pair state at a phase of the left hip (rad), per unit tonic input.

        Phase 0 is where the first harmonic of the left hip's output y_f - y_e, written
        A sin(theta - pi/2), is at its minimum (most extended); it rises through zero at
        pi/2 and peaks (most flexed) at pi. Between samples the state is interpolated
        linearly.
        """
        count = self.samples.shape[0]
        position = (phase % (2.0 * math.pi)) / (2.0 * math.pi) * count
        index = int(position) % count
        frac = position - int(position)
        return ((1.0 - frac) * self.samples[index]
                + frac * self.samples[(index + 1) % count])


def _upward_crossings(times: np.ndarray, signal: np.ndarray) -> np.ndarray:
    idx = np.nonzero((signal[:-1] < 0.0) & (signal[1:] >= 0.0))[0]
    return times[idx] - signal[idx] * (times[idx + 1] - times[idx]) / (
        signal[idx + 1] - signal[idx])


def hip_cycle(tau_rise: float, tau_adapt: float, adaptation: float, inhibition: float,
              left_right: float) -> HipCycle:
    """Simulate the isolated hip pair to its anti-phase limit cycle (unit tonic input).

    Args:
        tau_rise, tau_adapt, adaptation, inhibition: the hip units' constants (s, s, -, -).
        left_right: left-right inhibition w_lr (-).

    Returns:
        The limit cycle, sampled at 256 phases.

    Raises:
        CpgSetupError: no steady oscillation within MAX_CYCLE_TIME.
    """
    coupling = hip_pair_coupling(inhibition, left_right)
    ones = np.ones(4)
    rhs = lambda x: half_centre_rhs(  # noqa: E731
        x, coupling, tau_rise * ones, tau_adapt * ones, adaptation * ones, ones)
    steps = int(MAX_CYCLE_TIME / CYCLE_DT)
    trajectory = np.empty((steps + 1, 8))
    trajectory[0] = [0.2, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0]
    times = np.arange(steps + 1) * CYCLE_DT
    for i in range(steps):
        trajectory[i + 1] = rk4(rhs, trajectory[i], CYCLE_DT)
        if i % 500 != 499:
            continue
        output = np.maximum(trajectory[:i + 2, 0], 0.0) - np.maximum(trajectory[:i + 2, 1], 0.0)
        crossings = _upward_crossings(times[:i + 2], output)
        if crossings.size >= WARM_UP_CYCLES:
            periods = np.diff(crossings[-4:])
            if np.ptp(periods) <= 1e-4 * periods.mean() and _steady(
                    times[:i + 2], output, crossings):
                return _sample_cycle(times[:i + 2], trajectory[:i + 2], output,
                                     crossings[-2], float(periods.mean()))
    raise CpgSetupError(
        'hip units do not settle to an oscillation within '
        f'{MAX_CYCLE_TIME} s: check tau_rise, tau_adapt, beta, w_fe and w_lr')


def _steady(times: np.ndarray, output: np.ndarray, crossings: np.ndarray) -> bool:
    """True when the last two cycles have the same, non-vanishing, peak-to-peak size."""
    sizes = [np.ptp(output[(times >= a) & (times < b)])
             for a, b in zip(crossings[-3:-1], crossings[-2:])]
    return bool(sizes[1] > 1e-3 and abs(sizes[1] - sizes[0]) <= 1e-4 * sizes[1])


def _sample_cycle(times, trajectory, output, start, period, count=256) -> HipCycle:
    """Fit the first harmonic over one period from start and resample at phases."""
    window = (times >= start) & (times < start + period)
    omega = 2.0 * math.pi / period
    t, out = times[window] - start, output[window]
    a = 2.0 * np.mean(out * np.sin(omega * t))
    b = 2.0 * np.mean(out * np.cos(omega * t))
    # out ~ A sin(omega t + lag): phase 0 (A sin(theta - pi/2)) is at omega t + lag = -pi/2.
    lag = math.atan2(b, a)
    t0 = start + ((-math.pi / 2.0 - lag) % (2.0 * math.pi)) / omega
    sample_times = t0 + period * np.arange(count) / count
    # The trajectory has more than one period after `start` minus a few samples, so wrap
    # sample times beyond its end back by one period (the orbit is periodic).
    sample_times = np.where(sample_times > times[-1], sample_times - period, sample_times)
    samples = np.column_stack(
        [np.interp(sample_times, times, trajectory[:, i]) for i in range(8)])
    return HipCycle(period=period, amplitude=float(math.hypot(a, b)), samples=samples)
