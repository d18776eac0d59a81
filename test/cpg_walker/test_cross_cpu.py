"""The same walk, bit for bit, whichever CPU kernels OpenBLAS and numba pick.

Two x86-64 CPUs differ, for this code, in the BLAS kernel OpenBLAS selects at run time and
in the instruction set numba compiles for. Both are emulated here on one machine: OpenBLAS
is told to use its oldest kernels (OPENBLAS_CORETYPE=Prescott) and numba compiles for a
generic CPU into a cache of its own. The walk in that child must equal the host's.
"""

import platform
import subprocess
import sys

import pytest

from conftest import source_environment

pytestmark = pytest.mark.slow

WALK_S = 10.0

# Prints a sha256 of every period's (t, q, qd) and the heel-strike times of the CPG walk.
CHILD = f'''
import hashlib
import numpy as np
from cpg_walker.loop import closed_loop
r = closed_loop.run({WALK_S})
assert not r.fell, r.reason
digest = hashlib.sha256()
for arr in (r.t, r.q, r.qd, r.strike_time):
    digest.update(np.ascontiguousarray(arr).tobytes())
print(digest.hexdigest(), len(r.strike_time))
'''


def _walk_digest(extra_env):
    env = source_environment()
    env.update(extra_env)
    out = subprocess.run([sys.executable, '-c', CHILD], env=env, capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    digest, strikes = out.stdout.split()
    return digest, int(strikes)


@pytest.mark.skipif(platform.machine() not in ('x86_64', 'AMD64'),
                    reason='OPENBLAS_CORETYPE=Prescott names an x86-64 kernel')
def test_the_walk_is_bit_identical_with_other_blas_kernels_and_another_cpu_target(tmp_path):
    host = _walk_digest({})
    other = _walk_digest({'OPENBLAS_CORETYPE': 'Prescott', 'NUMBA_CPU_NAME': 'generic',
                          'NUMBA_CACHE_DIR': str(tmp_path / 'numba-cache')})
    assert host[1] >= 10   # it walked
    assert other == host

