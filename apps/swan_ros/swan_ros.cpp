// swan_ros: a SWAN simulation as a ROS 1 node (docs/ros.md). It loads a scenario file, steps a
// swan::Simulation one vehicle period at a time, publishes /clock and the vehicle's state in ROS
// frames (REP 103/105), and takes either vehicle-level commands or a docking goal.
//
// This file is C++17 (Debian's ROS 1 message headers are not C++20) and sees SWAN only through
// vehicle_bridge.hpp. The simulation loop is SWAN's own, unchanged; the node calls it per period.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vehicle_bridge.hpp"

namespace swan::rosbridge {
namespace {

/// Who flies the vehicle (parameter ~control).
enum class Control {
  kVehicle,   ///< the ROS client, through vehicle-level commands on cmd_vehicle
  kScenario,  ///< SWAN's own controller on the scenario's mission
  kGoal,      ///< SWAN's docking controller, to the pose of the first goal on dock_goal
};

const char* Name(Control c) {
  switch (c) {
    case Control::kVehicle: return "vehicle";
    case Control::kScenario: return "scenario";
    case Control::kGoal: return "goal";
  }
  return "?";
}

/// The node's parameters (all private, ~name; docs/ros.md "Parameters").
struct Options {
  std::string scenario;
  std::vector<std::string> overrides;
  Control control{Control::kVehicle};
  bool lockstep{true};
  double timeout{5.0};           ///< lockstep: wall seconds to wait for the answer to one period
  double start_timeout{30.0};    ///< wall seconds to wait for the client (or the goal) before t = 0
  double real_time_factor{0.0};  ///< pacing when not in lockstep; 0 = as fast as possible
  std::string out;               ///< output directory ("" = none)
  std::string bag;               ///< bag file to record into ("" = none)
  std::string world_frame{"map"};
  std::string base_frame{"base_link"};
  double linger{0.5};  ///< wall seconds the latched summary stays up before exiting
};

/// Bad parameters: reported, and the node exits with 2 as `swan run` does for bad input.
struct BadParameter : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Options ReadOptions(const ros::NodeHandle& pnh) {
  Options o;
  if (!pnh.getParam("scenario", o.scenario) || o.scenario.empty()) {
    throw BadParameter("~scenario (the scenario YAML file) is required");
  }
  // ~overrides: a list of "key=value" strings (rosparam, launch files), or one string with the
  // overrides separated by ';' (what `_overrides:=...` on a command line gives).
  if (pnh.hasParam("overrides") && !pnh.getParam("overrides", o.overrides)) {
    std::string text;
    if (!pnh.getParam("overrides", text)) {
      throw BadParameter("~overrides must be a list of \"key=value\" strings, or one string of them separated by ';'");
    }
    for (size_t start = 0; start <= text.size();) {
      const size_t end = std::min(text.find(';', start), text.size());
      const std::string one = text.substr(start, end - start);
      const size_t first = one.find_first_not_of(" \t"), last = one.find_last_not_of(" \t");
      if (first != std::string::npos) o.overrides.push_back(one.substr(first, last - first + 1));
      start = end + 1;
    }
  }
  const std::string control = pnh.param<std::string>("control", "vehicle");
  if (control == "vehicle") {
    o.control = Control::kVehicle;
  } else if (control == "scenario") {
    o.control = Control::kScenario;
  } else if (control == "goal") {
    o.control = Control::kGoal;
  } else {
    throw BadParameter("~control = '" + control + "': must be vehicle, scenario or goal");
  }
  o.lockstep = pnh.param("lockstep", o.lockstep);
  o.timeout = pnh.param("timeout", o.timeout);
  o.start_timeout = pnh.param("start_timeout", o.start_timeout);
  o.real_time_factor = pnh.param("real_time_factor", o.real_time_factor);
  o.out = pnh.param<std::string>("out", "");
  o.bag = pnh.param<std::string>("bag", "");
  o.world_frame = pnh.param<std::string>("world_frame", o.world_frame);
  o.base_frame = pnh.param<std::string>("base_frame", o.base_frame);
  o.linger = pnh.param("linger", o.linger);
  if (!(o.timeout > 0.0)) throw BadParameter("~timeout must be > 0 s");
  if (!(o.start_timeout > 0.0)) throw BadParameter("~start_timeout must be > 0 s");
  if (!(o.real_time_factor >= 0.0)) throw BadParameter("~real_time_factor must be >= 0 (0: as fast as possible)");
  if (!(o.linger >= 0.0)) throw BadParameter("~linger must be >= 0 s");
  return o;
}

void Set(const std::array<double, 4>& q, geometry_msgs::Quaternion& m) {
  m.w = q[0];
  m.x = q[1];
  m.y = q[2];
  m.z = q[3];
}
void Set(const std::array<double, 3>& v, geometry_msgs::Vector3& m) {
  m.x = v[0];
  m.y = v[1];
  m.z = v[2];
}
void Set(const std::array<double, 3>& v, geometry_msgs::Point& m) {
  m.x = v[0];
  m.y = v[1];
  m.z = v[2];
}

class SwanNode {
 public:
  SwanNode(ros::NodeHandle& nh, Options options)
      : nh_(nh), o_(std::move(options)), bridge_(o_.scenario, o_.overrides, o_.out) {}

