"""Scenarios and runs: the Python face of swan::io and swan::sim (docs/python.md).

A scenario is loaded and validated exactly as ``swan run`` does it (strict YAML loader, the
``--set`` override syntax, ``ScenarioModel::Build``); bad input raises ``ValueError`` whose text
is ``ConfigError::what()``, the same lines the CLI prints on stderr.
"""
from __future__ import annotations

import json
import math
import os
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _swan

if TYPE_CHECKING:
    from .rundata import RunData

Scenario = _swan.Scenario
"""A validated scenario (the C++ ScenarioModel). Obtain it from :func:`load_scenario`."""

COLUMNS: Tuple[str, ...] = tuple(_swan.COLUMNS)
"""Telemetry column names in telemetry.csv order (docs/telemetry.md)."""

ScenarioLike = Union["_swan.Scenario", str, "os.PathLike[str]", Mapping[str, Any]]
ProgressFn = Callable[[float], Any]


# ---- overrides --------------------------------------------------------------------------------

def format_value(value: Any) -> str:
    """YAML text of one override value, as it would be written after ``--set key=``.

    bool → ``true``/``false``; int and float → shortest round-trip text (``repr``); str as is;
    sequences (lists, tuples, numpy arrays) → flow sequences ``[1, 2, 3]`` (nested for lists of
    points); ``None`` → ``null`` (which the strict loader rejects, as it should).
    """
    if isinstance(value, np.generic):
        value = value.item()
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, str):
        return value
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    raise TypeError(f"cannot use a {type(value).__name__} as a scenario value: {value!r}")


def format_overrides(overrides: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> List[str]:
    """``["key.path=value", ...]`` from a mapping of dotted keys and from keyword arguments.

    Keyword arguments may spell the dots as double underscores (``vehicle__mass=85``) or be
    passed as ``**{"vehicle.mass": 85}``. The mapping comes first, then the keywords.
    """
    out: List[str] = []
    items: List[Tuple[str, Any]] = list((overrides or {}).items())
    items += [(k.replace("__", "."), v) for k, v in kwargs.items()]
    for key, value in items:
        if not isinstance(key, str) or not key:
            raise TypeError(f"override keys must be non-empty strings, got {key!r}")
        out.append(f"{key}={format_value(value)}")
    return out


# ---- loading ----------------------------------------------------------------------------------

def load_scenario(source: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None,
                  **kwargs: Any) -> "_swan.Scenario":
    """Loads and validates a scenario.

    ``source`` is a YAML file path, a dict shaped like the YAML file (angles in degrees under
    ``*_deg`` keys, as in the file), a ``"preset:NAME"`` string for a built-in preset, or an
    already loaded :class:`Scenario` (returned with the overrides applied). A dict is dumped to
    JSON text (valid YAML) and loaded with the same strict loader as a file; messages name it
    ``<dict>``. Overrides use the CLI's ``--set`` keys (see :func:`format_overrides`).

    Raises ``ValueError`` with the ConfigError text on any violation.
    """
    ov = format_overrides(overrides, **kwargs)
    if isinstance(source, _swan.Scenario):
        return source.with_overrides(ov)
    if isinstance(source, Mapping):
        text = json.dumps(_plain(source), allow_nan=True)
        return _swan.load_scenario_text(text, "<dict>", ov)
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        if path.startswith("preset:"):
            return _swan.load_preset(path[len("preset:"):], ov)
        return _swan.load_scenario_file(path, ov)
    raise TypeError(f"load_scenario: expected a path, a dict or a Scenario, got {type(source).__name__}")


def load_scenario_text(text: str, name: str = "<text>", overrides: Optional[Mapping[str, Any]] = None,
                       **kwargs: Any) -> "_swan.Scenario":
    """Loads YAML text already in memory (messages name ``name``)."""
    return _swan.load_scenario_text(text, name, format_overrides(overrides, **kwargs))


def presets() -> List[str]:
    """Names of the built-in presets (the paper's experiments)."""
    return list(_swan.preset_names())


def _plain(x: Any) -> Any:
    """numpy values in a dict → plain Python for json.dumps."""
    if isinstance(x, Mapping):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    return x


_KEY_FIELDS = ("unit", "default", "allowed", "source", "meaning")
_KEYS: Optional[Dict[str, Dict[str, str]]] = None


def scenario_keys() -> Dict[str, Dict[str, str]]:
    """Every scenario key (as ``--set`` spells it) → its ``unit`` (SI, '' when dimensionless),
    ``default``, ``allowed``, ``source`` and ``meaning``: the reference of docs/scenario.md, from
    the C++ parameter structs themselves."""
    global _KEYS
    if _KEYS is None:
        keys: Dict[str, Dict[str, str]] = {}
        for line in _swan.scenario_key_reference().splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) >= 1 + len(_KEY_FIELDS) and cells[0].startswith("`"):
                keys[cells[0].strip("`")] = {f: c.strip("`") for f, c in zip(_KEY_FIELDS, cells[1:])}
        _KEYS = keys
    return _KEYS


