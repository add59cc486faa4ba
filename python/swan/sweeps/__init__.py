"""Monte Carlo and grid sweeps of a scenario, run on Dask: :func:`sweep` and
``python3 -m swan.sweeps SPEC.yaml`` (docs/sweeps.md).

A sweep is a base scenario plus a set of ``--set`` keys whose values change from row to row:

    res = swan.sweep("scenarios/paper/fig8_dock_plus90.yaml",
                     {"environment.current": {"direction": [1, 0, 1], "magnitude": {"uniform": [0, 0.5]}},
                      "drives.coulomb_friction": [0.005, 0.01, 0.02]},
                     n=50, seed=1, out="dock_sweep")
    res.column("dock_position_error_m"), res.success_rate()

Every row is one run without telemetry. Its sampled values come from a random generator seeded
by (seed, row index, key) alone, so a row has the same values whatever the number of workers or
the order in which rows finish, and a row can be run again on its own (:meth:`SweepPlan.overrides`).
A run that fails, diverges or does not even load is a row with its status, never a lost run.

Modules: :mod:`.spec` (the parameter specs and their errors), :mod:`.plan` (the rows and
columns), :mod:`.specfile` (spec files), :mod:`.execute` (running rows, serially or on Dask),
:mod:`.store` (results and the output directory) and :mod:`.cli` (``python3 -m swan.sweeps``).
The package is ``swan.sweeps``; ``swan.sweep`` is the function.
"""
from .execute import SERIAL, STATUS_ERROR, STATUS_INVALID, SweepWorkerError, preflight, run_plan, sweep
from .plan import FORMAT, SweepPlan, sweep_plan
from .spec import DISTRIBUTIONS, Problem, SweepSpecError
from .specfile import SPEC_KEYS, SweepSpec, load_sweep_spec
from .store import ROWS_CSV, ROWS_PARQUET, SUMMARY_JSON, SWEEP_JSON, SweepDirError, SweepResult, read_sweep

__all__ = [
    "DISTRIBUTIONS", "FORMAT", "Problem", "ROWS_CSV", "ROWS_PARQUET", "SERIAL", "SPEC_KEYS", "STATUS_ERROR",
    "STATUS_INVALID", "SUMMARY_JSON", "SWEEP_JSON", "SweepDirError", "SweepPlan", "SweepResult", "SweepSpec",
    "SweepSpecError", "SweepWorkerError", "load_sweep_spec", "preflight", "read_sweep", "run_plan", "sweep",
    "sweep_plan",
]
