"""`python3 -m swan.report DIR` and `python3 -m swan.plot RUN_DIR` on small real runs.

The fake reproduction directory holds shortened runs of the paper presets (open-loop runs of a
few seconds, docking and path runs cut short), a reproduction.json whose claims are computed here
from the runs' summaries, and one listed experiment whose directory is missing.
"""
import base64
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import pytest
from matplotlib import pyplot as plt

import swan
from conftest import hang_guard, png_is_not_blank, png_size, python_env

# The pixel sizes docs/python.md promises for the report's figures.
EXPECTED_FIGURES = {
    "fig4_axis_error": (1200, 800),
    "fig8_docking_3d": (1200, 1100),
    "fig8_docking_plane": (1500, 600),
    "fig10_heading_pitch": (1200, 700),
    "fig11_path": (1200, 1300),
    "wobble_roll": (1200, 500),
}

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
RUNS = [  # (experiment, figure, scenario, duration [s])
    ("fig4_sine_comp", "fig4", "preset:fig4_sine_comp", 3.0),
    ("fig4_sine_nocomp", "fig4", "preset:fig4_sine_nocomp", 3.0),
    ("fig4_sweep_5deg_1hz", "fig4", "preset:fig4_sweep_5deg_1hz", 5.0),
    ("fig4_sweep_20deg_0p25hz", "fig4", "preset:fig4_sweep_20deg_0p25hz", 5.0),
    ("wobble_duct", "wobble", "preset:wobble_duct", 4.0),
    ("wobble_noduct", "wobble", "preset:wobble_noduct", 4.0),
    ("duct_spin_tilt", "wobble", "preset:duct_spin_tilt", 4.0),
    ("fig8_dock_free", "fig8", "preset:fig8_dock_free", 20.0),
    ("fig8_dock_plus90", "fig8", "preset:fig8_dock_plus90", 20.0),
    ("fig8_dock_minus90", "fig8", "preset:fig8_dock_minus90", 20.0),
    ("fig11_path", "fig11", os.path.join(DATA, "path_short.yaml"), 20.0),
]
MISSING = ("fig4_lowgain_comp", "fig4")


@pytest.fixture(scope="module")
def repro_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("repro")
    claims, experiments = [], []
    for name, figure, source, duration in RUNS:
        res = swan.run_to_dir(source, root / name, **{"simulation.duration": duration})
        experiments.append({"name": name, "dir": name, "status": res.status, "figure": figure})
    experiments.append({"name": MISSING[0], "dir": MISSING[0], "status": "not_run", "figure": MISSING[1],
                        "error": "left out on purpose by the test"})

    def metric(exp, key):
        with open(root / exp / "summary.json") as f:
            return json.load(f)["metrics"][key]["value"]

    def at_most(cid, exp, key, bound, unit):
        measured = metric(exp, key)
        claims.append({"id": cid, "experiment": exp, "claim": f"{key} of {exp} at most {bound} {unit}",
                       "paper": bound, "reference": f"test bound of {cid}", "measured": measured, "unit": unit,
                       "comparison": "<=", "pass": abs(measured) <= bound})

    at_most("fig4_axis_error_comp", "fig4_sine_comp", "axis_error_max_deg", 0.5, "deg")
    at_most("wobble_free_roll", "wobble_duct", "roll_steady_max_abs_deg", 0.5, "deg")
    at_most("dock_free_position", "fig8_dock_free", "dock_position_error_m", 0.5, "m")
    at_most("fig11_path_deviation", "fig11_path", "cross_track_max_m", 0.8, "m")
    # The reference of the no-duct claim is the magnitude of the roll the run settles at.
    settled = metric("wobble_noduct", "roll_steady_mean_deg")
    claims.append({"id": "wobble_without_duct", "experiment": "wobble_noduct", "claim": "settles at the closed form",
                   "paper": abs(settled), "reference": "closed form", "measured": abs(settled), "unit": "deg",
                   "comparison": "~", "pass": True})
    # Not measured: `swan reproduce` leaves "measured" out (it never writes null for a number).
    claims.append({"id": "lowgain_ratio", "experiment": MISSING[0], "claim": "not run", "paper": 1.0,
                   "unit": "-", "comparison": ">", "pass": False})
    repro = {"claims": claims, "experiments": experiments}
    (root / "reproduction.json").write_text(json.dumps(repro, indent=2))

    p = subprocess.run([sys.executable, "-m", "swan.report", str(root)], capture_output=True, text=True,
                       env=python_env(), timeout=hang_guard(600))
    assert p.returncode == 0, p.stderr
    return root, repro, p


