"""Frictional impacts in a walk: an impact that would reverse a slide lets the foot slide the
other way, its impulse on the friction cone's other edge."""

import dataclasses

import pytest

from walker_sim import contacts as ct
from walker_sim.params import WalkerParams


def test_an_impact_that_reverses_a_slide_slides_the_other_way_on_the_cone(monkeypatch):
    """The CPG gait's first heel strike with mu = 0.8: the trailing knee, released there, locks
    again at once (a knee strike).  That impact would reverse the trailing toe's slide (begun
    at the heel strike's impact) and its sticking impulse lies outside the cone, so the toe
    slides the other way, its impulse on the cone's other edge: an impact with no admissible
    outcome before sliding both ways was tried."""
    from cpg_controller.params import load_cpg_params
    from cpg_walker.loop.closed_loop import ClosedLoop
    from conftest import REPO_ROOT
    seen = []
    original = ct.impact_into

    def spy(model, q, qd, mode, making, *band):
        res = original(model, q, qd, mode, making, *band)
        seen.append((model, q.copy(), qd.copy(), res))
        return res
    monkeypatch.setattr(ct, 'impact_into', spy)
    params = dataclasses.replace(WalkerParams(), friction_coefficient=0.8)
    loop = ClosedLoop(drive=(0.5, 1.0), cpg_params=load_cpg_params(REPO_ROOT / 'config/cpg.yaml'),
                      walker_params=params)
    while loop.walker.t < 1.2 and not loop.walker.fallen:
        loop.step()
    assert loop.walker.fallen is None
    reversed_slides = 0
    for model, q, qd, res in seen:
        assert res.admissible
        assert model.kinetic_energy(q, res.qd) <= model.kinetic_energy(q, qd) + 1e-12
        for foot in (1, 2):
            state = res.mode.foot(foot)
            if state not in ct.SLIDING or res.mode.slide(foot) == 0:
                continue
            s = res.mode.slide(foot)
            n_imp, t_imp = ct.normal_force(res.impulses, foot), ct.tangential_force(
                res.impulses, foot)
            point = ct.point_index(foot, ct.sliding_point(state))
            before = model.point_velocities(q, qd)[point]
            after = model.point_velocities(q, res.qd)[point]
            assert n_imp >= -1e-12 and t_imp == pytest.approx(-0.8 * s * n_imp, abs=1e-12)
            assert s * after[0] >= -1e-9 and abs(after[1]) < 1e-9
            reversed_slides += s * before[0] < -1e-9
    assert reversed_slides >= 1
