"""The standard panel of one run: ``python3 -m swan.plot RUN_DIR [--out FILE]``.

Reads RUN_DIR/telemetry.csv and summary.json (written by ``swan run`` or :func:`swan.run_to_dir`)
and draws, with matplotlib's headless Agg backend, into RUN_DIR/panel.png:

* trajectory in the horizontal plane (X0 to the right, −Z0 up, so heading is counter-clockwise;
  docs/conventions.md),
* heading and pitch with their set-points,
* thrust-axis deflections δd, δr with their commands,
* motor (joint) angles θ1..3 with references, and motor voltages,
* roll.

When the run flew on a navigation estimate (sensors.profile ``exact`` or ``mems_nav``: some
``*_err`` column is non-zero), RUN_DIR/navigation.png too (:func:`navigation_figure`): position,
velocity and attitude errors (estimate − truth), estimated vs true water current, and the
``nav_health`` bits, with stale aids and gate rejections shaded. With the ``ideal`` profile
(every error exactly 0) or telemetry of an older swan without the navigation columns, it is not
written and one line on stderr says why. stdout lists the files written, one a line.

Angles are drawn in degrees; the files hold radians. The helpers here, and the one panel style
(:func:`finish_axes`, :data:`LEGEND_FONTSIZE`), are shared by :mod:`swan.report` and
:mod:`swan.sweep_plot`. Every figure function takes a :class:`swan.RunData`, a run directory or an
in-memory :class:`swan.Result` (:func:`as_run`).
"""
from __future__ import annotations

import argparse
import os
import re
import sys
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

import matplotlib

matplotlib.use("Agg")  # headless: never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .rundata import RunData, read_run  # noqa: E402

PANEL_SIZE_IN = (12.0, 13.0)
PANEL_DPI = 100
"""panel.png is PANEL_SIZE_IN × PANEL_DPI = 1200 × 1300 pixels."""

LEGEND_FONTSIZE = 9
TITLE_FONTSIZE = 11


