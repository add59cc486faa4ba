"""swan.Simulation: the step API from Python (docs/python.md "Step it yourself").

A step loop gives the run of swan.run bitwise; a heading controller written in Python closes the
loop at the vehicle level and turns the vehicle; bad commands are refused with the reason and the
run goes on; reset repeats a run; stepping releases the GIL.
"""
import math

import numpy as np
import pytest

import gil_observer
import swan


def _same_telemetry(a, b):
    assert a.rows == b.rows and a.rows > 10
    for c in swan.COLUMNS:
        assert np.array_equal(a.telemetry[c], b.telemetry[c]), c


@pytest.mark.parametrize("preset,overrides", [
    ("fig8_dock_minus90", {"simulation.duration": 40}),
    ("fig11_path", {"sensors.profile": "mems_nav", "simulation.duration": 30}),
])
def test_a_step_loop_gives_the_run_of_swan_run_bitwise(preset, overrides):
    sim = swan.Simulation("preset:" + preset, overrides)
    while not sim.step():
        pass
    stepped = sim.finish()
    whole = swan.run("preset:" + preset, overrides)
    _same_telemetry(stepped, whole)
    assert stepped.status == whole.status
    assert stepped.metrics == whole.metrics


def test_a_heading_controller_written_in_python_turns_the_vehicle():
    # Proportional-derivative on the estimated heading error and yaw rate (q when level), at the
    # vehicle level: a positive delta_r turns the nose left, the positive heading sense.
    seen = []

    def heading_pd(sim):
        est = sim.estimate
        e = swan.wrap_angle(target - est["heading"])
        seen.append(sim.time)
        delta_r = max(-0.35, min(0.35, 1.0 * e - 1.5 * est["rates_body"][1]))
        return 0.0, delta_r, 0.6 * limits["prop_speed_forward"]

    sim = swan.Simulation("preset:fig8_dock_free", {"simulation.duration": 60}, controller=heading_pd)
    limits = sim.command_limits
    target = swan.wrap_angle(sim.estimate["heading"] + math.radians(-75.0))
    late = []
    while not sim.step():
        if sim.time > 40.0:
            late.append(abs(swan.wrap_angle(target - sim.state["heading"])))
    res = sim.finish()
    assert sim.control_level == "vehicle"
    assert res.status == "finished"
    assert max(late) < math.radians(2.0)
    # Called once per period, at the start of each.
    assert len(seen) == sim.vehicle_ticks > 100
    np.testing.assert_allclose(np.diff(seen), sim.vehicle_period, rtol=1e-9)
    # The thrust direction the telemetry shows is the one the controller asked for.
    assert np.max(np.abs(res.telemetry["delta_r_ref"])) > 0.2


def test_bad_vehicle_commands_are_refused_with_the_reason_and_the_run_goes_on():
    sim = swan.Simulation("preset:wobble_duct", {"simulation.duration": 3}, control="vehicle")
    n_max = sim.command_limits["prop_speed_forward"]
    sim.set_vehicle_command(0.05, 0.0, 0.5 * n_max)
    for bad, reason in [((math.nan, 0.0, 1.0), "delta_d = nan is not a finite number"),
                        ((0.0, 0.0, 2.0 * n_max), "prop_speed"),
                        ((0.6, 0.6, 1.0), "cone limit")]:
        with pytest.raises(ValueError, match=reason):
            sim.set_vehicle_command(*bad)
    with pytest.raises(ValueError, match="duct_rate"):
        sim.set_vehicle_command(0.0, 0.0, 1.0, duct_rate=1e3)
    sim.step_for(1.0)
    assert sim.control["delta_d_ref"] == pytest.approx(0.05)
    assert sim.command["prop_speed"] == pytest.approx(0.5 * n_max)
    with pytest.raises(RuntimeError, match="not 'drive'"):
        sim.set_drive_command([0.0, 0.0, 0.0], 0.0)


