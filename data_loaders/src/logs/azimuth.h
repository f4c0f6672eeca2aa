// Azimuth of LiDAR points (atan2(y, x) in the LiDAR frame) and how much of a turn a cloud covers: what
// tells a packet from a sweep, and per-packet point times from per-sweep ones.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

#include "pgff/common/scan.h"

namespace pgff::loaders {

inline double AzimuthRad(const Eigen::Vector3f& p) {
  return std::atan2(double{p.y()}, double{p.x()});
}

/// The step from one azimuth to the next in (-pi, pi]: consecutive points are far less than half a turn
/// apart.
double WrappedStepRad(double from_rad, double to_rad);

/// Point indices in time order (stable: an Ouster column's points share a time); index order without time.
std::vector<std::size_t> TimeOrder(const Scan& scan);

/// Fraction of the 360 one-degree azimuth bins that hold at least one point (0 for an empty scan).
double AzimuthCoverage(const std::vector<Eigen::Vector3f>& points_lidar);

/// Signed revolutions the points turn through in time order (index order without time).
double RevolutionsTurned(const Scan& scan);

}  // namespace pgff::loaders
