#include "xvfb_server.h"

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

bool XvfbServer::Start(const std::string& xvfb, double timeout_s, std::string* error) {
  for (int display = 90; display < 190; ++display) {
    std::error_code ec;
    if (fs::exists(Socket(display), ec) || fs::exists(Lock(display), ec)) continue;
    const std::string name = ":" + std::to_string(display);
    std::vector<std::string> args = {xvfb,           name,        "-screen", "0",
                                     "1280x1024x24", "-nolisten", "tcp",     "-noreset"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, xvfb.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
      *error = "cannot start " + xvfb;
      return false;
    }
    display_ = display;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
      if (fs::exists(Socket(display), ec)) return true;
      if (Exited(pid_)) {  // lost a race for this display: try the next one
        pid_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    Stop();
  }
  *error = "Xvfb did not come up on any display from :90 to :189";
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
