#include "swan/analysis/attitude_margins.hpp"

#include <algorithm>

#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/servo_loop.hpp"
#include "swan/analysis/trim.hpp"
#include "swan/analysis/vehicle_linear.hpp"
#include "swan/common/format.hpp"

namespace swan {

double AttitudeScheduleFactor(const AttitudeParams& a, double thrust) {
  if (!(a.schedule_thrust > 0.0) || !(thrust > 0.0)) return 1.0;
  return std::min(a.schedule_max, std::max(1.0, a.schedule_thrust / thrust));
}

AttitudeReports AttitudeLoopReports(const ScenarioModel& model, const std::vector<double>& speeds, ServoModel wrist) {
  AttitudeReports out;
  const bool servo_loop = wrist == ServoModel::kLinearisedLoop;
  const StateSpace servo = servo_loop ? ScenarioServoClosedLoop(model) : StateSpace{};
  const std::string wrist_text = servo_loop ? std::string("the drive servo's linearised closed loop as the wrist")
                                            : Printf("%.3g s first-order servo lag", kAttitudeServoLag);
  const AttitudeParams& attitude = model.params.controller.attitude;
  const double period = model.params.simulation.numerics.dt * static_cast<double>(model.vehicle_every);
  for (const LevelPoint& point : LevelPoints(model.plant, speeds, out.refused)) {
    const double speed = point.speed;
    const TrimResult& trim = point.trim;
    const LinearModel& vehicle = point.vehicle;
    const double k = AttitudeScheduleFactor(attitude, trim.thrust);
    for (const AttitudeAxis axis : {AttitudeAxis::kHeading, AttitudeAxis::kPitch}) {
      const bool heading = axis == AttitudeAxis::kHeading;
      AttitudeBlockParams gains = heading ? attitude.heading : attitude.pitch;
      gains.k_y *= k;
      for (const bool delay : {false, true}) {
        LoopReport r;
        r.name =
            Printf("%s_U%s%s", heading ? "heading" : "pitch", FormatShortest(speed).c_str(), delay ? "_delay1" : "");
        r.broken_at = heading ? "heading block output, rudder-plane deflection command delta_r*"
                              : "pitch block output, vertical-plane deflection command delta_d*";
        r.construction = Printf(
            "level trim at %.6g m/s (thrust %.4g N, schedule factor %.4g), hull linearised by central differences, "
            "%s, ZOH at the vehicle rate",
            speed, trim.thrust, k, wrist_text.c_str());
        r.sample_time_s = period;
        r.delay_samples = delay ? 1 : 0;
        const LoopTiming timing{.sample_time = period,
                                .servo_model = wrist,
                                .servo_lag = kAttitudeServoLag,
                                .servo_loop = servo,
                                .one_sample_delay = delay,
                                .delay = 0.0};
        r.loop = AttitudeOpenLoop(vehicle, axis, gains, timing);
        r.margins = ComputeMargins(r.loop);
        out.loops.push_back(r);
      }
    }
  }
  return out;
}

}  // namespace swan
