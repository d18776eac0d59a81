"""Coulomb friction (a finite friction_coefficient): the sliding contacts' dynamics against
the independent Lagrangian derivation, the power friction takes, frictional impacts, and a
walk whose touchdowns have no no-slip solution."""

import dataclasses
import math

import numpy as np
import pytest

from independent_model import ModelValues, get_model
from walker_sim import contacts as ct
from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode, Model
from walker_sim.errors import ParameterError, PhaseSpecError, StateError
from walker_sim.params import WalkerParams

MU = 0.7
# (blocks of the oracle, the simulator's foot states, slide directions); a sliding block is
# ('slide', kind, foot): kind 'heel', 'toe' or 'flat'.
CASES = {
    'knee_flat1_toeslide2': ([('body',), ('knee',), ('flat', 1), ('slide', 'toe', 2)],
                             (True, Foot.FLAT, Foot.TOE_SLIDE), (0, -1)),
    'heelslide1': ([('body',), ('slide', 'heel', 1)],
                   (False, Foot.HEEL_SLIDE, Foot.AIR), (1, 0)),
    'flatslide1_toe2': ([('body',), ('slide', 'flat', 1), ('toe', 2)],
                        (False, Foot.FLAT_SLIDE, Foot.TOE), (1, 0)),
    'knee_heelslide1_toeslide2': ([('body',), ('knee',), ('slide', 'heel', 1),
                                   ('slide', 'toe', 2)],
                                  (True, Foot.HEEL_SLIDE, Foot.TOE_SLIDE), (-1, 1)),
}


@pytest.fixture(scope='module')
def oracle():
    return get_model()


def _rows(oracle, values, q, qd, blocks, points):
    """The oracle's constraint rows (xi, Phi, bias) and force columns of a case.

    A sliding point contributes its normal row and the column n - mu s t; a sticking block
    all its rows, each its own column.
    """
    xis, rows, biases, cols, frictions = [], [], [], [], []
    for block in blocks:
        if block[0] != 'slide':
            kind = block[0]
            full = block if len(block) == 1 else (kind, block[1],
                                                  _anchor(values, points, kind, block[1]))
            xi, jac, bias = oracle.constraint(values, q, qd, full)
            xis.extend(xi)
            rows.extend(jac)
            biases.extend(bias)
            cols.extend(jac)
            frictions.extend([None] * len(xi))
            continue
        _, kind, foot, direction = block
        for point in (('heel', 'toe') if kind == 'flat' else (kind,)):
            s0 = _anchor(values, points, point, foot)
            xi, jac, bias = oracle.constraint(values, q, qd, (point, foot, s0))
            xis.append(xi[1])  # the normal row; row 0 is the tangential one
            rows.append(jac[1])
            biases.append(bias[1])
            cols.append(jac[1] - MU * direction * jac[0])
            frictions.append((foot, point, jac[0], direction))
    return (np.array(xis), np.array(rows), np.array(biases), np.array(cols), frictions)


def _anchor(values, points, point, foot):
    tangent = np.array([np.cos(values.slope), -np.sin(values.slope)])
    return float(tangent @ points[2 * (foot - 1) + (1 if point == 'toe' else 0)])


def _state(oracle, rng, blocks):
    """A random state on the case's manifold; the sliding points moving their own way."""
    values = ModelValues(slope=rng.uniform(0.0, 0.1))
    theta_2 = rng.uniform(-0.6, 0.6)
    q = np.array([rng.uniform(-1, 1), rng.uniform(0.65, 0.85), rng.uniform(-0.5, 0.5), theta_2,
                  rng.uniform(-0.3, 0.3), theta_2 - rng.uniform(0.0, 1.0),
                  rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)])
    qd = rng.uniform(-2.0, 2.0, 8)
    points = oracle.contact_points(values, q)
    for _ in range(50):
        xi, jac, _, _, _ = _rows(oracle, values, q, qd, blocks, points)
        if np.max(np.abs(xi)) < 1e-14:
            break
        q = q - np.linalg.lstsq(jac, xi, rcond=None)[0]
    points = oracle.contact_points(values, q)
    _, jac, _, _, _ = _rows(oracle, values, q, qd, blocks, points)
    qd = qd - np.linalg.pinv(jac) @ (jac @ qd)
    return values, q, qd, points


