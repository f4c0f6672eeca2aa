// Re-cuts a stream of decoded clouds into full sweeps, for drivers that publish a cloud per packet (tens
// per revolution) or several revolutions per cloud. The cutter follows the unwrapped azimuth of the
// points in time order (atan2(y, x) in the LiDAR frame, either spin direction) from the first point of the
// stream and cuts every full turn, so every sweep starts at the same azimuth; a cloud's points may go to
// two sweeps. Without per-point time a whole cloud is one step at its mean azimuth (no split inside it).
// When the azimuth has not wrapped 1.5 sweep periods after a sweep began (a sensor that does not spin,
// e.g. Livox), the cutter cuts at that time and from then on every sweep period.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "logs/pointcloud2_scan.h"

namespace pgff::loaders {

enum class SweepAssembly {
  kAuto,   ///< decided on the first non-empty cloud: merge, split or off
  kMerge,  ///< clouds are packets: join them (and split any that crosses the wrap)
  kSplit,  ///< clouds hold more than one revolution: cut them (and join the rest with the next cloud)
  kOff,    ///< pass clouds through unchanged
};

struct SweepAssemblerOptions {
  SweepAssembly mode = SweepAssembly::kAuto;
  /// Expected sweep period; a sweep without an azimuth wrap is cut after 1.5 of it (0: never by time).
  double sweep_period_s = 0.1;
  /// Auto: a cloud whose points fill less than this fraction of the 1-degree azimuth bins is a packet.
  double packet_coverage = 0.5;
  /// Auto: a cloud whose points, in time order, turn more than this many revolutions is split.
  double split_above_revolutions = 1.25;
};

struct SweepAssemblyReport {
  std::size_t clouds_in = 0, sweeps_out = 0;
  std::size_t cuts_at_wrap = 0, cuts_by_period = 0;
  SweepAssembly mode = SweepAssembly::kAuto;  ///< the mode in use (kAuto until the first non-empty cloud)
  std::string note;                           ///< why that mode, and whether the azimuth was usable
};

class SweepAssembler {
 public:
  explicit SweepAssembler(SweepAssemblerOptions options = {});

  /// Takes the next cloud (in stamp order); returns the sweeps it completed, oldest first.
  std::vector<ScanConversion> Add(ScanConversion cloud);
  /// The sweep in progress at the end of the log, if it holds any point.
  std::optional<ScanConversion> Flush();
  const SweepAssemblyReport& Report() const { return report_; }

 private:
  struct Pending {
    Scan scan;                    ///< points, intensity, ring (time_offset_s filled on emission)
    std::vector<TimeNs> time_ns;  ///< absolute time of each point (its cloud's start without point time)
    bool has_time = true, has_intensity = true, has_ring = true;
    std::size_t clouds = 0, last_cloud = 0;  ///< clouds contributing; serial (clouds_in) of the last one
    std::size_t dropped_non_finite = 0, dropped_origin = 0;
    std::string time_note;
  };

  void DecideMode(const Scan& first);
  void Cut(std::vector<ScanConversion>& out);
  void Step(double azimuth_rad, TimeNs time_ns, std::vector<ScanConversion>& out);
  void Append(const ScanConversion& cloud, std::size_t i, TimeNs time_ns, bool first_of_cloud);
  ScanConversion Emit();

  SweepAssemblerOptions options_;
  SweepAssemblyReport report_;
  Pending pending_;
  bool started_ = false, by_period_ = false;
  double last_azimuth_rad_ = 0.0, turned_rad_ = 0.0, next_wrap_rad_ = 0.0;
  TimeNs sweep_start_ns_ = 0, next_period_cut_ns_ = 0;
};

}  // namespace pgff::loaders
