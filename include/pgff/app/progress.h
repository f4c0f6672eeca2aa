// Progress of long work (DESIGN.md section 4): on a terminal one line redrawn in place with
// done/total, rate and ETA; otherwise a plain line every `log_interval_s` seconds, so logs stay readable.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

namespace pgff {

struct ProgressOptions {
  bool enabled = true;               ///< false (--quiet) prints nothing
  std::optional<bool> terminal;      ///< force TTY or plain mode; unset = detect isatty(stream)
  double redraw_interval_s = 0.1;    ///< TTY redraw period
  double log_interval_s = 10.0;      ///< plain-mode period between lines
  std::string unit = "frames";
};

class ProgressReporter {
 public:
  using Clock = std::function<double()>;  ///< seconds since an arbitrary epoch

  /// total = 0 means unknown (no percentage or ETA). Writes to `stream` (stderr by default).
  ProgressReporter(std::string label, std::size_t total, ProgressOptions options = {},
                   std::FILE* stream = stderr, Clock clock = {});
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Reports that `done` units are complete (monotonic). Cheap when nothing is printed.
  void Update(std::size_t done);
  /// Prints the final line (done, elapsed, mean rate). Called by the destructor if not called before.
  void Finish();

  /// The line that would be shown now, e.g. "run  120/600 frames (20.0%)  9.8 frames/s  ETA 49 s".
  std::string StatusLine() const;

 private:
  void Print(bool final_line);

  std::string label_;
  std::size_t total_;
  ProgressOptions options_;
  std::FILE* stream_;
  Clock clock_;
  bool terminal_;
  double start_s_;
  double last_print_s_;
  std::size_t done_ = 0;
  bool finished_ = false;
};

/// "1 h 02 min", "3 min 20 s", "42 s": durations for humans.
std::string FormatDuration(double seconds);

}  // namespace pgff
