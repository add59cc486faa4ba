// libFuzzer target: arbitrary bytes as `--set` overrides. Each line of the input is one
// override ("key.path=value" or anything else), applied on top of a small valid scenario and
// built like `swan run --set ...` does. As for the scenario fuzzer, swan::ConfigError is the only
// accepted refusal; any other exception, a crash, a sanitizer report, a hang or runaway memory is
// a finding. Seeds: one file per shipped override in tests/fuzz/override_seeds/.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  for (std::size_t start = 0; start <= bytes.size();) {
    const std::size_t end = std::min(bytes.find('\n', start), bytes.size());
    overrides.emplace_back(bytes.substr(start, end - start));
    start = end + 1;
  }
  try {
    const swan::ScenarioModel model =
        swan::LoadAndBuildScenarioText("name: fuzz\nmission:\n  type: open_loop\n", "fuzz", overrides);
    static_cast<void>(model);
  } catch (const swan::ConfigError&) {
    // Refused with a message: the expected outcome for bad input.
  }
  return 0;
}
