// Table 8: per-module runtime per frame, IEKF iterations and conditioning.
#include <fmt/format.h>

#include <cmath>

#include "aggregate.h"

namespace pgff::experiments::internal {

namespace {

struct Module {
  const char* key;
  const char* header;
  std::vector<double> FrameSeries::*series;
};

const std::vector<Module>& Modules() {
  static const std::vector<Module> modules = {{"ms_imu", "IMU", &FrameSeries::ms_imu},
                                              {"ms_preprocess", "Preprocess", &FrameSeries::ms_preprocess},
                                              {"ms_weights", "Weights", &FrameSeries::ms_weights},
                                              {"ms_update", "IEKF update", &FrameSeries::ms_update},
                                              {"ms_map", "Map update", &FrameSeries::ms_map},
                                              {"ms_total", "Total", &FrameSeries::ms_total}};
  return modules;
}

// Every frame of every run actually made (a deterministic method's single run is not replicated here).
FrameSeries PooledFrames(const BenchData& data, const std::string& method, std::size_t* runs) {
  FrameSeries pooled;
  for (const RunSpec& spec : PlanRuns(data.suite)) {
    if (spec.method != method) continue;
    const RunRecord& r = data.records.at(spec.Key());
    if (r.status != RunRecord::Status::kOk) continue;
    ++*runs;
    for (const Module& m : Modules()) {
      (pooled.*m.series)
          .insert((pooled.*m.series).end(), (r.frames.*m.series).begin(), (r.frames.*m.series).end());
    }
    pooled.iterations.insert(pooled.iterations.end(), r.frames.iterations.begin(), r.frames.iterations.end());
    pooled.condition_number.insert(pooled.condition_number.end(), r.frames.condition_number.begin(),
                                   r.frames.condition_number.end());
  }
  return pooled;
}

}  // namespace

Table BuildTable8(const BenchData& data) {
  Table t;
  t.id = "table8_runtime";
  t.title = "Table 8. Per-frame runtime (median ms over all frames of all runs)";
  t.columns = {TextColumn("method", "Method"), NumberColumn("runs", "Runs", 0, CellKind::kInt),
               NumberColumn("frames", "Frames", 0, CellKind::kInt)};
  for (const Module& m : Modules())
    t.columns.push_back(NumberColumn(m.key, m.header, 2, CellKind::kNumber, true));
  t.columns.push_back(NumberColumn("iterations", "IEKF iterations", 2, CellKind::kMeanStd));
  t.columns.push_back(NumberColumn("condition_number", "Condition no. (median)", 0));
  std::map<std::string, nlohmann::json> by_method;
  for (const MethodSpec* m : MethodsOfPurpose(data.suite, "odometry")) {
    std::size_t runs = 0;
    const FrameSeries f = PooledFrames(data, m->name, &runs);
    nlohmann::json row = {{"method", m->name}, {"runs", runs}, {"frames", f.ms_total.size()}};
    if (f.ms_total.empty()) {
      row["ms_total"] = "no completed run";
    } else {
      for (const Module& mod : Modules()) row[mod.key] = Num(Median(f.*mod.series));
      row["iterations"] = MeanStd(f.iterations);
      row["condition_number"] = Num(Median(f.condition_number));
    }
    by_method[m->name] = row;
    t.rows.push_back(row);
  }
  const std::string& ref = data.suite.reference_method;
  if (by_method.count("uniform") && by_method.count(ref) && by_method[ref].contains("ms_imu") &&
      by_method["uniform"].contains("ms_imu")) {
    nlohmann::json delta = nlohmann::json::object({{"method", fmt::format("Δ ({} - uniform)", ref)}});
    nlohmann::json percent = nlohmann::json::object({{"method", fmt::format("Δ% ({} vs uniform)", ref)}});
    for (const Module& mod : Modules()) {
      const double a = by_method[ref][mod.key].is_number() ? by_method[ref][mod.key].get<double>() : kNaN;
      const double b =
          by_method["uniform"][mod.key].is_number() ? by_method["uniform"][mod.key].get<double>() : kNaN;
      delta[mod.key] = Num(a - b);
      percent[mod.key] =
          b > 0 ? nlohmann::json(fmt::format("{:+.1f}%", 100.0 * (a - b) / b)) : nlohmann::json();
    }
    t.rows.push_back(delta);
    t.rows.push_back(percent);
  }
  t.notes = {
      "Frames with an IEKF update only (the IMU initialisation frames are left out). The total is the median "
      "of the per-frame totals, not the sum of the module medians. Timing columns depend on the machine and "
      "its load; IEKF iterations (mean ± std over frames) and the median condition number of the update's "
      "normal equations do not.",
      "Loop closure time per frame is in Table 6 (the odometry runs use --loop off)."};
  return t;
}

}  // namespace pgff::experiments::internal
