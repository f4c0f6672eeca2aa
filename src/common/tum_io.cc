// TUM trajectory files: "t x y z qx qy qz qw", the format of the TUM RGB-D benchmark and evo.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <string>

#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "text_lines.h"

namespace pgff {

namespace {

constexpr std::size_t kTumFields = 8;
constexpr double kQuaternionNormTolerance = 1e-3;

/// Decimal seconds with 9 decimals, trailing zeros trimmed down to 6 ("1305031102.175304", "0.100000").
void AppendStamp(std::string& out, TimeNs stamp_ns) {
  const bool negative = stamp_ns < 0;
  const std::uint64_t magnitude =
      negative ? ~static_cast<std::uint64_t>(stamp_ns) + 1 : static_cast<std::uint64_t>(stamp_ns);
  const std::uint64_t per_second = static_cast<std::uint64_t>(kNsPerSecond);
  std::string fraction = fmt::format("{:09d}", magnitude % per_second);
  while (fraction.size() > 6 && fraction.back() == '0') fraction.pop_back();
  fmt::format_to(std::back_inserter(out), "{}{}.{}", negative ? "-" : "", magnitude / per_second, fraction);
}

Eigen::Quaterniond ReadQuaternion(const detail::LineReader& reader, const detail::DataLine& line,
                                  ReadReport& report) {
  const Eigen::Quaterniond q(reader.Number(line, 7), reader.Number(line, 4), reader.Number(line, 5),
                             reader.Number(line, 6));
  const double norm = q.norm();
  if (!(norm > 1e-9)) {
    reader.Fail(line.number, fmt::format("expected a non-zero quaternion (qx qy qz qw), found {} {} {} {}",
                                         line.fields[4], line.fields[5], line.fields[6], line.fields[7]));
  }
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) ++report.quaternions_renormalised;
  return q.normalized();
}

}  // namespace

Trajectory ReadTum(const std::filesystem::path& path, ReadReport* report) {
  detail::LineReader reader(path);
  Trajectory trajectory;
  ReadReport local;
  detail::DataLine line;
  std::string previous_stamp;
  std::size_t previous_line = 0;
  while (reader.Next(line)) {
    if (line.fields.size() != kTumFields) {
      reader.Fail(line.number,
                  fmt::format("expected 8 fields (t x y z qx qy qz qw), found {}", line.fields.size()));
    }
    const std::optional<TimeNs> stamp_ns = ParseSecondsToNs(line.fields[0]);
    if (!stamp_ns) {
      reader.Fail(line.number,
                  fmt::format("expected a stamp in seconds in the 1st field, found '{}'", line.fields[0]));
    }
    if (!trajectory.Empty() && *stamp_ns == trajectory.stamps_ns.back()) {
      if (local.repeated_stamps_dropped++ == 0) local.first_repeated_line = line.number;
      continue;  // the first pose of a repeated stamp is kept (evo)
    }
    if (!trajectory.Empty() && *stamp_ns <= trajectory.stamps_ns.back()) {
      reader.Fail(line.number, fmt::format("expected a stamp after {} (line {}), found {}", previous_stamp,
                                           previous_line, line.fields[0]));
    }
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    // Parsed before the comma initialiser: a throw inside one leaves Eigen's initialiser half-filled, which
    // its destructor asserts on (found by fuzz_trajectory with assertions on).
    const double x = reader.Number(line, 1), y = reader.Number(line, 2), z = reader.Number(line, 3);
    T_world_body.translation() = Eigen::Vector3d(x, y, z);
    T_world_body.linear() = ReadQuaternion(reader, line, local).toRotationMatrix();
    trajectory.Add(*stamp_ns, T_world_body);
    previous_stamp = std::string(line.fields[0]);
    previous_line = line.number;
  }
  local.poses = trajectory.Size();
  local.skipped_lines = reader.SkippedLines();
  if (report != nullptr) *report = local;
  return trajectory;
}

void WriteTum(const std::filesystem::path& path, const Trajectory& trajectory) {
  PGFF_CHECK(trajectory.stamps_ns.size() == trajectory.Size(), "WriteTum needs one stamp per pose ({} vs {})",
             trajectory.stamps_ns.size(), trajectory.Size());
  std::string text;
  text.reserve(trajectory.Size() * 160);
  for (std::size_t i = 0; i < trajectory.Size(); ++i) {
    const Eigen::Isometry3d& T_world_body = trajectory.poses[i];
    Eigen::Quaterniond q(T_world_body.rotation());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // same rotation; qw >= 0 for readable files
    AppendStamp(text, trajectory.stamps_ns[i]);
    const Eigen::Vector3d p = T_world_body.translation();
    for (const double value : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) {
      text += ' ';
      detail::AppendNumber(text, value);
    }
    text += '\n';
  }
  detail::WriteTextFile(path, text);
}

}  // namespace pgff
