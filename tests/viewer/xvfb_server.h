// An Xvfb server for one test process: started on a display number it chooses, waited for with a bound, and
// stopped (SIGTERM, then SIGKILL) with its lock and socket removed at the end.
#pragma once

#include <sys/types.h>

#include <string>

namespace pgff::viewer::testing {

class XvfbServer {
 public:
  /// Empty when Xvfb is not on PATH.
  static std::string FindXvfb();

  /// Starts `xvfb` on a display it chooses (-displayfd); false (with `error`) when it does not come up
  /// within `timeout_s`.
  bool Start(const std::string& xvfb, double timeout_s, std::string* error);
  void Stop();
  ~XvfbServer() { Stop(); }

  /// ":N" for DISPLAY.
  std::string Display() const { return ":" + std::to_string(display_); }

 private:
  pid_t pid_ = -1;
  int display_ = -1;
};

}  // namespace pgff::viewer::testing
