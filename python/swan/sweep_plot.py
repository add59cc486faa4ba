"""Plots of a sweep directory: ``python3 -m swan.sweep_plot DIR [--out OUT_DIR]``.

DIR is what :func:`swan.sweep` (or ``swan sweep``) writes: sweep.json and rows.csv. For every
metric of interest (sweep.json ``metrics``) this draws, with matplotlib's headless Agg backend:

* ``hist_<metric>.png`` (800×500 px): histogram of the metric over the rows where it is finite,
  successes and failures stacked, with the base scenario's criterion as a dashed line;
* ``scatter_<metric>.png`` (500 px per swept parameter × 450 px): the metric against each swept
  parameter, green for rows that succeeded, red for the others;

and once:

* ``success_rate.png`` (500 px per parameter × 450 px): the fraction of successful rows in bins of
  each swept parameter (ten equal-width bins, or one bin per value when a parameter takes at most
  twelve values), with the 95 % Wilson interval and the row count of every bin.

The swept parameters are the columns sweep.json marks as primary: the random components of a
vector, the magnitude of a direction spec, the gridded values that change.
"""
from __future__ import annotations

import argparse
import math
import os
import re
import sys
from typing import Any, Dict, Iterable, List, Optional, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plot import LEGEND_FONTSIZE, cli_action, no_data, save_figure  # noqa: E402
from .sweeps import SweepResult, read_sweep  # noqa: E402

DPI = 100
HIST_SIZE_IN = (8.0, 5.0)
PANEL_IN = (5.0, 4.5)  # one parameter's panel in the scatter and success-rate figures
SUCCESS = "#1a9641"
FAILURE = "#d7191c"


def file_stem(name: str) -> str:
    """A column name as part of a file name: ``environment.current[magnitude]`` →
    ``environment.current_magnitude``."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_")


def primary_columns(res: SweepResult) -> List[str]:
    """The swept parameter columns worth plotting against (numeric ones only)."""
    cols = [c["name"] for c in res.spec.get("parameter_columns", []) if c.get("primary")]
    kinds = res.spec.get("column_kinds", {})
    return [c for c in cols if kinds.get(c) in ("float", "int")]


def metrics_of_interest(res: SweepResult) -> List[str]:
    return [m for m in res.spec.get("metrics", []) if m in res.columns]


def criteria(res: SweepResult) -> Dict[str, float]:
    """The base scenario's criteria (metric → limit) from sweep.json's resolved YAML."""
    try:
        import yaml
        tree = yaml.safe_load(res.spec.get("base_yaml", "")) or {}
    except Exception:  # noqa: BLE001 - a plot without the line is still a plot
        return {}
    crit = tree.get("criteria") or {}
    return {k: float(v) for k, v in crit.items() if isinstance(v, (int, float)) and v > 0}


def _unit(res: SweepResult, metric: str) -> str:
    u = res.spec.get("metric_units", {}).get(metric, "")
    return f" [{u}]" if u else ""


def param_label(res: SweepResult, column: str) -> str:
    """Axis label of a parameter column with its unit from the scenario key reference:
    ``environment.current[magnitude]`` → ``environment.current magnitude [m/s]``."""
    key = next((c.get("key", column) for c in res.spec.get("parameter_columns", []) if c.get("name") == column),
               column)
    suffix = column[len(key):] if column.startswith(key) else ""
    part = suffix.strip("[]")
    text = key + (f" {part}" if part and not part.isdigit() else (f" [{part}]" if part else ""))
    try:
        from .core import scenario_keys
        unit = scenario_keys().get(key, {}).get("unit", "")
    except Exception:  # noqa: BLE001 - a label without a unit is still a label
        unit = ""
    return text + (f" [{unit}]" if unit else "")


def wilson(k: int, n: int, z: float = 1.959964) -> Tuple[float, float]:
    """95 % Wilson score interval of a proportion k/n."""
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def bins_of(x: np.ndarray, nbins: int = 10, max_discrete: int = 12) -> Tuple[np.ndarray, List[Tuple[float, float]], bool]:
    """Bin index of every finite x, the bins' (lo, hi), and whether the bins are single values."""
    finite = x[np.isfinite(x)]
    values = np.unique(finite)
    if values.size <= max_discrete:
        idx = np.searchsorted(values, x)
        idx[~np.isfinite(x)] = -1
        return idx, [(float(v), float(v)) for v in values], True
    lo, hi = float(finite.min()), float(finite.max())
    edges = np.linspace(lo, hi, nbins + 1)
    idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, nbins - 1)
    idx[~np.isfinite(x)] = -1
    return idx, [(float(edges[k]), float(edges[k + 1])) for k in range(nbins)], False


