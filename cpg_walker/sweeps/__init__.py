"""Sweeps: many independent closed-loop runs on Dask distributed, resumable, as CSV.

A sweep is a list of Tasks (a function named by 'module:name' and its keyword inputs, each a
pure function of those inputs returning a small dict of scalars). run_sweep runs the tasks
not yet in the ResultStore on a Dask cluster (a LocalCluster by default, or an existing
scheduler) and writes each record as it arrives. Nothing here imports rclpy.
"""

from cpg_walker.sweeps.core import SweepError, Task, execute, point_key
from cpg_walker.sweeps.runner import SweepReport, run_serial, run_sweep
from cpg_walker.sweeps.store import ResultStore, provenance

__all__ = ['ResultStore', 'SweepError', 'SweepReport', 'Task', 'execute', 'point_key',
           'provenance', 'run_serial', 'run_sweep']
