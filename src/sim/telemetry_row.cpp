// The telemetry row of one sample of the closed loop (docs/telemetry.md has the columns).
#include <array>
#include <cstddef>

#include "sim/loop_internal.hpp"
#include "swan/common/angles.hpp"

namespace swan::sim_internal {

void FillRow(const PlantModel& pm, double t, const PlantState& s, const PlantScratch& w, const PlantOutputs& out,
             const SensorData& meas, const NavigationState& nav, const ControlTelemetry& c, const ActuatorCommand& cmd,
             double axis_error, TelemetryRow& row) {
  auto set = [&row](Col col, double x) { row[static_cast<std::size_t>(col)] = x; };
  set(Col::kT, t);
  set(Col::kX, s.p_0G.x());
  set(Col::kY, s.p_0G.y());
  set(Col::kZ, s.p_0G.z());
  set(Col::kU, s.v_b.x());
  set(Col::kV, s.v_b.y());
  set(Col::kW, s.v_b.z());
  set(Col::kP, s.w_b.x());
  set(Col::kQ, s.w_b.y());
  set(Col::kR, s.w_b.z());
  set(Col::kHeading, meas.heading);
  set(Col::kPitch, meas.pitch);
  set(Col::kRoll, meas.roll);
  set(Col::kThrust, out.thrust);
  set(Col::kPropSpeed, s.prop_speed);
  const Deflection live = ThrustDeflection(w);
  set(Col::kDeltaD, live.delta_d);
  set(Col::kDeltaR, live.delta_r);
  set(Col::kDeltaDRef, c.delta_d_ref);
  set(Col::kDeltaRRef, c.delta_r_ref);
  set(Col::kDuctAngle, DuctAngle(pm, s, w));
  set(Col::kTheta1, s.theta.x());
  set(Col::kTheta2, s.theta.y());
  set(Col::kTheta3, s.theta.z());
  set(Col::kTheta1Ref, c.theta_ref.x());
  set(Col::kTheta2Ref, c.theta_ref.y());
  set(Col::kTheta3Ref, c.theta_ref.z());
  set(Col::kHeadingRef, c.heading_ref);
  set(Col::kPitchRef, c.pitch_ref);
  set(Col::kSpeedRef, c.speed_ref);
  set(Col::kThrustRef, c.thrust_ref);
  set(Col::kPropSpeedRef, cmd.prop_speed);
  set(Col::kDuctRate, out.duct_rate);
  set(Col::kDuctAngleRef, c.duct_angle_ref);
  set(Col::kDuctRateRef, c.duct_rate_ref);
  set(Col::kPropTorque, out.prop_torque);
  set(Col::kDuctTorque, out.duct_torque);
  set(Col::kVolt1, out.motor_voltage.x());
  set(Col::kVolt2, out.motor_voltage.y());
  set(Col::kVolt3, out.motor_voltage.z());
  set(Col::kCurrent1, s.motor[0].current);
  set(Col::kCurrent2, s.motor[1].current);
  set(Col::kCurrent3, s.motor[2].current);
  set(Col::kAxisError, axis_error);
  set(Col::kCrossTrack, c.cross_track);
  set(Col::kLeg, c.leg);
  set(Col::kSpeed, s.v_b.norm());
  set(Col::kCurrentX, out.current_0.x());
  set(Col::kCurrentY, out.current_0.y());
  set(Col::kCurrentZ, out.current_0.z());
  // The estimate and its error, estimate − truth (angles wrapped into (−π, π]).
  const std::array<double, 12> est{nav.p_0G.x(), nav.p_0G.y(),      nav.p_0G.z(),      nav.v_b.x(),
                                   nav.v_b.y(),  nav.v_b.z(),       nav.heading,       nav.pitch,
                                   nav.roll,     nav.current_0.x(), nav.current_0.y(), nav.current_0.z()};
  const std::array<double, 12> truth{s.p_0G.x(), s.p_0G.y(),        s.p_0G.z(),        s.v_b.x(),
                                     s.v_b.y(),  s.v_b.z(),         meas.heading,      meas.pitch,
                                     meas.roll,  out.current_0.x(), out.current_0.y(), out.current_0.z()};
  const auto est0 = static_cast<std::size_t>(Col::kXEst), err0 = static_cast<std::size_t>(Col::kXErr);
  for (std::size_t i = 0; i < est.size(); ++i) {
    row[est0 + i] = est[i];
    const double e = est[i] - truth[i];
    row[err0 + i] = i >= 6 && i < 9 ? WrapPi(e) : e;
  }
  set(Col::kNavHealth, static_cast<double>(nav.health));
  set(Col::kFaultDrive, c.fault_drive);
  set(Col::kFaultClass, c.fault_class);
}

}  // namespace swan::sim_internal