  /// Runs to the end; returns the exit code (0 success, 1 the run ended without success).
  int Run();

 private:
  void OnCommand(const std_msgs::Float64MultiArray::ConstPtr& msg);
  void OnGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  bool WaitForStart();
  bool WaitForAnswer();
  void Pace();
  void Publish();
  /// Pose in ~world_frame, twist in ~base_frame.
  nav_msgs::Odometry Odometry(const ros::Time& stamp, const std::array<double, 3>& position,
                              const std::array<double, 4>& attitude, const std::array<double, 3>& velocity,
                              const std::array<double, 3>& rate) const;
  template <class M>
  void Record(const std::string& topic, const M& msg);
  int End(const std::string& end_reason);
  bool lockstep() const { return o_.lockstep && o_.control == Control::kVehicle; }

  ros::NodeHandle& nh_;
  Options o_;
  VehicleBridge bridge_;
  std::optional<rosbag::Bag> bag_;
  ros::Publisher clock_pub_, imu_pub_, truth_pub_, estimate_pub_, joint_pub_, wrench_pub_, summary_pub_;
  ros::Subscriber command_sub_, goal_sub_;
  bool ended_{false};  // End() has begun: the bag is closed, the run finished
  long answers_{0};    // commands received since the t = 0 publication
  long steps_{0};
  long accepted_{0}, rejected_{0};
  std::string last_rejection_;
  ros::WallTime wall_start_;
};

template <class M>
void SwanNode::Record(const std::string& topic, const M& msg) {
  if (!bag_) return;
  // The record time is the simulated time; a bag cannot hold time 0, so t = 0 is kept as 1 ns.
  const double t = bridge_.time();
  bag_->write(topic, t > 0.0 ? ros::Time(t) : ros::TIME_MIN, msg);
}

void SwanNode::OnCommand(const std_msgs::Float64MultiArray::ConstPtr& msg) {
  if (ended_) return;  // the answer to the last period, after the end: nothing to fly
  ++answers_;
  Record(command_sub_.getTopic(), *msg);
  const std::string why = o_.control == Control::kVehicle
                              ? bridge_.SetCommand(msg->data)
                              : std::string("~control is '") + Name(o_.control) +
                                    "': SWAN's own controller flies; vehicle commands are not taken";
  if (why.empty()) {
    ++accepted_;
    return;
  }
  ++rejected_;
  last_rejection_ = why;
  ROS_WARN("swan_ros: command refused at t = %.3f s: %s; the last good command stays in force", bridge_.time(),
           why.c_str());
}

void SwanNode::OnGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  if (ended_) return;
  Record(goal_sub_.getTopic(), *msg);
  std::string why, description;
  if (o_.control != Control::kGoal) {
    why = std::string("~control is '") + Name(o_.control) + "'; goals are taken with ~control = goal";
  } else if (bridge_.started()) {
    why = "the run has started (t = " + std::to_string(bridge_.time()) +
          " s); SWAN's docking plan is made when the run starts and is not re-planned during it";
  } else if (!msg->header.frame_id.empty() && msg->header.frame_id != o_.world_frame) {
    why = "the goal is in frame '" + msg->header.frame_id + "'; goals must be in '" + o_.world_frame + "'";
  } else {
    const auto& p = msg->pose.position;
    const auto& q = msg->pose.orientation;
    why = bridge_.StartDock({p.x, p.y, p.z}, {q.w, q.x, q.y, q.z}, description);
  }
  if (why.empty()) {
    ROS_INFO("swan_ros: goal accepted: %s", description.c_str());
  } else {
    ROS_WARN("swan_ros: goal refused: %s", why.c_str());
  }
}

/// Before t = 0: waits for the client's command publisher and its subscription to odom/estimate
/// (vehicle), or for an accepted goal (goal). False when ~start_timeout ran out or ROS shut down.
bool SwanNode::WaitForStart() {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(o_.start_timeout);
  auto ready = [&] {
    switch (o_.control) {
      case Control::kGoal: return bridge_.started();
      case Control::kVehicle: return command_sub_.getNumPublishers() > 0 && estimate_pub_.getNumSubscribers() > 0;
      case Control::kScenario: return true;
    }
    return true;
  };
  while (!ready()) {
    if (!ros::ok() || ros::WallTime::now() > deadline) return false;
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
  }
  return true;
}

/// Lockstep: one command (accepted or refused) per published period, within ~timeout.
bool SwanNode::WaitForAnswer() {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(o_.timeout);
  while (answers_ <= steps_) {
    if (!ros::ok() || ros::WallTime::now() > deadline) return false;
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.002));
  }
  return true;
}

