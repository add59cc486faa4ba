"""The control-analysis section of :mod:`swan.report` (docs/analysis.md §10): Bode and Nyquist
plots of the drive servo loop and of the heading and pitch loops at 0.3, 1 and 2 m/s, and a table
of their margins (with the speed and roll loops) for three gain sets: the paper's attitude gains, the scenario's (today's
defaults) and the gains ``swan tune`` designs.

The analysed scenario is the resolved scenario of the reproduction's ``fig11_path`` run when it
has one, else the built-in preset ``fig11_path``. The tuned gains are read from DIR/tune/tune.json
(``swan tune SCENARIO --out DIR/tune``) when that file exists, else :func:`swan.tune` runs in
process at report time (a few seconds); the result is kept for the process, so a second report of
the same scenario does not tune again. Whatever fails becomes a warning in the section.
"""
from __future__ import annotations

import html
import json
import os
import sys
import traceback
from dataclasses import dataclass, field
from typing import Any, Dict, List, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .analysis import MarginsResult, margins, tune  # noqa: E402
from .core import load_scenario  # noqa: E402
from .plot_analysis import loop_figure  # noqa: E402
from .plot_base import save_figure  # noqa: E402
from .report_context import Context, _num, _png_tag  # noqa: E402

SECTION_ID = "control-analysis"
SCENARIO_EXPERIMENT = "fig11_path"
SPEEDS = (0.3, 1.0, 2.0)
TUNE_FILE = os.path.join("tune", "tune.json")
SERVO_LOOPS = ("drive1_servo", "drive1_servo_delay1")
# The loops the attitude gains do not touch, shown once with the scenario's gains (docs/analysis.md §8.1).
FIXED_LOOPS = (("speed PI", "speed"), ("roll PID", "roll"))
# The paper's attitude gains (docs/analysis.md §8, docs/guidance.md §2.2).
PAPER_GAINS = {f"controller.attitude.{axis}.{key}": value for axis in ("heading", "pitch")
               for key, value in (("t1", 0.02), ("t2", 0.06), ("k_y", 10.0))}
FIGURES = (("analysis_servo", "Drive servo loop: Bode and Nyquist"),
           ("analysis_heading", "Heading loop at 0.3, 1 and 2 m/s: Bode and Nyquist"),
           ("analysis_pitch", "Pitch loop at 0.3, 1 and 2 m/s: Bode and Nyquist"))
TABLE_KEYS = (("gain_margin_db", "GM [dB]"), ("phase_margin_deg", "PM [deg]"), ("delay_margin_s", "delay margin [s]"),
              ("delay_margin_samples", "delay margin [samples]"), ("crossover_rad_s", "crossover [rad/s]"))


@dataclass
class ControlAnalysis:
    """The margins of the analysed scenario under each gain set, and where things came from."""

    scenario: str
    tuned_from: str
    gain_sets: List[Tuple[str, List[str], MarginsResult]] = field(default_factory=list)  # (label, overrides, m)


_CACHE: Dict[Tuple[str, str], ControlAnalysis] = {}


def loop_name(axis: str, speed: float, delay: bool = True) -> str:
    """The margins.json name of an attitude loop (heading_U0.3_delay1)."""
    return f"{axis}_U{speed:g}" + ("_delay1" if delay else "")


def _scenario(ctx: Context):
    run = ctx.run(SCENARIO_EXPERIMENT)
    sc = run.scenario() if run is not None else None
    if sc is not None:
        return sc, f"the resolved scenario of the {SCENARIO_EXPERIMENT} run ({run.path})"
    return load_scenario("preset:" + SCENARIO_EXPERIMENT), f"the built-in preset {SCENARIO_EXPERIMENT}"


def _tuned(ctx: Context, sc) -> Tuple[List[str], str]:
    path = os.path.join(ctx.root, TUNE_FILE)
    if os.path.isfile(path):
        with open(path, "r", encoding="utf-8") as f:
            return [str(o) for o in json.load(f)["overrides"]], path
    t = tune(sc, speeds=SPEEDS)
    return t.overrides, "swan.tune at report time (default targets)" + ("" if t.met else ", targets not all met")


def control_analysis(ctx: Context) -> ControlAnalysis:
    """Margins of the servo, heading and pitch loops under the three gain sets (cached)."""
    sc, where = _scenario(ctx)
    key = (sc.resolved_yaml(), os.path.abspath(os.path.join(ctx.root, TUNE_FILE)))
    if key not in _CACHE:
        tuned, tuned_from = _tuned(ctx, sc)
        a = ControlAnalysis(scenario=where, tuned_from=tuned_from)
        paper = [f"{k}={v}" for k, v in PAPER_GAINS.items()]
        for label, ov in (("paper", paper), ("default", []), ("tuned", tuned)):
            a.gain_sets.append((label, ov, margins(sc.with_overrides(ov), speeds=SPEEDS)))
        _CACHE[key] = a
    return _CACHE[key]


