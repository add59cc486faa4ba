"""swan.sweep (the package swan.sweeps): Dask and serial runs agree, resume keeps finished rows,
failures are rows, sampling is reproducible from the seed alone and has the documented
distributions, grids are products;
`swan sweep` on a real `dask scheduler` + `dask worker`; bad spec files; plots and report.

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
import time
import zlib

import numpy as np
import pytest

import swan
from swan.sweeps import execute, spec as sweep_spec, store  # the modules behind swan.sweep()
from conftest import DATA_DIR, SOURCE_DIR, hang_guard, png_is_not_blank, png_size, python_env, run_on_a_terminal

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


def strip_wall_time(csv_text):
    """rows.csv text without its last column (wall_time, the one non-deterministic column)."""
    rows = list(csv.reader(io.StringIO(csv_text)))
    assert rows[0][-1] == "wall_time"
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(r[:-1] for r in rows)
    return out.getvalue()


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


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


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


# ---- sampling ---------------------------------------------------------------------------------

def test_the_seed_alone_fixes_the_samples():
    params = {"drives.coulomb_friction": {"lognormal": [math.log(0.01), 0.3]},
              "environment.current": {"direction": [1, 0, 1], "magnitude": {"uniform": [0, 0.5]}},
              "vehicle.mass": {"choice": [80, 85, 90]}}
    a = swan.sweep_plan(BASE, params, n=50, seed=5)
    b = swan.sweep_plan(BASE, params, n=50, seed=5)
    c = swan.sweep_plan(BASE, params, n=50, seed=6)
    fwd = [a.row(i)[2] for i in range(50)]
    back = [b.row(i)[2] for i in reversed(range(50))][::-1]  # any order, same values
    assert fwd == back
    other = [c.row(i)[2] for i in range(50)]
    assert all(x["drives.coulomb_friction"] != y["drives.coulomb_friction"] for x, y in zip(fwd, other))
    # Row i draws from SeedSequence(seed, spawn_key=(i, 0, crc32(key), component)) (docs/sweeps.md).
    ss = np.random.SeedSequence(5, spawn_key=(17, 0, zlib.crc32(b"drives.coulomb_friction"), 0))
    assert fwd[17]["drives.coulomb_friction"] == np.random.Generator(np.random.PCG64(ss)).lognormal(math.log(0.01), 0.3)
    # Adding a parameter does not change the draws of the others.
    more = swan.sweep_plan(BASE, dict(params, **{"vehicle.buoyancy_ratio": {"uniform": [0.99, 1.01]}}), n=50, seed=5)
    assert all(more.row(i)[2]["drives.coulomb_friction"] == fwd[i]["drives.coulomb_friction"] for i in range(50))


def test_samples_follow_their_distributions():
    n = 4000
    params = {"a.x": {"uniform": [2.0, 5.0]}, "b.x": {"normal": [1.0, 0.5]},
              "c.x": {"lognormal": [-4.6, 0.3]}, "d.x": {"choice": [1, 2, 3, 4]}}
    # Keys need not exist to draw (the plan's key check needs the base; build the parameters only).
    ps = [sweep_spec._parse_param(k, v, []) for k, v in params.items()]

    def draws(p):
        out = []
        for i in range(n):
            def rng(comp, i=i):
                return np.random.Generator(np.random.PCG64(np.random.SeedSequence(9, spawn_key=(i, 0, p.key_id, comp))))
            out.append(p.value(None, rng)[0])
        return np.array(out, dtype=float)

    u, g, ln, ch = (draws(p) for p in ps)
    crit = 1.95 / math.sqrt(n)  # Kolmogorov-Smirnov at the 0.1 % level

    def ks(x, cdf):
        x = np.sort(x)
        f = cdf(x)
        k = np.arange(1, x.size + 1)
        return max(np.max(k / x.size - f), np.max(f - (k - 1) / x.size))

    erf = np.vectorize(math.erf)
    assert ks(u, lambda x: (x - 2.0) / 3.0) < crit
    assert ks(g, lambda x: 0.5 * (1 + erf((x - 1.0) / (0.5 * math.sqrt(2))))) < crit
    assert ks(np.log(ln), lambda x: 0.5 * (1 + erf((x + 4.6) / (0.3 * math.sqrt(2))))) < crit
    counts = np.array([(ch == v).sum() for v in (1, 2, 3, 4)])
    chi2 = float(((counts - n / 4) ** 2 / (n / 4)).sum())
    assert counts.sum() == n and chi2 < 16.27  # chi-square, 3 dof, 0.1 % level


def test_direction_spec_scales_a_unit_vector():
    plan = swan.sweep_plan(BASE, {"environment.current": {"direction": [3, 0, 4], "magnitude": {"uniform": [0, 0.5]}}},
                           n=20, seed=1)
    for i in range(20):
        values, overrides, cells = plan.row(i)
        m = cells["environment.current[magnitude]"]
        assert 0 <= m <= 0.5
        assert cells["environment.current[0]"] == pytest.approx(0.6 * m, rel=1e-15)
        assert cells["environment.current[2]"] == pytest.approx(0.8 * m, rel=1e-15)
        assert cells["environment.current[1]"] == 0.0
        assert overrides == [f"environment.current={swan.format_value(values['environment.current'])}"]


def test_seed_keys_give_every_row_its_own_seed():
    plan = swan.sweep_plan(BASE, {}, n=30, seed=2, seed_keys=("environment.seed",))
    seeds = [plan.row(i)[2]["environment.seed"] for i in range(30)]
    assert len(set(seeds)) == 30 and all(0 <= s <= 2147483647 for s in seeds)
    assert plan.columns.index("environment.seed") < plan.columns.index("status")
    assert swan.sweep_plan(BASE, {}, n=30, seed=2).columns.count("environment.seed") == 0  # only when asked


# ---- grids ------------------------------------------------------------------------------------

def test_grids_are_cartesian_products_and_n_repeats_each_point():
    grid = {"vehicle.mass": [80, 90], "drives.coulomb_friction": [0.005, 0.01, 0.02]}
    plan = swan.sweep_plan(BASE, grid)
    pts = [(plan.row(i)[2]["vehicle.mass"], plan.row(i)[2]["drives.coulomb_friction"]) for i in range(plan.total)]
    assert pts == [(m, f) for m in (80, 90) for f in (0.005, 0.01, 0.02)]  # last key fastest
    plan = swan.sweep_plan(BASE, dict(grid, **{"controller.open_loop.sine_amplitude_deg": {"uniform": [3, 9]}}), n=3)
    assert plan.total == 18
    cells = [plan.row(i)[2] for i in range(18)]
    for g in range(6):
        block = cells[3 * g:3 * g + 3]
        assert {(c["vehicle.mass"], c["drives.coulomb_friction"]) for c in block} == {pts[g]}
        assert len({c["controller.open_loop.sine_amplitude_deg"] for c in block}) == 3
    assert swan.sweep_plan(BASE, {"environment.current": [[0, 0, 0], [0.1, 0, 0]]}).columns[1:4] == [
        "environment.current[0]", "environment.current[1]", "environment.current[2]"]


@pytest.mark.parametrize("params,n,needle", [
    ({"drives.coulomb_fricton": [0.01]}, None, "did you mean 'drives.coulomb_friction'"),
    ({"vehicle.mass": {"uniform": [90, 80]}}, 2, "lo < hi"),
    ({"vehicle.mass": {"uniform": [80, 90]}}, None, "n: required"),
    ({"vehicle.mass": []}, None, "at least one value"),
    ({"environment.current": {"vector": [0, {"normal": [0, 1]}]}}, 2, "gives 2 numbers"),
    ({"vehicle.mass": {"uniform": [80, 90], "normal": [1, 2]}}, 2, "exactly one of"),
])
def test_bad_parameters_are_refused_before_anything_runs(tmp_path, params, n, needle):
    with pytest.raises(swan.SweepSpecError) as e:
        swan.sweep(BASE, params, n=n, client="serial", out=tmp_path / "x", progress=False)
    assert needle in str(e.value)
    assert not (tmp_path / "x").exists()


# ---- spec files and the CLI -------------------------------------------------------------------

def write_spec(path, text):
    path.write_text(text, encoding="utf-8")
    return path


GOOD_SPEC = f"""\
description: test sweep
base: {BASE}
parameters:
  controller.open_loop.sine_amplitude_deg: {{uniform: [3, 9]}}
  drives.coulomb_friction: [0.008, 0.012]
