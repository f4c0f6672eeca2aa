// The PointCloud2 field logic on real clouds: nebula's decoded VLP-16 / VLP-32 scans stored as binary PCDs
// in ../shared/data/bags/ros2_velodyne (data/README.md). A PCD header's FIELDS / SIZE / TYPE / COUNT map
// one to one onto PointFields, so the PCD is read as the PointCloud2 nebula published.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "logs/pointcloud2_scan.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

namespace fs = std::filesystem;
using msgs::PointFieldType;

// PCD TYPE + SIZE -> PointField datatype (PCD spec 0.7: I signed, U unsigned, F float).
std::uint8_t PcdDatatype(char type, int size) {
  const auto t = [](PointFieldType v) { return static_cast<std::uint8_t>(v); };
  if (type == 'F') return size == 8 ? t(PointFieldType::kFloat64) : t(PointFieldType::kFloat32);
  const int index = size == 1 ? 0 : size == 2 ? 1 : 2;
  if (type == 'I')
    return t(std::array{PointFieldType::kInt8, PointFieldType::kInt16, PointFieldType::kInt32}[index]);
  return t(std::array{PointFieldType::kUint8, PointFieldType::kUint16, PointFieldType::kUint32}[index]);
}

std::vector<std::string> Words(std::istringstream& line) {
  return {std::istream_iterator<std::string>(line), std::istream_iterator<std::string>()};
}

// A binary PCD as the PointCloud2 it was written from (header stamp = the file name, nebula's stamp).
msgs::PointCloud2 ReadPcdAsPointCloud2(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> names, sizes, types, counts;
  msgs::PointCloud2 cloud;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "FIELDS") names = Words(words);
    if (key == "SIZE") sizes = Words(words);
    if (key == "TYPE") types = Words(words);
    if (key == "COUNT") counts = Words(words);
    if (key == "WIDTH") words >> cloud.width;
    if (key == "HEIGHT") words >> cloud.height;
    if (key == "DATA") break;
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    const int size = std::stoi(sizes.at(k)), count = std::stoi(counts.at(k));
    cloud.fields.push_back(
        {names[k], cloud.point_step, PcdDatatype(types.at(k)[0], size), static_cast<std::uint32_t>(count)});
    cloud.point_step += static_cast<std::uint32_t>(size * count);
  }
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  cloud.header.stamp_ns = std::stoll(path.stem().string());
  return cloud;
}

// data/README.md says "time_stamp = ns from scan start"; the values say otherwise: 2.3 us .. 1.306 ms,
// restarting with every packet (a VLP-16 packet lasts 24 x 55.296 us = 1.327 ms) over a full turn.
TEST(PointCloud2RealTest, NebulaVlp16TimeStampIsNanosecondsPerPacketAndIgnored) {
  PGFF_REQUIRE_SHARED_DATA(path, "bags/ros2_velodyne/nebula_velodyne_vlp16/1673400472138016708.pcd");
  const msgs::PointCloud2 cloud = ReadPcdAsPointCloud2(path);
  ASSERT_EQ(cloud.width, 14831u);
  ASSERT_EQ(cloud.point_step, 32u);  // 4 4 4 1 1 2 4 4 4 4
  const ScanConversion c = ToScan(cloud, {}, path.string());
  EXPECT_EQ(c.scan.Size() + c.dropped_non_finite + c.dropped_origin, 14831u);
  EXPECT_GT(c.scan.Size(), 14000u);
  ASSERT_TRUE(c.time_convention);
  EXPECT_EQ(c.time_convention->field, "time_stamp");
  EXPECT_EQ(c.time_convention->unit, TimeUnit::kNanoseconds);
  EXPECT_TRUE(c.time_convention->expected);
  EXPECT_FALSE(c.time_convention->absolute);
  EXPECT_NEAR(c.time_convention->spread_s, 0.001304, 1e-6);
  EXPECT_FALSE(c.scan.HasTime());
  EXPECT_EQ(c.scan.start_stamp_ns, cloud.header.stamp_ns);
  EXPECT_THAT(c.time_note, ::testing::HasSubstr("times per packet, not per sweep; ignored"));
  EXPECT_TRUE(c.scan.HasIntensity());
  ASSERT_TRUE(c.scan.HasRing());  // "channel"
  EXPECT_EQ(*std::max_element(c.scan.ring.begin(), c.scan.ring.end()), 15);
  // Named in the options, the field is kept: per-packet offsets within 1.3 ms.
  PointCloud2Options keep;
  keep.time_field = "time_stamp";
  const ScanConversion kept = ToScan(cloud, keep, path.string());
  ASSERT_TRUE(kept.scan.HasTime());
  EXPECT_NEAR(kept.scan.duration_s, 0.001304, 1e-6);
  std::cout << "VLP-16: " << c.scan.Size() << " points; " << c.time_note << "\n";
}

TEST(PointCloud2RealTest, NebulaVlp32XyzOnlyCloudHasNoPointTime) {
  PGFF_REQUIRE_SHARED_DATA(path, "bags/ros2_velodyne/nebula_velodyne_vlp32/1713492677464078412.pcd");
  const msgs::PointCloud2 cloud = ReadPcdAsPointCloud2(path);
  const ScanConversion c = ToScan(cloud, {}, path.string());
  EXPECT_EQ(c.scan.Size() + c.dropped_non_finite + c.dropped_origin, 26216u);
  EXPECT_FALSE(c.scan.HasTime());
  EXPECT_EQ(c.scan.start_stamp_ns, 1713492677464078412);
  EXPECT_THAT(c.time_note, ::testing::HasSubstr("no per-point time"));
}

}  // namespace
}  // namespace pgff::loaders