/// Not in lockstep: takes what has arrived, then waits until the wall clock catches up with
/// t / ~real_time_factor (no wait at 0).
void SwanNode::Pace() {
  ros::getGlobalCallbackQueue()->callAvailable();
  if (o_.real_time_factor <= 0.0) return;
  const ros::WallTime due = wall_start_ + ros::WallDuration(bridge_.time() / o_.real_time_factor);
  for (ros::WallTime now = ros::WallTime::now(); now < due && ros::ok(); now = ros::WallTime::now()) {
    ros::getGlobalCallbackQueue()->callAvailable(due - now);
  }
}

nav_msgs::Odometry SwanNode::Odometry(const ros::Time& stamp, const std::array<double, 3>& position,
                                      const std::array<double, 4>& attitude, const std::array<double, 3>& velocity,
                                      const std::array<double, 3>& rate) const {
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = o_.world_frame;
  odom.child_frame_id = o_.base_frame;
  Set(position, odom.pose.pose.position);
  Set(attitude, odom.pose.pose.orientation);
  Set(velocity, odom.twist.twist.linear);
  Set(rate, odom.twist.twist.angular);
  return odom;
}

void SwanNode::Publish() {
  const PeriodOutput p = bridge_.Output();
  const ros::Time stamp(p.t);

  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_pub_.publish(clock);
  Record("/clock", clock);

  // The IMU as the controller sees it: attitude and rates of the navigation solution.
  sensor_msgs::Imu imu;
  imu.header.stamp = stamp;
  imu.header.frame_id = o_.base_frame;
  Set(p.estimate_attitude, imu.orientation);
  Set(p.estimate_rate, imu.angular_velocity);
  for (int i = 0; i < 3; ++i) imu.orientation_covariance[static_cast<size_t>(4 * i)] = p.sigma_rpy[i] * p.sigma_rpy[i];
  imu.linear_acceleration_covariance[0] = -1.0;  // sensor_msgs/Imu: -1 = no acceleration given
  imu_pub_.publish(imu);
  Record(imu_pub_.getTopic(), imu);

  const nav_msgs::Odometry truth = Odometry(stamp, p.truth_position, p.truth_attitude, p.truth_velocity, p.truth_rate);
  truth_pub_.publish(truth);
  Record(truth_pub_.getTopic(), truth);

  // The three drives: joint angle θ_i, its rate, and the armature current as effort [A].
  sensor_msgs::JointState joints;
  joints.header.stamp = stamp;
  joints.name = {"drive1", "drive2", "drive3"};
  joints.position.assign(p.joint_angle.begin(), p.joint_angle.end());
  joints.velocity.assign(p.joint_rate.begin(), p.joint_rate.end());
  joints.effort.assign(p.motor_current.begin(), p.motor_current.end());
  joint_pub_.publish(joints);
  Record(joint_pub_.getTopic(), joints);

  geometry_msgs::WrenchStamped wrench;
  wrench.header.stamp = stamp;
  wrench.header.frame_id = o_.base_frame;
  Set(p.thrust_force, wrench.wrench.force);
  Set(p.thrust_moment, wrench.wrench.torque);
  wrench_pub_.publish(wrench);
  Record(wrench_pub_.getTopic(), wrench);

  // Last, the estimate: in lockstep the client answers once per odom/estimate message.
  nav_msgs::Odometry odom =
      Odometry(stamp, p.estimate_position, p.estimate_attitude, p.estimate_velocity, p.estimate_rate);
  for (size_t i = 0; i < 3; ++i) {
    odom.pose.covariance[7 * i] = p.sigma_position[i] * p.sigma_position[i];
    odom.pose.covariance[7 * (i + 3)] = p.sigma_rpy[i] * p.sigma_rpy[i];
    odom.twist.covariance[7 * i] = p.sigma_velocity[i] * p.sigma_velocity[i];
  }
  estimate_pub_.publish(odom);
  Record(estimate_pub_.getTopic(), odom);
}

