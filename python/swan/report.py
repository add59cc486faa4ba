"""Figures and the HTML report of a paper reproduction: ``python3 -m swan.report DIR``.

DIR is what ``swan reproduce --out DIR`` writes: DIR/reproduction.json and one run directory per
experiment (telemetry.csv, summary.json, scenario.resolved.yaml). This module draws the figures
that answer the paper's (PNG files in DIR/figures/) and writes DIR/report.html, one
self-contained page (inline CSS, figures embedded as base64 PNG data URIs, nothing fetched) with
an interactive 3-D view of the docking and path runs (plotly, its JavaScript embedded), the
claims table (each reference value says what it is: the paper's number, a closed form or SWAN's
bound) and the figures.

reproduction.json::

    {"claims": [{"id": "...", "experiment": "fig4_sine_comp", "claim": "text", "paper": 0.5,
                 "reference": "paper: Fig. 4 bound", "measured": 0.07, "unit": "deg",
                 "comparison": "<=", "pass": true}, ...],
     "experiments": [{"name": "fig4_sine_comp", "dir": "fig4_sine_comp", "status": "finished",
                      "figure": "fig4"}, ...]}

Missing experiments, files or columns never stop the report: each becomes a note next to the
figure it would have fed, and in the experiments table.

Sweeps (docs/sweeps.md): every sub-directory of DIR holding a sweep.json, and every directory
given with ``--sweep SWEEP_DIR`` (repeatable), gets a section with its spec, its success rate,
the percentiles of its metrics of interest and its plots (:mod:`swan.sweep_plot`, drawn into
DIR/figures/sweep-NAME/). When DIR holds sweep.json and no reproduction.json, the page is a
sweep report alone: ``python3 -m swan.report SWEEP_DIR`` writes SWEEP_DIR/report.html.

Navigation (docs/navigation.md): every experiment whose run flew on a non-trivial navigation
estimate (some ``*_err`` telemetry column non-zero, i.e. sensors.profile ``exact`` or
``mems_nav``) gets a figure "Navigation: estimate vs truth" (:func:`swan.plot.navigation_figure`,
DIR/figures/navigation_NAME.png) captioned with the RMS and max of its position, heading and
current errors; ``fig11_path_mems_nav`` comes first when present.
"""
from __future__ import annotations

import argparse
import base64
import datetime
import html
import json
import math
import os
import re
import sys
import traceback
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Optional, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plot import (LEGEND_FONTSIZE, NAV_HEALTH_BITS, NAV_SIZE_IN, TITLE_FONTSIZE, deg,  # noqa: E402
                   draw_plane_trajectory, finish_axes, navigation_figure, navigation_skip_reason, navigation_stats,
                   no_data, plane, save_figure, unwrapped_deg)
from .rundata import RunData, read_run  # noqa: E402

DPI = 100

# The three docking modes of Figs. 8 and 10, in the paper's order.
DOCK_MODES = (("fig8_dock_free", "mode 1: no heading constraint"),
              ("fig8_dock_plus90", "mode 2: φ0 = +90°"),
              ("fig8_dock_minus90", "mode 3: φ0 = −90°"))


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


# ---- figure builders --------------------------------------------------------------------------

EXCLUDED_GID = "metric-window-excluded"
"""gid of the shaded span of a time axis that a metric leaves out (tests look for it)."""


def shade_excluded(ax, start: float, end: float, what: str, color: Optional[str] = None) -> None:
    """Shades [start, end) of a time axis: the part a metric does not evaluate (grey, or a run's
    own colour, lighter, where runs on one axis have windows of their own)."""
    if end > start:
        span = ax.axvspan(start, end, color=color or "0.85", alpha=0.15 if color else 1.0, zorder=0, lw=0,
                          label=what)
        span.set_gid(EXCLUDED_GID)


def fig4_sweep_label(name: str) -> str:
    """``fig4_sweep_20deg_0p25hz`` → ``20°, 0.25 Hz`` (the experiment's amplitude and frequency)."""
    m = re.fullmatch(r"fig4_sweep_(\d+(?:p\d+)?)deg_(\d+(?:p\d+)?)hz", name)
    if not m:
        return name.replace("_", " ")
    amp, freq = (g.replace("p", ".") for g in m.groups())
    return f"{amp}°, {freq} Hz (with compensation)"


def _start_of(r: RunData, key: str) -> float:
    """A metric window start [s] from the run's resolved scenario (0 when it does not say)."""
    v = r.param(key, 0.0)
    return float(v) if isinstance(v, (int, float)) else 0.0


def draw_fig4(ctx: Context):
    """Thrust-axis tracking (Fig. 4): error over time with and without friction compensation."""
    notes: List[str] = []
    fig, axes = plt.subplots(2, 2, figsize=FIGURES_BY_NAME["fig4_axis_error"].size_in, dpi=DPI)

    ax = axes[0, 0]
    r = ctx.run("fig4_sine_comp")
    if r is not None and r.has("delta_d", "delta_d_ref"):
        t = r.telemetry["t"]
        ax.plot(t, deg(r.telemetry["delta_d_ref"]), "k--", lw=1.0, label="δd command")
        ax.plot(t, deg(r.telemetry["delta_d"]), color="C0", lw=1.3, label="δd actual (with compensation)")
        nc = ctx.run("fig4_sine_nocomp")
        if nc is not None and nc.has("delta_d"):
            ax.plot(nc.telemetry["t"], deg(nc.telemetry["delta_d"]), color="C3", lw=1.0,
                    label="δd actual (without compensation)")
        finish_axes(ax, "t [s]", "deflection δd [deg]", "Thrust-axis command and response (K_y = 400 V/rad)")
    else:
        why = ctx.why_missing("fig4_sine_comp") if r is None else "fig4_sine_comp: no δd columns"
        no_data(ax, why)
        notes.append("Tracking panel: " + why)
        ax.set_title("Thrust-axis command and response")

    def error_panel(ax, pairs, title: str) -> None:
        drawn = False
        starts = []
        for name, label, color in pairs:
            rr = ctx.run(name)
            if rr is None or not rr.has("axis_error"):
                notes.append(f"{title}: " + (ctx.why_missing(name) if rr is None else f"{name}: no axis_error column"))
                continue
            ax.plot(rr.telemetry["t"], deg(rr.telemetry["axis_error"]), color=color, lw=1.2, label=label)
            starts.append((_start_of(rr, "metrics.axis_error_start"), float(rr.telemetry["t"][0]), label, color))
            drawn = True
        if drawn:
            # The maximum in the claims is taken after metrics.axis_error_start: the start-up
            # transient before it is drawn but shaded, so that it does not read as the result.
            if len({a for a, *_ in starts}) == 1:
                shade_excluded(ax, min(t0 for _, t0, *_ in starts), starts[0][0],
                               f"not evaluated (before metrics.axis_error_start = {starts[0][0]:g} s)")
            else:  # runs with windows of their own: one span each, in the run's colour
                for start, t0, label, color in starts:
                    shade_excluded(ax, t0, start, f"{label}: not evaluated before {start:g} s", color=color)
            ax.axhline(0.5, color="k", ls=":", lw=1.0, label="paper bound 0.5°")
            finish_axes(ax, "t [s]", "thrust-axis error [deg]", title)
        else:
            no_data(ax, f"{title}: no runs")
            ax.set_title(title, fontsize=11)

    error_panel(axes[0, 1], [("fig4_sine_nocomp", "curve 1: without compensation", "C3"),
                             ("fig4_sine_comp", "curve 2: with compensation", "C0")],
                "Axis error, K_y = 400 V/rad")
    error_panel(axes[1, 0], [("fig4_lowgain_nocomp", "without compensation", "C3"),
                             ("fig4_lowgain_comp", "with compensation", "C0")],
                "Axis error, K_y = 50 V/rad")
    sweeps = [n for n in ctx.names_for_figure("fig4") if "sweep" in n]
    if sweeps:
        error_panel(axes[1, 1], [(n, fig4_sweep_label(n), f"C{k + 1}") for k, n in enumerate(sweeps)],
                    "Axis error, other amplitudes and frequencies")
    else:
        no_data(axes[1, 1], "no sweep experiments in reproduction.json")
        axes[1, 1].set_title("Axis error, other amplitudes and frequencies", fontsize=11)
    fig.suptitle("Fig. 4: thrust-axis tracking of a 10°, 0.5 Hz sine", fontsize=13)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return fig, notes


