#include "pgff/experiments/subprocess.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "pgff/common/error.h"

extern char** environ;

namespace pgff::experiments {

namespace fs = std::filesystem;

fs::path SelfExecutable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw RuntimeError(fmt::format("cannot find the pgff executable (/proc/self/exe): {}", ec.message()));
  return self;
}

pid_t SpawnLogged(const fs::path& program, const std::vector<std::string>& args, const fs::path& log_path) {
  std::vector<std::string> argv_storage;
  argv_storage.push_back(program.string());
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0)
    throw RuntimeError(fmt::format("cannot start {}: {}", program.string(), std::strerror(error)));
  return pid;
}

namespace {

ChildExit Wait(pid_t which) {
  ChildExit e;
  int status = 0;
  do {
    e.pid = waitpid(which, &status, 0);
  } while (e.pid < 0 && errno == EINTR);
  if (e.pid < 0) throw RuntimeError(fmt::format("waitpid: {}", std::strerror(errno)));
  if (WIFEXITED(status)) {
    e.ok = WEXITSTATUS(status) == 0;
    e.description = fmt::format("exit status {}", WEXITSTATUS(status));
  } else if (WIFSIGNALED(status)) {
    e.description = fmt::format("killed by signal {}", WTERMSIG(status));
  } else {
    e.description = "ended abnormally";
  }
  return e;
}

}  // namespace

ChildExit WaitForAnyChild() {
  return Wait(-1);
}

ChildExit WaitForChild(pid_t pid) {
  return Wait(pid);
}

std::string ErrorLine(const fs::path& log_path) {
  std::ifstream in(log_path);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    last = line;
    if (line.find("error:") != std::string::npos) last_error = line;
  }
  return last_error.empty() ? last : last_error;
}

}  // namespace pgff::experiments
