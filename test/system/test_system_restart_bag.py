"""A walker restarted while bag_recorder records: the bag holds two walks, which the analysis
separates and analyses each on its own (before, the two interleaved by sim time and gave
steps of microseconds)."""

import json

import numpy as np
import pytest

from cpg_walker.analysis.loading import load_run, load_walks
from cpg_walker.analysis.metrics import step_table
from cpg_walker.analysis.report import analyze
from system_harness import node_argv, Observer

#: Sim s of each walk: heel strikes near 0.85, 1.69, 2.53, 3.37 and 4.21 s.
WALK_S = 4.3
#: The walker's topics the recorder must be matched with before its controller starts it
#: (discovery matched them up to 2.5 sim s late in one run, and the bag lost two steps).
WALKER_TOPICS = ('/gait_events', '/joint_states', '/odom', '/foot_contacts')


@pytest.mark.slow
def test_a_bag_across_a_walker_restart_is_split_into_its_two_walks(start_process, tmp_path):
    observer = Observer()
    bag = tmp_path / 'bag'
    try:
        recorder = start_process(node_argv('bag_recorder', params=[('output', bag)]))
        recorder.wait_for_output('recording', 60.0)
        for walk in range(2):
            observer.wait_for_recorder_writers(WALKER_TOPICS[:1], False, 30.0)   # none left
            walker = start_process(node_argv('walker_sim', params=[('max_sim_time', WALK_S)]))
            observer.wait_for(lambda n=walk: sum(e[1] == 'start' for e in observer.events) > n,
                              120.0, 'the walker waiting for its controller')
            observer.wait_for_recorder_writers(WALKER_TOPICS, True, 60.0)
            # A controller of its own for each walk: one that outlives its walker joins the
            # next walk from its old state or by resynchronising, and walks it differently
            # (sometimes too short to analyse) depending on the machine's load.
            controller = start_process(node_argv('cpg_controller',
                                                 params=[('wait_for_drive', 'false')]))
            assert walker.popen.wait(timeout=120) == 0, walker.output()
            assert controller.stop() == 0, controller.output()
        assert recorder.stop() == 0, recorder.output()
    finally:
        observer.close()
    whole = load_run(bag)
    # The walks interleave by stamp (not only the initial state, which walker_sim repeats
    # while it waits for its controller).
    assert np.count_nonzero(np.diff(whole.joint_t[whole.joint_t > 0.1]) == 0) > 100
    walks = load_walks(bag)
    assert len(walks.runs) == 2 and 'restarted' in walks.how
    for run in walks.runs:
        moving = run.joint_t[run.joint_t > 0.0]   # after the repeated initial state
        assert np.all(np.diff(moving) > 0) and run.joint_t[-1] == pytest.approx(WALK_S)
        steps = step_table(run)
        strikes = [(round(e.time_s, 4), e.foot) for e in run.events if e.kind == 'heel_strike']
        assert len(steps['step']) >= 4, (run.walk, strikes)   # all five strikes recorded
        assert np.all((steps['period_s'] > 0.6) & (steps['period_s'] < 1.2)), steps['period_s']
    out = analyze(bag, tmp_path / 'analysis')
    assert 'This bag holds 2 walks' in (out / 'report.md').read_text()
    for k in (1, 2):
        summary = json.loads((out / f'walk_{k}' / 'summary.json').read_text())
        assert summary['implausible_steps_left_out'] == 0
        assert 0.3 < summary['summary']['speed_m_s']['mean'] < 0.8