def _sample_leg(leg: Dict[str, Any], n: int = 60) -> np.ndarray:
    """Points (ξ, ζ) along one planned leg."""
    a = np.array(leg["from"], dtype=float)
    b = np.array(leg["to"], dtype=float)
    if leg["kind"] == "arc" and leg["radius"] > 0:
        c = np.array(leg["centre"], dtype=float)
        a0 = math.atan2(a[1] - c[1], a[0] - c[0])
        s = np.linspace(0.0, float(leg["sweep"]), n)
        ang = a0 + float(leg["turn"]) * s
        return np.column_stack([c[0] + leg["radius"] * np.cos(ang), c[1] + leg["radius"] * np.sin(ang)])
    return np.vstack([a, b])


def docking_plan(run: RunData) -> Tuple[Optional[Dict[str, Any]], str]:
    """The docking plan of a run, recomputed by the C++ planner (PlanDocking) from the run's
    scenario.resolved.yaml and its first telemetry position. (None, reason) if unavailable."""
    sc = run.scenario()
    if sc is None:
        return None, "scenario.resolved.yaml missing or unreadable"
    if sc.mission_type != "dock":
        return None, f"mission type is {sc.mission_type}"
    from . import _swan
    start = tuple(float(run.telemetry[c][0]) for c in ("x", "y", "z"))
    plan = _swan.plan_docking(sc, start)
    if plan["status"] != "ok":
        return None, f"planner status {plan['status']}"
    return plan, ""


HEADING_ARROW_GID = "heading-arrow"
"""gid of every heading arrow (tests count them)."""


def heading_arrow(ax, p, heading: float, length: float, color: str, label: Optional[str] = None,
                  ls: str = "-") -> None:
    """An arrow from point p along a heading in the horizontal plane (ξ, ζ) = (X0, −Z0).

    A patch, not an annotation: matplotlib drops an annotation whose tip leaves the axes, while
    this one widens the data limits to hold its tip and is always drawn."""
    from matplotlib.patches import FancyArrowPatch
    tip = (p[0] + length * math.cos(heading), p[1] + length * math.sin(heading))
    arrow = FancyArrowPatch((p[0], p[1]), tip, arrowstyle="-|>", mutation_scale=16, color=color, lw=1.8,
                            ls=ls, zorder=5, clip_on=False)
    arrow.set_gid(HEADING_ARROW_GID)
    ax.add_patch(arrow)
    ax.update_datalim([tuple(p[:2]), tip])
    ax.autoscale_view()
    if label:
        ax.plot([], [], color=color, ls=ls, marker=">", label=label)


@dataclass
class DockView:
    """What the docking figures draw of one mode: the run, its plan and its target."""

    name: str
    label: str
    run: RunData
    plan: Optional[Dict[str, Any]]
    target: Optional[Tuple[float, float, float]]
    required_heading: float          # [rad], nan when unknown
    constrained: bool


def dock_views(ctx: Context, notes: List[str]) -> List[Optional[DockView]]:
    """One DockView per docking mode (None where the run is missing; the reason goes to notes)."""
    out: List[Optional[DockView]] = []
    for name, label in DOCK_MODES:
        r = ctx.run(name)
        if r is None or not r.has("x", "y", "z", "heading"):
            notes.append(ctx.why_missing(name) if r is None else f"{name}: no position/heading columns")
            out.append(None)
            continue
        plan, why = docking_plan(r)
        target, heading0 = None, float("nan")
        if plan is not None:
            target, heading0 = tuple(plan["target"]), float(plan["final_heading"])
        else:
            notes.append(f"{name}: plan not drawn ({why}); target and final heading only")
            sc = r.scenario()
            d = _swan_dock_target(sc) if sc is not None else None
            if d is not None:
                target, heading0 = d
        constrained = plan is None or bool(plan.get("constrained", True))
        out.append(DockView(name, label, r, plan, target, heading0, constrained))
    return out


def _plan_points(plan: Dict[str, Any]) -> np.ndarray:
    """The planned route in the horizontal plane as (ξ, ζ) points, legs joined."""
    return np.vstack([_sample_leg(leg) for leg in plan["legs"]])


def _plan_label(plan: Dict[str, Any]) -> str:
    return f"planned ({plan['method'].replace('_', ' ')})"


def _common_limits(views: List[Optional[DockView]], pad: float = 0.08) -> Tuple[Tuple[float, float], ...]:
    """(ξ, ζ, height) limits holding every trajectory, plan and target, with equal spans."""
    pts = []
    for v in views:
        if v is None:
            continue
        tel = v.run.telemetry
        pts.append(np.column_stack([tel["x"], -tel["z"], tel["y"]]))
        if v.target is not None:
            pts.append(np.array([[v.target[0], -v.target[2], v.target[1]]]))
        if v.plan is not None:
            pp = _plan_points(v.plan)
            pts.append(np.column_stack([pp, np.full(len(pp), tel["y"][0])]))
    allp = np.vstack(pts) if pts else np.zeros((1, 3))
    lo, hi = np.nanmin(allp, axis=0), np.nanmax(allp, axis=0)
    half = 0.5 * max(float(np.max(hi - lo)), 1.0) * (1.0 + 2.0 * pad)
    mid = 0.5 * (lo + hi)
    return tuple((float(m - half), float(m + half)) for m in mid)