def success_by_bin(x: np.ndarray, ok: np.ndarray, nbins: int = 10, max_discrete: int = 12) -> List[Dict[str, Any]]:
    """Per bin of x: lo, hi, centre, n, successes, rate and its Wilson interval (one bin per
    value when x takes at most ``max_discrete`` values)."""
    idx, edges, discrete = bins_of(x, nbins, max_discrete)
    out = []
    for k, (lo, hi) in enumerate(edges):
        sel = idx == k
        n, s = int(sel.sum()), int(ok[sel].sum())
        a, b = wilson(s, n)
        out.append({"lo": lo, "hi": hi, "centre": lo if discrete else 0.5 * (lo + hi), "n": n, "successes": s,
                    "rate": s / n if n else float("nan"), "ci_lo": a, "ci_hi": b, "discrete": discrete})
    return out


def draw_hist(ax, res: SweepResult, metric: str, bins: int = 30) -> None:
    """Histogram of one metric: successes and failures stacked; the criterion dashed."""
    x = res.column(metric)
    ok = res.column("success")
    fin = np.isfinite(x)
    if not fin.any():
        no_data(ax, f"{metric}: no finite values")
        return
    xs, xf = x[fin & ok], x[fin & ~ok]
    ax.hist([xs, xf], bins=bins, stacked=True, color=[SUCCESS, FAILURE],
            label=[f"success ({xs.size})", f"failure ({xf.size})"])
    limit = criteria(res).get(metric)
    if limit is not None:
        ax.axvline(limit, color="k", ls="--", lw=1.0, label=f"criterion {limit:g}")
    missing = int((~fin).sum())
    ax.set_xlabel(metric + _unit(res, metric))
    ax.set_ylabel("rows")
    ax.set_title(f"{metric}: {int(fin.sum())} of {len(x)} rows" + (f" ({missing} without a value)" if missing else ""),
                 fontsize=11)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=LEGEND_FONTSIZE)


def _log_if_wide(ax, y: np.ndarray) -> None:
    y = y[np.isfinite(y)]
    if y.size and y.min() > 0 and y.max() / y.min() > 100:
        ax.set_yscale("log")


def draw_scatter(ax, res: SweepResult, metric: str, param: str) -> None:
    """One metric against one swept parameter, coloured by success."""
    x, y, ok = res.column(param), res.column(metric), res.column("success")
    fin = np.isfinite(x) & np.isfinite(y)
    if not fin.any():
        no_data(ax, f"{metric} vs {param}: no finite points")
        return
    ax.scatter(x[fin & ok], y[fin & ok], s=12, color=SUCCESS, label=f"success ({int((fin & ok).sum())})")
    ax.scatter(x[fin & ~ok], y[fin & ~ok], s=12, color=FAILURE, marker="x", label=f"failure ({int((fin & ~ok).sum())})")
    limit = criteria(res).get(metric)
    if limit is not None:
        ax.axhline(limit, color="k", ls="--", lw=1.0, label=f"criterion {limit:g}")
    _log_if_wide(ax, y[fin])
    missing = int((~fin).sum())
    ax.set_xlabel(param_label(res, param))
    ax.set_ylabel(metric + _unit(res, metric))
    ax.set_title(f"{metric} vs {param}" + (f"\n({missing} rows without a value not drawn)" if missing else ""), fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=LEGEND_FONTSIZE)


