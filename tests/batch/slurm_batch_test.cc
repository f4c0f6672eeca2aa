// `pgff batch --slurm` on a real cluster: the test starts a single-node Slurm cluster on localhost
// (slurm_cluster.sh: Debian's munged, slurmctld and slurmd in a scratch folder with their own ports), maps
// three logs through it and checks that every folder equals the local `--jobs 2` batch's, except timing.
// Skipped with a message without root or without the Slurm binaries (scripts/install_deps.sh installs them).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "batch_test_util.h"
#include "shared_data.h"

namespace pgff::test {
namespace {

namespace fs = std::filesystem;

bool OnPath(const std::string& program) {
  return std::system(("command -v " + program + " > /dev/null 2>&1").c_str()) == 0;
}

// Starts the cluster; stops it (and removes nothing else) when it goes out of scope, also after a failure.
class LocalSlurmCluster {
 public:
  explicit LocalSlurmCluster(fs::path dir) : dir_(std::move(dir)) {
    const int port = 17000 + 2 * (::getpid() % 1000);
    const std::string start = std::string(PGFF_SLURM_CLUSTER_SCRIPT) + " start " + dir_.string() + " " +
                              std::to_string(port) + " > " + (dir_.string() + ".start.log") + " 2>&1";
    started_ = std::system(start.c_str()) == 0;
    ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);  // sbatch and the jobs read it
  }
  ~LocalSlurmCluster() {
    std::system((std::string(PGFF_SLURM_CLUSTER_SCRIPT) + " stop " + dir_.string()).c_str());
    ::unsetenv("SLURM_CONF");
    fs::remove_all(dir_);
    fs::remove(dir_.string() + ".start.log");
  }
  bool started() const { return started_; }
  std::string StartLog() const { return ReadText(dir_.string() + ".start.log"); }
  std::string ControllerLog() const { return ReadText(dir_ / "slurmctld.log"); }

 private:
  fs::path dir_;
  bool started_ = false;
};

// Waits at most `limit` for a file; true when it is there.
bool WaitForFile(const fs::path& path, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  return false;
}

nlohmann::json RowsWithoutTiming(nlohmann::json batch) {
  for (nlohmann::json& r : batch["logs"]) r.erase("frames_per_s");
  return WithoutTiming(batch["logs"]);
}

TEST(SlurmBatch, ThreeLogsThroughALocalClusterEqualTheLocalBatch) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to start slurmctld and slurmd";
  for (const char* program : {"munged", "mungekey", "slurmctld", "slurmd", "sbatch", "sinfo", "scancel"})
    if (!OnPath(program))
      GTEST_SKIP() << program << " not found (apt-get install slurmctld slurmd munge slurm-client)";
  const fs::path root = MakeTempDir("slurm_batch");
  std::string inputs;
  for (int seed : {1, 2, 3}) {
    const fs::path log = root / "logs" / ("walk" + std::to_string(seed));
    SimulateCorridor(log, seed, 4.0);
    inputs += " " + log.string();
  }
  // The local batch first, then moved aside, so that both batches write the same folder paths (run.json
  // holds the command line, with --out).
  const fs::path out = root / "batch", local = root / "batch_local";
  std::string log;
  ASSERT_EQ(RunPgff("batch" + inputs + " --out " + out.string() + " --jobs 2", &log), 0) << log;
  fs::rename(out, local);

  // A short path: munged's socket path must fit in 108 bytes.
  LocalSlurmCluster cluster(fs::temp_directory_path() / ("pgff_slurm_" + std::to_string(::getpid())));
  ASSERT_TRUE(cluster.started()) << cluster.StartLog();
  ASSERT_EQ(RunPgff("batch" + inputs + " --out " + out.string() + " --slurm --time 00:10:00 --cpus 1", &log),
            0)
      << log;
  EXPECT_TRUE(log.find("3 of 3 logs to run") != std::string::npos) << log;
  EXPECT_TRUE(log.find("submitted array job") != std::string::npos) << log;
  ASSERT_TRUE(WaitForFile(out / "batch.json", std::chrono::seconds(240)))
      << "no batch.json after 240 s; " << log << cluster.ControllerLog();

  for (const char* name : {"walk1", "walk2", "walk3"}) {
    EXPECT_EQ(CompareRunFolders(local / name, out / name), "") << name;
    for (const std::string suffix : {".png", "_map.png"}) {
      EXPECT_EQ(ReadText(local / "thumbnails" / (name + suffix)),
                ReadText(out / "thumbnails" / (name + suffix)))
          << name << suffix;
    }
    EXPECT_EQ(ReadJsonText(out / name / "run.json")["status"], "complete");
  }
  EXPECT_EQ(RowsWithoutTiming(ReadJsonText(local / "batch.json")),
            RowsWithoutTiming(ReadJsonText(out / "batch.json")));
  EXPECT_EQ(ReadText(local / "batch_plan.json"), ReadText(out / "batch_plan.json"));

  // Submitted again: every log is complete, only the summary job goes out.
  ASSERT_EQ(RunPgff("batch" + inputs + " --out " + out.string() + " --slurm", &log), 0) << log;
  EXPECT_TRUE(log.find("0 of 3 logs to run") != std::string::npos) << log;
  EXPECT_TRUE(log.find("submitted array job - and summary job") != std::string::npos) << log;
  if (!HasFailure()) fs::remove_all(root);
}

}  // namespace
}  // namespace pgff::test
