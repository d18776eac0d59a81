"""Joint angles normalised over the gait cycle, and their comparison with human walking."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cpg_walker.analysis.loading import RunData
from cpg_walker.analysis.metrics import GRAVITY_M_S2, heel_strikes
from cpg_walker.common.errors import AnalysisError, ReferenceDataError
from cpg_walker.common.share import data_file, PackageDataError

__all__ = [
    'HUMAN_LEG_LENGTH_M',
    'JOINTS',
    'PERCENT',
    'CycleCurves',
    'HumanReference',
    'compare_with_human',
    'cycle_curves',
    'load_human_reference',
]

JOINTS = ('hip', 'knee', 'ankle')
#: Gait cycle grid: 0..100 % in 1 % steps (101 points).
PERCENT = np.linspace(0.0, 100.0, 101)
#: Assumed leg length of the human reference (m): 0.53 x an adult stature of 1.70 m (leg
#: length as a fraction of stature from Winter's anthropometric table); the dataset file
#: gives no leg length.
HUMAN_LEG_LENGTH_M = 0.90
_REFERENCE_NAME = 'human_walk_fukuchi2018.json'
def default_reference() -> Path:
    """The package's reference/human_walk_fukuchi2018.json (cpg_walker.common.share's search).

    Raises:
        ReferenceDataError: it is installed nowhere (the message lists where it looked).
    """
    try:
        return data_file('reference', _REFERENCE_NAME)
    except PackageDataError as err:
        raise ReferenceDataError(str(err)) from None


@dataclass(frozen=True)
class CycleCurves:
    """Mean and SD (deg) of each joint over the strides used, on PERCENT.

    Attributes:
        mean, sd: Joint ('hip', 'knee', 'ankle') -> (101,) arrays, deg.
        n_strides: Strides averaged (left and right pooled, each with its own side's joints).
    """

    mean: dict[str, np.ndarray]
    sd: dict[str, np.ndarray]
    n_strides: int


def cycle_curves(run: RunData, last_n_steps: int = 10) -> CycleCurves:
    """Normalise every stride (a foot's heel strike to its next) ending in the last steps.

    Raises:
        AnalysisError: No complete stride ends in the last last_n_steps steps.
    """
    times, feet = heel_strikes(run)
    first_end = max(len(times) - last_n_steps, 1)
    samples = {joint: [] for joint in JOINTS}
    for end in range(first_end, len(times)):
        earlier = np.flatnonzero(feet[:end] == feet[end])
        if not len(earlier):
            continue
        start_t, end_t = times[earlier[-1]], times[end]
        grid = start_t + (end_t - start_t) * PERCENT / 100.0
        for j, joint in enumerate(JOINTS):
            column = run.joints[:, 3 * feet[end] + j]
            samples[joint].append(np.degrees(np.interp(grid, run.joint_t, column)))
    if not samples['hip']:
        raise AnalysisError(f'bag {run.bag!r}: no complete stride in the last {last_n_steps} '
                            f'steps ({len(times)} heel strikes)')
    stack = {joint: np.array(rows) for joint, rows in samples.items()}
    sd = {j: (s.std(axis=0, ddof=1) if len(s) > 1 else np.full(101, np.nan))
          for j, s in stack.items()}
    return CycleCurves({j: s.mean(axis=0) for j, s in stack.items()}, sd, len(stack['hip']))


@dataclass(frozen=True)
class HumanReference:
    """Human joint angles over the stride (deg), mean and SD, on their own percent grid."""

    percent: np.ndarray
    mean: dict[str, np.ndarray]
    sd: dict[str, np.ndarray]
    speed_m_s: float
    source: str


def load_human_reference(path: Path | str | None = None) -> HumanReference:
    """Load and check reference/human_walk_fukuchi2018.json.

    Raises:
        ReferenceDataError: Missing file or key, arrays of the wrong length, or NaN.
    """
    path = default_reference() if path is None else Path(path)
    try:
        data = json.loads(path.read_text())
        percent = np.asarray(data['percent'], dtype=float)
        mean = {j: np.asarray(data[j]['mean'], dtype=float) for j in JOINTS}
        sd = {j: np.asarray(data[j]['sd'], dtype=float) for j in JOINTS}
        speed, source = float(data['speed_m_s']), str(data['source'])
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise ReferenceDataError(f'human reference {str(path)!r}: {type(err).__name__}: '
                                 f'{err}') from err
    for joint in JOINTS:
        for name, values in (('mean', mean[joint]), ('sd', sd[joint])):
            if values.shape != percent.shape or not np.isfinite(values).all():
                raise ReferenceDataError(
                    f'human reference {str(path)!r}: {joint}.{name} has {values.size} values '
                    f'(finite: {bool(np.isfinite(values).all())}), expected {percent.size}')
    return HumanReference(percent, mean, sd, speed, source)


def compare_with_human(model: CycleCurves, human: HumanReference) -> dict[str, dict[str, float]]:
    """Per joint: Pearson r, RMS difference (deg), ranges of motion (deg), on the human grid."""
    out = {}
    for joint in JOINTS:
        m = np.interp(human.percent, PERCENT, model.mean[joint])
        h = human.mean[joint]
        out[joint] = {
            'pearson_r': float(np.corrcoef(m, h)[0, 1]),
            'rms_difference_deg': float(np.sqrt(np.mean((m - h) ** 2))),
            'rom_model_deg': float(np.ptp(model.mean[joint])),
            'rom_human_deg': float(np.ptp(h)),
        }
    return out


def human_froude(human: HumanReference, leg_length_m: float = HUMAN_LEG_LENGTH_M) -> float:
    """V / sqrt(g l) of the human reference with the assumed leg length."""
    return human.speed_m_s / np.sqrt(GRAVITY_M_S2 * leg_length_m)
