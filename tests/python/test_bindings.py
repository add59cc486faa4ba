"""The bindings agree with the CLI: same metrics, same files, same error messages."""
import json
import os
import re

import numpy as np
import pytest

import gil_observer
import swan
from conftest import SOURCE_DIR


def cli_metrics(summary_path):
    with open(summary_path) as f:
        s = json.load(f)
    return s, {k: v["value"] for k, v in s["metrics"].items()}, {k: v["unit"] for k, v in s["metrics"].items()}


def test_run_gives_exactly_the_metrics_of_the_cli(run_cli, open_loop_yaml, tmp_path):
    out = tmp_path / "cli"
    p = run_cli("run", open_loop_yaml, "--out", out)
    assert p.returncode == 0, p.stderr
    summary, values, units = cli_metrics(out / "summary.json")

    res = swan.run(open_loop_yaml)
    assert res.status == summary["status"] == "finished"
    assert res.success is True
    assert len(values) >= 10
    assert res.metrics == values  # bit for bit: JSON doubles round-trip exactly
    assert res.units == units
    assert res.rows == summary["telemetry_rows"]
    assert res.summary["metrics"] == summary["metrics"]


def test_in_memory_telemetry_equals_the_cli_csv(run_cli, open_loop_yaml, tmp_path):
    out = tmp_path / "cli"
    assert run_cli("run", open_loop_yaml, "--out", out).returncode == 0
    csv = swan.read_telemetry_csv(str(out / "telemetry.csv"))
    res = swan.run(open_loop_yaml)
    assert list(csv) == list(swan.COLUMNS)
    for c in swan.COLUMNS:
        np.testing.assert_array_equal(res.telemetry[c], csv[c], err_msg=c)
    # The sine really moved the thrust axis (the data is not trivially zero).
    assert np.ptp(res.telemetry["delta_d_ref"]) > np.deg2rad(4.0)


def test_overrides_match_the_cli_set_option(run_cli, open_loop_yaml, tmp_path):
    out = tmp_path / "cli"
    p = run_cli("run", open_loop_yaml, "--out", out, "--set", "vehicle.mass=85",
                "--set", "controller.open_loop.sine_amplitude_deg=8")
    assert p.returncode == 0, p.stderr
    _, values, _ = cli_metrics(out / "summary.json")

    kw = swan.run(open_loop_yaml, **{"vehicle.mass": 85, "controller.open_loop.sine_amplitude_deg": 8})
    conv = swan.run(open_loop_yaml, overrides={"vehicle.mass": 85.0, "controller.open_loop.sine_amplitude_deg": 8})
    under = swan.run(open_loop_yaml, vehicle__mass=85, controller__open_loop__sine_amplitude_deg=8)
    base = swan.run(open_loop_yaml)
    assert kw.metrics == values
    assert conv.metrics == values
    assert under.metrics == values
    assert base.metrics != values  # the overrides changed the run


def test_run_to_dir_writes_the_same_files_as_swan_run(run_cli, open_loop_yaml, tmp_path):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    assert run_cli("run", open_loop_yaml, "--out", cli_dir).returncode == 0
    res = swan.run_to_dir(open_loop_yaml, py_dir)
    assert sorted(os.listdir(cli_dir)) == sorted(os.listdir(py_dir))
    for name in ("telemetry.csv", "scenario.resolved.yaml"):
        assert (cli_dir / name).read_bytes() == (py_dir / name).read_bytes(), name
    a = json.loads((cli_dir / "summary.json").read_text())
    b = json.loads((py_dir / "summary.json").read_text())
    for timing in ("wall_time_s", "real_time_factor"):
        a.pop(timing)
        b.pop(timing)
    assert a == b
    # The lazily read telemetry of a run_to_dir result is the CSV.
    np.testing.assert_array_equal(res.telemetry["theta1"], swan.read_telemetry_csv(str(py_dir / "telemetry.csv"))["theta1"])


def test_a_dict_scenario_is_loaded_like_the_same_yaml_file(tmp_path):
    d = {"name": "dict_case", "mission": {"type": "open_loop"},
         "controller": {"open_loop": {"prop_mode": "thrust", "thrust0": 15, "thrust1": 15,
                                      "deflection_mode": "sine", "sine_amplitude_deg": 5.0,
                                      "sine_frequency": 0.5}},
         "simulation": {"duration": 1.5}}
    path = tmp_path / "same.yaml"
    path.write_text(json.dumps(d))
    a = swan.run(d)
    b = swan.run(str(path))
    assert a.metrics == b.metrics
    assert a.scenario.resolved_yaml() == b.scenario.resolved_yaml()


def first_stderr_line(p):
    return p.stderr.splitlines()[0]


