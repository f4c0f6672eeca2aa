// `pgff report DIR`: every figure the results folder has data for, plus report.html (summary table and a
// caption per figure) that reads offline from relative paths.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pgff::render {

struct ReportOptions {
  std::optional<std::filesystem::path> gt;  ///< ground truth (TUM or KITTI) instead of the one the run names
  std::filesystem::path out_dir;            ///< empty = RUN_DIR/report
  int supersample = 2;
  bool quiet = false;  ///< no per-figure lines on stdout
};

struct ReportSummary {
  std::filesystem::path html;
  std::vector<std::string> figures;                          ///< rendered, in report order
  std::vector<std::pair<std::string, std::string>> skipped;  ///< (figure, what data was missing)
};

/// Renders the figures into out_dir and writes out_dir/report.html. A figure that fails to render is listed
/// as skipped with the reason; the report is still written. Throws pgff::InputError when run_dir is not a
/// results folder, pgff::RuntimeError when report.html cannot be written.
ReportSummary WriteReport(const std::filesystem::path& run_dir, const ReportOptions& options = {});

/// Text for HTML element content and attribute values: < > & " escaped (report.html, batch.html).
std::string HtmlEscape(const std::string& text);

}  // namespace pgff::render
