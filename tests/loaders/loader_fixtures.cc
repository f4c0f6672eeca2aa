#include "loader_fixtures.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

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

}  // namespace pgff::test