n: 3
seed: 4
metrics: [axis_error_max_deg]
"""


@pytest.mark.parametrize("text,needles", [
    ("base: x.yaml\nparameters: {}\nsamples: 3\n", [":3: samples: unknown key; allowed: base, parameters"]),
    (GOOD_SPEC.replace("n: 3", "n: three"), [":6: n = three: an integer >= 1"]),
    (GOOD_SPEC.replace("[3, 9]", "[9, 3]"), [":4: parameters.controller.open_loop.sine_amplitude_deg.uniform = [9, 3]"]),
    (GOOD_SPEC.replace("drives.coulomb_friction", "drives.friction"), [":5: parameters.drives.friction: not a key"]),
    (GOOD_SPEC.replace("axis_error_max_deg]", "dock_time_s]"), [":8: metrics[0] = dock_time_s"]),
    (GOOD_SPEC.replace(f"base: {BASE}", "base: missing.yaml"), [":2: base = missing.yaml"]),
    ("parameters: [1, 2]\n", [": base: required", ":1: parameters = [1, 2]"]),
], ids=["unknown-key", "n-not-int", "bad-uniform", "unknown-scenario-key", "unknown-metric", "missing-base",
        "no-base-and-list"])
def test_a_bad_spec_file_exits_2_and_writes_nothing(run_cli, tmp_path, text, needles):
    spec = write_spec(tmp_path / "bad.sweep.yaml", text)
    out = tmp_path / "out"
    p = run_cli("sweep", spec, "--out", out, "--serial")
    assert p.returncode == 2, p.stdout + p.stderr
    for needle in needles:  # FILE:LINE: key = value: allowed
        assert f"{spec}{needle}" in p.stderr, p.stderr
    assert "nothing was run or written" in p.stderr
    assert not out.exists()


def test_the_cli_refuses_a_missing_interpreter(swan_cli, tmp_path):
    spec = write_spec(tmp_path / "s.sweep.yaml", GOOD_SPEC)
    env = dict(os.environ, SWAN_PYTHON=str(tmp_path / "no-python"))
    p = subprocess.run([swan_cli, "sweep", str(spec)], capture_output=True, text=True, env=env, timeout=hang_guard(60))
    assert p.returncode == 2 and "no-python" in p.stderr and "not there" in p.stderr


def start(cmd, env, log, cwd=None):
    return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True, cwd=cwd)


def stop(proc):
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=hang_guard(15))
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=hang_guard(15))


def worker_without_swan_env():
    """The environment of a worker set up without PYTHONPATH to swan (run from /)."""
    env = python_env()
    env.pop("PYTHONPATH", None)
    return env


@pytest.fixture
def dask_cluster(tmp_path):
    """`dask scheduler` on a loopback port and one `dask worker` that imports swan."""
    yield from _dask_cluster(tmp_path, python_env())


@pytest.fixture
def dask_cluster_without_swan(tmp_path):
    """The same with a worker that cannot import swan."""
    probe = subprocess.run([sys.executable, "-c", "import swan"], env=worker_without_swan_env(), cwd="/",
                           capture_output=True, timeout=hang_guard(60))
    if probe.returncode == 0:
        pytest.skip("swan is installed for this interpreter system-wide: every worker imports it")
    yield from _dask_cluster(tmp_path, worker_without_swan_env(), worker_cwd="/")


def _dask_cluster(tmp_path, worker_env, worker_cwd=None):
    env = python_env()
    sched_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "dask.log", "w")
    procs = []
    try:
        procs.append(start([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                            "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file),
                            "--idle-timeout", str(hang_guard(300))], env, log))
        deadline = time.monotonic() + hang_guard(60)  # a readiness wait, bounded against a hang
        while not sched_file.exists() or not sched_file.read_text().strip():
            assert procs[0].poll() is None, read(tmp_path / "dask.log")
            assert time.monotonic() < deadline, f"the scheduler did not start in {hang_guard(60):g} s"
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(start([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                            "--nworkers", "1", "--no-dashboard", "--death-timeout", str(hang_guard(60))], worker_env,
                           log, cwd=worker_cwd))
        yield address
    finally:
        for p in reversed(procs):
            stop(p)
        log.close()


def test_swan_sweep_on_a_dask_scheduler(run_cli, dask_cluster, tmp_path):
    spec = write_spec(tmp_path / "small.sweep.yaml", GOOD_SPEC)
    out = tmp_path / "out"
    p = run_cli("sweep", spec, "--scheduler", dask_cluster, "--out", out)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "success rate: 1" in p.stdout
    summary = json.loads(read(out / "sweep_summary.json"))
    assert summary["executor"] == dask_cluster and summary["workers"] == 1 and summary["ran"] == 6
    # The same spec run in this process gives the same file, apart from wall_time.
    local = swan.run_plan(swan.load_sweep_spec(spec).plan(), client="serial", out=tmp_path / "local", progress=False)
    assert len(local) == 6
    assert strip_wall_time(read(out / "rows.csv")) == strip_wall_time(read(tmp_path / "local" / "rows.csv"))
    # --n and --seed replace the spec's values; a changed spec is not resumed.
    p = run_cli("sweep", spec, "--scheduler", dask_cluster, "--out", out, "--resume", "--seed", "5")
    assert p.returncode == 2 and "different sweep" in p.stderr and "seed: 4 in the directory, 5 now" in p.stderr
    p = run_cli("sweep", spec, "--scheduler", dask_cluster, "--out", out, "--resume")
    assert p.returncode == 0 and "(0 run now, 6 kept from before)" in p.stdout, p.stdout + p.stderr


def test_workers_with_a_scheduler_is_refused(run_cli, tmp_path):
    spec = write_spec(tmp_path / "small.sweep.yaml", GOOD_SPEC)
    p = run_cli("sweep", spec, "--scheduler", "tcp://127.0.0.1:1", "--workers", "2", "--out", tmp_path / "o")
    assert p.returncode == 2 and "--workers" in p.stderr and not (tmp_path / "o").exists()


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


# ---- the shipped studies ----------------------------------------------------------------------

STUDIES = os.path.join(SOURCE_DIR, "scenarios", "studies")


@pytest.mark.parametrize("name", sorted(f for f in os.listdir(STUDIES) if f.endswith(".sweep.yaml")))
def test_every_shipped_study_loads(name):
    import yaml
    path = os.path.join(STUDIES, name)
    with open(path, encoding="utf-8") as f:
        data = yaml.safe_load(f)
    keys = list(data["parameters"]) + list(data.get("seed_keys", []))
    blocks = yaml.safe_load(swan.load_scenario("preset:fig11_path").resolved_yaml()).keys()
    missing = sorted({k.split(".")[0] for k in keys} - set(blocks))
    if missing:  # keys of a model this build does not have (the sensor-noise block)
        with pytest.raises(swan.SweepSpecError, match="not a key of the base scenario"):
            swan.load_sweep_spec(path)
        pytest.skip(f"{name}: this build has no {', '.join(missing)} block")
    plan = swan.load_sweep_spec(path).plan()
    assert plan.total >= 100 and plan.metrics_of_interest


def test_a_worker_without_swan_stops_the_sweep_before_anything_is_written(run_cli, dask_cluster_without_swan,
                                                                           tmp_path):
    spec = write_spec(tmp_path / "small.sweep.yaml", GOOD_SPEC)
    out = tmp_path / "out"
    p = run_cli("sweep", spec, "--scheduler", dask_cluster_without_swan, "--out", out)
    assert p.returncode == 2, p.stdout + p.stderr
    assert "cannot import swan" in p.stderr and "ModuleNotFoundError" in p.stderr, p.stderr
    assert "nothing was run or written" in p.stderr
    assert not out.exists()


def test_the_preflight_names_a_worker_on_another_version(monkeypatch):
    class FakeClient:
        def run(self, fn):
            here = fn()   # the probe, run in this process: it imports this swan
            return {"tcp://10.0.0.1:1": here, "tcp://10.0.0.2:2": dict(here, version="0.0.1")}

    with pytest.raises(swan.SweepWorkerError, match=r"10\.0\.0\.2:2: imports swan 0\.0\.1") as e:
        swan.preflight(FakeClient())
    assert "10.0.0.1" not in str(e.value)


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


def test_the_sweep_progress_bar_is_tqdms_and_ends_at_the_total(tmp_path):
    pytest.importorskip("tqdm")
    spec = write_spec(tmp_path / "small.sweep.yaml", GOOD_SPEC)
    p, text = run_on_a_terminal([sys.executable, "-m", "swan.sweeps", str(spec), "--serial", "--out", str(tmp_path / "o")],
                                env=python_env())
    assert p.returncode == 0
    last = text.split("\r")[-1]
    assert "swan sweep: 100%" in last and "6/6" in last and "failed=0" in last, text[-500:]
