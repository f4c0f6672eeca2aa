// `pgff bench` end to end on a tiny selection of the quick suite (one 5 s corridor walk, uniform and pgff,
// 2 runs): the outputs exist and agree with the run folders, a second invocation resumes without running
// anything, a failing run is recorded and the rest kept, and two suites give identical tables.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "shared_data.h"

namespace pgff {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json ReadJson(const fs::path& p) {
  return nlohmann::json::parse(Read(p));
}

// Runs the binary; returns the exit code, the combined output in *log.
int Pgff(const std::string& args, std::string* log) {
  const fs::path log_file =
      fs::temp_directory_path() / ("pgff_bench_e2e_" + std::to_string(::getpid()) + ".log");
  const std::string command = std::string(PGFF_BINARY) + " " + args + " > " + log_file.string() + " 2>&1";
  const int status = std::system(command.c_str());
  *log = Read(log_file);
  fs::remove(log_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string MinimalBench(const fs::path& out) {
  return "bench --suite quick --sequences corridor --methods uniform,pgff --runs 2 --duration 5 --out " +
         out.string();
}

const nlohmann::json& RowOf(const nlohmann::json& table, const std::string& key, const std::string& value) {
  for (const nlohmann::json& r : table["rows"])
    if (r.value(key, "") == value) return r;
  ADD_FAILURE() << "no row " << key << "=" << value;
  static const nlohmann::json empty = nlohmann::json::object();
  return empty;
}

double RunAte(const fs::path& run_dir) {
  return ReadJson(run_dir / "run.json")["metrics_odometry"]["ate_se3_m"]["rmse"].get<double>();
}

TEST(BenchE2e, MinimalSuiteRunsResumesAndRecordsFailures) {
  const fs::path out = test::MakeTempDir("bench_e2e");
  std::string log;
  ASSERT_EQ(Pgff(MinimalBench(out), &log), 0) << log;
  EXPECT_NE(log.find("4 runs planned, 0 complete (reused), 4 to run"), std::string::npos) << log;
  EXPECT_NE(log.find("ETA"), std::string::npos) << log;
  EXPECT_NE(log.find("total wall time"), std::string::npos) << log;
  const fs::path seq = out / "sequences" / "corridor-s1-15s";
  EXPECT_TRUE(fs::is_regular_file(seq / "manifest.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "sequences" / "corridor-s1-15s.params.json"));
  const fs::path runs = out / "runs" / "corridor-s1-15s";
  for (const char* run : {"uniform/run0", "uniform/run1", "pgff/run0", "pgff/run1"}) {
    EXPECT_EQ(ReadJson(runs / run / "bench_run.json")["status"], "ok") << run;
  }
  EXPECT_EQ(Read(runs / "uniform/run0/trajectory_tum.txt"), Read(runs / "uniform/run1/trajectory_tum.txt"));

  // The tables agree with the run folders (the files hold 6 significant digits).
  const nlohmann::json t3 = ReadJson(out / "tables" / "table3_odometry.json");
  const double pgff_mean = (RunAte(runs / "pgff/run0") + RunAte(runs / "pgff/run1")) / 2;
  const double uniform_ate = RunAte(runs / "uniform/run0");
  EXPECT_NEAR(RowOf(t3, "method", "pgff")["ate_m"]["mean"].get<double>(), pgff_mean, 5e-6 * pgff_mean);
  EXPECT_NEAR(RowOf(t3, "method", "uniform")["ate_m"]["mean"].get<double>(), uniform_ate, 5e-6 * uniform_ate);
  EXPECT_EQ(RowOf(t3, "method", "uniform")["n_pairs"].get<int>(), 2);
  const nlohmann::json t5 = ReadJson(out / "tables" / "table5_per_sequence.json");
  EXPECT_NEAR(RowOf(t5, "sequence", "corridor-s1-15s")["uniform"].get<double>(), uniform_ate,
              5e-6 * uniform_ate);
  const std::string md = Read(out / "tables.md");
  for (const char* text : {"Table 3.", "Table 5.", "Table 8.", "Table 9.", "byte-identical",
                           "runs/corridor-s1-15s/pgff/run0/report/report.html"}) {
    EXPECT_NE(md.find(text), std::string::npos) << text;
  }
  EXPECT_TRUE(fs::is_regular_file(runs / "pgff/run0/report/report.html"));
  const nlohmann::json bench = ReadJson(out / "bench.json");
  EXPECT_EQ(bench["runs_made"].get<int>(), 4);
  EXPECT_GT(bench["wall_time_s"].get<double>(), 0.0);

  // Resume: nothing to do, same tables.
  const std::string t5_csv = Read(out / "tables" / "table5_per_sequence.csv");
  ASSERT_EQ(Pgff(MinimalBench(out), &log), 0) << log;
  EXPECT_NE(log.find("4 complete (reused), 0 to run"), std::string::npos) << log;
  EXPECT_EQ(Read(out / "tables" / "table5_per_sequence.csv"), t5_csv);
  const nlohmann::json resumed = ReadJson(out / "bench.json");
  ASSERT_EQ(resumed["invocations"].size(), 2u);  // the suite's wall time sums both
  EXPECT_EQ(resumed["runs_made"].get<int>(), 0);
  EXPECT_NEAR(resumed["wall_time_s_all_invocations"].get<double>(),
              bench["wall_time_s"].get<double>() + resumed["wall_time_s"].get<double>(), 1e-9);

  // A failing run (a scan of the sequence broken) is recorded with its reason; the others are kept. With
  // --jobs 2 the run is a child process: its error message comes from its log.
  fs::resize_file(seq / "scans" / "000030.bin", 0);
  fs::remove(runs / "pgff/run1/bench_run.json");
  const std::string uniform_marker = Read(runs / "uniform/run0/bench_run.json");
  EXPECT_EQ(Pgff(MinimalBench(out) + " --jobs 2", &log), 1) << log;
  EXPECT_NE(log.find("3 complete (reused), 1 to run"), std::string::npos) << log;
  EXPECT_NE(log.find("FAILED: "), std::string::npos) << log;
  const nlohmann::json marker = ReadJson(runs / "pgff/run1/bench_run.json");
  EXPECT_EQ(marker["status"], "failed");
  EXPECT_NE(marker["failure"].get<std::string>().find("000030.bin"), std::string::npos) << marker.dump();
  EXPECT_EQ(Read(runs / "uniform/run0/bench_run.json"), uniform_marker);
  EXPECT_NE(Read(out / "tables.md").find("failed: corridor-s1-15s/pgff/run1"), std::string::npos);
  EXPECT_NE(Read(runs / "pgff/run1.log").find("000030.bin"), std::string::npos);
  if (!HasFailure()) fs::remove_all(out);  // ~50 MB of sequence
}

// The second suite runs its runs two at a time in child processes (--jobs 2): the tables are the same.
TEST(BenchE2e, TwoRunsOfTheSameSuiteGiveIdenticalTables) {
  const fs::path a = test::MakeTempDir("bench_e2e_a"), b = test::MakeTempDir("bench_e2e_b");
  std::string log;
  ASSERT_EQ(Pgff(MinimalBench(a), &log), 0) << log;
  ASSERT_EQ(Pgff(MinimalBench(b) + " --jobs 2", &log), 0) << log;
  EXPECT_NE(log.find("bench [4/4]"), std::string::npos) << log;
  for (const char* run : {"uniform/run0", "uniform/run1", "pgff/run0", "pgff/run1"}) {
    EXPECT_EQ(Read(a / "runs/corridor-s1-15s" / run / "trajectory_tum.txt"),
              Read(b / "runs/corridor-s1-15s" / run / "trajectory_tum.txt"))
        << run;
    EXPECT_TRUE(fs::is_regular_file(b / "runs/corridor-s1-15s" / (std::string(run) + ".log"))) << run;
  }
  // Every table but Table 8 (timing) is byte-identical; Table 8's non-timing columns are compared below.
  for (const auto& entry : fs::directory_iterator(a / "tables")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("table8", 0) == 0) continue;
    EXPECT_EQ(Read(entry.path()), Read(b / "tables" / name)) << name;
  }
  const nlohmann::json t8a = ReadJson(a / "tables" / "table8_runtime.json");
  const nlohmann::json t8b = ReadJson(b / "tables" / "table8_runtime.json");
  for (std::size_t r = 0; r < t8a["rows"].size(); ++r) {
    for (const nlohmann::json& column : t8a["columns"]) {
      if (column["timing"].get<bool>()) continue;
      const std::string key = column["key"].get<std::string>();
      EXPECT_EQ(t8a["rows"][r].value(key, nlohmann::json()), t8b["rows"][r].value(key, nlohmann::json()))
          << key;
    }
  }
  if (!HasFailure()) {
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

// --drop-sequences: a sequence whose runs are done is deleted, the report sequence kept; a resumed bench
// reuses the runs without simulating again, and one that needs a run of a dropped sequence remakes it.
TEST(BenchE2e, DroppedSequencesAreDeletedOnceTheirRunsAreDone) {
  const fs::path out = test::MakeTempDir("bench_e2e_drop");
  const std::string bench =
      "bench --suite quick --sequences corridor,open --methods uniform --runs 1 --duration 3 "
      "--drop-sequences --out " +
      out.string();
  std::string log;
  ASSERT_EQ(Pgff(bench, &log), 0) << log;
  EXPECT_NE(log.find("sequence open-s1-15s removed"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "sequences" / "open-s1-15s"));
  EXPECT_FALSE(fs::exists(out / "sequences" / "open-s1-15s.params.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "sequences" / "corridor-s1-15s" / "manifest.json"));  // report's
  const nlohmann::json t5 = ReadJson(out / "tables" / "table5_per_sequence.json");
  const double open_ate = RunAte(out / "runs" / "open-s1-15s" / "uniform" / "run0");
  EXPECT_NEAR(RowOf(t5, "sequence", "open-s1-15s")["uniform"].get<double>(), open_ate, 5e-6 * open_ate);
  const std::string trajectory =
      Read(out / "runs" / "open-s1-15s" / "uniform" / "run0" / "trajectory_tum.txt");

  ASSERT_EQ(Pgff(bench, &log), 0) << log;
  EXPECT_NE(log.find("2 complete (reused), 0 to run"), std::string::npos) << log;
  EXPECT_EQ(log.find("generating sequence"), std::string::npos) << log;

  fs::remove(out / "runs" / "open-s1-15s" / "uniform" / "run0" / "bench_run.json");
  ASSERT_EQ(Pgff(bench, &log), 0) << log;
  EXPECT_NE(log.find("generating sequence open-s1-15s"), std::string::npos) << log;
  EXPECT_NE(log.find("sequence open-s1-15s removed"), std::string::npos) << log;
  EXPECT_EQ(Read(out / "runs" / "open-s1-15s" / "uniform" / "run0" / "trajectory_tum.txt"), trajectory);
  if (!HasFailure()) fs::remove_all(out);
}

// paper-sim's KITTI drive starts at pose 544 of KITTI 00, where the car stands still.
TEST(BenchE2e, KittiDriveFollowsTheGroundTruthFromItsStandstill) {
  PGFF_REQUIRE_SHARED_DATA(kitti00, "trajectories/kitti_gt/00.txt");
  const fs::path out = test::MakeTempDir("bench_e2e_kitti");
  std::string log;
  ASSERT_EQ(
      Pgff("bench --suite paper-sim --sequences kitti00-open --methods uniform --runs 1 --duration 8 --out " +
               out.string() + " --shared-data " + kitti00.parent_path().parent_path().parent_path().string(),
           &log),
      0)
      << log;
  std::ifstream original(kitti00), trimmed(out / "sequences" / "kitti00-open.poses.txt");
  std::string line, first;
  for (int k = 0; k <= 544; ++k) std::getline(original, line);
  std::getline(trimmed, first);
  EXPECT_EQ(first, line);  // line 545 = pose 544
  const nlohmann::json run = ReadJson(out / "runs" / "kitti00-open" / "uniform" / "run0" / "run.json");
  EXPECT_LT(run["metrics_odometry"]["ate_se3_m"]["rmse"].get<double>(), 0.5) << run.dump();
  if (!HasFailure()) fs::remove_all(out);
}

TEST(BenchE2e, BadSuiteAndMethodNamesListWhatIsAllowed) {
  const fs::path out = test::MakeTempDir("bench_e2e_bad");
  std::string log;
  EXPECT_EQ(Pgff("bench --suite nope --out " + out.string(), &log), 2);
  EXPECT_NE(log.find("unknown suite 'nope' (allowed: paper-sim, paper-sim:held-out, ideal, quick)"), std::string::npos) << log;
  EXPECT_EQ(Pgff("bench --suite quick --methods uniform,fastlio --out " + out.string(), &log), 2);
  EXPECT_NE(log.find("unknown method 'fastlio' (allowed: uniform, gnc, pgff, pgff-gnc"), std::string::npos)
      << log;
  EXPECT_EQ(Pgff("bench --suite quick --sequences tunnel --out " + out.string(), &log), 2);
  EXPECT_NE(log.find("'tunnel' is not a sequence or type of suite quick"), std::string::npos) << log;
  fs::remove_all(out);
}

// A folder another pgff bench holds (here: this test holds its lock) is refused before anything is written.
TEST(BenchE2e, AFolderInUseIsRefused) {
  const fs::path out = test::MakeTempDir("bench_e2e_lock");
  const int fd = ::open((out / "bench.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  std::string log;
  EXPECT_EQ(Pgff(MinimalBench(out), &log), 2) << log;
  EXPECT_NE(log.find("is in use by another pgff bench"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "suite.json"));
  ::close(fd);  // released: the folder can be used again (not run here: the other tests do)
  fs::remove_all(out);
}

}  // namespace
}  // namespace pgff
