"""The push-off gait search: a cross-entropy search over the push-off programs' constants,
each generation a sweep of program walks.

A point walks one PushOffParams program in the event-driven simulator (walker_sim with
Coulomb friction) from the stand-in gait's heel strike and scores it (`score`).  A search
(`search`) draws a generation of programs around a mean (Gaussian, a spread per constant,
clipped to the constants' box KNOBS), runs them as a sweep, moves the mean to the best
`elite` and shrinks the spread towards theirs, and keeps the best program seen.  Each
generation's draws come from (seed, generation), and a generation's programs and the next
mean follow from the store's records alone, so a search run again with the same --out
skips every point it has already walked and arrives at the same programs.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable, Optional, Sequence

import numpy as np

from cpg_walker.sweeps.core import SweepError, Task
from walker_sim.params import SimParams, WalkerParams
from walker_sim.standin import PushOffParams

__all__ = ['COLUMNS', 'FUNCTION', 'KNOBS', 'SearchSettings', 'SearchResult', 'figure',
           'program_of', 'program_point', 'score', 'search', 'start_program', 'tasks']

FUNCTION = 'cpg_walker.sweeps.pushoff:program_point'

#: The searched constants of PushOffParams and their box (rad, s, N m/rad, rad/(rad/s)).
KNOBS: dict[str, tuple[float, float]] = {
    'hip_amplitude': (0.15, 0.35), 'hip_half_period': (0.4, 0.7), 'hip_phase': (0.0, 0.5),
    'hip_stiffness': (100.0, 400.0), 'knee_flexion': (0.4, 1.0),
    'knee_extend_after': (0.05, 0.3), 'knee_extend_angle': (0.2, 0.6),
    'knee_stiffness': (10.0, 40.0), 'ankle_touchdown': (-0.3, 0.0), 'ankle_mid': (-0.1, 0.1),
    'stance_ankle_stiffness': (150.0, 400.0), 'trailing_ankle': (-0.3, 0.1),
    'trailing_ankle_stiffness': (50.0, 300.0), 'swing_foot_pitch': (0.0, 0.3),
    'swing_ankle_stiffness': (10.0, 50.0), 'push_time': (0.3, 0.8), 'push_ramp': (0.02, 0.1),
    'push_ankle': (-0.4, 0.0), 'push_stiffness': (200.0, 800.0),
}
#: Steps a scored walk must make; the steps judged (the last ones); the least heel-off lead.
MIN_STEPS, JUDGED, MIN_LEAD = 10, 8, 0.02
#: The swing foot's least mid-swing clearance below which a walk pays (m).
MIN_CLEARANCE = 0.01
#: Cost scales: 0.01 m/s of speed error, 10 ms of sliding per step, 0.1 ms of period spread,
#: 1 mm of clearance short of MIN_CLEARANCE.
SPEED_SCALE, SLIDE_SCALE, SPREAD_SCALE, CLEARANCE_SCALE = 0.01, 0.010, 1e-4, 0.001
OUTPUTS = ('cost', 'feasible', 'steps', 'pushoff_steps', 'speed', 'period', 'step_length',
           'period_spread', 'heel_off_lead', 'slide_ms', 'clearance', 'fall')
COLUMNS = ('key', 'generation', 'member', 'target_speed', 'friction', 'duration', *KNOBS,
           *OUTPUTS, 'error', 'wall_s')


def program_of(values: Sequence[float], base: PushOffParams = PushOffParams()
               ) -> PushOffParams:
    """A program with the KNOBS constants set from `values` (in KNOBS' order)."""
    if len(values) != len(KNOBS):
        raise SweepError(f'{len(values)} values for the {len(KNOBS)} push-off constants')
    return dataclasses.replace(base, **{k: float(v) for k, v in zip(KNOBS, values)})


def start_program(spec: str) -> PushOffParams:
    """The program a search starts from: a gait of walker_sim.pushoff_gaits.GAITS by name, or
    a search's best.json (its "program": the KNOBS constants) by path.

    Raises:
        SweepError: neither a known gait nor a readable best.json with finite KNOBS values.
    """
    import json
    from pathlib import Path

    from walker_sim import pushoff_gaits
    if spec in pushoff_gaits.GAITS:
        return pushoff_gaits.GAITS[spec]
    path = Path(spec)
    if not path.is_file():
        known = ', '.join(pushoff_gaits.GAITS)
        raise SweepError(f'--from {spec!r}: not a push-off gait ({known}) nor a best.json file')
    try:
        constants = json.loads(path.read_text())['program']
        values = [float(constants[k]) for k in KNOBS]
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise SweepError(f'{path}: not a push-off search result with a "program" of the '
                         f'{len(KNOBS)} constants ({type(err).__name__}: {err})') from None
    unknown = sorted(set(constants) - set(KNOBS))
    if unknown or not all(math.isfinite(v) for v in values):
        raise SweepError(f'{path}: "program" has unknown keys {unknown} or a value that is not '
                         'finite')
    return program_of(values)


def score(walk, target_speed: float) -> dict:
    """The record of a ProgramWalk: what it did over its last JUDGED steps, and its cost.

    Feasible: no fall, at least MIN_STEPS steps, and each judged step a push-off step (the
    stance heel up at least MIN_LEAD s before the heel strike).  A feasible walk costs
    |speed - target| / SPEED_SCALE + slide time per step / SLIDE_SCALE + period spread /
    SPREAD_SCALE (the spread is zero on a period-one cycle) + max(0, MIN_CLEARANCE - least
    mid-swing clearance) / CLEARANCE_SCALE; an infeasible one 1e4 less ten per step made and
    one per push-off step (more steps score better).
    """
    last = walk.last(JUDGED)
    pushoff = sum(1 for s in walk.steps if s.heel_off_lead >= MIN_LEAD)
    feasible = (walk.fall is None and len(walk.steps) >= MIN_STEPS
                and all(s.heel_off_lead >= MIN_LEAD for s in last))
    slide = sum(s.slide_time for s in last) / len(last) if last else math.nan
    record = {'feasible': feasible, 'steps': len(walk.steps), 'pushoff_steps': pushoff,
              'speed': walk.speed(JUDGED), 'period': last[-1].period if last else math.nan,
              'step_length': last[-1].length if last else math.nan,
              'period_spread': walk.period_spread(JUDGED),
              'heel_off_lead': min(s.heel_off_lead for s in last) if last else math.nan,
              'slide_ms': 1e3 * slide, 'fall': walk.fall or '',
              'clearance': min((s.clearance for s in last), default=math.nan)}
    if feasible:
        short = max(0.0, MIN_CLEARANCE - record['clearance'])
        record['cost'] = (abs(record['speed'] - target_speed) / SPEED_SCALE
                          + slide / SLIDE_SCALE + record['period_spread'] / SPREAD_SCALE
                          + (short if math.isfinite(short) else MIN_CLEARANCE)
                          / CLEARANCE_SCALE)
    else:
        record['cost'] = 1e4 - 10.0 * len(walk.steps) - pushoff
    return record


def program_point(program: PushOffParams, target_speed: float, friction: float,
                  duration: float, generation: int = 0, member: int = 0,
                  walker: Optional[WalkerParams] = None,
                  sim: Optional[SimParams] = None) -> dict:
    """Walk one program for `duration` s with friction coefficient `friction` and score it
    against `target_speed` (m/s); the record also holds the program's KNOBS constants.
    `generation` and `member` only label the point."""
    from walker_sim import pushoff_gaits as pg
    params = pg.walker_params(walker or WalkerParams(), friction)
    walk = pg.walk_program(program, duration, params, sim or SimParams())
    return {**{k: getattr(program, k) for k in KNOBS}, **score(walk, target_speed)}


def tasks(programs: Sequence[PushOffParams], target_speed: float, friction: float,
          duration: float, generation: int = 0, walker: Optional[WalkerParams] = None,
          sim: Optional[SimParams] = None) -> list:
    """One Task per program of a generation."""
    if not duration > 0:
        raise SweepError(f'duration must be > 0 s, got {duration!r}')
    if not target_speed > 0:
        raise SweepError(f'target speed must be > 0 m/s, got {target_speed!r}')
    return [Task(FUNCTION, dict(program=p, target_speed=float(target_speed),
                                friction=float(friction), duration=float(duration),
                                generation=int(generation), member=i, walker=walker, sim=sim))
            for i, p in enumerate(programs)]


@dataclasses.dataclass(frozen=True)
class SearchSettings:
    """A cross-entropy search.

    Attributes:
        target_speed: m/s.
        friction: Coulomb friction coefficient of the walks (-).
        duration: sim s per walk.
        population: programs per generation; elite: how many the mean moves to.
        generations: how many generations.
        spread: first spread of each constant, a fraction of its box width.
        keep: weight of the old spread in the update (the rest: the elite's).
        floor: least spread, a fraction of the box width.
        seed: the draws' seed.
    """

    target_speed: float
    friction: float = 0.8
    duration: float = 15.0
    population: int = 48
    elite: int = 8
    generations: int = 25
    spread: float = 0.06
    keep: float = 0.7
    floor: float = 0.005
    seed: int = 0

    def __post_init__(self) -> None:
        if not (2 <= self.elite < self.population):
            raise SweepError(f'need 2 <= elite < population, got {self.elite}, '
                             f'{self.population}')
        if self.generations < 1 or not (0 < self.spread <= 1) or not (0 <= self.keep < 1):
            raise SweepError('generations >= 1, 0 < spread <= 1 and 0 <= keep < 1 needed')


@dataclasses.dataclass(frozen=True)
class SearchResult:
    """The best program found, its record, and per generation (best cost so far, feasible
    points)."""

    best: PushOffParams
    record: dict
    history: tuple[tuple[float, int], ...]


def search(start: PushOffParams, settings: SearchSettings,
           run: Callable[[list], dict], log: Callable[[str], None] = print,
           walker: Optional[WalkerParams] = None,
           sim: Optional[SimParams] = None) -> SearchResult:
    """Cross-entropy search from `start` (the first mean).

    Args:
        run: runs a generation's Tasks and returns key -> record (e.g. run_sweep into a
            ResultStore, then the store's rows).
        log: where a line per generation goes.
    """
    lo = np.array([b[0] for b in KNOBS.values()])
    hi = np.array([b[1] for b in KNOBS.values()])
    mean = np.clip([getattr(start, k) for k in KNOBS], lo, hi)
    sigma = settings.spread * (hi - lo)
    best: tuple[float, Optional[np.ndarray], dict] = (math.inf, None, {})
    history = []
    for g in range(settings.generations):
        rng = np.random.default_rng([settings.seed, g])
        xs = np.clip(mean + sigma * rng.standard_normal((settings.population, len(KNOBS))),
                     lo, hi)
        xs[0] = mean if best[1] is None else best[1]
        generation = tasks([program_of(x, start) for x in xs], settings.target_speed,
                           settings.friction, settings.duration, g, walker, sim)
        records = run(generation)
        costs = np.array([_cost(records.get(t.key)) for t in generation])
        order = np.argsort(costs, kind='stable')
        if costs[order[0]] < best[0]:
            best = (float(costs[order[0]]), xs[order[0]].copy(),
                    records[generation[order[0]].key])
        elite = xs[order[:settings.elite]]
        mean = elite.mean(axis=0)
        sigma = np.maximum(settings.keep * sigma + (1 - settings.keep) * elite.std(axis=0),
                           settings.floor * (hi - lo))
        feasible = int(sum(bool(records.get(t.key, {}).get('feasible')) for t in generation))
        history.append((best[0], feasible))
        r = best[2]
        log(f'generation {g + 1}/{settings.generations}: {feasible} feasible; best cost '
            f'{best[0]:.3f}' + (f' ({r["speed"]:.4f} m/s, {r["step_length"]:.3f} m, '
                                f'{r["slide_ms"]:.1f} ms sliding per step, clearance '
                                f'{1e3 * r["clearance"]:.1f} mm)'
                                if r.get('feasible') else ''))
    if best[1] is None:
        raise SweepError('no generation produced a scored point')
    return SearchResult(program_of(best[1], start), best[2], tuple(history))


def _cost(record: Optional[dict]) -> float:
    """A record's cost; a failed or missing point costs more than any walk."""
    if not record or record.get('error'):
        return 2e4
    cost = record.get('cost')
    return float(cost) if isinstance(cost, (int, float)) else 2e4


def figure(path, rows: Sequence[dict]) -> None:
    """Per generation: the costs of its points, and the speed of its feasible ones."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rows = [r for r in rows if isinstance(r.get('generation'), int) and not r.get('error')]
    if not rows:
        return
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for r in rows:
        a.plot(r['generation'], r['cost'], 'k.' if r.get('feasible') else 'r.', ms=3)
        if r.get('feasible'):
            b.plot(r['generation'], r['speed'], 'b.', ms=3)
    a.set(yscale='log', xlabel='generation', ylabel='cost (-)',
          title='cost (black: feasible push-off walks, red: not)')
    b.set(xlabel='generation', ylabel='speed (m/s)', title='speed of the feasible walks')
    fig.savefig(path, dpi=90)
    plt.close(fig)