def draw_docking(ctx: Context):
    """Docking trajectories of the three modes in the horizontal plane (X0 right, −Z0 up), on one
    scale, with the required heading at P0 and the final heading drawn as arrows."""
    notes: List[str] = []
    fig, axes = plt.subplots(1, 3, figsize=FIGURES_BY_NAME["fig8_docking_plane"].size_in, dpi=DPI)
    views = dock_views(ctx, notes)
    (x_lim, z_lim, _) = _common_limits(views)
    span = x_lim[1] - x_lim[0]
    for ax, v, (name, label) in zip(axes, views, DOCK_MODES):
        if v is None:
            no_data(ax, [n for n in notes if n.startswith(name)][-1])
            ax.set_title(label, fontsize=TITLE_FONTSIZE)
            continue
        tel = v.run.telemetry
        xi, zeta = plane(tel)
        if v.plan is not None:
            pp = _plan_points(v.plan)
            ax.plot(pp[:, 0], pp[:, 1], color="0.4", ls="--", lw=1.2, label=_plan_label(v.plan))
            verts = np.array(v.plan["broken_line_vertices"], dtype=float).reshape(-1, 2)
            if verts.size:
                ax.plot(verts[:, 0], verts[:, 1], ".", color="0.4", ms=5)
        draw_plane_trajectory(ax, tel, label="actual (start ●, end ■)")
        if v.target is not None:
            pt = (v.target[0], -v.target[2])
            ax.plot([pt[0]], [pt[1]], marker="*", color="C2", ms=14, ls="none", label="target P0")
            if math.isfinite(v.required_heading):
                heading_arrow(ax, pt, v.required_heading, 0.12 * span, "C2",
                              "required heading φ0" if v.constrained else "bearing start → P0 (no constraint)")
        heading_arrow(ax, (float(xi[-1]), float(zeta[-1])), float(tel["heading"][-1]), 0.12 * span, "C1",
                      "final heading")
        ax.set_xlim(*x_lim)
        ax.set_ylim(*z_lim)
        ax.set_aspect("equal", adjustable="box")
        finish_axes(ax, "X0 [m]", "−Z0 [m]", f"{label}\n({name}, {v.run.status})", loc="lower right")
    fig.suptitle("Figs. 8/10: docking in the horizontal plane, one scale (heading counter-clockwise from X0)",
                 fontsize=13)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig, notes


def _arrow3d(ax, p, heading: float, length: float, color: str, label: Optional[str] = None) -> None:
    """A horizontal heading arrow at p = (ξ, ζ, height) in a 3-D axis."""
    q = ax.quiver([p[0]], [p[1]], [p[2]], [length * math.cos(heading)], [length * math.sin(heading)], [0.0],
                  color=color, lw=2.0, arrow_length_ratio=0.3, label=label)
    q.set_gid(HEADING_ARROW_GID)


def draw_docking_3d(ctx: Context):
    """Fig. 8 as the paper draws it: the three docking runs in 3-D (equal axes; P0 above the start),
    with the planned broken line or circle, heading arrows at the start and the end, and the three
    projections of the same runs."""
    notes: List[str] = []
    fig = plt.figure(figsize=FIGURES_BY_NAME["fig8_docking_3d"].size_in, dpi=DPI)
    ax3 = fig.add_subplot(2, 2, 1, projection="3d")
    proj = [fig.add_subplot(2, 2, k) for k in (2, 3, 4)]
    views = dock_views(ctx, notes)
    lims = _common_limits(views)
    span = lims[0][1] - lims[0][0]
    # (ξ, ζ, height) = (X0, −Z0, Y0): which two a projection shows, its labels and title.
    projections = (((0, 1), "X0 [m]", "−Z0 [m]", "Horizontal plane X0–(−Z0)"),
                   ((0, 2), "X0 [m]", "Y0 (up) [m]", "Vertical plane X0–Y0"),
                   ((1, 2), "−Z0 [m]", "Y0 (up) [m]", "Vertical plane (−Z0)–Y0"))
    for k, v in enumerate(views):
        if v is None:
            continue
        color = f"C{k}"
        tel = v.run.telemetry
        pts = np.column_stack([tel["x"], -tel["z"], tel["y"]])
        ax3.plot(pts[:, 0], pts[:, 1], pts[:, 2], color=color, lw=1.5, label=f"{v.label}")
        _arrow3d(ax3, pts[0], float(tel["heading"][0]), 0.08 * span, color)
        _arrow3d(ax3, pts[-1], float(tel["heading"][-1]), 0.08 * span, color)
        plan3 = None
        if v.plan is not None and v.target is not None:
            pp = _plan_points(v.plan)
            # The plan is horizontal; in 3-D its height goes from the start's to P0's along its length.
            s_along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pp, axis=0).T))])
            h = pts[0, 2] + (v.target[1] - pts[0, 2]) * s_along / max(float(s_along[-1]), 1e-9)
            plan3 = np.column_stack([pp, h])
            ax3.plot(plan3[:, 0], plan3[:, 1], plan3[:, 2], color=color, ls="--", lw=1.0)
        for ax, ((i, j), xl, yl, title) in zip(proj, projections):
            ax.plot(pts[:, i], pts[:, j], color=color, lw=1.4, label=v.label)
            if plan3 is not None:
                ax.plot(plan3[:, i], plan3[:, j], color=color, ls="--", lw=1.0)
            ax.plot(pts[:1, i], pts[:1, j], "o", color=color, ms=5)
            ax.plot(pts[-1:, i], pts[-1:, j], "s", color=color, ms=5)
        heading_arrow(proj[0], pts[0, :2], float(tel["heading"][0]), 0.08 * span, color)
        heading_arrow(proj[0], pts[-1, :2], float(tel["heading"][-1]), 0.08 * span, color)
    target = next((v.target for v in views if v is not None and v.target is not None), None)
    if target is not None:
        p0 = (target[0], -target[2], target[1])
        ax3.scatter([p0[0]], [p0[1]], [p0[2]], marker="*", s=160, color="C3", label="target P0")
        for ax, ((i, j), _, _, _) in zip(proj, projections):
            ax.plot([p0[i]], [p0[j]], marker="*", ms=14, color="C3", ls="none", label="target P0")
    for ax, ((i, j), xl, yl, title) in zip(proj, projections):
        ax.set_xlim(*lims[i])
        ax.set_ylim(*lims[j])
        ax.set_aspect("equal", adjustable="box")
        if (i, j) == (0, 1):
            ax.plot([], [], color="0.4", ls="--", label="planned (height: start to P0 along it)")
        finish_axes(ax, xl, yl, title, legend=(i, j) == (0, 1), loc="lower right")
    if all(v is None for v in views):
        for ax in proj:
            no_data(ax, "no docking runs")
    ax3.set_xlim(*lims[0])
    ax3.set_ylim(*lims[1])
    ax3.set_zlim(*lims[2])
    ax3.set_box_aspect((1.0, 1.0, 1.0))
    ax3.set_xlabel("X0 [m]")
    ax3.set_ylabel("−Z0 [m]")
    ax3.set_zlabel("Y0 (up) [m]")
    ax3.set_title("3-D view (dashed: plan; arrows: heading at start and end)", fontsize=TITLE_FONTSIZE)
    if ax3.get_legend_handles_labels()[0]:
        ax3.legend(fontsize=LEGEND_FONTSIZE, loc="upper left")
    fig.suptitle("Fig. 8: docking in 3-D and its three projections (equal axes)", fontsize=13)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig, notes


def _swan_dock_target(sc) -> Optional[Tuple[Tuple[float, float, float], float]]:
    """Target and required heading of a dock scenario (from the planner's request fields)."""
    try:
        from . import _swan
        plan = _swan.plan_docking(sc)
        return tuple(plan["target"]), float(plan["final_heading"])
    except Exception:  # pragma: no cover - best effort only
        return None


