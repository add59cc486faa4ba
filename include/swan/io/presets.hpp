#pragma once
/// The paper's experiments as built-in presets: the text of scenarios/paper/*.yaml compiled into
/// the library, so `swan reproduce` needs no file.
#include <span>
#include <string_view>

namespace swan {

struct Preset {
  std::string_view name;  ///< file name without .yaml, e.g. "fig4_sine_comp"
  std::string_view yaml;  ///< the scenario text
};

/// Every preset, sorted by name.
std::span<const Preset> PaperPresets();

/// The preset of that name, or nullptr.
const Preset* FindPreset(std::string_view name);

}  // namespace swan
