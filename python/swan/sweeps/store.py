"""Where a sweep's rows go: the CSV cells, :class:`SweepResult`, and the output directory
(sweep.json, rows.csv appended row by row, sweep_summary.json, rows.parquet), read back by
:func:`read_sweep` and checked before a resume (docs/sweeps.md, "Outputs")."""
from __future__ import annotations

import csv
import io
import json
import math
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from .plan import SweepPlan
from .spec import _show


class SweepDirError(ValueError):
    """The output directory holds a different sweep (resume refused) or is not usable."""


# ---- rows and CSV cells -----------------------------------------------------------------------

def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        # Shortest text that reads back to the same double; a value a row does not have (an
        # invalid or failed run's metrics) is an empty cell, read back as nan: no output file
        # holds nan or inf (docs/reliability.md).
        return repr(v) if math.isfinite(v) else ""
    return str(v)


def _parse(s: str, kind: str) -> Any:
    if kind == "str":
        return s
    if kind == "float":
        return float(s) if s != "" else float("nan")
    if kind == "int":
        return int(s) if s != "" else None
    if kind == "bool":
        if s not in ("true", "false"):
            raise ValueError(f"expected true or false, got {s!r}")
        return s == "true"
    return s


def _one_line(text: str) -> str:
    return " | ".join(part.strip() for part in str(text).splitlines() if part.strip())

# ---- results ----------------------------------------------------------------------------------

class SweepResult:
    """Rows of a sweep, sorted by row index.

    Attributes:
        rows: list of dicts, one per run (keys = :attr:`columns`).
        columns: column names in CSV order: row, the parameter columns (a vector key ``k`` gives
            ``k[0]``, ``k[1]``, ...; a direction spec adds ``k[magnitude]``), the derived seeds,
            status, success, every metric, sim_time, message, failed_criteria, wall_time.
        spec: the content of sweep.json.
        stats: how it ran (workers, wall time, runs/s, rows resumed); the content of
            sweep_summary.json.
        out_dir: the output directory, or None.
    """

    def __init__(self, rows: List[Dict[str, Any]], columns: List[str], spec: Dict[str, Any],
                 stats: Optional[Dict[str, Any]] = None, out_dir: Optional[str] = None):
        self.rows = sorted(rows, key=lambda r: r["row"])
        self.columns = list(columns)
        self.spec = spec
        self.stats = dict(stats or {})
        self.out_dir = out_dir

    def __len__(self) -> int:
        return len(self.rows)

    def __repr__(self) -> str:
        return f"<swan.SweepResult {len(self.rows)} rows, success rate {self.success_rate():.3g}>"

    def column(self, name: str) -> np.ndarray:
        """One column as a numpy array (float64 for numbers, bool for success, object for text)."""
        if name not in self.columns:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}")
        vals = [r.get(name) for r in self.rows]
        kind = _kind_of_column(self.spec, name)
        if kind == "bool":
            return np.array(vals, dtype=bool)
        if kind in ("float", "int"):
            return np.array([np.nan if v is None else v for v in vals], dtype=np.float64 if kind == "float" else None)
        return np.array(vals, dtype=object)

    def success_rate(self) -> float:
        return float(np.mean([bool(r["success"]) for r in self.rows])) if self.rows else float("nan")

    def status_counts(self) -> Dict[str, int]:
        out: Dict[str, int] = {}
        for r in self.rows:
            out[r["status"]] = out.get(r["status"], 0) + 1
        return dict(sorted(out.items()))

    def percentiles(self, metric: str, q: Sequence[float] = (5, 50, 95)) -> Dict[str, float]:
        """Percentiles of a metric over the rows where it is finite (numpy's linear method)."""
        x = self.column(metric)
        x = x[np.isfinite(x)]
        out = {f"p{g:g}": float(np.percentile(x, g)) if x.size else float("nan") for g in q}
        out["max"] = float(x.max()) if x.size else float("nan")
        out["finite"] = int(x.size)
        return out

    def to_csv(self, path: Union[str, "os.PathLike[str]"]) -> str:
        """Writes the rows (sorted by row index) as CSV; returns the path."""
        path = os.fspath(path)
        with open(path, "w", encoding="utf-8", newline="") as f:
            f.write(_csv_text(self.columns, self.rows))
        return path

    def dataframe(self) -> Any:
        """The rows as a pandas DataFrame (pandas is optional)."""
        try:
            import pandas as pd  # type: ignore[import-not-found]
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("SweepResult.dataframe() needs pandas, which is not installed; "
                              "use SweepResult.column(name) instead") from e
        return pd.DataFrame({c: self.column(c) for c in self.columns})


