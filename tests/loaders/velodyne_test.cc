// The Velodyne readers on VeloView's test recordings (../shared/data/pcap/velodyne, golden values in
// vlp-16.test and monterey.test) and on the ROS calibration files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "packets/velodyne_calibration.h"
#include "packets/velodyne_pcap_source.h"
#include "shared_data.h"

namespace pgff::loaders {
namespace {

constexpr const char* kVlp16Pcap = "pcap/velodyne/vlp-16-test-90deg-1-50-frames.pcap";
constexpr const char* kVlp16Xml = "pcap/velodyne/VLP-16.xml";
constexpr const char* kMontereyPcap = "pcap/velodyne/monterey-first-100-packets.pcap";
constexpr const char* kHdl32Xml = "pcap/velodyne/HDL-32.xml";

std::vector<Frame> ReadAll(const std::filesystem::path& pcap, const std::filesystem::path& calibration) {
  VelodynePcapOptions options;
  options.calibration_path = calibration;
  std::unique_ptr<SequenceSource> source = OpenVelodynePcap(pcap, options);
  std::vector<Frame> frames;
  while (std::optional<Frame> frame = source->Next()) frames.push_back(std::move(*frame));
  return frames;
}

TEST(VelodyneDump, Dump) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kVlp16Pcap);
  PGFF_REQUIRE_SHARED_DATA(xml, kVlp16Xml);
  const std::vector<Frame> frames = ReadAll(pcap, xml);
  std::printf("frames %zu\n", frames.size());
  for (const Frame& f : frames) std::printf("%zu %zu start %ld dur %f imu %zu\n", f.index, f.scan.Size(), f.scan.start_stamp_ns, f.scan.duration_s, f.imu.size());
  const Scan& s = frames.at(16).scan;
  for (std::size_t i : {std::size_t{0}, s.Size() - 1}) std::printf("pt %zu %g %g %g %g %d\n", i, s.points_lidar[i].x(), s.points_lidar[i].y(), s.points_lidar[i].z(), s.intensity[i], s.ring[i]);
}

TEST(VelodyneDump, DumpMonterey) {
  PGFF_REQUIRE_SHARED_DATA(pcap, kMontereyPcap);
  PGFF_REQUIRE_SHARED_DATA(xml, kHdl32Xml);
  const std::vector<Frame> frames = ReadAll(pcap, xml);
  std::printf("frames %zu\n", frames.size());
  for (const Frame& f : frames) std::printf("%zu %zu start %ld dur %f imu %zu\n", f.index, f.scan.Size(), f.scan.start_stamp_ns, f.scan.duration_s, f.imu.size());
  const Scan& s = frames.at(8).scan;
  for (std::size_t i : {1, 4000, 16000, 49733}) std::printf("pt %zu %g %g %g %g %d\n", i, s.points_lidar[i].x(), s.points_lidar[i].y(), s.points_lidar[i].z(), s.intensity[i], s.ring[i]);
}

}  // namespace
}  // namespace pgff::loaders
