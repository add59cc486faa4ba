"""swan_ros with real parts: a real rosmaster on a free local port, the node, and a rospy client
(ros_client.py) that talks to it only through topics (docs/ros.md "Tests").

CTest runs each test on its own (tests/ros/CMakeLists.txt) with SWAN_ROS_NODE set to the node.
Run by hand after a release build:
    SWAN_ROS_NODE=build/release/apps/swan_ros/swan_ros /usr/bin/python3 -m pytest -q tests/ros

Every timeout here is a hang guard, never a measurement (SWAN_TEST_TIMEOUT_SCALE multiplies
them, as in tests/python/conftest.py); no test asserts on wall time.
"""
import csv
import json
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import xmlrpc.client

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("SWAN_SOURCE_DIR") or os.path.abspath(os.path.join(HERE, "..", ".."))
NODE = os.environ.get("SWAN_ROS_NODE") or os.path.join(SOURCE_DIR, "build", "release", "apps", "swan_ros", "swan_ros")
CLIENT = os.path.join(HERE, "ros_client.py")
# The ROS package `swan` the build lays out next to the node (apps/swan_ros/CMakeLists.txt).
PACKAGE_PATH = os.environ.get("SWAN_ROS_PACKAGE_PATH") or os.path.abspath(
    os.path.join(os.path.dirname(NODE), "..", "..", "ros"))
DATA = os.path.join(HERE, "data")
TIMEOUT_SCALE = float(os.environ.get("SWAN_TEST_TIMEOUT_SCALE", "1"))


