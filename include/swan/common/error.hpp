#pragma once
/// Error types. Bad user input is a ConfigError listing every violation at once; broken internal
/// invariants abort through SWAN_DEMAND (always on, also in release builds).
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "swan/common/format.hpp"

namespace swan {

/// One violated constraint of a scenario or command line.
struct Violation {
  std::string key;      ///< dotted key path, e.g. "vehicle.mass"
  std::string value;    ///< the offending value as written ("" if the key is missing)
  std::string allowed;  ///< what is allowed, e.g. "> 0 kg"
  int line{0};          ///< 1-based line in the file, 0 when unknown
  int column{0};        ///< 1-based column, 0 when unknown
};

/// Thrown for invalid user input. what() is the full human-readable report (one line per
/// violation, formatted as "FILE:LINE:COL: KEY = VALUE: ALLOWED").
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::vector<Violation> violations);
  const std::string& file() const { return file_; }
  const std::vector<Violation>& violations() const { return violations_; }

 private:
  std::string file_;
  std::vector<Violation> violations_;
};

/// Formats one violation the way ConfigError::what() does.
std::string FormatViolation(const std::string& file, const Violation& v);

[[noreturn]] inline void DemandFailed(const char* cond, const char* file, int line) {
  std::fprintf(stderr, "swan: internal invariant violated: %s (%s:%d)\n", cond, file, line);
  std::abort();
}

}  // namespace swan

#define SWAN_DEMAND(cond) ((cond) ? static_cast<void>(0) : ::swan::DemandFailed(#cond, __FILE__, __LINE__))
