#include "swan/control/onboard.hpp"

#include <cmath>
#include <utility>

#include "swan/wrist/thrust.hpp"

namespace swan {

double ThrustGain(const VehicleModelParams& vm) {
  return vm.water_density * std::pow(vm.prop_diameter, 4) * vm.prop_kt;
}

OnboardController::OnboardController(Controller& law, std::unique_ptr<NavigationFilter> filter, double thrust_gain)
    : law_(&law), filter_(std::move(filter)), thrust_gain_(thrust_gain) {}

void OnboardController::Start(const SensorData& first) {
  seen_ = first;
  if (filter_) {
    filter_->Reset(first, first.t);
    static_cast<NavigationState&>(seen_) = filter_->state();
  }
  law_->Start(seen_);
}

void OnboardController::SetDriveSensors(const SensorData& drives) {
  seen_.t = drives.t;
  seen_.theta = drives.theta;
  seen_.theta_rate = drives.theta_rate;
  seen_.motor_current = drives.motor_current;
  seen_.prop_speed = drives.prop_speed;
}

void OnboardController::SetNavigation(const NavigationState& nav) {
  if (!filter_) static_cast<NavigationState&>(seen_) = nav;
}

NavInput OnboardController::ThrustInput() const {
  NavInput in;
  in.thrust_force_b = thrust_gain_ * seen_.prop_speed * std::abs(seen_.prop_speed) *
                      RollFreeAxisToBody(reference_axis_free(), std::cos(seen_.roll), std::sin(seen_.roll));
  return in;
}

const SensorData& OnboardController::TickVehicle(const NavSamples& samples) {
  if (filter_) static_cast<NavigationState&>(seen_) = filter_->Update(samples, ThrustInput());
  law_->TickVehicle(seen_);
  return seen_;
}

void OnboardController::TickServo(ActuatorCommand& out) { law_->TickServo(seen_, out); }

}  // namespace swan