class TableReader(html.parser.HTMLParser):
    """Rows of the table with id="claims" as lists of cell texts."""

    def __init__(self):
        super().__init__()
        self.rows, self._in, self._row, self._cell = [], False, None, None

    def handle_starttag(self, tag, attrs):
        if tag == "table" and dict(attrs).get("id") == "claims":
            self._in = True
        elif self._in and tag == "tr":
            self._row = []
        elif self._in and tag == "td" and self._row is not None:
            self._cell = ""

    def handle_endtag(self, tag):
        if tag == "table":
            self._in = False
        elif tag == "td" and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._row:
            self.rows.append(self._row)
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def test_every_figure_is_a_png_of_the_expected_size(repro_dir):
    root, _, _ = repro_dir
    for name, size in EXPECTED_FIGURES.items():
        path = root / "figures" / f"{name}.png"
        assert path.exists(), name
        assert os.path.getsize(path) > 10_000, name
        assert png_size(path) == size, name
        assert png_is_not_blank(path), name


class TagReader(html.parser.HTMLParser):
    """Every start tag of a page as (tag, attributes); script bodies are not parsed as HTML."""

    def __init__(self):
        super().__init__()
        self.tags = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


def test_the_html_embeds_every_figure_and_loads_nothing_from_outside(repro_dir):
    root, _, _ = repro_dir
    page = (root / "report.html").read_text(encoding="utf-8")
    for name in EXPECTED_FIGURES:
        b64 = base64.b64encode((root / "figures" / f"{name}.png").read_bytes()).decode("ascii")
        assert f"data:image/png;base64,{b64}" in page, name
    reader = TagReader()
    reader.feed(page)
    refs = [a[k] for _, a in reader.tags for k in ("src", "href") if k in a]
    assert refs and all(r.startswith("data:") for r in refs), refs
    tags = {t for t, _ in reader.tags}
    assert not tags & {"link", "iframe", "object", "embed"}, tags
    scripts = [a for t, a in reader.tags if t == "script"]
    assert scripts and all("src" not in a for a in scripts)  # plotly's JavaScript is in the page
    assert "@import" not in page


def test_the_claims_table_matches_reproduction_json(repro_dir):
    root, repro, _ = repro_dir
    reader = TableReader()
    reader.feed((root / "report.html").read_text(encoding="utf-8"))
    assert len(reader.rows) == len(repro["claims"])
    for row, c in zip(reader.rows, repro["claims"]):
        cid, _text, exp, paper, reference, measured, unit, comparison, result = row
        assert cid == c["id"] and exp == c["experiment"] and unit == c["unit"] and comparison == c["comparison"]
        assert reference == c.get("reference", "not stated (reproduction.json of an older swan)")
        assert float(paper) == pytest.approx(c["paper"], rel=5e-4)
        if c.get("measured") is None:
            assert measured == "—"
        else:
            assert float(measured) == pytest.approx(c["measured"], rel=5e-4, abs=1e-12)
        assert result == ("pass" if c["pass"] else "FAIL")


def test_a_missing_experiment_is_a_note_not_a_crash(repro_dir):
    root, _, p = repro_dir
    page = (root / "report.html").read_text(encoding="utf-8")
    assert "fig4_lowgain_comp: no output directory" in page
    assert "left out on purpose by the test" in page
    assert "Figure not drawn" not in page, p.stderr


def test_the_report_draws_the_planned_path_and_docking_plan(repro_dir):
    root, _, _ = repro_dir
    page = (root / "report.html").read_text(encoding="utf-8")
    assert "planned path rebuilt from scenario.resolved.yaml" in page
    assert "plan not drawn" not in page


