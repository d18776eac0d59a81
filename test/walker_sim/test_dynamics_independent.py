"""The simulator's dynamics checked against an independent Lagrangian derivation."""

import dataclasses

import numpy as np
import pytest

from independent_model import get_model, ModelValues

STATES = 100
PHASE_SETS = {
    'body_knee_flat1': [('body',), ('knee',), ('flat', 1)],
    'body_heel1': [('body',), ('heel', 1)],
    'body_knee_toe1_flat2': [('body',), ('knee',), ('toe', 1), ('flat', 2)],
    'body_flat1_toe2': [('body',), ('flat', 1), ('toe', 2)],
}


@pytest.fixture(scope='session')
def model():
    oracle = get_model()
    print(f'\nindependent model: derivation {oracle.derivation_seconds:.2f} s, '
          f'derivation + lambdify {oracle.build_seconds:.2f} s')
    return oracle


@dataclasses.dataclass(frozen=True)
class State:
    """One random test state: coordinates, rates, joint commands and slope (SI)."""

    q: np.ndarray
    qd: np.ndarray
    equilibrium: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    slope: float


def _random_state(rng, with_slope):
    """Angles in walking ranges, rates in +-3 rad/s (m/s for the hip), random commands."""
    theta_2 = rng.uniform(-0.6, 0.6)
    q = np.array([
        rng.uniform(-1.0, 1.0), rng.uniform(0.65, 0.85),
        rng.uniform(-0.5, 0.5), theta_2, rng.uniform(-0.3, 0.3),
        theta_2 - rng.uniform(0.0, 1.0), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5),
    ])
    return State(
        q=q, qd=rng.uniform(-3.0, 3.0, 8), equilibrium=rng.uniform(-0.5, 0.5, 6),
        stiffness=rng.uniform(0.0, 300.0, 6), damping=rng.uniform(0.0, 3.0, 6),
        slope=rng.uniform(0.0, 0.1) if with_slope else 0.0)


def _states(seed):
    rng = np.random.default_rng(seed)
    return [_random_state(rng, with_slope=i % 2 == 1) for i in range(STATES)]


def _relative(a, b):
    return np.linalg.norm(np.asarray(a) - np.asarray(b)) / np.linalg.norm(b)


def _anchored(model, values, q, phase):
    """The phase's blocks with each contact anchored where its point is at q."""
    points = model.contact_points(values, q)
    tangent = np.array([np.cos(values.slope), -np.sin(values.slope)])
    blocks = []
    for block in phase:
        if len(block) == 1:
            blocks.append(block)
            continue
        kind, foot = block
        point = points[2 * (foot - 1) + (1 if kind == 'toe' else 0)]
        blocks.append((kind, foot, float(tangent @ point)))
    return blocks


def _consistent_state(model, state, phase):
    """Move q onto the phase's constraint manifold (Gauss-Newton) and qd into its tangent space."""
    values = ModelValues(slope=state.slope)
    q = state.q.copy()
    blocks = _anchored(model, values, q, phase)
    for _ in range(50):
        xi, jac, _ = model.stacked_constraints(values, q, state.qd, blocks)
        if np.max(np.abs(xi)) < 1e-14:
            break
        q = q - np.linalg.lstsq(jac, xi, rcond=None)[0]
    xi, jac, _ = model.stacked_constraints(values, q, state.qd, blocks)
    assert np.max(np.abs(xi)) < 1e-12, f'no consistent state for {phase}'
    qd = state.qd - np.linalg.pinv(jac) @ (jac @ state.qd)
    return dataclasses.replace(state, q=q, qd=qd), blocks


# The oracle's own checks: these make it a trustworthy reference.


def test_oracle_mass_matrix_is_symmetric_positive_definite(model):
    values = ModelValues()
    for state in _states(1):
        mass = model.mass_matrix(values, state.q)
        assert np.max(np.abs(mass - mass.T)) == 0.0
        assert np.min(np.linalg.eigvalsh(mass)) > 1e-3


def test_oracle_has_composite_stance_leg_and_total_mass(model):
    mass = model.mass_matrix(ModelValues(), np.array([0.0, 0.8, 0.0, 0, 0, 0, 0, 0]))
    m_l, c_l = 8.8, (6.0 * 0.2 + 2.8 * 0.6) / 8.8
    i_l = 6.0 * 0.16 / 12 + 6.0 * (0.2 - c_l)**2 + 2.8 * 0.16 / 12 + 2.8 * (0.6 - c_l)**2
    assert c_l == pytest.approx(0.32727, abs=1e-5)
    assert i_l == pytest.approx(0.4228, abs=1e-4)
    assert mass[0, 0] == pytest.approx(60.04, rel=1e-14)
    assert mass[1, 1] == pytest.approx(60.04, rel=1e-14)
    # Hip-x row of the stance leg at theta_1 = 0: first moment of leg and foot 1 about the hip.
    assert mass[0, 2] == pytest.approx(m_l * c_l + 0.87 * 0.8, rel=1e-12)
    # theta_1, theta_1 entry: the leg's inertia about the hip plus the foot's mass at the ankle.
    assert mass[2, 2] == pytest.approx(i_l + m_l * c_l**2 + 0.87 * 0.64, rel=1e-12)


