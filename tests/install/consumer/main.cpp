// Uses the installed headers and libraries: wrist IK/FK round trip and a short scenario run.
#include <cmath>
#include <cstdio>

#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "swan/wrist/wrist.hpp"

int main() {
  const swan::WristModel w = swan::WristModel::Build(swan::WristParams{});
  const swan::IkResult ik = swan::SolveThrustIk(w, {0.1, -0.2}, 0.3, 0.0);
  const swan::FkResult fk = swan::SolveFk(w, ik.theta);
  if (std::abs(fk.deflection.delta_d - 0.1) > 1e-9 || std::abs(fk.deflection.delta_r + 0.2) > 1e-9) return 1;
  const swan::ScenarioParams p =
      swan::LoadScenarioText("mission: {type: open_loop}\nsimulation: {duration: 0.5}\n", "consumer", {});
  const swan::RunResult r = swan::RunScenario(swan::ScenarioModel::Build(p), nullptr);
  std::printf("consumer: %s after %.3f s\n", std::string(swan::ToString(r.status)).c_str(), r.sim_time);
  return r.status == swan::RunStatus::kTimeUp ? 0 : 1;
}
