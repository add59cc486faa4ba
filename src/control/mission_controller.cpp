#include "swan/control/control_params.hpp"
#include "swan/control/open_loop.hpp"
#include "swan/control/vehicle_controller.hpp"

namespace swan {

std::unique_ptr<Controller> MakeMissionController(const WristModel& wrist, const ControlParams& c,
                                                  const MissionParams& mission) {
  if (mission.type == MissionType::kOpenLoop) {
    return std::make_unique<OpenLoopController>(wrist, c.tvc, c.open_loop);
  }
  return std::make_unique<VehicleController>(wrist, c.tvc, c.attitude, c.speed, c.guidance, mission, c.vehicle_model,
                                             c.fault_detection);
}

}  // namespace swan
