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

/// Seconds (double) to nanoseconds, rounded to the nearest nanosecond.
inline TimeNs SecondsToNs(double seconds) { return static_cast<TimeNs>(std::llround(seconds * 1e9)); }

/// Nanoseconds to seconds (double). Exact to ~0.2 us for UNIX-epoch stamps.
inline double NsToSeconds(TimeNs ns) { return static_cast<double>(ns) * 1e-9; }

/// Parses a decimal seconds string ("1305031102.175304", "-0.5", "12", "1.2e3") into nanoseconds without
/// passing through double when the text is plain decimal, so TUM stamps keep their exact digits.
/// Returns nullopt if the text is not a number.
std::optional<TimeNs> ParseSecondsToNs(std::string_view text);

}  // namespace pgff
