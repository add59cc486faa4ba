"""SWAN — vectored-thruster AUV simulation and control, from Python.

    import swan
    sc = swan.load_scenario("scenarios/paper/fig4_sine_comp.yaml")
    res = swan.run(sc, **{"simulation.duration": 4})
    res.status, res.metrics["axis_error_max_deg"], res.telemetry["delta_d"]

Modules: :mod:`swan.wrist` (kinematics with numpy), :mod:`swan.rundata` (read run directories),
:mod:`swan.plot` (``python3 -m swan.plot RUN_DIR``), :mod:`swan.report`
(``python3 -m swan.report DIR``), :func:`swan.sweep` (Monte Carlo and grid sweeps on Dask,
``python3 -m swan.sweep SPEC.yaml``, docs/sweeps.md) and :mod:`swan.sweep_plot`. Units: SI and
radians everywhere except keys ending in ``_deg`` and functions called with ``degrees=True``.
See docs/python.md.

``swan.sweep`` is the function; its module is ``sys.modules["swan.sweep"]``
(``from swan.sweep import SweepResult`` works as usual).
"""
import warnings as _warnings

# `python3 -m swan.sweep` runs a module this package has already imported (for swan.sweep()).
# runpy warns about that; the module's __main__ block hands over to the imported module, so the
# warning says nothing useful. Only that one message is silenced.
_warnings.filterwarnings("ignore", message="'swan.sweep' found in sys.modules", category=RuntimeWarning)

from . import _swan  # noqa: E402
from .core import (COLUMNS, Result, Scenario, format_overrides, format_value, load_scenario,  # noqa: E402
                   load_scenario_text, metric_names, presets, run, run_to_dir, scenario_keys, scenario_params)
from .rundata import RunData, read_run, read_telemetry_csv  # noqa: E402
from .simulation import Simulation, wrap_angle  # noqa: E402
from . import wrist  # noqa: E402
from .sweep import (SweepDirError, SweepPlan, SweepResult, SweepSpecError, SweepWorkerError,  # noqa: E402
                    load_sweep_spec, preflight, read_sweep, run_plan, sweep, sweep_plan)

__version__ = "0.1.0"

_LAZY_MODULES = ("plot", "report", "sweep_plot")


def __getattr__(name):
    """``swan.plot``, ``swan.report`` and ``swan.sweep_plot`` are imported when first used, so that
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
]
