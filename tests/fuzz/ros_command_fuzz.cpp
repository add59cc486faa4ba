// libFuzzer target: the ROS node's command parsing, without ROS. The node hands every
// Float64MultiArray on cmd_vehicle to VehicleBridge::SetCommand and every PoseStamped goal to
// VehicleBridge::StartDock (apps/swan_ros/vehicle_bridge.hpp); this target drives both with
// arbitrary numbers. The input is read as a program: its first byte picks a dock goal or a
// vehicle-level run, then each following group is one command array of 0..7 numbers, each number
// either one of a table of hostile values (nan, inf, 1e308, 5e-324, the limits, ...) or 8 raw bytes
// of a double. After every command the bridge steps one period. Accepted outcomes: a goal or a
// command refused with a reason (a non-empty string), or accepted. A finding is any exception,
// crash or sanitizer report, an output of a period (PeriodOutput) that is not finite, or a
// summary.json with null, NaN or Infinity in it.
#include <unistd.h>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vehicle_bridge.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHostile[] = {0.0,
                               -0.0,
                               1.0,
                               -1.0,
                               0.3,
                               -0.3,
                               0.5,
                               1.5707963267948966,
                               3.2,
                               10.0,
                               25.0,
                               -25.0,
                               40.0,
                               100.0,
                               1e3,
                               1e5,
                               -1e5,
                               1e6,
                               1e9,
                               1e30,
                               1e300,
                               1e308,
                               -1e308,
                               5e-324,
                               kInf,
                               -kInf,
                               std::numeric_limits<double>::quiet_NaN(),
                               2.2250738585072014e-308};

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool empty() const { return p_ == end_; }
  std::uint8_t Byte() { return p_ < end_ ? *p_++ : 0; }
  double Number() {
    const std::uint8_t sel = Byte();
    if (sel < 224 || end_ - p_ < 8) return kHostile[sel % std::size(kHostile)];
    double x;
    std::memcpy(&x, p_, sizeof x);
    p_ += sizeof x;
    return x;
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

/// The scenario the node would load: a short open-loop preset, written once to a scratch file.
const std::string& ScenarioFile() {
  static const std::string path = [] {
    std::string p = "/tmp/swan_ros_command_fuzz_" + std::to_string(::getpid()) + ".yaml";
    if (std::FILE* f = std::fopen(p.c_str(), "w")) {
      std::fputs("name: ros_fuzz\nsimulation:\n  duration: 2\n", f);
      std::fclose(f);
    }
    return p;
  }();
  return path;
}

void RequireFinite(const swan::rosbridge::PeriodOutput& o) {
  const auto check = [](const auto& values) {
    for (double v : values) {
      if (!std::isfinite(v)) std::abort();  // a finding: a published value is not finite
    }
  };
  if (!std::isfinite(o.t)) std::abort();
  check(o.truth_position), check(o.truth_attitude), check(o.truth_velocity), check(o.truth_rate);
  check(o.estimate_position), check(o.estimate_attitude), check(o.estimate_velocity), check(o.estimate_rate);
  check(o.sigma_position), check(o.sigma_velocity), check(o.sigma_rpy), check(o.joint_angle);
  check(o.joint_rate), check(o.motor_current), check(o.thrust_force), check(o.thrust_moment);
}

bool HasNull(const nlohmann::json& j) {
  if (j.is_null()) return true;
  if (j.is_structured()) {
    for (const auto& v : j) {
      if (HasNull(v)) return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  swan::rosbridge::VehicleBridge bridge(ScenarioFile(), {}, "");
  const std::uint8_t mode = in.Byte();
  if ((mode & 1) != 0) {
    std::array<double, 3> p{};
    std::array<double, 4> q{};
    for (double& x : p) x = in.Number();
    for (double& x : q) x = in.Number();
    std::string description;
    const std::string why = bridge.StartDock(p, q, description);
    if (why.empty() == description.empty()) std::abort();  // exactly one of the two is set
  }
  bridge.Start((mode & 2) == 0);  // vehicle level unless bit 1; does nothing after a dock start
  swan::rosbridge::RosReport report;
  for (int k = 0; k < 24 && !in.empty() && !bridge.done(); ++k) {
    std::vector<double> command(in.Byte() % 8);
    for (double& x : command) x = in.Number();
    const std::string why = bridge.SetCommand(command);
    ++(why.empty() ? report.commands_accepted : report.commands_rejected);
    bridge.Step();
    RequireFinite(bridge.Output());
  }
  bool success = false;
  std::string status;
  // NaN or Infinity make the text invalid JSON (parse throws: a finding); null is looked for.
  if (HasNull(nlohmann::json::parse(bridge.End(report, success, status)))) std::abort();
  return 0;
}
