"""cpg_walker.common.share: the package's data from the source tree, the ament index or
the prefix."""

import importlib.util
from pathlib import Path
import shutil

import pytest

import cpg_walker.common.share as share

REPO = Path(__file__).resolve().parents[2]


def installed_copy(prefix):
    """Load share.py as if pip had installed it under prefix; returns the module."""
    package = prefix / 'lib' / 'python3.11' / 'site-packages' / 'cpg_walker' / 'common'
    package.mkdir(parents=True)
    path = package / 'share.py'
    shutil.copy(REPO / 'cpg_walker' / 'common' / 'share.py', path)
    spec = importlib.util.spec_from_file_location('installed_share', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def lay_out_share(prefix, text):
    """A share/cpg_walker with config/walker.yaml holding text, and the ament marker."""
    config = prefix / 'share' / 'cpg_walker' / 'config'
    config.mkdir(parents=True)
    (config / 'walker.yaml').write_text(text)
    marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
    marker.mkdir(parents=True)
    (marker / 'cpg_walker').write_text('')


def test_the_source_tree_comes_first_when_run_from_it():
    assert share.share_directories()[0] == REPO
    assert share.data_file('config', 'cpg.yaml') == REPO / 'config' / 'cpg.yaml'


def test_an_install_finds_its_own_prefix_without_any_environment(tmp_path, monkeypatch):
    monkeypatch.delenv('AMENT_PREFIX_PATH', raising=False)
    prefix = tmp_path / 'venv'
    module = installed_copy(prefix)
    lay_out_share(prefix, 'own')
    path = module.data_file('config', 'walker.yaml')
    assert path == prefix / 'share' / 'cpg_walker' / 'config' / 'walker.yaml'
    assert path.read_text() == 'own'


def test_the_ament_index_wins_over_the_prefix_when_set(tmp_path, monkeypatch):
    prefix, overlay = tmp_path / 'venv', tmp_path / 'overlay'
    module = installed_copy(prefix)
    lay_out_share(prefix, 'own')
    lay_out_share(overlay, 'overlay')
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(overlay))
    assert module.data_file('config', 'walker.yaml').read_text() == 'overlay'
    # An index that does not hold the package falls back to the install prefix.
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(tmp_path / 'elsewhere'))
    assert module.data_file('config', 'walker.yaml').read_text() == 'own'


def test_a_missing_file_names_every_place_searched(tmp_path, monkeypatch):
    monkeypatch.delenv('AMENT_PREFIX_PATH', raising=False)
    prefix = tmp_path / 'venv'
    module = installed_copy(prefix)
    lay_out_share(prefix, 'own')
    with pytest.raises(module.PackageDataError) as error:
        module.data_file('config', 'absent.yaml')
    assert 'config/absent.yaml' in str(error.value)
    assert str(prefix / 'share' / 'cpg_walker') in str(error.value)
