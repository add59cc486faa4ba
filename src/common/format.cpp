#include "swan/common/format.hpp"

#include <array>
#include <charconv>
#include <cstdarg>
#include <cstdio>
#include <system_error>

#include "swan/common/error.hpp"

namespace swan {

namespace {

void VPrintfInto(std::string& out, const char* fmt, std::va_list args) {
  std::va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  SWAN_DEMAND(n >= 0);
  out.resize(static_cast<std::size_t>(n));
  std::vsnprintf(out.data(), out.size() + 1, fmt, again);  // C++17: data() has room for the '\0'
  va_end(again);
}

}  // namespace

std::string Printf(const char* fmt, ...) {
  std::string out;
  std::va_list args;
  va_start(args, fmt);
  VPrintfInto(out, fmt, args);
  va_end(args);
  return out;
}

void PrintfInto(std::string& out, const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  VPrintfInto(out, fmt, args);
  va_end(args);
}

std::string FormatNumber(double x, int significant) { return Printf("%.*g", significant, x); }

char* FormatShortestTo(char* first, double x) {
  const auto res = std::to_chars(first, first + kMaxShortestChars, x);
  SWAN_DEMAND(res.ec == std::errc());
  return res.ptr;
}

std::string FormatShortest(double x) {
  std::array<char, kMaxShortestChars> buf{};
  return std::string(buf.data(), FormatShortestTo(buf.data(), x));
}

}  // namespace swan
