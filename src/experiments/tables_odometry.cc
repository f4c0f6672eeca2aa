// Tables 3, 5 (+5b), 7 and 9: odometry accuracy, per sequence, ablation, NEES.
#include <fmt/format.h>

#include <cmath>

#include "aggregate.h"

namespace pgff::experiments::internal {

namespace {

struct Dataset {
  std::string name;
  std::vector<std::string> types;
};

const std::vector<Dataset>& Datasets() {
  static const std::vector<Dataset> datasets = {{"sim (corridor/open/mixed)", {"corridor", "open", "mixed"}},
                                                {"sim (KITTI trajectories)", {"kitti"}}};
  return datasets;
}

const std::vector<std::string>& OdometryTypes() {
  static const std::vector<std::string> types = {"corridor", "open", "mixed", "kitti"};
  return types;
}

// (mean x - mean y) / mean y over the pairs: the relative change of the method against the reference.
nlohmann::json RelativeChange(const Paired& p) {
  if (p.x.empty()) return nullptr;
  return Num((Mean(p.x) - Mean(p.y)) / Mean(p.y));
}

std::string RpeNote() {
  return "RPE over Δ = path length / 4 (1 m to 100 m; run.json rpe_delta_m): translation as % of Δ, rotation "
         "in "
         "deg per 100 m (the mean rotation error over Δ scaled to 100 m). The paper's Δ is 100 m.";
}

}  // namespace

Table BuildTable3(const BenchData& data) {
  Table t;
  t.id = "table3_odometry";
  t.title = fmt::format("Table 3. Odometry accuracy (mean ± std over {} runs)", data.suite.runs);
  t.columns = {TextColumn("dataset", "Dataset"),
               TextColumn("method", "Method"),
               TextColumn("label", "Variant"),
               NumberColumn("ate_m", "ATE (m)", 4, CellKind::kMeanStd),
               NumberColumn("rpe_t_percent", "RPE t (%)", 2, CellKind::kMeanStd),
               NumberColumn("rpe_r_deg_per_100m", "RPE r (°/100 m)", 2, CellKind::kMeanStd),
               TextColumn("runs", "Cells"),
               NumberColumn("p_ate", "p (ATE vs " + data.suite.reference_method + ")", 3, CellKind::kPValue),
               NumberColumn("n_pairs", "n", 0, CellKind::kInt)};
  std::vector<std::string> problems;
  for (const Dataset& d : Datasets()) {
    const auto sequences = SequencesOfTypes(data.suite, d.types);
    if (sequences.empty()) continue;
    for (const MethodSpec* m : MethodsOfPurpose(data.suite, "odometry")) {
      const Cells ate = Collect(data, m->name, sequences, &RunRecord::ate_m);
      nlohmann::json row = {
          {"dataset", fmt::format("{} ({} seq.)", d.name, sequences.size())},
          {"method", m->name},
          {"label", m->label},
          {"ate_m", RunMeansCell(ate)},
          {"rpe_t_percent",
           RunMeansCell(Collect(data, m->name, sequences, &RunRecord::rpe_translation_percent))},
          {"rpe_r_deg_per_100m",
           RunMeansCell(Collect(data, m->name, sequences, &RunRecord::rpe_rotation_deg_per_100m))},
          {"runs", RunsCell(ate)}};
      if (m->name != data.suite.reference_method && FindMethod(data.suite, data.suite.reference_method)) {
        const Paired p = Pair(data, m->name, data.suite.reference_method, sequences, &RunRecord::ate_m);
        row["p_ate"] = PValue(p);
        row["n_pairs"] = p.x.size();
      }
      t.rows.push_back(row);
      problems.insert(problems.end(), ate.problems.begin(), ate.problems.end());
    }
  }
  t.notes = {
      "ATE: RMSE of the odometry positions after SE(3) Umeyama alignment (before any loop closure; these "
      "runs "
      "use --loop off). Std: sample std over runs of each run's mean over the dataset's sequences.",
      RpeNote(), "Cells: (sequence, run) cells with a value, of those planned."};
  for (const std::string& n : StatisticsNotes(data))
    t.notes.push_back(n + " The paper's Table 4 is the p column.");
  for (const std::string& n : RepeatNotes(data, "odometry")) t.notes.push_back(n);
  for (const std::string& n : ProblemNotes(problems)) t.notes.push_back(n);
  return t;
}

Table BuildTable5(const BenchData& data) {
  Table t;
  t.id = "table5_per_sequence";
  t.title =
      fmt::format("Table 5. ATE (m) per sequence, mean over {} runs, by environment type", data.suite.runs);
  t.columns = {TextColumn("type", "Type"), TextColumn("sequence", "Seq."),
               NumberColumn("dist_m", "Dist. (m)", 0)};
  const auto methods = MethodsOfPurpose(data.suite, "odometry");
  for (const MethodSpec* m : methods) t.columns.push_back(NumberColumn(m->name, m->name, 4));
  std::vector<std::string> problems;
  for (const std::string& type : OdometryTypes()) {
    const auto sequences = SequencesOfTypes(data.suite, {type});
    if (sequences.empty()) continue;
    std::map<std::string, std::vector<double>> sequence_means;
    for (const SequenceSpec* s : sequences) {
      nlohmann::json row = {{"type", type}, {"sequence", s->name}};
      std::vector<double> lengths;
      for (const MethodSpec* m : methods) {
        const Cells ate = Collect(data, m->name, {s}, &RunRecord::ate_m);
        row[m->name] = ate.values.empty() ? nlohmann::json(NoValueText(ate)) : Num(Mean(ate.values));
        if (!ate.values.empty()) sequence_means[m->name].push_back(Mean(ate.values));
        const Cells length = Collect(data, m->name, {s}, &RunRecord::path_length_m);
        lengths.insert(lengths.end(), length.values.begin(), length.values.end());
        problems.insert(problems.end(), ate.problems.begin(), ate.problems.end());
      }
      row["dist_m"] = Num(Median(lengths));  // the ground truth's length: the same in every run
      t.rows.push_back(row);
    }
    nlohmann::json mean_row = {{"type", type}, {"sequence", "mean"}};
    for (const MethodSpec* m : methods) mean_row[m->name] = Num(Mean(sequence_means[m->name]));
    t.rows.push_back(mean_row);
  }
  t.notes = {"Mean row: the mean of the sequences' means. Dist.: length of the ground-truth path.",
             "p-values per environment type: Table 5b."};
  for (const std::string& n : ProblemNotes(problems)) t.notes.push_back(n);
  return t;
}

Table BuildTable5b(const BenchData& data) {
  Table t;
  t.id = "table5b_pvalues";
  t.title = "Table 5b. Wilcoxon p of ATE against " + data.suite.reference_method + " per environment type";
  t.columns = {TextColumn("type", "Type"),
               TextColumn("method", "Method"),
               NumberColumn("n_pairs", "n", 0, CellKind::kInt),
               NumberColumn("ate_method_m", "ATE method (m)", 4),
               NumberColumn("ate_reference_m", "ATE " + data.suite.reference_method + " (m)", 4),
               NumberColumn("delta_ate", "ΔATE of " + data.suite.reference_method, 1, CellKind::kPercent),
               NumberColumn("p_ate", "p", 3, CellKind::kPValue)};
  if (!FindMethod(data.suite, data.suite.reference_method)) return t;
  for (const std::string& type : OdometryTypes()) {
    const auto sequences = SequencesOfTypes(data.suite, {type});
    if (sequences.empty()) continue;
    for (const MethodSpec* m : MethodsOfPurpose(data.suite, "odometry")) {
      if (m->name == data.suite.reference_method) continue;
      const Paired p = Pair(data, m->name, data.suite.reference_method, sequences, &RunRecord::ate_m);
      // ΔATE of the reference against the method, as the paper quotes "PGFF improves X% over FAST-LIO2".
      const Paired reversed{p.y, p.x};
      t.rows.push_back({{"type", type},
                        {"method", m->name},
                        {"n_pairs", p.x.size()},
                        {"ate_method_m", Num(Mean(p.x))},
                        {"ate_reference_m", Num(Mean(p.y))},
                        {"delta_ate", RelativeChange(reversed)},
                        {"p_ate", PValue(p)}});
    }
  }
  t.notes = {"ΔATE of " + data.suite.reference_method + ": (ATE of " + data.suite.reference_method +
             " - ATE of the method) / ATE of the method over the same pairs; negative when " +
             data.suite.reference_method +
             " is better (the paper's \"36% over FAST-LIO2 in corridors\" is -36%)."};
  for (const std::string& n : StatisticsNotes(data)) t.notes.push_back(n);
  return t;
}

Table BuildTable7(const BenchData& data) {
  Table t;
  const std::string& ref = data.suite.reference_method;
  t.id = "table7_ablation";
  t.title = "Table 7. Component ablation (ΔATE against full " + ref + ")";
  t.columns = {TextColumn("variant", "Variant"),
               TextColumn("method", "Method"),
               TextColumn("sequences", "Sequences"),
               NumberColumn("ate_m", "ATE (m)", 4, CellKind::kMeanStd),
               NumberColumn("delta_ate", "ΔATE", 1, CellKind::kPercent),
               NumberColumn("rpe_t_percent", "RPE t (%)", 2, CellKind::kMeanStd),
               NumberColumn("rpe_r_deg_per_100m", "RPE r (°/100 m)", 2, CellKind::kMeanStd),
               NumberColumn("p_ate", "p", 3, CellKind::kPValue),
               NumberColumn("n_pairs", "n", 0, CellKind::kInt)};
  const auto odometry = SequencesOfTypes(data.suite, OdometryTypes());
  std::vector<std::string> problems;
  const auto add = [&](const MethodSpec& m, const std::string& label,
                       const std::vector<const SequenceSpec*>& seqs, const std::string& against, Metric ate,
                       Metric rpe_t, Metric rpe_r) {
    const Cells cells = Collect(data, m.name, seqs, ate);
    nlohmann::json row = {{"variant", label},
                          {"method", m.name},
                          {"sequences", fmt::format("{} ({})", seqs.front()->purpose, seqs.size())},
                          {"ate_m", RunMeansCell(cells)},
                          {"rpe_t_percent", RunMeansCell(Collect(data, m.name, seqs, rpe_t))},
                          {"rpe_r_deg_per_100m", RunMeansCell(Collect(data, m.name, seqs, rpe_r))}};
    if (m.name != against && FindMethod(data.suite, against)) {
      const Paired p = Pair(data, m.name, against, seqs, ate);
      row["delta_ate"] = RelativeChange(p);
      row["p_ate"] = PValue(p);
      row["n_pairs"] = p.x.size();
    }
    t.rows.push_back(row);
    problems.insert(problems.end(), cells.problems.begin(), cells.problems.end());
  };
  const std::vector<std::pair<std::string, std::string>> variants = {
      {ref, "Full " + ref},
      {"pgff-no-surprise", "w/o geometric surprise"},
      {"pgff-no-particles", "w/o particle weighting"},
      {"pgff-no-coupling", "w/o bidirectional coupling"}};
  if (!odometry.empty()) {
    for (const auto& [name, label] : variants) {
      if (const MethodSpec* m = FindMethod(data.suite, name))
        add(*m, label, odometry, ref, &RunRecord::ate_m, &RunRecord::rpe_translation_percent,
            &RunRecord::rpe_rotation_deg_per_100m);
    }
  }
  const auto campus = SequencesOfTypes(data.suite, {"campus"});
  const MethodSpec* deferred = FindMethod(data.suite, "loop-deferred");
  const MethodSpec* immediate = FindMethod(data.suite, "loop-immediate");
  if (!campus.empty() && deferred && immediate) {
    const std::string odo = data.suite.loop_odometry_method;
    add(*deferred, fmt::format("{} + deferred loop closure (campus)", odo), campus, deferred->name,
        &RunRecord::ate_final_m, &RunRecord::rpe_translation_final_percent,
        &RunRecord::rpe_rotation_final_deg_per_100m);
    add(*immediate, "w/o multi-hypothesis loop closure (immediate commitment)", campus, deferred->name,
        &RunRecord::ate_final_m, &RunRecord::rpe_translation_final_percent,
        &RunRecord::rpe_rotation_final_deg_per_100m);
  }
  if (!odometry.empty()) {
    if (const MethodSpec* m = FindMethod(data.suite, "uniform"))
      add(*m, "uniform weights (baseline)", odometry, ref, &RunRecord::ate_m,
          &RunRecord::rpe_translation_percent, &RunRecord::rpe_rotation_deg_per_100m);
  }
  if (t.rows.size() < 2) t.rows.clear();  // nothing to compare
  t.notes = {
      "ΔATE: (mean ATE of the variant - mean ATE of full " + ref + ") / mean ATE of full " + ref +
          " over the paired (sequence, run) cells; the loop-closure rows "
          "compare immediate with deferred commitment on the campus sequences, ATE after loop closure.",
      RpeNote()};
  for (const std::string& n : StatisticsNotes(data)) t.notes.push_back(n);
  for (const std::string& n : ProblemNotes(problems)) t.notes.push_back(n);
  return t;
}

Table BuildTable9(const BenchData& data) {
  Table t;
  t.id = "table9_nees";
  t.title = "Table 9. Pose NEES in the world frame (ideal 6.0 for a 6-DoF pose)";
  t.columns = {TextColumn("method", "Method")};
  std::vector<std::string> types;
  for (const std::string& type : OdometryTypes()) {
    if (!SequencesOfTypes(data.suite, {type}).empty()) {
      types.push_back(type);
      t.columns.push_back(NumberColumn(type, type, 1));
    }
  }
  if (types.empty()) return t;
  t.columns.push_back(NumberColumn("all_mean", "all (mean)", 1));
  t.columns.push_back(NumberColumn("all_median", "all (median)", 1));
  t.columns.push_back(NumberColumn("abs_mean_minus_6", "|mean - 6|", 1));
  t.columns.push_back(NumberColumn("filter_all_mean", "filter P alone, all (mean)", 0));
  std::vector<std::string> problems;
  for (const MethodSpec* m : MethodsOfPurpose(data.suite, "odometry")) {
    nlohmann::json row = nlohmann::json::object({{"method", m->name}});  // one pair: not an array
    for (const std::string& type : types) {
      const Cells c = Collect(data, m->name, SequencesOfTypes(data.suite, {type}), &RunRecord::nees_world);
      row[type] = c.values.empty() ? nlohmann::json(NoValueText(c)) : Num(Mean(c.values));
    }
    const Cells all = Collect(data, m->name, SequencesOfTypes(data.suite, types), &RunRecord::nees_world);
    row["all_mean"] = Num(Mean(all.values));
    row["all_median"] = Num(Median(all.values));
    row["abs_mean_minus_6"] = Num(std::abs(Mean(all.values) - 6.0));
    const Cells filter = Collect(data, m->name, SequencesOfTypes(data.suite, types), &RunRecord::nees);
    row["filter_all_mean"] = Num(Mean(filter.values));
    problems.insert(problems.end(), all.problems.begin(), all.problems.end());
    t.rows.push_back(row);
  }
  t.notes = {
      "NEES: run.json's nees_world_mean, the mean over the frames of e^T W^-1 e with e the 6-DoF pose error "
      "of the odometry from its start and W = P + C + D: the filter's pose covariance P plus the error of "
      "the map it registers against, the first pose's tilt C and a random-walk drift D per distance "
      "(section drift_model, src/eval/drift_covariance.h; `pgff run` computes it, src/cli/run_metrics.cc). "
      "Each cell is the mean over the (sequence, run) cells of that type; the median column shows how far a "
      "few runs pull the mean.",
      "The default drift_model rates were fitted (`pgff eval drift-fit`) on the uniform runs of the "
      "paper-sim "
      "suite's corridor-s1, open-s1 and mixed-s1: in that suite those three are training data, the other "
      "sequences held out.",
      "\"filter P alone\" is run.json's nees_pose_mean, against P only, as FAST-LIO2 reports it: a "
      "map-relative filter's P does not include the map's own error, so it is far above 6 whatever the "
      "weighting."};
  for (const std::string& n : ProblemNotes(problems)) t.notes.push_back(n);
  return t;
}

}  // namespace pgff::experiments::internal
