"""What every SWAN figure shares: the panel style (:func:`finish_axes`, the font sizes), angle and
plane conversions, the "no data" axis, series against time, and reading and saving (docs/python.md).
:mod:`swan.plot` re-exports all of it."""
from __future__ import annotations

import os
import sys
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, TypeVar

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


_T = TypeVar("_T")


def cli_action(name: str, action: Callable[[], _T]) -> Tuple[Optional[_T], int]:
    """Runs what a figure command line does: (its result, 0), or (None, 2) after one line
    ``swan NAME: reason`` on stderr when an input is missing or cannot be read."""
    try:
        return action(), 0
    except (FileNotFoundError, ValueError, OSError) as e:
        print(f"swan {name}: {e}", file=sys.stderr)
        return None, 2
