// The aggregation of bench folders into the paper's tables, on fake run folders with known values.
#include "pgff/experiments/tables.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pgff/common/error.h"
#include "shared_data.h"
#include "synthetic_bench.h"

namespace pgff::experiments {
namespace {

namespace fs = std::filesystem;
using test::FakeRun;

constexpr double kTol = 1e-9;

const Table& Find(const std::vector<Table>& tables, const std::string& id) {
  for (const Table& t : tables)
    if (t.id == id) return t;
  ADD_FAILURE() << "no table " << id;
  static const Table empty;
  return empty;
}

// A copy, so that a missing key reads as null.
nlohmann::json Row(const Table& t, const std::string& key, const std::string& value,
                   const std::string& key2 = "", const std::string& value2 = "") {
  for (const nlohmann::json& r : t.rows) {
    if (r.value(key, "") == value && (key2.empty() || r.value(key2, "") == value2)) return r;
  }
  ADD_FAILURE() << t.id << ": no row " << key << "=" << value << " " << key2 << "=" << value2;
  return nlohmann::json::object();
}

bool AnyNoteContains(const Table& t, const std::string& text) {
  for (const std::string& n : t.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

// corridor-a, corridor-b, open-a (odometry), campus-a (loops); uniform (deterministic), pgff,
// pgff-no-surprise, loop-immediate (deterministic), loop-deferred; 2 runs.
SuiteSpec SmallSuite() {
  SuiteSpec s;
  s.name = "test";
  s.runs = 2;
  s.sequences = {test::FakeSequence("corridor-a", "corridor"), test::FakeSequence("corridor-b", "corridor"),
                 test::FakeSequence("open-a", "open"), test::FakeSequence("campus-a", "campus")};
  for (const MethodSpec& m : MethodCatalogue("pgff")) {
    if (m.name == "uniform" || m.name == "pgff" || m.name == "pgff-no-surprise" || m.purpose == "loops")
      s.methods.push_back(m);
  }
  for (MethodSpec& m : s.methods) {
    if (m.name == "loop-immediate") m.deterministic = true;
  }
  s.loop_odometry_method = "pgff";
  s.report_sequence = "corridor-a";
  return s;
}

FakeRun Ate(double ate, double drift = 1.0, double nees = 7.0) {
  FakeRun r;
  r.ate_m = ate;
  r.drift_percent = drift;
  r.nees_world = nees;
  r.nees = 1000.0 * nees;
  r.trajectory = "traj " + std::to_string(ate) + "\n";
  return r;
}

FakeRun Loops(int tp, int fp, int events, int found, double ate_final) {
  FakeRun r = Ate(5.0);
  r.loops = true;
  r.tp = tp;
  r.fp = fp;
  r.events = events;
  r.found = found;
  r.ate_final_m = ate_final;
  r.active_hypotheses = 1.5;
  r.seconds_to_commit = 4.0;
  r.trajectory = "loops " + std::to_string(tp) + "\n";
  return r;
}

// pgff ATE: corridor-a 1.0 / 1.2, corridor-b 2.0 / 2.2, open-a 0.5 / 0.7 (run0 / run1); uniform 1.5, 3.0,
// 0.65 (one run, and its repeat on corridor-a); pgff-no-surprise = pgff + 0.1.
fs::path WriteSmallBench(const std::string& name) {
  const fs::path out = test::MakeTempDir(name);
  test::WriteSuite(out, SmallSuite());
  const std::vector<std::pair<std::string, std::vector<double>>> pgff = {
      {"corridor-a", {1.0, 1.2}}, {"corridor-b", {2.0, 2.2}}, {"open-a", {0.5, 0.7}}};
  const std::map<std::string, double> uniform = {{"corridor-a", 1.5}, {"corridor-b", 3.0}, {"open-a", 0.65}};
  for (const auto& [seq, ates] : pgff) {
    for (int r = 0; r < 2; ++r) {
      FakeRun run = Ate(ates[r]);
      if (seq == "corridor-a" && r == 0) {  // one init frame (no update) and three updates
        run.frames = {{0, 0, 0, 0, 0, 0, 1000.0, 0},
                      {3, 0.5, 2, 1, 10, 3, 10.0, 100},
                      {2, 0.5, 2, 1, 10, 3, 20.0, 300},
                      {4, 0.5, 2, 1, 10, 3, 30.0, 200}};
      }
      test::WriteFakeRun(out, seq, "pgff", r, run);
      test::WriteFakeRun(out, seq, "pgff-no-surprise", r, Ate(ates[r] + 0.1));
    }
    test::WriteFakeRun(out, seq, "uniform", 0, Ate(uniform.at(seq), 2.0, 12.0));
  }
  test::WriteFakeRun(out, "corridor-a", "uniform", 1, Ate(1.5, 2.0, 12.0));  // the repeat: identical
  test::WriteFakeRun(out, "campus-a", "loop-immediate", 0, Loops(3, 2, 4, 3, 4.0));
  test::WriteFakeRun(out, "campus-a", "loop-immediate", 1, Loops(3, 2, 4, 3, 4.0));
  test::WriteFakeRun(out, "campus-a", "loop-deferred", 0, Loops(3, 0, 4, 3, 2.0));
  test::WriteFakeRun(out, "campus-a", "loop-deferred", 1, Loops(2, 0, 4, 2, 3.0));
  return out;
}

TEST(BenchTables, Table3MeanStdOverRunsAndWilcoxonAgainstPgff) {
  const BenchData data = LoadBench(WriteSmallBench("bench_tables_t3"));
  const std::vector<Table> tables = BuildTables(data);
  const Table& t = Find(tables, "table3_odometry");
  nlohmann::json pgff = Row(t, "method", "pgff");
  // Per-run means over the three sequences: 3.5 / 3 and 4.1 / 3.
  EXPECT_NEAR(pgff["ate_m"]["mean"].get<double>(), (3.5 / 3 + 4.1 / 3) / 2, kTol);
  EXPECT_NEAR(pgff["ate_m"]["std"].get<double>(), std::abs(4.1 / 3 - 3.5 / 3) / std::sqrt(2.0), kTol);
  EXPECT_TRUE(pgff["p_ate"].is_null());
  nlohmann::json uniform = Row(t, "method", "uniform");
  EXPECT_NEAR(uniform["ate_m"]["mean"].get<double>(), (1.5 + 3.0 + 0.65) / 3, kTol);
  EXPECT_NEAR(uniform["ate_m"]["std"].get<double>(), 0.0, kTol);  // its one run stands for both
  EXPECT_NEAR(uniform["rpe_t_percent"]["mean"].get<double>(), 2.0, kTol);
  EXPECT_NEAR(uniform["rpe_r_deg_per_100m"]["mean"].get<double>(), 0.5 / 20.0 * 100.0, kTol);
  // d = 0.5, 0.3, 1.0, 0.8, 0.15, -0.05: only the smallest is negative, T- = 1, exact p = 2 * 2 / 64.
  EXPECT_EQ(uniform["n_pairs"].get<int>(), 6);
  EXPECT_NEAR(uniform["p_ate"].get<double>(), 4.0 / 64.0, kTol);
  // pgff-no-surprise - pgff = 0.1 everywhere: six tied ranks 3.5, T+ = 21, E = 10.5, Var = 6 * 3.5^2 / 4.
  nlohmann::json ablation = Row(t, "method", "pgff-no-surprise");
  EXPECT_NEAR(ablation["p_ate"].get<double>(), std::erfc(10.5 / std::sqrt(18.375) / std::sqrt(2.0)), 1e-12);
  EXPECT_TRUE(AnyNoteContains(t, "uniform draws no random numbers"));
  EXPECT_TRUE(AnyNoteContains(t, "byte-identical"));
  EXPECT_EQ(t.rows.size(), 3u);  // no KITTI sequences: one dataset
}

TEST(BenchTables, Table5PerSequenceMeansAndTypeMeans) {
  const std::vector<Table> tables = BuildTables(LoadBench(WriteSmallBench("bench_tables_t5")));
  const Table& t = Find(tables, "table5_per_sequence");
  EXPECT_NEAR(Row(t, "sequence", "corridor-a")["pgff"].get<double>(), 1.1, kTol);
  EXPECT_NEAR(Row(t, "sequence", "corridor-a")["uniform"].get<double>(), 1.5, kTol);
  EXPECT_NEAR(Row(t, "sequence", "corridor-a")["dist_m"].get<double>(), 80.0, kTol);
  EXPECT_NEAR(Row(t, "type", "corridor", "sequence", "mean")["pgff"].get<double>(), 1.6, kTol);
  EXPECT_NEAR(Row(t, "type", "corridor", "sequence", "mean")["uniform"].get<double>(), 2.25, kTol);
  EXPECT_NEAR(Row(t, "type", "open", "sequence", "mean")["pgff-no-surprise"].get<double>(), 0.7, kTol);
  const Table& p = Find(tables, "table5b_pvalues");
  nlohmann::json corridor = Row(p, "type", "corridor", "method", "uniform");
  EXPECT_NEAR(corridor["p_ate"].get<double>(), 2.0 / 16.0, kTol);  // four positive differences
  EXPECT_NEAR(corridor["delta_ate"].get<double>(), (1.6 - 2.25) / 2.25, kTol);
}

TEST(BenchTables, Table6LoopCountsAndRatiosPerStrategy) {
  const std::vector<Table> tables = BuildTables(LoadBench(WriteSmallBench("bench_tables_t6")));
  const Table& t = Find(tables, "table6_loops");
  nlohmann::json immediate = Row(t, "strategy", "immediate", "sequence", "all (1)");
  EXPECT_NEAR(immediate["tp"].get<double>(), 3, kTol);
  EXPECT_NEAR(immediate["fp"].get<double>(), 2, kTol);
  EXPECT_NEAR(immediate["fn"].get<double>(), 1, kTol);
  EXPECT_NEAR(immediate["precision"].get<double>(), 0.6, kTol);
  EXPECT_NEAR(immediate["recall"].get<double>(), 0.75, kTol);
  EXPECT_NEAR(immediate["f1"].get<double>(), 2 * 0.6 * 0.75 / 1.35, kTol);
  nlohmann::json deferred = Row(t, "strategy", "deferred", "sequence", "campus-a");
  EXPECT_NEAR(deferred["tp"].get<double>(), 2.5, kTol);
  EXPECT_NEAR(deferred["fn"].get<double>(), 1.5, kTol);
  EXPECT_NEAR(deferred["precision"].get<double>(), 1.0, kTol);
  EXPECT_NEAR(deferred["recall"].get<double>(), 0.625, kTol);
  EXPECT_NEAR(deferred["f1"].get<double>(), (2 * 0.75 / 1.75 + 2 * 0.5 / 1.5) / 2, kTol);
  EXPECT_NEAR(deferred["active_hypotheses"].get<double>(), 1.5, kTol);
  EXPECT_NEAR(deferred["time_to_commit_s"].get<double>(), 4.0, kTol);
  EXPECT_NEAR(deferred["ate_final_m"].get<double>(), 2.5, kTol);
  // 0.5 ms evidence + 10 keyframes x 4 ms + 20 ms pose graph over the run's single frame.
  EXPECT_NEAR(deferred["hypothesis_ms_per_frame"].get<double>(), 0.5, kTol);
  EXPECT_NEAR(deferred["loop_ms_per_frame"].get<double>(), 0.5 + 10 * 4.0 + 20.0, kTol);
}

TEST(BenchTables, Table7DeltaAteAgainstFullPgff) {
  const std::vector<Table> tables = BuildTables(LoadBench(WriteSmallBench("bench_tables_t7")));
  const Table& t = Find(tables, "table7_ablation");
  EXPECT_NEAR(Row(t, "method", "pgff-no-surprise")["delta_ate"].get<double>(), 0.1 / (7.6 / 6), kTol);
  EXPECT_NEAR(Row(t, "method", "uniform")["delta_ate"].get<double>(),
              ((1.5 + 3.0 + 0.65) / 3) / (7.6 / 6) - 1, kTol);
  // Immediate against deferred commitment, ATE after loop closure: 4.0 vs (2.0 + 3.0) / 2.
  EXPECT_NEAR(Row(t, "method", "loop-immediate")["delta_ate"].get<double>(), 4.0 / 2.5 - 1, kTol);
  EXPECT_TRUE(Row(t, "method", "pgff")["delta_ate"].is_null());
}

TEST(BenchTables, Table8MediansOverUpdateFramesOnly) {
  const std::vector<Table> tables = BuildTables(LoadBench(WriteSmallBench("bench_tables_t8")));
  const Table& t = Find(tables, "table8_runtime");
  nlohmann::json pgff = Row(t, "method", "pgff");
  EXPECT_EQ(pgff["runs"].get<int>(), 6);
  EXPECT_EQ(pgff["frames"].get<int>(), 3 + 5);              // the init frame (1000 ms, no update) is left out
  EXPECT_NEAR(pgff["ms_total"].get<double>(), 16.5, kTol);  // 10, 16.5 x 5, 20, 30
  EXPECT_NEAR(pgff["iterations"]["mean"].get<double>(), (3 + 2 + 4 + 3 * 5) / 8.0, kTol);
  EXPECT_NEAR(pgff["condition_number"].get<double>(), 1000.0, kTol);
  EXPECT_EQ(Row(t, "method", "uniform")["runs"].get<int>(), 4);  // three sequences and the repeat
  EXPECT_NEAR(Row(t, "method", "Δ (pgff - uniform)")["ms_total"].get<double>(), 0.0, kTol);
  for (const Column& c : t.columns) EXPECT_EQ(c.timing, c.key.rfind("ms_", 0) == 0) << c.key;
}

TEST(BenchTables, Table9MeanNeesPerType) {
  const std::vector<Table> tables = BuildTables(LoadBench(WriteSmallBench("bench_tables_t9")));
  const Table& t = Find(tables, "table9_nees");
  EXPECT_NEAR(Row(t, "method", "uniform")["corridor"].get<double>(), 12.0, kTol);
  EXPECT_NEAR(Row(t, "method", "pgff")["all_mean"].get<double>(), 7.0, kTol);
  EXPECT_NEAR(Row(t, "method", "pgff")["abs_mean_minus_6"].get<double>(), 1.0, kTol);
  EXPECT_NEAR(Row(t, "method", "pgff")["filter_all_mean"].get<double>(), 7000.0, kTol);
}

TEST(BenchTables, FailedAndMissingRunsAreShownWithTheirReason) {
  const fs::path out = WriteSmallBench("bench_tables_failed");
  FakeRun failed;
  failed.failure = "input broke at frame 7";
  test::WriteFakeRun(out, "open-a", "pgff", 0, failed);
  test::WriteFakeRun(out, "open-a", "pgff", 1, failed);
  fs::remove_all(out / "runs" / "corridor-b" / "pgff-no-surprise" / "run1");  // not run yet
  const std::vector<Table> tables = BuildTables(LoadBench(out));
  const Table& t5 = Find(tables, "table5_per_sequence");
  EXPECT_EQ(Row(t5, "sequence", "open-a")["pgff"].get<std::string>(), "failed: input broke at frame 7");
  const Table& t3 = Find(tables, "table3_odometry");
  EXPECT_TRUE(AnyNoteContains(t3, "failed: open-a/pgff/run0: input broke at frame 7"));
  EXPECT_EQ(Row(t3, "method", "pgff-no-surprise")["runs"].get<std::string>(), "5/6");
  EXPECT_EQ(Row(t3, "method", "pgff")["n_pairs"], nullptr);          // the reference has no p
  EXPECT_EQ(Row(t3, "method", "uniform")["n_pairs"].get<int>(), 4);  // the open-a pairs are gone
}

TEST(BenchTables, RepeatThatDiffersIsNotReplicated) {
  const fs::path out = WriteSmallBench("bench_tables_repeat");
  test::WriteFakeRun(out, "corridor-a", "uniform", 1, Ate(1.7, 2.0, 12.0));  // not the same trajectory
  const BenchData data = LoadBench(out);
  EXPECT_EQ(data.repeats.at("uniform").result, RepeatCheck::Result::kDifferent);
  const std::vector<Table> tables = BuildTables(data);
  const Table& t3 = Find(tables, "table3_odometry");
  EXPECT_TRUE(AnyNoteContains(t3, "DIFFERED"));
  EXPECT_EQ(Row(t3, "method", "uniform")["runs"].get<std::string>(), "4/6");  // no stand-ins for run1
}

// Determinism: the tables are a function of the folder contents alone (no paths, no clocks).
TEST(BenchTables, TablesArePureFunctionsOfTheFolders) {
  const fs::path a = WriteSmallBench("bench_tables_pure_a");
  const fs::path b = test::MakeTempDir("bench_tables_pure_b");
  fs::copy(a, b, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  WriteTables(a, BuildTables(LoadBench(a)), {"# header"});
  WriteTables(b, BuildTables(LoadBench(b)), {"# header"});
  const auto read = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  EXPECT_EQ(read(a / "tables.md"), read(b / "tables.md"));
  for (const auto& entry : fs::directory_iterator(a / "tables")) {
    EXPECT_EQ(read(entry.path()), read(b / "tables" / entry.path().filename())) << entry.path();
  }
  EXPECT_TRUE(fs::is_regular_file(a / "tables" / "table3_odometry.csv"));
  EXPECT_NE(read(a / "tables.md").find("| pgff |"), std::string::npos);
}

TEST(BenchTables, MissingSuiteJsonIsAnInputError) {
  EXPECT_THROW(LoadBench(test::MakeTempDir("bench_tables_empty")), InputError);
}

}  // namespace
}  // namespace pgff::experiments
