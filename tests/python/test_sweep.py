"""swan.sweep (the package swan.sweeps): Dask and serial runs agree, resume keeps finished rows
(after a stop, a SIGKILL, SIGINT or SIGTERM), failures are rows, plots and the report section.
Sampling, grids, spec files and the command line: test_sweep_cli.py.

Every run is the 2 s open-loop scenario of tests/python/data (about 10 ms each).
"""
import csv
import io
import json
import math
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

import swan
from swan.sweeps import execute, store  # the modules behind swan.sweep()
from conftest import DATA_DIR, hang_guard, png_is_not_blank, png_size, python_env, read, strip_wall_time

# distributed 2022.12 on Debian's tornado warns when a LocalCluster starts its event loop.
pytestmark = pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")

BASE = os.path.join(DATA_DIR, "open_loop_short.yaml")

# 2 grid points × 5 samples; the friction grid point -0.01 is out of bounds, so half the rows
# are "invalid" rows. The current is a vector with one sampled component.
PARAMS = {
    "drives.coulomb_friction": [-0.01, 0.01],
    "controller.open_loop.sine_amplitude_deg": {"uniform": [3.0, 9.0]},
    "environment.current": {"vector": [{"normal": [0.0, 0.1]}, 0, 0]},
}



def same_row(a, b, skip=("wall_time",)):
    """Row equality with NaN == NaN (an invalid row has no metrics)."""
    assert a.keys() == b.keys()
    for k in a:
        if k in skip:
            continue
        x, y = a[k], b[k]
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            continue
        if x != y:
            return False
    return True



# ---- Dask vs serial ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def serial_and_dask(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweeps")
    serial = swan.sweep(BASE, PARAMS, n=5, seed=7, client="serial", out=root / "serial", progress=False,
                        metrics=["axis_error_max_deg"])
    dask = swan.sweep(BASE, PARAMS, n=5, seed=7, client=None, workers=2, out=root / "dask", progress=False,
                      metrics=["axis_error_max_deg"])
    return root, serial, dask


def test_a_local_cluster_gives_the_rows_of_a_serial_run(serial_and_dask):
    root, serial, dask = serial_and_dask
    assert dask.stats["workers"] == 2 and dask.stats["executor"].startswith("LocalCluster")
    assert serial.stats["executor"] == "serial"
    assert len(serial) == len(dask) == 10
    assert [r["row"] for r in dask.rows] == list(range(10))
    assert all(same_row(a, b) for a, b in zip(serial.rows, dask.rows))
    # The files too: byte for byte once the wall_time column is removed.
    assert strip_wall_time(read(root / "serial" / "rows.csv")) == strip_wall_time(read(root / "dask" / "rows.csv"))
    assert serial.columns[-1] == "wall_time"
    assert all(r["wall_time"] > 0 for r in dask.rows)


def test_each_row_is_the_run_of_its_overrides(serial_and_dask):
    _, serial, _ = serial_and_dask
    plan = swan.sweep_plan(BASE, PARAMS, n=5, seed=7)
    for i in (5, 9):  # valid rows: friction 0.01
        res = swan.run(BASE, overrides=dict(o.split("=", 1) for o in plan.overrides(i)))  # with telemetry
        row = serial.rows[i]
        assert row["status"] == res.status and row["success"] == res.success
        for name, value in res.metrics.items():
            assert row[name] == value, name  # bit for bit: the no-telemetry path changes nothing
        assert row["sim_time"] == res.sim_time
        assert row["environment.current[0]"] == plan.row(i)[0]["environment.current"][0]
    # The sampled values changed the physics: the axis error differs between the valid rows.
    errs = serial.column("axis_error_max_deg")[5:]
    assert np.unique(errs).size == 5


def test_a_config_error_is_a_row_with_its_message(serial_and_dask):
    _, serial, dask = serial_and_dask
    for res in (serial, dask):
        bad = [r for r in res.rows if r["drives.coulomb_friction"] == -0.01]
        assert len(bad) == 5
        for r in bad:
            assert r["status"] == "invalid" and r["success"] is False
            assert "drives.coulomb_friction" in r["message"] and "-0.01" in r["message"]
            assert math.isnan(r["axis_error_max_deg"]) and math.isnan(r["sim_time"])
        good = [r for r in res.rows if r["drives.coulomb_friction"] == 0.01]
        assert all(r["status"] == "finished" and r["success"] for r in good)
    assert serial.status_counts() == {"invalid": 5, "finished": 5}


