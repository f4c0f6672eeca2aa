#include "pgff/render/report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>

#include "figure_common.h"
#include "pgff/common/error.h"

namespace pgff::render {

namespace fs = std::filesystem;

namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const nlohmann::json* Find(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  const nlohmann::json* node = &j;
  for (const char* k : keys) {
    if (!node->is_object() || !node->contains(k)) return nullptr;
    node = &(*node)[k];
  }
  return node;
}

std::string Text(const nlohmann::json* v) {
  if (v == nullptr || v->is_null()) return "";
  if (v->is_string()) return v->get<std::string>();
  if (v->is_number_float()) return fmt::format("{:.6g}", v->get<double>());
  return v->dump();
}

using Rows = std::vector<std::pair<std::string, std::string>>;

Rows SummaryRows(const results::ResultsFolder& f) {
  Rows rows;
  auto add = [&rows](const std::string& k, const std::string& v) {
    if (!v.empty()) rows.emplace_back(k, v);
  };
  const nlohmann::json& run = f.run;
  const std::string format = Text(Find(run, {"input", "format"}));
  add("input", format.empty() ? Text(Find(run, {"input", "path"}))
                              : fmt::format("{} ({})", Text(Find(run, {"input", "path"})), format));
  add("method", Text(Find(run, {"method"})));
  add("mode", Text(Find(run, {"mode"})));
  add("ablation", Text(Find(run, {"ablation"})));
  const std::string frames = Text(Find(run, {"counts", "frames"}));
  const std::string no_pose = Text(Find(run, {"counts", "frames_without_pose"}));
  if (!frames.empty()) {
    add("frames",
        frames + (no_pose.empty() || no_pose == "0" ? "" : fmt::format(" ({} without a pose)", no_pose)));
  } else if (f.frames) {
    add("frames", std::to_string(f.frames->rows));
  }
  if (!f.trajectory.Empty()) {
    add("distance", detail::FormatMetres(f.trajectory.PathLengthM()));
    if (f.trajectory.HasStamps()) {
      add("sequence duration",
          fmt::format("{:.1f} s", (f.trajectory.stamps_ns.back() - f.trajectory.stamps_ns.front()) * 1e-9));
    }
  }
  if (const nlohmann::json* wall = Find(run, {"wall_time_s"}); wall && wall->is_number()) {
    std::string s = fmt::format("{:.1f} s", wall->get<double>());
    if (f.frames && wall->get<double>() > 0)
      s += fmt::format(" ({:.1f} frames/s)", f.frames->rows / wall->get<double>());
    add("processing time", s);
  }
  add("seed", Text(Find(run, {"seed"})));
  add("threads", Text(Find(run, {"threads"})));
  if (const nlohmann::json* ate = Find(run, {"metrics", "ate_se3_m", "rmse"})) {
    add("ATE RMSE (SE(3))", detail::FormatMetres(ate->get<double>()));
  } else if (f.ground_truth) {
    const detail::AlignedEstimate a = detail::AlignToGroundTruth(f.trajectory, f.ground_truth);
    double s = 0;
    std::size_t n = 0;
    for (double e : a.error_m) {
      if (std::isfinite(e)) {
        s += e * e;
        ++n;
      }
    }
    if (n) add("ATE RMSE (SE(3))", detail::FormatMetres(std::sqrt(s / n)) + " (computed by the report)");
  }
  if (const nlohmann::json* rpe = Find(run, {"metrics", "rpe_translation_m", "rmse"})) {
    add("RPE translation RMSE", fmt::format("{} per {} m", detail::FormatMetres(rpe->get<double>()),
                                            Text(Find(run, {"metrics", "rpe_delta_m"}))));
  }
  if (const nlohmann::json* d = Find(run, {"metrics", "drift_percent"}))
    add("drift", fmt::format("{:.3f} %", d->get<double>()));
  if (const nlohmann::json* n = Find(run, {"metrics", "nees_pose_mean"}))
    add("pose NEES (mean)", fmt::format("{:.2f}", n->get<double>()));
  if (!f.ground_truth_path.empty()) add("ground truth", f.ground_truth_path.string());
  if (f.loops) {
    std::map<std::string, int> counts;
    for (const results::LoopRecord& r : *f.loops) ++counts[r.status];
    std::string s = fmt::format("{} hypotheses", f.loops->size());
    for (const auto& [status, n] : counts) s += fmt::format(", {} {}", n, status);
    add("loop closure", s);
  } else {
    add("loop closure", Text(Find(run, {"loop"})));
  }
  add("pgff version", Text(Find(run, {"pgff_version"})));
  if (const nlohmann::json* cl = Find(run, {"command_line"}); cl && cl->is_array()) {
    std::vector<std::string> words;
    for (const auto& a : *cl) words.push_back(Text(&a));
    add("command line", fmt::format("{}", fmt::join(words, " ")));
  }
  return rows;
}

}  // namespace

