"""The analysis of one bag (CSV, figures, report.md) and the figures of several bags."""

from __future__ import annotations

import csv
import json
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from cpg_walker.analysis import figures
from cpg_walker.analysis.curves import (
    HUMAN_LEG_LENGTH_M,
    JOINTS,
    PERCENT,
    compare_with_human,
    cycle_curves,
    human_froude,
    load_human_reference,
)
from cpg_walker.analysis.loading import load_walks, RunData, Walks
from cpg_walker.analysis.metrics import (
    GRAVITY_M_S2,
    implausible_steps,
    LEG_LENGTH_M,
    MAX_STEP_PERIOD_S,
    MIN_STEP_PERIOD_S,
    STEP_COLUMNS,
    step_table,
    steady_summary,
)
from cpg_walker.bags.io import check_output_path, open_for_reading
from cpg_walker.common.errors import AnalysisError

__all__ = ['analyze', 'load_bag', 'make_figures', 'pick_walk']

Log = Callable[[str], None]


def load_bag(bag: Path | str, workdir: Path, namespace: str | None, log: Log) -> Walks:
    """Open (recovering into workdir if needed) and load one bag, split into its walks."""
    walks = load_walks(open_for_reading(bag, workdir, log), namespace, log)
    for run in walks.runs:
        run.bag = str(bag)
    return walks


def pick_walk(walks: Walks, walk: int | None, log: Log) -> RunData:
    """Walk number walk (1-based) of a bag; None: the only one, or the last with a log line.

    Raises:
        AnalysisError: No such walk.
    """
    count = len(walks.runs)
    if walk is None:
        if count > 1:
            log(f'{walks.how}; using the last one (choose another with --walk N)')
        return walks.runs[-1]
    if not 1 <= walk <= count:
        raise AnalysisError(f'--walk {walk}: the bag holds {count} walk(s)'
                            + (f' ({walks.how})' if walks.how else ''))
    return walks.runs[walk - 1]


def _write_csv(path: Path, header: list[str], rows) -> None:
    with path.open('w', newline='') as file:
        writer = csv.writer(file)
        writer.writerow(header)
        for row in rows:
            writer.writerow([f'{v:.6g}' if isinstance(v, float) else v for v in row])


def _write_steps(path: Path, steps: dict[str, np.ndarray]) -> None:
    columns = list(STEP_COLUMNS)
    rows = zip(*[steps[c].tolist() for c in columns], strict=True)
    _write_csv(path, columns, rows)


def _write_curves(path: Path, curves) -> None:
    header = ['percent'] + [f'{j}_{s}_deg' for j in JOINTS for s in ('mean', 'sd')]
    rows = ([float(p)] + [float(v[j][i]) for j in JOINTS for v in (curves.mean, curves.sd)]
            for i, p in enumerate(PERCENT))
    _write_csv(path, header, rows)


def _report_text(bag: str, summary: dict, last_n: int, n_steps: int, curves,
                 comparison: dict, human, froude_h: float, notes: list[str]) -> str:
    speed, froude = summary['speed_m_s'][0], summary['froude'][0]
    lines = [f'# Walking analysis of `{bag}`', '', *[f'{note}\n' for note in notes],
             f'{n_steps} steps; steady part = last {summary["speed_m_s"][2]} steps '
             f'(asked for {last_n}). Mean ± SD:', '',
             '| metric | mean | SD |', '| --- | --- | --- |']
    for name, (mean, sd, _) in summary.items():
        lines.append(f'| {name} | {mean:.4g} | {sd:.2g} |')
    lines += ['', '![speed and step length](speed_step_length.png)', '',
              f'## Joint angles over the gait cycle ({curves.n_strides} strides)', '',
              '![joint curves](joint_curves.png)', '', '![stick diagram](sticks.png)', '',
              '## Comparison with human walking', '',
              f'Human reference: {human.source.rstrip(".")}. '
              f'Human speed {human.speed_m_s:.2f} m/s, '
              f'V/sqrt(g l) = {froude_h:.3f} with an assumed human leg length of '
              f'{HUMAN_LEG_LENGTH_M:.2f} m (0.53 × 1.70 m stature; the dataset gives none). '
              f'This run: {speed:.3f} m/s, V/sqrt(g l) = {froude:.3f} with l = '
              f'{LEG_LENGTH_M} m; the speed that matches the human V/sqrt(g l) is '
              f'{froude_h * np.sqrt(GRAVITY_M_S2 * LEG_LENGTH_M):.3f} m/s. Curves are compared '
              f'on the human 2 % grid (51 points).', '',
              '| joint | Pearson r | RMS difference (deg) | ROM model (deg) | ROM human (deg) |',
              '| --- | --- | --- | --- | --- |']
    for joint, c in comparison.items():
        lines.append(f'| {joint} | {c["pearson_r"]:.3f} | {c["rms_difference_deg"]:.1f} | '
                     f'{c["rom_model_deg"]:.1f} | {c["rom_human_deg"]:.1f} |')
    lines += ['', '![human comparison](human_comparison.png)', '',
              'Files: `steps.csv` (one row per step; columns explained in `columns.md`), '
              '`summary.json`, `curves.csv`, `human_comparison.csv`.', '']
    return '\n'.join(lines)


