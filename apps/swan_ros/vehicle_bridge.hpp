#pragma once
/// The SWAN side of the ROS node: one scenario, one swan::Simulation, its outputs directory, and
/// every value the node publishes already in ROS frames (ENU world, FLU base_link; ros_frames.hpp).
///
/// Why a bridge: Debian's ROS 1 message headers do not compile as C++20 (they name
/// std::allocator<void>::rebind, removed in C++20), and SWAN is C++20. So the node (swan_ros.cpp)
/// is compiled as C++17 and sees SWAN only through this header, which uses nothing but the
/// standard library; vehicle_bridge.cpp is C++20 and sees no ROS.
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace swan::rosbridge {

/// Bad input (the scenario file, its overrides, the output directory): what() says what and where.
class BridgeInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything the node publishes for one vehicle period. World quantities in ENU, body ones in
/// base_link FLU, quaternions (w, x, y, z) of base_link in ENU.
struct PeriodOutput {
  double t{0.0};                           ///< simulated time [s]
  std::array<double, 3> truth_position{};  ///< [m]
  std::array<double, 4> truth_attitude{};  ///< unit quaternion (w, x, y, z)
  std::array<double, 3> truth_velocity{};  ///< over ground, base_link [m/s]
  std::array<double, 3> truth_rate{};      ///< body rates, base_link [rad/s]
  std::array<double, 3> estimate_position{};
  std::array<double, 4> estimate_attitude{};
  std::array<double, 3> estimate_velocity{};
  std::array<double, 3> estimate_rate{};
  std::array<double, 3> sigma_position{};  ///< 1-sigma of the ENU coordinates [m]
  std::array<double, 3> sigma_velocity{};  ///< 1-sigma of the base_link components [m/s]
  std::array<double, 3> sigma_rpy{};       ///< 1-sigma about base_link x, y, z (roll, pitch, yaw) [rad]
  std::array<double, 3> joint_angle{};     ///< θ_1..θ_3, absolute multi-turn [rad]
  std::array<double, 3> joint_rate{};      ///< [rad/s]
  std::array<double, 3> motor_current{};   ///< armature currents [A]
  std::array<double, 3> thrust_force{};    ///< propeller thrust on the hull, base_link [N]
  std::array<double, 3> thrust_moment{};   ///< its moment about G, base_link [N·m]
};

/// What the node adds to summary.json (block "ros").
struct RosReport {
  std::string end_reason;  ///< finished, command_timeout, start_timeout, shutdown
  std::string control;     ///< vehicle, scenario, goal
  bool lockstep{false};
  long periods{0};
  long commands_accepted{0};
  long commands_rejected{0};
  std::string last_rejection;
};

class VehicleBridge {
 public:
  /// Loads and checks the scenario (throws BridgeInputError with every violation) and, when
  /// `out_dir` is not empty, prepares that output directory (telemetry.csv, summary.json and
  /// scenario.resolved.yaml appear there at End, atomically, as `swan run` writes them).
  VehicleBridge(const std::string& scenario_file, const std::vector<std::string>& overrides,
                const std::string& out_dir);
  ~VehicleBridge();
  VehicleBridge(const VehicleBridge&) = delete;
  VehicleBridge& operator=(const VehicleBridge&) = delete;

  /// Starts the run at t = 0 with the caller's vehicle-level commands (true) or the scenario's
  /// own controller (false). Does nothing when a run has started.
  void Start(bool vehicle_level);
  /// Starts a run of SWAN's docking controller to a pose given in ENU (position [m], attitude
  /// quaternion (w, x, y, z) of base_link; its heading is the final heading φ0). Returns "" and
  /// fills `description` when the scenario can fly it, else the reason (nothing started).
  std::string StartDock(const std::array<double, 3>& position_enu, const std::array<double, 4>& attitude_wxyz,
                        std::string& description);
  bool started() const;

  /// A vehicle-level command [δd*, δr*, n*] or [δd*, δr*, n*, σ̇*] (rad, rev/s, rad/s): "" when
  /// accepted (in force from the next period), else the reason (the last good command stays).
  std::string SetCommand(const std::vector<double>& data);

  void Step();  ///< one vehicle period
  bool done() const;
  double time() const;
  PeriodOutput Output() const;

  /// Ends the run where it is (a run is started with the scenario's controller if none was, so
  /// the outputs say "nothing flew"), writes the outputs, and returns summary.json's text with the
  /// "ros" block. `success` is the run's own success (mission, criteria) and `status` its status.
  std::string End(const RosReport& report, bool& success, std::string& status);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swan::rosbridge
