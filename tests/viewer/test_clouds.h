// Small clouds for the viewer's tests: a line with weight/consensus/all-NaN attributes and a flat grid.
#pragma once

#include <cmath>

#include "pgff/mapping/attributed_cloud.h"

namespace pgff::viewer::testing {

inline AttributedCloud LineCloud(int n) {
  AttributedCloud cloud;
  PointAttribute weight{"weight", {}}, consensus{"consensus", {}}, empty{"time", {}};
  for (int i = 0; i < n; ++i) {
    cloud.points.emplace_back(static_cast<float>(i), 0.0f, static_cast<float>(0.1 * i));
    weight.values.push_back(static_cast<float>(i) / (n - 1));
    consensus.values.push_back(0.5f * static_cast<float>(i) / (n - 1));
    empty.values.push_back(NAN);
  }
  cloud.attributes = {weight, consensus, empty};
  return cloud;
}

// A flat grid of nx x ny points, spacing_m apart, with a weight equal to the point's index.
inline AttributedCloud GridCloud(int nx, int ny, double spacing_m) {
  AttributedCloud cloud;
  PointAttribute index{"weight", {}};
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      cloud.points.emplace_back(static_cast<float>((x + 0.5) * spacing_m),
                                static_cast<float>((y + 0.5) * spacing_m), 0.0f);
      index.values.push_back(static_cast<float>(cloud.points.size() - 1));
    }
  }
  cloud.attributes = {index};
  return cloud;
}

}  // namespace pgff::viewer::testing
