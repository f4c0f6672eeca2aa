// The figure recipes of `pgff render DIR --figure NAME`, each drawn from a results folder:
//   weights     one processed scan as raw / surprise S / consensus C / combined w (paper Fig. 3)
//   trajectory  top view of the estimate(s) against ground truth, loop edges, optional colour by error
//   failure     degenerate frames on the trajectory, condition number, weight histograms (Fig. 12)
//   neff        N_eff over time with the resampling threshold and events, max particle weight (Fig. 9)
//   hypotheses  posterior of the loop hypotheses over frames with commit/reject marks (Fig. 7)
//   runtime     per-module time per frame, a timing table and the IEKF iteration histogram (Table 8)
//   map         the global map from above, coloured by height or intensity
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pgff/results/folder.h"

namespace pgff::render {

struct FigureOptions {
  int supersample = 2;                         ///< antialiasing factor of the GL panels
  std::vector<std::filesystem::path> compare;  ///< trajectory: more results folders overlaid
  std::string color_by;                        ///< map: height|intensity|<attribute>; trajectory: error
  std::optional<long> frame;                   ///< weights: the snapshot of this frame
};

struct FigureInfo {
  std::string name;
  std::string title;
};

/// Every figure, in report order.
const std::vector<FigureInfo>& Figures();
bool IsFigure(const std::string& name);

/// Empty when `folder` has the data the figure needs; otherwise what is missing, in words.
std::string MissingData(const std::string& figure, const results::ResultsFolder& folder);

struct FigureResult {
  std::filesystem::path path;
  std::string caption;  ///< what the figure shows, with the numbers of this run
};

/// Renders one figure to `out` (.png, or .pdf / .svg). Throws pgff::InputError when the data is missing
/// (the message is MissingData's) and pgff::RuntimeError when the file cannot be written.
FigureResult RenderFigure(const std::string& figure, const results::ResultsFolder& folder,
                          const std::filesystem::path& out, const FigureOptions& options = {});

}  // namespace pgff::render