def test_oracle_power_balance_without_constraints(model):
    for state in _states(2):
        values = ModelValues(slope=state.slope)
        args = (state.equilibrium, state.stiffness, state.damping)
        force = model.generalized_forces(values, state.q, state.qd, *args)
        qdd = np.linalg.solve(model.mass_matrix(values, state.q), force)
        energy_rate, damping_power = model.power_balance(values, state.q, state.qd, *args, qdd)
        assert damping_power <= 0.0
        assert energy_rate == pytest.approx(damping_power, abs=1e-9 * np.abs(force).sum())


@pytest.mark.parametrize('phase', PHASE_SETS.values(), ids=PHASE_SETS.keys())
def test_oracle_power_balance_with_constraints(model, phase):
    for raw in _states(3)[:25]:
        state, blocks = _consistent_state(model, raw, phase)
        values = ModelValues(slope=state.slope)
        args = (state.equilibrium, state.stiffness, state.damping)
        qdd, multipliers = model.constrained_accelerations(
            values, state.q, state.qd, *args, blocks)
        energy_rate, damping_power = model.power_balance(values, state.q, state.qd, *args, qdd)
        scale = np.abs(model.generalized_forces(values, state.q, state.qd, *args)).sum()
        assert energy_rate == pytest.approx(damping_power, abs=1e-8 * scale)
        xi, jac, bias = model.stacked_constraints(values, state.q, state.qd, blocks)
        assert np.max(np.abs(xi)) < 1e-12
        assert np.max(np.abs(jac @ qdd + bias)) < 1e-8 * np.abs(qdd).max()


def test_oracle_velocity_terms_match_christoffel_symbols_of_mass_matrix(model):
    values, zeros, step = ModelValues(), np.zeros(6), 1e-5
    for state in _states(4)[:20]:
        derivative = np.empty((8, 8, 8))  # d M_ij / d q_k
        for k in range(8):
            dq = np.zeros(8)
            dq[k] = step
            derivative[:, :, k] = (model.mass_matrix(values, state.q + dq)
                                   - model.mass_matrix(values, state.q - dq)) / (2 * step)
        christoffel = 0.5 * (derivative + derivative.transpose(0, 2, 1)
                             - derivative.transpose(2, 0, 1))
        expected = -np.einsum('ijk,j,k->i', christoffel, state.qd, state.qd)
        moving = model.generalized_forces(values, state.q, state.qd, zeros, zeros, zeros)
        at_rest = model.generalized_forces(values, state.q, np.zeros(8), zeros, zeros, zeros)
        assert _relative(moving - at_rest, expected) < 1e-8


def test_oracle_static_forces_are_minus_the_potential_gradient(model):
    values, step = ModelValues(), 1e-6
    for state in _states(5)[:20]:
        gradient = np.empty(8)
        for k in range(8):
            dq = np.zeros(8)
            dq[k] = step
            up = model.energies(values, state.q + dq, np.zeros(8), state.equilibrium,
                                state.stiffness)
            down = model.energies(values, state.q - dq, np.zeros(8), state.equilibrium,
                                  state.stiffness)
            gradient[k] = (sum(up[1:]) - sum(down[1:])) / (2 * step)
        force = model.generalized_forces(values, state.q, np.zeros(8), state.equilibrium,
                                         state.stiffness, state.damping)
        assert _relative(force, -gradient) < 1e-7


def test_oracle_constraint_derivatives_match_finite_differences(model):
    step = 1e-6
    for state in _states(6)[:20]:
        values = ModelValues(slope=state.slope)
        for phase in PHASE_SETS.values():
            blocks = _anchored(model, values, state.q, phase)
            _, jac, bias = model.stacked_constraints(values, state.q, state.qd, blocks)
            plus = model.stacked_constraints(values, state.q + step * state.qd, state.qd, blocks)
            minus = model.stacked_constraints(values, state.q - step * state.qd, state.qd, blocks)
            assert _relative(jac @ state.qd, (plus[0] - minus[0]) / (2 * step)) < 1e-8
            fd_bias = (plus[1] - minus[1]) @ state.qd / (2 * step)
            assert _relative(bias, fd_bias) < 1e-7


def test_oracle_stance_knee_command_changes_nothing(model):
    values = ModelValues()
    for state in _states(7)[:20]:
        other = [arr.copy() for arr in (state.equilibrium, state.stiffness, state.damping)]
        for arr, value in zip(other, (1.3, 250.0, 2.5)):
            arr[1] = value
        base = (state.equilibrium, state.stiffness, state.damping)
        force = model.generalized_forces(values, state.q, state.qd, *base)
        assert np.array_equal(model.generalized_forces(values, state.q, state.qd, *other), force)
        spring = model.energies(values, state.q, state.qd, *base[:2])[2]
        assert model.energies(values, state.q, state.qd, *other[:2])[2] == spring


