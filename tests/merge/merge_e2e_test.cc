// `pgff batch --merge` and `pgff merge` end to end (issue 24): three simulated LIO sessions of one campus
// (one --world-seed: one world frame for every session's ground truth) with their own seeds (motion, IMU,
// LiDAR and rig errors), routes and start points (forward from the start; forward from 12 m in; backwards
// towards the start), and one session of another world. They are mapped and merged by one `pgff batch
// --merge`; the test checks the inter-session alignment against ground truth at the sessions' common
// places, that the other world stays disconnected, that the batch passes its run options on, and that the
// verification caps hold.
// PGFF_MERGE_E2E_DIR=DIR keeps the sessions, the batch and the merge in DIR and, when DIR/batch/batch.json
// exists, reuses them (no simulation, no batch): for looking at a merge, or re-checking one made by hand
// into DIR/batch/merged (scripts/merge_loop_errors.py measures its loops).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../batch/batch_test_util.h"
#include "alignment_error.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/results/ply.h"

namespace pgff::test {
namespace {

namespace fs = std::filesystem;

constexpr int kCampusSessions = 3;
constexpr double kCommonPlaceRadiusM = 5.0;

class MergeE2E : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* keep = std::getenv("PGFF_MERGE_E2E_DIR");
    keep_ = keep != nullptr;
    root_ = keep_ ? fs::path(keep) : fs::temp_directory_path() / fmt::format("pgff_merge_e2e_{}", ::getpid());
    if (keep_ && fs::exists(root_ / "batch" / "batch.json")) {
      const nlohmann::json summary = ReadJsonText(root_ / "batch" / "batch.json");
      for (const nlohmann::json& row : summary["logs"])
        folders_.push_back(root_ / "batch" / row["folder"].get<std::string>());
      return;
    }
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::vector<std::string> sims = {
        "--world campus --world-seed 7 --seed 1 --duration 30",
        "--world campus --world-seed 7 --seed 2 --duration 35 --route-start 12",
        // The 537 m route walked backwards from 38 m: the first session's streets at the other heading.
        "--world campus --world-seed 7 --seed 3 --duration 30 --route-reverse --route-start 499",
        // Another world kind. Measured: a second campus (world seed 8) looked alike near its start and merged.
        "--world mixed --world-seed 8 --seed 4 --duration 15",
    };
    std::ofstream list(root_ / "logs.txt");
    for (std::size_t k = 0; k < sims.size(); ++k) {
      const fs::path sim = root_ / fmt::format("sim{}", k);
      std::string log;
      ASSERT_EQ(RunPgff(fmt::format("--quiet simulate {} --out {}", sims[k], sim.string()), &log), 0) << log;
      list << sim.string() << (k == 3 ? " --loop-descriptor std" : "") << "\n";  // a per-log run option
    }
    list.close();
    ASSERT_EQ(RunPgff(fmt::format("--quiet batch --list {} --out {} --jobs 2 --merge", (root_ / "logs.txt").string(),
                                  (root_ / "batch").string()),
                      &batch_log_),
              0)
        << batch_log_;
    const nlohmann::json summary = ReadJsonText(root_ / "batch" / "batch.json");
    for (const nlohmann::json& row : summary["logs"])
      folders_.push_back(root_ / "batch" / row["folder"].get<std::string>());
  }
  static void TearDownTestSuite() {
    if (!keep_) fs::remove_all(root_);
  }
  static inline bool keep_ = false;

  static inline fs::path root_;
  static inline std::vector<fs::path> folders_;
  static inline std::string batch_log_;
};

TEST_F(MergeE2E, BatchMergeJoinsTheCampusSessionsAndLeavesTheOtherWorldDisconnected) {
  const fs::path merged = root_ / "batch" / "merged";
  fmt::print("{}\n{}", batch_log_, ReadText(merged / "report.txt"));
  const nlohmann::json merge = ReadJsonText(merged / "merge.json");
  ASSERT_EQ(merge["sessions"].size(), 4u);
  for (int k = 0; k < kCampusSessions; ++k) EXPECT_TRUE(merge["sessions"][k]["connected_to_first"].get<bool>()) << k;
  EXPECT_FALSE(merge["sessions"][3]["connected_to_first"].get<bool>());
  EXPECT_NE(merge["sessions"][3]["component"].get<int>(), 0);
  EXPECT_EQ(merge["components"].size(), 2u);
  for (const nlohmann::json& l : merge["inter_session_loops"]) {
    if (l["accepted"].get<bool>()) {
      EXPECT_NE(l["session_b"].get<int>(), 3) << "a loop into the other world";
    }
  }
  for (const nlohmann::json& p : merge["pairs"]) {
    EXPECT_LE(p["verifications"].get<int>(), 60) << p.dump();  // MergeParams::max_verifications_per_pair
  }
  const AttributedCloud map = results::ReadPly(merged / "map.ply");
  const std::vector<float>* session = map.Find("session");
  ASSERT_NE(session, nullptr);
  std::vector<int> points_of(4, 0);
  for (float s : *session) ++points_of.at(static_cast<std::size_t>(s));
  for (int k = 0; k < 4; ++k) EXPECT_GT(points_of[k], 1000) << "session " << k;
  // The list file's per-log option reached that log's run (and only it).
  ASSERT_EQ(folders_.size(), 4u);
  EXPECT_NE(ReadText(folders_[3] / "config_resolved.yaml").find("descriptor: \"std\""), std::string::npos);
  EXPECT_NE(ReadText(folders_[0] / "config_resolved.yaml").find("descriptor: \"scan-context\""), std::string::npos);
}