def _columns_text() -> str:
    rows = [f'| `{name}` | {text} |' for name, text in STEP_COLUMNS.items()]
    return '\n'.join(['# Columns of steps.csv', '', '| column | meaning |', '| --- | --- |',
                      *rows, ''])


def _new_workspace(out: Path) -> Path:
    out = check_output_path(out)
    return Path(tempfile.mkdtemp(prefix=f'.{out.name}.', dir=out.parent))


def _analyze_run(run: RunData, tmp: Path, bag: str, last_n: int, human,
                 notes: list[str], log: Log) -> dict:
    """Every output of one walk into the existing directory tmp; returns its summary."""
    log('computing steps and curves')
    steps = step_table(run)
    odd = implausible_steps(run)
    if odd:
        notes = [*notes, f'{len(odd)} heel strike pair(s) with an implausible period (outside '
                         f'[{MIN_STEP_PERIOD_S}, {MAX_STEP_PERIOD_S}] s: '
                         f'{", ".join(f"{p:.3g}" for p in odd[:5])} s) are not counted as '
                         'steps.']
    summary = steady_summary(steps, last_n)
    curves = cycle_curves(run, last_n)
    comparison = compare_with_human(curves, human)
    _write_steps(tmp / 'steps.csv', steps)
    _write_curves(tmp / 'curves.csv', curves)
    _write_csv(tmp / 'human_comparison.csv', ['joint', *comparison['hip']],
               ([j, *c.values()] for j, c in comparison.items()))
    result = {'bag': bag, 'walk': run.walk, 'walks': run.walks, 'steps': len(steps['step']),
              'implausible_steps_left_out': len(odd), 'steady_steps': last_n,
              'summary': {k: {'mean': m, 'sd': s, 'n': n} for k, (m, s, n) in summary.items()},
              'human_comparison': comparison}
    (tmp / 'summary.json').write_text(json.dumps(result, indent=2, allow_nan=True))
    (tmp / 'columns.md').write_text(_columns_text())
    log('drawing figures')
    label = f'{summary["speed_m_s"][0]:.2f} m/s'
    figures.plot_speed_and_step_length([(label, run, steps)], tmp / 'speed_step_length.png')
    figures.plot_joint_curves([(label, curves)], tmp / 'joint_curves.png')
    figures.plot_human_comparison(curves, human, label, tmp / 'human_comparison.png')
    figures.plot_sticks([(label, run, figures.stick_window(run))], tmp / 'sticks.png')
    (tmp / 'report.md').write_text(_report_text(
        bag, summary, last_n, len(steps['step']), curves, comparison, human,
        human_froude(human), notes))
    return result


def _walks_report(bag: str, how: str, rows: list[tuple]) -> str:
    """report.md of a bag of several walks: how it was split and where each walk's is."""
    lines = [f'# Walking analysis of `{bag}`', '',
             f'This bag holds {len(rows)} walks: {how}. Each is analysed on its own, in '
             '`walk_<N>/` (`cpg-walker analyze BAG --walk N` analyses one alone).', '',
             '| walk | sim time (s) | steps | speed, last steps (m/s) | report |',
             '| --- | --- | --- | --- | --- |']
    for k, run, result in rows:
        span = f'{run.joint_t[0]:.3f}..{run.joint_t[-1]:.3f}'
        if isinstance(result, dict):
            speed = result['summary']['speed_m_s']['mean']
            lines.append(f'| {k} | {span} | {result["steps"]} | {speed:.3f} | '
                         f'[walk_{k}/report.md](walk_{k}/report.md) |')
        else:
            lines.append(f'| {k} | {span} | — | — | not analysed: {result} |')
    return '\n'.join([*lines, ''])


