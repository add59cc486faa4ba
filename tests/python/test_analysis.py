"""swan.linearize, swan.margins and swan.tune (docs/analysis.md §10): the CLI's JSON from Python,
the exported state-space models checked against the C++ margins with scipy, bad input, and the
report's control-analysis section."""
import json
import os

import numpy as np
import pytest
from scipy import optimize

import gil_observer
import swan
from conftest import png_is_not_blank
from swan import report_analysis

SCENARIO = "preset:fig11_path"
SPEEDS = (0.3, 1.0, 2.0)


@pytest.fixture(scope="module")
def margins_default():
    return swan.margins(SCENARIO, speeds=SPEEDS)


@pytest.fixture(scope="module")
def tuned():
    """swan.tune, called while an observer thread ticks: it fails unless the tuning (seconds of
    C++) released the GIL (test_tune_releases_the_gil)."""
    tick_s = gil_observer.tick_seconds()
    return gil_observer.assert_call_releases_the_gil(lambda: swan.tune(SCENARIO, speeds=SPEEDS), tick_s)


def cli_json(run_cli, tmp_path, command, out_name, *args):
    out = tmp_path / command
    p = run_cli(command, SCENARIO, "--out", out, *args)
    assert p.returncode in (0, 1), p.stderr
    with open(out / out_name) as f:
        return json.load(f), p


# ---- the API gives the CLI's JSON ---------------------------------------------------------------

def test_margins_is_the_cli_json(run_cli, tmp_path):
    cli, _ = cli_json(run_cli, tmp_path, "margins", "margins.json", "--set", "controller.servo.k_y=200",
                      "--speeds", "0.5", "1.5")
    py = swan.margins(SCENARIO, {"controller.servo.k_y": 200}, speeds=[0.5, 1.5])
    assert py.data == cli
    assert list(py.loops) == [e["name"] for e in cli["loops"]]
    for e in cli["loops"]:
        loop = py[e["name"]]
        assert loop.margins == e
        assert loop.dt == pytest.approx(e["sample_time_s"], rel=1e-12)
        n = loop.A.shape[0]
        assert loop.B.shape == (n, 1) and loop.C.shape == (1, n) and loop.D.shape == (1, 1)


def test_linearize_is_the_cli_json(run_cli, tmp_path):
    cli, _ = cli_json(run_cli, tmp_path, "linearize", "linearization.json", "--speed", "1.2", "--climb", "1.5")
    py = swan.linearize(SCENARIO, speed=1.2, climb_deg=1.5)
    assert py.data == cli
    np.testing.assert_array_equal(py.A, np.array(cli["A"]))
    np.testing.assert_array_equal(py.B, np.array(cli["B"]))
    # Each exported loop, closed by u = r − y, has the sampled closed-loop poles the JSON lists.
    for axis in ("heading", "pitch"):
        loop = py.loops[axis]
        a_cl = loop.A - loop.B @ loop.C / (1.0 + loop.D[0, 0])
        s = np.log(np.linalg.eigvals(a_cl).astype(complex)) / loop.dt
        want = np.array([complex(re, im) for re, im in cli["attitude_loops"][axis]["sampled_loop_poles"]])
        assert s.size == want.size
        for p in want:
            assert np.min(np.abs(s - p)) < 1e-6 * max(1.0, abs(p)), (axis, p)


def test_tune_is_the_cli_json(run_cli, tmp_path, tuned):
    cli, p = cli_json(run_cli, tmp_path, "tune", "tune.json", "--speeds", "0.3,1,2")
    assert tuned.data == cli
    assert tuned.met == (p.returncode == 0)
    with open(tmp_path / "tune" / "tuned_gains.yaml") as f:
        assert tuned.tuned_gains_yaml == f.read()
    assert tuned.overrides == cli["overrides"]
    # The exported tuned loops are those tune.json's "after" margins were measured on.
    for axis in ("heading", "pitch"):
        for s in cli[axis]["speeds"]:
            loop = tuned.loops[report_analysis.loop_name(axis, s["speed_m_s"])]
            assert loop.margins["phase_margin_deg"] == pytest.approx(s["after"]["phase_margin_deg"], abs=1e-6)


