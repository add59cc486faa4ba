#pragma once
/// Numbers as text: the one place SWAN turns a double into characters (messages, reports and the
/// files it writes). GCC 12 has no std::format, so the message form is printf's, checked by the
/// compiler against its arguments.
#include <string>

namespace swan {

/// printf-style text (format checked at compile time).
[[gnu::format(printf, 1, 2)]] std::string Printf(const char* fmt, ...);

/// The same, written into `out` (which keeps its capacity: no allocation once it is large enough).
[[gnu::format(printf, 2, 3)]] void PrintfInto(std::string& out, const char* fmt, ...);

/// A number as a message shows it: `significant` significant digits, no trailing zeros (%g).
std::string FormatNumber(double x, int significant = 6);

/// Longest text FormatShortestTo writes (sign, 17 digits, point, exponent).
inline constexpr int kMaxShortestChars = 32;

/// The shortest text that reads back as exactly x (std::to_chars); "nan", "inf", "-inf" for the
/// non-finite values. Writes at most kMaxShortestChars characters at `first`; returns their end.
char* FormatShortestTo(char* first, double x);

/// FormatShortestTo as a string.
std::string FormatShortest(double x);

}  // namespace swan
