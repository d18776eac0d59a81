"""Quiet control periods of the closed loop in one compiled call.

Most control periods of a walk hold no event: no contact changes, no heel strike, no fall.
For a run of such periods the loop's per-period Python (the topic values, the sensor
assembly, Cpg.step_packed, the command checks, Walker.step, the supervisor's samples) is the
same computation every time, so `quiet_periods` does it all in one compiled loop: for each
period the CPG's sensors from the walker's state, one CPG step, the clamped command, and
the walker's integration to the end of the period, calling the very kernels the Python path
calls, in the same order, with the same arguments. Its results are bit-identical
(test/cpg_walker/test_loop_fused.py).

A period that is not quiet stops the kernel, and ClosedLoop.step runs it. If its own
integration stopped it (a guard crossing, a penetration, a possible start of a swing), the
kernel hands it over half done: its CPG step and its first kn.advance call are made, and
step() goes on from there (the event, the rest of the period) as always. If a check stopped
it (the CPG's sensors or status, the command, the timing), it is left untouched.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit
from walker_sim import kernel_cache  # noqa: F401 (numba's cache keyed by all kernel sources)

from cpg_controller import fast_kernels as fk
from cpg_walker.loop.kernels import clamped_commands, topic_values
from walker_sim import kernels as kn
from walker_sim.simulator import JointCommands

__all__ = ['QuietSpan', 'QUIET', 'quiet_periods', 'run_quiet']

# Why quiet_periods stopped (its second return value).
(FULL, EVENT, PENETRATION, SWING, CPG_STATUS, COMMAND, TIMING, LINALG,
 NOT_QUIET) = range(9)
QUIET = FULL  # every requested period was quiet
REASONS = ('full', 'event', 'penetration', 'swing may start', 'cpg status', 'command',
           'timing', 'singular constraints', 'not quiet')
HANDED_OVER = (EVENT, PENETRATION, SWING)  # the reasons that hand the period over
SWING_MARGIN = 1e-9  # m: a swing foot this close to the clearance goes through Python
_OK = fk.OK
_R_PITCH = fk.R_PITCH
_C_EQ, _C_K = fk.C_EQUILIBRIUM, fk.C_STIFFNESS
_THB, _PT_HEEL2, _PT_TOE2 = kn.THB, kn.PT_HEEL2, kn.PT_TOE2


@njit(cache=True)
def _swing_height(P, a, q):
    """The lower of foot 2's heel and toe above the ground under it (m)."""
    pos = kn.kinematics(a, q, np.zeros(8))[0]
    sg, cg = np.sin(P[kn.P_SLOPE]), np.cos(P[kn.P_SLOPE])
    return min(kn.height_above_ground(P, sg, cg, pos[_PT_HEEL2, 0], pos[_PT_HEEL2, 1]),
               kn.height_above_ground(P, sg, cg, pos[_PT_TOE2, 0], pos[_PT_TOE2, 1]))


