"""Three walkers in one ROS graph (no namespace, /w1, /w2), each walker_sim + cpg_controller
in lockstep: each walks exactly the same steps, and every topic stays in its namespace."""

import pytest

from system_harness import node_argv, Observer, topic_names, wait_ended

SIM_TIME_S = 3.0
WALKER_TOPICS = {'clock', 'joint_states', 'odom', 'foot_contacts', 'left_foot/wrench',
                 'right_foot/wrench', 'gait_events', 'markers', 'diagnostics',
                 'joint_commands', 'cpg/state', 'cpg/drive'}
GLOBAL_TOPICS = {'/rosout', '/parameter_events'}


def params_file(tmp_path, key, seconds):
    """A walker_sim parameter file setting max_sim_time under the node key given."""
    path = tmp_path / f'walker_{key.strip("/").replace("/", "_") or "all"}.yaml'
    path.write_text(f'{key}:\n  ros__parameters:\n    max_sim_time: {seconds!r}\n')
    return path


@pytest.fixture
def three_walkers(start_process, ros_env, tmp_path):
    """The reference walker without namespace, and /w1, /w2 started from parameter files.

    Returns:
        (observers by namespace, walker_sim processes by namespace, topic names seen at
        1 s of sim time).
    """
    observers = {ns: Observer(ns, name='ns_observer') for ns in ('', '/w1', '/w2')}
    files = {'/w1': params_file(tmp_path, '/w1/walker_sim', SIM_TIME_S),
             '/w2': params_file(tmp_path, '/**', SIM_TIME_S)}
    sims = {'': start_process(node_argv('walker_sim', params=[('max_sim_time', SIM_TIME_S)]))}
    for ns, path in files.items():
        sims[ns] = start_process(node_argv('walker_sim', ns, params_file=path))
    # A walker repeats its start event until its controller answers: once each observer has
    # one, it misses none of that walker's heel strikes.
    for observer in observers.values():
        observer.wait_for(lambda o=observer: any(e[1] == 'start' for e in o.events), 120.0,
                          'the walker waiting for its controller')
    for ns in observers:
        extra = ['-r', '/clock:=clock'] if ns else []
        start_process(node_argv('cpg_controller', ns) + extra)
    try:
        # Graph discovery completes at its own pace on a loaded machine, and a walker leaves
        # the graph when it reaches max_sim_time: collect every name seen on the graph from
        # the start (bounded) until each walker's topics are among them (extra ones fail).
        expected = {f'{ns}/{topic}' for ns in observers for topic in WALKER_TOPICS}
        names = set()

        def all_seen():
            names.update(topic_names(observers['/w1']))
            return expected <= names
        observers['/w1'].wait_for(all_seen, 60.0, 'every walker topic on the graph')
        for observer in observers.values():
            observer.wait_for_sim_time(SIM_TIME_S, 120.0)
        wait_ended(sims.values())
        yield observers, sims, names
    finally:
        for observer in observers.values():
            observer.close()


@pytest.mark.slow
def test_namespaced_walkers_walk_the_same_steps_without_cross_talk(three_walkers):
    observers, sims, names = three_walkers
    reference = observers[''].strikes_until(SIM_TIME_S)
    assert len(reference) >= 3, reference
    assert [side for _, side in reference[:2]] == ['right', 'left']
    for ns in ('/w1', '/w2'):
        # Exactly the same stamps (integer ns) and sides: no message crossed namespaces.
        assert observers[ns].strikes_until(SIM_TIME_S) == reference, (
            ns, [(e[0], e[1]) for e in observers[ns].events if e[1] not in ('start', 'slip')],
            observers[ns].latest_diagnostics('walker_sim'))
    for ns, sim in sims.items():
        # max_sim_time came from -p, the fully qualified key or '/**': each one stopped.
        assert sim.popen.wait(timeout=10.0) == 0, sim.output()
        assert observers[ns].last_sim_ns == int(SIM_TIME_S * 1e9)
        diag = observers[ns].latest_diagnostics('walker_sim')
        assert diag['commands_rejected'] == '0' and diag['commands_stale'] == '0'
        assert diag['lockstep_timeouts'] == '0'
        assert not observers[ns].non_finite
    # Topics only under their namespace: each walker's full set, and nothing else.
    expected = {f'{ns}/{topic}' for ns in ('', '/w1', '/w2') for topic in WALKER_TOPICS}
    assert expected - names == set()
    assert names - expected - GLOBAL_TOPICS == set()
    # The namespaced controllers' diagnostics carry the sim time of their own walker's
    # states (they are timed by the stamps they answer).
    for ns in ('/w1', '/w2'):
        stamp = observers[ns].latest_diagnostics('cpg_controller').get('_stamp_ns', 0)
        assert 0 < stamp <= int(SIM_TIME_S * 1e9), ns
