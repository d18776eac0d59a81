"""cpg-walker run: the node command lines, the environment, and whole runs as processes."""

import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time

from conftest import is_alive
import pytest
from rosbags.highlevel import AnyReader

from cpg_walker.bringup import launcher as bringup
from cpg_walker.bags.io import open_for_reading
from cpg_walker.bringup.processes import child_environment, NodeProcess, stop_all
from cpg_walker.cli import build_parser

NODES = ('bag_recorder', 'gait_supervisor', 'scenario_player', 'walker_sim', 'cpg_controller')
RUN_TIMEOUT_S = 150.0   # the command is meant to finish within 120 s


# Command lines and environment -------------------------------------------------------------

def test_node_command_lines_pass_sim_time_and_doubles_with_a_decimal_point(tmp_path):
    specs = bringup.node_specs(Path('/x/s.yaml'), 5.0, tmp_path / 'bag', 'reset')
    assert [s.name for s in specs] == list(NODES)
    argv = {s.name: bringup.command_line(s, tmp_path) for s in specs}
    sim = argv['walker_sim']
    assert 'use_sim_time:=true' not in sim
    assert sim[sim.index('--ros-args') + 1:] == [
        '-p', 'max_sim_time:=6.0', '-p', 'on_fall:=reset']
    # The controller is timed by the stamps of the states it answers: no /clock.
    assert 'use_sim_time:=true' not in argv['cpg_controller']
    for name in ('bag_recorder', 'gait_supervisor', 'scenario_player'):
        assert argv[name][argv[name].index('--ros-args') + 1:][:2] == ['-p',
                                                                       'use_sim_time:=true']
    assert f'output:={tmp_path / "bag"}' in argv['bag_recorder']
    assert 'scenario:=/x/s.yaml' in argv['scenario_player']


def test_a_configuration_directory_replaces_the_packages_files_node_by_node(tmp_path):
    """--configs pushoff: the package's push-off walker, CPG and supervisor files go to
    walker_sim, cpg_controller and gait_supervisor; a directory with only some of the files
    leaves the others to the package's config/."""
    found = bringup.config_directory('pushoff')
    assert set(found) == {'walker.yaml', 'cpg.yaml', 'supervisor.yaml'}
    specs = bringup.node_specs(Path('/x/s.yaml'), 5.0, tmp_path / 'bag', 'stop', found)
    argv = {s.name: bringup.command_line(s, tmp_path) for s in specs}
    assert f"params_file:={found['walker.yaml']}" in argv['walker_sim']
    assert f"config:={found['cpg.yaml']}" in argv['cpg_controller']
    assert f"config:={found['supervisor.yaml']}" in argv['gait_supervisor']
    (tmp_path / 'some').mkdir()
    (tmp_path / 'some' / 'cpg.yaml').write_text(found['cpg.yaml'].read_text())
    some = bringup.config_directory(str(tmp_path / 'some'))
    assert set(some) == {'cpg.yaml'}
    argv = {s.name: bringup.command_line(s, tmp_path)
            for s in bringup.node_specs(Path('/x/s.yaml'), 5.0, tmp_path / 'bag', 'stop', some)}
    assert f"config:={some['cpg.yaml']}" in argv['cpg_controller']
    assert not any(a.startswith('config:=') for a in argv['gait_supervisor'])
    assert not any(a.startswith('params_file:=') for a in argv['walker_sim'])
    default = {s.name: bringup.command_line(s, tmp_path)
               for s in bringup.node_specs(Path('/x/s.yaml'), 5.0, tmp_path / 'bag')}
    assert not any(a.startswith('params_file:=') for a in default['walker_sim'])
    assert any(a.startswith('config:=') and a.endswith('config/cpg.yaml')
               for a in default['cpg_controller'])


