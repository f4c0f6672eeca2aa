#include "pgff/app/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace pgff {

namespace {

double SteadySeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{} min {:02} s", s / 60, s % 60);
  if (seconds < 10) return fmt::format("{:.1f} s", seconds);
  return fmt::format("{} s", s);
}

ProgressReporter::ProgressReporter(std::string label, std::size_t total, ProgressOptions options,
                                   std::FILE* stream, Clock clock)
    : label_(std::move(label)),
      total_(total),
      options_(std::move(options)),
      stream_(stream),
      clock_(clock ? std::move(clock) : Clock(SteadySeconds)),
      terminal_(options_.terminal.value_or(isatty(fileno(stream)) != 0)),
      start_s_(clock_()),
      last_print_s_(start_s_) {}

ProgressReporter::~ProgressReporter() { Finish(); }

std::string ProgressReporter::StatusLine() const {
  const double elapsed = clock_() - start_s_;
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  std::string line = fmt::format("{}  {}", label_, done_);
  if (total_ > 0) {
    line += fmt::format("/{} {} ({:.1f}%)", total_, options_.unit, 100.0 * static_cast<double>(done_) / total_);
  } else {
    line += " " + options_.unit;
  }
  line += fmt::format("  {:.1f} {}/s", rate, options_.unit);
  if (total_ > 0 && rate > 0 && done_ < total_) {
    line += "  ETA " + FormatDuration(static_cast<double>(total_ - done_) / rate);
  }
  return line;
}

void ProgressReporter::Update(std::size_t done) {
  done_ = std::max(done_, done);
  if (!options_.enabled || finished_) return;
  const double now = clock_();
  const double interval = terminal_ ? options_.redraw_interval_s : options_.log_interval_s;
  if (now - last_print_s_ < interval) return;
  last_print_s_ = now;
  Print(false);
}

void ProgressReporter::Finish() {
  if (finished_) return;
  finished_ = true;
  if (options_.enabled) Print(true);
}

void ProgressReporter::Print(bool final_line) {
  std::string line = StatusLine();
  if (final_line) line += fmt::format("  done in {}", FormatDuration(clock_() - start_s_));
  if (terminal_) {
    fmt::print(stream_, "\r\033[K{}{}", line, final_line ? "\n" : "");
  } else {
    fmt::print(stream_, "{}\n", line);
  }
  std::fflush(stream_);
}

}  // namespace pgff
