"""Three (u_e, u_s) settings of the shipped CPG walk 60 s as stable period-1 gaits.

The settings of cpg_walker/experiments/three_gaits.py: the walk from the orbit state, the
steady speed,
the largest step-to-step multiplier and ±5 % kicks of every walker rate at the section.
"""


import pytest


from cpg_walker.experiments import three_gaits


@pytest.fixture(scope='module')
def gaits():
    return [three_gaits.measure(drive, duration=60.0) for drive in three_gaits.SETTINGS]


@pytest.mark.slow
def test_each_setting_walks_60_s_without_fall_or_scuff(gaits):
    for gait in gaits:
        assert not gait['fell'], gait['reason']
        assert gait['walked_s'] >= 60.0 - 1e-9
        assert gait['steps'] >= 50 and gait['scuffs'] == 0 and not gait['falls_or_scuffs']


@pytest.mark.slow
def test_each_gait_is_a_stable_limit_cycle_that_survives_five_percent_kicks(gaits):
    for gait in gaits:
        assert gait['largest_multiplier'] < 1.0, gait
        assert gait['kick_falls'] == [], gait
        # Settled: consecutive steps differ by well under 1 % of the speed.
        assert gait['speed_change'] < 0.01 * gait['speed']


@pytest.mark.slow
def test_the_drive_moves_speed_and_cadence_over_the_envelope(gaits):
    speeds = [g['speed'] for g in gaits]
    cadences = [g['step_frequency'] for g in gaits]
    assert speeds == sorted(speeds) and cadences == sorted(cadences)
    assert speeds[0] <= 0.47 and speeds[-1] >= 0.68   # the paper's slowest gait, 0.46 m/s
    for g in gaits:   # speed = step length x step frequency, as measured per step
        assert g['speed'] == pytest.approx(g['step_length'] * g['step_frequency'], rel=0.01)
