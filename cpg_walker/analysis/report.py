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
from cpg_walker.analysis.loading import RunData, load_run
from cpg_walker.analysis.metrics import (
    GRAVITY_M_S2,
    LEG_LENGTH_M,
    STEP_COLUMNS,
    step_table,
    steady_summary,
)
from cpg_walker.bags import check_output_path, open_for_reading

__all__ = ['analyze', 'load_bag', 'make_figures']

Log = Callable[[str], None]


def load_bag(bag: Path | str, workdir: Path, namespace: str | None, log: Log) -> RunData:
    """Open (recovering into workdir if needed) and load one bag."""
    run = load_run(open_for_reading(bag, workdir, log), namespace, log)
    run.bag = str(bag)
    return run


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
                 comparison: dict, human, froude_h: float) -> str:
    speed, froude = summary['speed_m_s'][0], summary['froude'][0]
    lines = [f'# Walking analysis of `{bag}`', '',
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


def analyze(bag: Path | str, out: Path | str, last_n: int = 10, namespace: str | None = None,
            log: Log = lambda _: None) -> Path:
    """Analyse one bag into the new directory out (written in a temporary one, then renamed).

    Returns:
        out.

    Raises:
        CpgWalkerError: Any of the typed errors of cpg_walker.errors; nothing is left behind.
    """
    out = check_output_path(out)
    human = load_human_reference()
    tmp = _new_workspace(out)
    try:
        with tempfile.TemporaryDirectory() as work:
            run = load_bag(bag, Path(work), namespace, log)
        log('computing steps and curves')
        steps = step_table(run)
        summary = steady_summary(steps, last_n)
        curves = cycle_curves(run, last_n)
        comparison = compare_with_human(curves, human)
        _write_steps(tmp / 'steps.csv', steps)
        _write_curves(tmp / 'curves.csv', curves)
        _write_csv(tmp / 'human_comparison.csv', ['joint', *comparison['hip']],
                   ([j, *c.values()] for j, c in comparison.items()))
        (tmp / 'summary.json').write_text(json.dumps(
            {'bag': str(bag), 'steps': len(steps['step']), 'steady_steps': last_n,
             'summary': {k: {'mean': m, 'sd': s, 'n': n} for k, (m, s, n) in summary.items()},
             'human_comparison': comparison}, indent=2, allow_nan=True))
        (tmp / 'columns.md').write_text(_columns_text())
        log('drawing figures')
        label = f'{summary["speed_m_s"][0]:.2f} m/s'
        figures.plot_speed_and_step_length([(label, run, steps)], tmp / 'speed_step_length.png')
        figures.plot_joint_curves([(label, curves)], tmp / 'joint_curves.png')
        figures.plot_human_comparison(curves, human, label, tmp / 'human_comparison.png')
        figures.plot_sticks([(label, run, figures.stick_window(run))], tmp / 'sticks.png')
        (tmp / 'report.md').write_text(_report_text(
            str(bag), summary, last_n, len(steps['step']), curves, comparison, human,
            human_froude(human)))
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out


def make_figures(bags: list[Path | str], out: Path | str, last_n: int = 10,
                 namespace: str | None = None, interval_ms: float = 40.0,
                 log: Log = lambda _: None) -> list[Path]:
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
                run = load_bag(bag, Path(work), namespace, log)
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
