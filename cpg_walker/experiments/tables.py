"""Pure helpers of cpg_walker/experiments (configure, runs, results): gait-map inversion,
analogues, metrics, tables."""

import math

import numpy as np

# The paper's experiments (section 3): steady speeds and the three transitions.
PAPER_STEADY = (0.46, 0.83, 1.15)                     # m/s
PAPER_START = (0.56, 1.06)                            # m/s, Hz (step 0.53 m)
PAPER_END_SPEED = 1.0                                 # m/s
PAPER_END_FREQUENCY = {1: 1.12, 2: 1.20, 3: 1.26}     # Hz (steps 0.89, 0.83, 0.79 m)
SWITCH_TIME = 20.0                                    # s of sim time (config/scenarios)
END_TIME = 40.0                                       # s
STEADY_STEPS = 10                                     # steps averaged at the end
RESULTS_BEGIN = '<!-- results:begin -->'
RESULTS_END = '<!-- results:end -->'


def frequency_share(method):
    """Fraction of the paper's log speed change carried by step frequency (-).

    ln(V1/V0) = ln(L1/L0) + ln(f1/f0); the share is ln(f1/f0) / ln(V1/V0).
    """
    v0, f0 = PAPER_START
    return math.log(PAPER_END_FREQUENCY[method] / f0) / math.log(PAPER_END_SPEED / v0)


def stable_component(stable):
    """The largest 4-connected set of True cells of a 2-D boolean grid (a boolean grid)."""
    stable = np.asarray(stable, bool)
    label = np.zeros(stable.shape, int)
    sizes = [0]
    for start in zip(*np.nonzero(stable)):
        if label[start]:
            continue
        sizes.append(0)
        todo = [start]
        label[start] = len(sizes) - 1
        while todo:
            i, j = todo.pop()
            sizes[-1] += 1
            for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
                if (0 <= a < stable.shape[0] and 0 <= b < stable.shape[1]
                        and stable[a, b] and not label[a, b]):
                    label[a, b] = len(sizes) - 1
                    todo.append((a, b))
    return label == int(np.argmax(sizes)) if len(sizes) > 1 else stable


def largest_rectangle(ok):
    """Index ranges (i0, i1, j0, j1), inclusive, of the largest all-True sub-rectangle."""
    ok = np.asarray(ok, bool)
    best, box = 0, None
    n, m = ok.shape
    for i0 in range(n):
        for i1 in range(i0, n):
            for j0 in range(m):
                for j1 in range(j0, m):
                    size = (i1 - i0 + 1) * (j1 - j0 + 1)
                    if size > best and ok[i0:i1 + 1, j0:j1 + 1].all():
                        best, box = size, (i0, i1, j0, j1)
    if box is None:
        raise ValueError('no stable point in the gait map')
    return box


def row_interval_boundary(ok):
    """Grid cells (i, j) of the polygon around a stable set taken row by row (j): in each
    row the longest run of True cells in i, joined from row to row; counter-clockwise in
    (i, j) = (u_e, u_s) index space: up the high-i ends, back down the low-i ends.

    Every grid cell inside the polygon is one of the runs (cells exist only on the rows),
    so the polygon holds no cell that is not True.
    """
    ok = np.asarray(ok, bool)
    runs = []
    for j in range(ok.shape[1]):
        best, start = None, None
        for i in range(ok.shape[0] + 1):
            if i < ok.shape[0] and ok[i, j]:
                start = i if start is None else start
            elif start is not None:
                if best is None or i - start > best[1] - best[0] + 1:
                    best = (start, i - 1)
                start = None
        if best is not None:
            runs.append((j, best))
    if not runs:
        raise ValueError('no stable point in the gait map')
    right = [(hi, j) for j, (lo, hi) in runs]
    left = [(lo, j) for j, (lo, hi) in reversed(runs)]
    out = []
    for cell in right + left:
        if cell not in out:
            out.append(cell)
    return out


def rectangle_boundary(box):
    """Grid cells along a rectangle's boundary, in order around it (no repeats)."""
    i0, i1, j0, j1 = box
    cells = [(i, j0) for i in range(i0, i1 + 1)]
    cells += [(i1, j) for j in range(j0 + 1, j1 + 1)]
    cells += [(i, j1) for i in range(i1 - 1, i0 - 1, -1)]
    cells += [(i0, j) for j in range(j1 - 1, j0, -1)]
    seen, out = set(), []
    for cell in cells:
        if cell not in seen:
            seen.add(cell)
            out.append(cell)
    return out


