// Closed choices of the configuration (DESIGN.md 8): every enum table spells and parses back, the
// spellings are exactly the strings configs used before the enums, YAML with those strings loads to the
// right values, and an unknown value names the key and the allowed spellings.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <string_view>

#include "pgff/app/config_loader.h"
#include "pgff/common/error.h"

namespace pgff {
namespace {

using ::testing::HasSubstr;

template <typename E>
class SpellingTableTest : public ::testing::Test {};

using ConfigEnums = ::testing::Types<OdometryMethod, RunMode, LidarKind, DeskewMode, MissingTimePolicy,
                                     GncLoss, SurpriseNeighbourhood, SkippedConsensus, ConsensusAblation,
                                     RegistrationMethod, LoopMode, LoopLoss>;
TYPED_TEST_SUITE(SpellingTableTest, ConfigEnums);

TYPED_TEST(SpellingTableTest, EveryValueSpellsAndParsesBack) {
  using E = TypeParam;
  const auto table = SpellingTable<E>();
  ASSERT_GE(table.size(), 2u);
  std::set<std::string_view> spellings;
  std::set<int> values;
  for (const EnumSpelling<E>& s : table) {
    EXPECT_EQ(Spelling(s.value), s.spelling);
    EXPECT_EQ(ParseSpelling<E>(s.spelling), s.value) << s.spelling;
    EXPECT_EQ(ParseSpellingOrThrow<E>(s.spelling, "x.y"), s.value) << s.spelling;
    spellings.insert(s.spelling);
    values.insert(static_cast<int>(s.value));
  }
  EXPECT_EQ(spellings.size(), table.size());  // no spelling twice
  EXPECT_EQ(values.size(), table.size());     // no value twice
  // The enumerators are 0..n-1 (none has an explicit value): each is in the table, n is not.
  for (int v = 0; v < static_cast<int>(table.size()); ++v) EXPECT_TRUE(IsSpelled(static_cast<E>(v))) << v;
  EXPECT_FALSE(IsSpelled(static_cast<E>(table.size())));
  EXPECT_FALSE(ParseSpelling<E>("").has_value());
  EXPECT_FALSE(ParseSpelling<E>(std::string(table[0].spelling) + " ").has_value());  // exact match only
}

TEST(ConfigEnumsTest, SpellingsAreTheStringsConfigsAlreadyUse) {
  EXPECT_EQ(JoinedSpellings<OdometryMethod>(), "pgff|uniform|gnc|pgff-gnc");
  EXPECT_EQ(JoinedSpellings<RunMode>(), "auto|lidar-inertial|lidar-only");
  EXPECT_EQ(JoinedSpellings<LidarKind>(), "hdl32|hdl64|vlp16|os1-64|generic");
  EXPECT_EQ(JoinedSpellings<DeskewMode>(), "auto|imu|none");
  EXPECT_EQ(JoinedSpellings<MissingTimePolicy>(), "azimuth|none");
  EXPECT_EQ(JoinedSpellings<GncLoss>(), "tls|geman-mcclure");
  EXPECT_EQ(JoinedSpellings<SurpriseNeighbourhood>(), "knn|cells|map");
  EXPECT_EQ(JoinedSpellings<SkippedConsensus>(), "mean|one");
  EXPECT_EQ(JoinedSpellings<ConsensusAblation>(), "none|no-surprise|no-particles|no-coupling");
  EXPECT_EQ(JoinedSpellings<RegistrationMethod>(), "gicp|icp");
  EXPECT_EQ(JoinedSpellings<LoopMode>(), "deferred|immediate|off");
  EXPECT_EQ(JoinedSpellings<LoopLoss>(), "cauchy|huber|none");
  EXPECT_EQ(SpellingList<LoopMode>(), (std::vector<std::string>{"deferred", "immediate", "off"}));
}

// Every closed choice set away from its default, spelled as configs spell it.
constexpr const char* kEveryChoiceYaml = R"(run:
  method: pgff-gnc
  mode: lidar-only
sensor:
  lidar_model: os1-64
preprocess:
  deskew: none
  missing_time: none
gnc:
  loss: geman-mcclure
surprise:
  neighbourhood: cells
consensus:
  skipped_consensus: one
  ablation: no-coupling
loop_verification:
  method: icp
hypotheses:
  mode: off
pose_graph:
  loop_loss: huber
)";

TEST(ConfigEnumsTest, YamlWithTodaysStringsLoadsTheRightValues) {
  PgffConfig c;
  ApplyConfigText(kEveryChoiceYaml, "choices.yaml", c);
  EXPECT_EQ(c.run.method, OdometryMethod::kPgffGnc);
  EXPECT_EQ(c.run.mode, RunMode::kLidarOnly);
  EXPECT_EQ(c.sensor.lidar_model, LidarKind::kOs1_64);
  EXPECT_EQ(c.preprocess.deskew, DeskewMode::kNone);
  EXPECT_EQ(c.preprocess.missing_time, MissingTimePolicy::kNone);
  EXPECT_EQ(c.gnc.loss, GncLoss::kGemanMcClure);
  EXPECT_EQ(c.surprise.neighbourhood, SurpriseNeighbourhood::kCells);
  EXPECT_EQ(c.consensus.skipped_consensus, SkippedConsensus::kOne);
  EXPECT_EQ(c.consensus.ablation, ConsensusAblation::kNoCoupling);
  EXPECT_EQ(c.loop_verification.method, RegistrationMethod::kIcp);
  EXPECT_EQ(c.hypotheses.mode, LoopMode::kOff);  // `off` stays a string, not YAML 1.1's false
  EXPECT_EQ(c.pose_graph.loop_loss, LoopLoss::kHuber);
  EXPECT_TRUE(c.Validate().empty());
}

TEST(ConfigEnumsTest, DumpSpellsChoicesAsQuotedStringsAndReadsBack) {
  PgffConfig c;
  ApplyConfigText(kEveryChoiceYaml, "choices.yaml", c);
  const std::string dumped = DumpConfigYaml(c);
  EXPECT_THAT(dumped, HasSubstr("\n  method: \"pgff-gnc\"  # pgff|uniform|gnc|pgff-gnc\n"));
  EXPECT_THAT(dumped, HasSubstr("\n  mode: \"off\"  # deferred|immediate|off\n"));
  EXPECT_THAT(dumped, HasSubstr("\n  ablation: \"no-coupling\"  # "));
  PgffConfig reread;
  ApplyConfigText(dumped, "dump", reread);
  EXPECT_EQ(DumpConfigYaml(reread), dumped);
  EXPECT_EQ(reread.hypotheses.mode, LoopMode::kOff);
  EXPECT_EQ(reread.gnc.loss, GncLoss::kGemanMcClure);
}

std::string ErrorOf(const std::string& yaml) {
  PgffConfig config;
  try {
    ApplyConfigText(yaml, "my.yaml", config);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigEnumsTest, UnknownValueNamesFileLineKeyAndAllowedValues) {
  EXPECT_EQ(ErrorOf("run:\n  seed: 3\n  method: magic\n"),
            "my.yaml:3: run.method: must be one of pgff|uniform|gnc|pgff-gnc (got 'magic')");
  EXPECT_EQ(ErrorOf("hypotheses:\n  mode: Deferred\n"),
            "my.yaml:2: hypotheses.mode: must be one of deferred|immediate|off (got 'Deferred')");
  EXPECT_EQ(
      ErrorOf("consensus:\n  ablation: 1\n"),
      "my.yaml:2: consensus.ablation: must be one of none|no-surprise|no-particles|no-coupling (got '1')");
  EXPECT_THAT(ErrorOf("pose_graph:\n  loop_loss: [cauchy]\n"),
              HasSubstr("my.yaml:2: pose_graph.loop_loss: expected a string, found a list"));
}

TEST(ConfigEnumsTest, ParseOrThrowNamesTheFieldAndTheAllowedValues) {
  try {
    ParseSpellingOrThrow<RunMode>("lidar", "--mode");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--mode: must be one of auto|lidar-inertial|lidar-only (got 'lidar')");
  }
}

TEST(ConfigEnumsTest, ValidateNamesAValueOutsideTheTable) {
  PgffConfig c;
  c.preprocess.deskew = static_cast<DeskewMode>(5);  // only a cast can make one
  const ValidationErrors errors = c.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "preprocess.deskew: must be one of auto|imu|none (got 5)");
}

}  // namespace
}  // namespace pgff