def draw_heading_pitch(ctx: Context):
    """Heading and pitch over time for the three docking modes (Fig. 10)."""
    notes: List[str] = []
    fig, axes = plt.subplots(2, 1, figsize=FIGURES_BY_NAME["fig10_heading_pitch"].size_in, dpi=DPI, sharex=True)
    drawn = 0
    for k, (name, label) in enumerate(DOCK_MODES):
        r = ctx.run(name)
        if r is None or not r.has("heading", "pitch"):
            notes.append(ctx.why_missing(name) if r is None else f"{name}: no heading/pitch columns")
            continue
        t = r.telemetry["t"]
        axes[0].plot(t, unwrapped_deg(r.telemetry["heading"]), color=f"C{k}", lw=1.3, label=label)
        axes[1].plot(t, deg(r.telemetry["pitch"]), color=f"C{k}", lw=1.3, label=label)
        drawn += 1
    if drawn == 0:
        no_data(axes[0], "no docking runs")
        no_data(axes[1], "no docking runs")
    finish_axes(axes[0], "", "heading φ [deg]", "Heading (the paper's rate angle)")
    finish_axes(axes[1], "t [s]", "pitch ψ [deg]", "Pitch (the paper's trim angle)")
    fig.suptitle("Fig. 10: heading and pitch of the three docking modes", fontsize=13)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig, notes


def planned_path(r: RunData) -> Tuple[Optional[np.ndarray], str]:
    """Planned 3-D path: telemetry path_x/path_y/path_z if present, else the scenario's path
    rebuilt by the C++ planner (Path3::Build) from scenario.resolved.yaml."""
    if r.has("path_x", "path_y", "path_z"):
        return np.column_stack([r.telemetry["path_x"], r.telemetry["path_y"], r.telemetry["path_z"]]), \
            "planned path from the path_x/path_y/path_z telemetry columns"
    sc = r.scenario()
    if sc is None:
        return None, "no path_x/path_y/path_z columns and no scenario.resolved.yaml: actual path only"
    from . import _swan
    p = _swan.plan_path(sc)
    if p["status"] != "ok" or len(p["points"]) < 2:
        return None, f"no path_x/path_y/path_z columns and the path does not build ({p['status']}): actual path only"
    return np.asarray(p["points"]), ("planned path rebuilt from scenario.resolved.yaml by the C++ path "
                                     "builder (telemetry has no path_x/path_y/path_z columns)")


def draw_deviation(ax, ctx: Context, name: str, r: Optional[RunData], notes: List[str]) -> None:
    """Fig. 11's deviation from the path over time (|cross_track|, what the metric takes) with the
    paper's bound; the span before metrics.cross_track_start is shaded."""
    title = "Deviation from the path over time"
    if r is None or not r.has("t", "cross_track"):
        why = ctx.why_missing(name) if r is None else f"{name}: no cross_track column"
        no_data(ax, why)
        ax.set_title(title, fontsize=TITLE_FONTSIZE)
        return
    t, dev = r.telemetry["t"], np.abs(r.telemetry["cross_track"])
    ax.plot(t, dev, color="C0", lw=1.3, label="|cross-track deviation|")
    shade_excluded(ax, float(t[0]), _start_of(r, "metrics.cross_track_start"),
                   "not evaluated (before metrics.cross_track_start)")
    c = ctx.claim("fig11_path_deviation")
    bound = float(c["paper"]) if c is not None and isinstance(c.get("paper"), (int, float)) else 0.8
    ax.axhline(bound, color="k", ls=":", lw=1.0, label=f"paper bound {bound:g} m")
    k = int(np.nanargmax(dev))
    ax.plot([t[k]], [dev[k]], "v", color="C3", ms=8, label=f"max {dev[k]:.3g} m at t = {t[k]:.4g} s")
    ax.set_ylim(0.0, 1.15 * max(bound, float(np.nanmax(dev))))
    finish_axes(ax, "t [s]", "deviation [m]", f"{title} ({name}; the controller's cross-track error)",
                loc="upper right", ncol=3)


def draw_path3d(ctx: Context):
    """Planned vs actual 3-D path with its three projections (Fig. 11)."""
    notes: List[str] = []
    from matplotlib.gridspec import GridSpec
    fig = plt.figure(figsize=FIGURES_BY_NAME["fig11_path"].size_in, dpi=DPI)
    names = ctx.names_for_figure("fig11") or ["fig11_path"]
    name = "fig11_path" if "fig11_path" in names else names[0]   # the paper's run, not a variant of it
    r = ctx.run(name)
    gs = GridSpec(3, 2, figure=fig, height_ratios=(1.0, 1.0, 0.75))
    ax3 = fig.add_subplot(gs[0, 0], projection="3d")
    axes = [fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, 0]), fig.add_subplot(gs[1, 1])]
    draw_deviation(fig.add_subplot(gs[2, :]), ctx, name, r, notes)
    if r is None or not r.has("x", "y", "z"):
        why = ctx.why_missing(name) if r is None else f"{name}: no position columns"
        notes.append(why)
        for ax in axes:
            no_data(ax, why)
        ax3.set_title("3-D path")
    else:
        tel = r.telemetry
        path, how = planned_path(r)
        notes.append(how)
        x, y, z = tel["x"], tel["y"], tel["z"]
        # 3-D: X0 right, −Z0 into the page, Y0 up.
        if path is not None:
            ax3.plot(path[:, 0], -path[:, 2], path[:, 1], "k--", lw=1.0, label="planned")
        ax3.plot(x, -z, y, color="C0", lw=1.4, label="actual")
        ax3.set_xlabel("X0 [m]")
        ax3.set_ylabel("−Z0 [m]")
        ax3.set_zlabel("Y0 (up) [m]")
        ax3.set_title(f"3-D path ({name}, {r.status})", fontsize=11)
        ax3.legend(fontsize=LEGEND_FONTSIZE)
        projections = [((0, 1), (x, y), "X0 [m]", "Y0 (up) [m]", "Vertical plane X0–Y0"),
                       ((0, 2), (x, -z), "X0 [m]", "−Z0 [m]", "Horizontal plane X0–(−Z0)"),
                       ((2, 1), (-z, y), "−Z0 [m]", "Y0 (up) [m]", "Vertical plane (−Z0)–Y0")]
        for ax, (idx, (a, b), xl, yl, title) in zip(axes, projections):
            if path is not None:
                pa = path[:, 0] if idx[0] == 0 else -path[:, 2]
                pb = path[:, 1] if idx[1] == 1 else -path[:, 2]
                ax.plot(pa, pb, "k--", lw=1.0, label="planned")
            ax.plot(a, b, color="C0", lw=1.3, label="actual")
            if idx == (2, 1):
                ax.set_aspect("equal", adjustable="datalim")
            else:
                title += " (axes not to scale)"
            finish_axes(ax, xl, yl, title)
        if path is None:
            fig.text(0.5, 0.01, "planned path not available: actual path only", ha="center", fontsize=10, color="C3")
    fig.suptitle("Fig. 11: planned and actual 3-D path, and the deviation over time", fontsize=13)
    fig.tight_layout(rect=(0, 0.02, 1, 0.95))
    return fig, notes


WOBBLE_LABELS = {"duct_spin_tilt": "duct spinning, thrust axis at 20° tilt"}
"""Legend labels of the torque-balance experiments beyond the two of the paper."""


