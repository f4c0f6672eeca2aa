// `pgff batch` end to end on six short simulated logs, two broken on purpose (a truncated scan, a file that
// does not exist): the summary rows agree with the run folders, the failures are isolated and named, and a
// resumed batch redoes only what is missing. Also measures the batch's overhead per log.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <regex>

#include "batch_test_util.h"
#include "shared_data.h"

namespace pgff::test {
namespace {

namespace fs = std::filesystem;

const nlohmann::json& Row(const nlohmann::json& batch, const std::string& name) {
  for (const nlohmann::json& r : batch["logs"])
    if (r["name"] == name) return r;
  ADD_FAILURE() << "no row " << name;
  static const nlohmann::json none = nlohmann::json::object();
  return none;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class BatchE2e : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = MakeTempDir("batch_e2e");
    logs_ = root_ / "logs";
    SimulateCorridor(logs_ / "a" / "walk", 1, 5.0);
    SimulateCorridor(logs_ / "b" / "walk", 2, 5.0);
    SimulateCorridor(logs_ / "c3", 3, 5.0);
    SimulateCorridor(logs_ / "c4", 4, 5.0);
    SimulateCorridor(logs_ / "broken", 5, 5.0);
    fs::resize_file(logs_ / "broken" / "scans" / "000020.bin", 1000);  // not whole 24-byte points
    std::ofstream(logs_ / "logs.txt") << "# six logs; c4 with its own seed\na/walk\nb/walk\nc3\nc4 --seed 7\n"
                                      << "broken\ngone.bag\n";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  fs::path root_, logs_;
};

TEST_F(BatchE2e, SixLogsGiveSummaryRowsIsolatedFailuresAndAResumeRedoesOnlyWhatIsMissing) {
  const fs::path out = root_ / "batch";
  std::string log;
  const std::string command = "batch --list " + (logs_ / "logs.txt").string() + " --out " + out.string();
  ASSERT_EQ(RunPgff(command + " --jobs 2", &log), 1) << log;  // 1: some logs failed
  EXPECT_TRUE(Contains(log, "batch: 6 logs, 0 complete (skipped), 6 to run, 2 at a time")) << log;
  EXPECT_TRUE(Contains(log, "batch [6/6]")) << log;
  EXPECT_TRUE(Contains(log, "ETA")) << log;

  const nlohmann::json batch = ReadJsonText(out / "batch.json");
  ASSERT_EQ(batch["logs"].size(), 6u);
  EXPECT_EQ(batch["counts"], (nlohmann::json{{"complete", 4}, {"stopped", 1}, {"failed", 1}}));
  for (const char* name : {"walk", "b_walk", "c3", "c4"}) {
    SCOPED_TRACE(name);
    const nlohmann::json& r = Row(batch, name);
    const nlohmann::json run = ReadJsonText(out / name / "run.json");
    EXPECT_EQ(r["status"], "complete");
    EXPECT_TRUE(r["error"].is_null());
    EXPECT_EQ(r["frames"], 50);  // 5 s at 10 Hz
    EXPECT_EQ(r["frames"], run["counts"]["frames"]);
    EXPECT_EQ(r["map_points"], run["map"]["points"]);
    EXPECT_EQ(r["ate_m"], run["metrics"]["ate_se3_m"]["rmse"]);
    EXPECT_EQ(r["loops_committed"], run["loop"]["loop_edges"]);
    EXPECT_EQ(r["degenerate_frames"], 0);
    EXPECT_GT(r["length_m"].get<double>(), 0.3);  // the walk starts standing still
    EXPECT_NEAR(r["duration_s"].get<double>(), 4.5, 0.3);
    EXPECT_GT(r["map_residual_m"].get<double>(), 0.0);
    EXPECT_LT(r["map_residual_m"].get<double>(), 0.05);  // thin walls: the corridor is mapped well
    EXPECT_NEAR(r["frames_per_s"].get<double>(), 50.0 / run["wall_time_s"].get<double>(), 1e-6);
    EXPECT_TRUE(fs::is_regular_file(out / r["thumbnail"].get<std::string>()));
    EXPECT_EQ(r["map_thumbnail"], std::string("thumbnails/") + name + "_map.png");
    EXPECT_TRUE(fs::is_regular_file(out / r["map_thumbnail"].get<std::string>()));
  }
  EXPECT_EQ(ReadJsonText(out / "c4" / "run.json")["seed"], 7);
  EXPECT_EQ(ReadJsonText(out / "c3" / "run.json")["seed"], ReadJsonText(out / "walk" / "run.json")["seed"]);
  EXPECT_EQ(Row(batch, "walk")["input"], (logs_ / "a" / "walk").string());
  EXPECT_EQ(Row(batch, "b_walk")["input"], (logs_ / "b" / "walk").string());

  // The failures: named with the file and what was wrong; the stopped log keeps its results so far.
  const nlohmann::json& broken = Row(batch, "broken");
  EXPECT_EQ(broken["status"], "stopped");
  EXPECT_TRUE(
      Contains(broken["error"].get<std::string>(), "broken/scans/000020.bin: 1000 bytes is not a whole"))
      << broken.dump();
  EXPECT_EQ(broken["frames"], 20);
  const nlohmann::json& gone = Row(batch, "gone");
  EXPECT_EQ(gone["status"], "failed");
  EXPECT_EQ(gone["error"], (logs_ / "gone.bag").string() + ": does not exist");
  EXPECT_TRUE(gone["frames"].is_null());
  EXPECT_TRUE(Contains(log, "pgff batch: gone failed: " + (logs_ / "gone.bag").string())) << log;

  // batch.html: one row per log, sortable by a script of its own, nothing from the network.
  const std::string html = ReadText(out / "batch.html");
  const std::regex row("<tr class=");
  EXPECT_EQ(std::distance(std::sregex_iterator(html.begin(), html.end(), row), std::sregex_iterator()), 6);
  EXPECT_TRUE(Contains(html, "addEventListener('click'"));
  EXPECT_TRUE(Contains(html, "<img src=\"thumbnails/walk.png\""));
  EXPECT_TRUE(Contains(html, "<img src=\"thumbnails/walk_map.png\""));
  EXPECT_FALSE(Contains(html, "http://") || Contains(html, "https://"));

  // Resume after c3 was interrupted (its run.json never written): the complete logs are skipped, c3 and
  // the two broken ones are redone.
  const std::string walk_run = ReadText(out / "walk" / "run.json");
  fs::remove(out / "c3" / "run.json");
  ASSERT_EQ(RunPgff(command, &log), 1) << log;
  EXPECT_TRUE(Contains(log, "batch: 6 logs, 3 complete (skipped), 3 to run, 1 at a time")) << log;
  EXPECT_TRUE(Contains(log, "batch [3/3]")) << log;
  for (const char* redone : {"c3", "broken", "gone"})
    EXPECT_TRUE(Contains(log, std::string("] ") + redone + ": "));
  EXPECT_FALSE(Contains(log, "] walk: ")) << log;
  EXPECT_EQ(ReadText(out / "walk" / "run.json"), walk_run);  // not run again (its wall time would differ)
  const nlohmann::json resumed = ReadJsonText(out / "batch.json");
  EXPECT_EQ(resumed["counts"], batch["counts"]);
  EXPECT_EQ(Row(resumed, "c3")["map_points"], Row(batch, "c3")["map_points"]);
}

// The batch's own cost per log: the whole command's wall time, one log at a time, minus the runs' own wall
// times (run.json), over the logs: process starts, opening the input, writing the folder, the summary
// with its map residual and thumbnail. Printed, not asserted (tests never assert on wall time).
TEST_F(BatchE2e, OverheadPerLogIsMeasured) {
  std::string log;
  const std::string inputs = (logs_ / "a/walk").string() + " " + (logs_ / "b/walk").string() + " " +
                             (logs_ / "c3").string() + " " + (logs_ / "c4").string();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(RunPgff("batch " + inputs + " --out " + (root_ / "o").string(), &log), 0) << log;
  const double batch_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(Contains(log, "4 run, 0 skipped (complete), 0 failed")) << log;
  double runs_s = 0.0;
  const nlohmann::json summary = ReadJsonText(root_ / "o" / "batch.json");
  for (const nlohmann::json& r : summary["logs"]) runs_s += r["wall_time_s"].get<double>();
  const double overhead_s = (batch_s - runs_s) / 4;
  std::cout << "batch overhead per log: " << overhead_s << " s (batch " << batch_s << " s, runs " << runs_s
            << " s, 4 logs of 50 frames)\n";
  RecordProperty("overhead_s_per_log", std::to_string(overhead_s));
}

}  // namespace
}  // namespace pgff::test