def test_a_missing_reproduction_json_fails_cleanly(tmp_path):
    p = subprocess.run([sys.executable, "-m", "swan.report", str(tmp_path)], capture_output=True, text=True,
                       env=python_env(), timeout=hang_guard(120))
    assert p.returncode == 2
    assert "reproduction.json" in p.stderr
    assert not (tmp_path / "report.html").exists()


def _chromium():
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        subprocess.run(["apt-get", "install", "-y", "-qq", "--no-install-recommends", "chromium"],
                       capture_output=True, timeout=hang_guard(900))
        exe = shutil.which("chromium")
    if exe is None:
        pytest.skip("chromium is not installed and `apt-get install chromium` failed")
    return exe


def run_chromium(page, *args):
    """Headless Chromium on a file with its own profile; CompletedProcess (text). WebGL runs on
    SwiftShader (the page is our own file), as on a machine without a GPU."""
    profile = tempfile.mkdtemp(prefix="swan-chromium-")
    try:
        return subprocess.run([_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
                               "--disable-quic", "--no-first-run", "--disable-background-networking",
                               "--disable-component-update", "--disable-sync", f"--user-data-dir={profile}",
                               "--enable-logging=stderr", "--v=0", *args, "file://" + str(page)],
                              capture_output=True, text=True, timeout=hang_guard(300))
    finally:
        shutil.rmtree(profile, ignore_errors=True)


# Put first in <head>: records console.error calls, uncaught errors and rejected promises, and
# writes them into the page once it has loaded, where --dump-dom shows them.
CONSOLE_TRAP = """<script>
window.__swanErrors = [];
(function () {
  const original = console.error;
  console.error = function () { window.__swanErrors.push(Array.from(arguments).join(" ")); original.apply(console, arguments); };
  window.addEventListener("error", function (e) { window.__swanErrors.push("error: " + e.message); });
  window.addEventListener("unhandledrejection", function (e) { window.__swanErrors.push("rejection: " + e.reason); });
  window.addEventListener("load", function () { setTimeout(function () {
    const pre = document.createElement("pre");
    pre.id = "swan-console-errors";
    pre.textContent = JSON.stringify(window.__swanErrors);
    document.body.appendChild(pre);
  }, 500); });
})();
</script>"""


def dump_dom(page, tmp_path):
    """(dumped DOM, console errors) of a page in headless Chromium, after its scripts ran."""
    trapped = tmp_path / ("trapped-" + os.path.basename(str(page)))
    text = open(page, encoding="utf-8").read()
    trapped.write_text(text.replace("<head>", "<head>\n" + CONSOLE_TRAP, 1), encoding="utf-8")
    p = run_chromium(trapped, "--virtual-time-budget=15000", "--dump-dom")
    assert p.returncode == 0, p.stderr[-2000:]
    m = re.search(r'<pre id="swan-console-errors">(.*?)</pre>', p.stdout, re.S)
    assert m, "the page did not finish loading: " + p.stderr[-2000:]
    return p.stdout, json.loads(html.unescape(m.group(1))) + [
        line for line in p.stderr.splitlines() if "Uncaught" in line]


def test_the_console_trap_sees_an_error(tmp_path):
    # The check below can fail: a page that throws and logs an error is caught by the same trap.
    bad = tmp_path / "bad.html"
    bad.write_text("<!DOCTYPE html><html><head></head><body><script>console.error('broken');"
                   "null.x;</script></body></html>")
    _, errors = dump_dom(bad, tmp_path)
    assert any("broken" in e for e in errors) and any(e.startswith("error: ") for e in errors), errors


def test_the_report_runs_in_headless_chromium_with_a_3d_canvas_and_no_console_error(repro_dir, tmp_path):
    from swan import report
    root, _, _ = repro_dir
    dom, errors = dump_dom(root / "report.html", tmp_path)
    assert not errors, errors
    start = dom.index(f'<div id="{report.INTERACTIVE_ID}"')
    view = dom[start:dom.index("<h2>Claims</h2>")]
    assert "<canvas" in view                       # plotly drew its WebGL scene
    assert 'class="gl-container"' in view and "scene" in view


