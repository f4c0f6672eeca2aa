// Small synthetic inputs for the loader tests, written into a test's temporary folder.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pgff::test {

void WriteText(const std::filesystem::path& path, const std::string& text);
void WriteBytes(const std::filesystem::path& path, const std::vector<char>& bytes);
void WriteFloats(const std::filesystem::path& path, const std::vector<float>& values);

/// A KITTI .bin with the points (x y z) and reflectance 0.5.
void WriteKittiScan(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& points);
/// `n` points on a ring of radius 10 m around the sensor (azimuth from +pi down to -pi), z = offset.
std::vector<Eigen::Vector3f> RingPoints(int n, float z_offset);

/// A rigid transform with rotation about a tilted axis and a translation (for non-trivial extrinsics).
Eigen::Isometry3d SomeTransform(double angle_rad, const Eigen::Vector3d& t);

/// "r11 r12 r13 tx r21 ... tz" of T (KITTI 3x4, full precision).
std::string Kitti12(const Eigen::Isometry3d& T);

/// One 8-byte NCLT hit.
void AppendNcltHit(std::vector<char>& bytes, std::uint16_t x, std::uint16_t y, std::uint16_t z,
                   std::uint8_t intensity, std::uint8_t laser);

/// Max |A - B| over the 4x4 entries.
double MaxDiff(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B);

/// A KITTI odometry layout (sequences/00 with the two real scans 94/95, poses/00.txt, 10 Hz times.txt,
/// calib.txt with the Tr of data/README.md) in a temp dir, around the shared data folder `data`.
std::filesystem::path MakeKitti00Pair(const std::filesystem::path& data);

}  // namespace pgff::test
