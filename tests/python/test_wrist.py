"""swan.wrist agrees with `swan wrist ik|fk|map`, inverts itself, and its Jacobian is the
derivative of the forward kinematics."""
import csv
import io
import json

import numpy as np
import pytest

import swan
from swan import wrist


def cli_json(run_cli, *args):
    p = run_cli("wrist", *args)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


@pytest.mark.parametrize("dd,dr,duct,roll", [(10.0, -5.0, 30.0, 0.0), (-20.0, 12.5, -400.0, 3.0), (0.0, 0.0, 0.0, 0.0)])
def test_ik_matches_the_cli(run_cli, dd, dr, duct, roll):
    j = cli_json(run_cli, "ik", f"--delta-d={dd}", f"--delta-r={dr}", f"--duct={duct}", f"--roll={roll}")
    sol = wrist.ik(dd, dr, duct, roll, degrees=True)
    np.testing.assert_allclose(sol.theta, j["theta_deg"], rtol=1e-12, atol=1e-10)
    assert float(sol.tilt) == pytest.approx(j["tilt_deg"], rel=1e-12, abs=1e-12)
    assert sol.status == j["status"]
    meas = wrist.singularity(sol.theta, sol.R_sp, degrees=True)
    for k in ("serial", "parallel", "inv_cond"):
        assert float(meas[k]) == pytest.approx(j[k], rel=1e-12), k


def test_ik_with_the_tilt_limit_matches_the_cli(run_cli):
    j = cli_json(run_cli, "ik", "--delta-d=40", "--delta-r=10", "--apply-limit")
    sol = wrist.ik(40.0, 10.0, degrees=True, limit=True)
    assert j["limit"] == "clamped" and bool(sol.clamped)
    np.testing.assert_allclose(sol.theta, j["theta_deg"], rtol=1e-12, atol=1e-10)
    tilt, _ = wrist.tilt_azimuth(sol.delta_d, sol.delta_r, degrees=True)
    assert float(tilt) == pytest.approx(35.0, abs=1e-9)  # brought back onto the paper's 35 deg cone
    assert float(sol.tilt) == pytest.approx(j["tilt_deg"], abs=1e-10)


@pytest.mark.parametrize("theta", [(0.0, 120.0, 240.0), (15.0, 140.0, 250.0), (400.0, 530.0, 610.0)])
def test_fk_matches_the_cli(run_cli, theta):
    j = cli_json(run_cli, "fk", *[f"{t}" for t in theta])
    sol = wrist.fk(theta, degrees=True)
    assert sol.status == j["status"]
    for mine, key in ((sol.delta_d, "delta_d_deg"), (sol.delta_r, "delta_r_deg"), (sol.duct_angle, "duct_deg")):
        assert float(mine) == pytest.approx(j[key], rel=1e-12, abs=1e-10), key
    assert int(sol.iterations) == j["iterations"]


def test_map_matches_the_cli_csv(run_cli):
    p = run_cli("wrist", "map", "--steps", "4")
    assert p.returncode == 0, p.stderr
    rows = list(csv.DictReader(io.StringIO(p.stdout)))
    m = wrist.map(4, degrees=True)
    mine = list(m.rows())
    assert len(rows) == len(mine) == 64
    for r, (ti, az, du, se, pa, ic, st) in zip(rows, mine):
        np.testing.assert_allclose([ti, az, du, se, pa, ic],
                                   [float(r[k]) for k in ("tilt_deg", "azimuth_deg", "duct_deg", "serial", "parallel", "inv_cond")],
                                   rtol=1e-8, atol=1e-7)  # the CLI prints 9 significant digits
        assert st == r["status"]


def test_fk_inverts_ik_over_a_seeded_grid_of_requests():
    rng = np.random.default_rng(20240611)
    n = 400
    tilt = np.deg2rad(30.0) * np.sqrt(rng.uniform(0, 1, n))
    az = rng.uniform(-np.pi, np.pi, n)
    dd, dr = wrist.deflection(tilt, az)
    duct = rng.uniform(-20.0, 20.0, n)  # multi-turn duct angles
    sol = wrist.ik(dd, dr, duct)
    assert np.all(sol.status == "ok")
    back = wrist.fk(sol.theta)
    assert np.all(back.ok)
    np.testing.assert_allclose(back.delta_d, dd, atol=1e-9)
    np.testing.assert_allclose(back.delta_r, dr, atol=1e-9)
    np.testing.assert_allclose(back.duct_angle, duct, atol=1e-9)
    np.testing.assert_allclose(back.R_sp, sol.R_sp, atol=1e-9)


def test_ik_is_vectorised_over_broadcast_arrays():
    dd = np.deg2rad(np.linspace(-20, 20, 5))[:, None]
    dr = np.deg2rad(np.linspace(-10, 10, 4))[None, :]
    sol = wrist.ik(dd, dr, 0.3)
    assert sol.theta.shape == (5, 4, 3)
    assert sol.R_sp.shape == (5, 4, 3, 3)
    for i in range(5):
        for k in range(4):
            one = wrist.ik(float(dd[i, 0]), float(dr[0, k]), 0.3)
            np.testing.assert_array_equal(sol.theta[i, k], one.theta)


