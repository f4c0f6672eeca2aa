// Trajectory figure: top view of the estimate (and compared runs) against ground truth, loop edges of
// committed hypotheses, the map as a grey background when there is one, optional colour by error.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "figure_common.h"
#include "pgff/eval/metrics.h"

namespace pgff::render::detail {

namespace {

struct Series {
  std::string label;
  std::vector<Eigen::Vector3f> points;
  Rgba8 color;
  bool dashed = false;
};

std::vector<Eigen::Vector3f> Transform(const std::vector<Eigen::Vector3f>& points,
                                       const eval::Sim3Transform& t) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  for (const Eigen::Vector3f& p : points) out.push_back((t * p.cast<double>()).cast<float>());
  return out;
}

// GL lines have no dash pattern: dashes of dash_m on, dash_m off along the polyline, as segment pairs.
std::vector<Eigen::Vector3f> Dashes(const std::vector<Eigen::Vector3f>& points, double dash_m) {
  std::vector<Eigen::Vector3f> segments;
  double s = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector3f a = points[i - 1], b = points[i];
    const double len = (b - a).norm();
    double t = 0;
    while (t < len) {
      const double phase = std::fmod(s + t, 2 * dash_m);
      const double step = std::min(len - t, (phase < dash_m ? dash_m : 2 * dash_m) - phase);
      if (phase < dash_m) {
        segments.push_back(a + (b - a) * static_cast<float>(t / len));
        segments.push_back(a + (b - a) * static_cast<float>((t + step) / len));
      }
      t += std::max(step, 1e-9);
    }
    s += len;
  }
  return segments;
}

// Everything the trajectory figure draws, already in the ground truth's frame.
struct TrajectoryScene {
  AlignedEstimate main;
  std::vector<Series> series;  ///< ground truth first when there is one, then odometry, estimate, compared
  std::size_t main_index = 0;
  std::vector<std::string> compare_captions;
  std::vector<Eigen::Vector3f> loop_edges;  ///< segment pairs (query, match)
  AttributedCloud map;
  bool by_error = false;
  bool has_ground_truth = false;
};

// The odometry only when loop closure moved the trajectory (else it hides under the estimate).
std::optional<Series> OdometrySeries(const results::ResultsFolder& folder) {
  const AlignedEstimate odo = AlignToGroundTruth(folder.odometry, folder.ground_truth);
  bool differs = folder.odometry.Size() != folder.trajectory.Size();
  for (std::size_t i = 0; !differs && i < folder.odometry.Size(); ++i) {
    differs = (folder.odometry.Position(i) - folder.trajectory.Position(i)).norm() > 1e-6;
  }
  if (!differs) return std::nullopt;
  return Series{"odometry (before loop closure)", Positions3f(odo.trajectory), kOdometryColor, true};
}

void AddComparedRuns(const results::ResultsFolder& folder, const FigureOptions& o, TrajectoryScene& scene) {
  for (std::size_t i = 0; i < o.compare.size(); ++i) {
    const results::ResultsFolder other = results::LoadResultsFolder(
        o.compare[i], folder.ground_truth ? std::optional(folder.ground_truth_path) : std::nullopt);
    const AlignedEstimate a = AlignToGroundTruth(other.trajectory, folder.ground_truth);
    scene.series.push_back({other.name, Positions3f(a.trajectory), SeriesColor(i + 1)});
    if (a.aligned)
      scene.compare_captions.push_back(
          fmt::format("{}: ATE RMSE {}", other.name, FormatMetres(Rmse(a.error_m))));
  }
}

// Loop edges of committed hypotheses, between the two frames' positions.
std::vector<Eigen::Vector3f> CommittedLoopEdges(const results::ResultsFolder& folder,
                                                const eval::Sim3Transform& T_gt_estimate) {
  std::vector<Eigen::Vector3f> edges;
  if (!folder.loops) return edges;
  for (const results::LoopRecord& r : *folder.loops) {
    if (r.status != "committed") continue;
    const auto a = folder.FramePosition(r.query_frame), b = folder.FramePosition(r.match_frame);
    if (!a || !b) continue;
    edges.push_back((T_gt_estimate * *a).cast<float>());
    edges.push_back((T_gt_estimate * *b).cast<float>());
  }
  return edges;
}