def test_tune_servo_is_the_cli_json_and_its_margins_hold_on_the_closed_loop(run_cli, tmp_path):
    """swan.tune(servo=True) gives `swan tune --servo`'s files; the servo loops of the tuned
    scenario, exported by swan.margins, closed with numpy: stable at 0.99 of the gain margin,
    unstable at 1.01 (docs/analysis.md §9.2)."""
    cli, p = cli_json(run_cli, tmp_path, "tune", "tune.json", "--speeds", "1", "--servo")
    py = swan.tune(SCENARIO, speeds=[1.0], servo=True)
    assert py.data == cli and p.returncode == 0 and py.met
    with open(tmp_path / "tune" / "tuned_gains.yaml") as f:
        assert py.tuned_gains_yaml == f.read()
    servo = py.data["servo"]
    assert servo["met"] and not servo["gains_kept"]
    sets = {o.split("=")[0]: float(o.split("=")[1]) for o in py.overrides if o.startswith("controller.servo.")}
    assert sets["controller.servo.k_y"] == pytest.approx(servo["gains"]["k_y"], rel=1e-12)
    tuned = swan.margins(SCENARIO, sets, speeds=[1.0])
    for d in servo["drives"]:
        loop = tuned[d["name"]]
        assert loop.margins["phase_margin_deg"] == pytest.approx(d["after"]["phase_margin_deg"], rel=1e-9)
        assert d["after"]["phase_margin_deg"] >= 45.0 > d["before"]["phase_margin_deg"]
        k = 10.0 ** (d["after"]["gain_margin_db"] / 20.0)
        for factor, stable in ((0.99, True), (1.01, False)):
            g = factor * k
            a_cl = loop.A - g * loop.B @ loop.C / (1.0 + g * loop.D[0, 0])
            assert (np.max(np.abs(np.linalg.eigvals(a_cl))) < 1.0) == stable, (d["name"], factor)


def test_tune_releases_the_gil(tuned):
    # The check is made by the fixture, around the one tuning the module does.
    assert tuned.data["heading"]["gains"] and tuned.loops


# ---- scipy's frequency response against the C++ margins -----------------------------------------

def scipy_margins(loop, points_per_decade=20000, decades=6):
    """PM [deg] (smallest, wrapped into (−180, 180]), its crossover [rad/s] and GM [dB] (smallest over
    phase crossovers with |L| < 1, the Nyquist frequency included) from scipy.signal's response."""
    top = np.pi / loop.dt
    w = np.logspace(np.log10(top) - decades, np.log10(top), points_per_decade * decades)
    L = loop.frequency_response(w)
    f = lambda x: loop.frequency_response([x])[0]  # noqa: E731
    pms = []
    for i in np.nonzero(np.diff(np.sign(np.log(np.abs(L)))) != 0)[0]:
        wc = optimize.brentq(lambda x: np.log(np.abs(f(x))), w[i], w[i + 1], xtol=1e-13, rtol=1e-13)
        pm = 180.0 + np.degrees(np.angle(f(wc)))
        pms.append((pm - 360.0 if pm > 180.0 else pm, wc))
    gms = []
    for i in np.nonzero(np.diff(np.sign(L.imag)) != 0)[0]:
        wp = optimize.brentq(lambda x: f(x).imag, w[i], w[i + 1], xtol=1e-13, rtol=1e-13)
        if f(wp).real < 0 and abs(f(wp)) < 1:
            gms.append(-20.0 * np.log10(abs(f(wp))))
    if L[-1].real < 0 and abs(L[-1]) < 1:
        gms.append(-20.0 * np.log10(abs(L[-1])))
    pm, wc = min(pms)
    return pm, wc, (min(gms) if gms else None)


CROSS_CHECK_LOOPS = ["drive1_servo", "drive1_servo_delay1"] + [
    report_analysis.loop_name(axis, u, delay)
    for axis in ("heading", "pitch", "speed", "roll") for u in SPEEDS for delay in (False, True)]


@pytest.mark.parametrize("name", CROSS_CHECK_LOOPS)
def test_scipy_margins_agree_with_the_cpp_margins(margins_default, name):
    loop = margins_default[name]
    pm, wc, gm = scipy_margins(loop)
    m = loop.margins
    print(f"{name}: PM scipy {pm:.4f} C++ {m['phase_margin_deg']:.4f} deg; "
          f"GM scipy {gm} C++ {m.get('gain_margin_db')} dB; wc {wc:.5g} / {m['crossover_rad_s']:.5g}")
    assert pm == pytest.approx(m["phase_margin_deg"], abs=0.5)
    assert wc == pytest.approx(m["crossover_rad_s"], rel=1e-3)
    assert (gm is None) == ("gain_margin_db" not in m)
    if gm is not None:
        assert gm == pytest.approx(m["gain_margin_db"], abs=0.1)


