#include "swan/common/error.hpp"

#include <utility>

namespace swan {
namespace {

std::string JoinReport(const std::string& file, const std::vector<Violation>& vs) {
  std::string out;
  for (std::size_t k = 0; k < vs.size(); ++k) {
    if (k > 0) out += '\n';
    out += FormatViolation(file, vs[k]);
  }
  return out;
}

}  // namespace

std::string FormatViolation(const std::string& file, const Violation& v) {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (v.line > 0) {
    out += ':' + std::to_string(v.line);
    if (v.column > 0) out += ':' + std::to_string(v.column);
  }
  out += ": ";
  if (!v.key.empty()) {
    out += v.key;
  } else if (!v.value.empty()) {
    out += "(top level)";
  }
  if (!v.value.empty()) out += " = " + v.value;
  if (!v.allowed.empty()) {
    if (!v.key.empty() || !v.value.empty()) out += ": ";
    out += v.allowed;
  }
  return out;
}

ConfigError::ConfigError(std::string file, std::vector<Violation> violations)
    : std::runtime_error(JoinReport(file, violations)), file_(std::move(file)), violations_(std::move(violations)) {}

}  // namespace swan
