// KITTI odometry pose files: row-major 3x4 [R | t] of T_world_body per line, optionally preceded by the
// frame index (the "index + 12" variant several evaluation tools accept, frames may be missing).
#include <fmt/format.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <string>

#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "text_lines.h"

namespace pgff {

namespace {

constexpr std::size_t kMatrixNumbers = 12;

/// The rotation as read when it is orthonormal within kOrthonormalTolerance, its polar factor when it is
/// slightly off, an InputError when it is not a rotation.
Eigen::Matrix3d ValidatedRotation(const Eigen::Matrix3d& R, const detail::LineReader& reader,
                                  std::size_t line_number, ReadReport& report) {
  const double det = R.determinant();
  const double deviation = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (det > 0.0 && deviation <= kOrthonormalTolerance) return R;
  if (det <= 0.0 || deviation > kMaxRepairableDeviation) {
    reader.Fail(line_number, fmt::format("expected a rotation in the 3x4 matrix (R^T R = I, det R = 1), "
                                         "found max |R^T R - I| = {:.3g} and det R = {:.3g}",
                                         deviation, det));
  }
  ++report.rotations_reorthonormalised;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

long ReadFrameId(const detail::LineReader& reader, const detail::DataLine& line) {
  const std::optional<double> value = detail::ParseDouble(line.fields[0]);
  // Frame indices are written "12" or "12.0" by different tools; both are accepted.
  if (!value || *value < 0.0 || *value != std::floor(*value) ||
      *value > static_cast<double>(std::numeric_limits<long>::max() / 2)) {
    reader.Fail(line.number, fmt::format("expected a frame index (integer >= 0) in the 1st field, found '{}'",
                                         line.fields[0]));
  }
  return static_cast<long>(*value);
}

/// Checks the field count against 12/13 and against the first line (no mixing of the two variants).
void CheckFieldCount(const detail::LineReader& reader, const detail::DataLine& line, std::size_t first_count,
                     std::size_t first_line) {
  const std::size_t count = line.fields.size();
  if (count != kMatrixNumbers && count != kMatrixNumbers + 1) {
    reader.Fail(line.number, fmt::format("expected 12 or 13 numbers, found {}", count));
  }
  if (first_count != 0 && count != first_count) {
    reader.Fail(line.number,
                fmt::format("expected {} numbers like line {}, found {}", first_count, first_line, count));
  }
}

}  // namespace

Trajectory ReadKitti(const std::filesystem::path& path, ReadReport* report) {
  detail::LineReader reader(path);
  Trajectory trajectory;
  ReadReport local;
  detail::DataLine line;
  std::size_t first_count = 0;
  std::size_t first_line = 0;
  while (reader.Next(line)) {
    CheckFieldCount(reader, line, first_count, first_line);
    if (first_count == 0) {
      first_count = line.fields.size();
      first_line = line.number;
    }
    const std::size_t offset = first_count - kMatrixNumbers;
    if (offset == 1) {
      const long frame_id = ReadFrameId(reader, line);
      if (!trajectory.frame_ids.empty() && frame_id <= trajectory.frame_ids.back()) {
        reader.Fail(line.number, fmt::format("expected a frame index above {}, found {}",
                                             trajectory.frame_ids.back(), line.fields[0]));
      }
      trajectory.frame_ids.push_back(frame_id);
    }
    Eigen::Matrix<double, 3, 4> rows;
    for (int k = 0; k < static_cast<int>(kMatrixNumbers); ++k) {
      rows(k / 4, k % 4) = reader.Number(line, offset + static_cast<std::size_t>(k));
    }
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    T_world_body.linear() = ValidatedRotation(rows.leftCols<3>(), reader, line.number, local);
    T_world_body.translation() = rows.col(3);
    trajectory.poses.push_back(T_world_body);
  }
  local.poses = trajectory.Size();
  local.skipped_lines = reader.SkippedLines();
  if (report != nullptr) *report = local;
  return trajectory;
}

void WriteKitti(const std::filesystem::path& path, const Trajectory& trajectory) {
  const bool with_ids = !trajectory.frame_ids.empty();
  PGFF_CHECK(!with_ids || trajectory.frame_ids.size() == trajectory.Size(),
             "frame_ids must be empty or one per pose ({} vs {})", trajectory.frame_ids.size(),
             trajectory.Size());
  std::string text;
  text.reserve(trajectory.Size() * 260);
  for (std::size_t i = 0; i < trajectory.Size(); ++i) {
    if (with_ids) fmt::format_to(std::back_inserter(text), "{} ", trajectory.frame_ids[i]);
    const Eigen::Matrix4d& T = trajectory.poses[i].matrix();
    for (int k = 0; k < static_cast<int>(kMatrixNumbers); ++k) {
      if (k > 0) text += ' ';
      detail::AppendNumber(text, T(k / 4, k % 4));
    }
    text += '\n';
  }
  detail::WriteTextFile(path, text);
}

}  // namespace pgff
