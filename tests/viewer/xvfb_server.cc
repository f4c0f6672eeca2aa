#include "xvfb_server.h"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace pgff::viewer::testing {

namespace fs = std::filesystem;

namespace {

fs::path Socket(int display) {
  return "/tmp/.X11-unix/X" + std::to_string(display);
}
fs::path Lock(int display) {
  return "/tmp/.X" + std::to_string(display) + "-lock";
}

bool Exited(pid_t pid) {
  int status = 0;
  return waitpid(pid, &status, WNOHANG) == pid;
}

}  // namespace

std::string XvfbServer::FindXvfb() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir) / "Xvfb";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

// Xvfb chooses a free display itself and writes its number to the -displayfd pipe once it accepts
// connections. Checking for a free lock file first and then starting raced between the test processes that
// ctest runs in parallel: two servers took the same number, the loser exited, and its test then drew on
// (and lost) the winner's display when that test process ended.
bool XvfbServer::Start(const std::string& xvfb, double timeout_s, std::string* error) {
  int fds[2];
  if (::pipe(fds) != 0) {
    *error = "cannot create a pipe for Xvfb -displayfd";
    return false;
  }
  std::vector<std::string> args = {xvfb,        "-displayfd", std::to_string(fds[1]),
                                   "-screen",   "0",          "1280x1024x24",
                                   "-nolisten", "tcp",        "-noreset"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  const int spawned = posix_spawn(&pid_, xvfb.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (spawned != 0) {
    ::close(fds[0]);
    pid_ = -1;
    *error = "cannot start " + xvfb;
    return false;
  }
  std::string number;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd pfd{fds[0], POLLIN, 0};
    if (::poll(&pfd, 1, 50) > 0) {
      char c = 0;
      if (::read(fds[0], &c, 1) != 1) break;  // closed without a number: Xvfb failed
      if (c == '\n') break;
      number += c;
    }
    if (Exited(pid_)) {
      pid_ = -1;
      break;
    }
  }
  ::close(fds[0]);
  if (!number.empty() && pid_ > 0) {
    display_ = std::stoi(number);
    return true;
  }
  Stop();
  *error = "Xvfb did not report a display within the time allowed";
  return false;
}

void XvfbServer::Stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  for (int i = 0; i < 100 && !Exited(pid_); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (::kill(pid_, 0) == 0) {  // still running: a killed Xvfb leaves its lock and socket behind
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    std::error_code ec;
    fs::remove(Lock(display_), ec);
    fs::remove(Socket(display_), ec);
  }
  pid_ = -1;
}

}  // namespace pgff::viewer::testing
