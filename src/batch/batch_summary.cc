#include "pgff/batch/batch_summary.h"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "pgff/batch/map_quality.h"
#include "pgff/experiments/subprocess.h"
#include "pgff/render/figures.h"
#include "pgff/results/atomic_file.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"
#include "pgff/results/ply.h"

namespace pgff::batch {

namespace fs = std::filesystem;

namespace {

nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

// run.json's number at a path of keys, null when absent.
nlohmann::json At(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  const nlohmann::json* node = &j;
  for (const char* key : keys) {
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
  }
  return node->is_number() ? *node : nlohmann::json();
}

// Length (m) and time span (s) of the final trajectory.
void AddTrajectory(const fs::path& dir, nlohmann::json& row) {
  const Trajectory t = results::ReadFinalTrajectory(dir);
  double length_m = 0.0;
  for (std::size_t k = 1; k < t.Size(); ++k)
    length_m += (t.poses[k].translation() - t.poses[k - 1].translation()).norm();
  row["length_m"] = length_m;
  row["duration_s"] = t.Size() < 2 ? 0.0 : (t.stamps_ns.back() - t.stamps_ns.front()) * 1e-9;
}

void AddFrames(const fs::path& dir, nlohmann::json& row) {
  const results::FramesTable frames = results::ReadFramesCsv(dir / results::kFramesCsv);
  std::size_t degenerate = 0;
  for (const double d : frames.Column("degenerate")) degenerate += d > 0.5 ? 1 : 0;
  row["degenerate_frames"] = degenerate;
}

void AddMap(const fs::path& dir, nlohmann::json& row) {
  const MapResidual r = ComputeMapResidual(results::ReadPly(dir / results::kMapPly));
  row["map_residual_m"] = r.samples > 0 ? Number(r.median_m) : nlohmann::json();
}

// The trajectory and map figures of the folder (render module), where it has the data for them.
void AddThumbnails(const BatchPlan& plan, const BatchLog& log, nlohmann::json& row) {
  const results::ResultsFolder folder = results::LoadResultsFolder(RunDir(plan, log));
  fs::create_directories(plan.out / kThumbnailsDir);
  const std::pair<const char*, const char*> figures[] = {{"trajectory", "thumbnail"},
                                                         {"map", "map_thumbnail"}};
  for (const auto& [figure, key] : figures) {
    if (!render::MissingData(figure, folder).empty()) continue;
    const std::string suffix = std::string(figure) == "map" ? "_map" : "";
    const fs::path relative = fs::path(kThumbnailsDir) / (log.name + suffix + ".png");
    render::RenderFigure(figure, folder, plan.out / relative);
    row[key] = relative.string();
  }
}

// "pgff: error: X" -> "X": the console's prefix says nothing in a table of errors.
std::string WithoutPrefix(std::string line) {
  for (const std::string prefix : {"pgff: error: ", "pgff: failed: "})
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  return line;
}

// A step of the row that fails (a broken file of a stopped run) leaves its columns null and says why.
template <typename Step>
void Try(nlohmann::json& row, const char* what, Step step) {
  try {
    step();
  } catch (const std::exception& e) {
    row["warnings"].push_back(fmt::format("{}: {}", what, e.what()));
  }
}

}  // namespace

nlohmann::json SummarizeLog(const BatchPlan& plan, const BatchLog& log, const SummaryOptions& options) {
  const fs::path dir = RunDir(plan, log);
  nlohmann::json row = {{"name", log.name},
                        {"input", log.input},
                        {"folder", log.name},
                        {"error", nullptr},
                        {"warnings", nlohmann::json::array()}};
  for (const char* key :
       {"frames", "length_m", "duration_s", "wall_time_s", "frames_per_s", "loops_committed",
        "degenerate_frames", "map_points", "map_residual_m", "ate_m", "thumbnail", "map_thumbnail"})
    row[key] = nullptr;
  const nlohmann::json run = results::ReadJsonFile(dir / results::kRunJson);
  if (!run.is_object()) {
    const bool ran = fs::exists(ConsoleLog(plan, log));
    row["status"] = ran ? "failed" : "not run";
    if (ran) row["error"] = WithoutPrefix(experiments::ErrorLine(ConsoleLog(plan, log)));
    return row;
  }
  row["status"] = run.value("status", std::string("complete"));
  if (run.contains("stopped")) row["error"] = run["stopped"].value("error", std::string());
  row["frames"] = At(run, {"counts", "frames"});
  row["wall_time_s"] = At(run, {"wall_time_s"});
  if (row["frames"].is_number() && row["wall_time_s"].is_number())
    row["frames_per_s"] = row["frames"].get<double>() / std::max(row["wall_time_s"].get<double>(), 1e-9);
  row["loops_committed"] = At(run, {"loop", "loop_edges"});
  row["map_points"] = At(run, {"map", "points"});
  row["ate_m"] = At(run, {"metrics", "ate_se3_m", "rmse"});
  Try(row, "trajectory", [&] { AddTrajectory(dir, row); });
  Try(row, "frames.csv", [&] { AddFrames(dir, row); });
  Try(row, "map.ply", [&] { AddMap(dir, row); });
  if (options.thumbnails) Try(row, "thumbnails", [&] { AddThumbnails(plan, log, row); });
  return row;
}

nlohmann::json SummarizeBatch(const fs::path& dir, const SummaryOptions& options) {
  const BatchPlan plan = ReadPlan(dir);
  nlohmann::json rows = nlohmann::json::array();
  std::map<std::string, int> counts;
  for (const BatchLog& log : plan.logs) {
    rows.push_back(SummarizeLog(plan, log, options));
    ++counts[rows.back()["status"].get<std::string>()];
  }
  const nlohmann::json batch = {{"batch_folder", plan.out.string()}, {"logs", rows}, {"counts", counts}};
  results::WriteFileAtomic(plan.out / kBatchJson,
                           batch.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  results::WriteFileAtomic(plan.out / kBatchHtml, BatchHtml(batch));
  return batch;
}

}  // namespace pgff::batch