def test_a_bad_configuration_directory_is_refused_before_any_node_starts(tmp_path):
    with pytest.raises(bringup.BringupError, match='no such directory'):
        bringup.config_directory(str(tmp_path / 'absent'))
    with pytest.raises(bringup.BringupError, match='holds none of'):
        bringup.config_directory(str(tmp_path))
    (tmp_path / 'cpg.yaml').write_text('hip:\n  stiffness: -3.0\n')
    with pytest.raises(bringup.BringupError, match=r'cpg\.yaml.*hip\.stiffness'):
        bringup.config_directory(str(tmp_path))
    (tmp_path / 'cpg.yaml').write_text('hip:\n  stiffness: 150.0\n')
    (tmp_path / 'walker.yaml').write_text('walker:\n  friction_coefficient: nan\n')
    with pytest.raises(bringup.BringupError, match='friction_coefficient'):
        bringup.config_directory(str(tmp_path))


def test_command_line_prefers_the_console_script_of_the_interpreters_bin(tmp_path):
    spec = bringup.NodeSpec('walker_sim', 'cpg_walker.nodes.walker_sim_node', sim_time=False)
    fallback = bringup.command_line(spec, tmp_path)
    assert fallback[:2] == [sys.executable, '-c']
    assert 'from cpg_walker.nodes.walker_sim_node import main' in fallback[2]
    script = tmp_path / 'walker_sim'
    script.write_text('#!/bin/sh\n')
    script.chmod(0o755)
    assert bringup.command_line(spec, tmp_path) == [str(script), '--ros-args']