def draw_success_rate(ax, res: SweepResult, param: str, nbins: int = 10) -> None:
    """Success rate in bins of a parameter, with 95 % Wilson intervals and counts."""
    x, ok = res.column(param), res.column("success")
    table = [b for b in success_by_bin(x, ok, nbins) if b["n"] > 0]
    if not table:
        no_data(ax, f"{param}: no finite values")
        return
    c = np.array([b["centre"] for b in table])
    r = np.array([b["rate"] for b in table])
    err = np.array([[b["rate"] - b["ci_lo"] for b in table], [b["ci_hi"] - b["rate"] for b in table]])
    width = (0.8 * (table[0]["hi"] - table[0]["lo"]) if not table[0]["discrete"]
             else 0.6 * (np.min(np.diff(c)) if c.size > 1 else 1.0))
    ax.bar(c, r, width=width, color="#4575b4", alpha=0.75, label="success rate")
    ax.errorbar(c, r, yerr=err, fmt="none", ecolor="k", capsize=3, lw=1.0, label="95 % Wilson interval")
    for b in table:
        ax.text(b["centre"], min(1.02, b["ci_hi"] + 0.02), str(b["n"]), ha="center", va="bottom", fontsize=7)
    ax.plot([], [], ls="none", label="numbers: rows per bin")
    # The legend sits in a band above rate 1 that no bar reaches, so it never hides one.
    ax.set_ylim(0, 1.5)
    ax.set_yticks(np.linspace(0.0, 1.0, 6))
    ax.set_xlabel(param_label(res, param))
    ax.set_ylabel("fraction of rows that succeeded")
    ax.set_title(f"success rate vs {param}", fontsize=10)
    ax.grid(True, alpha=0.3, axis="y")
    ax.legend(fontsize=LEGEND_FONTSIZE, loc="upper center", ncol=2, frameon=False)


def _panels(k: int):
    fig, axes = plt.subplots(1, max(k, 1), figsize=(PANEL_IN[0] * max(k, 1), PANEL_IN[1]), dpi=DPI, squeeze=False)
    return fig, list(axes[0])


def sweep_figures(res: SweepResult) -> List[Tuple[str, str, Any]]:
    """(file stem, title, Figure) of every plot of a sweep."""
    figs: List[Tuple[str, str, Any]] = []
    params = primary_columns(res)
    name = os.path.basename(os.path.normpath(res.out_dir)) if res.out_dir else "sweep"
    for m in metrics_of_interest(res):
        fig, ax = plt.subplots(figsize=HIST_SIZE_IN, dpi=DPI)
        draw_hist(ax, res, m)
        fig.tight_layout()
        figs.append((f"hist_{file_stem(m)}", f"{name}: histogram of {m}", fig))
        if params:
            fig, axes = _panels(len(params))
            for ax, p in zip(axes, params):
                draw_scatter(ax, res, m, p)
            fig.tight_layout()
            figs.append((f"scatter_{file_stem(m)}", f"{name}: {m} against the swept parameters", fig))
    if params:
        fig, axes = _panels(len(params))
        for ax, p in zip(axes, params):
            draw_success_rate(ax, res, p)
        fig.tight_layout()
        figs.append(("success_rate", f"{name}: success rate against the swept parameters", fig))
    return figs


def write_sweep_plots(sweep_dir: str, out_dir: Optional[str] = None) -> List[str]:
    """Draws every plot of a sweep directory into out_dir (default: the sweep directory); returns
    the PNG paths. Raises FileNotFoundError when sweep.json is missing."""
    if not os.path.exists(os.path.join(sweep_dir, "sweep.json")):
        raise FileNotFoundError(f"{sweep_dir}: no sweep.json (not a sweep directory)")
    res = read_sweep(sweep_dir)
    if not res.rows:
        raise FileNotFoundError(f"{sweep_dir}: rows.csv has no rows")
    out_dir = out_dir or sweep_dir
    os.makedirs(out_dir, exist_ok=True)
    return [save_figure(fig, os.path.join(out_dir, stem + ".png")) for stem, _, fig in sweep_figures(res)]


def main(argv: Optional[Iterable[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swan.sweep_plot",
                                 description="Histogram, scatter and success-rate plots of a sweep directory.")
    ap.add_argument("dir", help="sweep directory (sweep.json, rows.csv)")
    ap.add_argument("--out", help="directory for the PNG files (default: DIR)")
    args = ap.parse_args(list(argv) if argv is not None else None)
    paths, code = cli_action("sweep_plot", lambda: write_sweep_plots(args.dir, args.out))
    if paths is None:
        return code
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
