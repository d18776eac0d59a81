"""When `cpg-walker run` gives up or cuts a run short: slow starts, stalls, the wall limit."""

import time

from cpg_walker.bringup import settings as cfg
from cpg_walker.ros.run_monitor import Progress
from cpg_walker.bringup.run import _check, Limits

NAMES = ('bag_recorder', 'gait_supervisor', 'scenario_player', 'walker_sim', 'cpg_controller')


class Running:
    """A NodeProcess stand-in that is still running."""

    def __init__(self, name):
        self.name = name

    def running(self):
        return True


class NoSignal:
    received = None


def check(progress, started_ago_s, limits=Limits(40.0), visible=NAMES):
    processes = [Running(name) for name in NAMES]
    return _check(processes, progress, time.monotonic() - started_ago_s, limits, NoSignal(),
                  lambda: set(visible))


def waiting_walker(seconds_ago):
    """walker_sim repeating its initial state (sim time 0) since seconds_ago."""
    return Progress(sim_time=0.0, clock_wall=time.monotonic() - seconds_ago)


def test_a_slow_controller_start_is_not_a_stall():
    # The walker has waited at t = 0 for longer than the stall timeout, for a controller
    # still compiling its kernels: not an error until the start timeout.
    progress = waiting_walker(cfg.STALL_TIMEOUT_S * 3)
    assert check(progress, cfg.STALL_TIMEOUT_S * 3, visible=NAMES[:-1]) is None


def test_a_walk_that_never_starts_names_the_node_that_is_not_up():
    progress = waiting_walker(cfg.START_TIMEOUT_S + 1)
    outcome = check(progress, cfg.START_TIMEOUT_S + 1, visible=NAMES[:-1])
    assert outcome.error and 'cpg_controller' in outcome.error
    assert 'walker_sim' not in outcome.error.split(':')[-1]


def test_every_node_up_but_no_command_says_so():
    outcome = check(waiting_walker(cfg.START_TIMEOUT_S + 1), cfg.START_TIMEOUT_S + 1)
    assert 'no command from cpg_controller' in outcome.error


def test_no_odom_at_all_names_walker_sim():
    outcome = check(Progress(), cfg.START_TIMEOUT_S + 1)
    assert 'no odom from walker_sim' in outcome.error


def test_a_stall_after_the_first_step_fails_the_run():
    now = time.monotonic()
    progress = Progress(sim_time=3.2, clock_wall=now - cfg.STALL_TIMEOUT_S - 1,
                        walking_wall=now - 30.0)
    outcome = check(progress, 60.0)
    assert outcome.error.startswith('sim time has stayed at 3.200 s')


def test_the_wall_limit_counts_from_the_first_step_and_is_reported_as_cut_short():
    now = time.monotonic()
    progress = Progress(sim_time=12.0, clock_wall=now, walking_wall=now - 20.0)
    assert check(progress, 200.0, Limits(40.0, wall_limit=25.0)) is None
    outcome = check(progress, 200.0, Limits(40.0, wall_limit=15.0))
    assert outcome.cut_short and not outcome.error
    assert '12.000 s of 40 s sim time' in outcome.reason
    assert check(progress, 1e5, Limits(40.0)) is None   # no limit by default
