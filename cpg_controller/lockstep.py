"""The controller's lockstep with walker_sim, as pure logic: which state to answer and when.

walker_sim publishes each 2 ms state as four messages (joint_states, odom, foot_contacts and,
at a heel strike or start, gait_events) and waits for the joint_commands stamped with it.
The topics arrive in any order, and the supervisor answers each heel strike with a drive
(cpg/drive) stamped at it. LockstepSync buffers what has come, steps the CPG once a state is
complete (its odom and contacts, the heel strike its contacts show, and the drive answering
that strike), and answers a state that waits too long with the held command (frozen).

It takes plain values (the node reads the messages) and a wall clock, and calls back with
each answer; cpg_walker.nodes.cpg_controller_node is its ROS wiring. Times named *_wall are
wall seconds of that clock; stamps (ns) are sim time.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Protocol

from cpg_controller.assembly import by_name, parse_contacts, parse_drive, parse_odometry
from cpg_controller.assembly import SensorAssembler
from cpg_controller.errors import CpgError, CpgInputError
from cpg_controller.network import Cpg
from cpg_controller.signals import JOINT_NAMES, JointCommands, LEGS


#: Sim s a state, sensor or heel strike may lie ahead of the last step (further: rejected).
PLAUSIBLE_AHEAD_NS = 1_000_000_000
#: Sim s a heel strike may lie behind the last step (a late event; older: rejected).
LATE_STRIKE_NS = 50_000_000
BUFFERED = 20   # stamps of odom and foot_contacts kept while their joint_states is awaited
KNEES = ('left_knee', 'right_knee')
LOG_PERIOD_S = 1.0   # wall s between log lines of one kind of problem
POLL_S = 0.05   # wall s between checks for states that wait too long (the node's timer)
DRIVE_WAIT_S = 0.3   # wall s a state waits for the drive answering its heel strike
FIRST_DRIVE_WAIT_S = 3.0   # wall s the first state waits for a (latched) drive
DRIVES_KEPT = 64   # drives kept by stamp
#: Wall s after which a repeat of the state just answered is answered again: walker_sim
#: repeats its initial state every 0.5 s while it waits, so a repeat that late means the
#: first answer was lost (published before walker_sim's reader was matched).
REANSWER_S = 0.25
COUNTERS = ('steps', 'frozen', 'rejected_drive', 'rejected_input', 'clamped_dt',
            'strike_waits', 'resyncs', 'drive_waits', 'drive_timeouts', 'duplicates',
            'skipped', 'strike_timeouts', 'reanswers', 'foreign_drives')


@dataclasses.dataclass(frozen=True)
class LockstepSettings:
    """How long states wait (wall s) and what they wait for; see the node's parameters."""

    stale_timeout: float = 0.5   # s: for a state's odom, foot_contacts and heel strike
    start_timeout: float = 1.0   # s: for a start event before joining from the state
    wait_for_drive: bool = True   # the first step waits for a drive before any is known
    drive_wait: float = DRIVE_WAIT_S   # s: for the drive answering a heel strike; 0 never
    latest_only: bool = False   # answer the newest state, skip older ones (free-running)


class JointSample(Protocol):
    """A joint_states message as plain values (cpg_walker.ros.wire's reader gives one)."""

    stamp_ns: int
    name: Sequence[str]
    position: Sequence[float]
    velocity: Sequence[float]
    effort: Sequence[float]


@dataclasses.dataclass(frozen=True)
class GaitEvent:
    """One status of gait_events: name ('heel_strike', 'start', 'reset', ...), leg, values."""

    name: str
    side: str
    stamp_ns: int
    values: Mapping[str, str] = dataclasses.field(default_factory=dict)


#: answer(stamp ns, commands, unit outputs or None): None for a frozen answer (no step).
AnswerFn = Callable[[int, JointCommands, 'Sequence[float] | None'], None]
#: log(level, text), level one of 'info', 'warning', 'error'.
LogFn = Callable[[str, str], None]