def finish_axes(ax, xlabel: str, ylabel: str, title: str, legend: bool = True, loc: str = "best",
                ncol: int = 1) -> None:
    """The one panel style of every SWAN figure: labels with units, title, light grid, and a
    legend when something is labelled."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=TITLE_FONTSIZE)
    ax.grid(True, alpha=0.3)
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=LEGEND_FONTSIZE, loc=loc, ncol=ncol)


def as_run(source: Any) -> RunData:
    """A :class:`RunData` from a RunData (returned as is), a :class:`swan.Result` (its telemetry
    in memory, or read from its output directory) or a run directory path."""
    if isinstance(source, RunData):
        return source
    if hasattr(source, "run_data"):
        return source.run_data()
    if isinstance(source, (str, os.PathLike)):
        return load_run(os.fspath(source))
    raise TypeError(f"expected a RunData, a swan.Result or a run directory, got {type(source).__name__}")


def deg(a: np.ndarray) -> np.ndarray:
    """radians → degrees."""
    return np.rad2deg(np.asarray(a, dtype=np.float64))


def unwrapped_deg(a: np.ndarray) -> np.ndarray:
    """Angle series in degrees without ±180° jumps."""
    a = np.asarray(a, dtype=np.float64)
    if a.size == 0:
        return a
    finite = np.isfinite(a)
    out = a.copy()
    out[finite] = np.unwrap(a[finite])
    return np.rad2deg(out)


def plane(tel: Dict[str, np.ndarray]):
    """(ξ, ζ) = (X0, −Z0) of the telemetry positions [m] (math.md §1.1)."""
    return tel["x"], -tel["z"]


def no_data(ax, text: str) -> None:
    """Marks an axis that has nothing to show, with the reason."""
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, fontsize=10,
            color="0.35", wrap=True)
    ax.set_xticks([])
    ax.set_yticks([])


def plot_series(ax, tel: Dict[str, np.ndarray], names: Sequence[str], refs: Sequence[Optional[str]],
                labels: Sequence[str], convert=deg) -> bool:
    """Draws columns (solid) and their references (dashed, same colour) against t.

    Returns False (and draws nothing) when a required column is missing.
    """
    if "t" not in tel or any(n not in tel for n in names):
        return False
    t = tel["t"]
    for k, (n, r, lab) in enumerate(zip(names, refs, labels)):
        color = f"C{k}"
        ax.plot(t, convert(tel[n]), color=color, lw=1.4, label=lab)
        if r is not None and r in tel:
            ax.plot(t, convert(tel[r]), color=color, lw=1.0, ls="--", label=f"{lab} ref")
    return True


def draw_plane_trajectory(ax, tel: Dict[str, np.ndarray], label: str = "actual", color: str = "C0") -> None:
    """Trajectory in the horizontal plane with start and end markers."""
    xi, zeta = plane(tel)
    ax.plot(xi, zeta, color=color, lw=1.6, label=label)
    ax.plot(xi[:1], zeta[:1], "o", color=color, ms=5)
    ax.plot(xi[-1:], zeta[-1:], "s", color=color, ms=5)


def finish_plane_axes(ax, title: str) -> None:
    ax.set_aspect("equal", adjustable="datalim")
    finish_axes(ax, "X0 [m]", "−Z0 [m]", title)


def panel_figure(run: Any):
    """The standard 3×2 panel of one run as a matplotlib Figure (fixed size, see PANEL_SIZE_IN).
    ``run``: anything :func:`as_run` takes."""
    run = as_run(run)
    tel = run.telemetry
    fig, axes = plt.subplots(3, 2, figsize=PANEL_SIZE_IN, dpi=PANEL_DPI)
    status = run.status
    fig.suptitle(f"{run.name}: status {status}", fontsize=13)

    ax = axes[0, 0]
    if run.has("x", "z"):
        draw_plane_trajectory(ax, tel)
        finish_plane_axes(ax, "Trajectory, horizontal plane (start ●, end ■)")
    else:
        no_data(ax, "no position columns in telemetry.csv")
        ax.set_title("Trajectory")

    ax = axes[0, 1]
    if run.has("t", "heading", "pitch"):
        t = tel["t"]
        ax.plot(t, unwrapped_deg(tel["heading"]), color="C0", label="heading φ")
        if "heading_ref" in tel:
            ax.plot(t, unwrapped_deg(tel["heading_ref"]), color="C0", ls="--", lw=1.0, label="heading ref φ*")
        ax.plot(t, deg(tel["pitch"]), color="C1", label="pitch ψ")
        if "pitch_ref" in tel:
            ax.plot(t, deg(tel["pitch_ref"]), color="C1", ls="--", lw=1.0, label="pitch ref ψ*")
        finish_axes(ax, "t [s]", "angle [deg]", "Attitude with set-points")
    else:
        no_data(ax, "no heading/pitch columns")
        ax.set_title("Attitude with set-points", fontsize=TITLE_FONTSIZE)

    def series(ax, names, refs, labels, ylabel, title, convert=deg, ncol=1) -> None:
        if plot_series(ax, tel, names, refs, labels, convert=convert):
            finish_axes(ax, "t [s]", ylabel, title, ncol=ncol)
        else:
            no_data(ax, "no " + "/".join(names) + " columns")
            ax.set_title(title, fontsize=TITLE_FONTSIZE)

    series(axes[1, 0], ["delta_d", "delta_r"], ["delta_d_ref", "delta_r_ref"], ["δd", "δr"], "deflection [deg]",
           "Thrust-axis deflections (actual from wrist FK, dashed: command)")
    series(axes[1, 1], ["theta1", "theta2", "theta3"], ["theta1_ref", "theta2_ref", "theta3_ref"],
           ["θ1", "θ2", "θ3"], "joint angle [deg]", "Motor angles (dashed: references)", ncol=2)
    series(axes[2, 0], ["volt1", "volt2", "volt3"], [None, None, None], ["V1", "V2", "V3"], "voltage [V]",
           "Motor voltages", convert=lambda a: np.asarray(a, dtype=np.float64))
    ax = axes[2, 1]
    if run.has("t", "roll"):
        ax.axhline(0.0, color="0.5", lw=0.8)
    series(ax, ["roll"], [None], ["roll ϑ"], "roll [deg]", "Roll")

    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


# ---- navigation figure --------------------------------------------------------------------------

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
    from matplotlib.patches import Patch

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
    time_axes = []
    tf = _finite(t)
    xlim = (float(tf[0]), float(tf[-1]) if tf[-1] > tf[0] else float(tf[0]) + 1.0) if tf.size else None
    spans_stale = _visible(health_spans(t, stale), xlim)
    spans_rejected = _visible(health_spans(t, rejected), xlim)

    def errors(ax, cols, labels, convert, ylabel, title) -> None:
        if plot_series(ax, tel, cols, [None] * len(cols), labels, convert=convert):
            ax.axhline(0.0, color="0.5", lw=0.8)
            finish_axes(ax, "t [s]", ylabel, title, loc="upper right", ncol=len(cols))
            time_axes.append(ax)
        else:
            no_data(ax, "no " + "/".join(cols) + " columns")
            ax.set_title(title, fontsize=TITLE_FONTSIZE)

    def rms_max_text(key: str, unit: str) -> str:
        r, m = stats.get(f"{key}_rms", float("nan")), stats.get(f"{key}_max", float("nan"))
        return f"RMS {r:.3g}, max {m:.3g} {unit}" if np.isfinite(r) else "no data"

    ident = lambda a: np.asarray(a, dtype=np.float64)  # noqa: E731
    errors(fig.add_subplot(gs[0, 0:3]), ["x_err", "y_err", "z_err"], ["x", "y", "z"], ident, "error [m]",
           f"Position error, world axes (|e| {rms_max_text('position', 'm')})")
    errors(fig.add_subplot(gs[0, 3:6]), ["u_err", "v_err", "w_err"], ["u", "v", "w"], ident, "error [m/s]",
           f"Velocity error, body axes (|e| {rms_max_text('velocity', 'm/s')})")
    errors(fig.add_subplot(gs[1, 0:3]), ["heading_err", "pitch_err", "roll_err"], ["heading φ", "pitch ψ", "roll ϑ"],
           deg, "error [deg]", f"Attitude error (heading {rms_max_text('heading', 'deg')})")

    ax = fig.add_subplot(gs[1, 3:6])
    drawn = False
    for k, (col, lab) in enumerate((("current_x_err", "X0"), ("current_y_err", "Y0"), ("current_z_err", "Z0"))):
        if run.has("t", col):
            ax.plot(t, tel[col], color=f"C{k}", lw=1.2, label=lab)
            drawn = True
    title = f"Current error, world axes (|e| {rms_max_text('current', 'm/s')})"
    if drawn:
        ax.axhline(0.0, color="0.5", lw=0.8)
        finish_axes(ax, "t [s]", "error [m/s]", title, loc="upper right", ncol=3)
        time_axes.append(ax)
    else:
        no_data(ax, "no current_*_err columns")
        ax.set_title(title, fontsize=TITLE_FONTSIZE)

    for k, axis in enumerate(("x", "y", "z")):
        ax = fig.add_subplot(gs[2, 2 * k:2 * k + 2])
        true_c, est_c = f"current_{axis}", f"current_{axis}_est"
        title = f"Current along {axis.upper()}0: estimate vs truth"
        if run.has("t", true_c, est_c):
            ax.plot(t, tel[est_c], color=f"C{k}", lw=1.4, label="estimate")
            ax.plot(t, tel[true_c], color="k", lw=1.0, ls="--", label="truth")
            finish_axes(ax, "t [s]", "current [m/s]", title)
            time_axes.append(ax)
        else:
            no_data(ax, f"no {true_c}/{est_c} columns")
            ax.set_title(title, fontsize=TITLE_FONTSIZE)

    ax = fig.add_subplot(gs[3, :])
    if run.has("t", "nav_health"):
        h = np.asarray(tel["nav_health"], dtype=np.float64)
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
    else:
        no_data(ax, "no nav_health column")
        ax.set_title("Navigation health", fontsize=11)

    for a in time_axes:
        _shade(a, spans_stale, spans_rejected)
        if xlim is not None:
            a.set_xlim(*xlim)
    handles = []
    if spans_stale:
        handles.append(Patch(facecolor="0.6", alpha=0.4, label="shaded: an aid stale / filter not initialised"))
    if spans_rejected:
        handles.append(Patch(facecolor="C3", alpha=0.4, label="shaded: fix or DVL sample rejected by the gate"))
    if handles:
        fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=LEGEND_FONTSIZE, frameon=False)
    fig.tight_layout(rect=(0, 0.025, 1, 0.97))
    return fig


def save_figure(fig, path: str) -> str:
    """Saves at the figure's own size (no tight bounding box, so the pixel size is fixed)."""
    fig.savefig(path, format="png")
    plt.close(fig)
    return path


