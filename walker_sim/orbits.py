"""Period-one walking orbits over a prescribed phase sequence and open-loop spring programs.

The step map runs from the Poincare section just after a heel strike (the new stance heel
down, the trailing foot on its toe, the trailing knee struck straight: contact set
``(knee locked, HEEL, TOE)``) to the same section one step later.  The simulator's heel
strike relabels the legs (leg 1 is always the stance leg, ``stance_side`` flips), so a
mirror-symmetric gait whose period is one step is a fixed point of this map, up to a shift
along the ground.

* The section state is written in independent coordinates ``z = (th1, th2, th1f, th1d,
  th2d)`` (rad, rad/s): the hip is put at x = 0, the bisecting hip, the knee lock and the two
  ground contacts fix the rest (``section_state``); anchors follow from the state.
* The programs are the stand-in programs (``walker_sim.standin``), reset at the heel strike;
  a few of their constants (`knobs`, fields of ``StandInParams``) are unknowns too.  The
  commands are held for each 2 ms control period counted from the heel strike (the grid is
  reset at each heel strike, so the map does not depend on where a heel strike falls on an
  absolute clock and a period-one orbit can exist).
* One step is integrated with ``walker_sim.phases.integrate`` over a fixed phase sequence:
  the guards end the phases, so the phase durations are outputs, not unknowns.
* Rows: ``z_end - z`` (periodicity after relabelling), and when a speed is set,
  ``v - v_target`` (m/s, mean speed over the step: hip travel over step time) with a weight.
* Solved by ``scipy.optimize.least_squares`` with a central-difference Jacobian (with the
  sequence fixed, the map is smooth between switches of the zero-order hold, see
  research/notes/orbits.md).

``replay`` is the judge: it starts the event-driven simulator (``walker_sim.simulator``) at
the solution and compares its state right after the next heel strike with the start.
"""

from __future__ import annotations

import dataclasses
from typing import Optional, Sequence

import numpy as np
from scipy.optimize import least_squares, minimize

from walker_sim import kernels as kn
from walker_sim import phases as ph
from walker_sim.errors import OrbitError, PhaseSequenceError, PhaseSpecError
from walker_sim.params import SimParams, WalkerParams
from walker_sim.simulator import WalkerState
from walker_sim.standin import StandInParams, controller_for
from walker_sim.orbit_replay import (Replay, _at_origin, _Recorder, replay,  # noqa: F401
                                     seed_from_simulator, sequence_of)
from walker_sim.orbit_sequences import (PUSHOFF_SEED, pushoff_air_phases,  # noqa: F401
                                        pushoff_phases, standin_orbit_phases)
from walker_sim.sections import (AIR_SECTION, SECTION, SECTIONS, Section,  # noqa: F401
                                 section_coords, section_of, section_state, Z_NAMES)

__all__ = ['SECTION', 'AIR_SECTION', 'SECTIONS', 'Section', 'section_of', 'Z_NAMES',
           'section_state', 'section_coords', 'StepOutcome',
           'OrbitProblem', 'OrbitSolution', 'Replay', 'step', 'solve', 'replay',
           'seed_from_simulator', 'sequence_of', 'continue_in_speed', 'ContinuationPoint',
           'standin_orbit_phases', 'find_orbit', 'map_jacobian', 'smallest_margins',
           'Margins', 'margin_table', 'MarginRow', 'solve_constrained', 'pushoff_phases',
           'PUSHOFF_SEED', 'pushoff_air_phases']

_FAILED_ROW = 10.0  # residual of every row when a trial step leaves the sequence


@dataclasses.dataclass(frozen=True)
class StepOutcome:
    """One step of the map.

    Attributes:
        start: the section state the step started from (t = 0, hip at x = 0).
        end: the state just after the next heel strike, relabelled by the simulator.
        z_end: its independent coordinates (the section's names).
        duration: heel strike to heel strike, s.
        length: hip travel over the step, m.
        result: the phase integration (phases, events, watched guard minima).
    """

    start: WalkerState
    end: WalkerState
    z_end: np.ndarray
    duration: float
    length: float
    result: ph.SequenceResult

    @property
    def speed(self) -> float:
        """Mean speed over the step, m/s."""
        return self.length / self.duration

    def violations(self) -> list[tuple[int, ph.Guard, float, float]]:
        """(phase index, guard, minimum, time s) of every watched guard that went below zero:
        where the event-driven simulator would have left the prescribed sequence."""
        return [(i, g, v, t) for i, p in enumerate(self.result.phases)
                for g, v, t in p.violations()]