@njit(cache=True)
def quiet_periods(n_max, timing, walker, layout, assembler, cpg, drive, state, out, handoff):
    """Run up to n_max quiet control periods; returns (periods done, reason code).

    A period stopped by its integration (EVENT, PENETRATION, SWING) is handed over: its CPG
    step stays done and `handoff` receives what Walker.step needs to go on with it (the first
    kn.advance call's q, qd, forces and (time advanced, guard, lowest height), the command
    and the period's stamp); any other stop leaves the period untouched.

    Each argument but n_max is a tuple of arrays and numbers:
        timing: (control period s, integration step s, event tolerance s, penetration
            limit m, max CPG step s, max equilibrium rad, max stiffness N m/rad, swing
            check 0/1, swing clearance m).
        walker: (P, lever arms, mode array, anchors, guard offsets) of the Walker.
        layout: (side-to-leg index, joint damping N m s/rad, JOINT_NAMES leg slots,
            contact flags, normal-force indices) of the walker's mode and stance side.
        assembler: (raw R_* array, packed sensors array, stance leg, 1 if a heel strike has
            been consumed, its stamp ns).
        cpg: Cpg.kernel_arrays plus two scratch arrays for x and memory.
        drive: (u_e, u_s).
        state: arrays updated at every completed period: t (1,), q (8,), qd (8,), named
            forces, last CPG stamp ns (1,), command (12: equilibria then stiffnesses),
            lowest heel or toe height seen (1,), periods done (1,).
        out: (t, q, qd) at the end of each period, (n_max,), (n_max, 8), (n_max, 8).
        handoff: (q (8,), qd (8,), forces, (3,), command (12,), stamp ns (1,)).
    """
    period, h_sim, tol, pen_limit, max_step, max_eq, max_k, swing_check, clear = timing
    P, arms, mode, anchors, offsets = walker
    leg_index, damp, slots, flags, normal_index = layout
    raw, packed, stance, has_strike, strike_ns = assembler
    kc, sp_index, sp_values, b, x, mem, work, saved, cmd_out, x_keep, mem_keep = cpg
    u_e, u_s = drive
    t_arr, q, qd, forces, last_ns, command, low, done = state
    out_t, out_q, out_qd = out
    eq_leg, k_leg = np.empty(6), np.empty(6)
    for j in range(n_max):
        t = t_arr[0]
        ns = np.int64(np.rint(t * 1e9))
        # The sensors, as ClosedLoop._control builds them.
        pitch = q[_THB]
        z, w = math.sin(0.5 * pitch), math.cos(0.5 * pitch)
        if not abs(math.hypot(z, w) - 1.0) < 1e-3:
            return j, CPG_STATUS
        raw[_R_PITCH] = 2.0 * math.atan2(z, w)
        topic_values(q, qd, slots, flags, normal_index, forces, raw)
        since = max(0.0, (ns - strike_ns) * 1e-9) if has_strike else 0.0
        if fk.assemble(raw, packed, stance, since, False) != _OK:
            return j, CPG_STATUS
        dt = min((ns - last_ns[0]) * 1e-9, max_step)
        if not 0.0 < dt <= max_step:
            return j, TIMING
        x_keep[:] = x
        mem_keep[:] = mem
        status = fk.cpg_step(kc, sp_index, sp_values, b, x, mem, packed, u_e, u_s, dt, work,
                             saved, cmd_out)
        ok, eq, k = clamped_commands(cmd_out[_C_EQ:_C_EQ + 6], cmd_out[_C_K:_C_K + 6],
                                     max_eq, max_k)
        t_end = t + period
        rem = t_end - t
        if status != _OK or not ok or rem <= 1e-12:
            x[:] = x_keep
            mem[:] = mem_keep
            return j, (CPG_STATUS if status != _OK else COMMAND if not ok else TIMING)
        # The walker's period, as Walker.step integrates one without an event.
        for i in range(6):
            eq_leg[i] = eq[leg_index[i]]
            k_leg[i] = k[leg_index[i]]
        n = max(1, math.ceil(rem / h_sim - 1e-9))
        q1, qd1, adv_dt, gi, lowest, nf = kn.advance(P, arms, q, qd, n, rem / n, eq_leg, k_leg,
                                                damp, mode, anchors, offsets, tol)
        reason = FULL
        if gi >= 0:
            reason = EVENT
        elif lowest < -pen_limit:
            reason = PENETRATION
        elif swing_check and _swing_height(P, arms, q1) > clear - SWING_MARGIN:
            reason = SWING
        if reason != FULL:   # handed over, CPG stepped: Walker.step goes on from q1, qd1
            h_q, h_qd, h_nf, h_scalars, h_command, h_ns = handoff
            h_q[:] = q1
            h_qd[:] = qd1
            h_nf[:] = nf
            h_scalars[0], h_scalars[1], h_scalars[2] = adv_dt, gi, lowest
            h_command[:6] = eq
            h_command[6:] = k
            h_ns[0] = ns
            return j, reason
        q[:] = q1
        qd[:] = qd1
        t_arr[0] = t_end
        forces[:] = nf
        last_ns[0] = ns
        command[:6] = eq
        command[6:] = k
        low[0] = min(low[0], lowest)
        out_t[j] = t_end
        out_q[j] = q1
        out_qd[j] = qd1
        done[0] = j + 1
    return n_max, FULL