TEST_F(MergeE2E, SameCampusSessionsAlignAtCommonPlacesUpToTheirOwnOdometryError) {
  ASSERT_EQ(folders_.size(), 4u);
  const fs::path merged = root_ / "batch" / "merged";
  const nlohmann::json merge = ReadJsonText(merged / "merge.json");
  std::vector<SessionPoses> est, own;
  for (int k = 0; k < kCampusSessions; ++k) {
    const fs::path sim = root_ / fmt::format("sim{}", k);
    const Trajectory gt = ReadTum(sim / "gt_scan_end_tum.txt");
    est.push_back(LidarFramePoses(ReadTum(merged / merge["sessions"][k]["trajectory"].get<std::string>()), gt, sim));
    own.push_back(LidarFramePoses(ReadTum(folders_[k] / "trajectory_tum.txt"), gt, sim));
  }
  for (int a = 0; a < kCampusSessions; ++a) {
    for (int b = a + 1; b < kCampusSessions; ++b) {
      const AlignmentError e = CommonPlaceError(est[a], est[b], kCommonPlaceRadiusM);
      const double own_a = RotationErrorSpreadDeg(own[a], own[b], kCommonPlaceRadiusM);
      const double own_b = RotationErrorSpreadDeg(own[b], own[a], kCommonPlaceRadiusM);
      fmt::print(
          "sessions {}-{}: {} common places, rms {:.3f} m, max {:.3f} m, rms {:.3f} deg, max {:.3f} deg; "
          "rigid "
          "part {:.3f} deg; rotation error spread of a / b: {:.3f} / {:.3f} deg merged, {:.3f} / {:.3f} deg "
          "odometry\n",
          a, b, e.places, e.rms_m, e.max_m, e.rms_deg, e.max_deg, e.rigid_deg, e.spread_a_deg, e.spread_b_deg,
          own_a, own_b);
      ASSERT_GT(e.places, 3) << a << "-" << b;
      EXPECT_LE(e.rms_m, 0.05) << a << "-" << b;
      EXPECT_LE(e.rigid_deg, 0.2) << a << "-" << b;
      // Beyond the rigid part, the rotation error is the sessions' own (0.1 deg of slack for the places'
      // sampling): the merge does not bend a session away from its truth.
      EXPECT_LE(e.max_deg, e.rigid_deg + own_a + own_b + 0.1) << a << "-" << b;
    }
  }
}

TEST_F(MergeE2E, ThePairCapBoundsTheRegistrationsAndTheSessionsStillConnect) {
  ASSERT_EQ(folders_.size(), 4u);
  const fs::path out = root_ / "capped";
  std::string log;
  ASSERT_EQ(RunPgff(fmt::format("merge {} {} --out {} --max-verifications-per-pair 8", folders_[0].string(),
                                folders_[1].string(), out.string()),
                    &log),
            0)
      << log;
  const nlohmann::json merge = ReadJsonText(out / "merge.json");
  ASSERT_EQ(merge["pairs"].size(), 1u);
  const nlohmann::json& pair = merge["pairs"][0];
  EXPECT_EQ(pair["verifications"].get<int>(), 8) << pair.dump();
  EXPECT_GT(pair["skipped_pair_cap"].get<int>(), 0) << pair.dump();
  EXPECT_TRUE(merge["sessions"][1]["connected_to_first"].get<bool>()) << log;
  // Each session's clouds are prepared once: at most one query cloud per query keyframe and one submap per
  // match keyframe, however many candidates share them.
  EXPECT_LE(merge["registration_clouds_prepared"].get<int>(), 2 * pair["verifications"].get<int>());
}

}  // namespace
}  // namespace pgff::test