def test_a_failed_criterion_is_a_row_with_the_criterion(tmp_path):
    res = swan.sweep(BASE, {"criteria.axis_error_max_deg": [1e-6, 10.0]}, client="serial", progress=False)
    assert [r["success"] for r in res.rows] == [False, True]
    assert res.rows[0]["status"] == "finished"
    assert res.rows[0]["failed_criteria"].startswith("axis_error_max_deg = ")
    assert res.rows[1]["failed_criteria"] == ""


def test_result_columns_and_dataframe(serial_and_dask):
    _, serial, _ = serial_and_dask
    cols = serial.columns
    assert cols[:5] == ["row", "drives.coulomb_friction", "controller.open_loop.sine_amplitude_deg",
                        "environment.current[0]", "environment.current[1]"]
    assert cols.index("status") < cols.index("axis_error_max_deg") < cols.index("sim_time")
    assert serial.column("success").dtype == bool
    assert serial.column("axis_error_max_deg").dtype == np.float64
    spec = json.loads(read(os.path.join(serial.out_dir, "sweep.json")))
    assert spec["n"] == 5 and spec["seed"] == 7 and spec["rows"] == 10 and spec["columns"] == cols
    assert spec["swan_version"] == swan.__version__ and "base_yaml" in spec
    pd = pytest.importorskip("pandas")
    df = serial.dataframe()
    assert list(df.columns) == cols and len(df) == 10
    assert isinstance(df, pd.DataFrame)


# ---- resume -----------------------------------------------------------------------------------

class Stop(Exception):
    pass


def test_resume_reruns_nothing_that_finished(tmp_path, monkeypatch):
    params = {"controller.open_loop.sine_amplitude_deg": {"uniform": [3.0, 9.0]},
              "drives.coulomb_friction": [0.008, 0.012]}
    out = tmp_path / "sweep"

    def stop_after(k):
        def cb(done, total):
            if done >= k:
                raise Stop()
        return cb

    with pytest.raises(Stop):
        swan.sweep(BASE, params, n=4, seed=3, client="serial", out=out, progress=stop_after(3))
    first = list(csv.DictReader(io.StringIO(read(out / "rows.csv"))))
    assert len(first) == 3
    kept = {int(r["row"]): r["wall_time"] for r in first}
    # A kill in the middle of a write leaves a cut-off line: it must be dropped and run again.
    with open(out / "rows.csv", "a", encoding="utf-8") as f:
        f.write("3,5.1,0.008,finished,tr")

    # A different spec is refused and leaves the directory alone.
    before = read(out / "rows.csv")
    with pytest.raises(swan.SweepDirError, match="seed"):
        swan.sweep(BASE, params, n=4, seed=4, client="serial", out=out, resume=True, progress=False)
    with pytest.raises(swan.SweepDirError, match="already holds a sweep"):
        swan.sweep(BASE, params, n=4, seed=3, client="serial", out=out, progress=False)
    assert read(out / "rows.csv") == before

    calls = []
    real = execute._run_one
    monkeypatch.setattr(execute, "_run_one", lambda base, row, ov: calls.append(row) or real(base, row, ov))
    res = swan.sweep(BASE, params, n=4, seed=3, client="serial", out=out, resume=True, progress=False)
    assert sorted(calls) == [i for i in range(8) if i not in kept]
    assert res.stats["resumed"] == 3 and res.stats["ran"] == 5
    final = list(csv.DictReader(io.StringIO(read(out / "rows.csv"))))
    assert [int(r["row"]) for r in final] == list(range(8))
    for r in final:  # the kept rows are the old ones: their wall times are untouched
        if int(r["row"]) in kept:
            assert r["wall_time"] == kept[int(r["row"])]

    monkeypatch.setattr(execute, "_run_one", real)
    whole = swan.sweep(BASE, params, n=4, seed=3, client="serial", out=tmp_path / "whole", progress=False)
    assert strip_wall_time(read(out / "rows.csv")) == strip_wall_time(read(tmp_path / "whole" / "rows.csv"))
    assert all(same_row(a, b) for a, b in zip(res.rows, whole.rows))


