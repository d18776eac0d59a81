"""The walker simulator: advance one control period with held commands, events included."""

from __future__ import annotations

import collections
import dataclasses
import math
from typing import Optional

import numpy as np

from walker_sim import kernels as kn
from walker_sim.dynamics import Foot, Mode, Model
from cpg_walker.common.names import JOINT_NAMES, SIDES
from walker_sim.errors import CommandError, SimulationEnded, StateError
from walker_sim.params import SimParams, WalkerParams

CONTACT_POINTS = ('heel1', 'toe1', 'heel2', 'toe2')  # leg 1 = stance leg


@dataclasses.dataclass(frozen=True)
class JointCommands:
    """Spring equilibrium (rad, clinical) and stiffness (N m/rad), order JOINT_NAMES."""

    equilibrium: np.ndarray
    stiffness: np.ndarray

    @classmethod
    def checked(cls, equilibrium, stiffness, sim: SimParams) -> 'JointCommands':
        """Validate shape and finiteness, then clamp to the configured ranges."""
        eq = np.asarray(equilibrium, dtype=np.float64)
        k = np.asarray(stiffness, dtype=np.float64)
        for name, arr in (('equilibrium', eq), ('stiffness', k)):
            if arr.shape != (6,):
                raise CommandError(f'{name} needs 6 values ({", ".join(JOINT_NAMES)}), '
                                   f'got shape {arr.shape}')
            if not np.all(np.isfinite(arr)):
                raise CommandError(f'{name} has non-finite values: {arr.tolist()}')
        if np.any(k < 0.0):
            raise CommandError(f'stiffness must be >= 0 N m/rad, got {k.tolist()}')
        return cls(np.clip(eq, -sim.max_equilibrium, sim.max_equilibrium),
                   np.minimum(k, sim.max_stiffness))


@dataclasses.dataclass(frozen=True)
class Event:
    """Something that happened at an exact sim time (s) to one side's leg or foot."""

    time: float
    kind: str
    side: str
    data: tuple = ()


@dataclasses.dataclass(frozen=True)
class WalkerState:
    """Full simulator state; leg 1 is the stance leg, on side `stance_side`."""

    t: float
    q: np.ndarray
    qd: np.ndarray
    mode: Mode
    stance_side: str = 'left'
    step_index: int = 0
    swing_started: bool = False
    # The airborne swing foot has been on the ground since the last heel strike (the
    # simulator's note that lets swing_started become true): an airborne foot 2 whose note is
    # false is still on its way to its first contact, so its landing is a touchdown.
    foot2_was_down: bool = False


@dataclasses.dataclass(frozen=True)
class StepResult:
    """State after one control period, the forces there and the events inside it."""

    state: WalkerState
    forces: np.ndarray  # named contact forces (kernels.NF_*) at the end of the period
    events: tuple[Event, ...]
    fallen: bool


