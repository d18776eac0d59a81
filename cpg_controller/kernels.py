"""Compiled RK4 kernel of the CPG's piecewise-linear network (numba, cached on disk).

The network is dx/dt = S [x; max(0, x[:m])] + b with S = [A | B] (n x (n + m)), see
network.py. One call advances x in place by `substeps` classical RK4 steps of h seconds with
b held; `work` is a (6, n + m) scratch array so the step allocates nothing.
"""

from numba import njit
from walker_sim import kernel_cache  # noqa: F401 (numba's cache keyed by all kernel sources)
import numpy as np


@njit(cache=True)
def _rhs(system, b, x, z, out):
    n = x.shape[0]
    m = z.shape[0] - n
    for i in range(n):
        z[i] = x[i]
    for i in range(m):
        z[n + i] = x[i] if x[i] > 0.0 else 0.0
    for r in range(n):
        acc = b[r]
        for c in range(n + m):
            acc += system[r, c] * z[c]
        out[r] = acc


@njit(cache=True)
def rk4_substeps(system, b, x, h, substeps, work):
    """Advance x (in place) by substeps RK4 steps of h (s) of dx/dt = S [x; y] + b."""
    n = x.shape[0]
    k1, k2, k3, k4, trial = work[0, :n], work[1, :n], work[2, :n], work[3, :n], work[4, :n]
    z = work[5]
    for _ in range(substeps):
        _rhs(system, b, x, z, k1)
        for i in range(n):
            trial[i] = x[i] + 0.5 * h * k1[i]
        _rhs(system, b, trial, z, k2)
        for i in range(n):
            trial[i] = x[i] + 0.5 * h * k2[i]
        _rhs(system, b, trial, z, k3)
        for i in range(n):
            trial[i] = x[i] + h * k3[i]
        _rhs(system, b, trial, z, k4)
        for i in range(n):
            x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])


def new_work(n: int, m: int) -> np.ndarray:
    """Scratch array for rk4_substeps with n states and m rectified neurons."""
    return np.zeros((6, n + m))
