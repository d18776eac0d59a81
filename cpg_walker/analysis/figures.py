"""Figures of walking runs in the style of the paper's Figs. 3-8 (matplotlib, Agg, PNG)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from cpg_walker.analysis.curves import JOINTS, PERCENT, CycleCurves, HumanReference  # noqa: E402
from cpg_walker.analysis.kinematics import STICKS, stick_points  # noqa: E402
from cpg_walker.analysis.loading import RunData  # noqa: E402
from cpg_walker.analysis.metrics import heel_strikes  # noqa: E402

__all__ = [
    'plot_human_comparison',
    'plot_joint_curves',
    'plot_joint_over_time',
    'plot_speed_and_step_length',
    'plot_sticks',
    'stick_window',
]

_LINES = ('-', '--', '-.', ':')
_LABELS = {'hip': 'hip flexion (deg)', 'knee': 'knee flexion (deg)',
           'ankle': 'ankle dorsiflexion (deg)'}


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_joint_curves(curves: list[tuple[str, CycleCurves]], path: Path) -> Path:
    """Hip, knee and ankle over the gait cycle, one line (mean, SD band) per run (Fig. 3)."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    for k, (label, c) in enumerate(curves):
        for ax, joint in zip(axes, JOINTS, strict=True):
            line, = ax.plot(PERCENT, c.mean[joint], _LINES[k % 4], label=label)
            if np.isfinite(c.sd[joint]).all():
                ax.fill_between(PERCENT, c.mean[joint] - c.sd[joint],
                                c.mean[joint] + c.sd[joint], color=line.get_color(), alpha=0.15)
    for ax, joint in zip(axes, JOINTS, strict=True):
        ax.set(xlabel='gait cycle (%)', ylabel=_LABELS[joint], xlim=(0, 100))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    return _save(fig, path)


def plot_human_comparison(model: CycleCurves, human: HumanReference, label: str,
                          path: Path) -> Path:
    """Model mean curves against the human mean +- SD band (Fig. 4 style)."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    for ax, joint in zip(axes, JOINTS, strict=True):
        h, s = human.mean[joint], human.sd[joint]
        ax.fill_between(human.percent, h - s, h + s, color='0.8', label='human mean ± SD')
        ax.plot(human.percent, h, color='0.4', lw=1)
        ax.plot(PERCENT, model.mean[joint], 'C0', label=label)
        ax.set(xlabel='gait cycle (%)', ylabel=_LABELS[joint], xlim=(0, 100))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f'model vs human walking at {human.speed_m_s:.2f} m/s', fontsize=10)
    return _save(fig, path)


def stick_window(run: RunData) -> tuple[float, float]:
    """Time window (s) for a stick diagram: a transition if the set point changes, else the
    last stride."""
    times, _ = heel_strikes(run)
    t_set, v_set = run.desired_speed
    changes = np.flatnonzero(np.diff(v_set) != 0.0) + 1 if len(v_set) > 1 else []
    if len(changes):
        start = float(t_set[changes[0]])
        return start - 0.5, min(start + 4.0, float(times[-1]))
    return float(times[max(len(times) - 3, 0)]), float(times[-1])


def plot_sticks(runs: list[tuple[str, RunData, tuple[float, float]]], path: Path,
                interval_ms: float = 40.0) -> Path:
    """Stick diagrams (Figs. 5 and 7): the seven segments drawn every interval_ms."""
    drawn = []
    for label, run, (start, stop) in runs:
        t = np.arange(start, stop + 1e-9, interval_ms * 1e-3)
        joints = np.column_stack([np.interp(t, run.joint_t, run.joints[:, j]) for j in range(6)])
        hip = np.column_stack([np.interp(t, run.odom_t, run.hip_xy[:, k]) for k in range(2)])
        drawn.append((label, t, start, stop,
                      stick_points(hip, np.interp(t, run.odom_t, run.pitch), joints)))
    # Equal aspect: make each panel as wide as the walk is long, so the walker is not shrunk.
    span = max(np.ptp(np.concatenate([p[:, 0] for p in points.values()]))
               for *_, points in drawn)
    width = float(np.clip(2.4 * (span + 0.3) / 1.5 + 1.2, 6.0, 24.0))
    fig, axes = plt.subplots(len(runs), 1, figsize=(width, 2.8 * len(runs)), squeeze=False)
    for ax, (label, t, start, stop, points) in zip(axes[:, 0], drawn, strict=True):
        for a, b in STICKS:
            color = 'C3' if a.startswith('right') or b.startswith('right') else 'C0'
            if a == 'hip' and b == 'head':
                color = 'k'
            xs = np.stack([points[a][:, 0], points[b][:, 0], np.full(len(t), np.nan)], 1)
            ys = np.stack([points[a][:, 1], points[b][:, 1], np.full(len(t), np.nan)], 1)
            ax.plot(xs.ravel(), ys.ravel(), color=color, lw=0.6)
        ax.axhline(0.0, color='0.3', lw=1)
        ax.set_aspect('equal')
        ax.set(xlabel='x (m)', ylabel='y (m)',
               title=f'{label}: {start:.2f}-{stop:.2f} s, every {interval_ms:g} ms')
    return _save(fig, path)


def _desired_steps(run: RunData, t_end: float) -> tuple[np.ndarray, np.ndarray]:
    t, v = run.desired_speed
    return np.append(t, t_end), np.append(v, v[-1]) if len(v) else v


def plot_speed_and_step_length(runs: list[tuple[str, RunData, dict]], path: Path) -> Path:
    """Speed and step length per step over time, desired speed dashed (Fig. 6)."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for k, (label, run, steps) in enumerate(runs):
        line, = top.plot(steps['time_s'], steps['speed_m_s'], _LINES[k % 4], marker='.',
                         label=label)
        bottom.plot(steps['time_s'], steps['step_length_m'], _LINES[k % 4], marker='.',
                    color=line.get_color(), label=label)
        if len(run.desired_speed[1]):
            t, v = _desired_steps(run, float(steps['time_s'][-1]))
            top.step(t, v, '--', where='post', color='0.5', lw=1)
    top.set(ylabel='speed (m/s)')
    bottom.set(xlabel='sim time (s)', ylabel='step length (m)')
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    top.legend(fontsize=8)
    return _save(fig, path)


def plot_joint_over_time(runs: list[tuple[str, RunData]], path: Path, joint: int = 0) -> Path:
    """One joint angle (default left hip) over sim time for several runs (Fig. 8)."""
    fig, ax = plt.subplots(figsize=(10, 3.6))
    for k, (label, run) in enumerate(runs):
        ax.plot(run.joint_t, np.degrees(run.joints[:, joint]), _LINES[k % 4], lw=0.8,
                label=label)
    names = ('left hip', 'left knee', 'left ankle', 'right hip', 'right knee', 'right ankle')
    ax.set(xlabel='sim time (s)', ylabel=f'{names[joint]} angle (deg)')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)
