"""The navigation figure: `python3 -m swan.plot` / `swan plot` write RUN_DIR/navigation.png for a
run that flew on the navigation filter, skip it (one line on stderr) for the ideal profile and for
telemetry without the navigation columns, and `python3 -m swan.report` adds a "Navigation:
estimate vs truth" figure for every experiment whose run has a non-trivial estimate.

The runs are made with the CLI (the telemetry columns come from the C++ recorder) and kept short.
"""
import base64
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import swan
from conftest import SOURCE_DIR, hang_guard, png_is_not_blank, png_size, python_env
from swan import plot as swan_plot
from swan import report as swan_report
from swan.rundata import read_run

PATH_YAML = os.path.join(SOURCE_DIR, "scenarios", "paper", "fig11_path.yaml")
NAV_SIZE_PX = (1200, 1300)   # NAV_SIZE_IN × PANEL_DPI, as docs/python.md promises
NAV_COLUMNS = ["current_x", "current_y", "current_z",
               "x_est", "y_est", "z_est", "u_est", "v_est", "w_est", "heading_est", "pitch_est", "roll_est",
               "current_x_est", "current_y_est", "current_z_est",
               "x_err", "y_err", "z_err", "u_err", "v_err", "w_err", "heading_err", "pitch_err", "roll_err",
               "current_x_err", "current_y_err", "current_z_err", "nav_health"]


def make_run(run_cli, out, *sets):
    args = ["run", PATH_YAML, "--out", out, "--set", "simulation.duration=20"]
    for s in sets:
        args += ["--set", s]
    p = run_cli(*args)
    assert p.returncode in (0, 1), p.stderr
    with open(os.path.join(out, "telemetry.csv")) as f:
        header = f.readline().strip().split(",")
    missing = [c for c in NAV_COLUMNS if c not in header]
    if missing:
        pytest.fail(f"the swan CLI writes no {missing[0]} column: the build is older than the source")
    return out


@pytest.fixture(scope="module")
def nav_run(run_cli, tmp_path_factory):
    return make_run(run_cli, str(tmp_path_factory.mktemp("nav") / "run"), "sensors.profile=mems_nav")


@pytest.fixture(scope="module")
def ideal_run(run_cli, tmp_path_factory):
    return make_run(run_cli, str(tmp_path_factory.mktemp("ideal") / "run"))


def copy_run(src, dst):
    shutil.copytree(src, dst)
    for png in ("panel.png", "navigation.png"):
        if os.path.exists(os.path.join(dst, png)):
            os.remove(os.path.join(dst, png))
    return str(dst)


def swan_plot_module(run_dir, *extra):
    return subprocess.run([sys.executable, "-m", "swan.plot", str(run_dir), *extra], capture_output=True,
                          text=True, env=python_env(), timeout=hang_guard(300))


def test_a_mems_nav_run_gets_navigation_png(nav_run, tmp_path):
    run_dir = copy_run(nav_run, tmp_path / "run")
    p = swan_plot_module(run_dir)
    assert p.returncode == 0, p.stderr
    nav = os.path.join(run_dir, "navigation.png")
    assert p.stdout.splitlines() == [os.path.join(run_dir, "panel.png"), nav]
    assert "not written" not in p.stderr
    assert png_size(nav) == NAV_SIZE_PX
    assert png_is_not_blank(nav)
    assert png_size(os.path.join(run_dir, "panel.png")) == (1200, 1300)


def test_swan_plot_in_the_cli_lists_both_files(swan_cli, nav_run, tmp_path):
    run_dir = copy_run(nav_run, tmp_path / "run")
    env = python_env()
    # The CLI puts its own package directory first on PYTHONPATH; SWAN_PYTHONPATH makes it use
    # the package this test imports (the same one under CTest).
    env["SWAN_PYTHONPATH"] = os.path.dirname(os.path.dirname(os.path.abspath(swan.__file__)))
    p = subprocess.run([swan_cli, "plot", run_dir], capture_output=True, text=True, env=env,
                       timeout=hang_guard(300))
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert [os.path.basename(x) for x in lines] == ["panel.png", "navigation.png"]
    assert all(os.path.isfile(x) for x in lines)