def test_the_report_renders_in_headless_chromium_without_console_errors(repro_dir, tmp_path):
    root, _, _ = repro_dir
    shot = tmp_path / "out.png"
    p = run_chromium(root / "report.html", f"--screenshot={shot}", "--window-size=1200,2000",
                     "--virtual-time-budget=15000")
    assert p.returncode == 0, p.stderr[-2000:]
    bad = [line for line in p.stderr.splitlines() if "Uncaught" in line or "ERROR:CONSOLE" in line
           or ":CONSOLE(" in line]
    assert not bad, bad
    assert png_size(shot) == (1200, 2000)
    assert png_is_not_blank(shot)
    if os.environ.get("SWAN_REPORT_SCREENSHOT"):   # keep it where a person asked to see it
        shutil.copyfile(shot, os.environ["SWAN_REPORT_SCREENSHOT"])


def test_swan_plot_writes_the_standard_panel(open_loop_yaml, tmp_path):
    run_dir = tmp_path / "run"
    swan.run_to_dir(open_loop_yaml, run_dir)
    p = subprocess.run([sys.executable, "-m", "swan.plot", str(run_dir)], capture_output=True, text=True,
                       env=python_env(), timeout=hang_guard(300))
    assert p.returncode == 0, p.stderr
    panel = run_dir / "panel.png"
    assert png_size(panel) == (1200, 1300)
    assert png_is_not_blank(panel)


def test_swan_plot_on_a_missing_directory_exits_2(tmp_path):
    p = subprocess.run([sys.executable, "-m", "swan.plot", str(tmp_path / "nope")], capture_output=True, text=True,
                       env=python_env(), timeout=hang_guard(120))
    assert p.returncode == 2
    assert "not a directory" in p.stderr


def test_no_navigation_figure_without_a_nav_run(repro_dir):
    # Every run of the fake reproduction flies on the ideal profile (or predates the navigation
    # columns): the report adds no "Navigation: estimate vs truth" figure and no note about it.
    root, _, _ = repro_dir
    page = (root / "report.html").read_text(encoding="utf-8")
    assert "Navigation: estimate vs truth" not in page
    assert not list((root / "figures").glob("navigation_*.png"))


# ---- the figures, read back from the matplotlib objects the report saves ----------------------

@pytest.fixture(scope="module")
def ctx(repro_dir):
    from swan import report
    root, repro, _ = repro_dir
    return report.Context(root=str(root), reproduction=repro)


def _inside(fig, artist, ax):
    """True when the artist's drawn extent lies within the axes (pixels, after a draw)."""
    fig.canvas.draw()
    a, b = artist.get_window_extent(), ax.get_window_extent()
    return a.x0 >= b.x0 - 1 and a.x1 <= b.x1 + 1 and a.y0 >= b.y0 - 1 and a.y1 <= b.y1 + 1


def test_every_docking_panel_draws_both_heading_arrows_inside_one_shared_scale(ctx):
    from swan import report
    fig, notes = report.draw_docking(ctx)
    axes = fig.axes[:3]
    for ax, (name, _) in zip(axes, report.DOCK_MODES):
        arrows = [p for p in ax.patches if p.get_gid() == report.HEADING_ARROW_GID]
        assert len(arrows) == 2, name   # required heading (or bearing) at P0, final heading
        assert all(_inside(fig, a, ax) for a in arrows), name
        labels = ax.get_legend_handles_labels()[1]
        assert "final heading" in labels, labels
        assert ax.get_legend().get_texts()[0].get_fontsize() >= 9
    assert len({ax.get_xlim() for ax in axes}) == 1 and len({ax.get_ylim() for ax in axes}) == 1
    plt.close(fig)


