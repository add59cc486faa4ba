#include "swan/io/presets.hpp"

namespace swan {

const Preset* FindPreset(std::string_view name) {
  for (const Preset& p : PaperPresets()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

}  // namespace swan
