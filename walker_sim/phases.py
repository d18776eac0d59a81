"""A step as a prescribed sequence of contact phases, and an integrator that follows one.

The event-driven simulator (``walker_sim.simulator``) lets the dynamics choose the phase
sequence: whichever guard crosses zero first ends the phase.  Hybrid multiple shooting needs
the opposite: the sequence is prescribed and the trajectory is checked against it.  Here

* a ``Phase`` is a contact set held fixed (swing-knee lock, each foot's contact state), the
  one guard (a ``kernels`` guard index) whose zero crossing ends it, and what happens at its
  end: the event table's own action for that guard (``events.py``: knee strike, knee unlock,
  touchdown or heel strike, foot strike, unload or slide) followed by prescribed follow-ups
  (``KneeStrike``, ``Drop``, ``Touchdown``: what the simulator's settle step does at the
  same instant);
* ``integrate`` follows a ``PhaseSequence`` with the simulator's own integrator: RK4 on the
  phase's constraint set at ``sim.dt`` (``kernels.rk4_step_from``, projection included), the
  guard located by the simulator's root finder to ``sim.event_time_tol`` and the commands of a
  spring program held for each control period from its start, as ``Walker.step`` holds them.
  Every other guard is watched but never acted on: its minimum along the phase is reported,
  so a caller sees a contact that unloads while it should hold, a heel or toe that goes
  below the ground, or a knee that would strike.

A phase-end map that does not land in the next phase's contact set (an impact that drops a
contact, a slide instead of a lift-off, a fall) raises ``PhaseSequenceError``.
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np
from numba import njit
from walker_sim import kernel_cache  # noqa: F401 (numba's cache keyed by all kernel sources)

from walker_sim import events
from walker_sim import kernels as kn
from walker_sim.dynamics import Foot
from walker_sim.errors import PhaseSequenceError, PhaseSpecError
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import JointCommands, Walker, WalkerState
from walker_sim.phase_sequences import (
    STANDIN_STEP_END, sequence_from_events, standin_phases,
)
from walker_sim.phase_types import (
    Contacts, Drop, Guard, KneeStrike, Phase, PhaseResult, PhaseSequence, Program,
    SequenceResult, Touchdown, active_guards,
)

__all__ = ['Guard', 'Contacts', 'KneeStrike', 'Drop', 'Touchdown', 'Phase', 'PhaseSequence',
           'Program',
           'PhaseResult', 'SequenceResult', 'integrate', 'active_guards', 'standin_phases',
           'sequence_from_events', 'STANDIN_STEP_END']

@njit(cache=True)
def _advance_to(P, a, q, qd, nsteps, h, eq, k, c, mode, anchors, offsets, tol, target):
    """kernels.advance with one guard acted on: up to nsteps RK4 steps of size h, stopping
    where guard `target` crosses zero (located as the simulator locates it); every guard is
    recorded at each accepted step.

    Returns (q, qd, time advanced, crossed, lowest heel/toe height, times of the recorded
    guard rows relative to the start, the guard rows (n, NG)).
    """
    g0, _, low, acc0 = kn.guards_at(P, a, q, qd, eq, k, c, mode, anchors, offsets)
    rec_t = np.zeros(nsteps + 1)
    rec_g = np.empty((nsteps + 1, kn.NG))
    rec_g[0] = g0
    if g0[target] < 0.0:
        return q, qd, 0.0, True, low, rec_t[:1], rec_g[:1]
    elapsed = 0.0
    for i in range(nsteps):
        q1, qd1 = kn.rk4_step_from(P, a, q, qd, acc0, h, eq, k, c, mode, anchors)
        g1, _, low1, acc1 = kn.guards_at(P, a, q1, qd1, eq, k, c, mode, anchors, offsets)
        if g1[target] < 0.0:
            tau = kn._locate(P, a, q, qd, h, eq, k, c, mode, anchors, offsets, target,
                             g0[target], g1[target], tol)
            qe, qde = kn.rk4_step_from(P, a, q, qd, acc0, tau, eq, k, c, mode, anchors)
            ge, _, lowe, _ = kn.guards_at(P, a, qe, qde, eq, k, c, mode, anchors, offsets)
            rec_t[i + 1] = elapsed + tau
            rec_g[i + 1] = ge
            return qe, qde, elapsed + tau, True, min(low, lowe), rec_t[:i + 2], rec_g[:i + 2]
        q, qd, g0, acc0 = q1, qd1, g1, acc1
        low = min(low, low1)
        elapsed += h
        rec_t[i + 1] = elapsed
        rec_g[i + 1] = g1
    return q, qd, elapsed, False, low, rec_t, rec_g


class _Run:
    """The scratch walker, the program and the control-period clock of one integration."""

    def __init__(self, start: WalkerState, program: Program, params: WalkerParams,
                 sim: SimParams, held: Optional[JointCommands],
                 period_end: Optional[float]) -> None:
        self.w = Walker(params, sim, start)  # projects the start state onto its mode
        self.program, self.sim = program, sim
        self.t_end: Optional[float] = None  # end of the open control period
        self.cmd: Optional[JointCommands] = None
        if (held is None) != (period_end is None):
            raise PhaseSpecError('held commands and period_end go together')
        if held is not None:
            if not start.t < period_end <= start.t + sim.control_period + 1e-12:
                raise PhaseSpecError(f'period_end {period_end} s is not within one control '
                                     f'period after the start at {start.t} s')
            self.cmd, self.t_end = held, float(period_end)
            self.w._cmd = held

    def open_period(self) -> None:
        """Commands for the period starting now, held to its end (as Walker.step)."""
        w = self.w
        self.cmd = self.program.commands(w.state)
        w._cmd, w._pending = self.cmd, []
        self.t_end = w.t + self.sim.control_period

    def close_period(self) -> None:
        """Walker.step's end-of-period bookkeeping, then the driver's heel-strike resets."""
        w = self.w
        if w.mode.foot2 != Foot.AIR:
            w._foot2_was_down = True
        elif not w.fallen and not w.swing_started and w._foot2_was_down:
            heights = w.model.heights(w.q)
            w.swing_started = bool(min(heights[2], heights[3]) > self.sim.swing_clearance)
        self.tell_heel_strikes()
        self.t_end = None

    def tell_heel_strikes(self) -> None:
        """The driver's resets: the program hears of the period's heel strikes."""
        for e in self.w._pending:
            if e.kind == 'heel_strike':
                self.program.heel_strike(e.time)
        self.w._pending = []

    def phase(self, index: int, phase: Phase, trace: bool):
        """Integrate to the phase's guard; returns the pieces of a PhaseResult."""
        w, sim = self.w, self.sim
        start = w.t
        gmin = np.full(kn.NG, kn.INACTIVE)
        gmin_t = np.full(kn.NG, start)
        lowest = np.inf
        ts, gs = [], []
        while True:
            if self.t_end is None:
                self.open_period()
            rem = self.t_end - w.t
            if rem <= 1e-12:
                self.close_period()
                continue
            n = max(1, math.ceil(rem / sim.dt - 1e-9))
            eq, k, c = w._leg_arrays(self.cmd)
            m, anchors = w.mode.arrays()
            try:
                q, qd, dt, crossed, low, rt, rg = _advance_to(
                    w.model.P, w.model.arms, w.q, w.qd, n, rem / n, eq, k, c, m, anchors,
                    w._offsets, sim.event_time_tol, int(phase.guard))
            except np.linalg.LinAlgError:
                raise PhaseSequenceError(
                    f'phase {index} {phase.contacts}: singular constraint set at '
                    f't = {w.t:.6f} s') from None
            rt = rt + w.t
            col_min, col_arg = rg.min(axis=0), rg.argmin(axis=0)
            lower = col_min < gmin
            gmin = np.where(lower, col_min, gmin)
            gmin_t = np.where(lower, rt[col_arg], gmin_t)
            lowest = min(lowest, low)
            if trace:
                ts.append(rt)
                gs.append(rg)
            w.q, w.qd = q, qd
            if crossed:
                w.t = w.t + dt
                break
            w.t = self.t_end
            self.close_period()
            if w.t - start > phase.max_duration:
                raise PhaseSequenceError(
                    f'phase {index} {phase.contacts}: guard {phase.guard.name} not reached '
                    f'within {phase.max_duration} s (from t = {start:.6f} s)')
        return (start, w.t, w.q.copy(), w.qd.copy(), gmin, gmin_t, float(lowest),
                np.concatenate(ts) if ts else np.zeros(0),
                np.concatenate(gs) if gs else np.zeros((0, kn.NG)))

    def end_map(self, index: int, phase: Phase, expected: Optional[Contacts]):
        """The guard's event-table action, then the follow-ups; returns the emitted events."""
        w = self.w
        first = len(w._pending)
        w._impact_drops = ()   # settle()'s bookkeeping; here the follow-ups say what follows
        events.act(w, int(phase.guard))
        for f in phase.then:
            if w.fallen:
                break
            f.apply(w)
        emitted = tuple(w._pending[first:])
        if w.fallen:
            raise PhaseSequenceError(
                f'phase {index} {phase.contacts} end ({phase.guard.name}) at '
                f't = {w.t:.6f} s: {w.fallen}')
        got = Contacts.of(w.mode)
        if expected is not None and got != expected:
            kinds = ', '.join(e.kind for e in emitted)
            raise PhaseSequenceError(
                f'phase {index} {phase.contacts} end ({phase.guard.name}) at '
                f't = {w.t:.6f} s landed in {got}, not {expected} (events: {kinds})')
        return emitted