def test_environment_keeps_the_users_domain_and_drops_the_bootstrap_variables(tmp_path):
    user = {'ROS_DOMAIN_ID': '42', 'HOME': '/home/x', 'LD_LIBRARY_PATH': '/other/venv',
            '_ROS_WHEELS_BOOTSTRAP_COMPLETE': '1', 'PATH': '/bin'}
    extra = bringup.ros_environment(user, 1234, tmp_path)
    assert 'ROS_DOMAIN_ID' not in extra
    assert extra['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert 'ROS_LOG_DIR' not in extra
    env = child_environment(user, extra)
    assert env['ROS_DOMAIN_ID'] == '42' and env['PATH'] == '/bin'
    assert 'LD_LIBRARY_PATH' not in env and '_ROS_WHEELS_BOOTSTRAP_COMPLETE' not in env


def test_environment_chooses_the_domain_from_the_pid_and_a_log_directory(tmp_path):
    extra = bringup.ros_environment({'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'}, 1234,
                                    tmp_path)
    assert extra['ROS_DOMAIN_ID'] == '35'
    assert 'ROS_AUTOMATIC_DISCOVERY_RANGE' not in extra
    assert extra['ROS_LOG_DIR'] == str(tmp_path)


def test_run_directories_are_never_reused(tmp_path):
    first = bringup.new_run_directory(tmp_path / 'runs', 'demo')
    second = bringup.new_run_directory(tmp_path / 'runs', 'demo')
    assert first != second and first.is_dir() and second.is_dir()
    assert re.fullmatch(r'\d{8}_\d{6}_demo(_\d+)?', first.name)


def test_a_bad_scenario_is_named_in_the_error(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: 9.0, '
                   'step_frequency: 1.0}\n')
    with pytest.raises(bringup.BringupError, match=r'bad\.yaml.*timeline\[0\]\.speed'):
        bringup.load_scenario(str(bad))
    with pytest.raises(bringup.BringupError, match='not found'):
        bringup.load_scenario('no_such_scenario')


@pytest.mark.parametrize('value', ['nan', '-1', '0', 'inf', 'five'])
def test_duration_must_be_a_positive_number(value, capsys):
    with pytest.raises(SystemExit) as exit_info:
        build_parser().parse_args(['run', '--duration', value])
    assert exit_info.value.code == 2
    assert '--duration' in capsys.readouterr().err


def test_stop_all_interrupts_the_recorder_last_and_kills_what_ignores_sigint(tmp_path):
    stamp = tmp_path / 'interrupted_at'
    # Each shell says 'ready' once its trap is installed.
    stubborn = NodeProcess('stubborn', ['/bin/sh', '-c', 'trap "" INT; echo ready; sleep 30'],
                           tmp_path / 'stubborn.log')
    polite = NodeProcess('polite', ['/bin/sh', '-c', 'echo ready; sleep 30'],
                         tmp_path / 'polite.log')
    recorder = NodeProcess('bag_recorder', ['/bin/sh', '-c', f'trap "date +%s.%N > {stamp}; '
                                            f'exit 3" INT; echo ready; '
                                            f'while :; do sleep 0.02; done'],
                           tmp_path / 'recorder.log')
    processes = [stubborn, polite, recorder]
    for process in processes:
        process.start(dict(os.environ))
    deadline = time.monotonic() + 30.0
    while not all(p.log_path.is_file() and 'ready' in p.log_path.read_text()
                  for p in processes):
        assert time.monotonic() < deadline, 'the shells did not start'
        time.sleep(0.01)
    begin = time.time()
    codes, killed = stop_all(processes, timeout_s=0.5, last=('bag_recorder',))
    assert killed == ['stubborn']
    assert codes == {'stubborn': -signal.SIGKILL, 'polite': -signal.SIGINT, 'bag_recorder': 3}
    # The recorder is interrupted only once the first stage has ended (here: timed out).
    assert float(stamp.read_text()) - begin >= 0.45
    assert not any(is_alive(p.pid) for p in processes)


# Whole runs ---------------------------------------------------------------------------------

def start_run(ros_env, out, *args):
    """Start cpg-walker run in a session of its own; returns (Popen, log path)."""
    log = out / 'run.log'
    argv = [sys.executable, '-m', 'cpg_walker.cli', 'run', '--output-dir', str(out), *args]
    with open(log, 'wb') as sink:
        popen = subprocess.Popen(argv, env=ros_env, stdin=subprocess.DEVNULL, stdout=sink,
                                 stderr=subprocess.STDOUT, start_new_session=True)
    return popen, log


@pytest.fixture
def run_command(ros_env, tmp_path):
    """Start runs; any still going at teardown have their process group killed."""
    started = []

    def start(*args):
        popen, log = start_run(ros_env, tmp_path, *args)
        started.append(popen)
        return popen, log

    yield start
    for popen in started:
        if popen.poll() is None:
            os.killpg(popen.pid, signal.SIGKILL)
            popen.wait()


def finish(popen, log):
    """Wait for the run; returns its output."""
    try:
        popen.wait(timeout=RUN_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        pytest.fail(f'cpg-walker run took more than {RUN_TIMEOUT_S} s:\n{log.read_text()}')
    return log.read_text()


def node_pids(output):
    """Pid of each started node, from the 'started NAME (pid N)' lines."""
    return {m[1]: int(m[2]) for m in re.finditer(r'started (\w+) \(pid (\d+)\)', output)}


def bag_spans(out, tmp_path):
    """(first s, last s, count) of clock values and joint_states stamps in the run's bag."""
    bags = list(out.glob('*_transition_method2/bag'))
    assert len(bags) == 1, list(out.iterdir())
    readable = open_for_reading(bags[0], tmp_path, lambda _: None)
    spans = {}
    with AnyReader([readable]) as reader:
        for topic in ('/clock', '/joint_states'):
            conns = [c for c in reader.connections if c.topic == topic]
            times = []
            for conn, stamp, raw in reader.messages(connections=conns):
                if topic == '/clock':
                    clock = reader.deserialize(raw, conn.msgtype).clock
                    stamp = clock.sec * 1_000_000_000 + clock.nanosec
                times.append(stamp * 1e-9)
            spans[topic] = (min(times), max(times), len(times)) if times else (0.0, 0.0, 0)
    return spans


def assert_no_node_left(output):
    pids = node_pids(output)
    assert sorted(pids) == sorted(NODES), output
    left = [name for name, pid in pids.items() if is_alive(pid)]
    assert not left, f'still running after cpg-walker run ended: {left}'


@pytest.mark.slow
def test_run_with_resets_records_five_seconds_of_sim_time_and_stops_every_node(
        run_command, tmp_path):
    popen, log = run_command('--duration', '5', '--on-fall', 'reset')
    output = finish(popen, log)
    assert popen.returncode == 0, output
    assert 'run ended: 5 s of sim time done' in output
    assert_no_node_left(output)
    spans = bag_spans(tmp_path, tmp_path)
    for topic, (first, last, count) in spans.items():
        assert first <= 0.01 and last - first >= 4.0, (topic, first, last)
        # Lockstep publishes every 2 ms control period once; the recorder is reliable.
        assert count >= 0.95 * (last - first) / 0.002, (topic, count)
    assert re.search(r'summary: \d+ steps, distance -?\d+\.\d+ m, mean speed', output)
    assert re.search(r'bag: \S+/bag$', output, re.MULTILINE)


@pytest.mark.slow
def test_default_run_ends_after_a_fall_or_at_the_duration_and_stops_every_node(
        run_command, tmp_path):
    popen, log = run_command('--duration', '5')
    output = finish(popen, log)
    assert popen.returncode == 0, output
    assert_no_node_left(output)
    first, last, _ = bag_spans(tmp_path, tmp_path)['/clock']
    fell = re.search(r'the walker fell at t=(\d+\.\d+) s after (\d+) steps .*; analysis: ',
                     output)
    if fell:
        # walker_sim stops stepping at the fall; the run ends soon after.
        assert abs(last - float(fell[1])) < 0.01, (last, fell[0])
        assert re.search(rf'summary: {fell[2]} steps, .* fell (\d+ times, first )?at t = '
                         rf'{fell[1]} s', output)
    else:
        assert last - first >= 4.0, (first, last)
        assert 'report: ' in output


@pytest.mark.slow
def test_sigint_stops_every_node_and_keeps_a_readable_bag(run_command, tmp_path):
    popen, log = run_command('--duration', '60', '--on-fall', 'reset')
    deadline = time.monotonic() + 60.0
    while not re.search(r't = +[2-9]\.\d+ s sim', log.read_text()):
        assert popen.poll() is None and time.monotonic() < deadline, log.read_text()
        time.sleep(0.1)
    popen.send_signal(signal.SIGINT)
    output = finish(popen, log)
    assert popen.returncode == 130, output
    assert 'run ended: interrupted by signal 2' in output
    assert_no_node_left(output)
    first, last, count = bag_spans(tmp_path, tmp_path)['/clock']
    # The progress line lags sim time by up to a second of wall time, and the recorder
    # lags the walker a little: ask for less than the 2 s seen.
    # The last messages in flight when the recorder stops may be lost (at most ~0.5 s).
    assert last >= 1.5 and count >= 0.9 * (last - first) / 0.002, (first, last, count)


def test_a_recording_cut_by_a_full_disk_stops_the_run_and_says_where(tmp_path):
    from cpg_walker.ros.run_monitor import Progress
    from cpg_walker.bringup.run import _check, _Signals, Limits
    line = ("recording cut at 3.250 s sim time after 4100 messages: cannot write to "
            "'/runs/r/bag': No space left on device; what reached the disk is in /runs/r/bag "
            "(rebuild it with `cpg-walker bag-recover /runs/r/bag`)")
    said = tmp_path / 'said.txt'
    said.write_text(f'[ERROR] [1.0] [bag_recorder]: {line}\n')
    recorder = NodeProcess('bag_recorder', ['/bin/sh', '-c', f'cat {said}; exit 1'],
                           tmp_path / 'recorder.log')
    walker = NodeProcess('walker_sim', ['/bin/sh', '-c', 'sleep 30'], tmp_path / 'walker.log')
    try:
        for process in (walker, recorder):
            process.start(dict(os.environ))
        recorder.popen.wait(timeout=10)
        with _Signals() as signals:
            outcome = _check([walker, recorder], Progress(), time.monotonic(),
                             Limits(duration=60.0, wall_limit=60.0), signals, set)
    finally:
        stop_all([walker, recorder], timeout_s=1.0, last=())
    assert outcome.reason == 'the recording was cut'
    assert outcome.error == f'the recording was cut (the walk was stopped): {line}'
