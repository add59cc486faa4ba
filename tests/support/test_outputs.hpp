#pragma once
// Where tests leave what they wrote. Under CTest every test's TMPDIR is the suite's output
// directory (build/<preset>/swan-test-outputs, tests/CMakeLists.txt): scratch directories made
// there are kept, so that the last test, outputs_are_finite, can read every output the suite
// wrote. Run by hand (any other TMPDIR) a test removes its scratch as before.
#include <filesystem>

namespace swan::testing {

/// True under CTest's suite-wide output directory.
inline bool KeepTestOutputs() { return std::filesystem::temp_directory_path().filename() == "swan-test-outputs"; }

/// Removes `path` unless the outputs are kept for the whole-suite check.
inline void RemoveUnlessKept(const std::filesystem::path& path) {
  if (!KeepTestOutputs()) std::filesystem::remove_all(path);
}

}  // namespace swan::testing
