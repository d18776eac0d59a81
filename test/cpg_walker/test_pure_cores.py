"""Every core module imports in a fresh interpreter without pulling in rclpy."""

import json
import subprocess
import sys

from conftest import REPO_ROOT
import pytest

PURE_PACKAGES = ('walker_sim', 'cpg_controller', 'gait_supervisor')
IMPORT_TIMEOUT_S = 60

PROBE = '''
import importlib, json, sys
module = importlib.import_module(sys.argv[1])
ros = sorted(name for name in sys.modules if name == 'rclpy' or name.startswith('rclpy.'))
print(json.dumps({'file': module.__file__, 'rclpy_modules': ros}))
'''


def core_modules():
    """Dotted names of every module of the pure packages except the *_node.py wrappers.

    Packages count as their __init__ module; directories without __init__.py are skipped.
    """
    names = []
    for package in PURE_PACKAGES:
        for path in sorted((REPO_ROOT / package).rglob('*.py')):
            relative = path.relative_to(REPO_ROOT)
            is_package = all((REPO_ROOT / parent / '__init__.py').is_file()
                             for parent in relative.parents if parent != relative.parents[-1])
            if path.name.endswith('_node.py') or not is_package:
                continue
            parts = relative.with_suffix('').parts
            names.append('.'.join(parts[:-1] if parts[-1] == '__init__' else parts))
    return names


def test_there_are_core_modules_to_check():
    modules = core_modules()
    assert set(PURE_PACKAGES) <= set(modules)
    assert [name for name in modules if name not in PURE_PACKAGES], 'no core modules found'


@pytest.mark.parametrize('module', core_modules())
def test_core_module_imports_without_rclpy(module, source_env, tmp_path):
    result = subprocess.run([sys.executable, '-c', PROBE, module], cwd=tmp_path, env=source_env,
                            capture_output=True, text=True, timeout=IMPORT_TIMEOUT_S,
                            stdin=subprocess.DEVNULL)
    assert result.returncode == 0, f'importing {module} failed:\n{result.stderr}'
    report = json.loads(result.stdout.strip().splitlines()[-1])
    assert report['file'].startswith(str(REPO_ROOT) + '/'), report['file']
    assert report['rclpy_modules'] == []