# ---- what a Scenario shows in Python ------------------------------------------------------------

def scenario_params(scenario: "_swan.Scenario") -> Dict[str, Any]:
    """Every parameter of a validated scenario as a nested dict, defaults filled in: the content of
    its scenario.resolved.yaml (keys and units as in the YAML file, angles under ``*_deg`` keys).

    >>> load_scenario("preset:fig4_sine_comp").params["vehicle"]["mass"]   # doctest: +SKIP
    """
    from .rundata import load_yaml
    return load_yaml(scenario.resolved_yaml())


def _scenario_repr(scenario: "_swan.Scenario") -> str:
    where = scenario.file or scenario.source
    n = len(scenario.overrides)
    return (f"<swan.Scenario {scenario.name!r} mission={scenario.mission_type} duration={scenario.duration:g}s"
            + (f" from {where!r}" if where else "") + (f" overrides={n}" if n else "") + ">")


# The C++ class gets its Python conveniences here, so that the binding stays the C++ API.
Scenario.params = property(scenario_params, doc=scenario_params.__doc__)
Scenario.__repr__ = _scenario_repr


# ---- results ----------------------------------------------------------------------------------

class Result:
    """Outcome of one run.

    Attributes:
        status: ``completed`` (the mission reported completion), ``finished`` (the run reached its
            duration), ``mission_failed``, ``degraded_unreachable`` or ``degraded_failed`` (a drive
            fault, docs/faults.md), ``diverged``, ``fk_failed`` or ``wall_timeout`` (RunStatus).
        success: True when the status is completed/finished and every criterion was met (exit code
            0 of ``swan run``).
        message: detail of a failure ('' otherwise).
        metrics: dict metric name → value (units in :attr:`units`; names as in summary.json).
        units: dict metric name → unit string.
        failed_criteria: the scenario's criteria that were not met.
        summary: the summary.json content as a dict.
        sim_time, wall_time: simulated and wall-clock time [s].
        telemetry: dict column → 1-D numpy array (SI units, radians; docs/telemetry.md).
        out_dir: the output directory for :func:`run_to_dir` results, else None.
    """

    def __init__(self, raw: Dict[str, Any], scenario: "_swan.Scenario", out_dir: Optional[str] = None):
        self.scenario = scenario
        self.status: str = raw["status"]
        self.success: bool = bool(raw["success"])
        self.message: str = raw["message"]
        self.sim_time: float = raw["sim_time"]
        self.wall_time: float = raw["wall_time"]
        self.plant_steps: int = raw["plant_steps"]
        self.servo_ticks: int = raw["servo_ticks"]
        self.vehicle_ticks: int = raw["vehicle_ticks"]
        self.rows: int = raw["rows"]
        self.metrics: Dict[str, float] = {name: value for name, value, _ in raw["metrics"]}
        self.units: Dict[str, str] = {name: unit for name, _, unit in raw["metrics"]}
        self.failed_criteria: List[str] = list(raw["failed_criteria"])
        self.summary: Dict[str, Any] = json.loads(raw["summary_json"])
        self.out_dir = out_dir
        self._table: Optional[np.ndarray] = raw.get("telemetry")
        self._telemetry: Optional[Dict[str, np.ndarray]] = None

    @property
    def telemetry(self) -> Dict[str, np.ndarray]:
        """dict column name → 1-D float64 array, one entry per recorder row."""
        if self._telemetry is None:
            if self._table is not None:
                self._telemetry = {c: self._table[i] for i, c in enumerate(COLUMNS)}
            elif self.out_dir is not None and os.path.exists(os.path.join(self.out_dir, "telemetry.csv")):
                from .rundata import read_telemetry_csv
                self._telemetry = read_telemetry_csv(os.path.join(self.out_dir, "telemetry.csv"))
            else:
                self._telemetry = {c: np.empty(0) for c in COLUMNS}
        return self._telemetry

    def metrics_with_units(self) -> Dict[str, Tuple[float, str]]:
        """dict metric name → (value, unit)."""
        return {k: (v, self.units[k]) for k, v in self.metrics.items()}

    def dataframe(self) -> Any:
        """The telemetry as a pandas DataFrame indexed by ``t`` [s], the other columns in
        telemetry.csv order (ImportError naming python3-pandas when pandas is missing)."""
        from .rundata import telemetry_dataframe
        return telemetry_dataframe(self.telemetry)

    @property
    def params(self) -> Dict[str, Any]:
        """The resolved parameters of the run as a nested dict (see :func:`scenario_params`)."""
        return scenario_params(self.scenario)

    def run_data(self) -> "RunData":
        """This result as a :class:`swan.RunData`, the input of :mod:`swan.plot` and the report
        (the plot functions accept a Result directly and call this)."""
        from .rundata import RunData
        return RunData(path=self.out_dir or "", summary=self.summary, telemetry=self.telemetry,
                       resolved_yaml=self.scenario.resolved_yaml())

    def __repr__(self) -> str:
        return (f"<swan.Result {self.scenario.name!r} status={self.status} success={self.success} "
                f"sim_time={self.sim_time:g}s rows={self.rows}>")


