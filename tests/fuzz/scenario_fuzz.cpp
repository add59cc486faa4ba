// libFuzzer target: arbitrary bytes as a scenario file, loaded and built like `swan validate`.
// The only accepted way to refuse an input is swan::ConfigError; any other exception escaping,
// a crash, a sanitizer report, a hang (-timeout) or runaway memory (-rss_limit_mb) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "swan/common/error.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const swan::ScenarioModel model = swan::LoadAndBuildScenarioText(text, "fuzz", {});
    static_cast<void>(model);
  } catch (const swan::ConfigError&) {
    // Refused with a message: the expected outcome for bad input.
  }
  return 0;
}
