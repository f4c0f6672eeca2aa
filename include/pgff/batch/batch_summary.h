// The batch summary (issue 24): DIR/batch.json and DIR/batch.html, one row per log of the plan, read from
// the run folders (through the results module) and the console logs only, so that the local runner and the
// Slurm summary job (`pgff batch --summarize DIR`) write the same summary.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "pgff/batch/batch_plan.h"

namespace pgff::batch {

struct SummaryOptions {
  /// DIR/thumbnails/<name>.png and <name>_map.png: the trajectory and map figures of each log that has the
  /// data for them.
  bool thumbnails = true;
};

/// One row: name, input, status ("complete", "stopped" = bad input mid-way with the results so far,
/// "failed" = no results, "not run"), error, frames, length_m, duration_s, wall_time_s, frames_per_s,
/// loops_committed, degenerate_frames, map_points, map_residual_m (map_quality.h), ate_m (when run.json has
/// ground-truth metrics), thumbnail (relative path). A number the folder does not give is null.
nlohmann::json SummarizeLog(const BatchPlan& plan, const BatchLog& log, const SummaryOptions& options);

/// Writes DIR/batch.json {"logs": [...rows], "counts": {status: n}} and DIR/batch.html; returns batch.json.
/// InputError when DIR holds no batch plan.
nlohmann::json SummarizeBatch(const std::filesystem::path& dir, const SummaryOptions& options = {});

/// batch.html: the rows as a table sortable by any column (plain JS, no network), thumbnails inline.
std::string BatchHtml(const nlohmann::json& batch);

}  // namespace pgff::batch
