// Child processes of the pgff binary itself (`pgff bench --jobs N`): each run of a suite in its own process,
// so runs share nothing (TBB's global thread limit, OpenMP settings, memory) and N of them use N cores.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace pgff::experiments {

/// The running executable (/proc/self/exe); RuntimeError when it cannot be read.
std::filesystem::path SelfExecutable();

/// Starts `program args...` with stdout and stderr appended to log_path; returns its pid. RuntimeError
/// (naming the program and the reason) when it cannot be started.
pid_t SpawnLogged(const std::filesystem::path& program, const std::vector<std::string>& args,
                  const std::filesystem::path& log_path);

struct ChildExit {
  pid_t pid = -1;
  bool ok = false;          ///< exited with status 0
  std::string description;  ///< "exit status 2", "killed by signal 9"
};

/// Waits for any child of this process to end.
ChildExit WaitForAnyChild();
/// Waits for the child `pid` to end (`pgff batch --slurm`: one sbatch at a time).
ChildExit WaitForChild(pid_t pid);

/// A failed child's error message from its log: the last line holding "error:" (pgff's error lines;
/// stderr reaches the log before buffered stdout), else the last non-empty line, else "".
std::string ErrorLine(const std::filesystem::path& log_path);

}  // namespace pgff::experiments
