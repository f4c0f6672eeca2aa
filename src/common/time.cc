#include "pgff/common/time.h"

#include <charconv>
#include <cstdlib>
#include <string>

namespace pgff {

namespace {

std::optional<TimeNs> ParseScientific(std::string_view text) {
  const std::string copy(text);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size()) return std::nullopt;
  return CheckedSecondsToNs(value);
}

}  // namespace

std::optional<TimeNs> ParseSecondsToNs(std::string_view text) {
  if (text.empty()) return std::nullopt;
  if (text.find_first_of("eE") != std::string_view::npos) return ParseScientific(text);
  bool negative = false;
  std::size_t pos = 0;
  if (text[0] == '-' || text[0] == '+') {
    negative = text[0] == '-';
    pos = 1;
  }
  const std::size_t dot = text.find('.', pos);
  const std::string_view int_part = text.substr(pos, dot == std::string_view::npos ? text.npos : dot - pos);
  std::string_view frac_part = dot == std::string_view::npos ? std::string_view{} : text.substr(dot + 1);
  if (int_part.empty() && frac_part.empty()) return std::nullopt;
  std::int64_t seconds = 0;
  if (!int_part.empty()) {
    const auto [ptr, ec] = std::from_chars(int_part.data(), int_part.data() + int_part.size(), seconds);
    if (ec != std::errc() || ptr != int_part.data() + int_part.size()) return std::nullopt;
    // seconds * 1e9 must not overflow int64 (9.22e9 s), and such a stamp is no real one.
    if (seconds > static_cast<std::int64_t>(kMaxAbsStampSeconds)) return std::nullopt;
  }
  std::int64_t frac_ns = 0;
  int digits = 0;
  for (const char c : frac_part) {
    if (c < '0' || c > '9') return std::nullopt;
    if (digits < 9) {
      frac_ns = frac_ns * 10 + (c - '0');
    } else if (digits == 9 && c >= '5') {
      frac_ns += 1;  // round half up on the tenth digit
    }
    ++digits;
  }
  for (int d = digits; d < 9; ++d) frac_ns *= 10;
  const TimeNs magnitude = seconds * kNsPerSecond + frac_ns;
  return negative ? -magnitude : magnitude;
}

}  // namespace pgff
