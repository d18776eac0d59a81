"""The closed loop's compiled glue computes what the nodes' plain-value functions compute."""

import numpy as np
import pytest

from cpg_controller.assembly import CONTACT_NAMES, SensorAssembler
from cpg_controller.signals import JOINT_NAMES
from cpg_walker.loop import closed_loop
from cpg_walker.loop.kernels import clamped_commands
from walker_sim import messages
from walker_sim.errors import CommandError
from walker_sim.params import SimParams
from walker_sim.simulator import JointCommands


def node_route(loop, state, forces):
    """Packed sensors as the cpg_controller node gets them from walker_sim's topics."""
    position, velocity, _ = messages.joint_state_values(state, loop.sim, loop.command)
    flags, _, normal = messages.contact_values(state.mode, forces, state.stance_side)
    odom = messages.odometry_values(state.q, state.qd)
    assembler = SensorAssembler(stance_leg=state.stance_side, slope=loop.params.slope)
    return assembler.pack(7, JOINT_NAMES, position, velocity,
                          (odom.x, odom.y, *odom.quaternion_zw, odom.pitch_rate),
                          CONTACT_NAMES, flags, normal).copy()


def loop_route(loop, state, forces):
    """Packed sensors through the loop's compiled path, from the same state."""
    assembler = SensorAssembler(stance_leg=state.stance_side, slope=loop.params.slope)
    loop.assembler, loop.forces = assembler, forces
    loop.walker.t, loop.walker.q, loop.walker.qd = state.t, state.q, state.qd
    loop.walker.mode, loop.walker.stance = state.mode, state.stance_side
    packed = {}
    original = loop.assembler.pack_raw
    loop.assembler.pack_raw = lambda ns: packed.setdefault('x', original(ns).copy())
    loop._control()
    return packed['x']


def test_the_packed_sensors_equal_the_node_route_over_a_walk():
    walk = closed_loop.ClosedLoop()
    probe = closed_loop.ClosedLoop()
    seen = set()
    for _ in range(1500):   # 3 s: both stance sides, single and double support
        result = walk.step()
        state, forces = result.state, result.forces
        want = node_route(walk, state, forces)
        got = loop_route(probe, state, forces)
        assert np.array_equal(got, want), (state.t, state.mode)
        seen.add((state.mode.foot1, state.mode.foot2, state.stance_side))
    assert len(seen) >= 4 and {s for *_, s in seen} == {'left', 'right'}


def test_the_clamped_commands_equal_the_checked_ones():
    sim = SimParams()
    rng = np.random.default_rng(3)
    for _ in range(200):
        eq = rng.normal(0.0, 1.5, 6)
        k = np.abs(rng.normal(0.0, 1500.0, 6))
        k[rng.integers(6)] = rng.choice([0.0, sim.max_stiffness, 3e3])
        eq[rng.integers(6)] = rng.choice([-0.0, sim.max_equilibrium, -4.0])
        ok, got_eq, got_k = clamped_commands(eq, k, sim.max_equilibrium, sim.max_stiffness)
        want = JointCommands.checked(eq, k, sim)
        assert ok
        assert np.array_equal(got_eq, want.equilibrium) and np.array_equal(got_k, want.stiffness)
        assert np.array_equal(np.signbit(got_eq), np.signbit(want.equilibrium))
    for bad_eq, bad_k in ((np.nan, 1.0), (np.inf, 1.0), (0.1, np.nan), (0.1, -1.0)):
        eq, k = np.zeros(6), np.ones(6)
        eq[2], k[4] = bad_eq, bad_k
        assert not clamped_commands(eq, k, sim.max_equilibrium, sim.max_stiffness)[0]


def test_a_bad_cpg_command_raises_the_joint_commands_error(monkeypatch):
    loop = closed_loop.ClosedLoop()
    loop.step()
    good = loop.cpg.step_packed

    def negative_stiffness(*args):
        cmd = good(*args)
        cmd.stiffness[1] = -2.0
        return cmd

    monkeypatch.setattr(loop.cpg, 'step_packed', negative_stiffness)
    with pytest.raises(CommandError, match='stiffness must be >= 0'):
        loop.step()
