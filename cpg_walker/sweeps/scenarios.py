"""The paper's experiments in one process as a sweep: one supervised scenario per point.

Each point walks cpg_walker.loop.closed_loop with the gait supervisor and a scenario (its speed and
step-frequency targets at their times) to the scenario's end and reports the steady gait of
its last 10 steps against the target the supervisor chased (the last waypoint, clipped to
the reachable region). `python -m cpg_walker.experiments in-process` adds the transition
metrics (rise time, overshoot, steps to target) of the results table.
"""

from __future__ import annotations

from typing import Optional, Sequence

from cpg_controller.params import CpgParams
from cpg_walker.sweeps.core import SweepError, Task
from walker_sim.params import SimParams, WalkerParams

__all__ = ['COLUMNS', 'FUNCTION', 'figure', 'scenario_point', 'tasks']

FUNCTION = 'cpg_walker.sweeps.scenarios:scenario_point'
OUTPUTS = ('fell', 'reason', 'sim_time', 'steps', 'speed', 'step_frequency', 'step_length',
           'speed_change', 'target_speed', 'target_frequency', 'clipped', 'final_u_e',
           'final_u_s')
COLUMNS = ('key', 'name', *OUTPUTS, 'error', 'wall_s')
WINDOW = 10   # steps at the end that count as the steady gait


def scenario_point(name: str, scenario, supervisor, cpg: Optional[CpgParams] = None,
                   walker: Optional[WalkerParams] = None,
                   sim: Optional[SimParams] = None) -> dict:
    """Walk one scenario under the supervisor, in one process, to its end.

    Args:
        name: the scenario's name (a label for the CSV).
        scenario: a gait_supervisor.scenarios.Scenario.
        supervisor: gait_supervisor SupervisorParams (config/supervisor.yaml).
        cpg, walker, sim: parameter sets (None: the built-in defaults).

    Returns:
        dict of OUTPUTS: the steady 'speed' m/s, 'step_frequency' Hz, 'step_length' m and
        the largest step-to-step 'speed_change' m/s of the last WINDOW steps (NaN when fewer
        were walked), the chased 'target_speed' m/s and 'target_frequency' Hz and whether
        they were 'clipped', and the drive at the end ('final_u_e', 'final_u_s', -).
    """
    from cpg_walker.loop.closed_loop import run, steady_metrics
    from gait_supervisor.supervisor import GaitSupervisor
    from gait_supervisor.targets import RegionClipper, Target
    result = run(None, record_every=0, cpg_params=cpg, walker_params=walker, sim=sim,
                 supervisor=GaitSupervisor(supervisor), scenario=scenario)
    m = steady_metrics(result, WINDOW)
    last = scenario.waypoints[-1]
    target, clipped = RegionClipper(supervisor.reachable_region.vertices).clip(
        Target(last.speed, last.step_frequency))
    drive = result.final.drive
    return {'fell': result.fell, 'reason': result.reason,
            'sim_time': float(result.final.walker.t), 'steps': m['steps'],
            'speed': m['speed'], 'step_frequency': m['step_frequency'],
            'step_length': m['step_length'], 'speed_change': m['speed_change'],
            'target_speed': float(target.speed), 'target_frequency': float(target.step_frequency),
            'clipped': bool(clipped), 'final_u_e': float(drive[0]), 'final_u_s': float(drive[1])}


def tasks(scenarios: Sequence, supervisor, cpg: Optional[CpgParams] = None,
          walker: Optional[WalkerParams] = None, sim: Optional[SimParams] = None) -> list:
    """One Task per Scenario, in the given order."""
    if not len(scenarios):
        raise SweepError('no scenarios')
    return [Task(FUNCTION, dict(name=s.name, scenario=s, supervisor=supervisor, cpg=cpg,
                                walker=walker, sim=sim)) for s in scenarios]


def figure(path, rows: Sequence[dict]) -> None:
    """Steady speed and step frequency of each scenario against the chased target."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rows = sorted((r for r in rows if isinstance(r.get('name'), str)), key=lambda r: r['name'])
    if not rows:
        return
    fig, axes = plt.subplots(1, 2, figsize=(12, 0.35 * len(rows) + 2), constrained_layout=True)
    y = range(len(rows))
    for ax, (field, target, unit) in zip(axes, (('speed', 'target_speed', 'm/s'),
                                               ('step_frequency', 'target_frequency', 'Hz'))):
        for k, r in zip(y, rows):
            value = r.get(field)
            if isinstance(value, float):
                ax.barh(k, value, color='tab:red' if r.get('fell') is True else 'tab:blue')
            if isinstance(r.get(target), float):
                ax.plot(r[target], k, 'k|', ms=14, mew=2)
        ax.set_yticks(list(y), [r['name'] for r in rows])
        ax.set(xlabel=f'{field.replace("_", " ")} ({unit}); | = chased target')
    fig.suptitle('scenarios in one process: steady gait of the last 10 steps (red: fell)')
    fig.savefig(path, dpi=90)
    plt.close(fig)
