// report.html opens in a real browser: Debian's headless chromium takes a screenshot, which must not be
// blank and must show the figures (saturated plot colours, not only text). Skipped without chromium.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "pgff/render/image.h"
#include "pgff/render/report.h"
#include "synthetic_results.h"

namespace pgff::render {
namespace {

namespace fs = std::filesystem;

std::string FindBrowser() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser"}) {
    std::size_t start = 0;
    while (start <= dirs.size()) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return candidate.string();
      start = end + 1;
    }
  }
  return "";
}

TEST(ReportInBrowser, ChromiumShowsTheFigures) {
  const std::string browser = FindBrowser();
  if (browser.empty()) {
    GTEST_SKIP() << "chromium is not installed (Debian package 'chromium', see scripts/install_deps.sh); "
                    "the report was not checked in a browser";
  }
  const fs::path dir = testing::FreshDir("browser");
  testing::WriteSyntheticResults(dir);
  ReportOptions options;
  options.quiet = true;
  const ReportSummary summary = WriteReport(dir, options);
  const fs::path shot = dir / "screenshot.png";
  const std::string command = "'" + browser +
                              "' --headless --no-sandbox --disable-gpu --hide-scrollbars "
                              "--window-size=1200,2400 --screenshot='" +
                              shot.string() + "' 'file://" + fs::absolute(summary.html).string() + "' > '" +
                              (dir / "chromium.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const Image image = ReadPng(shot);
  EXPECT_EQ(image.width, 1200);
  const std::size_t not_white = CountPixelsUnlike(image, {255, 255, 255, 255}, 10);
  EXPECT_GT(not_white, image.pixels.size() / 20) << "screenshot is (nearly) blank";
  std::size_t saturated = 0;
  for (const Rgba8& p : image.pixels) {
    const int hi = std::max({p.r, p.g, p.b}), lo = std::min({p.r, p.g, p.b});
    if (hi - lo > 80) ++saturated;
  }
  EXPECT_GT(saturated, image.pixels.size() / 100) << "no figure colours: the images did not load";
}

}  // namespace
}  // namespace pgff::render
