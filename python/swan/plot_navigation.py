"""The navigation figure of one run (:func:`navigation_figure`): estimate vs truth, the water
current, and the nav_health bits with stale aids and gate rejections shaded; and the statistics
and spans it is drawn from. :mod:`swan.plot` re-exports these names."""
from __future__ import annotations

import re
from typing import Any, Dict, List, Optional, Tuple

import matplotlib

matplotlib.use("Agg")  # headless: never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plot_base import (LEGEND_FONTSIZE, PANEL_DPI, TITLE_FONTSIZE, as_run, deg, finish_axes, no_data,  # noqa: E402
                        plot_series)
from .rundata import RunData  # noqa: E402


NAV_SIZE_IN = (12.0, 13.0)
"""navigation.png is NAV_SIZE_IN × PANEL_DPI = 1200 × 1300 pixels."""

NAV_ERROR_COLUMNS = ("x_err", "y_err", "z_err", "u_err", "v_err", "w_err",
                     "heading_err", "pitch_err", "roll_err",
                     "current_x_err", "current_y_err", "current_z_err")
"""Estimate − truth columns of telemetry.csv (docs/telemetry.md); angles wrapped to (−π, π]."""

# nav_health bits (include/swan/sim/telemetry.hpp, docs/navigation.md), in lane order.
NAV_HEALTH_BITS = ((1, "DVL stale"), (2, "fix stale"), (4, "depth stale"), (8, "AHRS stale"),
                   (16, "fix rejected (gate)"), (32, "DVL rejected"), (64, "not initialised"))
NAV_STALE_MASK = 1 | 2 | 4 | 8 | 64     # an aid is stale / the filter is not running yet
NAV_REJECT_MASK = 16 | 32               # the gate rejected the last fix / DVL sample


def navigation_skip_reason(run: RunData) -> Optional[str]:
    """Why a run has no navigation figure, or None when it has one to draw.

    A run needs the ``*_err`` columns (telemetry of an older swan has none) and at least one
    non-zero error: with the ``ideal`` sensor profile the estimate is the truth, every error is
    exactly 0, and a figure would only show flat lines.
    """
    missing = [c for c in NAV_ERROR_COLUMNS if c not in run.telemetry]
    if missing:
        if len(missing) == len(NAV_ERROR_COLUMNS):
            return "telemetry.csv has no navigation columns (x_err ... current_z_err; written by an older swan)"
        return "telemetry.csv lacks the navigation columns " + ", ".join(missing)
    if not run.has("t", *NAV_ERROR_COLUMNS):
        return "telemetry.csv has no rows"
    if all(np.all(run.telemetry[c] == 0.0) for c in NAV_ERROR_COLUMNS):
        return ("the navigation estimate equals the truth "
                "(every *_err column is exactly 0, as with sensors.profile ideal)")
    return None


def _finite(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64)
    return a[np.isfinite(a)]


def _rms_max(a: np.ndarray) -> Tuple[float, float]:
    """(RMS, max |a|) over the finite values; (nan, nan) when there are none."""
    f = _finite(a)
    if f.size == 0:
        return float("nan"), float("nan")
    return float(np.sqrt(np.mean(f * f))), float(np.max(np.abs(f)))


def navigation_stats(run: RunData) -> Dict[str, float]:
    """RMS and max, over the telemetry rows, of the navigation errors (estimate − truth).

    Keys ``{position, velocity, heading, current}_{rms, max}``: position is the norm of
    (x_err, y_err, z_err) [m], velocity of (u_err, v_err, w_err) [m/s], current of
    (current_x_err, current_y_err, current_z_err) [m/s], heading is |heading_err| [deg].
    A group whose columns are missing gives nan.
    """
    tel = run.telemetry
    out: Dict[str, float] = {}
    groups = (("position", ("x_err", "y_err", "z_err"), 1.0),
              ("velocity", ("u_err", "v_err", "w_err"), 1.0),
              ("heading", ("heading_err",), float(np.rad2deg(1.0))),
              ("current", ("current_x_err", "current_y_err", "current_z_err"), 1.0))
    for key, cols, scale in groups:
        if all(c in tel for c in cols):
            norm = np.sqrt(sum(np.asarray(tel[c], dtype=np.float64) ** 2 for c in cols)) * scale
            out[f"{key}_rms"], out[f"{key}_max"] = _rms_max(norm)
        else:
            out[f"{key}_rms"] = out[f"{key}_max"] = float("nan")
    return out


def sensor_profile(run: RunData) -> Optional[str]:
    """sensors.profile from the run's scenario.resolved.yaml (None when it does not say)."""
    if not run.resolved_yaml:
        return None
    m = re.search(r"^sensors:[^\n]*\n((?:[ \t]+[^\n]*\n|[ \t]*\n)*)", run.resolved_yaml + "\n", re.M)
    if not m:
        return None
    p = re.search(r"^[ \t]{1,4}profile:[ \t]*['\"]?([A-Za-z0-9_]+)", m.group(1), re.M)
    return p.group(1) if p else None


