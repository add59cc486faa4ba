"""SWAN — vectored-thruster AUV simulation and control, from Python.

    import swan
    sc = swan.load_scenario("scenarios/paper/fig4_sine_comp.yaml")
    res = swan.run(sc, **{"simulation.duration": 4})
    res.status, res.metrics["axis_error_max_deg"], res.telemetry["delta_d"]

Modules: :mod:`swan.wrist` (kinematics with numpy), :mod:`swan.rundata` (read run directories),
:mod:`swan.plot` (``python3 -m swan.plot RUN_DIR``), :mod:`swan.report`
(``python3 -m swan.report DIR``). Units: SI and radians everywhere except keys ending in ``_deg``
and functions called with ``degrees=True``. See docs/python.md.
"""
from . import _swan
from .core import (COLUMNS, Result, Scenario, format_overrides, format_value, load_scenario,
                   load_scenario_text, presets, run, run_to_dir)
from .rundata import RunData, read_run, read_telemetry_csv
from . import wrist

__version__ = "0.1.0"

__all__ = [
    "COLUMNS", "Result", "RunData", "Scenario", "format_overrides", "format_value", "load_scenario",
    "load_scenario_text", "presets", "read_run", "read_telemetry_csv", "run", "run_to_dir", "wrist",
]
