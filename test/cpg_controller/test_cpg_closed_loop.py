"""The default CPG walks the simulator from the stand-in orbit, and u_s alone moves cadence."""

from pathlib import Path
import sys

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / 'benchmarks'))

from bench_cpg import walk  # noqa: E402


def steady(run):
    """Step period (s), step length (m) and speed (m/s) over the second half of the run."""
    strikes = np.array(run['strikes'])
    late = strikes[len(strikes) // 2:]
    period, length = np.diff(late[:, 0]), np.diff(late[:, 1])
    return period, length, length.mean() / period.mean()


@pytest.fixture(scope='module')
def nominal():
    return walk(16.0)


def test_default_cpg_walks_the_simulator_without_falling(nominal):
    assert not nominal['fell']
    assert len(nominal['strikes']) >= 17
    period, length, speed = steady(nominal)
    assert 1.15 < 1.0 / period.mean() < 1.25  # Hz; the stand-in walked at 1.14
    assert 0.43 < length.mean() < 0.50  # m
    assert 0.50 < speed < 0.62  # m/s
    assert np.ptp(period) < 0.03  # s: close to a periodic gait


def test_lower_u_s_alone_slows_the_cadence(nominal):
    slow = walk(16.0, u_s=0.9)
    assert not slow['fell']
    f_nominal = 1.0 / steady(nominal)[0].mean()
    f_slow = 1.0 / steady(slow)[0].mean()
    assert f_slow < f_nominal - 0.03
