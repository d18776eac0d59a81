"""The walker core and the CPG core in one process, exchanging what the ROS nodes exchange.

Each control period goes as in a lockstep run over DDS (the README's topic table):

1. walker_sim's state at t_k becomes the plain values of joint_states, odom and
   foot_contacts (walker_sim.messages), stamped with t_k rounded to integer nanoseconds;
2. the CPG builds its sensors from them (cpg_controller.assembly, heel strikes from
   gait_events) and steps by the stamp difference, as the cpg_controller node does; its
   first answer is Cpg.output, without a step;
3. the command goes through the same checks and clamps as a joint_commands message
   (messages.command_from_joint_state), and the walker advances one period holding it;
4. the period's events go to the CPG's assembler (heel strikes) and, with a supervisor, in
   the gait_supervisor node's order: gait_events, then odom (the supervisor polls here),
   then foot_contacts. A drive the supervisor produces is used from the next CPG step on.

Steps 1 and 3 run as two compiled kernels (cpg_walker.loop.kernels) that compute the same
values as those functions, straight into the assembler's raw array and out of the CPG's
command, with no intermediate objects (test/cpg_walker/test_loop_fast_path.py).

With a scenario, the scenario player's targets reach the supervisor at the player's ticks
(every 10 ms of sim time by default). Nothing here imports rclpy.
"""

from __future__ import annotations

import math

import numpy as np

from cpg_controller.assembly import SensorAssembler
from cpg_controller.errors import CpgError
from cpg_controller.fast_kernels import R_PITCH as _R_PITCH
from cpg_controller.kinematics import pitch_from_quaternion
from cpg_controller.network import Cpg
from cpg_controller.params import CpgParams
from cpg_controller.signals import JOINT_NAMES
from cpg_walker.loop import fused
from cpg_walker.loop.kernels import clamped_commands, topic_values
from cpg_walker.loop.records import (  # noqa: F401 - re-exported
    LoopState, NS, RunResult, rebased, result_of, stamp_ns, stamp_seconds, steady_metrics)
from walker_sim import messages
from walker_sim.kernels import NF_SIZE, THB as _THB
from walker_sim.errors import WalkerError
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import JointCommands, Walker, WalkerState
from walker_sim.standin import orbit_state

__all__ = ['ClosedLoop', 'LoopState', 'RunResult', 'rebased', 'run', 'steady_metrics']
# (LoopState, RunResult, rebased, steady_metrics and the stamps live in loop.records)

_FORCE_INDEX = np.arange(NF_SIZE, dtype=np.float64)  # forces whose values are their indices
_SLOTS = {'left': np.arange(6), 'right': np.array([3, 4, 5, 0, 1, 2])}  # messages.leg_to_sides
TICK_PERIOD = 0.01  # s of sim time between the scenario player's ticks (its default)
QUIET_CHUNK = 2048  # periods at most per compiled call of run()


