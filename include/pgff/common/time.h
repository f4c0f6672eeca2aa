// Time in pgff: stamps are int64 nanoseconds (no rounding drift over long logs); per-point times are
// float offsets in seconds from the scan's start stamp (DESIGN.md section 3).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

namespace pgff {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;

/// The largest |stamp| pgff accepts from an input, in seconds (year 2255 as a UNIX stamp): int64
/// nanoseconds end at 9.22e9 s, and stamps near that end would overflow when durations are added.
inline constexpr double kMaxAbsStampSeconds = 9.0e9;

/// Seconds (double) to nanoseconds, rounded to the nearest nanosecond. For computed times (offsets,
/// periods); a stamp read from a file goes through CheckedSecondsToNs.
inline TimeNs SecondsToNs(double seconds) {
  return static_cast<TimeNs>(std::llround(seconds * 1e9));
}

/// SecondsToNs, or nullopt when seconds is not finite or |seconds| > kMaxAbsStampSeconds (the
/// conversion would overflow or the stamp is not a plausible one).
inline std::optional<TimeNs> CheckedSecondsToNs(double seconds) {
  if (!(std::abs(seconds) <= kMaxAbsStampSeconds)) return std::nullopt;
  return SecondsToNs(seconds);
}

/// Microseconds (NCLT's utime) to nanoseconds, or nullopt when |us| is beyond kMaxAbsStampSeconds.
inline std::optional<TimeNs> CheckedMicrosecondsToNs(std::int64_t us) {
  constexpr auto kMaxAbsUs = static_cast<std::int64_t>(kMaxAbsStampSeconds * 1e6);
  if (us > kMaxAbsUs || us < -kMaxAbsUs) return std::nullopt;
  return us * 1000;
}

/// Nanoseconds to seconds (double). Exact to ~0.2 us for UNIX-epoch stamps.
inline double NsToSeconds(TimeNs ns) {
  return static_cast<double>(ns) * 1e-9;
}

/// Parses a decimal seconds string ("1305031102.175304", "-0.5", "12", "1.2e3") into nanoseconds without
/// passing through double when the text is plain decimal, so TUM stamps keep their exact digits.
/// Returns nullopt if the text is not a number or |value| > kMaxAbsStampSeconds.
std::optional<TimeNs> ParseSecondsToNs(std::string_view text);

}  // namespace pgff