# Runs `python -m swan.sweeps ARGS` with the row writer wrapped so that the process SIGKILLs itself
# in the middle of writing row KILL_AT (half of the line flushed): the kill lands at a known point
# whatever the machine's speed (no polling race with a sweep that may finish first).
KILLING_SWEEP = """
import os, signal, sys
from swan.sweeps import cli, store
kill_at = int(sys.argv[1])
written = []
plain_write = store._RowWriter.write
def write(self, row):
    if len(written) == kill_at:
        text = store._csv_text(self._columns, [row], header=False)
        self._f.write(text[: len(text) // 2])
        self._f.flush()
        os.kill(os.getpid(), signal.SIGKILL)
    plain_write(self, row)
    written.append(row)
store._RowWriter.write = write
sys.exit(cli.main(sys.argv[2:]))
"""


def test_resume_after_a_sigkill(tmp_path):
    """The CLI killed with SIGKILL in the middle of a sweep (and of a row's line), then resumed."""
    spec = tmp_path / "kill.sweep.yaml"
    spec.write_text(f"base: {BASE}\nparameters:\n  simulation.duration: 30\n"
                    f"  controller.open_loop.sine_amplitude_deg: {{uniform: [3, 9]}}\nn: 30\nseed: 8\n")
    out = tmp_path / "out"
    args = [str(spec), "--serial", "--out", str(out)]
    killed = subprocess.run([sys.executable, "-c", KILLING_SWEEP, "5", *args], env=python_env(),
                            capture_output=True, text=True, timeout=hang_guard(600))
    assert killed.returncode == -signal.SIGKILL, killed.stderr
    text = read(out / "rows.csv")
    assert not text.endswith("\n"), "the kill was meant to cut the last line"
    kept = {int(r["row"]): r["wall_time"] for r in csv.DictReader(io.StringIO(text[: text.rfind("\n") + 1]))}
    assert len(kept) == 5
    cmd = [sys.executable, "-m", "swan.sweeps", *args]
    p = subprocess.run(cmd + ["--resume"], env=python_env(), capture_output=True, text=True, timeout=hang_guard(600))
    assert p.returncode == 0, p.stderr
    assert f"({30 - len(kept)} run now, {len(kept)} kept from before)" in p.stdout
    final = list(csv.DictReader(io.StringIO(read(out / "rows.csv"))))
    assert [int(r["row"]) for r in final] == list(range(30))
    assert all(r["wall_time"] == kept[int(r["row"])] for r in final if int(r["row"]) in kept)
    whole = swan.run_plan(swan.load_sweep_spec(spec).plan(), client="serial", out=tmp_path / "whole", progress=False)
    assert len(whole) == 30
    assert strip_wall_time(read(out / "rows.csv")) == strip_wall_time(read(tmp_path / "whole" / "rows.csv"))


STOPPING_SWEEP = """
import os, signal, sys
from swan.sweeps import cli, store
stop_at, signum = int(sys.argv[1]), int(sys.argv[2])
written = [0]
plain_write = store._RowWriter.write
def write(self, row):
    plain_write(self, row)
    written[0] += 1
    if written[0] == stop_at:  # the signal lands right after a whole row, at the same point everywhere
        os.kill(os.getpid(), signum)
store._RowWriter.write = write
code = cli.main(sys.argv[3:])
me = str(os.getpid())
children = 0
for d in os.listdir("/proc"):
    if d.isdigit():
        try:
            with open(f"/proc/{d}/stat") as f:
                st = f.read()
        except OSError:
            continue
        if st[st.rfind(")") + 2:].split()[1] == me:
            with open(f"/proc/{d}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\\0", b" ").decode(errors="replace")
            if "multiprocessing.resource_tracker" in cmd:
                continue  # multiprocessing's helper: it ends when this process does, and is no worker
            print("child:", st[st.rfind(")") + 2:].split()[0], cmd)
            children += 1
print("children left:", children)
sys.exit(code)
"""


@pytest.mark.parametrize("signum,executor", [(signal.SIGTERM, "serial"), (signal.SIGINT, "serial"),
                                             (signal.SIGTERM, "cluster")])
