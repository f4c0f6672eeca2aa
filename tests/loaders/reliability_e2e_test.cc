// Issue 25 through the `pgff` binary: signals, a full disk, bad flags, and the kill test (SIGKILL at
// random points of runs into one folder: after each, the folder is a complete run or says it is not).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "shared_data.h"

namespace {

namespace fs = std::filesystem;

// Starts `pgff ARGS...` with stdout and stderr to `log` (or /dev/null); returns its pid.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log = "/dev/null") {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    std::string binary = PGFF_BINARY;
    argv.push_back(binary.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// The exit code, or 128 + signal.
int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int RunPgff(const std::vector<std::string>& args, const fs::path& log = "/dev/null") {
  return Wait(Spawn(args, log));
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::size_t DataLines(const fs::path& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty() && line[0] != '#';
  return n;
}

// A 30 s vlp16 corridor walk (300 frames, about 2 s to map) in the simulator's format, with its KITTI export.
const fs::path& Sequence() {
  static const fs::path dir = [] {
    const fs::path root = pgff::test::MakeTempDir("reliability_e2e");
    const fs::path seq = root / "seq";
    const int code = RunPgff({"-q", "simulate", "--world", "corridor", "--sensor", "vlp16", "--duration",
                              "30", "--export", "kitti", "--out", seq.string()});
    EXPECT_EQ(code, 0);
    return seq;
  }();
  return dir;
}

fs::path Out(const std::string& name) {
  return Sequence().parent_path() / name;
}

nlohmann::json RunJson(const fs::path& dir) {
  return nlohmann::json::parse(ReadText(dir / "run.json"));
}

TEST(ReliabilityE2e, AbsurdImuValueIsDroppedWithACountAndTheResultsKept) {
  const fs::path seq = Out("seq_imu");
  fs::copy(Sequence(), seq, fs::copy_options::recursive);
  std::string imu = ReadText(Sequence() / "imu.csv");
  // Line 300's accel_x becomes 1e300 (SIGABRT at graph/information.cc before the fix).
  std::size_t pos = 0;
  for (int line = 1; line < 300; ++line) pos = imu.find('\n', pos) + 1;
  for (int comma = 0; comma < 4; ++comma) pos = imu.find(',', pos) + 1;
  imu.replace(pos, imu.find(',', pos) - pos, "1e300");
  std::ofstream(seq / "imu.csv") << imu;
  ASSERT_EQ(RunPgff({"-q", "run", seq.string(), "--frames", "0:60", "--out", Out("r_imu").string()}), 0);
  const nlohmann::json run = RunJson(Out("r_imu"));
  EXPECT_EQ(run["status"], "complete");
  EXPECT_EQ(run["counts"]["imu_samples_dropped"], 1);
  EXPECT_EQ(run["counts"]["frames"], 60);
}

void ExpectInterruptedBy(int signal, const std::string& name) {
  const fs::path out = Out(name);
  const pid_t pid = Spawn({"-q", "run", Sequence().string(), "--out", out.string()});
  // After the first frames are in frames.csv, well before the 300th. The wait is long (60 s): on a loaded
  // machine the first 40 frames took more than the 4 s this once allowed.
  for (int i = 0; i < 3000 && DataLines(out / "frames.csv") < 40; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, signal);
  EXPECT_EQ(Wait(pid), 1);
  const nlohmann::json run = RunJson(out);
  EXPECT_EQ(run["status"], "interrupted");
  const std::size_t frames = run["counts"]["frames"];
  EXPECT_GE(frames, 40u);
  EXPECT_LT(frames, 300u);
  EXPECT_EQ(DataLines(out / "frames.csv"), frames + 1);  // + the header
  EXPECT_EQ(DataLines(out / "trajectory_kitti.txt"), frames);
  EXPECT_TRUE(fs::exists(out / "map.ply"));
}

TEST(ReliabilityE2e, SigintStopsAfterTheCurrentFrameAndWritesAnInterruptedFolder) {
  ExpectInterruptedBy(SIGINT, "r_sigint");
}

TEST(ReliabilityE2e, SigtermStopsAfterTheCurrentFrameAndWritesAnInterruptedFolder) {
  ExpectInterruptedBy(SIGTERM, "r_sigterm");
}

TEST(ReliabilityE2e, SeedMinusOneOnTheCommandLineIsAnError) {
  EXPECT_EQ(RunPgff({"-q", "run", Sequence().string(), "--seed", "-1", "--out", Out("r_seed").string()}), 2);
  EXPECT_FALSE(fs::exists(Out("r_seed")));
}

TEST(ReliabilityE2e, EvalRunWithGroundTruthSharingNoStampIsAnError) {
  const fs::path out = Out("r_eval");
  ASSERT_EQ(RunPgff({"-q", "run", Sequence().string(), "--frames", "0:40", "--out", out.string()}), 0);
  std::ofstream(Out("far_gt.txt")) << "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n3.0 0 0 0 0 0 0 1\n";
  const fs::path log = Out("eval.log");
  EXPECT_EQ(RunPgff({"eval", "run", out.string(), "--gt", Out("far_gt.txt").string()}, log), 2);
  EXPECT_NE(ReadText(log).find("does not match"), std::string::npos) << ReadText(log);
}

TEST(ReliabilityE2e, FifoAsTimesFileIsRefusedAtOnce) {
  const fs::path seq = Out("kitti_fifo");
  fs::copy(Sequence() / "kitti", seq, fs::copy_options::recursive);
  fs::remove(seq / "times.txt");
  ASSERT_EQ(::mkfifo((seq / "times.txt").c_str(), 0600), 0);
  const fs::path log = Out("fifo.log");
  const pid_t pid = Spawn({"-q", "run", seq.string(), "--out", Out("r_fifo").string()}, log);
  int code = -1;
  for (int i = 0; i < 500 && code < 0; ++i) {  // 10 s; it blocked forever before the fix
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (code < 0) {
    ::kill(pid, SIGKILL);
    Wait(pid);
  }
  EXPECT_EQ(code, 2);
  EXPECT_NE(ReadText(log).find("FIFO"), std::string::npos) << ReadText(log);
}

TEST(ReliabilityE2e, FullDiskIsExitOneNotZero) {
  const fs::path mount_point = Out("tiny");
  fs::create_directories(mount_point);
  if (::mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=256k") != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs (needs root)";
  const int code =
      RunPgff({"-q", "run", Sequence().string(), "--frames", "0:60", "--out", (mount_point / "r").string()});
  ::umount(mount_point.c_str());
  EXPECT_EQ(code, 1);
}

TEST(ReliabilityE2e, NonUtf8OutFolderStillGetsRunJson) {
  const fs::path out = Out("r_\xff\xfe");
  ASSERT_EQ(RunPgff({"-q", "run", Sequence().string(), "--frames", "0:30", "--out", out.string()}), 0);
  ASSERT_GT(fs::file_size(out / "run.json"), 100u);
  EXPECT_EQ(RunJson(out)["status"], "complete");
}

// Runs A (frames 0:150) and B (frames 0:90) alternate into one folder with --overwrite; each is killed at a
// random time. After each kill: run.json present means a complete run whose files all agree with it (frame
// rows, KITTI rows, TUM poses); run.json absent means recognisably incomplete; a mix of A's and B's files
// is never a complete-looking folder.
TEST(ReliabilityE2e, KilledRunsLeaveACompleteRunOrAnIncompleteFolderNeverAMix) {
  const fs::path out = Out("r_kill");
  std::mt19937 rng(25);
  std::uniform_int_distribution<int> delay_ms(0, 1200);
  int complete = 0, incomplete = 0;
  for (int k = 0; k < 20; ++k) {
    const std::string frames = k % 2 == 0 ? "0:150" : "0:90";
    const pid_t pid =
        Spawn({"-q", "run", Sequence().string(), "--frames", frames, "--overwrite", "--out", out.string()});
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ::kill(pid, SIGKILL);
    Wait(pid);
    if (!fs::exists(out / "run.json")) {
      ++incomplete;
      continue;
    }
    const nlohmann::json run = RunJson(out);
    ASSERT_EQ(run["status"], "complete") << "kill " << k;
    const std::size_t n = run["counts"]["frames"];
    ASSERT_TRUE(n == 150 || n == 90) << n;
    EXPECT_EQ(DataLines(out / "frames.csv"), n + 1) << "kill " << k;
    EXPECT_EQ(DataLines(out / "trajectory_kitti.txt"), n) << "kill " << k;
    EXPECT_EQ(DataLines(out / "trajectory_tum.txt"), run["counts"]["poses"].get<std::size_t>())
        << "kill " << k;
    EXPECT_NE(ReadText(out / "config_resolved.yaml").find("seed"), std::string::npos);
    ++complete;
  }
  std::printf("kill test: %d complete, %d incomplete of 20\n", complete, incomplete);
  EXPECT_GT(incomplete, 0);  // the kills did land mid-run
}

}  // namespace