def _kind_of_column(spec: Mapping[str, Any], name: str) -> str:
    kinds = spec.get("column_kinds") or {}
    return kinds.get(name, "str")


def _csv_text(columns: Sequence[str], rows: Iterable[Mapping[str, Any]], header: bool = True) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    if header:
        w.writerow(columns)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in columns])
    return buf.getvalue()


def _make_row(plan: SweepPlan, cells: Dict[str, Any], res: Dict[str, Any]) -> Dict[str, Any]:
    """The CSV-shaped row of a result (the same values a re-read of rows.csv gives)."""
    row = dict(cells)
    row["status"] = res["status"]
    row["success"] = bool(res["success"])
    metrics = res.get("metrics") or {}
    for m in plan.metric_columns:
        row[m] = metrics.get(m, float("nan"))
    row["sim_time"] = res["sim_time"]
    message = _one_line(res.get("message", ""))
    extra = [m for m in metrics if m not in plan.metric_units]
    if extra:  # a metric the base scenario does not have (the row changed the mission type)
        message = (message + " | " if message else "") + "metrics not in the columns: " + ", ".join(extra)
    row["message"] = message
    row["failed_criteria"] = "; ".join(res.get("failed_criteria") or [])
    row["wall_time"] = float(res["wall_time"])
    return _normalise(row, plan.columns, plan.kinds)


def _normalise(row: Mapping[str, Any], columns: Sequence[str], kinds: Mapping[str, str]) -> Dict[str, Any]:
    return {c: _parse(_cell(row.get(c)), kinds.get(c, "str")) for c in columns}


# ---- output directory -------------------------------------------------------------------------

ROWS_CSV = "rows.csv"
SWEEP_JSON = "sweep.json"
SUMMARY_JSON = "sweep_summary.json"
ROWS_PARQUET = "rows.parquet"

# Entries of sweep.json that must agree for --resume (the others describe, they do not decide).
_MATCH_KEYS = ("format", "swan_version", "base_yaml", "parameters", "n", "seed", "seed_keys", "columns")


def _write_atomic(path: str, text: str) -> None:
    tmp = path + ".tmp"
    try:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:  # an error or a stop signal: no half-written sibling stays behind
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise


def _json_round(x: Any) -> Any:
    return json.loads(json.dumps(x, allow_nan=True))


def _check_resume(out: str, spec: Dict[str, Any]) -> None:
    path = os.path.join(out, SWEEP_JSON)
    try:
        with open(path, "r", encoding="utf-8") as f:
            old = json.load(f)
    except (OSError, ValueError) as e:
        raise SweepDirError(f"{path}: cannot be read ({e}); it is not a sweep this version can resume") from e
    new = _json_round(spec)
    diffs = []
    for k in _MATCH_KEYS:
        if old.get(k) != new.get(k):
            if k in ("base_yaml",):
                diffs.append(f"{k}: the base scenario differs (resolved YAML)")
            else:
                diffs.append(f"{k}: {_show(old.get(k))} in the directory, {_show(new.get(k))} now")
    if diffs:
        raise SweepDirError(f"{path}: the directory holds a different sweep; not resuming:\n  " + "\n  ".join(diffs)
                            + "\nChoose another --out directory, or repeat the sweep as it was specified.")