def test_degrees_option_is_radians_converted():
    rad = wrist.ik(np.deg2rad(12.0), np.deg2rad(-7.0), np.deg2rad(45.0))
    deg = wrist.ik(12.0, -7.0, 45.0, degrees=True)
    np.testing.assert_allclose(deg.theta, np.rad2deg(rad.theta), rtol=1e-14)
    np.testing.assert_allclose(deg.tilt, np.rad2deg(rad.tilt), rtol=1e-14)
    f = wrist.fk(deg.theta, degrees=True)
    assert float(f.delta_d) == pytest.approx(12.0, abs=1e-8)
    assert float(f.duct_angle) == pytest.approx(45.0, abs=1e-8)


def vee(S):
    return np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]]) / 2.0


def test_jacobian_is_the_derivative_of_fk():
    # J maps the platform angular velocity ω (in {s}) to joint rates: J Ω = dθ, where Ω holds the
    # rotations that FK reports for small joint steps (central differences).
    rng = np.random.default_rng(7)
    h = 1e-6
    for _ in range(10):
        tilt = np.deg2rad(25.0) * rng.uniform(0, 1)
        dd, dr = wrist.deflection(tilt, rng.uniform(-np.pi, np.pi))
        theta = wrist.ik(dd, dr, rng.uniform(-np.pi, np.pi)).theta
        R0 = wrist.fk(theta).R_sp
        J = wrist.jacobian(theta, R0)
        omega = np.zeros((3, 3))
        for i in range(3):
            step = np.zeros(3)
            step[i] = h
            Rp, Rm = wrist.fk(theta + step).R_sp, wrist.fk(theta - step).R_sp
            omega[:, i] = vee(Rp @ Rm.T) / (2 * h)
        np.testing.assert_allclose(J @ omega, np.eye(3), atol=1e-6)
        # With R_sp omitted the FK pose is used.
        np.testing.assert_allclose(wrist.jacobian(theta), J, atol=1e-12)


def test_singularity_measures_fall_towards_the_workspace_boundary():
    m = wrist._model(None)
    tilts = np.linspace(0.0, m.tilt_usable, 6)
    sol = wrist.ik(tilts, 0.0)
    z = wrist.singularity(sol.theta, sol.R_sp)
    assert np.all(z["serial"] >= 0.2 - 1e-9)  # the policy kWristMinIndex inside the usable tilt
    assert z["serial"][0] > z["serial"][-1]


def test_a_wrist_is_built_from_yaml_keys_and_validated():
    m = wrist.model(tilt_max_deg=20)
    assert m.tilt_max == pytest.approx(np.deg2rad(20))
    limited = wrist.ik(30.0, 0.0, degrees=True, limit=True, model=m)
    assert float(limited.delta_d) == pytest.approx(20.0)
    with pytest.raises(ValueError, match="wrist.alpha1_deg"):
        wrist.model(alpha1_deg=120)
    sc = swan.load_scenario({"wrist": {"tilt_max_deg": 25}, "mission": {"type": "open_loop"}})
    assert wrist._model(sc).tilt_max == pytest.approx(np.deg2rad(25))


def test_a_scaled_back_request_returns_the_deflections_it_used(run_cli):
    sol = wrist.ik(50.0, 30.0, degrees=True)
    j = cli_json(run_cli, "ik", "--delta-d=50", "--delta-r=30")
    assert sol.status == j["status"] == "scaled_back"
    tilt, azimuth = wrist.tilt_azimuth(sol.delta_d, sol.delta_r, degrees=True)
    assert float(tilt) == pytest.approx(float(sol.tilt), abs=1e-9)   # the reduced tilt, not the request
    _, asked = wrist.tilt_azimuth(50.0, 30.0, degrees=True)
    assert float(azimuth) == pytest.approx(float(asked), abs=1e-9)  # along the asked azimuth
    assert float(sol.delta_d) == pytest.approx(j["delta_d_deg"], abs=1e-9)
    assert float(sol.delta_r) == pytest.approx(j["delta_r_deg"], abs=1e-9)


def test_a_request_the_limit_changes_is_clamped_in_python_and_the_cli(run_cli):
    sol = wrist.ik([40.0, 10.0], [10.0, 5.0], degrees=True, limit=True)
    assert list(sol.status) == ["clamped", "ok"] and list(sol.clamped) == [True, False]
    assert list(sol.ok) == [False, True]
    j = cli_json(run_cli, "ik", "--delta-d=40", "--delta-r=10", "--apply-limit")
    assert j["status"] == "clamped"
    assert set(wrist.IK_SOLUTION_STATUS) >= set(wrist.ik([0.0, 60.0], 0.0, degrees=True).status)


def test_bad_theta_shape_is_a_value_error():
    with pytest.raises(ValueError, match="last axis of length 3"):
        wrist.fk([1.0, 2.0])