def test_the_3d_docking_figure_has_equal_3d_axes_heading_arrows_and_three_projections(ctx):
    from swan import report
    fig, notes = report.draw_docking_3d(ctx)
    ax3 = [a for a in fig.axes if a.name == "3d"]
    assert len(ax3) == 1
    ax3 = ax3[0]
    spans = [hi - lo for lo, hi in (ax3.get_xlim(), ax3.get_ylim(), ax3.get_zlim())]
    assert max(spans) == pytest.approx(min(spans), rel=1e-9)
    box = np.asarray(ax3.get_box_aspect(), dtype=float)
    np.testing.assert_allclose(box, box[0], rtol=1e-9)   # a metre is as long along every axis
    quivers = [c for c in ax3.collections if c.get_gid() == report.HEADING_ARROW_GID]
    assert len(quivers) == 2 * len(report.DOCK_MODES)   # start and end of every mode
    # P0 is above the start: the 3-D view shows the climb the plane view cannot.
    tel = ctx.run("fig8_dock_free").telemetry
    assert ax3.get_zlim()[1] > tel["y"][0] + 1.0
    flat = [a for a in fig.axes if a.name != "3d"]
    assert [a.get_xlabel() for a in flat] == ["X0 [m]", "X0 [m]", "−Z0 [m]"]
    assert [a.get_ylabel() for a in flat] == ["−Z0 [m]", "Y0 (up) [m]", "Y0 (up) [m]"]
    assert all(a.get_aspect() == 1.0 for a in flat)
    assert len([p for p in flat[0].patches if p.get_gid() == report.HEADING_ARROW_GID]) == 2 * len(report.DOCK_MODES)
    plt.close(fig)


def test_fig4_shades_the_start_up_that_the_metric_leaves_out(ctx):
    from swan import report
    fig, notes = report.draw_fig4(ctx)
    ax = fig.axes[1]   # axis error, K_y = 400
    start = swan.load_scenario("preset:fig4_sine_comp").params["metrics"]["axis_error_start"]
    spans = [p for p in ax.patches if p.get_gid() == report.EXCLUDED_GID]
    assert len(spans) == 1
    xs = spans[0].get_xy()[:, 0]
    assert (xs.min(), xs.max()) == pytest.approx((0.0, start))
    assert any("axis_error_start" in t for t in ax.get_legend_handles_labels()[1])
    plt.close(fig)


def test_fig4_shades_each_runs_own_window_where_they_differ(ctx):
    from swan import report
    fig, notes = report.draw_fig4(ctx)
    ax = fig.axes[3]   # the other amplitudes and frequencies
    spans = sorted((p.get_xy()[:, 0].max(), p.get_label()) for p in ax.patches if p.get_gid() == report.EXCLUDED_GID)
    want = sorted(swan.load_scenario(f"preset:{n}").params["metrics"]["axis_error_start"]
                  for n in ("fig4_sweep_5deg_1hz", "fig4_sweep_20deg_0p25hz"))
    assert [e for e, _ in spans] == pytest.approx(want) and want[0] != want[1]
    assert report.fig4_sweep_label("fig4_sweep_20deg_0p25hz") == "20°, 0.25 Hz (with compensation)"
    assert any(label.startswith("20°, 0.25 Hz") for _, label in spans)
    plt.close(fig)


def test_fig11_draws_the_deviation_over_time_with_the_bound(ctx, repro_dir):
    from swan import report
    _, repro, _ = repro_dir
    fig, notes = report.draw_path3d(ctx)
    assert len([a for a in fig.axes if a.name == "3d"]) == 1
    dev = [a for a in fig.axes if a.get_ylabel() == "deviation [m]"]
    assert len(dev) == 1
    bound = next(c["paper"] for c in repro["claims"] if c["id"] == "fig11_path_deviation")
    lines = dev[0].get_lines()
    assert any(np.allclose(line.get_ydata(), bound) for line in lines)
    tel = ctx.run("fig11_path").telemetry
    curve = lines[0]
    np.testing.assert_array_equal(curve.get_xdata(), tel["t"])
    np.testing.assert_array_equal(curve.get_ydata(), np.abs(tel["cross_track"]))
    plt.close(fig)


