// Lenient field parsing for the tables the figures read (frames.csv, loops.csv, config_resolved.yaml): an
// empty or non-numeric field is NaN (ParseNumber) or -1 (ParseLong), so that one odd cell does not hide a
// whole figure. Private to the results module.
#pragma once

#include <cmath>
#include <limits>
#include <string>

namespace pgff::results {

inline double ParseNumber(const std::string& s) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (s.empty()) return kNaN;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : kNaN;
  } catch (const std::exception&) {
    return kNaN;
  }
}

inline long ParseLong(const std::string& s) {
  const double v = ParseNumber(s);
  return std::isfinite(v) ? static_cast<long>(v) : -1;
}

}  // namespace pgff::results
