// The batch plan (folder names, list file, command lines, resumption), the Slurm scripts and the map
// residual, without running anything.
#include "pgff/batch/batch_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>

#include "pgff/batch/batch_runner.h"
#include "pgff/batch/map_quality.h"
#include "pgff/batch/slurm.h"
#include "pgff/common/error.h"
#include "shared_data.h"

namespace pgff::batch {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Names(const std::vector<BatchLog>& logs) {
  std::vector<std::string> names;
  for (const BatchLog& l : logs) names.push_back(l.name);
  return names;
}

TEST(BatchPlan, FolderNamesComeFromTheLogNamesWithCollisionsResolved) {
  std::vector<BatchLog> logs =
      LogsFromArguments({"/d/site/a/walk.bag", "/d/site/b/walk.bag", "/d/site/b/walk.db3",
                         "/d/x/2024 05 01.pcap", "/d/seq/", "/d/slurm.bag", "/d/c/walk.bag"});
  AssignFolderNames(logs);
  // The second walk gets its parent's name; the third, whose parent name is taken too, a number; the
  // batch's own "slurm" folder is never a log's.
  EXPECT_EQ(Names(logs), (std::vector<std::string>{"walk", "b_walk", "b_walk-2", "2024_05_01", "seq",
                                                   "d_slurm", "c_walk"}));
}

TEST(BatchPlan, ListFileGivesAbsolutePathsAndPerLogOverrides) {
  const fs::path dir = test::MakeTempDir("batch_list");
  std::ofstream(dir / "logs.txt") << "# site A\n\nrun1.bag --frames 0:100 --seed 3\n"
                                  << "  sub/run2.bag   --config cfg.yaml\n";
  const std::vector<BatchLog> logs = ReadListFile(dir / "logs.txt");
  ASSERT_EQ(logs.size(), 2u);
  EXPECT_EQ(logs[0].input, (dir / "run1.bag").string());
  EXPECT_EQ(logs[0].overrides, (std::vector<std::string>{"--frames", "0:100", "--seed", "3"}));
  EXPECT_EQ(logs[1].input, (dir / "sub/run2.bag").string());
  EXPECT_EQ(logs[1].overrides, (std::vector<std::string>{"--config", (dir / "cfg.yaml").string()}));
  fs::remove_all(dir);
}

TEST(BatchPlan, ListFileErrorsNameTheLineAndTheOption) {
  const fs::path dir = test::MakeTempDir("batch_list_bad");
  std::ofstream(dir / "logs.txt") << "a.bag\nb.bag --out elsewhere\n";
  try {
    ReadListFile(dir / "logs.txt");
    FAIL() << "accepted --out";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("logs.txt:2: '--out' is not a `pgff run` option"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "logs.txt") << "a.bag --seed\n";
  EXPECT_THROW(ReadListFile(dir / "logs.txt"), InputError);
  std::ofstream(dir / "logs.txt") << "# nothing\n";
  EXPECT_THROW(ReadListFile(dir / "logs.txt"), InputError);
  fs::remove_all(dir);
}

TEST(BatchPlan, TheLoopDescriptorIsPassedOnToTheRuns) {
  EXPECT_EQ(CheckRunOptions({"--loop-descriptor", "std"}, "test", "/base"),
            (std::vector<std::string>{"--loop-descriptor", "std"}));
  const std::vector<std::string>& flags = RunOptionFlags();
  EXPECT_NE(std::find(flags.begin(), flags.end(), "--loop-descriptor"), flags.end());
}

BatchPlan TwoLogPlan(const fs::path& out) {
  BatchPlan plan;
  plan.out = out;
  plan.pgff = "/opt/pgff/bin/pgff";
  plan.run_options = {"--method", "uniform", "--seed", "1"};
  plan.logs = {{"/logs/a", "a", {}}, {"/logs/it's b", "b", {"--seed", "9", "--frames", "0:50"}}};
  return plan;
}

TEST(BatchPlan, AnOverrideReplacesTheBatchValueOfItsFlag) {
  const BatchPlan plan = TwoLogPlan("/out");
  EXPECT_EQ(RunArguments(plan, plan.logs[0]),
            (std::vector<std::string>{"--quiet", "run", "/logs/a", "--method", "uniform", "--seed", "1",
                                      "--out", "/out/a", "--overwrite"}));
  EXPECT_EQ(RunArguments(plan, plan.logs[1]),
            (std::vector<std::string>{"--quiet", "run", "/logs/it's b", "--method", "uniform", "--seed", "9",
                                      "--frames", "0:50", "--out", "/out/b", "--overwrite"}));
}

TEST(BatchPlan, ALogIsCompleteOnlyWithStatusCompleteAndTheSameCommandLine) {
  const fs::path out = test::MakeTempDir("batch_complete");
  BatchPlan plan = TwoLogPlan(out);
  fs::create_directories(out / "a");
  nlohmann::json command = {plan.pgff.string()};
  for (const std::string& a : RunArguments(plan, plan.logs[0])) command.push_back(a);
  std::ofstream(out / "a" / "run.json") << nlohmann::json{{"status", "complete"}, {"command_line", command}};
  EXPECT_TRUE(LogComplete(plan, plan.logs[0]));
  EXPECT_EQ(PendingLogs(plan), (std::vector<std::size_t>{1}));
  plan.run_options[3] = "2";  // another seed: the folder is not this batch's result
  EXPECT_FALSE(LogComplete(plan, plan.logs[0]));
  plan.run_options[3] = "1";
  std::ofstream(out / "a" / "run.json") << nlohmann::json{{"status", "stopped"}, {"command_line", command}};
  EXPECT_FALSE(LogComplete(plan, plan.logs[0]));
  fs::remove_all(out);
}

TEST(BatchPlan, PlanRoundTripsThroughItsFile) {
  const fs::path out = test::MakeTempDir("batch_plan_file");
  const BatchPlan plan = TwoLogPlan(out);
  WritePlan(plan);
  const BatchPlan back = ReadPlan(out);
  EXPECT_EQ(back.pgff, plan.pgff);
  EXPECT_EQ(back.run_options, plan.run_options);
  ASSERT_EQ(back.logs.size(), 2u);
  EXPECT_EQ(back.logs[1].input, "/logs/it's b");
  EXPECT_EQ(back.logs[1].overrides, plan.logs[1].overrides);
  EXPECT_THROW(ReadPlan(out / "nope"), InputError);
  fs::remove_all(out);
}

TEST(SlurmScript, EachTaskRunsTheLocalCommandLineQuotedForBash) {
  const BatchPlan plan = TwoLogPlan("/out");
  SlurmOptions o;
  o.partition = "cpu";
  o.time = "02:00:00";
  o.mem = "8G";
  o.cpus = 4;
  const std::string s = ArrayScript(plan, {1}, o);
  for (const char* line :
       {"#SBATCH --array=1\n", "#SBATCH --partition=cpu\n", "#SBATCH --time=02:00:00\n", "#SBATCH --mem=8G\n",
        "#SBATCH --cpus-per-task=4\n", "#SBATCH --output=/out/slurm/task_%a.out\n"}) {
    EXPECT_NE(s.find(line), std::string::npos) << line << s;
  }
  EXPECT_NE(s.find("  1) dir='/out/b'; log='/out/b.log'; command=('/opt/pgff/bin/pgff' '--quiet' 'run' "
                   "'/logs/it'\\''s b' '--method' 'uniform' '--seed' '9' '--frames' '0:50' '--out' '/out/b' "
                   "'--overwrite') ;;"),
            std::string::npos)
      << s;
  EXPECT_EQ(s.find("  0)"), std::string::npos) << "a task for a log that is not pending";
  const std::string summary = SummaryScript(plan, o);
  EXPECT_NE(summary.find("exec '/opt/pgff/bin/pgff' --quiet batch --summarize '/out'\n"), std::string::npos);
  EXPECT_EQ(summary.find("--cpus-per-task"), std::string::npos);
}

TEST(SlurmScript, DryRunWritesTheScriptsOfThePendingLogsOnly) {
  const fs::path out = test::MakeTempDir("batch_dry");
  BatchPlan plan = TwoLogPlan(out);
  SlurmOptions o;
  o.dry_run = true;
  const SlurmSubmission s = SubmitToSlurm(plan, o);
  EXPECT_EQ(s.tasks, (std::vector<std::size_t>{0, 1}));
  EXPECT_TRUE(s.array_job_id.empty());
  EXPECT_TRUE(fs::is_regular_file(out / "slurm" / "batch_array.sh"));
  EXPECT_TRUE(fs::is_regular_file(out / "slurm" / "batch_summary.sh"));
  EXPECT_TRUE(fs::is_regular_file(out / kBatchPlanJson));
  EXPECT_NE(fs::status(out / "slurm" / "batch_array.sh").permissions() & fs::perms::owner_exec,
            fs::perms::none);
  fs::remove_all(out);
}

// Points on z = 0 with z noise uniform in [-a, a]: the RMS distance to the plane is a / sqrt(3).
TEST(MapResidual, IsTheSurfaceThickness) {
  AttributedCloud flat, thick;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> xy(0.0f, 10.0f), z(-0.03f, 0.03f);
  for (int k = 0; k < 40000; ++k) {
    const float x = xy(rng), y = xy(rng);
    flat.points.emplace_back(x, y, 0.0f);
    thick.points.emplace_back(x, y, z(rng));
  }
  MapResidualParams params;
  params.neighbours = 30;
  const MapResidual r_flat = ComputeMapResidual(flat, params), r_thick = ComputeMapResidual(thick, params);
  EXPECT_GT(r_flat.samples, 10000u);
  EXPECT_LT(r_flat.median_m, 1e-6);
  // A neighbourhood's own plane fits part of the noise: the residual is a little below a / sqrt(3).
  EXPECT_NEAR(r_thick.median_m, 0.03 / std::sqrt(3.0), 0.004);
  EXPECT_EQ(ComputeMapResidual(AttributedCloud{}).samples, 0u);
}

}  // namespace
}  // namespace pgff::batch
