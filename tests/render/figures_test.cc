// Every figure renders from a small synthetic results folder; the PNG has the figure's size and is not blank.
#include "pgff/render/figures.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "pgff/common/error.h"
#include "pgff/render/canvas.h"
#include "pgff/render/image.h"
#include "pgff/render/plot.h"
#include "pgff/render/report.h"
#include "synthetic_results.h"

namespace pgff::render {
namespace {

namespace fs = std::filesystem;

class FiguresTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::unsetenv("DISPLAY");
    dir_ = new fs::path(testing::FreshDir("figures"));
    testing::WriteSyntheticResults(*dir_);
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path* dir_;
};
fs::path* FiguresTest::dir_ = nullptr;

FigureOptions Options(int supersample, std::string color_by = "", std::vector<fs::path> compare = {}) {
  FigureOptions o;
  o.supersample = supersample;
  o.color_by = std::move(color_by);
  o.compare = std::move(compare);
  return o;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(FiguresTest, FolderIsReadCompletely) {
  const results::ResultsFolder f = results::LoadResultsFolder(*dir_);
  ASSERT_TRUE(f.frames.has_value());
  EXPECT_EQ(f.frames->rows, 200u);
  EXPECT_EQ(f.trajectory.Size(), 198u);
  ASSERT_TRUE(f.ground_truth.has_value());
  ASSERT_TRUE(f.loops.has_value());
  EXPECT_EQ(f.loops->size(), 6u);
  EXPECT_EQ((*f.loops)[0].status, "committed");
  EXPECT_GE((*f.loops)[0].posterior_history.size(), 5u);
  EXPECT_EQ(f.snapshots.size(), 1u);
  EXPECT_DOUBLE_EQ(f.ConfigNumber("consensus", "gamma").value_or(-1), 0.5);
  // Frame 2 is the first with a pose; frame 0 has none.
  EXPECT_TRUE(f.FramePosition(2).has_value());
  EXPECT_FALSE(f.FramePosition(0).has_value());
  EXPECT_NEAR((*f.FramePosition(2) - f.trajectory.Position(0)).norm(), 0.0, 1e-9);
}

TEST_F(FiguresTest, EveryFigureRendersAtItsSizeAndIsNotBlank) {
  const results::ResultsFolder folder = results::LoadResultsFolder(*dir_);
  const std::map<std::string, std::pair<int, int>> sizes = {
      {"trajectory", {1300, 1100}}, {"map", {1400, 1150}},     {"weights", {1500, 1150}},
      {"neff", {1300, 950}},        {"failure", {1400, 1000}}, {"hypotheses", {1300, 950}},
      {"runtime", {1300, 1050}}};
  ASSERT_EQ(Figures().size(), sizes.size());
  for (const FigureInfo& info : Figures()) {
    SCOPED_TRACE(info.name);
    EXPECT_EQ(MissingData(info.name, folder), "");
    const fs::path out = *dir_ / "figs" / (info.name + ".png");
    const FigureResult r = RenderFigure(info.name, folder, out, Options(1));
    EXPECT_FALSE(r.caption.empty());
    const Image image = ReadPng(out);
    EXPECT_EQ(image.width, sizes.at(info.name).first);
    EXPECT_EQ(image.height, sizes.at(info.name).second);
    const double share = static_cast<double>(CountPixelsUnlike(image, {255, 255, 255, 255}, 10)) /
                         (image.width * image.height);
    EXPECT_GT(share, 0.03) << "figure is (nearly) blank";
  }
}

TEST_F(FiguresTest, TrajectoryColouredByErrorAndComparedRuns) {
  const fs::path other = testing::FreshDir("figures_other");
  testing::WriteSyntheticResults(other, {.map = false, .snapshots = false, .loops = false, .drift = 0.2});
  const results::ResultsFolder folder = results::LoadResultsFolder(*dir_);
  const FigureResult r = RenderFigure("trajectory", folder, *dir_ / "cmp.png", Options(1, "error", {other}));
  EXPECT_NE(r.caption.find("ATE RMSE"), std::string::npos) << r.caption;
  EXPECT_NE(r.caption.find("2 committed loop edges"), std::string::npos) << r.caption;
  EXPECT_EQ(ReadPng(*dir_ / "cmp.png").width, 1300);
}

TEST_F(FiguresTest, PlotsAlsoWritePdfAndSvg) {
  const results::ResultsFolder folder = results::LoadResultsFolder(*dir_);
  RenderFigure("neff", folder, *dir_ / "neff.pdf");
  RenderFigure("runtime", folder, *dir_ / "runtime.svg");
  EXPECT_EQ(Slurp(*dir_ / "neff.pdf").substr(0, 5), "%PDF-");
  EXPECT_NE(Slurp(*dir_ / "runtime.svg").find("<svg"), std::string::npos);
}

TEST_F(FiguresTest, MapColouredByIntensityAndUnknownAttributeIsAnError) {
  const results::ResultsFolder folder = results::LoadResultsFolder(*dir_);
  EXPECT_NO_THROW(RenderFigure("map", folder, *dir_ / "map_i.png", Options(1, "intensity")));
  EXPECT_THROW(RenderFigure("map", folder, *dir_ / "map_x.png", Options(1, "nope")), InputError);
}

TEST(Figures, MissingDataIsSaidAndNotDrawn) {
  const fs::path dir = testing::FreshDir("figures_partial");
  testing::WriteSyntheticResults(dir, {.map = false, .snapshots = false, .loops = false});
  const results::ResultsFolder folder = results::LoadResultsFolder(dir);
  EXPECT_EQ(MissingData("map", folder), "no map.ply");
  EXPECT_NE(MissingData("weights", folder).find("snapshots"), std::string::npos);
  EXPECT_EQ(MissingData("hypotheses", folder), "no loops.csv");
  EXPECT_THROW(RenderFigure("map", folder, dir / "map.png"), InputError);
  EXPECT_FALSE(fs::exists(dir / "map.png"));
  EXPECT_THROW(RenderFigure("nope", folder, dir / "x.png"), InputError);
  EXPECT_THROW(results::LoadResultsFolder(dir / "absent"), InputError);
}

TEST(Report, WritesEveryFigureAndAnOfflineHtml) {
  const fs::path dir = testing::FreshDir("report");
  testing::WriteSyntheticResults(dir, {.snapshots = false});
  const ReportSummary summary = WriteReport(dir, [] {
    ReportOptions o;
    o.supersample = 1;
    o.quiet = true;
    return o;
  }());
  EXPECT_EQ(summary.figures.size(), Figures().size() - 1);
  ASSERT_EQ(summary.skipped.size(), 1u);
  EXPECT_EQ(summary.skipped[0].first, "weights");
  const std::string html = Slurp(summary.html);
  EXPECT_EQ(summary.html, dir / "report" / "report.html");
  for (const std::string& name : summary.figures) {
    EXPECT_NE(html.find("src=\"" + name + ".png\""), std::string::npos) << name;
    EXPECT_TRUE(fs::exists(dir / "report" / (name + ".png"))) << name;
  }
  EXPECT_NE(html.find("<th>method</th><td>pgff</td>"), std::string::npos);
  EXPECT_NE(html.find("ATE RMSE"), std::string::npos);
  EXPECT_NE(html.find("2 committed"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos) << "the report must not need the network";
}

TEST(Plot, NiceTicksAreRound) {
  EXPECT_EQ(NiceTicks(0.0, 10.0, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(NiceTicks(-3.2, 3.2, 4), (std::vector<double>{-2, 0, 2}));
  EXPECT_EQ(FormatTick(0.25, 0.05), "0.25");
  EXPECT_EQ(FormatTick(40, 20), "40");
  const Histogram h = MakeHistogram({0.1, 0.2, 0.9, 5.0}, 2, 0.0, 1.0);
  EXPECT_EQ(h.counts, (std::vector<double>{2, 2}));
}

}  // namespace
}  // namespace pgff::render
