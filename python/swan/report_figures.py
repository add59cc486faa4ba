"""The figures of :mod:`swan.report` other than docking: thrust-axis tracking (Fig. 4), the 3-D
path (Fig. 11), roll with and without the duct loop, and navigation estimate vs truth; and the
list of every figure of the report."""
from __future__ import annotations

import math
import re
from typing import List, Optional, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plot import (LEGEND_FONTSIZE, NAV_HEALTH_BITS, NAV_SIZE_IN, TITLE_FONTSIZE, deg,  # noqa: E402
                   finish_axes, navigation_figure, navigation_skip_reason, navigation_stats, no_data)
from .report_context import DPI, Context, Figure, _num, shade_excluded  # noqa: E402
from .report_docking import (DOCKING_3D_SIZE_IN, DOCKING_PLANE_SIZE_IN, HEADING_PITCH_SIZE_IN,  # noqa: E402
                             draw_docking, draw_docking_3d, draw_heading_pitch)
from .rundata import RunData  # noqa: E402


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
    Figure("fig8_docking_3d", "Fig. 8: docking in 3-D and its three projections", DOCKING_3D_SIZE_IN, draw_docking_3d),
    Figure("fig8_docking_plane", "Figs. 8/10: docking trajectories of the three modes", DOCKING_PLANE_SIZE_IN,
           draw_docking),
    Figure("fig10_heading_pitch", "Fig. 10: heading and pitch of the three docking modes", HEADING_PITCH_SIZE_IN,
           draw_heading_pitch),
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
