"""Reading the outputs of a run directory (telemetry.csv, summary.json, scenario.resolved.yaml).

Pure Python + numpy, so plots and reports also work on directories written by the CLI on
another machine. See docs/telemetry.md for the file formats.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple

import numpy as np


def load_yaml(text: str) -> Any:
    """YAML text (a scenario.resolved.yaml) as plain Python, numbers as numbers.

    PyYAML's YAML 1.1 resolver reads ``1e+09`` (no dot, as the C++ writer prints large doubles)
    as a string; here every plain scalar that reads as a float is one."""
    import re
    import yaml  # Debian's python3-yaml (scripts/deps.sh)

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_implicit_resolver("tag:yaml.org,2002:float",
                                 re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$|^[-+]?\.(?:inf|Inf|INF)$|^\.(?:nan|NaN|NAN)$"),
                                 list("-+0123456789."))
    return yaml.load(text, Loader=Loader)  # noqa: S506 - a SafeLoader with one more resolver


def telemetry_dataframe(telemetry: Mapping[str, np.ndarray]) -> Any:
    """Telemetry columns as a pandas DataFrame indexed by the time column ``t`` [s].

    Every other column keeps its telemetry.csv name and SI unit (docs/telemetry.md). Raises
    ImportError naming the Debian package when pandas is missing (``scripts/deps.sh`` installs it).
    """
    try:
        import pandas as pd  # type: ignore[import-not-found]
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise ImportError("dataframe() needs pandas (Debian: python3-pandas, installed by scripts/deps.sh); "
                          "the telemetry is also a dict of numpy arrays (.telemetry)") from e
    columns = {c: np.asarray(v) for c, v in telemetry.items() if c != "t"}
    index = pd.Index(np.asarray(telemetry.get("t", np.empty(0)), dtype=np.float64), name="t")
    return pd.DataFrame(columns, index=index)


def read_telemetry_csv(path: str) -> Dict[str, np.ndarray]:
    """telemetry.csv → dict column name → 1-D float64 array (header row gives the names).

    "nan"/"inf" cells (a diverged run) read as the IEEE values. An empty table gives empty arrays.
    """
    with open(path, "r", encoding="utf-8") as f:
        header = f.readline().strip()
        if not header:
            raise ValueError(f"{path}: empty file, expected a header row of column names")
        names = header.split(",")
        body = f.read()
    if not body.strip():
        return {n: np.empty(0) for n in names}
    rows = [line.split(",") for line in body.splitlines() if line.strip()]
    for k, r in enumerate(rows):
        if len(r) != len(names):
            raise ValueError(f"{path}:{k + 2}: {len(r)} values, the header has {len(names)} columns")
    table = np.array(rows, dtype=np.float64).reshape(len(rows), len(names))
    return {n: np.ascontiguousarray(table[:, i]) for i, n in enumerate(names)}


@dataclass
class RunData:
    """What a run directory holds. ``telemetry`` is empty when telemetry.csv is missing."""

    path: str
    summary: Dict[str, Any] = field(default_factory=dict)
    telemetry: Dict[str, np.ndarray] = field(default_factory=dict)
    resolved_yaml: Optional[str] = None
    problems: list = field(default_factory=list)  # human-readable notes on missing/bad files

    def __repr__(self) -> str:
        rows = len(next(iter(self.telemetry.values()))) if self.telemetry else 0
        return (f"<swan.RunData {self.name!r} status={self.status} rows={rows} path={self.path!r}"
                + (f" problems={len(self.problems)}" if self.problems else "") + ">")

    @property
    def name(self) -> str:
        return str(self.summary.get("scenario", os.path.basename(os.path.normpath(self.path))))

    @property
    def status(self) -> str:
        return str(self.summary.get("status", "unknown"))

    def metric(self, name: str, default: float = float("nan")) -> float:
        """Value of a summary.json metric, or ``default`` when absent."""
        m = self.summary.get("metrics", {}).get(name)
        if isinstance(m, dict) and isinstance(m.get("value"), (int, float)):
            return float(m["value"])
        return default

    def dataframe(self) -> Any:
        """The telemetry as a pandas DataFrame indexed by ``t`` [s] (see :func:`telemetry_dataframe`)."""
        return telemetry_dataframe(self.telemetry)

    def has(self, *columns: str) -> bool:
        """True when every column is present and has at least one row."""
        return all(c in self.telemetry and self.telemetry[c].size > 0 for c in columns)

    @property
    def params(self) -> Dict[str, Any]:
        """scenario.resolved.yaml as a nested dict ({} when the run has none)."""
        if not self.resolved_yaml:
            return {}
        tree = load_yaml(self.resolved_yaml)
        return tree if isinstance(tree, dict) else {}

    def param(self, dotted: str, default: Any = None) -> Any:
        """One resolved parameter by its ``--set`` key (``"metrics.axis_error_start"``), or ``default``."""
        node: Any = self.params
        for part in dotted.split("."):
            if not isinstance(node, dict) or part not in node:
                return default
            node = node[part]
        return node

    def scenario(self):
        """The run's scenario.resolved.yaml loaded as a :class:`swan.Scenario`, or None."""
        if self.resolved_yaml is None:
            return None
        from . import _swan
        try:
            return _swan.load_scenario_text(self.resolved_yaml, os.path.join(self.path, "scenario.resolved.yaml"), [])
        except ValueError as e:
            self.problems.append(f"scenario.resolved.yaml does not load: {e}")
            return None


def _read_part(path: str, name: str, reader: Callable[[str], Any], problems: List[str]) -> Tuple[bool, Any]:
    """(True, what ``reader`` makes of DIR/NAME), or (False, None) with a note in ``problems`` when
    the file is missing or unreadable."""
    file = os.path.join(path, name)
    if not os.path.exists(file):
        problems.append(f"{name} missing")
        return False, None
    try:
        return True, reader(file)
    except (OSError, ValueError) as e:
        problems.append(f"{name} unreadable: {e}")
        return False, None


def _read_json(file: str) -> Any:
    with open(file, "r", encoding="utf-8") as f:
        return json.load(f)


def read_run(path: str) -> RunData:
    """Reads a run directory. Missing or unreadable files become notes in ``problems``."""
    data = RunData(path=path)
    ok, summary = _read_part(path, "summary.json", _read_json, data.problems)
    if ok:
        data.summary = summary
    ok, telemetry = _read_part(path, "telemetry.csv", read_telemetry_csv, data.problems)
    if ok:
        data.telemetry = telemetry
    resolved = os.path.join(path, "scenario.resolved.yaml")
    if os.path.exists(resolved):
        with open(resolved, "r", encoding="utf-8") as f:
            data.resolved_yaml = f.read()
    return data