def test_an_ideal_run_gets_no_navigation_png(ideal_run, tmp_path):
    run_dir = copy_run(ideal_run, tmp_path / "run")
    tel = read_run(run_dir).telemetry
    assert all(np.all(tel[c] == 0.0) for c in swan_plot.NAV_ERROR_COLUMNS)
    p = swan_plot_module(run_dir)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == [os.path.join(run_dir, "panel.png")]
    notes = [line for line in p.stderr.splitlines() if line.strip()]
    assert len(notes) == 1 and "navigation.png not written" in notes[0] and "equals the truth" in notes[0], notes
    assert not os.path.exists(os.path.join(run_dir, "navigation.png"))
    assert png_is_not_blank(os.path.join(run_dir, "panel.png"))


def strip_nav_columns(run_dir):
    """Rewrites telemetry.csv as an older swan wrote it: no navigation columns."""
    path = os.path.join(run_dir, "telemetry.csv")
    with open(path) as f:
        rows = [line.rstrip("\n").split(",") for line in f if line.strip()]
    keep = [k for k, name in enumerate(rows[0]) if name not in NAV_COLUMNS]
    with open(path, "w") as f:
        for r in rows:
            f.write(",".join(r[k] for k in keep) + "\n")


def test_old_telemetry_without_nav_columns_is_skipped_not_a_crash(nav_run, tmp_path):
    run_dir = copy_run(nav_run, tmp_path / "old")
    strip_nav_columns(run_dir)
    run = read_run(run_dir)
    assert "x_err" not in run.telemetry and "x" in run.telemetry
    assert "no navigation columns" in swan_plot.navigation_skip_reason(run)
    p = swan_plot_module(run_dir)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == [os.path.join(run_dir, "panel.png")]
    assert "navigation.png not written" in p.stderr and "no navigation columns" in p.stderr
    assert "Traceback" not in p.stderr
    assert not os.path.exists(os.path.join(run_dir, "navigation.png"))
    # Called directly, the figure draws "no data" axes rather than raising.
    fig = swan_plot.navigation_figure(run)
    out = swan_plot.save_figure(fig, str(tmp_path / "old_nav.png"))
    assert png_size(out) == NAV_SIZE_PX


def test_out_and_no_nav_options(nav_run, tmp_path):
    run_dir = copy_run(nav_run, tmp_path / "run")
    p = swan_plot_module(run_dir, "--out", str(tmp_path / "mine.png"))
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == [str(tmp_path / "mine.png"), str(tmp_path / "mine-navigation.png")]
    assert png_size(tmp_path / "mine-navigation.png") == NAV_SIZE_PX
    p = swan_plot_module(run_dir, "--no-nav")
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == [os.path.join(run_dir, "panel.png")]
    assert not os.path.exists(os.path.join(run_dir, "navigation.png"))


def test_health_spans():
    t = np.arange(10) * 0.1
    mask = np.array([1, 1, 0, 0, 1, 0, 0, 0, 1, 1], dtype=bool)
    spans = swan_plot.health_spans(t, mask)
    assert [(round(a, 9), round(w, 9)) for a, w in spans] == [(0.0, 0.2), (0.4, 0.1), (0.8, 0.2)]
    assert swan_plot.health_spans(t, np.zeros(10, dtype=bool)) == []
    assert swan_plot.health_spans(np.empty(0), np.empty(0, dtype=bool)) == []


