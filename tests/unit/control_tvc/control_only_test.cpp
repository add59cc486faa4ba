// The embedded boundary: this executable links swan::control (and its public dependency
// swan::wrist) but NOT swan::plant, and runs one thrust-vector-control tick. If any control
// source used plant code, this target would fail to link.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "swan/control/thrust_vector_control.hpp"

namespace swan {
namespace {

TEST(ControlLibrary, RunsOneTvcTickWithoutThePlantLibrary) {
  const WristModel m = WristModel::Build(WristParams{});
  ThrustVectorControl tvc(m, TvcParams{});
  SensorData s;
  s.theta = m.theta_home();
  s.prop_speed = 10.0;
  tvc.Start(s);
  tvc.SetDemand({DegToRad(5.0), 0.0}, 10.0);
  tvc.UpdateVehicle(s, 0.01);
  ActuatorCommand cmd;
  s.t = 1e-3;
  tvc.TickServo(s, 1e-3, cmd);
  EXPECT_TRUE(cmd.motor_voltage.allFinite());
  EXPECT_GT(cmd.motor_voltage.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(cmd.prop_speed, 10.0);
}

TEST(ControlLibrary, NoControlSourceOrHeaderIncludesThePlant) {
  const std::filesystem::path root(SWAN_SOURCE_DIR);
  int files = 0;
  for (const auto& dir : {root / "src/control", root / "include/swan/control"}) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      std::ifstream f(e.path());
      std::stringstream ss;
      ss << f.rdbuf();
      ++files;
      EXPECT_EQ(ss.str().find("swan/plant"), std::string::npos) << e.path();
    }
  }
  EXPECT_GT(files, 6);
}

}  // namespace
}  // namespace swan
