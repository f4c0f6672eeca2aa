// Global map assembly and export.
#pragma once

#include "pgff/common/params.h"

namespace pgff {

struct GlobalMapParams {
  double voxel_size_m = 0.1;         ///< output map resolution (one point per voxel)
  int max_points = 20000000;        ///< memory bound; the voxel size grows if exceeded (reported)
  bool write_attributes = true;      ///< time, weight, surprise, consensus in map.ply

  ValidationErrors Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v("voxel_size_m", voxel_size_m, "m", "global map voxel size");
    v("max_points", max_points, "points", "bound on the global map size");
    v("write_attributes", write_attributes, "", "write per-point PGFF attributes to map.ply");
  }
};

}  // namespace pgff