def test_sigterm_and_sigint_stop_the_sweep_with_whole_rows_and_exit_128_plus_the_signal(tmp_path, signum, executor):
    """SIGINT or SIGTERM half-way: exit 128 + N, the local cluster shut down (no child process
    left), rows.csv holds whole rows only, no temporary file is left, and --resume completes the
    same sweep as an uninterrupted one."""
    spec = tmp_path / "stop.sweep.yaml"
    spec.write_text(f"base: {BASE}\nparameters:\n  simulation.duration: 30\n"
                    f"  controller.open_loop.sine_amplitude_deg: {{uniform: [3, 9]}}\nn: 12\nseed: 4\n")
    out = tmp_path / "out"
    args = [str(spec), "--out", str(out)] + (["--serial"] if executor == "serial" else ["--workers", "1"])
    stopped = subprocess.run([sys.executable, "-c", STOPPING_SWEEP, "4", str(int(signum)), *args], env=python_env(),
                             capture_output=True, text=True, timeout=hang_guard(600))
    assert stopped.returncode == 128 + signum, stopped.stderr
    assert f"interrupted by signal {int(signum)}" in stopped.stderr
    assert "children left: 0" in stopped.stdout, stopped.stdout
    text = read(out / "rows.csv")
    assert text.endswith("\n")
    kept = list(csv.DictReader(io.StringIO(text)))
    assert len(kept) == 4 and all(len(r) == len(kept[0]) for r in kept)
    assert sorted(os.listdir(out)) == ["rows.csv", "sweep.json"]  # no .tmp, no summary of an unfinished sweep
    p = subprocess.run([sys.executable, "-m", "swan.sweeps", *args, "--resume"], env=python_env(), capture_output=True,
                       text=True, timeout=hang_guard(600))
    assert p.returncode == 0, p.stderr
    assert "(8 run now, 4 kept from before)" in p.stdout
    whole = swan.run_plan(swan.load_sweep_spec(spec).plan(), client="serial", out=tmp_path / "whole", progress=False)
    assert len(whole) == 12
    assert strip_wall_time(read(out / "rows.csv")) == strip_wall_time(read(tmp_path / "whole" / "rows.csv"))


def test_an_interrupted_atomic_write_leaves_no_temporary_file(tmp_path, monkeypatch):
    target = tmp_path / "sweep.json"

    def stop(*_args):
        raise KeyboardInterrupt
    monkeypatch.setattr(store.os, "replace", stop)
    with pytest.raises(KeyboardInterrupt):
        store._write_atomic(str(target), "{}\n")
    assert os.listdir(tmp_path) == []


def test_overwrite_replaces_the_sweep_files_only(tmp_path):
    out = tmp_path / "s"
    swan.sweep(BASE, {"vehicle.mass": [80, 90]}, client="serial", out=out, progress=False)
    (out / "hist_x.png").write_bytes(b"old plot")
    (out / "notes.txt").write_text("mine")
    res = swan.sweep(BASE, {"vehicle.mass": [85]}, client="serial", out=out, overwrite=True, progress=False)
    assert len(res) == 1 and read(out / "rows.csv").count("\n") == 2
    assert json.loads(read(out / "sweep.json"))["parameters"] == {"vehicle.mass": [85]}
    assert not (out / "hist_x.png").exists() and read(out / "notes.txt") == "mine"


def test_progress_callback_sees_every_row(tmp_path):
    seen = []
    swan.sweep(BASE, {"vehicle.mass": [80, 85, 90]}, client="serial", progress=lambda d, t: seen.append((d, t)))
    assert seen == [(0, 3), (1, 3), (2, 3), (3, 3)]


# ---- plots and report -------------------------------------------------------------------------

