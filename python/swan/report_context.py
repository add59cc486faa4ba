"""What the figure builders of :mod:`swan.report` share: the figure record, the context that reads
the reproduction's runs on demand, and the shading of a metric's excluded time span."""
from __future__ import annotations

import base64
import html
import math
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Tuple

from .rundata import RunData, read_run

DPI = 100


@dataclass
class Figure:
    """One figure of the report: file stem, title, pixel size and how to draw it."""

    name: str
    title: str
    size_in: Tuple[float, float]
    draw: Callable[["Context"], Tuple[Any, List[str]]]
    caption: str = ""   # text after the title in the figure's caption (empty: the title alone)

    @property
    def size_px(self) -> Tuple[int, int]:
        return int(round(self.size_in[0] * DPI)), int(round(self.size_in[1] * DPI))


@dataclass
class Context:
    """What the figure builders see: the reproduction file and the runs, read on demand."""

    root: str
    reproduction: Dict[str, Any]
    _runs: Dict[str, Optional[RunData]] = field(default_factory=dict)

    @property
    def experiments(self) -> List[Dict[str, Any]]:
        return [e for e in self.reproduction.get("experiments", []) if isinstance(e, dict)]

    @property
    def claims(self) -> List[Dict[str, Any]]:
        return [c for c in self.reproduction.get("claims", []) if isinstance(c, dict)]

    def experiment(self, name: str) -> Optional[Dict[str, Any]]:
        for e in self.experiments:
            if e.get("name") == name:
                return e
        return None

    def names_for_figure(self, figure: str) -> List[str]:
        return [str(e.get("name")) for e in self.experiments if e.get("figure") == figure]

    def run(self, name: str) -> Optional[RunData]:
        """The run of an experiment, or None when it is not listed or has no telemetry."""
        if name not in self._runs:
            e = self.experiment(name)
            data: Optional[RunData] = None
            if e is not None:
                path = os.path.join(self.root, str(e.get("dir", name)))
                if os.path.isdir(path):
                    data = read_run(path)
                    if not data.telemetry or "t" not in data.telemetry:
                        data = None
            self._runs[name] = data
        return self._runs[name]

    def why_missing(self, name: str) -> str:
        """Human-readable reason an experiment cannot be drawn."""
        e = self.experiment(name)
        if e is None:
            return f"{name}: not in reproduction.json"
        path = os.path.join(self.root, str(e.get("dir", name)))
        if not os.path.isdir(path):
            extra = f" ({e['error']})" if e.get("error") else ""
            return f"{name}: no output directory {e.get('dir', name)}/ (status {e.get('status', '?')}){extra}"
        r = read_run(path)
        return f"{name}: " + ("; ".join(r.problems) or "telemetry.csv has no rows")

    def claim(self, cid: str) -> Optional[Dict[str, Any]]:
        for c in self.claims:
            if c.get("id") == cid:
                return c
        return None


EXCLUDED_GID = "metric-window-excluded"
"""gid of the shaded span of a time axis that a metric leaves out (tests look for it)."""


def shade_excluded(ax, start: float, end: float, what: str, color: Optional[str] = None) -> None:
    """Shades [start, end) of a time axis: the part a metric does not evaluate (grey, or a run's
    own colour, lighter, where runs on one axis have windows of their own)."""
    if end > start:
        span = ax.axvspan(start, end, color=color or "0.85", alpha=0.15 if color else 1.0, zorder=0, lw=0,
                          label=what)
        span.set_gid(EXCLUDED_GID)


def _num(x: Any) -> str:
    """A number for a caption or an HTML cell (4 significant digits; — when there is none)."""
    if isinstance(x, bool) or x is None:
        return "—"
    if isinstance(x, (int, float)):
        if not math.isfinite(float(x)):
            return "—"
        return f"{float(x):.4g}"
    return html.escape(str(x))


def _png_tag(path: str, title: str, caption: str) -> str:
    """A <figure> holding the PNG at `path` as a data URI, at its own pixel size, with a caption."""
    with open(path, "rb") as fh:
        data = fh.read()
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    b64 = base64.b64encode(data).decode("ascii")
    return (f"<figure><img alt=\"{html.escape(title)}\" width=\"{width}\" height=\"{height}\" "
            f"src=\"data:image/png;base64,{b64}\">\n<figcaption>{html.escape(caption)}</figcaption></figure>\n")