def signed_area(points):
    """Signed area of a polygon, positive when counter-clockwise (units of x times y)."""
    x, y = np.asarray(points, float).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def inside(points, polygon):
    """Whether each (x, y) lies in the polygon (matplotlib's path test, boundary with 1e-9)."""
    from matplotlib.path import Path
    path = Path(np.asarray(polygon, float))
    return path.contains_points(np.atleast_2d(points), radius=1e-9) | path.contains_points(
        np.atleast_2d(points), radius=-1e-9)


def frequency_span(polygon, speed):
    """(lowest, highest) step frequency of the polygon at a speed, Hz (NaN when outside)."""
    xs, crossings = np.asarray(polygon, float), []
    for (x0, y0), (x1, y1) in zip(xs, np.roll(xs, -1, axis=0)):
        if (x0 - speed) * (x1 - speed) <= 0 and x0 != x1:
            crossings.append(y0 + (speed - x0) * (y1 - y0) / (x1 - x0))
    return (min(crossings), max(crossings)) if crossings else (math.nan, math.nan)


def transition_analogue(polygon, margin=0.01, start_speed=None):
    """Start and three end targets inside the polygon with the paper's frequency shares.

    Each method m ends at f1 = f0 (V1 / V0)^s_m (s_m = frequency_share(m)), so step length
    and step frequency carry the speed change in the paper's proportions. Of all starts
    (V0, f0) and end speeds V1 on a fine grid whose four targets lie inside the polygon
    shrunk by `margin` (relative), the largest speed ratio V1 / V0 wins. With
    `start_speed` (m/s), V0 is that speed (the paper's, when the region reaches it) and
    only f0 and V1 are searched.

    Returns:
        dict with 'start' (V0, f0) and 'end' {method: (V1, f1)}, m/s and Hz.
    """
    poly = np.asarray(polygon, float)
    centre = poly.mean(axis=0)
    shrunk = centre + (poly - centre) * (1.0 - margin)
    v_lo, v_hi = poly[:, 0].min(), poly[:, 0].max()
    f_lo, f_hi = poly[:, 1].min(), poly[:, 1].max()
    best = None
    starts = [start_speed] if start_speed is not None else np.linspace(v_lo, v_hi, 60)
    for v0 in starts:
        for f0 in np.linspace(f_lo, f_hi, 60):
            if not inside([(v0, f0)], shrunk)[0]:
                continue
            for v1 in np.linspace(v0, v_hi, 60)[1:]:
                if best is not None and v1 / v0 <= best[0]:
                    continue
                ends = {m: (v1, f0 * (v1 / v0) ** frequency_share(m)) for m in (1, 2, 3)}
                if inside(list(ends.values()), shrunk).all():
                    best = (v1 / v0, (v0, f0), ends)
    if best is None:
        raise ValueError('no transition analogue fits in the reachable region')
    return {'start': best[1], 'end': best[2]}


def stride_mean(values):
    """Mean of each step and the one before (removes a left/right alternation)."""
    values = np.asarray(values, float)
    return np.concatenate([values[:1], 0.5 * (values[1:] + values[:-1])])


def steady(time, length, period, steps=STEADY_STEPS):
    """Means over the last `steps` steps: speed (m/s), step length (m), frequency (Hz),
    and periodicity: largest |V(n) - V(n-1)| (m/s) and peak-to-peak step length (m)."""
    length, period = np.asarray(length, float)[-steps:], np.asarray(period, float)[-steps:]
    if len(length) < steps:
        return {k: math.nan for k in ('speed', 'step_length', 'step_frequency',
                                      'speed_change', 'step_length_ptp')}
    speed = length / period
    return {'speed': float(length.sum() / period.sum()), 'step_length': float(length.mean()),
            'step_frequency': float(1.0 / period.mean()),
            'speed_change': float(np.max(np.abs(np.diff(speed)))),
            'step_length_ptp': float(np.ptp(length))}


