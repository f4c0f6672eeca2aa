#include "pgff/app/progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace pgff {
namespace {

using ::testing::HasSubstr;

std::string ReadAll(std::FILE* f) {
  std::rewind(f);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  return out;
}

TEST(ProgressTest, StatusLineShowsRateAndEta) {
  double now = 0.0;
  ProgressOptions options;
  options.enabled = false;
  ProgressReporter progress("run", 100, options, stderr, [&now] { return now; });
  now = 5.0;
  progress.Update(25);
  EXPECT_EQ(progress.StatusLine(), "run  25/100 frames (25.0%)  5.0 frames/s  ETA 15 s");
}

TEST(ProgressTest, PlainModePrintsOneLinePerInterval) {
  std::FILE* f = std::tmpfile();
  double now = 0.0;
  ProgressOptions options;
  options.terminal = false;
  options.log_interval_s = 10.0;
  {
    ProgressReporter progress("sim", 0, options, f, [&now] { return now; });
    for (int i = 1; i <= 25; ++i) {
      now = i;  // one frame per second
      progress.Update(static_cast<std::size_t>(i));
    }
  }
  const std::string out = ReadAll(f);
  std::fclose(f);
  // Lines at t = 10 and 20, then the final one from the destructor.
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3);
  EXPECT_THAT(out, HasSubstr("sim  10 frames  1.0 frames/s\n"));
  EXPECT_THAT(out, HasSubstr("sim  25 frames  1.0 frames/s  done in 25 s\n"));
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

TEST(ProgressTest, TerminalModeRedrawsInPlace) {
  std::FILE* f = std::tmpfile();
  double now = 0.0;
  ProgressOptions options;
  options.terminal = true;
  ProgressReporter progress("run", 10, options, f, [&now] { return now; });
  now = 1.0;
  progress.Update(5);
  progress.Finish();
  const std::string out = ReadAll(f);
  std::fclose(f);
  EXPECT_THAT(out, HasSubstr("\r\033[Krun  5/10 frames (50.0%)  5.0 frames/s  ETA 1.0 s"));
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1);
}

TEST(ProgressTest, QuietPrintsNothing) {
  std::FILE* f = std::tmpfile();
  double now = 0.0;
  ProgressOptions options;
  options.enabled = false;
  {
    ProgressReporter progress("run", 10, options, f, [&now] { return now; });
    now = 100.0;
    progress.Update(10);
  }
  EXPECT_EQ(ReadAll(f), "");
  std::fclose(f);
}

TEST(ProgressTest, FormatsDurations) {
  EXPECT_EQ(FormatDuration(3.25), "3.2 s");
  EXPECT_EQ(FormatDuration(42), "42 s");
  EXPECT_EQ(FormatDuration(200), "3 min 20 s");
  EXPECT_EQ(FormatDuration(3720), "1 h 02 min");
}

}  // namespace
}  // namespace pgff
