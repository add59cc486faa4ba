#pragma once
/// What runs on the vehicle's computer, apart from any plant: the navigation filter turning
/// sensor samples into the estimate, and a control law ticked at the vehicle and servo rates.
/// This is the embedding API (docs/embedding.md): a caller with its own plant (a real vehicle, a
/// hardware-in-the-loop rig, another simulator) feeds it sensor samples and gets actuator
/// commands. SWAN's simulator drives the vehicle side through this same class.
///
/// Usage, with SWAN's mission controller and its filter:
///   const std::unique_ptr<Controller> law = MakeMissionController(wrist, controller_params, mission);
///   OnboardController ob(*law,
///                        std::make_unique<NavigationFilter>(nav_params, sensor_spec, hull_model),
///                        ThrustGain(controller_params.vehicle_model));
///   ob.Start(first);                              // drives' sensors + launch guess, t = 0
///   every servo period:  ob.SetDriveSensors(drives);
///                        if a vehicle period starts: ob.TickVehicle(samples);
///                        ob.TickServo(command);   // three voltages and n*
///
/// Rates: the caller keeps the clock. The law is ticked on the times in the inputs (drives.t for
/// the servo loops, samples.t for the vehicle loops); SWAN's loops assume fixed periods.
#include <cmath>
#include <memory>

#include "swan/common/signals.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/nav/navigation_filter.hpp"

namespace swan {

/// ρ D⁴ K_T [N·s²]: the thrust per (rev/s)² the vehicle assumes for its propeller (math.md §4.1).
double ThrustGain(const VehicleModelParams& vm);

class OnboardController {
 public:
  /// `law`: the control law (SWAN's from MakeMissionController, or the caller's own Controller),
  /// kept by reference: it must outlive this object. `filter`: the navigation filter; null when
  /// the caller gives the navigation solution itself (SetNavigation), as the simulator does with
  /// the ideal sensor profile. `thrust_gain` is the filter's thrust model (ThrustGain).
  OnboardController(Controller& law, std::unique_ptr<NavigationFilter> filter, double thrust_gain);

  /// Starts at first.t: the drives' sensors of `first` and its navigation part, which with a
  /// filter is the filter's starting guess (position, velocity, attitude and their sigmas; the
  /// filter then runs on samples alone) and without one the navigation solution itself. Then
  /// starts the law on what it sees.
  void Start(const SensorData& first);

  /// The drives' own sensors (t, theta, theta_rate, motor_current, prop_speed) of `drives`; the
  /// rest of `drives` is ignored.
  void SetDriveSensors(const SensorData& drives);
  /// Without a filter: the caller's navigation solution (ignored with a filter).
  void SetNavigation(const NavigationState& nav);

  /// A vehicle period starts at samples.t: with a filter, fuses `samples` (what arrived since the
  /// last tick) with the thrust the vehicle believes it made over the last period (ThrustInput),
  /// then ticks the law's vehicle loops on the result. Without a filter `samples` is not used.
  const SensorData& TickVehicle(const NavSamples& samples);
  /// A servo tick at the time of the last drive sensors: the law's servo loops write `out`.
  void TickServo(ActuatorCommand& out);

  /// The filter's thrust input: T = gain · n|n| (measured n) along the thrust axis the law asks
  /// for (its δd*, δr* in the roll-free frame), turned into body axes by the estimated roll.
  NavInput ThrustInput() const;
  /// The thrust axis the law asks for, in the roll-free frame, as the law publishes it
  /// (ControlTelemetry::thrust_axis_ref).
  const Vec3& reference_axis_free() const { return law_->telemetry().thrust_axis_ref; }

  const SensorData& seen() const { return seen_; }  ///< what the law sees (drives + navigation)
  const Controller& law() const { return *law_; }
  Controller& law() { return *law_; }
  bool has_filter() const { return filter_ != nullptr; }
  const NavigationFilter* filter() const { return filter_.get(); }

 private:
  Controller* law_;  // never null
  std::unique_ptr<NavigationFilter> filter_;
  double thrust_gain_;
  SensorData seen_{};
};

}  // namespace swan
