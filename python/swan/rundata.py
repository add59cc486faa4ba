"""Reading the outputs of a run directory (telemetry.csv, summary.json, scenario.resolved.yaml).

Pure Python + numpy, so plots and reports also work on directories written by the CLI on
another machine. See docs/telemetry.md for the file formats.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, Optional

import numpy as np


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

    def has(self, *columns: str) -> bool:
        """True when every column is present and has at least one row."""
        return all(c in self.telemetry and self.telemetry[c].size > 0 for c in columns)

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


def read_run(path: str) -> RunData:
    """Reads a run directory. Missing or unreadable files become notes in ``problems``."""
    data = RunData(path=path)
    summary = os.path.join(path, "summary.json")
    if os.path.exists(summary):
        try:
            with open(summary, "r", encoding="utf-8") as f:
                data.summary = json.load(f)
        except (OSError, ValueError) as e:
            data.problems.append(f"summary.json unreadable: {e}")
    else:
        data.problems.append("summary.json missing")
    csv = os.path.join(path, "telemetry.csv")
    if os.path.exists(csv):
        try:
            data.telemetry = read_telemetry_csv(csv)
        except (OSError, ValueError) as e:
            data.problems.append(f"telemetry.csv unreadable: {e}")
    else:
        data.problems.append("telemetry.csv missing")
    resolved = os.path.join(path, "scenario.resolved.yaml")
    if os.path.exists(resolved):
        with open(resolved, "r", encoding="utf-8") as f:
            data.resolved_yaml = f.read()
    return data
