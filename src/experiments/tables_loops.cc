// Table 6: loop closure on the aliased campus, immediate against deferred commitment.
#include <fmt/format.h>

#include <cmath>

#include "aggregate.h"

namespace pgff::experiments::internal {

namespace {

// Loop counts summed over sequences, and the paper's ratios of them (eval/loop_metrics.h conventions:
// precision 1 and recall 0 when nothing was committed; recall over revisit events).
struct LoopTotals {
  double tp = 0, fp = 0, events = 0, found = 0;
  double Precision() const { return tp + fp > 0 ? tp / (tp + fp) : 1.0; }
  double Recall() const { return events > 0 ? found / events : 0.0; }
  double F1() const {
    const double p = Precision(), r = Recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
  }
};

struct RowValues {
  std::vector<double> tp, fp, fn, precision, recall, f1, hyps, t_commit, ate_odometry, ate_final, hyp_ms,
      loop_ms;
  std::vector<std::string> problems;
};

// Run r of the method over `sequences`: the sums when every sequence has a usable record.
bool AddRun(const BenchData& data, const std::string& method,
            const std::vector<const SequenceSpec*>& sequences, int r, RowValues& v) {
  LoopTotals totals;
  std::vector<double> hyps, t_commit, ate_odometry, ate_final, hyp_ms, loop_ms;
  for (const SequenceSpec* s : sequences) {
    const RunRecord* rec = RecordOf(data, s->name, method, r);
    const std::string where = fmt::format("{}/{}/run{}", s->name, method, r);
    if (rec == nullptr || rec->status == RunRecord::Status::kMissing) return false;
    if (rec->status == RunRecord::Status::kFailed || !rec->loops.present) {
      const std::string problem =
          where + ": " + (rec->loops.present || !rec->failure.empty() ? rec->failure : "no eval.json");
      if (std::find(v.problems.begin(), v.problems.end(), problem) == v.problems.end())
        v.problems.push_back(problem);
      return false;
    }
    totals.tp += rec->loops.true_positives;
    totals.fp += rec->loops.false_positives;
    totals.events += rec->loops.events;
    totals.found += rec->loops.events_found;
    hyps.push_back(rec->mean_active_hypotheses);
    if (std::isfinite(rec->mean_seconds_to_commit)) t_commit.push_back(rec->mean_seconds_to_commit);
    ate_odometry.push_back(rec->ate_m);
    ate_final.push_back(rec->ate_final_m);
    hyp_ms.push_back(rec->hypothesis_ms_per_frame);
    loop_ms.push_back(rec->loop_ms_per_frame);
  }
  v.tp.push_back(totals.tp);
  v.fp.push_back(totals.fp);
  v.fn.push_back(totals.events - totals.found);
  v.precision.push_back(totals.Precision());
  v.recall.push_back(totals.Recall());
  v.f1.push_back(totals.F1());
  v.hyps.push_back(Mean(hyps));
  if (!t_commit.empty()) v.t_commit.push_back(Mean(t_commit));
  v.ate_odometry.push_back(Mean(ate_odometry));
  v.ate_final.push_back(Mean(ate_final));
  v.hyp_ms.push_back(Mean(hyp_ms));
  v.loop_ms.push_back(Mean(loop_ms));
  return true;
}

nlohmann::json Row(const BenchData& data, const MethodSpec& m,
                   const std::vector<const SequenceSpec*>& sequences, const std::string& label,
                   std::vector<std::string>& problems) {
  RowValues v;
  int complete = 0;
  for (int r = 0; r < data.suite.runs; ++r) complete += AddRun(data, m.name, sequences, r, v) ? 1 : 0;
  problems.insert(problems.end(), v.problems.begin(), v.problems.end());
  nlohmann::json row = {{"descriptor", "Scan Context"},
                        {"strategy", m.loop},
                        {"method", m.name},
                        {"sequence", label},
                        {"runs", complete}};
  if (complete == 0) {
    row["tp"] = v.problems.empty()
                    ? std::string("not run")
                    : "failed: " + v.problems.front().substr(v.problems.front().find(": ") + 2);
    return row;
  }
  row["tp"] = Mean(v.tp);
  row["fp"] = Mean(v.fp);
  row["fn"] = Mean(v.fn);
  row["precision"] = Num(Mean(v.precision));
  row["recall"] = Num(Mean(v.recall));
  row["f1"] = Num(Mean(v.f1));
  row["active_hypotheses"] = Num(Mean(v.hyps));
  row["time_to_commit_s"] = Num(Mean(v.t_commit));
  row["ate_odometry_m"] = Num(Mean(v.ate_odometry));
  row["ate_final_m"] = Num(Mean(v.ate_final));
  row["hypothesis_ms_per_frame"] = Num(Mean(v.hyp_ms));
  row["loop_ms_per_frame"] = Num(Mean(v.loop_ms));
  return row;
}

}  // namespace

Table BuildTable6(const BenchData& data) {
  Table t;
  t.id = "table6_loops";
  t.title = "Table 6. Loop closure on the aliased campus: immediate vs deferred commitment";
  t.columns = {TextColumn("descriptor", "Descriptor"),
               TextColumn("strategy", "Strategy"),
               TextColumn("sequence", "Sequences"),
               NumberColumn("tp", "TP", 0, CellKind::kInt),
               NumberColumn("fp", "FP", 0, CellKind::kInt),
               NumberColumn("fn", "FN", 0, CellKind::kInt),
               NumberColumn("precision", "Prec.", 3),
               NumberColumn("recall", "Recall", 3),
               NumberColumn("f1", "F1", 3),
               NumberColumn("active_hypotheses", "Active hyp.", 2),
               NumberColumn("time_to_commit_s", "Time to commit (s)", 1),
               NumberColumn("ate_odometry_m", "ATE odometry (m)", 4),
               NumberColumn("ate_final_m", "ATE after loops (m)", 4),
               NumberColumn("runs", "Runs", 0, CellKind::kInt),
               NumberColumn("hypothesis_ms_per_frame", "Hyp. ms/frame", 2, CellKind::kNumber, true),
               NumberColumn("loop_ms_per_frame", "Loop ms/frame", 2, CellKind::kNumber, true)};
  const auto campus = SequencesOfTypes(data.suite, {"campus"});
  if (campus.empty()) return t;
  std::vector<std::string> problems;
  for (const MethodSpec* m : MethodsOfPurpose(data.suite, "loops")) {
    t.rows.push_back(Row(data, *m, campus, fmt::format("all ({})", campus.size()), problems));
    for (const SequenceSpec* s : campus) t.rows.push_back(Row(data, *m, {s}, s->name, problems));
  }
  t.notes = {
      fmt::format("Odometry of these runs: {}. A committed loop is a true positive when its relative pose is "
                  "within 2 m and 5 deg of the ground truth's (`pgff eval run`); FN and recall count revisit "
                  "events of loops_gt.csv; precision is 1 and recall 0 when nothing was committed.",
                  data.suite.loop_odometry_method),
      "TP/FP/FN: sums over the sequences of the row, mean over runs; precision, recall, F1 from each run's "
      "sums, "
      "mean over runs. Active hyp.: mean number of active hypotheses per frame; time to commit: mean time "
      "from a "
      "hypothesis' creation to its commitment (commits only).",
      "Hyp. ms/frame: the hypotheses' evidence update per frame (the paper's 0.53 ms); loop ms/frame: "
      "everything "
      "loop closure costs (evidence, keyframe descriptors and registration, pose graph) over the frames."};
  for (const std::string& n : RepeatNotes(data, "loops")) t.notes.push_back(n);
  for (const std::string& n : ProblemNotes(problems)) t.notes.push_back(n);
  return t;
}

}  // namespace pgff::experiments::internal
