#include "loader_fixtures.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "shared_data.h"

namespace pgff::test {

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

void WriteBytes(const std::filesystem::path& path, const std::vector<char>& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void WriteFloats(const std::filesystem::path& path, const std::vector<float>& values) {
  std::vector<char> bytes(values.size() * sizeof(float));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  WriteBytes(path, bytes);
}

void WriteKittiScan(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& points) {
  std::vector<float> values;
  for (const Eigen::Vector3f& p : points) values.insert(values.end(), {p.x(), p.y(), p.z(), 0.5f});
  WriteFloats(path, values);
}

std::vector<Eigen::Vector3f> RingPoints(int n, float z_offset) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < n; ++i) {
    const double azimuth = M_PI - 2.0 * M_PI * (i + 0.5) / n;
    points.emplace_back(static_cast<float>(10.0 * std::cos(azimuth)),
                        static_cast<float>(10.0 * std::sin(azimuth)), z_offset);
  }
  return points;
}

Eigen::Isometry3d SomeTransform(double angle_rad, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

std::string Kitti12(const Eigen::Isometry3d& T) {
  std::string out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) out += fmt::format("{}{:.17g}", out.empty() ? "" : " ", T.matrix()(r, c));
  }
  return out;
}

void AppendNcltHit(std::vector<char>& bytes, std::uint16_t x, std::uint16_t y, std::uint16_t z,
                   std::uint8_t intensity, std::uint8_t laser) {
  const std::uint16_t xyz[3] = {x, y, z};
  const char* raw = reinterpret_cast<const char*>(xyz);
  bytes.insert(bytes.end(), raw, raw + sizeof xyz);
  bytes.push_back(static_cast<char>(intensity));
  bytes.push_back(static_cast<char>(laser));
}

double MaxDiff(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
}

// A KITTI layout around the two real scans: the real poses of sequence 00, times at 10 Hz (the real times.txt
// is not in the shared data; the ground truth does not depend on it) and the Tr of data/README.md.
std::filesystem::path MakeKitti00Pair(const std::filesystem::path& data) {
  namespace fs = std::filesystem;
  const fs::path root = test::MakeTempDir("real_kitti");
  const fs::path seq = root / "sequences" / "00";
  fs::create_directories(seq / "velodyne");
  fs::create_directories(root / "poses");
  for (const char* name : {"000094.bin", "000095.bin"}) {
    fs::create_symlink(data / "scans/kitti00_94_95" / name, seq / "velodyne" / name);
  }
  fs::create_symlink(data / "trajectories/kitti_gt/00.txt", root / "poses" / "00.txt");
  std::string times;
  for (int k = 0; k < 96; ++k) times += fmt::format("{:.6e}\n", 0.1 * k);
  test::WriteText(seq / "times.txt", times);
  test::WriteText(seq / "calib.txt",
                  "Tr: 4.276802385584e-04 -9.999672484946e-01 -8.084491683471e-03 -1.198459927713e-02 "
                  "-7.210626507497e-03 8.081198471645e-03 -9.999413164504e-01 -5.403984729748e-02 "
                  "9.999738645903e-01 4.859485810390e-04 -7.206933692422e-03 -2.921968648686e-01\n");
  return seq;
}

}  // namespace pgff::test