def load_run(run_dir: str) -> RunData:
    """Reads a run directory for plotting.

    Raises FileNotFoundError when the directory or its telemetry.csv is missing or unreadable.
    """
    if not os.path.isdir(run_dir):
        raise FileNotFoundError(f"{run_dir}: not a directory")
    run = read_run(run_dir)
    if not run.telemetry:
        raise FileNotFoundError(f"{run_dir}: no readable telemetry.csv ({'; '.join(run.problems)})")
    return run


def write_panel(run_dir: str, out: Optional[str] = None, run: Any = None) -> str:
    """Draws the panel of a run directory into ``out`` (default RUN_DIR/panel.png); returns it.

    Raises FileNotFoundError when the directory or its telemetry.csv is missing.
    """
    run = run if run is not None else load_run(run_dir)
    return save_figure(panel_figure(run), out or os.path.join(run_dir, "panel.png"))


def write_navigation(run_dir: str, out: Optional[str] = None,
                     run: Optional[RunData] = None) -> Tuple[Optional[str], str]:
    """Draws the navigation figure of a run into ``out`` (default RUN_DIR/navigation.png).

    Returns (path, "") when written, (None, reason) when the run has nothing to show (see
    :func:`navigation_skip_reason`; nothing is written then). Raises FileNotFoundError when the
    directory or its telemetry.csv is missing.
    """
    run = run if run is not None else load_run(run_dir)
    why = navigation_skip_reason(run)
    if why is not None:
        return None, why
    return save_figure(navigation_figure(run), out or os.path.join(run_dir, "navigation.png")), ""