def test_oracle_rejects_bad_input(model):
    values = ModelValues()
    with pytest.raises(ValueError, match='8 finite'):
        model.mass_matrix(values, np.full(8, np.nan))
    with pytest.raises(ValueError, match='8 finite'):
        model.mass_matrix(values, np.zeros(7))
    with pytest.raises(ValueError, match='unknown constraint block'):
        model.constraint(values, np.zeros(8), np.zeros(8), ('heel', 3, 0.0))
    with pytest.raises(ValueError, match='m_foot'):
        ModelValues(m_foot=-1.0)


# The simulator against the oracle.


@pytest.fixture(scope='module')
def dynamics():
    import walker_sim.dynamics
    return walker_sim.dynamics


def _sim_params(slope):
    from walker_sim.params import WalkerParams
    return dataclasses.replace(WalkerParams(), slope=slope)


def _sim_blocks(dynamics, blocks):
    """The oracle's block tuples as the simulator's Constraint values."""
    constraint = dynamics.Constraint
    made = {'body': lambda: constraint.body(), 'knee': lambda: constraint.knee()}
    return [made[b[0]]() if len(b) == 1 else getattr(constraint, b[0])(b[1], b[2])
            for b in blocks]


def test_mass_matrix_agrees_with_independent_derivation(model, dynamics):
    worst = 0.0
    for state in _states(11):
        params = _sim_params(state.slope)
        expected = model.mass_matrix(ModelValues.from_params(params), state.q)
        actual = np.asarray(dynamics.mass_matrix(params, state.q), dtype=float)
        assert actual.shape == (8, 8)
        worst = max(worst, _relative(actual, expected))
    assert worst < 1e-10


def test_generalized_forces_agree_with_independent_derivation(model, dynamics):
    worst = 0.0
    for state in _states(12):
        params = _sim_params(state.slope)
        args = (state.q, state.qd, state.equilibrium, state.stiffness, state.damping)
        expected = model.generalized_forces(ModelValues.from_params(params), *args)
        actual = np.asarray(dynamics.generalized_forces(params, *args), dtype=float)
        assert actual.shape == (8,)
        worst = max(worst, _relative(actual, expected))
    assert worst < 1e-8


@pytest.mark.parametrize('phase', PHASE_SETS.values(), ids=PHASE_SETS.keys())
def test_constrained_accelerations_agree_with_independent_derivation(model, dynamics, phase):
    worst_qdd = worst_multipliers = 0.0
    for raw in _states(13):
        state, blocks = _consistent_state(model, raw, phase)
        params = _sim_params(state.slope)
        args = (state.q, state.qd, state.equilibrium, state.stiffness, state.damping)
        expected = model.constrained_accelerations(
            ModelValues.from_params(params), *args, blocks)
        qdd, multipliers = dynamics.constrained_accelerations(
            params, *args, _sim_blocks(dynamics, blocks))
        worst_qdd = max(worst_qdd, _relative(qdd, expected[0]))
        worst_multipliers = max(worst_multipliers, _relative(multipliers, expected[1]))
    assert worst_qdd < 1e-8
    assert worst_multipliers < 1e-8


@pytest.mark.parametrize('phase', PHASE_SETS.values(), ids=PHASE_SETS.keys())
def test_constrained_accelerations_agree_off_the_manifold_without_stabilisation(
        model, dynamics, phase):
    worst = 0.0
    for state in _states(14)[:25]:
        params = _sim_params(state.slope)
        blocks = [b if len(b) == 1 else b + (0.3,) for b in phase]
        args = (state.q, state.qd, state.equilibrium, state.stiffness, state.damping)
        expected, _ = model.constrained_accelerations(
            ModelValues.from_params(params), *args, blocks)
        qdd, _ = dynamics.constrained_accelerations(params, *args, _sim_blocks(dynamics, blocks))
        worst = max(worst, _relative(qdd, expected))
    assert worst < 1e-8


def test_energies_agree_with_independent_derivation(model, dynamics):
    for state in _states(15)[:25]:
        params = _sim_params(state.slope)
        sim = dynamics.Model(params)
        kinetic, potential, spring = model.energies(
            ModelValues.from_params(params), state.q, state.qd, state.equilibrium,
            state.stiffness)
        assert sim.kinetic_energy(state.q, state.qd) == pytest.approx(kinetic, rel=1e-12)
        assert sim.potential_energy(state.q) == pytest.approx(potential, rel=1e-12)
        assert sim.spring_energy(state.q, state.equilibrium, state.stiffness) == pytest.approx(
            spring, rel=1e-12)
