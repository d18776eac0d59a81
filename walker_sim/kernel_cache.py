"""numba's on-disk cache of the project's compiled kernels, keyed by all their sources.

numba (0.68) keys a cached function by the content of the file that defines it, and a
compiled function holds every jitted function it calls compiled into it. A kernel that
calls one from another file (cpg_walker/loop/fused.py calling cpg_controller.fast_kernels,
walker_sim/kernels_events.py calling kernels_body) therefore kept loading its old machine
code after only the callee changed, also across `pip install --force-reinstall`, which
leaves __pycache__'s numba files in place: an in-process walk then ran the previous CPG
step and differed from the nodes.

install() puts locators before numba's own (CacheImpl._locator_classes) that, for functions
defined in this project's packages, add to numba's stamp a digest of the source of every
module of PACKAGES that uses numba. Any change to any kernel source then recompiles every
cached kernel of the project once; other code keeps numba's behaviour. Each module that
defines cached kernels imports this module before its first @njit(cache=True).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from numba.core import caching

__all__ = ['PACKAGES', 'digest', 'install', 'kernel_sources', 'project_digest']

PACKAGES = ('walker_sim', 'cpg_controller', 'cpg_walker', 'gait_supervisor')
_ROOT = Path(__file__).resolve().parents[1]   # the directory holding the packages
_DIRS = tuple(str(_ROOT / name) + '/' for name in PACKAGES)
_DIGEST: str | None = None


def kernel_sources(root: Path = _ROOT) -> list[Path]:
    """The .py files of PACKAGES under root that mention numba, in a fixed order."""
    return sorted(path for name in PACKAGES for path in (root / name).rglob('*.py')
                  if '__pycache__' not in path.parts and b'numba' in path.read_bytes())


def digest(paths) -> str:
    """SHA-256 over the files' names (relative to their package root) and contents."""
    h = hashlib.sha256()
    for path in paths:
        path = Path(path)
        h.update(path.name.encode() + b'\0' + path.read_bytes() + b'\0')
    return h.hexdigest()


def project_digest() -> str:
    """digest() of this installation's kernel_sources(), computed once."""
    global _DIGEST
    if _DIGEST is None:
        _DIGEST = digest(kernel_sources())
    return _DIGEST


def _ours(py_file: str) -> bool:
    return str(Path(py_file).resolve()).startswith(_DIRS)


def _keyed(base: type) -> type:
    """A locator like `base` that takes only this project's functions and adds the digest
    of all the project's kernel sources to the stamp of the function's own file."""

    class ProjectKernelLocator(base):
        @classmethod
        def from_function(cls, py_func, py_file):
            return super().from_function(py_func, py_file) if _ours(py_file) else None

        def get_source_stamp(self):
            return (super().get_source_stamp(), project_digest())

    ProjectKernelLocator.__name__ = ProjectKernelLocator.__qualname__ = (
        f'ProjectKernel{base.__name__}')
    return ProjectKernelLocator


def install() -> None:
    """Put the keyed locators first, once per process (numba's own ones follow them)."""
    classes = caching.CacheImpl._locator_classes
    if any(getattr(cls, '_cpg_walker_keyed', False) for cls in classes):
        return
    bases = (caching.UserProvidedCacheLocator, caching.InTreeCacheLocator,
             caching.UserWideCacheLocator)
    keyed = []
    for base in bases:
        cls = _keyed(base)
        cls._cpg_walker_keyed = True
        keyed.append(cls)
    classes[:0] = keyed


install()
