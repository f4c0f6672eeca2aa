// EuRoC MAV ground-truth CSV (state_groundtruth_estimate0/data.csv), the columns evo's euroc mode reads:
// timestamp [ns], p_RS_R x y z [m], q_RS w x y z, then velocity and biases (ignored).
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pgff/common/error.h"
#include "pgff/common/trajectory_io.h"
#include "text_lines.h"

namespace pgff {

namespace {

constexpr std::size_t kEurocPoseColumns = 8;  // stamp, p xyz, q wxyz

// The CSV fields of a line (LineReader splits on blanks; "a, b" gives "a," "b": join, then split on ',').
std::vector<std::string> CsvFields(const detail::DataLine& line) {
  std::string joined;
  for (const std::string_view f : line.fields) joined += f;
  std::vector<std::string> fields(1);
  for (const char c : joined) {
    if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

}  // namespace

Trajectory ReadEuroc(const std::filesystem::path& path, ReadReport* report) {
  detail::LineReader reader(path);  // the "#timestamp [ns], ..." header is a '#' line: skipped
  Trajectory trajectory;
  ReadReport local;
  detail::DataLine line;
  while (reader.Next(line)) {
    const std::vector<std::string> f = CsvFields(line);
    if (f.size() < kEurocPoseColumns) {
      reader.Fail(line.number, fmt::format("expected at least 8 comma-separated fields (timestamp [ns], "
                                           "p_RS_R x y z, q_RS w x y z), found {}",
                                           f.size()));
    }
    long long stamp_ns = 0;
    std::size_t used = 0;
    try {
      stamp_ns = std::stoll(f[0], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != f[0].size()) {
      reader.Fail(line.number, fmt::format("expected a stamp in integer nanoseconds, found '{}'", f[0]));
    }
    double v[kEurocPoseColumns] = {};
    for (std::size_t k = 1; k < kEurocPoseColumns; ++k) {
      const std::optional<double> value = ParseDouble(f[k]);
      if (!value)
        reader.Fail(line.number, fmt::format("field {}: expected a number, found '{}'", k + 1, f[k]));
      v[k] = *value;
    }
    if (!trajectory.Empty() && stamp_ns == trajectory.stamps_ns.back()) {
      if (local.repeated_stamps_dropped++ == 0) local.first_repeated_line = line.number;
      continue;  // the first pose of a repeated stamp is kept (evo)
    }
    if (!trajectory.Empty() && stamp_ns < trajectory.stamps_ns.back()) {
      reader.Fail(line.number, fmt::format("expected a stamp after {} ns, found {}",
                                           trajectory.stamps_ns.back(), stamp_ns));
    }
    const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    if (!(q.norm() > 1e-9)) reader.Fail(line.number, "expected a non-zero quaternion (q_RS w x y z)");
    Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
    T_world_body.translation() << v[1], v[2], v[3];
    T_world_body.linear() = q.normalized().toRotationMatrix();
    trajectory.Add(stamp_ns, T_world_body);
  }
  local.poses = trajectory.Size();
  local.skipped_lines = reader.SkippedLines();
  if (report != nullptr) *report = local;
  return trajectory;
}

}  // namespace pgff
