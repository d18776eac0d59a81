"""Shared builders of walker states for the physics tests."""

import numpy as np

from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode, Model
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import JointCommands, Walker, WalkerState
from walker_sim.standin import StandInController, orbit_state

PARAMS = WalkerParams()
MODEL = Model(PARAMS)


def consistent(q, qd, knee_locked=True):
    """Make q/qd satisfy the BODY (and KNEE) constraints."""
    q, qd = np.array(q, float), np.array(qd, float)
    q[kn.THB] = 0.5 * (q[kn.TH1] + q[kn.TH2])
    qd[kn.THB] = 0.5 * (qd[kn.TH1] + qd[kn.TH2])
    if knee_locked:
        q[kn.TH2S], qd[kn.TH2S] = q[kn.TH2], qd[kn.TH2]
    return q, qd


def lift_to(q, point, height):
    """Shift the hip vertically so that `point` (kernels.PT_*) is at `height` (level ground)."""
    q = np.array(q, float)
    q[kn.YH] += height - MODEL.points(q)[point, 1]
    return q


def random_free_state(rng, knee_locked=True):
    """A random airborne configuration with plausible angles and rates."""
    q = np.zeros(8)
    q[kn.TH1] = rng.uniform(-0.4, 0.4)
    q[kn.TH2] = rng.uniform(-0.4, 0.4)
    q[kn.TH2S] = q[kn.TH2] - rng.uniform(0.0, 0.8)
    q[kn.TH1F] = rng.uniform(-0.3, 0.3)
    q[kn.TH2F] = rng.uniform(-0.3, 0.3)
    q[kn.YH] = 0.9
    qd = rng.uniform(-2.0, 2.0, 8)
    return consistent(q, qd, knee_locked)


def angular_momentum(model, q, qd, about):
    """Angular momentum of the whole walker about a fixed world point, kg m^2/s."""
    m, inertia = kn.body_masses(model.P)
    pts = model.points(q)[:6]
    vel = model.point_velocities(q, qd)[:6]
    r = pts - np.asarray(about)[None, :]
    spin = inertia * qd[[kn.TH1, kn.TH2, kn.THB, kn.TH2S, kn.TH1F, kn.TH2F]]
    return float(np.sum(m * (r[:, 0] * vel[:, 1] - r[:, 1] * vel[:, 0]) + spin))


def run_standin(control_period=0.0005, duration=20.0, record=None):
    """Walk the reference gait from its orbit state; returns (walker, heel strikes, events)."""
    sim = SimParams(control_period=control_period, substeps=1 if control_period < 1e-3 else 2)
    walker = Walker(PARAMS, sim, orbit_state())
    ctrl = StandInController()
    strikes, events = [], []
    for _ in range(int(round(duration / control_period))):
        result = walker.step(ctrl.commands(walker.state))
        for e in result.events:
            events.append(e)
            if e.kind == 'heel_strike':
                ctrl.heel_strike(e.time)
                strikes.append((e.time, walker.q[kn.XH]))
        if record is not None:
            record(walker, result)
        if result.fallen:
            break
    return walker, np.array(strikes), events


def hold(eq, k):
    """JointCommands from plain lists."""
    return JointCommands(np.asarray(eq, float), np.asarray(k, float))


__all__ = ['Foot', 'Mode', 'WalkerState', 'Walker', 'SimParams', 'PARAMS', 'MODEL']