def test_sweep_plots_and_report_section(serial_and_dask, tmp_path):
    from swan import sweep_plot, report
    _, serial, _ = serial_and_dask
    # Success-rate bins against a direct count over the rows.
    x = serial.column("controller.open_loop.sine_amplitude_deg")
    ok = serial.column("success")
    table = sweep_plot.success_by_bin(x, ok, nbins=3, max_discrete=0)
    lo, hi = x.min(), x.max()
    for k, b in enumerate(table):
        in_bin = [(lo + k * (hi - lo) / 3 <= v <= lo + (k + 1) * (hi - lo) / 3) for v in x]
        if k < 2:  # the upper edge belongs to the next bin, except for the last
            in_bin = [f and v < lo + (k + 1) * (hi - lo) / 3 for f, v in zip(in_bin, x)]
        assert b["n"] == sum(in_bin) and b["successes"] == sum(f and s for f, s in zip(in_bin, ok))
    assert sum(b["n"] for b in table) == len(x)
    a, b = sweep_plot.wilson(5, 10)  # textbook value: 0.2366 .. 0.7634
    assert (round(a, 4), round(b, 4)) == (0.2366, 0.7634)

    paths = sweep_plot.write_sweep_plots(serial.out_dir, str(tmp_path / "png"))
    names = sorted(os.path.basename(p) for p in paths)
    assert names == ["hist_axis_error_max_deg.png", "scatter_axis_error_max_deg.png", "success_rate.png"]
    assert png_size(tmp_path / "png" / "hist_axis_error_max_deg.png") == (800, 500)
    # Three swept numeric columns (the friction grid, the amplitude, the sampled current
    # component): one 500 px panel each.
    assert png_size(tmp_path / "png" / "success_rate.png") == (1500, 450)
    assert all(png_is_not_blank(p) for p in paths)

    # A reproduction folder with the sweep inside it: found without being named.
    root = tmp_path / "repro"
    root.mkdir()
    (root / "reproduction.json").write_text(json.dumps({"claims": [], "experiments": []}))
    import shutil
    shutil.copytree(serial.out_dir, root / "friction_sweep")
    p = subprocess.run([sys.executable, "-m", "swan.report", str(root)], capture_output=True, text=True,
                       env=python_env(), timeout=hang_guard(300))
    assert p.returncode == 0, p.stderr
    page = read(root / "report.html")
    assert "<h2>Claims</h2>" in page and 'id="sweep-friction_sweep"' in page
    assert f'data-success-rate="{serial.success_rate():.6g}"' in page
    assert page.count("data:image/png;base64,") >= 3
    # A sweep directory alone, and a --sweep that is not one.
    assert report.main([serial.out_dir]) == 0
    assert "SWAN: sweep report" in read(os.path.join(serial.out_dir, "report.html"))
    assert report.main([str(root), "--sweep", str(tmp_path)]) == 2


def test_a_row_that_did_not_run_has_empty_cells(tmp_path):
    res = swan.sweep(BASE, {"drives.coulomb_friction": [-0.01, 0.01]}, client="serial", out=tmp_path / "s",
                     progress=False)
    rows = list(csv.DictReader(io.StringIO(read(tmp_path / "s" / "rows.csv"))))
    bad = [r for r in rows if r["status"] == "invalid"]
    good = [r for r in rows if r["status"] != "invalid"]
    assert len(bad) == 1 and len(good) == 1
    metrics = [m for m in res.spec["metric_units"]]
    assert metrics and all(bad[0][m] == "" for m in metrics) and bad[0]["sim_time"] == ""
    assert all(good[0][m] != "" for m in metrics)
    assert "nan" not in read(tmp_path / "s" / "rows.csv")
    # and they read back as NaN
    assert math.isnan(swan.read_sweep(tmp_path / "s").rows[0 if rows[0]["status"] == "invalid" else 1][metrics[0]])


def test_sweep_axes_carry_the_units_of_the_scenario_reference_and_the_legend_leaves_the_bars_free(tmp_path):
    from swan import sweep_plot
    res = swan.sweep(BASE, {"environment.current": {"direction": [1, 0, 0], "magnitude": [0.0, 0.1, 0.2]},
                            "vehicle.mass": [80, 90]}, client="serial", progress=False)
    assert sweep_plot.param_label(res, "environment.current[magnitude]") == "environment.current magnitude [m/s]"
    assert sweep_plot.param_label(res, "environment.current[0]") == "environment.current [0] [m/s]"
    assert sweep_plot.param_label(res, "vehicle.mass") == "vehicle.mass [kg]"
    from matplotlib import pyplot as plt
    fig, ax = plt.subplots()
    sweep_plot.draw_success_rate(ax, res, "vehicle.mass")
    assert ax.get_xlabel() == "vehicle.mass [kg]"
    fig.canvas.draw()
    legend = ax.get_legend().get_window_extent()
    bars = [p.get_window_extent() for p in ax.patches]
    assert bars and not any(legend.overlaps(b) for b in bars)
    plt.close(fig)
