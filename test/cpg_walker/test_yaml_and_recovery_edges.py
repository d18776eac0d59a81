"""Small edges: YAML files that are not UTF-8 or hold YAML 1.2 numbers, and bag-recover on a
storage file with nothing in it."""

import sys

import pytest

from cpg_walker import cli
from cpg_walker.common.yaml_config import ConfigFileError, read_yaml
from cpg_walker.bags.recovery import recover
from cpg_walker.common.errors import EmptyBagError
from cpg_controller.errors import CpgParamError
from cpg_controller.params import load_cpg_params
from gait_supervisor.config import load_supervisor_params
from gait_supervisor.errors import ConfigError, ScenarioError
from gait_supervisor.scenarios import load_scenario
from walker_sim.errors import ParameterError
from walker_sim.params import load_walker_config

LATIN1 = 'end_time: 10.0\n# vitesse \xe9lev\xe9e\ntimeline:\n  - {time: 0.0, speed: 0.5}\n'


def test_numbers_with_an_exponent_are_numbers(tmp_path):
    path = tmp_path / 'n.yaml'
    path.write_text('a: 1.0e9\nb: 1e9\nc: -2E-3\nd: 1.0e+9\ne: 5\nf: 1e\ng: e9\nh: .inf\n')
    assert read_yaml(path) == {'a': 1e9, 'b': 1e9, 'c': -2e-3, 'd': 1e9, 'e': 5, 'f': '1e',
                               'g': 'e9', 'h': float('inf')}
    assert isinstance(read_yaml(path)['e'], int)


def test_a_scenario_speed_of_1e9_is_refused_for_its_range_not_as_text(tmp_path):
    path = tmp_path / 's.yaml'
    path.write_text('end_time: 10.0\ntimeline:\n  - {time: 0.0, speed: 1.0e9, '
                    'step_frequency: 1.0}\n')
    with pytest.raises(ScenarioError, match=r'timeline\[0\]\.speed = 1000000000\.0 is outside '
                                            r'the allowed range \[0\.0, 3\.0\] m/s'):
        load_scenario(path)


@pytest.mark.parametrize('load, error', [
    (load_scenario, ScenarioError), (load_supervisor_params, ConfigError),
    (load_cpg_params, CpgParamError), (load_walker_config, ParameterError),
])
def test_a_file_that_is_not_utf8_is_refused_with_its_name_and_line(tmp_path, load, error):
    path = tmp_path / 'latin1.yaml'
    path.write_bytes(LATIN1.encode('latin-1'))
    with pytest.raises(error, match=rf'{path}: not UTF-8 text \(byte 0xe9 on line 2\); save '
                                    'it as UTF-8'):
        load(path)
    with pytest.raises(ConfigFileError, match='cannot read'):
        read_yaml(tmp_path / 'missing.yaml')


def test_a_scenario_file_that_is_not_utf8_stops_the_player_with_one_line(start_process,
                                                                         tmp_path):
    path = tmp_path / 'latin1.yaml'
    path.write_bytes(LATIN1.encode('latin-1'))
    process = start_process([sys.executable, '-m', 'cpg_walker.nodes.scenario_player_node',
                             '--ros-args', '-p', f'scenario:={path}'])
    assert process.popen.wait(timeout=60) == 1
    output = process.output()
    assert 'not UTF-8 text' in output and 'Traceback' not in output, output


@pytest.mark.parametrize('suffix', ['.mcap', '.db3'])
def test_bag_recover_of_an_empty_storage_file_is_an_error_as_in_analyze(tmp_path, capsys,
                                                                        suffix):
    bag = tmp_path / 'bag'
    bag.mkdir()
    (bag / f'bag_0{suffix}').write_bytes(b'')
    with pytest.raises(EmptyBagError, match='holds no messages: nothing to recover'):
        recover(bag)
    assert not (tmp_path / 'bag_recovered').exists()
    assert cli.main(['bag-recover', str(bag)]) == 1
    assert 'holds no messages' in capsys.readouterr().err
    assert cli.main(['analyze', str(bag), '-o', str(tmp_path / 'out')]) == 1
    assert 'holds no messages' in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ['bag']
