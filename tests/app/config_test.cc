#include "pgff/app/config_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& yaml) {
  PgffConfig config;
  try {
    ApplyConfigText(yaml, "my.yaml", config);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigTest, DefaultsAreThePaperTable1Values) {
  const PgffConfig c;
  EXPECT_EQ(c.surprise.k, 20);
  EXPECT_DOUBLE_EQ(c.surprise.voxel_size_m, 0.5);
  EXPECT_EQ(c.surprise.region_radius_voxels, 3);
  EXPECT_DOUBLE_EQ(c.surprise.alpha_s, 2.0);
  EXPECT_EQ(c.consensus.num_particles, 50);
  EXPECT_DOUBLE_EQ(c.consensus.tau_c_m, 0.3);
  EXPECT_DOUBLE_EQ(c.consensus.beta, 2.0);
  EXPECT_DOUBLE_EQ(c.consensus.gamma, 0.5);
  EXPECT_DOUBLE_EQ(c.scan_context.tau_init, 0.7);
  EXPECT_DOUBLE_EQ(c.hypotheses.tau_commit, 50.0);
  EXPECT_DOUBLE_EQ(c.hypotheses.tau_reject, 0.01);
  EXPECT_EQ(c.hypotheses.h_max, 20);
  EXPECT_TRUE(c.Validate().empty());
}

TEST(ConfigTest, AppliesKeysOfKnownSections) {
  PgffConfig config;
  ApplyConfigText("surprise:\n  k: 30\n  alpha_s: 1.5\nsensor:\n  t_imu_lidar_m: [0.1, -0.2, 0.3]\n"
                  "run:\n  method: uniform\n",
                  "my.yaml", config);
  EXPECT_EQ(config.surprise.k, 30);
  EXPECT_DOUBLE_EQ(config.surprise.alpha_s, 1.5);
  EXPECT_DOUBLE_EQ(config.sensor.t_imu_lidar_m.y(), -0.2);
  EXPECT_EQ(config.run.method, OdometryMethod::kUniform);
  EXPECT_EQ(config.consensus.num_particles, 50);  // untouched
}

TEST(ConfigTest, UnknownKeyNamesKeyFileAndLine) {
  const std::string error = ErrorOf("surprise:\n  k: 30\n  alpha: 1.5\n");
  EXPECT_THAT(error, HasSubstr("my.yaml:3"));
  EXPECT_THAT(error, HasSubstr("unknown key 'surprise.alpha'"));
  EXPECT_THAT(error, HasSubstr("alpha_s"));  // lists the allowed keys
}

TEST(ConfigTest, UnknownSectionNamesSectionAndLine) {
  const std::string error = ErrorOf("run:\n  seed: 3\nparticles:\n  m: 4\n");
  EXPECT_THAT(error, HasSubstr("my.yaml:3"));
  EXPECT_THAT(error, HasSubstr("unknown section 'particles'"));
}

TEST(ConfigTest, WrongTypeNamesTheValue) {
  const std::string error = ErrorOf("surprise:\n  k: twenty\n");
  EXPECT_THAT(error, HasSubstr("my.yaml:2"));
  EXPECT_THAT(error, HasSubstr("surprise.k: expected an integer, found 'twenty'"));
  EXPECT_THAT(ErrorOf("sensor:\n  t_imu_lidar_m: [1, 2]\n"), HasSubstr("list of 3 numbers"));
}

TEST(ConfigTest, AKeyThatIsAListOrAMapIsAnInputErrorNamingTheLine) {
  PgffConfig config;
  for (const char* yaml : {"[a, b]: 1\n", "surprise:\n  {k: 1}: 2\n", "surprise:\n  ? [k]\n  : 3\n"}) {
    try {
      ApplyConfigText(yaml, "my.yaml", config);
      ADD_FAILURE() << "no error for " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("my.yaml:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("a key must be a name"), std::string::npos) << e.what();
    }
  }
}

// Found by fuzz_config: these 23 bytes hung YAML::LoadAll (yaml-cpp 0.7) for ever, and YAML::Load reads
// them as nothing; both are now an error naming the line.
TEST(ConfigTest, ContentYamlCppCannotReadIsAnErrorNotAHangOrAnEmptyConfig) {
  const std::string text = "# Sonull\xad\xffroke\x82\x99r\n,!re\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr("my.yaml:2: no YAML could be read"));
  EXPECT_EQ(ErrorOf("# only a comment\n\n"), "");
}

TEST(ConfigTest, SyntaxErrorNamesTheLine) {
  EXPECT_THAT(ErrorOf("run:\n  seed: [1, 2\n"), HasSubstr("YAML syntax error"));
}

TEST(ConfigTest, ValidateReportsEveryProblemWithItsKey) {
  PgffConfig config;
  config.consensus.gamma = 1.5;
  config.run.method = static_cast<OdometryMethod>(9);  // a YAML spelling cannot be wrong here (enums test)
  const ValidationErrors errors = config.Validate();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_THAT(errors[0], HasSubstr("run.method: must be one of pgff|uniform|gnc|pgff-gnc (got 9)"));
  EXPECT_THAT(errors[1], HasSubstr("consensus.gamma: must be in [0, 1] (got 1.5)"));
  EXPECT_THROW(ValidateOrThrow(config, "test"), InputError);
}

TEST(ConfigTest, DumpReadsBackToTheSameConfiguration) {
  PgffConfig config;
  ApplyPreset("os1-64", config);
  config.consensus.sigma_d_m = 0.123456789012345;
  config.run.seed = 77;
  const std::string dumped = DumpConfigYaml(config);
  PgffConfig reread;
  ApplyConfigText(dumped, "dump", reread);
  EXPECT_EQ(DumpConfigYaml(reread), dumped);
  EXPECT_DOUBLE_EQ(reread.consensus.sigma_d_m, 0.123456789012345);
  EXPECT_DOUBLE_EQ(reread.sensor.rpy_imu_lidar_deg.z(), 180.0);
  EXPECT_EQ(reread.run.seed, 77);
}

TEST(ConfigTest, EveryPresetLoadsAndValidates) {
  const std::vector<std::string> names = PresetNames();
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("hdl32", "hdl64", "vlp16", "os1-64"));
  for (const std::string& name : names) {
    PgffConfig config;
    ApplyPreset(name, config);
    EXPECT_TRUE(config.Validate().empty()) << name;
    EXPECT_EQ(Spelling(config.sensor.lidar_model), name);
  }
  PgffConfig hdl64;
  ApplyPreset("hdl64", hdl64);
  EXPECT_EQ(hdl64.sensor.num_rings, 64);
}

TEST(ConfigTest, UnknownPresetListsTheKnownOnes) {
  PgffConfig config;
  try {
    ApplyPreset("hdl128", config);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown preset 'hdl128'"));
    EXPECT_THAT(e.what(), HasSubstr("vlp16"));
  }
}

TEST(ConfigTest, ConfigFileErrorsNameThePath) {
  const auto dir = test::MakeTempDir("config");
  const auto path = dir / "bad.yaml";
  std::ofstream(path) << "iekf:\n  max_iterations: 4\n  max_iters: 5\n";
  PgffConfig config;
  try {
    ApplyConfigFile(path, config);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string() + ":3"));
  }
  EXPECT_THROW(ApplyConfigFile(dir / "missing.yaml", config), InputError);
}

}  // namespace
}  // namespace pgff
