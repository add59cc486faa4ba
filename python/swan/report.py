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

Control analysis (docs/analysis.md §10): Bode and Nyquist plots of the servo, heading and pitch
loops and their margins under the paper's, the default and the tuned gains (:mod:`swan.report_analysis`).

This module assembles the page; the figures are drawn in :mod:`swan.report_figures`,
:mod:`swan.report_docking` and :mod:`swan.report_analysis`, on what :mod:`swan.report_context` holds.
"""
from __future__ import annotations

import argparse
import base64
import datetime
import html
import json
import os
import sys
import traceback
from dataclasses import dataclass
from typing import Any, Dict, Iterable, List, Optional, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plot import cli_action, save_figure  # noqa: E402
# The figure builders, here under the names the report has always had.
from .report_context import DPI, EXCLUDED_GID, Context, Figure, _num, _png_tag, shade_excluded  # noqa: E402,F401
from .report_analysis import analysis_section  # noqa: E402
from .report_docking import (DOCK_MODES, HEADING_ARROW_GID, docking_plan, draw_docking,  # noqa: E402,F401
                             draw_docking_3d, draw_heading_pitch, heading_arrow)
from .report_figures import (FIGURES, FIGURES_BY_NAME, NAV_TITLE, WOBBLE_LABELS, draw_fig4,  # noqa: E402,F401
                             draw_navigation, draw_path3d, draw_roll, fig4_sweep_label, nav_caption, nav_experiments,
                             navigation_figures, planned_path, report_figures)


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


def _claims_html(claims: List[Dict[str, Any]]) -> str:
    """The claims section: one row per claim, its reference and whether it passes."""
    parts: List[str] = []
    w = parts.append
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
    return "".join(parts)


def _figures_html(ctx: Context, figs: ReportOutput) -> str:
    """The figures section: each figure as a data URI with its caption, or why it is missing."""
    parts: List[str] = []
    w = parts.append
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
    return "".join(parts)


def render_html(root: str, reproduction: Dict[str, Any], figs: ReportOutput, sweeps_html: str = "") -> str:
    """The report page: claims table, experiments table, figures as data URIs, notes, the control
    analysis (:mod:`swan.report_analysis`), sweeps."""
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

    w(_claims_html(claims))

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

    w(_figures_html(ctx, figs))
    w(analysis_section(ctx, os.path.join(root, "figures")))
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
    out, code = cli_action("report", lambda: write_report(args.dir, args.sweep))
    if out is None:
        return code
    for name, err in out.errors.items():
        print(f"swan report: figure {name} not drawn: {err}", file=sys.stderr)
    print(out.html_path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