def test_servo_loop_wrist_is_the_cli_json_and_agrees_with_scipy(run_cli, tmp_path):
    """`--wrist servo-loop`: the heading and pitch loops with the drive servo's closed loop; the
    same JSON from Python, and the margins of the exported loops recomputed by scipy."""
    cli, _ = cli_json(run_cli, tmp_path, "margins", "margins.json", "--speeds", "1", "--wrist", "servo-loop")
    py = swan.margins(SCENARIO, speeds=[1.0], wrist="servo-loop")
    assert py.data == cli
    lag = swan.margins(SCENARIO, speeds=[1.0])
    for name in ("heading_U1_delay1", "pitch_U1_delay1"):
        loop, m = py[name], py[name].margins
        assert "servo's linearised closed loop" in m["construction"]
        assert loop.A.shape[0] > lag[name].A.shape[0]
        pm, wc, _ = scipy_margins(loop)
        assert pm == pytest.approx(m["phase_margin_deg"], abs=0.5)
        assert wc == pytest.approx(m["crossover_rad_s"], rel=1e-3)


def test_plot_analysis_draws_bode_and_nyquist(margins_default, tmp_path):
    from swan import plot_analysis
    loops = [(n, margins_default[n]) for n in ("heading_U1_delay1", "pitch_U1_delay1")]
    fig = plot_analysis.loop_figure(loops, "attitude")
    ax_mag, ax_phase, ax_nyq = fig.axes[:3]
    assert len(ax_mag.get_lines()) >= 2 and ax_mag.get_xscale() == "log"
    # The magnitude curve crosses 0 dB at the C++ crossover.
    w, mag = ax_mag.get_lines()[0].get_data()
    wc = margins_default["heading_U1_delay1"].margins["crossover_rad_s"]
    assert np.interp(np.log(wc), np.log(w), mag) == pytest.approx(0.0, abs=0.05)
    assert png_is_not_blank(swan.plot.save_figure(fig, str(tmp_path / "loops.png")))


# ---- bad input ---------------------------------------------------------------------------------

BAD = [
    ("margins", {"controller.servo.nope": 1}, {}, ["--set", "controller.servo.nope=1"], "controller.servo.nope"),
    ("margins", {"controller.servo.k_y": "abc"}, {}, ["--set", "controller.servo.k_y=abc"], "abc"),
    ("margins", None, {"speeds": [60.0]}, ["--speeds", "60"], "60"),
    ("linearize", None, {"speed": 0.0}, ["--speed", "0"], "--speed"),
    ("tune", None, {"speeds": [0.3, 2.0]}, ["--speeds", "0.3,2"], "--nominal"),
    ("tune", None, {"pm": 95.0}, ["--pm", "95"], "95"),
    ("tune", None, {"wc_keep": 5.0}, ["--wc-keep", "5"], "--wc-keep"),
    ("tune", None, {"schedule": "fast"}, ["--schedule", "fast"], "fast"),
    ("margins", None, {"wrist": "stiff"}, ["--wrist", "stiff"], "--wrist"),
    ("tune", None, {"servo": True, "servo_pm": 95.0}, ["--servo", "--servo-pm", "95"], "--servo-pm"),
    ("tune", None, {"servo": True, "servo_dm": -1.0}, ["--servo", "--servo-dm=-1"], "--servo-dm"),
    ("tune", None, {"servo": True, "servo_wc_keep": 5.0}, ["--servo", "--servo-wc-keep", "5"], "--servo-wc-keep"),
]


@pytest.mark.parametrize("command,overrides,options,cli_args,named", BAD)
def test_bad_input_raises_the_cli_message(run_cli, tmp_path, command, overrides, options, cli_args, named):
    with pytest.raises(ValueError) as e:
        getattr(swan, command)(SCENARIO, overrides, **options)
    assert named in str(e.value)
    extra = [] if command != "linearize" or "speed" in options else ["--speed", "1"]
    p = run_cli(command, SCENARIO, "--out", tmp_path / "out", *cli_args, *extra)
    assert p.returncode == 2
    assert not (tmp_path / "out").exists()
    for line in str(e.value).splitlines():
        assert line in p.stderr, (line, p.stderr)


def test_linearize_without_trim_raises_the_cli_reason(run_cli, tmp_path):
    with pytest.raises(ValueError, match="no trim: ") as e:
        swan.linearize(SCENARIO, speed=1.2, climb_deg=5)
    p = run_cli("linearize", SCENARIO, "--out", tmp_path / "out", "--speed", "1.2", "--climb", "5")
    assert p.returncode == 1 and not (tmp_path / "out").exists()
    assert str(e.value) in p.stderr


