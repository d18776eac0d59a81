"""Where the experiments read and write, and the scenarios they run (cpg_walker.experiments)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]   # the checkout

CPG_CONFIG = ROOT / 'config' / 'cpg.yaml'
SUPERVISOR_CONFIG = ROOT / 'config' / 'supervisor.yaml'
SCENARIOS = ROOT / 'config' / 'scenarios'
OUT = ROOT / 'data' / 'experiments'
RUNS = ROOT / 'runs' / 'experiments'
PAPER_SCENARIOS = ('steady_0.46', 'steady_0.83', 'steady_1.15', 'transition_method1',
                   'transition_method2', 'transition_method3')
ANALOGUES = ('steady_slow', 'steady_medium', 'steady_fast', 'transition_analogue_method1',
             'transition_analogue_method2', 'transition_analogue_method3')
ALL = PAPER_SCENARIOS + ANALOGUES


def cpg_params():
    """The CPG parameters the nodes use (config/cpg.yaml)."""
    from cpg_controller.params import load_cpg_params
    return load_cpg_params(CPG_CONFIG)