def integrate(sequence: PhaseSequence, start: WalkerState, program: Program,
              params: WalkerParams = WalkerParams(), sim: SimParams = SimParams(),
              trace: bool = False, held: Optional[JointCommands] = None,
              period_end: Optional[float] = None) -> SequenceResult:
    """Follow a prescribed phase sequence from `start` under a spring program.

    Args:
        sequence: the phases; the first one's contact set must be the start state's.
        start: the start state (projected onto its mode's constraints, as a Walker does
            with a new state); the start of a control period unless `held` is given.  A
            start in the air before the swing has cleared the ground loses the simulator's
            note that the foot was down (WalkerState does not carry it): start such
            segments after swing_started.
        program: commands for each control period (held for sim.control_period), told of
            each heel strike after the period it happened in, as the simulator's drivers do.
            It is used, and its internal state changed, as a controller in the loop is.
        params, sim: the walker and the simulator settings (sim.dt, sim.event_time_tol, the
            guard offsets and the joint damping are the simulator's).
        trace: keep every guard at every RK4 step (PhaseResult.trace_t, trace_g).
        held, period_end: start inside a control period, holding these commands until
            period_end (s), as SequenceResult.held and period_end give them.

    Returns:
        One PhaseResult per phase and the state after the last end map.

    Raises:
        PhaseSpecError: the start state is not in the first phase's contact set.
        PhaseSequenceError: an end map left the sequence (see the module docstring), or a
            phase's guard was not reached within its max_duration.
    """
    run = _Run(start, program, params, sim, held, period_end)
    first = sequence.phases[0].contacts
    if Contacts.of(run.w.mode) != first:
        raise PhaseSpecError(f'the start state is in {Contacts.of(run.w.mode)}, the first '
                             f'phase in {first}')
    out = []
    phases = sequence.phases
    for i, phase in enumerate(phases):
        (t0, t1, q_end, qd_end, gmin, gmin_t, lowest, trace_t,
         trace_g) = run.phase(i, phase, trace)
        expected = phases[i + 1].contacts if i + 1 < len(phases) else sequence.end
        emitted = run.end_map(i, phase, expected)
        out.append(PhaseResult(phase, t0, t1, q_end, qd_end, run.w.state, emitted, gmin,
                               gmin_t, lowest, trace_t, trace_g))
    if run.t_end is not None and run.t_end - run.w.t <= 1e-12:
        run.close_period()
    elif run.t_end is not None:
        # The period stays open for a continuation; the program is told of its heel strikes
        # now (it is asked for commands only at the next period's start, so it cannot tell).
        run.tell_heel_strikes()
    return SequenceResult(tuple(out), run.w.state,
                          run.cmd if run.t_end is not None else None, run.t_end)