class ClosedLoop:
    """Walker, CPG and (optionally) supervisor and scenario, stepped one period at a time."""

    def __init__(self, start=None, drive=(0.5, 1.0), cpg_params: CpgParams | None = None,
                 walker_params: WalkerParams | None = None, sim: SimParams | None = None,
                 supervisor=None, scenario=None, strike_at_start: bool = True) -> None:
        """Build the loop.

        Args:
            start: a WalkerState, a LoopState (resume) or None (the stand-in orbit state).
            drive: fixed (u_e, u_s) when there is no supervisor (-).
            cpg_params: CPG parameters (defaults as the cpg_controller node).
            walker_params, sim: model and integrator settings (defaults as config/).
            supervisor: a gait_supervisor.supervisor.GaitSupervisor, or None.
            scenario: a gait_supervisor.scenarios.Scenario played into the supervisor.
            strike_at_start: treat a fresh start as just after a heel strike at its time
                (the orbit state is); otherwise the CPG has seen no heel strike yet.

        Raises:
            ValueError: a scenario without a supervisor, or a bad drive.
            WalkerError, CpgError: bad states or parameters.
        """
        if scenario is not None and supervisor is None:
            raise ValueError('a scenario needs a supervisor to play into')
        self.params = walker_params if walker_params is not None else WalkerParams()
        self.sim = sim if sim is not None else SimParams(control_period=0.002)
        self.cpg = Cpg(cpg_params)
        self.supervisor = supervisor
        self.player = None
        if scenario is not None:
            from gait_supervisor.scenarios import ScenarioPlayer
            self.player = ScenarioPlayer(scenario)
        self._tick_every = max(1, int(round(TICK_PERIOD / self.sim.control_period)))
        self._layouts: dict = {}
        self._last_layout = (None, None, None)
        self._max_step = self.cpg.params.timing.max_step
        self._max_eq, self._max_k = self.sim.max_equilibrium, self.sim.max_stiffness
        self._periods = 0
        self.handoff = None   # a period fused.quiet_periods began (its CPG step done)
        start = orbit_state() if start is None else start
        if isinstance(start, LoopState):
            self._resume(start)
        else:
            self._fresh(start, drive, strike_at_start)

    def _fresh(self, state: WalkerState, drive, strike_at_start: bool) -> None:
        self.walker = Walker(self.params, self.sim, state)
        side = self.walker.stance
        self.cpg.reset(side)
        self.assembler = SensorAssembler(stance_leg=side, slope=self.params.slope)
        if strike_at_start:
            self.assembler.last_strike_ns = stamp_ns(self.walker.t)
        self.command = JointCommands(np.zeros(6), np.zeros(6))
        self.forces = self.walker.forces()
        self.last_ns = None
        if self.supervisor is not None:
            drive = (self.supervisor.drive.u_e, self.supervisor.drive.u_s)
        self.drive = self._checked_drive(drive)

    def _resume(self, s: LoopState) -> None:
        self.walker = Walker(self.params, self.sim, s.walker)
        self.cpg.state = s.cpg.copy()
        self.assembler = SensorAssembler(stance_leg=('left', 'right')[s.cpg.stance_leg],
                                         slope=self.params.slope)
        self.assembler.last_strike_ns = s.last_strike_ns
        for stamp, side in s.pending:
            self.assembler.add_heel_strike(stamp, side)
        self.command, self.forces, self.last_ns = s.command, s.forces.copy(), s.last_ns
        self.drive = self._checked_drive(s.drive)

    def _checked_drive(self, drive) -> tuple:
        u_e, u_s = (float(v) for v in drive)
        self.cpg.check_drive(u_e, u_s)
        return u_e, u_s

    def snapshot(self) -> LoopState:
        """The loop's state now; ClosedLoop(snapshot) continues the same run.

        Raises:
            RuntimeError: a period handed over by step_quiet waits for step().
        """
        if self.handoff is not None:
            raise RuntimeError('a control period is half done: call step() first')
        return LoopState(self.walker.state, self.cpg.state.copy(), self.forces.copy(),
                         self.command, self.assembler.last_strike_ns,
                         tuple((ns, ('left', 'right')[leg])
                               for ns, leg in self.assembler._pending),
                         self.last_ns, self.drive)

    def _contact_layout(self, mode, stance: str):
        """(flags, index of each normal force in the named forces) of messages.contact_values
        for a mode and stance side (cached: they depend on nothing else)."""
        last = self._last_layout
        if last[0] is mode and last[1] == stance:  # the mode object changes at events only
            return last[2]
        key = (mode.foot1, mode.foot2, stance)
        cached = self._layouts.get(key)
        if cached is None:
            flags, _, index = messages.contact_values(mode, _FORCE_INDEX, stance)
            cached = self._layouts[key] = (flags, index.astype(np.int64))
        self._last_layout = (mode, stance, cached)
        return cached

    def _control(self) -> JointCommands:
        """The CPG's answer to the topics of the walker's state (steps 1-3 of the module
        docstring), computed as walker_sim.messages and SensorAssembler.pack compute them."""
        w = self.walker
        ns = stamp_ns(w.t)
        flags, index = self._contact_layout(w.mode, w.stance)
        raw = self.assembler.raw
        pitch = float(w.q[_THB])   # odom's orientation quaternion, read back as the CPG does
        raw[_R_PITCH] = pitch_from_quaternion(math.sin(0.5 * pitch), math.cos(0.5 * pitch))
        topic_values(w.q, w.qd, _SLOTS[w.stance], flags, index, self.forces, raw)
        sensors = self.assembler.pack_raw(ns)
        if self.last_ns is None:
            cmd = self.cpg.output_packed(sensors, self.drive[1])
        else:
            dt = min((ns - self.last_ns) * 1e-9, self._max_step)
            cmd = self.cpg.step_packed(sensors, self.drive[0], self.drive[1], dt)
        self.last_ns = ns
        ok, eq, k = clamped_commands(cmd.equilibrium, cmd.stiffness, self._max_eq,
                                     self._max_k)
        if not ok:  # raises the joint_commands check's CommandError
            return messages.command_from_joint_state(JOINT_NAMES, cmd.equilibrium.tolist(),
                                                     cmd.stiffness.tolist(), self.sim)
        return JointCommands(eq, k)

    def step(self):
        """One control period; returns the walker's StepResult.

        Raises:
            CpgError, WalkerError: a core rejected its input (the loop is then unchanged
                apart from the CPG's frozen step).
        """
        if self.player is not None and self._periods % self._tick_every == 0:
            self._play(self.walker.t)
        first, handoff, self.handoff = None, self.handoff, None
        if handoff is None:
            command = self._control()
        else:   # the CPG stepped in fused.quiet_periods, which began the integration too
            command, first, self.last_ns = handoff.command, handoff.first, handoff.stamp
        result = self.walker.step(command, first)
        self.command, self.forces = command, result.forces
        self._periods += 1
        for event in result.events:
            if event.kind == 'heel_strike':
                self.assembler.add_heel_strike(stamp_ns(event.time), event.side)
        if self.supervisor is not None:
            self._supervise(result)
        return result

    def step_quiet(self, n_max: int):
        """Up to n_max control periods in one compiled call, stopping before the first
        that is not quiet (an event, a heel strike to consume, ...): the loop ends as that
        many step() calls would leave it. Returns a fused.QuietSpan (its count may be 0;
        always 0 for a subclass that changes _control or step, see fused_equivalent).

        The period that stopped it may be handed over half done (its CPG step and the start
        of its integration made): the next step() finishes it, and snapshot() refuses until
        then."""
        return fused.run_quiet(self, n_max if fused_equivalent(self) else 0)

    def hand_over(self, handoff) -> None:
        """Take a period fused.quiet_periods began (a fused.Handoff): step() finishes it."""
        self.handoff = handoff

    def leg_slots(self) -> np.ndarray:
        """Leg-label slot of each JOINT_NAMES joint for the walker's stance side."""
        return _SLOTS[self.walker.stance]

    def commit_quiet(self, t0: float, span, forces: np.ndarray, last_ns: int,
                     equilibrium: np.ndarray, stiffness: np.ndarray, lowest: float) -> None:
        """Take the periods fused.quiet_periods ran from sim time t0 (s): the walker's
        and the loop's state, then the scenario's ticks and the supervisor's samples of
        those periods, as step() would have given them."""
        command = JointCommands(equilibrium, stiffness)
        self.walker.commit_quiet(float(span.t[-1]), span.q[-1].copy(), span.qd[-1].copy(),
                                 forces, command, lowest)
        self.command, self.forces, self.last_ns = command, forces, last_ns
        if self.player is not None:
            starts = [t0] + span.t[:-1].tolist()
            for j, start in enumerate(starts):
                if (self._periods + j) % self._tick_every == 0:
                    self._play(start)
        self._periods += span.count
        sup = self.supervisor
        if sup is not None:
            ns = np.rint(span.t * 1e9).astype(np.int64)   # stamp_ns of each period's end
            seconds = ns // NS + (ns % NS) * 1e-9        # and its stamp_seconds
            flags = self._contact_layout(self.walker.mode, self.walker.stance)[0]
            sup.add_samples(seconds, span.q[:, 0], flags[0] > 0.5 or flags[1] > 0.5,
                            flags[2] > 0.5 or flags[3] > 0.5)
            self._apply(sup.poll())

    def _play(self, t: float) -> None:
        waypoint = self.player.tick(stamp_seconds(stamp_ns(t)))
        if waypoint is not None:
            self.supervisor.set_desired_speed(waypoint.speed)
            self.supervisor.set_desired_step_frequency(waypoint.step_frequency)

    def _supervise(self, result) -> None:
        sup = self.supervisor
        for event in result.events:
            if event.kind == 'heel_strike':
                from gait_supervisor.steps import parse_foot
                sup.add_heel_strike(float(event.time), parse_foot(event.side))
            elif event.kind == 'fall':
                sup.fall()
        seconds = stamp_seconds(stamp_ns(result.state.t))
        sup.add_hip_sample(seconds, float(result.state.q[0]))
        flags = self._contact_layout(result.state.mode, result.state.stance_side)[0]
        sup.add_contacts(seconds, flags[0] > 0.5 or flags[1] > 0.5,
                         flags[2] > 0.5 or flags[3] > 0.5)
        # As the node: a heel strike in this period resolves with this period's hip and
        # contact samples, and its drive applies from the next control step on.
        self._apply(sup.poll())

    def _apply(self, updates) -> None:
        for update in updates:
            self.drive = self._checked_drive((update.drive.u_e, update.drive.u_s))