def test_an_unknown_key_raises_value_error_with_the_cli_message(run_cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nvehicle:\n  mas: 80\nsimulation: {duration: 1}\n")
    p = run_cli("run", bad, "--out", tmp_path / "never")
    assert p.returncode == 2
    assert not (tmp_path / "never").exists()
    with pytest.raises(ValueError) as e:
        swan.run(str(bad))
    assert str(e.value).splitlines()[0] == first_stderr_line(p)
    assert "vehicle.mas" in str(e.value)
    # Every violation line the CLI printed is in the message (the CLI adds a one-line footer).
    assert str(e.value).splitlines() == p.stderr.splitlines()[:-1]


def test_a_bad_override_raises_value_error_with_the_cli_message(run_cli, open_loop_yaml, tmp_path):
    p = run_cli("run", open_loop_yaml, "--out", tmp_path / "never", "--set", "vehicle.mass=-3")
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        swan.run(open_loop_yaml, **{"vehicle.mass": -3})
    assert str(e.value).splitlines()[0] == first_stderr_line(p)
    with pytest.raises(ValueError) as e2:
        swan.load_scenario(open_loop_yaml, overrides={"vehicle.mas": 3})
    assert "did you mean" in str(e2.value)


def test_a_model_level_violation_raises_value_error_with_the_cli_message(run_cli, tmp_path):
    # record_rate 33 Hz is valid YAML but no whole number of plant steps: ScenarioModel::Build refuses.
    bad = tmp_path / "rates.yaml"
    bad.write_text("name: rates\nmission: {type: open_loop}\nsimulation:\n  duration: 1\n  record_rate: 33\n")
    p = run_cli("run", bad, "--out", tmp_path / "never")
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        swan.load_scenario(str(bad))
    assert str(e.value).splitlines() == p.stderr.splitlines()[:-1]
    assert "simulation.record_rate" in str(e.value) and ":5:" in str(e.value)


def test_a_missing_file_raises_value_error_with_the_cli_message(run_cli, tmp_path):
    missing = tmp_path / "nope.yaml"
    p = run_cli("run", missing, "--out", tmp_path / "never")
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        swan.load_scenario(str(missing))
    assert str(e.value).splitlines()[0] == first_stderr_line(p)


def documented_columns():
    """Column names of the table in docs/telemetry.md, with `name1..3` ranges expanded."""
    text = open(os.path.join(SOURCE_DIR, "docs", "telemetry.md"), encoding="utf-8").read()
    section = text.split("## telemetry.csv columns", 1)[1].split("\n## ", 1)[0]
    names = []
    for line in section.splitlines():
        if not line.startswith("| `"):
            continue
        first_cell = line.split("|")[1]
        for token in re.findall(r"`([^`]+)`", first_cell):
            m = re.fullmatch(r"([a-z_]+?)(\d)(_[a-z]+)?\.\.(\d)(_[a-z]+)?", token)
            if m:
                assert m.group(3) == m.group(5), token
                stem, lo, hi, suffix = m.group(1), int(m.group(2)), int(m.group(4)), m.group(3) or ""
                names += [f"{stem}{i}{suffix}" for i in range(lo, hi + 1)]
            else:
                names.append(token)
    return names


REQUIRED_BY_DESIGN = ("t x y z u v w p q r heading pitch roll thrust prop_speed delta_d delta_r "
                      "delta_d_ref delta_r_ref duct_angle theta1 theta2 theta3 theta1_ref theta2_ref "
                      "theta3_ref").split()


def test_telemetry_columns_are_the_documented_ones(open_loop_yaml):
    res = swan.run(open_loop_yaml, **{"simulation.duration": 0.2})
    assert list(res.telemetry) == list(swan.COLUMNS)
    doc = documented_columns()
    assert sorted(doc) == sorted(swan.COLUMNS)
    # The required columns of docs/telemetry.md come first, in its order.
    assert list(swan.COLUMNS[:len(REQUIRED_BY_DESIGN)]) == REQUIRED_BY_DESIGN
    n = res.rows
    assert all(a.shape == (n,) and a.dtype == np.float64 for a in res.telemetry.values())
    # Rows: t = 0, one per record period, and the final state.
    np.testing.assert_allclose(res.telemetry["t"], np.arange(n) / res.scenario.record_rate, atol=1e-12)


def test_the_gil_is_released_while_a_long_run_executes(open_loop_yaml):
    tick_s = gil_observer.tick_seconds()
    duration = gil_observer.sized_duration(
        lambda d: swan.run(open_loop_yaml, **{"simulation.duration": d, "simulation.record_rate": 1}), tick_s)
    sc = swan.load_scenario(open_loop_yaml, **{"simulation.duration": duration, "simulation.record_rate": 1})
    result = gil_observer.assert_call_releases_the_gil(lambda: swan.run(sc), tick_s)
    assert result.sim_time == pytest.approx(duration)


def test_progress_is_reported_in_increasing_fractions(open_loop_yaml):
    seen = []
    swan.run(open_loop_yaml, progress=seen.append, **{"simulation.duration": 10})
    assert len(seen) >= 5
    assert all(0.0 < f <= 1.0 for f in seen)
    assert seen == sorted(seen)


def test_an_exception_in_progress_is_raised_after_the_run(open_loop_yaml):
    def boom(_):
        raise RuntimeError("stop")
    with pytest.raises(RuntimeError, match="stop"):
        swan.run(open_loop_yaml, progress=boom, **{"simulation.duration": 5})


def test_presets_load_under_their_names():
    names = swan.presets()
    assert "fig4_sine_comp" in names
    sc = swan.load_scenario("preset:fig4_sine_comp")
    assert sc.name == "fig4_sine_comp"
    with pytest.raises(ValueError):
        swan.load_scenario("preset:no_such_preset")


def test_dataframe_is_indexed_by_time_for_a_result_and_a_run_directory(open_loop_yaml, tmp_path):
    import pandas as pd  # scripts/deps.sh installs python3-pandas
    res = swan.run_to_dir(open_loop_yaml, tmp_path / "run", **{"simulation.duration": 0.4})
    for df, tel in ((res.dataframe(), res.telemetry), (swan.read_run(str(tmp_path / "run")).dataframe(), None)):
        assert isinstance(df, pd.DataFrame)
        assert df.index.name == "t" and "t" not in df.columns
        assert list(df.columns) == [c for c in swan.COLUMNS if c != "t"]
        assert len(df) == res.rows
        if tel is not None:
            np.testing.assert_array_equal(df.index.to_numpy(), tel["t"])
            np.testing.assert_array_equal(df["delta_d"].to_numpy(), tel["delta_d"])
    assert res.dataframe().loc[0.2, "x"] == pytest.approx(res.telemetry["x"][list(res.telemetry["t"]).index(0.2)])


def test_an_in_memory_result_is_plotted_like_its_run_directory(open_loop_yaml, tmp_path):
    from swan import plot
    res = swan.run(open_loop_yaml, **{"simulation.duration": 0.5})
    fig = plot.panel_figure(res)
    assert fig._suptitle.get_text() == f"{res.scenario.name}: status {res.status}"
    drawn = fig.axes[1].get_lines()[0].get_xdata()
    np.testing.assert_array_equal(drawn, res.telemetry["t"])
    plot.save_figure(fig, str(tmp_path / "panel.png"))
    assert (tmp_path / "panel.png").stat().st_size > 10_000


def test_params_is_the_resolved_scenario_as_a_nested_dict():
    sc = swan.load_scenario("preset:fig4_sine_comp", **{"vehicle.mass": 85.5})
    p = sc.params
    assert p["vehicle"]["mass"] == 85.5
    assert p["metrics"]["axis_error_start"] == 2 and isinstance(p["metrics"]["roll_peak_end"], float)
    assert p["mission"]["type"] == sc.mission_type
    assert swan.run(sc, telemetry=False, **{"simulation.duration": 0.1}).params["vehicle"]["mass"] == 85.5
    # Loading the dict again gives the same scenario (angles stay under their *_deg keys).
    assert swan.load_scenario(p).resolved_yaml() == sc.resolved_yaml()


def test_a_scenario_prints_its_name_mission_and_duration():
    sc = swan.load_scenario("preset:fig8_dock_plus90", **{"simulation.duration": 30})
    text = repr(sc)
    assert text.startswith("<swan.Scenario 'fig8_dock_plus90' mission=dock duration=30s")
    assert "overrides=1" in text and " at 0x" not in text


def test_a_run_directory_prints_in_one_line(open_loop_yaml, tmp_path):
    res = swan.run_to_dir(open_loop_yaml, tmp_path / "run", **{"simulation.duration": 0.2})
    text = repr(swan.read_run(str(tmp_path / "run")))
    assert text == f"<swan.RunData {res.scenario.name!r} status=finished rows={res.rows} path={str(tmp_path / 'run')!r}>"


def test_every_scenario_key_has_its_unit():
    keys = swan.scenario_keys()
    assert keys["environment.current"]["unit"] == "m/s"
    assert keys["metrics.axis_error_start"]["unit"] == "s"
    assert keys["vehicle.mass"]["unit"] == "kg"
    assert len(keys) > 100


def test_dataframe_needs_pandas(open_loop_yaml):
    res = swan.run(open_loop_yaml, **{"simulation.duration": 0.2})
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            res.dataframe()
    else:
        df = res.dataframe()
        assert [df.index.name] + list(df.columns) == list(swan.COLUMNS)
        assert len(df) == res.rows
