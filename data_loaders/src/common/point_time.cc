// Unit and origin of per-point time fields (point_cloud_folder.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pgff/common/error.h"
#include "pgff/loaders/point_cloud_folder.h"

namespace pgff::loaders {

namespace {

constexpr TimeUnit kUnits[] = {TimeUnit::kSeconds, TimeUnit::kMilliseconds, TimeUnit::kMicroseconds,
                               TimeUnit::kNanoseconds};
constexpr double kMinSweepS = 0.01, kMaxSweepS = 1.5, kTypicalSweepS = 0.1;
constexpr double kAbsoluteAfterS = 1e8;  // 1973: smaller values are offsets, larger ones UNIX time
constexpr double kTypicalUnixTimeS = 1.6e9;
constexpr double kLatestUnixTimeS = 1e10;  // year 2286: larger "absolute" values are in a smaller unit
constexpr double kEarliestLogS = 1e9;      // 2001: no LiDAR log recorded here predates it

const char* UnitName(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kSeconds:
      return "seconds";
    case TimeUnit::kMilliseconds:
      return "milliseconds";
    case TimeUnit::kMicroseconds:
      return "microseconds";
    case TimeUnit::kNanoseconds:
      return "nanoseconds";
  }
  return "?";
}

double Seconds(double value, TimeUnit unit) {
  PointTimeConvention c;
  c.unit = unit;
  return value * c.SecondsPerUnit();
}

// The values contradict `unit` when their spread is longer than any sweep or they lie beyond any UNIX time.
bool Contradicts(const PointTimeConvention& c, double spread, double magnitude) {
  return Seconds(spread, c.unit) > kMaxSweepS || Seconds(magnitude, c.unit) > kLatestUnixTimeS;
}

// The unit in which the values read as the UNIX time of a recording spanning at most a sweep: 1.7e9 is s,
// 1.7e18 ns (units are 1e3 apart and the range is one decade, so at most one fits).
std::optional<TimeUnit> UnitAsUnixTime(double spread, double magnitude) {
  for (const TimeUnit unit : kUnits) {
    const double t = Seconds(magnitude, unit);
    if (t >= kEarliestLogS && t <= kLatestUnixTimeS && Seconds(spread, unit) <= kMaxSweepS) return unit;
  }
  return std::nullopt;
}

// A unit that puts the spread in the range of a sweep wins; otherwise the one whose spread is closest
// to a typical sweep; with a single distinct value, the one that makes it a plausible UNIX time (else s).
TimeUnit UnitFromSpread(double spread, double magnitude) {
  double best = INFINITY;
  TimeUnit chosen = TimeUnit::kSeconds;
  for (const TimeUnit unit : kUnits) {
    const double spread_s = Seconds(spread, unit), magnitude_s = Seconds(magnitude, unit);
    double score = INFINITY;
    if (spread > 0.0) {
      score = spread_s >= kMinSweepS && spread_s <= kMaxSweepS
                  ? -1.0
                  : std::abs(std::log(spread_s / kTypicalSweepS));
    } else if (magnitude_s > kAbsoluteAfterS) {
      score = std::abs(std::log(magnitude_s / kTypicalUnixTimeS));
    }
    if (score < best) best = score, chosen = unit;
  }
  return chosen;
}

}  // namespace

double PointTimeConvention::SecondsPerUnit() const {
  switch (unit) {
    case TimeUnit::kSeconds:
      return 1.0;
    case TimeUnit::kMilliseconds:
      return 1e-3;
    case TimeUnit::kMicroseconds:
      return 1e-6;
    case TimeUnit::kNanoseconds:
      return 1e-9;
  }
  return 1.0;
}

std::string PointTimeConvention::Describe() const {
  return fmt::format("field '{}': {} ({}), {} (spread {:.4g} s on the first scan)", field, UnitName(unit),
                     forced     ? "as given"
                     : expected ? "from the field type"
                                : "detected",
                     absolute ? "absolute (UNIX time)" : "relative to the scan", spread_s);
}

std::optional<TimeUnit> ParseTimeUnit(const std::string& name) {
  if (name == "auto") return std::nullopt;
  if (name == "s") return TimeUnit::kSeconds;
  if (name == "ms") return TimeUnit::kMilliseconds;
  if (name == "us") return TimeUnit::kMicroseconds;
  if (name == "ns") return TimeUnit::kNanoseconds;
  throw InputError(fmt::format("point time unit: expected auto, s, ms, us or ns, found '{}'", name));
}

std::optional<PointTimeConvention> DetectPointTimeConvention(const std::vector<double>& values,
                                                             const std::string& field,
                                                             std::optional<TimeUnit> forced,
                                                             std::optional<TimeUnit> expected) {
  if (values.empty()) return std::nullopt;
  const auto [min_it, max_it] = std::minmax_element(values.begin(), values.end());
  const double spread = *max_it - *min_it;
  const double magnitude = std::max(std::abs(*min_it), std::abs(*max_it));
  PointTimeConvention c;
  c.field = field;
  if (expected && !forced) {
    c.unit = *expected;
    c.expected = !Contradicts(c, spread, magnitude);
  }
  if (forced) {
    c.unit = *forced;
    c.forced = true;
  } else if (!c.expected) {
    c.unit = UnitAsUnixTime(spread, magnitude).value_or(UnitFromSpread(spread, magnitude));
  }
  c.spread_s = spread * c.SecondsPerUnit();
  c.absolute = std::abs(*min_it) * c.SecondsPerUnit() > kAbsoluteAfterS;
  return c;
}

}  // namespace pgff::loaders
