"""RunData of a walk in one process, for the bag analysis' metrics, cycle curves and human
comparison without recording a bag: the same joint_states, odom and foot_contacts values
walker_sim would publish, every control period."""

from __future__ import annotations

import numpy as np

from cpg_walker.analysis.loading import GaitEvent, RunData

__all__ = ['walk_run_data']


def walk_run_data(loop, until: float, name: str = 'in-process') -> tuple[RunData, list]:
    """Step a cpg_walker.loop.closed_loop.ClosedLoop until sim time `until` (s) or a fall.

    Returns:
        (RunData of the walk, the simulator's events in order).
    """
    from walker_sim import messages
    t, joints, odom, contacts, events = [], [], [], [], []
    while loop.walker.t < until and not loop.walker.fallen:
        res = loop.step()
        events += res.events
        s = res.state
        t.append(s.t)
        joints.append(messages.joint_state_values(s, loop.sim, loop.command)[0])
        o = messages.odometry_values(s.q, s.qd)
        odom.append((o.x, o.y, o.pitch, o.vx))
        contacts.append(messages.contact_values(s.mode, res.forces, s.stance_side)[0])
    t, odom = np.array(t), np.array(odom).reshape(-1, 4)
    none = (np.zeros(0), np.zeros(0))
    run = RunData(name, t, np.array(joints), t, odom[:, :2], odom[:, 2], odom[:, 3], t,
                  np.array(contacts) > 0.5, [GaitEvent(e.time, e.kind, e.side) for e in events],
                  none, none)
    return run, events
