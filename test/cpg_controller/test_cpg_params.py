"""CPG parameters: the shipped YAML, and load-time errors naming file, key, value, range."""

import dataclasses
from pathlib import Path
import subprocess
import sys

import pytest

from cpg_controller.errors import CpgParamError
from cpg_controller.params import CpgParams, cpg_yaml, load_cpg_params, SECTIONS

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'cpg.yaml'


#: Every value the shipped file sets differently from the built-in defaults: the one-set
#: ankle drive gains (research/notes/speed_envelope.md) and set G (research/notes/gait_map.md).
SHIPPED_DEPARTURES = {
    ('ankle', 'drive_gain_stance'): 0.424,
    ('ankle', 'drive_gain_trailing'): -0.168,
    ('hip', 'rate_to_equilibrium'): 0.059984,
    ('hip', 'washout_gain'): 0.306925,
    ('knee', 'extension_rate_to_equilibrium'): 0.0168,
    ('ankle', 'rate_to_equilibrium'): 0.006346,
    ('ankle', 'touchdown_match_tau'): 0.033955,
    ('ankle', 'dorsiflexion_stiffness'): 49.19289,
    ('ankle', 'dorsiflexion_rate_stiffness'): 6.156251,
}


def test_shipped_yaml_departs_from_the_defaults_only_where_documented():
    shipped, defaults = load_cpg_params(CONFIG), CpgParams()
    departures = {}
    for group in dataclasses.fields(shipped):
        a, b = getattr(shipped, group.name), getattr(defaults, group.name)
        for f in dataclasses.fields(a):
            if getattr(a, f.name) != getattr(b, f.name):
                departures[(group.name, f.name)] = getattr(a, f.name)
    assert departures == SHIPPED_DEPARTURES


def test_every_field_has_unit_bounds_and_origin():
    for cls in SECTIONS.values():
        for f in dataclasses.fields(cls):
            assert {'unit', 'low', 'high', 'origin'} <= set(f.metadata), f.name
            assert f.metadata['low'] <= f.default <= f.metadata['high'], f.name
    text = CONFIG.read_text()
    for name, cls in SECTIONS.items():
        for f in dataclasses.fields(cls):
            line = next(ln for ln in text.splitlines() if ln.strip().startswith(f'{f.name}:'))
            assert '#' in line and f.metadata['unit'] in line.split('#', 1)[1], f.name


def write(tmp_path, text):
    path = tmp_path / 'cpg.yaml'
    path.write_text(text)
    return path


def test_out_of_range_value_names_file_key_value_and_range(tmp_path):
    path = write(tmp_path, 'hip:\n  stiffness: -5.0\n')
    with pytest.raises(CpgParamError) as err:
        load_cpg_params(path)
    message = str(err.value)
    for part in (str(path), 'hip.stiffness', '-5.0', 'N m/rad', '[0.0, 1000.0]'):
        assert part in message


@pytest.mark.parametrize('text, expected', [
    ('knee:\n  tau_rise: .nan\n', 'knee.tau_rise = nan'),
    ('ankle:\n  level_gain: "one"\n', "ankle.level_gain = 'one' is not a number"),
    ('hip:\n  stifness: 100.0\n', "unknown key(s) ['stifness']"),
    ('legs:\n  a: 1\n', "unknown section(s) ['legs']"),
    ('hip: [1, 2]\n', "section 'hip' must be a mapping"),
    ('- 1\n- 2\n', 'top level must be a mapping'),
    ('hip:\n  stiffness: 100\n  tau_rise: [0.1\n', 'cannot read'),
    ('drive:\n  u_e_min: 0.6\n', 'u_e_nominal = 0.5 is outside [u_e_min, u_e_max]'),
    ('knee:\n  equilibrium_min: 1.3\n', 'equilibrium_min = 1.3 must be below'),
    ('hip:\n  mutual_inhibition: 0.5\n', 'for the hips to oscillate'),
    ('timing:\n  max_step: 0.001\n', 'max_step = 0.001 s is below control_period'),
])
def test_bad_yaml_is_rejected_with_a_clear_message(tmp_path, text, expected):
    with pytest.raises(CpgParamError) as err:
        load_cpg_params(write(tmp_path, text))
    assert expected in str(err.value)
    assert str(tmp_path) in str(err.value)


def test_missing_file_and_empty_file(tmp_path):
    with pytest.raises(CpgParamError, match='cannot read'):
        load_cpg_params(tmp_path / 'missing.yaml')
    assert load_cpg_params(write(tmp_path, '')) == CpgParams()


def test_a_truncated_copy_of_the_shipped_file_loads_or_fails_cleanly(tmp_path):
    text = CONFIG.read_text()
    for cut in range(0, len(text), 97):
        path = write(tmp_path, text[:cut])
        try:
            params = load_cpg_params(path)
        except CpgParamError as err:
            assert str(path) in str(err)
        else:
            assert isinstance(params, CpgParams)


def test_with_values_validates_and_keeps_the_rest():
    p = CpgParams().with_values(hip={'stiffness': 150.0})
    assert p.hip.stiffness == 150.0 and p.knee == CpgParams().knee
    with pytest.raises(CpgParamError, match='hip.stiffness'):
        CpgParams().with_values(hip={'stiffness': 5000.0})
    with pytest.raises(CpgParamError, match='unknown section'):
        CpgParams().with_values(spine={'x': 1.0})


def test_a_written_yaml_reads_back_as_the_same_parameters(tmp_path):
    """cpg_yaml writes every key; values that differ from the built-in defaults say so."""
    searched = load_cpg_params(CONFIG).with_values(hip={'stiffness': 182.28248518641084},
                                                   drive={'u_e_nominal': 0.475})
    path = tmp_path / 'cpg.yaml'
    path.write_text(cpg_yaml(searched, 'a searched set\nsecond line'))
    assert load_cpg_params(path) == searched
    text = path.read_text()
    assert text.startswith('# a searched set\n# second line\n')
    line = next(t for t in text.splitlines() if t.strip().startswith('stiffness: 182.28'))
    assert f'built-in {CpgParams().hip.stiffness!r}' in line and 'N m/rad' in line
    count = sum(len(dataclasses.fields(getattr(CpgParams(), name))) for name in SECTIONS)
    assert sum(1 for t in text.splitlines() if t.startswith('  ')) == count
    path.write_text(cpg_yaml(CpgParams()))
    assert load_cpg_params(path) == CpgParams() and 'built-in' not in path.read_text()


def test_the_core_imports_without_rclpy():
    code = ('import sys\n'
            'import cpg_controller.network, cpg_controller.kinematics, cpg_controller.standin\n'
            'import cpg_controller.params\n'
            'assert "rclpy" not in sys.modules, "rclpy imported"\n')
    root = str(Path(__file__).resolve().parents[2])
    result = subprocess.run([sys.executable, '-c', code], cwd=root, capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 0, result.stderr
