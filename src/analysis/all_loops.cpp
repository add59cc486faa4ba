// The list of every analysed loop of a scenario (margins.json).
#include "swan/analysis/all_loops.hpp"

#include "swan/analysis/attitude_margins.hpp"
#include "swan/analysis/servo_loop.hpp"
#include "swan/analysis/speed_roll_loops.hpp"

namespace swan {

LoopReports AllLoopReports(const ScenarioModel& model, const std::vector<double>& speeds, ServoModel wrist) {
  LoopReports out;
  out.loops = ServoLoopReports(model);
  AttitudeReports attitude = AttitudeLoopReports(model, speeds, wrist);
  out.loops.insert(out.loops.end(), attitude.loops.begin(), attitude.loops.end());
  out.refused = std::move(attitude.refused);
  // The same trims as the attitude loops: a speed they refused is not listed twice.
  const SpeedRollReports speed_roll = SpeedRollLoopReports(model, speeds);
  out.loops.insert(out.loops.end(), speed_roll.loops.begin(), speed_roll.loops.end());
  for (const std::string& why : speed_roll.refused)
    if (why.rfind("roll loop", 0) == 0) out.refused.push_back(why);
  return out;
}

}  // namespace swan
