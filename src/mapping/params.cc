#include "pgff/mapping/params.h"

namespace pgff {

ValidationErrors GlobalMapParams::Validate() const {
  ValidationErrors e;
  RequireInRange(e, voxel_size_m, 0.001, 10.0, "voxel_size_m");  // one point per voxel needs a voxel
  RequireInRange(e, max_points, 1000, 2000000000, "max_points");
  return e;
}

}  // namespace pgff
