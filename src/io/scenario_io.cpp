// The public scenario entry points: the generic strict visitors instantiated for ScenarioParams.
#include "swan/io/scenario_io.hpp"

#include "io/yaml_load_internal.hpp"
#include "io/yaml_write_internal.hpp"
#include "swan/sim/scenario.hpp"

#include <map>
#include <string>
#include <utility>
#include <vector>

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

std::string ScenarioRangeReference() { return io_internal::MakeSharedRangeReference(); }

}  // namespace swan

namespace swan {
namespace {

/// Gives every violation without a line the line and column where its key was written, and the
/// value as written when the check gave none.
ConfigError WithPositions(const ConfigError& e, const io_internal::LoadReport& report) {
  std::vector<Violation> vs = e.violations();
  for (Violation& v : vs) {
    if (v.line > 0 || v.key.empty()) continue;
    if (auto it = report.positions.find(v.key); it != report.positions.end()) {
      v.line = it->second.first;
      v.column = it->second.second;
      if (auto text = report.texts.find(v.key); v.value.empty() && text != report.texts.end()) v.value = text->second;
    } else {
      v.allowed += " (the key is not in the file: the value is its default or a --set override)";
    }
  }
  return ConfigError(e.file(), std::move(vs));
}

}  // namespace

ConfigError AnnotateLines(const ConfigError& e, const std::string& yaml_text) {
  io_internal::LoadReport report;
  try {
    io_internal::LoadYamlText<ScenarioParams>(yaml_text, e.file(), {}, &report);
  } catch (const ConfigError&) {
    return e;  // the text itself is invalid: its own errors say more
  }
  return WithPositions(e, report);
}

ScenarioModel LoadAndBuildScenarioText(const std::string& text, const std::string& name,
                                       const std::vector<std::string>& overrides) {
  io_internal::LoadReport report;
  const ScenarioParams p = io_internal::LoadYamlText<ScenarioParams>(text, name, overrides, &report);
  try {
    return ScenarioModel::Build(p, name);
  } catch (const ConfigError& e) {
    throw WithPositions(e, report);
  }
}

std::string ReadScenarioFile(const std::string& path) { return io_internal::ReadTextFile(path); }

ScenarioModel LoadAndBuildScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return LoadAndBuildScenarioText(io_internal::ReadTextFile(path), path, overrides);
}

}  // namespace swan
