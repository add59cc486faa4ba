#pragma once
/// YAML block `controller`: everything that runs on the vehicle, and the factory of SWAN's
/// mission controller from it. The controller's estimates of the vehicle (`model`,
/// `vehicle_model`) are its own; it never reads the plant's parameters.
#include <memory>

#include "swan/control/attitude.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/drive_monitor.hpp"
#include "swan/control/guidance.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/control/mission_params.hpp"
#include "swan/control/speed.hpp"
#include "swan/control/tvc_params.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

struct ControlParams {
  TvcParams tvc{};
  OpenLoopParams open_loop{};
  AttitudeParams attitude{};
  SpeedParams speed{};
  GuidanceParams guidance{};
  VehicleModelParams vehicle_model{};
  DriveMonitorParams fault_detection{};

  template <class V>
  void Visit(V& v) {
    tvc.Visit(v);  // servo, model, allocation, duct
    v.Group("open_loop", open_loop);
    v.Group("attitude", attitude);
    v.Group("speed", speed);
    v.Group("guidance", guidance);
    v.Group("vehicle_model", vehicle_model);
    v.Group("fault_detection", fault_detection);
  }
};

/// SWAN's controller for `mission`: the open-loop schedule for an open_loop mission, else the
/// vehicle controller (guidance, attitude, speed, thrust-vector control).
std::unique_ptr<Controller> MakeMissionController(const WristModel& wrist, const ControlParams& c,
                                                  const MissionParams& mission);

}  // namespace swan
