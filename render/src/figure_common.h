// Shared pieces of the figure recipes (internal to render/).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pgff/common/error.h"
#include "pgff/eval/align.h"
#include "pgff/render/canvas.h"
#include "pgff/render/figures.h"
#include "pgff/render/gl_renderer.h"
#include "pgff/render/plot.h"
#include "pgff/results/folder.h"
#include "pgff/results/layout.h"
#include "pgff/results/ply.h"

namespace pgff::render::detail {

inline constexpr Rgba8 kGroundTruthColor{20, 20, 20, 255};
inline constexpr Rgba8 kEstimateColor{31, 119, 180, 255};
inline constexpr Rgba8 kOdometryColor{255, 127, 14, 255};
inline constexpr Rgba8 kLoopColor{214, 39, 40, 255};
inline constexpr Rgba8 kDegenerateColor{214, 39, 40, 255};
inline constexpr Rgba8 kMapColor{185, 185, 185, 255};
/// Colours of the overlaid runs of a comparison.
Rgba8 SeriesColor(std::size_t i);
Rgba8 WithAlpha(Rgba8 c, std::uint8_t a);

std::vector<Eigen::Vector3f> Positions3f(const Trajectory& trajectory);
/// Every k-th point so that at most max_points remain (for map backgrounds).
AttributedCloud Subsample(const AttributedCloud& cloud, std::size_t max_points);

/// The estimate moved into the ground truth's frame (SE(3) Umeyama on stamp-associated poses) and its
/// per-pose position error after alignment (NaN for poses without a ground-truth partner).
struct AlignedEstimate {
  Trajectory trajectory;
  std::vector<double> error_m;
  eval::Sim3Transform transform;  ///< identity when not aligned
  bool aligned = false;
};
AlignedEstimate AlignToGroundTruth(const Trajectory& estimate, const std::optional<Trajectory>& ground_truth);

/// Renders a top view exactly covering the axes' data rectangle and pastes it there.
void DrawTopViewPanel(Canvas& canvas, const PlotAxes& axes, int supersample,
                      const std::function<void(OffscreenRenderer&)>& draw);

/// x values for per-frame plots: seconds since the first frame (stamp_ns), else frame indices.
std::vector<double> FrameTimesS(const results::FramesTable& frames);

/// Per-axis [lower, upper] percentile box of the points: camera fits that ignore a few far outliers.
Bounds3 PercentileBounds(const std::vector<Eigen::Vector3f>& points, double lower_percent,
                         double upper_percent);

/// Axis range of the x/y positions of several point sets, padded.
Bounds3 BoundsOfAll(const std::vector<const std::vector<Eigen::Vector3f>*>& sets);

std::string FormatMetres(double m);
/// Root mean square of the finite values (NaN when there are none), e.g. ATE RMSE from AlignedEstimate.
double Rmse(const std::vector<double>& errors);

FigureResult RenderWeights(const results::ResultsFolder& folder, const std::filesystem::path& out,
                           const FigureOptions& o);
FigureResult RenderTrajectory(const results::ResultsFolder& folder, const std::filesystem::path& out,
                              const FigureOptions& o);
FigureResult RenderFailure(const results::ResultsFolder& folder, const std::filesystem::path& out,
                           const FigureOptions& o);
FigureResult RenderNeff(const results::ResultsFolder& folder, const std::filesystem::path& out,
                        const FigureOptions& o);
FigureResult RenderHypotheses(const results::ResultsFolder& folder, const std::filesystem::path& out,
                              const FigureOptions& o);
FigureResult RenderRuntime(const results::ResultsFolder& folder, const std::filesystem::path& out,
                           const FigureOptions& o);
FigureResult RenderMap(const results::ResultsFolder& folder, const std::filesystem::path& out,
                       const FigureOptions& o);

}  // namespace pgff::render::detail
