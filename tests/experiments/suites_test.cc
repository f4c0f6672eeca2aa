// The suites of issue 20: `ideal` is issue 9's paper-sim unchanged (names and generator parameters),
// paper-sim lists kilometre routes and degenerate stretches on the training seeds, its held-out variant
// only the held-out seeds, quick stays small; the new fields survive suite.json.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "pgff/common/error.h"
#include "pgff/experiments/bench_sequences.h"
#include "pgff/experiments/suite.h"

namespace pgff::experiments {
namespace {

std::vector<std::string> Names(const SuiteSpec& s) {
  std::vector<std::string> out;
  for (const SequenceSpec& q : s.sequences) out.push_back(q.name);
  return out;
}

// Issue 9's paper-sim, written out: 60 s walks of seeds 1-4 per world, the whole walking-scale campus
// route driven, seeds 1-3 (no KITTI folder given, so both drives are skipped with a note).
TEST(IdealSuiteTest, IsTodaysPaperSimSequenceForSequence) {
  const SuiteSpec ideal = MakeSuite("ideal", "");
  std::vector<nlohmann::json> expected;
  for (const char* world : {"corridor", "open", "mixed"}) {
    for (int seed = 1; seed <= 4; ++seed) {
      expected.push_back({{"name", fmt::format("{}-s{}", world, seed)}, {"type", world}, {"purpose", "odometry"},
                          {"world", world}, {"trajectory", "walking"}, {"trajectory_first_pose", 0},
                          {"vehicle_scale", false}, {"seed", seed}, {"duration_s", 60.0}, {"sensor", "hdl32"},
                          {"imu", "3dm-gx3-25"}});
    }
  }
  for (int seed = 1; seed <= 3; ++seed) {
    expected.push_back({{"name", fmt::format("campus-s{}", seed)}, {"type", "campus"}, {"purpose", "loops"},
                        {"world", "campus"}, {"trajectory", "vehicle"}, {"trajectory_first_pose", 0},
                        {"vehicle_scale", false}, {"seed", seed}, {"duration_s", 0.0}, {"sensor", "hdl32"},
                        {"imu", "3dm-gx3-25"}});
  }
  ASSERT_EQ(ideal.sequences.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(ToJson(ideal.sequences[i]), expected[i]) << i;
  EXPECT_EQ(ideal.runs, 5);
  EXPECT_EQ(ideal.methods.size(), MethodCatalogue("pgff").size());
  EXPECT_EQ(ideal.report_sequence, "corridor-s1");
  EXPECT_EQ(ideal.notes.size(), 2u);  // the two KITTI drives
}

TEST(PaperSimSuiteTest, ListsKilometreRoutesAndDegenerateStretchesOnTrainingSeeds) {
  const SuiteSpec s = MakeSuite("paper-sim", "");
  const std::vector<std::string> expected = {
      "corridor-1km-s1", "corridor-1km-s2", "corridor-1km-s3", "open-1km-v-s1",  "open-1km-v-s2",
      "open-1km-v-s3",   "mixed-1km-hh-s1", "mixed-1km-hh-s2", "mixed-1km-hh-s3", "tunnel-s1",
      "tunnel-v-s1",     "field-s1",        "bays-s1",         "campus-2km-v-s1", "campus-2km-v-s2",
      "campus-2km-v-s3"};
  EXPECT_EQ(Names(s), expected);
  const std::vector<std::uint64_t> training = TrainingSeeds();
  for (const SequenceSpec& q : s.sequences) {
    EXPECT_NE(std::find(training.begin(), training.end(), q.seed), training.end()) << q.name;
    EXPECT_EQ(q.realism, "realistic") << q.name;
    EXPECT_EQ(q.duration_s, 0.0) << q.name << ": whole routes";
    if (q.type == "corridor" || q.type == "open" || q.type == "mixed") {
      EXPECT_EQ(q.route_length_m, 1000.0);
    }
  }
  EXPECT_EQ(FindSequence(s, "mixed-1km-hh-s2")->trajectory, "handheld");
  EXPECT_TRUE(FindSequence(s, "open-1km-v-s1")->vehicle_scale);
  EXPECT_EQ(FindSequence(s, "campus-2km-v-s1")->route_length_m, 2000.0);
  EXPECT_EQ(FindSequence(s, "tunnel-v-s1")->type, "degenerate");
  EXPECT_EQ(s.report_sequence, "corridor-1km-s1");
}

TEST(PaperSimSuiteTest, HeldOutVariantUsesOnlyHeldOutSeeds) {
  const std::vector<std::uint64_t> training = TrainingSeeds(), held_out = HeldOutSeeds();
  EXPECT_EQ(held_out, (std::vector<std::uint64_t>{101, 102, 103, 104, 105}));
  for (std::uint64_t seed : held_out) EXPECT_EQ(std::count(training.begin(), training.end(), seed), 0);
  const SuiteSpec s = MakeSuite("paper-sim:held-out", "");
  EXPECT_EQ(s.name, "paper-sim:held-out");
  std::set<std::uint64_t> seeds;
  for (const SequenceSpec& q : s.sequences) seeds.insert(q.seed);
  EXPECT_EQ(seeds, std::set<std::uint64_t>(held_out.begin(), held_out.end()));
  EXPECT_NE(FindSequence(s, "corridor-1km-s105"), nullptr);
  EXPECT_NE(FindSequence(s, "tunnel-s101"), nullptr);
  EXPECT_EQ(s.sequences.size(), 3u * 5u + 4u + 5u);
}

TEST(QuickSuiteTest, StaysShortAndDrivesIntoTheTunnel) {
  const SuiteSpec s = MakeSuite("quick", "");
  EXPECT_EQ(Names(s), (std::vector<std::string>{"corridor-s1-15s", "open-s1-15s", "mixed-s1-15s",
                                                "tunnel-v-s1-20s", "campus-v1-65s"}));
  double seconds = 0.0;
  for (const SequenceSpec& q : s.sequences) seconds += q.duration_s;
  EXPECT_LE(seconds, 130.0);
  EXPECT_EQ(s.runs, 2);
}

TEST(SuiteNamesTest, EveryNameBuildsAndUnknownOnesAreRejected) {
  for (const std::string& name : SuiteNames()) EXPECT_FALSE(MakeSuite(name, "").sequences.empty()) << name;
  EXPECT_THROW(MakeSuite("paper-sim:training", ""), InputError);
}

// route_length_m and realism round-trip through suite.json, and are left out of the JSON when unset so
// that ideal's generator parameters (and the sequences already generated from them) are unchanged.
TEST(SuiteJsonTest, NewFieldsRoundTripAndStayOutWhenUnset) {
  const SuiteSpec s = MakeSuite("paper-sim", "");
  const SuiteSpec back = SuiteFromJson(ToJson(s));
  ASSERT_EQ(back.sequences.size(), s.sequences.size());
  for (std::size_t i = 0; i < s.sequences.size(); ++i) {
    EXPECT_EQ(back.sequences[i].route_length_m, s.sequences[i].route_length_m);
    EXPECT_EQ(back.sequences[i].realism, s.sequences[i].realism);
    EXPECT_EQ(ToJson(back.sequences[i]), ToJson(s.sequences[i]));
  }
  const nlohmann::json ideal = SequenceParams(MakeSuite("ideal", "").sequences.front());
  EXPECT_FALSE(ideal.contains("route_length_m"));
  EXPECT_FALSE(ideal.contains("realism"));
  EXPECT_EQ(SequenceParams(s.sequences.front())["route_length_m"], 1000.0);
}

// Issue 20: every realistic paper-sim sequence carries its seed's unit elevation error (0.25-0.75x KITTI's
// 0.205 deg, either sign), the same for every sequence of a seed, different between seeds; ideal has none.
TEST(PaperSimSuiteTest, EachSeedsUnitHasACommonElevationErrorAroundKittis) {
  std::set<double> magnitudes;
  int negative = 0;
  for (const char* name : {"paper-sim", "paper-sim:held-out"}) {
    for (const SequenceSpec& q : MakeSuite(name, "").sequences) {
      if (q.realism != "realistic") continue;
      EXPECT_EQ(q.lidar_elevation_bias_deg, UnitElevationBiasDeg(q.seed)) << q.name;
      const double magnitude = std::abs(q.lidar_elevation_bias_deg);
      EXPECT_GE(magnitude, 0.25 * 0.205) << q.name;
      EXPECT_LE(magnitude, 0.75 * 0.205) << q.name;
      magnitudes.insert(magnitude);
      if (q.lidar_elevation_bias_deg < 0) ++negative;
      EXPECT_EQ(SequenceParams(q)["lidar_elevation_bias_deg"], q.lidar_elevation_bias_deg) << q.name;
    }
  }
  EXPECT_EQ(magnitudes.size(), TrainingSeeds().size() + HeldOutSeeds().size());  // one unit per seed
  EXPECT_GT(negative, 0);
  const SuiteSpec paper = MakeSuite("paper-sim", "");
  const SuiteSpec back = SuiteFromJson(ToJson(paper));
  for (std::size_t i = 0; i < paper.sequences.size(); ++i) {
    EXPECT_EQ(back.sequences[i].lidar_elevation_bias_deg, paper.sequences[i].lidar_elevation_bias_deg);
  }
  for (const SequenceSpec& q : MakeSuite("ideal", "").sequences) {
    EXPECT_EQ(q.lidar_elevation_bias_deg, 0.0) << q.name;
    EXPECT_FALSE(SequenceParams(q).contains("lidar_elevation_bias_deg")) << q.name;
  }
}

TEST(SuiteFramesTest, WholeRouteEstimateFollowsLengthAndScale) {
  const SuiteSpec s = MakeSuite("paper-sim", "");
  // 1000 m at 1.4 m/s + 15 s = 729 s; at 8 m/s + 15 s = 140 s.
  EXPECT_EQ(SequenceFrames("/nonexistent", *FindSequence(s, "corridor-1km-s1")), 7293u);
  EXPECT_EQ(SequenceFrames("/nonexistent", *FindSequence(s, "open-1km-v-s1")), 1400u);
}

}  // namespace
}  // namespace pgff::experiments
