"""Every node refuses every bad parameter at start: exit 1 and one line naming the parameter,
the value and what is allowed (cpg_walker.common.parameters, one check for all nodes)."""

import math
import sys

import pytest

from cpg_walker.common.parameters import check_all, NodeParameterError, Param
from system_harness import MODULES

#: (node, parameter, value as given on the command line, what the message must say it allows)
BAD = [
    ('walker_sim', 'real_time_factor', '0.0', 'a number >= 0.01 and <= 100.0'),
    ('walker_sim', 'lockstep_timeout', '-1.0', 'a number >= 0.001 and <= 3600.0 s'),
    ('walker_sim', 'max_sim_time', '.nan', 'a number >= 0.0 s'),
    ('walker_sim', 'mode', 'fast', "one of 'lockstep', 'free'"),
    ('walker_sim', 'free_start_lockstep', 'abc', 'a number >= 0.0 and <= 60.0 s'),
    ('cpg_controller', 'stale_timeout', '-1.0', 'a number > 0.0 and <= 3600.0 s'),
    ('cpg_controller', 'stale_timeout', '.nan', 'a number > 0.0 and <= 3600.0 s'),
    ('cpg_controller', 'start_timeout', '-5', 'a number > 0.0 and <= 3600.0 s'),
    ('cpg_controller', 'start_timeout', '.inf', 'a number > 0.0 and <= 3600.0 s'),
    ('cpg_controller', 'stale_timeout', 'abc', 'a number > 0.0 and <= 3600.0 s'),
    ('cpg_controller', 'drive_wait', '11.0', 'a number >= 0.0 and <= 10.0 s'),
    ('cpg_controller', 'wait_for_drive', '1', 'true or false'),
    ('gait_supervisor', 'config', '5', 'a string'),
    ('scenario_player', 'tick_period', '0.0', 'a number >= 0.0001 and <= 1.0 s'),
    ('scenario_player', 'on_end', 'never', "one of 'idle', 'exit'"),
    ('scenario_player', 'republish_period', '-1.0', 'a number > 0.0 and <= 3600.0 s'),
    ('bag_recorder', 'queue_depth', '-5', 'an integer >= 1 and <= 1000000'),
    ('bag_recorder', 'queue_depth', 'abc', 'an integer >= 1 and <= 1000000'),
    ('bag_recorder', 'queue_depth', '2.5', 'an integer >= 1 and <= 1000000'),
    ('bag_recorder', 'topics', "['']", 'a list of non-empty strings'),
    ('bag_recorder', 'storage', 'zip', "one of 'mcap', 'sqlite3'"),
    ('bag_replay', 'queue_depth', '-1', 'an integer >= 1 and <= 1000000'),
    ('bag_replay', 'start_delay', '.nan', 'a number >= 0.0 and <= 3600.0 s'),
    ('bag_replay', 'rate', '.nan', 'a number >= -1000000.0 and <= 1000000.0'),
    ('bag_replay', 'bag', "''", 'a non-empty string'),
]


@pytest.mark.slow
@pytest.mark.parametrize('node, name, value, allowed', BAD,
                         ids=[f'{n}-{p}={v}' for n, p, v, _ in BAD])
def test_a_bad_parameter_stops_the_node_with_one_line_naming_it(start_process, tmp_path,
                                                                node, name, value, allowed):
    argv = [sys.executable, '-m', MODULES[node], '--ros-args', '-p', f'{name}:={value}']
    if node == 'bag_replay' and name != 'bag':
        argv += ['-p', f'bag:={tmp_path / "no_bag"}']   # checked after the parameters
    if node == 'bag_recorder':
        argv += ['-p', f'output:={tmp_path / "bag"}'] if name != 'output' else []
    process = start_process(argv)
    code = process.popen.wait(timeout=120)
    output = process.output()
    assert code == 1, output
    lines = [line for line in output.splitlines() if f'parameter {name} = ' in line]
    assert len(lines) == 1, output
    assert f'is not allowed: it must be {allowed}' in lines[0], lines[0]
    assert 'Traceback' not in output, output
    assert not (tmp_path / 'bag').exists()   # the recorder wrote nothing


def test_param_checks_kinds_ranges_and_choices():
    rate = Param('rate', 1.0, 'x', above=0.0, high=10.0, unit='s')
    assert rate.check(2) == 2.0 and isinstance(rate.check(2), float)
    for bad in (0.0, -1, 10.5, math.nan, math.inf, 'abc', True, None):
        with pytest.raises(NodeParameterError, match=r'parameter rate = .* is not allowed: '
                                                     r'it must be a number > 0.0 and <= 10.0 s'):
            rate.check(bad)
    depth = Param('depth', 5, 'x', kind='int', low=1)
    assert depth.check(3) == 3
    for bad in (0, 2.0, '3', False):
        with pytest.raises(NodeParameterError, match='an integer >= 1'):
            depth.check(bad)
    limit = Param('limit', math.inf, 'x', low=0.0, inf_ok=True)
    assert limit.check(math.inf) == math.inf and limit.allowed() == 'a number >= 0.0 or .inf'
    mode = Param('mode', 'a', 'x', kind='str', choices=('a', 'b'))
    with pytest.raises(NodeParameterError, match="parameter mode = 'c' .* one of 'a', 'b'"):
        mode.check('c')
    topics = Param('topics', ['x'], 'x', kind='str_list', nonempty=True)
    assert topics.check(('a', 'b')) == ['a', 'b']
    for bad in ([''], ['a', ''], 'a', [1]):
        with pytest.raises(NodeParameterError, match='a list of non-empty strings'):
            topics.check(bad)
    flag = Param('flag', False, 'x', kind='bool')
    with pytest.raises(NodeParameterError, match='true or false'):
        flag.check(1)
    assert check_all((rate, flag), {'rate': 3, 'flag': True}) == {'rate': 3.0, 'flag': True}
    with pytest.raises(ValueError, match='kind'):
        Param('x', 0, 'x', kind='complex')
