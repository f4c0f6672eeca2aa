// Weights figure (paper Fig. 3): one processed scan (world frame) four times: the raw points, geometric
// surprise S, particle consensus C and the combined PGFF weight w = (1 + alpha_S S) C^beta.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "figure_common.h"

namespace pgff::render::detail {

namespace {

std::filesystem::path PickSnapshot(const results::ResultsFolder& folder, const FigureOptions& o) {
  if (o.frame) {
    const auto want =
        folder.dir / results::kSnapshotsDir / results::SnapshotFileName(static_cast<std::size_t>(*o.frame));
    if (std::find(folder.snapshots.begin(), folder.snapshots.end(), want) == folder.snapshots.end()) {
      throw InputError(fmt::format("{}: no snapshot of frame {} ({} snapshots)", want.string(), *o.frame,
                                   folder.snapshots.size()));
    }
    return want;
  }
  return folder.snapshots[folder.snapshots.size() / 2];
}

struct Panel {
  std::string caption;
  std::vector<Rgba8> colors;
  std::optional<Colormap> colormap;
  ValueRange range;
  std::string unit;
};

// (a) raw points, then S, C and w, each coloured by its own map and range.
std::vector<Panel> WeightPanels(const AttributedCloud& cloud) {
  std::vector<Panel> panels;
  panels.push_back({"raw scan", {{25, 25, 30, 255}}, std::nullopt, {}, ""});
  auto add = [&](const char* attribute, const std::string& caption, Colormap cmap,
                 std::optional<ValueRange> fixed, const std::string& unit) {
    const std::vector<float>* v = cloud.Find(attribute);
    if (v == nullptr) {
      panels.push_back({caption + " (not in snapshot)", {{200, 200, 200, 255}}, std::nullopt, {}, ""});
      return;
    }
    const ValueRange range = fixed ? *fixed : PercentileRange(*v, 2.0, 98.0);
    panels.push_back({caption, ColorizeValues(*v, cmap, range), cmap, range, unit});
  };
  add("surprise", "geometric surprise S", Colormap::kTurbo, std::nullopt, "S [-]");
  add("consensus", "particle consensus C", Colormap::kViridis, ValueRange{0.0, 1.0}, "C [-]");
  // w around 1 (unweighted): a diverging map centred on 1 shows up- and down-weighting.
  std::optional<ValueRange> w_range;
  if (const std::vector<float>* w = cloud.Find("weight")) {
    const double hi = std::max(1.5, PercentileRange(*w, 2.0, 98.0).max);
    w_range = ValueRange{2.0 - hi, hi};
  }
  add("weight", "combined weight w", Colormap::kCoolWarm, w_range, "w [-] (1 = uniform)");
  return panels;
}

// One panel of the 2 x 2 grid: the cloud in a perspective view with its colour bar on the right.
void DrawCloudPanel(Canvas& canvas, const Rect& cell, int number, const Panel& panel,
                    const AttributedCloud& cloud, const Camera& camera, float point_size_px,
                    int supersample) {
  const Rect view{cell.x, cell.y, cell.w - 110, cell.h};
  canvas.PanelLabel(cell, number, panel.caption);
  OffscreenRenderer r({.width_px = static_cast<int>(view.w),
                       .height_px = static_cast<int>(view.h),
                       .supersample = supersample,
                       .background = {150, 150, 155, 255}});  // both ends of every colormap show
  r.SetCamera(camera);
  r.Clear();
  r.DrawPoints(cloud.points, panel.colors, point_size_px);
  canvas.DrawImage(r.Read(), view);
  canvas.StrokeRect(view, {200, 200, 200, 255}, 1.0);
  if (panel.colormap) {
    canvas.Colorbar({view.Right() + 18, view.y + 20, 18, view.h - 40}, *panel.colormap, panel.range,
                    panel.unit);
  }
}

double MeanOf(const AttributedCloud& cloud, const char* name) {
  const std::vector<float>* v = cloud.Find(name);
  if (!v || v->empty()) return std::nan("");
  double s = 0;
  for (float x : *v) s += x;
  return s / v->size();
}

}  // namespace

FigureResult RenderWeights(const results::ResultsFolder& folder, const std::filesystem::path& out,
                           const FigureOptions& o) {
  const std::filesystem::path path = PickSnapshot(folder, o);
  const AttributedCloud cloud = results::ReadPly(path);
  const std::vector<Panel> panels = WeightPanels(cloud);
  const int width = 1500, height = 1150;
  Canvas canvas(width, height, out);
  const std::string frame_name = path.stem().string();
  const double top = canvas.Title("PGFF point weights of one scan",
                                  fmt::format("{}: {} points (world frame)", frame_name, cloud.Size()));
  const double pw = (width - 60) / 2.0, ph = (height - top - 90) / 2.0;
  const Camera camera_preset =
      FitPerspective(PercentileBounds(cloud.points, 2.0, 98.0), static_cast<int>(pw - 110),
                     static_cast<int>(ph), {.azimuth_deg = -30, .elevation_deg = 50});
  const float size = cloud.Size() > 200'000 ? 1.5f : 2.5f;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const Rect cell{20 + (i % 2) * (pw + 20), top + 40 + (i / 2) * (ph + 40), pw, ph};
    DrawCloudPanel(canvas, cell, static_cast<int>(i), panels[i], cloud, camera_preset, size, o.supersample);
  }
  canvas.Finish();
  return {out,
          fmt::format("One processed scan ({}, {} points) shown as (a) raw points, (b) geometric surprise S "
                      "(mean {:.3g}), (c) particle consensus C (mean {:.3g}) and (d) the combined weight "
                      "w = (1 + alpha_S S) C^beta (mean {:.3g}; blue below 1, red above).",
                      frame_name, cloud.Size(), MeanOf(cloud, "surprise"), MeanOf(cloud, "consensus"),
                      MeanOf(cloud, "weight"))};
}

}  // namespace pgff::render::detail
