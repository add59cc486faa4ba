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

import pytest

import swan
from conftest import hang_guard, png_is_not_blank, png_size, python_env

# The pixel sizes docs/python.md promises for the report's figures.
EXPECTED_FIGURES = {
    "fig4_axis_error": (1200, 800),
    "fig8_docking_plane": (1500, 600),
    "fig10_heading_pitch": (1200, 700),
    "fig11_path": (1200, 1000),
    "wobble_roll": (1200, 500),
}

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
RUNS = [  # (experiment, figure, scenario, duration [s])
    ("fig4_sine_comp", "fig4", "preset:fig4_sine_comp", 3.0),
    ("fig4_sine_nocomp", "fig4", "preset:fig4_sine_nocomp", 3.0),
    ("wobble_duct", "wobble", "preset:wobble_duct", 4.0),
    ("wobble_noduct", "wobble", "preset:wobble_noduct", 4.0),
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
                       "paper": bound, "measured": measured, "unit": unit, "comparison": "<=",
                       "pass": abs(measured) <= bound})

    at_most("fig4_axis_error_comp", "fig4_sine_comp", "axis_error_max_deg", 0.5, "deg")
    at_most("wobble_free_roll", "wobble_duct", "roll_steady_max_abs_deg", 0.5, "deg")
    at_most("dock_free_position", "fig8_dock_free", "dock_position_error_m", 0.5, "m")
    at_most("fig11_path_deviation", "fig11_path", "cross_track_max_m", 0.8, "m")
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


def test_the_html_embeds_every_figure_and_loads_nothing_from_outside(repro_dir):
    root, _, _ = repro_dir
    page = (root / "report.html").read_text(encoding="utf-8")
    for name in EXPECTED_FIGURES:
        b64 = base64.b64encode((root / "figures" / f"{name}.png").read_bytes()).decode("ascii")
        assert f"data:image/png;base64,{b64}" in page, name
    refs = re.findall(r'(?:src|href)\s*=\s*"([^"]*)"', page)
    assert refs and all(r.startswith("data:") for r in refs), refs
    assert "<script" not in page and "<link" not in page and "@import" not in page
    assert "http://" not in page and "https://" not in page


def test_the_claims_table_matches_reproduction_json(repro_dir):
    root, repro, _ = repro_dir
    reader = TableReader()
    reader.feed((root / "report.html").read_text(encoding="utf-8"))
    assert len(reader.rows) == len(repro["claims"])
    for row, c in zip(reader.rows, repro["claims"]):
        cid, _text, exp, paper, measured, unit, comparison, result = row
        assert cid == c["id"] and exp == c["experiment"] and unit == c["unit"] and comparison == c["comparison"]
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


def test_the_report_renders_in_headless_chromium_without_console_errors(repro_dir, tmp_path):
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        subprocess.run(["apt-get", "install", "-y", "-qq", "--no-install-recommends", "chromium"],
                       capture_output=True, timeout=hang_guard(900))
        exe = shutil.which("chromium")
    if exe is None:
        pytest.skip("chromium is not installed and `apt-get install chromium` failed")
    root, _, _ = repro_dir
    shot = tmp_path / "out.png"
    profile = tempfile.mkdtemp(prefix="swan-chromium-")
    try:
        p = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                            "--disable-background-networking", "--disable-component-update", "--disable-sync",
                            f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0",
                            f"--screenshot={shot}", "--window-size=1200,2000",
                            "file://" + str(root / "report.html")],
                           capture_output=True, text=True, timeout=hang_guard(300))
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    assert p.returncode == 0, p.stderr[-2000:]
    bad = [line for line in p.stderr.splitlines() if "Uncaught" in line or "ERROR:CONSOLE" in line
           or ":CONSOLE(" in line]
    assert not bad, bad
    assert png_size(shot) == (1200, 2000)
    assert png_is_not_blank(shot)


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
