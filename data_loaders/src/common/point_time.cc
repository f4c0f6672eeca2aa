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
                     forced ? "as given" : "detected",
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
                                                             std::optional<TimeUnit> forced) {
  if (values.empty()) return std::nullopt;
  const auto [min_it, max_it] = std::minmax_element(values.begin(), values.end());
  const double spread = *max_it - *min_it;
  const double magnitude = std::max(std::abs(*min_it), std::abs(*max_it));
  PointTimeConvention c;
  c.field = field;
  // A unit that puts the spread in the range of a sweep wins; otherwise the one whose spread is closest
  // to a typical sweep; with a single distinct value, the one that makes it a plausible UNIX time (else s).
  double best = INFINITY;
  TimeUnit chosen = TimeUnit::kSeconds;
  for (const TimeUnit unit : kUnits) {
    c.unit = unit;
    const double f = c.SecondsPerUnit();
    double score = INFINITY;
    if (spread > 0.0) {
      score = spread * f >= kMinSweepS && spread * f <= kMaxSweepS
                  ? -1.0
                  : std::abs(std::log(spread * f / kTypicalSweepS));
    } else if (magnitude * f > kAbsoluteAfterS) {
      score = std::abs(std::log(magnitude * f / kTypicalUnixTimeS));
    }
    if (score < best) best = score, chosen = unit;
  }
  c.unit = forced.value_or(chosen);
  c.forced = forced.has_value();
  c.spread_s = spread * c.SecondsPerUnit();
  c.absolute = std::abs(*min_it) * c.SecondsPerUnit() > kAbsoluteAfterS;
  return c;
}

}  // namespace pgff::loaders