def draw_roll(ctx: Context):
    """Roll with and without the finned-duct loop (torque balance)."""
    notes: List[str] = []
    fig, axes = plt.subplots(1, 2, figsize=FIGURES_BY_NAME["wobble_roll"].size_in, dpi=DPI)
    pairs = [("wobble_duct", "with duct loop", "C0"), ("wobble_noduct", "without duct rotation", "C3")]
    extra = [n for n in ctx.names_for_figure("wobble") if n not in ("wobble_duct", "wobble_noduct")]
    pairs += [(n, WOBBLE_LABELS.get(n, n.replace("_", " ")), f"C{k + 4}") for k, n in enumerate(extra)]
    drawn = False
    for name, label, color in pairs:
        r = ctx.run(name)
        if r is None or not r.has("roll"):
            notes.append(ctx.why_missing(name) if r is None else f"{name}: no roll column")
            continue
        for ax in axes:
            ax.plot(r.telemetry["t"], deg(r.telemetry["roll"]), color=color, lw=1.3, label=label)
        drawn = True
    c = ctx.claim("wobble_without_duct")
    nd = ctx.run("wobble_noduct")
    if c is not None and isinstance(c.get("paper"), (int, float)) and c.get("paper"):
        # The claim compares magnitudes; the line goes on the side where the hull settles.
        side = -1.0 if nd is not None and nd.metric("roll_steady_mean_deg", 1.0) < 0 else 1.0
        level = side * abs(float(c["paper"]))
        axes[0].axhline(level, color="C3", ls=":", lw=1.0,
                        label=f"closed form W·Y_c·sin ϑ = Q_T: {level:.3g}°")
    if not drawn:
        for ax in axes:
            no_data(ax, "no torque-balance runs")
    finish_axes(axes[0], "t [s]", "roll ϑ [deg]", "Roll")
    dr = ctx.run("wobble_duct")
    if dr is not None and dr.has("roll"):
        lim = max(0.6, 1.2 * float(np.nanmax(np.abs(deg(dr.telemetry["roll"])))))
        axes[1].set_ylim(-lim, lim)
    axes[1].axhline(0.5, color="k", ls=":", lw=1.0, label="±0.5° bound")
    axes[1].axhline(-0.5, color="k", ls=":", lw=1.0)
    finish_axes(axes[1], "t [s]", "roll ϑ [deg]", "Roll, zoomed on the duct-loop run")
    fig.suptitle("Wobble-free propulsion: roll with and without the duct loop", fontsize=13)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return fig, notes


FIGURES: List[Figure] = [
    Figure("fig4_axis_error", "Fig. 4: thrust-axis error with and without friction compensation", (12.0, 8.0), draw_fig4),
    Figure("fig8_docking_3d", "Fig. 8: docking in 3-D and its three projections", (12.0, 11.0), draw_docking_3d),
    Figure("fig8_docking_plane", "Figs. 8/10: docking trajectories of the three modes", (15.0, 6.0), draw_docking),
    Figure("fig10_heading_pitch", "Fig. 10: heading and pitch of the three docking modes", (12.0, 7.0), draw_heading_pitch),
    Figure("fig11_path", "Fig. 11: planned and actual 3-D path, and the deviation over time", (12.0, 13.0),
           draw_path3d),
    Figure("wobble_roll", "Roll with and without the duct loop", (12.0, 5.0), draw_roll),
]
FIGURES_BY_NAME = {f.name: f for f in FIGURES}


# ---- navigation: estimate vs truth (one figure per experiment that flew on the filter) ---------

NAV_TITLE = "Navigation: estimate vs truth"
# Experiments listed first when present (the reproduction's Fig. 11 path through the filter);
# every other experiment with a non-trivial estimate follows in reproduction.json order.
NAV_PREFERRED = ("fig11_path_mems_nav",)


def nav_experiments(ctx: Context) -> List[str]:
    """Experiments whose run has a non-trivial navigation estimate (some *_err column non-zero),
    NAV_PREFERRED first, then in reproduction.json order. Runs without the navigation columns
    (older telemetry) or flown on the ideal profile (every error 0) are left out."""
    names = []
    for e in ctx.experiments:
        name = str(e.get("name", ""))
        r = ctx.run(name)
        if name and name not in names and r is not None and navigation_skip_reason(r) is None:
            names.append(name)
    rank = {n: k for k, n in enumerate(NAV_PREFERRED)}
    return sorted(names, key=lambda n: (rank.get(n, len(rank)), names.index(n)))


def _file_stem(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name) or "run"


def nav_caption(run: RunData) -> str:
    """RMS and max of the position, heading and current errors, from the telemetry rows."""
    s = navigation_stats(run)

    def pair(key: str, unit: str) -> str:
        return f"RMS {_num(s[key + '_rms'])} {unit}, max {_num(s[key + '_max'])} {unit}"

    n = int(run.telemetry["t"].size) if "t" in run.telemetry else 0
    text = (f"position error {pair('position', 'm')}; heading error {pair('heading', 'deg')}; "
            f"current error {pair('current', 'm/s')} (estimate − truth; norms of the world-axis "
            f"vectors for position and current; over the {n} telemetry rows)")
    # summary.json's nav_* metrics are taken on every control step, so their max can exceed the rows'.
    keys = (("position", "nav_position_error_{}_m", "m"), ("heading", "nav_heading_error_{}_deg", "deg"),
            ("current", "nav_current_error_{}_mps", "m/s"))
    got = [(what, run.metric(k.format("rms")), run.metric(k.format("max")), unit) for what, k, unit in keys]
    got = [g for g in got if math.isfinite(g[1]) or math.isfinite(g[2])]
    if got:
        text += "; summary.json (every step): " + ", ".join(
            f"{what} RMS {_num(r)}, max {_num(m)} {unit}" for what, r, m, unit in got)
    return text


def draw_navigation(ctx: Context, name: str):
    """The navigation figure of one experiment's run (:func:`swan.plot.navigation_figure`)."""
    r = ctx.run(name)
    if r is None:
        why = ctx.why_missing(name)
        fig, ax = plt.subplots(1, 1, figsize=NAV_SIZE_IN, dpi=DPI)
        no_data(ax, why)
        return fig, [why]
    notes: List[str] = []
    if "nav_health" in r.telemetry and r.telemetry["nav_health"].size:
        h = np.asarray(r.telemetry["nav_health"], dtype=np.float64)
        bits = np.where(np.isfinite(h), h, 0.0).astype(np.int64)
        seen = [f"{label} in {int(np.count_nonzero(bits & bit))} rows" for bit, label in NAV_HEALTH_BITS
                if np.any(bits & bit)]
        notes.append(f"{name}: nav_health " + ("; ".join(seen) if seen else "clear in every row"))
    return navigation_figure(r), notes


def navigation_figures(ctx: Context) -> List[Figure]:
    """One Figure per experiment of :func:`nav_experiments`, captioned with its error statistics."""
    out = []
    for name in nav_experiments(ctx):
        r = ctx.run(name)
        out.append(Figure(f"navigation_{_file_stem(name)}", f"{NAV_TITLE} ({name})", NAV_SIZE_IN,
                          lambda c, n=name: draw_navigation(c, n),
                          caption=nav_caption(r) if r is not None else ""))
    return out


def report_figures(ctx: Context) -> List[Figure]:
    """Every figure of the report: the paper's (FIGURES), then the navigation figures."""
    return list(FIGURES) + navigation_figures(ctx)


# ---- interactive 3-D view (plotly) -------------------------------------------------------------

INTERACTIVE_ID = "trajectories-3d"
"""id of the div that holds the interactive 3-D view in report.html."""
INTERACTIVE_MISSIONS = ("dock", "path")
THRUST_ARROWS_PER_RUN = 40