def health_spans(t: np.ndarray, mask: np.ndarray) -> List[Tuple[float, float]]:
    """Runs of True in ``mask`` as (start, width) in time; a row holds from its t to the next."""
    t = np.asarray(t, dtype=np.float64)
    mask = np.asarray(mask, dtype=bool)
    if t.size == 0 or not mask.any():
        return []
    steps = np.diff(t)
    last_dt = float(np.median(steps)) if steps.size else 0.0
    ends_t = np.append(t[1:], t[-1] + last_dt)
    m = mask.astype(np.int8)
    edges = np.diff(np.concatenate(([0], m, [0])))
    starts = np.nonzero(edges == 1)[0]
    stops = np.nonzero(edges == -1)[0] - 1          # index of the last True row of each run
    return [(float(t[a]), float(ends_t[b] - t[a])) for a, b in zip(starts, stops)]


def _health_masks(tel: Dict[str, np.ndarray]) -> Tuple[np.ndarray, np.ndarray]:
    """(stale, rejected) row masks from nav_health (all False when it is absent or NaN)."""
    if "nav_health" not in tel:
        n = tel["t"].size if "t" in tel else 0
        return np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    h = np.asarray(tel["nav_health"], dtype=np.float64)
    bits = np.where(np.isfinite(h), h, 0.0).astype(np.int64)
    return (bits & NAV_STALE_MASK) != 0, (bits & NAV_REJECT_MASK) != 0


def _visible(spans: List[Tuple[float, float]], xlim) -> List[Tuple[float, float]]:
    """Spans widened to at least 0.25 % of the time axis, so that a one-row event shows."""
    if xlim is None:
        return spans
    least = 0.0025 * (xlim[1] - xlim[0])
    return [(a, max(w, least)) for a, w in spans]


def _shade(ax, spans_stale, spans_rejected) -> None:
    """Shades stale (grey) and rejected (red) spans behind the curves, keeping the y limits."""
    if not spans_stale and not spans_rejected:
        return
    lo, hi = ax.get_ylim()
    if spans_stale:
        ax.broken_barh(spans_stale, (lo, hi - lo), facecolors="0.6", alpha=0.25, zorder=0, lw=0)
    if spans_rejected:
        ax.broken_barh(spans_rejected, (lo, hi - lo), facecolors="C3", alpha=0.25, zorder=0, lw=0)
    ax.set_ylim(lo, hi)


def navigation_figure(run: Any):
    """Navigation estimate vs truth of one run as a matplotlib Figure (fixed size NAV_SIZE_IN).

    Rows: position error x/y/z and velocity error u/v/w; attitude error heading/pitch/roll [deg]
    and the norms; estimated (solid) vs true (dashed) water current per world component; the
    nav_health bits as lanes. Spans where an aid was stale (or the filter not initialised) are
    shaded grey on every time axis, spans where the gate rejected a fix or a DVL sample red.
    Missing columns give a "no data" axis, never an exception.
    """
    from matplotlib.gridspec import GridSpec

    run = as_run(run)
    tel = run.telemetry
    fig = plt.figure(figsize=NAV_SIZE_IN, dpi=PANEL_DPI)
    gs = GridSpec(4, 6, figure=fig, height_ratios=(1.0, 1.0, 0.9, 0.75))
    profile = sensor_profile(run)
    fig.suptitle(f"{run.name}: navigation estimate vs truth"
                 + (f" (sensors.profile {profile})" if profile else "") + f", status {run.status}", fontsize=13)
    stats = navigation_stats(run)
    t = tel.get("t", np.empty(0))
    stale, rejected = _health_masks(tel)
    time_axes: List[Any] = []
    tf = _finite(t)
    xlim = (float(tf[0]), float(tf[-1]) if tf[-1] > tf[0] else float(tf[0]) + 1.0) if tf.size else None
    spans_stale = _visible(health_spans(t, stale), xlim)
    spans_rejected = _visible(health_spans(t, rejected), xlim)

    def rms_max_text(key: str, unit: str) -> str:
        r, m = stats.get(f"{key}_rms", float("nan")), stats.get(f"{key}_max", float("nan"))
        return f"RMS {r:.3g}, max {m:.3g} {unit}" if np.isfinite(r) else "no data"

    ident = lambda a: np.asarray(a, dtype=np.float64)  # noqa: E731
    _error_axes(fig.add_subplot(gs[0, 0:3]), tel, ["x_err", "y_err", "z_err"], ["x", "y", "z"], ident, "error [m]",
                f"Position error, world axes (|e| {rms_max_text('position', 'm')})", time_axes)
    _error_axes(fig.add_subplot(gs[0, 3:6]), tel, ["u_err", "v_err", "w_err"], ["u", "v", "w"], ident,
                "error [m/s]", f"Velocity error, body axes (|e| {rms_max_text('velocity', 'm/s')})", time_axes)
    _error_axes(fig.add_subplot(gs[1, 0:3]), tel, ["heading_err", "pitch_err", "roll_err"],
                ["heading φ", "pitch ψ", "roll ϑ"], deg, "error [deg]",
                f"Attitude error (heading {rms_max_text('heading', 'deg')})", time_axes)
    _current_error_axes(fig.add_subplot(gs[1, 3:6]), run,
                        f"Current error, world axes (|e| {rms_max_text('current', 'm/s')})", time_axes)
    for k, axis in enumerate(("x", "y", "z")):
        _current_axes(fig.add_subplot(gs[2, 2 * k:2 * k + 2]), run, k, axis, time_axes)
    _health_axes(fig.add_subplot(gs[3, :]), run, xlim)

    for a in time_axes:
        _shade(a, spans_stale, spans_rejected)
        if xlim is not None:
            a.set_xlim(*xlim)
    _shading_legend(fig, spans_stale, spans_rejected)
    fig.tight_layout(rect=(0, 0.025, 1, 0.97))
    return fig