@dataclasses.dataclass(frozen=True)
class QuietSpan:
    """Periods run by run_quiet: their end times (s) and states (q, qd), and why it stopped
    (REASONS[reason]; FULL when all requested periods were run)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    reason: int

    @property
    def count(self) -> int:
        """Periods run."""
        return len(self.t)


class _Buffers:
    """Scratch and output arrays of one loop's quiet runs."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.out = (np.empty(n), np.empty((n, 8)), np.empty((n, 8)))
        self.x_keep, self.mem_keep = np.empty(30), np.empty(fk.N_MEMORY)
        self.t, self.last_ns, self.low = np.empty(1), np.empty(1, np.int64), np.empty(1)
        self.done, self.command = np.zeros(1, np.int64), np.empty(12)
        self.handoff = (np.empty(8), np.empty(8), np.empty(kn.NF_SIZE), np.empty(3),
                        np.empty(12), np.empty(1, np.int64))


def eligible(loop) -> bool:
    """Whether the loop's next period may run through quiet_periods: the CPG has answered
    once, no heel strike waits for the CPG or the supervisor, the walker stands."""
    sup = loop.supervisor
    return (loop.last_ns is not None and loop.walker.fallen is None and loop.handoff is None
            and not loop.assembler.waiting and (sup is None or not sup.waiting))


def run_quiet(loop, n_max: int) -> QuietSpan:
    """Run up to n_max quiet periods of a ClosedLoop in one compiled call.

    The loop ends exactly as n ClosedLoop.step calls would leave it; the first period that
    is not quiet is left for ClosedLoop.step (span.reason says why it stopped), handed over
    half done (loop.handoff) when its integration stopped the kernel.
    """
    if not eligible(loop) or n_max < 1:
        empty = np.empty(0)
        return QuietSpan(empty, np.empty((0, 8)), np.empty((0, 8)), NOT_QUIET)
    buf = getattr(loop, '_quiet_buffers', None)
    if buf is None or buf.n < n_max:
        buf = loop._quiet_buffers = _Buffers(max(n_max, 256))
    w, sim, asm, cpg = loop.walker, loop.sim, loop.assembler, loop.cpg
    walker, leg_index, damp, swing_check = w.quiet_arrays()
    flags, normal_index = loop._contact_layout(w.mode, w.stance)
    timing = (sim.control_period, sim.dt, sim.event_time_tol, sim.penetration_limit,
              loop._max_step, loop._max_eq, loop._max_k, 1 if swing_check else 0,
              sim.swing_clearance)
    strike_ns = asm.last_strike_ns
    assembler = (asm.raw, asm.packed, asm.stance_leg, strike_ns is not None,
                 0 if strike_ns is None else strike_ns)
    u_e, u_s = loop.drive
    arrays = cpg.kernel_arrays(u_e, u_s) + (buf.x_keep, buf.mem_keep)
    buf.t[0], buf.last_ns[0], buf.low[0], buf.done[0] = w.t, loop.last_ns, w.min_clearance, 0
    q, qd, forces = w.q.copy(), w.qd.copy(), loop.forces.copy()
    state = (buf.t, q, qd, forces, buf.last_ns, buf.command, buf.low, buf.done)
    try:
        layout = (leg_index, damp, loop.leg_slots(), flags, normal_index)
        count, reason = quiet_periods(n_max, timing, walker, layout, assembler, arrays,
                                      (u_e, u_s), state, buf.out, buf.handoff)
    except np.linalg.LinAlgError:  # inside a period's integration, after its CPG step
        count, reason = int(buf.done[0]), LINALG
        arrays[4][:] = buf.x_keep
        arrays[5][:] = buf.mem_keep
    cpg.kernel_done()
    t0 = w.t
    span = QuietSpan(buf.out[0][:count].copy(), buf.out[1][:count].copy(),
                     buf.out[2][:count].copy(), reason)
    if count:
        loop.commit_quiet(t0, span, forces, int(buf.last_ns[0]), buf.command[:6].copy(),
                          buf.command[6:].copy(), float(buf.low[0]))
    if reason in HANDED_OVER:
        q1, qd1, nf, (dt, gi, lowest), command, ns = buf.handoff
        loop.hand_over(Handoff(JointCommands(command[:6].copy(), command[6:].copy()),
                               int(ns[0]), (q1.copy(), qd1.copy(), float(dt), int(gi),
                                            float(lowest), nf.copy())))
    return span


@dataclasses.dataclass(frozen=True)
class Handoff:
    """A period quiet_periods began and handed over: the CPG's command for it, its stamp
    (ns), and the first kn.advance result of its integration (Walker.step's `first`)."""

    command: JointCommands
    stamp: int
    first: tuple