def transition_metrics(time, speed, target, switch=SWITCH_TIME, tolerance=0.01):
    """Rise time, overshoot and settling of a speed change after `switch`.

    Args:
        time: end time of each step, s; speed: per step, m/s (stride means are used).
        target: the speed chased after the switch, m/s.
        switch: time of the target change, s.
        tolerance: band around the target, m/s.

    Returns:
        dict: 'initial', 'final' (means of the 5 steps before the switch and of the last
        10), 'rise_time' s (10 to 90 % of initial -> final), 'overshoot' (fraction of the
        change), 'steps_to_target' (steps after the switch until the stride mean stays
        within tolerance of target; NaN if never).
    """
    time, smooth = np.asarray(time, float), stride_mean(speed)
    before, after = smooth[time <= switch], smooth[time > switch]
    t_after = time[time > switch]
    nan = math.nan
    if len(before) < 2 or len(after) < STEADY_STEPS:
        return dict(initial=nan, final=nan, rise_time=nan, overshoot=nan, steps_to_target=nan)
    initial, final = float(before[-5:].mean()), float(after[-STEADY_STEPS:].mean())
    change = final - initial
    rise = nan
    if abs(change) > 1e-6:
        frac = (after - initial) / change
        t10 = t_after[np.argmax(frac >= 0.1)] if (frac >= 0.1).any() else nan
        t90 = t_after[np.argmax(frac >= 0.9)] if (frac >= 0.9).any() else nan
        rise = float(t90 - t10)
    peak = after.max() if change >= 0 else after.min()
    overshoot = float((peak - final) / change) if abs(change) > 1e-6 else nan
    off = np.abs(after - target) > tolerance
    if off[-1]:
        steps = nan
    else:
        steps = float(len(off) - int(np.argmax(off[::-1]))) if off.any() else 0.0
    return dict(initial=initial, final=final, rise_time=rise, overshoot=overshoot,
                steps_to_target=steps)


def _cell(value, fmt):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return '—'
    return fmt.format(value) if not isinstance(value, str) else value


def results_table(rows):
    """A Markdown table comparing the paper's numbers and ours.

    Args:
        rows: dicts with 'experiment', 'paper' (text), 'target' (V, f applied), 'dds' and
            'in_process' (dicts of steady/transition numbers, or None).

    Returns:
        The table text (ends with a newline).
    """
    head = ('| experiment | paper | chased | DDS: V (m/s), f (Hz), L (m) | '
            'in-process: V, f, L | rise (s) / overshoot / steps to ±tol | outcome |')
    lines = [head, '| --- | --- | --- | --- | --- | --- | --- |']
    for row in rows:
        target = row.get('target') or (math.nan, math.nan)
        cols = [row['experiment'], row['paper'],
                _cell(target[0], '{:.3f}') + ' m/s, ' + _cell(target[1], '{:.3f}') + ' Hz'
                + (' (clipped)' if row.get('clipped') else '')]
        for key in ('dds', 'in_process'):
            m = row.get(key) or {}
            cols.append(', '.join(_cell(m.get(k, math.nan), '{:.3f}')
                                  for k in ('speed', 'step_frequency', 'step_length')))
        m = row.get('dds') or row.get('in_process') or {}
        cols.append(' / '.join((_cell(m.get('rise_time', math.nan), '{:.1f}'),
                                _cell(m.get('overshoot', math.nan), '{:.0%}'),
                                _cell(m.get('steps_to_target', math.nan), '{:.0f}'))))
        cols.append(row.get('outcome', ''))
        lines.append('| ' + ' | '.join(cols) + ' |')
    return '\n'.join(lines) + '\n'


def comparison_text(facts):
    """Sentences on the three transition analogues: step-length order, fastest rise."""
    lines = []
    for kind, label in (('dds', 'Over DDS'), ('in_process', 'In one process')):
        f = facts.get(kind)
        if not f:
            lines.append(f'- {label}: the three transition analogues are not all walked.')
            continue
        lengths = ', '.join(f'{v:.3f}' for v in f['final_step_lengths'])
        rises = ', '.join(f'{v:.1f}' for v in f['rise_times'])
        lines.append(f"- {label}: final step lengths (methods 1, 2, 3) {lengths} m "
                     f"(order 1 > 2 > 3: {'yes' if f['order_1_gt_2_gt_3'] else 'no'}); "
                     f"rise times {rises} s (method 1 fastest: "
                     f"{'yes' if f['method_1_rises_fastest'] else 'no'}).")
    return '\n'.join(lines) + '\n'


def replace_block(text, block, marker='results'):
    """`text` with everything between the markers <!-- MARKER:begin --> and
    <!-- MARKER:end --> replaced by `block` (RESULTS_BEGIN, RESULTS_END by default).

    Raises:
        ValueError: the markers are missing or out of order.
    """
    begin, end_mark = f'<!-- {marker}:begin -->', f'<!-- {marker}:end -->'
    start, end = text.find(begin), text.find(end_mark)
    if start < 0 or end < start:
        raise ValueError(f'the results markers {begin} ... {end_mark} are missing')
    head = text[:start + len(begin)]
    return head + '\n' + block + text[end:]
