"""The in-process closed loop: repeatable, equal to the benchmark's loop, walks at a map point."""

import dataclasses
from pathlib import Path
import sys

import numpy as np
import pytest

from cpg_walker.loop.closed_loop import ClosedLoop, rebased, run
from cpg_walker.loop.step_map import mirror, section_vector, SECTION_NAMES, StepMapError
from cpg_walker.loop.step_map import next_section, with_section

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / 'benchmarks'))


@pytest.fixture(scope='module')
def short_run():
    return run(6.0, keep_snapshots=True)


def test_two_runs_are_bit_identical(short_run):
    again = run(6.0, keep_snapshots=True)
    assert len(short_run.strike_time) >= 6
    assert np.array_equal(short_run.strike_time, again.strike_time)
    assert np.array_equal(short_run.q, again.q)
    assert np.array_equal(short_run.qd, again.qd)
    assert short_run.events == again.events
    assert np.array_equal(short_run.final.cpg.x, again.final.cpg.x)


def test_short_run_matches_the_benchmark_walk(short_run):
    from bench_cpg import walk
    bench = walk(6.0)
    strikes = np.array(bench['strikes'])
    assert not bench['fell'] and not short_run.fell
    assert len(strikes) == len(short_run.strike_time)
    # Same exchange of values, so the same heel strikes to the last bit.
    assert np.array_equal(strikes[:, 0], short_run.strike_time)
    # bench_cpg takes the hip x at the end of the strike's period, the loop interpolates it
    # to the strike: step lengths agree to a hip speed times one period.
    np.testing.assert_allclose(np.diff(strikes[:, 1]), short_run.step_length, atol=2e-3)


def test_trajectory_is_sampled_as_asked():
    result = run(0.2, record_every=5)
    assert len(result.t) == 0.2 / 0.002 / 5 + 1
    np.testing.assert_allclose(np.diff(result.t), 0.01, atol=1e-12)
    assert result.q.shape == (21, 8) and np.all(np.isfinite(result.qd))


def test_resuming_a_snapshot_continues_the_same_walk(short_run):
    snap = short_run.snapshots[2]
    resumed = run(6.0 - snap.walker.t, start=snap)
    later = short_run.strike_time[short_run.strike_time > snap.walker.t]
    assert len(resumed.strike_time) == len(later)
    # The walker re-projects its state onto the constraints at construction (~1e-12).
    np.testing.assert_allclose(resumed.strike_time, later, atol=1e-6)


def test_rebased_state_walks_the_same_steps(short_run):
    snap = short_run.snapshots[2]
    moved = rebased(snap)
    assert moved.walker.t == pytest.approx(0.0, abs=1e-9)
    assert moved.walker.mode.anchors[0] == pytest.approx(0.0, abs=1e-12)
    a = run(3.0, start=snap)
    b = run(3.0, start=moved)
    np.testing.assert_allclose(a.step_period, b.step_period, atol=1e-6)
    np.testing.assert_allclose(a.step_length, b.step_length, atol=1e-6)


def test_bad_drive_is_rejected_before_anything_runs():
    from cpg_controller.errors import CpgInputError
    with pytest.raises(CpgInputError, match='u_e'):
        ClosedLoop(drive=(float('nan'), 1.0))
    with pytest.raises(CpgInputError, match='u_s'):
        ClosedLoop(drive=(0.5, 99.0))
    with pytest.raises(ValueError, match='supervisor'):
        ClosedLoop(scenario=object())


def test_a_fall_ends_the_run_with_its_reason():
    # A drive far too weak to swing the leg: the walker stops and falls.
    result = run(10.0, drive=(0.2, 0.5))
    assert result.fell
    assert result.reason
    assert result.final.walker.t < 10.0


def test_section_vector_round_trips_and_mirrors(short_run):
    snap = short_run.snapshots[-1]
    z = section_vector(snap)
    assert len(z) == len(SECTION_NAMES) == 47
    np.testing.assert_array_equal(section_vector(with_section(snap, z)), z)
    np.testing.assert_array_equal(mirror(mirror(z)), z)
    left_hip = SECTION_NAMES.index('cpg_u_left_hip_flexor')
    right_hip = SECTION_NAMES.index('cpg_u_right_hip_flexor')
    assert mirror(z)[left_hip] == z[right_hip]
    with pytest.raises(StepMapError, match='47'):
        with_section(snap, z[:-1])


def test_next_section_is_one_step_later(short_run):
    snap = short_run.snapshots[-2]
    nxt = next_section(snap)
    assert nxt.walker.stance_side != snap.walker.stance_side
    assert nxt.walker.t == pytest.approx(short_run.snapshots[-1].walker.t, abs=1e-9)


