// Trajectory files as evo and the KITTI devkit read them:
//   TUM    "t x y z qx qy qz qw" per line (seconds, metres, Hamilton quaternion, T_world_body)
//   KITTI  the first three rows of T_world_body, row-major (12 numbers), or a frame index followed by
//          those 12 numbers ("index + 12"; frames may be missing), and times.txt (one stamp in s per line)
// Blank lines and '#' comment lines are skipped. Readers throw pgff::InputError with
// "file:line: what was expected, what was found"; writers throw pgff::RuntimeError when a file cannot be
// written.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "pgff/common/time.h"
#include "pgff/common/trajectory.h"

namespace pgff {

/// kEuroc: the EuRoC MAV ground-truth CSV ("#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m],
/// q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], ..." with velocity and bias columns after), as evo reads it.
enum class TrajectoryFormat { kTum, kKitti, kEuroc };

/// "tum" / "kitti".
std::string_view FormatName(TrajectoryFormat format);
std::optional<TrajectoryFormat> ParseFormat(std::string_view name);

/// What a reader saw and repaired, so that nothing changes silently.
struct ReadReport {
  std::size_t poses = 0;
  std::size_t skipped_lines = 0;                ///< blank and '#' comment lines
  std::size_t rotations_reorthonormalised = 0;  ///< KITTI rotations beyond kOrthonormalTolerance
  std::size_t quaternions_renormalised = 0;     ///< TUM quaternions whose norm is off 1 by more than 1e-3
  /// TUM / EuRoC lines whose stamp repeats the previous line's: the first is kept, as evo does (the TUM
  /// RGB-D ground truth of fr2_desk repeats one, lines 10862/10863); first_repeated_line names one.
  std::size_t repeated_stamps_dropped = 0;
  std::size_t first_repeated_line = 0;
};

/// A KITTI rotation whose largest |R^T R - I| entry is at most this is kept exactly as read: evo and the
/// devkit use the file's digits unchanged (KITTI files print 7 to 9 significant digits), and so do the
/// golden values.
inline constexpr double kOrthonormalTolerance = 1e-3;
/// Between kOrthonormalTolerance and this deviation the rotation is replaced by the nearest rotation
/// (polar factor U V^T of its SVD); beyond it, or with det(R) <= 0, the reader throws: not a rotation.
inline constexpr double kMaxRepairableDeviation = 0.1;

/// Reads a TUM file. Stamps are parsed from their decimal text without rounding through double
/// (ParseSecondsToNs) and must increase strictly. Quaternions are normalised (a zero one is an error).
Trajectory ReadTum(const std::filesystem::path& path, ReadReport* report = nullptr);

/// Writes "t x y z qx qy qz qw" with single spaces: stamps exact (9 decimals, trailing zeros trimmed down
/// to 6), numbers in the shortest form that reads back to the same double. Requires stamps.
void WriteTum(const std::filesystem::path& path, const Trajectory& trajectory);

/// Reads a EuRoC ground-truth CSV (stamps in ns; quaternion w x y z; at least 8 columns, the rest
/// ignored). Throws InputError naming file and line.
Trajectory ReadEuroc(const std::filesystem::path& path, ReadReport* report = nullptr);

/// Reads a KITTI pose file of 12 numbers per line, or 13 with a leading frame index (stored in
/// Trajectory::frame_ids, must increase strictly). All lines must have the same count. No stamps.
Trajectory ReadKitti(const std::filesystem::path& path, ReadReport* report = nullptr);

/// Writes 12 numbers per line, or "index + 12" when the trajectory has frame_ids. Shortest round-trip
/// number form.
void WriteKitti(const std::filesystem::path& path, const Trajectory& trajectory);

/// Reads a KITTI times.txt: one stamp in seconds per line.
std::vector<TimeNs> ReadTimes(const std::filesystem::path& path);

/// Reads times.txt and sets the trajectory's stamps: stamp of frame k = line k of the file (k = frame id
/// when the trajectory has frame_ids, else the pose index). Throws when the file has too few lines.
void AttachTimes(const std::filesystem::path& times_path, Trajectory& trajectory);

/// Guesses the format from the field count of the first data line: 8 -> TUM, 12 or 13 -> KITTI.
TrajectoryFormat GuessFormat(const std::filesystem::path& path);

/// ReadTum or ReadKitti.
Trajectory ReadTrajectory(const std::filesystem::path& path, TrajectoryFormat format,
                          ReadReport* report = nullptr);

}  // namespace pgff