def _default_nav_out(run_dir: str, panel_out: Optional[str]) -> str:
    """navigation.png beside the panel: RUN_DIR/navigation.png, or FILE-navigation.png for --out FILE."""
    if not panel_out:
        return os.path.join(run_dir, "navigation.png")
    stem, ext = os.path.splitext(panel_out)
    return stem + "-navigation" + (ext or ".png")


def main(argv: Optional[Iterable[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swan.plot",
                                 description="Standard panel of one SWAN run (RUN_DIR/panel.png) and, when the "
                                             "run flew on a navigation estimate, its navigation figure "
                                             "(RUN_DIR/navigation.png). Prints the files written, one a line.")
    ap.add_argument("run_dir", help="output directory of `swan run`")
    ap.add_argument("--out", help="PNG file to write (default RUN_DIR/panel.png)")
    ap.add_argument("--nav-out", help="PNG file for the navigation figure (default RUN_DIR/navigation.png, "
                                      "or STEM-navigation.png beside --out STEM.png)")
    ap.add_argument("--no-nav", action="store_true", help="do not draw the navigation figure")
    args = ap.parse_args(list(argv) if argv is not None else None)
    try:
        run = load_run(args.run_dir)
        path = write_panel(args.run_dir, args.out, run=run)
        print(path, flush=True)
        if not args.no_nav:
            nav, why = write_navigation(args.run_dir, args.nav_out or _default_nav_out(args.run_dir, args.out),
                                        run=run)
            if nav is not None:
                print(nav, flush=True)
            else:  # one line, on stderr so that stdout stays the list of files written
                print(f"swan plot: navigation.png not written: {why}", file=sys.stderr, flush=True)
    except (FileNotFoundError, OSError) as e:
        print(f"swan plot: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
