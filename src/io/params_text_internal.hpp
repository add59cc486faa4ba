#pragma once
/// Text helpers shared by the parameter visitors of swan::io (internal, never installed):
/// degrees text that round-trips, human descriptions of bounds, key paths, edit distance.
/// Nothing here depends on yaml-cpp.
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

#include "swan/common/format.hpp"
#include "swan/common/params.hpp"

namespace swan::io_internal {

/// Degrees text for an angle stored in radians, chosen so that DegToRad(parse(text)) == rad bit
/// for bit whenever such a decimal exists near RadToDeg(rad) (the shortest one is preferred);
/// otherwise the shortest text of RadToDeg(rad).
std::string FormatAngleDegrees(double rad);

/// "> 0 kg", ">= 0 s", "<= 5", "in [0, 45] deg", "in (0, 90) deg"; "" when unbounded.
std::string DescribeBounds(const Bounds& b, std::string_view unit);

/// Concatenation of the parts (also sidesteps a GCC 12 -Wrestrict false positive on
/// `"literal" + std::string&&`).
inline std::string Cat(std::initializer_list<std::string_view> parts) {
  std::size_t n = 0;
  for (auto p : parts) n += p.size();
  std::string out;
  out.reserve(n);
  for (auto p : parts) out += p;
  return out;
}

/// "prefix.name", or "name" when prefix is empty.
std::string JoinKey(std::string_view prefix, std::string_view name);

/// Optimal-string-alignment edit distance (insert, delete, substitute, swap adjacent = 1 each).
std::size_t EditDistance(std::string_view a, std::string_view b);

/// A YAML double-quoted scalar holding s (escapes \, ", control characters).
std::string QuoteYamlString(std::string_view s);

/// Escapes '|' and newlines so s fits in one Markdown table cell.
std::string EscapeMarkdownCell(std::string_view s);

}  // namespace swan::io_internal
