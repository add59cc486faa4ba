#pragma once
/// The vehicle-level command array of the topic cmd_vehicle (docs/ros.md "Commands").
#include <span>
#include <string>

#include "swan/control/external_control.hpp"

namespace swan::rosbridge {

/// [δd*, δr*, n*] (rad, rad, rev/s) with SWAN's torque balance on the duct, or [δd*, δr*, n*, σ̇*]
/// with a fixed duct rate σ̇* [rad/s]. Returns "" and fills `out` when the layout is right, else the
/// reason (`out` untouched). Ranges and finiteness are Simulation::SetVehicleCommand's to check.
std::string DecodeVehicleCommand(std::span<const double> data, VehicleCommand& out);

}  // namespace swan::rosbridge