def test_nominal_map_point_walks_steadily():
    from cpg_walker.experiments.gait_map import walk_point
    metrics, final = walk_point((0.5, 1.0, None, 24.0))
    assert metrics['stable'] and not metrics['fell']
    assert final is not None
    assert 0.54 < metrics['speed'] < 0.61  # m/s
    assert 1.15 < metrics['step_frequency'] < 1.25  # Hz
    assert 0.45 < metrics['step_length'] < 0.50  # m


def test_supervised_run_changes_the_drive_at_heel_strikes():
    from gait_supervisor.params import SupervisorParams
    from gait_supervisor.supervisor import GaitSupervisor
    supervisor = GaitSupervisor(SupervisorParams())
    result = run(5.0, supervisor=supervisor, record_every=0)
    assert len(result.step_drive) >= 3
    # The initial target (0.56 m/s, 1.06 Hz) is below the nominal gait's 1.2 Hz, so the
    # law lowers u_s after the first measured step.
    assert result.step_drive[-1][1] < 1.0
    assert dataclasses.asdict(supervisor.drive)['u_s'] == pytest.approx(
        result.final.drive[1])


def test_step_map_jacobian_predicts_a_small_difference_one_step_later(short_run):
    from cpg_walker.loop.step_map import jacobian
    base = rebased(short_run.snapshots[-1])
    out = jacobian(base, h=1e-6)
    jac = out['jacobian']
    assert jac.shape == (47, 47) and not out['shifted_columns']
    # The constraints (body, heel, the trailing toe, the knee lock) and the hip oscillators'
    # full reset at heel strike leave at least 11 + 8 zero multipliers.
    assert np.sum(np.abs(out['multipliers']) < 1e-6) >= 19
    dz = 1e-6 * np.random.default_rng(3).standard_normal(47)
    dz[-1] = 0.0  # the heel-strike clock moves in whole nanoseconds
    z0 = section_vector(base)
    image = [mirror(section_vector(next_section(with_section(base, z)))) for z in (z0, z0 + dz)]
    predicted = jac @ dz
    assert np.linalg.norm(image[1] - image[0] - predicted) < 1e-3 * np.linalg.norm(predicted)


def test_a_state_rebuilt_from_its_section_continues_as_the_real_walk(short_run):
    # The map is only the walk's if the section holds all of its state: rebuild a perturbed
    # walk's next section on the unperturbed walk's state (other anchors, forces, held
    # command, CPG latches) and both must take the same next step.
    a = rebased(short_run.snapshots[-1])
    z0 = section_vector(a)
    dz = 1e-5 * np.random.default_rng(7).standard_normal(len(z0))
    dz[-1] = 0.0  # the heel-strike clock moves in whole nanoseconds
    a1, b1 = next_section(a), next_section(with_section(a, z0 + dz))
    rebuilt = with_section(a1, section_vector(b1))
    a2, b2, r2 = (section_vector(next_section(s)) for s in (a1, b1, rebuilt))
    assert np.linalg.norm(b2 - a2) > 1e-7
    assert np.linalg.norm(r2 - b2) < 1e-3 * np.linalg.norm(b2 - a2)


def test_a_rebased_state_with_sliding_feet_walks_on_exactly_as_the_state_itself():
    # rebased() moves a state to t = 0 and heel 1 to 0; with Coulomb friction the mode's
    # slide directions are part of the state and must move with it.
    from cpg_controller.params import load_cpg_params
    from walker_sim.params import load_walker_config
    root = Path(__file__).resolve().parents[2] / 'config' / 'pushoff'
    walker, sim = load_walker_config(root / 'walker.yaml')
    args = dict(cpg_params=load_cpg_params(root / 'cpg.yaml'), walker_params=walker, sim=sim)
    walk = run(8.0, record_every=0, keep_snapshots=True, drive=(0.475, 1.0), **args)
    sliding = [s for s in walk.snapshots if any(s.walker.mode.slides)]
    assert not walk.fell and sliding
    state = sliding[-1]
    moved = rebased(state, walker)
    assert moved.walker.mode.slides == state.walker.mode.slides
    assert moved.walker.mode.anchors[0] == 0.0 and abs(moved.walker.t) < 1e-9
    a = run(2.0, record_every=50, start=state, **args)
    b = run(2.0, record_every=50, start=moved, **args)
    assert not a.fell and not b.fell
    shift = state.walker.q[0] - moved.walker.q[0]
    np.testing.assert_allclose(b.q[:, 1:], a.q[:, 1:], atol=1e-9)
    np.testing.assert_allclose(b.q[:, 0] + shift, a.q[:, 0], atol=1e-9)
