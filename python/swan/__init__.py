"""SWAN — vectored-thruster AUV simulation and control, from Python.

    import swan
    sc = swan.load_scenario("scenarios/paper/fig4_sine_comp.yaml")
    res = swan.run(sc, **{"simulation.duration": 4})
    res.status, res.metrics["axis_error_max_deg"], res.telemetry["delta_d"]

Modules: :mod:`swan.wrist` (kinematics with numpy), :mod:`swan.rundata` (read run directories),
:mod:`swan.plot` (``python3 -m swan.plot RUN_DIR``), :mod:`swan.report`
(``python3 -m swan.report DIR``), :func:`swan.sweep` (Monte Carlo and grid sweeps on Dask, from the
package :mod:`swan.sweeps`: ``python3 -m swan.sweeps SPEC.yaml``, docs/sweeps.md) and
:mod:`swan.sweep_plot`; control analysis (:func:`swan.linearize`, :func:`swan.linearize_hover`, :func:`swan.margins`,
:func:`swan.tune`, docs/analysis.md §10) with Bode and Nyquist plots in :mod:`swan.plot_analysis`. Units: SI and radians everywhere except keys ending in ``_deg`` and
functions called with ``degrees=True``. See docs/python.md.
"""
from . import _swan
from .core import (COLUMNS, Result, Scenario, format_overrides, format_value, load_scenario,
                   load_scenario_text, metric_names, presets, run, run_to_dir, scenario_keys, scenario_params)
from .analysis import (LinearizeResult, LoopModel, MarginsResult, TuneResult, linearize, linearize_hover, margins,
                       tune)
from .rundata import RunData, read_run, read_telemetry_csv
from .simulation import Simulation, wrap_angle
from . import wrist
from .sweeps import (SweepDirError, SweepPlan, SweepResult, SweepSpecError, SweepWorkerError,
                     load_sweep_spec, preflight, read_sweep, run_plan, sweep, sweep_plan)

__version__ = "0.1.0"

_LAZY_MODULES = ("plot", "plot_analysis", "report", "sweep_plot")


def __getattr__(name):
    """``swan.plot``, ``swan.plot_analysis``, ``swan.report`` and ``swan.sweep_plot`` are imported when first used, so that
    ``import swan`` does not load matplotlib."""
    if name in _LAZY_MODULES:
        import importlib
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'swan' has no attribute {name!r}")

__all__ = [
    "COLUMNS", "Result", "RunData", "Scenario", "Simulation", "wrap_angle", "format_overrides", "format_value", "load_scenario",
    "load_scenario_text", "metric_names", "presets", "read_run", "read_telemetry_csv", "run", "run_to_dir",
    "scenario_keys", "scenario_params", "wrist", "SweepDirError", "SweepPlan", "SweepResult", "SweepSpecError",
    "SweepWorkerError", "load_sweep_spec", "preflight", "read_sweep", "run_plan", "sweep", "sweep_plan",
    "LinearizeResult", "LoopModel", "MarginsResult", "TuneResult", "linearize", "linearize_hover", "margins", "tune",
]
