#include "pgff/viewer/frame_panel.h"

#include <fmt/format.h>

#include <cmath>

namespace pgff::viewer {

namespace {

std::optional<std::size_t> RowOfFrame(const results::FramesTable& frames, long frame) {
  const std::vector<double> index = frames.Column("index");
  for (std::size_t r = 0; r < index.size(); ++r)
    if (index[r] == static_cast<double>(frame)) return r;
  return std::nullopt;
}

std::string FormatValue(double v) {
  if (!std::isfinite(v)) return "-";
  if (v == std::round(v) && std::fabs(v) < 1e15) return fmt::format("{}", static_cast<long long>(v));
  return fmt::format("{:.4g}", v);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> FrameRow(const ViewerScene& scene, long frame) {
  std::vector<std::pair<std::string, std::string>> row;
  if (!scene.frames) return row;
  const auto r = RowOfFrame(*scene.frames, frame);
  if (!r) return row;
  for (const std::string& column : scene.frames->columns) {
    if (column == "note") {
      if (*r < scene.frames->notes.size() && !scene.frames->notes[*r].empty())
        row.emplace_back(column, scene.frames->notes[*r]);
      continue;
    }
    row.emplace_back(column, FormatValue(scene.frames->Column(column)[*r]));
  }
  return row;
}

std::vector<std::string> FrameMarks(const ViewerScene& scene, long frame) {
  std::vector<std::string> marks;
  if (scene.frames) {
    const auto r = RowOfFrame(*scene.frames, frame);
    if (r && scene.frames->Column("degenerate")[*r] == 1.0) marks.push_back("degenerate");
  }
  for (const LoopSegment& loop : scene.loops) {
    if (loop.query_frame == frame) {
      marks.push_back("loop");
      break;
    }
  }
  if (scene.snapshots.count(frame)) marks.push_back("snapshot");
  return marks;
}

}  // namespace pgff::viewer