def thrust_axis_world(tel: Dict[str, np.ndarray], idx: np.ndarray) -> np.ndarray:
    """Unit thrust axis in world coordinates (X0, Y0, Z0) at telemetry rows ``idx``, shape (n, 3).

    Body axis t_b = (cos δd cos δr, sin δd, cos δd sin δr) (ThrustAxisBody), turned into the world
    by R_0b = Ry(heading) · Rz(pitch) · Rx(roll) (docs/conventions.md)."""
    dd, dr = tel["delta_d"][idx], tel["delta_r"][idx]
    t = np.stack([np.cos(dd) * np.cos(dr), np.sin(dd), np.cos(dd) * np.sin(dr)], axis=-1)
    for angle, axes in ((tel["roll"][idx], (1, 2)), (tel["pitch"][idx], (0, 1)), (tel["heading"][idx], (2, 0))):
        # Rx, then Rz, then Ry: each turns the pair of components (a, b) by the angle.
        a, b = axes
        c, s_ = np.cos(angle), np.sin(angle)
        ta, tb = t[:, a].copy(), t[:, b].copy()
        t[:, a], t[:, b] = c * ta - s_ * tb, s_ * ta + c * tb
    return t


def interactive_runs(ctx: Context) -> List[str]:
    """Experiments whose run is a docking or path mission (by the resolved mission.type)."""
    out = []
    for e in ctx.experiments:
        name = str(e.get("name", ""))
        r = ctx.run(name)
        if r is not None and r.param("mission.type") in INTERACTIVE_MISSIONS and r.has("x", "y", "z"):
            out.append(name)
    return out


def interactive_view(ctx: Context) -> Tuple[str, List[str]]:
    """HTML of a rotatable 3-D view (plotly, its JavaScript embedded: the page fetches nothing) of
    every docking and path run, with the thrust axis drawn at points along each trajectory; and
    notes. ("", notes) when plotly is missing or there is no such run."""
    try:
        import plotly.graph_objects as go
        import plotly.io as pio
    except ImportError:
        return "", ["interactive 3-D view not made: plotly is not installed (Debian: python3-plotly)"]
    names = interactive_runs(ctx)
    if not names:
        return "", ["interactive 3-D view not made: no docking or path run"]
    fig = go.Figure()
    spans = [max(float(np.ptp(ctx.run(n).telemetry[c])) for c in ("x", "y", "z")) for n in names]
    length = 0.06 * max(spans + [1.0])
    for k, name in enumerate(names):
        tel = ctx.run(name).telemetry
        color = pio.templates["plotly"].layout.colorway[k % 10]
        # Plotted as (X0, −Z0, Y0): X0 right, −Z0 into the page, Y0 up, as in the PNG figures.
        fig.add_trace(go.Scatter3d(x=tel["x"], y=-tel["z"], z=tel["y"], mode="lines", name=name,
                                   legendgroup=name, line=dict(color=color, width=4)))
        if all(c in tel for c in ("delta_d", "delta_r", "heading", "pitch", "roll")):
            idx = np.unique(np.linspace(0, tel["x"].size - 1, THRUST_ARROWS_PER_RUN).astype(int))
            axis = thrust_axis_world(tel, idx)
            seg = np.full((3 * idx.size, 3), np.nan)
            seg[0::3] = np.column_stack([tel["x"][idx], -tel["z"][idx], tel["y"][idx]])
            seg[1::3] = seg[0::3] + length * np.column_stack([axis[:, 0], -axis[:, 2], axis[:, 1]])
            fig.add_trace(go.Scatter3d(x=seg[:, 0], y=seg[:, 1], z=seg[:, 2], mode="lines", name=f"{name}: thrust axis",
                                       legendgroup=name, line=dict(color="rgba(30, 30, 30, 0.85)", width=3),
                                       connectgaps=False))
    fig.update_layout(height=640, margin=dict(l=0, r=0, t=30, b=0), legend=dict(font=dict(size=12)),
                      scene=dict(aspectmode="data", xaxis_title="X0 [m]", yaxis_title="−Z0 [m]",
                                 zaxis_title="Y0 (up) [m]"),
                      title=dict(text="Docking and path runs (drag to rotate, scroll to zoom)", font=dict(size=14)))
    div = pio.to_html(fig, full_html=False, include_plotlyjs=True, include_mathjax=False,
                      config={"displaylogo": False, "responsive": True})
    return f"<div id=\"{INTERACTIVE_ID}\" class=\"interactive\">\n{div}\n</div>\n", []


# ---- the report -------------------------------------------------------------------------------

@dataclass
class ReportOutput:
    html_path: str
    figures: Dict[str, str]            # name → PNG path (only figures that were drawn)
    notes: Dict[str, List[str]]        # figure name → notes
    errors: Dict[str, str]             # figure name → why it could not be drawn


def load_reproduction(root: str) -> Dict[str, Any]:
    """DIR/reproduction.json; raises FileNotFoundError / ValueError with the file named."""
    path = os.path.join(root, "reproduction.json")
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: missing (write it with `swan reproduce --out {root}`)")
    with open(path, "r", encoding="utf-8") as f:
        try:
            data = json.load(f)
        except ValueError as e:
            raise ValueError(f"{path}: not valid JSON: {e}") from e
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a JSON object with 'claims' and 'experiments'")
    return data


def make_figures(root: str, reproduction: Dict[str, Any], out_dir: Optional[str] = None) -> ReportOutput:
    """Draws every figure into out_dir (default DIR/figures); failures become errors, not raises."""
    ctx = Context(root=root, reproduction=reproduction)
    out_dir = out_dir or os.path.join(root, "figures")
    os.makedirs(out_dir, exist_ok=True)
    out = ReportOutput(html_path=os.path.join(root, "report.html"), figures={}, notes={}, errors={})
    try:
        figures = report_figures(ctx)
    except Exception as e:  # noqa: BLE001 - the navigation figures must not stop the paper's
        traceback.print_exc(file=sys.stderr)
        out.errors["navigation"] = f"{type(e).__name__}: {e}"
        figures = list(FIGURES)
    for f in figures:
        try:
            fig, notes = f.draw(ctx)
            fig.set_size_inches(*f.size_in)
            out.figures[f.name] = save_figure(fig, os.path.join(out_dir, f.name + ".png"))
            out.notes[f.name] = [n for n in notes if n]
        except Exception as e:  # a broken input must not stop the other figures
            plt.close("all")
            out.errors[f.name] = f"{type(e).__name__}: {e}"
            traceback.print_exc(file=sys.stderr)
    return out


def _num(x: Any) -> str:
    if isinstance(x, bool) or x is None:
        return "—"
    if isinstance(x, (int, float)):
        if not math.isfinite(float(x)):
            return "—"
        return f"{float(x):.4g}"
    return html.escape(str(x))


