"""Sweeps: one study repeated over parameter values, on local processes or a Dask cluster,
each point also restarted from its neighbours' optima (mdo.sweep.continuation), recorded
in one HDF5 file (see mdo.sweep.sweep_file for its layout). The same study, plan and seed
give the same numbers whatever the executor or the number of workers."""

from mdo.sweep.plan import make_plan, parse_vary, point_seed
from mdo.sweep.runner import SweepResult, run_sweep, summary_table
from mdo.sweep.sweep_file import is_sweep, read_points, read_runs

__all__ = ["SweepResult", "is_sweep", "make_plan", "parse_vary", "point_seed", "read_points",
           "read_runs", "run_sweep", "summary_table"]
