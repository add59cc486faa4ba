#!/usr/bin/env python3
"""A ROS client of swan_ros for the tests with real parts (tests/ros/test_ros_node.py).

It talks to the node only through its topics, as any robot software would. Modes:

  waypoints  a heading controller closed here, at the vehicle level: on each odom/estimate message
             it steers towards the next waypoint (ENU) and answers with one command on
             cmd_vehicle. Prints "reached i t x y" for each waypoint, "period t" now and then.
  bad        flies straight ahead, but answers the periods listed in --bad-at with a bad command
             (NaN, an out-of-range propeller speed, a tilt beyond the wrist's cone, a wrong length)
  dock       publishes one docking goal (--goal x y yaw_deg, ENU) and watches odom/truth and the
             summary until the node ends; a second goal once the run has started, and a goal in
             the wrong frame before the good one.

Every line it prints is flushed, so a test can read its progress while it runs.
"""
import argparse
import json
import math
import sys
import threading
import time

import rospy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray, String


_say_lock = threading.Lock()


def say(*words):
    """One whole line at a time: rospy runs each subscription's callbacks in a thread of its own."""
    line = " ".join(str(w) for w in words) + "\n"
    with _say_lock:
        sys.stdout.write(line)
        sys.stdout.flush()


def yaw_of(q):
    """ENU yaw of a quaternion: the bearing of base_link's x axis."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class Pilot:
    """Heading to the next waypoint: delta_r = clamp(k e - k_d r); delta_d holds the start height."""

    def __init__(self, waypoints, prop_speed, acceptance):
        self.waypoints = list(waypoints)
        self.prop_speed = prop_speed
        self.acceptance = acceptance
        self.next = 0
        self.height = None

    def command(self, odom):
        p = odom.pose.pose.position
        t = odom.header.stamp.to_sec()
        if self.height is None:
            self.height = p.z
        while self.next < len(self.waypoints):
            wx, wy = self.waypoints[self.next]
            if math.hypot(wx - p.x, wy - p.y) > self.acceptance:
                break
            say("reached", self.next, f"{t:.3f}", f"{p.x:.3f}", f"{p.y:.3f}")
            self.next += 1
        yaw = yaw_of(odom.pose.pose.orientation)
        if self.next < len(self.waypoints):
            wx, wy = self.waypoints[self.next]
            e = wrap(math.atan2(wy - p.y, wx - p.x) - yaw)
        else:
            e = 0.0
        limit = math.radians(20.0)
        yaw_rate = odom.twist.twist.angular.z      # base_link z (up) = SWAN's y_b
        delta_r = max(-limit, min(limit, 1.0 * e - 1.5 * yaw_rate))
        # Nose up is a negative delta_d (thrust point aft of G) and a negative ROS pitch.
        q = odom.pose.pose.orientation
        ros_pitch = math.asin(max(-1.0, min(1.0, 2.0 * (q.w * q.y - q.z * q.x))))
        pitch_wanted = max(-0.2, min(0.2, 0.2 * (self.height - p.z)))   # SWAN pitch, nose up > 0
        pitch_rate = -odom.twist.twist.angular.y   # SWAN's r (about z_b) = -(base_link y)
        delta_d = max(-limit, min(limit, -(1.0 * (pitch_wanted + ros_pitch) - 1.0 * pitch_rate)))
        return [delta_d, delta_r, self.prop_speed]


def fly(args, bad_at):
    pub = rospy.Publisher("cmd_vehicle", Float64MultiArray, queue_size=100, tcp_nodelay=True)
    waypoints = [(args.waypoints[i], args.waypoints[i + 1]) for i in range(0, len(args.waypoints), 2)]
    pilot = Pilot(waypoints, args.prop_speed, args.acceptance)
    bad_commands = {
        "nan": [float("nan"), 0.0, args.prop_speed],
        "prop": [0.0, 0.0, 1000.0],
        "tilt": [math.radians(60.0), 0.0, args.prop_speed],
        "length": [0.0, 0.0],
    }
    period = [0]
    done = threading.Event()

    def on_estimate(odom):
        k = period[0]
        period[0] += 1
        if k % 500 == 0:
            say("period", k, f"{odom.header.stamp.to_sec():.3f}", f"clock {rospy.get_time():.3f}")
        data = pilot.command(odom)
        if k in bad_at:
            data = bad_commands[bad_at[k]]
            say("bad", k, bad_at[k])
        pub.publish(Float64MultiArray(data=data))
        if pilot.next >= len(pilot.waypoints) and not args.fly_on:
            done.set()

    def on_summary(msg):
        say("summary", json.dumps(json.loads(msg.data)))
        done.set()

    rospy.Subscriber("summary", String, on_summary)
    # ROS 1 drops what is published before a subscriber is connected: be connected to the node's
    # cmd_vehicle subscription before subscribing to odom/estimate, which starts the run.
    while pub.get_num_connections() == 0:
        time.sleep(0.01)  # wall time: there is no /clock before the run starts
    rospy.Subscriber("odom/estimate", Odometry, on_estimate, queue_size=100, tcp_nodelay=True)
    done.wait()


def dock(args):
    goal_pub = rospy.Publisher("dock_goal", PoseStamped, queue_size=10, latch=False)
    last = {}
    ended = threading.Event()
    started = threading.Event()

    def on_truth(odom):
        last["odom"] = odom
        started.set()

    def on_summary(msg):
        say("summary", json.dumps(json.loads(msg.data)))
        last["end"] = json.loads(msg.data)["sim_time_s"]
        ended.set()

    def on_clock(c):
        last["clock"] = c.clock.to_sec()

    truth_sub = rospy.Subscriber("odom/truth", Odometry, on_truth, queue_size=1)
    rospy.Subscriber("summary", String, on_summary)
    rospy.Subscriber("/clock", Clock, on_clock, queue_size=1)
    while goal_pub.get_num_connections() == 0 or truth_sub.get_num_connections() == 0:
        time.sleep(0.05)  # wall time: with use_sim_time there is no /clock yet

    def goal(frame, x, y, yaw_deg):
        g = PoseStamped()
        g.header.frame_id = frame
        g.pose.position.x, g.pose.position.y, g.pose.position.z = x, y, 0.0
        g.pose.orientation.z = math.sin(math.radians(yaw_deg) / 2)
        g.pose.orientation.w = math.cos(math.radians(yaw_deg) / 2)
        goal_pub.publish(g)

    x, y, yaw = args.goal
    goal("odom_wrong_frame", x, y, yaw)
    goal("map", x, y, yaw)
    started.wait()
    goal("map", x + 10.0, y, yaw)   # mid-run: refused
    say("second goal sent")
    ended.wait()
    # The summary comes on its own connection: let the last odometry and /clock arrive too.
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline and (last["odom"].header.stamp.to_sec() < last["end"] - 1e-9
                                           or last.get("clock", -1.0) < last["end"] - 1e-9):
        time.sleep(0.01)
    o = last["odom"]
    p = o.pose.pose.position
    say("final", f"{o.header.stamp.to_sec():.3f}", f"{p.x:.4f}", f"{p.y:.4f}", f"{p.z:.4f}",
        f"{math.degrees(yaw_of(o.pose.pose.orientation)):.4f}", f"{last.get('clock', -1.0):.3f}",
        f"{rospy.get_time():.3f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["waypoints", "bad", "dock"])
    ap.add_argument("--waypoints", type=float, nargs="*", default=[])
    ap.add_argument("--prop-speed", type=float, default=10.0)
    ap.add_argument("--acceptance", type=float, default=2.0)
    ap.add_argument("--fly-on", action="store_true", help="keep answering after the last waypoint")
    ap.add_argument("--bad-at", nargs="*", default=[], help="PERIOD:KIND, KIND in nan prop tilt length")
    ap.add_argument("--goal", type=float, nargs=3, default=[40.0, 0.0, 0.0])
    args = ap.parse_args()
    rospy.init_node("swan_test_client", disable_signals=True)
    say("ready")
    if args.mode == "dock":
        dock(args)
    else:
        bad_at = {int(k): v for k, v in (item.split(":") for item in args.bad_at)}
        fly(args, bad_at)
    say("client done")
    rospy.signal_shutdown("done")
    return 0


if __name__ == "__main__":
    sys.exit(main())