def test_the_roll_figure_names_every_run_and_puts_the_closed_form_where_the_roll_settles(ctx):
    from swan import report
    fig, notes = report.draw_roll(ctx)
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert report.WOBBLE_LABELS["duct_spin_tilt"] in labels and "duct_spin_tilt" not in labels
    settled = ctx.run("wobble_noduct").metric("roll_steady_mean_deg")
    closed = [line for line in fig.axes[0].get_lines() if "closed form" in str(line.get_label())]
    assert len(closed) == 1
    assert np.sign(closed[0].get_ydata()[0]) == np.sign(settled)
    plt.close(fig)


def test_the_report_holds_an_interactive_3d_view_of_every_docking_and_path_run(repro_dir):
    from swan import report
    root, _, _ = repro_dir
    page = (root / "report.html").read_text(encoding="utf-8")
    start = page.index(f'<div id="{report.INTERACTIVE_ID}"')
    view = page[start:page.index("<h2>Claims</h2>")]
    assert "Plotly.newPlot" in view and '"type":"scatter3d"' in view.replace(" ", "")
    for name in ("fig8_dock_free", "fig8_dock_plus90", "fig8_dock_minus90", "fig11_path"):
        assert f'"name":"{name}"' in view.replace(" ", ""), name
        assert f'"name":"{name}: thrust axis"' in view.replace('": "', '":"'), name
    for name in ("fig4_sine_comp", "wobble_duct"):   # not docking or path runs
        assert f'"name":"{name}"' not in view.replace(" ", "")


def test_the_thrust_axis_turns_with_heading_pitch_and_deflection():
    from swan import report
    rng = np.random.default_rng(3)
    n = 50
    tel = {k: rng.uniform(-1.0, 1.0, n) for k in ("delta_d", "delta_r", "heading", "pitch", "roll")}
    axis = report.thrust_axis_world(tel, np.arange(n))
    np.testing.assert_allclose(np.linalg.norm(axis, axis=1), 1.0, rtol=1e-12)
    zero = np.zeros(n)
    level = dict(delta_d=zero, delta_r=zero, pitch=zero, roll=tel["roll"], heading=tel["heading"])
    phi = tel["heading"]   # along x_b: (cos φ, 0, −sin φ) whatever the roll (docs/conventions.md)
    np.testing.assert_allclose(report.thrust_axis_world(level, np.arange(n)),
                               np.column_stack([np.cos(phi), zero, -np.sin(phi)]), atol=1e-12)
    up = dict(delta_d=tel["delta_d"], delta_r=zero, pitch=zero, roll=zero, heading=zero)
    dd = tel["delta_d"]    # δd tilts the axis in the vertical plane of the hull
    np.testing.assert_allclose(report.thrust_axis_world(up, np.arange(n)),
                               np.column_stack([np.cos(dd), np.sin(dd), zero]), atol=1e-12)


def test_a_steep_targets_plan_starts_with_the_spiral_and_is_drawn_as_its_circle():
    """A target 47 m below (a 70 deg first leg) is planned with the height-change spiral first
    (docs/guidance.md §5.1); the report draws that leg on its circle, from the start."""
    from conftest import SOURCE_DIR
    from swan import _swan
    from swan.report_docking import _sample_leg
    sc = _swan.load_scenario_file(os.path.join(SOURCE_DIR, "scenarios", "paper", "fig8_dock_plus90.yaml"),
                                  ["mission.dock.target=[8.75,-47.31,32.49]"])
    plan = _swan.plan_docking(sc)
    assert plan["status"] == "ok" and plan["spiral"]
    leg = plan["legs"][0]
    assert leg["kind"] == "spiral" and leg["radius"] == pytest.approx(10.0)
    pts = _sample_leg(leg)
    centre = np.array(leg["centre"])
    assert np.allclose(np.hypot(*(pts - centre).T), leg["radius"])
    assert np.allclose(pts[0], leg["from"])
    assert np.allclose(pts[-1], leg["to"], atol=1e-6)
    assert plan["legs"][1]["from"] == pytest.approx(leg["to"])
    # The paper's own mission has none.
    plain = _swan.plan_docking(_swan.load_scenario_file(
        os.path.join(SOURCE_DIR, "scenarios", "paper", "fig8_dock_plus90.yaml"), []))
    assert not plain["spiral"] and all(l["kind"] != "spiral" for l in plain["legs"])