def _read_done(out: str, plan: SweepPlan) -> List[Dict[str, Any]]:
    """Rows already in DIR/rows.csv, sorted (a last line cut off by a kill is left out)."""
    path = os.path.join(out, ROWS_CSV)
    if not os.path.exists(path):
        return []
    with open(path, "r", encoding="utf-8", newline="") as f:
        text = f.read()
    if not text:
        return []
    complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
    records = list(csv.reader(io.StringIO(complete)))
    if not records or records[0] != plan.columns:
        raise SweepDirError(f"{path}: its header is not the sweep's columns; not resuming")
    rows: Dict[int, Dict[str, Any]] = {}
    for k, rec in enumerate(records[1:], start=2):
        if len(rec) != len(plan.columns):
            if k == len(records):  # a record cut short by a kill: run it again
                break
            raise SweepDirError(f"{path}:{k}: {len(rec)} fields, the header has {len(plan.columns)}; not resuming")
        try:
            row = {c: _parse(v, plan.kinds.get(c, "str")) for c, v in zip(plan.columns, rec)}
        except ValueError as e:
            raise SweepDirError(f"{path}:{k}: {e}; not resuming") from e
        i = row["row"]
        if not isinstance(i, int) or not 0 <= i < plan.total:
            raise SweepDirError(f"{path}:{k}: row {rec[0]!r} is not in 0..{plan.total - 1}; not resuming")
        rows.setdefault(i, row)
    return [rows[i] for i in sorted(rows)]


class _RowWriter:
    """Appends rows to DIR/rows.csv as they finish (one header, flushed after every row)."""

    def __init__(self, path: str, columns: Sequence[str]):
        new = not os.path.exists(path) or os.path.getsize(path) == 0
        self._f = open(path, "a", encoding="utf-8", newline="")
        self._columns = list(columns)
        if new:
            self._f.write(_csv_text(self._columns, [], header=True))
            self._f.flush()

    def write(self, row: Mapping[str, Any]) -> None:
        self._f.write(_csv_text(self._columns, [row], header=False))
        self._f.flush()

    def close(self) -> None:
        self._f.close()


def _plot_files(out_dir: str) -> List[str]:
    """PNG files swan.sweep_plot wrote into a sweep directory (removed when it is overwritten)."""
    try:
        names = os.listdir(out_dir)
    except OSError:
        return []
    return [n for n in names if n.endswith(".png") and (n.startswith(("hist_", "scatter_")) or n == "success_rate.png")]

def _json_safe(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):  # a statistic without a value (no fresh run to time) is left out, never null
        return {k: _json_safe(v) for k, v in x.items() if not (isinstance(v, float) and not math.isfinite(v))}
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    return x


def _write_parquet(out_dir: str, result: SweepResult) -> Optional[str]:
    """DIR/rows.parquet when pyarrow imports (it is optional); None otherwise."""
    try:
        import pyarrow as pa  # type: ignore[import-not-found]
        import pyarrow.parquet as pq  # type: ignore[import-not-found]
    except ImportError:
        return None
    table = pa.table({c: list(result.column(c)) for c in result.columns})
    path = os.path.join(out_dir, ROWS_PARQUET)
    pq.write_table(table, path)
    return path


def read_sweep(out_dir: Union[str, "os.PathLike[str]"]) -> SweepResult:
    """Reads a sweep directory (sweep.json, rows.csv, sweep_summary.json if present)."""
    out_dir = os.fspath(out_dir)
    with open(os.path.join(out_dir, SWEEP_JSON), "r", encoding="utf-8") as f:
        spec = json.load(f)
    columns = spec.get("columns") or []
    kinds = spec.get("column_kinds") or {}
    rows: List[Dict[str, Any]] = []
    path = os.path.join(out_dir, ROWS_CSV)
    if os.path.exists(path):
        with open(path, "r", encoding="utf-8", newline="") as f:
            records = list(csv.reader(f))
        if records and records[0] != columns:
            raise ValueError(f"{path}: its header is not the columns of sweep.json")
        for k, rec in enumerate(records[1:], start=2):
            if len(rec) != len(columns):
                continue  # a line cut short while the sweep was running
            rows.append({c: _parse(v, kinds.get(c, "str")) for c, v in zip(columns, rec)})
    stats: Dict[str, Any] = {}
    sp = os.path.join(out_dir, SUMMARY_JSON)
    if os.path.exists(sp):
        with open(sp, "r", encoding="utf-8") as f:
            stats = json.load(f)
    return SweepResult(rows, columns, spec, stats, out_dir)
