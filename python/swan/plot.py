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

Angles are drawn in degrees; the files hold radians. The helpers and the one panel style
(:func:`finish_axes`, :data:`LEGEND_FONTSIZE`; in :mod:`swan.plot_base`) and the navigation figure
(:mod:`swan.plot_navigation`) are imported here, and shared by :mod:`swan.report` and
:mod:`swan.sweep_plot`. Every figure function takes a :class:`swan.RunData`, a run directory or an
in-memory :class:`swan.Result` (:func:`as_run`).
"""
from __future__ import annotations

import argparse
import os
import sys
from typing import Any, Iterable, Optional, Tuple

import matplotlib

matplotlib.use("Agg")  # headless: never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The shared helpers and the navigation figure, under the names swan.plot has always had.
from .plot_base import (LEGEND_FONTSIZE, PANEL_DPI, PANEL_SIZE_IN, TITLE_FONTSIZE, as_run,  # noqa: E402,F401
                        cli_action, deg, draw_plane_trajectory, finish_axes, finish_plane_axes, load_run, no_data,
                        plane, plot_series, save_figure, unwrapped_deg)
from .plot_navigation import (NAV_ERROR_COLUMNS, NAV_HEALTH_BITS, NAV_REJECT_MASK, NAV_SIZE_IN,  # noqa: E402,F401
                              NAV_STALE_MASK, health_spans, navigation_figure, navigation_skip_reason,
                              navigation_stats, sensor_profile)
from .rundata import RunData  # noqa: E402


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