def _error_axes(ax, tel: Dict[str, np.ndarray], cols: List[str], labels: List[str], convert, ylabel: str,
                title: str, time_axes: List[Any]) -> None:
    """Errors of a group of columns against t, with the zero line."""
    if plot_series(ax, tel, cols, [None] * len(cols), labels, convert=convert):
        ax.axhline(0.0, color="0.5", lw=0.8)
        finish_axes(ax, "t [s]", ylabel, title, loc="upper right", ncol=len(cols))
        time_axes.append(ax)
    else:
        no_data(ax, "no " + "/".join(cols) + " columns")
        ax.set_title(title, fontsize=TITLE_FONTSIZE)


def _current_error_axes(ax, run: RunData, title: str, time_axes: List[Any]) -> None:
    """The error of the estimated water current, per world component (any that is there)."""
    t = run.telemetry.get("t", np.empty(0))
    drawn = False
    for k, (col, lab) in enumerate((("current_x_err", "X0"), ("current_y_err", "Y0"), ("current_z_err", "Z0"))):
        if run.has("t", col):
            ax.plot(t, run.telemetry[col], color=f"C{k}", lw=1.2, label=lab)
            drawn = True
    if drawn:
        ax.axhline(0.0, color="0.5", lw=0.8)
        finish_axes(ax, "t [s]", "error [m/s]", title, loc="upper right", ncol=3)
        time_axes.append(ax)
    else:
        no_data(ax, "no current_*_err columns")
        ax.set_title(title, fontsize=TITLE_FONTSIZE)


def _current_axes(ax, run: RunData, k: int, axis: str, time_axes: List[Any]) -> None:
    """Estimated vs true water current along one world axis."""
    tel = run.telemetry
    true_c, est_c = f"current_{axis}", f"current_{axis}_est"
    title = f"Current along {axis.upper()}0: estimate vs truth"
    if run.has("t", true_c, est_c):
        ax.plot(tel["t"], tel[est_c], color=f"C{k}", lw=1.4, label="estimate")
        ax.plot(tel["t"], tel[true_c], color="k", lw=1.0, ls="--", label="truth")
        finish_axes(ax, "t [s]", "current [m/s]", title)
        time_axes.append(ax)
    else:
        no_data(ax, f"no {true_c}/{est_c} columns")
        ax.set_title(title, fontsize=TITLE_FONTSIZE)


def _health_axes(ax, run: RunData, xlim) -> None:
    """The nav_health bits as lanes: grey where an aid is stale, red where the gate rejected."""
    if not run.has("t", "nav_health"):
        no_data(ax, "no nav_health column")
        ax.set_title("Navigation health", fontsize=11)
        return
    t = run.telemetry["t"]
    h = np.asarray(run.telemetry["nav_health"], dtype=np.float64)
    bits = np.where(np.isfinite(h), h, 0.0).astype(np.int64)
    for lane, (bit, label) in enumerate(NAV_HEALTH_BITS):
        spans = _visible(health_spans(t, (bits & bit) != 0), xlim)
        color = "C3" if bit & NAV_REJECT_MASK else "0.35"
        if spans:
            ax.broken_barh(spans, (lane - 0.38, 0.76), facecolors=color, lw=0)
    ax.set_yticks(range(len(NAV_HEALTH_BITS)))
    ax.set_yticklabels([f"{label} ({bit})" for bit, label in NAV_HEALTH_BITS], fontsize=8)
    ax.set_ylim(-0.6, len(NAV_HEALTH_BITS) - 0.4)
    ax.invert_yaxis()
    if xlim is not None:
        ax.set_xlim(*xlim)
    ax.set_xlabel("t [s]")
    ax.grid(True, axis="x", alpha=0.3)
    n_bad = int(np.count_nonzero(bits))
    ax.set_title("Navigation health (nav_health bits; " +
                 (f"{n_bad} of {bits.size} rows flagged)" if n_bad else "no bit set in any row)"), fontsize=11)


def _shading_legend(fig, spans_stale, spans_rejected) -> None:
    """A legend of the shadings below the axes, for those that are drawn."""
    from matplotlib.patches import Patch

    handles = []
    if spans_stale:
        handles.append(Patch(facecolor="0.6", alpha=0.4, label="shaded: an aid stale / filter not initialised"))
    if spans_rejected:
        handles.append(Patch(facecolor="C3", alpha=0.4, label="shaded: fix or DVL sample rejected by the gate"))
    if handles:
        fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=LEGEND_FONTSIZE, frameon=False)