def _sim_mode(values, points, case):
    (knee, foot1, foot2), slides = CASES[case][1], CASES[case][2]
    tangent = np.array([np.cos(values.slope), -np.sin(values.slope)])
    anchors = tuple(float(tangent @ p) for p in points)
    return Mode(knee, foot1, foot2, anchors, slides)


def _blocks(case):
    blocks, _, slides = CASES[case]
    return [b + (slides[b[2] - 1],) if b[0] == 'slide' else b for b in blocks]


def _oracle_accelerations(oracle, values, q, qd, commands, blocks, points):
    mass = oracle.mass_matrix(values, q)
    force = oracle.generalized_forces(values, q, qd, *commands)
    _, jac, bias, cols, frictions = _rows(oracle, values, q, qd, blocks, points)
    n = jac.shape[0]
    kkt = np.block([[mass, -cols.T], [jac, np.zeros((n, n))]])
    sol = np.linalg.solve(kkt, np.concatenate([force, -bias]))
    return sol[:8], sol[8:], frictions


def _params(values):
    return dataclasses.replace(WalkerParams(), slope=values.slope, friction_coefficient=MU)


@pytest.mark.parametrize('case', CASES)
def test_sliding_contacts_agree_with_the_independent_derivation(oracle, case):
    rng = np.random.default_rng(21)
    blocks = _blocks(case)
    worst_qdd = worst_force = 0.0
    for _ in range(40):
        values, q, qd, points = _state(oracle, rng, blocks)
        commands = (rng.uniform(-0.5, 0.5, 6), rng.uniform(0, 300, 6), rng.uniform(0, 3, 6))
        expected, lam, frictions = _oracle_accelerations(oracle, values, q, qd, commands,
                                                         blocks, points)
        model = Model(_params(values))
        qdd, nf = model.accelerations(q, qd, *commands, _sim_mode(values, points, case))
        worst_qdd = max(worst_qdd, np.linalg.norm(qdd - expected) / np.linalg.norm(expected))
        # The sliding rows' multipliers are the normal forces; the friction sits in the
        # point's tangential slot at -mu s N (Coulomb's law, against the slide).
        for k, fr in enumerate(frictions):
            if fr is None:
                continue
            foot, point, _, direction = fr
            slot = (ct.heel_slot if point == 'heel' else ct.toe_slot)(foot)
            normal = lam[k]
            worst_force = max(worst_force, abs(nf[slot] - normal) / max(1.0, abs(normal)),
                              abs(nf[slot - 1] + MU * direction * normal)
                              / max(1.0, abs(normal)))
    assert worst_qdd < 1e-8
    assert worst_force < 1e-8


@pytest.mark.parametrize('case', CASES)
def test_friction_takes_mu_n_times_the_sliding_speed(oracle, case):
    """Power balance: dE/dt = joint damping power + the friction forces' power, which is
    -mu N |v_t| for every point sliding the way it moves (never positive)."""
    rng = np.random.default_rng(22)
    blocks = _blocks(case)
    checked = 0
    for _ in range(60):
        values, q, qd, points = _state(oracle, rng, blocks)
        _, _, _, _, frictions = _rows(oracle, values, q, qd, blocks, points)
        speeds = [fr[2] @ qd for fr in frictions if fr is not None]
        directions = [fr[3] for fr in frictions if fr is not None]
        if any(s * d <= 0.05 for s, d in zip(speeds, directions)):
            continue  # a point moving against its slide direction is not this mode's state
        commands = (rng.uniform(-0.5, 0.5, 6), rng.uniform(0, 300, 6), rng.uniform(0, 3, 6))
        model = Model(_params(values))
        qdd, nf = model.accelerations(q, qd, *commands, _sim_mode(values, points, case))
        energy_rate, damping_power = oracle.power_balance(values, q, qd, *commands, qdd)
        friction_power = 0.0
        for fr, speed in zip([f for f in frictions if f is not None], speeds):
            foot, point, _, _ = fr
            slot = (ct.heel_slot if point == 'heel' else ct.toe_slot)(foot)
            friction_power += -MU * nf[slot] * abs(speed)
        scale = np.abs(oracle.generalized_forces(values, q, qd, *commands)).sum()
        assert energy_rate == pytest.approx(damping_power + friction_power, abs=1e-8 * scale)
        checked += 1
    assert checked >= 5


