"""The docking figures of :mod:`swan.report` (Figs. 8 and 10): the three modes in the plane with
their planned paths, in 3-D with the projections, and heading and pitch over time."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plot import (LEGEND_FONTSIZE, TITLE_FONTSIZE, deg, draw_plane_trajectory, finish_axes, no_data,  # noqa: E402
                   plane, unwrapped_deg)
from .report_context import DPI, Context  # noqa: E402
from .rundata import RunData  # noqa: E402

# The three docking modes of Figs. 8 and 10, in the paper's order.
DOCK_MODES = (("fig8_dock_free", "mode 1: no heading constraint"),
              ("fig8_dock_plus90", "mode 2: φ0 = +90°"),
              ("fig8_dock_minus90", "mode 3: φ0 = −90°"))


DOCKING_PLANE_SIZE_IN = (15.0, 6.0)
DOCKING_3D_SIZE_IN = (12.0, 11.0)
HEADING_PITCH_SIZE_IN = (12.0, 7.0)


def _sample_leg(leg: Dict[str, Any], n: int = 60) -> np.ndarray:
    """Points (ξ, ζ) along one planned leg."""
    a = np.array(leg["from"], dtype=float)
    b = np.array(leg["to"], dtype=float)
    if leg["kind"] in ("arc", "spiral") and leg["radius"] > 0:
        # A spiral is drawn in the plane as its circle, over its nominal sweep.
        c = np.array(leg["centre"], dtype=float)
        a0 = math.atan2(a[1] - c[1], a[0] - c[0])
        s = np.linspace(0.0, float(leg["sweep"]), max(n, int(n * float(leg["sweep"]) / math.pi)))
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
    fig, axes = plt.subplots(1, 3, figsize=DOCKING_PLANE_SIZE_IN, dpi=DPI)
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
    fig = plt.figure(figsize=DOCKING_3D_SIZE_IN, dpi=DPI)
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
    fig, axes = plt.subplots(2, 1, figsize=HEADING_PITCH_SIZE_IN, dpi=DPI, sharex=True)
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
