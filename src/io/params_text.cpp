#include "io/params_text_internal.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/common/error.hpp"

namespace swan::io_internal {

std::string FormatAngleDegrees(double rad) {
  const double deg = RadToDeg(rad);
  if (!std::isfinite(deg)) return FormatShortest(deg);
  // Walk a few ulps either side of RadToDeg(rad) and keep the shortest text whose conversion
  // back to radians reproduces rad exactly (the writer's round-trip promise).
  constexpr int kSearchUlps = 8;
  std::string best;
  auto consider = [&](double d) {
    if (DegToRad(d) != rad) return;
    std::string text = FormatShortest(d);
    if (best.empty() || text.size() < best.size()) best = std::move(text);
  };
  consider(deg);
  double lo = deg, hi = deg;
  for (int k = 1; k <= kSearchUlps; ++k) {
    lo = std::nextafter(lo, -HUGE_VAL);
    hi = std::nextafter(hi, HUGE_VAL);
    consider(lo);
    consider(hi);
  }
  return best.empty() ? FormatShortest(deg) : best;
}

std::string DescribeBounds(const Bounds& b, std::string_view unit) {
  const bool has_min = std::isfinite(b.min);
  const bool has_max = std::isfinite(b.max);
  std::string out;
  if (has_min && has_max) {
    out = "in ";
    out += b.min_open ? '(' : '[';
    out += FormatShortest(b.min) + ", " + FormatShortest(b.max);
    out += b.max_open ? ')' : ']';
  } else if (has_min) {
    out = (b.min_open ? "> " : ">= ") + FormatShortest(b.min);
  } else if (has_max) {
    out = (b.max_open ? "< " : "<= ") + FormatShortest(b.max);
  } else {
    return {};
  }
  if (!unit.empty()) {
    out += ' ';
    out += unit;
  }
  return out;
}

std::string JoinKey(std::string_view prefix, std::string_view name) {
  std::string out;
  out.reserve(prefix.size() + 1 + name.size());
  if (!prefix.empty()) {
    out += prefix;
    out += '.';
  }
  out += name;
  return out;
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  // Three rolling rows: d[i-2], d[i-1], d[i].
  std::vector<std::size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
  for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        cur[j] = std::min(cur[j], prev2[j - 2] + 1);
      }
    }
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[m];
}

std::string QuoteYamlString(std::string_view s) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (u < 0x20 || u == 0x7F) {
          out += "\\x";
          out += kHex[u >> 4];
          out += kHex[u & 0xF];
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

std::string EscapeMarkdownCell(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace swan::io_internal
