#include "logs/sweep_assembler.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "logs/azimuth.h"

namespace pgff::loaders {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// The azimuth should have wrapped one period after the sweep began; half a period more is the slack for
// a sensor spinning slower than configured before the azimuth is declared unusable.
constexpr double kNoWrapPeriods = 1.5;
// The sum of the steps rounds: a point exactly one turn after the first belongs to the next sweep.
constexpr double kWrapSlackRad = 1e-9;

double MeanAzimuthRad(const Scan& scan) {
  double s = 0.0, c = 0.0;
  for (const Eigen::Vector3f& p : scan.points_lidar) {
    const double a = AzimuthRad(p);
    s += std::sin(a), c += std::cos(a);
  }
  return std::atan2(s, c);
}

const char* ModeName(SweepAssembly mode) {
  switch (mode) {
    case SweepAssembly::kAuto:
      return "auto";
    case SweepAssembly::kMerge:
      return "merge";
    case SweepAssembly::kSplit:
      return "split";
    case SweepAssembly::kOff:
      return "off";
  }
  return "?";
}

}  // namespace

SweepAssembler::SweepAssembler(SweepAssemblerOptions options) : options_(options) {
  report_.mode = options.mode;
}

std::vector<ScanConversion> SweepAssembler::Add(ScanConversion cloud) {
  ++report_.clouds_in;
  if (report_.mode == SweepAssembly::kAuto) {
    if (cloud.scan.Empty()) return {};  // nothing to decide on, nothing to keep
    DecideMode(cloud.scan);
  }
  std::vector<ScanConversion> out;
  if (report_.mode == SweepAssembly::kOff) {
    ++report_.sweeps_out;
    out.push_back(std::move(cloud));
    return out;
  }
  const Scan& scan = cloud.scan;
  if (!scan.HasTime()) {
    if (scan.Empty()) return out;
    Step(MeanAzimuthRad(scan), scan.start_stamp_ns, out);
    for (std::size_t i = 0; i < scan.Size(); ++i) Append(cloud, i, scan.start_stamp_ns, i == 0);
    return out;
  }
  bool first = true;
  for (const std::size_t i : TimeOrder(scan)) {
    const TimeNs time_ns = scan.start_stamp_ns + SecondsToNs(scan.time_offset_s[i]);
    Step(AzimuthRad(scan.points_lidar[i]), time_ns, out);
    Append(cloud, i, time_ns, first);
    first = false;
  }
  return out;
}

std::optional<ScanConversion> SweepAssembler::Flush() {
  if (pending_.scan.Empty()) return std::nullopt;
  ++report_.sweeps_out;
  return Emit();
}

void SweepAssembler::DecideMode(const Scan& first) {
  if (options_.mode != SweepAssembly::kAuto) return;
  const double coverage = AzimuthCoverage(first.points_lidar);
  const double revolutions = std::abs(RevolutionsTurned(first));
  if (coverage < options_.packet_coverage) {
    report_.mode = SweepAssembly::kMerge;
  } else if (first.HasTime() && revolutions > options_.split_above_revolutions) {
    report_.mode = SweepAssembly::kSplit;
  } else {
    report_.mode = SweepAssembly::kOff;
  }
  report_.note = fmt::format(
      "first cloud: {:.0f}% of the azimuth bins, {:.2f} revolutions{}: {}", 100.0 * coverage, revolutions,
      first.HasTime() ? "" : " in index order (no point time)", ModeName(report_.mode));
}

void SweepAssembler::Step(double azimuth_rad, TimeNs time_ns, std::vector<ScanConversion>& out) {
  if (!started_) {
    started_ = true;
    last_azimuth_rad_ = azimuth_rad;
    next_wrap_rad_ = kTwoPi;
  }
  turned_rad_ += WrappedStepRad(last_azimuth_rad_, azimuth_rad);
  last_azimuth_rad_ = azimuth_rad;
  const TimeNs period_ns = SecondsToNs(options_.sweep_period_s);
  if (by_period_) {
    if (time_ns < next_period_cut_ns_) return;
    Cut(out);
    ++report_.cuts_by_period;
    while (next_period_cut_ns_ <= time_ns) next_period_cut_ns_ += period_ns;
    return;
  }
  if (std::abs(turned_rad_) >= next_wrap_rad_ - kWrapSlackRad) {
    Cut(out);
    ++report_.cuts_at_wrap;
    while (std::abs(turned_rad_) >= next_wrap_rad_ - kWrapSlackRad) next_wrap_rad_ += kTwoPi;
    return;
  }
  if (period_ns > 0 && !pending_.scan.Empty() &&
      static_cast<double>(time_ns - sweep_start_ns_) >= kNoWrapPeriods * static_cast<double>(period_ns)) {
    by_period_ = true;
    report_.note += fmt::format("; no azimuth wrap within {} sweep periods: cut every {} s from then on",
                                kNoWrapPeriods, options_.sweep_period_s);
    Cut(out);
    ++report_.cuts_by_period;
    next_period_cut_ns_ = time_ns + period_ns;
  }
}

void SweepAssembler::Cut(std::vector<ScanConversion>& out) {
  if (pending_.scan.Empty()) return;
  ++report_.sweeps_out;
  out.push_back(Emit());
}

void SweepAssembler::Append(const ScanConversion& cloud, std::size_t i, TimeNs time_ns, bool first_of_cloud) {
  Pending& p = pending_;
  const Scan& scan = cloud.scan;
  if (p.scan.Empty()) sweep_start_ns_ = time_ns;
  if (first_of_cloud) {
    p.dropped_non_finite += cloud.dropped_non_finite;
    p.dropped_origin += cloud.dropped_origin;
    if (p.time_note.empty()) p.time_note = cloud.time_note;
  }
  if (p.last_cloud != report_.clouds_in) ++p.clouds, p.last_cloud = report_.clouds_in;
  // An attribute survives only if every contributing cloud has it.
  p.has_time = p.has_time && scan.HasTime();
  p.has_intensity = p.has_intensity && scan.HasIntensity();
  p.has_ring = p.has_ring && scan.HasRing();
  p.scan.points_lidar.push_back(scan.points_lidar[i]);
  p.time_ns.push_back(time_ns);
  if (p.has_intensity) p.scan.intensity.push_back(scan.intensity[i]);
  if (p.has_ring) p.scan.ring.push_back(scan.ring[i]);
  if (!p.has_intensity) p.scan.intensity.clear();
  if (!p.has_ring) p.scan.ring.clear();
}

ScanConversion SweepAssembler::Emit() {
  Pending p = std::move(pending_);
  pending_ = Pending{};
  ScanConversion out;
  out.scan = std::move(p.scan);
  const auto [min_it, max_it] = std::minmax_element(p.time_ns.begin(), p.time_ns.end());
  out.scan.start_stamp_ns = *min_it;
  out.scan.duration_s = NsToSeconds(*max_it - *min_it);
  if (p.has_time) {
    out.scan.time_offset_s.resize(p.time_ns.size());
    for (std::size_t k = 0; k < p.time_ns.size(); ++k)
      out.scan.time_offset_s[k] = static_cast<float>(NsToSeconds(p.time_ns[k] - *min_it));
  }
  out.time_note = fmt::format("assembled from {} clouds ({}); first cloud: {}", p.clouds,
                              ModeName(report_.mode), p.time_note);
  out.dropped_non_finite = p.dropped_non_finite;
  out.dropped_origin = p.dropped_origin;
  return out;
}

}  // namespace pgff::loaders