def analyze(bag: Path | str, out: Path | str, last_n: int = 10, namespace: str | None = None,
            log: Log = lambda _: None, walk: int | None = None) -> Path:
    """Analyse one bag into the new directory out (written in a temporary one, then renamed).

    A bag holding several walks (the walker restarted or was reset while it was recorded)
    is split into them (loading.load_walks): each is analysed into out/walk_<N>/ and
    out/report.md says how the bag was split; walk (1-based) analyses that one alone into out.

    Returns:
        out.

    Raises:
        CpgWalkerError: Any of the typed errors of cpg_walker.common.errors; nothing is
            left behind.
    """
    out = check_output_path(out)
    human = load_human_reference()
    tmp = _new_workspace(out)
    try:
        with tempfile.TemporaryDirectory() as work:
            walks = load_bag(bag, Path(work), namespace, log)
        count = len(walks.runs)
        if walk is not None or count == 1:
            run = pick_walk(walks, walk, log)
            notes = [] if count == 1 else [
                f'Walk {run.walk} of the {count} this bag holds ({walks.how}).']
            if count == 1 and walks.how:
                notes = [walks.how]
            _analyze_run(run, tmp, str(bag), last_n, human, notes, log)
        else:
            log(f'{walks.how}; analysing each')
            rows = []
            for run in walks.runs:
                sub = tmp / f'walk_{run.walk}'
                sub.mkdir()
                try:
                    result = _analyze_run(run, sub, f'{bag} (walk {run.walk} of {count})',
                                          last_n, human, [walks.how + '.'], log)
                except AnalysisError as err:
                    shutil.rmtree(sub)
                    result = str(err)
                rows.append((run.walk, run, result))
            if not any(isinstance(r, dict) for _, _, r in rows):
                raise AnalysisError(f'bag {str(bag)!r} holds {count} walks ({walks.how}) and '
                                    'none can be analysed: '
                                    + '; '.join(f'walk {k}: {r}' for k, _, r in rows))
            (tmp / 'summary.json').write_text(json.dumps(
                {'bag': str(bag), 'walks': count, 'split': walks.how,
                 'analysed': [k for k, _, r in rows if isinstance(r, dict)]}, indent=2))
            (tmp / 'report.md').write_text(_walks_report(str(bag), walks.how, rows))
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def make_figures(bags: list[Path | str], out: Path | str, last_n: int = 10,
                 namespace: str | None = None, interval_ms: float = 40.0,
                 log: Log = lambda _: None, walk: int | None = None) -> list[Path]:
    """Figures comparing several bags, written into the new directory out.

    Writes joint_curves.png (Fig. 3), sticks.png (Figs. 5, 7), speed_step_length.png (Fig. 6)
    and hip_over_time.png (Fig. 8).
    """
    out = check_output_path(out)
    tmp = _new_workspace(out)
    try:
        runs = []
        for bag in bags:
            with tempfile.TemporaryDirectory() as work:
                run = pick_walk(load_bag(bag, Path(work), namespace, log), walk, log)
            steps = step_table(run)
            label = f'{Path(bag).name} ({steady_summary(steps, last_n)["speed_m_s"][0]:.2f} m/s)'
            runs.append((label, run, steps))
        figures.plot_joint_curves([(lb, cycle_curves(r, last_n)) for lb, r, _ in runs],
                                  tmp / 'joint_curves.png')
        figures.plot_sticks([(lb, r, figures.stick_window(r)) for lb, r, _ in runs],
                            tmp / 'sticks.png', interval_ms)
        figures.plot_speed_and_step_length(runs, tmp / 'speed_step_length.png')
        figures.plot_joint_over_time([(lb, r) for lb, r, _ in runs], tmp / 'hip_over_time.png')
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return sorted(out.iterdir())
