"""Compiled glue of the in-process closed loop: topic values in, checked commands out.

Both kernels compute exactly what the plain-value functions the nodes use compute
(walker_sim.messages.joint_state_values, contact_values and odometry_values into
SensorAssembler.pack; messages.command_from_joint_state), with no intermediate lists or
objects; test/cpg_walker/test_loop_fast_path.py holds them equal, value for value.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from walker_sim import kernel_cache  # noqa: F401 (numba's cache keyed by all kernel sources)

from cpg_controller import fast_kernels as fk
from walker_sim import kernels as kn

__all__ = ['clamped_commands', 'topic_values']

_R_POSITION, _R_VELOCITY, _R_FLAGS, _R_FORCES = (fk.R_POSITION, fk.R_VELOCITY, fk.R_FLAGS,
                                                 fk.R_FORCES)
_R_HIP_X, _R_HIP_Y, _R_PITCH_RATE = fk.R_HIP_X, fk.R_HIP_Y, fk.R_PITCH_RATE
_XH, _YH, _THB = kn.XH, kn.YH, kn.THB


@njit(cache=True)
def topic_values(q, qd, slots, flags, normal_index, forces, raw):
    """Fill a SensorAssembler's raw array (fast_kernels R_* layout) but for the pitch.

    Args:
        q, qd: the walker's coordinates and rates (8,).
        slots: leg-label slot of each JOINT_NAMES joint (messages._LEG_SLOTS[stance]).
        flags: contact flags of CONTACT_NAMES (1.0 / 0.0) for the mode.
        normal_index: index into `forces` of each contact point's normal force.
        forces: named contact forces (kernels.NF_*), N.
        raw: the array to fill: joint angles (rad) and rates (rad/s) by side, hip x, y (m),
            pitch rate (rad/s), contact flags, normal forces (N). R_PITCH is left alone.
    """
    phi, phid = kn.joint_angles(q, qd)
    for i in range(6):
        raw[_R_POSITION + i] = phi[slots[i]]
        raw[_R_VELOCITY + i] = phid[slots[i]]
    raw[_R_HIP_X] = q[_XH]
    raw[_R_HIP_Y] = q[_YH]
    raw[_R_PITCH_RATE] = qd[_THB]
    for i in range(4):
        raw[_R_FLAGS + i] = flags[i]
        raw[_R_FORCES + i] = forces[normal_index[i]]


@njit(cache=True)
def clamped_commands(equilibrium, stiffness, max_equilibrium, max_stiffness):
    """(ok, equilibrium, stiffness): the checks and clamps of JointCommands.checked.

    ok is False when a value is not finite or a stiffness is negative (the arrays are then
    meaningless; the caller raises through the checked path). Otherwise the equilibria
    clipped to +-max_equilibrium (rad) and the stiffnesses to at most max_stiffness
    (N m/rad), as np.clip and np.minimum do, in new arrays.
    """
    eq = np.empty(6)
    k = np.empty(6)
    for i in range(6):
        e, s = equilibrium[i], stiffness[i]
        if not (np.isfinite(e) and np.isfinite(s)) or s < 0.0:
            return False, eq, k
        eq[i] = min(max(e, -max_equilibrium), max_equilibrium)
        k[i] = min(s, max_stiffness)
    return True, eq, k
