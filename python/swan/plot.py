"""The standard panel of one run: ``python3 -m swan.plot RUN_DIR [--out FILE]``.

Reads RUN_DIR/telemetry.csv and summary.json (written by ``swan run`` or :func:`swan.run_to_dir`)
and draws, with matplotlib's headless Agg backend, into RUN_DIR/panel.png:

* trajectory in the horizontal plane (X0 to the right, −Z0 up, so heading is counter-clockwise;
  docs/conventions.md),
* heading and pitch with their set-points,
* thrust-axis deflections δd, δr with their commands,
* motor (joint) angles θ1..3 with references, and motor voltages,
* roll.

Angles are drawn in degrees; the files hold radians. The helpers here are shared by
:mod:`swan.report`.
"""
from __future__ import annotations

import argparse
import os
import sys
from typing import Dict, Iterable, Optional, Sequence

import matplotlib

matplotlib.use("Agg")  # headless: never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .rundata import RunData, read_run  # noqa: E402

PANEL_SIZE_IN = (12.0, 13.0)
PANEL_DPI = 100
"""panel.png is PANEL_SIZE_IN × PANEL_DPI = 1200 × 1300 pixels."""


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
    ax.set_xlabel("X0 [m]")
    ax.set_ylabel("−Z0 [m]")
    ax.set_title(title)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")


def panel_figure(run: RunData):
    """The standard 3×2 panel of one run as a matplotlib Figure (fixed size, see PANEL_SIZE_IN)."""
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
        ax.set_xlabel("t [s]")
        ax.set_ylabel("angle [deg]")
        ax.legend(fontsize=8, loc="best")
        ax.grid(True, alpha=0.3)
    else:
        no_data(ax, "no heading/pitch columns")
    ax.set_title("Attitude with set-points")

    ax = axes[1, 0]
    if plot_series(ax, tel, ["delta_d", "delta_r"], ["delta_d_ref", "delta_r_ref"], ["δd", "δr"]):
        ax.set_xlabel("t [s]")
        ax.set_ylabel("deflection [deg]")
        ax.legend(fontsize=8, loc="best")
        ax.grid(True, alpha=0.3)
    else:
        no_data(ax, "no deflection columns")
    ax.set_title("Thrust-axis deflections (actual from wrist FK, dashed: command)")

    ax = axes[1, 1]
    if plot_series(ax, tel, ["theta1", "theta2", "theta3"], ["theta1_ref", "theta2_ref", "theta3_ref"],
                   ["θ1", "θ2", "θ3"]):
        ax.set_xlabel("t [s]")
        ax.set_ylabel("joint angle [deg]")
        ax.legend(fontsize=7, loc="best", ncol=2)
        ax.grid(True, alpha=0.3)
    else:
        no_data(ax, "no joint angle columns")
    ax.set_title("Motor angles (dashed: references)")

    ax = axes[2, 0]
    if plot_series(ax, tel, ["volt1", "volt2", "volt3"], [None, None, None], ["V1", "V2", "V3"],
                   convert=lambda a: a):
        ax.set_xlabel("t [s]")
        ax.set_ylabel("voltage [V]")
        ax.legend(fontsize=8, loc="best")
        ax.grid(True, alpha=0.3)
    else:
        no_data(ax, "no motor voltage columns")
    ax.set_title("Motor voltages")

    ax = axes[2, 1]
    if run.has("t", "roll"):
        ax.plot(tel["t"], deg(tel["roll"]), color="C3", label="roll ϑ")
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("roll [deg]")
        ax.legend(fontsize=8, loc="best")
        ax.grid(True, alpha=0.3)
    else:
        no_data(ax, "no roll column")
    ax.set_title("Roll")

    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return fig


def save_figure(fig, path: str) -> str:
    """Saves at the figure's own size (no tight bounding box, so the pixel size is fixed)."""
    fig.savefig(path, format="png")
    plt.close(fig)
    return path


def write_panel(run_dir: str, out: Optional[str] = None) -> str:
    """Draws the panel of a run directory into ``out`` (default RUN_DIR/panel.png); returns it.

    Raises FileNotFoundError when the directory or its telemetry.csv is missing.
    """
    if not os.path.isdir(run_dir):
        raise FileNotFoundError(f"{run_dir}: not a directory")
    run = read_run(run_dir)
    if not run.telemetry:
        raise FileNotFoundError(f"{run_dir}: no readable telemetry.csv ({'; '.join(run.problems)})")
    return save_figure(panel_figure(run), out or os.path.join(run_dir, "panel.png"))


def main(argv: Optional[Iterable[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swan.plot",
                                 description="Standard panel of one SWAN run (RUN_DIR/panel.png).")
    ap.add_argument("run_dir", help="output directory of `swan run`")
    ap.add_argument("--out", help="PNG file to write (default RUN_DIR/panel.png)")
    args = ap.parse_args(list(argv) if argv is not None else None)
    try:
        path = write_panel(args.run_dir, args.out)
    except (FileNotFoundError, OSError) as e:
        print(f"swan plot: {e}", file=sys.stderr)
        return 2
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
