// Formatting shared by the monitor's reports and its live view (internal).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace continuum::monitor::text {

/// `v` with printf format `f`; "-" for NaN.
inline std::string fmt(double v, const char* f = "%+.3f") {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// `s` padded with spaces to at least `w` characters.
inline std::string pad(std::string s, std::size_t w) {
  if (s.size() < w) s.append(w - s.size(), ' ');
  return s;
}

inline constexpr const char* kRed = "\x1b[31m";
inline constexpr const char* kGreen = "\x1b[32m";
inline constexpr const char* kYellow = "\x1b[33m";
inline constexpr const char* kDim = "\x1b[2m";
inline constexpr const char* kBold = "\x1b[1m";
inline constexpr const char* kReset = "\x1b[0m";

}  // namespace continuum::monitor::text
