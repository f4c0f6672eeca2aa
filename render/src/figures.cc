#include "pgff/render/figures.h"

#include <fmt/format.h>

#include <algorithm>

#include "figure_common.h"
#include "pgff/common/error.h"

namespace pgff::render {

const std::vector<FigureInfo>& Figures() {
  static const std::vector<FigureInfo> kFigures = {{"trajectory", "Trajectory"},
                                                   {"map", "Global map"},
                                                   {"weights", "PGFF point weights"},
                                                   {"neff", "Particle filter health"},
                                                   {"failure", "Degenerate frames"},
                                                   {"hypotheses", "Loop hypotheses"},
                                                   {"runtime", "Runtime"}};
  return kFigures;
}

bool IsFigure(const std::string& name) {
  const auto& f = Figures();
  return std::any_of(f.begin(), f.end(), [&name](const FigureInfo& i) { return i.name == name; });
}

std::string MissingData(const std::string& figure, const results::ResultsFolder& folder) {
  const bool frames = folder.frames.has_value() && folder.frames->rows > 0;
  if (figure == "trajectory") {
    return folder.trajectory.Empty() ? "no trajectory_tum.txt" : "";
  }
  if (figure == "map") return folder.map_ply.empty() ? "no map.ply" : "";
  if (figure == "weights") {
    return folder.snapshots.empty() ? "no snapshots/frame_NNNNNN.ply (weight snapshots of processed scans)"
                                    : "";
  }
  if (figure == "neff") {
    if (!frames) return "no frames.csv";
    return folder.frames->HasValues("n_eff") ? ""
                                             : "frames.csv has no n_eff values (method without particles)";
  }
  if (figure == "failure") {
    if (!frames) return "no frames.csv";
    if (!folder.frames->Has("degenerate")) return "frames.csv has no degenerate column";
    return folder.trajectory.Empty() ? "no trajectory_tum.txt" : "";
  }
  if (figure == "hypotheses") {
    if (!folder.loops) return "no loops.csv";
    return folder.loops->empty() ? "loops.csv has no hypotheses" : "";
  }
  if (figure == "runtime") {
    if (!frames) return "no frames.csv";
    return folder.frames->HasValues("ms_total") ? "" : "frames.csv has no ms_total values";
  }
  return fmt::format("unknown figure '{}'", figure);
}

FigureResult RenderFigure(const std::string& figure, const results::ResultsFolder& folder,
                          const std::filesystem::path& out, const FigureOptions& options) {
  if (!IsFigure(figure)) {
    std::string names;
    for (const FigureInfo& f : Figures()) names += (names.empty() ? "" : ", ") + f.name;
    throw InputError(fmt::format("unknown figure '{}' (one of {})", figure, names));
  }
  const std::string missing = MissingData(figure, folder);
  if (!missing.empty()) {
    throw InputError(fmt::format("{}: cannot draw figure '{}': {}", folder.dir.string(), figure, missing));
  }
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  if (figure == "weights") return detail::RenderWeights(folder, out, options);
  if (figure == "trajectory") return detail::RenderTrajectory(folder, out, options);
  if (figure == "failure") return detail::RenderFailure(folder, out, options);
  if (figure == "neff") return detail::RenderNeff(folder, out, options);
  if (figure == "hypotheses") return detail::RenderHypotheses(folder, out, options);
  if (figure == "runtime") return detail::RenderRuntime(folder, out, options);
  return detail::RenderMap(folder, out, options);
}

}  // namespace pgff::render