@dataclasses.dataclass(frozen=True)
class OrbitProblem:
    """A fixed-point problem of the step map.

    Attributes:
        sequence: the phase sequence of one step, from the section to the next heel strike
            (its first phase's contact set and its end must be SECTION).
        knobs: names of fields of `base` that are unknowns (units of each field).
        base: the program constants the knobs modify (StandInParams or a subclass, such as
            standin.PushOffParams; standin.controller_for picks the program).
        v_target: mean speed to reach, m/s (None: no speed row).
        speed_weight: weight of the speed row (rows are rad, rad/s and m/s).
        params, sim: walker and simulator settings.
        margins: one-sided limits kept by penalty rows (None: only checked afterwards).
    """

    sequence: ph.PhaseSequence
    knobs: tuple[str, ...] = ()
    base: StandInParams = StandInParams()
    v_target: Optional[float] = None
    speed_weight: float = 10.0
    params: WalkerParams = WalkerParams()
    sim: SimParams = SimParams()
    margins: Optional['Margins'] = None

    def __post_init__(self) -> None:
        if not isinstance(self.base, StandInParams):
            raise OrbitError(f'base must be StandInParams or a subclass, got {self.base!r}')
        names = {f.name for f in dataclasses.fields(self.base)}
        for k in self.knobs:
            if k not in names:
                raise OrbitError(f'knob {k!r} is not a {type(self.base).__name__} field')
        first = self.sequence.phases[0].contacts
        if first != self.sequence.end or first not in SECTIONS:
            raise OrbitError('the sequence must start and end in the same section '
                             f'({" or ".join(str(c) for c in SECTIONS)}), not {first} and '
                             f'{self.sequence.end}')

    @property
    def section(self) -> Section:
        """The section the sequence starts and ends in."""
        return SECTIONS[self.sequence.phases[0].contacts]

    def program(self, p: Sequence[float]) -> StandInParams:
        """The program constants with the knob values p."""
        return dataclasses.replace(self.base, **dict(zip(self.knobs, map(float, p))))

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Unknowns -> (z, knob values)."""
        n = len(self.section.names)
        return x[:n], x[n:]


def step(problem: OrbitProblem, z: np.ndarray, p: Sequence[float] = (),
         guess: Optional[np.ndarray] = None, trace: bool = False) -> StepOutcome:
    """One step of the map from section coordinates z with knob values p (`trace`: keep
    every guard at every RK4 step, as the margin rows need).

    Raises:
        PhaseSequenceError: the step left the prescribed sequence (an end map landed in
            another contact set, an impact was not admissible, a guard was not reached).
        OrbitError: z is not a section state.
    """
    section = problem.section.contacts
    start = section_state(z, problem.params, guess, section=section)
    program = controller_for(problem.program(p))
    res = ph.integrate(problem.sequence, start, program, problem.params, problem.sim,
                       trace=trace)
    end = res.state
    hs = res.heel_strikes()
    if len(hs) != 1:
        raise PhaseSequenceError(f'a step needs one heel strike, the sequence had {len(hs)}')
    return StepOutcome(start, end, section_coords(end, section), hs[0][0] - start.t,
                       float(end.q[kn.XH] - start.q[kn.XH]), res)


def _rows(problem: OrbitProblem, x: np.ndarray) -> np.ndarray:
    z, p = problem.split(x)
    out = step(problem, z, p, trace=problem.margins is not None)
    rows = out.z_end - z
    if problem.v_target is not None:
        rows = np.append(rows, problem.speed_weight * (out.speed - problem.v_target))
    if problem.margins is not None:
        rows = np.append(rows, [r.penalty for r in margin_table(problem, out)])
    return rows


def _n_rows(problem: OrbitProblem) -> int:
    n = len(problem.section.names) + (problem.v_target is not None)
    if problem.margins is not None:
        n += len(_margin_slots(problem.sequence))
    return n


@dataclasses.dataclass(frozen=True)
class OrbitSolution:
    """A solved fixed point.

    Attributes:
        problem: what was solved.
        x: the unknowns (z, then the knob values).
        outcome: the step from the solution.
        residual: the largest row of the final residual (rad, rad/s, weighted m/s).
        periodicity: max |end - start| over the full state (q without x_h, qd) after the
            shift along the ground, m, rad, m/s, rad/s.
        multipliers: eigenvalues of d z_end / d z at the solution (knobs fixed), largest
            modulus first.
        nfev: step-map evaluations (the Jacobian's included).
        message: the solver's message.
    """

    problem: OrbitProblem
    x: np.ndarray
    outcome: StepOutcome
    residual: float
    periodicity: float
    multipliers: np.ndarray
    nfev: int
    message: str

    @property
    def z(self) -> np.ndarray:
        """Section coordinates (the section's names)."""
        return self.problem.split(self.x)[0]

    @property
    def knobs(self) -> dict[str, float]:
        """Knob values by name."""
        return dict(zip(self.problem.knobs, map(float, self.problem.split(self.x)[1])))

    @property
    def program(self) -> StandInParams:
        """The program constants of the orbit."""
        return self.problem.program(self.problem.split(self.x)[1])


def _periodicity(out: StepOutcome) -> float:
    dq = out.end.q - out.start.q
    dq[kn.XH] = 0.0
    return float(max(np.max(np.abs(dq)), np.max(np.abs(out.end.qd - out.start.qd))))


def map_jacobian(problem: OrbitProblem, z: np.ndarray, p: Sequence[float] = (),
                 eps: float = 1e-6) -> np.ndarray:
    """d z_end / d z by central differences (knobs fixed), 1/1."""
    jac = np.empty((len(z), len(z)))
    for j in range(len(z)):
        e = np.zeros(len(z))
        e[j] = eps
        jac[:, j] = (step(problem, z + e, p).z_end - step(problem, z - e, p).z_end) / (2 * eps)
    return jac


def solve(problem: OrbitProblem, x0: np.ndarray, diff_step: float = 1e-6, tol: float = 1e-12,
          max_nfev: int = 200, multipliers: bool = True) -> OrbitSolution:
    """Solve for a fixed point from the unknowns x0 (z, then the knob values).

    A trial step that leaves the sequence gets a large residual (the trust region then
    shrinks); the Jacobian is taken by central differences with relative step `diff_step`.

    Raises:
        OrbitError: the start x0 itself leaves the sequence.
    """
    x0 = np.asarray(x0, dtype=float)
    n_rows = _n_rows(problem)
    try:
        _rows(problem, x0)
    except (PhaseSequenceError, PhaseSpecError, OrbitError) as err:
        raise OrbitError(f'the start leaves the sequence: {err}') from err

    def fun(x):
        try:
            return _rows(problem, x)
        except (PhaseSequenceError, PhaseSpecError, OrbitError):
            return np.full(n_rows, _FAILED_ROW)

    sol = least_squares(fun, x0, jac='3-point', diff_step=diff_step, method='trf',
                        x_scale='jac', xtol=tol, ftol=tol, gtol=tol, max_nfev=max_nfev)
    z, p = problem.split(sol.x)
    out = step(problem, z, p, trace=problem.margins is not None)
    mult = np.array([])
    if multipliers:
        mult = np.linalg.eigvals(map_jacobian(problem, z, p))
        mult = mult[np.argsort(-np.abs(mult))]
    return OrbitSolution(problem, sol.x, out, float(np.max(np.abs(sol.fun))),
                         _periodicity(out), mult, int(sol.nfev), str(sol.message))


def _constraint_rows(problem: OrbitProblem, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(equality rows: periodicity and speed; inequality rows: weighted margin - limit,
    clipped at 1 and 1 where a guard was never sampled)."""
    z, p = problem.split(x)
    out = step(problem, z, p, trace=True)
    eq = out.z_end - z
    if problem.v_target is not None:
        eq = np.append(eq, problem.speed_weight * (out.speed - problem.v_target))
    m = problem.margins
    ineq = []
    for r in margin_table(problem, out):
        w = (m.force_weight if r.guard in _FORCE_GUARDS else
             m.angle_weight if r.guard == ph.Guard.KNEE_STRIKE else m.height_weight)
        ineq.append(min(1.0, w * (r.smallest - r.limit)))
    return eq, np.array(ineq)


def solve_constrained(problem: OrbitProblem, x0: np.ndarray, diff_step: float = 1e-6,
                      tol: float = 1e-12, max_iter: int = 60,
                      multipliers: bool = False) -> OrbitSolution:
    """Solve for a fixed point with the margins as inequalities (SLSQP).

    Minimises the scaled distance from x0 subject to the periodicity and speed rows = 0 and
    every margin row (problem.margins, weighted as in Margins) >= 0.  The rows and their
    central-difference Jacobian (relative step `diff_step`) are evaluated together once per
    iterate.  The reported residual is the largest equality row or margin shortfall.

    Raises:
        OrbitError: the problem has no margins, or the start leaves the sequence.
    """
    if problem.margins is None:
        raise OrbitError('solve_constrained needs problem.margins')
    x0 = np.asarray(x0, dtype=float)
    scale = np.maximum(np.abs(x0), 1e-2)
    cache: dict = {}
    try:
        _constraint_rows(problem, x0)
    except (PhaseSequenceError, PhaseSpecError, OrbitError) as err:
        raise OrbitError(f'the start leaves the sequence: {err}') from err

    def rows(u):
        key = u.tobytes()
        if key not in cache:
            x = x0 + u * scale
            try:
                eq, ineq = _constraint_rows(problem, x)
                jeq = np.empty((len(eq), len(u)))
                jin = np.empty((len(ineq), len(u)))
                for j in range(len(u)):
                    h = diff_step * max(1.0, abs(x[j])) / scale[j]
                    e = np.zeros(len(u))
                    e[j] = h
                    ep, ip = _constraint_rows(problem, x0 + (u + e) * scale)
                    em, im = _constraint_rows(problem, x0 + (u - e) * scale)
                    jeq[:, j], jin[:, j] = (ep - em) / (2 * h), (ip - im) / (2 * h)
            except (PhaseSequenceError, PhaseSpecError, OrbitError):
                n_eq = len(problem.section.names) + (problem.v_target is not None)
                n_in = len(_margin_slots(problem.sequence))
                eq, ineq = np.full(n_eq, _FAILED_ROW), np.full(n_in, -_FAILED_ROW)
                jeq, jin = np.zeros((n_eq, len(u))), np.zeros((n_in, len(u)))
            cache.clear()
            cache[key] = (eq, ineq, jeq, jin)
        return cache[key]

    cons = [{'type': 'eq', 'fun': lambda u: rows(u)[0], 'jac': lambda u: rows(u)[2]},
            {'type': 'ineq', 'fun': lambda u: rows(u)[1], 'jac': lambda u: rows(u)[3]}]
    res = minimize(lambda u: 0.5 * float(u @ u), np.zeros(len(x0)), jac=lambda u: u,
                   method='SLSQP', constraints=cons,
                   options={'ftol': tol, 'maxiter': max_iter})
    x = x0 + res.x * scale
    z, p = problem.split(x)
    out = step(problem, z, p, trace=True)
    eq, ineq = _constraint_rows(problem, x)
    residual = float(max(np.max(np.abs(eq)), -min(0.0, float(np.min(ineq, initial=0.0)))))
    mult = np.array([])
    if multipliers:
        mult = np.linalg.eigvals(map_jacobian(problem, z, p))
        mult = mult[np.argsort(-np.abs(mult))]
    return OrbitSolution(problem, x, out, residual, _periodicity(out), mult, int(res.nfev),
                         str(res.message))


def find_orbit(problem: OrbitProblem, x0: np.ndarray, rounds: int = 4,
               **solve_args) -> tuple[OrbitSolution, Replay]:
    """Solve, replay the solution in the event-driven simulator and, while the simulator
    walks another phase sequence than the prescribed one, solve again over the simulator's
    sequence from the last solution.

    Returns:
        The solution and its replay (whose sequence is the solution's).

    Raises:
        OrbitError: the sequences still differ after `rounds` solves, or the replay fell.
    """
    x = np.asarray(x0, dtype=float)
    for _ in range(rounds):
        sol = solve(problem, x, **solve_args)
        rp = replay(sol.outcome.start, sol.program, problem.params, problem.sim)
        if rp.end is None:
            raise OrbitError(f'the replay of the solution fell: {rp.fall}')
        seq = rp.sequence()
        if seq == problem.sequence:
            return sol, rp
        problem, x = dataclasses.replace(problem, sequence=seq), sol.x
    raise OrbitError(f'the simulator still left the prescribed sequence after {rounds} '
                     'solves')


def _first_difference(want: ph.PhaseSequence, got: ph.PhaseSequence) -> str:
    """Where two phase sequences first differ, in words."""
    for i, (a, b) in enumerate(zip(want.phases, got.phases)):
        if a != b:
            return (f'phase {i} {a.contacts} ending at {a.guard.name} became {b.contacts} '
                    f'ending at {b.guard.name}')
    return f'{len(want.phases)} phases became {len(got.phases)}'


def smallest_margins(outcome: StepOutcome, n: int = 3) -> list[tuple[int, ph.Guard, float]]:
    """The n smallest watched-guard minima over the step (phase index, guard, minimum; m,
    rad or N, see phases.PhaseResult.guard_min): what would bind first.  The fall guards
    are left out, and so are minima taken at a phase's start (a contact just broken, a knee
    just unlocked straight: the guard sits at its offset there and grows)."""
    rows = []
    for i, p in enumerate(outcome.result.phases):
        for g in range(kn.NG):
            if (g in (p.phase.guard, kn.G_HIP_LOW, kn.G_TILT) or p.guard_min[g] >= kn.INACTIVE
                    or p.guard_min_time[g] == p.start):
                continue
            rows.append((i, ph.Guard(g), float(p.guard_min[g])))
    return sorted(rows, key=lambda r: r[2])[:n]


_FORCE_GUARDS = (ph.Guard.KNEE_UNLOCK, ph.Guard.HEEL1_UNLOAD, ph.Guard.TOE1_UNLOAD,
                 ph.Guard.HEEL2_UNLOAD, ph.Guard.TOE2_UNLOAD)


@dataclasses.dataclass(frozen=True)
class Margins:
    """One-sided limits of a step, kept by the solve as penalty rows.

    For every phase and every watched guard other than the phase's own (and the falls):

    * a contact that must hold (an UNLOAD guard, or the knee stop's KNEE_UNLOCK): its normal
      force stays >= `min_force` (N) over the whole phase;
    * a heel or toe off the ground (a DOWN guard): its height stays >= `min_height` (m), and a
      free knee (KNEE_STRIKE) stays flexed >= 0 rad, both from the first sample where the
      value falls (a contact just broken, a knee just unlocked straight, starts at its offset
      and rises: that rise is not a margin, a later dip is).

    Each row is weight * max(0, limit - smallest value), so a solution of residual 0 meets
    every limit, and a limit that cannot be met shows as the largest row.  Impact
    admissibility is not a row: an inadmissible impact leaves the sequence (a failed trial).

    Attributes:
        min_force: N.  min_height: m.
        force_weight: rows per N.  height_weight: rows per m.  angle_weight: rows per rad.
    """

    min_force: float = 5.0
    min_height: float = 0.0
    force_weight: float = 0.05
    height_weight: float = 100.0
    angle_weight: float = 10.0

    def __post_init__(self) -> None:
        for name in ('force_weight', 'height_weight', 'angle_weight'):
            if not getattr(self, name) > 0.0:
                raise OrbitError(f'Margins.{name} must be > 0, got {getattr(self, name)}')
        if self.min_force < 0.0 or self.min_height < 0.0:
            raise OrbitError('Margins limits must be >= 0')


@dataclasses.dataclass(frozen=True)
class MarginRow:
    """One margin of a step.

    Attributes:
        phase: phase index.  guard: the watched guard.
        smallest: its smallest value over the phase (N, m or rad), inf if never sampled.
        limit: the limit it must stay above (same unit).
        time: where the smallest value was taken, s.
        penalty: the row the solve sees (weighted shortfall, >= 0).
    """

    phase: int
    guard: ph.Guard
    smallest: float
    limit: float
    time: float
    penalty: float


def _margin_slots(sequence: ph.PhaseSequence) -> list[tuple[int, ph.Guard]]:
    """(phase index, guard) of every margin row of a sequence: a fixed list, so the number
    of rows does not depend on the trajectory."""
    return [(i, g) for i, p in enumerate(sequence.phases)
            for g in ph.active_guards(p.contacts)
            if g != p.guard and g not in (ph.Guard.HIP_LOW, ph.Guard.TILT)]


def margin_table(problem: OrbitProblem, outcome: StepOutcome) -> list[MarginRow]:
    """Every margin row of a step integrated with trace=True (step(..., trace=True)).

    Raises:
        OrbitError: the problem has no margins or the step has no trace.
    """
    m = problem.margins
    if m is None:
        raise OrbitError('the problem has no margins')
    rows = []
    for i, g in _margin_slots(problem.sequence):
        pr = outcome.result.phases[i]
        if pr.trace_g.shape[0] == 0:
            raise OrbitError('margin_table needs a step integrated with trace=True')
        vals, ts = pr.trace_g[:, int(g)], pr.trace_t
        if g in _FORCE_GUARDS:
            limit, w = m.min_force, m.force_weight
        else:
            limit = 0.0 if g == ph.Guard.KNEE_STRIKE else m.min_height
            w = m.angle_weight if g == ph.Guard.KNEE_STRIKE else m.height_weight
            keep = ts > pr.start
            vals, ts = vals[keep], ts[keep]
            falls = np.flatnonzero(np.diff(vals) < 0.0)  # skip the rise after lift-off
            first = int(falls[0]) if falls.size else vals.size
            vals, ts = vals[first:], ts[first:]
        if vals.size == 0:
            rows.append(MarginRow(i, g, np.inf, limit, pr.start, 0.0))
            continue
        j = int(np.argmin(vals))
        rows.append(MarginRow(i, g, float(vals[j]), limit, float(ts[j]),
                              w * max(0.0, limit - float(vals[j]))))
    return rows


@dataclasses.dataclass(frozen=True)
class ContinuationPoint:
    """One point of a continuation in speed.

    Attributes:
        v_target: the speed asked for, m/s.
        solution: the solve (None when it raised).
        replay_ok: the event-driven simulator repeated the step within 1e-6 over the same
            phase sequence.
        note: why the point is not accepted, or ''.
    """

    v_target: float
    solution: Optional[OrbitSolution]
    replay_ok: bool
    note: str


def continue_in_speed(first: OrbitSolution, dv: float = 0.01, max_points: int = 20,
                      tol: float = 1e-8, log=None, multipliers: bool = False,
                      constrained: bool = False) -> list[ContinuationPoint]:
    """Step the speed target by dv from a solution, each solve seeded by the last accepted
    one (secant predictor), keeping the phase sequence; stop at the first point that does
    not converge below tol, leaves the sequence, or whose replay in the event-driven
    simulator does not repeat the step or follows another sequence.  `constrained`: each
    point by solve_constrained (SLSQP, margins as inequalities) instead of solve."""
    pr = first.problem
    solver = solve_constrained if constrained else solve
    if not pr.knobs:
        raise OrbitError('a speed family needs at least one knob')
    points: list[ContinuationPoint] = []
    prev, last = None, first
    v = first.outcome.speed
    for _ in range(max_points):
        v = v + dv
        problem = dataclasses.replace(pr, v_target=v)
        x0 = last.x if prev is None else 2 * last.x - prev.x
        try:
            sol = solver(problem, x0, multipliers=multipliers)
        except OrbitError as err:
            try:
                sol = solver(problem, last.x, multipliers=multipliers)
            except OrbitError:
                points.append(ContinuationPoint(v, None, False, str(err)))
                break
        rp = replay(sol.outcome.start, sol.program, pr.params, pr.sim)
        note = ''
        if sol.residual > tol:
            note = f'not converged: residual {sol.residual:.2e} ({sol.message})'
            if pr.margins is not None:
                b = max(margin_table(problem, sol.outcome), key=lambda r: r.penalty)
                if b.penalty > 0.0:
                    note += (f'; binding margin: phase {b.phase} {b.guard.name} '
                             f'{b.smallest:.4g} < {b.limit:.4g} at t = {b.time:.4f} s')
        elif sol.outcome.violations():
            i, g, val, t = sol.outcome.violations()[0]
            note = f'phase {i}: watched guard {g.name} went to {val:.3g} at t = {t:.4f} s'
        elif rp.end is None:
            note = f'replay fell: {rp.fall}'
        elif rp.sequence() != pr.sequence:
            note = 'replay followed another phase sequence: ' + _first_difference(
                pr.sequence, rp.sequence())
        elif rp.periodicity > 1e-6:
            note = f'replay not periodic: {rp.periodicity:.2e}'
        ok = note == ''
        points.append(ContinuationPoint(v, sol, ok, note))
        if log is not None:
            log(points[-1])
        if not ok:
            break
        prev, last = last, sol
    return points

