#pragma once
/// Scheduled open-loop controller: a propeller-speed (or thrust) schedule and a thrust-direction
/// schedule (constant or a sine of the thrust axis) followed through ThrustVectorControl. No
/// vehicle feedback except the torque-balance roll loop. It is the controller of the paper's
/// Fig. 4 (thrust-axis tracking) and of the wobble (torque balance) experiments.
#include "swan/control/controller.hpp"
#include "swan/control/thrust_vector_control.hpp"
#include "swan/control/tvc_params.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// n*(T*) = sgn(T*) sqrt(|T*| / (ρ D⁴ K_T)) [rev/s] with the controller's estimates (math.md §4.1).
double CalcPropSpeedForThrust(const ControllerModelParams& m, double thrust);
/// T̂ = ρ D⁴ K_T n|n| [N] with the controller's estimates.
double CalcThrustEstimate(const ControllerModelParams& m, double prop_speed);

/// Propeller speed set-point of the schedule at time t [rev/s].
double ScheduledPropSpeed(const OpenLoopParams& p, const ControllerModelParams& m, double t);
/// Thrust-direction request of the schedule at time t (roll-free frame) [rad]. The sine moves
/// the thrust axis in tilt-azimuth tangent coordinates: ε (cos a, sin a) = offset + A sin(2πf(t−t0)) (cos a_p, sin
/// a_p).
Deflection ScheduledDeflection(const OpenLoopParams& p, double t);

class OpenLoopController final : public Controller {
 public:
  OpenLoopController(const WristModel& wrist, const TvcParams& tvc, const OpenLoopParams& p);

  void Start(const SensorData& s) override;
  void TickVehicle(const SensorData& s) override;
  void TickServo(const SensorData& s, ActuatorCommand& out) override;
  const ControlTelemetry& telemetry() const override { return telemetry_; }

  const ThrustVectorControl& tvc() const { return tvc_; }
  const OpenLoopParams& params() const { return p_; }

 private:
  void UpdateDemand(double t);

  OpenLoopParams p_;
  ThrustVectorControl tvc_;
  ControlTelemetry telemetry_{};
  double t_vehicle_{0.0};
  double t_servo_{0.0};
};

}  // namespace swan
