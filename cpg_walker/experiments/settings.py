"""Where the experiments read and write, and the scenarios they run (cpg_walker.experiments)."""

from dataclasses import dataclass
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


@dataclass(frozen=True)
class Configuration:
    """The files one set of experiments runs with and where its results go.

    Attributes:
        name: '' for the package's config/, else the directory's name in config/ (what
            `cpg-walker run --configs` takes).
        cpg, walker, supervisor: the node configuration files.
        out: where the results (JSON per run, results.json, figures) are written.
        runs: where the DDS runs' directories are made.
        scenarios: the scenarios it runs (names in config/scenarios/).
        marker: the README block its table goes in (<!-- MARKER:begin --> ... :end).
    """

    name: str
    cpg: Path
    walker: Path
    supervisor: Path
    out: Path
    runs: Path
    scenarios: tuple
    marker: str

    def cpg_params(self):
        from cpg_controller.params import load_cpg_params
        return load_cpg_params(self.cpg)

    def walker_params(self):
        """(WalkerParams, SimParams) of the walker file."""
        from walker_sim.params import load_walker_config
        return load_walker_config(self.walker)


CONFIGURATIONS = {
    '': Configuration('', CPG_CONFIG, ROOT / 'config' / 'walker.yaml', SUPERVISOR_CONFIG, OUT,
                      RUNS, ALL, 'results'),
    # The push-off gaits (config/pushoff/): the paper's experiments only, the analogues
    # being scaled to the flat-foot gaits' region.
    'pushoff': Configuration('pushoff', ROOT / 'config' / 'pushoff' / 'cpg.yaml',
                             ROOT / 'config' / 'pushoff' / 'walker.yaml',
                             ROOT / 'config' / 'pushoff' / 'supervisor.yaml', OUT / 'pushoff',
                             RUNS / 'pushoff', PAPER_SCENARIOS, 'pushoff-results'),
}
