"""Matsuoka half-centre relations: period, amplitude and its scaling with the tonic input."""

import math

import numpy as np
import pytest

from cpg_controller.errors import CpgSetupError
from cpg_controller.oscillators import describing_function_amplitude
from cpg_controller.oscillators import half_centre_rhs
from cpg_controller.oscillators import hip_cycle
from cpg_controller.oscillators import matsuoka_frequency
from cpg_controller.oscillators import oscillates
from cpg_controller.oscillators import rk4

DT = 0.002


def run_half_centre(tau_rise, tau_adapt, beta, w_fe, tonic, seconds):
    """Simulate one isolated half-centre; return times (s) and its output y_f - y_e."""
    coupling = -w_fe * np.array([[0.0, 1.0], [1.0, 0.0]])
    ones = np.ones(2)

    def rhs(x):
        return half_centre_rhs(x, coupling, tau_rise * ones, tau_adapt * ones, beta * ones,
                               tonic * ones)

    state = np.array([0.1 * tonic, 0.0, 0.0, 0.0])
    steps = int(seconds / DT)
    out = np.empty(steps)
    for i in range(steps):
        state = rk4(rhs, state, DT)
        out[i] = max(state[0], 0.0) - max(state[1], 0.0)
    return np.arange(1, steps + 1) * DT, out


def period_and_amplitude(times, out):
    """Mean period (s) over the last 3 cycles and peak-to-peak / 2 over the last cycle."""
    idx = np.nonzero((out[:-1] < 0.0) & (out[1:] >= 0.0))[0]
    crossings = times[idx] - out[idx] * DT / (out[idx + 1] - out[idx])
    period = float(np.mean(np.diff(crossings[-4:])))
    last = (times >= crossings[-2]) & (times < crossings[-1])
    return period, 0.5 * float(np.ptp(out[last]))


def test_oscillation_condition_brackets_the_inhibition():
    assert oscillates(0.1, 0.3, 2.5, 1.5)
    assert not oscillates(0.1, 0.3, 2.5, 1.3)  # below 1 + tau_r / tau_a = 1.333
    assert not oscillates(0.1, 0.3, 2.5, 3.6)  # above 1 + beta = 3.5
    with pytest.raises(CpgSetupError, match='does not oscillate'):
        matsuoka_frequency(0.1, 0.3, 2.5, 3.6)


@pytest.mark.parametrize('w_fe', [1.45, 1.6])
def test_half_centre_period_is_within_2_percent_of_matsuoka_2011(w_fe):
    times, out = run_half_centre(0.1, 0.3, 2.5, w_fe, 1.0, 12.0)
    period, _ = period_and_amplitude(times, out)
    predicted = 2.0 * math.pi / matsuoka_frequency(0.1, 0.3, 2.5, w_fe)
    assert period == pytest.approx(predicted, rel=0.02)


def test_amplitude_is_proportional_to_tonic_input_and_the_period_independent_of_it():
    results = [period_and_amplitude(*run_half_centre(0.1, 0.3, 2.5, 1.5, s, 10.0))
               for s in (0.5, 1.0, 2.0)]
    (p1, a1), (p2, a2), (p3, a3) = results
    assert a2 / a1 == pytest.approx(2.0, rel=1e-9)
    assert a3 / a2 == pytest.approx(2.0, rel=1e-9)
    assert p1 == pytest.approx(p2, rel=1e-9) and p3 == pytest.approx(p2, rel=1e-9)


def test_describing_function_predicts_the_first_harmonic_within_10_percent():
    cycle = hip_cycle(0.1, 0.3, 2.5, 1.5, 0.0)  # no left-right coupling: one half-centre
    _, predicted = describing_function_amplitude(0.1, 0.3, 2.5, 1.5, 1.0)
    assert cycle.amplitude == pytest.approx(predicted, rel=0.10)
    # and the two scale alike with the input
    assert describing_function_amplitude(0.1, 0.3, 2.5, 1.5, 3.0)[1] == pytest.approx(
        3.0 * predicted, rel=1e-12)


def test_hip_pair_is_one_half_centre_with_the_summed_inhibition_in_anti_phase():
    cycle = hip_cycle(0.1, 0.3, 2.5, 1.3, 0.2)
    predicted = 2.0 * math.pi / matsuoka_frequency(0.1, 0.3, 2.5, 1.5)
    assert cycle.period == pytest.approx(predicted, rel=0.02)
    y = np.maximum(cycle.samples[:, :4], 0.0)
    np.testing.assert_allclose(y[:, 2], y[:, 1], atol=1e-4)  # right flexor = left extensor
    np.testing.assert_allclose(y[:, 3], y[:, 0], atol=1e-4)


def test_cycle_phase_zero_is_the_first_harmonic_minimum():
    cycle = hip_cycle(0.1, 0.3, 2.5, 1.4, 0.1)
    out = [max(s[0], 0.0) - max(s[1], 0.0) for s in cycle.samples]
    phases = 2.0 * math.pi * np.arange(len(out)) / len(out)
    fundamental = 2.0 * np.mean(np.array(out) * np.exp(-1j * phases))
    # A sin(theta - pi/2) = -A cos(theta): coefficient of exp(i theta) is -A, real, negative.
    assert fundamental.real == pytest.approx(-cycle.amplitude, rel=3e-3)
    assert abs(fundamental.imag) < 3e-3 * cycle.amplitude


def test_a_hip_pair_that_cannot_oscillate_is_reported():
    with pytest.raises(CpgSetupError, match='do not settle'):
        hip_cycle(0.1, 0.3, 2.5, 0.5, 0.1)