AttributedCloud MapBackground(const results::ResultsFolder& folder,
                              const eval::Sim3Transform& T_gt_estimate) {
  AttributedCloud map;
  if (folder.map_ply.empty()) return map;
  map = Subsample(results::ReadPly(folder.map_ply), 400'000);
  map.points = Transform(map.points, T_gt_estimate);
  return map;
}

TrajectoryScene CollectScene(const results::ResultsFolder& folder, const FigureOptions& o) {
  TrajectoryScene scene;
  scene.main = AlignToGroundTruth(folder.trajectory, folder.ground_truth);
  scene.by_error = o.color_by == "error" && scene.main.aligned;
  scene.has_ground_truth = folder.ground_truth.has_value();
  if (folder.ground_truth)
    scene.series.push_back({"ground truth", Positions3f(*folder.ground_truth), kGroundTruthColor});
  if (!folder.odometry.Empty() && o.compare.empty()) {
    if (std::optional<Series> odo = OdometrySeries(folder)) scene.series.push_back(std::move(*odo));
  }
  scene.main_index = scene.series.size();
  scene.series.push_back(
      {o.compare.empty() ? "estimate" : folder.name, Positions3f(scene.main.trajectory), kEstimateColor});
  AddComparedRuns(folder, o, scene);
  scene.loop_edges = CommittedLoopEdges(folder, scene.main.transform);
  scene.map = MapBackground(folder, scene.main.transform);
  return scene;
}

std::string Subtitle(const results::ResultsFolder& folder, const AlignedEstimate& main) {
  std::string subtitle = fmt::format("{} poses, path {}", folder.trajectory.Size(),
                                     FormatMetres(folder.trajectory.PathLengthM()));
  if (main.aligned)
    subtitle +=
        fmt::format(", ATE RMSE {} (SE(3)-aligned to ground truth)", FormatMetres(Rmse(main.error_m)));
  return subtitle;
}

// Error colours saturate at the 98th percentile so that one bad pose does not wash out the rest.
ValueRange ErrorRange(const TrajectoryScene& scene) {
  if (!scene.by_error) return {0.0, 1.0};
  std::vector<float> e(scene.main.error_m.begin(), scene.main.error_m.end());
  ValueRange range = PercentileRange(e, 0.0, 98.0);
  range.min = 0.0;
  return range;
}

void DrawScene(OffscreenRenderer& r, const TrajectoryScene& scene, const ValueRange& error_range,
               double m_per_px) {
  if (scene.map.Size() > 0) r.DrawPoints(scene.map.points, {kMapColor}, 1.5f);
  for (std::size_t i = 0; i < scene.series.size(); ++i) {
    const Series& s = scene.series[i];
    if (i == scene.main_index && scene.by_error) {
      std::vector<float> e(scene.main.error_m.begin(), scene.main.error_m.end());
      r.DrawPoints(s.points, ColorizeValues(e, Colormap::kTurbo, error_range), 4.0f);
      continue;
    }
    if (s.label == "ground truth") continue;  // drawn last, thin, on top of the estimates
    if (s.dashed) {
      r.DrawLines(Dashes(s.points, 8.0 * m_per_px), s.color, 2.2f);
      continue;
    }
    r.DrawLineStrip(s.points, s.color, i == scene.main_index ? 3.0f : 2.2f);
  }
  if (scene.has_ground_truth) r.DrawLineStrip(scene.series.front().points, kGroundTruthColor, 1.2f);
  r.DrawLines(scene.loop_edges, kLoopColor, 1.5f);
  const auto& p = scene.series[scene.main_index].points;
  if (!p.empty()) {
    r.DrawMarkers({p.front()}, {44, 160, 44, 255}, 11.0f, MarkerShape::kDisc);
    r.DrawMarkers({p.back()}, {214, 39, 40, 255}, 10.0f, MarkerShape::kSquare);
  }
}

std::vector<LegendEntry> SceneLegend(const TrajectoryScene& scene) {
  std::vector<LegendEntry> legend;
  for (std::size_t i = 0; i < scene.series.size(); ++i) {
    const Series& s = scene.series[i];
    legend.push_back({s.label + (i == scene.main_index && scene.by_error ? " (colour = error)" : ""), s.color,
                      s.dashed ? LegendMark::kDashedLine : LegendMark::kLine});
  }
  if (!scene.loop_edges.empty())
    legend.push_back({fmt::format("loop edges ({})", scene.loop_edges.size() / 2), kLoopColor});
  if (scene.map.Size() > 0) legend.push_back({"map", kMapColor, LegendMark::kBox});
  legend.push_back({"start", {44, 160, 44, 255}, LegendMark::kDisc});
  return legend;
}

// The top-view panel with its legend, scale bar and (colour by error) colour bar.
void DrawTopView(Canvas& canvas, double top, int width, int height, const TrajectoryScene& scene,
                 int supersample) {
  std::vector<const std::vector<Eigen::Vector3f>*> sets;
  for (const Series& s : scene.series) sets.push_back(&s.points);
  const Bounds3 bounds = BoundsOfAll(sets);
  const double right_margin = scene.by_error ? 120 : 20;
  const double pad = 0.04 * std::max(bounds.Size().x(), bounds.Size().y()) + 0.5;
  PlotAxes axes(canvas, {20, top + 10, width - 40 - right_margin, height - top - 30},
                {bounds.min.x() - pad, bounds.max.x() + pad}, {bounds.min.y() - pad, bounds.max.y() + pad},
                "x [m]", "y [m]");
  axes.SetEqualAspect();
  const ValueRange error_range = ErrorRange(scene);
  const double m_per_px = (axes.x_range().max - axes.x_range().min) / axes.data_rect().w;
  DrawTopViewPanel(canvas, axes, supersample,
                   [&](OffscreenRenderer& r) { DrawScene(r, scene, error_range, m_per_px); });
  axes.DrawFrame(false);
  canvas.Legend(axes.data_rect().x + 10, axes.data_rect().y + 10, SceneLegend(scene));
  canvas.ScaleBar(axes.data_rect().x + 20, axes.data_rect().Bottom() - 16, m_per_px);
  if (scene.by_error) {
    canvas.Colorbar({axes.data_rect().Right() + 20, axes.data_rect().y + 40, 22, axes.data_rect().h - 80},
                    Colormap::kTurbo, error_range, "position error [m]");
  }
}

std::string Caption(const results::ResultsFolder& folder, const TrajectoryScene& scene) {
  std::string caption = fmt::format("Top view of the estimated trajectory ({} poses, {} path)",
                                    folder.trajectory.Size(), FormatMetres(folder.trajectory.PathLengthM()));
  caption += scene.main.aligned ? fmt::format(" against ground truth (black), SE(3)-aligned: ATE RMSE {}",
                                              FormatMetres(Rmse(scene.main.error_m)))
                                : " (no ground truth found)";
  if (scene.by_error) caption += "; estimate coloured by position error";
  if (folder.loops) caption += fmt::format("; {} committed loop edges in red", scene.loop_edges.size() / 2);
  for (const std::string& p : scene.compare_captions) caption += "; " + p;
  return caption + ".";
}

}  // namespace

FigureResult RenderTrajectory(const results::ResultsFolder& folder, const std::filesystem::path& out,
                              const FigureOptions& o) {
  const TrajectoryScene scene = CollectScene(folder, o);
  const int width = 1300, height = 1100;
  Canvas canvas(width, height, out);
  const double top = canvas.Title("Trajectory, top view", Subtitle(folder, scene.main));
  DrawTopView(canvas, top, width, height, scene, o.supersample);
  canvas.Finish();
  return {out, Caption(folder, scene)};
}

}  // namespace pgff::render::detail