def hang_guard(seconds):
    return seconds * TIMEOUT_SCALE


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Process:
    """A child process whose stdout and stderr are collected line by line in the background."""

    def __init__(self, name, argv, env):
        self.name = name
        self.lines = []
        self.cond = threading.Condition()
        self.proc = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, text=True, start_new_session=True)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.proc.stdout:
            with self.cond:
                self.lines.append(line.rstrip("\n"))
                self.cond.notify_all()

    def wait_line(self, predicate, seconds):
        """The first line that satisfies `predicate`, waiting up to a hang guard of `seconds`."""
        deadline = time.monotonic() + hang_guard(seconds)
        with self.cond:
            while True:
                for line in self.lines:
                    if predicate(line):
                        return line
                left = deadline - time.monotonic()
                if left <= 0 or (self.proc.poll() is not None and not self.reader.is_alive()):
                    pytest.fail(f"{self.name}: no such line within the hang guard; output:\n" + self.text())
                self.cond.wait(min(left, 0.2))

    def wait(self, seconds):
        try:
            rc = self.proc.wait(timeout=hang_guard(seconds))
        except subprocess.TimeoutExpired:
            pytest.fail(f"{self.name} did not end within the hang guard; output:\n" + self.text())
        self.reader.join(timeout=hang_guard(10))
        return rc

    def text(self):
        with self.cond:
            return "\n".join(self.lines)

    def kill(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()


@pytest.fixture
def ros(tmp_path):
    """A rosmaster of this test alone, on a free port; yields a helper to start the node and clients."""
    if not os.access(NODE, os.X_OK):
        pytest.fail(f"the node is not built at {NODE} (set SWAN_ROS_NODE)")
    started = []
    env = None
    for attempt in range(5):  # a port found free can be taken before rosmaster binds it
        port = free_port()
        env = dict(os.environ)
        env.update({
            "ROS_MASTER_URI": f"http://127.0.0.1:{port}",
            "ROS_IP": "127.0.0.1",
            "ROS_HOME": str(tmp_path / "ros_home"),
            "ROS_LOG_DIR": str(tmp_path / "ros_log"),
            "PYTHONUNBUFFERED": "1",
        })
        env.pop("ROS_HOSTNAME", None)
        master = Process("rosmaster", ["rosmaster", "--core", "-p", str(port)], env)
        proxy = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
        deadline = time.monotonic() + hang_guard(30)
        up = False
        while time.monotonic() < deadline and master.proc.poll() is None:
            try:
                proxy.getSystemState("/test")
                up = True
                break
            except OSError:
                time.sleep(0.05)
        if up:
            break
        master.kill()
    else:
        pytest.fail("rosmaster did not start on a free port")
    started.append(master)
    # Clients follow the simulated clock (/clock), as a ROS stack run against the simulator would.
    proxy.setParam("/test", "/use_sim_time", True)

    class Ros:
        master_uri = env["ROS_MASTER_URI"]

        def node(self, **params):
            argv = [NODE, "__name:=swan_ros"]
            for key, value in params.items():
                argv.append(f"_{key}:={value}")
            p = Process("swan_ros", argv, env)
            started.append(p)
            return p

        def launch(self, *args):
            """roslaunch, with the build tree's ros/ (package swan) on ROS_PACKAGE_PATH."""
            launch_env = dict(env, ROS_PACKAGE_PATH=PACKAGE_PATH)
            p = Process("roslaunch", ["roslaunch", *map(str, args)], launch_env)
            started.append(p)
            return p

        def client(self, *args):
            p = Process("client", [sys.executable, CLIENT, *map(str, args)], env)
            started.append(p)
            return p

    yield Ros()
    for p in reversed(started):
        p.kill()


def read_summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def read_telemetry(out):
    with open(os.path.join(out, "telemetry.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows, "telemetry.csv has no rows"
    return [{k: float(v) for k, v in row.items()} for row in rows]


def test_mission_waypoints(ros, tmp_path):
    """A waypoint mission flown by the client's own heading and height loops, in lockstep."""
    out = tmp_path / "run"
    # ENU waypoints: 25 m east and 8 m north of the start, then 30 m north of it.
    waypoints = [(25.0, 8.0), (25.0, 30.0)]
    node = ros.node(scenario=os.path.join(DATA, "ros_vehicle.yaml"), control="vehicle", lockstep="true",
                    timeout=hang_guard(20), start_timeout=hang_guard(60), out=out)
    client = ros.client("waypoints", "--fly-on", "--waypoints", *[c for w in waypoints for c in w])
    assert node.wait(900) == 0, node.text()
    client.wait_line(lambda line: line.startswith("summary"), 60)
    reached = [line.split() for line in client.text().splitlines() if line.startswith("reached")]
    assert [int(r[1]) for r in reached] == [0, 1], client.text()

    summary = read_summary(out)
    assert summary["status"] == "finished"
    assert summary["ros"]["end_reason"] == "finished"
    assert summary["ros"]["lockstep"] is True
    assert summary["ros"]["commands_rejected"] == 0
    # One answer per period, every period: lockstep lost none.
    assert summary["ros"]["commands_accepted"] == summary["ros"]["periods"] == summary["vehicle_ticks"]
    assert summary["sim_time_s"] == pytest.approx(60.0)

    # The telemetry is in SWAN's frame: each ENU waypoint (e, n) is (X0, Z0) = (e, -n). Flying
    # there in the CSV checks the ENU mapping the client saw, sign by sign.
    rows = read_telemetry(out)
    for e, n in waypoints:
        closest = min(math.hypot(r["x"] - e, r["z"] + n) for r in rows)
        assert closest < 2.5, (e, n, closest)
    # The client's height loop held the start height (Y0 up is ENU z).
    assert max(abs(r["y"]) for r in rows) < 3.0
    # The clock the client ran on was the simulation's. /clock and the odometry come on separate
    # connections, so the client may see the clock late, but in lockstep never ahead of the state
    # it answers (the next /clock is published only after the answer).
    clocks = []
    for line in client.text().splitlines():
        if line.startswith("period"):
            _, _, stamp, _, clock = line.split()
            assert 0.0 <= float(clock) <= float(stamp), line
            clocks.append(float(clock))
    assert len(clocks) == 13 and clocks == sorted(clocks) and clocks[-1] > 0.0, clocks


def test_mission_dock_goal(ros, tmp_path):
    """A docking goal: SWAN's own docking controller flies to the pose and heading of the goal."""
    out = tmp_path / "run"
    goal = (40.0, 10.0, 30.0)  # ENU x, y [m], yaw [deg]
    node = ros.node(scenario=os.path.join(DATA, "ros_dock.yaml"), control="goal",
                    start_timeout=hang_guard(60), out=out, linger=hang_guard(2))
    client = ros.client("dock", "--goal", *goal)
    assert node.wait(900) == 0, node.text() + "\n" + client.text()
    final = client.wait_line(lambda line: line.startswith("final"), 60).split()
    log = node.text()
    assert "goal refused: the goal is in frame 'odom_wrong_frame'" in log, log
    assert "goal accepted: dock at (40.000000, 0.000000, -10.000000) m in {0}, final heading 30.000000 deg" in log, log
    assert "goal refused: the run has started" in log, log

    summary = read_summary(out)
    assert summary["status"] == "completed", summary
    assert summary["success"] is True
    assert summary["ros"]["end_reason"] == "finished"
    assert summary["ros"]["control"] == "goal"
    # Where the client saw the vehicle end, in ENU, and the metrics SWAN computed agree.
    x, y, yaw = float(final[2]), float(final[3]), float(final[5])
    assert math.hypot(x - goal[0], y - goal[1]) < 0.5, final
    assert abs(yaw - goal[2]) < 3.0, final
    assert summary["metrics"]["dock_position_error_m"]["value"] < 0.5
    # The client's sim-time clock and the last /clock it got match the end of the run.
    assert float(final[6]) == pytest.approx(summary["sim_time_s"], abs=1e-6)
    assert float(final[7]) == pytest.approx(summary["sim_time_s"], abs=1e-6)
    resolved = open(os.path.join(out, "scenario.resolved.yaml")).read()
    assert "final_heading_deg: 30" in resolved, resolved


def test_client_killed(ros, tmp_path):
    """The client dies mid-run: the node waits one lockstep timeout, ends cleanly, outputs intact."""
    out = tmp_path / "run"
    node = ros.node(scenario=os.path.join(DATA, "ros_vehicle.yaml"), control="vehicle", lockstep="true",
                    timeout=hang_guard(3), start_timeout=hang_guard(60), out=out)
    client = ros.client("waypoints", "--fly-on", "--waypoints", 100.0, 0.0)
    line = client.wait_line(lambda l: l.startswith("period 1000 "), 300)
    client.kill()
    assert node.wait(300) == 1, node.text()  # the run ended, but not as a success
    assert "run ended (command_timeout)" in node.text()

    summary = read_summary(out)
    assert summary["ros"]["end_reason"] == "command_timeout"
    assert summary["status"] == "finished"
    assert summary["success"] is True  # the run itself went well as far as it went
    t_end = summary["sim_time_s"]
    assert float(line.split()[2]) <= t_end < 60.0
    # The run ended where the last answer was: periods = answered periods.
    assert summary["ros"]["periods"] == summary["ros"]["commands_accepted"]
    assert summary["vehicle_ticks"] == summary["ros"]["periods"]
    rows = read_telemetry(out)
    assert rows[-1]["t"] == pytest.approx(t_end, abs=1e-9)
    assert len(rows) == summary["telemetry_rows"]
    assert all(math.isfinite(r["x"]) and math.isfinite(r["prop_speed"]) for r in rows)
    assert rows[-1]["x"] > 5.0  # it was flying east when the client died
    assert os.path.exists(os.path.join(out, "scenario.resolved.yaml"))


def test_interrupted(ros, tmp_path):
    """Ctrl-C (SIGINT) mid-run: the node ends the run where it is, with status and outputs."""
    out = tmp_path / "run"
    node = ros.node(scenario=os.path.join(DATA, "ros_dock.yaml"), control="scenario", real_time_factor=5,
                    out=out)
    node.wait_line(lambda l: "control scenario" in l, 60)
    time.sleep(1.0)  # let it fly a little; how far does not matter
    node.proc.send_signal(signal.SIGINT)
    assert node.wait(120) == 1, node.text()
    assert "run ended (shutdown)" in node.text()
    summary = read_summary(out)
    assert summary["ros"]["end_reason"] == "shutdown"
    assert 0.0 < summary["sim_time_s"] < 400.0
    rows = read_telemetry(out)
    assert len(rows) == summary["telemetry_rows"]
    assert rows[-1]["t"] == pytest.approx(summary["sim_time_s"], abs=1e-9)


def test_bad_commands(ros, tmp_path):
    """NaN, out-of-range and malformed commands are refused with the reason; the run goes on."""
    out = tmp_path / "run"
    bag = tmp_path / "run.bag"
    bad = {200: "nan", 400: "prop", 600: "tilt", 800: "length"}
    node = ros.node(scenario=os.path.join(DATA, "ros_vehicle.yaml"), control="vehicle", lockstep="true",
                    timeout=hang_guard(20), start_timeout=hang_guard(60), out=out, bag=bag,
                    overrides="simulation.duration=12; sensors.profile=mems_nav")
    client = ros.client("waypoints", "--fly-on", "--waypoints", 100.0, 0.0, "--prop-speed", 9.0,
                        "--bad-at", *[f"{k}:{v}" for k, v in bad.items()])
    assert node.wait(600) == 0, node.text()
    log = node.text()
    refusals = [l for l in log.splitlines() if "command refused" in l]
    assert len(refusals) == 4, log
    assert "t = 2.000 s: delta_d = nan is not a finite number" in refusals[0]
    assert "t = 4.000 s: prop_speed = 1000 rev/s is outside the allowed range" in refusals[1]
    assert "t = 6.000 s: thrust direction" in refusals[2] and "cone limit" in refusals[2]
    assert "t = 8.000 s: the command has 2 numbers" in refusals[3]
    assert all("the last good command stays in force" in l for l in refusals)

    summary = read_summary(out)
    assert summary["ros"]["end_reason"] == "finished"
    assert summary["ros"]["commands_rejected"] == 4
    assert summary["ros"]["commands_accepted"] == summary["ros"]["periods"] - 4
    assert summary["ros"]["last_rejection"].startswith("the command has 2 numbers")
    rows = read_telemetry(out)
    # The propeller set-point never left the good command, and the state stayed finite.
    assert {r["prop_speed_ref"] for r in rows if r["t"] > 0.5} == {9.0}
    assert all(math.isfinite(v) for r in rows for v in r.values())
    assert rows[-1]["x"] > 3.0

    # The bag holds every period's messages on every topic, and the client's commands.
    import rosbag
    with rosbag.Bag(str(bag)) as b:
        counts = b.get_type_and_topic_info().topics
        periods = summary["ros"]["periods"]
        for topic in ["/clock", "/imu", "/odom/truth", "/odom/estimate", "/joint_states", "/thrust"]:
            assert counts[topic].message_count == periods + 1, (topic, counts[topic].message_count)
        assert counts["/cmd_vehicle"].message_count == periods
        last = {}
        for topic, msg, _ in b.read_messages():
            last[topic] = msg
    # The last message of each topic is the state at the end, the CSV's last row (SWAN's frame).
    end = rows[-1]
    truth, est = last["/odom/truth"], last["/odom/estimate"]
    assert truth.header.stamp.to_sec() == pytest.approx(end["t"], abs=1e-9)
    p = truth.pose.pose.position
    assert (p.x, p.y, p.z) == pytest.approx((end["x"], -end["z"], end["y"]), abs=1e-9)
    # The estimate is the filter's (mems_nav), not the truth, with its covariance.
    e = est.pose.pose.position
    assert (e.x, e.y, e.z) == pytest.approx((end["x_est"], -end["z_est"], end["y_est"]), abs=1e-9)
    assert math.dist((e.x, e.y, e.z), (p.x, p.y, p.z)) > 1e-6
    assert all(est.pose.covariance[7 * i] > 0.0 for i in range(6))
    quat = lambda q: (q.w, q.x, q.y, q.z)  # noqa: E731
    assert quat(last["/imu"].orientation) == quat(est.pose.pose.orientation)
    # Drives: joint angles; thrust: the force has the thrust's size, the moment is r_P x F with
    # the thrust point on the hull axis behind G (no moment about x, none along the force).
    assert list(last["/joint_states"].position) == pytest.approx([end["theta1"], end["theta2"], end["theta3"]], abs=1e-12)
    f, m = last["/thrust"].wrench.force, last["/thrust"].wrench.torque
    assert math.hypot(f.x, f.y, f.z) == pytest.approx(abs(end["thrust"]), rel=1e-9)
    assert end["thrust"] > 1.0
    assert m.x == pytest.approx(0.0, abs=1e-12)
    assert f.x * m.x + f.y * m.y + f.z * m.z == pytest.approx(0.0, abs=1e-9)


def test_goal_refused(ros, tmp_path):
    """Under vehicle control a goal is refused with the reason, and the start times out cleanly."""
    out = tmp_path / "run"
    node = ros.node(scenario=os.path.join(DATA, "ros_vehicle.yaml"), control="vehicle",
                    start_timeout=hang_guard(10), out=out)
    node.wait_line(lambda l: "control vehicle" in l, 60)
    from_client = ros.client("dock", "--goal", 10.0, 0.0, 0.0)
    assert node.wait(120) == 1, node.text()
    from_client.kill()
    log = node.text()
    assert "goal refused: ~control is 'vehicle'; goals are taken with ~control = goal" in log, log
    summary = read_summary(out)
    assert summary["ros"]["end_reason"] == "start_timeout"
    assert summary["sim_time_s"] == 0.0
    assert summary["ros"]["periods"] == 0


def test_roslaunch(ros, tmp_path):
    """The launch file of docs/ros.md: roslaunch finds the node as package swan and runs it."""
    out = tmp_path / "run"
    launch = ros.launch("swan", "swan.launch", f"scenario:={os.path.join(DATA, 'ros_dock.yaml')}",
                        "control:=scenario", f"out:={out}", "overrides:=simulation.duration=5; simulation.record_rate=20")
    launch.wait(300)
    log = launch.text()
    assert "run ended (finished)" in log, log
    summary = read_summary(out)
    assert summary["ros"]["control"] == "scenario"
    assert summary["ros"]["end_reason"] == "finished"
    assert summary["sim_time_s"] == pytest.approx(5.0)
    assert summary["telemetry_rows"] == 101  # 20 Hz for 5 s, and t = 0: the overrides were taken
    assert len(read_telemetry(out)) == 101