ReportSummary WriteReport(const fs::path& run_dir, const ReportOptions& options) {
  const results::ResultsFolder folder = results::LoadResultsFolder(run_dir, options.gt);
  const fs::path out_dir = options.out_dir.empty() ? run_dir / results::kReportDir : options.out_dir;
  fs::create_directories(out_dir);
  ReportSummary summary;
  std::vector<std::pair<FigureInfo, FigureResult>> drawn;
  FigureOptions figure_options;
  figure_options.supersample = options.supersample;
  for (const FigureInfo& info : Figures()) {
    const std::string missing = MissingData(info.name, folder);
    if (!missing.empty()) {
      summary.skipped.emplace_back(info.name, missing);
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      FigureResult r = RenderFigure(info.name, folder, out_dir / (info.name + ".png"), figure_options);
      drawn.emplace_back(info, std::move(r));
      summary.figures.push_back(info.name);
      if (!options.quiet) {
        fmt::print("pgff report: {} ({:.1f} s)\n", info.name,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
    } catch (const std::exception& e) {
      summary.skipped.emplace_back(info.name, fmt::format("failed: {}", e.what()));
    }
  }

  std::string html = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>pgff report</title>
<style>
body { font-family: "DejaVu Sans", sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin-bottom: 2em; }
td, th { padding: 4px 12px; border-bottom: 1px solid #ddd; text-align: left; vertical-align: top; }
th { color: #555; font-weight: normal; white-space: nowrap; }
figure { margin: 0 0 2.5em 0; }
figure img { width: 100%; border: 1px solid #ddd; }
figcaption { margin-top: 0.4em; line-height: 1.4; }
.skipped { color: #777; }
</style></head><body>
)";
  html += fmt::format("<h1>pgff report: {}</h1>\n<table id=\"summary\">\n", Escape(folder.name));
  for (const auto& [k, v] : SummaryRows(folder)) {
    html += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", Escape(k), Escape(v));
  }
  html += "</table>\n";
  for (const std::string& w : folder.warnings)
    html += fmt::format("<p class=\"skipped\">warning: {}</p>\n", Escape(w));
  int number = 0;
  for (const auto& [info, r] : drawn) {
    html += fmt::format(
        "<figure id=\"{0}\"><img src=\"{1}\" alt=\"{2}\">\n<figcaption><b>Figure {3}: {2}.</b> "
        "{4}</figcaption></figure>\n",
        info.name, Escape(r.path.filename().string()), Escape(info.title), ++number, Escape(r.caption));
  }
  if (!summary.skipped.empty()) {
    html += "<h2>Not drawn</h2>\n<ul class=\"skipped\">\n";
    for (const auto& [name, why] : summary.skipped)
      html += fmt::format("<li>{}: {}</li>\n", name, Escape(why));
    html += "</ul>\n";
  }
  html += "</body></html>\n";
  summary.html = out_dir / results::kReportHtml;
  std::ofstream out(summary.html);
  out << html;
  if (!out) throw RuntimeError(fmt::format("{}: cannot write", summary.html.string()));
  return summary;
}

}  // namespace pgff::render
