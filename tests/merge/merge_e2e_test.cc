// `pgff merge` end to end (issue 24): simulated sessions of one campus (one --world-seed: one world frame
// for every session's ground truth; --seed gives each its own motion profile, IMU and LiDAR noise; --frames
// gives one a later start point) and one session of another world. Checks the inter-session alignment
// against ground truth at the sessions' common places and that the other world stays disconnected.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "../batch/batch_test_util.h"
#include "pgff/common/trajectory_io.h"
#include "pgff/results/ply.h"

namespace pgff::test {
namespace {

namespace fs = std::filesystem;

struct SessionSpec {
  std::string world;
  int world_seed, seed;
  double duration_s;
  std::string run_flags;
};

// Simulates and maps one session; returns its results folder.
fs::path MakeSession(const fs::path& root, int k, const SessionSpec& s) {
  const fs::path sim = root / fmt::format("sim{}", k), run = root / fmt::format("run{}", k);
  std::string log;
  EXPECT_EQ(RunPgff(fmt::format("--quiet simulate --world {} --world-seed {} --seed {} --duration {} --out {}",
                                s.world, s.world_seed, s.seed, s.duration_s, sim.string()),
                    &log),
            0)
      << log;
  EXPECT_EQ(RunPgff(fmt::format("--quiet run {} {} --out {}", sim.string(), s.run_flags, run.string()), &log), 0)
      << log;
  return run;
}

std::size_t IndexOfStamp(const Trajectory& t, TimeNs stamp) {
  for (std::size_t i = 0; i < t.Size(); ++i)
    if (t.stamps_ns[i] == stamp) return i;
  ADD_FAILURE() << "no pose at stamp " << stamp;
  return 0;
}

struct AlignmentError {
  double max_m = 0.0, max_deg = 0.0, rms_m = 0.0;
  int places = 0;
};

// Relative pose of b's frames to a's in the merged map against the truth, at every pair of frames
// (one per 1 s of each session) the truth puts within radius_m of each other.
AlignmentError CommonPlaceError(const Trajectory& est_a, const Trajectory& gt_a, const Trajectory& est_b,
                                const Trajectory& gt_b, double radius_m) {
  AlignmentError e;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < est_a.Size(); i += 10) {
    const Eigen::Isometry3d Ga = gt_a.poses[IndexOfStamp(gt_a, est_a.stamps_ns[i])];
    for (std::size_t j = 0; j < est_b.Size(); j += 10) {
      const Eigen::Isometry3d Gb = gt_b.poses[IndexOfStamp(gt_b, est_b.stamps_ns[j])];
      if ((Ga.translation() - Gb.translation()).norm() > radius_m) continue;
      const Eigen::Isometry3d err = (Ga.inverse() * Gb).inverse() * (est_a.poses[i].inverse() * est_b.poses[j]);
      const double m = err.translation().norm();
      const double deg = Eigen::AngleAxisd(err.linear()).angle() * 180.0 / std::numbers::pi;
      e.max_m = std::max(e.max_m, m);
      e.max_deg = std::max(e.max_deg, deg);
      sum_sq += m * m;
      ++e.places;
    }
  }
  if (e.places > 0) e.rms_m = std::sqrt(sum_sq / e.places);
  return e;
}

class MergeE2E : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / fmt::format("pgff_merge_e2e_{}", ::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::vector<SessionSpec> specs = {
        {"campus", 7, 1, 30.0, ""},                                 // from the route's start
        {"campus", 7, 2, 40.0, "--frames 120: --mode lidar-only"},  // starts 12 s in, while walking
        {"campus", 7, 3, 25.0, ""},
        // Another world. Measured: a 12 s session of another campus (world seed 8) was merged with
        // session 0 (16 consistent loops 0.9 m off): the generated campuses look alike near the start.
        {"mixed", 8, 4, 15.0, ""},
    };
    for (std::size_t k = 0; k < specs.size(); ++k) folders_.push_back(MakeSession(root_, static_cast<int>(k), specs[k]));
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static double Merge(int sessions, const fs::path& out, std::string* log) {
    std::string dirs;
    for (int k = 0; k < sessions; ++k) dirs += " " + folders_[k].string();
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(RunPgff(fmt::format("merge{} --out {}", dirs, out.string()), log), 0) << *log;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  static inline fs::path root_;
  static inline std::vector<fs::path> folders_;
};

TEST_F(MergeE2E, SameCampusSessionsAlignWithinFiveCentimetresAndOtherWorldIsDisconnected) {
  const fs::path out = root_ / "merged4";
  std::string log;
  const double seconds = Merge(4, out, &log);
  fmt::print("merge of 4 sessions: {:.1f} s\n{}\n{}", seconds, log, ReadText(out / "report.txt"));
  const nlohmann::json merge = ReadJsonText(out / "merge.json");
  ASSERT_EQ(merge["sessions"].size(), 4u);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(merge["sessions"][k]["connected_to_first"].get<bool>()) << k;
  EXPECT_FALSE(merge["sessions"][3]["connected_to_first"].get<bool>());
  EXPECT_NE(merge["sessions"][3]["component"].get<int>(), 0);
  EXPECT_EQ(merge["components"].size(), 2u);
  for (const nlohmann::json& l : merge["inter_session_loops"]) {
    if (l["accepted"].get<bool>()) EXPECT_NE(l["session_b"].get<int>(), 3) << "a loop into the other world";
  }
  const AttributedCloud map = results::ReadPly(out / "map.ply");
  const std::vector<float>* session = map.Find("session");
  ASSERT_NE(session, nullptr);
  std::vector<int> points_of(4, 0);
  for (float s : *session) ++points_of.at(static_cast<std::size_t>(s));
  for (int k = 0; k < 4; ++k) EXPECT_GT(points_of[k], 1000) << "session " << k;

  std::vector<Trajectory> est, gt;
  for (int k = 0; k < 3; ++k) {
    est.push_back(ReadTum(out / merge["sessions"][k]["trajectory"].get<std::string>()));
    gt.push_back(ReadTum(root_ / fmt::format("sim{}", k) / "gt_scan_end_tum.txt"));
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      const AlignmentError e = CommonPlaceError(est[a], gt[a], est[b], gt[b], 5.0);
      fmt::print("sessions {}-{}: {} common places, rms {:.3f} m, max {:.3f} m, max {:.3f} deg\n", a, b, e.places,
                 e.rms_m, e.max_m, e.max_deg);
      EXPECT_GT(e.places, 3);
      EXPECT_LE(e.rms_m, 0.05);
      EXPECT_LE(e.max_deg, 0.2);
    }
  }
}

TEST_F(MergeE2E, MergeTimeAgainstSessionCount) {
  for (int n = 2; n <= 4; ++n) {
    std::string log;
    const fs::path out = root_ / fmt::format("time{}", n);
    const double seconds = Merge(n, out, &log);
    const nlohmann::json t = ReadJsonText(out / "merge.json")["timing_s"];
    fmt::print("merge time, {} sessions: {:.2f} s wall (load {:.2f}, place recognition {:.2f}, graph {:.3f})\n", n,
               seconds, t["load"].get<double>(), t["place_recognition"].get<double>(), t["pose_graph"].get<double>());
    EXPECT_EQ(ReadJsonText(out / "merge.json")["sessions"].size(), static_cast<std::size_t>(n));
  }
}

}  // namespace
}  // namespace pgff::test