def analysis_figures(a: ControlAnalysis) -> List[Tuple[str, str, Any]]:
    """(file stem, title, matplotlib Figure) of the servo loop, and of heading and pitch with the
    default gains (solid) and the tuned gains (dashed), one colour per speed."""
    sets = {label: m for label, _, m in a.gain_sets}
    servo = [(f"N = {k}", sets["default"][n]) for k, n in enumerate(SERVO_LOOPS)]
    out = [(FIGURES[0][0], FIGURES[0][1], loop_figure(servo, "drive1 servo"))]
    for (stem, title), axis in zip(FIGURES[1:], ("heading", "pitch")):
        loops, styles = [], []
        for label, ls in (("default", "-"), ("tuned", "--")):
            for k, u in enumerate(SPEEDS):
                loops.append((f"{label}, U = {u:g} m/s", sets[label][loop_name(axis, u)]))
                styles.append({"ls": ls, "color": f"C{k}"})
        out.append((stem, title, loop_figure(loops, f"{axis} (N = 1)", styles)))
    return out


def margins_table(a: ControlAnalysis) -> str:
    """HTML table: the servo, speed and roll loops once (the attitude gains do not change them), then
    per gain set the heading and pitch loops (N = 1)."""
    head = "".join(f"<th>{html.escape(t)}</th>" for _, t in TABLE_KEYS)
    rows = [f"<table id=\"margins\">\n<thead><tr><th>gains</th><th>loop</th>{head}<th>closed loop</th></tr></thead>\n"
            "<tbody>\n"]
    default = a.gain_sets[1][2]
    entries = [("servo PID", n, default[n].margins) for n in SERVO_LOOPS]
    entries += [(label, loop_name(family, u), default[loop_name(family, u)].margins)
                for label, family in FIXED_LOOPS for u in SPEEDS if loop_name(family, u) in default.loops]
    for label, _, m in a.gain_sets:
        entries += [(label, loop_name(axis, u), m[loop_name(axis, u)].margins)
                    for axis in ("heading", "pitch") for u in SPEEDS]
    for label, name, e in entries:
        cells = "".join(f"<td class=\"num\">{_num(e.get(k))}</td>" for k, _ in TABLE_KEYS)
        stable = e.get("closed_loop_stable") is True
        rows.append(f"<tr data-gains=\"{html.escape(label)}\" data-loop=\"{html.escape(name)}\"><td>{html.escape(label)}"
                    f"</td><td><code>{html.escape(name)}</code></td>{cells}<td class=\"{'pass' if stable else 'fail'}\">"
                    f"{'stable' if stable else 'UNSTABLE'}</td></tr>\n")
    rows.append("</tbody>\n</table>\n")
    return "".join(rows)


def _gains_note(a: ControlAnalysis) -> str:
    items = "".join(f"<li><b>{html.escape(label)}</b>: " + (html.escape(", ".join(ov)) if ov else "the scenario's own")
                    + "</li>\n" for label, ov, _ in a.gain_sets)
    return (f"<p class=\"note\">Scenario: {html.escape(a.scenario)}; tuned gains from {html.escape(a.tuned_from)}. "
            f"Loops as <code>swan margins</code> builds them (docs/analysis.md §3, §8, §8.1); the speed, roll and "
            f"attitude loops with the one-sample delay (N = 1). The roll loop's phase margin is that of its gain "
            f"crossing below the roll resonance, where the phase leads (read its delay margin). Curves from scipy.signal's frequency response of the exported "
            f"state-space models.</p>\n<ul class=\"note\">\n{items}</ul>\n")


def analysis_section(ctx: Context, fig_root: str) -> str:
    """The section's HTML (figures drawn into fig_root); a failure becomes a warning in it."""
    parts = [f"<h2 id=\"{SECTION_ID}\">Control analysis</h2>\n"]
    try:
        a = control_analysis(ctx)
        parts.append(_gains_note(a))
        parts.append(margins_table(a))
        os.makedirs(fig_root, exist_ok=True)
        for stem, title, fig in analysis_figures(a):
            path = save_figure(fig, os.path.join(fig_root, stem + ".png"))
            parts.append(_png_tag(path, title, f"{title} (figures/{stem}.png)"))
    except Exception as e:  # noqa: BLE001 - the analysis must not stop the report
        plt.close("all")
        traceback.print_exc(file=sys.stderr)
        parts.append(f"<p class=\"warn\">Control analysis not made: {html.escape(type(e).__name__ + ': ' + str(e))}"
                     "</p>\n")
    return "".join(parts)
