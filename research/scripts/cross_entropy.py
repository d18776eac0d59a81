"""The cross-entropy search loop the CPG searches share (swing_ankle_search.py,
contraction_search.py): a Gaussian over the knobs, the elite's mean and spread each
generation, the generation's mean sample always evaluated, the log rewritten as it goes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Callable

import numpy as np


def evaluate_over(pool, job: Callable, xs, drives) -> tuple[list, list]:
    """Mean cost over the drives and the per-drive details of each knob vector in xs;
    job((x, drive)) -> (cost, details) runs in the pool's processes."""
    res = pool.map(job, [(list(map(float, x)), d) for x in xs for d in drives])
    costs, walks = [], []
    for i in range(len(xs)):
        chunk = res[i * len(drives):(i + 1) * len(drives)]
        costs.append(float(np.mean([c for c, _ in chunk])))
        walks.append([w for _, w in chunk])
    return costs, walks


def search(lo, hi, start, evaluate: Callable, settings: Callable, seed: int,
           generations: int, out: Path, log: dict, population: int = 12,
           elite: int = 4) -> dict:
    """Minimise the mean cost evaluate(xs) -> (costs, walks) over the box [lo, hi].

    Args:
        lo, hi, start: the box and the first mean (one number per knob).
        evaluate: costs and per-sample details of a list of knob vectors.
        settings: the 'group.field=value' list of one knob vector (for the log).
        seed: of the sampling.
        generations: how many.
        out: the JSON log, rewritten after every generation.
        log: what the log holds besides 'generations' and 'best'.
        population, elite: samples per generation (the mean among them) and how many of
            the best make the next one.

    Returns:
        The log.
    """
    rng = np.random.default_rng(seed)
    lo, hi, mean = (np.asarray(v, dtype=float) for v in (lo, hi, start))
    spread = 0.25 * (hi - lo)
    log = dict(log, generations=[])
    best = None
    for g in range(generations):
        xs = [mean] + [np.clip(mean + spread * rng.standard_normal(len(mean)), lo, hi)
                       for _ in range(population - 1)]
        costs, walks = evaluate(xs)
        order = np.argsort(costs)
        chosen = np.array([xs[i] for i in order[:elite]])
        if best is None or costs[order[0]] < best[0]:
            best = (costs[order[0]], xs[order[0]], walks[order[0]])
        log['generations'].append({
            'mean': mean.tolist(), 'mean_cost': costs[0], 'mean_walks': walks[0],
            'best': xs[order[0]].tolist(), 'best_cost': costs[order[0]]})
        print(f'generation {g}: mean cost {costs[0]:.3f}, best {costs[order[0]]:.3f} '
              f'({" ".join(f"{v:.3f}" for v in xs[order[0]])})', flush=True)
        mean = chosen.mean(axis=0)
        spread = np.maximum(chosen.std(axis=0), 0.03 * (hi - lo))
        log['best'] = {'cost': best[0], 'x': best[1].tolist(),
                       'settings': settings(best[1]), 'walks': best[2]}
        out.write_text(json.dumps(log, indent=1))
    return log