def _touchdown_cases(rng, count):
    """States of the reference 'orbit' posture with foot 2's toe at the ground and random
    rates that bring it down, for a touchdown impact into (foot 1 heel, foot 2 toe)."""
    from walker_sim.standin import ORBIT_MODE, ORBIT_Q
    model = Model(WalkerParams())
    air = dataclasses.replace(ORBIT_MODE, foot2=Foot.AIR)
    out = []
    while len(out) < count:
        qd = rng.uniform(-2.0, 2.0, 8)
        qd, _ = model.impact(ORBIT_Q, qd, air)  # consistent with the stance heel only
        v = model.point_velocities(ORBIT_Q, qd)[kn.PT_TOE2]
        if v[1] < -0.05:
            out.append(qd)
    return ORBIT_Q, out, ORBIT_MODE


@pytest.mark.parametrize('mu', [0.2, 0.6])
def test_frictional_touchdown_obeys_coulombs_law_and_momentum(oracle, mu):
    rng = np.random.default_rng(23)
    q, rates, mode = _touchdown_cases(rng, 60)
    params = dataclasses.replace(WalkerParams(), friction_coefficient=mu)
    model = Model(params)
    mass = oracle.mass_matrix(ModelValues.from_params(params), q)
    slid = stuck = 0
    for qd in rates:
        res = ct.impact_into(model, q, qd, mode, ('toe2',))
        if not res.admissible:
            continue
        imp = res.impulses
        # Linear momentum changes by the ground's impulses (world vectors), mass from the oracle.
        world = np.zeros(2)
        for foot in (1, 2):
            world += ct.tangential_force(imp, foot) * np.array([1.0, 0.0])
            world += ct.normal_force(imp, foot) * np.array([0.0, 1.0])
        assert mass[:2] @ (res.qd - qd) == pytest.approx(world, abs=1e-9)
        assert model.kinetic_energy(q, res.qd) <= model.kinetic_energy(q, qd) + 1e-12
        for foot in (1, 2):
            n_imp, t_imp = ct.normal_force(imp, foot), ct.tangential_force(imp, foot)
            state = res.mode.foot(foot)
            if state == Foot.AIR:
                assert n_imp == 0.0 and t_imp == 0.0
                continue
            assert n_imp >= -1e-9
            assert abs(t_imp) <= mu * n_imp + 1e-9  # inside the cone, or on it
            point = ct.sliding_point(state)
            v_after = model.point_velocities(q, res.qd)[ct.point_index(foot, point)]
            assert abs(v_after[1]) < 1e-9  # no bounce, no penetration
            if state in ct.SLIDING:
                direction = res.mode.slide(foot)
                v_before = model.point_velocities(q, qd)[ct.point_index(foot, point)]
                assert t_imp == pytest.approx(-mu * direction * n_imp, abs=1e-12)
                # slides the way it moved; a point at rest, the way its impulse gives
                assert direction * v_before[0] > 0.0 or abs(v_before[0]) < 1e-9
                assert direction * v_after[0] >= -1e-9  # and the impact did not reverse it
                slid += 1
            else:
                assert abs(v_after[0]) < 1e-9
                stuck += 1
    assert slid >= 5 and stuck >= 5