def published_stance(msg: JointSample) -> str | None:
    """The stance leg walker_sim reports: the one knee published exactly 0, 0, 0 (rigid).

    Returns:
        'left' or 'right', or None when the message cannot tell (both or neither knee
        exactly zero, or no efforts).
    """
    names = list(msg.name)
    if not (len(names) == len(msg.position) == len(msg.velocity) == len(msg.effort)):
        return None
    rigid = [leg for leg, knee in zip(LEGS, KNEES) if knee in names and all(
        values[names.index(knee)] == 0.0 for values in (msg.position, msg.velocity,
                                                         msg.effort))]
    return rigid[0] if len(rigid) == 1 else None


class LockstepSync:
    """Buffers the walker's state, heel strikes and drives; steps the CPG in stamp order.

    Attributes:
        counts: how often each thing in COUNTERS happened (the node's diagnostics).
        last_problem: the last problem's text since the caller cleared it ('' none).
        u_e, u_s: the newest valid drive.
        last_ns: stamp of the last step, None before the first (or after a restart).
        strikes_without_drive: heel strikes since the last valid drive.
    """

    def __init__(self, cpg: Cpg, settings: LockstepSettings, answer: AnswerFn,
                 log: LogFn, clock: Callable[[], float] = time.monotonic,
                 supervisor_expected: Callable[[], bool] = lambda: False) -> None:
        """supervisor_expected: whether a publisher that latches cpg/drive is up (the
        node asks the graph); the first step then waits for its drive."""
        self.cpg, self.settings = cpg, settings
        self._answer, self._log, self._clock = answer, log, clock
        self._supervisor_expected = supervisor_expected
        self.u_e, self.u_s = cpg.params.drive.u_e_nominal, cpg.params.drive.u_s_nominal
        self.assembler = SensorAssembler()
        self.odom, self.contacts, self.pending = {}, {}, {}
        self.commands: JointCommands | None = None
        self.last_ns: int | None = None
        self.first_state_wall: float | None = None
        self.sensor_wall = 0.0   # of the last odom or foot_contacts, valid or not
        self.started = False   # a start or reset event, or a resynchronisation, was seen
        self.strike_sides: list[tuple[int, str]] = []   # (stamp ns, leg) of known strikes
        #: (stamp ns, leg) of touchdowns: a foot landing that is not a heel strike (with
        #: finite friction, e.g. a swing foot that scuffs back down); not a CPG input
        self.touchdowns: list[tuple[int, str]] = []
        self.stance = 'left'
        self.stance_guessed = False   # joined a walk with no single rigid knee to read
        self.counts = dict.fromkeys(COUNTERS, 0)
        self.answered_wall = 0.0   # of the last answer
        self.prev_contacts = None   # foot_contacts of the last state answered
        self.drives: dict[int, tuple[float, float]] = {}   # stamp ns -> (u_e, u_s)
        self.strikes_without_drive = 0
        # The start (or reset) event's stamp, and the wall s it was first heard.
        self.start_ns: int | None = None
        self.start_wall = 0.0
        # A drive stamped at the start came after the start event was heard: the answer (the
        # supervisor's drive latched at its own start may carry the same stamp, 0).
        self.start_answered = False
        self._warned: set[str] = set()   # the first-step waits that have warned
        # Wall s at which gait_events first had a publisher: until then no start event can
        # have come, whatever the states say (topics are matched one by one in discovery).
        self.events_matched_wall: float | None = None
        self.last_problem = ''
        self._logged: dict[str, float] = {}   # wall s each kind of message was last logged

    # -- reporting ------------------------------------------------------------------------

    def problem(self, counter: str, message: str) -> None:
        """Count a problem, keep its text for the diagnostics and log it (throttled)."""
        self.counts[counter] += 1
        self.last_problem = message
        self._throttled('error', message)

    def _throttled(self, level: str, message: str) -> None:
        # At most one line a second per kind of message (the text before ':', digits
        # aside), so that a flood of one kind does not hide another.
        kind = message.split(':', 1)[0].rstrip('0123456789. ')
        now = self._clock()
        if now - self._logged.get(kind, -LOG_PERIOD_S) >= LOG_PERIOD_S:
            self._logged[kind] = now
            self._log(level, message)

    # -- inputs ---------------------------------------------------------------------------

    def on_drive(self, stamp: int, names: Sequence[str], values: Sequence[float]) -> bool:
        """A drive of the paired supervisor; False (counted, logged) if invalid."""
        try:
            u_e, u_s = parse_drive(names, values)
            self.cpg.check_drive(u_e, u_s)
        except CpgError as err:
            self.problem('rejected_drive', f'cpg/drive rejected, keeping u_e={self.u_e}, '
                         f'u_s={self.u_s}: {err}')
            return False
        self.strikes_without_drive = 0
        if stamp == self.start_ns:
            self.start_answered = True
        self.u_e, self.u_s = u_e, u_s
        self.drives[stamp] = (u_e, u_s)
        for old in sorted(self.drives)[:-DRIVES_KEPT]:
            del self.drives[old]
        self.try_step()
        return True

    def on_events(self, events: Sequence[GaitEvent]) -> None:
        """The statuses of one gait_events message."""
        for event in events:
            try:
                if event.name == 'heel_strike':
                    self.on_heel_strike(event)
                elif event.name == 'touchdown':
                    self.on_touchdown(event)
                elif event.name in ('start', 'reset'):
                    self.on_start(event)
            except CpgError as err:
                self.problem('rejected_input', f'gait_events entry ignored: {err}')
        self.try_step()

    def on_heel_strike(self, event: GaitEvent) -> None:
        """A heel strike as walker_sim reports it: a leg, a `time` value (if any) equal to
        the stamp, at most one CPG max_step ahead of the last step (its state comes next)."""
        side, stamp = event.side, event.stamp_ns
        if side not in LEGS:
            raise CpgInputError(f'heel_strike hardware_id {side!r} is not one of {LEGS}')
        text = event.values.get('time')
        if text is None:
            text = repr(stamp * 1e-9)   # no time value: the stamp alone
        try:
            consistent = int(round(float(text) * 1e9)) == stamp
        except (ValueError, OverflowError):
            consistent = False
        if not consistent:
            raise CpgInputError(f'heel_strike time {text!r} s does not match its stamp '
                                f'{stamp * 1e-9:.9f} s')
        ahead = int(self.cpg.params.timing.max_step * 1e9)
        if self.last_ns is not None and stamp > self.last_ns + ahead:
            raise CpgInputError(f'heel_strike at {stamp * 1e-9:.6f} s is more than '
                                f'{ahead * 1e-9} s after the last step')
        if self.plausible(stamp, 'heel_strike', behind=LATE_STRIKE_NS):
            self.assembler.add_heel_strike(stamp, side)
            self.strikes_without_drive += 1
            self.strike_sides.append((stamp, side))

    def on_touchdown(self, event: GaitEvent) -> None:
        """A foot landing that is not a heel strike: it explains a heel seen landing in
        foot_contacts (awaiting_strike), and changes nothing else."""
        if event.side not in LEGS:
            raise CpgInputError(f'touchdown hardware_id {event.side!r} is not one of {LEGS}')
        if self.plausible(event.stamp_ns, 'touchdown', behind=LATE_STRIKE_NS):
            self.touchdowns.append((event.stamp_ns, event.side))

    def on_start(self, event: GaitEvent) -> None:
        """The walker (re)starts: reset the oscillators for its stance side and, when its
        initial state is just after a heel strike, start the step clock there."""
        if event.side not in LEGS:
            raise CpgInputError(f'{event.name} hardware_id {event.side!r} is not '
                                f'one of {LEGS}')
        stamp = event.stamp_ns
        at_strike = event.values.get('at_heel_strike', '0.0') not in ('0', '0.0')
        restarted = self.last_ns is not None and stamp < self.last_ns
        if event.name == 'reset' and not self.plausible(stamp, 'reset'):
            return
        if event.name == 'reset' or self.last_ns is None or restarted:
            self.restart(event.side)
        if stamp != self.start_ns:
            self.start_ns, self.start_wall = stamp, self._clock()
            self.start_answered = False
        self.started = True
        if at_strike and self.assembler.last_strike_ns is None:
            self.assembler.last_strike_ns = stamp

    def restart(self, side: str) -> None:
        """Oscillators reset for stance leg side; no step taken, no heel strike known."""
        self.stance_guessed = False
        self.cpg.reset(side)  # nominal drive: the reset must not depend on message order
        self.assembler = SensorAssembler(stance_leg=side)
        self.stance, self.strike_sides, self.touchdowns = side, [], []
        self.last_ns = None
        self.prev_contacts = None

    def on_odom(self, ns: int, pose: Sequence[float], twist: Sequence[float]) -> None:
        """odom's pose (x, y, z, qx, qy, qz, qw) and twist (vx, vy, vz, wx, wy, wz)."""
        self.sensor_wall = self._clock()
        if not self.plausible(ns, 'odom'):
            return
        try:
            odom = parse_odometry(ns, pose[0], pose[1], pose[5], pose[6], twist[5])
        except CpgError as err:
            self.problem('rejected_input', f'odom ignored: {err}')
            return
        self._keep(self.odom, ns, odom)
        self.try_step()

    def on_contacts(self, ns: int, names: Sequence[str], flags: Sequence[float],
                    forces: Sequence[float]) -> None:
        """foot_contacts: a flag (position) and a normal force (effort) per name."""
        self.sensor_wall = self._clock()
        if not self.plausible(ns, 'foot_contacts'):
            return
        try:
            contacts = parse_contacts(ns, names, flags, forces)
        except CpgError as err:
            self.problem('rejected_input', f'foot_contacts ignored: {err}')
            return
        self._keep(self.contacts, ns, contacts)
        self.try_step()

    def sensor_seen(self) -> None:
        """A sensor message arrived that could not be read (it still shows the stream is
        alive, so states do not go stale while the good ones are queued)."""
        self.sensor_wall = self._clock()

    @staticmethod
    def _keep(buffer: dict, ns: int, value) -> None:
        buffer[ns] = value
        for old in sorted(buffer)[:-BUFFERED]:
            del buffer[old]

    def on_joint_states(self, msg: JointSample) -> None:
        ns, now = msg.stamp_ns, self._clock()
        if ns == self.last_ns and self.commands is not None and \
                now - self.answered_wall > REANSWER_S:
            self.answered_wall = now
            self.counts['reanswers'] += 1
            self._answer(ns, self.commands, None)   # the same command; no oscillator step
            return
        if not self.plausible(ns, 'joint_states'):
            return
        try:
            by_name(msg.name, msg.position, JOINT_NAMES, 'joint_states.position')
            by_name(msg.name, msg.velocity, JOINT_NAMES, 'joint_states.velocity')
        except CpgError as err:
            self.problem('rejected_input', f'joint_states ignored: {err}')
            return
        for older in [k for k in self.pending if k < ns]:
            if self.settings.latest_only:
                del self.pending[older]   # the walker has moved on: answer the newest
                self.counts['skipped'] += 1
            else:
                self.answer_frozen(older, 'a newer joint_states arrived first')
        self.pending[ns] = (msg, now)
        if self.first_state_wall is None:
            self.first_state_wall = now
        self.try_step()

    def events_matched(self) -> None:
        """gait_events has a publisher now (the node looks at its subscription)."""
        if self.events_matched_wall is None:
            self.events_matched_wall = self._clock()

    # -- waiting --------------------------------------------------------------------------

    def poll(self) -> None:
        """Every POLL_S: step what waited for a drive, join a walk whose start never came,
        answer states that waited longer than stale_timeout with the held command."""
        self.try_step()
        now = self._clock()
        if not self.started and self.pending and self.start_event_overdue(now):
            self.resynchronise(self.pending[max(self.pending)][0])
        if not self.started:
            return   # nothing to hold yet: the state waits for the start or the resync
        if now - self.sensor_wall < POLL_S:
            return   # sensor messages are still coming in: the awaited ones may be queued
        timeout = self.settings.stale_timeout
        for ns, (_, received) in sorted(self.pending.items()):
            if now - received > timeout:
                self.answer_frozen(ns, f'no odom/foot_contacts/heel strike with its stamp '
                                       f'within {timeout} s')

    def start_event_overdue(self, now: float) -> bool:
        """Whether a start event should have come by now: start_timeout after the first
        state and after gait_events was matched (or 10 x start_timeout after the first state
        if it never is)."""
        timeout = self.settings.start_timeout
        if now - self.first_state_wall > 10.0 * timeout:
            return True
        return (self.events_matched_wall is not None
                and now - max(self.first_state_wall, self.events_matched_wall) > timeout)

    def resynchronise(self, msg: JointSample) -> None:
        """No start event came: join a walk in progress, stance leg from the rigid knee;
        the step clock starts at the next heel strike seen."""
        side = published_stance(msg)
        if side is not None:
            self.restart(side)
        self.stance_guessed = side is None
        self.started = True
        self.counts['resyncs'] += 1
        self._log('warning',
                  f'no start event within {self.settings.start_timeout} s: joining the walk '
                  f'at {msg.stamp_ns * 1e-9:.4f} s, stance leg {side or self.stance} '
                  f"({'rigid knee' if side else 'default'}); step clock from the next heel "
                  'strike')
        self.try_step()

    def plausible(self, ns: int, what: str, behind: int = 0) -> bool:
        """Whether a stamp can belong to the walk (ahead of the last step by at most
        PLAUSIBLE_AHEAD_NS, behind it by at most `behind`); counts and logs it if not."""
        if self.last_ns is None or self.last_ns - behind < ns <= \
                self.last_ns + PLAUSIBLE_AHEAD_NS:
            return True
        if ns == self.last_ns and not behind:
            # The state just answered, again: walker_sim repeats its initial state while it
            # waits, and a repeat may cross the first answer. Nothing wrong with it.
            self.counts['duplicates'] += 1
            return False
        self.problem('rejected_input', f'{what} ignored: stamped {ns * 1e-9:.6f} s, the last '
                     f'step was at {self.last_ns * 1e-9:.6f} s')
        return False

    def expected_stance(self, ns: int) -> str:
        due = [strike for strike in self.strike_sides if strike[0] <= ns]
        return max(due)[1] if due else self.stance

    def try_step(self) -> None:
        """Step every pending state that has all it waits for, oldest first."""
        if not self.started:
            return
        for ns in sorted(self.pending):
            if ns not in self.odom or ns not in self.contacts:
                continue
            msg, received = self.pending[ns]
            side = published_stance(msg)
            if side is not None and self.stance_guessed and not self.strike_sides:
                # Joined with a guessed stance leg: the first rigid knee settles it.
                self.stance_guessed = False
                if side != self.stance:
                    self.restart(side)
                    self._log('warning', f'stance leg {side} from the rigid knee at '
                                         f'{ns * 1e-9:.4f} s (the guess was wrong)')
            if side is not None and side != self.expected_stance(ns):
                self.counts['strike_waits'] += 1   # its heel_strike event is on its way
                continue
            if self.awaiting_strike(ns, received):
                self.counts['strike_waits'] += 1   # its heel_strike event is on its way
                continue
            if self.awaiting_drive(ns, received):
                self.counts['drive_waits'] += 1   # the supervisor answers the heel strike
                continue
            del self.pending[ns]
            self.step_at(ns, msg)

    def awaiting_strike(self, ns: int, received: float) -> bool:
        """Whether state ns shows a heel strike (a foot that was in the air at the last
        state now has its heel down) whose gait_events message (a heel_strike, or a
        touchdown where the landing is not one) has not arrived yet; waits
        at most stale_timeout (not at all with latest_only, where waiting only adds delay)."""
        before, now = self.prev_contacts, self.contacts[ns]
        if before is None or self.settings.latest_only or self.last_ns is None:
            return False
        landed = [leg for i, leg in enumerate(LEGS)
                  if now.heel[i] and not (before.heel[i] or before.toe[i])]
        known = self.strike_sides + self.touchdowns
        if not landed or all(any(self.last_ns < t <= ns and side == leg for t, side in known)
                             for leg in landed):
            return False
        timeout = self.settings.stale_timeout
        if self._clock() - received < timeout:
            return True
        self.problem('strike_timeouts', f'foot_contacts at {ns * 1e-9:.4f} s show a heel '
                     f'landing but no heel_strike event came within {timeout} s')
        return False

    def drive_at(self, ns: int) -> tuple[float, float]:
        """The drive for the step answering state ns: the newest one stamped at or before
        ns (a drive is stamped with the heel strike it answers), else the newest one."""
        due = [stamp for stamp in self.drives if stamp <= ns]
        if not due:
            return self.u_e, self.u_s
        return self.drives[max(due)]

    def awaiting_drive(self, ns: int, received: float) -> bool:
        """Whether state ns should wait for the drive of a heel strike inside its period
        (only once a supervisor has been heard from, and at most drive_wait s)."""
        now = self._clock()
        if not self.drives:
            # A supervisor (a transient-local publisher) has a latched drive for us that may
            # still be on its way: the first step waits for it, at most FIRST_DRIVE_WAIT_S.
            if not (self.settings.wait_for_drive or self._supervisor_expected()):
                return False
            return self._first_wait(self.first_state_wall, now, 'drive', (
                f'no cpg/drive within {FIRST_DRIVE_WAIT_S} s of the first state: starting '
                f'with the nominal drive u_e={self.u_e}, u_s={self.u_s}'))
        if self.last_ns is None:
            return self.awaiting_start_answer(now)
        strikes = [t for t, _ in self.strike_sides if self.last_ns < t <= ns]
        if not strikes or max(strikes) in self.drives:
            return False
        wait = self.settings.drive_wait
        if now - received < wait:
            return True
        if wait == 0.0:
            return False
        self.problem('drive_timeouts', f'no cpg/drive stamped {max(strikes) * 1e-9:.4f} s '
                     f'(the heel strike) within {wait} s; stepping with the last')
        return False

    def awaiting_start_answer(self, now: float) -> bool:
        """Whether the first step should wait for the supervisor's answer to the start
        event (a drive stamped at it): the supervisor sends it once it has heard the start
        and the walker's odom and foot_contacts, so a walk started after it misses nothing
        there. At most FIRST_DRIVE_WAIT_S (a drive publisher that does not answer starts:
        a person's `ros2 topic pub`); never free-running (drive_wait 0) or when joining a
        walk in progress (no start event)."""
        if self.start_ns is None or self.settings.drive_wait == 0.0 or self.start_answered:
            return False
        return self._first_wait(self.start_wall, now, 'start answer', (
            f'no cpg/drive answering the start event at {self.start_ns * 1e-9:.4f} s within '
            f'{FIRST_DRIVE_WAIT_S} s: stepping with the last drive'))

    def _first_wait(self, since: float, now: float, key: str, text: str) -> bool:
        """True for FIRST_DRIVE_WAIT_S from since; then False, warned once per key."""
        if now - since < FIRST_DRIVE_WAIT_S:
            return True
        if key not in self._warned:
            self._warned.add(key)
            self._log('warning', text)
        return False

    # -- answers --------------------------------------------------------------------------

    def step_at(self, ns: int, msg: JointSample) -> None:
        odom, contacts = self.odom.pop(ns), self.contacts.pop(ns)
        try:
            sensors = self.assembler.build(ns, msg.name, msg.position, msg.velocity,
                                           odom, contacts)
            u_e, u_s = self.drive_at(ns)
            if self.last_ns is None:
                self.commands = self.cpg.output(sensors, u_s)
            else:
                self.commands = self.cpg.step(sensors, u_e, u_s, self.step_dt(ns))
        except CpgError as err:
            self.problem('rejected_input', f'step at {ns} ns frozen: {err}')
            if self.commands is not None:
                self._answer(ns, self.commands, None)
            return
        self.stance = sensors.stance_leg
        self.strike_sides = [s for s in self.strike_sides if s[0] > ns]
        self.touchdowns = [s for s in self.touchdowns if s[0] > ns]
        self.last_ns = ns
        self.prev_contacts = contacts
        for old in [k for k in (*self.odom, *self.contacts) if k <= ns]:
            self.odom.pop(old, None)
            self.contacts.pop(old, None)
        self.counts['steps'] += 1
        self._answer(ns, self.commands, list(self.cpg.unit_outputs))
        self.answered_wall = self._clock()

    def step_dt(self, ns: int) -> float:
        dt = (ns - self.last_ns) * 1e-9
        max_step = self.cpg.params.timing.max_step
        if dt > max_step:
            self.counts['clamped_dt'] += 1
            self._throttled('warning', f'dt {dt:.4f} s clamped to {max_step} s')
            return max_step
        return dt  # dt <= 0 raises CpgInputError in the core: the step is frozen

    def answer_frozen(self, ns: int, why: str) -> None:
        """Answer pending state ns with the held command (no oscillator step)."""
        self.pending.pop(ns)
        self.counts['frozen'] += 1
        self.last_problem = f'frozen: {why}'
        self._throttled('warning', f'oscillators frozen: {why}')
        if self.commands is not None:   # nothing valid to hold before the first step
            self._answer(ns, self.commands, None)
