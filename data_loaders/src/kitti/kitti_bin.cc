// KITTI binary scans and calibration text files (kitti.h).
#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "common/binary_io.h"
#include "kitti/kitti_calib.h"
#include "pgff/common/error.h"
#include "pgff/common/input_file.h"
#include "pgff/common/text_table.h"
#include "pgff/loaders/kitti.h"

namespace pgff::loaders {

namespace fs = std::filesystem;

Scan ReadKittiBin(const fs::path& path, std::vector<float>* buffer) {
  // Read straight into floats (one 2 MB buffer less per HDL-64E scan than going through bytes).
  RequireRegularFile(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  const auto size = static_cast<std::size_t>(in.tellg());
  CheckWholeRecords(path, size, kKittiPointBytes, "float32 x y z reflectance");
  const std::size_t n = size / kKittiPointBytes;
  std::vector<float> local;
  std::vector<float>& xyzr = buffer != nullptr ? *buffer : local;
  xyzr.resize(4 * n);
  in.seekg(0);
  if (n > 0 && !in.read(reinterpret_cast<char*>(xyzr.data()), static_cast<std::streamsize>(size))) {
    throw InputError(fmt::format("{}: read failed", path.string()));
  }
  Scan scan;
  scan.points_lidar.resize(n);
  scan.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    scan.points_lidar[i] = Eigen::Vector3f(xyzr[4 * i], xyzr[4 * i + 1], xyzr[4 * i + 2]);
    scan.intensity[i] = xyzr[4 * i + 3];
  }
  return scan;
}

std::vector<float> AzimuthTimeOffsets(const std::vector<Eigen::Vector3f>& points, double sweep_s) {
  std::vector<float> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double azimuth = std::atan2(static_cast<double>(points[i].y()), static_cast<double>(points[i].x()));
    out[i] = static_cast<float>(sweep_s * 0.5 * (1.0 - azimuth / M_PI));
  }
  return out;
}

Eigen::Isometry3d ReadKittiCalibTr(const fs::path& path) {
  if (!fs::exists(path)) {
    throw InputError(
        fmt::format("{}: missing: the ground truth of KITTI odometry is in the camera frame and needs "
                    "Tr (velodyne to camera 0) from calib.txt",
                    path.string()));
  }
  const auto table = ReadKeyedNumbers(path);
  const auto& v = RequireKey(table, "Tr", 12, path);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  }
  return T;
}

Eigen::Isometry3d ReadMatrix4(const fs::path& path) {
  TextTable table(path, 4, "one row of a 4x4 matrix");
  Eigen::Matrix4d M;
  int row = 0;
  while (table.Next()) {
    if (row == 4) table.Fail("expected 4 rows, found more");
    for (int c = 0; c < 4; ++c) M(row, c) = table.Number(static_cast<std::size_t>(c));
    ++row;
  }
  if (row != 4)
    throw InputError(fmt::format("{}: expected 4 rows of a 4x4 matrix, found {}", path.string(), row));
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw InputError(fmt::format("{}: expected a rigid transform (orthonormal rotation, last row 0 0 0 1)",
                                 path.string()));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = M;
  return T;
}

}  // namespace pgff::loaders
