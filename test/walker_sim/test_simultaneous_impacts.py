"""Impacts solved over all the contacts at the ground (contacts.simultaneous_impact): where
dropping the pulling contacts one at a time leaves a heel or toe at the ground moving into
it, the impact is solved again over every contact set of the points at the ground, and the
outcome must satisfy the complementarity conditions of an inelastic impact."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from walker_sim import contacts as ct

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'pushoff'
#: The push-off set with its swing foot held level, whose foot strikes drop the trailing toe.
LEVEL_FOOT = Path(__file__).resolve().parents[1] / 'data' / 'pushoff_level_foot_cpg.yaml'


@pytest.fixture(scope='module')
def impacts():
    """Every impact of 3 s of the level-foot push-off CPG walk at (0.475, 1.0) with two RK4
    steps per period: (model, q, qd, mode, making, band, the sequential outcome, the outcome)."""
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import ClosedLoop
    from walker_sim.initial_states import initial_state
    from walker_sim.params import load_walker_config
    walker, sim = load_walker_config(CONFIG / 'walker.yaml')
    seen = []
    original = ct.impact_into

    def spy(model, q, qd, mode, making, band=None):
        res = original(model, q, qd, mode, making, band)
        seen.append((model, q.copy(), qd.copy(), mode, making, band,
                     ct.sequential_impact(model, q, qd, mode, making), res))
        return res

    mp = pytest.MonkeyPatch()
    mp.setattr(ct, 'impact_into', spy)
    try:
        loop = ClosedLoop(start=initial_state('orbit', walker), drive=(0.475, 1.0),
                          cpg_params=load_cpg_params(LEVEL_FOOT),
                          walker_params=walker, sim=dataclasses.replace(sim, substeps=2))
        while loop.walker.t < 3.0 and not loop.walker.fallen:
            loop.step()
    finally:
        mp.undo()
    assert loop.walker.fallen is None
    return seen


def _resolved(impacts):
    return [i for i in impacts if i[5] is not None and ct.entering(i[0], i[1], i[6].qd,
                                                                   i[6].mode, i[5])]


def test_every_step_has_an_impact_the_sequential_resolution_leaves_inconsistent(impacts):
    """The walk's stance foot strike drops the trailing toe moving into the ground, each
    step: the case the simultaneous impact is for (3 s are four steps)."""
    assert len(_resolved(impacts)) >= 4


def test_a_consistent_sequential_outcome_is_kept_bit_for_bit(impacts):
    resolved = {id(i) for i in _resolved(impacts)}
    kept = [i for i in impacts if id(i) not in resolved]
    assert len(kept) >= 10
    for *_, seq, res in kept:
        assert np.array_equal(seq.qd, res.qd) and seq.mode == res.mode


def test_the_simultaneous_outcome_is_complementary_and_dissipative(impacts):
    """Every contact of the outcome pushes (normal impulse >= 0) and moves with its
    constraints (zero constraint velocity); every free point at the ground leaves it or
    stays (normal velocity >= 0); kinetic energy does not grow; the friction impulses obey
    Coulomb's law (sticking inside the cone, sliding on its edge against the slide)."""
    mu = impacts[0][0].params.friction_coefficient
    for model, q, qd, mode, making, band, seq, res in _resolved(impacts):
        assert res.admissible
        assert ct.entering(model, q, res.qd, res.mode, band) == []
        assert all(v >= -ct.IMPULSE_TOL for _, v in ct.unilateral_values(
            res.mode, res.impulses, knee=False))
        assert np.max(np.abs(model.constraint_jacobian(q, res.mode) @ res.qd)) < 1e-9
        assert model.kinetic_energy(q, res.qd) <= model.kinetic_energy(q, qd) + 1e-12
        for foot in (1, 2):
            state = res.mode.foot(foot)
            n_imp = ct.normal_force(res.impulses, foot)
            t_imp = ct.tangential_force(res.impulses, foot)
            if state in ct.STICKING:
                assert abs(t_imp) <= mu * n_imp + 1e-12
            elif state in ct.SLIDING:
                s = res.mode.slide(foot)
                assert t_imp == pytest.approx(-mu * s * n_imp, abs=1e-12)


def test_the_outcome_keeps_what_the_sequential_resolution_dropped_moving_in(impacts):
    """Each point the sequential resolution dropped and left moving into the ground is in
    contact after the impact, and the impact drops nothing the sequential one kept."""
    for model, q, qd, mode, making, band, seq, res in _resolved(impacts):
        entering = ct.entering(model, q, seq.qd, seq.mode, band)
        for name in entering:
            assert ct._loaded(res.mode, name), (name, res.mode)
        assert set(res.dropped) <= set(seq.dropped)