def run(scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None, *,
        progress: Optional[ProgressFn] = None, telemetry: bool = True, **kwargs: Any) -> Result:
    """Runs a scenario to its end and returns a :class:`Result` with telemetry in memory.

    ``scenario`` is anything :func:`load_scenario` accepts. Overrides use the CLI's ``--set``
    keys: ``swan.run(sc, **{"vehicle.mass": 85})``, ``swan.run(sc, overrides={"vehicle.mass": 85})``
    or ``swan.run(sc, vehicle__mass=85)``. The GIL is released while the C++ loop runs, so other
    Python threads keep running. ``progress(fraction)`` (optional) is called now and then.

    ``telemetry=False`` runs without a telemetry sink (C++ ``RunScenario(model, nullptr)``):
    status, metrics and criteria are the same bit for bit, nothing is buffered, ``rows`` is 0 and
    ``telemetry`` is empty. :func:`swan.sweep` runs this way.

    Raises ``ValueError`` (ConfigError text) for bad input. The run itself never raises: a failed
    mission is a status.
    """
    sc = load_scenario(scenario, overrides, **kwargs)
    return Result(_swan.run(sc, progress, bool(telemetry)), sc)


def metric_names(scenario: ScenarioLike) -> List[Tuple[str, str]]:
    """``[(name, unit), ...]`` of the metrics a run of ``scenario`` reports, in summary.json
    order, without running it (the list depends on the mission type only)."""
    return [(str(n), str(u)) for n, u in _swan.metric_names(load_scenario(scenario))]


def run_to_dir(scenario: ScenarioLike, out_dir: Union[str, "os.PathLike[str]"],
               overrides: Optional[Mapping[str, Any]] = None, *, progress: Optional[ProgressFn] = None,
               **kwargs: Any) -> Result:
    """Runs a scenario and writes the same files as ``swan run --out DIR``.

    telemetry.csv, summary.json and scenario.resolved.yaml appear atomically in ``out_dir``
    (replaced whole if it holds an earlier SWAN output). Raises ``ValueError`` for bad input and
    ``OSError`` when the directory cannot be written. The returned Result reads its telemetry
    from the written CSV when asked.
    """
    sc = load_scenario(scenario, overrides, **kwargs)
    path = os.fspath(out_dir)
    return Result(_swan.run_to_dir(sc, path, progress), sc, out_dir=path)

