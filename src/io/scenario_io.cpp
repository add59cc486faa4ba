// The public scenario entry points: the generic strict visitors instantiated for ScenarioParams.
#include "swan/io/scenario_io.hpp"

#include "io/yaml_load_internal.hpp"
#include "io/yaml_write_internal.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {

ScenarioParams LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  return io_internal::LoadYamlFile<ScenarioParams>(path, overrides);
}

ScenarioParams LoadScenarioText(const std::string& text, const std::string& name_for_messages,
                                const std::vector<std::string>& overrides) {
  return io_internal::LoadYamlText<ScenarioParams>(text, name_for_messages, overrides);
}

std::string WriteResolvedYaml(const ScenarioParams& p) {
  return io_internal::WriteYaml(p, "scenario.resolved.yaml: every key of the scenario with the value used");
}

std::string ScenarioKeyReference() { return io_internal::MakeKeyReference(ScenarioParams{}); }

}  // namespace swan
