// The list of every analysed loop of a scenario (margins.json).
#include "swan/analysis/all_loops.hpp"

#include "swan/analysis/attitude_margins.hpp"
#include "swan/analysis/servo_loop.hpp"

namespace swan {

LoopReports AllLoopReports(const ScenarioModel& model, const std::vector<double>& speeds) {
  LoopReports out;
  out.loops = ServoLoopReports(model);
  AttitudeReports attitude = AttitudeLoopReports(model, speeds);
  out.loops.insert(out.loops.end(), attitude.loops.begin(), attitude.loops.end());
  out.refused = std::move(attitude.refused);
  return out;
}

}  // namespace swan
