// Format names and guessing, KITTI times.txt.
#include "pgff/common/trajectory_io.h"

#include <fmt/format.h>

#include "pgff/common/error.h"
#include "text_lines.h"

namespace pgff {

std::string_view FormatName(TrajectoryFormat format) {
  if (format == TrajectoryFormat::kEuroc) return "euroc";
  return format == TrajectoryFormat::kTum ? "tum" : "kitti";
}

std::optional<TrajectoryFormat> ParseFormat(std::string_view name) {
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "euroc") return TrajectoryFormat::kEuroc;
  return std::nullopt;
}

std::vector<TimeNs> ReadTimes(const std::filesystem::path& path) {
  detail::LineReader reader(path);
  std::vector<TimeNs> stamps_ns;
  detail::DataLine line;
  while (reader.Next(line)) {
    if (line.fields.size() != 1) {
      reader.Fail(line.number,
                  fmt::format("expected 1 stamp in seconds, found {} fields", line.fields.size()));
    }
    const std::optional<TimeNs> stamp_ns = ParseSecondsToNs(line.fields[0]);
    if (!stamp_ns) {
      reader.Fail(line.number, fmt::format("expected a stamp in seconds, found '{}'", line.fields[0]));
    }
    if (!stamps_ns.empty() && *stamp_ns <= stamps_ns.back()) {
      reader.Fail(line.number, fmt::format("expected a stamp after {:.9f} s, found {}",
                                           NsToSeconds(stamps_ns.back()), line.fields[0]));
    }
    stamps_ns.push_back(*stamp_ns);
  }
  return stamps_ns;
}

void AttachTimes(const std::filesystem::path& times_path, Trajectory& trajectory) {
  const std::vector<TimeNs> times_ns = ReadTimes(times_path);
  std::vector<TimeNs> stamps_ns(trajectory.Size());
  for (std::size_t i = 0; i < trajectory.Size(); ++i) {
    const long frame = trajectory.frame_ids.empty() ? static_cast<long>(i) : trajectory.frame_ids[i];
    if (frame < 0 || static_cast<std::size_t>(frame) >= times_ns.size()) {
      throw InputError(fmt::format("{}: expected a stamp for frame {}, found {} stamps", times_path.string(),
                                   frame, times_ns.size()));
    }
    stamps_ns[i] = times_ns[static_cast<std::size_t>(frame)];
  }
  trajectory.stamps_ns = std::move(stamps_ns);
}

TrajectoryFormat GuessFormat(const std::filesystem::path& path) {
  detail::LineReader reader(path);
  detail::DataLine line;
  if (!reader.Next(line)) throw InputError(fmt::format("{}: expected pose lines, found none", reader.Name()));
  const std::size_t count = line.fields.size();
  if (line.fields.front().find(',') != std::string_view::npos) return TrajectoryFormat::kEuroc;
  if (count == 8) return TrajectoryFormat::kTum;
  if (count == 12 || count == 13) return TrajectoryFormat::kKitti;
  reader.Fail(line.number, fmt::format("cannot guess the format: expected 8 fields (TUM) or 12/13 (KITTI), "
                                       "found {}",
                                       count));
}

Trajectory ReadTrajectory(const std::filesystem::path& path, TrajectoryFormat format, ReadReport* report) {
  if (format == TrajectoryFormat::kEuroc) return ReadEuroc(path, report);
  return format == TrajectoryFormat::kTum ? ReadTum(path, report) : ReadKitti(path, report);
}

}  // namespace pgff