class Walker:
    """Seven-link walker with unilateral contacts, stepped as a controller in the loop."""

    def __init__(self, params: WalkerParams, sim: SimParams, state: WalkerState) -> None:
        self.params, self.sim = params, sim
        self.model = Model(params)
        self.fallen: Optional[str] = None
        self._layouts: dict = {}
        self.min_clearance = np.inf
        self._recent_events: collections.deque = collections.deque()
        self._pending: list[Event] = []
        self._set_state(state)
        self._cmd = JointCommands(np.zeros(6), np.zeros(6))
        self._offsets = np.array([sim.position_guard_offset, sim.force_guard_offset,
                                  sim.fall_hip_height, sim.fall_body_tilt,
                                  sim.slide_guard_offset])

    def _set_state(self, state: WalkerState) -> None:
        for name, arr in (('q', state.q), ('qd', state.qd)):
            a = np.asarray(arr, float)
            if a.shape != (8,) or not np.all(np.isfinite(a)):
                raise StateError(f'{name} must be 8 finite numbers, got {arr!r}')
        self.t = float(state.t)
        q, qd = np.array(state.q, float), np.array(state.qd, float)
        m, anchors = state.mode.arrays()
        if not self.model.constraints_independent(q, state.mode):
            raise StateError(f'the constraint set of {state.mode} is singular at this state '
                             '(redundant contacts)')
        try:
            self.q, self.qd = kn.project(self.model.P, self.model.arms, q, qd, m, anchors)
        except np.linalg.LinAlgError:
            raise StateError(f'the constraint set of {state.mode} is singular at this state '
                             '(redundant contacts)') from None
        self.mode, self.stance = state.mode, state.stance_side
        self.step_index, self.swing_started = state.step_index, state.swing_started
        self._foot2_was_down = (state.swing_started or state.foot2_was_down
                                or state.mode.foot2 != Foot.AIR)
        # (contact, what its impact made) dropped by the impacts of the event being handled
        # (events.settle's touchdown of a point left moving into the ground); empty between
        # events.
        self._impact_drops: tuple = ()

    @property
    def state(self) -> WalkerState:
        """The current state (a snapshot)."""
        return WalkerState(self.t, self.q.copy(), self.qd.copy(), self.mode, self.stance,
                           self.step_index, self.swing_started, self._foot2_was_down)

    def _leg_arrays(self, cmd: JointCommands, mode: Optional[Mode] = None):
        """Commands and damping in leg labels (hip1, knee1, ankle1, hip2, knee2, ankle2)."""
        idx, damp = self._leg_layout(mode or self.mode, self.stance)
        return cmd.equilibrium[idx], cmd.stiffness[idx], damp

    def _leg_layout(self, mode: Mode, stance: str):
        """Side-to-leg index map and joint damping for a mode (cached: modes change rarely)."""
        key = (mode.knee_locked, mode.foot1, mode.foot2, mode.slides, stance)
        cached = self._layouts.get(key)
        if cached is None:
            s = self.sim
            first = 0 if stance == 'left' else 3
            idx = np.array([first, first + 1, first + 2, 3 - first, 4 - first, 5 - first])
            damp = np.array([s.damping_hip, s.damping_knee, 0.0, s.damping_hip,
                             s.damping_knee, 0.0])
            for leg, slot in ((1, 2), (2, 5)):
                # A foot sliding against friction is loaded; a normal-only slide (unlimited
                # friction, entered at zero normal force) counts as air.
                planted = (mode.foot(leg) in (Foot.HEEL, Foot.TOE, Foot.FLAT)
                           or mode.slide(leg) != 0)
                damp[slot] = s.damping_ankle_contact if planted else s.damping_ankle_air
            cached = self._layouts[key] = (idx, damp)
        return cached

    def forces(self) -> np.ndarray:
        """Named contact forces (kernels.NF_*) at the current state, N or N m."""
        eq, k, c = self._leg_arrays(self._cmd)
        return self.model.accelerations(self.q, self.qd, eq, k, c, self.mode)[1]

    def step(self, commands: JointCommands, first: Optional[tuple] = None) -> StepResult:
        """Advance one control period holding `commands` (zero-order hold).

        first: the result of the period's first kn.advance call if a compiled caller has
            made it already (with the arguments this method would pass; see quiet_arrays).
        """
        if self.fallen:
            raise SimulationEnded(f'the walker has fallen ({self.fallen}); reset first')
        self._cmd = commands
        self._pending = []
        self._forces = None
        t_end = self.t + self.sim.control_period
        while not self.fallen:
            rem = t_end - self.t
            if rem <= 1e-12:
                break
            n = max(1, math.ceil(rem / self.sim.dt - 1e-9))  # as int(np.ceil(...))
            eq, k, c = self._leg_arrays(commands)
            m, anchors = self.mode.arrays()
            try:
                if first is not None:
                    (q, qd, dt, gi, low, nf), first = first, None
                else:
                    q, qd, dt, gi, low, nf = kn.advance(
                        self.model.P, self.model.arms, self.q, self.qd, n, rem / n, eq, k, c,
                        m, anchors, self._offsets, self.sim.event_time_tol)
            except np.linalg.LinAlgError:
                # Redundant contacts (e.g. both feet flat under parallel legs with knee 2
                # locked) leave the contact forces undetermined.
                self._fall('singular constraint set (redundant contacts)')
                break
            q_before = self.q
            self.q, self.qd = q, qd
            self.t = t_end if gi < 0 else self.t + dt
            self.min_clearance = min(self.min_clearance, low)
            if low < -self.sim.penetration_limit:
                self._fall(self._penetration_reason(q_before, low))
            elif gi >= 0:
                self._handle(gi)
            else:
                self._forces = nf
                break
        if self.mode.foot2 != Foot.AIR:
            self._foot2_was_down = True
        elif self._swing_may_start():
            # A swing is a lift of a foot that was on the ground (not a drop from the air).
            heights = self.model.heights(self.q)
            self.swing_started = bool(min(heights[2], heights[3]) > self.sim.swing_clearance)
        forces = self._forces if self._forces is not None else self.forces()
        return StepResult(self.state, forces, tuple(self._pending),
                          self.fallen is not None)

    def quiet_arrays(self) -> tuple:
        """What a compiled caller needs to integrate periods without an event as step does
        (cpg_walker.loop.fused): (P, lever arms, mode array, anchors, guard offsets), the
        side-to-leg index and joint damping of the mode, and whether a swing may start."""
        m, anchors = self.mode.arrays()
        idx, damp = self._leg_layout(self.mode, self.stance)
        return ((self.model.P, self.model.arms, m, anchors, self._offsets), idx, damp,
                self._swing_may_start())

    def _swing_may_start(self) -> bool:
        """Whether the end of a period may start the swing: foot 2 in the air after having
        been down, no swing yet, not fallen."""
        return (self.mode.foot2 == Foot.AIR and not self.swing_started
                and self._foot2_was_down and not self.fallen)

    def commit_quiet(self, t: float, q: np.ndarray, qd: np.ndarray, forces: np.ndarray,
                     commands: JointCommands, lowest: float) -> None:
        """Take the state after periods without an event, each ended by one kn.advance
        call holding its command (commands: the last one), integrated elsewhere.

        lowest: the lowest heel or toe height at any of their steps, m.
        """
        self.t, self.q, self.qd = t, q, qd
        self.min_clearance = min(self.min_clearance, lowest)
        self._cmd, self._pending, self._forces = commands, [], forces
        if self.mode.foot2 != Foot.AIR:
            self._foot2_was_down = True

    def _penetration_reason(self, q_before: np.ndarray, low: float) -> str:
        """Fall reason for a heel or toe below the ground: through the step's vertical face
        (it moved back across the edge below the upper level) or through the ground."""
        p = self.params
        if p.has_step:
            g = p.slope
            before, after = self.model.points(q_before), self.model.points(self.q)
            for name, pt in zip(CONTACT_POINTS, (kn.PT_HEEL1, kn.PT_TOE1, kn.PT_HEEL2,
                                                 kn.PT_TOE2)):
                normal = after[pt, 0] * np.sin(g) + after[pt, 1] * np.cos(g)
                s0 = self.model.along_ground(before[pt])
                s1 = self.model.along_ground(after[pt])
                if s0 >= p.step_x > s1 and normal < -self.sim.penetration_limit:
                    leg, point = int(name[-1]), name[:-1]
                    side = self.stance if leg == 1 else SIDES[1 - SIDES.index(self.stance)]
                    return (f'{side} {point} went through the vertical face of the step-down '
                            f'at s = {p.step_x} m, {-normal:.3g} m below its upper level')
        return f'ground penetration {low:.3g} m'

    def _emit(self, kind: str, leg: int, *data) -> None:
        side = self.stance if leg == 1 else SIDES[1 - SIDES.index(self.stance)]
        self._pending.append(Event(self.t, kind, side, tuple(data)))
        recent = self._recent_events
        recent.append(self.t)
        while recent[0] < self.t - self.sim.chatter_window:
            recent.popleft()
        if len(recent) > self.sim.max_events_in_window and not self.fallen:
            self._fall(f'more than {self.sim.max_events_in_window} events within '
                       f'{self.sim.chatter_window} s (chatter)')

    def _fall(self, reason: str) -> None:
        self.fallen = reason
        self._emit('fall', 1, reason)

    def _handle(self, gi: int) -> None:
        """Apply the event of guard gi (see kernels.G_*)."""
        from walker_sim import events  # local: events builds on this module's types
        events.handle(self, gi)