def test_unlimited_friction_keeps_the_no_slip_model():
    """With the default (+inf) the cone and slide guards are off and a touchdown whose no-slip
    impulse pulls is not admissible, as in the paper's model."""
    params = WalkerParams()
    assert params.friction_coefficient == math.inf and not params.has_friction_limit
    mode = np.array([1, int(Foot.FLAT), int(Foot.TOE), 0, 0], dtype=np.int64)
    g = kn.guards(params.as_array(), np.zeros(kn.NQ), np.zeros((kn.NPT, 2)),
                  np.full(kn.NF_SIZE, 100.0), mode, np.zeros(5), np.zeros(2))
    assert all(g[i] == kn.INACTIVE for i in (kn.G_CONE1, kn.G_CONE2, kn.G_SLIDE1,
                                             kn.G_SLIDE2))
    finite = dataclasses.replace(params, friction_coefficient=0.5).as_array()
    nf = np.zeros(kn.NF_SIZE)
    nf[1:5] = (30.0, 100.0, 0.0, 20.0)  # foot 1: heel T, heel N, toe T, toe N
    g = kn.guards(finite, np.zeros(kn.NQ), np.zeros((kn.NPT, 2)), nf, mode, np.zeros(5),
                  np.zeros(2))
    assert g[kn.G_CONE1] == pytest.approx(0.5 * 120.0 - 30.0)


def test_friction_and_slide_direction_are_checked():
    with pytest.raises(ParameterError, match='friction_coefficient'):
        WalkerParams(friction_coefficient=-0.1)
    with pytest.raises(ParameterError, match='friction_coefficient'):
        WalkerParams(friction_coefficient=float('nan'))
    with pytest.raises(StateError, match='slide direction'):
        Mode(True, Foot.FLAT, Foot.TOE, slides=(1, 0))
    with pytest.raises(StateError, match='slide direction'):
        Mode(True, Foot.FLAT_SLIDE, Foot.TOE)
    with pytest.raises(StateError, match='slide direction'):
        Mode(True, Foot.TOE_SLIDE, Foot.TOE, slides=(2, 0))


@pytest.fixture(scope='module')
def pushoff_start():
    """The stand-in orbit's section state (0.4565 m/s), where the push-off program starts."""
    from walker_sim import orbits as ob
    seed = ob.seed_from_simulator(steps=2)
    orbit, _ = ob.find_orbit(ob.OrbitProblem(ob.sequence_of(seed)), ob.section_coords(seed),
                             multipliers=False)
    return orbit.outcome.start


def _walk_pushoff(start, params, until):
    from walker_sim import orbits as ob
    from walker_sim.params import SimParams
    from walker_sim.simulator import Walker
    from walker_sim.standin import controller_for
    w = Walker(params, SimParams(), start)
    ctrl = controller_for(ob.PUSHOFF_SEED)
    ctrl.heel_strike(start.t)
    events, samples = [], []
    while not w.fallen and w.t < until:
        res = w.step(ctrl.commands(w.state))
        events.extend(res.events)
        for e in res.events:
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
        samples.append((w.mode, res.forces.copy()))
    return w, events, samples