_FUSED_CONTROL, _FUSED_STEP = ClosedLoop._control, ClosedLoop.step  # what quiet_periods does


def run(duration: float | None, record_every: int = 1, keep_snapshots: bool = False,
        **loop_args) -> RunResult:
    """Run the closed loop for `duration` s of sim time (or to the scenario's end).

    Args:
        duration: sim seconds; None with a scenario runs to its end_time.
        record_every: keep the trajectory every this many control periods (0 = never).
        keep_snapshots: keep a LoopState after every period that holds a heel strike.
        **loop_args: ClosedLoop's arguments (start, drive, cpg_params, walker_params, sim,
            supervisor, scenario, strike_at_start).

    Returns:
        A RunResult; it ends early when the walker falls or a core rejects its input.
    """
    loop = ClosedLoop(**loop_args)
    if duration is None:
        duration = loop.player.scenario.end_time - loop.walker.t
    periods = int(round(duration / loop.sim.control_period))
    every = record_every if record_every > 0 else periods + 1
    n_rec = periods // every + 1
    t_rec, q_rec, qd_rec = np.empty(n_rec), np.empty((n_rec, 8)), np.empty((n_rec, 8))
    t_rec[0], q_rec[0], qd_rec[0] = loop.walker.t, loop.walker.q, loop.walker.qd
    rec = 1
    strikes, events, snapshots, reason = [], [], [], ''
    quiet = fused_equivalent(loop)
    k = 1
    while k <= periods:
        if quiet:
            span = loop.step_quiet(min(periods - k + 1, QUIET_CHUNK))
            kept = slice((-k) % every, span.count, every)   # the j with (k + j) % every == 0
            n = len(span.t[kept])
            t_rec[rec:rec + n], q_rec[rec:rec + n] = span.t[kept], span.q[kept]
            qd_rec[rec:rec + n] = span.qd[kept]
            rec += n
            k += span.count
            if k > periods or span.reason == fused.QUIET:
                continue
        t0, x0 = loop.walker.t, float(loop.walker.q[0])
        try:
            result = loop.step()
        except (CpgError, WalkerError) as err:
            reason = f'{type(err).__name__}: {err}'
            break
        x1, t1 = float(result.state.q[0]), result.state.t
        struck = False
        for event in result.events:
            events.append((event.time, event.kind, event.side))
            if event.kind == 'heel_strike':
                w = (event.time - t0) / (t1 - t0) if t1 > t0 else 1.0
                strikes.append((event.time, event.side, x0 + w * (x1 - x0),
                                float(event.data[0]), loop.drive))
                struck = True
        if k % every == 0:
            t_rec[rec], q_rec[rec], qd_rec[rec] = t1, result.state.q, result.state.qd
            rec += 1
        if keep_snapshots and struck:
            snapshots.append(loop.snapshot())
        if result.fallen:
            reason = loop.walker.fallen
            break
        k += 1
    return result_of(strikes, t_rec[:rec], q_rec[:rec], qd_rec[:rec], events, reason,
                   snapshots, loop.snapshot())


def fused_equivalent(loop: ClosedLoop) -> bool:
    """Whether fused.quiet_periods computes this loop's periods: a ClosedLoop whose
    _control and step are the ones of this module (a subclass that changes them runs
    period by period)."""
    cls = type(loop)
    return cls._control is _FUSED_CONTROL and cls.step is _FUSED_STEP