int SwanNode::End(const std::string& end_reason) {
  ended_ = true;
  RosReport report;
  report.end_reason = end_reason;
  report.control = Name(o_.control);
  report.lockstep = lockstep();
  report.periods = steps_;
  report.commands_accepted = accepted_;
  report.commands_rejected = rejected_;
  report.last_rejection = last_rejection_;
  bool run_ok = false;
  std::string status;
  const std::string summary = bridge_.End(report, run_ok, status);
  if (bag_) bag_->close();
  char line[512];
  std::snprintf(line, sizeof line,
                "run ended (%s): status %s at t = %.3f s after %ld periods; %ld commands accepted, %ld refused%s%s",
                end_reason.c_str(), status.c_str(), bridge_.time(), steps_, accepted_, rejected_,
                o_.out.empty() ? "" : "; outputs in ", o_.out.c_str());
  const int exit_code = end_reason == "finished" && run_ok ? 0 : 1;
  if (!ros::ok()) {
    std::fprintf(stderr, "swan_ros: %s\n", line);  // rosconsole is silent once ROS has shut down
    return exit_code;
  }
  ROS_INFO("swan_ros: %s", line);
  {
    std_msgs::String msg;
    msg.data = summary;
    summary_pub_.publish(msg);
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(o_.linger);
    for (ros::WallTime now = ros::WallTime::now(); now < until && ros::ok(); now = ros::WallTime::now()) {
      ros::getGlobalCallbackQueue()->callAvailable(until - now);
    }
  }
  return exit_code;
}

int SwanNode::Run() {
  if (!o_.bag.empty()) {
    bag_.emplace();
    bag_->open(o_.bag, rosbag::bagmode::Write);
  }
  clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>("imu", 10);
  truth_pub_ = nh_.advertise<nav_msgs::Odometry>("odom/truth", 10);
  estimate_pub_ = nh_.advertise<nav_msgs::Odometry>("odom/estimate", 10);
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  wrench_pub_ = nh_.advertise<geometry_msgs::WrenchStamped>("thrust", 10);
  summary_pub_ = nh_.advertise<std_msgs::String>("summary", 1, /*latch=*/true);
  // A queue long enough that no answer of a lockstep client is dropped.
  command_sub_ = nh_.subscribe("cmd_vehicle", 100, &SwanNode::OnCommand, this, ros::TransportHints().tcpNoDelay());
  goal_sub_ = nh_.subscribe("dock_goal", 10, &SwanNode::OnGoal, this);

  if (o_.control != Control::kGoal) bridge_.Start(o_.control == Control::kVehicle);
  ROS_INFO("swan_ros: scenario %s, control %s%s", o_.scenario.c_str(), Name(o_.control),
           lockstep() ? ", lockstep" : "");
  if (!WaitForStart()) return End(ros::ok() ? "start_timeout" : "shutdown");

  answers_ = 0;
  wall_start_ = ros::WallTime::now();
  Publish();  // t = 0
  while (!bridge_.done()) {
    if (lockstep()) {
      if (!WaitForAnswer()) return End(ros::ok() ? "command_timeout" : "shutdown");
    } else {
      Pace();
      if (!ros::ok()) return End("shutdown");
    }
    bridge_.Step();
    ++steps_;
    Publish();
  }
  return End("finished");
}

}  // namespace
}  // namespace swan::rosbridge

int main(int argc, char** argv) {
  // Log lines appear as they are written, also when stdout is a pipe or a file (launch, tests).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "swan_ros");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    swan::rosbridge::SwanNode node(nh, swan::rosbridge::ReadOptions(pnh));
    return node.Run();
  } catch (const swan::rosbridge::BadParameter& e) {
    ROS_FATAL("swan_ros: %s", e.what());
  } catch (const swan::rosbridge::BridgeInputError& e) {
    ROS_FATAL("swan_ros: %s", e.what());
  } catch (const rosbag::BagException& e) {
    ROS_FATAL("swan_ros: bag: %s", e.what());
  }
  return 2;
}