def test_the_figure_shades_health_bits_and_survives_nan(nav_run, tmp_path):
    run = read_run(nav_run)
    tel = run.telemetry
    n = tel["t"].size
    health = np.zeros(n)
    health[:5] = 64              # not initialised
    health[50:70] = 1 | 2        # DVL and fix stale
    health[100:103] = 16 | 32    # both rejected
    tel["nav_health"] = health
    tel["x_err"] = tel["x_err"].copy()
    tel["x_err"][n // 2:] = np.nan   # a diverged tail
    fig = swan_plot.navigation_figure(run)
    labels = [p.get_label() for p in fig.legends[0].get_patches()] if fig.legends else []
    assert any("stale" in s for s in labels) and any("rejected" in s for s in labels), labels
    out = swan_plot.save_figure(fig, str(tmp_path / "nav.png"))
    assert png_size(out) == NAV_SIZE_PX and png_is_not_blank(out)
    s = swan_plot.navigation_stats(run)
    assert np.isfinite(s["position_rms"]) and np.isfinite(s["heading_max"])


def test_navigation_stats_are_those_of_the_telemetry(nav_run):
    run = read_run(nav_run)
    tel = run.telemetry
    s = swan_plot.navigation_stats(run)
    pos = np.sqrt(tel["x_err"] ** 2 + tel["y_err"] ** 2 + tel["z_err"] ** 2)
    cur = np.sqrt(tel["current_x_err"] ** 2 + tel["current_y_err"] ** 2 + tel["current_z_err"] ** 2)
    head = np.rad2deg(np.abs(tel["heading_err"]))
    assert s["position_rms"] == pytest.approx(np.sqrt(np.mean(pos ** 2)))
    assert s["position_max"] == pytest.approx(pos.max())
    assert s["heading_rms"] == pytest.approx(np.sqrt(np.mean(head ** 2)))
    assert s["heading_max"] == pytest.approx(head.max())
    assert s["current_max"] == pytest.approx(cur.max())
    assert 0.0 < s["position_max"] < 5.0 and 0.0 < s["heading_max"] < 10.0
    # summary.json's maximum is over every step, so at least that of the recorded rows.
    assert run.metric("nav_position_error_max_m") >= s["position_max"] - 1e-9


@pytest.fixture(scope="module")
def nav_repro(nav_run, ideal_run, tmp_path_factory):
    """A fake reproduction: the ideal run as fig11_path, the nav run twice (under the preferred
    name and under another, listed first), and a listed experiment without a directory."""
    root = tmp_path_factory.mktemp("nav_repro")
    copy_run(ideal_run, root / "fig11_path")
    copy_run(nav_run, root / "other_nav_run")
    copy_run(nav_run, root / "fig11_path_mems_nav")
    experiments = [{"name": "other_nav_run", "dir": "other_nav_run", "status": "finished", "figure": "nav"},
                   {"name": "fig11_path_mems_nav", "dir": "fig11_path_mems_nav", "status": "finished",
                    "figure": "fig11"},
                   {"name": "fig11_path", "dir": "fig11_path", "status": "finished", "figure": "fig11"},
                   {"name": "not_run_nav", "dir": "not_run_nav", "status": "not_run", "figure": "nav"}]
    repro = {"claims": [], "experiments": experiments}
    (root / "reproduction.json").write_text(json.dumps(repro))
    p = subprocess.run([sys.executable, "-m", "swan.report", str(root)], capture_output=True, text=True,
                       env=python_env(), timeout=hang_guard(600))
    assert p.returncode == 0, p.stderr
    return root, repro, p


def test_the_report_has_a_navigation_figure_per_nav_run(nav_repro, nav_run):
    root, _, p = nav_repro
    page = (root / "report.html").read_text(encoding="utf-8")
    assert "Navigation: estimate vs truth" in page
    first = page.index("Navigation: estimate vs truth (fig11_path_mems_nav)")
    assert first < page.index("Navigation: estimate vs truth (other_nav_run)")   # preferred name first
    assert "Navigation: estimate vs truth (fig11_path)" not in page           # ideal run: no figure
    assert "Figure not drawn" not in page, p.stderr
    for name in ("fig11_path_mems_nav", "other_nav_run"):
        png = root / "figures" / f"navigation_{name}.png"
        assert png_size(png) == NAV_SIZE_PX and png_is_not_blank(png)
        b64 = base64.b64encode(png.read_bytes()).decode("ascii")
        assert f"data:image/png;base64,{b64}" in page
    assert not (root / "figures" / "navigation_fig11_path.png").exists()


def test_the_navigation_caption_gives_the_error_statistics(nav_repro, nav_run):
    root, _, _ = nav_repro
    page = (root / "report.html").read_text(encoding="utf-8")
    s = swan_plot.navigation_stats(read_run(nav_run))
    start = page.index("<figcaption>Navigation: estimate vs truth (fig11_path_mems_nav)")
    caption = page[start:page.index("</figcaption>", start)]
    for key, unit in (("position", "m"), ("heading", "deg"), ("current", "m/s")):
        assert f"{key} error RMS {s[key + '_rms']:.4g} {unit}, max {s[key + '_max']:.4g} {unit}" in caption, caption


def test_nav_experiments_order_and_selection(nav_repro):
    root, repro, _ = nav_repro
    ctx = swan_report.Context(root=str(root), reproduction=repro)
    assert swan_report.nav_experiments(ctx) == ["fig11_path_mems_nav", "other_nav_run"]
    # Fig. 11 stays the paper's run even when a variant with figure "fig11" is listed first.
    fig, _ = swan_report.draw_path3d(ctx)
    titles = " ".join(ax.get_title() for ax in fig.axes)
    import matplotlib.pyplot as plt
    plt.close(fig)
    assert "fig11_path," in titles and "fig11_path_mems_nav" not in titles, titles