def test_pushoff_touchdown_without_a_no_slip_solution_slides_and_sticks(pushoff_start):
    """The push-off step's trailing toe is at the ground moving backward at the heel
    strike, and the knee strike right after it would drive it into the ground: the impact
    keeps it.  No-slip contacts (the paper's) cannot keep it without pulling: a fall.  With
    mu = 0.8 the toe slides out of the impacts, friction stops it within a millisecond and
    it sticks; the walk goes on, Coulomb's law holding at every sample."""
    no_slip, events, _ = _walk_pushoff(pushoff_start, WalkerParams(), 1.5)
    assert no_slip.fallen and 'touchdown not admissible' in no_slip.fallen
    assert sum(e.kind == 'heel_strike' for e in events) == 1

    mu = 0.8
    params = dataclasses.replace(WalkerParams(), friction_coefficient=mu)
    w, events, samples = _walk_pushoff(pushoff_start, params, 3.0)
    assert not w.fallen, w.fallen
    strikes = [e.time for e in events if e.kind == 'heel_strike']
    assert len(strikes) >= 3
    assert w.min_clearance > -w.sim.penetration_limit
    # Right after the first heel strike: the trailing toe stays down sliding, then sticks.
    after = [e for e in events if strikes[0] <= e.time < strikes[0] + 0.005]
    side = next(e.side for e in after if e.kind == 'knee_strike')   # the trailing leg's
    at_strike = [e for e in after if e.side == side and e.time == strikes[0]]
    assert not [e for e in at_strike if e.kind in ('toe_off', 'lift_off')], at_strike
    assert [e for e in at_strike if e.kind == 'slip' and e.data[0] == 'toe'], at_strike
    sticks = [e for e in after if e.kind == 'stick' and e.side == side
              and e.time > strikes[0]]
    assert sticks and sticks[0].time - strikes[0] < 1e-3, after
    checked_slide = 0
    for mode, forces in samples:
        for foot in (1, 2):
            normal = ct.normal_force(forces, foot)
            tangential = ct.tangential_force(forces, foot)
            if mode.foot(foot) in ct.STICKING:
                assert abs(tangential) <= mu * normal + 1e-6
            elif mode.foot(foot) in ct.SLIDING and mode.slide(foot) != 0:
                assert tangential == pytest.approx(-mu * mode.slide(foot) * normal, abs=1e-9)
                checked_slide += 1
    assert checked_slide >= 1


def test_phase_integration_follows_the_friction_walk_event_for_event(pushoff_start):
    """The phase integrator over the sequence read from the simulator's events (slips and
    sticks at impacts and in flight, a sliding flat foot, heel-offs on a sliding foot)
    repeats the walk: the same events at the same times, through the push-off step and the
    one after it."""
    import copy
    from walker_sim import orbits as ob
    from walker_sim import phases as ph
    from walker_sim.params import SimParams
    from walker_sim.standin import controller_for
    params = dataclasses.replace(WalkerParams(), friction_coefficient=0.8)
    program = controller_for(ob.PUSHOFF_SEED)
    program.heel_strike(pushoff_start.t)
    _, events, _ = _walk_pushoff(pushoff_start, params, 1.8)
    strikes = [e.time for e in events if e.kind == 'heel_strike']
    span = [e for e in events if e.time <= strikes[1]]
    assert {'slip', 'stick'} <= {e.kind for e in span}
    assert any(e.kind == 'slip' and e.data[0] == 'flat' for e in span)
    sequence = ph.sequence_from_events(span, pushoff_start)
    res = ph.integrate(sequence, pushoff_start, copy.deepcopy(program), params, SimParams())
    assert [(e.kind, e.side, e.data) for e in res.events] == [
        (e.kind, e.side, e.data) for e in span]
    assert max(abs(a.time - b.time) for a, b in zip(res.events, span)) == 0.0


def test_phases_know_the_friction_guards():
    from walker_sim import phases as ph
    sliding = ph.Contacts(True, Foot.HEEL, Foot.TOE_SLIDE)
    with_friction = ph.active_guards(sliding, friction=True)
    assert ph.Guard.SLIDE2 in with_friction and ph.Guard.CONE1 in with_friction
    assert ph.Guard.CONE2 not in with_friction and ph.Guard.SLIDE1 not in with_friction
    assert not {ph.Guard.SLIDE2, ph.Guard.CONE1} & set(ph.active_guards(sliding))
    ph.Phase(sliding, ph.Guard.SLIDE2)  # a slide that ends in a stick is a phase
    with pytest.raises(PhaseSpecError, match='cannot fire'):
        ph.Phase(ph.Contacts(True, Foot.HEEL, Foot.TOE), ph.Guard.SLIDE2)