CSS = """
*{box-sizing:border-box}body{font-family:-apple-system,'Segoe UI',Helvetica,Arial,sans-serif;margin:24px auto;max-width:1160px;padding:0 16px;color:#222;line-height:1.4}
h1{font-size:26px;margin-bottom:4px}h2{font-size:20px;margin-top:32px;border-bottom:1px solid #ddd;padding-bottom:4px}
table{border-collapse:collapse;width:100%;font-size:14px;margin:8px 0}
th,td{border:1px solid #ccc;padding:4px 8px;vertical-align:top}th{background:#f3f3f3;text-align:left}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}td.ref{min-width:150px;font-size:13px}#claims td:first-child{min-width:180px;max-width:220px;overflow-wrap:anywhere}#claims td:nth-child(3){min-width:110px;overflow-wrap:anywhere}
.pass{color:#0a6b1f;font-weight:600}.fail{color:#b00020;font-weight:600}
.note{color:#555;font-size:13px;margin:2px 0}.warn{background:#fff4e5;border-left:4px solid #f0a020;padding:6px 10px;margin:8px 0}
figure{margin:16px 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:14px;color:#333;margin-top:4px}.summary{font-size:16px}
"""


# ---- sweeps ------------------------------------------------------------------------------------

def find_sweeps(root: str) -> List[str]:
    """Sub-directories of root that hold a sweep (sweep.json), sorted by name."""
    try:
        names = sorted(os.listdir(root))
    except OSError:
        return []
    return [os.path.join(root, n) for n in names if os.path.isfile(os.path.join(root, n, "sweep.json"))]


def _png_tag(path: str, title: str, caption: str) -> str:
    with open(path, "rb") as fh:
        data = fh.read()
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    b64 = base64.b64encode(data).decode("ascii")
    return (f"<figure><img alt=\"{html.escape(title)}\" width=\"{width}\" height=\"{height}\" "
            f"src=\"data:image/png;base64,{b64}\">\n<figcaption>{html.escape(caption)}</figcaption></figure>\n")


def sweep_section(sweep_dir: str, fig_root: str) -> str:
    """HTML of one sweep: spec, outcome, percentiles of the metrics of interest, plots. Anything
    that cannot be read or drawn becomes a warning in the section, never an exception."""
    from .sweeps import read_sweep
    from .sweep_plot import file_stem, sweep_figures
    name = os.path.basename(os.path.normpath(sweep_dir))
    parts: List[str] = [f"<section class=\"sweep\" id=\"sweep-{html.escape(file_stem(name))}\">\n"
                        f"<h3>Sweep <code>{html.escape(name)}</code></h3>\n"]
    w = parts.append
    try:
        res = read_sweep(sweep_dir)
    except (OSError, ValueError) as e:
        w(f"<p class=\"warn\">Sweep not read: {html.escape(str(e))}</p>\n</section>\n")
        return "".join(parts)
    spec, stats = res.spec, res.stats
    w(f"<p>Base scenario <code>{html.escape(str(spec.get('base', '?')))}</code>; {spec.get('grid_points', '?')} grid "
      f"point(s) × n = {html.escape(str(spec.get('n')))}; seed {html.escape(str(spec.get('seed')))}"
      + (f"; per-row seeds for {html.escape(', '.join(spec['seed_keys']))}" if spec.get("seed_keys") else "")
      + f". Source: <code>{html.escape(os.path.abspath(sweep_dir))}</code>.</p>\n")
    w("<table class=\"sweep-params\">\n<thead><tr><th>parameter</th><th>spec</th></tr></thead>\n<tbody>\n")
    for key, p in (spec.get("parameters") or {}).items():
        w(f"<tr><td><code>{html.escape(key)}</code></td><td><code>{html.escape(json.dumps(p))}</code></td></tr>\n")
    w("</tbody>\n</table>\n")
    total = int(spec.get("rows", len(res)))
    if len(res) < total:
        w(f"<p class=\"warn\">Only {len(res)} of {total} rows are in rows.csv (the sweep was interrupted; "
          f"continue it with --resume).</p>\n")
    counts = ", ".join(f"{html.escape(k)} {v}" for k, v in res.status_counts().items())
    w(f"<p class=\"summary\" data-success-rate=\"{res.success_rate():.6g}\">{len(res)} rows; success rate "
      f"<b>{res.success_rate():.3g}</b> ({counts}).")
    if stats:
        w(f" Ran on {html.escape(str(stats.get('executor')))} with {stats.get('workers')} worker(s): "
          f"{_num(stats.get('wall_time_s'))} s wall, {_num(stats.get('runs_per_s'))} runs/s"
          + (f", load average {html.escape(str(stats.get('load_average_start')))} at the start" if stats.get(
              "load_average_start") else "") + ".")
    w("</p>\n")
    metrics = [m for m in spec.get("metrics", []) if m in res.columns]
    if metrics:
        w("<table class=\"sweep-metrics\">\n<thead><tr><th>metric</th><th>unit</th><th>p5</th><th>p50</th>"
          "<th>p95</th><th>max</th><th>rows with a value</th></tr></thead>\n<tbody>\n")
        for m in metrics:
            q = res.percentiles(m)
            unit = (spec.get("metric_units") or {}).get(m, "")
            w(f"<tr><td><code>{html.escape(m)}</code></td><td>{html.escape(unit)}</td><td class=\"num\">{_num(q['p5'])}</td>"
              f"<td class=\"num\">{_num(q['p50'])}</td><td class=\"num\">{_num(q['p95'])}</td>"
              f"<td class=\"num\">{_num(q['max'])}</td><td class=\"num\">{q['finite']}</td></tr>\n")
        w("</tbody>\n</table>\n")
    if not res.rows:
        w("<p class=\"warn\">No rows to plot.</p>\n</section>\n")
        return "".join(parts)
    out_dir = os.path.join(fig_root, "sweep-" + file_stem(name))
    try:
        os.makedirs(out_dir, exist_ok=True)
        for stem, title, fig in sweep_figures(res):
            path = save_figure(fig, os.path.join(out_dir, stem + ".png"))
            w(_png_tag(path, title, f"{title} ({os.path.relpath(path, os.path.dirname(fig_root))})"))
    except Exception as e:  # noqa: BLE001 - a broken sweep must not stop the report
        plt.close("all")
        traceback.print_exc(file=sys.stderr)
        w(f"<p class=\"warn\">Sweep plots not drawn: {html.escape(type(e).__name__ + ': ' + str(e))}</p>\n")
    w("</section>\n")
    return "".join(parts)


def _sweeps_html(sweeps: List[str], fig_root: str) -> str:
    if not sweeps:
        return ""
    return "<h2>Sweeps</h2>\n" + "".join(sweep_section(d, fig_root) for d in sweeps)


