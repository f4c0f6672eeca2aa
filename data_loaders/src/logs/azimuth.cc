#include "logs/azimuth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

namespace pgff::loaders {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kAzimuthBins = 360;
}  // namespace

double WrappedStepRad(double from_rad, double to_rad) {
  double d = std::remainder(to_rad - from_rad, kTwoPi);
  if (d <= -std::numbers::pi) d += kTwoPi;
  return d;
}

std::vector<std::size_t> TimeOrder(const Scan& scan) {
  std::vector<std::size_t> order(scan.Size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (scan.HasTime()) {
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return scan.time_offset_s[a] < scan.time_offset_s[b];
    });
  }
  return order;
}

double AzimuthCoverage(const std::vector<Eigen::Vector3f>& points_lidar) {
  if (points_lidar.empty()) return 0.0;
  std::array<bool, kAzimuthBins> hit{};
  for (const Eigen::Vector3f& p : points_lidar) {
    const double turns = (AzimuthRad(p) + std::numbers::pi) / kTwoPi;  // [0, 1]
    hit[std::min(kAzimuthBins - 1, static_cast<int>(turns * kAzimuthBins))] = true;
  }
  return static_cast<double>(std::count(hit.begin(), hit.end(), true)) / kAzimuthBins;
}

double RevolutionsTurned(const Scan& scan) {
  const std::vector<std::size_t> order = TimeOrder(scan);
  double turned_rad = 0.0;
  for (std::size_t k = 1; k < order.size(); ++k) {
    turned_rad +=
        WrappedStepRad(AzimuthRad(scan.points_lidar[order[k - 1]]), AzimuthRad(scan.points_lidar[order[k]]));
  }
  return turned_rad / kTwoPi;
}

}  // namespace pgff::loaders
