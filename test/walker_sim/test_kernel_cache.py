"""numba's on-disk cache keyed by every kernel source (walker_sim.kernel_cache)."""

import os
from pathlib import Path
import shutil
import subprocess
import sys

from walker_sim import kernel_cache

CALLER = '''
{hook}
from numba import njit
from walker_sim import callee

@njit(cache=True)
def twice():
    return 2 * callee.value()
'''
CALLEE = '''
{hook}
from numba import njit

@njit(cache=True)
def value():
    return {value}
'''


def _package(root: Path, value: int, hooked: bool) -> None:
    """A stand-in 'walker_sim' under root: the cache module, a cached kernel calling a
    cached kernel of another file."""
    pkg = root / 'walker_sim'
    pkg.mkdir(parents=True, exist_ok=True)
    (pkg / '__init__.py').write_text('')
    shutil.copy(kernel_cache.__file__, pkg / 'kernel_cache.py')
    hook = 'from walker_sim import kernel_cache  # noqa' if hooked else ''
    (pkg / 'caller.py').write_text(CALLER.format(hook=hook))
    (pkg / 'callee.py').write_text(CALLEE.format(hook=hook, value=value))


def _twice(root: Path) -> int:
    env = {k: v for k, v in os.environ.items() if not k.startswith('NUMBA_')}
    env['PYTHONPATH'] = str(root)
    out = subprocess.run([sys.executable, '-c',
                          'from walker_sim import caller; print(caller.twice())'],
                         cwd=root, env=env, capture_output=True, text=True, timeout=120,
                         check=True)
    return int(out.stdout.split()[-1])


def test_a_cached_kernel_is_compiled_again_when_a_kernel_it_calls_changes(tmp_path):
    for hooked, after in ((False, 2), (True, 6)):
        root = tmp_path / ('hooked' if hooked else 'plain')
        _package(root, 1, hooked)
        assert _twice(root) == 2
        _package(root, 3, hooked)   # only the callee's file changes
        # numba alone keys the caller's cache by the caller's file and keeps the old code;
        # with the hook the callee's change reaches it.
        assert _twice(root) == after


def test_the_project_kernels_use_the_keyed_locator_with_the_sources_digest():
    from cpg_controller import fast_kernels
    from cpg_walker.loop import fused
    from walker_sim import kernels_events
    for dispatcher in (fused.quiet_periods, fast_kernels.cpg_step, kernels_events.rk4_step):
        locator = dispatcher._cache._impl.locator
        assert type(locator).__name__.startswith('ProjectKernel'), type(locator)
        assert locator.get_source_stamp()[1] == kernel_cache.project_digest()
    sources = {p.name for p in kernel_cache.kernel_sources()}
    assert {'fused.py', 'fast_kernels.py', 'kernels_body.py', 'kernels_events.py'} <= sources


def test_the_digest_follows_the_content_of_every_source(tmp_path):
    a, b = tmp_path / 'a.py', tmp_path / 'b.py'
    a.write_text('x = 1\n')
    b.write_text('y = 2\n')
    first = kernel_cache.digest([a, b])
    assert kernel_cache.digest([a, b]) == first
    b.write_text('y = 3\n')
    assert kernel_cache.digest([a, b]) != first


def test_installing_twice_adds_the_locators_once():
    from numba.core import caching
    before = list(caching.CacheImpl._locator_classes)
    kernel_cache.install()
    assert caching.CacheImpl._locator_classes == before
    keyed = [c for c in before if getattr(c, '_cpg_walker_keyed', False)]
    assert len(keyed) == 3 and before[:3] == keyed