def test_a_controller_that_returns_a_bad_command_stops_the_step_with_the_reason():
    sim = swan.Simulation("preset:wobble_duct", {"simulation.duration": 3},
                          controller=lambda s: (0.0, 0.0, math.inf))
    with pytest.raises(ValueError, match="prop_speed = inf"):
        sim.step()
    sim = swan.Simulation("preset:wobble_duct", {"simulation.duration": 3}, controller=lambda s: (0.0, 0.0))
    with pytest.raises(ValueError, match="expected"):
        sim.step()
    with pytest.raises(TypeError):
        swan.Simulation("preset:wobble_duct", controller=42)
    with pytest.raises(ValueError, match="control must be"):
        swan.Simulation("preset:wobble_duct", control="autopilot")


def test_drive_level_voltages_turn_the_joints_their_way():
    sim = swan.Simulation("preset:wobble_duct", {"simulation.duration": 3}, control="drive")
    theta0 = sim.state["theta"]
    sim.set_drive_command([6.0, 6.0, 6.0], 0.0)
    sim.step_for(1.0)
    moved = sim.state["theta"] - theta0
    assert moved.min() > 0.2
    np.testing.assert_allclose(sim.state["motor_voltage"], 6.0)
    with pytest.raises(ValueError, match=r"motor_voltage\[1\]"):
        sim.set_drive_command([0.0, 1e3, 0.0], 0.0)
    with pytest.raises(ValueError, match="3 numbers"):
        sim.set_drive_command([0.0, 0.0], 0.0)


def test_reset_repeats_the_run_and_a_seed_changes_the_sensor_noise():
    sim = swan.Simulation("preset:fig8_dock_plus90", {"sensors.profile": "mems_nav", "simulation.duration": 15})
    first = sim.run()
    sim.reset()
    again = sim.run()
    _same_telemetry(first, again)
    sim.reset(seed=987654)  # not the preset's sensors.seed
    other = sim.run()
    assert not np.array_equal(first.telemetry["x_est"], other.telemetry["x_est"])
    with pytest.raises(ValueError):
        sim.reset(seed=-1)


def test_state_sensors_and_estimate_agree_with_the_ideal_profile():
    sim = swan.Simulation("preset:fig8_dock_free", {"simulation.duration": 5})
    sim.step_for(2.0)
    st, est, sen = sim.state, sim.estimate, sim.sensors
    np.testing.assert_array_equal(st["position"], est["position"])  # ideal: the truth
    assert est["heading"] == st["heading"]
    np.testing.assert_array_equal(sen["position"], est["position"])
    q = st["quaternion"]
    assert np.linalg.norm(q) == pytest.approx(1.0)
    assert st["t"] == pytest.approx(2.0)
    assert "<swan.Simulation 'fig8_dock_free' control=scenario" in repr(sim)


def test_stepping_releases_the_gil(open_loop_yaml):
    tick_s = gil_observer.tick_seconds()
    duration = gil_observer.sized_duration(
        lambda d: swan.Simulation(open_loop_yaml, {"simulation.duration": d}, telemetry=False).step_for(d), tick_s)
    sim = swan.Simulation(open_loop_yaml, {"simulation.duration": duration}, telemetry=False)
    gil_observer.assert_call_releases_the_gil(lambda: sim.step_for(duration), tick_s)
    assert sim.done and sim.time == pytest.approx(duration)


def test_the_step_overhead_benchmark_runs_and_reports_every_loop():
    # The benchmark of docs/performance.md, run tiny: every figure present, positive and finite
    # (its numbers are measurements, never asserted on).
    import importlib.util
    import io
    import json
    import os
    from contextlib import redirect_stdout

    from conftest import SOURCE_DIR
    spec = importlib.util.spec_from_file_location("python_step_overhead",
                                                  os.path.join(SOURCE_DIR, "bench", "python_step_overhead.py"))
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    out = io.StringIO()
    with redirect_stdout(out):
        assert bench.main(["--duration", "1", "--repeat", "1", "--json"]) == 0
    figures = json.loads(out.getvalue())
    assert figures["periods"] == 100
    for name in ("cpp", "binding", "step", "callable"):
        f = figures[name]
        assert math.isfinite(f["us_per_period"]) and f["us_per_period"] > 0, name
        assert math.isfinite(f["overhead_us_per_period"]), name
