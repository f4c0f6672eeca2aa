// Turns the two time-ordered streams of a log or a pcap, completed sweeps and IMU samples, into Frames: frame
// k gets the IMU samples with stamp in (end of sweep k-1, end of sweep k]. A log stores messages in the order
// they arrived, and the IMU samples up to a sweep's end may be stored after the sweep itself, so a sweep is
// held until an IMU sample after its end has been seen (or the log has ended, or a bounded number of sweeps
// is waiting: an IMU that stops must not make the reader hold the rest of the log).
//
// A message carries a sweep's start (the header stamp or the first point's time) and its points' times,
// but not where the sweep ends: the last point's time is up to a firing interval before the next sweep
// begins. Sweeps follow each other without a gap, so a sweep is held until the next one arrives and then
// ends where the next begins (when that is within kContiguousSlack of its points' span; a longer gap is a
// missing sweep, and the span is kept). This makes a log of a sequence give the sequence's own sweep ends.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "pgff/pipeline/sequence_source.h"

namespace pgff::loaders {

class FrameAssembler {
 public:
  /// expect_imu: the log has an IMU stream, so sweeps wait for it.
  explicit FrameAssembler(bool expect_imu) : expect_imu_(expect_imu) {}
  /// For sources that learn whether there is an IMU after the first packets (the sensor model): before
  /// the first Pop.
  void ExpectImu(bool expect_imu) { expect_imu_ = expect_imu; }

  void AddSweep(Scan sweep);
  /// Samples whose stamp does not increase (duplicated or reordered messages) are dropped and counted.
  void AddImu(const ImuSample& sample);
  /// The next frame that is complete; after Finish() every held sweep is complete.
  std::optional<Frame> Pop();
  void Finish() { finished_ = true; }
  /// The oldest sweep not yet popped (nullptr when none): what a source may describe in its Info()
  /// before the first Pop, without decoding the start of its input twice.
  const Scan* FirstHeldSweep() const { return sweeps_.empty() ? nullptr : &sweeps_.front(); }

  std::size_t DroppedImu() const { return dropped_imu_; }
  std::size_t DroppedSweeps() const { return dropped_sweeps_; }
  std::size_t ImuSamples() const { return imu_samples_; }
  /// What was dropped, as warnings for SequenceInfo (empty when nothing was).
  std::vector<std::string> Warnings() const;

 private:
  static constexpr std::size_t kMaxHeldSweeps = 16;
  static constexpr double kContiguousSlack = 0.05;  ///< of the sweep's span

  bool expect_imu_;
  bool finished_ = false;
  std::deque<Scan> sweeps_;
  std::deque<ImuSample> imu_;
  std::optional<TimeNs> last_imu_ns_;
  std::optional<TimeNs> last_sweep_end_ns_;
  std::size_t next_index_ = 0;
  std::size_t dropped_imu_ = 0, dropped_sweeps_ = 0, imu_samples_ = 0;
};

}  // namespace pgff::loaders
