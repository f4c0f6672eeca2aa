// `pgff render DIR --figure NAME [--out FILE] [--gt FILE] [--compare DIR...]`: one figure of a results
// folder, headless (OSMesa + cairo). PNG, or PDF/SVG by the --out extension.
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "pgff/common/error.h"
#include "pgff/render/figures.h"
#include "pgff/results/layout.h"

namespace pgff::cli {

namespace {

struct RenderArgs {
  std::string dir;
  std::string figure;
  std::string out;
  std::string gt;
  std::vector<std::string> compare;
  std::string color_by;
  long frame = -1;
  int supersample = 2;
};

void RunRender(const RenderArgs& args, Context& ctx) {
  if (!render::IsFigure(args.figure)) {
    std::string names;
    for (const render::FigureInfo& f : render::Figures()) names += (names.empty() ? "" : ", ") + f.name;
    throw InputError(fmt::format("--figure: unknown figure '{}' (one of {})", args.figure, names));
  }
  if (args.supersample < 1 || args.supersample > 4) {
    throw InputError(fmt::format("--supersample: expected 1 to 4, found {}", args.supersample));
  }
  const results::ResultsFolder folder = results::LoadResultsFolder(
      args.dir, args.gt.empty() ? std::nullopt : std::optional<std::filesystem::path>(args.gt));
  render::FigureOptions options;
  options.supersample = args.supersample;
  options.color_by = args.color_by;
  for (const std::string& c : args.compare) options.compare.emplace_back(c);
  if (args.frame >= 0) options.frame = args.frame;
  const std::filesystem::path out =
      args.out.empty() ? std::filesystem::path(args.dir) / results::kReportDir / (args.figure + ".png")
                       : std::filesystem::path(args.out);
  for (const std::string& w : folder.warnings) fmt::print(stderr, "pgff render: warning: {}\n", w);
  const render::FigureResult result = render::RenderFigure(args.figure, folder, out, options);
  if (!ctx.quiet)
    fmt::print("pgff render: {} -> {}\n  {}\n", args.figure, result.path.string(), result.caption);
  ctx.exit_code = 0;
}

}  // namespace

void AddRenderCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand("render", "render one figure of a results folder (no display needed)");
  sub->add_option("dir", args->dir, "results folder of pgff run")->required();
  std::string names;
  for (const render::FigureInfo& f : render::Figures()) names += (names.empty() ? "" : "|") + f.name;
  sub->add_option("--figure", args->figure, names)->required();
  sub->add_option("--out", args->out, "output file: .png, .pdf or .svg (default DIR/report/NAME.png)");
  sub->add_option("--gt", args->gt,
                  "ground truth trajectory (TUM or KITTI) instead of the one the run names");
  sub->add_option("--compare", args->compare, "more results folders to overlay (trajectory)");
  sub->add_option("--color-by", args->color_by,
                  "map: height|intensity|time|weight|surprise|consensus; trajectory: error");
  sub->add_option("--frame", args->frame, "weights: frame index of the snapshot (default: the middle one)");
  sub->add_option("--supersample", args->supersample, "antialiasing factor of rendered panels (1-4)");
  sub->callback([args, &ctx] { RunRender(*args, ctx); });
}

}  // namespace pgff::cli