def test_linearize_hover_is_the_cli_json(run_cli, tmp_path):
    cli, _ = cli_json(run_cli, tmp_path, "linearize", "linearization.json", "--hover", "--current", "0.1,0,0.1",
                      "--into-current")
    py = swan.linearize_hover(SCENARIO, current=(0.1, 0.0, 0.1), into_current=True)
    assert py.data == cli and py.data["trim"]["kind"] == "hover"
    np.testing.assert_array_equal(py.A, np.array(cli["A"]))
    np.testing.assert_array_equal(py.B, np.array(cli["B"]))
    assert py.loops == {}


def test_hover_without_trim_and_bad_hover_input_raise_the_cli_text(run_cli, tmp_path):
    # A beam current at a preset heading has no trim (docs/linearization.md §8): exit 1, the reason.
    with pytest.raises(ValueError, match="no hover trim: ") as e:
        swan.linearize_hover(SCENARIO, current=(0.0, 0.0, 0.1), heading_deg=0.0)
    p = run_cli("linearize", SCENARIO, "--out", tmp_path / "out", "--hover", "--current", "0,0,0.1", "--heading", "0")
    assert p.returncode == 1 and not (tmp_path / "out").exists()
    assert str(e.value) in p.stderr
    for kwargs, args, named in (({"current": (20.0, 0.0, 0.0)}, ["--current", "20,0,0"], "20"),
                                ({"heading_deg": 400.0}, ["--heading", "400"], "400")):
        with pytest.raises(ValueError, match=named):
            swan.linearize_hover(SCENARIO, **kwargs)
        p = run_cli("linearize", SCENARIO, "--out", tmp_path / "bad", "--hover", *args)
        assert p.returncode == 2 and not (tmp_path / "bad").exists() and named in p.stderr


def test_a_speed_without_trim_is_left_out_with_a_warning():
    with pytest.warns(RuntimeWarning, match="no level trim at 40"):
        m = swan.margins(SCENARIO, speeds=[1.0, 40.0])
    assert m.refused and "heading_U1" in m.loops and "heading_U40" not in m.loops


# ---- the report --------------------------------------------------------------------------------

def test_report_has_the_control_analysis_section(tmp_path):
    root = tmp_path / "repro"
    root.mkdir()
    (root / "reproduction.json").write_text(json.dumps({"claims": [], "experiments": []}))
    swan.report.write_report(str(root))
    page = (root / "report.html").read_text()
    assert f'id="{report_analysis.SECTION_ID}"' in page
    for stem, _ in report_analysis.FIGURES:
        assert png_is_not_blank(str(root / "figures" / f"{stem}.png"))
        assert f"figures/{stem}.png" in page
    for gains in ("paper", "default", "tuned"):
        for axis in ("heading", "pitch"):
            for u in SPEEDS:
                assert f'data-gains="{gains}" data-loop="{report_analysis.loop_name(axis, u)}"' in page
    for _, family in report_analysis.FIXED_LOOPS:
        for u in SPEEDS:
            assert f'data-loop="{report_analysis.loop_name(family, u)}"' in page
    assert "swan.tune at report time" in page
    # The paper's gains are unstable at 1 m/s, the defaults stable (docs/analysis.md §8).
    assert 'data-gains="paper" data-loop="heading_U1_delay1"' in page
    row = page.split('data-gains="paper" data-loop="heading_U1_delay1"')[1].split("</tr>")[0]
    assert "UNSTABLE" in row


def test_report_reads_a_tune_json_when_there_is_one(tmp_path):
    root = tmp_path / "repro"
    (root / "tune").mkdir(parents=True)
    (root / "reproduction.json").write_text(json.dumps({"claims": [], "experiments": []}))
    # A tune.json whose "tuned" gains are the paper's: the table's tuned rows must show them.
    paper = [f"{k}={v}" for k, v in report_analysis.PAPER_GAINS.items()]
    (root / "tune" / "tune.json").write_text(json.dumps({"overrides": paper}))
    a = report_analysis.control_analysis(swan.report.Context(root=str(root), reproduction={}))
    assert a.tuned_from == str(root / "tune" / "tune.json")
    sets = {label: m for label, _, m in a.gain_sets}
    assert sets["tuned"].data == sets["paper"].data
    assert sets["tuned"].data != sets["default"].data
