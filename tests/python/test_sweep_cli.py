"""swan.sweep (the package swan.sweeps), its plan and its command line: sampling is reproducible
from the seed alone and has the documented distributions, grids are products, bad parameters and
bad spec files are refused before anything runs; `swan sweep` on a real `dask scheduler` +
`dask worker`; every shipped study loads; the preflight names a worker it cannot use; the
progress bar.

Every run is the 2 s open-loop scenario of tests/python/data (about 10 ms each).
"""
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
from swan.sweeps import spec as sweep_spec  # the parameter specs behind swan.sweep()
from conftest import DATA_DIR, SOURCE_DIR, hang_guard, python_env, read, run_on_a_terminal, strip_wall_time

# distributed 2022.12 on Debian's tornado warns when a LocalCluster starts its event loop.
pytestmark = pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")

BASE = os.path.join(DATA_DIR, "open_loop_short.yaml")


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


def test_the_sweep_progress_bar_is_tqdms_and_ends_at_the_total(tmp_path):
    pytest.importorskip("tqdm")
    spec = write_spec(tmp_path / "small.sweep.yaml", GOOD_SPEC)
    p, text = run_on_a_terminal([sys.executable, "-m", "swan.sweeps", str(spec), "--serial", "--out", str(tmp_path / "o")],
                                env=python_env())
    assert p.returncode == 0
    last = text.split("\r")[-1]
    assert "swan sweep: 100%" in last and "6/6" in last and "failed=0" in last, text[-500:]
