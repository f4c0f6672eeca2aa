#include "pgff/common/sensor_params.h"

namespace pgff {

ValidationErrors SensorParams::Validate() const {
  ValidationErrors e;
  RequireSpelled(e, lidar_model, "lidar_model");
  RequireInRange(e, num_rings, 1, 256, "num_rings");
  RequireInRange(e, scan_rate_hz, 1.0, 50.0, "scan_rate_hz");
  Require(e, blind_m >= 0.0, "blind_m", fmt::format("must be >= 0 (got {})", blind_m));
  Require(e, max_range_m > blind_m, "max_range_m",
          fmt::format("must exceed blind_m = {} (got {})", blind_m, max_range_m));
  RequireInRange(e, imu_rate_hz, 1.0, 10000.0, "imu_rate_hz");
  Require(e, t_imu_lidar_m.allFinite() && rpy_imu_lidar_deg.allFinite(), "t_imu_lidar_m/rpy_imu_lidar_deg",
          "must be finite");
  return e;
}

}  // namespace pgff