def render_html(root: str, reproduction: Dict[str, Any], figs: ReportOutput, sweeps_html: str = "") -> str:
    """The report page: claims table, experiments table, figures as data URIs, notes, sweeps."""
    ctx = Context(root=root, reproduction=reproduction)
    claims = ctx.claims
    n_pass = sum(1 for c in claims if c.get("pass") is True)
    parts: List[str] = []
    w = parts.append
    w("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n")
    w("<title>SWAN reproduction report</title>\n<style>" + CSS + "</style>\n</head>\n<body>\n")
    w("<h1>SWAN: reproduction of the paper's experiments</h1>\n")
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    w(f"<p class=\"summary\">{n_pass} of {len(claims)} claims pass. "
      f"Generated {html.escape(stamp)} from <code>{html.escape(os.path.abspath(root))}</code>.</p>\n")

    view, view_notes = interactive_view(ctx)
    w("<h2>Trajectories in 3-D (interactive)</h2>\n")
    w(view)
    w(f"<p class=\"note\">Every docking and path run, plotted as X0, −Z0, Y0 (up); the short dark strokes are the "
      f"thrust axis at {THRUST_ARROWS_PER_RUN} points along each run. Drag to rotate, click a legend entry "
      f"to hide a run.</p>\n" if view else "")
    for n in view_notes:
        w(f"<p class=\"warn\">{html.escape(n)}</p>\n")

    w("<h2>Claims</h2>\n")
    if not claims:
        w("<p class=\"warn\">reproduction.json lists no claims.</p>\n")
    else:
        w("<p class=\"note\">The reference is what SWAN's value is compared with; the column after it says "
          "where it comes from: a number the paper prints, a closed form, or SWAN's own bound where the "
          "paper shows a behaviour without a number.</p>\n")
        w("<table id=\"claims\">\n<thead><tr><th>id</th><th>claim</th><th>experiment</th><th>reference</th>"
          "<th>reference is</th><th>SWAN</th><th>unit</th><th>comparison</th><th>result</th></tr></thead>\n<tbody>\n")
        for c in claims:
            ok = c.get("pass") is True
            w("<tr data-claim=\"{id}\"><td><code>{id}</code></td><td>{text}</td><td>{exp}</td>"
              "<td class=\"num\">{paper}</td><td class=\"ref\">{ref}</td><td class=\"num\">{meas}</td><td>{unit}</td><td>{cmp}</td>"
              "<td class=\"{cls}\">{res}</td></tr>\n".format(
                  id=html.escape(str(c.get("id", ""))), text=html.escape(str(c.get("claim", ""))),
                  exp=html.escape(str(c.get("experiment", ""))), paper=_num(c.get("paper")),
                  ref=html.escape(str(c.get("reference") or "not stated (reproduction.json of an older swan)")),
                  meas=_num(c.get("measured")), unit=html.escape(str(c.get("unit", ""))),
                  cmp=html.escape(str(c.get("comparison", ""))), cls="pass" if ok else "fail",
                  res="pass" if ok else "FAIL"))
        w("</tbody>\n</table>\n")

    w("<h2>Experiments</h2>\n<table id=\"experiments\">\n<thead><tr><th>experiment</th><th>figure</th>"
      "<th>status</th><th>notes</th></tr></thead>\n<tbody>\n")
    for e in ctx.experiments:
        name = str(e.get("name", ""))
        r = ctx.run(name)
        note = "" if r is not None else ctx.why_missing(name)
        if e.get("error"):
            note = (note + "; " if note else "") + str(e["error"])
        w(f"<tr><td><code>{html.escape(name)}</code></td><td>{html.escape(str(e.get('figure', '')))}</td>"
          f"<td>{html.escape(str(e.get('status', '')))}</td><td>{html.escape(note)}</td></tr>\n")
    w("</tbody>\n</table>\n")

    w("<h2>Figures</h2>\n")
    try:
        figures = report_figures(ctx)
    except Exception:  # noqa: BLE001 - reported by make_figures already
        figures = list(FIGURES)
    for f in figures:
        w(f"<section id=\"{f.name}\">\n<h3>{html.escape(f.title)}</h3>\n")
        if f.name in figs.figures:
            with open(figs.figures[f.name], "rb") as fh:
                b64 = base64.b64encode(fh.read()).decode("ascii")
            w(f"<figure><img alt=\"{html.escape(f.title)}\" data-figure=\"{f.name}\" width=\"{f.size_px[0]}\" "
              f"height=\"{f.size_px[1]}\" src=\"data:image/png;base64,{b64}\">\n"
              f"<figcaption>{html.escape(f.title)}{': ' + html.escape(f.caption) if f.caption else ''} "
              f"(<code>figures/{f.name}.png</code>)</figcaption></figure>\n")
        else:
            w(f"<p class=\"warn\">Figure not drawn: {html.escape(figs.errors.get(f.name, 'unknown error'))}</p>\n")
        for n in figs.notes.get(f.name, []):
            w(f"<p class=\"note\">Note: {html.escape(n)}</p>\n")
        w("</section>\n")
    w(sweeps_html)
    w("<h2>Conventions</h2>\n<p class=\"note\">Angles in degrees in the figures (radians in the files). "
      "Horizontal plane drawn with X0 to the right and −Z0 up, so headings are counter-clockwise from X0. "
      "Y0 points up.</p>\n</body>\n</html>\n")
    return "".join(parts)


def render_sweep_page(root: str, sweeps_html: str) -> str:
    """A page with sweep sections only (DIR holds a sweep, no reproduction.json)."""
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<title>SWAN sweep report</title>\n<style>" + CSS + "</style>\n</head>\n<body>\n"
            "<h1>SWAN: sweep report</h1>\n"
            f"<p class=\"summary\">Generated {html.escape(stamp)} from <code>{html.escape(os.path.abspath(root))}</code>.</p>\n"
            + sweeps_html + "</body>\n</html>\n")


def _sweep_list(root: str, sweeps: Optional[List[str]]) -> List[str]:
    """Sweeps of the report: those given, then those found in root, each once."""
    out: List[str] = []
    seen = set()
    for d in list(sweeps or []) + find_sweeps(root):
        key = os.path.realpath(d)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


def write_report(root: str, sweeps: Optional[List[str]] = None) -> ReportOutput:
    """Figures into DIR/figures/ and DIR/report.html, with a section per sweep (``sweeps`` plus
    those found in DIR). Raises FileNotFoundError/ValueError only when reproduction.json itself is
    missing or unreadable (a DIR that is itself a sweep needs none) or a given sweep directory has
    no sweep.json."""
    for d in sweeps or []:
        if not os.path.isfile(os.path.join(d, "sweep.json")):
            raise FileNotFoundError(f"--sweep {d}: no sweep.json (not a sweep directory)")
    fig_root = os.path.join(root, "figures")
    if not os.path.exists(os.path.join(root, "reproduction.json")) and os.path.isfile(os.path.join(root, "sweep.json")):
        html_path = os.path.join(root, "report.html")
        page = render_sweep_page(root, _sweeps_html(_sweep_list(root, [root] + list(sweeps or [])), fig_root))
        figs = ReportOutput(html_path=html_path, figures={}, notes={}, errors={})
    else:
        reproduction = load_reproduction(root)
        figs = make_figures(root, reproduction)
        page = render_html(root, reproduction, figs, _sweeps_html(_sweep_list(root, sweeps), fig_root))
    tmp = figs.html_path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, figs.html_path)
    return figs


def main(argv: Optional[Iterable[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swan.report",
                                 description="Figures and report.html of a `swan reproduce` output directory "
                                             "(and of sweeps: docs/sweeps.md).")
    ap.add_argument("dir", help="output directory of `swan reproduce` (holds reproduction.json), or a sweep directory")
    ap.add_argument("--sweep", action="append", default=[], metavar="SWEEP_DIR",
                    help="add a section for this sweep directory (repeatable; sub-directories of DIR holding "
                         "sweep.json are added anyway)")
    args = ap.parse_args(list(argv) if argv is not None else None)
    try:
        out = write_report(args.dir, args.sweep)
    except (FileNotFoundError, ValueError, OSError) as e:
        print(f"swan report: {e}", file=sys.stderr)
        return 2
    for name, err in out.errors.items():
        print(f"swan report: figure {name} not drawn: {err}", file=sys.stderr)
    print(out.html_path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
